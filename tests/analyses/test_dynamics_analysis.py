"""Dynamic drivers from specs: the paper's TVC case (section 4.1.2), conflicts, derived damping."""

from __future__ import annotations

import math

import pytest

import emaspec
from emaspec.analyses.dynamics import analyse_dynamics
from emaspec.physics import dynamics as d
from emaspec.runner import CheckOptions, check_file
from tests.conftest import SPECS

DEG = math.pi / 180


@pytest.fixture(scope="module")
def tvc():
    spec = emaspec.load_spec(SPECS / "tvc.yaml").spec
    return spec, analyse_dynamics(spec)


def _candidate(driver, source):
    return next(c.value for c in driver.candidates if c.source == source)


def test_tvc_natural_frequency(tvc):
    # paper 4.1.2: "omega_n ~ 55 rad/s must be chosen" from the phase lag at 7 Hz; the exact
    # least value is 53.0 rad/s (the paper rounds up); 24 rad/s from the 0.12 s step
    _, r = tvc
    wn = r.natural_frequency
    assert wn.value == pytest.approx(53.0, abs=0.1)
    assert wn.governed_by == "dynamics.harmonic.bands[3].phase.min"
    assert _candidate(wn, "dynamics.steps[0].response_time") == pytest.approx(24.2, abs=0.05)


def test_tvc_speed_and_acceleration(tvc):
    # paper 4.1.2, eq 10-11: 13.4 deg/s (13.33 exact) and 178 deg/s^2 from the 0 -> 1 deg step;
    # eq 9: 193 deg/s^2 from 0.1 deg at 7 Hz, the larger; tolerance: rounding of the paper
    _, r = tvc
    assert r.max_speed.value / DEG == pytest.approx(13.33, abs=0.05)
    assert r.max_speed.governed_by == "dynamics.steps[1]"
    assert r.max_acceleration.value / DEG == pytest.approx(193.4, abs=0.2)
    assert r.max_acceleration.governed_by.startswith("dynamics.harmonic")
    assert _candidate(r.max_acceleration, "dynamics.steps[1]") / DEG == pytest.approx(177.8, abs=0.05)
    # eq 8: 4.4 deg/s from the harmonic table, below the step's
    assert _candidate(r.max_speed, "dynamics.harmonic.bands[3].to") / DEG == pytest.approx(4.4, abs=0.01)


def test_tvc_damping_is_the_specs_and_feasible(tvc):
    _, r = tvc
    assert r.damping.value == 0.7 and r.damping.governed_by == "dynamics.damping"
    assert r.feasible and not r.conflict and not r.damping_breaks


def test_tvc_model_meets_the_table_at_its_bounds(tvc):
    # at (53.0 rad/s, 0.7) the model sits exactly on the 7 Hz phase bound
    _, r = tvc
    w = 2 * math.pi * 7
    assert d.phase(w, r.natural_frequency.value, 0.7) == pytest.approx(-75 * DEG, abs=1e-9)


def _findings(tmp_path, text, deep=False):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    return check_file(path, CheckOptions(use_config=False, deep=deep)).findings


HEAD = "emaspec: 1\nactuator: {id: A, name: n, motion: linear}\n"


def test_damping_breaking_an_overshoot_names_both_places(tmp_path):
    text = HEAD + (
        "dynamics:\n  damping: 0.7\n  steps:\n    - {from: 0 mm, to: 1 mm, response_time: 0.2 s, overshoot: 3 %}\n"
    )
    (f,) = _findings(tmp_path, text)
    assert f.code == "EMA-DYN-001" and (f.line, f.column) == (4, 12)  # the damping value
    assert "4.599 % overshoot" in f.message and "s.yaml:6:63" in f.message  # the overshoot value


def test_overshoot_against_a_resonance_gain_conflict_names_both(tmp_path):
    # |G| >= 1 dB over 1-2 Hz needs a resonance peak (xi < 0.6); 5 % overshoot needs xi >= 0.69
    text = HEAD + (
        "dynamics:\n"
        "  harmonic:\n"
        "    amplitude: 1 mm\n"
        "    bands:\n"
        "      - {from: 1 Hz, to: 2 Hz, gain: {min: 1 dB}}\n"
        "  steps:\n"
        "    - {from: 0 mm, to: 1 mm, response_time: 0.5 s, overshoot: 5 %}\n"
    )
    (f,) = _findings(tmp_path, text)
    assert f.code == "EMA-DYN-002"
    assert "dynamics.harmonic.bands[0].gain.min" in f.message and "s.yaml:7:44" in f.message
    assert "dynamics.steps[0].overshoot" in f.message and "s.yaml:9:63" in f.message


def test_derived_damping_is_moved_by_the_overshoot_limit():
    spec = emaspec.load_spec(SPECS / "aileron.yaml").spec
    r = analyse_dynamics(spec)
    assert r.damping.value == pytest.approx(d.damping_for_overshoot(0.02), abs=1e-12)
    assert r.damping.governed_by == "dynamics.steps[1].overshoot"


def test_derived_damping_is_0_7_when_feasible(tmp_path):
    text = HEAD + "dynamics:\n  steps:\n    - {from: 0 mm, to: 1 mm, response_time: 0.2 s, overshoot: 5 %}\n"
    path = tmp_path / "s.yaml"
    path.write_text(text)
    r = analyse_dynamics(emaspec.load_spec(path).spec)
    assert r.damping.value == 0.7 and r.damping.governed_by == "assumption"
    # wn = 2.8998 / 0.2 (eq 5, exact)
    assert r.natural_frequency.value == pytest.approx(d.normalised_response_time(0.7) / 0.2, rel=1e-12)


def test_phase_lead_is_unreachable(tmp_path):
    text = HEAD + (
        "dynamics:\n  harmonic:\n    amplitude: 1 mm\n    bands:\n      - {from: 0 Hz, to: 2 Hz, phase: {min: 5 deg}}\n"
    )
    (f,) = _findings(tmp_path, text)
    assert f.code == "EMA-DYN-002" and "bands[0].phase.min" in f.message


def test_deep_is_quiet_on_the_fast_path_and_reports_k(tmp_path):
    fast = check_file(SPECS / "tvc.yaml", CheckOptions(use_config=False)).findings
    deep = check_file(SPECS / "tvc.yaml", CheckOptions(use_config=False, deep=True)).findings
    assert fast == () and [f.code for f in deep] == ["EMA-DYN-006"]
