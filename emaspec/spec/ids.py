"""Requirement identifiers: the spec's own ``id:`` where given, else derived from the requirement's path.

An identifier names what a requirement is about, never its value, so that it survives every
revision that keeps that meaning (a requirements tool then sees a change, not a delete and an
add). Derived identifiers are the actuator id and a readable form of the spec path:

- ``dynamics.harmonic.bands[3].phase.min`` -> ``TVC-01-BODE-4-PHASE-MIN`` (band 4, counted from 1);
  a band with ``id: bode-high`` -> ``bode-high-PHASE-MIN``;
- ``dynamics.steps[1].response_time`` -> ``TVC-01-STEP-2-TIME`` (``small-step-TIME`` with an id);
- ``limits.actuator.max_speed`` -> ``AIL-01-LIM-ACT-MAX-SPEED``; ``limits.hinge.travel`` ->
  ``AIL-01-LIM-HINGE-TRAVEL``; or the value's own id (``{value: 70 mm/s, id: LIM-SPEED}``).
  The one requirement of a quantity in a frame takes this identifier whichever candidate
  governs it (stated, derived from the dynamics, carried through the kinematics);
- ``transmission.rolling_static_load`` -> ``AIL-01-TRN-STATIC-LOAD`` (``-TRN-BUCKLING``,
  ``-TRN-ROD-END``): the part limits against the transient load; the rolling screw's dynamic
  load rating the mission's life needs (root mean cube load, emaspec.report.spectra) ->
  ``AIL-01-TRN-DYNAMIC-LOAD``;
- the component design drivers of paper section 2 -> ``AIL-01-CMP-SCREW-SPEED`` (``-SCREW-DN``,
  ``-SCREW-BUCKLING``, ``-ROD-END-HEAT``, ``-ROD-END-WEAR``, ``-HOUSING-STRESS``, ``-HOUSING-FATIGUE``,
  ``-PE-VOLTAGE``, ``-PE-CURRENT``, ``-PE-CYCLING``, ``-PE-FREQUENCY``, ``-COIL-TRANSIENT``), derived or checked;
- ``endurance.life_flights`` -> ``AIL-01-LIFE-FLIGHTS``; the mission's equivalent profiles ->
  ``AIL-01-MIS-FATIGUE`` and ``AIL-01-MIS-THERMAL`` (or ``mission.equivalents.sine_id``/``step_id``).

Kept by: a change of any value, of units or layout, comments, reordering the items that
carry an ``id:``, adding or removing other requirements. Changed by: renaming an id, and
inserting, removing or reordering bands or steps *without* an id before the item (their
number is their place): give those an ``id:`` to pin them.

Given and derived identifiers share one namespace, and two are the same identifier when they
differ only in case, in Unicode compatibility forms or by the actuator's prefix
(``identity``): ``id: STEP-2`` on a third step is the second step's ``TVC-01-STEP-2`` to a
reader and to a tool that drops the prefix, so EMA-SPEC-017 refuses it.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Iterator
from dataclasses import dataclass

from emaspec.spec.model import Spec
from emaspec.spec.yamlsource import parse_path

LIMIT_KEYS = ("max_load", "max_speed", "max_acceleration", "stall_load", "travel")
FRAME_TAG = {"hinge": "HINGE", "actuator": "ACT"}


@dataclass(frozen=True)
class RequirementId:
    """One identifier the document can carry: the spec path it belongs to, and whether the spec gave it."""

    path: tuple
    id: str
    given: bool
    id_path: tuple  # where a given id is written (for located messages); the value's path otherwise


def identity(ident: str, actuator: str) -> str:
    """What tells ``ident`` apart from the other identifiers of a spec whose actuator is
    ``actuator``: NFKC-normalised, casefolded, the actuator's prefix (``TVC-01-``) removed."""

    def fold(text: str) -> str:
        return unicodedata.normalize("NFKC", text).casefold()

    return fold(ident).removeprefix(fold(actuator) + "-")


def _tag(text: str) -> str:
    return text.replace("_", "-").upper()


