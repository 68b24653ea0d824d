"""The requirements document as ReqIF (OMG ReqIF 1.2, formal/2016-07-01), for requirements tools.

It follows the ReqIF Implementation Guide (prostep ivip/VDA, v1.8) so that DOORS, Polarion or
StrictDoc import it as a document and not as a bag of objects:

- the whole outline is one SPECIFICATION: every section a SPEC-OBJECT of type "Section" with
  ``ReqIF.ChapterName`` (its title; the tools number it from its place, which is the
  document's own numbering since every section 1-6 is there), holding its paragraphs and
  tables ("Information", ``ReqIF.Text`` as XHTML), its requirements, and in the derivation
  annex the candidates of the transient limits;
- a requirement is a SPEC-OBJECT of type "Requirement" whose IDENTIFIER, ``ReqIF.ForeignID``
  and ``ReqIF.Name`` are the requirement's identifier (stable across revisions:
  emaspec.spec.ids), with ``Quantity`` (what it bounds), ``ReqIF.Text`` (the "shall" sentence)
  and the document's other fields; ``Value`` is the bare number (an xsd:double literal, no
  digit grouping; a range is ``Minimum`` and ``Maximum``) in the unit ``Unit`` names;
- free text is XHTML; a STRING attribute holds only what is ASCII by construction (identifiers,
  numbers, the document's fixed words). StrictDoc (0.30.4 and 0.33.0) reads STRING values through
  Python's ``unicode_escape``, which garbles every other character whatever the XML says
  (a character reference too: the parser resolves it first); XHTML it keeps as written. The
  numbers are STRING and not REAL because StrictDoc refuses a file with an
  ATTRIBUTE-DEFINITION-REAL (NotImplementedError), and ``ReqIF.Name`` is the identifier
  because StrictDoc shows an XHTML name with its tags as the title;
- each file supplied beside the document (``Document.attachments``: test profiles, their play plan)
  is a SPEC-OBJECT of type "Attachment" in the section that lists them, with its ``File`` name,
  ``Size`` in bytes and ``SHA-256``; each requirement carries its ``Test conditions`` and
  ``Acceptance criterion``;
- SPEC-RELATIONS carry the traceability: "Derived from" (a requirement to the ones it is
  derived from), "Covered by" and "Governs" (a candidate to its requirement), and "Informs"
  (an informative candidate to the requirement it is shown beside: the paper's bound the
  verification fails, a filtered mission's extreme; the requirement does not cover it, so no
  "Covered by" claims it does);
- no attribute is empty (an attribute without a value is left out), CREATION-TIME and every
  LAST-CHANGE are the document's date.

The output is reproducible: identifiers are derived from the actuator id and each object's
own identity (never a random UUID or the clock), elements come in a fixed order. The
structure follows the normative schema http://www.omg.org/spec/ReqIF/20110401/reqif.xsd.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from xml.sax.saxutils import escape

from emaspec.report.markup import escape_xhtml, inline
from emaspec.report.model import (
    ATTACHMENTS_TABLE,
    Attachment,
    Candidate,
    Document,
    Requirement,
    Section,
    Table,
    plain,
)

REQIF_NAMESPACE = "http://www.omg.org/spec/ReqIF/20110401/reqif.xsd"
XHTML_NAMESPACE = "http://www.w3.org/1999/xhtml"
# The schema fixes REQ-IF-HEADER/REQ-IF-VERSION to "1.0" (<xsd:element fixed="1.0" ...>) for every
# ReqIF release that uses the 20110401 schema, 1.2 included: "1.2" there fails schema validation.
REQIF_VERSION = "1.0"
TOOL_ID = "emaspec"
# The string data type's MAX-LENGTH: at least this, more if a value is longer.
MIN_MAX_LENGTH = 32000

# (key, LONG-NAME, XHTML?) of each type's attributes, in output order.
REQUIREMENT_ATTRIBUTES: tuple[tuple[str, str, bool], ...] = (
    ("foreign-id", "ReqIF.ForeignID", False),
    ("name", "ReqIF.Name", False),
    ("quantity", "Quantity", True),
    ("text", "ReqIF.Text", True),
    ("value", "Value", False),
    ("minimum", "Minimum", False),
    ("maximum", "Maximum", False),
    ("unit", "Unit", True),
    ("bound", "Bound", False),
    ("rationale", "Rationale", True),
    ("verification", "Verification method", False),
    ("test-profile", "Test profile", True),
    ("conditions", "Test conditions", True),
    ("acceptance", "Acceptance criterion", True),
    ("source", "Source", True),
    ("derivation", "Derivation", True),
)
SECTION_ATTRIBUTES = (("chapter-name", "ReqIF.ChapterName", False),)
INFORMATION_ATTRIBUTES = (("text", "ReqIF.Text", True),)
CANDIDATE_ATTRIBUTES = (
    ("foreign-id", "ReqIF.ForeignID", False),
    ("name", "ReqIF.Name", False),
    ("quantity", "Quantity", True),
    ("text", "ReqIF.Text", True),
    ("value", "Value", True),
    ("source", "Source", True),
    ("derivation", "Derivation", True),
    ("status", "Status", False),  # StrictDoc's STATUS is single-line; ASCII by construction
)
# a file supplied beside the document (Document.attachments): what it is, and how to tell the very file
ATTACHMENT_ATTRIBUTES = (
    ("text", "ReqIF.Text", True),
    ("file", "File", True),
    ("size", "Size", False),  # bytes, a number: ASCII
    ("sha256", "SHA-256", False),  # 64 hex digits: ASCII
)
RELATION_TYPES = (
    ("derived-from", "Derived from"),
    ("covered-by", "Covered by"),
    ("governs", "Governs"),
    ("informs", "Informs"),  # an informative candidate: shown beside the requirement, never covered by it
)

# xsd:dateTime (XML Schema 1.0): date, "T", time, optional fraction and optional time zone.
_DATETIME = re.compile(r"-?\d{4,}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}(\.\d+)?(Z|[+-]\d{2}:\d{2})?")
# An xsd:ID is an NCName; the ASCII subset is what emaspec identifiers use (Identifier in spec/model.py).
_NCNAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]*")
_NOT_NCNAME_CHAR = re.compile(r"[^A-Za-z0-9_.\-]")
# Characters XML 1.0 cannot carry at all, not even as character references.
_NOT_XML_CHAR = re.compile("[^\t\n\r\u0020-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")
# Whitespace escaped as character references so that a parser gives it back unchanged: attribute
# value normalisation would turn a newline or tab into a space, and any parser drops a bare CR.
_ATTR_ENTITIES = {'"': "&quot;", "\n": "&#10;", "\r": "&#13;", "\t": "&#9;"}
_TEXT_ENTITIES = {"\r": "&#13;"}


@dataclass(frozen=True)
class _Object:
    """A SPEC-OBJECT to write: identifier, type key, LONG-NAME, its values {attribute key: (value, xhtml)}."""

    identifier: str
    type: str
    long_name: str
    values: dict


@dataclass(frozen=True)
class _Node:
    """A SPEC-HIERARCHY to write: its identifier, the SPEC-OBJECT it points to, and its children."""

    identifier: str
    object_id: str
    children: tuple[_Node, ...] = ()


class _Ids:
    """The document's identifiers: deterministic, checked as xsd:ID and unique."""

    def __init__(self, actuator_id: str):
        prefix = _NOT_NCNAME_CHAR.sub("_", actuator_id) or "actuator"
        # A leading underscore keeps the generated identifiers apart from the requirement IDs.
        self.prefix = f"_{prefix}"
        self.used: set[str] = set()

    def make(self, *parts: str) -> str:
        return self.claim(".".join((self.prefix, *(_NOT_NCNAME_CHAR.sub("-", p) for p in parts))))

    def unique(self, *parts: str) -> str:
        """Like make, with a numeric suffix when the same parts come twice (two identical tables)."""
        base = ".".join((self.prefix, *(_NOT_NCNAME_CHAR.sub("-", p) for p in parts)))
        ident, n = base, 2
        while ident in self.used:
            ident, n = f"{base}-{n}", n + 1
        return self.claim(ident)

    def claim(self, identifier: str, what: str = "generated identifier") -> str:
        if not _NCNAME.fullmatch(identifier):
            raise ValueError(f"ReqIF: {what} {identifier!r} is not a valid XML ID")
        if identifier in self.used:
            raise ValueError(f"ReqIF: {what} {identifier!r} is not unique in the document")
        self.used.add(identifier)
        return identifier


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", plain(text).lower()).strip("-") or "section"


