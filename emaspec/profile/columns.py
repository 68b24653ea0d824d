"""Which column of a recorded profile holds what, and its factor to SI (from the spec's ``units``)."""

from __future__ import annotations

from emaspec import units
from emaspec.errors import UsageError
from emaspec.spec.model import ProfileRef, Spec


def column_kinds(spec: Spec, ref: ProfileRef) -> dict[str, units.Kind]:
    """The kind of each column the record has (position and load kinds follow the record's frame)."""
    rotary = ref.at == "hinge" or spec.actuator.motion == "rotary"
    kinds = {
        "time": units.TIME,
        "position": units.ANGLE if rotary else units.LENGTH,
        "load": units.TORQUE if rotary else units.FORCE,
        "q": units.PRESSURE,
        "alpha": units.ANGLE,
    }
    present = column_map(ref)
    return {role: kind for role, kind in kinds.items() if role in present}


def column_scales(spec: Spec, ref: ProfileRef) -> dict[str, float]:
    """SI factor of each column from ``units`` (position and load kinds follow the record's frame)."""
    scales = {}
    for role, kind in column_kinds(spec, ref).items():
        unit = getattr(ref.units, role)
        if unit is None:
            scales[role] = 1.0
            continue
        try:
            scales[role] = units.to_si(f"1 {unit}", kind)
        except units.QuantityError as exc:
            raise UsageError(f"profile {ref.id}: units.{role}: {exc}") from None
    return scales


def column_map(ref: ProfileRef) -> dict[str, str]:
    """Role -> column name in the file (time, position, load by default)."""
    if ref.columns is None:
        return {"time": "time", "position": "position", "load": "load"}
    return {k: v for k, v in ref.columns.model_dump().items() if v is not None}
