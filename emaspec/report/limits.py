"""The transient limits of the document: one requirement per quantity across frames, and the part limits.

Each transient quantity in each frame (load, speed, acceleration, stall load, travel; at the
hinge and at the actuator) gathers its candidates: the stated limit, what the dynamic
requirements need, what the hinge requirements need through the kinematics, the mission's
extremes. The most severe eligible one is the requirement (a stated limit wins a tie); the
others go to the derivation annex (``b.candidates``): covered by it, or informative.

Speed and acceleration in the dynamics' frame are stated the way the time-domain
verification supports them (emaspec.analyses.verification): the verified least pair of the
saturated model (paper fig 7) is the dynamic requirements' candidate, never the paper's
bounds (eq 8-11), which the model can miss (informative in the annex); the pair the
document makes normative is raised until the model meets every dynamic requirement
strictly with it (``normative_pair``), then rounded up to the four significant digits the
document shows and simulated again there (``emaspec.analyses.verification.shown_pair``: a supplier builds to the printed
value, and TVC's 9.608487 deg/s and 189.04 deg/s² printed as 9.608 and 189 miss
TVC-01-STEP-4-TIME). The pass region is not monotone, so these are
capability minima: compliance with the steps and the harmonic table is verified with the
supplier's own limits. ``document.requirements: pass-region`` adds the region as a joint
requirement, a table. A mission extreme of a profile filtered through the model with
finite limits only reflects the filter's limit: informative, never the source.

One shall per quantity across frames: where the actuator's requirement covers the hinge's
(its candidate from the hinge limit through the kinematics is not the governing one), the
hinge's is informative and its value is named in the actuator's, and the other way round.

``b`` is the document builder (emaspec.report.build._Builder): it makes the Requirement,
cites spec paths as identifiers and collects the candidates.
"""

from __future__ import annotations

import dataclasses
import math
import re

from emaspec.analyses.constraints import parse_path, path_text
from emaspec.report.display import _g, show, shown_unit
from emaspec.report.model import Candidate, Requirement, Section, Table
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
VERIFIED = "verified limit"  # the source of the verified least pair's candidates (words, not a spec path)
RAISED = "verified limit at the required speed"  # and of a pair raised above it
REGION_TITLE = "Pass region of the speed and acceleration limits"
MARGINS_TITLE = "Margins of the dynamic requirements at the normative speed and acceleration"


@dataclasses.dataclass(frozen=True)
class _Cand:
    value: float
    source: str  # a spec path, or words
    derivation: str
    stated: bool
    derived_from: tuple[str, ...] = ()
    eligible: bool = True  # False: informative in the annex, never the requirement's value
    path: tuple = ()  # the spec path the requirement cites where ``source`` is words


@dataclasses.dataclass
class _Built:
    frame: str
    key: str
    cands: list[_Cand]
    gov: _Cand | None = None
    merged_into: str = ""  # the other frame's requirement that covers this one (then informative)
    covers: str = ""  # the covered frame's value, for this requirement's text


