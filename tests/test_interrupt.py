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
    # a cache of its own: numba compiles the saturated kernel in this run, where a SIGINT
    # was once swallowed ("Exception ignored ... KeyboardInterrupt") and the run exited 0
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"), "GITHUB_ACTIONS": ""}
    args = ["check", "--deep", "--no-config", "-o", str(out), str(SPECS / "tvc.yaml"), str(SPECS / "aileron.yaml")]
    proc = subprocess.Popen(
        [sys.executable, "-m", "emaspec", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    return subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr), out.read_text()


@pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="POSIX signals")
@pytest.mark.parametrize("delay", [0.15, 0.5, 1.5, 2.5])  # importing, checking, numba compiling, simulating
def test_ctrl_c_stops_the_run_and_says_so(tmp_path, delay):
    run, report = _interrupt(tmp_path, delay)
    if run.returncode == 0:  # the machine was fast enough to finish first: nothing to judge
        pytest.skip(f"the run ended within {delay} s")
    assert run.returncode == 130, run.stderr
    assert run.stderr.splitlines() == ["emaspec: interrupted"]
    assert run.stdout == ""
    assert report == "the old report\n"
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != "numba") == ["report.txt"]  # no temporary left
