"""Spec + drivers + reduced profiles -> the document model (no rendering here).

Sections follow the MIL-STD-961 outline; a section whose inputs the spec lacks is left
out, never filled with a placeholder. Every requirement is one "shall" sentence with its
value, bound, rationale, verification method, the spec line it comes from and the
derivation behind it. Requirement IDs: the spec's ``id:`` where given, else derived from
the requirement's own content (a hash of what it requires, not of its list index), so
inserting another requirement changes no other ID.
"""

from __future__ import annotations

import hashlib
import math
import os
import time

from emaspec import __version__
from emaspec.analyses.constraints import parse_path, path_text
from emaspec.report import document_figures as dfig
from emaspec.report.display import _g, show
from emaspec.report.model import Document, Requirement, Section, Table
from emaspec.spec.model import Spec


class _Builder:
    def __init__(self, spec: Spec, source, file: str) -> None:
        self.spec, self.source, self.file = spec, source, file
        self.used: set[str] = set()
        self.prefix = spec.actuator.id

    def rid(self, kind: str, content: tuple, given: str | None = None) -> str:
        """A stable requirement ID: the spec's own, else the actuator id, a kind and a content hash."""
        if given:
            ident = given if given not in self.used else f"{self.prefix}-{kind}-{given}"
        else:
            canon = repr(tuple(_canon(c) for c in content)).encode()
            ident = f"{self.prefix}-{kind}-{hashlib.sha256(canon).hexdigest()[:8]}"
        n, base = 2, ident
        while ident in self.used:  # identical content twice: the second gets a suffix
            ident, n = f"{base}-{n}", n + 1
        self.used.add(ident)
        return ident

    def line(self, path: tuple) -> int:
        return self.source.value(path).line if self.source else 0

    def req(
        self,
        kind,
        content,
        path,
        text,
        value,
        unit,
        bound,
        rationale,
        verification,
        derivation,
        given=None,
        test_profile="",
    ) -> Requirement:
        return Requirement(
            self.rid(kind, content, given),
            text,
            value,
            unit,
            bound,
            rationale,
            verification,
            path_text(path),
            self.line(path),
            derivation,
            test_profile,
        )


def _canon(x):
    return float(f"{x:.12g}") if isinstance(x, float) else x