def _xhtml_chars(text: str) -> str:
    """Plain text as XHTML character data; newline and CR as references, so the file keeps one element a line
    and no parser drops a CR."""
    return escape_xhtml(text).replace("\r", "&#13;").replace("\n", "&#10;")


def _xhtml_div(body: str) -> str:
    return f"<xhtml:div>{body}</xhtml:div>"


def _xhtml_table(t: Table) -> str:
    head = "".join(f"<xhtml:th>{escape_xhtml(c)}</xhtml:th>" for c in t.columns)
    rows = "".join(
        "<xhtml:tr>" + "".join(f"<xhtml:td>{inline('xhtml', cell)}</xhtml:td>" for cell in row) + "</xhtml:tr>"
        for row in t.rows
    )
    caption = f"<xhtml:caption>{escape_xhtml(t.caption)}</xhtml:caption>" if t.caption else ""
    return f"<xhtml:table>{caption}<xhtml:tr>{head}</xhtml:tr>{rows}</xhtml:table>"


# A number as the document displays it: an optional minus, digits grouped by thin spaces, a fraction.
_DISPLAYED_NUMBER = re.compile(r"[-\u2212]?\d{1,3}(?:\u2009\d{3})*(?:\d*)(?:\.\d+)?")


def _number(text: str) -> str:
    """A displayed number ("1 740 120", "−6.5") as an xsd:double literal ("1740120", "-6.5"); "" if it is none."""
    text = text.strip()
    if not _DISPLAYED_NUMBER.fullmatch(text):
        return ""
    return text.replace("\u2009", "").replace("\u2212", "-")


