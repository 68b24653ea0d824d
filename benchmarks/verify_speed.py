"""Benchmark: the time-domain verification (issue 10 item 3: the (V, A) pass region; issue 12).

Not a test: run by hand from the repository root, inside the venv:
`python benchmarks/verify_speed.py [--runs N] [--baseline SRC] [--in-process-only]`. Times,
as fresh processes, `emaspec drivers specs/tvc.yaml` (check, drivers, the pass region of
the saturated model and its least pair) and `emaspec check --deep specs/` (every shipped
spec with the time-domain verification and the profile checks), after one untimed warm-up
run each (the bytecode, the file cache), and prints the median, min and every run; then the CPU
time of the verification alone (verify_dynamics, in process) on each shipped spec; then
(issue 12) the wall time in process of verify_dynamics and of mission_filter_limits (what
`emaspec reduce` runs for the dynamic filter) on each shipped spec: ``--runs`` rounds, each
a fresh process per variant in alternating order, timing each call 3 times after a warm-up
call, and the median over every timed call. Variants: this tree as it is, this tree with
the pass region on two threads (verification.WORKERS = 2), and the baseline.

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
# -P: the working directory (ROOT, for the specs' relative paths) is not put first on
# sys.path, so PYTHONPATH decides which emaspec runs (without it a --baseline run imports
# this tree's emaspec from the working directory, not the baseline's)
PYTHON = (sys.executable, "-P")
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
# warm-up call: the bytecode, the imports): steadier than wall time on a shared machine.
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
    proc = subprocess.run([*PYTHON, "-c", CPU, *specs], cwd=ROOT, capture_output=True, text=True, env=env, check=True)
    return {line.split()[0]: float(line.split()[1]) for line in proc.stdout.splitlines()}


# In process, wall time of verify_dynamics and mission_filter_limits; argv: workers (0: the
# tree's default), then the specs. Prints "<spec> <function> <seconds>" per timed call.
WALL = """
import sys, time
import emaspec
from emaspec.analyses import verification
from emaspec.analyses.dynamics import analyse_dynamics
print("# emaspec from", emaspec.__file__)
workers = int(sys.argv[1])
if workers and hasattr(verification, "WORKERS"):
    verification.WORKERS = workers
for name in sys.argv[2:]:
    spec = emaspec.load_spec(name).spec
    result = analyse_dynamics(spec)
    for function in ("verify_dynamics", "mission_filter_limits"):
        call = getattr(verification, function)
        call(spec, result)
        for _ in range(3):
            start = time.perf_counter()
            call(spec, result)
            print(name, function, time.perf_counter() - start)
"""


def _wall(variants: list[tuple[str, dict, int]], rounds: int) -> None:
    specs = ["specs/tvc.yaml", "specs/aileron.yaml"]
    times: dict[tuple[str, str, str], list[float]] = {}
    sources: set[str] = set()
    for run in range(rounds):
        for label, env, workers in variants if run % 2 == 0 else variants[::-1]:
            proc = subprocess.run(
                [*PYTHON, "-c", WALL, str(workers), *specs],
                cwd=ROOT,
                capture_output=True,
                text=True,
                env=env,
                check=True,
            )
            for line in proc.stdout.splitlines():
                if line.startswith("#"):
                    sources.add(f"{label}: {line[2:]}")
                    continue
                spec, function, seconds = line.split()
                times.setdefault((function, spec, label), []).append(float(seconds))
    print("\n".join(sorted(sources)))
    for (function, spec, label), values in sorted(times.items()):
        print(
            f"{function:<22} {spec:<18} ({label:<11}) median {statistics.median(values):.3f} s,"
            f" min {min(values):.3f} s, {len(values)} calls"
        )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--baseline", type=Path, help="source tree of the emaspec to compare with")
    parser.add_argument("--in-process-only", action="store_true", help="only the in-process wall times")
    args = parser.parse_args()
    here = {**os.environ, "PYTHONPATH": str(ROOT)}
    variants = [("this", here)]
    if args.baseline is not None:
        variants.append(("baseline", {**os.environ, "PYTHONPATH": str(args.baseline.resolve())}))
    wall = [("this", here, 0), ("this, 2 thr", here, 2)] + [(label, env, 0) for label, env in variants[1:]]
    if args.in_process_only:
        _wall(wall, args.runs)
        return 0
    for name, cmd in COMMANDS:
        times: dict[str, list[float]] = {v: [] for v, _ in variants}
        for _label, env in variants:
            _time([*PYTHON, "-m", "emaspec", *cmd], env)  # warm-up: the bytecode, the OS file cache
        for run in range(args.runs):
            order = variants if run % 2 == 0 else variants[::-1]
            for label, env in order:
                times[label].append(_time([*PYTHON, "-m", "emaspec", *cmd], env))
        for label, _ in variants:
            print(_line(f"emaspec {name} ({label})", times[label]))
    for label, env in variants:
        for spec, seconds in _cpu(env).items():
            print(f"verify_dynamics {spec:<18} ({label}) {seconds:.3f} s CPU in process, mean of 3")
    _wall(wall, args.runs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
