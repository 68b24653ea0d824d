"""Issue 19: a spec is read with a limit, from a file or from standard input (items 9 and the
closed standard input); a refusal is one line, exit 2, and reads no further than the limit."""

from __future__ import annotations

import io
import re
import subprocess
import sys

import pytest

from emaspec.errors import UsageError
from emaspec.spec.load import MAX_SPEC_BYTES, read_spec_bytes, read_spec_stream
from tests.conftest import ROOT, SPECS

LIMIT_WORDS = f"more than {MAX_SPEC_BYTES} bytes (1 MiB), the most a spec may hold"


class _Endless(io.RawIOBase):
    """/dev/zero as a stream that counts what it handed over: the reader must stop at the limit."""

    def __init__(self) -> None:
        self.given = 0

    def readable(self) -> bool:
        return True

    def readinto(self, buffer) -> int:
        n = min(len(buffer), 65536)  # a pipe hands over at most a block at a time
        buffer[:n] = b"\0" * n
        self.given += n
        return n


def test_an_endless_stream_is_read_to_the_limit_and_one_more_byte():
    raw = _Endless()
    with pytest.raises(UsageError, match=r"<stdin>: more than 1048576 bytes \(1 MiB\)"):
        read_spec_stream(io.BufferedReader(raw, 4096), "<stdin>")
    assert raw.given <= MAX_SPEC_BYTES + 65536  # never the whole input first


def test_the_limit_is_inclusive():
    exactly = b"#" * MAX_SPEC_BYTES
    assert read_spec_stream(io.BytesIO(exactly), "x") == exactly
    with pytest.raises(UsageError, match=re.escape(LIMIT_WORDS)):
        read_spec_stream(io.BytesIO(exactly + b"\n"), "x")


def test_a_spec_file_over_the_limit_is_refused_with_the_figure(cli, tmp_path):
    big = tmp_path / "big.yaml"
    big.write_bytes(b"emaspec: 1\n" + b"# padding\n" * (MAX_SPEC_BYTES // 10))
    with pytest.raises(UsageError, match=re.escape(f"big.yaml: {LIMIT_WORDS}")):
        read_spec_bytes(big)
    run = cli("check", "--no-config", str(big))
    assert run.code == 2 and run.out == ""
    assert run.err == f"emaspec: {big}: {LIMIT_WORDS}; not read further\n"


def test_standard_input_over_the_limit_is_refused(cli):
    run = cli("check", "--no-config", "-", input=b"emaspec: 1\n" + b" " * MAX_SPEC_BYTES)
    assert run.code == 2 and run.out == ""
    assert run.err == f"emaspec: <stdin> (standard input): {LIMIT_WORDS}; not read further\n"
    named = cli("check", "--no-config", "--stdin-filename", "specs/x.yaml", input=b"\0" * (MAX_SPEC_BYTES + 1))
    assert named.code == 2 and named.err.startswith("emaspec: specs/x.yaml (standard input): more than")


def _program(shell: str) -> subprocess.CompletedProcess:
    # the real program, standard input as the shell gives it; the timeout only keeps a regression
    # (an unbounded read) from hanging the suite, it measures nothing
    return subprocess.run(
        ["sh", "-c", f'exec "{sys.executable}" -m emaspec check --no-config {shell}'],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )


@pytest.mark.parametrize("command", ["- < /dev/zero", "--stdin-filename s.yaml < /dev/zero", "-f json - < /dev/zero"])
def test_dev_zero_on_standard_input_ends_at_the_limit(command):
    proc = _program(command)
    assert proc.returncode == 2 and proc.stdout == ""
    assert "(standard input): more than 1048576 bytes (1 MiB)" in proc.stderr
    assert "Traceback" not in proc.stderr and len(proc.stderr.splitlines()) == 1


@pytest.mark.parametrize("command", ["- <&-", "--stdin-filename s.yaml <&-", "-f sarif - <&-"])
def test_closed_standard_input_is_said_in_one_line(command):
    proc = _program(command)
    assert proc.returncode == 2 and proc.stdout == ""
    assert "(standard input): standard input is closed: there is no spec to read" in proc.stderr
    assert "Traceback" not in proc.stderr and len(proc.stderr.splitlines()) == 1


def test_closed_standard_input_in_process(capsys, monkeypatch):
    # what both entries (the fast parser and typer) call: sys.stdin is None when fd 0 is closed
    from emaspec import commands

    monkeypatch.setattr(sys, "stdin", None)
    assert commands.check(["-"], "text", no_config=True) == 2
    assert capsys.readouterr().err == (
        "emaspec: <stdin> (standard input): standard input is closed: there is no spec to read"
        " (give a file, or pipe one in)\n"
    )


def test_a_spec_within_the_limit_still_reads_from_standard_input(cli):
    run = cli("check", "--no-config", "-", input=(SPECS / "tvc.yaml").read_bytes())
    assert run.code == 0 and run.out.endswith("0 errors, 0 warnings, 0 infos in 1 file\n")