def limits_section(b, dyn, kin, reduced, verification=None, components=None) -> Section | None:
    """One requirement per quantity across frames: the most severe eligible candidate of each.

    ``verification``: the dynamics' VerificationResult (emaspec.analyses.verification), or None;
    ``components``: the component drivers (emaspec.analyses.components), or None.
    """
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
    v = verification if verification is not None and not verification.unresolved else None
    pair = v.limits if v is not None else None
    dyn_frame = None
    if dyn is not None and dyn.feasible:
        dyn_frame = "hinge" if spec.dynamics.at == "hinge" else "actuator"
        _dynamic_candidates(b, dyn, v, dyn_frame, add)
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
        filtered = _filter_words(b, reduced)
        ext = reduced.mission.extremes
        for key, loc in (
            ("max_load", ext.max_force),
            ("max_speed", ext.max_speed),
            ("max_acceleration", ext.max_acceleration),
        ):
            how = f"largest over the reduced mission{f' ({loc.phase})' if loc.phase else ''}"
            circular = key != "max_load" and filtered is not None
            if circular:
                # the filter bounds the profile's speed and acceleration: its extreme is no independent source
                how += (
                    f"; bounded by the filter's limits, not an independent source: the mission was filtered {filtered}"
                )
            add("actuator", key, _Cand(loc.value, "mission.profiles", how, False, eligible=not circular))
    paras: list[str] = []
    tables: list[Table] = []
    if pair is not None and dyn_frame is not None:
        words, margins = _normative_pair(b, dyn, v, dyn_frame, groups)
        paras += words
        tables += [margins] if margins is not None else []
    built = {
        (frame, key): _Built(frame, key, groups[(frame, key)])
        for frame in ("hinge", "actuator")
        for key in ids.LIMIT_KEYS
        if groups.get((frame, key))
    }
    for item in built.values():
        eligible = [c for c in item.cands if c.eligible] or item.cands
        # the most severe; a stated limit wins a tie (it is what the aircraft maker wrote)
        item.gov = eligible[0] if item.key == "travel" else max(eligible, key=lambda c: (c.value, c.stated))
    for key in ("max_load", "max_speed", "max_acceleration"):
        _one_shall(b, built, key)
    reqs = []
    for item in built.values():
        req = _limit_requirement(b, item, built)  # a covered frame's too: its candidates go to the annex
        if not item.merged_into:
            reqs.append(req)
        paras += _raised_words(b, item, built)
    wants_region = spec.document is not None and spec.document.requirements == "pass-region"
    if wants_region and pair is not None and dyn_frame is not None:
        region = _region_requirement(b, dyn, v, dyn_frame)
        if region is not None:
            reqs.append(region[0])
            tables.insert(0, region[1])
    reqs += part_limits(b, kin, components)
    if not reqs:
        return None
    return Section(
        "",
        "Transient limits",
        (
            "Rapid-degradation limits (paper section 2): one requirement per quantity across the hinge and "
            "actuator frames, the most severe of the stated limit, what the dynamic requirements need (as "
            "verified in the time domain) and what the hinge requirements need through the kinematics; the "
            "other candidates are in the derivation annex (section 6).",
            *paras,
        ),
        tuple(tables),
        requirements=tuple(reqs),
    )


def _dynamic_candidates(b, dyn, v, frame: str, add) -> None:
    """What the dynamic requirements need: the verified least pair where the verification ran, else the paper's bounds.

    The paper's bounds (eq 8-11) are informative where a verification ran: the saturated model
    can miss a requirement with them (paper figs 10, 11: optimistic).
    """
    pair = v.limits if v is not None else None
    missed = next((c.path for c in v.checks if not c.strict), None) if v is not None else None
    for drv in (dyn.max_speed, dyn.max_acceleration):
        if drv is None:
            continue
        cite = tuple(b.cite(drv.governed_by))
        if pair is None:
            add(frame, drv.name, _Cand(drv.value, drv.governed_by, drv.equation, False, cite))
            continue
        model = f"misses {b.cite_text(missed)}" if missed else "meets every dynamic requirement"
        how = f"{drv.equation}, the paper's bound; with the paper's bounds the saturated model (paper fig 7) {model}"
        add(frame, drv.name, _Cand(drv.value, drv.governed_by, how, False, cite, eligible=False))
    if pair is None:
        return
    for key, value, by in (
        ("max_speed", pair.speed, pair.speed_bounded_by),
        ("max_acceleration", pair.acceleration, pair.acceleration_bounded_by),
    ):
        bounded = by if by != "grid" else ""
        lower = f"; lower, it misses {b.cite_text(bounded)}" if bounded else ""
        how = (
            f"the least pair of the saturated model's pass region (paper fig 7), within the tolerances of a pass{lower}"
        )
        path = parse_path(bounded) if bounded else ("dynamics",)
        add(frame, key, _Cand(value, VERIFIED, how, False, tuple(b.cite(bounded)) if bounded else (), path=path))


def _filter_words(b, reduced) -> str | None:
    """How the reduced mission was filtered, where with finite limits: "with V and A at the hinge (note)"."""
    filtered = [p for p in reduced.profiles if p.adaptation.dynamics_filtered and p.adaptation.dynamic_filter]
    if not filtered or filtered[0].adaptation.dynamic_filter.speed_limit is None:
        return None
    f = filtered[0].adaptation.dynamic_filter
    hinge = filtered[0].provenance.at == "hinge"
    unit = "rad" if hinge or reduced.position_unit == "rad" else "m"
    where = "at the hinge" if hinge else "at the actuator"
    pair = f"{show(f.speed_limit, f'{unit}/s')} and {show(f.acceleration_limit, f'{unit}/s^2')}"
    return f"with {pair} {where} ({b.cite_paths(f.note)})"


