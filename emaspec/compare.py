"""``emaspec compare``: two specs as a requirements diff, with the severity of each change (paper 4.1.2).

Both specs are compiled to their documents, by the build ``emaspec render`` runs (figures off,
so the values compared are the ones the documents state); their requirements are paired by their full
identifier (emaspec.spec.ids) and reported as added, removed or changed, the old and the new
value in the document's units, with the direction of each change: a requirement states which
way is more demanding (``Requirement.severity``: a larger speed, life or load, a shorter
response time, a tighter gain band). Then the figures that are not requirements, informative:
the derived model (natural frequency, damping), the motor, the transmission, the thermal model
and the kinematics, value by value. Two values of different dimension or frame (a linear
speed and a rotary one) are "not comparable", never a ratio.

Pairing on the full identifier, never on a shortened one: an identifier written in the spec
(``id: STEP-2``) can then never stand in for another requirement's derived one
(``TVC-01-STEP-2``), which hid a tightened overshoot. When the actuator's identifier changed,
every derived identifier changed with it: the change is reported, and a requirement still
unpaired is paired with the one whose identifier is the same after the actuator's prefix
(``TVC-01-STEP-1-TIME`` with ``TVC-02-STEP-1-TIME``). A requirement that could pair with two
(a spec holding one identifier twice, or an identifier matching one requirement as written and
another across the prefix) is "ambiguous": compare cannot tell what changed, and
``--fail-if-more-severe`` fails on it, as on "not comparable" (fail closed).
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

from pydantic import BaseModel

# the spec sections whose values are compared as informative parameters, and the SI unit of each field
INFORMATIVE_SECTIONS = ("motor", "transmission", "thermal", "kinematics")


@dataclass(frozen=True)
class Change:
    """One line of the diff."""

    key: str  # the identifier (requirements) or the spec path (informative figures)
    kind: str  # "added", "removed", "changed", "not comparable"
    what: str  # the quantity, in words
    a: str  # A's value as the document shows it ("" if none)
    b: str
    severity: str  # "more severe", "less severe", "neither", "" (informative, no direction)
    normative: bool  # a requirement (True) or an informative figure


@dataclass(frozen=True)
class Compiled:
    """A spec as compare sees it: its document (None with errors), the check report, the spec."""

    document: object | None
    report: object
    spec: object | None


def compile_spec(path: str | os.PathLike, reduce: bool = True, use_config: bool = True) -> Compiled:
    """Check, derive, verify and (unless ``reduce`` is False) reduce one spec, and build its document
    without figures, as ``emaspec compare`` does with its defaults (``path``: ``str`` or ``os.PathLike``).

    The very build ``emaspec render`` runs (emaspec.render.build), figures off: the time-domain
    verification included (about a second a spec), so the speed and acceleration compared are the
    document's normative ones (the least pair the saturated model meets strictly,
    emaspec.report.limits), never the unverified paper bounds, and the mission is filtered with the
    limits render filters it with."""
    from emaspec.render import build

    report, doc = build(Path(path), reduce=reduce, use_config=use_config, figures=False)
    if doc is None or report.loaded.spec is None:
        return Compiled(None, report, None)
    return Compiled(doc, report, report.loaded.spec)


def _direction(req_a, req_b) -> tuple[str, str]:
    """(kind, severity) of a requirement present in both: changed or not, which way, or not comparable."""
    if req_a.si_unit != req_b.si_unit:
        return "not comparable", f"{req_a.si_unit or '-'} against {req_b.si_unit or '-'}"
    if req_a.text == req_b.text and req_a.si == req_b.si:
        return "", ""
    a, b = req_a.si, req_b.si
    if isinstance(a, tuple) and isinstance(b, tuple):  # a range: wider is more demanding
        if b[0] >= a[0] and b[1] <= a[1]:
            return "changed", "less severe"
        return "changed", "more severe"  # wider at one end at least: more demanding there
    if not isinstance(a, (int, float)) or not isinstance(b, (int, float)) or req_a.severity != req_b.severity:
        return "changed", "neither"
    if math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0) or req_a.severity == 0:
        return "changed", "neither"
    return "changed", "more severe" if (b - a) * req_a.severity > 0 else "less severe"


def why_not_compiled(path: Path, comp: Compiled) -> str | None:
    """Why a spec has no document to compare, in one line naming it (None when it has one).

    Never "0 errors": a spec that did not load always shows the errors that say why (they cannot
    be suppressed); a spec left without a document with no error shown (a cross-check's error
    suppressed by ``ignore`` or ``--ignore``) is named too, instead of passing."""
    if comp.document is not None:
        return None
    errors = sum(f.level == "error" for f in comp.report.findings)
    if errors:
        return f"{path}: cannot be compared: {errors} error{'s' * (errors != 1)} (above)"
    return f"{path}: cannot be compared: it has no document, and the findings that say why are suppressed"


def _candidates(doc_a, doc_b) -> dict[int, list[int]]:
    """For each requirement of B (by its place), the places of A's it could pair with: the same
    full identifier, and when the actuator was renamed, the same identifier after the prefix."""
    a_by_id: dict[str, list[int]] = {}
    for i, r in enumerate(doc_a.requirements()):
        a_by_id.setdefault(r.id, []).append(i)
    old, new = f"{doc_a.actuator_id}-", f"{doc_b.actuator_id}-"
    out = {}
    for j, r in enumerate(doc_b.requirements()):
        found = list(a_by_id.get(r.id, ()))
        if old != new and r.id.startswith(new):
            found += [i for i in a_by_id.get(old + r.id.removeprefix(new), ()) if i not in found]
        out[j] = found
    return out


def requirement_changes(doc_a, doc_b) -> list[Change]:
    """Requirements added, removed, changed or ambiguous: in B's order, then those only A has."""
    reqs_a, reqs_b = doc_a.requirements(), doc_b.requirements()
    cands = _candidates(doc_a, doc_b)
    b_of_a: dict[int, list[int]] = {}
    for j, found in cands.items():
        for i in found:
            b_of_a.setdefault(i, []).append(j)
    b_ids = [r.id for r in reqs_b]
    out = []
    if doc_a.actuator_id != doc_b.actuator_id:
        out.append(
            Change(
                "actuator.id",
                "renamed",
                "actuator identifier: derived identifiers paired across its prefix",
                doc_a.actuator_id,
                doc_b.actuator_id,
                "",
                False,
            )
        )
    for j, rb in enumerate(reqs_b):
        found = cands[j]
        what = rb.quantity or rb.id
        if not found:
            out.append(Change(rb.id, "added", what, "", rb.value or rb.text, "more severe", True))
            continue
        i = found[0]
        if len(found) > 1 or len(b_of_a[i]) > 1 or b_ids.count(rb.id) > 1:
            others = ", ".join(dict.fromkeys(reqs_a[k].id for k in found))
            shown = " or ".join(dict.fromkeys((reqs_a[k].value or reqs_a[k].text) for k in found))
            why = (
                f"{what} (could pair with {others} of A)"
                if len(found) > 1
                else f"{what} (its identifier is not unique)"
            )
            out.append(Change(rb.id, "ambiguous", why, shown, rb.value or rb.text, "ambiguous", True))
            continue
        ra = reqs_a[i]
        kind, severity = _direction(ra, rb)
        if ra.id != rb.id:
            what = f"{what} (was {ra.id})"
        if kind == "not comparable":  # e.g. a linear and a rotary speed: no ratio, no direction
            what, severity = f"{what} ({severity})", "not comparable"
        if kind:
            out.append(Change(rb.id, kind, what, ra.value or ra.text, rb.value or rb.text, severity, True))
    for i, ra in enumerate(reqs_a):
        if i not in b_of_a:
            out.append(Change(ra.id, "removed", ra.quantity or ra.id, ra.value or ra.text, "", "less severe", True))
    return out


