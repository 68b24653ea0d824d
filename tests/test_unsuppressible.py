"""A finding that stops the spec from loading cannot be suppressed (issue 19, item 2).

Syntax, structure, units and values: a spec with such a finding has no model, so every
command would run on nothing. No suppression in the checked tree (``ignore:``, a
``# emaspec: ignore[...]`` comment, a configuration) and none on the command line
(``--ignore``, a ``--select`` that leaves the code out) hides it, in any format; every
command reports it and exits 1, never 0 and never an internal error. As ruff: ``# noqa``
never hides a syntax error.
"""

from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from emaspec.checks import RULES
from emaspec.runner import CheckOptions, check_file
from tests.conftest import ROOT

HEAD = "emaspec: 1\nactuator: {id: A, name: Aileron, motion: linear}\n"
# the reproducer: an unknown key beside a part limit that the transient load breaks
# (EMA-TRN-002 when the spec loads); the comment stands on the unknown key's line
UNKNOWN_KEY = (
    HEAD + "limits:\n  actuator: {max_load: 10 kN}\ntransmission:\n  buckling_load: 1 kN\n"
    "notes: x   # emaspec: ignore[EMA-SPEC-005]\n"
)
# one reproducer for each kind of finding that leaves no model, with a suppression beside it
BROKEN = {
    "EMA-SPEC-001": "emaspec: 1\nactuator: id: A  # emaspec: ignore[EMA-SPEC-001]\n",
    "EMA-SPEC-002": "- emaspec: 1  # emaspec: ignore[EMA-SPEC-002]\n",
    "EMA-SPEC-003": HEAD + "actuator: {id: B}  # emaspec: ignore[EMA-SPEC-003]\n",
    "EMA-SPEC-004": HEAD + "ignore: [EMA-SPEC-004]\ndynamics:\n  steps:\n"
    "    - {from: 0 mm, to: 1 mm, response_time: 0.12 m}\n",
    "EMA-SPEC-005": UNKNOWN_KEY,
    "EMA-SPEC-006": "emaspec: 1\nactuator: {id: A, name: Aileron}  # emaspec: ignore[EMA-SPEC]\n",
    "EMA-SPEC-007": HEAD.replace("linear", "sideways") + "ignore: [EMA]\n",
    "EMA-SPEC-008": HEAD + "dynamics: {damping: .nan}  # emaspec: ignore[EMA-SPEC-008]\n",
    "EMA-SPEC-009": HEAD + "ignore: [EMA-SPEC-009]\ndynamics:\n  steps:\n"
    "    - {from: 0 mm, to: 1 mm, response_time: -0.12 s}\n",
    "EMA-SPEC-013": "emaspec: 2  # emaspec: ignore[EMA-SPEC-013]\nignore: [EMA-SPEC-013]\n",
}


def _spec(tmp_path: Path, text: str, name: str = "s.yaml") -> Path:
    spec = tmp_path / name
    spec.write_text(text, encoding="utf-8")
    return spec


def test_every_code_the_loader_emits_is_unsuppressible():
    # the codes of emaspec.spec (the loader: YAML, structure, pydantic's errors) are those whose
    # finding leaves ParsedSpec.spec None; the checks' own codes stay suppressible
    emitted = set()
    for source in (ROOT / "emaspec" / "spec").glob("*.py"):
        emitted |= set(re.findall(r"[\"'](EMA-SPEC-\d{3})[\"']", source.read_text(encoding="utf-8")))
    emitted.discard("EMA-SPEC-022")  # not a spec: an info under --skip-non-specs, no load at all
    assert emitted == set(BROKEN)
    assert {c for c, r in RULES.items() if not r.suppressible} == emitted
    assert all(RULES[c].level == "error" for c in emitted)


@pytest.mark.parametrize("code", sorted(BROKEN))
def test_the_spec_and_its_comment_cannot_hide_it(tmp_path, code):
    report = check_file(_spec(tmp_path, BROKEN[code]), CheckOptions(use_config=False))
    assert report.loaded.spec is None
    assert code in [f.code for f in report.findings] and report.failed
    (shown,) = [f for f in report.findings if f.code == code]
    assert f"{code} cannot be ignored: the spec did not load" in shown.message


@pytest.mark.parametrize(
    "options",
    [
        CheckOptions(use_config=False, ignore=("EMA-SPEC-005",)),
        CheckOptions(use_config=False, ignore=("EMA",)),
        CheckOptions(use_config=False, select=("EMA-TRN",)),  # a select that leaves the load error out
        CheckOptions(use_config=False, select=("EMA-DYN",), ignore=("EMA-SPEC",), strict=True, deep=True),
    ],
    ids=["ignore", "ignore-prefix", "select-other", "strict-deep"],
)
def test_the_command_line_cannot_hide_it(tmp_path, options):
    spec = _spec(tmp_path, UNKNOWN_KEY.replace("   # emaspec: ignore[EMA-SPEC-005]", ""))
    report = check_file(spec, options)
    assert [f.code for f in report.findings] == ["EMA-SPEC-005"] and report.failed
    assert "cannot be ignored" in report.findings[0].message


