"""Writing outputs (issue 13 items 6 and 9): whole or not at all, never replacing what is not a file, never an input.

Only safe targets: a FIFO and symlinks made under tmp_path, and /dev/stdout through a child
process whose standard output is a pipe this test reads. No test aims at /dev/null: the old
writer replaced the node it was given by a regular file (as root, the machine's own).
"""

from __future__ import annotations

import os
import shutil
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from emaspec.errors import UsageError
from emaspec.fileio import refuse_overwriting, write_atomic
from tests.conftest import SPECS


def test_a_fifo_is_written_through_and_stays_a_fifo(tmp_path):
    fifo = tmp_path / "report.fifo"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
    reader.start()
    write_atomic(fifo, "0 errors\n")
    reader.join(timeout=30)
    assert got == [b"0 errors\n"]
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.fifo"]  # no temporary file left


def test_dev_stdout_is_written_through(tmp_path):
    # /dev/stdout of the child is the pipe this test reads: the writer must not rename a file over it
    code = "from emaspec.fileio import write_atomic; write_atomic('/dev/stdout', 'through the pipe\\n')"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=120, check=True, cwd=tmp_path)
    assert done.stdout == b"through the pipe\n"
    assert os.path.islink("/dev/stdout") or stat.S_ISCHR(os.stat("/dev/stdout").st_mode)


def test_a_symlink_keeps_pointing_at_its_file(tmp_path):
    (tmp_path / "reports").mkdir()
    target = tmp_path / "reports" / "latest.txt"
    target.write_text("old\n")
    link = tmp_path / "report.txt"
    link.symlink_to(target)
    write_atomic(link, "new\n")
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text() == "new\n"
    dangling = tmp_path / "next.txt"
    dangling.symlink_to(tmp_path / "reports" / "next.txt")
    write_atomic(dangling, "first\n")
    assert dangling.is_symlink() and (tmp_path / "reports" / "next.txt").read_text() == "first\n"


def test_missing_parent_folders_are_created(tmp_path):
    write_atomic(tmp_path / "a" / "b" / "report.sarif", "{}")
    assert (tmp_path / "a" / "b" / "report.sarif").read_text() == "{}"


@pytest.mark.parametrize("where, says", [("folder", "is a folder"), ("proc", "cannot write")])
def test_what_cannot_take_a_file_is_a_clean_usage_error(tmp_path, where, says):
    if where == "proc" and not Path("/proc/self").is_dir():
        pytest.skip("no /proc here")
    target = tmp_path if where == "folder" else Path("/proc/emaspec-test.json")  # mkstemp there: ENOENT
    with pytest.raises(UsageError, match=says):
        write_atomic(target, "x")


def test_an_output_that_is_an_input_is_refused(tmp_path):
    spec = tmp_path / "t.yaml"
    spec.write_text("emaspec: 1\n")
    (tmp_path / "sub").mkdir()
    (tmp_path / "alias.yaml").symlink_to(spec)
    os.link(spec, tmp_path / "hard.yaml")
    for out in (spec, tmp_path / "sub" / ".." / "t.yaml", tmp_path / "alias.yaml", tmp_path / "hard.yaml"):
        with pytest.raises(UsageError, match="is an input of this run"):
            refuse_overwriting([out], [spec])
    refuse_overwriting([tmp_path / "report.txt"], [spec])


@pytest.fixture
def copied(tmp_path):
    shutil.copytree(SPECS, tmp_path / "specs")
    return tmp_path / "specs"


def test_no_command_writes_over_its_inputs(cli, copied):
    spec, profile = copied / "aileron.yaml", copied / "profiles" / "aileron-flight.csv.gz"
    before = spec.read_bytes(), profile.read_bytes()
    runs = [
        ("check", str(spec), "-o", str(spec)),
        ("check", str(copied), "-o", str(copied / "tvc.yaml")),
        ("drivers", str(spec), "--no-verify", "-o", str(spec)),
        ("reduce", str(spec), "-o", str(profile)),
        ("compare", str(spec), str(copied / "tvc.yaml"), "--no-reduce", "-o", str(copied / "tvc.yaml")),
        ("synth", str(spec), "-o", str(spec)),
    ]
    for args in runs:
        run = cli(*args)
        assert run.code == 2 and "is an input of this run" in run.err, (args, run.err)
    assert (spec.read_bytes(), profile.read_bytes()) == before


def test_render_does_not_write_over_its_reduced_document(cli, copied, tmp_path):
    reduced = tmp_path / "aileron.json"
    assert cli("reduce", str(copied / "aileron.yaml"), "-o", str(reduced)).code == 0
    before = reduced.read_bytes()
    run = cli("render", str(copied / "aileron.yaml"), "--reduced", str(reduced), "-o", str(reduced))
    assert run.code == 2 and "is an input of this run" in run.err
    assert reduced.read_bytes() == before


@pytest.mark.parametrize("name", ["r" * 249 + ".sarif", "é" * 124 + ".sarif", "x" * 255])
def test_an_output_name_that_fits_is_written_though_its_temporary_name_is_longer(tmp_path, name):
    # issue 19: mkstemp's ".<name>.XXXXXXXX.tmp" is 14 bytes longer than the output's name
    from emaspec.fileio import short_name, write_atomic_bytes

    assert len(os.fsencode(name)) <= 255
    write_atomic_bytes(tmp_path / name, b"first")
    write_atomic_bytes(tmp_path / name, b"second")
    assert [p.name for p in tmp_path.iterdir()] == [name] and (tmp_path / name).read_bytes() == b"second"
    assert len(os.fsencode(short_name(name, 14))) + 14 <= 255
    assert short_name("short.sarif", 14) == "short.sarif"
