"""Suppression: the spec's ``ignore:``, ``# emaspec: ignore[...]`` on a line, and non-specs passed over."""

from __future__ import annotations

import shlex

import pytest
import yaml

from emaspec.runner import CheckOptions, check_file
from tests.conftest import ROOT

HEAD = "emaspec: 1\nactuator: {id: A, name: Aileron, motion: linear}\n"
EMPTY_BAND = HEAD + "dynamics:\n  harmonic:\n    amplitude: 1 mm\n    bands:\n      - {from: 0 Hz, to: 2 Hz}@C@\n"
OPTIONS = CheckOptions(use_config=False)


def _codes(tmp_path, text: str, options: CheckOptions = OPTIONS) -> list[tuple[str, int, int]]:
    spec = tmp_path / "s.yaml"
    spec.write_text(text)
    return [(f.code, f.line, f.column) for f in check_file(spec, options).findings]


def test_without_a_comment_the_warning_stands(tmp_path):
    assert _codes(tmp_path, EMPTY_BAND.replace("@C@", "")) == [("EMA-SPEC-018", 7, 9)]


@pytest.mark.parametrize(
    "comment",
    [
        "  # emaspec: ignore[EMA-SPEC-018]",
        "  #emaspec: ignore[ EMA-SPEC-018 ]",
        "  # emaspec: ignore[EMA-DYN-004, EMA-SPEC-018]",  # several codes
        "  # emaspec: ignore[EMA-SPEC]",  # a prefix, as --ignore takes
        "  # why: no bound yet; emaspec: ignore[EMA-SPEC-018]",  # not where the comment opens
    ],
)
def test_a_comment_on_the_findings_line_suppresses_it(tmp_path, comment):
    # EMA-DYN-004 finds nothing on that line: its own info is tested below
    codes = [c for c in _codes(tmp_path, EMPTY_BAND.replace("@C@", comment)) if c[0] != "EMA-SPEC-031"]
    if "why:" in comment:
        assert codes == [("EMA-SPEC-018", 7, 9)]  # the marker must open the comment
    else:
        assert codes == []


def test_a_comment_on_the_keys_line_suppresses_what_stands_below(tmp_path):
    text = HEAD + "limits:\n  actuator:\n    travel:  # emaspec: ignore[EMA-SPEC-014]\n      - 40 mm\n      - -40 mm\n"
    assert _codes(tmp_path, text) == []
    bare = text.replace("  # emaspec: ignore[EMA-SPEC-014]", "")
    assert _codes(tmp_path, bare) == [("EMA-SPEC-014", 7, 9)]


def test_another_code_or_another_line_does_not_suppress(tmp_path):
    other = EMPTY_BAND.replace("@C@", "  # emaspec: ignore[EMA-DYN-004]")
    assert _codes(tmp_path, other) == [("EMA-SPEC-018", 7, 9), ("EMA-SPEC-031", 7, 33)]
    above = EMPTY_BAND.replace("@C@", "").replace("    bands:\n", "    # emaspec: ignore[EMA-SPEC-018]\n    bands:\n")
    assert _codes(tmp_path, above) == [("EMA-SPEC-031", 6, 5), ("EMA-SPEC-018", 8, 9)]


def test_a_code_that_finds_nothing_on_its_line_is_an_info(tmp_path):
    # as ruff's RUF100: the comment outlived its finding; an info, so --strict passes
    text = EMPTY_BAND.replace("@C@", "  # emaspec: ignore[EMA-SPEC-018, EMA-SPEC-016]")
    spec = tmp_path / "s.yaml"
    spec.write_text(text)
    report = check_file(spec, CheckOptions(use_config=False, strict=True))
    assert [(f.code, f.level, f.line, f.column) for f in report.findings] == [("EMA-SPEC-031", "info", 7, 33)]
    assert '"EMA-SPEC-016", which finds nothing here' in report.findings[0].message
    assert not report.failed