@pytest.mark.parametrize(
    "name, text",
    [
        (".emaspec.yaml", "ignore: [EMA-SPEC-005]\n"),
        (".emaspec.yaml", "select: [EMA-TRN-002]\n"),
        ("pyproject.toml", '[tool.emaspec]\nignore = ["EMA-SPEC"]\nselect = ["EMA-DYN"]\n'),
    ],
)
def test_a_configuration_cannot_hide_it(tmp_path, cli, name, text):
    (tmp_path / name).write_text(text)
    spec = _spec(tmp_path, UNKNOWN_KEY)
    run = cli("check", str(spec))
    assert run.code == 1 and "EMA-SPEC-005" in run.out and "1 error" in run.out
    assert cli("check", "--config", str(tmp_path / name), str(spec)).code == 1


def test_a_suppressible_finding_is_still_suppressed(tmp_path):
    # the bar concerns findings that leave no model: a cross-check's finding stays the user's to waive
    loaded = HEAD + "limits:\n  actuator: {max_load: 10 kN}\ntransmission:\n  buckling_load: 1 kN\n"
    spec = _spec(tmp_path, loaded)
    assert "EMA-TRN-002" in [f.code for f in check_file(spec, CheckOptions(use_config=False)).findings]
    report = check_file(spec, CheckOptions(use_config=False, ignore=("EMA-TRN-002",)))
    assert "EMA-TRN-002" not in [f.code for f in report.findings] and report.suppressed == 1


@pytest.mark.parametrize("fmt", ["text", "parsable", "github", "json", "sarif", "junit"])
def test_every_format_fails_it(tmp_path, cli, fmt):
    spec = _spec(tmp_path, BROKEN["EMA-SPEC-001"])
    run = cli("check", "--no-config", "--ignore", "EMA-SPEC", "-f", fmt, str(spec))
    assert run.code == 1, run.out
    assert "EMA-SPEC-001" in run.out
    if fmt == "json":
        assert json.loads(run.out)["summary"]["errors"] == 1
    if fmt == "sarif":
        assert [r["ruleId"] for r in json.loads(run.out)["runs"][0]["results"]] == ["EMA-SPEC-001"]
    if fmt == "junit":
        assert ET.fromstring(run.out).find(".//failure") is not None


def test_every_command_reports_it_and_writes_nothing(tmp_path, cli):
    spec = _spec(tmp_path, UNKNOWN_KEY)
    good = _spec(tmp_path, HEAD, "good.yaml")
    for args, written in [
        (["drivers", str(spec)], None),
        (["drivers", "-f", "json", str(spec)], None),
        (["reduce", str(spec), "-o", str(tmp_path / "r.yaml")], tmp_path / "r.yaml"),
        (["render", str(spec), "-o", str(tmp_path / "doc.md")], tmp_path / "doc.md"),
        (["compare", str(good), str(spec)], None),
        (["compare", str(spec), str(good), "--fail-if-more-severe"], None),
        (["synth", str(spec), "-o", str(tmp_path / "f.csv")], tmp_path / "f.csv"),
    ]:
        run = cli(*args)
        assert run.code == 1, (args, run.out, run.err)
        assert "EMA-SPEC-005" in run.out + run.err and "internal error" not in run.err, args
        assert "0 errors" not in run.out, args
        assert written is None or not written.exists(), args


def test_rules_documents_it(cli):
    run = cli("rules", "EMA-SPEC-005")
    assert run.code == 0 and "Cannot be ignored" in run.out
    assert "Cannot be ignored" not in cli("rules", "EMA-SPEC-018").out
    # the example still follows the note: the tests of failing examples read it
    assert RULES["EMA-SPEC-005"].failing_example().startswith("emaspec: 1\n")


def test_a_profiles_column_unit_stays_too(tmp_path):
    # EMA-SPEC-004 is also the check of a profile's column units (kept as text by the loader): the
    # spec loads, but reduce could not read the record; the rule's property holds for both
    from tests.conftest import CASES

    spec = tmp_path / "column-unit.yaml"
    spec.write_text((CASES / "column-unit.yaml").read_text())
    report = check_file(spec, CheckOptions(use_config=False, ignore=("EMA-SPEC-004",)))
    assert report.loaded.spec is not None and [f.code for f in report.findings] == ["EMA-SPEC-004"]
    assert report.findings[0].message.endswith("; EMA-SPEC-004 cannot be ignored (see `emaspec rules EMA-SPEC-004`)")
