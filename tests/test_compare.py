"""emaspec compare: a requirements diff by identifier, with the direction of each change."""

from __future__ import annotations

import json
import re
import shutil

from tests.conftest import SPECS


def _spec(tmp_path, name: str, text: str):
    path = tmp_path / name
    path.write_text(text)
    return path


def _changes(cli, a, b, *extra):
    run = cli("compare", str(a), str(b), "--no-reduce", "-f", "json", *extra)
    assert run.code in (0, 1), run.err
    return {c["id"]: c for c in json.loads(run.out)["changes"]}, run


def test_a_shorter_response_time_is_more_severe(cli, tmp_path):
    b = _spec(
        tmp_path, "b.yaml", (SPECS / "tvc.yaml").read_text().replace("response_time: 0.12 s", "response_time: 0.10 s")
    )
    changes, _ = _changes(cli, SPECS / "tvc.yaml", b)
    c = changes["TVC-01-STEP-1-TIME"]
    assert (c["kind"], c["a"], c["b"], c["severity"]) == ("changed", "0.12 s", "0.1 s", "more severe")
    # what derives from it changes too: the acceleration the steps need (eq 10: 4 * 0.5 deg / (0.1 s)^2
    # = 200 deg/s^2, above the harmonic table's 193.4), a requirement, and the model's figure, informative
    acc = changes["TVC-01-LIM-ACT-MAX-ACCELERATION"]
    assert (acc["a"], acc["b"], acc["severity"]) == ("193.4 deg/s²", "200 deg/s²", "more severe")
    assert not changes["model.max_acceleration"]["normative"] and "model.natural_frequency" not in changes
    assert cli("compare", str(SPECS / "tvc.yaml"), str(b), "--no-reduce", "--fail-if-more-severe").code == 1
    same = cli("compare", str(SPECS / "tvc.yaml"), str(SPECS / "tvc.yaml"), "--no-reduce", "--fail-if-more-severe")
    assert same.code == 0 and "0 requirements differ (none)" in same.out


def test_life_limits_and_motor_changes_are_reported_in_the_specs_units(cli, tmp_path):
    shutil.copytree(SPECS, tmp_path / "specs")
    a = tmp_path / "specs" / "aileron.yaml"
    text = a.read_text()
    # a longer life, and the mission counted over it (EMA-LIFE-001 holds the two together)
    text = text.replace("life_flights: 20000", "life_flights: 25000").replace("count: 20000", "count: 25000")
    text = text.replace(
        "max_speed: {value: 70 mm/s, id: AIL-01-SPEED}", "max_speed: {value: 65 mm/s, id: AIL-01-SPEED}"
    )
    text = text.replace("torque_constant: 0.1 N*m/A", "torque_constant: 0.12 N*m/A")
    b = _spec(tmp_path / "specs", "aileron-v2.yaml", text)
    changes, run = _changes(cli, a, b, "--fail-if-more-severe")
    assert (
        changes["AIL-01-LIFE-FLIGHTS"]["a"] == "20\u2009000 flights"
        and changes["AIL-01-LIFE-FLIGHTS"]["b"] == "25\u2009000 flights"
    )
    assert changes["AIL-01-LIFE-FLIGHTS"]["severity"] == "more severe"
    assert (changes["AIL-01-SPEED"]["a"], changes["AIL-01-SPEED"]["b"]) == ("70 mm/s", "65 mm/s")
    assert changes["AIL-01-SPEED"]["severity"] == "less severe"
    motor = changes["motor.torque_constant"]
    assert (motor["a"], motor["b"], motor["normative"], motor["severity"]) == ("0.1 N*m/A", "0.12 N*m/A", False, None)
    # --fail-if-more-severe names what is more severe, and only that
    assert run.code == 1 and "AIL-01-LIFE-FLIGHTS" in run.err and "AIL-01-SPEED" not in run.err


def test_a_linear_and_a_rotary_actuator_are_not_comparable(cli, tmp_path):
    rotary = (SPECS / "tvc.yaml").read_text()
    # the same tables for a linear actuator: positions in mm (phases stay angles)
    linear = rotary.replace("motion: rotary", "motion: linear").replace("amplitude: 0.1 deg", "amplitude: 0.1 mm")
    linear = re.sub(r"(from|to): ([\d.]+) deg", r"\1: \2 mm", linear)
    b = _spec(tmp_path, "linear.yaml", linear)
    changes, _ = _changes(cli, SPECS / "tvc.yaml", b)
    speed = changes["TVC-01-LIM-ACT-MAX-SPEED"]
    assert speed["kind"] == "not comparable" and "rad/s against m/s" in speed["quantity"]
    assert speed["severity"] is None  # never a ratio or a direction across dimensions


def test_markdown_is_a_table_for_a_pull_request(cli, tmp_path):
    b = _spec(tmp_path, "b.yaml", (SPECS / "tvc.yaml").read_text().replace("overshoot: 13 %", "overshoot: 10 %"))
    run = cli("compare", str(SPECS / "tvc.yaml"), str(b), "--no-reduce", "-f", "markdown")
    assert run.code == 0
    assert "| requirement | change | quantity | A | B | severity |" in run.out
    assert re.search(r"\| TVC-01-STEP-1-OVERSHOOT \| changed \| .* \| 13 % \| 10 % \| \*\*more severe\*\* \|", run.out)
