"""The command line as CI and users run it: exit codes, formats, options, files written."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from emaspec import __version__
from tests.conftest import CASES, ROOT, SPECS

BAD = str(CASES / "wrong-dimension.yaml")  # one error at 6:49
GOOD = str(SPECS / "tvc.yaml")


def test_shipped_specs_pass(cli):
    run = cli("check", str(SPECS))
    assert run.code == 0, run.out
    assert run.out.strip().splitlines()[-1].startswith("0 errors, 0 warnings")


@pytest.mark.parametrize("flag", ["--version", "-V"])
def test_version(cli, flag):
    run = cli(flag)
    assert run.code == 0 and run.out.strip() == f"emaspec {__version__}"


def test_python_dash_m_and_internal_errors_are_not_tracebacks():
    proc = subprocess.run([sys.executable, "-m", "emaspec", "--version"], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0 and proc.stdout.strip() == f"emaspec {__version__}"


def test_exit_2_for_a_missing_path(cli):
    run = cli("check", "no/such/spec.yaml")
    assert run.code == 2
    assert "no such file or directory" in run.err


def test_exit_2_for_a_bad_option(cli):
    assert cli("check", "--format", "xml", GOOD).code == 2
    assert cli("check", "--select", "EMA-NOPE-001", GOOD).code == 2


def test_exit_2_for_a_folder_without_specs(cli, tmp_path):
    run = cli("check", str(tmp_path))
    assert run.code == 2 and "no spec files" in run.err


def test_many_files_each_reported(cli):
    # one file's failure hides no other's: both bad files reported, the good one counted
    run = cli("check", "--no-config", BAD, GOOD, str(CASES / "nan.yaml"))
    assert run.code == 1
    assert "wrong-dimension.yaml:6:49:" in run.out and "nan.yaml:4:21:" in run.out
    assert run.out.strip().endswith("in 3 files")


def test_text_format_carries_value_limit_unit(cli):
    run = cli("check", "--no-config", str(CASES / "band-inverted.yaml"))
    line = run.out.splitlines()[0]
    assert line.endswith("(value 1, limit 2, Hz)")


def test_parsable_format(cli):
    run = cli("check", "--no-config", "--format", "parsable", BAD)
    assert run.out.splitlines() == [
        f"{BAD}:6:49: [error] dynamics.steps[0].response_time must be a duration "
        '(e.g. "0.12 s"), got "0.12 m" (EMA-SPEC-004)'
    ]


def test_github_format(cli):
    run = cli("check", "--no-config", "--format", "github", BAD)
    assert run.code == 1
    (line,) = run.out.splitlines()
    assert line.startswith(
        f"::error file={BAD},line=6,col=49,title=EMA-SPEC-004::dynamics.steps[0].response_time must be"
    )


def test_auto_is_github_on_github_actions(cli):
    run = cli("check", "--no-config", BAD, env={"GITHUB_ACTIONS": "true"})
    assert run.out.startswith("::error ")
    assert cli("check", "--no-config", BAD).out.startswith(BAD)


def test_json_format_is_one_document(cli):
    run = cli("check", "--no-config", "--format", "json", BAD, GOOD)
    doc = json.loads(run.out)
    assert doc["summary"] == {"errors": 1, "warnings": 0, "infos": 0, "files": 2, "exit_code": 1}
    (finding,) = doc["findings"]
    assert finding["code"] == "EMA-SPEC-004" and (finding["line"], finding["column"]) == (6, 49)
    assert finding["level"] == "error" and finding["file"] == BAD


def test_sarif_format(cli):
    # SARIF 2.1.0 (OASIS): version, runs[].tool.driver.rules, results[] with ruleId, level, region
    run = cli("check", "--no-config", "--format", "sarif", BAD, str(CASES / "nan.yaml"))
    doc = json.loads(run.out)
    assert doc["version"] == "2.1.0"
    (sarif_run,) = doc["runs"]
    rules = sarif_run["tool"]["driver"]["rules"]
    assert [r["id"] for r in rules] == ["EMA-SPEC-004", "EMA-SPEC-008"]
    first = sarif_run["results"][0]
    assert first["ruleId"] == "EMA-SPEC-004" and first["level"] == "error"
    assert rules[first["ruleIndex"]]["id"] == first["ruleId"]
    region = first["locations"][0]["physicalLocation"]["region"]
    assert region == {"startLine": 6, "startColumn": 49}


def test_junit_format(cli):
    run = cli("check", "--no-config", "--format", "junit", BAD, GOOD)
    root = ET.fromstring(run.out)
    suite = root.find("testsuite")
    assert suite.get("tests") == "2" and suite.get("failures") == "1"
    cases = {c.get("name"): c for c in suite.iter("testcase")}
    assert cases[BAD].find("failure") is not None and cases[GOOD].find("failure") is None
    assert "6:49" in cases[BAD].find("failure").text


def test_output_file_is_written_whole(cli, tmp_path):
    target = tmp_path / "report.json"
    run = cli("check", "--no-config", "--format", "json", "--output", str(target), BAD)
    assert run.code == 1 and run.out == ""
    assert json.loads(target.read_text())["summary"]["errors"] == 1
    assert [p.name for p in tmp_path.iterdir()] == ["report.json"]  # no temporary left behind


def test_output_into_a_missing_folder_creates_it(cli, tmp_path):
    # as render -o DIR/ does: one behaviour for a missing output folder
    target = tmp_path / "reports" / "ci" / "r.sarif"
    run = cli("check", "--no-config", "-f", "sarif", "--output", str(target), GOOD)
    assert run.code == 0, run.err
    assert json.loads(target.read_text())["version"] == "2.1.0"


def test_output_below_a_file_is_exit_2(cli, tmp_path):
    (tmp_path / "plain").write_text("x")
    run = cli("check", "--no-config", "--output", str(tmp_path / "plain" / "r.txt"), GOOD)
    assert run.code == 2 and "cannot create the output folder" in run.err


def test_strict_fails_on_warnings(cli):
    warn = str(CASES / "../spec_warnings/empty-band.yaml")
    assert cli("check", "--no-config", warn).code == 0
    assert cli("check", "--no-config", "--strict", warn).code == 1


THREE = (
    "emaspec: 1\nactuator: {id: A, name: Aileron, motion: linear}\nlimits:\n  actuator:\n    travel: [40 mm, -40 mm]\n"
    "dynamics:\n  harmonic:\n    amplitude: 1 mm\n    bands:\n      - {from: 0 Hz, to: 2 Hz}\n"
)  # EMA-SPEC-014 and -019 (errors), EMA-SPEC-018 (a warning): cross-checks on a spec that loads


def test_select_and_ignore(cli, tmp_path):
    several = tmp_path / "three.yaml"
    several.write_text(THREE)
    only = cli("check", "--no-config", "--format", "json", "--select", "EMA-SPEC-014", str(several))
    assert [f["code"] for f in json.loads(only.out)["findings"]] == ["EMA-SPEC-014"]
    rest = cli("check", "--no-config", "--format", "json", "--ignore", "EMA-SPEC-014,EMA-SPEC-019", str(several))
    assert [f["code"] for f in json.loads(rest.out)["findings"]] == ["EMA-SPEC-018"]
    none = cli("check", "--no-config", "--ignore", "EMA-SPEC", str(several))
    assert none.code == 0  # a prefix selects a whole family
    # a finding that leaves no model is never selected away (tests/test_unsuppressible.py)
    broken = cli("check", "--no-config", "--select", "EMA-SPEC-004", str(CASES / "several.yaml"))
    assert broken.code == 1 and "EMA-SPEC-005" in broken.out and "EMA-SPEC-009" in broken.out


def test_ignore_in_the_spec(cli, tmp_path):
    spec = tmp_path / "s.yaml"
    spec.write_text(THREE + "ignore: [EMA-SPEC-014, EMA-SPEC-019]\n")
    assert cli("check", "--no-config", str(spec)).code == 0
    spec.write_text((CASES / "wrong-dimension.yaml").read_text() + "ignore: [EMA-SPEC-004]\n")
    assert cli("check", "--no-config", str(spec)).code == 1  # the spec did not load: cannot be ignored


def test_rules_lists_every_rule(cli):
    from emaspec.checks import RULES

    run = cli("rules")
    assert run.code == 0
    assert [line.split()[0] for line in run.out.splitlines()] == sorted(RULES)
    one = cli("rules", "EMA-SPEC-010")
    assert "Failing example:" in one.out and one.code == 0
    assert cli("rules", "EMA-XYZ-000").code == 2


def test_init_writes_a_spec_that_passes(cli, tmp_path):
    target = tmp_path / "my.yaml"
    run = cli("init", "Elevator EMA", "--output", str(target))
    assert run.code == 0, run.err
    assert cli("check", "--no-config", str(target)).code == 0
    assert "id: Elevator-EMA" in target.read_text()
    again = cli("init", "Elevator EMA", "--output", str(target))
    assert again.code == 2 and "exists already" in again.err


COMMANDS = ("check", "drivers", "reduce", "synth", "render", "export", "compare", "rules", "schema", "init")


@pytest.mark.parametrize("command", COMMANDS)
def test_help_of_every_command_reads_as_ruffs(cli, command):
    long, short = cli(command, "--help"), cli(command, "-h")
    assert long.code == short.code == 0 and long.out == short.out
    assert long.out.startswith(f"Usage: emaspec {command} [OPTIONS]")
    # no type names as metavars ({paths}... <list[Path]>, <int range>, <path>), nothing cut
    for leftover in ("<list[", "range>", "<path>", "<int>", "<float>", "<str>", "{", "…"):
        assert leftover not in long.out, (command, leftover)
    if command not in ("rules", "schema", "init"):
        assert "Exit codes:" in long.out and "130" in long.out


def test_top_level_help_lists_every_command_whole(cli):
    run = cli("-h")
    assert run.code == 0
    listed = run.out.split("Commands:\n", 1)[1].splitlines()
    assert [line.split()[0] for line in listed] == list(COMMANDS)  # one line each: nothing wrapped
    assert "..." not in run.out.split("Commands:", 1)[1] and "…" not in run.out


def test_check_help_states_the_exit_codes(cli):
    out = cli("check", "--help").out
    for line in ("0    no error-level finding", "1    error-level findings", "2    emaspec could not run", "130"):
        assert line in out


def test_stdin_with_a_file_name(cli, tmp_path):
    text = (CASES / "wrong-dimension.yaml").read_bytes()
    run = cli("check", "--no-config", "-", "--stdin-filename", "specs/given.yaml", input=text)
    assert run.code == 1 and run.out.startswith("specs/given.yaml:6:49: [error] EMA-SPEC-004")
    anonymous = cli("check", "--no-config", "-", input=text)
    assert anonymous.out.startswith("<stdin>:6:49:")
    # --stdin-filename alone reads standard input too (as ruff does)
    assert cli("check", "--no-config", "--stdin-filename", "x.yaml", input=text).out.startswith("x.yaml:6:49:")
    assert cli("check", "-", GOOD, input=text).code == 2
    assert cli("check").code == 2


def test_stdin_filename_places_the_data_files_and_the_configuration(cli, tmp_path):
    # the spec's profiles are looked for from --stdin-filename's folder, not the working one
    shutil.copytree(SPECS, tmp_path / "specs")
    (tmp_path / "specs" / ".emaspec.yaml").write_text("ignore: [EMA-ARC-003]\n")
    text = (SPECS / "aileron.yaml").read_bytes()
    run = cli("check", "-", "--stdin-filename", str(tmp_path / "specs" / "aileron.yaml"), input=text)
    assert run.code == 0 and "EMA-SPEC-011" not in run.out and "EMA-ARC-003" not in run.out
    elsewhere = cli("check", "-", "--stdin-filename", str(tmp_path / "aileron.yaml"), input=text)
    assert "EMA-SPEC-011" in elsewhere.out and elsewhere.code == 1


def test_not_utf8_on_stdin_is_a_finding(cli):
    run = cli("check", "--no-config", "-", input=b"emaspec: 1\nname: \xff\n")
    assert run.code == 1 and "<stdin>:2:1: [error] EMA-SPEC-001 the file is not UTF-8 text" in run.out


def test_config_file_by_name(cli, tmp_path):
    conf = tmp_path / "ci.yaml"
    conf.write_text("ignore: [EMA-SPEC-014, EMA-SPEC-019]\n")
    three = tmp_path / "three.yaml"
    three.write_text(THREE)
    assert cli("check", "--config", str(conf), str(three)).code == 0
    toml = tmp_path / "settings.toml"
    toml.write_text('[tool.emaspec]\nselect = ["EMA-SPEC-014"]\n')
    assert cli("check", "--config", str(toml), str(three)).code == 1
    toml.write_text("[tool.other]\nx = 1\n")
    assert "no [tool.emaspec] table" in cli("check", "--config", str(toml), BAD).err
    assert cli("check", "--config", str(tmp_path / "none.yaml"), BAD).code == 2
    both = cli("check", "--config", str(conf), "--no-config", BAD)
    assert both.code == 2 and "exclude each other" in both.err
    assert cli("drivers", "--config", str(conf), str(three)).code == 0
    assert cli("drivers", "--config", str(conf), BAD).code == 1  # BAD did not load: its error stands


def test_console_script_never_shows_a_traceback(tmp_path):
    # the real entry point, in a subprocess: a file that cannot be decoded, a directory as spec
    env = {**os.environ, "GITHUB_ACTIONS": ""}
    proc = subprocess.run(
        [sys.executable, "-m", "emaspec", "check", str(CASES / "non-utf8.yaml"), str(CASES / "alias-bomb.yaml")],
        capture_output=True,
        text=True,
        env=env,
    )
    assert proc.returncode == 1
    assert "Traceback" not in proc.stdout + proc.stderr


@pytest.mark.parametrize("fmt", ["text", "json", "sarif", "junit", "github", "parsable"])
def test_outputs_are_deterministic(cli, fmt):
    args = ("check", "--no-config", "--format", fmt, str(CASES))
    assert cli(*args).out == cli(*args).out


def test_check_path_keeps_heavy_modules_out():
    # issues 2 and 12: the program's fast check of the shipped specs imports neither pint (the units
    # table holds their units), nor scipy, numba, matplotlib, pyarrow, jinja2, dask, typst or h5py, nor
    # (issue 12 item 4) the command-line framework, typer, click and rich (emaspec.commands parses
    # the command line); it ends by os._exit, made to raise here to look at what was imported
    code = (
        "import os, sys; sys.argv = ['emaspec', 'check', '--no-config', 'specs/']\n"
        "def quick(code):\n    print('quick exit', code)\n    raise SystemExit(code)\n"
        "os._exit = quick\n"
        "from emaspec.__main__ import main\n"
        "try:\n    main()\n"
        "except SystemExit as e:\n    assert e.code == 0, e.code\n"
        "heavy = ('pint', 'scipy', 'numba', 'matplotlib', 'pyarrow', 'jinja2', 'dask', 'typst', 'h5py', 'typer',"
        " 'click', 'rich')\n"
        "print('heavy:' + ','.join(m for m in heavy if m in sys.modules or any(k.startswith(m + '.') for k in"
        " sys.modules)))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().splitlines()[-2:] == ["quick exit 0", "heavy:"]


def test_drivers_json_contract(cli):
    run = cli("drivers", "--no-config", "--format", "json", GOOD)
    assert run.code == 0, run.err
    doc = json.loads(run.out)
    assert doc["spec"] == GOOD
    wn = doc["drivers"]["natural_frequency"]
    assert wn["unit"] == "rad/s" and wn["governed_by"] == "dynamics.harmonic.bands[3].phase.min"
    assert {"source", "value"} <= set(wn["candidates"][0])
    for key in (
        "damping",
        "max_speed",
        "max_acceleration",
        "model_limit_factor",
        "model_speed_limit",
        "model_acceleration_limit",
    ):
        assert key in doc["drivers"]
    entry = doc["verification"][0]
    assert set(entry) >= {"path", "simulated", "limit", "passed"}
    # the verified limits: the least pair of the pass region, both factors, what bounds each side
    speed, factor = doc["drivers"]["model_speed_limit"], doc["drivers"]["model_limit_factor"]
    assert {"value", "unit", "factor", "governed_by", "equation"} <= set(speed)
    assert factor["value"] == max(speed["factor"], doc["drivers"]["model_acceleration_limit"]["factor"])
    limits = doc["model_limits"]
    assert limits["criterion"].startswith("least max(V/V_paper, A/A_paper)")
    assert all(c["passed"] for c in limits["checks"]) and limits["note"] == ""
    region = limits["region"]
    assert len(region["together"]) == len(region["acceleration_factors"])
    assert {len(row) for row in region["together"]} == {len(region["speed_factors"])}


def test_drivers_figures_draw_the_pass_region(cli, tmp_path):
    # --figures DIR (created where missing): one PNG a spec; it draws the verification, so not with --no-verify
    folder = tmp_path / "new" / "figs"
    run = cli("drivers", "--no-config", "--figures", str(folder), GOOD)
    assert run.code == 0, run.err
    png = folder / f"{Path(GOOD).stem}.pass-region.png"
    assert png.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    refused = cli("drivers", "--no-config", "--no-verify", "--figures", str(folder), GOOD)
    assert refused.code == 2 and "--figures" in refused.err


def test_drivers_text_and_yaml(cli):
    import yaml

    text = cli("drivers", "--no-config", "--no-verify", GOOD)
    assert text.code == 0 and "governed by dynamics.harmonic.bands[3].phase.min" in text.out
    assert "13.33 deg/s" in text.out
    doc = yaml.safe_load(cli("drivers", "--no-config", "--no-verify", "-f", "yaml", GOOD).out)
    assert doc["drivers"]["max_speed"]["governed_by"] == "dynamics.steps[1]"


def test_drivers_exit_1_with_findings_and_2_without_a_file(cli):
    bad = cli("drivers", "--no-config", BAD)
    assert bad.code == 1 and "EMA-SPEC-004" in bad.out and "natural_frequency" not in bad.out
    assert cli("drivers", "no/such.yaml").code == 2


def test_drivers_of_a_spec_without_dynamics(cli, tmp_path):
    spec = tmp_path / "s.yaml"
    spec.write_text("emaspec: 1\nactuator: {id: A, name: n, motion: linear}\n")
    run = cli("drivers", "--no-config", str(spec))
    assert run.code == 0 and "states no requirement to drive" in run.out


def test_deep_check_reports_the_model_factor(cli):
    run = cli("check", "--no-config", "--deep", GOOD)
    assert run.code == 0 and "EMA-DYN-006" in run.out


def test_reduce_reads_the_readers_chunk_by_default():
    # the CLI states its default literally (the readers stay off the check path's imports)
    import inspect

    from emaspec import cli
    from emaspec.profile.readers import CHUNK_ROWS
    from emaspec.reduction.heap import MMAP_THRESHOLD

    assert inspect.signature(cli.reduce).parameters["chunk_rows"].default == CHUNK_ROWS
    # a chunk's float64 column stays under the threshold at which malloc maps blocks on their own
    assert 8 * (CHUNK_ROWS + 1) < MMAP_THRESHOLD
