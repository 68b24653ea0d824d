"""Requirement identifiers name what a requirement is about, never its value (issue: stable across revisions)."""

from __future__ import annotations

import re
import shutil

from emaspec import load_spec_text
from emaspec.render import build
from tests.conftest import SPECS


def _ids(path, reduce=False) -> list[str]:
    report, doc = build(path, reduce=reduce)
    assert doc is not None, report.findings
    return [r.id for r in doc.requirements()]


def _scaled(text: str, factor: float) -> str:
    """Every value with a unit times ``factor`` (signs and bounds' order kept: all scale alike)."""
    unit = r"(deg/s\^2|deg/s|deg|mm/s\^2|mm/s|mm|s|Hz|dB|%|kN\*m|kN|N\*m|m/s\^2)"
    return re.sub(rf"(-?\d+(?:\.\d+)?) {unit}(?=[,}}\]\s])", lambda m: f"{float(m[1]) * factor:g} {m[2]}", text)


def test_changing_every_value_keeps_every_identifier(tmp_path):
    text = (SPECS / "tvc.yaml").read_text()
    changed = _scaled(text, 1.07).replace("damping: 0.7", "damping: 0.75")
    assert changed.count(" ") == text.count(" ") and changed != text
    (tmp_path / "tvc.yaml").write_text(changed)
    before, after = _ids(SPECS / "tvc.yaml"), _ids(tmp_path / "tvc.yaml")
    assert after == before
    assert "TVC-01-STEP-2-TIME" in before and "TVC-01-BODE-4-PHASE-MIN" in before  # readable, from the path
    assert "TVC-01-LIM-ACT-MAX-SPEED" in before  # the one speed requirement, derived here


def test_limits_life_reformatting_and_reordering_keep_identifiers(tmp_path):
    shutil.copytree(SPECS, tmp_path / "specs")
    spec = tmp_path / "specs" / "aileron.yaml"
    text = spec.read_text()
    text = text.replace("max_load: 28 kN ", "max_load: 29 kN ").replace("stall_load: 32 kN", "stall_load: 33000 N")
    # a longer life, and the mission counted over it (EMA-LIFE-001 holds the two together)
    text = text.replace("life_flights: 20000", "life_flights: 30000").replace("count: 20000", "count: 30000")
    text = text.replace(
        "max_speed: {value: 70 mm/s, id: AIL-01-SPEED}", "max_speed:\n      value: 0.075 m/s\n      id: AIL-01-SPEED"
    )
    # the two steps (they carry ids) swapped, one in block style, with a comment
    small = "    - {id: small-step, from: 0 mm, to: 0.5 mm, response_time: 0.2 s, overshoot: 5 %}\n"
    large = "    - {id: large-step, from: -15 mm, to: 15 mm, response_time: 1.6 s, overshoot: 2 %}\n"
    assert small in text and large in text
    block = (
        "    - id: small-step  # moved\n      from: 0 mm\n      to: 0.5 mm\n"
        "      response_time: 0.21 s\n      overshoot: 5 %\n"
    )
    text = text.replace(small, "").replace(large, large + block)
    spec.write_text(text)
    before, after = _ids(SPECS / "aileron.yaml"), _ids(spec)
    assert sorted(after) == sorted(before)


def test_two_actuators_share_no_identifier():
    assert not set(_ids(SPECS / "tvc.yaml")) & set(_ids(SPECS / "aileron.yaml"))


def test_a_given_id_that_repeats_another_is_a_located_error(tmp_path):
    text = """emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
dynamics:
  steps:
    - {from: 0 mm, to: 1 mm, response_time: 0.1 s}
limits:
  actuator:
    max_speed: {value: 70 mm/s, id: A-STEP-1-TIME}
"""
    from emaspec.runner import CheckOptions, check_file

    path = tmp_path / "dup-id.yaml"
    path.write_text(text)
    findings = [f for f in check_file(path, CheckOptions(use_config=False)).findings if f.code == "EMA-SPEC-017"]
    (f,) = findings
    assert (f.line, f.column) == (8, 37) and "A-STEP-1-TIME" in f.message and "dynamics.steps[0]" in f.message
    assert load_spec_text(text).spec.limits.actuator.id_of("max_speed") == "A-STEP-1-TIME"