def test_codes_whose_rules_did_not_run_are_not_judged(tmp_path):
    # EMA-MIS rules run under --deep only; analyses (EMA-DYN) do not run after a spec error
    deep = EMPTY_BAND.replace("@C@", "  # emaspec: ignore[EMA-SPEC-018, EMA-MIS-001]")
    assert _codes(tmp_path, deep) == []
    broken = EMPTY_BAND.replace("@C@", "  # emaspec: ignore[EMA-DYN-004]").replace(
        "2 Hz}", "2 Hz}\n      - {from: 3 Hz, to: 1 Hz}"
    )
    assert "EMA-SPEC-031" not in [c for c, _, _ in _codes(tmp_path, broken)]


def test_the_marker_inside_a_string_is_no_comment(tmp_path):
    flow = HEAD.replace("name: Aileron,", 'name: "# emaspec: ignore[EMA-SPEC-005]", colour: red,')
    assert [c for c, _, _ in _codes(tmp_path, flow)] == ["EMA-SPEC-005"]


def test_an_unknown_code_in_a_comment_is_reported_where_it_stands(tmp_path):
    codes = _codes(tmp_path, EMPTY_BAND.replace("@C@", "  # emaspec: ignore[EMA-SPEC-018, EMA-SPEC-999]"))
    assert codes == [("EMA-SPEC-015", 7, 33)]


def test_a_comment_cannot_hide_a_finding_that_stops_the_spec_loading(tmp_path):
    # the spec has no model: reported whatever the comment says, with a note (tests/test_unsuppressible.py)
    text = HEAD.replace("motion: linear}", "motion: linear, colour: red}  # emaspec: ignore[EMA-SPEC-005]")
    assert _codes(tmp_path, text) == [("EMA-SPEC-005", 2, 50)]


def test_a_prefix_in_the_file_level_ignore_is_no_unknown_code(tmp_path):
    text = EMPTY_BAND.replace("@C@", "") + "ignore: [EMA-SPEC]\n"
    assert _codes(tmp_path, text) == []


# ---- pre-commit: YAML files that are not specs -------------------------------------------------

WORKFLOW = "name: CI\non: [push]\njobs:\n  test:\n    runs-on: ubuntu-latest\n    steps: [{run: make}]\n"


def test_a_workflow_is_an_error_when_given_as_a_spec(tmp_path):
    assert _codes(tmp_path, WORKFLOW) == [("EMA-SPEC-013", 1, 1)]


def test_skip_non_specs_passes_a_workflow_with_an_info(tmp_path):
    options = CheckOptions(use_config=False, skip_non_specs=True, strict=True)
    spec = tmp_path / "ci.yml"
    spec.write_text(WORKFLOW)
    report = check_file(spec, options)
    assert [(f.code, f.level) for f in report.findings] == [("EMA-SPEC-022", "info")] and not report.failed
    # a spec, even broken or in flow style, is still checked
    assert _codes(tmp_path, "emaspec: 1\nactuator: [\n", options)[0][0] == "EMA-SPEC-001"
    assert _codes(tmp_path, '{"emaspec": 2}\n', options)[0][0] == "EMA-SPEC-013"
    # several documents (Kubernetes manifests) and lists (Ansible) are not specs either
    assert _codes(tmp_path, "a: 1\n---\nb: 2\n", options) == [("EMA-SPEC-022", 1, 1)]


def test_the_pre_commit_hook_does_not_block_a_workflow(cli, tmp_path):
    (hook,) = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text())
    assert hook["types"] == ["yaml"]
    program, command, *flags = shlex.split(hook["entry"])
    assert program == "emaspec"
    workflow = tmp_path / ".github" / "workflows" / "ci.yml"
    workflow.parent.mkdir(parents=True)
    workflow.write_text(WORKFLOW)
    spec = tmp_path / "bad.yaml"
    spec.write_text(HEAD + "dynamics: {damping: .nan}\n")
    # pre-commit appends the staged files to the entry
    assert cli(command, *flags, "--no-config", str(workflow)).code == 0
    assert cli(command, *flags, "--no-config", str(workflow), str(spec)).code == 1


# ---- lists of codes: matched through sets, bounded (issue 19, item 8) --------------------------


