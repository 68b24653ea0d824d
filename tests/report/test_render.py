"""emaspec render: every format, deterministic, traceable, and nothing half-written on failure."""

from __future__ import annotations

import difflib
import re
import shutil

import pytest

from emaspec.render import build, outputs_for
from tests.conftest import SPECS


@pytest.fixture(scope="module")
def tvc_doc():
    report, doc = build(SPECS / "tvc.yaml")
    assert doc is not None, report.findings
    return doc


def test_every_format_and_the_outline(tvc_doc):
    for fmt in ("markdown", "html", "json", "reqif", "typst"):
        files = outputs_for(tvc_doc, "tvc", fmt, None)
        assert files
    md = outputs_for(tvc_doc, "tvc", "markdown", None)["tvc.md"].decode()
    # the MIL-STD-961 outline, numbered, every main section present (5 as contracted)
    heads = re.findall(r"^## (\d) ", md, re.M)
    assert heads == ["1", "2", "3", "4", "5", "6"]
    assert md.count(" shall ") >= 20
    # the governing requirement of each driver is marked among its candidates, by its identifier
    assert "**TVC-01-BODE-4-PHASE-MIN: 53" in md


def test_ids_are_valid_xml_ids_and_unique(tvc_doc):
    ids = [r.id for r in tvc_doc.requirements()]
    assert len(ids) == len(set(ids))
    assert all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.-]*", i) for i in ids)


def test_text_outputs_are_byte_identical(tvc_doc):
    _, again = build(SPECS / "tvc.yaml")
    for fmt in ("markdown", "html", "json", "reqif"):
        assert outputs_for(tvc_doc, "tvc", fmt, None) == outputs_for(again, "tvc", fmt, None)


