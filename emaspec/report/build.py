"""Spec + drivers + reduced profiles -> the document model (no rendering here).

Sections follow the MIL-STD-961 outline, 1 to 6 always present; a subsection whose inputs
the spec lacks is left out, never filled with a placeholder. Every requirement is one
"shall" sentence with its value, bound, rationale, verification method, the spec line it
comes from and the derivation behind it.

One normative requirement per quantity and frame: the transient limits (emaspec.report.limits)
gather every candidate of a quantity and keep the most severe; the others are listed in the
derivation annex as "covered by" it.
Identifiers come from emaspec.spec.ids: the spec's own ``id:``, else the requirement's path.
Figures that are not requirements (the derived model, architecture indications) are
marked informative and never phrased with "shall".
"""

from __future__ import annotations

import dataclasses
import datetime
import math
import re

from emaspec import __version__
from emaspec.analyses.components import analyse_components
from emaspec.analyses.constraints import parse_path, path_text
from emaspec.reduction import bench
from emaspec.report import acceptance, citations, spectra
from emaspec.report import document_figures as dfig
from emaspec.report.components import components_section
from emaspec.report.display import _g, damage_integral, show, shown_unit
from emaspec.report.limits import limits_section
from emaspec.report.model import (
    ATTACHMENTS_TABLE,
    Attachment,
    Candidate,
    Control,
    Document,
    Inline,
    Requirement,
    RevisionEntry,
    Section,
    Signature,
    Strong,
    Table,
    plain,
)
from emaspec.sourcedate import source_date
from emaspec.spec import ids
from emaspec.spec.model import Spec


def one_line(text: str) -> str:
    """Text on one line: every run of white space (newlines included) one space."""
    return " ".join(str(text).split())


def paragraphs(text: str) -> tuple[str, ...]:
    """Free text as paragraphs: split at blank lines, each on one line."""
    return tuple(one_line(p) for p in re.split(r"\n\s*\n", str(text)) if p.strip())


# a band's or a step's requirement path in free text (a filter's note): cited by identifier
_DYNAMIC_PATH = re.compile(r"\bdynamics\.(?:harmonic\.bands|steps)\[\d+\](?:\.[A-Za-z_]\w*)+")


class _Builder:
    def __init__(self, spec: Spec, source, file: str, stem: str) -> None:
        self.spec, self.source, self.file, self.stem = spec, source, file, stem
        self.candidates: list[Candidate] = []

    def line(self, path: tuple) -> int:
        return self.source.value(path).line if self.source else 0

    def req(
        self,
        rid: str,
        path: tuple,
        text: str,
        value: str,
        unit: str,
        bound: str,
        rationale: str,
        verification: str,
        derivation: str,
        *,
        quantity: str = "",
        si=None,
        si_unit: str = "",
        severity: int = 0,
        derived_from: tuple[str, ...] = (),
        test_profile: str = "",
        acceptance: str = "",
        conditions: str = "",
    ) -> Requirement:
        return Requirement(
            rid,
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
            acceptance,
            quantity,
            si,
            si_unit,
            severity,
            derived_from,
            conditions,
        )

    def cite(self, source: str) -> list[str]:
        """The identifiers of the requirements a candidate's source names (a spec path), or []."""
        path = parse_path(source)
        spec = self.spec
        try:
            if path[:3] == ("dynamics", "harmonic", "bands") and len(path) >= 4:
                i = path[3]
                if len(path) >= 6 and path[4] in ("gain", "phase"):
                    return [ids.band_id(spec, i, path[4], path[5])]
                band = spec.dynamics.harmonic.bands[i]
                return [
                    ids.band_id(spec, i, part, bound)
                    for part in ("gain", "phase")
                    for bound in ("min", "max")
                    if getattr(band, part) is not None and getattr(getattr(band, part), bound) is not None
                ]
            if path[:2] == ("dynamics", "steps") and len(path) >= 3:
                what = "overshoot" if path[3:4] == ("overshoot",) else "time"
                return [ids.step_id(spec, path[2], what)]
            if path[:1] == ("limits",) and len(path) >= 3 and path[2] in ids.LIMIT_KEYS:
                return [ids.limit_id(spec, path[1], path[2])]
        except (IndexError, TypeError, AttributeError):
            return []
        return []

    def cite_paths(self, text: str) -> str:
        """``text`` with each dynamic requirement's spec path in it (``dynamics.steps[1].response_time``) named by
        its identifier, as the document names requirements outside the traceability annex."""
        return _DYNAMIC_PATH.sub(lambda m: self.cite_text(m.group(0)), text)

    def cite_text(self, source: str) -> str:
        """A candidate's source for a reader: requirement identifiers where it has some, else in words."""
        found = self.cite(source)
        if found:
            return ", ".join(found)
        if source == "assumption":
            return "assumption (paper 4.1.1)"
        return source


def document_date(spec: Spec | None = None) -> str:
    """The document's date: the document section's, else SOURCE_DATE_EPOCH's (reproducible builds), else today.

    Raises UsageError where SOURCE_DATE_EPOCH is set to what is not a date (see emaspec.sourcedate).
    """
    given = spec.document.current_date if spec is not None and spec.document is not None else None
    if given is not None:
        return given.isoformat()
    # a value it does not take is a UsageError (emaspec.sourcedate), never today's date instead
    epoch = source_date()
    if epoch is not None:
        return epoch.isoformat()
    return datetime.datetime.now(datetime.UTC).date().isoformat()


