"""Quantity parsing: units to SI floats. References are unit definitions (SI brochure, 9th ed.)."""

from __future__ import annotations

import math

import pytest

from emaspec import units as u

# exact by definition: tolerance is float rounding only
TIGHT = dict(rel=1e-12)


@pytest.mark.parametrize(
    "text, kind, si",
    [
        ("70 mm/s", u.SPEED, 0.07),
        ("-75 deg", u.ANGLE, -75 * math.pi / 180),
        ("0.12 s", u.TIME, 0.12),
        ("13 %", u.FRACTION, 0.13),
        ("15 min", u.TIME, 900.0),
        ("2 h", u.TIME, 7200.0),
        ("25 kN", u.FORCE, 25e3),
        ("3 kN*m", u.TORQUE, 3e3),
        ("200 deg/s^2", u.ANGULAR_ACCELERATION, 200 * math.pi / 180),
        ("1.2e-4 kg*m^2", u.INERTIA, 1.2e-4),
        ("0.4 Hz", u.FREQUENCY, 0.4),
        ("150 MPa", u.PRESSURE, 150e6),
        ("300 mm^2", u.AREA, 300e-6),
        ("2 kW", u.POWER, 2000.0),
        ("270 V", u.VOLTAGE, 270.0),
        ("0.8 K/W", u.THERMAL_RESISTANCE, 0.8),
        (42, u.FORCE, 42.0),  # a bare number is SI
        (0.7, u.DIMENSIONLESS, 0.7),
    ],
)
def test_to_si(text, kind, si):
    assert u.to_si(text, kind) == pytest.approx(si, **TIGHT)


def test_angle_is_a_dimension_so_rotary_speeds_and_frequencies_do_not_mix():
    # 1 rev = 2 pi rad; 1 Hz = 1 cycle/s. pint's default set (radian dimensionless) gives
    # 10 rpm -> 1.047 Hz and 1 Hz -> 1 rad/s; both are wrong by 2 pi.
    assert u.to_si("10 rpm", u.ANGULAR_SPEED) == pytest.approx(10 * 2 * math.pi / 60, **TIGHT)
    assert u.to_si("10 rpm", u.FREQUENCY) == pytest.approx(10 / 60, **TIGHT)
    assert u.to_si("55 rad/s", u.FREQUENCY) == pytest.approx(55 / (2 * math.pi), **TIGHT)
    assert u.to_si("1 Hz", u.ANGULAR_SPEED) == pytest.approx(2 * math.pi, **TIGHT)


def test_implied_angles():
    # a torque constant in V*s/rad equals one in N*m/A (SI: 1 V*s = 1 N*m/A * 1 rad)
    assert u.to_si("0.5 V*s/rad", u.TORQUE_CONSTANT) == pytest.approx(0.5, **TIGHT)
    # a screw lead written as a length is per revolution
    assert u.to_si("5 mm", u.SCREW_LEAD) == pytest.approx(0.005, **TIGHT)
    assert u.to_si("-0.6 N*m/Pa/rad", u.HINGE_COEFFICIENT) == pytest.approx(-0.6, **TIGHT)


def test_db_is_an_amplitude_ratio():
    # Bode gain: G_dB = 20 log10(ratio); -5 dB = 10**(-5/20) = 0.56234 (pint's power dB: 0.316)
    assert u.parse_gain("-5 dB") == pytest.approx(0.5623413, rel=1e-7)
    assert u.parse_gain("0.7 dB") == pytest.approx(1.0839269, rel=1e-7)
    assert u.parse_gain("0 dB") == 1.0
    assert u.parse_gain(1.08) == 1.08


@pytest.mark.parametrize("bad", ["-1", -1, 0, "1 dB/s", "x dB", True, None, [1]])
def test_bad_gains(bad):
    with pytest.raises(u.QuantityError):
        u.parse_gain(bad)


