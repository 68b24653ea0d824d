"""Each cross-check rule on a failing and a passing spec, as data files (the style of tests/spec_cases).

A case file's header says which rule it exercises and what that rule must find there:

- ``# rule: CODE``: the rule under test; only its findings are compared (a case may raise
  infos of other rules on the way);
- ``# expect: CODE LINE:COL`` once per finding it must give, no more and no fewer, or
  ``# expect: none`` for a passing case;
- ``# deep``: run with ``check --deep`` (the rule reads the data files or a reduction).

Locations were counted by hand on the case text. Every rule with a case has both a
failing and a passing one (test below). Data files a case names (``profiles/...``) are
the shipped ones, copied beside it.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from emaspec.checks import RULES
from emaspec.runner import CheckOptions, check_file
from tests.conftest import SPECS

RULE_CASES = Path(__file__).resolve().parent / "rule_cases"
CASE_FILES = sorted(RULE_CASES.glob("*.yaml"))
RULE = re.compile(rb"^# rule: (EMA-[A-Z]+-\d{3})\s*$", re.M)
# refusals of a value that has no meaning in its place: nothing to compare, no number
WITHOUT_NUMBERS = {"EMA-TRN-004", "EMA-THM-003", "EMA-CMP-009"}
EXPECT = re.compile(rb"^# expect: (EMA-[A-Z]+-\d{3}) (\d+):(\d+)\s*$", re.M)


def header(path: Path) -> tuple[str, set[tuple[str, int, int]], bool]:
    data = path.read_bytes()
    (rule,) = RULE.findall(data)
    want = {(c.decode(), int(line), int(col)) for c, line, col in EXPECT.findall(data)}
    assert want or b"# expect: none" in data, f"{path.name}: no '# expect:' line"
    return rule.decode(), want, b"# deep" in data.split(b"\nemaspec:")[0]


@pytest.mark.parametrize("case", CASE_FILES, ids=lambda p: p.stem)
def test_rule_case(case, tmp_path):
    rule, want, deep = header(case)
    assert rule in RULES, f"{case.name}: no rule {rule}"
    if "profiles/" in case.read_text(encoding="utf-8"):
        shutil.copytree(SPECS / "profiles", tmp_path / "profiles")
    spec = tmp_path / case.name
    shutil.copy(case, spec)
    report = check_file(spec, CheckOptions(use_config=False, deep=deep))
    got = {(f.code, f.line, f.column) for f in report.findings if f.code == rule}
    shown = [f"{f.location} {f.code} {f.message}" for f in report.findings]
    assert got == want, shown
    for f in report.findings:
        if f.code == rule and rule not in WITHOUT_NUMBERS:
            # a located finding with its numbers
            assert f.value is not None and f.limit is not None and f.unit, f
    assert not [f for f in report.findings if f.level == "error" and f.code != rule], shown


def test_every_rule_with_a_case_has_a_failing_and_a_passing_one():
    failing, passing = set(), set()
    for case in CASE_FILES:
        rule, want, _ = header(case)
        (failing if want else passing).add(rule)
    assert failing == passing, failing ^ passing