def _fields(model, path: tuple) -> dict[str, tuple[object, str]]:
    """Every leaf value of a spec section: dotted path -> (SI value, unit from the field's description)."""
    out = {}
    for name, info in type(model).model_fields.items():
        value = getattr(model, name)
        key = (*path, info.alias or name)
        if isinstance(value, BaseModel):
            out.update(_fields(value, key))
        elif value is not None:
            desc = info.description or ""
            unit = desc[desc.rfind("[") + 1 : desc.rfind("]")] if "[" in desc else ""
            out[".".join(map(str, key))] = (value, unit)
    return out


def _shown(value, unit: str) -> str:
    if isinstance(value, float):
        return f"{value:.6g} {unit}".strip()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_shown(v, "") for v in value) + f"] {unit}".rstrip()
    return f"{value} {unit}".strip()


def informative_changes(comp_a: Compiled, comp_b: Compiled) -> list[Change]:
    """The derived model and the spec's motor, transmission, thermal and kinematics values that differ."""
    out = []
    dyn = {}
    for side, comp in (("a", comp_a), ("b", comp_b)):
        for t in comp.document.tables() if comp.document else ():
            if t.title == "Derived figures":
                dyn[side] = {row[0]: row[1] for row in t.rows}
    for name in dict.fromkeys([*dyn.get("b", {}), *dyn.get("a", {})]):
        va, vb = dyn.get("a", {}).get(name, ""), dyn.get("b", {}).get(name, "")
        if va != vb:
            out.append(
                Change(f"model.{name.replace(' ', '_')}", _kind(va, vb), f"derived model: {name}", va, vb, "", False)
            )
    for section in INFORMATIVE_SECTIONS:
        fa = _fields(getattr(comp_a.spec, section), (section,)) if getattr(comp_a.spec, section) else {}
        fb = _fields(getattr(comp_b.spec, section), (section,)) if getattr(comp_b.spec, section) else {}
        for key in dict.fromkeys([*fb, *fa]):
            va, vb = fa.get(key), fb.get(key)
            if va == vb:
                continue
            kind = _kind(va, vb)
            if va is not None and vb is not None and va[1] != vb[1]:
                kind = "not comparable"
            out.append(Change(key, kind, key, _shown(*va) if va else "", _shown(*vb) if vb else "", "", False))
    return out


