"""Messages in the units the spec was written in, one name an item, one typo one error."""

from __future__ import annotations

import re
import shutil

import pytest

import emaspec
from emaspec.checks import RULES
from emaspec.checks.loading import load_spec_text
from emaspec.runner import CheckOptions, check_file
from emaspec.spec.shown import Shown, number
from tests.conftest import SPECS

HEAD = "emaspec: 1\nactuator: {id: A, name: Aileron, motion: linear}\n"


def _value(spec, path):
    node = spec
    for part in path:
        if isinstance(part, int):
            node = node[part]
        else:
            field = next(n for n, f in type(node).model_fields.items() if (f.alias or n) == part)
            node = getattr(node, field)
    return node


def _amount(text: str) -> float:
    return float(text.split()[0])


@pytest.mark.parametrize("name", ["tvc.yaml", "aileron.yaml"])
def test_every_written_quantity_shows_as_written(name):
    # the inverse of the loader on every value of the shipped specs: the SI value at a
    # path, shown there, is the number and unit the spec wrote (to 4 significant digits)
    loaded = emaspec.load_spec(SPECS / name)
    shown = Shown.of(loaded.spec, loaded.source)
    checked = 0
    for path, text in loaded.source.written.items():
        kind = shown.kind(path)
        parts = text.split(maxsplit=1)
        if kind is None or len(parts) != 2:
            continue
        out = shown.show(path, _value(loaded.spec, path))
        assert out.split(maxsplit=1)[1] == parts[1].strip(), (path, text, out)
        assert _amount(out) == pytest.approx(float(parts[0]), rel=5e-4), (path, text, out)
        checked += 1
    assert checked > 20


def test_bare_numbers_and_derived_figures_take_the_specs_units():
    text = HEAD + (
        "limits:\n  actuator: {travel: [-40 mm, 40 mm], max_load: 20 kN}\ntransmission: {screw_pitch: 5 mm}\n"
    )
    loaded = load_spec_text(text)
    shown = Shown.of(loaded.spec, loaded.source)
    assert shown.show(("limits", "actuator", "max_speed"), 0.07) == "70 mm/s"  # not written: the positions' mm over s
    assert shown.show(None, 0.5, "m/s^2") == shown.show(None, 0.5, "m/s**2") == "500 mm/s^2"
    assert shown.show(None, 0.5, "rad/s") == "0.5 rad/s"  # no angle written: SI
    assert shown.show(None, 31_703.5, "N") == "31.7 kN"
    assert shown.show(("transmission", "screw_pitch"), 0.005) == "5 mm"  # per revolution, as written
    assert shown.show(None, 0.0459879, "-") == "0.04599"
    rotary = load_spec_text(
        "emaspec: 1\nactuator: {id: A, name: n, motion: rotary}\nlimits:\n  hinge: {travel: [-20 deg, 0.3 rad]}\n"
    )
    shown = Shown.of(rotary.spec, rotary.source)
    assert shown.range(("limits", "hinge", "travel"), -0.349066, 0.3) == "[-20 deg, 0.3 rad]"
    assert shown.show(None, 1.0, "rad/s") == "57.3 deg/s"  # the first angle written was in deg


def test_number_has_no_exponent_in_the_usual_range():
    assert [number(x) for x in (28000.0, 123456.0, 0.0012345, 1e-5, -0.0, 1e7)] == [
        "28000",
        "123500",
        "0.001234",
        "1e-05",
        "0",
        "1e+07",
    ]


def _example_findings(tmp_path, code):
    example = RULES[code].failing_example()
    if "profiles/" in example:
        shutil.copytree(SPECS / "profiles", tmp_path / "profiles", dirs_exist_ok=True)
    spec = tmp_path / "example.yaml"
    spec.write_text(example)
    if RULES[code].example_config:  # a rule about the configuration found beside the spec (tests/test_rules.py)
        (tmp_path / ".emaspec.yaml").write_text(RULES[code].example_config)
    options = CheckOptions(**{"use_config": False, "deep": RULES[code].stage == "deep", **RULES[code].example_options})
    return check_file(spec, options).findings


@pytest.mark.parametrize("code", sorted(RULES))
def test_one_name_an_item(tmp_path, code):
    # dynamics.steps[1] everywhere: never "step 2", "band 1", "item 1", nor dynamics.steps.1
    for f in _example_findings(tmp_path, code):
        assert not re.search(r"\b(step|band|item|phase|reducer) \d", f.message), f.message
        assert not re.search(r"[a-z_]\.\d", f.message), f.message


