"""Numbers in the units the spec was written in: the one way a message shows a value.

A spec says ``travel: [-5 mm, 5 mm]``; the model holds -0.005 and 0.005 [m]. A message
about it must read ``[-5 mm, 5 mm]`` again. :class:`Shown` knows, for every value of a
spec, the text the user wrote there (from the SourceMap) and the kind of its field (from
the model), and formats any SI number:

- at a path where the spec wrote a unit, in that unit (``ctx.show(path, x)``);
- elsewhere (a default, a derived figure), in the unit the spec wrote for that kind of
  value nearest the path (in its section, else the enclosing ones, else the first in the
  file: "mm" for every length if the travel was in mm), a speed or an
  acceleration in the unit of the positions over s or s^2 ("deg/s"), a share in %, a
  temperature in degC, else in SI.

Every number carries its unit; a dimensionless one carries none.
"""

from __future__ import annotations

import math
import types
import typing
from dataclasses import dataclass, field
from functools import lru_cache

from pydantic import BaseModel

from emaspec import units
from emaspec.spec.yamlsource import Path, SourceMap, path_text
from emaspec.units import Kind, QuantityError


@dataclass(frozen=True)
class MotionKind:
    """The kind of a field that follows a frame's motion: ``linear`` or ``rotary`` (spec.quantity)."""

    linear: Kind
    rotary: Kind
    frame: str  # "actuator" or "dynamics"


#: a Bode gain: an amplitude ratio [-], written in dB or as a ratio (spec.quantity.Gain)
GAIN = Kind("a Bode gain", "1", "0.7 dB")
# what a position's unit gives a speed and an acceleration ("mm" -> "mm/s", "mm/s^2")
_DERIVED = {
    units.SPEED: (units.LENGTH, "/s"),
    units.ACCELERATION: (units.LENGTH, "/s^2"),
    units.ANGULAR_SPEED: (units.ANGLE, "/s"),
    units.ANGULAR_ACCELERATION: (units.ANGLE, "/s^2"),
}
# where the spec wrote no value of the kind: a share reads as a percentage, a temperature in degC
_DISPLAY = {units.FRACTION: "%", units.TEMPERATURE: "degC"}
KINDS: dict[str, Kind] = {
    k.unit_label: k for k in vars(units).values() if isinstance(k, Kind) and k is not units.FRACTION
}


def number(x: float) -> str:
    """4 significant digits; no exponent from 1e-3 to 1e6; never "-0"."""
    if x == 0 or not math.isfinite(x):
        return "0" if x == 0 else str(x)
    text = f"{x:.4g}"
    if "e" in text and 1e-3 <= abs(x) < 1e6:
        text = f"{float(text):f}".rstrip("0").rstrip(".")
    return text


def unit_of(written: object) -> str | None:
    """The unit part of a written quantity (``"5 mm"`` -> ``"mm"``); None for a bare number."""
    if not isinstance(written, str):
        return None
    try:
        _, unit = units.split_number(written)
    except QuantityError:
        return None
    return unit or None


def in_unit(si: float, kind: Kind, unit: str | None) -> str:
    """``si`` [kind.si] in ``unit`` as the spec writes it, or in SI where that unit is not of the kind."""
    if kind is GAIN and unit and unit.lower() == "db" and si > 0:
        return f"{number(20 * math.log10(si))} dB"
    if unit and kind is not GAIN:
        try:  # exactly as the loader reads it, fills, % and offsets (degC) included
            zero, one = units.to_si(f"0 {unit}", kind), units.to_si(f"1 {unit}", kind)
        except QuantityError:
            zero = one = 0.0
        if one != zero:
            return f"{number((si - zero) / (one - zero))} {unit}"
    label = kind.unit_label
    return number(si) if label == "1" else f"{number(si)} {label}"


