"""The ReqIF renderer: parsed back by strictdoc's `reqif`, valid against the OMG schema, reproducible.

The import by a real requirements tool (StrictDoc 0.30) of the shipped specs' documents is
tests/report/test_strictdoc.py.
"""

from __future__ import annotations

import dataclasses
import html
import os
import re
import xml.etree.ElementTree as ET

import pytest

from emaspec.report.model import Document, Requirement, Section, Table
from emaspec.report.reqif import REQIF_NAMESPACE, render_reqif

reqif_parser = pytest.importorskip("reqif.parser")

T = "2024-05-01T12:00:00Z"
NS = {"r": REQIF_NAMESPACE}


def _req(rid: str, text: str, value: str, unit: str, rationale: str, verification: str, **kw) -> Requirement:
    fields = {
        "bound": "at most",
        "source": f"dynamics.{rid.lower()}",
        "line": 10,
        "derivation": "stated",
        **kw,
    }
    return Requirement(
        id=rid, text=text, value=value, unit=unit, rationale=rationale, verification=verification, **fields
    )


REQS = (
    _req(
        "TVC-01-R001",
        'The actuator shall reach 90 % of a 2° step in at most 0.12 s & hold it "without overshoot" < 5 %.',
        "0.12 s",
        "s",
        "Loop bandwidth & stability margins <see 3.1>.",
        "test",
        line=42,
    ),
    _req(
        "TVC-01-R002",
        "The stall force shall be at least 12 kN.",
        "12 kN",
        "kN",
        "Peak hinge moment times 1.5.\nSee the load case table.",
        "analysis",
        bound="at least",
        derivation="eq. (7)",
        derived_from=("TVC-01-R001",),
    ),
    _req(
        "TVC-01-R003",
        "The position sensor resolution shall be at most 5 µm.",
        "5 µm",
        "µm",
        "Quantisation below\tthe dead band.",
        "inspection",
        test_profile="step-small",
    ),
    _req(
        "TVC-01-R004",
        "The actuator shall operate from −55 °C to +70 °C ('ambient').",
        "",
        "°C",
        "DO-160 category A2 & B.",
        "test",
        bound="",
    ),
    _req(
        "TVC-01-R005",
        "Each requirement of 3 shall be verified by the method given with it.",
        "",
        "",
        "",
        "inspection",
        bound="",
        source="",
    ),
)


def _document() -> Document:
    r1, r2, r3, r4, r5 = REQS
    return Document(
        title='TVC-01 actuator "procurement" specification & notes',
        actuator_id="TVC-01",
        spec_file="specs/tvc.yaml",
        spec_sha256="0" * 64,
        emaspec_version="0.1.0",
        date="2024-05-01",
        sections=(
            Section("1", "Scope", paragraphs=("This specification covers <one> actuator.",)),
            Section(
                "3",
                "Requirements",
                subsections=(
                    Section(
                        "3.1",
                        "Performance & dynamics",
                        requirements=(r1, r2),
                        subsections=(Section("3.1.1", "Sensors", requirements=(r3,)),),
                    ),
                    Section("3.2", "Environment", requirements=(r4,)),
                    Section("3.3", "Interfaces", tables=(Table("Connectors", ("Pin",), (("1",),)),)),
                ),
            ),
            Section("4", "Verification", requirements=(r5,)),
            Section("6", "Notes", paragraphs=("Nothing.",)),
        ),
    )


@pytest.fixture(scope="module")
def xml() -> str:
    return render_reqif(_document(), T)


@pytest.fixture(scope="module")
def bundle(xml):
    return reqif_parser.ReqIFParser.parse_from_string(xml)


def _content(bundle):
    return bundle.core_content.req_if_content


def _attribute_names(bundle) -> dict[str, str]:
    """ATTRIBUTE-DEFINITION identifier -> LONG-NAME, over every SPEC-OBJECT-TYPE."""
    names = {}
    for spec_type in _content(bundle).spec_types:
        for definition in getattr(spec_type, "attribute_definitions", None) or []:
            names[definition.identifier] = definition.long_name
    return names


def _values(bundle, spec_object) -> dict[str, str]:
    names = _attribute_names(bundle)
    return {names[a.definition_ref]: a.value for a in spec_object.attributes}


def _type_name(bundle, spec_object) -> str:
    return bundle.get_spec_object_type_by_ref(spec_object.spec_object_type).long_name