def test_pdf_is_identical_given_source_date_epoch(tvc_doc, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1765000000")
    _, a = build(SPECS / "tvc.yaml")
    _, b = build(SPECS / "tvc.yaml")
    pa = outputs_for(a, "tvc", "pdf", None)["tvc.pdf"]
    assert pa.startswith(b"%PDF") and pa == outputs_for(b, "tvc", "pdf", None)["tvc.pdf"]


def test_changing_one_requirement_changes_only_its_lines(tmp_path):
    # the 0 -> 1 deg step's response time from 0.15 s to 0.16 s: its own sentence, the trace
    # entry, the derived figures that come from it; nothing else (figure files keep their names)
    shutil.copy(SPECS / "tvc.yaml", tmp_path / "tvc.yaml")
    _, before = build(tmp_path / "tvc.yaml")
    text = (tmp_path / "tvc.yaml").read_text().replace("response_time: 0.15 s", "response_time: 0.16 s")
    (tmp_path / "tvc.yaml").write_text(text)
    _, after = build(tmp_path / "tvc.yaml")
    old = outputs_for(before, "tvc", "markdown", None)["tvc.md"].decode().splitlines()
    new = outputs_for(after, "tvc", "markdown", None)["tvc.md"].decode().splitlines()
    changed = [
        line
        for line in difflib.unified_diff(old, new, lineterm="", n=0)
        if line[:1] in "+-" and not line.startswith(("+++", "---"))
    ]
    old_id = next(r.id for r in before.requirements() if r.source == "dynamics.steps[1].response_time")
    new_id = next(r.id for r in after.requirements() if r.source == "dynamics.steps[1].response_time")
    # what derives from it: the model's figures, the speed and acceleration limits it governs
    # (their requirement, derivation-annex entry and trace), the verified model limits, and every
    # requirement's margin at them (the margins table's rows end in their method)
    derived = (
        "max speed",
        "max acceleration",
        "-LIM-ACT-MAX-",
        "simulation of the saturated model",
        "*Rationale:* The verified limit",  # the rationale of a limit the verification sets
        "natural frequency",
        "| simulated |",
        "| linear |",
    )
    # the step's overshoot is measured in the same runs as its response time: their conditions (the
    # sampling period, a two-hundredth of the time bound) change together
    same_step = old_id.removesuffix("-TIME") + "-OVERSHOOT"
    for line in changed:
        if not line[1:].strip():
            continue  # a blank line: the annex lost a row (the least pair no longer raised), so the diff moved
        assert (
            old_id in line
            or new_id in line
            or "0.15 s" in line
            or "0.16 s" in line
            or any(d in line for d in derived)
            or f"| {same_step} |" in line
        ), line
    # every other requirement keeps its ID
    keep = {r.id for r in before.requirements()} - {old_id}
    assert keep <= {r.id for r in after.requirements()}


def test_a_failed_render_leaves_no_file(cli, tmp_path):
    bad_templates = tmp_path / "templates"
    bad_templates.mkdir()
    (bad_templates / "document.md.j2").write_text("{% for x in %}broken")
    out = tmp_path / "out"
    out.mkdir()
    run = cli("render", str(SPECS / "tvc.yaml"), "-o", str(out / "tvc.md"), "--template-dir", str(bad_templates))
    assert run.code == 2 and "template" in run.err
    assert list(out.iterdir()) == []


def test_a_spec_with_errors_renders_nothing(cli, tmp_path):
    out = tmp_path / "tvc.md"
    from tests.conftest import CASES

    run = cli("render", str(CASES / "wrong-dimension.yaml"), "-o", str(out))
    assert run.code == 1 and "EMA-SPEC-004" in run.out and not out.exists()


def test_template_dir_overrides_by_name(cli, tmp_path):
    (tmp_path / "document.md.j2").write_text("custom {{ doc.actuator_id }}\n")
    out = tmp_path / "x.md"
    assert cli("render", str(SPECS / "tvc.yaml"), "-o", str(out), "--template-dir", str(tmp_path)).code == 0
    assert out.read_text() == "custom TVC-01\n"


def test_an_output_that_is_not_a_regular_file_is_refused_and_nothing_written(cli, tmp_path):
    # a folder stands where a figure goes: refused before anything is written (never replaced)
    (tmp_path / "tvc.fig-steps.svg").mkdir()
    run = cli("render", str(SPECS / "tvc.yaml"), "-o", str(tmp_path / "tvc.md"))
    assert run.code == 2 and "not a regular file" in run.err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tvc.fig-steps.svg"]


@pytest.fixture(scope="module")
def aileron_doc():
    report, doc = build(SPECS / "aileron.yaml")
    assert doc is not None, report.findings
    return doc


def test_one_normative_requirement_per_quantity(tvc_doc, aileron_doc):
    for doc in (tvc_doc, aileron_doc):
        quantities = [r.quantity for r in doc.requirements()]
        assert len(quantities) == len(set(quantities)), [q for q in quantities if quantities.count(q) > 1]
        # informative sections never say "shall"
        for s in doc.all_sections():
            if "informative" in s.title:
                assert not any(" shall " in str(p) for p in s.paragraphs), s.title
    # the aileron's actuator speed: the stated 70 mm/s governs; the hinge's stated 45 deg/s is not a second
    # shall (one per quantity across frames: the annex covers it by AIL-01-SPEED); the paper's 30 mm/s
    # (eq 8-11) and the filtered mission's extreme are informative; the verified 18.68 mm/s and the hinge's
    # 62.83 mm/s through the kinematics are covered
    speed = [c for c in aileron_doc.candidates() if c.requirement == "AIL-01-SPEED"]
    assert [c.source for c in speed if c.governs] == ["limits.actuator.max_speed"]
    assert {c.value for c in speed} >= {"70 mm/s", "45 deg/s", "30 mm/s", "18.68 mm/s", "62.83 mm/s"}
    assert "AIL-01-LIM-HINGE-MAX-SPEED" not in {r.id for r in aileron_doc.requirements()}


def test_pdf_metadata_come_from_the_spec(tvc_doc):
    from io import BytesIO

    pypdf = pytest.importorskip("pypdf")  # StrictDoc's dependency, in the test extra
    info = pypdf.PdfReader(BytesIO(outputs_for(tvc_doc, "tvc", "pdf", None)["tvc.pdf"])).metadata
    assert info.title == tvc_doc.title
    assert info.author == "A. Martin"  # document.prepared_by
    assert info.subject == tvc_doc.subject and "TVC-01-RS-001 revision A" in info.subject
    assert info.creation_date.date().isoformat() == tvc_doc.date == "2026-05-04"  # the last revision's


def test_the_date_is_the_documents_else_source_date_epoch_else_today(monkeypatch):
    import datetime

    from emaspec import load_spec_text
    from emaspec.report.build import document_date

    spec = load_spec_text((SPECS / "tvc.yaml").read_text()).spec
    assert document_date(spec) == "2026-05-04"
    bare = load_spec_text("emaspec: 1\nactuator: {id: A, name: B, motion: linear}\n").spec
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1765000000")
    assert document_date(bare) == "2025-12-06"
    monkeypatch.delenv("SOURCE_DATE_EPOCH")
    assert document_date(bare) == datetime.datetime.now(datetime.UTC).date().isoformat()  # never 1970


def test_test_profiles_agree_with_the_document_and_with_a_reduced_file(aileron_doc, tmp_path):
    import yaml

    from emaspec.reduced import to_yaml
    from emaspec.reduction import reduce_spec, test_profile_files
    from emaspec.render import load_reduced
    from emaspec.runner import compute_drivers

    files = {a.name: a.data for a in aileron_doc.attachments}
    plan = yaml.safe_load(files["aileron.test_profiles.yaml"])
    sine, step = plan["profiles"]
    fatigue = next(r for r in aileron_doc.requirements() if r.id == "AIL-01-MIS-FATIGUE")
    # the cycles of the sentence are the plan's, to the digit
    assert f"withstand {sine['repeat']:,} cycles".replace(",", "\u2009") in fatigue.text
    assert sine["requirement"] == "AIL-01-MIS-FATIGUE" and sine["acceptance"] == fatigue.acceptance
    assert step["requirement"] == "AIL-01-MIS-THERMAL" and "spec two-body" in step["what"]
    # reduced in memory, or written by `emaspec reduce` and read back: the same bytes
    d = compute_drivers(SPECS / "aileron.yaml")
    reduced = reduce_spec(d.check.loaded.spec, SPECS / "aileron.yaml", d.dynamics)
    (tmp_path / "r.yaml").write_text(to_yaml(reduced))
    spec = d.check.loaded.spec
    assert test_profile_files(load_reduced(tmp_path / "r.yaml"), "aileron.", spec) == files
    assert test_profile_files(reduced, "aileron.", spec) == files
