"""Loading specs: SI values from the paper's TVC tables, frames, and no traceback on any input."""

from __future__ import annotations

import math
import random

import pytest

import emaspec
from emaspec.checks.loading import load_spec_text
from tests.conftest import SPECS

DEG = math.pi / 180


def test_tvc_loads_as_the_paper_states_it():
    # paper section 4.1.2, tables 1 and 2; tolerance: float rounding of unit conversion
    loaded = emaspec.load_spec(SPECS / "tvc.yaml")
    assert loaded.findings == ()
    dyn = loaded.spec.dynamics
    assert dyn.damping == 0.7
    assert dyn.harmonic.amplitude == pytest.approx(0.1 * DEG, rel=1e-12)
    last = dyn.harmonic.bands[3]
    assert (last.from_, last.to) == (5.0, 7.0)
    assert last.gain.min == pytest.approx(10 ** (-5 / 20), rel=1e-12)  # -5 dB = 0.5623 (amplitude)
    assert last.gain.min == pytest.approx(0.5623, abs=5e-5)
    assert last.phase.min == pytest.approx(-75 * DEG, rel=1e-12) and last.phase.max is None
    assert [s.response_time for s in dyn.steps] == [0.12, 0.15, 0.38, 0.571]
    assert [s.overshoot for s in dyn.steps] == pytest.approx([0.13, 0.09, 0.06, 0.05], rel=1e-12)
    assert dyn.steps[2].from_ == pytest.approx(1 * DEG) and dyn.steps[2].to == pytest.approx(4.5 * DEG)


def test_aileron_defaults_and_frames():
    spec = emaspec.load_spec(SPECS / "aileron.yaml").spec
    assert spec.limits.actuator.max_speed == pytest.approx(0.070)
    assert spec.limits.hinge.max_speed == pytest.approx(45 * DEG)
    assert spec.motor.max_speed == pytest.approx(12000 * 2 * math.pi / 60)
    assert spec.thermal.time_constant == 900.0 and spec.thermal.rest_share == 0.5
    # paper eq 17: fatigue j = 3, k = 1; wear j = 1, k = 1
    assert (spec.endurance.fatigue.j, spec.endurance.fatigue.k) == (3, 1)
    assert (spec.endurance.wear.j, spec.endurance.wear.k) == (1, 1)
    # 2 kW peak power at 70 mm/s (paper 4.5.2): within the 28.6 kN it implies, 3 %
    assert spec.limits.actuator.max_load * spec.limits.actuator.max_speed == pytest.approx(2000, rel=0.03)


def test_endurance_defaults_are_the_papers():
    text = "emaspec: 1\nactuator: {id: A, name: n, motion: linear}\nendurance: {life_flights: 10}\n"
    spec = load_spec_text(text).spec
    assert (spec.endurance.fatigue.j, spec.endurance.wear.j) == (3, 1)


def test_dynamics_at_the_hinge_are_angles_on_a_linear_actuator():
    base = "emaspec: 1\nactuator: {id: A, name: n, motion: linear}\n"
    ok = base + "dynamics: {at: hinge, steps: [{from: 0 deg, to: 2 deg, response_time: 0.2 s}]}\n"
    assert load_spec_text(ok).ok
    bad = base + "dynamics: {steps: [{from: 0 deg, to: 2 deg, response_time: 0.2 s}]}\n"
    findings = load_spec_text(bad).findings
    assert [f.code for f in findings] == ["EMA-SPEC-004"] * 2  # from and to
    first = findings[0]
    assert first.code == "EMA-SPEC-004" and "dynamics are stated at the actuator" in first.message


def _mutations(text: str, n: int, seed: int):
    rng = random.Random(seed)
    pieces = [":", "{", "}", "[", "]", "-", " ", "\n", "'", '"', "&a", "*a", "!!str", "%", "1e999", "\t", "#", "\x00"]
    for _ in range(n):
        chars = list(text)
        for _ in range(rng.randint(1, 4)):
            i = rng.randrange(len(chars))
            action = rng.random()
            if action < 0.4:
                del chars[i]
            elif action < 0.8:
                chars.insert(i, rng.choice(pieces))
            else:
                chars[i] = rng.choice(pieces)
        yield "".join(chars)


@pytest.mark.parametrize("name", ["tvc.yaml", "aileron.yaml"])
def test_no_mutation_of_a_spec_raises(name):
    # a deterministic fuzz: 400 random edits of each shipped spec; loading must never raise,
    # and a failed load must say where
    text = (SPECS / name).read_text()
    for mutant in _mutations(text, 400, seed=len(name)):
        loaded = load_spec_text(mutant, "m.yaml")
        if not loaded.ok:
            assert loaded.findings and all(f.line >= 1 and f.column >= 1 for f in loaded.findings)


@pytest.mark.parametrize(
    "text, code",
    [
        ("a: " + "[" * 5000 + "]" * 5000, "EMA-SPEC-001"),  # deeper than PyYAML's recursion
        ("emaspec: 1\nactuator: " + "{a: " * 300 + "1" + "}" * 300, "EMA-SPEC-001"),
        ("emaspec: 1\nactuator: {id: A\x00}", "EMA-SPEC-001"),  # control character
        ("x: !!binary 12", "EMA-SPEC-001"),
        ("? [a]\n: 1", "EMA-SPEC-001"),  # a key that is not a name
        ("emaspec: 1\n---\nemaspec: 1\n", "EMA-SPEC-001"),  # two documents
        ("just a string", "EMA-SPEC-002"),
        ("emaspec: 1\nactuator: {id: A, name: N, motion: linear}\n<<: {x: 1}\n", "EMA-SPEC-005"),
    ],
)
def test_hostile_yaml_is_a_located_finding(text, code):
    loaded = load_spec_text(text, "h.yaml")
    assert not loaded.ok and loaded.findings[0].code == code


@pytest.mark.parametrize("text", ["emaspec: 1\nactuator: {id: A\x00}", "a: 1\na: 2\n", "- 1\n- [2\n"])
def test_the_pure_python_loader_locates_the_same(monkeypatch, text):
    # where PyYAML has no libyaml the pure-Python SafeLoader is used: same codes; same places
    # but for a syntax error at the end of the stream, which the two parsers place apart
    import yaml

    from emaspec.spec import yamlsource

    fast = load_spec_text(text).findings
    monkeypatch.setattr(yamlsource, "_LOADER", yaml.SafeLoader)
    slow = load_spec_text(text).findings
    assert [f.code for f in fast] == [f.code for f in slow]
    if "[" not in text:
        assert [(f.line, f.column) for f in fast] == [(f.line, f.column) for f in slow]
