"""Issue 20 items 13 and 14: identifiers beside paths, colour, what render and reduce say, the hook snippet."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from emaspec.checks.loading import load_spec_text
from tests.conftest import ROOT, SPECS


def _program(*argv, env=None):
    full = {k: v for k, v in os.environ.items() if k not in ("NO_COLOR", "FORCE_COLOR", "GITHUB_ACTIONS")}
    full.update(env or {})
    return subprocess.run(
        [sys.executable, "-m", "emaspec", *argv], capture_output=True, text=True, cwd=ROOT, env=full, timeout=120
    )


# ---- item 13: the document's identifier beside a 0-based path --------------------------------


def test_with_ids_puts_the_one_based_identifier_beside_the_path():
    from emaspec.spec.ids import with_ids

    spec = load_spec_text((SPECS / "tvc.yaml").read_text(encoding="utf-8")).spec
    said = with_ids("would break dynamics.steps[1].overshoot and dynamics.steps[0]; limits.actuator.max_speed", spec)
    assert said == (
        "would break dynamics.steps[1].overshoot (TVC-01-STEP-2-OVERSHOOT) and dynamics.steps[0] (TVC-01-STEP-1);"
        " limits.actuator.max_speed"
    )
    assert with_ids(said, spec) == said  # never twice
    assert with_ids("dynamics.harmonic.bands[3].to", spec) == "dynamics.harmonic.bands[3].to (TVC-01-BODE-4)"
    assert with_ids("dynamics.steps[9]", spec) == "dynamics.steps[9]"  # no such step: no identifier


def test_check_messages_carry_the_identifier_in_every_format():
    # the aileron's damping info names its second step, whose id is large-step
    text = _program("check", "--no-config", "specs/aileron.yaml")
    assert text.returncode == 0
    assert re.search(
        r"^specs/aileron\.yaml:\d+:\d+: \[info\] EMA-DYN-003 .*dynamics\.steps\[1\]\.overshoot "
        r"\(large-step-OVERSHOOT\)",
        text.stdout,
        re.M,
    ), text.stdout
    doc = json.loads(_program("check", "--no-config", "-f", "json", "specs/aileron.yaml").stdout)
    (f,) = [f for f in doc["findings"] if f["code"] == "EMA-DYN-003"]
    assert "(large-step-OVERSHOOT)" in f["message"] and f["line"] > 0 and f["column"] > 0
    sarif = json.loads(_program("check", "--no-config", "-f", "sarif", "specs/aileron.yaml").stdout)
    assert any("(large-step-OVERSHOOT)" in r["message"]["text"] for r in sarif["runs"][0]["results"])


def test_drivers_name_the_requirement_beside_the_path(cli):
    text = cli("drivers", "--no-config", str(SPECS / "tvc.yaml")).out
    assert "governed by dynamics.steps[1] (TVC-01-STEP-2)" in text
    assert "missed dynamics.steps[1].response_time (TVC-01-STEP-2-TIME): " in text
    doc = json.loads(cli("drivers", "--no-config", "-f", "json", str(SPECS / "tvc.yaml")).out)
    speed = doc["drivers"]["max_speed"]
    assert (speed["governed_by"], speed["requirement"]) == ("dynamics.steps[1]", "TVC-01-STEP-2")
    assert "requirement" not in doc["drivers"]["damping"]  # dynamics.damping: no band, no step
    missed = [c for c in doc["verification"] if not c["passed"]]
    assert [c["requirement"] for c in missed] == ["TVC-01-STEP-2-TIME", "TVC-01-STEP-2-OVERSHOOT"]


# ---- item 14: colour ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("env", "args", "coloured"),
    [
        ({}, (), False),  # a pipe
        ({"FORCE_COLOR": "1"}, (), True),
        ({"FORCE_COLOR": ""}, (), False),  # set but empty: not set
        ({"FORCE_COLOR": "1", "NO_COLOR": "1"}, (), False),
        ({"FORCE_COLOR": "1"}, ("-f", "parsable"), False),
        ({"FORCE_COLOR": "1"}, ("-f", "github"), False),
        ({"FORCE_COLOR": "1"}, ("-f", "json"), False),
        ({"FORCE_COLOR": "1"}, ("-f", "junit"), False),
    ],
)
def test_check_colours_the_level_words_only_where_asked(env, args, coloured):
    run = _program("check", "--no-config", *args, "specs/", env=env)
    assert run.returncode == 0
    assert ("\x1b[" in run.stdout) is coloured
    if coloured:
        assert "[\x1b[36minfo\x1b[0m] EMA-DYN-003" in run.stdout
        assert re.sub(r"\x1b\[[0-9;]*m", "", run.stdout) == _program("check", "--no-config", "specs/").stdout


def test_colour_never_goes_to_a_file(tmp_path):
    out = tmp_path / "report.txt"
    assert _program("check", "--no-config", "-o", str(out), "specs/", env={"FORCE_COLOR": "1"}).returncode == 0
    assert "\x1b[" not in out.read_text(encoding="utf-8")


def test_wants_colour_reads_a_terminal(monkeypatch):
    from emaspec.commands import wants_colour

    for name in ("NO_COLOR", "FORCE_COLOR", "TERM"):
        monkeypatch.delenv(name, raising=False)
    tty, pipe = SimpleNamespace(isatty=lambda: True), SimpleNamespace(isatty=lambda: False)
    assert wants_colour(tty) and not wants_colour(pipe)
    monkeypatch.setenv("TERM", "dumb")
    assert not wants_colour(tty)
    monkeypatch.setenv("NO_COLOR", "1")
    monkeypatch.setenv("FORCE_COLOR", "1")
    assert not wants_colour(tty)


# ---- item 14: what schema, reduce and render say ------------------------------------------------


def test_schema_says_what_it_wrote(cli, tmp_path):
    out = tmp_path / "s.json"
    run = cli("schema", "-o", str(out))
    assert (run.code, run.err, run.out) == (0, f"wrote {out}\n", "")
    run = cli("schema")
    assert run.code == 0 and run.err == "" and run.out.startswith("{")


def test_render_summary_counts_what_was_written():
    from emaspec.cli import _render_summary

    b = Path("build")
    docs = [b / f"{s}.{e}" for s in ("aileron", "tvc") for e in ("pdf", "md")]
    attached = [b / "aileron.equivalent_sine.csv", b / "aileron.equivalent_step.csv", b / "aileron.test_profiles.yaml"]
    figures = [b / f"aileron.fig-{i}.png" for i in range(17)]
    run = SimpleNamespace(documents=docs, attachments=attached, written=docs + attached + figures)
    assert _render_summary(run) == "wrote 24 files to build/: 2 documents x 2 formats, 17 figures, 3 test profile files"
    one = SimpleNamespace(documents=[b / "tvc.json"], attachments=[], written=[b / "tvc.json"])
    assert _render_summary(one) == "wrote build/tvc.json"


def test_render_takes_config_as_check_does(cli, tmp_path):
    run = cli("render", str(SPECS / "tvc.yaml"), "-o", str(tmp_path), "--config", "x.yaml", "--no-config")
    assert run.code == 2 and "--config and --no-config exclude each other" in run.err
    run = cli(
        "render", str(SPECS / "tvc.yaml"), "-o", str(tmp_path / "t.json"), "--config", str(tmp_path / "none.yaml")
    )
    assert run.code == 2 and "none.yaml" in run.err
    assert not list(tmp_path.iterdir())


def test_render_shows_no_progress_on_a_pipe():
    from emaspec.cli import _stages

    assert _stages("render") is None  # pytest captures stderr: not a terminal


def test_estimated_rows_of_the_shipped_flight(tmp_path):
    # the bar's total: the shipped flight has 44 850 rows (75 min at 10 Hz); its lines' lengths vary
    # by a few characters, so the estimate from the first 64 kB is within 5 %
    import gzip

    from emaspec.profile.estimate import estimated_rows, total_rows

    flight = SPECS / "profiles" / "aileron-flight.csv.gz"
    assert estimated_rows(flight) == pytest.approx(44_850, rel=0.05)
    plain = tmp_path / "flight.csv"
    plain.write_bytes(gzip.decompress(flight.read_bytes()))
    assert estimated_rows(plain) == pytest.approx(44_850, rel=0.05)
    (tmp_path / "tiny.csv").write_text("t,x\n0,1\n1,2\n")
    assert estimated_rows(tmp_path / "tiny.csv") == 2
    assert estimated_rows(tmp_path / "flight.h5") is None
    assert total_rows(["tiny.csv", "flight.h5"], tmp_path) == 4  # the unknown one counts as the mean


# ---- item 14: the README's pre-commit snippet works as written ---------------------------------


def test_the_readme_precommit_snippet_names_a_rev_pre_commit_accepts():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    block = readme.split("**pre-commit.**", 1)[1].split("```yaml\n", 1)[1].split("```", 1)[0]
    (repo,) = yaml.safe_load(block)["repos"]
    # no release tags: a commit, HEAD until `pre-commit autoupdate` writes its SHA
    assert repo["rev"] == "HEAD" or re.fullmatch(r"[0-9a-f]{40}", repo["rev"])
    (hook,) = repo["hooks"]
    ids = {h["id"] for h in yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text(encoding="utf-8"))}
    assert hook["id"] in ids
    assert "<" not in block  # no placeholder the user must guess at but the clone's own place


def test_drivers_and_compare_say_what_they_wrote(cli, tmp_path):
    # as render, reduce and schema: "wrote FILE" on stderr once the output is in place, nothing when the
    # output is standard output (the output is the text then)
    out = tmp_path / "drivers.txt"
    run = cli("drivers", "--no-verify", "-o", str(out), str(SPECS / "tvc.yaml"))
    assert (run.code, run.err, run.out) == (0, f"wrote {out}\n", "") and out.read_text().startswith(str(SPECS))
    run = cli("drivers", "--no-verify", str(SPECS / "tvc.yaml"))
    assert run.code == 0 and run.err == "" and run.out
    # the pass-region figures are said too, counted
    figs = tmp_path / "figs"
    run = cli("drivers", "-o", str(out), "--figures", str(figs), str(SPECS / "tvc.yaml"))
    assert run.code == 0 and run.err == f"wrote {out}, 1 pass-region figure to {figs}/\n"
    assert (figs / "tvc.pass-region.png").is_file()
    diff = tmp_path / "diff.md"
    tvc = str(SPECS / "tvc.yaml")
    run = cli("compare", tvc, tvc, "--no-reduce", "-f", "markdown", "-o", str(diff))
    assert (run.code, run.err, run.out) == (0, f"wrote {diff}\n", "") and diff.read_text().startswith("### ")
    run = cli("compare", tvc, tvc, "--no-reduce")
    assert run.code == 0 and run.err == "" and "0 requirements differ" in run.out
