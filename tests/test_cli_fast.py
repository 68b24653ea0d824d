"""`emaspec check` without typer (issue 12 item 4): the program's fast path says what typer's would.

The program (emaspec.__main__) parses the common check command lines itself
(emaspec.commands.check_argv) and hands every other one to typer; these tests hold the two
entries to the same options, the same outputs byte for byte and the same exit codes
(tests/test_cli.py holds the fast path to importing neither typer, click nor rich).
"""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

import pytest
import typer.main

from emaspec import commands
from emaspec.cli import app
from emaspec.output.formats import FORMATS
from tests.conftest import CASES, ROOT, SPECS

RULE_CASES = ROOT / "tests" / "rule_cases"


def _typer_check():
    return typer.main.get_command(app).commands["check"]


def test_the_fast_options_are_typers():
    # every option of the typer command (help aside: typer's to print), with its kind, and no other
    declared = {}
    for param in _typer_check().params:
        if param.param_type_name != "option":
            continue
        for name in (*param.opts, *param.secondary_opts):
            declared[name] = (param.name, not param.is_flag, param.multiple)
    assert declared == commands.CHECK_OPTIONS


def test_the_fast_formats_are_the_renderers():
    assert commands.CHECK_FORMATS == ("auto", *FORMATS)


@pytest.mark.parametrize(
    "argv",
    [
        ["check", "--help"],
        ["check", "-h"],
        ["check", "specs/", "-h"],
        ["--help"],
        [],
        ["--version"],
        ["-V"],
        ["drivers", "specs/tvc.yaml"],
        ["chec", "specs/"],
        ["check", "--bogus", "specs/"],
        ["check", "--form", "json", "specs/"],  # click suggests; never a prefix match
        ["check", "-fjson", "specs/"],
        ["check", "-x"],
        ["check", "--format"],
        ["check", "--format", "xml", "specs/"],
        ["check", "-f", "JSON", "specs/"],
        ["check", "--format="],
        ["check", "--strict=1", "specs/"],
        ["check", "-o", "--strict", "specs/"],  # a dash-led value: click would take it, we let it
        ["check", ""],
        ["check", "spe\udcffcs/"],  # an undecodable argument (surrogate escape)
    ],
)
def test_what_the_fast_path_passes_on(argv):
    assert commands.check_argv(argv) is None


def test_what_the_fast_path_reads():
    assert commands.check_argv(["check"]) == {"paths": [], "select": None, "ignore": None}
    args = commands.check_argv(
        ["check", "a.yaml", "--select=EMA-SPC", "-f", "json", "--select", "EMA-ARC", "--", "--odd.yaml", "-"]
    )
    assert args == {
        "paths": ["a.yaml", "--odd.yaml", "-"],
        "select": ["EMA-SPC", "EMA-ARC"],
        "ignore": None,
        "fmt": "json",
    }
    last = commands.check_argv(["check", "-f", "json", "--format", "sarif", "--output=r.sarif", "--strict", "x"])
    assert last["fmt"] == "sarif" and str(last["output"]) == "r.sarif" and last["strict"] is True


