"""The FMU archive as an artefact: deterministic, escaped, source-only without a compiler, never half written;
and ``emaspec export`` on the command line (exit codes 0, 1, 2; outputs refused as render refuses them)."""

from __future__ import annotations

import dataclasses
import os
import xml.etree.ElementTree as ET
import zipfile

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from emaspec.errors import UsageError
from emaspec.model.actuator import Sourced
from emaspec.model.export import export
from emaspec.model.fmu import build_fmu, c_string, find_compiler, render_sources, xml_attribute
from tests.conftest import SPECS
from tests.model.conftest import needs_compiler

HOSTILE = "X\"*/\n#include <stdio.h>\\??=\t<&>'\x01\u00e9\u2603 ]]> -->"


@needs_compiler
def test_same_spec_same_bytes(built):
    """gcc gives the same library for the same source and flags (no path or date in it): the whole archive is equal."""
    m = built["tvc"].model
    assert build_fmu(m).data == build_fmu(m).data
    assert render_sources(m) == render_sources(m)
    from emaspec.model.export import model_json

    assert model_json(m) == model_json(m)


@needs_compiler
def test_hostile_text_is_escaped_into_c_and_xml(built, tmp_path):
    b = built["aileron"]
    m = dataclasses.replace(
        b.model,
        actuator_id="AIL" + HOSTILE,
        name=HOSTILE,
        wn=Sourced(b.model.wn.value, HOSTILE),
        requirement_ids=(HOSTILE,),
    )
    built_fmu = build_fmu(m)  # compiles: the text broke no literal and opened no comment
    assert built_fmu.platforms
    path = tmp_path / "hostile.fmu"
    path.write_bytes(built_fmu.data)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    shown = HOSTILE.replace("\x01", "\ufffd")  # XML 1.0 cannot hold U+0001: it is replaced, said in xml_attribute
    assert md.modelName == f"AIL{shown} {shown}"
    wn = next(v for v in md.modelVariables if v.name == "natural_frequency")
    assert shown in wn.description
    source = zipfile.ZipFile(path).read(f"sources/{md.coSimulation.modelIdentifier}.c").decode()
    # the text is inside one string literal, escaped: no line of it became code or ended a comment
    assert not any(line.startswith("#include <stdio.h>") for line in source.splitlines())
    name_line = next(line for line in source.splitlines() if line.startswith("static const char MODEL_NAME[]"))
    assert name_line.endswith('";') and name_line.count('"') == 2
    assert md.coSimulation.modelIdentifier.isidentifier()


def test_escapers():
    assert c_string('a"b\\c?\n\u00e9') == "a\\042b\\134c\\077\\012\\303\\251"
    assert xml_attribute("<a & 'b'>\n\x00") == "&lt;a &amp; &apos;b&apos;&gt;&#10;\ufffd"
    ET.fromstring(f'<a b="{xml_attribute(HOSTILE)}"/>')


def test_no_compiler_gives_a_source_fmu_and_one_warning(built, tmp_path, monkeypatch, cli):
    monkeypatch.setenv("CC", "")  # an empty $CC: no compiler, as on a machine without one
    assert find_compiler() is None
    fmu = build_fmu(built["tvc"].model)
    assert fmu.platforms == () and "no C compiler" in fmu.warning
    names = zipfile.ZipFile(__import__("io").BytesIO(fmu.data)).namelist()
    assert not any(n.startswith("binaries/") for n in names) and any(n.startswith("sources/") for n in names)
    run = cli("export", str(SPECS / "tvc.yaml"), "-o", str(tmp_path / "out"), env={"CC": ""})
    assert run.code == 0
    warnings = [line for line in run.err.splitlines() if "warning" in line]
    assert len(warnings) == 1 and "sources only" in warnings[0]
    assert validate_fmu(str(tmp_path / "out" / "TVC-01.fmu")) == []


def test_failed_compile_leaves_no_archive(tmp_path, monkeypatch):
    monkeypatch.setenv("CC", "false")  # a compiler that always fails
    out = tmp_path / "out"
    with pytest.raises(UsageError, match="compiling the FMU failed"):
        export(SPECS / "tvc.yaml", out, ("fmu", "json"))
    assert not out.exists() or os.listdir(out) == []


def test_cli_export_writes_fmu_and_json(tmp_path, cli):
    run = cli("export", str(SPECS / "aileron.yaml"), "-o", str(tmp_path), "-f", "fmu,json", "--no-compile")
    assert run.code == 0, run.err
    assert sorted(os.listdir(tmp_path)) == ["AIL-01.fmu", "AIL-01.model.json"]


