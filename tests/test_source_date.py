"""SOURCE_DATE_EPOCH: a value numpy cannot read is refused before numpy reads it (issue 19).

numpy reads the variable when numpy.f2py is imported (numpy/f2py/rules.py: ``int(...)`` then
``time.gmtime``), and scipy imports that at its own import: an empty, non-integer or
23-digit value was an internal error of `check --deep`, `drivers`, `reduce` and `render`.
The program refuses it at its entry (emaspec.__main__, through emaspec.sourcedate), exit 2,
one line; the library's document date raises the same UsageError, never today's date instead.
Through subprocesses: the entry is what is tested, before any import of numpy.
"""

from __future__ import annotations

import datetime
import os
import subprocess
import sys

import pytest

from emaspec.errors import UsageError
from emaspec.sourcedate import LATEST, source_date
from tests.conftest import SPECS

BAD = ["", "abc", "1.5", "-1", " 1765000000", "1765000000\n", "1e9", "+1", "99999999999999999999999", str(LATEST + 1)]


def _run(args: list[str], epoch: str, cwd) -> subprocess.CompletedProcess:
    env = {**os.environ, "SOURCE_DATE_EPOCH": epoch}
    return subprocess.run(
        [sys.executable, "-m", "emaspec", *args], capture_output=True, text=True, env=env, cwd=cwd, timeout=300
    )


def test_numpy_itself_crashes_on_such_a_value():
    # the premise: what the entry's check is for (numpy 2.x, numpy/f2py/rules.py at import)
    env = {**os.environ, "SOURCE_DATE_EPOCH": "abc"}
    done = subprocess.run([sys.executable, "-c", "import numpy.f2py"], capture_output=True, text=True, env=env)
    assert done.returncode != 0 and "ValueError" in done.stderr


@pytest.mark.parametrize("epoch", BAD, ids=repr)
@pytest.mark.parametrize("command", ["check-deep", "drivers", "reduce", "render"])
def test_each_command_refuses_a_bad_value_in_one_line_and_writes_nothing(tmp_path, command, epoch):
    out = tmp_path / "out"
    out.mkdir()
    spec = str(SPECS / ("aileron.yaml" if command == "reduce" else "tvc.yaml"))
    args = {
        "check-deep": ["check", "--deep", spec],
        "drivers": ["drivers", spec],
        "reduce": ["reduce", spec, "-o", str(out / "r.yaml")],
        "render": ["render", spec, "-o", str(out)],
    }[command]
    run = _run(args, epoch, tmp_path)
    assert run.returncode == 2, run.stderr
    assert "Traceback" not in run.stderr and "internal error" not in run.stderr
    lines = run.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("emaspec: SOURCE_DATE_EPOCH="), run.stderr
    assert "seconds since 1970-01-01 UTC" in lines[0]
    assert run.stdout == ""
    assert list(out.iterdir()) == []


def test_a_good_value_runs():
    run = _run(["check", str(SPECS / "tvc.yaml")], "1765000000", SPECS)
    assert run.returncode == 0, run.stderr


@pytest.mark.parametrize("epoch", BAD, ids=repr)
def test_the_library_refuses_it_too_never_today_instead(epoch):
    with pytest.raises(UsageError, match="SOURCE_DATE_EPOCH"):
        source_date({"SOURCE_DATE_EPOCH": epoch})


def test_the_document_date_raises_the_same_error(monkeypatch):
    from emaspec.checks.loading import load_spec_text
    from emaspec.report.build import document_date

    bare = load_spec_text("emaspec: 1\nactuator: {id: A, name: B, motion: linear}\n").spec
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "99999999999999999999999")  # was today's date, silently
    with pytest.raises(UsageError, match="SOURCE_DATE_EPOCH"):
        document_date(bare)


@pytest.mark.parametrize(
    "epoch, day",
    [("0", datetime.date(1970, 1, 1)), ("1765000000", datetime.date(2025, 12, 6)), (str(LATEST), datetime.date.max)],
)
def test_the_dates_it_takes(epoch, day):
    assert source_date({"SOURCE_DATE_EPOCH": epoch}) == day
    assert source_date({}) is None
