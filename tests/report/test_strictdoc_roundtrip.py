"""The shipped specs' ReqIF through StrictDoc and back, as a user runs it: ReqIF → SDoc → HTML and ReqIF.

The commands are the README's (StrictDoc's command line, not its library):

    strictdoc convert --reqif-import-markup HTML aileron.reqif sdoc/
    strictdoc export --formats html,reqif-sdoc --reqif-multiline-is-xhtml --output-dir out/ sdoc/

Every object comes back in the same place of the outline, with every attribute and every
character: a STRING attribute as written (emaspec writes only ASCII ones), an XHTML attribute as
the XHTML StrictDoc kept (its HTML, namespace stripped, which StrictDoc's ReqIF carries as the
text of an xhtml:p); every relation between the same objects with the same role. StrictDoc
gives its own SPEC-OBJECT identifiers (UUIDs); the requirement's identity is its
ReqIF.ForeignID, which it keeps (its UID).

The StrictDoc of the test extra runs always; another one (e.g. the 0.30.4 the suite pinned
before) runs when EMASPEC_STRICTDOC names its ``strictdoc`` executable.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from xml.sax.saxutils import escape

import pytest
from lxml import etree

from emaspec.render import build, outputs_for
from tests.conftest import SPECS

reqif_parser = pytest.importorskip("reqif.parser")

_PINNED = Path(sys.executable).with_name("strictdoc")
_STRICTDOCS = [pytest.param(str(_PINNED), id="pinned")]
if os.environ.get("EMASPEC_STRICTDOC"):
    _STRICTDOCS.append(pytest.param(os.environ["EMASPEC_STRICTDOC"], id="EMASPEC_STRICTDOC"))

# StrictDoc names its types by SDoc tag (the LONG-NAME upper-cased); the attributes keep their LONG-NAME
_TYPE_NAMES = {
    "SECTION": "Section",
    "INFORMATION": "Information",
    "REQUIREMENT": "Requirement",
    "CANDIDATE": "Candidate",
    "ATTACHMENT": "Attachment",
}


def _run(args: list[str], cwd: Path) -> None:
    done = subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, f"{' '.join(args)}:\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
    assert "error:" not in done.stdout + done.stderr, done.stdout[-3000:] + done.stderr[-3000:]


def _canonical(xhtml: str) -> str:
    """XHTML in one spelling (C14N 2.0): the same elements and characters, however they were escaped."""
    return etree.canonicalize(f"<r>{xhtml}</r>")


def _exported_xhtml(value: str) -> str:
    """The HTML field StrictDoc kept, from the XHTML its ReqIF export writes for it (namespace stripped).

    StrictDoc writes each paragraph of the field as an xhtml:p: 0.33 puts the field's HTML source in it as
    text, 0.30 the HTML itself as elements.
    """
    paragraphs = []
    for p in etree.fromstring(value.encode()):
        if len(p):
            inner = escape(p.text or "") + "".join(etree.tostring(c, encoding="unicode") for c in p)
        else:
            inner = p.text or ""
        paragraphs.append(inner)
    return _canonical("\n\n".join(paragraphs))


def _outline(path: Path, exported: bool) -> list:
    """Every object in hierarchy order: (level, type, {attribute LONG-NAME: text}); then the relations."""
    bundle = reqif_parser.ReqIFParser.parse(str(path))
    assert bundle.exceptions == []
    content = bundle.core_content.req_if_content
    (spec,) = content.specifications
    names = {
        d.identifier: d.long_name for t in content.spec_types for d in getattr(t, "attribute_definitions", None) or []
    }
    nodes, foreign = [], {}
    for h in bundle.iterate_specification_hierarchy(spec):
        obj = bundle.get_spec_object_by_ref(h.spec_object)
        kind = bundle.get_spec_object_type_by_ref(obj.spec_object_type).long_name
        values = {}
        for a in obj.attributes:
            if a.attribute_type.name == "XHTML":
                xhtml = a.value_stripped_xhtml  # the XHTML without its namespace prefix, as StrictDoc reads it
                values[names[a.definition_ref]] = _exported_xhtml(xhtml) if exported else _canonical(xhtml)
            else:
                assert a.attribute_type.name == "STRING"
                values[names[a.definition_ref]] = a.value
        foreign[obj.identifier] = values.get("ReqIF.ForeignID", obj.identifier)
        nodes.append((h.level, _TYPE_NAMES.get(kind, kind), values))
    relation_names = {t.identifier: t.long_name for t in content.spec_types}
    relations = sorted(
        (foreign[r.source], foreign[r.target], relation_names[r.relation_type_ref])
        for r in content.spec_relations or []
    )
    return [spec.long_name, nodes, relations]


@pytest.fixture(scope="module", params=["tvc", "aileron"])
def written(request, tmp_path_factory):
    name = request.param
    _, doc = build(SPECS / f"{name}.yaml")
    folder = tmp_path_factory.mktemp(name)
    path = folder / f"{name}.reqif"
    path.write_bytes(outputs_for(doc, name, "reqif", None)[f"{name}.reqif"])
    return name, doc, path


@pytest.mark.parametrize("strictdoc", _STRICTDOCS)
def test_round_trip_keeps_every_object_attribute_character_and_relation(written, strictdoc, tmp_path):
    name, doc, path = written
    _run([strictdoc, "convert", "--reqif-import-markup", "HTML", str(path), str(tmp_path / "sdoc")], tmp_path)
    _run(
        [
            strictdoc,
            "export",
            "--formats",
            "html,reqif-sdoc",
            "--reqif-multiline-is-xhtml",
            "--output-dir",
            str(tmp_path / "out"),
            str(tmp_path / "sdoc"),
        ],
        tmp_path,
    )
    ours = _outline(path, exported=False)
    theirs = _outline(tmp_path / "out" / "reqif" / "output.reqif", exported=True)
    assert theirs[0] == ours[0] == doc.title
    assert len(theirs[1]) == len(ours[1])
    for mine, back in zip(ours[1], theirs[1], strict=True):
        assert back == mine  # level, type, every attribute's every character
    assert theirs[2] == ours[2]  # every relation, by ForeignID and role
    # what was at stake: every requirement, a non-ASCII text, the derivation StrictDoc once read as RST
    requirements = [values["ReqIF.ForeignID"] for _, kind, values in theirs[1] if kind == "Requirement"]
    assert requirements == [r.id for r in doc.requirements()]
    assert {(r.id, target, "Derived from") for r in doc.requirements() for target in r.derived_from} <= set(theirs[2])
    # the document's page: named after the SDoc file, "<stem>.html" (0.30) or "<stem>.sdoc.html" (0.33)
    (sdoc,) = (tmp_path / "sdoc").glob("*.sdoc")
    names = (f"{sdoc.stem}.html", f"{sdoc.name}.html")
    (html,) = (p for p in (tmp_path / "out" / "html").rglob("*.html") if p.name in names)
    page = html.read_text(encoding="utf-8")
    for r in doc.requirements():
        assert r.id in page
    if name == "aileron":
        assert "integral |F|^3 |V| dt" in page  # the derivation StrictDoc's RST reader refused
        assert "least gain of the actuator output, 0–1 Hz" in page
