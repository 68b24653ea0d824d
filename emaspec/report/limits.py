"""The transient limits of the document: one requirement per quantity and frame, and the part limits.

Each transient quantity in each frame (load, speed, acceleration, stall load, travel; at the
hinge and at the actuator) gathers its candidates: the stated limit, what the dynamic
requirements need (paper eq 8-11), what the hinge requirements need through the kinematics,
the mission's extremes. The most severe is the requirement (a stated limit wins a tie); the
others go to the derivation annex as "covered by" it (``b.candidates``). Then the
transmission's part limits against the transient load (paper section 2).

``b`` is the document builder (emaspec.report.build._Builder): it makes the Requirement,
cites spec paths as identifiers and collects the candidates.
"""

from __future__ import annotations

import dataclasses
import re

from emaspec.analyses.constraints import parse_path, path_text
from emaspec.report.display import _g, show, shown_unit
from emaspec.report.model import Candidate, Requirement, Section
from emaspec.spec import ids

# what each limit asks, and the quantity it bounds
_LIMIT_TEXT = {
    "max_load": ("move a load of at least", "load"),
    "max_speed": ("reach a speed of at least", "speed"),
    "max_acceleration": ("reach an acceleration of at least", "acceleration"),
    "stall_load": ("hold a load of at least", "stall load"),
}
_KIN_TO_LIMIT = {
    "actuator_max_force": "max_load",
    "actuator_max_speed": "max_speed",
    "actuator_max_acceleration": "max_acceleration",
}


@dataclasses.dataclass(frozen=True)
class _Cand:
    value: float
    source: str  # a spec path, or words
    derivation: str
    stated: bool
    derived_from: tuple[str, ...] = ()


def limits_section(b, dyn, kin, reduced) -> Section | None:
    """One requirement per quantity and frame: the most severe of its candidates."""
    spec = b.spec
    groups: dict[tuple[str, str], list[_Cand]] = {}

    def add(frame, key, cand):
        groups.setdefault((frame, key), []).append(cand)

    for frame in ("hinge", "actuator"):
        section = getattr(spec.limits, frame) if spec.limits else None
        for key in ids.LIMIT_KEYS:
            v = getattr(section, key) if section is not None else None
            if v is not None:
                add(frame, key, _Cand(v, f"limits.{frame}.{key}", "stated", True))
    if dyn is not None and dyn.feasible:
        frame = "hinge" if spec.dynamics.at == "hinge" else "actuator"
        for drv in (dyn.max_speed, dyn.max_acceleration):
            if drv is not None:
                add(
                    frame,
                    drv.name,
                    _Cand(drv.value, drv.governed_by, drv.equation, False, tuple(b.cite(drv.governed_by))),
                )
    for d in kin.drivers if kin else ():
        key = _KIN_TO_LIMIT.get(d.name, "travel" if d.name == "actuator_stroke" else None)
        if key is None:
            continue
        how = (
            f"{d.equation}, at a deflection of {show(d.at_deflection, 'rad')}"
            if d.at_deflection is not None
            else d.equation
        )
        add("actuator", key, _Cand(d.value, d.governed_by, how, False, tuple(b.cite(d.governed_by))))
    if reduced is not None:
        ext = reduced.mission.extremes
        for key, loc in (
            ("max_load", ext.max_force),
            ("max_speed", ext.max_speed),
            ("max_acceleration", ext.max_acceleration),
        ):
            at = f" ({loc.phase})" if loc.phase else ""
            add("actuator", key, _Cand(loc.value, "mission.profiles", f"largest over the reduced mission{at}", False))
    reqs = []
    for frame in ("hinge", "actuator"):
        for key in ids.LIMIT_KEYS:
            cands = groups.get((frame, key))
            if cands:
                reqs.append(_limit_requirement(b, frame, key, cands))
    reqs += part_limits(b, kin)
    if not reqs:
        return None
    return Section(
        "",
        "Transient limits",
        (
            "Rapid-degradation limits (paper section 2): one requirement per quantity and frame, the most "
            "severe of the stated limit, what the dynamic requirements need and what the hinge requirements "
            "need through the kinematics; the other candidates are in the derivation annex (section 6).",
        ),
        requirements=tuple(reqs),
    )


