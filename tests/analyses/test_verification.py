"""The verified model limits: the saturated model's pass region over (V, A) and its least pair.

References: the pure-Python RK4 of emaspec.physics.saturated (itself checked against
scipy's solve_ivp in tests/physics/test_saturated.py), run here independently of the
compiled kernels and of their early stop; the issue's own numbers for the single-factor
answer (k = 11.13 on TVC: 148 deg/s, 2153 deg/s^2; 61.5 on the aileron: 1846 mm/s) and
for the non-monotone region (13.33 deg/s and 17.3 deg/s at 250 deg/s^2 on the 0 -> 1 deg step).
"""

from __future__ import annotations

import math

import pytest

import emaspec
from emaspec.analyses import pass_region as pr
from emaspec.analyses import simulated
from emaspec.analyses.dynamics import analyse_dynamics
from emaspec.analyses.verification import filter_limits, mission_filter_limits, verify_dynamics
from emaspec.physics import dynamics as d
from emaspec.physics import saturated as sat
from emaspec.runner import CheckOptions, check_file
from tests.conftest import SPECS

DEG = math.pi / 180


def _load(path):
    spec = emaspec.load_spec(path).spec
    result = analyse_dynamics(spec)
    return spec, result, verify_dynamics(spec, result)


@pytest.fixture(scope="module")
def tvc():
    return _load(SPECS / "tvc.yaml")


@pytest.fixture(scope="module")
def aileron():
    return _load(SPECS / "aileron.yaml")


def _python_step(result, speed, acceleration, step, dt):
    """Response time and overshoot by the pure-Python RK4 over a fixed 3 s (no early stop)."""
    loop = sat.Loop(result.natural_frequency.value, result.damping.value, speed, acceleration)
    xs = sat.simulate_step(loop, step.from_, step.to, max(3.0, 3 * step.response_time), dt)
    return sat.step_metrics(xs, step.from_, step.to, dt)


def _every_requirement_met_in_python(spec, result, speed, acceleration) -> list[str]:
    """The requirements the pure-Python model misses at (V, A); [] when it meets every one."""
    dt = 1.0 / spec.dynamics.verification.sample_rate
    missed = []
    for i, step in enumerate(spec.dynamics.steps):
        m = _python_step(result, speed, acceleration, step, dt)
        if m.response_time > step.response_time + dt:
            missed.append(f"steps[{i}].response_time")
        if step.overshoot is not None and m.overshoot > step.overshoot + simulated.OVERSHOOT_ATOL:
            missed.append(f"steps[{i}].overshoot")
    h = spec.dynamics.harmonic
    wn, xi = result.natural_frequency.value, result.damping.value
    loop = sat.Loop(wn, xi, speed, acceleration)
    for p in result.harmonic_points:
        band = h.bands[p.band]
        x0, v0, v_peak, a_peak = sat.linear_steady_state(h.amplitude, p.omega, wn, xi)
        if v_peak <= speed and a_peak <= acceleration:
            # provably linear (sat.linear_steady_state): the closed form is the model's own answer
            gain, phase, rtol, atol = d.gain(p.omega, wn, xi), d.phase(p.omega, wn, xi), 1e-9, 1e-9
        else:
            periods = max(3, math.ceil(10.0 / (xi * wn) / (2 * math.pi / p.omega))) + 2
            xs = sat.simulate_sine(loop, h.amplitude, p.omega, periods, dt, x0, v0)
            gain, phase = sat.first_harmonic(xs, h.amplitude, p.omega, dt, 2)
            rtol, atol = simulated.GAIN_RTOL, simulated.PHASE_ATOL
        if band.gain and band.gain.min is not None and gain < band.gain.min * (1 - rtol):
            missed.append(f"bands[{p.band}].gain.min at {p.omega:.4g}")
        if band.gain and band.gain.max is not None and gain > band.gain.max * (1 + rtol):
            missed.append(f"bands[{p.band}].gain.max at {p.omega:.4g}")
        if band.phase and band.phase.min is not None and phase < band.phase.min - atol:
            missed.append(f"bands[{p.band}].phase.min at {p.omega:.4g}")
    return missed