def _normative_pair(b, dyn, v, frame: str, groups) -> list[str]:
    """Raise the dynamics' frame speed and acceleration until the model meets every requirement strictly.

    The floors are the most severe eligible candidates; where the model misses a requirement
    with them, a candidate of the raised value (emaspec.analyses.verification.normative_pair)
    joins the group and governs. Returns the section's paragraph on how they are stated.
    """
    from emaspec.analyses.verification import in_shown, normative_pair, shown_pair

    spec = b.spec
    unit = "rad" if frame == "hinge" or spec.actuator.motion == "rotary" else "m"
    floors = {}
    for key in ("max_speed", "max_acceleration"):
        eligible = [c for c in groups.get((frame, key), ()) if c.eligible]
        floors[key] = max(eligible, key=lambda c: (c.value, c.stated))
    vs, va = floors["max_speed"].value, floors["max_acceleration"].value
    found = normative_pair(spec, dyn, vs, va)
    speed_id, accel_id = ids.limit_id(spec, frame, "max_speed"), ids.limit_id(spec, frame, "max_acceleration")
    if found is None:
        return [
            f"No pair of limits at or above {show(vs, f'{unit}/s')} and {show(va, f'{unit}/s^2')} lets the "
            f"saturated model (paper fig 7) meet every dynamic requirement: {speed_id} and {accel_id} are not "
            "verified in the time domain."
        ], None
    why = f"with {show(vs, f'{unit}/s')} and {show(va, f'{unit}/s^2')} it misses {b.cite_text(found.missed)}"
    cite = tuple(b.cite(found.missed))
    path = parse_path(found.missed) if found.missed else ("dynamics",)
    # the values as the document shows them (four significant digits) are what a supplier builds to: rounded
    # up, and verified there (strictly), never rounded below what the model needs
    speed, accel, checks = shown_pair(spec, dyn, found, unit)
    rounded = (
        f"; the pair rounded up to the four significant digits shown ({show(speed, f'{unit}/s')} and "
        f"{show(accel, f'{unit}/s^2')}), with which it meets them strictly too"
    )
    hows = {}
    if "speed" in found.raised:
        hows["max_speed"] = (
            f"raised by a common factor until the saturated model meets every dynamic requirement strictly; {why}"
        )
    if found.raised:
        hows["max_acceleration"] = (
            f"the least acceleration with which the saturated model (paper fig 7) meets every dynamic requirement "
            f"strictly at {show(found.speed, f'{unit}/s')}; {why}"
        )
    for key, value, exact in (("max_speed", speed, found.speed), ("max_acceleration", accel, found.acceleration)):
        floor = floors[key]
        if key not in hows and value > floor.value:  # the floor itself, only rounded up
            u = shown_unit(show(floor.value, f"{unit}/s" if key == "max_speed" else f"{unit}/s^2"))
            hows[key] = (
                f"{_g(in_shown(floor.value, unit), 7)} {u} ({floor.derivation}) rounded up to the four "
                f"significant digits shown: with the pair {show(speed, f'{unit}/s')} and "
                f"{show(accel, f'{unit}/s^2')} the saturated model (paper fig 7) meets every dynamic requirement "
                "strictly"
            )
        elif key in hows and value > exact:
            hows[key] += rounded
        if key in hows:
            raised = key != "max_speed" or "speed" in found.raised or found.raised == ""
            cand_cite, cand_path = (cite, path) if found.raised and raised else (floor.derived_from, floor.path)
            groups[(frame, key)].append(_Cand(value, RAISED, hows[key], False, cand_cite, path=cand_path))
    rounded_up = speed > found.speed or accel > found.acceleration
    least = (
        found.raised == ""
        and not rounded_up
        and floors["max_speed"].source == floors["max_acceleration"].source == VERIFIED
    )
    simulated = [c for c in checks if c.method == "simulated"] or list(checks)
    margin = min(simulated, key=_relative)
    what = (
        "the least pair of limits with which the saturated model (paper fig 7) meets every dynamic requirement"
        if least
        else "a pair of limits with which the saturated model (paper fig 7) meets every dynamic requirement"
    )
    pair_words = f"{show(speed, f'{unit}/s')} and {show(accel, f'{unit}/s^2')}"
    paras = [
        f"{speed_id} and {accel_id} ({pair_words}) are {what} strictly, at or above every other source's value: "
        f"with no tolerance of the simulation, the least margin of a simulated requirement is "
        f'{_margin_words(b, margin)} (every margin in table "{MARGINS_TITLE}"). They are capability minima: the '
        "pass region is not monotone (more speed with too little acceleration overshoots), so compliance with "
        "the dynamic requirements (steps, harmonic table) is verified by test with the supplier's own speed and "
        "acceleration limits."
    ]
    return paras, _margins_table(b, checks)