def test_well_formed_with_declaration(xml):
    assert xml.startswith('<?xml version="1.0" encoding="UTF-8"?>\n')
    root = ET.fromstring(xml.encode("utf-8"))
    assert root.tag == f"{{{REQIF_NAMESPACE}}}REQ-IF"
    assert [c.tag.split("}")[1] for c in root] == ["THE-HEADER", "CORE-CONTENT"]
    content = root.find("r:CORE-CONTENT/r:REQ-IF-CONTENT", NS)
    assert [c.tag.split("}")[1] for c in content] == [
        "DATATYPES",
        "SPEC-TYPES",
        "SPEC-OBJECTS",
        "SPEC-RELATIONS",
        "SPECIFICATIONS",
    ]


def _validate_against_schema(xml: str) -> None:
    """Validate against the OMG reqif.xsd (20110401, the normative schema of ReqIF 1.2) shipped with `reqif`."""
    xmlschema = pytest.importorskip("xmlschema")
    import reqif

    schema = xmlschema.XMLSchema(os.path.join(os.path.dirname(reqif.__file__), "reqif_schema", "reqif.xsd"))
    schema.validate(xml)


def test_valid_against_the_omg_schema(xml):
    _validate_against_schema(xml)


def test_parses_without_errors(bundle):
    assert bundle.exceptions == []
    assert bundle.namespace_info.namespace == REQIF_NAMESPACE
    assert bundle.namespace_info.doctype_is_present
    assert bundle.namespace_info.encoding == "UTF-8"


def test_header(bundle):
    header = bundle.req_if_header
    assert header.title == _document().title
    assert header.creation_time == T
    assert header.req_if_tool_id == "emaspec"
    assert header.source_tool_id == "emaspec 0.1.0"
    assert header.req_if_version == "1.0"  # fixed by the schema, for ReqIF 1.2 too
    assert "specs/tvc.yaml" in header.comment and "0" * 64 in header.comment


def _xhtml_text(value: str) -> str:
    """An XHTML attribute's text: one xhtml:div, its text content with every character as written."""
    assert value.startswith("<xhtml:div>") and value.endswith("</xhtml:div>"), value
    return html.unescape(re.sub("<[^>]+>", "", value))


def test_requirements_round_trip(bundle):
    objects = [o for o in _content(bundle).spec_objects if _type_name(bundle, o) == "Requirement"]
    assert [o.identifier for o in objects] == [r.id for r in REQS]
    xhtml = {"Quantity", "ReqIF.Text", "Unit", "Rationale", "Test profile", "Acceptance criterion", "Source"}
    xhtml.add("Derivation")
    for obj, req in zip(objects, REQS, strict=True):
        values = _values(bundle, obj)
        assert obj.long_name == req.id
        assert obj.last_change == T
        types = {names: a.attribute_type.name for names, a in zip(values, obj.attributes, strict=True)}
        assert {k for k, kind in types.items() if kind == "XHTML"} == xhtml & set(values)
        assert {k for k, kind in types.items() if kind == "STRING"} == set(values) - xhtml
        text = {k: _xhtml_text(v) if k in xhtml else v for k, v in values.items()}
        # the ReqIF Implementation Guide's standard attributes
        assert text["ReqIF.ForeignID"] == req.id
        assert text["ReqIF.Name"] == req.id
        assert "Quantity" not in text  # none given
        assert text["ReqIF.Text"] == req.text
        assert text.get("Unit", "") == req.unit
        assert text.get("Rationale", "") == req.rationale  # newline and tab kept
        assert text["Verification method"] == req.verification
        assert text["Derivation"] == req.derivation
        assert text.get("Bound", "") == req.bound
        assert text.get("Test profile", "") == req.test_profile
        where = f"specs/tvc.yaml:{req.line}"
        assert text["Source"] == (f"{req.source} ({where})" if req.source else where)
        # no attribute is empty: one without a value is left out (StrictDoc refuses THE-VALUE="")
        assert all(v for v in text.values())
    # Value is the number in the unit Unit names, as an xsd:double literal (not "0.12 s" beside "s")
    assert [_values(bundle, o).get("Value") for o in objects] == ["0.12", "12", "5", None, None]


def test_values_are_numbers():
    # thin-space grouping and a Unicode minus are display: Value is the bare number; a range is
    # Minimum and Maximum; a value that is not a number in its unit gives none (the text states it)
    reqs = (
        dataclasses.replace(REQS[0], id="N-1", value="1\u2009740\u2009120 cycles", unit="cycles"),
        dataclasses.replace(REQS[0], id="N-2", value="\u22126.5 deg", unit="deg"),
        dataclasses.replace(REQS[0], id="N-3", value="-25 deg to 20 deg", unit="deg"),
        dataclasses.replace(REQS[0], id="N-4", value="193.4 deg/s\u00b2", unit="deg/s\u00b2"),
        dataclasses.replace(REQS[0], id="N-5", value="about 3 s", unit="s"),
    )
    doc = dataclasses.replace(_document(), sections=(Section("3", "Requirements", requirements=reqs),))
    bundle = reqif_parser.ReqIFParser.parse_from_string(render_reqif(doc, T))
    numbers = [
        {k: v for k, v in _values(bundle, o).items() if k in ("Value", "Minimum", "Maximum")}
        for o in _content(bundle).spec_objects
        if _type_name(bundle, o) == "Requirement"
    ]
    assert numbers == [
        {"Value": "1740120"},
        {"Value": "-6.5"},
        {"Minimum": "-25", "Maximum": "20"},
        {"Value": "193.4"},
        {},
    ]


