"""Bounded time and memory, and located errors where internal errors were (issue 13 items 10 and 12).

Each case was a hang, an allocation of gigabytes or a traceback (exit 2 "internal error");
each now ends at once with a located message. No test times anything: where the old code
hung, the assertion is on the answer (a loop that never ended cannot give one).
"""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest

from emaspec.errors import UsageError
from emaspec.physics import dynamics as dyn
from emaspec.profile import synth
from emaspec.profile.readers import write_csv
from tests.conftest import SPECS


def _old_last_extremum(xi: float, band: float = 0.05) -> int:
    """The loop normalised_response_time had: the last extremum outside the band (never ends at M = 1)."""
    m, k = dyn.overshoot(xi), 0
    while m ** (k + 1) > band:
        k += 1
    return k


def test_the_response_time_is_closed_form_in_the_damping():
    # the same values as the loop it replaces wherever that loop ends (it is the same k): a grid
    # over 0.0005..0.9995, compared to 1e-12 (the bisection's own resolution is far finer)
    for xi in np.arange(0.0005, 1.0, 0.0005):
        k = _old_last_extremum(float(xi))
        w = math.sqrt(1 - xi * xi)
        tau = dyn.normalised_response_time(float(xi))
        assert k * math.pi / w - 1e-9 <= tau <= (k + 1) * math.pi / w + 1e-9
    # overshoot(1e-300) rounds to 1.0, where the loop never ended; the envelope exp(-xi tau)
    # reaches the band at tau = ln(20) / xi (the last extremum outside it, to one half period)
    assert dyn.normalised_response_time(1e-300) == pytest.approx(math.log(20) / 1e-300, rel=1e-6)
    assert dyn.normalised_response_time(0.7) == pytest.approx(2.8998, abs=1e-4)  # paper eq 5: 2.9


def test_simulations_past_their_bound_are_located_findings(cli, tmp_path):
    # sample_rate 1e9 Hz asked 15 GB (the step figure's trace) and hours of RK4 steps
    spec = tmp_path / "rate.yaml"
    spec.write_text(
        "emaspec: 1\nactuator: {id: A, name: Aileron, motion: linear}\ndynamics:\n"
        "  harmonic:\n    amplitude: 0.1 mm\n    bands:\n      - {from: 0 Hz, to: 2 Hz, phase: {min: -40 deg}}\n"
        "  steps:\n    - {from: 0 mm, to: 1 mm, response_time: 0.12 s}\n  verification: {sample_rate: 1e9 Hz}\n"
    )
    run = cli("check", "--deep", str(spec))
    assert run.code == 1
    assert ":7:9: [error] EMA-DYN-007 the simulation at 0.1 Hz" in run.out and "at most 2e+07" in run.out
    assert ":9:45: [error] EMA-DYN-007 the step's simulation would take 1.13e+09 samples" in run.out


@pytest.mark.parametrize(
    "args, says",
    [
        (("--rate", "inf"), "--rate"),  # ZeroDivisionError
        (("--rate", "nan"), "rate"),
        (("--scale", "inf"), "--scale"),  # OverflowError
        (("--scale", "1e6"), "--scale"),  # MemoryError
        (("--seed", "-1"), "--seed"),  # ValueError from PCG64
        (("--scale", "1000"), "a flight of 44850000 samples"),
    ],
)
def test_synth_arguments_out_of_range_are_usage_errors(cli, tmp_path, args, says):
    run = cli("synth", str(SPECS / "aileron.yaml"), "-o", str(tmp_path / "f.csv"), *args)
    assert run.code == 2 and says in run.err
    assert "Traceback" not in run.err and not (tmp_path / "f.csv").exists()


def test_synth_library_checks_its_arguments():
    with pytest.raises(UsageError, match="rate must be a number from 1 to 100000"):
        synth.check_arguments(math.nan, 1, 1.0)
    with pytest.raises(UsageError, match="seed must be an integer"):
        synth.check_arguments(10.0, -1, 1.0)
    synth.check_arguments(10.0, 2**64 - 1, 1.0)


@pytest.fixture
def aileron(tmp_path):
    shutil.copytree(SPECS, tmp_path / "specs")
    return tmp_path / "specs" / "aileron.yaml"


def test_a_time_interval_that_would_cut_a_flight_too_fine_is_refused(cli, aileron):
    text = aileron.read_text().replace("  equivalents:\n", "  equivalents:\n    time_interval: 1e-6 s\n", 1)
    aileron.write_text(text)
    run = cli("reduce", str(aileron), "-o", str(aileron.parent / "r.yaml"))
    assert run.code == 2
    assert "mission.equivalents.time_interval 1e-06 s cuts its 4484.9 s into more than 1000000" in run.err


def _flight(folder, load_at_1234):
    n = 2000
    t = np.arange(n) * 0.01
    load = 100 * np.cos(t)
    load[1234] = load_at_1234
    write_csv(folder / "flight.csv", {"time": t, "position": 0.001 * np.sin(t), "load": load})


SPEC = """\
emaspec: 1
actuator: {id: A-1, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-10 mm, 10 mm]}
%s
mission:
  profiles:
    - {id: flight, file: flight.csv, count: 10, at: actuator}
"""


def test_a_load_beyond_any_measurement_is_located_in_the_data(cli, tmp_path):
    # 1e307 N*m overflowed the F^3 and F^2 integrals: "means must be finite", an internal error
    _flight(tmp_path, 1e307)
    (tmp_path / "spec.yaml").write_text(SPEC % "")
    run = cli("check", "--deep", str(tmp_path / "spec.yaml"))
    assert run.code == 1
    assert (
        "flight.csv: column 'load', row 1235: value 1e+307 is beyond the 1e+15" in run.out and "EMA-MIS-001" in run.out
    )
    run = cli("reduce", str(tmp_path / "spec.yaml"), "-o", str(tmp_path / "r.yaml"))
    assert run.code == 2 and "column 'load', row 1235" in run.err


def test_damage_integrals_that_leave_the_float_range_are_located(cli, tmp_path):
    # a finite load within bounds, raised to a stated exponent of 30: (1e14)^30 is beyond 1.8e308
    _flight(tmp_path, 1e14)
    (tmp_path / "spec.yaml").write_text(SPEC % "endurance:\n  fatigue: {j: 30, k: 1}")
    run = cli("reduce", str(tmp_path / "spec.yaml"), "-o", str(tmp_path / "r.yaml"))
    assert run.code == 2
    assert "flight.csv: column 'load', row 1235: the load 1e+14 at the actuator" in run.err
    assert "|F|^30|V|^1" in run.err and not (tmp_path / "r.yaml").exists()
