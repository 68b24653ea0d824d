"""Quantities written in specs ("70 mm/s", "-75 deg", "13 %", "0.7 dB") to SI floats.

Units live only at the edges: a spec value is parsed here once and stored as an SI float.
The pint registry is built once per process from the trimmed definition set in
``units.txt`` (see the comments there for why angle is a base dimension).

Parsing is strict and never evaluates spec text: the number is read by a regular
expression, and only the unit part, itself checked against a small grammar (names,
``*``, ``/``, ``^`` or ``**`` with small integer exponents, parentheses), reaches pint.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path

_NUMBER = r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?"
_QUANTITY_RE = re.compile(rf"^\s*({_NUMBER})\s*(.*?)\s*$")
_UNIT_NAME = r"[A-Za-zµμΩ°π%_][A-Za-z0-9µμΩ°_]*"
_UNIT_RE = re.compile(rf"^(?:\s*(?:{_UNIT_NAME}|\(|\)|\*\*|\*|/|\^|·|-?\d{{1,2}}(?:\.\d+)?)\s*)+$")
# an exponent is one plain number: no "m**(2**99)", no "m**2**99"
_NESTED_POWER_RE = re.compile(r"\*\*\s*\(|\*\*\s*-?[\d.]+\s*\*\*")
_DB_RE = re.compile(rf"^\s*({_NUMBER})\s*dB\s*$")


class QuantityError(ValueError):
    """A spec value that is not a quantity of the expected kind."""


@cache
def registry():
    """The process-wide pint registry, built once from ``units.txt``."""
    import pint  # deferred: only specs with unit strings pay for it

    ureg = pint.UnitRegistry(
        str(Path(__file__).with_name("units.txt")),
        autoconvert_offset_to_baseunit=False,
        cache_folder=None,
    )
    return ureg


@dataclass(frozen=True)
class Kind:
    """A physical kind of value: its SI unit and how it is described to the user.

    ``fill`` names the angle unit that may be implied when the written value lacks
    (or carries one extra) angle dimension: a torque written "N*m/rad" or a screw lead
    written "5 mm" (per revolution). Where ``fill`` is None the angle exponent must match.
    """

    name: str  # "a speed"
    si: str  # pint expression of the SI unit the float is stored in
    example: str  # "70 mm/s"
    fill: str | None = None

    @property
    def unit_label(self) -> str:
        return self.si.replace("**", "^").replace(" ", "")


def _dims(expr: str):
    return registry().parse_units(expr).dimensionality


def _angle_exponent(dims) -> float:
    return float(dims.get("[angle]", 0))


@cache
def _si_dims(si: str):
    return _dims(si)


def split_number(text: str) -> tuple[float, str]:
    """Split ``"70 mm/s"`` into ``(70.0, "mm/s")``; raise QuantityError if no number leads."""
    match = _QUANTITY_RE.match(text)
    if not match and text.strip().lower().lstrip("+-").startswith(("nan", "inf")):
        raise QuantityError(f"must be a finite number, got {text!r}")
    if not match:
        raise QuantityError(f'"{text}" is not a quantity (a number, then a unit)')
    return float(match.group(1)), match.group(2)


def to_si(value: object, kind: Kind) -> float:
    """Convert a spec value (number or quantity string) to an SI float of ``kind``. [SI]

    A bare number is taken as already in SI. Raises QuantityError with a message fit for
    the user: what was expected, what was written.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise QuantityError(f'must be {kind.name} (e.g. "{kind.example}"), got {value!r}')
    if not isinstance(value, str):
        number = float(value)
        _require_finite(number, value)
        return number
    number, unit = split_number(value)
    _require_finite(number, value)
    if unit in ("", "1") and _si_dims(kind.si) == _dims("1"):
        return number
    if unit == "%":
        unit = "percent"
    if not unit:
        raise QuantityError(
            f'must be {kind.name} (e.g. "{kind.example}"), got "{value}" without a unit; '
            "write the unit, or a bare number in SI"
        )
    if unit.lower() == "db":
        raise QuantityError(f'dB is only for Bode gains; must be {kind.name}, got "{value}"')
    if not _UNIT_RE.match(unit) or _NESTED_POWER_RE.search(unit.replace("^", "**")):
        raise QuantityError(f'"{unit}" is not a unit expression (in "{value}")')
    import pint

    try:
        written = registry().Quantity(number, unit.replace("·", "*").replace("^", "**"))
    except (pint.errors.PintError, AttributeError, TypeError, ValueError, SyntaxError):
        raise QuantityError(f'unknown unit "{unit}" in "{value}"') from None
    target = registry().parse_units(kind.si)
    have, want = written.dimensionality, target.dimensionality
    if have != want and kind.fill is not None:
        missing = _angle_exponent(want) - _angle_exponent(have)
        written = written * registry().parse_units(kind.fill) ** missing
        have = written.dimensionality
    if have != want:
        raise QuantityError(f'must be {kind.name} (e.g. "{kind.example}"), got "{value}"')
    return float(written.to(target).magnitude)


