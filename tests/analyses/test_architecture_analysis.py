"""The aileron's architecture indications, as the paper's section 4.5.2 finds them."""

from __future__ import annotations

import math

import pytest

import emaspec
from emaspec.analyses.architecture import analyse_architecture
from emaspec.checks.loading import load_spec_text
from tests.conftest import SPECS


@pytest.fixture(scope="module")
def aileron():
    r = emaspec.compute_drivers(SPECS / "aileron.yaml", verify=False)
    return analyse_architecture(r.check.loaded.spec, r.dynamics, r.kinematics)


def test_peak_power_is_2_kw_at_70_mm_s(aileron):
    # paper 4.5.2: "For a 2 kW peak power and 70 mm/s maximum speed"; 28 kN x 70 mm/s = 1.96 kW
    assert aileron.peak_power == pytest.approx(2000, rel=0.03)
    assert aileron.speed.value == pytest.approx(0.070)


def test_high_speed_motor_with_spur_gears(aileron):
    # paper 4.5.2: "high speed motor coupled to a spur-gear reducer seems a suitable architecture"
    assert aileron.suitable == "spur"
    spur = next(t for t in aileron.technologies if t.name == "spur")
    assert spur.motor_speed * 60 / (2 * math.pi) > 10_000  # rpm
    direct = next(t for t in aileron.technologies if t.name == "direct")
    assert direct.motor_mass > 5 * spur.motor_mass  # direct drive: a heavy, slow motor


def test_inertia_under_one_percent(aileron):
    # paper 4.5.2: "Inertia load represents less than 1 % of motor maximum torque"
    assert aileron.inertia.share < 0.01


def test_a_bad_reference_motor_is_a_located_error():
    text = (
        "emaspec: 1\nactuator: {id: A, name: n, motion: linear}\n"
        "architecture:\n  reference_motor: {peak_torque: 0 N*m, rotor_inertia: 1e-5 kg*m^2, max_speed: 1000 rpm,"
        " mass: 1 kg}\n"
    )
    (f,) = load_spec_text(text).findings
    assert f.code == "EMA-SPEC-009" and f.line == 4


# The OpenMDAO motor-reducer benchmark (issue 10 item 4): F = 70 kN, A = 2 m/s^2, V = 0.2 m/s,
# a screw of 1.59e-3 m per motor radian at N = 1, and the reference motor below. emaspec's
# screw_pitch is a lead per screw revolution [m/rev] and k = lead / (2 pi N) [m per motor
# radian], so the benchmark's 1.59e-3 m/rad is screw_pitch = 2 pi 1.59e-3 = 9.99 mm.
LEAD_PER_RAD = 1.59e-3
REF = (13.4, 2.9e-4, 754.0, 3.8)  # T_ref [N*m], J_ref [kg*m^2], Omega_ref [rad/s], M_ref [kg]
F, A, V = 70e3, 2.0, 0.2


def _benchmark_spec(max_ratio: float):
    text = (
        "emaspec: 1\nactuator: {id: A, name: n, motion: linear}\n"
        "limits:\n  actuator: {max_load: 70 kN, max_speed: 0.2 m/s, max_acceleration: 2 m/s^2}\n"
        f"architecture:\n  screw_pitch: {2 * math.pi * LEAD_PER_RAD!r} m\n"
        f"  reducers: [{{name: gear, min_ratio: 1, max_ratio: {max_ratio}}}]\n"
        "  reference_motor: {peak_torque: 13.4 N*m, rotor_inertia: 2.9e-4 kg*m^2, max_speed: 754 rad/s, mass: 3.8 kg}\n"
    )
    loaded = load_spec_text(text)
    assert loaded.ok, loaded.findings
    return loaded.spec


