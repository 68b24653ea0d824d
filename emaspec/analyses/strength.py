"""Spec -> rapid degradation of the mechanical parts (paper section 2): the transient load against the part limits.

The transient maximum load is the most severe load the spec states at the actuator: its
``limits.actuator.max_load`` and ``stall_load``, and the hinge's ``max_load`` and
``stall_load`` carried through the kinematics (F = T / lam at the worst deflection,
emaspec.analyses.kinematics). Against it:

- the rolling parts' static load rating (plastic deformation of the balls or rollers),
- the rod's buckling load,
- the rod end's contact pressure F / A against its limit.

Each is a limit the load must stay under at every instant; the margin is limit / value - 1.
These are linear-actuator parts (a screw, a rod, a rod end in the load path): a rotary
actuator's loads are torques, and these fields are refused there (EMA-TRN-004).
"""

from __future__ import annotations

from dataclasses import dataclass

from emaspec.analyses.constraints import parse_path
from emaspec.physics import strength
from emaspec.spec.model import Spec


@dataclass(frozen=True)
class TransientLoad:
    """The largest transient load at the actuator [N] and the spec path of the requirement it comes from."""

    value: float
    source: tuple
    at_deflection: float | None = None  # [rad] where a hinge load is carried through the kinematics


@dataclass(frozen=True)
class PartLimit:
    """One part limit against the transient load: value and limit in ``unit``, margin [-]."""

    name: str  # static_load, buckling, rod_end_pressure
    limit_path: tuple
    value: float
    limit: float
    unit: str
    margin: float
    equation: str

    @property
    def passed(self) -> bool:
        return self.value <= self.limit


@dataclass(frozen=True)
class StrengthResult:
    load: TransientLoad
    parts: tuple[PartLimit, ...]


def transient_load(spec: Spec, kinematics=None) -> TransientLoad | None:
    """The most severe of the stated actuator loads and the hinge loads through the kinematics, or None."""
    candidates: list[TransientLoad] = []
    limits = spec.limits.actuator if spec.limits else None
    for key in ("max_load", "stall_load"):
        value = getattr(limits, key) if limits else None
        if value is not None:
            candidates.append(TransientLoad(value, ("limits", "actuator", key)))
    for d in kinematics.drivers if kinematics else ():
        if d.name == "actuator_max_force":
            for c in d.candidates:  # limits.hinge.max_load and stall_load, each at its worst deflection
                candidates.append(TransientLoad(c.value, parse_path(c.source), d.at_deflection))
    if not candidates:
        return None
    return max(candidates, key=lambda c: c.value)  # the first of equals: the stated actuator loads


def analyse_strength(spec: Spec, kinematics=None) -> StrengthResult | None:
    """The transmission's part limits against the transient load; None without a limit or a load."""
    t = spec.transmission
    if t is None or spec.actuator.motion != "linear":
        return None
    load = transient_load(spec, kinematics)
    if load is None:
        return None
    parts = []
    f = load.value
    if t.rolling_static_load is not None:
        parts.append(
            PartLimit(
                "static_load",
                ("transmission", "rolling_static_load"),
                f,
                t.rolling_static_load,
                "N",
                strength.margin(f, t.rolling_static_load),
                "F_max <= C_0 (static load rating, plastic deformation)",
            )
        )
    if t.buckling_load is not None:
        parts.append(
            PartLimit(
                "buckling",
                ("transmission", "buckling_load"),
                f,
                t.buckling_load,
                "N",
                strength.margin(f, t.buckling_load),
                "F_max <= F_buckling",
            )
        )
    if t.rod_end_area is not None and t.rod_end_max_pressure is not None:
        p = strength.contact_pressure(f, t.rod_end_area)
        parts.append(
            PartLimit(
                "rod_end_pressure",
                ("transmission", "rod_end_max_pressure"),
                p,
                t.rod_end_max_pressure,
                "Pa",
                strength.margin(p, t.rod_end_max_pressure),
                "p = F_max / A <= p_max",
            )
        )
    return StrengthResult(load, tuple(parts)) if parts else None
