"""The document agrees with its own analysis (issue 20): what it cites it lists, its scope is its own,
its shall sentences carry no spec paths, its title block is complete, what is no requirement says so."""

from __future__ import annotations

import re

import pytest

from emaspec.render import build, outputs_for
from emaspec.report import citations
from tests.conftest import SPECS

# a standard as a reader recognises one, whether or not the registry knows it
STANDARD = re.compile(r"\b(?:ISO|IEC|ASTM|MIL-STD|SAE|EN|DO|RTCA|ARP|AS)[ -]?[A-Z]?\d[\w.-]*\d")


@pytest.fixture(scope="module")
def docs():
    out = {}
    for name in ("tvc", "aileron"):
        report, doc = build(SPECS / f"{name}.yaml", figures=False)
        assert doc is not None, report.findings
        out[name] = doc
    return out


def markdown(doc, name: str) -> str:
    return outputs_for(doc, name, "markdown", None)[f"{name}.md"].decode()


def section(md: str, number: str) -> str:
    """The Markdown of main section ``number`` (its heading to the next main heading)."""
    return re.split(r"^## \d ", md.split(f"\n## {number} ", 1)[1], maxsplit=1, flags=re.M)[0]


def listed(doc) -> list[tuple[str, str]]:
    applicable = next(s for s in doc.sections if s.number == "2")
    return [tuple(row) for row in applicable.tables[0].rows]


def test_every_standard_the_text_names_is_listed_with_its_edition_and_only_those(docs):
    for name, doc in docs.items():
        md = markdown(doc, name)
        body = md.replace(section(md, "2"), "")
        named = set(STANDARD.findall(body))
        rows = listed(doc)
        listed_standards = {STANDARD.match(ident).group(0) for kind, ident in rows if kind == "Standard"}
        assert named == listed_standards, name
        for kind, ident in rows:
            if kind == "Standard":  # the edition: a year after a colon, or the reapproval
                assert re.search(r":(19|20)\d\d,|\(reapproved (19|20)\d\d\)", ident), ident
    assert {s for k, s in listed(docs["tvc"]) if k == "Standard"} == set()  # the TVC cites no standard
    assert [k for k, _ in listed(docs["aileron"]) if k == "Standard"] == ["Standard"] * 4
    assert {STANDARD.match(s).group(0) for k, s in listed(docs["aileron"]) if k == "Standard"} == {
        "ISO 3408-5",
        "ASTM E1049-85",
        "IEC 60085",
        "IEC 60034-1",
    }


def test_the_paper_is_cited_with_its_authors_date_and_venue(docs):
    for doc in docs.values():
        assert ("Method", citations.PAPER.reference) in listed(doc)
    assert citations.PAPER.reference.startswith(
        'A. Reysset, M. Budinger, J.-C. Maré, "Mission profiles analysis: guidelines to aircraft actuators '
        'new technology specification", conference paper, September 2014, Université de Toulouse, INSA/UPS, '
        "Institut Clément Ader"
    )
    assert "the emaspec paper" not in markdown(docs["tvc"], "tvc")


def test_the_insulation_limit_cites_its_two_standards(docs):
    thermal = next(r for r in docs["aileron"].requirements() if r.id == "AIL-01-MIS-THERMAL")
    assert (
        "a winding temperature of 145 °C (insulation class F of IEC 60085: 155 °C less its 10 K hot-spot "
        "allowance of IEC 60034-1) at an ambient temperature of 70 °C" in thermal.text
    )


def test_a_document_that_cites_nothing_lists_nothing():
    assert citations.cited(["The actuator shall move.", "ISO 3408-50 is another standard."]) == ()
    assert citations.cited(["paper eq 17", "C_a (ISO 3408-5)"]) == (citations.PAPER, citations.ISO_3408_5)


def scope(doc) -> list[str]:
    return list(next(s for s in doc.sections if s.number == "1").paragraphs)


def test_the_scope_is_the_specs_own(docs, tmp_path):
    # the TVC is a launcher's, with no mission: no aircraft maker, no mission profiles in its scope
    assert scope(docs["tvc"]) == [
        "This specification states the requirements of the Thrust vector control actuator (TVC-01), a rotary "
        "electromechanical actuator, for its supplier. It is issued by Example launcher programme.",
        "Its requirements (section 3) cover dynamic performance (3.1) and transient limits (3.2).",
        "It was compiled by emaspec from the requirement spec tvc.yaml.",
    ]
    ail = scope(docs["aileron"])
    assert ail[2] == (
        "Its requirements (section 3) cover interfaces and kinematics (3.1), dynamic performance (3.2), "
        "transient limits (3.3), mission profiles (3.4) and endurance (3.5)."
    )
    assert ail[3] == (
        "It was compiled by emaspec from the requirement spec aileron.yaml; its recorded mission profiles enter "
        "it only as equivalent simplified profiles, never as recorded samples."
    )
    for doc in docs.values():
        assert not any("aircraft maker" in p for p in scope(doc))
    # document.scope: the issuer's own words come first after the identification, as paragraphs
    text = (SPECS / "tvc.yaml").read_text()
    text = text.replace(
        "  status: draft\n",
        "  status: draft\n  scope: |\n    Thrust vector control of the upper stage.\n\n    Qualification *only*.\n",
    )
    (tmp_path / "tvc.yaml").write_text(text)
    report, doc = build(tmp_path / "tvc.yaml", figures=False)
    assert doc is not None, report.findings
    assert scope(doc)[1:3] == ["Thrust vector control of the upper stage.", "Qualification *only*."]
    assert "Qualification \\*only\\*." in markdown(doc, "tvc")  # free text, escaped