@pytest.mark.parametrize(
    "pattern",
    ["EMA", "EMA-", "EMA-SPEC", "EMA-SPEC-", "EMA-SPEC--", "EMA-SPEC-004", "EMA-SPEC-004-", "EMA-SP", "", "-", "NOPE"],
)
def test_codes_match_through_sets_as_one_by_one(pattern):
    # CodeSet and known_pattern answer as registry.matches does, code by code, for every rule
    from emaspec.checks import RULES
    from emaspec.checks.registry import CodeSet, known_pattern, matches

    assert known_pattern(pattern) == any(matches(code, (pattern,)) for code in RULES)
    codes = CodeSet.of([pattern], ["EMA-DYN-001"])
    assert {c for c in RULES if c in codes} == {c for c in RULES if matches(c, (pattern, "EMA-DYN-001"))}


def test_a_spec_ignore_list_is_bounded(tmp_path):
    # 1000 codes are obeyed; 30 000 (quadratic before: never finished) are refused with the figure,
    # and the spec does not load: its finding cannot be ignored
    codes = ["EMA-SPEC-018"] + ["EMA-DYN-001"] * 999
    assert _codes(tmp_path, EMPTY_BAND.replace("@C@", "") + f"ignore: [{', '.join(codes)}]\n") == []
    many = EMPTY_BAND.replace("@C@", "") + f"ignore: [{', '.join(['EMA-SPEC-018'] * 30_000)}]\n"
    spec = tmp_path / "s.yaml"
    spec.write_text(many)
    report = check_file(spec, OPTIONS)
    assert [(f.code, f.line) for f in report.findings] == [("EMA-SPEC-009", 8)] and report.failed
    assert "ignore holds 30000 items, at most 1000" in report.findings[0].message


def test_a_comment_of_too_many_codes_suppresses_nothing(tmp_path):
    codes = ", ".join(["EMA-SPEC-018"] * 1001)
    assert _codes(tmp_path, EMPTY_BAND.replace("@C@", f"  # emaspec: ignore[{codes}]")) == [
        ("EMA-SPEC-018", 7, 9),
        ("EMA-SPEC-015", 7, 33),
    ]
    spec = tmp_path / "s.yaml"
    assert "names 1001 codes, at most 1000: it suppresses nothing" in check_file(spec, OPTIONS).findings[1].message
    fine = ", ".join(["EMA-SPEC-018"] * 1000)
    assert _codes(tmp_path, EMPTY_BAND.replace("@C@", f"  # emaspec: ignore[{fine}]")) == []


def test_the_command_lines_lists_are_bounded(cli, tmp_path):
    spec = tmp_path / "s.yaml"
    spec.write_text(EMPTY_BAND.replace("@C@", ""))
    for option in ("--select", "--ignore"):
        run = cli("check", "--no-config", option, ",".join(["EMA-SPEC"] * 1001), str(spec))
        assert run.code == 2 and run.err.startswith(f"emaspec: {option}: 1001 codes, at most 1000 (there are ")
    # repeated options add up to one list
    run = cli("check", "--no-config", *["--ignore=EMA-SPEC"] * 1001, str(spec))
    assert run.code == 2 and "1001 codes, at most 1000" in run.err
    assert cli("check", "--no-config", "--ignore", ",".join(["EMA-SPEC"] * 1000), str(spec)).code == 0


# ---- --skip-non-specs decides on the parse, not on the bytes (issue 19, item 5) ----------------

NAN = "emaspec: 1\nactuator: {id: A, name: Aileron, motion: linear}\ndynamics: {damping: .nan}\n"
SKIP = CheckOptions(use_config=False, skip_non_specs=True)