def test_derived_from_is_a_relation(bundle):
    (relation,) = _content(bundle).spec_relations
    assert (relation.source, relation.target) == ("TVC-01-R002", "TVC-01-R001")
    kind = bundle.lookup.get_spec_type_by_ref(relation.relation_type_ref)
    assert kind.long_name == "Derived from"


def test_escaping_kept_in_the_file(xml):
    assert "&amp;" in xml and "&lt;" in xml and "&quot;" in xml
    assert "2°" in xml and "<xhtml:div>µm</xhtml:div>" in xml  # UTF-8, not character references
    assert "Peak hinge moment times 1.5.&#10;See" in xml
    # inside the XHTML text the markup of the requirement stays text
    assert "&lt;see 3.1&gt;" in xml and "<see" not in xml


def _tree(bundle, hierarchies):
    out = []
    for h in hierarchies or []:
        obj = bundle.get_spec_object_by_ref(h.spec_object)
        kind = _type_name(bundle, obj)
        if kind == "Section":
            out.append((_values(bundle, obj)["ReqIF.ChapterName"], _tree(bundle, h.children)))
        elif kind == "Information":
            out.append("info")
        else:
            out.append(obj.identifier)
    return out


def test_hierarchy_is_the_whole_outline(bundle):
    (spec,) = _content(bundle).specifications
    assert spec.long_name == _document().title
    assert spec.last_change == T
    # every section, each with its paragraphs and tables as information, its requirements
    # and its subsections, in reading order
    assert _tree(bundle, spec.children) == [
        ("Scope", ["info"]),
        (
            "Requirements",
            [
                (
                    "Performance & dynamics",
                    ["TVC-01-R001", "TVC-01-R002", ("Sensors", ["TVC-01-R003"])],
                ),
                ("Environment", ["TVC-01-R004"]),
                ("Interfaces", ["info"]),
            ],
        ),
        ("Verification", ["TVC-01-R005"]),
        ("Notes", ["info"]),
    ]
    levels = [h.level for h in bundle.iterate_specification_hierarchy(spec)]
    assert levels == [1, 2, 1, 2, 3, 3, 3, 4, 2, 3, 2, 3, 1, 2, 1, 2]


def test_every_hierarchy_points_to_an_object(bundle):
    (spec,) = _content(bundle).specifications
    for h in bundle.iterate_specification_hierarchy(spec):
        assert bundle.lookup.spec_object_exists(h.spec_object)
        assert h.last_change == T


def test_identifiers_deterministic_and_unique(xml):
    root = ET.fromstring(xml)
    identifiers = [e.get("IDENTIFIER") for e in root.iter() if e.get("IDENTIFIER") is not None]
    assert len(identifiers) == len(set(identifiers))
    req_ids = {r.id for r in REQS}
    assert all(i in req_ids or i.startswith("_TVC-01.") for i in identifiers)
    changes = {e.get("LAST-CHANGE") for e in root.iter() if e.get("LAST-CHANGE") is not None}
    assert changes == {T}


def test_byte_identical(xml):
    assert render_reqif(_document(), T) == xml
    assert render_reqif(_document(), T).encode("utf-8") == xml.encode("utf-8")


def test_time_only_changes_the_times(xml):
    other = render_reqif(_document(), "2030-01-02T03:04:05+01:00")
    assert other.replace("2030-01-02T03:04:05+01:00", T) == xml


def test_bad_creation_time():
    for bad in ("2024-05-01", "2024-05-01 12:00:00", "yesterday", ""):
        with pytest.raises(ValueError, match="xsd:dateTime"):
            render_reqif(_document(), bad)


def _with_requirement(req: Requirement) -> Document:
    doc = _document()
    sections = (*doc.sections, Section("7", "Extra", requirements=(req,)))
    return dataclasses.replace(doc, sections=sections)


def test_duplicate_requirement_id_refused():
    with pytest.raises(ValueError, match="not unique"):
        render_reqif(_with_requirement(REQS[0]), T)


def test_invalid_requirement_id_refused():
    with pytest.raises(ValueError, match="not a valid XML ID"):
        render_reqif(_with_requirement(dataclasses.replace(REQS[0], id="1 bad")), T)