@pytest.mark.parametrize(
    "text, kind, says",
    [
        ("0.12 m", u.TIME, "must be a duration"),
        ("fast", u.SPEED, "not a quantity"),
        ("70", u.SPEED, "without a unit"),
        ("1 furlong", u.LENGTH, "unknown unit"),
        ("1 dB", u.TIME, "only for Bode gains"),
        ("nan s", u.TIME, "finite"),
        ("inf", u.TIME, "finite"),
        (float("nan"), u.TIME, "finite"),
        ("1 rad/s", u.SPEED, "must be a speed"),
        ("1 s", u.FREQUENCY, "must be a frequency"),
        (True, u.TIME, "must be a duration"),
        ("1 m**(9**9**9)", u.LENGTH, "not a unit expression"),  # never evaluated: no hang
        ("1 m**2**99", u.LENGTH, "not a unit expression"),
        ("1 __import__('os')", u.LENGTH, "not a unit expression"),
    ],
)
def test_rejections_say_what_was_expected(text, kind, says):
    with pytest.raises(u.QuantityError, match=says.replace("(", r"\(")):
        u.to_si(text, kind)


def _parse_in_subprocess(text: str, kind: str, timeout: float) -> str:
    """to_si in a child process: a parser that backtracks hangs there and fails the test, not the suite."""
    import subprocess
    import sys

    code = (
        "import sys; from emaspec import units as u\n"
        "try:\n    print(u.to_si(sys.argv[1], getattr(u, sys.argv[2])))\n"
        "except u.QuantityError as e:\n    print('QuantityError:', e)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code, text, kind], capture_output=True, text=True, timeout=timeout, check=True
    )
    return done.stdout


def test_a_unit_that_made_the_old_regex_backtrack_is_refused_at_once():
    # issue 13 item 10: 26 letters took 7.7 s and each 2 more letters x4, so 40 letters would
    # take about 35 hours; a linear parser answers in milliseconds. The 60 s bound is a hang
    # guard (process start and pint's registry included), not a speed target.
    out = _parse_in_subprocess("1 " + "s" * 40 + "-", "TIME", timeout=60)
    assert out.startswith("QuantityError:")


@pytest.mark.parametrize(
    "text, says",
    [
        ("1 " + "m*" * 999 + "m", "at most 200"),  # was RecursionError inside pint's parser
        ("1 " + "m*" * 40 + "m", "more than 32 factors"),
        ("1 (m", "not a unit expression"),  # was tokenize.TokenError
        ("1 m)", "not a unit expression"),
        ("1 " + "(" * 9 + "m" + ")" * 9, "nested deeper than 8"),
        ("1 m**100", "exponent beyond 99"),
        ("1 m*", "not a unit expression"),  # was AssertionError inside pint
        ("1 2 m", "a number inside the unit"),
        ("1 m " + "s" * 120, "at most 100"),
    ],
)
def test_unit_expressions_are_bounded_and_every_refusal_is_a_quantity_error(text, says):
    with pytest.raises(u.QuantityError, match=says):
        u.to_si(text, u.LENGTH)


@pytest.mark.parametrize(
    "text, kind, si",
    [
        # the grammar reads as pint and Python do: left to right, juxtaposition multiplies
        ("1 W/m K", u.Kind("a W*K/m", "W*K/m", "1 W*K/m"), 1.0),
        ("2 N m", u.TORQUE, 2.0),
        ("3 N·m", u.TORQUE, 3.0),
        ("4 m/s/s", u.ACCELERATION, 4.0),
        ("5 1/min", u.Kind("a rate", "1/s", "1/s"), 5.0 / 60.0),
        ("6 m^(-2)*m^4", u.AREA, 6.0),
        ("7 (mm/s)/s", u.ACCELERATION, 7e-3),
        ("8 %", u.FRACTION, 0.08),
    ],
)
def test_unit_grammar(text, kind, si):
    assert u.to_si(text, kind) == pytest.approx(si, **TIGHT)


def test_values_beyond_the_float_range_are_not_finite():
    # 1e308 km is 1e311 m: beyond the float range after conversion (was inf, and passed)
    with pytest.raises(u.QuantityError, match="finite"):
        u.to_si("1e308 km", u.LENGTH)
    # a YAML integer of 400 digits: float() raised OverflowError (an internal error)
    with pytest.raises(u.QuantityError, match="finite"):
        u.to_si(10**400, u.LENGTH)
    with pytest.raises(u.QuantityError, match="finite"):
        u.parse_gain(10**400)
    with pytest.raises(u.QuantityError, match="finite"):
        u.to_si("1e400 m", u.LENGTH)