@pytest.mark.parametrize(
    "data",
    [
        ("\ufeff" + NAN).encode(),  # a UTF-8 BOM, as Windows editors write
        NAN.replace("\n", "\r").encode(),  # CR-only line breaks
        NAN.replace("\n", "\x85").encode(),  # NEL
        NAN.replace("\n", "\u2028").encode(),  # LS
        NAN.replace("emaspec: 1", '"em\\x61spec": 1').encode(),  # an escape
        NAN.replace("emaspec: 1", '"em\\u0061spec": 1').encode(),
        NAN.replace("emaspec: 1", "? emaspec\n: 1").encode(),  # an explicit key
        NAN.replace("emaspec: 1", "!!str emaspec: 1").encode(),  # a tag
        NAN.replace("emaspec: 1", "<<: {emaspec: 1}").encode(),  # a merge key
        "".join(f"  {line}\n" for line in NAN.splitlines()).encode(),  # an indented document
        (b"actuator: {id: A, name: Aileron, motion: linear}\nemaspec: 1\ndynamics: {damping: .nan}\n"),
        b"{emaspec: 1, actuator: {id: A, name: Aileron, motion: linear},\n dynamics: {damping: .nan}}\n",
    ],
    ids=[
        "bom",
        "cr",
        "nel",
        "ls",
        "x-escape",
        "u-escape",
        "explicit-key",
        "tag",
        "merge",
        "indented",
        "second",
        "flow",
    ],
)
def test_a_broken_spec_is_no_non_spec_however_it_is_written(tmp_path, data):
    # what the plain check calls an error in a mapping with an emaspec key is an error here too
    spec = tmp_path / "s.yaml"
    spec.write_bytes(data)
    plain = check_file(spec, OPTIONS)
    skipping = check_file(spec, SKIP)
    assert [f.code for f in plain.findings] != ["EMA-SPEC-022"] and plain.failed
    assert skipping.findings == plain.findings and skipping.failed


@pytest.mark.parametrize(
    "text, code",
    [
        ("emaspec: 1\nactuator: [\n", "EMA-SPEC-001"),  # the key read before the syntax error
        ('"em\\x61spec": 1\nactuator: [\n', "EMA-SPEC-001"),
        ("x: &b {emaspec: 1}\n<<: *b\nactuator: [\n", "EMA-SPEC-001"),  # through an alias
        ("actuator: {id: A}\nactuator: {id: B}\nemaspec: 1\n", "EMA-SPEC-003"),  # refused before the key
        ("emaspec: 1\n---\nactuator: {}\n", "EMA-SPEC-001"),  # a spec with a second document
        ("kind: Pod\n---\nemaspec: 1\n", "EMA-SPEC-001"),
        ("emaspec: 1\nx: !!python/object/apply:os.system [id]\n", "EMA-SPEC-001"),
        ("run: emaspec check\njobs: [\n", "EMA-SPEC-001"),  # not YAML: cannot tell, so reported
    ],
)
def test_a_file_that_yaml_refuses_is_reported_where_it_could_be_a_spec(tmp_path, text, code):
    spec = tmp_path / "s.yaml"
    spec.write_text(text)
    report = check_file(spec, SKIP)
    assert report.findings[0].code == code and report.failed


@pytest.mark.parametrize(
    "data",
    [
        b"",  # empty
        b"# only a comment\n",
        b"kind: Pod\n---\nkind: Service\n",  # Kubernetes manifests
        b"- name: install\n  apt: {name: emaspec}\n",  # an Ansible list, the word in a value
        b"- emaspec: 1\n",  # a list is not a spec (the plain check: EMA-SPEC-002)
        b"name: CI\njobs:\n  t: {steps: [{run: 'emaspec check specs\\\\'}]}\n",  # the word and a backslash
        b"apiVersion: {{ .Values.x }}\nkind: [\n",  # a Helm template: not YAML, never names the key
        "name: caf\xe9\n".encode("latin-1"),  # not UTF-8, never names the key
        b"ref: !vault |\n  abc\nemaspec_version: 1\n",  # a longer key
    ],
)
def test_what_is_not_a_spec_is_still_passed_over(tmp_path, data):
    spec = tmp_path / "x.yaml"
    spec.write_bytes(data)
    report = check_file(spec, SKIP)
    assert [f.code for f in report.findings] == ["EMA-SPEC-022"] and not report.failed


def test_the_pre_commit_hook_blocks_a_spec_with_a_bom(cli, tmp_path):
    (hook,) = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text())
    _, command, *flags = shlex.split(hook["entry"])
    spec = tmp_path / "bad.yaml"
    spec.write_bytes(("\ufeff" + NAN).encode())
    run = cli(command, *flags, "--no-config", str(spec))
    assert run.code == 1 and "EMA-SPEC-008" in run.out