def _limit_requirement(b, frame: str, key: str, cands: list[_Cand]) -> Requirement:
    spec = b.spec
    rid = ids.limit_id(spec, frame, key)
    rotary = frame == "hinge" or spec.actuator.motion == "rotary"
    who = "at the hinge" if frame == "hinge" else "at its output"
    place = "hinge" if frame == "hinge" else "actuator output"
    position = "rad" if rotary else "m"
    if key == "travel":
        stated = next((c for c in cands if c.stated), None)
        stroke = [c for c in cands if not c.stated]
        if stated is not None:
            lo, hi = stated.value
            gov, value = stated, (lo, hi)
            text = f"The actuator shall travel from {show(lo, position)} to {show(hi, position)} {who}."
            shown, bound = f"{show(lo, position)} to {show(hi, position)}", ""
        else:
            gov = max(stroke, key=lambda c: c.value)
            value = gov.value
            text = (
                f"The actuator shall provide a stroke of at least {show(value, position)} {who} over the hinge range."
            )
            shown, bound = show(value, position), "at least"
        si_unit, verification, quantity = position, "inspection", f"travel at the {place}"
        severity = +1
    else:
        words, what = _LIMIT_TEXT[key]
        unit = {
            "max_load": "N*m" if rotary else "N",
            "stall_load": "N*m" if rotary else "N",
            "max_speed": f"{position}/s",
            "max_acceleration": f"{position}/s^2",
        }[key]
        # the most severe; a stated limit wins a tie (it is what the aircraft maker wrote)
        gov = max(cands, key=lambda c: (c.value, c.stated))
        value = gov.value
        shown, bound = show(value, unit), "at least"
        text = f"The actuator shall {words} {shown} {who}."
        si_unit, verification, quantity, severity = unit, "test", f"{what} at the {place}", +1
    others = [c for c in cands if c is not gov]
    if gov.stated:
        rationale = "Stated by the aircraft maker."
    else:
        rationale = f"Derived from {b.cite_text(gov.source)} ({gov.derivation})."
    if others:
        rationale += f" It covers {len(others)} other candidate{'s' * (len(others) > 1)} (derivation annex)."
    path = ("limits", frame, key) if gov.stated else parse_path(gov.source)
    for c in cands:
        cvalue = (
            f"{show(c.value[0], position)} to {show(c.value[1], position)}"
            if isinstance(c.value, tuple)
            else show(c.value, si_unit)
        )
        b.candidates.append(
            Candidate(
                f"{rid}.{re.sub(r'[^A-Za-z0-9_.-]+', '-', c.source).strip('-')}",
                rid,
                quantity,
                cvalue,
                c.source,
                c.derivation,
                c is gov,
            )
        )
    return b.req(
        rid,
        path,
        text,
        shown,
        shown_unit(shown),
        bound,
        rationale,
        verification,
        gov.derivation,
        quantity=quantity,
        si=value,
        si_unit=si_unit,
        severity=severity,
        derived_from=gov.derived_from,
    )


def part_limits(b, kin) -> list[Requirement]:
    """The transmission's part limits against the transient load (paper section 2; emaspec.analyses.strength)."""
    from emaspec.analyses.strength import analyse_strength

    result = analyse_strength(b.spec, kin)
    if result is None:
        return []
    load = f"{show(result.load.value, 'N')} ({path_text(result.load.source)})"
    text = {
        "static_load": (
            "The rolling parts of the transmission shall have a static load rating of at least {limit}, above "
            "the transient maximum load of {load}.",
            "Rolling mechanisms must not deform plastically under the transient maximum load (paper section 2).",
            "static load rating",
        ),
        "buckling": (
            "The rod shall carry at least {limit} without buckling at full extension, above the transient "
            "maximum load of {load}.",
            "The static structure must not buckle under the transient maximum load (paper section 2).",
            "buckling load",
        ),
        "rod_end_pressure": (
            "The rod end shall withstand a contact pressure of at least {limit} on its projected bearing area of "
            f"{_g(b.spec.transmission.rod_end_area * 1e6 if b.spec.transmission.rod_end_area else 0.0)} mm², "
            "above the {value} the transient maximum load of {load} gives.",
            "Sliding mechanisms have a maximum contact pressure against plastic deformation (paper section 2).",
            "rod-end contact pressure",
        ),
    }
    reqs = []
    for part in result.parts:
        sentence, why, quantity = text[part.name]
        unit = "MPa" if part.unit == "Pa" else part.unit
        scale = 1e-6 if part.unit == "Pa" else 1.0
        limit = f"{_g(part.limit * scale)} MPa" if unit == "MPa" else show(part.limit, unit)
        value = f"{_g(part.value * scale)} MPa" if unit == "MPa" else show(part.value, unit)
        reqs.append(
            b.req(
                ids.part_id(b.spec, part.name),
                part.limit_path,
                sentence.format(limit=limit, load=load, value=value),
                limit,
                shown_unit(limit),
                "at least",
                f"{why} Margin {show(part.margin, '%')}.",
                "analysis",
                part.equation,
                quantity=quantity,
                si=part.limit,
                si_unit=part.unit,
                severity=+1,
                derived_from=tuple(b.cite(path_text(result.load.source))),
            )
        )
    return reqs