def band_id(spec: Spec, i: int, part: str, bound: str) -> str:
    band = spec.dynamics.harmonic.bands[i]
    stem = band.id or f"{spec.actuator.id}-BODE-{i + 1}"
    return f"{stem}-{part.upper()}-{bound.upper()}"


def step_id(spec: Spec, i: int, what: str) -> str:
    """``what``: "time" (the response time) or "overshoot"."""
    step = spec.dynamics.steps[i]
    return f"{step.id or f'{spec.actuator.id}-STEP-{i + 1}'}-{what.upper()}"


def limit_id(spec: Spec, frame: str, key: str) -> str:
    """The one requirement of ``key`` (max_speed, travel, ...) in ``frame`` (hinge or actuator)."""
    section = getattr(spec.limits, frame) if spec.limits else None
    given = section.id_of(key) if section is not None else None
    return given or f"{spec.actuator.id}-LIM-{FRAME_TAG[frame]}-{_tag(key)}"


def life_id(spec: Spec, key: str) -> str:
    """``key``: life_flights or life_hours."""
    given = spec.endurance.id_of(key) if spec.endurance else None
    return given or f"{spec.actuator.id}-LIFE-{_tag(key.removeprefix('life_'))}"


def mission_id(spec: Spec, what: str) -> str:
    """``what``: "sine" (the fatigue requirement) or "step" (the thermal one)."""
    eq = spec.mission.equivalents if spec.mission else None
    given = getattr(eq, f"{what}_id") if eq is not None else None
    return given or f"{spec.actuator.id}-MIS-{'FATIGUE' if what == 'sine' else 'THERMAL'}"


PART_KEYS = {
    "static_load": "rolling_static_load",
    "buckling": "buckling_load",
    "rod_end_pressure": "rod_end_max_pressure",
}
PART_TAG = {"static_load": "STATIC-LOAD", "buckling": "BUCKLING", "rod_end_pressure": "ROD-END"}


def part_id(spec: Spec, name: str) -> str:
    """The transmission's part limit ``name`` (static_load, buckling, rod_end_pressure) as a requirement."""
    return f"{spec.actuator.id}-TRN-{PART_TAG[name]}"


def dynamic_load_id(spec: Spec) -> str:
    """The rolling screw's basic dynamic load rating over the mission's life, as a requirement."""
    return f"{spec.actuator.id}-TRN-DYNAMIC-LOAD"


# the component design drivers of paper section 2 (emaspec.report.components) and the section each is about
COMPONENT_TAGS = {
    "SCREW-SPEED": ("screw",),
    "SCREW-DN": ("screw",),
    "SCREW-BUCKLING": ("screw",),
    "ROD-END-HEAT": ("rod_end",),
    "ROD-END-WEAR": ("rod_end",),
    "HOUSING-STRESS": ("housing",),
    "HOUSING-FATIGUE": ("housing",),
    "PE-VOLTAGE": ("power_electronics",),
    "PE-CURRENT": ("power_electronics",),
    "PE-CYCLING": ("power_electronics",),
    "PE-FREQUENCY": ("power_electronics",),
    "COIL-TRANSIENT": ("thermal", "transient_duration"),
}


def component_id(spec: Spec, tag: str) -> str:
    """A component design driver (``tag`` of COMPONENT_TAGS) as a requirement: ``AIL-01-CMP-SCREW-SPEED``."""
    return f"{spec.actuator.id}-CMP-{tag}"