def _numbers(value: str, unit: str) -> dict[str, str]:
    """Value, or Minimum and Maximum for a range ("-25 deg to 20 deg"), as numbers in the unit Unit names.

    A value that is not a number (or two) in ``unit`` gives none: the text still states it.
    """
    bare = value.replace(f" {unit}", "") if unit else value
    parts = bare.split(" to ")
    numbers = [_number(p) for p in parts]
    if not all(numbers):
        return {}
    if len(numbers) == 1:
        return {"value": numbers[0]}
    if len(numbers) == 2:
        return {"minimum": numbers[0], "maximum": numbers[1]}
    return {}


def _typed(attributes: tuple[tuple[str, str, bool], ...], values: dict[str, str], rich: dict | None = None) -> dict:
    """{key: (value, xhtml)} in the attributes' order, empty values left out.

    An XHTML attribute's plain text becomes one escaped ``xhtml:div``; ``rich`` gives XHTML already made
    (a table). A STRING attribute takes what is ASCII by construction only (identifiers, numbers, the
    document's fixed words): StrictDoc reads STRING values through Python's ``unicode_escape``, which
    garbles every other character, while it keeps XHTML as written.
    """
    rich = rich or {}
    out = {}
    for key, _, xhtml in attributes:
        if key in rich:
            out[key] = (rich[key], True)
        elif values.get(key):
            out[key] = (_xhtml_div(_xhtml_chars(values[key])), True) if xhtml else (values[key], False)
    return out


