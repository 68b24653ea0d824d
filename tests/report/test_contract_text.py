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
    # the TVC cites one standard: the atmospheric conditions its tests are made at (section 4)
    assert {STANDARD.match(s).group(0) for k, s in listed(docs["tvc"]) if k == "Standard"} == {"IEC 60068-1"}
    # the rod end's friction moment (issue 22's component drivers) cites ISO 12240-1
    assert [k for k, _ in listed(docs["aileron"]) if k == "Standard"] == ["Standard"] * 6
    assert {STANDARD.match(s).group(0) for k, s in listed(docs["aileron"]) if k == "Standard"} == {
        "ISO 3408-5",
        "ISO 12240-1",
        "ASTM E1049-85",
        "IEC 60085",
        "IEC 60034-1",
        "IEC 60068-1",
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
        "Its requirements (section 3) cover dynamic performance (3.1), transient limits (3.2) and component "
        "design drivers (3.3).",
        "It was compiled by emaspec from the requirement spec tvc.yaml.",
    ]
    ail = scope(docs["aileron"])
    assert ail[2] == (
        "Its requirements (section 3) cover interfaces and kinematics (3.1), dynamic performance (3.2), "
        "transient limits (3.3), component design drivers (3.4), mission profiles (3.5) and endurance (3.6)."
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


def trace_rows(doc) -> dict[str, tuple]:
    annex = next(s for s in doc.all_sections() if s.title == "Traceability")
    return {row[0]: row for row in annex.tables[0].rows}


def test_shall_sentences_carry_ids_and_their_paths_and_lines_are_in_the_annex(docs):
    for name, doc in docs.items():
        md = markdown(doc, name)
        trace = trace_rows(doc)
        for r in doc.requirements():
            # the requirement as every format prints it: its ID, its sentence, its verification method
            md_line = next(line for line in md.splitlines() if line.startswith(f"- **{r.id}** "))
            assert md_line.endswith(f"*(verification: {r.verification})*"), md_line
            assert ", line " not in md_line and f"`{r.source}`" not in md_line
            # and where it comes from, in the traceability annex, to the line
            assert trace[r.id][:4] == (r.id, f"{name}.yaml:{r.line}", r.source, r.derivation)
            assert r.line > 0 and r.source
        html = outputs_for(doc, name, "html", None)[f"{name}.html"].decode()
        assert ", line " not in html.split('id="s6')[0].split('id="s3"')[1]
    # ReqIF and JSON keep the trace as attributes
    tvc = docs["tvc"]
    reqif = outputs_for(tvc, "tvc", "reqif", None)["tvc.reqif"].decode()
    step = next(r for r in tvc.requirements() if r.id == "TVC-01-STEP-2-TIME")
    assert (
        f"<THE-VALUE><xhtml:div>{step.source} (tvc.yaml:{step.line})</xhtml:div></THE-VALUE>" in reqif
    )  # XHTML: StrictDoc
    import json

    dumped = json.loads(outputs_for(tvc, "tvc", "json", None)["tvc.json"])
    reqs = [r for s in dumped["sections"] for x in _walk(s) for r in x["requirements"]]
    assert {"id": step.id, "source": step.source, "line": step.line}.items() <= next(
        r for r in reqs if r["id"] == step.id
    ).items()


def _walk(s: dict):
    yield s
    for x in s["subsections"]:
        yield from _walk(x)


def test_the_verified_limits_name_requirements_not_paths(docs):
    derived = next(s for s in docs["tvc"].all_sections() if s.title == "Derived model (informative)")
    assert (
        "below it the speed limit misses TVC-01-STEP-4-TIME and the acceleration limit TVC-01-STEP-4-TIME."
        in derived.paragraphs[1]
    )


def test_the_title_block_has_lines_to_sign_and_says_what_was_not_given(docs, tmp_path):
    md = markdown(docs["tvc"], "tvc")
    head = md.split("**Contents**")[0]
    assert "| Classification | not given |\n" in head and "**Distribution:** not given\n" in head
    assert (
        "| | name | role | signature | date |\n|---|---|---|---|---|\n"
        "| Prepared by | A. Martin | Actuation systems engineer | | |\n"
        "| Checked by | not given | — | | |\n"
        "| Approved by | not given | — | | |\n"
    ) in head
    # the revision's author, from document.revisions[].author
    assert "| A | 2026-05-04 | Paper 4.1.2, tables 1 and 2, as written there. | A. Martin |\n" in head
    ail = markdown(docs["aileron"], "aileron").split("**Contents**")[0]
    assert "| Classification | Company confidential |\n" in ail
    assert "| Approved by | C. Duval | Chief engineer, flight controls | | |\n" in ail
    # a revision without an author says so; a spec without a document section still has its lines to sign
    text = (SPECS / "tvc.yaml").read_text().replace(", author: A. Martin}", "}")
    (tmp_path / "tvc.yaml").write_text(text)
    _, doc = build(tmp_path / "tvc.yaml", figures=False)
    assert "as written there. | not given |\n" in markdown(doc, "tvc")
    text = re.sub(r"^document:\n(  .*\n|    .*\n)+", "", (SPECS / "tvc.yaml").read_text(), flags=re.M)
    (tmp_path / "tvc.yaml").write_text(text)
    _, doc = build(tmp_path / "tvc.yaml", figures=False)
    assert "| Prepared by | not given | — | | |\n| Checked by | not given | — | | |\n" in markdown(doc, "tvc")
    assert "No revision history is recorded" in markdown(doc, "tvc")
    html = outputs_for(docs["tvc"], "tvc", "html", None)["tvc.html"].decode()
    assert "<tr><th>Checked by</th><td>not given</td><td>—</td><td></td><td></td></tr>" in html


def test_the_pdf_page_header_carries_the_classification(docs):
    from io import BytesIO

    pypdf = pytest.importorskip("pypdf")
    pdf = pypdf.PdfReader(BytesIO(outputs_for(docs["aileron"], "aileron", "pdf", None)["aileron.pdf"]))
    for page in pdf.pages[1:3]:
        first = page.extract_text().splitlines()[0]
        assert first.startswith("Company confidential") and "AIL-01-RS-001 revision B" in first, first
    tvc = pypdf.PdfReader(BytesIO(outputs_for(docs["tvc"], "tvc", "pdf", None)["tvc.pdf"]))
    assert "confidential" not in tvc.pages[1].extract_text().splitlines()[0]


# the tables of section 3 that state the spec's own requirements or interface, not an analysis (the pass
# region is a requirement of its own where document.requirements asks for it: emaspec.report.limits)
NORMATIVE_TABLES = {"Mechanism", "Step response", "Pass region of the speed and acceleration limits"}


def test_everything_in_section_3_that_is_no_requirement_is_marked_informative(docs):
    for doc in docs.values():
        requirements = next(s for s in doc.sections if s.number == "3")
        for s in requirements.walk():
            for f in s.figures:
                assert f.informative and f.caption.endswith(" (informative)"), f.caption
            for t in s.tables:
                normative = t.title in NORMATIVE_TABLES or t.title.startswith("Harmonic performance, demand")
                assert t.informative is not normative, t.title
                assert t.caption.endswith(" (informative)") is t.informative
    ail = markdown(docs["aileron"], "aileron")
    # Table 7 is the transient limits' margins of the dynamic requirements at the normative pair
    for caption in (
        "**Table 7 — Margins of the dynamic requirements at the normative speed and acceleration (informative)**",
        # the junction-temperature cycles and the component drivers' table (issue 22) follow it, before the mission's
        "**Table 9 — Component design drivers against the stated components (informative)**",
        "**Table 12 — Severe points for motor checks (Pareto fronts, paper eq 19; the 40 of largest load of 70) "
        "(informative)**",
        "**Table 13 — Equivalent dynamic load (root mean cube over the distance) and the dynamic load rating it "
        "needs (informative)**",
        "**Table 6 — Derived figures (informative)**",
        "**Table 4 — Harmonic performance, demand amplitude 0.1 mm**",
    ):
        assert caption in ail
    assert "Informative: over the hinge range the transmission angle stays above 60.16 deg (at -25 deg)." in ail
    # ReqIF: the same caption, in the table's XHTML (where StrictDoc keeps its characters) and as the
    # object's LONG-NAME; its identifier (from the title) does not move
    reqif = outputs_for(docs["aileron"], "aileron", "reqif", None)["aileron.reqif"].decode()
    assert "<xhtml:caption>Table 10 — Mission extremes at the actuator (informative)</xhtml:caption>" in reqif
    assert 'LONG-NAME="Table 10 — Mission extremes at the actuator (informative)"' in reqif


def test_every_figure_is_marked_informative():
    # with its figures (the fixture has none): the TVC's four, all in section 3
    report, doc = build(SPECS / "tvc.yaml")
    assert doc is not None, report.findings
    assert [f.caption for f in doc.figures()] == [
        "Figure 1 — Bode diagram of the model with the table's bounds (paper fig 9) (informative)",
        "Figure 2 — Operating area in the frequency plane (paper fig 8) (informative)",
        "Figure 3 — Saturated model's step responses against their limits (paper fig 7), with the verified speed "
        "and acceleration limits (informative)",
        "Figure 4 — Speed and acceleration limits with which the saturated model meets every requirement "
        "(paper fig 7) (informative)",
    ]
    md = markdown(doc, "tvc")
    assert "*Figure 1 — Bode diagram of the model with the table's bounds (paper fig 9) (informative)*" in md


def definitions(doc):
    return next(s for s in doc.all_sections() if s.number == "1.1")


def test_a_definitions_section_states_frames_signs_and_units(docs):
    ail = definitions(docs["aileron"])
    assert ail.title == "Definitions" and ail.tables[0].title == "Frames, signs and units"
    rows = {r[0]: r[1:] for r in ail.tables[0].rows}
    # MIS-FATIGUE's "constant load of -8.039 kN" means the actuator pulls
    assert rows["actuator load F"] == (
        "actuator output",
        "the force the actuator applies, positive when it pushes (in extension); a negative load pulls",
        "N, kN",
    )
    assert rows["actuator position x"] == (
        "actuator output",
        "in extension, from the position at zero surface deflection",
        "mm",
    )
    assert rows["hinge moment T"][1] == "the moment the actuator applies to the surface, positive in +β"
    assert rows["reduction ratio λ = dx/dβ"][1].startswith("signed: λ < 0 where a positive deflection decreases x")
    assert "The dynamic performance (demand and output) is stated at the actuator output." in ail.paragraphs
    fatigue = next(r for r in docs["aileron"].requirements() if r.id == "AIL-01-MIS-FATIGUE")
    assert "under a constant load of -8.039 kN" in fatigue.text
    # the TVC: rotary, no kinematics, no hinge: its own rows only
    tvc = {r[0]: r[1:] for r in definitions(docs["tvc"]).tables[0].rows}
    assert list(tvc) == ["output angle θ", "output speed, acceleration", "output torque", "gain", "phase"]
    assert tvc["output angle θ"][1] == "in the sense of a positive demand, from the position of zero demand"
    assert "- 1.1 Definitions" in markdown(docs["tvc"], "tvc").split("## 1 Scope")[0]
