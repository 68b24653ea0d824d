"""Benchmark: the document (issue 12 item 5): a spec's PDF and the README's main job.

Not a test: run by hand from the repository root, inside the venv:
`python benchmarks/render_speed.py [--runs N] [--baseline SRC] [--cold] [--phases]`.

Times as fresh processes (`python -P -m emaspec`, PYTHONPATH this tree or the baseline's):

- `main job`: `emaspec check specs/` then `emaspec render specs/ -o DIR -f pdf,markdown`, the
  first Quick start command after the install (target 3 s);
- `aileron.pdf`, `tvc.pdf`: `emaspec render specs/X.yaml -o DIR/X.pdf` (target 2 s a spec).

Each case runs once untimed (the bytecode, the OS file cache), then ``--runs``
times, interleaved with the same case of ``--baseline SRC`` (another source tree, e.g.
``git archive main emaspec templates | tar -x -C SRC``), the order alternating run by run
so both see the same load. Prints the median, min and every run, and the ratio of the
medians. The machine is 2 cores shared with other sessions: quote medians and ratios.

``--cold``: every run with an empty bytecode cache (PYTHONPYCACHEPREFIX), i.e. the first
run after an editable install (the kernels are compiled at install: emaspec.native).
``--phases``: the CPU time of each stage of a render in process (imports, check and drivers,
verification, reduction, figures, Markdown, Typst), each spec after a warm-up, figures drawn
here, one after the other.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGETS = {"main job": 3.0, "aileron.pdf": 2.0, "tvc.pdf": 2.0}


def _commands(case: str, out: Path, python: str) -> list[list[str]]:
    # -P: the working directory (ROOT, for the specs' relative paths) is not put first on
    # sys.path, so PYTHONPATH decides which emaspec runs (without it a --baseline run
    # imported this tree from the working directory: before 2026-12-16 the baseline
    # column compared this tree with itself)
    emaspec = [python, "-P", "-m", "emaspec"]
    if case == "main job":
        return [
            [*emaspec, "check", "specs/"],
            [*emaspec, "render", "specs/", "-o", str(out), "-f", "pdf,markdown"],
        ]
    return [[*emaspec, "render", f"specs/{case.removesuffix('.pdf')}.yaml", "-o", str(out / case)]]


def _time(case: str, env: dict, cold: bool, python: str) -> float:
    with tempfile.TemporaryDirectory(prefix="emaspec-bench-") as tmp:
        env = {**env, "PYTHONPYCACHEPREFIX": str(Path(tmp) / "pycache")} if cold else env
        start = time.perf_counter()
        for command in _commands(case, Path(tmp) / "out", python):
            proc = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, env=env)
            if proc.returncode != 0:
                raise SystemExit(f"{' '.join(command)} exited {proc.returncode}:\n{proc.stdout}{proc.stderr}")
        return time.perf_counter() - start


PHASES = """
import sys, time
from pathlib import Path
clock = time.process_time
t0 = clock()
from emaspec.analyses.verification import filter_limits
from emaspec.fileio import sha256_of
from emaspec.reduction import reduce_spec
from emaspec.report import render as r
from emaspec.report.build import build_document
from emaspec.runner import CheckOptions, compute_drivers
print(f"imports (no matplotlib) {clock() - t0:.3f}")
for name in sys.argv[1:]:
    path = Path(name)
    for run in range(2):  # the first warms the bytecode and the file cache up
        times = {}
        t = clock(); d = compute_drivers(path, CheckOptions(), verify=False); times["check + drivers"] = clock() - t
        ctx = d.check.context
        t = clock(); v = ctx.verification(); times["verification"] = clock() - t
        d = type(d)(d.check, d.dynamics, v, d.kinematics, d.architecture)
        spec = d.check.loaded.spec
        reduced = None
        if spec.mission is not None:
            t = clock()
            reduced = reduce_spec(spec, path, d.dynamics, limits=filter_limits(spec, d.dynamics, v))
            times["reduction"] = clock() - t
        t = clock()
        doc = build_document(spec, d.check.loaded.source, path.name, sha256_of(path), d, reduced)
        times["document and figures"] = clock() - t
        t = clock(); r.markdown(doc, path.stem); times["markdown"] = clock() - t
        t = clock(); r.pdf(doc); times["typst"] = clock() - t
        if run:
            print(path.stem, " ".join(f"{k} {v:.3f}" for k, v in times.items()))
"""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--baseline", type=Path, help="source tree of the emaspec to compare with")
    parser.add_argument("--cold", action="store_true", help="an empty bytecode cache for every run")
    parser.add_argument("--phases", action="store_true", help="CPU time of each stage, in process")
    parser.add_argument(
        "--python",
        default=sys.executable,
        help="the interpreter to run (e.g. that of a venv made by the README's `pip install -e .`, no test extras)",
    )
    parser.add_argument("--cases", default=",".join(TARGETS), help="comma-separated: " + ", ".join(TARGETS))
    args = parser.parse_args()
    # as installed: the bytecode cached (this machine's environment sets PYTHONDONTWRITEBYTECODE,
    # with which every run would compile the modules again; check_speed.py does the same)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    variants = [("this", {**env, "PYTHONPATH": str(ROOT)})]
    if args.baseline is not None:
        variants.append(("baseline", {**env, "PYTHONPATH": str(args.baseline.resolve())}))
    for case in args.cases.split(",") if args.runs > 0 else ():
        times: dict[str, list[float]] = {label: [] for label, _ in variants}
        for _label, env in variants:
            _time(case, env, False, args.python)  # warm-up
        for run in range(args.runs):
            for label, env in variants if run % 2 == 0 else variants[::-1]:
                times[label].append(_time(case, env, args.cold, args.python))
        medians = {label: statistics.median(t) for label, t in times.items()}
        for label, t in times.items():
            verdict = "met" if medians[label] <= TARGETS[case] else "NOT met"
            print(
                f"{case:<12} ({label:<8}) median {medians[label]:5.2f} s, min {min(t):5.2f} s, "
                f"target {TARGETS[case]:.0f} s {verdict} (runs {', '.join(f'{x:.2f}' for x in t)})"
            )
        if "baseline" in medians:
            print(f"{case:<12} ratio of medians this/baseline {medians['this'] / medians['baseline']:.2f}")
    if args.phases:
        for label, env in variants:
            proc = subprocess.run(
                [args.python, "-P", "-c", PHASES, "specs/aileron.yaml", "specs/tvc.yaml"],
                cwd=ROOT,
                capture_output=True,
                text=True,
                env=env,
                check=True,
            )
            for line in proc.stdout.splitlines():
                print(f"phases ({label}) {line}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