def test_region_is_not_monotone_along_a_common_factor(tvc):
    # the observation, by the pure-Python model: (13.33 deg/s, 250 deg/s^2) meets the
    # 0 -> 1 deg step (0.15 s, 9 %), (17.3 deg/s, 250 deg/s^2) overshoots it by 13.7 %
    spec, result, _ = tvc
    step, dt = spec.dynamics.steps[1], 1e-4
    slow = _python_step(result, 13.33 * DEG, 250 * DEG, step, dt)
    fast = _python_step(result, 17.3 * DEG, 250 * DEG, step, dt)
    assert slow.response_time <= 0.15 + dt and slow.overshoot <= 0.09
    assert fast.overshoot == pytest.approx(0.137, abs=0.001) and fast.overshoot > 0.09


def test_tvc_pair_is_far_below_the_single_factor(tvc):
    # the single factor of the former bisection, k = 11.13: 148 deg/s and 2153 deg/s^2 (issue 10)
    _, _, v = tvc
    p = v.limits
    assert p is not None and not v.passed
    assert p.speed / DEG < 148 / 10 and p.acceleration / DEG < 2153 / 10
    assert p.factor == pytest.approx(max(p.speed_factor, p.acceleration_factor))
    assert all(c.passed for c in p.checks) and len(p.checks) == len(v.checks)


def test_tvc_pair_meets_every_requirement_by_an_independent_simulation(tvc):
    spec, result, v = tvc
    assert _every_requirement_met_in_python(spec, result, v.limits.speed, v.limits.acceleration) == []


def test_each_side_of_the_pair_is_bounded_by_the_named_requirement(tvc, aileron):
    # lowering one limit alone by 1 % (four times the search's 1/256-octave tolerance) misses
    # the requirement the pair names for that side
    for spec, result, v in (tvc, aileron):
        p = v.limits
        sim = simulated.Simulator(spec, result)
        for speed, accel, named in (
            (0.99 * p.speed, p.acceleration, p.speed_bounded_by),
            (p.speed, 0.99 * p.acceleration, p.acceleration_bounded_by),
        ):
            missed = {c.path for c in sim.checks(speed, accel) if not c.passed}
            assert named in missed


def test_the_criterion_is_least_on_the_grid(tvc):
    # no simulated node with every requirement met has a smaller max(V/V_p, A/A_p) than the pair
    # by more than one grid step (1/8 octave: the pair is refined from the best node)
    _, _, v = tvc
    r = v.region
    met = r.together & r.evaluated
    j, i = met.nonzero()
    best = min(max(r.speed_factors[b], r.acceleration_factors[a]) for a, b in zip(j, i, strict=True))
    assert v.limits.factor <= best * (1 + 1e-12)
    assert v.limits.factor >= best * 2 ** (-1 / 8) * (1 - 1e-12)


def test_aileron_pair_is_far_below_the_single_factor(aileron):
    # the former bisection: k = 61.5, 1846 mm/s (issue 10)
    spec, result, v = aileron
    assert v.limits.speed < 1.846 / 20 and v.limits.acceleration < 61.5 * 0.05 / 10
    assert _every_requirement_met_in_python(spec, result, v.limits.speed, v.limits.acceleration) == []


def test_floors_are_necessary(tvc):
    # floors() are bounds any limited motion obeys: just under the step's speed floor, even
    # with an acceleration limit 1000 times the paper's, the step cannot be made in time
    spec, result, _ = tvc
    v_floor, _ = pr.floors(spec)
    sim = simulated.Simulator(spec, result)
    missed = {c.path for c in sim.checks(0.999 * v_floor, 1000 * result.max_acceleration.value) if not c.passed}
    assert "dynamics.steps[3].response_time" in missed


LINEAR_ONLY = """emaspec: 1
actuator: {id: A, name: n, motion: linear}
dynamics:
  damping: 0.7
  steps:
    - {from: 0 mm, to: 30 mm, response_time: 1.0 s, overshoot: 4.7 %}
"""


