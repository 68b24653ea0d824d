"""Configuration files: [tool.emaspec] in pyproject.toml or .emaspec.yaml, searched upward."""

from __future__ import annotations

import shutil

import pytest

from emaspec.errors import UsageError
from emaspec.runner import CheckOptions, check_file, find_config
from tests.conftest import CASES


@pytest.fixture
def tree(tmp_path):
    sub = tmp_path / "specs" / "deep"
    sub.mkdir(parents=True)
    shutil.copy(CASES.parent / "spec_warnings" / "empty-band.yaml", sub / "s.yaml")  # EMA-SPEC-018
    return tmp_path, sub / "s.yaml"


def test_pyproject_ignore_found_upward(tree):
    root, spec = tree
    (root / "pyproject.toml").write_text('[project]\nname = "x"\n[tool.emaspec]\nignore = ["EMA-SPEC-018"]\n')
    report = check_file(spec)
    assert report.findings == () and report.suppressed == 1
    assert check_file(spec, CheckOptions(use_config=False)).findings != ()


def test_pyproject_without_our_section_is_passed_over(tree):
    root, spec = tree
    (root / "specs" / "pyproject.toml").write_text('[project]\nname = "x"\n')
    (root / ".emaspec.yaml").write_text("ignore: [EMA-SPEC-018]\n")
    assert find_config(spec.parent)[0] == root / ".emaspec.yaml"
    assert check_file(spec).findings == ()


def test_strict_from_config(tree, cli):
    root, _ = tree
    warn = root / "w.yaml"
    shutil.copy(CASES.parent / "spec_warnings" / "empty-band.yaml", warn)
    (root / ".emaspec.yaml").write_text("strict: true\n")
    assert cli("check", str(warn)).code == 1


@pytest.mark.parametrize(
    "text, says",
    [
        ("ignore: EMA-SPEC-018\n", "list of rule codes"),
        ("strickt: true\n", "unknown configuration key"),
        ("ignore: [\n", "cannot read"),
        ("strict: maybe\n", "true or false"),
    ],
)
def test_bad_config_is_exit_2(tree, cli, text, says):
    root, spec = tree
    (root / ".emaspec.yaml").write_text(text)
    with pytest.raises(UsageError, match=says):
        check_file(spec)
    run = cli("check", str(spec))
    assert run.code == 2 and says in run.err


def test_an_edited_pyproject_is_read_again(tree):
    # the [tool.emaspec] table is parsed once for each (file, mtime, size): a folder's specs share
    # one parse, and an edit between two checks is seen
    root, spec = tree
    config = root / "pyproject.toml"
    config.write_text('[tool.emaspec]\nignore = ["EMA-SPEC-018"]\n')
    assert check_file(spec).findings == ()
    config.write_text("[tool.emaspec]\nignore = []  # the rule back on\n")
    assert check_file(spec).findings != ()
    found = find_config(spec.parent)
    found[1]["ignore"].append("EMA-SPEC-018")  # a caller's change does not reach the next one
    assert find_config(spec.parent)[1]["ignore"] == []


def test_a_pyproject_whose_tool_is_not_a_table_is_passed_over(tree):
    root, spec = tree
    (root / "pyproject.toml").write_text('tool = "not a table"\n')
    assert find_config(spec.parent) is None or find_config(spec.parent)[0] != root / "pyproject.toml"
