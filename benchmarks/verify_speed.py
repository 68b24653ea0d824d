"""Benchmark: the time-domain verification (issue 10 item 3: the (V, A) pass region).

Not a test: run by hand from the repository root, inside the venv:
`python benchmarks/verify_speed.py [--runs N] [--baseline SRC]`. Times, as fresh
processes, `emaspec drivers specs/tvc.yaml` (check, drivers, the pass region of the
saturated model and its least pair) and `emaspec check --deep specs/` (every shipped spec
with the time-domain verification and the profile checks), after one untimed warm-up run
each (numba's on-disk cache), and prints the median, min and every run; then the CPU time
of the verification alone (verify_dynamics, in process) on each shipped spec.

``--baseline SRC``: a source tree of another emaspec (e.g. ``git archive main | tar -x -C
SRC``), run as ``python -m emaspec`` with PYTHONPATH=SRC on the same specs, interleaved
run by run with this one so that both see the same machine load (2 shared cores).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COMMANDS = (
    ("drivers specs/tvc.yaml", ["drivers", "--no-config", "specs/tvc.yaml"]),
    ("check --deep specs/", ["check", "--no-config", "--deep", "specs/"]),
)


def _time(command: list[str], env: dict) -> float:
    start = time.perf_counter()
    proc = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, env=env)
    elapsed = time.perf_counter() - start
    if proc.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(command)} exited {proc.returncode}:\n{proc.stdout}{proc.stderr}")
    return elapsed


def _line(name: str, times: list[float]) -> str:
    return (
        f"{name:<40} median {statistics.median(times):.2f} s, min {min(times):.2f} s "
        f"(runs {', '.join(f'{t:.2f}' for t in times)})"
    )


# In process, the CPU time of emaspec.analyses.verification.verify_dynamics alone (after one
# warm-up call: numba's cache, the imports): steadier than wall time on a shared machine.
CPU = """
import sys, time
import emaspec
from emaspec.analyses.dynamics import analyse_dynamics
from emaspec.analyses.verification import verify_dynamics
for name in sys.argv[1:]:
    spec = emaspec.load_spec(name).spec
    result = analyse_dynamics(spec)
    verify_dynamics(spec, result)
    start = time.process_time()
    for _ in range(3):
        verify_dynamics(spec, result)
    print(name, (time.process_time() - start) / 3)
"""


def _cpu(env: dict) -> dict[str, float]:
    specs = ["specs/tvc.yaml", "specs/aileron.yaml"]
    proc = subprocess.run(
        [sys.executable, "-c", CPU, *specs], cwd=ROOT, capture_output=True, text=True, env=env, check=True
    )
    return {line.split()[0]: float(line.split()[1]) for line in proc.stdout.splitlines()}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--baseline", type=Path, help="source tree of the emaspec to compare with")
    args = parser.parse_args()
    here = {**os.environ, "PYTHONPATH": str(ROOT)}
    variants = [("this", here)]
    if args.baseline is not None:
        variants.append(("baseline", {**os.environ, "PYTHONPATH": str(args.baseline.resolve())}))
    for name, cmd in COMMANDS:
        times: dict[str, list[float]] = {v: [] for v, _ in variants}
        for _label, env in variants:
            _time([sys.executable, "-m", "emaspec", *cmd], env)  # warm-up: numba's cache, the OS file cache
        for run in range(args.runs):
            order = variants if run % 2 == 0 else variants[::-1]
            for label, env in order:
                times[label].append(_time([sys.executable, "-m", "emaspec", *cmd], env))
        for label, _ in variants:
            print(_line(f"emaspec {name} ({label})", times[label]))
    for label, env in variants:
        for spec, seconds in _cpu(env).items():
            print(f"verify_dynamics {spec:<18} ({label}) {seconds:.3f} s CPU in process, mean of 3")
    return 0


if __name__ == "__main__":
    sys.exit(main())