@dataclass
class Shown:
    """How to show the values of one spec: see the module docstring."""

    source: SourceMap
    motions: dict[str, str]  # frame -> "linear" / "rotary"
    _written: list[tuple[Path, Kind, str]] | None = field(default=None, repr=False)

    @classmethod
    def of(cls, spec, source: SourceMap) -> Shown:
        motion = spec.actuator.motion
        dynamics = "rotary" if spec.dynamics is not None and spec.dynamics.at == "hinge" else motion
        return cls(source, {"actuator": motion, "dynamics": dynamics})

    def show(self, path: Path | None, si: float, unit: str | None = None) -> str:
        """``si`` as the spec would write it at ``path``; ``unit`` (an SI label such as
        "m/s") names the kind where ``path`` is None or holds another kind of value."""
        if unit is not None:
            kind = KINDS.get(unit.replace("**", "^").replace(" ", ""))
        else:
            kind = self.kind(path) if path is not None else None
        if kind is None:
            return number(si) if unit in (None, "-", "1") else f"{number(si)} {unit}"
        written = unit_of(self.source.written.get(tuple(path))) if path is not None else None
        if written is not None and self._fits(written, kind):
            return in_unit(si, kind, written)
        return in_unit(si, kind, self.preferred(kind, path or ()))

    def range(self, path: Path, low: float, high: float) -> str:
        """``[-5 mm, 5 mm]``: a pair at ``path`` (its items at path + (0,) and (1,))."""
        return f"[{self.show((*path, 0), low)}, {self.show((*path, 1), high)}]"

    def kind(self, path: Path) -> Kind | None:
        """The kind of the field at ``path`` of the spec model, or None (not a quantity)."""
        from emaspec.spec.model import Spec

        found = _kind_at(Spec, tuple(path))
        if isinstance(found, MotionKind):
            motion = self.motions.get(found.frame)
            return found.rotary if motion == "rotary" else found.linear
        return found

    def preferred(self, kind: Kind, near: Path = ()) -> str | None:
        """The unit the spec wrote for a value of ``kind`` nearest ``near`` (in its section, else
        the enclosing ones, else the first in the file); a speed: its positions' unit over s."""
        found = self._nearest(kind, tuple(near))
        if found is not None:
            return found
        base, suffix = _DERIVED.get(kind, (None, ""))
        found = self._nearest(base, tuple(near)) if base is not None else None
        return found + suffix if found is not None else _DISPLAY.get(kind)

    def _nearest(self, kind: Kind, near: Path) -> str | None:
        written = self._written_units()
        for depth in range(len(near), -1, -1):
            prefix = near[:depth]
            unit = next((u for p, k, u in written if k == kind and p[:depth] == prefix), None)
            if unit is not None:
                return unit
        return None

    def _written_units(self) -> list[tuple[Path, Kind, str]]:
        """(path, kind, unit) of every value written with a unit, in document order."""
        if self._written is None:
            self._written = []
            for path, text in self.source.written.items():
                unit = unit_of(text)
                kind = self.kind(path) if unit else None
                if kind is not None and self._fits(unit, kind):
                    self._written.append((path, kind, unit))
        return self._written

    @staticmethod
    def _fits(unit: str, kind: Kind) -> bool:
        if unit.lower() == "db":
            return kind is GAIN
        try:
            return units.to_si(f"1 {unit}", kind) != units.to_si(f"0 {unit}", kind)
        except QuantityError:
            return False


def name(path: Path) -> str:
    """The one name of an item in messages: ``dynamics.steps[1]`` (0-based, as in drivers)."""
    return path_text(path)


@lru_cache(maxsize=4096)  # the model does not change: a path's kind is looked up once a process
def _kind_at(model: type[BaseModel], path: Path) -> Kind | MotionKind | None:
    annotation: object = model
    for part in path:
        annotation = _step(annotation, part)
        if annotation is None:
            return None
    return _kind_in(annotation)


def _step(annotation: object, part: str | int) -> object | None:
    for option in _options(annotation):
        if isinstance(part, str) and isinstance(option, type) and issubclass(option, BaseModel):
            info = next((f for n, f in option.model_fields.items() if (f.alias or n) == part), None)
            if info is not None:
                return info.annotation if not info.metadata else typing.Annotated[info.annotation, *info.metadata]
        if isinstance(part, int):
            origin, args = typing.get_origin(option), typing.get_args(option)
            if origin is list and args:
                return args[0]
            if origin is tuple and args:
                return args[part] if part < len(args) and args[-1] is not Ellipsis else args[0]
    return None


def _options(annotation: object) -> list[object]:
    """The alternatives of a union (and the inner type of an Annotated), in order."""
    if typing.get_origin(annotation) is typing.Annotated:
        return [annotation, *_options(typing.get_args(annotation)[0])]
    if isinstance(annotation, types.UnionType) or typing.get_origin(annotation) is typing.Union:
        return [o for arg in typing.get_args(annotation) for o in _options(arg)]
    return [annotation]


def _kind_in(annotation: object) -> Kind | MotionKind | None:
    for option in _options(annotation):
        if typing.get_origin(option) is typing.Annotated:
            for meta in option.__metadata__:
                if isinstance(meta, Kind | MotionKind):
                    return meta
    return None


__all__ = ["GAIN", "KINDS", "MotionKind", "Shown", "in_unit", "name", "number", "unit_of"]