def _require_finite(number: float, written: object) -> None:
    if not math.isfinite(number):
        raise QuantityError(f"must be a finite number, got {written!r}")


def parse_gain(value: object) -> float:
    """A Bode gain as an amplitude ratio [-] from ``"-5 dB"`` or a bare ratio.

    Notes: the gain of a Bode diagram is G_dB = 20*log10(|x|/|x*|), an amplitude ratio;
    pint's dB is a power ratio (10*log10) and would give -5 dB = 0.316 instead of 0.5623.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise QuantityError(f'must be a gain (e.g. "0.7 dB" or a ratio 1.08), got {value!r}')
    if isinstance(value, str):
        match = _DB_RE.match(value)
        if match:
            decibels = float(match.group(1))
            _require_finite(decibels, value)
            if abs(decibels) > 600:  # 10^(600/20) = 1e30: no actuator gain; beyond ~6000 dB the float overflows
                raise QuantityError(f"a gain of {value!r} is out of any physical range")
            return 10.0 ** (decibels / 20.0)
        try:
            ratio = to_si(value, DIMENSIONLESS)
        except QuantityError:
            raise QuantityError(f'must be a gain in dB (e.g. "0.7 dB") or an amplitude ratio, got "{value}"') from None
    else:
        ratio = float(value)
        _require_finite(ratio, value)
    if ratio <= 0:
        raise QuantityError(f'must be a positive amplitude ratio, got {value!r}; for decibels write "{value} dB"')
    return ratio


DIMENSIONLESS = Kind("a dimensionless number", "1", "0.7")
FRACTION = Kind("a fraction or percentage", "1", "13 %")
LENGTH = Kind("a length", "m", "80 mm")
TIME = Kind("a duration", "s", "0.12 s")
FREQUENCY = Kind("a frequency", "Hz", "0.4 Hz")
ANGLE = Kind("an angle", "rad", "-75 deg")
ANGULAR_SPEED = Kind("an angular speed", "rad/s", "40 deg/s")
ANGULAR_ACCELERATION = Kind("an angular acceleration", "rad/s**2", "200 deg/s^2")
SPEED = Kind("a speed", "m/s", "70 mm/s")
ACCELERATION = Kind("an acceleration", "m/s**2", "0.5 m/s^2")
FORCE = Kind("a force", "N", "25 kN")
TORQUE = Kind("a torque", "N*m", "3 kN*m", fill="rad")
PRESSURE = Kind("a pressure", "Pa", "300 MPa")
CURRENT = Kind("a current", "A", "40 A")
VOLTAGE = Kind("a voltage", "V", "270 V")
POWER = Kind("a power", "W", "2 kW")
INERTIA = Kind("a moment of inertia", "kg*m**2", "1.2e-4 kg*m^2", fill="rad")
MASS = Kind("a mass", "kg", "3 kg")
TORQUE_CONSTANT = Kind("a torque constant", "N*m/A", "0.12 N*m/A", fill="rad")
SCREW_LEAD = Kind("a screw lead (travel per revolution)", "m/rev", "5 mm", fill="rev")
THERMAL_RESISTANCE = Kind("a thermal resistance", "K/W", "0.8 K/W")
THERMAL_CAPACITY = Kind("a thermal capacity", "J/K", "900 J/K")
HINGE_COEFFICIENT = Kind(
    "a hinge-moment coefficient (moment per dynamic pressure)", "N*m/Pa", "0.02 N*m/Pa", fill="rad"
)
AREA = Kind("an area", "m**2", "120 mm^2")
RESISTANCE = Kind("an electrical resistance", "ohm", "0.3 ohm")
TEMPERATURE = Kind("a temperature", "K", "155 degC")