def test_control_character_refused():
    with pytest.raises(ValueError, match="U\\+0007"):
        render_reqif(_with_requirement(dataclasses.replace(REQS[0], id="X-1", text="bell\a")), T)


def test_empty_document():
    doc = dataclasses.replace(_document(), sections=(Section("1", "Scope"),))
    out = render_reqif(doc, T)
    _validate_against_schema(out)
    bundle = reqif_parser.ReqIFParser.parse_from_string(out)
    assert bundle.exceptions == []
    (spec,) = _content(bundle).specifications
    assert [bundle.get_spec_object_by_ref(h.spec_object).long_name for h in spec.children] == ["1 Scope"]


def test_string_attributes_are_ascii_and_free_text_xhtml():
    # StrictDoc garbles any non-ASCII character of a STRING value (it reads them through unicode_escape):
    # free text, captions and quantities included, is XHTML; what is STRING is ASCII
    req = dataclasses.replace(
        REQS[0], id="X-1", quantity="least gain, 0–1 Hz", value="1\u2009740\u2009120 cycles", unit="cycles"
    )
    table = Table("Mission — extremes", ("a",), (("µ",),), number=6)
    doc = dataclasses.replace(
        _document(), sections=(Section("3", "Requirements", tables=(table,), requirements=(req, *REQS[1:])),)
    )
    xml = render_reqif(doc, T)
    root = ET.fromstring(xml)
    strings = [e.get("THE-VALUE") for e in root.iter(f"{{{REQIF_NAMESPACE}}}ATTRIBUTE-VALUE-STRING")]
    assert strings and all(s.isascii() for s in strings)
    assert "<xhtml:caption>Table 6 — Mission — extremes</xhtml:caption>" in xml
    bundle = reqif_parser.ReqIFParser.parse_from_string(xml)
    (obj,) = (o for o in _content(bundle).spec_objects if o.identifier == "X-1")
    values = _values(bundle, obj)
    assert values["Quantity"] == "<xhtml:div>least gain, 0–1 Hz</xhtml:div>"
    assert values["ReqIF.Name"] == "X-1" and values["Value"] == "1740120"
    _validate_against_schema(xml)


def _relations(bundle) -> set[tuple[str, str, str]]:
    """(source, target, relation type LONG-NAME) of every SPEC-RELATION."""
    return {
        (r.source, r.target, bundle.lookup.get_spec_type_by_ref(r.relation_type_ref).long_name)
        for r in _content(bundle).spec_relations or []
    }


def test_an_informative_candidate_informs_its_requirement_and_claims_no_coverage():
    # issue 20 items 1-2: the paper's bound the verification fails, or a filtered mission's extreme, is
    # shown beside the requirement for information; the requirement does not cover it, so its relation
    # is "Informs", never "Covered by" (which says the requirement's value meets it)
    from emaspec.report.model import Candidate

    def cand(cid, **kw):
        return Candidate(cid, "TVC-01-R002", "force", "12 kN", "x", "stated", **kw)

    annex = Section(
        "A",
        "Derivation",
        candidates=(
            cand("C-GOV", governs=True),
            cand("C-COV", governs=False),
            cand("C-INF", governs=False, informative=True),
        ),
    )
    doc = dataclasses.replace(_document(), sections=(*_document().sections, annex))
    xml = render_reqif(doc, T)
    _validate_against_schema(xml)
    relations = _relations(reqif_parser.ReqIFParser.parse_from_string(xml))
    assert {r for r in relations if r[0].startswith("C-")} == {
        ("C-GOV", "TVC-01-R002", "Governs"),
        ("C-COV", "TVC-01-R002", "Covered by"),
        ("C-INF", "TVC-01-R002", "Informs"),
    }


@pytest.mark.parametrize("name", ["tvc.yaml", "aileron.yaml"])
def test_the_shipped_documents_informative_candidates_claim_no_coverage(name):
    # the documents render writes (figures off, as the ReqIF has none): every informative candidate
    # (TVC's paper bounds, the aileron's filtered mission extremes) informs, and is covered by nothing
    from emaspec.render import build
    from tests.conftest import SPECS

    _, doc = build(SPECS / name, figures=False)
    relations = _relations(reqif_parser.ReqIFParser.parse_from_string(render_reqif(doc, T)))
    informative = [c for c in doc.candidates() if c.informative]
    assert informative  # both documents have some: else the test proves nothing
    for c in doc.candidates():
        kind = "Governs" if c.governs else "Informs" if c.informative else "Covered by"
        assert {(s, t, k) for s, t, k in relations if s == c.id} == {(c.id, c.requirement, kind)}