def document_date() -> str:
    """The document's date: SOURCE_DATE_EPOCH (reproducible builds) as an ISO date, else empty."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if not epoch:
        return ""
    try:
        return time.strftime("%Y-%m-%d", time.gmtime(int(epoch)))
    except (ValueError, OverflowError):
        return ""


def build_document(
    spec: Spec, source, spec_file: str, spec_sha256: str, drivers=None, reduced=None, figures: bool = True
) -> Document:
    """The document of one spec. ``drivers``: an emaspec.runner.DriversReport; ``reduced``: a ReducedDocument."""
    b = _Builder(spec, source, spec_file)
    dyn = drivers.dynamics if drivers else None
    kin = drivers.kinematics if drivers else None
    arch = drivers.architecture if drivers else None
    requirements_sections = [
        s
        for s in (
            _interfaces(b, kin, figures),
            _dynamics(b, dyn, drivers.verification if drivers else None, figures),
            _limits(b, kin),
            _mission(b, reduced, figures),
            _endurance(b),
        )
        if s is not None
    ]
    numbered = tuple(_renumber(s, f"3.{i + 1}") for i, s in enumerate(requirements_sections))
    draft = Document(
        title=f"{spec.actuator.name} ({spec.actuator.id}) — requirements specification",
        actuator_id=spec.actuator.id,
        spec_file=spec_file,
        spec_sha256=spec_sha256,
        emaspec_version=__version__,
        date=document_date(),
        sections=(),
    )
    sections = [
        _scope(spec),
        _applicable(spec_file, reduced),
        Section(
            "3",
            "Requirements",
            (
                'Each requirement below is one sentence with "shall"; its identifier is '
                "stable across revisions that do not change it.",
            ),
            subsections=numbered,
        ),
    ]
    reqs = [r for s in numbered for x in s.walk() for r in x.requirements]
    sections.append(_verification(reqs))
    sections.append(_notes(b, dyn, kin, arch, reduced, reqs, figures))
    return Document(**{**draft.__dict__, "sections": tuple(sections)})


def _renumber(s: Section, number: str) -> Section:
    subs = tuple(_renumber(x, f"{number}.{i + 1}") for i, x in enumerate(s.subsections))
    return Section(number, s.title, s.paragraphs, s.tables, s.figures, s.requirements, subs)


# ---- 1, 2 ----------------------------------------------------------------------------------


def _scope(spec: Spec) -> Section:
    a = spec.actuator
    text = [
        f"This specification states the requirements of the {a.name} ({a.id}), a {a.motion} "
        "electromechanical actuator, for its supplier."
    ]
    if a.description:
        text.append(a.description)
    text.append(
        "It was compiled by emaspec from the aircraft maker's requirement spec; mission profiles enter it "
        "only as equivalent simplified profiles, never as recorded samples."
    )
    return Section("1", "Scope", tuple(text))


def _applicable(spec_file: str, reduced) -> Section:
    rows = [
        ("Requirement spec", spec_file),
        (
            "Method",
            "Mission profiles analysis: guidelines to aircraft "
            "actuators new technology specification (the emaspec paper)",
        ),
    ]
    if reduced is not None:
        for p in reduced.profiles:
            rows.append(
                (
                    f"Mission profile {p.id}",
                    f"{p.provenance.samples} samples, {show(p.provenance.duration, 's')}, "
                    f"{p.provenance.count} occurrences over the life (reduced; not attached)",
                )
            )
    return Section("2", "Applicable documents", (), (Table("Documents", ("document", "identification"), tuple(rows)),))


# ---- 3.x requirements ----------------------------------------------------------------------


def _interfaces(b: _Builder, kin, figures: bool) -> Section | None:
    k = b.spec.kinematics
    if k is None:
        return None
    mech = k.mechanism
    m = getattr(k, mech)
    paras = [f"The actuator drives the control surface through a {mech.replace('_', '-')} mechanism."]
    rows = []
    rng = getattr(m, "hinge_range", None)
    if rng:
        rows.append(("Hinge range", f"{show(rng[0], 'rad')} to {show(rng[1], 'rad')}"))
    for key, unit in (
        ("arm", "m"),
        ("arm_angle", "rad"),
        ("initial_length", "m"),
        ("initial_angle", "rad"),
        ("crank", "m"),
        ("coupler", "m"),
        ("rocker", "m"),
        ("ground", "m"),
        ("crank_angle", "rad"),
        ("ratio", "-"),
    ):
        v = getattr(m, key, None)
        if v is not None:
            rows.append((key.replace("_", " "), show(v, unit)))
    if getattr(m, "actuator_pivot", None):
        rows.append(("actuator pivot", f"({show(m.actuator_pivot[0], 'm')}, {show(m.actuator_pivot[1], 'm')})"))
    reqs = []
    figs = []
    if kin is not None:
        if kin.min_transmission:
            paras.append(
                f"Over the hinge range the transmission angle stays above {show(kin.min_transmission[0], 'rad')}"
                f" (at {show(kin.min_transmission[1], 'rad')})."
            )
        path = ("kinematics", mech, "hinge_range")
        for d in kin.drivers:
            if d.name == "actuator_stroke":
                reqs.append(
                    b.req(
                        "STROKE",
                        (d.value,),
                        path,
                        f"The actuator shall provide a stroke of at least {show(d.value, d.unit)} over the "
                        "hinge range.",
                        show(d.value, d.unit),
                        d.unit,
                        "at least",
                        "The hinge range carried through the mechanism.",
                        "inspection",
                        "paper eq 13-16 (exact geometry)",
                    )
                )
        if figures and mech == "three_bar" and b.spec.limits and b.spec.limits.hinge:
            fig = dfig.ratio_window_figure(b.spec, kin)
            if fig:
                figs.append(fig)
    return Section(
        "",
        "Interfaces and kinematics",
        tuple(paras),
        (Table("Mechanism", ("parameter", "value"), tuple(rows)),),
        tuple(figs),
        tuple(reqs),
    )


def _db(g: float) -> str:
    return f"{_g(20 * math.log10(g), 3)} dB"


def _dynamics(b: _Builder, dyn, verification, figures: bool) -> Section | None:
    d = b.spec.dynamics
    if d is None or (d.harmonic is None and not d.steps):
        return None
    unit = "rad" if d.at == "hinge" or b.spec.actuator.motion == "rotary" else "m"
    where = "surface deflection" if d.at == "hinge" else "actuator output"
    subs = []
    if d.harmonic:
        h = d.harmonic
        reqs, rows = [], []
        for i, band in enumerate(h.bands):
            base = ("dynamics", "harmonic", "bands", i)
            span = f"between {_g(band.from_)} Hz and {_g(band.to)} Hz"
            cells = [f"{_g(band.from_)}–{_g(band.to)} Hz", "", "", "", ""]
            for part, bounds in (("gain", band.gain), ("phase", band.phase)):
                if bounds is None:
                    continue
                for bound, word in (("min", "at least"), ("max", "at most")):
                    v = getattr(bounds, bound)
                    if v is None:
                        continue
                    shown = _db(v) if part == "gain" else show(v, "rad")
                    cells[1 + (0 if part == "gain" else 2) + (0 if bound == "min" else 1)] = shown
                    given = f"{band.id}-{part}-{bound}" if band.id else None
                    reqs.append(
                        b.req(
                            f"BODE-{part.upper()}-{bound.upper()}",
                            (band.from_, band.to, h.amplitude, v),
                            (*base, part, bound),
                            f"For a sine demand of amplitude {show(h.amplitude, unit)} {span}, "
                            f"the {part} of the {where} "
                            f"shall be {word} {shown}.",
                            shown,
                            "dB" if part == "gain" else "deg",
                            word,
                            "Closed-loop harmonic performance stated by the aircraft maker (Bode table).",
                            "test",
                            "stated",
                            given,
                        )
                    )
            rows.append(tuple(cells))
        table = Table(
            f"Harmonic performance, demand amplitude {show(h.amplitude, unit)}",
            ("band", "gain min", "gain max", "phase min", "phase max"),
            tuple(rows),
        )
        figs = []
        if figures and dyn is not None:
            figs = dfig.dynamic_figures(b.spec, dyn, unit, harmonic=True)
        subs.append(Section("", "Harmonic response", (), (table,), tuple(figs), tuple(reqs)))
    if d.steps:
        reqs, rows = [], []
        for i, s in enumerate(d.steps):
            base = ("dynamics", "steps", i)
            step = f"For a step demand of the {where} from {show(s.from_, unit)} to {show(s.to, unit)}"
            rows.append(
                (
                    f"{show(s.from_, unit)} → {show(s.to, unit)}",
                    show(s.response_time, "s"),
                    show(s.overshoot, "%") if s.overshoot is not None else "—",
                )
            )
            reqs.append(
                b.req(
                    "STEP-TIME",
                    (s.from_, s.to, s.response_time),
                    (*base, "response_time"),
                    f"{step}, the output shall enter and stay within 95 % to 105 % of the step within "
                    f"{show(s.response_time, 's')}.",
                    show(s.response_time, "s"),
                    "s",
                    "at most",
                    "5 % response time (paper 4.1.1).",
                    "test",
                    "stated",
                    f"{s.id}-time" if s.id else None,
                )
            )
            if s.overshoot is not None:
                reqs.append(
                    b.req(
                        "STEP-OVERSHOOT",
                        (s.from_, s.to, s.overshoot),
                        (*base, "overshoot"),
                        f"{step}, the overshoot shall be at most {show(s.overshoot, '%')} of the step.",
                        show(s.overshoot, "%"),
                        "%",
                        "at most",
                        "Step overshoot.",
                        "test",
                        "stated",
                        f"{s.id}-overshoot" if s.id else None,
                    )
                )
        table = Table("Step response", ("step", "response time", "overshoot"), tuple(rows))
        pair = verification.limits if verification is not None else None
        limits = (pair.speed, pair.acceleration) if pair is not None else None
        figs = dfig.dynamic_figures(b.spec, dyn, unit, harmonic=False, limits=limits) if figures and dyn else []
        subs.append(Section("", "Step response", (), (table,), tuple(figs), tuple(reqs)))
    if dyn is not None and dyn.feasible:
        subs.append(_derived(b, dyn, verification, unit, figures))
    return Section("", "Dynamic performance", (), subsections=tuple(subs))


def _derived(b: _Builder, dyn, verification, unit, figures: bool = True) -> Section:
    rows, reqs = [], []
    for drv, unit_of in (
        (dyn.natural_frequency, "wn"),
        (dyn.damping, "-"),
        (dyn.max_speed, f"{unit}/s"),
        (dyn.max_acceleration, f"{unit}/s^2"),
    ):
        if drv is None:
            continue
        cands = "; ".join(
            ("**" if c.source == drv.governed_by else "")
            + f"{c.source}: {show(c.value, unit_of)}"
            + ("**" if c.source == drv.governed_by else "")
            for c in drv.candidates
        )
        rows.append((drv.name.replace("_", " "), show(drv.value, unit_of), drv.governed_by, cands))
        if drv.name in ("max_speed", "max_acceleration"):
            what = "speed" if drv.name == "max_speed" else "acceleration"
            path = parse_path(drv.governed_by)
            reqs.append(
                b.req(
                    f"DRV-{what.upper()}",
                    (drv.value,),
                    path,
                    f"The actuator shall reach {'a' if what == 'speed' else 'an'} {what} of at least "
                    f"{show(drv.value, unit_of)}.",
                    show(drv.value, unit_of),
                    unit_of,
                    "at least",
                    f"The most severe of the dynamic requirements ({drv.governed_by}) by the paper's "
                    f"optimistic bounds.",
                    "analysis",
                    drv.equation,
                )
            )
    paras = [
        "The dynamic requirements are met by the second-order model below (paper 4.1); the governing "
        "requirement of each figure is in bold among its candidates."
    ]
    figs = ()
    if verification is not None and not verification.unresolved:
        paras.append(_verified_limits(verification, unit))
        if figures:
            figs = tuple(f for f in (dfig.pass_region_figure(verification, unit, verification.stated),) if f)
    return Section(
        "",
        "Derived model",
        tuple(paras),
        (Table("Derived figures", ("figure", "value", "governed by", "candidates"), tuple(rows)),),
        figs,
        requirements=tuple(reqs),
    )


_LIMIT_TEXT = {
    "max_load": ("move a load of at least", "Largest load to move."),
    "max_speed": ("reach a speed of at least", "Largest speed."),
    "max_acceleration": ("reach an acceleration of at least", "Largest acceleration."),
    "stall_load": ("hold a load of at least", "Load held at zero speed."),
}


def _limits(b: _Builder, kin) -> Section | None:
    limits = b.spec.limits
    if limits is None and not (kin and kin.drivers):
        return None
    reqs = []
    for frame in ("hinge", "actuator"):
        section = getattr(limits, frame) if limits else None
        if section is None:
            continue
        rotary = frame == "hinge" or b.spec.actuator.motion == "rotary"
        units = {
            "max_load": "N*m" if rotary else "N",
            "stall_load": "N*m" if rotary else "N",
            "max_speed": "rad/s" if rotary else "m/s",
            "max_acceleration": "rad/s^2" if rotary else "m/s^2",
        }
        who = "at the hinge" if frame == "hinge" else "at its output"
        for key, (words, why) in _LIMIT_TEXT.items():
            v = getattr(section, key)
            if v is not None:
                reqs.append(
                    b.req(
                        f"LIM-{frame.upper()}-{key.upper()}",
                        (v,),
                        ("limits", frame, key),
                        f"The actuator shall {words} {show(v, units[key])} {who}.",
                        show(v, units[key]),
                        units[key],
                        "at least",
                        why + " Stated by the aircraft maker.",
                        "test",
                        "stated",
                    )
                )
        if section.travel:
            u = "rad" if rotary else "m"
            lo, hi = section.travel
            reqs.append(
                b.req(
                    f"LIM-{frame.upper()}-TRAVEL",
                    (lo, hi),
                    ("limits", frame, "travel"),
                    f"The actuator shall travel from {show(lo, u)} to {show(hi, u)} {who}.",
                    f"{show(lo, u)} to {show(hi, u)}",
                    u,
                    "",
                    "Travel.",
                    "inspection",
                    "stated",
                )
            )
    for d in kin.drivers if kin else ():
        if d.name == "actuator_stroke":
            continue
        what = {
            "actuator_max_force": "deliver a load",
            "actuator_max_speed": "reach a speed",
            "actuator_max_acceleration": "reach an acceleration",
        }[d.name]
        reqs.append(
            b.req(
                f"ACT-{d.name.upper()}",
                (d.value,),
                parse_path(d.governed_by),
                f"The actuator shall {what} of at least {show(d.value, d.unit)} at its output "
                f"(the hinge requirement {d.governed_by} at a deflection of {show(d.at_deflection, 'rad')}).",
                show(d.value, d.unit),
                d.unit,
                "at least",
                "Carried from the hinge by the kinematics.",
                "analysis",
                d.equation,
            )
        )
    if not reqs:
        return None
    return Section(
        "",
        "Transient limits",
        (
            "Rapid-degradation limits (paper section 2), stated directly or carried "
            "from the hinge through the kinematics.",
        ),
        requirements=tuple(reqs),
    )


def _mission(b: _Builder, reduced, figures: bool) -> Section | None:
    if reduced is None:
        return None
    m = reduced.mission
    pu, lu = reduced.position_unit, reduced.load_unit
    reqs, paras, tables, figs = [], [], [], []
    paras.append(
        f"The mission over the life ({m.life_count} flights) is represented by the equivalent simplified "
        "profiles below: they cause the same rolling fatigue and the same motor overheat as the recorded "
        "flights, which are not supplied."
    )
    path = ("mission", "profiles")
    law = f"j = {_g(m.fatigue.j)}, k = {_g(m.fatigue.k)}"
    if m.equivalent_two_level is not None:
        tl, s = m.equivalent_two_level, m.equivalent_sine
        paras.append(
            f"No sinusoidal motion inside the stroke the mission used ({show(m.extremes.stroke_used, pu)}) spreads "
            f"its rolling fatigue as the mission does (its damage lies nearer the stroke's ends): the equivalent "
            f"profile is the two-level one, a sine at each end of the stroke (the nearest sine, amplitude "
            f"{show(s.amplitude, pu)} about {show(s.centre, pu)}, would leave its damage band at "
            f"{show(s.proof.band_obtained[1], pu)} either side instead of {show(s.proof.band_target[1], pu)})."
        )
        levels = " and ".join(
            f"{_g(x.cycles)} cycles of amplitude {show(x.amplitude, pu)} about {show(x.centre, pu)}" for x in tl.levels
        )
        reqs.append(
            b.req(
                "MIS-FATIGUE",
                (*((x.centre, x.amplitude, x.cycles) for x in tl.levels), tl.frequency, tl.load),
                path,
                f"The actuator shall withstand a {_g(tl.frequency)} Hz sinusoidal motion under a constant load of "
                f"{show(tl.load, lu)}: {levels}.",
                f"{_g(tl.cycles)} cycles",
                "-",
                "at least",
                f"Same rolling-fatigue damage ({law}) over the life as the mission, and the same damage band over "
                f"the stroke; proof ratio {_g(tl.proof.ratio, 6)}.",
                "test",
                "paper eq 17-18, 4.4.2",
                test_profile="equivalent_two_level_1.csv, equivalent_two_level_2.csv",
            )
        )
    elif m.equivalent_sine is not None:
        s = m.equivalent_sine
        reqs.append(
            b.req(
                "MIS-FATIGUE",
                (s.centre, s.amplitude, s.frequency, s.load, s.cycles),
                path,
                f"The actuator shall withstand {_g(s.cycles)} cycles of a {_g(s.frequency)} Hz sinusoidal "
                f"motion of amplitude {show(s.amplitude, pu)} about {show(s.centre, pu)} under a constant "
                f"load of {show(s.load, lu)}.",
                f"{_g(s.cycles)} cycles",
                "-",
                "at least",
                f"Same rolling-fatigue damage ({law}) over the life as the mission; proof ratio "
                f"{_g(s.proof.ratio, 6)}.",
                "test",
                "paper eq 17-18, 4.4.2",
                test_profile="equivalent_sine.csv",
            )
        )
    if m.equivalent_step is not None:
        st = m.equivalent_step
        reqs.append(
            b.req(
                "MIS-THERMAL",
                (st.load, st.duration),
                path,
                f"The actuator shall hold a stall load of {show(st.load, lu)} for {show(st.duration, 's')} "
                "from cold without exceeding its thermal limits.",
                show(st.load, lu),
                lu,
                "at least",
                f"Same worst overheat as the mission ({st.governing_model}); {show(st.share_of_max, '%')} "
                "of the peak load.",
                "test",
                "paper eq 20-22, 4.6.2",
                test_profile="equivalent_step.csv",
            )
        )
    ext = m.extremes
    tables.append(
        Table(
            "Mission extremes at the actuator",
            ("figure", "value", "when", "phase"),
            (
                (
                    "largest load",
                    show(ext.max_force.value, lu),
                    show(ext.max_force.time, "s"),
                    ext.max_force.phase or "",
                ),
                (
                    "largest speed",
                    show(ext.max_speed.value, f"{pu}/s"),
                    show(ext.max_speed.time, "s"),
                    ext.max_speed.phase or "",
                ),
                (
                    "largest acceleration",
                    show(ext.max_acceleration.value, f"{pu}/s^2"),
                    show(ext.max_acceleration.time, "s"),
                    ext.max_acceleration.phase or "",
                ),
                ("stroke used", show(ext.stroke_used, pu), "", ""),
            ),
        )
    )
    tables.append(
        Table(
            "Damage over the life (paper eq 17-18)",
            ("integral", "Q+", "Q-"),
            (
                (
                    f"rolling fatigue (j = {_g(m.fatigue.j)}, k = {_g(m.fatigue.k)})",
                    _g(m.fatigue.q_plus),
                    _g(m.fatigue.q_minus),
                ),
                (f"wear (j = {_g(m.wear.j)}, k = {_g(m.wear.k)})", _g(m.wear.q_plus), _g(m.wear.q_minus)),
            ),
        )
    )
    if m.severe_points is not None and m.severe_points.force:
        sp = m.severe_points
        # the heaviest first: the points a motor is most likely sized on (all are in the reduced document)
        points = sorted(zip(sp.acceleration, sp.force, sp.speed, strict=True), key=lambda p: (-abs(p[1]), -abs(p[0])))
        rows = tuple(
            (str(i + 1), show(a, f"{pu}/s^2"), show(f, lu), show(v, f"{pu}/s"))
            for i, (a, f, v) in enumerate(points[:40])
        )
        tables.append(
            Table(
                f"Severe points for motor checks (Pareto fronts, paper eq 19; the {len(rows)} of largest load "
                f"of {len(points)})",
                ("#", "acceleration", "load", "speed"),
                rows,
            )
        )
    if figures:
        figs = dfig.mission_figures(reduced)
    return Section("", "Mission profiles", tuple(paras), tuple(tables), tuple(figs), tuple(reqs))


def _endurance(b: _Builder) -> Section | None:
    e = b.spec.endurance
    if e is None:
        return None
    reqs = []
    if e.life_flights:
        reqs.append(
            b.req(
                "LIFE-FLIGHTS",
                (e.life_flights,),
                ("endurance", "life_flights"),
                f"The actuator shall reach a life of {e.life_flights} flights.",
                str(e.life_flights),
                "flights",
                "at least",
                "Stated life.",
                "analysis",
                "stated",
            )
        )
    if e.life_hours:
        reqs.append(
            b.req(
                "LIFE-HOURS",
                (e.life_hours,),
                ("endurance", "life_hours"),
                f"The actuator shall reach a life of {_g(e.life_hours / 3600)} operating hours.",
                f"{_g(e.life_hours / 3600)} h",
                "h",
                "at least",
                "Stated life.",
                "analysis",
                "stated",
            )
        )
    paras = (
        f"Damage is counted with the rolling-fatigue exponents j = {_g(e.fatigue.j)}, k = {_g(e.fatigue.k)} and "
        f"the wear exponents j = {_g(e.wear.j)}, k = {_g(e.wear.k)} (paper eq 17).",
    )
    return Section("", "Endurance", paras, requirements=tuple(reqs)) if reqs else None


# ---- 4, 6 ------------------------------------------------------------------------------------


def _filtered(reduced) -> str:
    """How the recorded profiles were adapted: through the model, with which limits, or as recorded."""
    filtered = [p for p in reduced.profiles if p.adaptation.dynamics_filtered]
    if not filtered:
        return (
            "Recorded profiles were used as recorded, not filtered through the dynamic model, for their "
            "damage and overheat."
        )
    f = filtered[0].adaptation.dynamic_filter
    limits = ""
    if f is not None:
        unit = "rad" if filtered[0].provenance.at == "hinge" or reduced.position_unit == "rad" else "m"
        where = "at the hinge" if filtered[0].provenance.at == "hinge" else "at the actuator"
        if f.speed_limit is None:
            limits = f", with no speed or acceleration limit ({f.note})"
        else:
            limits = (
                f", with the limits {show(f.speed_limit, f'{unit}/s')} and {show(f.acceleration_limit, f'{unit}/s^2')} "
                f"{where} ({f.note})"
            )
    some = (
        "Recorded profiles were"
        if len(filtered) == len(reduced.profiles)
        else "Recorded profiles with adapt.dynamics were"
    )
    return (
        f"{some} filtered through that model{limits} and carried to the actuator by the kinematics "
        "before their damage and overheat were computed."
    )


def _verified_limits(v, unit: str) -> str:
    """What the time-domain simulation of the saturated model (paper fig 7) shows, in one paragraph."""
    if v.failing_unsaturated:
        c = v.failing_unsaturated[0]
        return f"The saturated model (paper fig 7) misses {c.path} even where it never saturates."
    if v.linear_only:
        x = v.linear_only[0]
        return (
            f"No pair of speed and acceleration limits lets the saturated model (paper fig 7) meet {x.path}: "
            f"it meets it only where it never saturates on that step, which takes at least "
            f"{show(x.speed, f'{unit}/s')} and {show(x.acceleration, f'{unit}/s^2')}."
        )
    p = v.limits
    if p is None:
        return "No pair of speed and acceleration limits lets the saturated model (paper fig 7) meet every requirement."
    at_paper = "meets" if v.passed else "misses some requirements"
    return (
        f"A time-domain simulation of the saturated model (paper fig 7) {at_paper} at these speed and "
        f"acceleration bounds. Over a grid of limits it meets every requirement from "
        f"{show(p.speed, f'{unit}/s')} and {show(p.acceleration, f'{unit}/s^2')} "
        f"({_g(p.speed_factor)} and {_g(p.acceleration_factor)} times these bounds), the least pair by the "
        f"largest of the two factors: below it the speed limit misses {p.speed_bounded_by} and the "
        f"acceleration limit {p.acceleration_bounded_by}."
    )


def _verification(reqs: list[Requirement]) -> Section:
    rows = tuple((r.id, r.verification, r.test_profile or "—") for r in reqs)
    return Section(
        "4",
        "Verification",
        (
            "Each requirement is verified by the method below; the equivalent test "
            "profiles are supplied as time series beside this document.",
        ),
        (Table("Verification matrix", ("requirement", "method", "test profile"), rows),),
    )


def _notes(b: _Builder, dyn, kin, arch, reduced, reqs, figures) -> Section:
    subs = []
    assumptions = []
    if dyn is not None and dyn.damping is not None:
        if dyn.damping_given:
            assumptions.append(f"The damping ratio of the dynamic model is the spec's, {_g(dyn.damping.value)}.")
        elif dyn.damping.governed_by == "assumption":
            assumptions.append("The damping ratio is 0.7, the paper's choice for the least response time.")
        else:
            assumptions.append(
                f"The damping ratio is {_g(dyn.damping.value)}, the least that meets {dyn.damping.governed_by}."
            )
        assumptions.append(
            "The actuator is modelled as a second-order closed loop with speed and acceleration "
            "saturations (paper figs 6, 7)."
        )
    if reduced is not None:
        assumptions.append(_filtered(reduced))
    if assumptions:
        subs.append(Section("6.1", "Assumptions", tuple(assumptions)))
    if arch is not None:
        rows = []
        for t in arch.technologies:
            if t.motor_torque is None:
                rows.append((t.name, f"{_g(t.min_ratio)}–{_g(t.max_ratio)}", "none", "—", "—"))
            else:
                rows.append(
                    (
                        ("**" if t.name == arch.suitable else "") + t.name + ("**" if t.name == arch.suitable else ""),
                        f"{_g(t.min_ratio)}–{_g(t.max_ratio)}",
                        f"{_g(t.feasible[0])}–{_g(t.feasible[1])}",
                        f"{_g(t.motor_torque)} N·m, {_g(t.motor_speed * 30 / math.pi)} rpm",
                        f"{_g(t.motor_mass)} kg",
                    )
                )
        paras = [f"Peak power {show(arch.peak_power, 'W')} ({arch.force.source} × {arch.speed.source})."]
        if arch.power_rate is not None:
            paras.append(f"Power rate {show(arch.power_rate, 'W/s')}.")
        if arch.inertia is not None:
            paras.append(
                f"At ratio {_g(arch.inertia.ratio)} the {arch.inertia.motor_source} spends "
                f"{show(arch.inertia.share, '%')} of its peak torque on its own rotor."
            )
        if arch.suitable:
            paras.append(f"Suitable technology (informative): {arch.suitable}.")
        figs = dfig.architecture_figures(b.spec, arch, reduced) if figures else []
        subs.append(
            Section(
                "6.2",
                "Architecture indications (informative)",
                tuple(paras),
                (Table("Technologies", ("technology", "ratios", "feasible", "lightest motor", "mass"), tuple(rows)),),
                tuple(figs),
            )
        )
    trace = tuple((r.id, f"{b.file}:{r.line}", r.source, r.derivation) for r in reqs)
    subs.append(
        Section(
            f"6.{len(subs) + 1}",
            "Traceability",
            ("Every requirement, the spec line it comes from and the derivation behind it.",),
            (Table("Trace", ("requirement", "spec line", "spec path", "derivation"), trace),),
        )
    )
    return Section("6", "Notes", subsections=tuple(subs))