def render_reqif(doc: Document, creation_time: str) -> str:
    """The document as a ReqIF XML file (UTF-8 text with its XML declaration).

    ``creation_time`` is an xsd:dateTime, e.g. ``2024-05-01T00:00:00Z``: the header's
    CREATION-TIME and every LAST-CHANGE. The same Document and time give the same bytes.
    Raises ValueError on a malformed time, a requirement ID that is not an XML ID or not
    unique, or text with characters XML cannot carry (``emaspec check`` reports those first,
    located in the spec, as EMA-SPEC-030 and EMA-SPEC-017).
    """
    if not _DATETIME.fullmatch(creation_time):
        raise ValueError(f"ReqIF: creation_time {creation_time!r} is not an xsd:dateTime (e.g. 2024-05-01T00:00:00Z)")
    ids = _Ids(doc.actuator_id)
    # Requirement and candidate IDs are claimed first: a generated identifier that collides is the one reported.
    for req in doc.requirements():
        ids.claim(req.id, "requirement ID")
    for cand in doc.candidates():
        ids.claim(cand.id, "candidate ID")

    header_id = ids.make("header")
    string_type = ids.make("datatype", "string")
    xhtml_type = ids.make("datatype", "xhtml")
    types = {
        "requirement": ("Requirement", REQUIREMENT_ATTRIBUTES),
        "section": ("Section", SECTION_ATTRIBUTES),
        "information": ("Information", INFORMATION_ATTRIBUTES),
        "candidate": ("Candidate", CANDIDATE_ATTRIBUTES),
        "attachment": ("Attachment", ATTACHMENT_ATTRIBUTES),
    }
    type_ids = {key: ids.make("type", key) for key in types}
    attr_ids = {(key, a): ids.make("attribute", key, a) for key, (_, attrs) in types.items() for a, _, _ in attrs}
    relation_type_ids = {key: ids.make("type", "relation", key) for key, _ in RELATION_TYPES}
    spec_type = ids.make("type", "specification")
    spec_id = ids.make("specification")

    objects: list[_Object] = []
    relations: list[tuple[str, str, str]] = []  # (relation type key, source, target)

    def node(section: Section, path: tuple[str, ...]) -> _Node:
        where = (*path, _slug(section.title))
        section_id = ids.unique("section", *where)
        objects.append(
            _Object(
                section_id,
                "section",
                f"{section.number} {section.title}".strip(),
                _typed(SECTION_ATTRIBUTES, {"chapter-name": plain(section.title)}),
            )
        )
        children: list[_Node] = []
        for i, p in enumerate(section.paragraphs):
            children.append(
                _leaf(
                    ids.unique("paragraph", *where, str(i + 1)),
                    "information",
                    "",
                    _typed(INFORMATION_ATTRIBUTES, {}, {"text": _xhtml_div(inline("xhtml", p))}),
                )
            )
        for t in section.tables:
            if section.candidates:
                continue  # the derivation annex's table: its candidates are objects of their own below
            if t.title == ATTACHMENTS_TABLE:
                # the attachments table: each file an object of its own
                for a in doc.attachments:
                    children.append(
                        _leaf(ids.unique("attachment", a.name), "attachment", a.name, _attachment_values(a))
                    )
                continue
            children.append(
                _leaf(
                    ids.unique("table", *where, _slug(t.title)),
                    "information",
                    t.caption,
                    _typed(INFORMATION_ATTRIBUTES, {}, {"text": _xhtml_div(_xhtml_table(t))}),
                )
            )
        for r in section.requirements:
            children.append(
                _leaf(r.id, "requirement", r.id, _requirement_values(doc, r), hierarchy=ids.make("hierarchy", r.id))
            )
            relations.extend(("derived-from", r.id, target) for target in r.derived_from)
        for c in section.candidates:
            children.append(_leaf(c.id, "candidate", c.id, _candidate_values(c), hierarchy=ids.make("hierarchy", c.id)))
            relations.append((_candidate_relation(c), c.id, c.requirement))
        children += [node(sub, where) for sub in section.subsections]
        return _Node(ids.unique("hierarchy", "section", *where), section_id, tuple(children))

    def _leaf(object_id, type_key, long_name, values, hierarchy=None) -> _Node:
        objects.append(_Object(object_id, type_key, long_name, values))
        return _Node(hierarchy or ids.make("hierarchy", object_id.removeprefix(ids.prefix + ".")), object_id)

    tree = tuple(node(s, ()) for s in doc.sections)
    known = {o.identifier for o in objects}
    relations = [r for r in relations if r[2] in known]

    longest = max((len(v) for o in objects for v, xhtml in o.values.values() if not xhtml), default=0)
    max_length = max(MIN_MAX_LENGTH, longest)

    t = creation_time
    out: list[str] = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<REQ-IF{_attrs(xmlns=REQIF_NAMESPACE)} xmlns:xhtml="{XHTML_NAMESPACE}">',
    ]
    w = out.append

    w("  <THE-HEADER>")
    w(f"    <REQ-IF-HEADER{_attrs(IDENTIFIER=header_id)}>")
    comment = f"Requirements of actuator {doc.actuator_id}, generated by emaspec {doc.emaspec_version}"
    if doc.spec_file:
        comment += f" from {doc.spec_file}"
    if doc.spec_sha256:
        comment += f" (SHA-256 {doc.spec_sha256})"
    w(f"      <COMMENT>{_text(comment)}</COMMENT>")
    w(f"      <CREATION-TIME>{_text(t)}</CREATION-TIME>")
    w(f"      <REQ-IF-TOOL-ID>{TOOL_ID}</REQ-IF-TOOL-ID>")
    w(f"      <REQ-IF-VERSION>{REQIF_VERSION}</REQ-IF-VERSION>")
    w(f"      <SOURCE-TOOL-ID>{_text(f'{TOOL_ID} {doc.emaspec_version}')}</SOURCE-TOOL-ID>")
    w(f"      <TITLE>{_text(doc.title)}</TITLE>")
    w("    </REQ-IF-HEADER>")
    w("  </THE-HEADER>")

    w("  <CORE-CONTENT>")
    w("    <REQ-IF-CONTENT>")

    w("      <DATATYPES>")
    w(
        f"        <DATATYPE-DEFINITION-STRING"
        f"{_attrs(IDENTIFIER=string_type, LAST_CHANGE=t, LONG_NAME='String', MAX_LENGTH=str(max_length))}/>"
    )
    w(f"        <DATATYPE-DEFINITION-XHTML{_attrs(IDENTIFIER=xhtml_type, LAST_CHANGE=t, LONG_NAME='XHTML')}/>")
    w("      </DATATYPES>")

    w("      <SPEC-TYPES>")
    for key, (name, attrs) in types.items():
        w(f"        <SPEC-OBJECT-TYPE{_attrs(IDENTIFIER=type_ids[key], LAST_CHANGE=t, LONG_NAME=name)}>")
        w("          <SPEC-ATTRIBUTES>")
        for a, long_name, xhtml in attrs:
            kind = "XHTML" if xhtml else "STRING"
            definition = _attrs(IDENTIFIER=attr_ids[(key, a)], LAST_CHANGE=t, LONG_NAME=long_name)
            w(f"            <ATTRIBUTE-DEFINITION-{kind}{definition}>")
            w("              <TYPE>")
            w(
                f"                <DATATYPE-DEFINITION-{kind}-REF>{xhtml_type if xhtml else string_type}"
                f"</DATATYPE-DEFINITION-{kind}-REF>"
            )
            w("              </TYPE>")
            w(f"            </ATTRIBUTE-DEFINITION-{kind}>")
        w("          </SPEC-ATTRIBUTES>")
        w("        </SPEC-OBJECT-TYPE>")
    for key, name in RELATION_TYPES:
        w(f"        <SPEC-RELATION-TYPE{_attrs(IDENTIFIER=relation_type_ids[key], LAST_CHANGE=t, LONG_NAME=name)}/>")
    w(f"        <SPECIFICATION-TYPE{_attrs(IDENTIFIER=spec_type, LAST_CHANGE=t, LONG_NAME='Specification')}/>")
    w("      </SPEC-TYPES>")

    w("      <SPEC-OBJECTS>")
    for o in objects:
        out.extend(_spec_object(o, t, type_ids[o.type], {a: attr_ids[(o.type, a)] for a, _, _ in types[o.type][1]}))
    w("      </SPEC-OBJECTS>")

    if relations:
        w("      <SPEC-RELATIONS>")
        for kind, source, target in relations:
            rel_id = ids.unique("relation", kind, source, target)
            w(f"        <SPEC-RELATION{_attrs(IDENTIFIER=rel_id, LAST_CHANGE=t)}>")
            w(f"          <SOURCE><SPEC-OBJECT-REF>{source}</SPEC-OBJECT-REF></SOURCE>")
            w(f"          <TARGET><SPEC-OBJECT-REF>{target}</SPEC-OBJECT-REF></TARGET>")
            w(f"          <TYPE><SPEC-RELATION-TYPE-REF>{relation_type_ids[kind]}</SPEC-RELATION-TYPE-REF></TYPE>")
            w("        </SPEC-RELATION>")
        w("      </SPEC-RELATIONS>")

    w("      <SPECIFICATIONS>")
    w(f"        <SPECIFICATION{_attrs(IDENTIFIER=spec_id, LAST_CHANGE=t, LONG_NAME=doc.title)}>")
    w("          <TYPE>")
    w(f"            <SPECIFICATION-TYPE-REF>{spec_type}</SPECIFICATION-TYPE-REF>")
    w("          </TYPE>")
    if tree:
        w("          <CHILDREN>")
        for n in tree:
            out.extend(_hierarchy(n, t, 12))
        w("          </CHILDREN>")
    w("        </SPECIFICATION>")
    w("      </SPECIFICATIONS>")

    w("    </REQ-IF-CONTENT>")
    w("  </CORE-CONTENT>")
    w("</REQ-IF>")
    return "\n".join(out) + "\n"