def test_cli_export_errors(tmp_path, cli):
    # --limits stated on a spec that states none: exit 1, located, saying what to add
    run = cli("export", str(SPECS / "tvc.yaml"), "-o", str(tmp_path), "--limits", "stated")
    assert run.code == 1 and "tvc.yaml:" in run.err and "add both" in run.err
    # no dynamics: exit 1, saying what to add
    spec = tmp_path / "nodyn.yaml"
    spec.write_text("emaspec: 1\nactuator: {id: N-1, name: n, motion: rotary}\n")
    run = cli("export", str(spec), "-o", str(tmp_path / "o"))
    assert run.code == 1 and "add a dynamics section" in run.err and len(run.err.strip().splitlines()) == 1
    # the output folder is a file (the spec itself): exit 2, nothing written
    run = cli("export", str(SPECS / "tvc.yaml"), "-o", str(spec))
    assert run.code == 2 and "not a folder" in run.err
    # the archive's name is a symlink: refused, never followed
    folder = tmp_path / "linked"
    folder.mkdir()
    (folder / "TVC-01.fmu").symlink_to(tmp_path / "elsewhere.fmu")
    run = cli("export", str(SPECS / "tvc.yaml"), "-o", str(folder))
    assert run.code == 2 and "symlink" in run.err
    assert not (tmp_path / "elsewhere.fmu").exists()
    run = cli("export", str(SPECS / "tvc.yaml"), "-o", str(tmp_path), "-f", "fmu,pdf")
    assert run.code == 2 and "--format" in run.err
    run = cli("export", str(SPECS / "tvc.yaml"), "-o", str(tmp_path), "--limits", "paper")
    assert run.code == 2 and "--limits" in run.err
    # a spec with errors: exit 1, the first finding located and said
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "emaspec: 1\nactuator: {id: B, name: b, motion: rotary}\n"
        "dynamics: {steps: [{from: 0 deg, to: 1 deg, response_time: -1 s}]}\n"
    )
    run = cli("export", str(bad), "-o", str(tmp_path / "b"))
    assert run.code == 1 and "bad.yaml:3:" in run.err and "EMA-SPEC" in run.err


def test_stated_limits_come_from_the_spec():
    """aileron states 70 mm/s (id AIL-01-SPEED) and 0.08 m/s^2 at the actuator: --limits stated exports those."""
    from emaspec.model import model_of_file

    m = model_of_file(SPECS / "aileron.yaml", "stated")
    assert (m.speed_limit.value, m.acceleration_limit.value) == pytest.approx((0.07, 0.08), rel=1e-15)
    assert m.speed_limit.source == "AIL-01-SPEED" and m.limits_source == "stated"


@needs_compiler
def test_render_with_fmu_attaches_it_and_names_it_in_section_3(tmp_path):
    import hashlib

    from emaspec.render import render_run

    out = tmp_path / "doc"
    render_run([SPECS / "tvc.yaml"], [out], ["json"], with_fmu=True)
    fmu = out / "TVC-01.fmu"
    assert validate_fmu(str(fmu)) == []
    text = next(out.glob("*.json")).read_text()
    assert f"SHA-256 {hashlib.sha256(fmu.read_bytes()).hexdigest()}" in text
    assert "reference model of the dynamic requirements" in text
    # listed in section 4 with the other files supplied beside the document (issue 21 item 3)
    (listed,) = __import__("json").loads(text)["attachments"]
    assert (listed["file"], listed["sha256"]) == ("TVC-01.fmu", hashlib.sha256(fmu.read_bytes()).hexdigest())
    plain = tmp_path / "plain"
    render_run([SPECS / "tvc.yaml"], [plain], ["json"])  # without the option: no FMU, no compile
    assert not list(plain.glob("*.fmu"))
    assert "reference model" not in next(plain.glob("*.json")).read_text()


CITED = "The reference model {} (attached, section 4) gives the expected response to this demand."


def _dynamic_ids(spec, frames) -> set[str]:
    """The requirements the FMU is the reference model of: harmonic bands, steps, speed and acceleration limits."""
    from emaspec.spec import ids

    out = set()
    for x in ids.requirement_ids(spec):
        p = x.path
        if (p[0] == "dynamics" and p[1] in ("harmonic", "steps")) or (
            p[0] == "limits" and p[1] in frames and p[2] in ("max_speed", "max_acceleration")
        ):
            out.add(x.id)
    return out