def _margins_table(b, checks) -> Table:
    """Every dynamic requirement's least margin at the normative pair: one row a requirement (its worst point)."""
    worst: dict[str, object] = {}
    for c in checks:
        if c.path not in worst or _relative(c) < _relative(worst[c.path]):
            worst[c.path] = c
    rows = []
    for path, c in worst.items():
        unit = _check_unit(c.quantity)
        at = f" at {_g(c.frequency)} Hz" if c.frequency is not None else ""
        rows.append(
            (
                ", ".join(b.cite(path)) or path,
                f"{_check_value(c.simulated, unit)}{at}",
                _check_value(c.limit, unit),
                _relative_words(c),
                c.method,
            )
        )
    return Table(
        MARGINS_TITLE,
        ("requirement", "saturated model", "limit", "margin", "method"),
        tuple(rows),
        informative=True,
    )


def _relative_words(c) -> str:
    """A margin relative to its limit, in %; an exact (linear) check within rounding of its bound: on it."""
    rel = _relative(c)
    return "0 % (on its bound)" if c.method == "linear" and abs(rel) < 1e-9 else show(rel, "%")


def _check_unit(quantity: str) -> str:
    return {"response_time": "s", "phase": "rad", "overshoot": "%", "gain": "dB"}[quantity]


def _check_value(x: float, unit: str) -> str:
    if unit == "dB":
        return f"{_g(20 * math.log10(x), 4)} dB" if x > 0 else "-inf dB"
    return show(x, unit)


def _relative(c) -> float:
    """A check's margin relative to its limit [-] (absolute for a limit of zero)."""
    return c.margin / abs(c.limit) if c.limit else c.margin


def _margin_words(b, c) -> str:
    """``c``'s margin in the document's words: "0.0101 % on TVC-01-STEP-4-TIME (0.5709 s against 0.571 s)"."""
    unit = _check_unit(c.quantity)
    return (
        f"{_relative_words(c)} on {b.cite_text(c.path)} "
        f"({_check_value(c.simulated, unit)} against {_check_value(c.limit, unit)})"
    )


def _one_shall(b, built: dict, key: str) -> None:
    """One shall per quantity across frames: the requirement the other frame's candidate shows to cover it.

    The actuator's candidate from the hinge limit (through the kinematics) either governs the
    actuator's requirement (then the hinge's covers it: the actuator's is informative) or
    not (then the actuator's covers the hinge's: the hinge's is informative).
    """
    hinge, actuator = built.get(("hinge", key)), built.get(("actuator", key))
    if hinge is None or actuator is None:
        return
    through = next((c for c in actuator.cands if c.source == f"limits.hinge.{key}"), None)
    if through is None:
        return
    spec = b.spec
    unit = _unit(spec, "actuator", key)
    hunit = _unit(spec, "hinge", key)
    if actuator.gov is through:
        actuator.merged_into = ids.limit_id(spec, "hinge", key)
        hinge.covers = f"{show(through.value, unit)} at the actuator output ({through.derivation})"
    else:
        hinge.merged_into = ids.limit_id(spec, "actuator", key)
        actuator.covers = f"{show(hinge.gov.value, hunit)} at the hinge ({_cand_words(b, hinge.gov)})"


def _cand_words(b, c: _Cand) -> str:
    return "stated" if c.stated else b.cite_text(c.source)