def test_messages_in_the_specs_units(tmp_path):
    codes = ("EMA-SPEC-019", "EMA-KIN-007", "EMA-DYN-005", "EMA-KIN-008", "EMA-DYN-002", "EMA-DYN-006")
    codes += ("EMA-MOT-001", "EMA-THM-002")
    messages = {f.code: f.message for code in codes for f in _example_findings(tmp_path, code) if f.code == code}
    assert "[-40 mm, 40 mm]" in messages["EMA-SPEC-019"] and "50 mm" in messages["EMA-SPEC-019"]
    assert "[-30 deg, 20 deg]" in messages["EMA-KIN-007"] and "[-25 deg, 20 deg]" in messages["EMA-KIN-007"]
    assert "10 mm/s is below the 75 mm/s" in messages["EMA-DYN-005"]
    assert "20 kN is below the 31.7 kN" in messages["EMA-KIN-008"]
    assert "-10 deg over 0 Hz to 2 Hz" in messages["EMA-DYN-002"]
    # EMA-DYN-006 used to print "... times them: 0.6406 and 4.893": every number has its unit now
    assert "efficiency 90 %" in messages["EMA-MOT-001"] and "28 kN" in messages["EMA-MOT-001"]
    assert "70 degC ambient" in messages["EMA-THM-002"] and re.search(r"\(\d+ N for 40 min\)", messages["EMA-THM-002"])
    assert re.search(r"V = [\d.]+ mm/s \(.*\) and A = [\d.]+ mm/s\^2", messages["EMA-DYN-006"])
    assert re.search(r"\([\d.]+ s against 0.15 s\)", messages["EMA-DYN-006"])


def test_a_bound_in_the_unit_it_was_written_in():
    text = HEAD + "kinematics:\n  min_transmission_angle: 100 deg\n  fixed_ratio: {ratio: 2}\n"
    (f,) = load_spec_text(text).findings
    assert f.code == "EMA-SPEC-009" and "must be at most 90 deg" in f.message


@pytest.mark.parametrize(
    ("typo", "key", "where"),
    [
        ("actuator: {id: A, name: n, motoin: linear}", "motoin", '"motoin" in actuator; did you mean "motion"?'),
        (
            "actuator: {id: A, name: n, motion: linear}\n"
            "dynamics:\n  steps: [{from: 0 mm, too: 1 mm, response_time: 1 s}]",
            "too",
            '"too" in dynamics.steps[0]; did you mean "to"?',
        ),
    ],
)
def test_one_typo_one_error(typo, key, where):
    findings = load_spec_text(f"emaspec: 1\n{typo}\n").findings
    assert [f.code for f in findings] == ["EMA-SPEC-005"]
    assert findings[0].message == f"unknown key {where}"


def test_an_unknown_key_unlike_the_missing_one_is_two_errors():
    findings = load_spec_text("emaspec: 1\nactuator: {id: A, name: n, colour: red}\n").findings
    assert sorted(f.code for f in findings) == ["EMA-SPEC-005", "EMA-SPEC-006"]


def test_a_record_beyond_the_limits_in_the_specs_units(tmp_path):
    # EMA-MIS-002 said "0.0100109 m beyond limits.actuator.travel (0.01 m)" for a travel in mm
    shutil.copytree(SPECS / "profiles", tmp_path / "profiles")
    spec = tmp_path / "s.yaml"
    spec.write_text(
        "emaspec: 1\nactuator: {id: A, name: Aileron, motion: linear}\n"
        "limits:\n  actuator: {max_load: 1 kN, travel: [-10 mm, 10 mm], max_speed: 1 mm/s}\n"
        "mission:\n  profiles:\n    - {id: flight, file: profiles/aileron-flight.csv.gz, count: 1, at: actuator,\n"
        "       columns: {time: t, position: beta, load: moment}, units: {position: mm}}\n"
    )
    found = check_file(spec, CheckOptions(use_config=False, deep=True)).findings
    messages = [f.message for f in found if f.code == "EMA-MIS-002"]
    assert len(messages) == 3
    assert re.search(r"row \d+: [\d.]+ mm/s beyond limits\.actuator\.max_speed \(1 mm/s\)", messages[0])
    assert re.search(r"row \d+: [\d.]+ mm beyond limits\.actuator\.travel \(10 mm\)", messages[1])
    assert re.search(r"row \d+: [\d.]+ kN beyond limits\.actuator\.max_load \(1 kN\)", messages[2])