def _requirement_values(doc: Document, req: Requirement) -> dict:
    where = f"{doc.spec_file}:{req.line}" if doc.spec_file else f"line {req.line}"
    values = {
        "foreign-id": req.id,
        "name": req.id,
        "quantity": req.quantity,
        "text": req.text,
        **_numbers(req.value, req.unit),
        "unit": req.unit,
        "bound": req.bound,
        "rationale": req.rationale,
        "verification": req.verification,
        "test-profile": req.test_profile,
        "conditions": req.conditions,
        "acceptance": req.acceptance,
        "source": f"{req.source} ({where})" if req.source else where,
        "derivation": req.derivation,
    }
    return _typed(REQUIREMENT_ATTRIBUTES, values)


def _attachment_values(a: Attachment) -> dict:
    text = f"{a.name}: {a.description}." if a.description else a.name
    values = {"text": text, "file": a.name, "size": str(a.size), "sha256": a.sha256}
    return _typed(ATTACHMENT_ATTRIBUTES, values)


def _candidate_relation(c: Candidate) -> str:
    """The relation of a candidate to its requirement, as its status says: governs, informs, covered by."""
    return "governs" if c.governs else "informs" if c.informative else "covered-by"


def _candidate_values(c: Candidate) -> dict:
    status = "governs" if c.governs else "informative" if c.informative else f"covered by {c.requirement}"
    values = {
        "foreign-id": c.id,
        "name": c.id,
        "quantity": c.quantity,
        "text": f"{c.quantity}: {c.value} from {c.source} ({c.derivation}); {status}.",
        "value": c.value,
        "source": c.source,
        "derivation": c.derivation,
        "status": status,
    }
    return _typed(CANDIDATE_ATTRIBUTES, values)