def _fast(argv, capsys, monkeypatch, stdin: bytes = b""):
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(stdin)))
    args = commands.check_argv(argv)
    assert args is not None, argv
    code = commands.run_check(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


SPEC = str(SPECS / "aileron.yaml")
SAME = [
    ["check", str(SPECS)],
    ["check", "--no-config", str(CASES)],
    ["check", "--strict", "--format", "json", str(RULE_CASES)],
    *(["check", "--no-config", "-f", fmt, str(CASES)] for fmt in (*FORMATS, "auto")),
    ["check", str(SPECS), "--select", "EMA-SPEC,EMA-ARC", "--ignore=EMA-ARC-003"],
    ["check", "--select", "EMA-NOPE", str(SPECS)],  # exit 2 from the library, the same words
    ["check", "no/such/spec.yaml"],
    ["check", "-", str(SPECS)],
    ["check"],
    ["check", "--config", "pyproject.toml", "--no-config", str(SPECS)],
    ["check", "--skip-non-specs", "--", str(CASES)],
    ["check", f"{SPECS}//aileron.yaml", "--output", SPEC],  # the guard: the report would replace the spec
]


@pytest.mark.parametrize("argv", SAME, ids=lambda a: " ".join(a[1:])[-60:])
def test_both_entries_say_the_same(argv, cli, capsys, monkeypatch):
    monkeypatch.setenv("GITHUB_ACTIONS", "")
    fast = _fast(argv, capsys, monkeypatch)
    slow = cli(*argv)
    assert fast == (slow.code, slow.out, slow.err)


@pytest.mark.parametrize("argv", [["check", "-"], ["check", "--stdin-filename", "specs/tvc.yaml", "-f", "json"]])
def test_both_entries_read_standard_input_alike(argv, cli, capsys, monkeypatch):
    monkeypatch.setenv("GITHUB_ACTIONS", "")
    data = (SPECS / "tvc.yaml").read_bytes()
    fast = _fast(argv, capsys, monkeypatch, data)
    slow = cli(*argv, input=data)
    assert fast == (slow.code, slow.out, slow.err)


def test_both_entries_write_the_same_file(cli, capsys, monkeypatch, tmp_path):
    monkeypatch.setenv("GITHUB_ACTIONS", "true")  # auto is github
    fast_file, slow_file = tmp_path / "fast" / "report.txt", tmp_path / "slow" / "report.txt"
    fast = _fast(["check", "-o", str(fast_file), str(SPECS)], capsys, monkeypatch)
    slow = cli("check", "-o", str(slow_file), str(SPECS), env={"GITHUB_ACTIONS": "true"})
    assert fast == (slow.code, slow.out, slow.err) == (0, "", "")
    assert fast_file.read_bytes() == slow_file.read_bytes()
    assert fast_file.read_text().startswith("::notice ")


def test_an_unexpected_exception_is_one_line(capsys, monkeypatch):
    def boom(*args, **kwargs):
        raise RuntimeError("two\nlines")

    monkeypatch.setattr(commands, "check", boom)
    assert commands.run_check({"paths": ["x"]}) == 2
    assert capsys.readouterr().err == "emaspec: internal error: RuntimeError: two lines (please report it)\n"


@pytest.mark.parametrize(("spec", "quick"), [(SPECS, True), (CASES, False)])
def test_no_quick_exit_past_an_atexit_callback(spec, quick):
    # the program ends a fast check by os._exit once its output is flushed (emaspec.interrupt
    # .exit_quickly) only where the interpreter's teardown would do nothing: the spec cases reach
    # pint for units outside the table, which brings logging and its atexit callback
    code = (
        "import os, sys; sys.argv = ['emaspec', 'check', '-f', 'json', sys.argv[1]]\n"
        "def quick(code):\n    print('quick exit')\n    raise SystemExit(code)\n"
        "os._exit = quick\n"
        "from emaspec.__main__ import main\n"
        "main()\n"
    )
    proc = subprocess.run([sys.executable, "-c", code, str(spec)], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode in (0, 1), proc.stderr
    assert proc.stdout.endswith("}\nquick exit\n" if quick else "}\n")


@pytest.mark.parametrize("unbuffered", ["1", ""])
def test_a_reader_that_left_ends_both_entries_alike(unbuffered):
    # stdout closed before the report is written: a write (unbuffered) or the exit's flush fails;
    # the fast path (-f text) and typer's (-ftext, which it passes on) end with the same code and words
    env = {**os.environ, "GITHUB_ACTIONS": "", "PYTHONUNBUFFERED": unbuffered}
    ends = []
    for fmt in (["-f", "text"], ["-ftext"]):
        proc = subprocess.Popen(
            [sys.executable, "-m", "emaspec", "check", *fmt, str(SPECS), str(CASES / "wrong-dimension.yaml")],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            cwd=ROOT,
            env=env,
        )
        proc.stdout.close()
        err = proc.stderr.read()
        proc.stderr.close()
        ends.append((proc.wait(), err))
    assert ends[0] == ends[1]


@pytest.mark.parametrize(("args", "code"), [([str(SPECS)], 0), ([str(CASES / "wrong-dimension.yaml")], 1), (["x/"], 2)])
def test_the_program_exits_with_the_checks_code(args, code):
    proc = subprocess.run([sys.executable, "-m", "emaspec", "check", *args], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == code, proc.stderr
    assert proc.stdout.endswith("\n") if code < 2 else proc.stderr == "emaspec: x: no such file or directory\n"


def test_the_fast_check_leaves_little_cyclic_garbage():
    # the program runs a fast check with the cyclic garbage collector off (emaspec.__main__): right
    # while a check leaves next to nothing for it; measured about 1 kB a spec over these 92 specs,
    # most of them with errors (their exceptions' tracebacks); 4 kB a spec would still be 40 MB
    # for 10 000 specs
    code = (
        "import contextlib, gc, io, sys\n"
        "from emaspec import commands\n"
        "argv = ['check', *sys.argv[1:]]\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    commands.run_check(commands.check_argv(argv))\n"  # the imports' own garbage first
        "gc.collect(); gc.disable(); gc.set_debug(gc.DEBUG_SAVEALL)\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    commands.run_check(commands.check_argv(argv))\n"
        "gc.collect()\n"
        "print(sum(sys.getsizeof(o) for o in gc.garbage))"
    )
    folders = [str(SPECS), str(CASES), str(RULE_CASES), str(ROOT / "tests" / "spec_warnings")]
    proc = subprocess.run([sys.executable, "-c", code, *folders], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    files = sum(1 for folder in folders for _ in Path(folder).rglob("*.y*ml"))
    assert int(proc.stdout) < 4096 * files
