"""The unit parser under fuzzing: any string gives a value or a QuantityError, nothing else.

Issue 19: 24 of 130 000 fuzzed unit strings raised something else (pint's
OffsetUnitCalculusError for "5 mm*degC", an OverflowError for "1 um**-99"), each an internal
error of `emaspec check` on a spec from a pull request. The strings here are built from what
the parser reads (the table's names, prefixes, pint-only names, temperature scales,
operators, exponents, numbers, parentheses, stray characters), derandomized so that every
run tries the same ones; and through the loader a refusal is a located EMA-SPEC finding.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from emaspec import units as u
from emaspec.spec.load import parse_spec_text
from emaspec.spec.starter import starter_text

KINDS = [k for k in vars(u).values() if isinstance(k, u.Kind)]
NAMES = [*sorted(u.TABLE), "kelvins", "meters", "kdegC", "MdegF", "furlong", "degrees", "kK", "mK", "delta_K"]
SCALES = ["degC", "degF", "°C", "°F", "celsius", "delta_degC", "delta_degF", "degree_Celsius", "fahrenheit"]
PREFIXES = ["", *u.PREFIXES]
OPERATORS = ["*", "/", " ", "·", "**", "^", "(", ")", "-", "+", "%", ""]
EXPONENTS = ["2", "-2", "99", "-99", "100", "0.5", "(-3)", "1e3", "0", "-0"]

name = st.one_of(
    st.builds(lambda p, n: p + n, st.sampled_from(PREFIXES), st.sampled_from(NAMES)),
    st.sampled_from(SCALES),
)
atom = st.one_of(
    name,
    st.builds(lambda n, e: f"{n}**{e}", name, st.sampled_from(EXPONENTS)),
    st.builds(lambda n, e: f"({n})^{e}", name, st.sampled_from(EXPONENTS)),
    st.sampled_from(["1", "2", "1.5", ".", "(", ")", "**", "e", "@", "'", "\\", "__import__"]),
)
unit_text = st.lists(st.tuples(atom, st.sampled_from(OPERATORS)), min_size=1, max_size=6).map(
    lambda parts: "".join(a + op for a, op in parts)
)
number = st.one_of(
    st.sampled_from(["0", "1", "-1", "0.5", "1e308", "1e-308", "-1e-320", "1e15", "1e-15", "20", "155", "nan", ""]),
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
)
quantity_text = st.builds(lambda n, sep, unit: f"{n}{sep}{unit}", number, st.sampled_from([" ", "", "  "]), unit_text)

FUZZ = settings(
    max_examples=3000, derandomize=True, deadline=None, database=None, suppress_health_check=list(HealthCheck)
)


@FUZZ
@given(quantity_text, st.sampled_from(KINDS))
def test_a_written_quantity_is_a_value_or_a_quantity_error(text, kind):
    try:
        si = u.to_si(text, kind)
    except u.QuantityError as exc:
        assert str(exc)  # a message for the user, never an empty one
    else:
        assert math.isfinite(si)
        assert si == 0.0 or u.MAGNITUDE[0] <= abs(si) <= u.MAGNITUDE[1]


@FUZZ
@given(quantity_text)
def test_a_gain_is_a_ratio_or_a_quantity_error(text):
    try:
        ratio = u.parse_gain(text)
    except u.QuantityError:
        pass
    else:
        assert math.isfinite(ratio) and ratio > 0


@settings(max_examples=150, derandomize=True, deadline=None, database=None, suppress_health_check=list(HealthCheck))
@given(quantity_text)
def test_through_the_loader_a_bad_unit_is_a_located_spec_finding(text):
    # a thermal resistance and a temperature: the fields the temperature scales meet first
    spec = starter_text("Fuzz") + (
        "thermal:\n  model: one_body\n  time_constant: 15 min\n"
        f"  resistance: {_yaml(text)}\n  ambient_temperature: {_yaml(text)}\n"
    )
    parsed = parse_spec_text(spec, "fuzz.yaml")
    resistance = spec.count("\n", 0, spec.index("  resistance:")) + 1  # 1-based, whatever the starter's length
    for problem in parsed.problems:
        assert problem.code.startswith("EMA-SPEC-00"), (problem.code, problem.message)
        assert problem.mark.line in (resistance, resistance + 1), problem.mark  # the line of the value itself
        assert problem.message


def _yaml(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


@pytest.mark.parametrize(
    "text, kind, si",
    [
        # issue 19: the datasheet spelling of a thermal resistance is a difference: 1 degC = 1 K
        ("0.5 degC/W", u.THERMAL_RESISTANCE, 0.5),
        ("0.5 delta_degC/W", u.THERMAL_RESISTANCE, 0.5),
        ("0.5 °C/W", u.THERMAL_RESISTANCE, 0.5),
        ("0.9 degF/W", u.THERMAL_RESISTANCE, 0.5),  # 1 degF = 5/9 K
        ("900 J/degC", u.THERMAL_CAPACITY, 900.0),
        ("900 J/delta_degF", u.THERMAL_CAPACITY, 900.0 * 9 / 5),
        # alone, a scale is a temperature, its offset applied (SI brochure: T/K = t/degC + 273.15)
        ("155 degC", u.TEMPERATURE, 428.15),
        ("155 °C", u.TEMPERATURE, 428.15),
        ("32 degF", u.TEMPERATURE, 273.15),
        ("212 degF", u.TEMPERATURE, 373.15),
    ],
)
def test_temperature_scales_alone_and_inside_an_expression(text, kind, si):
    assert u.to_si(text, kind) == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize(
    "text, kind, says",
    [
        ("5 mm*degC", u.LENGTH, "must be a length"),  # was pint's OffsetUnitCalculusError
        ("20 % degC", u.TEMPERATURE, "inside an expression is a temperature difference"),
        ("20 degC*%", u.TEMPERATURE, "inside an expression is a temperature difference"),
        ("20 (degC)", u.TEMPERATURE, "inside an expression is a temperature difference"),
        ("20 degC/W*W", u.TEMPERATURE, "inside an expression is a temperature difference"),
        ("20 1*°F", u.TEMPERATURE, "inside an expression is a temperature difference"),
        ("1 µm**-99", u.LENGTH, "beyond the float range"),  # was an OverflowError at units.py:343
        ("0 delta_degC/picoA**99", u.DIMENSIONLESS, "beyond the float range"),  # was a ZeroDivisionError
        ("1 um**-99", u.THERMAL_RESISTANCE, "beyond the float range"),
        ("1 (mm/m)^99 * (mm/m)^99", u.DIMENSIONLESS, "beyond the float range"),  # 1e-594: not silently 0
        ("1 kdegC", u.TEMPERATURE, "unknown unit"),
        ("1 kdegC/W", u.THERMAL_RESISTANCE, "unknown unit"),
        ("1 degC", u.THERMAL_RESISTANCE, "must be a thermal resistance"),
    ],
)
def test_the_fuzzed_failures_are_quantity_errors(text, kind, says):
    with pytest.raises(u.QuantityError, match=says.replace("(", r"\(")):
        u.to_si(text, kind)


def test_a_degc_thermal_resistance_loads_as_kelvin_per_watt():
    spec = starter_text("Thermal") + (
        "thermal:\n  model: one_body\n  time_constant: 15 min\n"
        "  resistance: 0.5 degC/W\n  ambient_temperature: 70 degC\n"
    )
    parsed = parse_spec_text(spec, "t.yaml")
    assert parsed.ok, [p.message for p in parsed.problems]
    assert parsed.spec.thermal.resistance == pytest.approx(0.5)
    assert parsed.spec.thermal.ambient_temperature == pytest.approx(343.15)