def _spec_object(o: _Object, t: str, type_id: str, attr_ids: dict[str, str]) -> Iterator[str]:
    name = o.long_name or o.identifier
    yield f"        <SPEC-OBJECT{_attrs(IDENTIFIER=o.identifier, LAST_CHANGE=t, LONG_NAME=name)}>"
    yield "          <VALUES>"
    for key, (value, xhtml) in o.values.items():
        if xhtml:
            _check_chars(value, f"{o.identifier}, {key}")
            yield "            <ATTRIBUTE-VALUE-XHTML>"
            yield "              <DEFINITION>"
            yield f"                <ATTRIBUTE-DEFINITION-XHTML-REF>{attr_ids[key]}</ATTRIBUTE-DEFINITION-XHTML-REF>"
            yield "              </DEFINITION>"
            yield f"              <THE-VALUE>{value}</THE-VALUE>"
            yield "            </ATTRIBUTE-VALUE-XHTML>"
        else:
            yield f"            <ATTRIBUTE-VALUE-STRING{_attrs(THE_VALUE=value)}>"
            yield "              <DEFINITION>"
            yield f"                <ATTRIBUTE-DEFINITION-STRING-REF>{attr_ids[key]}</ATTRIBUTE-DEFINITION-STRING-REF>"
            yield "              </DEFINITION>"
            yield "            </ATTRIBUTE-VALUE-STRING>"
    yield "          </VALUES>"
    yield "          <TYPE>"
    yield f"            <SPEC-OBJECT-TYPE-REF>{type_id}</SPEC-OBJECT-TYPE-REF>"
    yield "          </TYPE>"
    yield "        </SPEC-OBJECT>"


def _hierarchy(node: _Node, t: str, indent: int) -> Iterator[str]:
    pad = " " * indent
    yield f"{pad}<SPEC-HIERARCHY{_attrs(IDENTIFIER=node.identifier, LAST_CHANGE=t)}>"
    yield f"{pad}  <OBJECT>"
    yield f"{pad}    <SPEC-OBJECT-REF>{node.object_id}</SPEC-OBJECT-REF>"
    yield f"{pad}  </OBJECT>"
    if node.children:
        yield f"{pad}  <CHILDREN>"
        for child in node.children:
            yield from _hierarchy(child, t, indent + 4)
        yield f"{pad}  </CHILDREN>"
    yield f"{pad}</SPEC-HIERARCHY>"


def _attrs(**attributes: str) -> str:
    """XML attributes in the given order (keyword underscores become dashes), escaped, double-quoted."""
    parts = []
    for name, value in attributes.items():
        _check_chars(value, f"attribute {name}")
        parts.append(f' {name.replace("_", "-")}="{escape(value, _ATTR_ENTITIES)}"')
    return "".join(parts)


def _text(value: str) -> str:
    _check_chars(value, "text")
    return escape(value, _TEXT_ENTITIES)


def _check_chars(value: str, where: str) -> None:
    bad = _NOT_XML_CHAR.search(value)
    if bad:
        raise ValueError(f"ReqIF: {where} holds U+{ord(bad.group()):04X}, which XML 1.0 cannot carry")