def test_profile_prefix(stem: str) -> str:
    """What starts the names of the test profiles render writes beside a document of ``stem``."""
    return f"{stem}."


def build_document(
    spec: Spec,
    source,
    spec_file: str,
    spec_sha256: str,
    drivers=None,
    reduced=None,
    figures: bool = True,
    stem: str | None = None,
    reduced_note: str | None = None,
) -> Document:
    """The document of one spec. ``drivers``: an emaspec.runner.DriversReport; ``reduced``: a ReducedDocument.

    ``stem`` names the files written beside the document (test profiles); default the spec file's stem.
    ``reduced_note``: why the reduced document is not this spec's own (render --reduced-mismatch-ok),
    stated in the applicable documents.
    """
    b = _Builder(spec, source, spec_file, stem or spec_file.rsplit("/", 1)[-1].rsplit(".", 1)[0])
    dyn = drivers.dynamics if drivers else None
    kin = drivers.kinematics if drivers else None
    arch = drivers.architecture if drivers else None
    components = analyse_components(spec, dyn, kin, reduced)
    requirements_sections = [
        s
        for s in (
            _interfaces(b, kin, figures),
            _dynamics(b, dyn, drivers.verification if drivers else None, figures),
            limits_section(b, dyn, kin, reduced, drivers.verification if drivers else None, components),
            components_section(b, components),
            _mission(b, reduced, figures),
            _endurance(b),
        )
        if s is not None
    ]
    numbered = tuple(_renumber(s, f"3.{i + 1}") for i, s in enumerate(requirements_sections))
    # every requirement's test conditions, acceptance criterion and rationale (emaspec.report.acceptance)
    numbered = acceptance.complete(numbered, spec, reduced)
    control = _control(spec)
    title = one_line(spec.document.title) if spec.document and spec.document.title else None
    sections = [
        _scope(spec, spec_file, numbered, reduced),
        Section(
            "3",
            "Requirements",
            (
                'Each requirement below is one sentence with "shall". Its identifier names what it is about, '
                "not its value: it stays the same across the revisions that keep that meaning. Where each comes "
                "from (the spec path and line, the derivation) is in the traceability annex (section 6).",
            ),
            subsections=numbered,
        ),
    ]
    reqs = [r for s in numbered for x in s.walk() for r in x.requirements]
    # every file supplied beside the document; section 4 lists each with its size and SHA-256
    attachments = _test_profiles(b, reduced)
    sections.append(_verification(reqs, attachments))
    sections.append(_packaging())
    sections.append(_notes(b, dyn, kin, arch, reduced, reqs, figures))
    # section 2 lists what the others cite, and nothing else
    sections.insert(1, _applicable(spec_file, reduced, reduced_note, citations.cited(document_texts(sections))))
    doc = Document(
        title=title or f"{one_line(spec.actuator.name)} ({spec.actuator.id}) — requirements specification",
        actuator_id=spec.actuator.id,
        spec_file=spec_file,
        spec_sha256=spec_sha256,
        emaspec_version=__version__,
        date=document_date(spec),
        sections=tuple(sections),
        control=control,
        author=_author(spec),
        subject=_subject(spec, control),
        attachments=attachments,
    )
    return _number_tables_and_figures(doc)


def attach(doc: Document, *files: Attachment) -> Document:
    """``doc`` with ``files`` supplied beside it too (a model, a further profile): written by render with
    the others, and listed in section 4 (and so in every format, ReqIF and JSON included) with their
    size and SHA-256, like the test profiles."""
    attachments = (*doc.attachments, *files)
    names = [a.name for a in attachments]
    if len(set(names)) != len(names):
        raise ValueError(f"two attachments of the same name: {sorted(n for n in names if names.count(n) > 1)}")
    sections = tuple(_verification(doc.requirements(), attachments) if s.number == "4" else s for s in doc.sections)
    return _number_tables_and_figures(dataclasses.replace(doc, sections=sections, attachments=attachments))


def _test_profiles(b: _Builder, reduced) -> tuple[Attachment, ...]:
    """The equivalent test profiles the verification matrix cites, and their play plan, as files beside the
    document."""
    if reduced is None:
        return ()
    prefix = test_profile_prefix(b.stem)
    files = bench.test_profile_files(reduced, prefix, b.spec)
    fatigue, thermal = ids.mission_id(b.spec, "sine"), ids.mission_id(b.spec, "step")
    words = {
        bench.SINE_FILE: f"fatigue-equivalent sine, one cycle of position and load (t, position, load), for {fatigue}",
        bench.TWO_LEVEL_FILES[0]: f"fatigue-equivalent two-level profile, one cycle of its first level, for {fatigue}",
        bench.TWO_LEVEL_FILES[1]: f"fatigue-equivalent two-level profile, one cycle of its second level, for {fatigue}",
        bench.STEP_FILE: f"thermally equivalent stall step (t, position, load), for {thermal}",
        bench.PLAN_FILE: "play plan: for each profile its requirement, repeat count, units and acceptance criterion",
    }
    return tuple(Attachment(name, data, words.get(name.removeprefix(prefix), "")) for name, data in files.items())


def _renumber(s: Section, number: str) -> Section:
    subs = tuple(_renumber(x, f"{number}.{i + 1}") for i, x in enumerate(s.subsections))
    return dataclasses.replace(s, number=number, subsections=subs)


