"""Every requirement's rationale, test conditions and pass/fail criterion (emaspec.report.acceptance), in every format.

The reference of each number is the spec file itself (read as YAML text here, not through emaspec's
loader), the reduced document's play plan written beside the document, or, for a derived value,
the requirement's own SI value: a criterion must say the number of the shall it verifies.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import re
import shutil
import subprocess

import pytest
import yaml
from lxml import etree

from emaspec.render import outputs_for, render_run
from emaspec.report import acceptance
from emaspec.report.build import attach
from emaspec.report.markup import escape_html, escape_markdown, escape_typst
from emaspec.report.model import Attachment, Requirement, Section
from emaspec.spec.load import parse_spec
from tests.conftest import SPECS

NAMES = ("tvc", "aileron")
# a displayed number: digits grouped by thin spaces, a sign, a fraction
N = r"(-?\d[\d\u2009]*(?:\.\d+)?)"
REQIF = {"r": "http://www.omg.org/spec/ReqIF/20110401/reqif.xsd"}


@pytest.fixture(scope="module")
def yaml_spec():
    return {name: yaml.safe_load((SPECS / f"{name}.yaml").read_text(encoding="utf-8")) for name in NAMES}


def _by_id(doc) -> dict[str, Requirement]:
    return {r.id: r for r in doc.requirements()}


def _number(text: str) -> float:
    """A displayed number ("1 740 120", "-0.7", "−6.5") as a float."""
    return float(text.replace("\u2009", "").replace(" ", "").replace("\u2212", "-"))


def _quantity(text: str) -> tuple[float, str]:
    """A YAML quantity ("-0.7 dB", "0.12 s", "70 mm/s") as (number, unit)."""
    number, unit = str(text).split(" ", 1)
    return float(number), unit


# ---- every requirement, every format ----------------------------------------------------------------


def test_every_requirement_has_rationale_conditions_and_acceptance(docs):
    # before this pass: 26 of the aileron's 29 and all 22 of the TVC's had no acceptance, none had conditions
    counts = {name: len(doc.requirements()) for name, doc in docs.items()}
    # the aileron's three hinge limits are covered by its actuator ones: one shall per quantity (item 2);
    # and the component design drivers of issue 22 (section 3.3: TVC's 1, the aileron's 12) are requirements too
    # and the column's buckling is one shall, the component driver's, in place of the transmission's (- 1)
    assert counts == {"tvc": 22 + 1, "aileron": 26 + 12 - 1}
    for doc in docs.values():
        for r in doc.requirements():
            for field in ("rationale", "conditions", "acceptance"):
                text = getattr(r, field)
                assert text.strip() and text != "—", (r.id, field)
                assert "\n" not in text, (r.id, field)  # one line
            # paths belong to the traceability annex: the rationale names requirements by ID
            assert not re.search(r"\b(?:dynamics|limits|mission|transmission|endurance)\.[a-z_]", r.rationale), (
                r.id,
                r.rationale,
            )


def test_markdown_html_and_typst_print_them(docs):
    for name, doc in docs.items():
        md = outputs_for(doc, name, "markdown", None)[f"{name}.md"].decode()
        html = outputs_for(doc, name, "html", None)[f"{name}.html"].decode()
        typ = outputs_for(doc, name, "typst", None)[f"{name}.typ"].decode()
        # the verification matrix's rows: a requirement, then its method (the trace's rows give a spec line)
        methods = ("test", "analysis", "inspection")
        rows = {
            line.split(" | ")[0].removeprefix("| "): line
            for line in md.splitlines()
            if line.startswith("| ") and line.count(" | ") >= 3 and line.split(" | ")[1] in methods
        }
        for r in doc.requirements():
            # the requirement's rationale under its shall, in each format, escaped for it
            assert f"*Rationale:* {escape_markdown(r.rationale)}" in md, r.id
            assert escape_html(r.rationale) in html, r.id
            assert escape_typst(r.rationale) in typ, r.id
            # its row of the verification matrix: method, conditions, acceptance, none of them "—"
            row = rows[escape_markdown(r.id)]
            cells = [c.strip() for c in row.strip("|").split(" | ")]
            assert cells[1:] == [r.verification, escape_markdown(r.conditions), escape_markdown(r.acceptance)], r.id
            for text in (r.conditions, r.acceptance):
                assert escape_html(text) in html and escape_typst(text) in typ, r.id


def test_json_and_reqif_carry_them(docs):
    for name, doc in docs.items():
        data = json.loads(outputs_for(doc, name, "json", None)[f"{name}.json"])

        def walk(s):
            yield s
            for x in s["subsections"]:
                yield from walk(x)

        found = {r["id"]: r for top in data["sections"] for s in walk(top) for r in s["requirements"]}
        root = etree.fromstring(outputs_for(doc, name, "reqif", None)[f"{name}.reqif"])
        names = {
            d.get("IDENTIFIER"): d.get("LONG-NAME")
            for d in root.iterfind(".//r:SPEC-ATTRIBUTES/*", REQIF)
            if d.get("IDENTIFIER")
        }
        for r in doc.requirements():
            for field in ("rationale", "conditions", "acceptance"):
                assert found[r.id][field] == getattr(r, field)
            (obj,) = root.iterfind(f".//r:SPEC-OBJECT[@IDENTIFIER='{r.id}']", REQIF)
            values = {}
            for v in obj.iterfind(".//r:ATTRIBUTE-VALUE-XHTML", REQIF):
                ref = v.find(".//r:ATTRIBUTE-DEFINITION-XHTML-REF", REQIF).text
                values[names[ref]] = "".join(v.find("r:THE-VALUE", REQIF).itertext())
            assert values["Rationale"] == r.rationale
            assert values["Test conditions"] == r.conditions
            assert values["Acceptance criterion"] == r.acceptance


@pytest.mark.skipif(shutil.which("pdftotext") is None, reason="pdftotext (poppler) not installed")
def test_the_pdf_prints_them(docs, tmp_path):
    # the PDF's text, each line's ends joined: every requirement's ID in its matrix row and the opening
    # words of its criterion (table cells are set ragged, never hyphenated)
    doc = docs["tvc"]
    pdf = tmp_path / "tvc.pdf"
    pdf.write_bytes(outputs_for(doc, "tvc", "pdf", None)["tvc.pdf"])
    text = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    flat = " ".join(text.split()).replace("\u2019", "'")  # Typst sets an apostrophe as a typographic one
    for r in doc.requirements():
        # an ID that wraps at one of its hyphens in a narrow cell comes out of pdftotext without that
        # hyphen (it takes a line-end hyphen for hyphenation): the ID is printed whole, the text layer
        # joins it; counted either way (a known limit of the PDF search, said in the README)
        wrapped = {r.id[:i] + r.id[i + 1 :] for i, ch in enumerate(r.id) if ch == "-"}
        found = flat.count(r.id) + sum(flat.count(w) for w in wrapped)
        assert found >= 3, r.id  # the shall, the matrix, the trace
        assert " ".join(r.acceptance.split()[:6]) in flat, r.id
    assert flat.count("Rationale:") == len(doc.requirements())


# ---- the attachments ----------------------------------------------------------------------------


def test_attachments_are_listed_with_the_sha256_of_the_written_file(tmp_path):
    run = render_run(SPECS / "aileron.yaml", tmp_path, "markdown,json,reqif", jobs=1)
    md = (tmp_path / "aileron.md").read_text(encoding="utf-8")
    data = json.loads((tmp_path / "aileron.json").read_text(encoding="utf-8"))
    listed = {a["file"]: a for a in data["attachments"]}
    assert set(listed) == {"aileron.equivalent_sine.csv", "aileron.equivalent_step.csv", "aileron.test_profiles.yaml"}
    root = etree.fromstring((tmp_path / "aileron.reqif").read_bytes())
    for name, entry in listed.items():
        written = (tmp_path / name).read_bytes()  # the file as render wrote it beside the document
        assert tmp_path / name in run.written
        assert entry["sha256"] == hashlib.sha256(written).hexdigest() and entry["size"] == len(written)
        assert entry["description"]
        (row,) = [line for line in md.splitlines() if line.startswith(f"| {escape_markdown(name)} | ")]
        # the table shows the digest in groups of eight digits, so that a PDF cell can wrap it
        assert row.rsplit(" | ", 1)[1].removesuffix(" |").replace(" ", "") == entry["sha256"]
        (obj,) = root.iterfind(f".//r:SPEC-OBJECT[@LONG-NAME='{name}']", REQIF)
        strings = [v.get("THE-VALUE") for v in obj.iterfind(".//r:ATTRIBUTE-VALUE-STRING", REQIF)]
        assert strings == [str(len(written)), hashlib.sha256(written).hexdigest()]
    # the test profiles the matrix cites are among them
    cited = {f.strip() for r in _by_id_json(data).values() for f in r["test_profile"].split(",") if f.strip()}
    assert cited and cited <= set(listed)


def _by_id_json(data):
    def walk(s):
        yield s
        for x in s["subsections"]:
            yield from walk(x)

    return {r["id"]: r for top in data["sections"] for s in walk(top) for r in s["requirements"]}


def test_a_document_without_attachments_lists_none(docs):
    section_4 = next(s for s in docs["tvc"].sections if s.number == "4")
    assert docs["tvc"].attachments == () and [t.title for t in section_4.tables] == ["Verification matrix"]


def test_any_attachment_is_listed_in_every_format(docs):
    # a file another part adds after the build (a model, as an FMU will be) is listed like the test profiles
    model = Attachment("tvc.fmu", b"PK\x03\x04 a model", "the specified actuator as an FMU (FMI 2.0)")
    doc = attach(docs["tvc"], model)
    files = {**outputs_for(doc, "tvc", "markdown", None), **outputs_for(doc, "tvc", "json", None)}
    files.update(outputs_for(doc, "tvc", "reqif", None))
    assert files["tvc.fmu"] == model.data  # written beside the document
    digest = hashlib.sha256(model.data).hexdigest()
    assert json.loads(files["tvc.json"])["attachments"] == [
        {"file": "tvc.fmu", "description": model.description, "size": len(model.data), "sha256": digest}
    ]
    md = files["tvc.md"].decode()
    (row,) = [line for line in md.splitlines() if line.startswith("| tvc.fmu | ")]
    assert row.rsplit(" | ", 1)[1].removesuffix(" |").replace(" ", "") == digest
    root = etree.fromstring(files["tvc.reqif"])
    (obj,) = root.iterfind(".//r:SPEC-OBJECT[@LONG-NAME='tvc.fmu']", REQIF)
    assert [v.get("THE-VALUE") for v in obj.iterfind(".//r:ATTRIBUTE-VALUE-STRING", REQIF)] == [
        str(len(model.data)),
        digest,
    ]
    # tables stay numbered in reading order, the new one included
    assert [t.number for t in doc.tables()] == list(range(1, len(doc.tables()) + 1))
    with pytest.raises(ValueError, match="same name"):
        attach(doc, model)


# ---- each criterion family: its numbers are its requirement's ---------------------------------------


def test_harmonic_criteria_state_the_bode_table_and_its_frequency_points(docs, yaml_spec):
    for name in NAMES:
        reqs = _by_id(docs[name])
        harmonic = yaml_spec[name]["dynamics"]["harmonic"]
        amplitude = _quantity(harmonic["amplitude"])
        for i, band in enumerate(harmonic["bands"]):
            stem = band.get("id") or f"{yaml_spec[name]['actuator']['id']}-BODE-{i + 1}"
            for part in ("gain", "phase"):
                for bound, word in (("min", "at least"), ("max", "at most")):
                    if bound not in band.get(part, {}):
                        continue
                    r = reqs[f"{stem}-{part.upper()}-{bound.upper()}"]
                    stated, unit = _quantity(band[part][bound])
                    m = re.search(rf"is {word} {N} {unit} at every frequency point", r.acceptance)
                    assert m and _number(m.group(1)) == stated, (r.id, r.acceptance)
                    assert re.search(r"measurement uncertainty at most \d", r.acceptance)
                    # the demand amplitude of the Bode table
                    assert f"amplitude {_g_text(amplitude)}" in r.conditions, r.conditions
                    # the points: the band's ends (0 Hz tested at 0.1 Hz), at most half an octave apart
                    low, high = _quantity(band["from"])[0], _quantity(band["to"])[0]
                    m = re.search(r"frequency points (.+?) Hz of the band", r.conditions)
                    points = [float(p) for p in m.group(1).split(", ")]
                    assert points[-1] == high and points[0] == (low if low > 0 else min(0.1, high / 4))
                    # shown to 4 digits: each ratio within half an octave, to that rounding (5e-4)
                    assert all(b / a <= 2**0.5 * (1 + 1e-3) for a, b in itertools.pairwise(points))


def _g_text(q: tuple[float, str]) -> str:
    return f"{q[0]:g} {q[1]}"


def test_frequency_points_are_geometric_and_reach_both_ends():
    # 0.4 to 2 Hz: log2(5) = 2.32 octaves, so 5 half-octave steps (6 points) of 5^(1/5) each
    points = acceptance.frequency_points(0.4, 2.0)
    assert len(points) == 6 and points[0] == 0.4 and math.isclose(points[-1], 2.0, rel_tol=1e-12)
    assert all(math.isclose(b / a, 5 ** (1 / 5), rel_tol=1e-12) for a, b in itertools.pairwise(points))
    # a band from 0 Hz starts at 0.1 Hz (or a quarter of its end); a narrow band keeps its middle point
    assert acceptance.frequency_points(0.0, 0.4)[0] == 0.1 and acceptance.frequency_points(0.0, 0.2)[0] == 0.05
    assert len(acceptance.frequency_points(5.0, 7.0)) == 3


def test_step_criteria_state_the_step_its_band_and_its_bound(docs, yaml_spec):
    for name in NAMES:
        reqs = _by_id(docs[name])
        for i, step in enumerate(yaml_spec[name]["dynamics"]["steps"]):
            stem = step.get("id") or f"{yaml_spec[name]['actuator']['id']}-STEP-{i + 1}"
            start, unit = _quantity(step["from"])
            end = _quantity(step["to"])[0]
            t = _quantity(step["response_time"])[0]
            time = reqs[f"{stem}-TIME"]
            assert f"from {start:g} {unit} to {end:g} {unit}" in time.conditions
            m = re.search(rf"is at most {N} s; timing uncertainty at most one sample \({N} ms\)", time.acceptance)
            assert m and _number(m.group(1)) == t
            # the sampling period is a two-hundredth of the bound, shown to 4 digits
            assert math.isclose(_number(m.group(2)), t / 200 * 1e3, rel_tol=5e-4)
            # the 95 % to 105 % band about the final value, in the step's unit
            lo, hi = sorted((end - 0.05 * (end - start), end + 0.05 * (end - start)))
            m = re.search(rf"last entry into {N} {unit} to {N} {unit}", time.acceptance)
            assert math.isclose(_number(m.group(1)), lo, rel_tol=5e-4, abs_tol=1e-12)
            assert math.isclose(_number(m.group(2)), hi, rel_tol=5e-4, abs_tol=1e-12)
            if "overshoot" in step:
                over = reqs[f"{stem}-OVERSHOOT"]
                share = _quantity(step["overshoot"])[0]
                m = re.search(rf"is at most {N} %: the output never passes {N} {unit}", over.acceptance)
                assert m and _number(m.group(1)) == share
                assert math.isclose(_number(m.group(2)), end + share / 100 * (end - start), rel_tol=5e-4)


def test_limit_criteria_state_the_limit_and_where_it_is_measured(docs, yaml_spec):
    reqs = _by_id(docs["aileron"])
    limits = yaml_spec["aileron"]["limits"]
    speed = limits["actuator"]["max_speed"]["value"]
    # stated limits: the criterion's number is the spec's, in the spec's unit or the document's display unit
    cases = {
        "AIL-01-SPEED": (rf"reaches at least {N} mm/s in each direction", _quantity(speed)[0]),
        "AIL-01-LIM-ACT-MAX-LOAD": (rf"Under the load of {N} kN", _quantity(limits["actuator"]["max_load"])[0]),
        "AIL-01-LIM-ACT-STALL-LOAD": (rf"Under the load of {N} kN", _quantity(limits["actuator"]["stall_load"])[0]),
    }
    # the hinge's speed, acceleration and moment are covered by the actuator's shalls (one shall per
    # quantity across frames, issue 20 item 2): no criterion of their own
    assert not {"AIL-01-LIM-HINGE-MAX-SPEED", "AIL-01-LIM-HINGE-MAX-LOAD", "AIL-01-LIM-HINGE-MAX-ACCELERATION"} & set(
        reqs
    )
    for rid, (pattern, stated) in cases.items():
        m = re.search(pattern, reqs[rid].acceptance)
        assert m and _number(m.group(1)) == stated, (rid, reqs[rid].acceptance)
        assert re.search(r"uncertainty at most \d+ %", reqs[rid].acceptance), rid
    # the load test runs at a tenth of the speed requirement, across the middle 80 % of the -35..35 mm travel
    assert (
        "from -28 mm to 28 mm and back at a tenth of AIL-01-SPEED's 70 mm/s"
        in reqs["AIL-01-LIM-ACT-MAX-LOAD"].conditions
    )
    # the stall load holds within 1 % of the 70 mm travel
    assert "within 0.7 mm (1 % of the travel)" in reqs["AIL-01-LIM-ACT-STALL-LOAD"].acceptance
    # a travel: both of its ends
    travel = reqs["AIL-01-LIM-ACT-TRAVEL"].acceptance
    assert "reaches -35 mm and 35 mm" in travel and limits["actuator"]["travel"] == ["-35 mm", "35 mm"]
    # derived limits (TVC): the number is the requirement's SI value in deg/s and deg/s², to 4 digits
    tvc = _by_id(docs["tvc"])
    for rid, unit in (("TVC-01-LIM-ACT-MAX-SPEED", "deg/s"), ("TVC-01-LIM-ACT-MAX-ACCELERATION", "deg/s²")):
        r = tvc[rid]
        m = re.search(rf"reaches at least {N} {unit} in each", r.acceptance)
        assert m and math.isclose(_number(m.group(1)), math.degrees(r.si), rel_tol=5e-4), r.acceptance
        # no travel stated: the largest step the dynamics state (0 to 5.5 deg)
        assert "Position step demand from 0 deg to 5.5 deg and back" in r.conditions


def test_part_and_rating_criteria_state_their_rating(docs, yaml_spec):
    reqs = _by_id(docs["aileron"])
    t = yaml_spec["aileron"]["transmission"]
    for rid, key, unit in (
        ("AIL-01-TRN-STATIC-LOAD", "rolling_static_load", "kN"),
        ("AIL-01-TRN-ROD-END", "rod_end_max_pressure", "MPa"),
    ):
        m = re.search(rf"is at least {N} {unit}", reqs[rid].acceptance)
        assert m and _number(m.group(1)) == _quantity(t[key])[0], reqs[rid].acceptance
        # the load it is analysed at: the stall load requirement, by its ID and value
        assert "32 kN (AIL-01-LIM-ACT-STALL-LOAD)" in reqs[rid].conditions
    # the column's buckling is one shall, the component driver's (1.5 times the 32 kN transient load, paper
    # section 2), whose rationale gives the stated rod rating (50 kN in the spec) and its margin
    assert "AIL-01-TRN-BUCKLING" not in reqs
    column = reqs["AIL-01-CMP-SCREW-BUCKLING"]
    assert "48 kN" in column.text and "the rod at full extension, 50 kN, meets it: margin 4.167 %" in column.rationale
    rating = reqs["AIL-01-TRN-DYNAMIC-LOAD"]
    m = re.search(rf"C_a \(ISO 3408-5\) is at least {N} kN", rating.acceptance)
    assert m and math.isclose(_number(m.group(1)) * 1e3, rating.si, rel_tol=5e-4)
    # the stated screw's margin stays in the rationale (C_a = 30 kN in the spec)
    assert "C_a = 30 kN" in rating.rationale and "margin of +" in rating.rationale


def test_mission_criteria_state_the_plan_s_profile(docs):
    files = {a.name: a.data for a in docs["aileron"].attachments}
    plan = yaml.safe_load(files["aileron.test_profiles.yaml"])
    reqs = _by_id(docs["aileron"])
    sine = next(p for p in plan["profiles"] if p["requirement"] == "AIL-01-MIS-FATIGUE")
    fatigue = reqs["AIL-01-MIS-FATIGUE"]
    # the plan's criterion is the document's, and its cycle count the requirement's
    assert fatigue.acceptance == sine["acceptance"]
    m = re.search(rf"All {N} cycles completed", fatigue.acceptance)
    assert m and _number(m.group(1)) == sine["repeat"] == fatigue.si
    m = re.search(rf"at {N} Hz of amplitude {N} mm about {N} mm under a constant load of {N} kN", fatigue.conditions)
    for shown, si, scale in zip(
        m.groups(), ("frequency", "amplitude", "centre", "load"), (1, 1e3, 1e3, 1e-3), strict=True
    ):
        assert math.isclose(_number(shown), sine[si] * scale, rel_tol=5e-4), si
    # its running time: cycles over frequency
    m = re.search(rf", {N} h of running", fatigue.conditions)
    assert math.isclose(_number(m.group(1)), sine["repeat"] / sine["frequency"] / 3600, rel_tol=5e-4)
    step = next(p for p in plan["profiles"] if p["requirement"] == "AIL-01-MIS-THERMAL")
    thermal = reqs["AIL-01-MIS-THERMAL"]
    assert thermal.acceptance == step["acceptance"]
    m = re.search(
        rf"for the whole {N} s from a cold start; the motor winding stays at or below {N} °C", thermal.acceptance
    )
    assert m and _number(m.group(1)) == step["duration"]  # grouped as the document writes numbers (2 400)
    # the winding limit the shall states (insulation class F: 155 °C less 10 K)
    assert f"winding temperature of {m.group(2)} °C" in thermal.text and float(m.group(2)) == 145
    assert math.isclose(
        _number(re.search(rf"stall load of {N} kN", thermal.conditions).group(1)) * 1e3, step["load"], rel_tol=5e-4
    )
    assert "an ambient of 70 °C" in thermal.conditions  # thermal.ambient_temperature: 70 degC


def test_life_criterion_states_the_life(docs, yaml_spec):
    r = _by_id(docs["aileron"])["AIL-01-LIFE-FLIGHTS"]
    m = re.search(rf"a life of at least {N} flights", r.acceptance)
    assert m and _number(m.group(1)) == yaml_spec["aileron"]["endurance"]["life_flights"]
    assert "of 1.25 h" in r.conditions  # flight_duration: 75 min


def test_a_requirement_of_no_known_family_gets_its_method_s_criterion():
    # the family comes from the identifier: one the spec cannot carry is of none
    spec = parse_spec(SPECS / "tvc.yaml").spec
    new = Requirement(
        "TVC-01-NEW",
        "The actuator shall weigh at most 4 kg.",
        "4 kg",
        "kg",
        "at most",
        "",
        "inspection",
        "",
        0,
        "",
        quantity="mass",
    )
    (section,) = acceptance.complete((Section("3.9", "New", requirements=(new,)),), spec)
    (done,) = section.requirements
    assert done.acceptance == "The inspected mass is at most 4 kg."
    assert done.conditions and done.rationale