@needs_compiler
@pytest.mark.parametrize("name", ["tvc", "aileron"])
def test_attached_fmu_is_cited_by_every_dynamic_requirement_in_every_format(tmp_path, name):
    # issue 21 item 3: "the verification matrix may cite it": each dynamic requirement's test conditions name
    # the FMU as the model that gives the expected response, in every format (the matrix of Markdown, HTML and
    # Typst, the requirement's field in JSON and ReqIF); the others are untouched
    import json

    from emaspec.render import build, outputs_for
    from emaspec.report.markup import inline

    report, doc = build(SPECS / f"{name}.yaml", figures=False, with_fmu=True)
    spec = report.loaded.spec
    (fmu,) = [a for a in doc.attachments if a.name.endswith(".fmu")]
    sentence = CITED.format(fmu.name)
    frames = ("actuator", "hinge") if spec.kinematics is not None else (spec.dynamics.at,)
    dynamic = _dynamic_ids(spec, frames)
    reqs = doc.requirements()
    cited = {r.id for r in reqs if sentence in r.conditions}
    assert cited == dynamic & {r.id for r in reqs} and cited
    assert not [r.id for r in reqs if "reference model" in r.acceptance + r.rationale]
    files = {}
    for fmt in ("markdown", "html", "typst", "json", "reqif"):
        files.update(outputs_for(doc, name, fmt, None))
    md = files[f"{name}.md"].decode()
    rows = [line for line in md.splitlines() if line.startswith("| ") and sentence in line]
    assert sorted(row.split(" | ", 1)[0].removeprefix("| ") for row in rows) == sorted(cited)  # the matrix rows
    # escaped as each format escapes; the ReqIF holds it twice a requirement: its Test conditions and the matrix
    for suffix, fmt, times in ((".html", "html", 1), (".typ", "typst", 1), (".reqif", "xhtml", 2)):
        assert files[f"{name}{suffix}"].decode().count(str(inline(fmt, sentence))) == times * len(cited), suffix
    stated = {}

    def walk(node):
        if isinstance(node, dict):
            for r in node.get("requirements", ()):
                stated[r["id"]] = r["conditions"]
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)

    walk(json.loads(files[f"{name}.json"]))
    assert {rid for rid, c in stated.items() if sentence in c} == cited
    # the FMU is listed in section 4 beside the other attachments, with its SHA-256
    assert fmu.sha256 in md.replace(" ", "") and f"| {fmu.name} | the specified actuator as an FMU" in md


@needs_compiler
@pytest.mark.parametrize("name", ["tvc", "aileron"])
def test_attached_fmu_has_the_documents_limits_and_meets_the_steps_it_is_cited_for(tmp_path, name):
    # the FMU the document cites carries the speed and acceleration its shalls state (the normative pair,
    # emaspec.report.limits), not the unraised verified least pair: TVC's least pair meets TVC-01-STEP-4-TIME
    # only within a sample (0.5710866 s against 0.571 s, issue 20 item 1), the document's 189 deg/s^2 strictly.
    # Reference: each step requirement's own bound, strictly (no tolerance): the model the matrix cites for the
    # expected response meets the requirement it is cited for.
    import fmpy
    from fmpy import read_model_description

    from emaspec.analyses.simulated import step_duration
    from emaspec.model import model_of_file
    from emaspec.model.control import _inverse
    from emaspec.physics import saturated as sat
    from emaspec.render import build
    from emaspec.report.model_attachment import with_document_limits
    from emaspec.spec import ids
    from tests.model.conftest import CoSim

    report, doc = build(SPECS / f"{name}.yaml", figures=False, with_fmu=True)
    spec = report.loaded.spec
    (fmu,) = [a for a in doc.attachments if a.name.endswith(".fmu")]
    path = tmp_path / fmu.name
    path.write_bytes(fmu.data)
    md = read_model_description(str(path))
    start = {v.name: float(v.start) for v in md.modelVariables if v.name in ("speed_limit", "acceleration_limit")}
    by_id = {r.id: r for r in doc.requirements()}
    frame = spec.dynamics.at
    stated = [by_id[ids.limit_id(spec, frame, k)].si for k in ("max_speed", "max_acceleration")]
    assert [start["speed_limit"], start["acceleration_limit"]] == stated  # repr of a double: exact
    model = with_document_limits(model_of_file(SPECS / f"{name}.yaml"), doc, spec)
    assert (model.speed_limit.value, model.acceleration_limit.value) == tuple(stated)
    b = __import__("types").SimpleNamespace(
        md=md,
        unzipped=fmpy.extract(str(path), str(tmp_path / "unzipped")),
        vr={v.name: v.valueReference for v in md.modelVariables},
    )
    loop = sat.Loop(model.wn.value, model.xi.value, *stated)
    dt = model.step
    for step in spec.dynamics.steps:
        cs = CoSim(b)
        demand = _inverse(model, step.to) if model.demand_frame == "hinge" and model.frame == "actuator" else step.to
        cs.start(initial_position=step.from_, demand=demand)
        target = cs.get("actuator_demand")[0] if "actuator_demand" in b.vr else step.to
        got = cs.run(round(step_duration(step, loop) / dt), dt)
        cs.close()
        metrics = sat.step_metrics(got, step.from_, target, dt)
        assert metrics.response_time <= step.response_time, (step, metrics)
        if step.overshoot is not None:
            assert metrics.overshoot <= step.overshoot, (step, metrics)