def requirement_ids(spec: Spec) -> Iterator[RequirementId]:
    """Every identifier the document of ``spec`` can carry, in spec order (derived ones included)."""
    d = spec.dynamics
    if d is not None and d.harmonic is not None:
        for i, band in enumerate(d.harmonic.bands):
            for part in ("gain", "phase"):
                bounds = getattr(band, part)
                for bound in ("min", "max"):
                    if bounds is not None and getattr(bounds, bound) is not None:
                        path = ("dynamics", "harmonic", "bands", i, part, bound)
                        where = ("dynamics", "harmonic", "bands", i, "id") if band.id else path
                        yield RequirementId(path, band_id(spec, i, part, bound), band.id is not None, where)
    for i, step in enumerate(d.steps if d is not None else ()):
        base = ("dynamics", "steps", i)
        where = (*base, "id") if step.id else None
        yield RequirementId((*base, "response_time"), step_id(spec, i, "time"), step.id is not None, where or base)
        if step.overshoot is not None:
            yield RequirementId((*base, "overshoot"), step_id(spec, i, "overshoot"), step.id is not None, where or base)
    for frame in ("hinge", "actuator"):
        section = getattr(spec.limits, frame) if spec.limits else None
        for key in LIMIT_KEYS:
            given = section is not None and section.id_of(key) is not None
            path = ("limits", frame, key)
            yield RequirementId(path, limit_id(spec, frame, key), given, (*path, "id") if given else path)
    if spec.endurance is not None:
        for key in ("life_flights", "life_hours"):
            path = ("endurance", key)
            given = spec.endurance.id_of(key) is not None
            yield RequirementId(path, life_id(spec, key), given, (*path, "id") if given else path)
    if spec.transmission is not None:
        for name, key in PART_KEYS.items():
            path = ("transmission", key)
            yield RequirementId(path, part_id(spec, name), False, path)
    if spec.mission is not None:
        for what in ("sine", "step"):
            path = ("mission", "equivalents", f"{what}_id")
            given = getattr(spec.mission.equivalents, f"{what}_id") is not None
            yield RequirementId(path, mission_id(spec, what), given, path)
        yield RequirementId(("mission", "profiles"), dynamic_load_id(spec), False, ("mission", "profiles"))
    for tag, path in COMPONENT_TAGS.items():
        yield RequirementId(path, component_id(spec, tag), False, path)


# ---- the identifier beside the path in messages: "dynamics.steps[1] (TVC-01-STEP-2)" -----------

# the paths that count from 0 where the identifiers count from 1: the bands and the steps (a limit's
# path, limits.actuator.max_speed, reads as its identifier AIL-01-LIM-ACT-MAX-SPEED already)
_SPEC_PATH = re.compile(r"\bdynamics\.(?:harmonic\.bands|steps)\[\d+\](?:\.[A-Za-z_]\w*)*")


def ids_by_path(spec: Spec) -> dict[tuple, str]:
    """Every path of ``spec`` a message may name with the identifier the document gives it: each
    requirement's own, and a band's or a step's (``("dynamics", "steps", 1)`` -> ``TVC-01-STEP-2``)."""
    table = {r.path: r.id for r in requirement_ids(spec)}
    d = spec.dynamics
    for i, band in enumerate(d.harmonic.bands if d is not None and d.harmonic is not None else ()):
        table[("dynamics", "harmonic", "bands", i)] = band.id or f"{spec.actuator.id}-BODE-{i + 1}"
    for i, step in enumerate(d.steps if d is not None else ()):
        table[("dynamics", "steps", i)] = step.id or f"{spec.actuator.id}-STEP-{i + 1}"
    return table


def requirement_of(path: tuple, table: dict[tuple, str]) -> str | None:
    """The identifier of ``path`` or, failing that, of the band or step it is in (``table``: ids_by_path)."""
    for k in range(len(path), 2, -1):
        if path[:k] in table:
            return table[path[:k]]
    return None


def with_ids(text: str, spec: Spec, table: dict[tuple, str] | None = None) -> str:
    """``text`` with the document's identifier beside each spec path it names: paths count items from
    0 (``dynamics.steps[1]``), identifiers from 1 (``TVC-01-STEP-2``), and a reader of the document
    looks for the latter. A path already followed by its identifier is left as it is."""
    if "[" not in text:
        return text
    table = ids_by_path(spec) if table is None else table

    def beside(m: re.Match) -> str:
        ident = requirement_of(parse_path(m.group()), table)
        if ident is None or text.startswith(f" ({ident}", m.end()):
            return m.group()
        return f"{m.group()} ({ident})"

    return _SPEC_PATH.sub(beside, text)
