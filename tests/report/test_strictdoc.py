"""The ReqIF of both shipped specs, imported by a real requirements tool: StrictDoc 0.33.

StrictDoc's ReqIF importer (its P01 profile, what ``strictdoc convert`` runs) reads the
file into its own document tree; every requirement identifier, "shall" text and heading
level must come through, and importing revision 2 of a spec must change only the
requirements that changed (a tool then updates them in place: no delete-plus-add).

StrictDoc decodes STRING attribute values with Python's ``unicode_escape`` (0.30 and 0.33
alike, strictdoc/helpers/string.py ``unescape``), which garbles any non-ASCII character in
them ("—" becomes "â\\x80\\x94"): emaspec writes STRING attributes only for what is ASCII
by construction and all free text as XHTML, which StrictDoc keeps as written. The round trip
through StrictDoc's command line, every attribute compared, is test_strictdoc_roundtrip.py.
"""

from __future__ import annotations

import html
import re
import shutil

import pytest

try:  # StrictDoc 0.33 (the test extra)
    from strictdoc.formats.reqif.reqif_reader import ReqIFReader
except ImportError:  # StrictDoc 0.30
    from strictdoc.backend.reqif.reqif_reader import ReqIFReader

from emaspec.render import build, outputs_for
from tests.conftest import SPECS


def _import(doc, tmp_path, name: str):
    path = tmp_path / f"{name}.reqif"
    path.write_bytes(outputs_for(doc, name, "reqif", None)[f"{name}.reqif"])
    (imported,) = ReqIFReader.read_from_file(str(path))
    return imported


def _nodes(nodes, out=None):
    out = [] if out is None else out
    for n in nodes:
        out.append(n)
        _nodes(getattr(n, "section_contents", None) or (), out)
    return out


def _text(node) -> str:
    """The imported statement: StrictDoc keeps the XHTML; its text content is the requirement's text."""
    return html.unescape(re.sub(r"<[^>]+>", "", node.reserved_statement or "")).strip()


def _requirements(imported) -> dict:
    return {
        n.reserved_uid: n
        for n in _nodes(imported.section_contents)
        if n.node_type == "REQUIREMENT" and n.reserved_uid is not None
    }


@pytest.fixture(scope="module", params=["tvc", "aileron"])
def shipped(request):
    _, doc = build(SPECS / f"{request.param}.yaml")
    return request.param, doc


def test_strictdoc_imports_every_requirement_and_heading(shipped, tmp_path):
    name, doc = shipped
    imported = _import(doc, tmp_path, name)
    assert imported.title == doc.title
    found = _requirements(imported)
    expected = doc.requirements()
    assert list(found) == [r.id for r in expected]  # every identifier, in document order
    depth = {r.id: s.number.count(".") + 2 for s in doc.all_sections() for r in s.requirements}
    for r in expected:
        node = found[r.id]
        assert _text(node) == r.text
        assert node.context.ng_level == depth[r.id]  # under its section, at its level
    # the headings: every section of the document, in order, at its level (so StrictDoc's own
    # numbering of them is the document's: 1 ... 6, 3.1, 3.2, ...)
    sections = [
        (n.reserved_title, n.context.ng_level) for n in _nodes(imported.section_contents) if n.node_type == "SECTION"
    ]
    assert sections == [(s.title, s.number.count(".") + 1) for s in doc.all_sections()]
    # traceability: a derived requirement keeps its "Derived from" relation
    for r in expected:
        relations = {(ref.ref_uid, ref.role) for ref in found[r.id].relations}
        assert relations == {(target, "Derived from") for target in r.derived_from}


def test_revision_2_changes_only_the_changed_requirement(tmp_path):
    # the aileron with a faster actuator speed: only that requirement's text changes, the acceleration's
    # that depends on it, and those of the component drivers derived from it (the screw speed, the nut's
    # d·n, the switching frequency: issue 22); every other requirement, its text and its place come through the same
    shutil.copytree(SPECS, tmp_path / "specs")
    spec = tmp_path / "specs" / "aileron.yaml"
    _, rev1 = build(spec)
    text = spec.read_text()
    assert "max_speed: {value: 70 mm/s, id: AIL-01-SPEED}" in text
    spec.write_text(
        text.replace("max_speed: {value: 70 mm/s, id: AIL-01-SPEED}", "max_speed: {value: 75 mm/s, id: AIL-01-SPEED}")
    )
    _, rev2 = build(spec)
    a = _requirements(_import(rev1, tmp_path, "rev1"))
    b = _requirements(_import(rev2, tmp_path, "rev2"))
    assert list(a) == list(b)
    changed = {uid for uid in a if (_text(a[uid]), a[uid].context.ng_level) != (_text(b[uid]), b[uid].context.ng_level)}
    # and the acceleration, which is the least the saturated model meets every dynamic requirement with at
    # the required speed (emaspec.report.limits: more speed with too little acceleration overshoots)
    assert changed == {
        "AIL-01-SPEED",
        "AIL-01-LIM-ACT-MAX-ACCELERATION",
        "AIL-01-CMP-SCREW-SPEED",
        "AIL-01-CMP-SCREW-DN",
        "AIL-01-CMP-PE-FREQUENCY",
        # and the mission's: it is filtered with the document's speed and acceleration (the specified
        # actuator, emaspec.analyses.verification.document_limits), which now follows it more closely:
        # its fatigue damage and the power module's junction cycling
        "AIL-01-MIS-FATIGUE",
        "AIL-01-CMP-PE-CYCLING",
    }
    assert "75 mm/s" in _text(b["AIL-01-SPEED"])


def test_an_informative_candidate_comes_through_as_informs_never_covered_by(shipped, tmp_path):
    # the derivation annex's candidates keep their relation's role in StrictDoc: an informative one
    # (a paper bound the verification fails, a filtered mission's extreme) "Informs" its requirement
    name, doc = shipped
    imported = _import(doc, tmp_path, name)
    nodes = {n.reserved_uid: n for n in _nodes(imported.section_contents) if n.node_type == "CANDIDATE"}
    assert list(nodes) == [c.id for c in doc.candidates()]
    assert any(c.informative for c in doc.candidates())
    for c in doc.candidates():
        role = "Governs" if c.governs else "Informs" if c.informative else "Covered by"
        assert {(ref.ref_uid, ref.role) for ref in nodes[c.id].relations} == {(c.requirement, role)}
