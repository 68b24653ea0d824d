"""emaspec render as one run: targets and formats, collisions, --reduced of another spec, all or nothing."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from emaspec.errors import UsageError
from emaspec.render import format_name, plan_targets
from tests.conftest import CASES, SPECS


def _snapshot(folder: Path) -> dict[str, bytes]:
    """Every file of a folder, hidden ones included (a leftover temporary file would show)."""
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


# ---- formats and targets ----------------------------------------------------------------------


def test_format_aliases():
    assert [format_name(f) for f in ("md", "Markdown", "htm", "HTML", "typ", "typst", "pdf", "reqif", "json")] == [
        "markdown",
        "markdown",
        "html",
        "html",
        "typst",
        "typst",
        "pdf",
        "reqif",
        "json",
    ]
    with pytest.raises(UsageError, match="unknown format 'docx'"):
        format_name("docx")


def test_a_file_output_and_a_format_that_disagree_is_a_usage_error(tmp_path):
    with pytest.raises(UsageError, match="is pdf by its extension, but --format asks html"):
        plan_targets([tmp_path / "x.pdf"], ["html"], 1)
    # agreeing is fine, and so is an alias
    (t,) = plan_targets([tmp_path / "x.md"], ["md"], 1)
    assert (t.folder, t.stem, t.fmt) == (tmp_path, "x", "markdown")
    # a format no output takes
    with pytest.raises(UsageError, match="--format html has no output"):
        plan_targets([tmp_path / "x.md"], ["md", "html"], 1)
    # a folder takes every format
    assert [t.fmt for t in plan_targets([tmp_path / "out"], ["md", "pdf"], 2)] == ["markdown", "pdf"]


def test_cli_conflict_exits_2_and_writes_nothing(cli, tmp_path):
    run = cli("render", str(SPECS / "tvc.yaml"), "-o", str(tmp_path / "x.pdf"), "-f", "html")
    assert run.code == 2 and "--format asks html" in run.err
    assert list(tmp_path.iterdir()) == []
    assert cli("render", str(SPECS / "tvc.yaml"), "-o", str(tmp_path), "-f", "md").code == 0
    assert (tmp_path / "tvc.md").is_file()


# ---- several specs ----------------------------------------------------------------------------


def test_two_specs_of_the_same_file_name_are_refused(cli, tmp_path):
    for folder in ("left", "right"):
        (tmp_path / folder).mkdir()
        shutil.copy(SPECS / "tvc.yaml", tmp_path / folder / "actuator.yaml")
    out = tmp_path / "out"
    run = cli("render", str(tmp_path / "left"), str(tmp_path / "right"), "-o", str(out), "-f", "md")
    assert run.code == 2
    assert "left/actuator.yaml and" in run.err and "right/actuator.yaml would both write" in run.err
    assert not out.exists()


def test_several_specs_each_own_their_figures(cli, tmp_path):
    # two specs, one folder, Typst: each .typ embeds its own figures (tvc's fig-bode is not aileron's)
    out = tmp_path / "out"
    run = cli("render", str(SPECS / "tvc.yaml"), str(SPECS / "aileron.yaml"), "-o", str(out), "-f", "typst,md")
    assert run.code == 0, run.err
    tvc, ail = (out / "tvc.typ").read_text(), (out / "aileron.typ").read_text()
    assert 'image("tvc.fig-bode.svg"' in tvc and 'image("aileron.fig-bode.svg"' in ail
    assert "aileron.fig" not in tvc and "tvc.fig" not in ail
    assert (out / "tvc.fig-bode.svg").read_bytes() != (out / "aileron.fig-bode.svg").read_bytes()
    # the test profiles the aileron's verification matrix cites are beside it
    md = (out / "aileron.md").read_text()
    for name in ("aileron.equivalent_sine.csv", "aileron.equivalent_step.csv", "aileron.test_profiles.yaml"):
        assert (out / name).is_file()
    assert "aileron.equivalent\\_sine.csv" in md


# ---- --reduced of another spec -------------------------------------------------------------------


@pytest.fixture(scope="module")
def aileron_reduced(tmp_path_factory):
    from typer.testing import CliRunner

    from emaspec.cli import app

    path = tmp_path_factory.mktemp("reduced") / "aileron-reduced.yaml"
    result = CliRunner().invoke(app, ["reduce", str(SPECS / "aileron.yaml"), "-o", str(path)])
    assert result.exit_code == 0, result.output
    return path


def test_reduced_of_another_spec_is_refused(cli, tmp_path, aileron_reduced):
    out = tmp_path / "tvc.md"
    run = cli("render", str(SPECS / "tvc.yaml"), "-o", str(out), "--reduced", str(aileron_reduced))
    assert run.code == 2
    assert "reduced from AIL-01" in run.err and "the spec rendered is TVC-01" in run.err
    assert "--reduced-mismatch-ok" in run.err and not out.exists()
    # with the explicit option it renders, and the document says so
    run = cli(
        "render", str(SPECS / "tvc.yaml"), "-o", str(out), "--reduced", str(aileron_reduced), "--reduced-mismatch-ok"
    )
    assert run.code == 0, run.err
    assert "reduced from another spec than this one" in out.read_text()


def test_reduced_of_another_revision_is_refused(cli, tmp_path, aileron_reduced):
    # same actuator id, another revision of the file: its digest differs
    shutil.copytree(SPECS, tmp_path / "specs")
    spec = tmp_path / "specs" / "aileron.yaml"
    spec.write_text(spec.read_text().replace("life_flights: 20000", "life_flights: 25000"))
    run = cli("render", str(spec), "-o", str(tmp_path / "a.json"), "--reduced", str(aileron_reduced))
    assert run.code == 2 and "sha256" in run.err and "AIL-01" in run.err
    # its own reduced document is accepted
    own = cli("render", str(SPECS / "aileron.yaml"), "-o", str(tmp_path / "b.json"), "--reduced", str(aileron_reduced))
    assert own.code == 0, own.err


# ---- all or nothing ---------------------------------------------------------------------------


def test_a_later_format_failing_leaves_the_old_outputs(cli, tmp_path):
    out = tmp_path / "out"
    assert cli("render", str(SPECS / "tvc.yaml"), "-o", str(out), "-f", "md,html,json").code == 0
    before = _snapshot(out)
    # now the html template is broken: the Markdown made before it must not replace the old one
    templates = tmp_path / "templates"
    templates.mkdir()
    (templates / "document.html.j2").write_text("{% for x in %}broken")
    spec = tmp_path / "tvc.yaml"
    spec.write_text((SPECS / "tvc.yaml").read_text().replace("response_time: 0.15 s", "response_time: 0.16 s"))
    run = cli("render", str(spec), "-o", str(out), "-f", "md,html,json", "--template-dir", str(templates))
    assert run.code == 2 and "template" in run.err
    assert _snapshot(out) == before


def test_a_spec_with_errors_writes_nothing_for_any_spec(cli, tmp_path):
    out = tmp_path / "out"
    run = cli("render", str(SPECS / "tvc.yaml"), str(CASES / "wrong-dimension.yaml"), "-o", str(out), "-f", "md")
    assert run.code == 1 and "EMA-SPEC-004" in run.out and "nothing written" in run.err
    assert not out.exists()


def test_an_output_over_an_input_is_refused(cli, tmp_path):
    # the template folder is also the output folder, and holds a file the render would write
    (tmp_path / "tvc.md").write_text("a file the render reads (it is in --template-dir)\n")
    run = cli("render", str(SPECS / "tvc.yaml"), "-o", str(tmp_path), "-f", "md", "--template-dir", str(tmp_path))
    assert run.code == 2 and "is an input of this run" in run.err
    assert (tmp_path / "tvc.md").read_text().startswith("a file the render reads")


def test_a_text_xml_cannot_carry_is_located_before_anything_is_written(cli, tmp_path):
    spec = tmp_path / "bell.yaml"
    spec.write_text(
        (SPECS / "tvc.yaml").read_text().replace("name: Thrust vector control actuator", 'name: "TVC\\x07"')
    )
    out = tmp_path / "out"
    run = cli("render", str(spec), "-o", str(out), "-f", "md,reqif")
    assert run.code == 1 and "EMA-SPEC-030" in run.out and "bell.yaml:6:9:" in run.out
    assert not out.exists()


def test_jobs_give_the_same_bytes(cli, tmp_path):
    """--jobs 1 draws the figures in the command's process, --jobs 2 in two workers: the same files."""
    written = {}
    for jobs in ("1", "2"):
        out = tmp_path / jobs
        assert cli("render", str(SPECS / "tvc.yaml"), "-o", str(out), "-f", "md", "--jobs", jobs).code == 0
        written[jobs] = {p.name: p.read_bytes() for p in sorted(out.iterdir())}
    assert any(name.endswith(".svg") for name in written["1"])
    assert written["1"] == written["2"]
    assert cli("render", str(SPECS / "tvc.yaml"), "-o", str(tmp_path / "0"), "--jobs", "0").code == 2