def _continuous_optimum() -> tuple[float, float]:
    """The lightest motor (N, T) by scipy on the same physics, written here from scratch.

    A motor of peak torque T has J = J_ref (T/T_ref)^(5/3.5) and Omega = Omega_ref
    (T/T_ref)^(-1/3.5) (scaling laws, paper ref [16]); at ratio N with k = lead/N it must give
    T >= F k + J(T) A / k and reach V / k. T(N), the least such T, falls with N until the
    speed limit Omega(T(N)) = V N / lead stops it (checked below), so the optimum is that
    root: brentq on N of the speed margin, brentq on T inside it.
    """
    from scipy.optimize import brentq, minimize_scalar

    t_ref, j_ref, w_ref, _ = REF

    def torque(n: float) -> float:
        k = LEAD_PER_RAD / n
        g = lambda t: t - F * k - j_ref * (t / t_ref) ** (5 / 3.5) * A / k  # noqa: E731
        peak = minimize_scalar(lambda t: -g(t), bounds=(1e-6, 1e4), method="bounded", options={"xatol": 1e-12}).x
        return brentq(g, 1e-9, peak, xtol=1e-14, rtol=1e-15)

    def speed_margin(n: float) -> float:
        return w_ref * (torque(n) / t_ref) ** (-1 / 3.5) - V * n / LEAD_PER_RAD

    n = brentq(speed_margin, 1.0, 20.0, xtol=1e-14, rtol=1e-15)
    assert torque(n * (1 - 1e-4)) > torque(n)  # T still falls at the speed limit: the optimum is on it
    return n, torque(n)


def test_continuous_optimum_is_the_benchmarks():
    # the numbers: N = 4.85658, T = 27.992 N*m (to their printed digits)
    n, t = _continuous_optimum()
    assert n == pytest.approx(4.85658, abs=5e-6)
    assert t == pytest.approx(27.992, abs=5e-4)


@pytest.mark.parametrize("max_ratio", [5.0, 100.0])
@pytest.mark.parametrize("points", [20, 400, 3001])
def test_lightest_motor_is_the_continuous_optimum_whatever_the_grid(max_ratio, points, monkeypatch):
    # refined off the grid (golden section, bisection of the margin to 1e-12 in log N): the same
    # optimum to 1e-6 whatever the ratio range or the grid's size; the feasible range ends on it
    import emaspec.analyses.architecture as module

    monkeypatch.setattr(module, "RATIO_POINTS", points)
    n, t = _continuous_optimum()
    (tech,) = analyse_architecture(_benchmark_spec(max_ratio)).technologies
    assert tech.ratio == pytest.approx(n, rel=1e-6)
    assert tech.motor_torque == pytest.approx(t, rel=1e-6)
    assert tech.feasible[0] == 1.0 and tech.feasible[1] == pytest.approx(n, rel=1e-6)
    assert tech.motor_mass == pytest.approx(REF[3] * (t / REF[0]) ** (3 / 3.5), rel=1e-6)


ONE_POINT = """\
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, max_speed: 70 mm/s, max_acceleration: 0.08 m/s^2}
motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-5 kg*m^2, max_speed: 12000 rpm}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12@ETA@}
"""


@pytest.mark.parametrize("eta", [1.0, 0.8])
def test_van_de_straete_range_counts_the_transmission_efficiency(eta):
    # One driving point (F, V, a > 0): the motor gives T = J a c N + F / (c N eta) <= T_peak,
    # c = 2 pi / lead the motor radians per metre at N = 1, and w = V c N <= w_max. The torque
    # condition is a quadratic in N, J a c N^2 - T_peak N + F / (c eta) <= 0, whose roots bound
    # the range (closed form); the speed caps it. Both exact, so the tolerance is rounding.
    text = ONE_POINT.replace("@ETA@", "" if eta == 1.0 else f", efficiency: {eta * 100:g} %")
    spec = load_spec_text(text, "s.yaml").spec
    vds = analyse_architecture(spec).van_de_straete
    f, v, a, j, t_peak, w_max = 28e3, 0.070, 0.08, 1.5e-5, 2.5, 12000 * 2 * math.pi / 60
    c = 2 * math.pi / 0.005
    disc = math.sqrt(t_peak**2 - 4 * j * a * c * f / (c * eta))
    lo, hi = (t_peak - disc) / (2 * j * a * c), (t_peak + disc) / (2 * j * a * c)
    assert vds.ratio_range[0] == pytest.approx(lo, rel=1e-9)
    assert vds.ratio_range[1] == pytest.approx(min(hi, w_max / (v * c)), rel=1e-9)
