"""Ctrl-C: a real process, a real SIGINT. The run stops, says so in one line, exits 130, writes nothing."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from tests.conftest import SPECS


def _interrupt(tmp_path, delay: float) -> tuple[subprocess.CompletedProcess, str]:
    out = tmp_path / "report.txt"
    out.write_text("the old report\n")
    env = {**os.environ, "GITHUB_ACTIONS": ""}
    args = ["check", "--deep", "--no-config", "-o", str(out), str(SPECS / "tvc.yaml"), str(SPECS / "aileron.yaml")]
    proc = subprocess.Popen(
        [sys.executable, "-m", "emaspec", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    return subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr), out.read_text()


@pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="POSIX signals")
@pytest.mark.parametrize("delay", [0.15, 0.4, 0.7, 1.0])  # importing, checking, simulating (1.3 s in all)
def test_ctrl_c_stops_the_run_and_says_so(tmp_path, delay):
    run, report = _interrupt(tmp_path, delay)
    if run.returncode == 0:  # the machine was fast enough to finish first: nothing to judge
        pytest.skip(f"the run ended within {delay} s")
    assert run.returncode == 130, run.stderr
    assert run.stderr.splitlines() == ["emaspec: interrupted"]
    assert run.stdout == ""
    assert report == "the old report\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.txt"]  # no temporary left