@needs_compiler
def test_attach_changes_only_the_citations_the_sentence_and_the_list(tmp_path):
    # without --with-fmu the document is what it was; with it, the aileron's Markdown (whose section 4 lists
    # its test profiles already) differs by the matrix rows of the dynamic requirements (the citation added),
    # section 3's sentence and the FMU's row in the list of attachments, and by nothing else
    import difflib

    from emaspec.render import build, outputs_for

    _, plain = build(SPECS / "aileron.yaml", figures=False)
    _, with_fmu = build(SPECS / "aileron.yaml", figures=False, with_fmu=True)
    (fmu,) = [a for a in with_fmu.attachments if a.name.endswith(".fmu")]
    a = outputs_for(plain, "aileron", "markdown", None)["aileron.md"].decode().splitlines()
    b = outputs_for(with_fmu, "aileron", "markdown", None)["aileron.md"].decode().splitlines()
    sentence = " " + CITED.format(fmu.name)
    removed = [x[1:] for x in difflib.unified_diff(a, b, n=0, lineterm="") if x[:1] == "-" and x[:3] != "---"]
    added = [x[1:] for x in difflib.unified_diff(a, b, n=0, lineterm="") if x[:1] == "+" and x[:3] != "+++"]
    assert removed and [x.replace(sentence, "") for x in added if sentence in x] == removed
    others = [x for x in added if sentence not in x and x]  # and the blank line after the new paragraph
    assert len(others) == 2
    assert others[0].startswith(f"The attached FMU {fmu.name} (FMI 2.0") and others[1].startswith(f"| {fmu.name} |")


@pytest.mark.skipif(__import__("shutil").which("cmake") is None, reason="fmpy's build tool runs cmake")
@needs_compiler
def test_a_source_fmu_builds_with_the_field_tool(built, tmp_path, monkeypatch):
    """The source-only FMU is a receiver's FMI source layout: fmpy.build.build_platform_binary builds it, and the
    binary steps as the one emaspec compiles (the same source, another build: equal to the last bit here)."""
    import fmpy
    from fmpy.build import build_platform_binary

    monkeypatch.setenv("CC", "")
    source_only = build_fmu(built["tvc"].model)
    monkeypatch.delenv("CC")
    path = tmp_path / "src.fmu"
    path.write_bytes(source_only.data)
    folder = fmpy.extract(str(path), str(tmp_path / "src"))
    build_platform_binary(folder)  # in a temporary build folder of its own
    run = dict(stop_time=0.05, step_size=1e-4, start_values={"demand": 0.01}, output=["actuator_position"])
    theirs = fmpy.simulate_fmu(str(folder), **run)
    ours = fmpy.simulate_fmu(str(built["tvc"].fmu), **run)
    assert (theirs["actuator_position"] == ours["actuator_position"]).all()


def test_generation_date_from_source_date_epoch(tmp_path, monkeypatch):
    """Without a document section the FMU's date is SOURCE_DATE_EPOCH's, as the document's (report.build)."""
    from emaspec.model import model_of_file
    from emaspec.model.fmu import render_sources

    text = (SPECS / "tvc.yaml").read_text()
    head, rest = text.split("document:", 1)
    spec = tmp_path / "undated.yaml"
    spec.write_text(head + "dynamics:" + rest.split("dynamics:", 1)[1])
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "86400")
    m = model_of_file(spec)
    assert m.date == "1970-01-02"
    xml = render_sources(m)["modelDescription.xml"].decode()
    assert 'generationDateAndTime="1970-01-02T00:00:00Z"' in xml
