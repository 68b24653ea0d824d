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


# ---- a configuration is checked as the command line is (issue 19, item 6) ---------------------


@pytest.mark.parametrize(
    "name, text, says",
    [
        (
            ".emaspec.yaml",
            "select: [EMA-SPEC-04]\n",
            ":1:10: select[0]: unknown rule code 'EMA-SPEC-04'; did you mean 'EMA-SPEC-004'?",
        ),
        (".emaspec.yaml", "select: [NOPE]\n", ":1:10: select[0]: unknown rule code 'NOPE' (see `emaspec rules`)"),
        (".emaspec.yaml", "ignore:\n  - EMA-SPEC-018\n  - EMA-SPC\n", ":3:5: ignore[1]: unknown rule code 'EMA-SPC'"),
        (".emaspec.yaml", "strickt: true\n", ':1:1: strickt: unknown configuration key; did you mean "strict"?'),
        (".emaspec.yaml", "ignore: []\nignore: [EMA]\n", ':2:1: cannot read configuration: duplicate key "ignore"'),
        (
            ".emaspec.yaml",
            "strict: !!python/object/apply:os.system [id]\n",
            ":1:9: cannot read configuration: YAML tag 'tag:yaml.org,2002:python/object/apply:os.system' "
            "is not allowed\n",
        ),
        (
            "pyproject.toml",
            '[tool.emaspec]\nselect = ["NOPE"]\n',
            "pyproject.toml: [tool.emaspec] select[0]: unknown rule code 'NOPE'",
        ),
        ("pyproject.toml", '[tool.emaspec]\nignore = ["EMA-SPEC-0188"]\n', "did you mean 'EMA-SPEC-018' or"),
    ],
)
def test_a_configurations_codes_are_checked_as_the_command_lines(tree, cli, name, text, says):
    root, spec = tree
    (root / name).write_text(text)
    run = cli("check", str(spec))
    assert run.code == 2 and run.out == "", run.out
    assert run.err.startswith(f"emaspec: {root / name}") and says in run.err and run.err.count("\n") == 1, run.err
    given = cli("check", "--config", str(root / name), str(spec))  # by name: the same refusal
    assert given.code == 2 and says in given.err
    # the same words as the command line's own (one function checks both)
    if "NOPE" in text:
        assert "unknown rule code 'NOPE' (see `emaspec rules`)" in cli("check", "--select", "NOPE", str(spec)).err


@pytest.mark.parametrize(
    "name, text",
    [
        (".emaspec.yaml", "select: " + "[" * 5000 + "]" * 5000 + "\n"),
        (".emaspec.yaml", "select:\n" + "".join("  " * i + "- \n" for i in range(200))),
        ("pyproject.toml", "[tool.emaspec]\nselect = " + "[" * 5000 + "]" * 5000 + "\n"),
        ("pyproject.toml", "[x]\na = " + "{b = " * 3000 + "1" + "}" * 3000 + "\n"),
    ],
    ids=["yaml-flow", "yaml-block", "toml-array", "toml-table"],
)
def test_a_deeply_nested_configuration_is_a_located_usage_error(tree, cli, name, text):
    root, spec = tree
    (root / name).write_text(text)
    run = cli("check", str(spec))
    assert run.code == 2 and "Traceback" not in run.err and run.err.count("\n") == 1, run.err
    assert run.err.startswith(f"emaspec: {root / name}:") and "cannot read configuration" in run.err


def test_a_configurations_list_of_codes_is_bounded(tree, cli):
    root, spec = tree
    (root / ".emaspec.yaml").write_text("ignore: [" + ", ".join(["EMA-SPEC"] * 1001) + "]\n")
    run = cli("check", str(spec))
    assert run.code == 2 and "ignore: 1001 codes, at most 1000" in run.err
    (root / ".emaspec.yaml").write_text("ignore: [" + ", ".join(["EMA-SPEC"] * 1000) + "]\n")
    assert cli("check", str(spec)).code == 0


# ---- allow_outside: the user's to give, not the checked tree's ---------------------------------

OUTSIDE = (
    "mission:\n  profiles:\n    - {id: nominal, file: ../data/f.csv, count: 1, at: actuator}\n"
    "limits:\n  actuator: {travel: [-1 m, 1 m]}\n"
)


@pytest.fixture
def outside(tmp_path):
    """A spec whose profile lies outside its folder, and a configuration beside it that allows it."""
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "f.csv").write_text("t,x\n0,0\n0.1,0.001\n")
    (tmp_path / "specs").mkdir()
    spec = tmp_path / "specs" / "s.yaml"
    spec.write_text("emaspec: 1\nactuator: {id: A, name: Aileron, motion: linear}\n" + OUTSIDE)
    (tmp_path / "specs" / ".emaspec.yaml").write_text("strict: false\nallow_outside: true\n")
    return tmp_path, spec


def test_a_found_configuration_cannot_let_a_spec_read_outside_its_folder(outside, cli):
    root, spec = outside
    run = cli("check", str(spec))
    assert run.code == 1 and "EMA-SPEC-012" in run.out  # the folder rule holds
    config = root / "specs" / ".emaspec.yaml"
    assert f"{config.resolve()}:2:1: [warning] EMA-SPEC-032 allow_outside: true is not obeyed" in run.out
    # the user can say so: on the command line, or by naming the file
    assert "EMA-SPEC-012" not in cli("check", "--allow-outside", str(spec)).out
    named = cli("check", "--config", str(config), str(spec))
    assert "EMA-SPEC-012" not in named.out and "EMA-SPEC-032" not in named.out


def test_the_warning_is_said_once_for_a_folder(outside, cli):
    root, spec = outside
    (root / "specs" / "t.yaml").write_text(spec.read_text().replace("id: A", "id: B"))
    run = cli("check", str(root / "specs"))
    assert run.out.count("EMA-SPEC-032") == 1 and run.out.count("EMA-SPEC-012") == 2
    from_pyproject = root / "specs" / "pyproject.toml"
    (root / "specs" / ".emaspec.yaml").unlink()
    from_pyproject.write_text("[tool.emaspec]\nallow_outside = true\n")
    run = cli("check", str(spec))
    assert f"{from_pyproject.resolve()}:2:1: [warning] EMA-SPEC-032" in run.out and "EMA-SPEC-012" in run.out