def test_default_workers_follow_the_idle_cores():
    from emaspec.report.drawing import default_workers

    cores = len(os.sched_getaffinity(0))
    assert default_workers(load=0.0) == min(4, cores)
    assert default_workers(load=float(cores)) == 1  # every core busy: drawn in process
    assert default_workers(load=cores - 1.0) == 1


# ---- the PDF's temporary folder (issue 19: a full TMPDIR was a traceback) -----------------------


def _no_space(*args, **kwargs):
    raise OSError(28, "No space left on device", str(Path(kwargs.get("dir") or "/tmp") / "emaspec-typst-x"))


@pytest.mark.parametrize("where", ["mkdtemp", "write"])
def test_a_full_tmpdir_during_a_pdf_is_one_line_and_keeps_the_old_outputs(cli, tmp_path, monkeypatch, where):
    out = tmp_path / "out"
    assert cli("render", str(SPECS / "tvc.yaml"), "-o", str(out), "-f", "md,pdf", "--jobs", "1").code == 0
    before = _snapshot(out)
    if where == "mkdtemp":  # the folder cannot be made
        monkeypatch.setattr("tempfile.mkdtemp", _no_space)
    else:  # made, but a figure cannot be written into it
        real = Path.write_bytes
        monkeypatch.setattr(Path, "write_bytes", lambda p, d: _no_space() if "emaspec-typst-" in str(p) else real(p, d))
    run = cli("render", str(SPECS / "tvc.yaml"), "-o", str(out), "-f", "md,pdf", "--jobs", "1")
    assert run.code == 2
    assert run.err.count("\n") == 1 and "Traceback" not in run.err
    assert run.err.startswith("emaspec: cannot make the PDF: its temporary folder (TMPDIR) failed: ")
    assert "No space left on device; nothing written, the old outputs were kept" in run.err
    assert _snapshot(out) == before


def test_an_unusable_tmpdir_during_a_pdf_is_one_line(cli, tmp_path, monkeypatch):
    # TMPDIR a file, not a folder: tempfile falls back to /tmp unless told where; tell it
    (tmp_path / "not-a-folder").write_text("x")
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path / "not-a-folder"))
    out = tmp_path / "out"
    run = cli("render", str(SPECS / "tvc.yaml"), "-o", str(out), "-f", "pdf", "--jobs", "1")
    assert run.code == 2 and run.err.count("\n") == 1
    assert f"its temporary folder (TMPDIR) failed: {tmp_path / 'not-a-folder'}" in run.err
    assert not out.exists() or list(out.iterdir()) == []