def _number_tables_and_figures(doc: Document) -> Document:
    """Tables and figures numbered in reading order (Table 1, 2, ...), the same in every format."""
    counts = {"table": 0, "figure": 0}

    def visit(s: Section) -> Section:
        tables = []
        for t in s.tables:
            counts["table"] += 1
            tables.append(dataclasses.replace(t, number=counts["table"]))
        figs = []
        for f in s.figures:
            counts["figure"] += 1
            figs.append(dataclasses.replace(f, number=counts["figure"]))
        subs = tuple(visit(x) for x in s.subsections)
        return dataclasses.replace(s, tables=tuple(tables), figures=tuple(figs), subsections=subs)

    return dataclasses.replace(doc, sections=tuple(visit(s) for s in doc.sections))


# ---- document control --------------------------------------------------------------------------

SIGNATURE_ACTIONS = ("Prepared by", "Checked by", "Approved by")


def _control(spec: Spec) -> Control:
    d = spec.document
    blank = tuple(Signature(action, "", "") for action in SIGNATURE_ACTIONS)
    if d is None:
        return Control("", "", "draft", "", "", "", blank)
    # every action has its line to sign, with an empty name where the document section names nobody
    signatures = tuple(
        s
        for action, people in zip(SIGNATURE_ACTIONS, (d.prepared_by, d.checked_by, d.approved_by), strict=True)
        for s in (
            [Signature(action, one_line(p.name), one_line(p.role or "")) for p in people] or [Signature(action, "", "")]
        )
    )
    history = tuple(
        RevisionEntry(one_line(r.revision), r.date.isoformat(), one_line(r.description), one_line(r.author or ""))
        for r in d.revisions
    )
    return Control(
        one_line(d.number or ""),
        one_line(d.current_revision or ""),
        d.status,
        one_line(d.organisation or ""),
        one_line(d.classification or ""),
        one_line(d.distribution or ""),
        signatures,
        history,
    )


def _author(spec: Spec) -> str:
    d = spec.document
    if d is not None and d.prepared_by:
        return ", ".join(one_line(p.name) for p in d.prepared_by)
    if d is not None and d.organisation:
        return one_line(d.organisation)
    return f"emaspec {__version__}"


def _subject(spec: Spec, control: Control) -> str:
    text = f"Requirements specification of the {one_line(spec.actuator.name)} ({spec.actuator.id})"
    if control.number:
        text += f", document {control.number}"
    if control.revision:
        text += f" revision {control.revision}"
    return text


# ---- 1, 2 ----------------------------------------------------------------------------------


def _scope(spec: Spec, spec_file: str, numbered, reduced) -> Section:
    """What this document covers, from this spec alone: its document section's scope, the actuator's
    description, the requirement sections it has, and (only with a mission) how missions enter it."""
    a, d = spec.actuator, spec.document
    issuer = f" It is issued by {one_line(d.organisation)}." if d is not None and d.organisation else ""
    text = [
        f"This specification states the requirements of the {one_line(a.name)} ({a.id}), a {a.motion} "
        f"electromechanical actuator, for its supplier.{issuer}"
    ]
    if d is not None and d.scope:
        text.extend(paragraphs(d.scope))
    if a.description:
        text.extend(paragraphs(a.description))
    covered = [f"{s.title.lower()} ({s.number})" for s in numbered]
    if covered:
        listed = ", ".join(covered[:-1]) + " and " + covered[-1] if len(covered) > 1 else covered[0]
        text.append(f"Its requirements (section 3) cover {listed}.")
    compiled = f"It was compiled by emaspec from the requirement spec {spec_file}"
    if spec.mission is not None and spec.mission.profiles:
        compiled += (
            "; its recorded mission profiles enter it only as equivalent simplified profiles, never as recorded samples"
        )
        if reduced is None:
            compiled += " (none was reduced for this document)"
    text.append(compiled + ".")
    return Section("1", "Scope", tuple(text), subsections=(_definitions(spec, reduced),))


def _definitions(spec: Spec, reduced) -> Section:
    """Frames, signs and units, from the frames this spec uses: what a signed value of section 3 means."""
    linear = spec.actuator.motion == "linear"
    kin, dyn, lim = spec.kinematics, spec.dynamics, spec.limits
    hinge = kin is not None or (dyn is not None and dyn.at == "hinge") or (lim is not None and lim.hinge is not None)
    zero = "the position at zero surface deflection" if kin is not None else "the position of zero demand"
    if linear:
        rows = [
            ("actuator position x", "actuator output", f"in extension, from {zero}", "mm"),
            ("actuator speed, acceleration", "actuator output", "in extension", "mm/s, mm/s²"),
            (
                "actuator load F",
                "actuator output",
                "the force the actuator applies, positive when it pushes (in extension); a negative load pulls",
                "N, kN",
            ),
        ]
    else:
        rows = [
            ("output angle θ", "actuator output", f"in the sense of a positive demand, from {zero}", "deg"),
            ("output speed, acceleration", "actuator output", "in the sense of θ", "deg/s, deg/s²"),
            ("output torque", "actuator output", "the torque the actuator applies, positive in the sense of θ", "N·m"),
        ]
    if hinge:
        rows += [
            ("surface deflection β", "hinge", "turning the arm counter-clockwise", "deg"),
            ("hinge rate, acceleration", "hinge", "in +β", "deg/s, deg/s²"),
            ("hinge moment T", "hinge", "the moment the actuator applies to the surface, positive in +β", "N·m, kN·m"),
        ]
    if kin is not None:
        out = "x" if linear else "θ"
        rows.append(
            (
                f"reduction ratio λ = d{out}/dβ",
                "hinge to actuator",
                f"signed: λ < 0 where a positive deflection decreases {out}; F = T/λ, V = λ·dβ/dt",
                "mm/rad" if linear else "-",
            )
        )
    if dyn is not None:
        rows += [
            ("gain", "demand to output", "20 log10 of the output's amplitude over the demand's", "dB"),
            ("phase", "demand to output", "negative when the output lags the demand", "deg"),
        ]
    paras = [
        "The frames, signs and units below hold for every value of this document; each requirement is stated "
        "in the frame it names (at its output, at the hinge).",
    ]
    if dyn is not None:
        where = "the surface deflection (hinge)" if dyn.at == "hinge" else "the actuator output"
        paras.append(f"The dynamic performance (demand and output) is stated at {where}.")
    if reduced is not None:
        paras.append("The mission's equivalent profiles, extremes and counts are at the actuator output, in its signs.")
    paras.append(
        "Values are shown to four significant digits, thousands grouped by a thin space (20\u2009000), temperatures "
        'in °C, times in s. A requirement says "shall"; a paragraph, table or figure marked informative is '
        "there to explain or to help a design, and is not a requirement."
    )
    return Section(
        "1.1",
        "Definitions",
        tuple(paras),
        (Table("Frames, signs and units", ("quantity", "frame", "positive", "display unit"), tuple(rows)),),
    )