def _kind(a, b) -> str:
    return "added" if not a else "removed" if not b else "changed"


def compare(comp_a: Compiled, comp_b: Compiled) -> list[Change]:
    """The whole diff: requirements first, then informative figures."""
    return requirement_changes(comp_a.document, comp_b.document) + informative_changes(comp_a, comp_b)


FAILING = ("more severe", "ambiguous", "not comparable")


def more_severe(changes: list[Change]) -> list[Change]:
    """What --fail-if-more-severe fails on: the changes that make B more demanding than A, and
    those whose direction compare cannot tell (an ambiguous pairing, values not comparable)."""
    return [c for c in changes if c.normative and c.severity in FAILING]


def _summary(changes: list[Change]) -> str:
    reqs = [c for c in changes if c.normative]
    counts = {k: sum(c.kind == k for c in reqs) for k in ("added", "removed", "changed", "not comparable", "ambiguous")}
    worse = sum(c.severity == "more severe" for c in reqs)
    parts = [f"{n} {k}" for k, n in counts.items() if n]
    renamed = [c for c in changes if c.key == "actuator.id" and c.kind == "renamed"]
    prefix = f"actuator renamed {renamed[0].a} -> {renamed[0].b}; " if renamed else ""
    return (
        f"{prefix}{len(reqs)} requirement{'s' * (len(reqs) != 1)} differ ({', '.join(parts) or 'none'}); "
        f"{worse} more severe in B; {len(changes) - len(reqs) - len(renamed)} informative figures differ."
    )


def _md(text: str) -> str:
    from emaspec.report.markup import escape_markdown

    return escape_markdown(text) if text else "—"


def to_markdown(a_name: str, b_name: str, changes: list[Change]) -> str:
    """A requirements diff fit for a pull-request comment."""
    lines = [f"### Requirements: `{b_name}` against `{a_name}`", "", _summary(changes), ""]
    reqs = [c for c in changes if c.normative]
    if reqs:
        lines += ["| requirement | change | quantity | A | B | severity |", "|---|---|---|---|---|---|"]
        for c in reqs:
            sev = f"**{c.severity}**" if c.severity == "more severe" else _md(c.severity)
            lines.append(f"| {_md(c.key)} | {c.kind} | {_md(c.what)} | {_md(c.a)} | {_md(c.b)} | {sev} |")
        lines.append("")
    info = [c for c in changes if not c.normative]
    if info:
        lines += ["Informative figures (not requirements):", "", "| figure | change | A | B |", "|---|---|---|---|"]
        lines += [f"| {_md(c.key)} | {c.kind} | {_md(c.a)} | {_md(c.b)} |" for c in info]
        lines.append("")
    return "\n".join(lines) + "\n"


def to_text(a_name: str, b_name: str, changes: list[Change]) -> str:
    lines = [f"A: {a_name}", f"B: {b_name}", _summary(changes)]
    for c in changes:
        arrow = f"{c.a or '—'} -> {c.b or '—'}"
        tag = "" if c.normative else " (informative)"
        sev = f"  [{c.severity}]" if c.severity else ""
        lines.append(f"{c.kind:<15} {c.key}{tag}: {c.what}: {arrow}{sev}")
    return "\n".join(lines) + "\n"


def to_json(a_name: str, b_name: str, changes: list[Change]) -> str:
    body = {
        "a": a_name,
        "b": b_name,
        "summary": _summary(changes),
        "changes": [
            {
                "id": c.key,
                "kind": c.kind,
                "quantity": c.what,
                "a": c.a or None,
                "b": c.b or None,
                "severity": c.severity or None,
                "normative": c.normative,
            }
            for c in changes
        ],
    }
    return json.dumps(body, indent=2, ensure_ascii=False) + "\n"