def test_no_pair_where_only_the_linear_loop_meets_a_step(tmp_path):
    # wn comes from this step's own response time at xi = 0.7 (eq 5 exact): only the unsaturated
    # loop makes it in 1.0 s, so no pair of limits meets it; the loop stays linear at
    # V >= wn x0 / (2 xi) and A >= wn^2 x0 (paper eq 6)
    path = tmp_path / "s.yaml"
    path.write_text(LINEAR_ONLY)
    spec, result, v = _load(path)
    assert v.limits is None
    (lin,) = v.linear_only
    wn = result.natural_frequency.value
    assert lin.path == "dynamics.steps[0].response_time"
    assert lin.speed == pytest.approx(wn * 0.03 / 1.4, rel=1e-12)
    assert lin.acceleration == pytest.approx(wn * wn * 0.03, rel=1e-12)
    (f,) = check_file(path, CheckOptions(use_config=False, deep=True)).findings
    assert f.code == "EMA-DYN-006" and f.level == "warning" and (f.line, f.column) == (6, 46)
    assert "no pair of speed and acceleration limits meets dynamics.steps[0].response_time" in f.message
    limits = filter_limits(spec, result, v)
    assert limits.source == "linear" and math.isinf(limits.speed)


def test_filter_limits_never_use_limits_that_miss(aileron, tmp_path):
    # the aileron's stated 70 mm/s and 0.08 m/s^2 make the large step ring: the filter takes the pair
    # the document states, the stated speed with the acceleration raised until every requirement is met
    # strictly (615.3 mm/s^2); a spec whose stated limits meet everything keeps its own
    spec, result, v = aileron
    assert not all(c.passed for c in v.stated_checks)
    limits = filter_limits(spec, result, v)
    assert limits.source == "normative" and (limits.speed, limits.acceleration) == pytest.approx((0.07, 0.6153))
    assert limits.speed > v.limits.speed and limits.acceleration > v.limits.acceleration
    assert all(c.strict for c in simulated.Simulator(spec, result).checks(limits.speed, limits.acceleration))
    assert "miss dynamics.steps[1]" in limits.note
    path = tmp_path / "s.yaml"
    path.write_text(
        "emaspec: 1\nactuator: {id: A, name: n, motion: linear}\n"
        "limits:\n  actuator: {max_speed: 100 mm/s, max_acceleration: 10 m/s^2}\n"
        "dynamics:\n  steps:\n    - {from: 0 mm, to: 1 mm, response_time: 0.2 s, overshoot: 5 %}\n"
    )
    spec, result, v = _load(path)
    assert all(c.passed for c in v.stated_checks)
    limits = filter_limits(spec, result, v)
    assert (limits.source, limits.speed, limits.acceleration) == ("stated", 0.1, 10.0)
    # reduce's short cut (no region mapped when the stated limits pass) gives the same limits
    assert mission_filter_limits(spec, result) == limits
    assert mission_filter_limits(*aileron[:2]) == filter_limits(*aileron)
    assert filter_limits(spec, result, None).note.endswith("not verified in the time domain")


def test_the_least_pair_meets_the_last_step_only_within_a_sample(tvc):
    # issue 20: at TVC's least pair the 0 -> 5.5 deg step takes 0.5710866 s against 0.571 s, met only
    # through the one-sample tolerance (dt = 1e-4 s): passed, not strict, its margin negative
    _, _, v = tvc
    c = next(c for c in v.limits.checks if c.path == "dynamics.steps[3].response_time")
    assert c.simulated == pytest.approx(0.5710866, abs=1e-7) and c.passed and not c.strict
    assert c.margin == pytest.approx(0.571 - c.simulated, abs=1e-15) and c.margin < 0


def test_the_normative_pair_is_raised_until_strict(tvc):
    # from the least pair: the acceleration alone raised (to 1/1024 octave), every requirement then met
    # strictly, by the full simulation; a pair already met strictly is kept as it is
    from emaspec.analyses.verification import normative_pair

    spec, result, v = tvc
    n = normative_pair(spec, result, v.limits.speed, v.limits.acceleration)
    assert n.raised == "acceleration" and n.speed == v.limits.speed
    assert v.limits.acceleration < n.acceleration < v.limits.acceleration * 2 ** (8 / 1024)
    assert all(c.strict for c in n.checks) and n.missed == "dynamics.steps[3].response_time"
    again = normative_pair(spec, result, n.speed, n.acceleration)
    assert (again.speed, again.acceleration, again.raised) == (n.speed, n.acceleration, "")
