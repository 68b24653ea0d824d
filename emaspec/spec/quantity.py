"""Pydantic field types for physical values: parse with units, store SI floats.

Each type is ``Annotated[float, ...]``: pydantic calls our parser (emaspec.units), which
raises a PydanticCustomError whose ``type`` the loader maps to a stable finding code:

- ``quantity``: not a quantity, unknown unit, wrong dimension (EMA-SPEC-004)
- ``non_finite``: NaN or infinity (EMA-SPEC-008)
- ``out_of_range``: a bound of the field broken, e.g. a negative duration (EMA-SPEC-009)

A bare number (``0.5``, or the string ``"0.5"``) is refused wherever a dimension is
expected: read as SI it would make ``amplitude: 0.5`` half a metre without a word. It is
taken only by dimensionless fields (ratios, shares, exponents, Bode gains).

Values whose dimension depends on the actuator's motion (a travel is a length for a
linear actuator, an angle for a rotary one) name a *frame*; the loader passes the motion
of each frame in the validation context. With no context both kinds are accepted.
"""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import PlainValidator, ValidationInfo, WithJsonSchema
from pydantic_core import PydanticCustomError

from emaspec import units
from emaspec.spec.shown import GAIN, MotionKind, in_unit, unit_of
from emaspec.units import Kind, QuantityError

_STRING_FORM = {"type": "string", "pattern": r"^\s*[-+]?(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?\s*\S*.*$"}


def _error(exc: QuantityError) -> PydanticCustomError:
    text = str(exc)
    kind = "out_of_range" if isinstance(exc, units.OutOfRange) else "non_finite" if "finite" in text else "quantity"
    return PydanticCustomError(kind, "{msg}", {"msg": text})


def _dimensionless(kind: Kind) -> bool:
    return kind.si == "1"


def _bare_number(value: object) -> float | None:
    """The number of a value written without a unit (``0.5`` or ``"0.5"``), else None."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        try:
            number, unit = units.split_number(value)
        except QuantityError:
            return None
        return number if unit == "" else None
    return None


def _refuse_bare(value: object, kinds: list[Kind], why: str = "") -> None:
    """A located error for a bare number where ``kinds`` (none dimensionless) expect a unit."""
    number = _bare_number(value)
    if number is None or any(_dimensionless(k) for k in kinds):
        return
    if not math.isfinite(number):
        return  # the parser says "must be a finite number"
    shown = f'"{value}"' if isinstance(value, str) else f"{value!r}"
    wanted = " or ".join(f'{k.name} [{k.unit_label}] (e.g. "{k.example}")' for k in kinds)
    si = " or ".join(f'"{number:g} {k.unit_label}"' for k in kinds)
    raise PydanticCustomError(
        "quantity",
        "must be {wanted}, got the bare number {shown}{why}: write its unit ({si} if SI is meant)",
        {"wanted": wanted, "shown": shown, "why": why, "si": si},
    )


def _check_bounds(x: float, written: object, gt, ge, lt, le, kind: Kind, hint: str) -> float:
    broken = (
        (gt is not None and not x > gt and ("above", gt))
        or (ge is not None and not x >= ge and ("at least", ge))
        or (lt is not None and not x < lt and ("below", lt))
        or (le is not None and not x <= le and ("at most", le))
    )
    if broken:
        # the bound in the unit the value was written in: "at most 90 deg", not "1.571 rad"
        unit = unit_of(written) or ("%" if kind is units.FRACTION else None)
        bound = in_unit(broken[1], kind, unit)
        shown = f'"{written}"' if isinstance(written, str) else f"{written!r}"
        raise PydanticCustomError(
            "out_of_range",
            "must be {how} {bound}, got {shown}{hint}",
            {"how": broken[0], "bound": bound, "shown": shown, "hint": hint},
        )
    return x


def _schema(description: str) -> WithJsonSchema:
    return WithJsonSchema({"anyOf": [{"type": "number"}, _STRING_FORM], "description": description})


def quantity(kind: Kind, *, gt=None, ge=None, lt=None, le=None, hint: str = ""):
    """A field type: ``kind`` with units, stored as an SI float, optionally bounded (in SI)."""

    def validate(value: object) -> float:
        _refuse_bare(value, [kind])
        try:
            x = units.to_si(value, kind)
        except QuantityError as exc:
            raise _error(exc) from None
        return _check_bounds(x, value, gt, ge, lt, le, kind, hint)

    if _dimensionless(kind):
        text = f'{kind.name}, e.g. "{kind.example}" [{kind.unit_label}]'
    else:
        text = f'{kind.name} with its unit, e.g. "{kind.example}" (a bare number is refused) [{kind.unit_label}]'
    return Annotated[float, PlainValidator(validate), _schema(text), kind]


def motion_quantity(linear: Kind, rotary: Kind, frame: str, *, gt=None, ge=None):
    """A field type whose kind follows the motion of ``frame``: ``linear`` or ``rotary``."""

    def validate(value: object, info: ValidationInfo) -> float:
        motion = (info.context or {}).get(frame)
        kinds = {"linear": [linear], "rotary": [rotary]}.get(motion, [linear, rotary])
        why = (info.context or {}).get(f"{frame}_why", f"the {frame} is {motion}") if len(kinds) == 1 else ""
        _refuse_bare(value, kinds, f" ({why})" if why else "")
        for kind in kinds:
            try:
                x = units.to_si(value, kind)
            except QuantityError as exc:
                last = exc
                continue
            return _check_bounds(x, value, gt, ge, None, None, kind, "")
        if "finite" in str(last) or isinstance(last, units.OutOfRange):
            raise _error(last)
        if len(kinds) == 1 and "must be" in str(last):
            why = (info.context or {}).get(f"{frame}_why", f"the {frame} is {motion}")
            raise PydanticCustomError("quantity", "{msg}: {why}", {"msg": str(last), "why": why})
        if "must be" in str(last):
            raise PydanticCustomError(
                "quantity",
                'must be {a} or {b} (e.g. "{ea}" or "{eb}"), got {shown}',
                {"a": linear.name, "b": rotary.name, "ea": linear.example, "eb": rotary.example, "shown": repr(value)},
            )
        raise _error(last)

    text = (
        f"{linear.name} [{linear.unit_label}] for linear motion, {rotary.name} "
        f"[{rotary.unit_label}] for rotary motion of the {frame}; with units, e.g. "
        f'"{linear.example}" or "{rotary.example}" (a bare number is refused)'
    )
    return Annotated[float, PlainValidator(validate), _schema(text), MotionKind(linear, rotary, frame)]


def _validate_gain(value: object) -> float:
    try:
        return units.parse_gain(value)
    except QuantityError as exc:
        raise _error(exc) from None


Gain = Annotated[
    float,
    PlainValidator(_validate_gain),
    _schema('a Bode gain: "0.7 dB" (20*log10 of the amplitude ratio) or a bare amplitude ratio [-]'),
    GAIN,
]
