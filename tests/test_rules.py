"""The rule registry: every rule documented, and its documented failing example fails."""

from __future__ import annotations

import re
import shutil

import pytest

from emaspec.checks import RULES
from emaspec.runner import CheckOptions, check_file
from tests.conftest import SPECS


@pytest.mark.parametrize("code", sorted(RULES))
def test_rule_is_documented(code):
    rule = RULES[code]
    assert re.fullmatch(r"EMA-[A-Z]+-\d{3}", code)
    assert rule.level in ("error", "warning", "info")
    assert re.fullmatch(r"[a-z]+\.[a-z-]+", rule.name)
    doc = rule.doc()
    assert "Why:" in doc, f"{code} does not say why"
    assert rule.failing_example(), f"{code} has no failing example"


def test_names_are_unique():
    names = [r.name for r in RULES.values()]
    assert len(names) == len(set(names))


@pytest.mark.parametrize("code", sorted(RULES))
def test_failing_example_fires_its_rule(code, tmp_path):
    example = RULES[code].failing_example()
    if "profiles/" in example:  # the shipped synthetic flight, beside the example
        shutil.copytree(SPECS / "profiles", tmp_path / "profiles")
    spec = tmp_path / "example.yaml"
    spec.write_text(RULES[code].failing_example(), encoding="utf-8")
    if RULES[code].example_config:  # a rule about the configuration found beside the spec
        (tmp_path / ".emaspec.yaml").write_text(RULES[code].example_config, encoding="utf-8")
    options = CheckOptions(**{"use_config": False, "deep": RULES[code].stage == "deep", **RULES[code].example_options})
    report = check_file(spec, options)
    assert code in {f.code for f in report.findings}, [f"{f.code} {f.message}" for f in report.findings]