def _unit(spec, frame: str, key: str) -> str:
    rotary = frame == "hinge" or spec.actuator.motion == "rotary"
    position = "rad" if rotary else "m"
    return {
        "max_load": "N*m" if rotary else "N",
        "stall_load": "N*m" if rotary else "N",
        "max_speed": f"{position}/s",
        "max_acceleration": f"{position}/s^2",
        "travel": position,
    }[key]


def _raised_words(b, item: _Built, built: dict) -> list[str]:
    """The paragraph saying a stated limit was raised, and why, where the requirement takes another value."""
    stated = next((c for c in item.cands if c.stated), None)
    gov = item.gov
    if item.key == "travel" or stated is None or gov is stated or gov.value <= stated.value:
        return []
    unit = _unit(b.spec, item.frame, item.key)
    rid = item.merged_into or ids.limit_id(b.spec, item.frame, item.key)
    src = f"limits.{item.frame}.{item.key}"
    return [
        f"The stated {src} of {show(stated.value, unit)} is raised to {show(gov.value, unit)} ({rid}): "
        f"{_source_words(b, gov)} ({gov.derivation})."
    ]


def _source_words(b, c: _Cand) -> str:
    if c.source in (VERIFIED, RAISED):
        return "the verified limit"
    if c.source == "mission.profiles":
        return "the mission's extreme"
    return f"from {b.cite_text(c.source)}"


def _limit_requirement(b, item: _Built, built: dict) -> Requirement:
    spec = b.spec
    frame, key, cands, gov = item.frame, item.key, item.cands, item.gov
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
        item.gov = gov
        si_unit, verification, quantity = position, "inspection", f"travel at the {place}"
        severity = +1
    else:
        words, what = _LIMIT_TEXT[key]
        unit = _unit(spec, frame, key)
        value = gov.value
        shown, bound = show(value, unit), "at least"
        covers = f", which covers {item.covers}" if item.covers else ""
        text = f"The actuator shall {words} {shown} {who}{covers}."
        si_unit, verification, quantity, severity = unit, "test", f"{what} at the {place}", +1
    others = [c for c in cands if c is not gov]
    if gov.stated:
        rationale = "Stated by the aircraft maker."
    elif gov.source in (VERIFIED, RAISED):
        # the derived model is a subsection of the dynamic performance, whose number depends on the sections
        # before it (3.1 without an interfaces section, 3.2 with one): named by its titles
        rationale = f"The verified limit: {gov.derivation} (Dynamic performance, Derived model)."
    else:
        rationale = f"Derived from {b.cite_text(gov.source)} ({gov.derivation})."
    if others:
        rationale += f" It covers {len(others)} other candidate{'s' * (len(others) > 1)} (derivation annex)."
    path = ("limits", frame, key) if gov.stated else (gov.path or parse_path(gov.source))
    governs = ids.limit_id(spec, *_other(frame), key) if item.merged_into else rid
    merged = {ids.limit_id(spec, x.frame, x.key) for x in built.values() if x.merged_into}
    for c in cands:
        cvalue = (
            f"{show(c.value[0], position)} to {show(c.value[1], position)}"
            if isinstance(c.value, tuple)
            else show(c.value, si_unit)
        )
        # a covered frame's limit has no requirement of its own: named by its path, never by its identifier
        source = c.source
        if not c.stated and set(b.cite(c.source)) & merged:
            source = f"stated at the {'hinge' if c.source.startswith('limits.hinge.') else 'actuator'}: {c.source}"
        b.candidates.append(
            Candidate(
                f"{rid}.{re.sub(r'[^A-Za-z0-9_.-]+', '-', c.source).strip('-')}",
                governs,
                quantity,
                cvalue,
                source,
                c.derivation,
                c is gov and not item.merged_into,
                informative=not c.eligible and c is not gov,
            )
        )
    req = b.req(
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
        derived_from=tuple(x for x in gov.derived_from if x not in merged),
    )
    return req


def _other(frame: str) -> tuple[str]:
    return ("actuator",) if frame == "hinge" else ("hinge",)