def document_texts(sections) -> list[str]:
    """Every text a reader sees in ``sections``: titles, paragraphs, table and figure texts, requirements."""
    out: list[str] = []
    for top in sections:
        for s in top.walk():
            out.append(s.title)
            out.extend(plain(p) for p in s.paragraphs)
            for t in s.tables:
                out.append(t.title)
                out.extend(t.columns)
                out.extend(plain(cell) for row in t.rows for cell in row)
            out.extend(f.title for f in s.figures)
            for r in s.requirements:
                out.extend((r.text, r.rationale, r.derivation, r.conditions, r.acceptance, r.test_profile, r.quantity))
            for c in s.candidates:
                out.extend((c.quantity, c.value, c.source, c.derivation))
    return out


def _applicable(
    spec_file: str, reduced, reduced_note: str | None = None, cited: tuple[citations.Citable, ...] = ()
) -> Section:
    rows = [("Requirement spec", spec_file)]
    rows.extend((c.kind, c.reference) for c in cited)
    if reduced is not None:
        for p in reduced.profiles:
            rows.append(
                (
                    f"Mission profile {p.id}",
                    f"{bench.grouped(p.provenance.samples)} samples, {show(p.provenance.duration, 's')}, "
                    f"{bench.grouped(p.provenance.count)} occurrences over the life (reduced; not attached)",
                )
            )
    paras = ()
    if reduced_note:
        paras = (f"The mission profiles below were reduced from another spec than this one: {reduced_note}.",)
    return Section(
        "2", "Applicable documents", paras, (Table("Documents", ("document", "identification"), tuple(rows)),)
    )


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
            rows.append((key.replace("_", " ") + (" (dimensionless)" if unit == "-" else ""), show(v, unit)))
    if getattr(m, "actuator_pivot", None):
        rows.append(("actuator pivot", f"({show(m.actuator_pivot[0], 'm')}, {show(m.actuator_pivot[1], 'm')})"))
    figs = []
    if kin is not None:
        if kin.min_transmission:
            paras.append(
                "Informative: over the hinge range the transmission angle stays above "
                f"{show(kin.min_transmission[0], 'rad')}"
                f" (at {show(kin.min_transmission[1], 'rad')})."
            )
        paras.append(
            "The stroke and the loads, speeds and accelerations the mechanism asks are in the transient limits."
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
                    reqs.append(
                        b.req(
                            ids.band_id(b.spec, i, part, bound),
                            (*base, part, bound),
                            f"For a sine demand of amplitude {show(h.amplitude, unit)} {span}, "
                            f"the {part} of the {where} shall be {word} {shown}.",
                            shown,
                            "dB" if part == "gain" else "deg",
                            word,
                            "Closed-loop harmonic performance stated by the aircraft maker (Bode table).",
                            "test",
                            "stated",
                            quantity=f"{'least' if bound == 'min' else 'largest'} {part} of the {where}, "
                            f"{_g(band.from_)}–{_g(band.to)} Hz",
                            si=v,
                            si_unit="-" if part == "gain" else "rad",
                            # a higher least gain or phase, a lower highest one, is harder to meet
                            severity=+1 if bound == "min" else -1,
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
            what = f"step {show(s.from_, unit)} to {show(s.to, unit)} of the {where}"
            reqs.append(
                b.req(
                    ids.step_id(b.spec, i, "time"),
                    (*base, "response_time"),
                    f"{step}, the output shall enter and stay within 95 % to 105 % of the step within "
                    f"{show(s.response_time, 's')}.",
                    show(s.response_time, "s"),
                    "s",
                    "at most",
                    "5 % response time (paper 4.1.1).",
                    "test",
                    "stated",
                    quantity=f"response time, {what}",
                    si=s.response_time,
                    si_unit="s",
                    severity=-1,
                )
            )
            if s.overshoot is not None:
                reqs.append(
                    b.req(
                        ids.step_id(b.spec, i, "overshoot"),
                        (*base, "overshoot"),
                        f"{step}, the overshoot shall be at most {show(s.overshoot, '%')} of the step.",
                        show(s.overshoot, "%"),
                        "%",
                        "at most",
                        "Step overshoot.",
                        "test",
                        "stated",
                        quantity=f"overshoot, {what}",
                        si=s.overshoot,
                        si_unit="-",
                        severity=-1,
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
    rows = []
    frame = "hinge" if b.spec.dynamics.at == "hinge" else "actuator"
    for drv, unit_of in (
        (dyn.natural_frequency, "wn"),
        (dyn.damping, "-"),
        (dyn.max_speed, f"{unit}/s"),
        (dyn.max_acceleration, f"{unit}/s^2"),
    ):
        if drv is None:
            continue
        cands: list = []
        for c in drv.candidates:
            text = f"{b.cite_text(c.source)}: {show(c.value, unit_of)}"
            cands += [Strong(text) if c.source == drv.governed_by else text, "; "]
        used = ""
        if drv.name in ("max_speed", "max_acceleration"):
            verified = verification is not None and verification.limits is not None and not verification.unresolved
            # verified: the paper's bound is informative; the verified limit is the candidate (emaspec.report.limits)
            what = "the paper's bound, informative beside" if verified else "a candidate of"
            used = f" ({what} {ids.limit_id(b.spec, frame, drv.name)})"
        rows.append(
            (
                drv.name.replace("_", " ") + (" (dimensionless)" if unit_of == "-" else ""),
                show(drv.value, unit_of),
                b.cite_text(drv.governed_by) + used,
                tuple(cands[:-1]),
            )
        )
    paras: list[Inline] = [
        "Informative: the dynamic requirements are met by the second-order model below (paper 4.1); these "
        "figures are how the requirements were derived, not requirements themselves. The governing "
        "requirement of each figure is in bold among its candidates; the speed and acceleration the model "
        "needs are candidates of the transient limits."
    ]
    figs = ()
    if verification is not None and not verification.unresolved:
        paras.append("Informative: " + _verified_limits(b, verification, unit))
        if figures:
            figs = tuple(
                f for f in (dfig.pass_region_figure(verification, unit, verification.stated, cite=b.cite_text),) if f
            )
    return Section(
        "",
        "Derived model (informative)",
        tuple(paras),
        (Table("Derived figures", ("figure", "value", "governed by", "candidates"), tuple(rows), informative=True),),
        figs,
    )


def _thermal_model_words(name: str) -> str:
    """A reduced document's model name in words: the spec's own, or the envelope's worst."""
    if name.startswith("spec "):
        return f"the spec's own thermal model ({name.removeprefix('spec ')})"
    return f"the worst model of the envelope over the paper's ranges ({name})"


def _two_level(b: _Builder, m, pu: str, lu: str, paras: list, life: list) -> Requirement:
    """The fatigue requirement as the two-level profile, where no sine inside the stroke used matches the
    mission's damage band (the reduced document's equivalent_two_level), and a paragraph saying why."""
    tl, s, fat = m.equivalent_two_level, m.equivalent_sine, m.fatigue
    paras.append(
        f"No sinusoidal motion inside the stroke the mission used ({show(m.extremes.stroke_used, pu)}) spreads its "
        f"rolling fatigue as the mission does (its damage lies nearer the stroke's ends): the equivalent profile "
        f"is the two-level one, a sine at each end of the stroke (the nearest sine, amplitude "
        f"{show(s.amplitude, pu)} about {show(s.centre, pu)}, would leave its damage band at "
        f"{show(s.proof.band_obtained[1], pu)} either side instead of {show(s.proof.band_target[1], pu)})."
    )
    counts = [bench.cycles_count(x.cycles) for x in tl.levels]
    levels = " and ".join(
        f"{bench.grouped(n)} cycles of amplitude {show(x.amplitude, pu)} about {show(x.centre, pu)}"
        for n, x in zip(counts, tl.levels, strict=True)
    )
    files = ", ".join(test_profile_prefix(b.stem) + name for name in bench.TWO_LEVEL_FILES)
    return b.req(
        ids.mission_id(b.spec, "sine"),
        ("mission", "profiles"),
        f"The actuator shall withstand a {_g(tl.frequency)} Hz sinusoidal motion under a constant load of "
        f"{show(tl.load, lu)}: {levels}.",
        f"{bench.grouped(sum(counts))} cycles",
        "cycles",
        "at least",
        f"Same rolling-fatigue damage (j = {_g(fat.j)}, k = {_g(fat.k)}) over the life as the mission, and the "
        f"same damage band over the stroke; proof ratio {_g(tl.proof.ratio, 6)}.",
        "test",
        "paper eq 17-18, 4.4.2",
        test_profile=files,
        acceptance=(
            f"All cycles of both levels completed, each level's amplitude and centre and the load within "
            f"±{bench.PROFILE_TOLERANCE} of the stated values throughout (recorded); afterwards the actuator meets the "
            "dynamic performance and transient limits of this specification again, and the inspection of its "
            "rolling parts shows no spalling."
        ),
        quantity="fatigue-equivalent two-level cycles",
        si=float(sum(counts)),
        si_unit="-",
        severity=+1,
        derived_from=tuple(life),
    )


def _mission(b: _Builder, reduced, figures: bool) -> Section | None:
    if reduced is None:
        return None
    m = reduced.mission
    pu, lu = reduced.position_unit, reduced.load_unit
    reqs, paras, tables, figs = [], [], [], []
    paras.append(
        f"The mission over the life ({bench.grouped(m.life_count)} flights) is represented by the equivalent "
        "simplified profiles below: they cause the same rolling fatigue and the same motor overheat as the recorded "
        "flights, which are not supplied. Each is supplied as a time series beside this document."
    )
    path = ("mission", "profiles")
    prefix = test_profile_prefix(b.stem)
    sine_file, step_file = prefix + bench.SINE_FILE, prefix + bench.STEP_FILE
    life = [ids.life_id(b.spec, "life_flights")] if b.spec.endurance and b.spec.endurance.life_flights else []
    law = f"j = {_g(m.fatigue.j)}, k = {_g(m.fatigue.k)}"
    if m.equivalent_two_level is not None:
        reqs.append(_two_level(b, m, pu, lu, paras, life))
    elif m.equivalent_sine is not None:
        s = m.equivalent_sine
        n = bench.cycles_count(s.cycles)
        reqs.append(
            b.req(
                ids.mission_id(b.spec, "sine"),
                path,
                f"The actuator shall withstand {bench.grouped(n)} cycles of a {_g(s.frequency)} Hz sinusoidal "
                f"motion of amplitude {show(s.amplitude, pu)} about {show(s.centre, pu)} under a constant "
                f"load of {show(s.load, lu)}.",
                f"{bench.grouped(n)} cycles",
                "cycles",
                "at least",
                f"Same rolling-fatigue damage ({law}) over the life as the mission; "
                f"proof ratio {_g(s.proof.ratio, 6)}.",
                "test",
                "paper eq 17-18, 4.4.2",
                test_profile=sine_file,
                acceptance=bench.sine_acceptance(n),
                quantity="fatigue-equivalent sine cycles",
                si=float(n),
                si_unit="-",
                severity=+1,
                derived_from=tuple(life),
            )
        )
    if m.equivalent_step is not None:
        st = m.equivalent_step
        reqs.append(
            b.req(
                ids.mission_id(b.spec, "step"),
                path,
                f"The actuator shall hold a stall load of {show(st.load, lu)} for {show(st.duration, 's')} "
                f"from cold without exceeding {_thermal_limit(m.motor)}; the load was computed with "
                f"{_thermal_model_words(st.governing_model)}.",
                show(st.load, lu),
                shown_unit(show(st.load, lu)),
                "at least",
                f"Same worst overheat as the mission; {show(st.share_of_max, '%')} of the peak load.",
                "test",
                "paper eq 20-22, 4.6.2",
                test_profile=step_file,
                acceptance=bench.step_acceptance(st.duration, bench.winding_limit(reduced)),
                quantity="thermally equivalent stall load",
                si=st.load,
                si_unit=lu,
                severity=+1,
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
            informative=True,
        )
    )
    tables.append(
        Table(
            "Damage over the life (paper eq 17-18)",
            ("integral", "Q+", "Q-"),
            tuple(
                (
                    f"{what} (j = {_g(q.j)}, k = {_g(q.k)})",
                    damage_integral(q.q_plus, q.j, q.k, lu, pu),
                    damage_integral(q.q_minus, q.j, q.k, lu, pu),
                )
                for what, q in (("rolling fatigue", m.fatigue), ("wear", m.wear))
            ),
            informative=True,
        )
    )
    if m.severe_points is not None and m.severe_points.force:
        shown = spectra.severe_points(m.severe_points)
        rows = tuple(
            (str(i + 1), show(a, f"{pu}/s^2"), show(f, lu), show(v, f"{pu}/s"))
            for i, (a, f, v) in enumerate(shown.listed)
        )
        tables.append(
            Table(
                f"Severe points for motor checks (Pareto fronts, paper eq 19; {shown.listed_words})",
                ("#", "acceleration", "load", "speed"),
                rows,
                informative=True,
            )
        )
    rating = spectra.dynamic_load_requirement(b, reduced, tuple(life))
    if rating is not None:
        reqs.append(rating)
    dynamic = spectra.dynamic_load_table(reduced)
    if dynamic is not None:
        tables.append(dynamic)
    counted = spectra.cycles_paragraph(reduced)
    if counted is not None:
        paras.append(counted)
        tables.extend(
            t
            for t in (
                spectra.spectrum_table(m.cycles.load, "load", lu),
                spectra.spectrum_table(m.cycles.stroke, "stroke", pu),
                spectra.load_figures_table(reduced),
            )
            if t is not None
        )
    if figures:
        figs = dfig.mission_figures(reduced)
    return Section("", "Mission profiles", tuple(paras), tuple(tables), tuple(figs), tuple(reqs))


def _thermal_limit(duty) -> str:
    """What the stall step must not exceed: the stated winding limit at the stated ambient, else the motor's own."""
    if duty is None or duty.temperature_limit is None or duty.ambient_temperature is None:
        return "its thermal limits"
    c = 273.15
    return (
        f"a winding temperature of {_g(duty.temperature_limit - c)} °C "
        f"({_cite_insulation(duty.temperature_limit_source.replace('degC', '°C'))}) at an "
        f"ambient temperature of {_g(duty.ambient_temperature - c)} °C"
    )


def _cite_insulation(source: str) -> str:
    """The reduced document's words for a class limit, with the standards they come from cited:
    "insulation class F: 155 °C less its 10 K hot-spot allowance" -> "insulation class F of IEC 60085:
    155 °C less its 10 K hot-spot allowance of IEC 60034-1"."""
    source = re.sub(r"^(insulation class \w+):", rf"\1 of {citations.IEC_60085.ref}:", source)
    return re.sub(r"hot-spot allowance$", f"hot-spot allowance of {citations.IEC_60034_1.ref}", source)


def _endurance(b: _Builder) -> Section | None:
    e = b.spec.endurance
    if e is None:
        return None
    reqs = []
    if e.life_flights:
        reqs.append(
            b.req(
                ids.life_id(b.spec, "life_flights"),
                ("endurance", "life_flights"),
                f"The actuator shall reach a life of {bench.grouped(e.life_flights)} flights"
                + (f" of {_g(e.flight_duration / 3600)} h (a typical flight)." if e.flight_duration else "."),
                f"{bench.grouped(e.life_flights)} flights",
                "flights",
                "at least",
                "Stated life.",
                "analysis",
                "stated",
                quantity="life in flights",
                si=float(e.life_flights),
                si_unit="-",
                severity=+1,
            )
        )
    if e.life_hours:
        reqs.append(
            b.req(
                ids.life_id(b.spec, "life_hours"),
                ("endurance", "life_hours"),
                f"The actuator shall reach a life of {_g(e.life_hours / 3600)} operating hours.",
                f"{_g(e.life_hours / 3600)} h",
                "h",
                "at least",
                "Stated life.",
                "analysis",
                "stated",
                quantity="life in operating hours",
                si=e.life_hours,
                si_unit="s",
                severity=+1,
            )
        )
    paras = (
        f"Damage is counted with the rolling-fatigue exponents j = {_g(e.fatigue.j)}, k = {_g(e.fatigue.k)} and "
        f"the wear exponents j = {_g(e.wear.j)}, k = {_g(e.wear.k)} (paper eq 17).",
    )
    return Section("", "Endurance", paras, requirements=tuple(reqs)) if reqs else None


def _alone(c: Candidate, candidates: list[Candidate]) -> bool:
    return sum(x.requirement == c.requirement for x in candidates) == 1


def _candidate_source(b: _Builder, c: Candidate) -> str:
    if c.source == "mission.profiles":
        return "mission profiles (reduced)"
    if c.derivation == "stated":
        return f"stated ({c.source})"
    return b.cite_text(c.source)


# ---- 4, 5, 6 ---------------------------------------------------------------------------------


def _filtered(b: _Builder, reduced) -> str:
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
            limits = f", with no speed or acceleration limit ({b.cite_paths(f.note)})"
        else:
            limits = (
                f", with the limits {show(f.speed_limit, f'{unit}/s')} and {show(f.acceleration_limit, f'{unit}/s^2')} "
                f"{where} ({b.cite_paths(f.note)})"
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


def _verified_limits(b: _Builder, v, unit: str) -> str:
    """What the time-domain simulation of the saturated model (paper fig 7) shows, in one paragraph."""
    if v.failing_unsaturated:
        c = v.failing_unsaturated[0]
        return f"The saturated model (paper fig 7) misses {b.cite_text(c.path)} even where it never saturates."
    if v.linear_only:
        x = v.linear_only[0]
        return (
            "No pair of speed and acceleration limits lets the saturated model (paper fig 7) meet "
            f"{b.cite_text(x.path)}: "
            f"it meets it only where it never saturates on that step, which takes at least "
            f"{show(x.speed, f'{unit}/s')} and {show(x.acceleration, f'{unit}/s^2')}."
        )
    p = v.limits
    if p is None:
        return "No pair of speed and acceleration limits lets the saturated model (paper fig 7) meet every requirement."
    missed = list(dict.fromkeys(b.cite_text(c.path) for c in v.checks if not c.strict))
    at_paper = "meets every requirement" if not missed else f"misses {' and '.join(missed)}"
    # the least pair is a pass within the simulation's tolerances (a sample of a response time): say which
    # requirement it meets only so, as the transient limits' rationale says it misses it strictly there
    loose = list(dict.fromkeys(b.cite_text(c.path) for c in p.checks if c.passed and not c.strict))
    within = f", within the tolerances of a pass ({' and '.join(loose)} only so)," if loose else ""
    return (
        f"A time-domain simulation of the saturated model (paper fig 7) {at_paper} at these speed and "
        f"acceleration bounds (paper eq 8-11). Over a grid of limits it meets every "
        f"requirement{within} from {show(p.speed, f'{unit}/s')} and "
        f"{show(p.acceleration, f'{unit}/s^2')} ({_g(p.speed_factor)} and {_g(p.acceleration_factor)} times "
        f"these bounds), the least pair by the largest of the two factors: below it the speed limit misses "
        f"{b.cite_text(p.speed_bounded_by)} and the acceleration limit {b.cite_text(p.acceleration_bounded_by)}. "
        "The transient limits (section 3) state the speed and acceleration from this verified pair, raised "
        "where the model meets a requirement with it only within a tolerance of the simulation, and rounded up "
        "to the digits shown where rounding would take them below it."
    )


def _verification(reqs: list[Requirement], attachments: tuple[Attachment, ...] = ()) -> Section:
    """Section 4: each requirement's method, conditions and pass/fail criterion, and the files supplied beside
    the document with their size and SHA-256 (whatever ``attachments`` holds: test profiles, plans, models)."""
    rows = tuple((r.id, r.verification, r.conditions or "—", r.acceptance or "—") for r in reqs)
    paras = [
        "Each requirement of section 3 is verified by the method below (test, analysis or inspection), under the "
        "conditions stated, and passes when its acceptance criterion holds; a test is passed when every "
        "measurement passes with the measurement uncertainty stated. Unless its conditions say otherwise a test is "
        f"made at the standard atmospheric conditions for measurements and tests of {citations.IEC_60068_1.ref} "
        "(15 °C to 35 °C, 25 % to 75 % relative humidity, 86 kPa to 106 kPa), at the actuator's nominal supply.",
    ]
    tables = [Table("Verification matrix", ("requirement", "method", "conditions", "acceptance"), rows)]
    if attachments:
        paras.append(
            "The files below are supplied beside this document and are part of it: a test profile is played as its "
            "plan says, and a file is the one cited when its size and SHA-256 are the ones listed (the SHA-256 in "
            "groups of eight hexadecimal digits, to be read without the spaces)."
        )
        tables.append(
            Table(
                ATTACHMENTS_TABLE,
                ("file", "content", "size", "SHA-256"),
                tuple(
                    (a.name, a.description or "—", f"{bench.grouped(a.size)} bytes", sha256_groups(a.sha256))
                    for a in attachments
                ),
            )
        )
    return Section("4", "Verification", tuple(paras), tuple(tables))


def sha256_groups(digest: str) -> str:
    """A hex digest in groups of eight digits ("f4ddbfe3 99c1591e ..."): a table cell can wrap it, a reader can
    compare it group by group."""
    return " ".join(digest[i : i + 8] for i in range(0, len(digest), 8))


def _packaging() -> Section:
    return Section("5", "Packaging", ("Preservation, packing and marking are as contracted.",))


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
                f"The damping ratio is {_g(dyn.damping.value)}, the least that meets "
                f"{b.cite_text(dyn.damping.governed_by)}."
            )
        assumptions.append(
            "The actuator is modelled as a second-order closed loop with speed and acceleration "
            "saturations (paper figs 6, 7)."
        )
    if reduced is not None:
        assumptions.append(_filtered(b, reduced))
    if assumptions:
        subs.append(Section("6.1", "Assumptions", tuple(assumptions)))
    if arch is not None:
        rows = []
        for t in arch.technologies:
            name: Inline = (Strong(t.name),) if t.name == arch.suitable else t.name
            if t.motor_torque is None:
                rows.append((name, f"{_g(t.min_ratio)}–{_g(t.max_ratio)}", "none", "—", "—"))
            else:
                rows.append(
                    (
                        name,
                        f"{_g(t.min_ratio)}–{_g(t.max_ratio)}",
                        f"{_g(t.feasible[0])}–{_g(t.feasible[1])}",
                        f"{_g(t.motor_torque)} N·m, {_g(t.motor_speed * 30 / math.pi)} rpm",
                        f"{_g(t.motor_mass)} kg",
                    )
                )
        paras = [
            "Informative: indications for the supplier's architecture choice (paper 4.5), not requirements.",
            f"Peak power {show(arch.peak_power, 'W')} ({b.cite_text(arch.force.source)} × "
            f"{b.cite_text(arch.speed.source)}).",
        ]
        if arch.power_rate is not None:
            paras.append(f"Power rate {show(arch.power_rate, 'W/s')}.")
        if arch.inertia is not None:
            paras.append(
                f"At ratio {_g(arch.inertia.ratio)} the {arch.inertia.motor_source} spends "
                f"{show(arch.inertia.share, '%')} of its peak torque on its own rotor."
            )
        if arch.suitable:
            paras.append(f"Suitable technology: {arch.suitable}.")
        figs = dfig.architecture_figures(b.spec, arch, reduced) if figures else []
        subs.append(
            Section(
                f"6.{len(subs) + 1}",
                "Architecture indications (informative)",
                tuple(paras),
                (
                    Table(
                        "Technologies",
                        ("technology", "ratios [-]", "feasible ratios [-]", "lightest motor", "mass"),
                        tuple(rows),
                        informative=True,
                    ),
                ),
                tuple(figs),
            )
        )
    listed = [c for c in b.candidates if not (c.governs and c.derivation == "stated" and _alone(c, b.candidates))]
    if listed:
        rows = tuple(
            (
                c.requirement,
                c.value,
                _candidate_source(b, c),
                c.derivation,
                "governs" if c.governs else "informative" if c.informative else f"covered by {c.requirement}",
            )
            for c in listed
        )
        subs.append(
            Section(
                f"6.{len(subs) + 1}",
                "Derivation annex",
                (
                    "Every candidate value of the transient limits that have more than one, or that are "
                    "derived: the one that governs the requirement, and the others, which it covers"
                    + (
                        "; an informative one (a bound the saturated model misses, or a mission's extreme that "
                        "only reflects the limits it was filtered with) is shown beside the requirement, which "
                        "does not cover it."
                        if any(c.informative for c in listed)
                        else "."
                    ),
                ),
                (
                    Table(
                        "Candidates of the transient limits",
                        ("requirement", "candidate", "from", "derivation", "status"),
                        rows,
                    ),
                ),
                candidates=tuple(listed),
            )
        )
    trace = tuple((r.id, f"{b.file}:{r.line}", r.source, r.derivation, ", ".join(r.derived_from) or "—") for r in reqs)
    subs.append(
        Section(
            f"6.{len(subs) + 1}",
            "Traceability",
            ("Every requirement, the spec line it comes from, the derivation behind it and what it derives from.",),
            (Table("Trace", ("requirement", "spec line", "spec path", "derivation", "derived from"), trace),),
        )
    )
    return Section("6", "Notes", subsections=tuple(subs))