def _region_requirement(b, dyn, v, frame: str) -> tuple[Requirement, Table] | None:
    """``document.requirements: pass-region``: the pass region as a joint requirement, and its table.

    Per speed limit V of the map's quarter-octave columns where some acceleration passes: the
    acceleration limits A with which the model meets every requirement, as ranges of rows of
    the map (emaspec.analyses.pass_region), each range's least A raised until it passes strictly
    (raise_until_strict); the last row's ranges hold above it (the map reaches the linear corner).
    """
    import numpy as np

    from emaspec.analyses.simulated import Simulator
    from emaspec.analyses.verification import raise_until_strict

    region = v.region
    if region is None:
        return None
    spec = b.spec
    unit = "rad" if frame == "hinge" or spec.actuator.motion == "rotary" else "m"
    together = region.together
    sim = Simulator(spec, dyn)
    speeds, accels = region.speeds, region.accelerations
    cols = [i for i in range(0, len(speeds), 2) if together[:, i].any() and speeds[i] > v.limits.speed]
    # the least pair's own row first (the grid's first passing column can lie above its speed), its
    # acceleration raised until it passes strictly, as every row's least
    first = raise_until_strict(sim, v.limits.speed, v.limits.acceleration, (False, True))
    least = f"at least {show(first[1] if first else v.limits.acceleration, f'{unit}/s^2')}"
    rows = [(show(v.limits.speed, f"{unit}/s"), least)]
    last = rows[0]
    for i in cols:
        ranges = []
        j = 0
        col = together[:, i]
        while j < len(col):
            if not col[j]:
                j += 1
                continue
            k = j
            while k + 1 < len(col) and col[k + 1]:
                k += 1
            found = raise_until_strict(sim, speeds[i], accels[j], (False, True))
            lo = found[1] if found is not None else accels[j]
            if k == len(col) - 1:
                ranges.append(f"at least {show(lo, f'{unit}/s^2')}")
            else:
                ranges.append(f"{show(lo, f'{unit}/s^2')} to {show(accels[k], f'{unit}/s^2')}")
            j = k + 1
        cells = "; ".join(ranges)
        if last is not None and cells == last[1] and i != cols[-1]:
            continue
        rows.append((show(speeds[i], f"{unit}/s"), cells))
        last = rows[-1]
    if not rows:
        return None
    rid = ids.limit_id(spec, frame, "max_speed") + "-REGION"
    where = "at the hinge" if frame == "hinge" else "at its output"
    top = show(float(np.max(speeds[cols])), f"{unit}/s")
    text = (
        f"The actuator's speed limit and acceleration limit {where} shall be a pair that table "
        f'"{REGION_TITLE}" admits: at a speed limit of a row, an acceleration limit in one of its ranges; between '
        f"two rows, in a range of each; above {top}, in a range of the last row."
    )
    rationale = (
        "The saturated model (paper fig 7) meets every dynamic requirement with these pairs of limits, and "
        "misses one outside them (the pass region is not monotone); mapped on a grid of an eighth of an octave, "
        "each range's least acceleration simulated strictly."
    )
    req = b.req(
        rid,
        ("dynamics",),
        text,
        "",
        "",
        "",
        rationale,
        "analysis",
        "saturated model (paper fig 7), pass region",
        quantity=f"speed and acceleration limits {where.replace('its output', 'the actuator output')}",
        derived_from=tuple(dict.fromkeys(r for path in region.requirements for r in b.cite(path))),
    )
    columns = ("speed limit", "acceleration limits that meet every dynamic requirement")
    return req, Table(REGION_TITLE, columns, tuple(rows))


def part_limits(b, kin, components=None) -> list[Requirement]:
    """The transmission's part limits against the transient load (paper section 2; emaspec.analyses.strength)."""
    from emaspec.analyses.strength import analyse_strength

    result = analyse_strength(b.spec, kin)
    if result is None:
        return []
    # the load's requirement by its identifier: a shall sentence carries IDs, its spec path is in the trace annex
    load = f"{show(result.load.value, 'N')} ({b.cite_text(path_text(result.load.source))})"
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
    # the column's buckling has one shall: the component driver's (emaspec.report.components, S times the
    # transient load), which names the stated buckling load and its margin; not a second one here
    column = components is not None and components.get("screw_buckling") is not None
    for part in result.parts:
        if part.name == "buckling" and column:
            continue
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
