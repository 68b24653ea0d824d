"""Benchmark: `emaspec reduce`'s cold start (issue 23): its imports before the first read, and its first run.

Not a test: run by hand from the repository root, inside the venv:

    python benchmarks/cold_start.py [--runs 7] [--baseline SRC] [--cold] [--json]

1. Imports before reading. `emaspec reduce SPEC` runs in a fresh interpreter (``python -P``,
   bytecode cached) whose reading stage's entry (emaspec.profile.record.record_stream) ends the
   process: under ``-X importtime``, the sum of the top-level imports' cumulative times is what
   the command imported before it read a sample (``-X importtime`` adds its own overhead); without
   it, the wall time from the interpreter's start to the first read (the spec checked, the
   analyses, the verification where the dynamic filter asks for it). Two specs: ``actuator``
   (a Parquet record at the actuator, no dynamic filter: what a reduction needs to start) and
   ``aileron`` (specs/aileron.yaml: the verification's simulations run before the read, so the
   saturated model's compiled kernel is loaded by then). Medians of ``--runs``, interleaved with the same commands
   of another source tree (``--baseline SRC``: ``git archive REV emaspec templates | tar -x -C SRC``).
   Issue 23's target: 0.4 s.
2. ``--cold``: the first run after an install against the warm run: wall and CPU time (os.wait4)
   of `reduce specs/aileron.yaml`. The kernels are compiled at install (emaspec.native), so what
   a first run can still pay is Python's bytecode. Two first runs, each on a new copy of the
   package (its libraries included, no ``__pycache__``) and then again warm on that copy: the
   package's bytecode absent (what pip leaves of an install with ``--no-compile``: every
   dependency's bytecode is there, compiled by pip) and every bytecode absent
   (PYTHONPYCACHEPREFIX a new folder: the worst case, no dependency compiled either). An
   install through the build hook (hatch_build.py) compiles emaspec's bytecode as pip does a
   wheel's. Issue 23's target: the first run within 2x a warm one.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from host import header

ROOT = Path(__file__).resolve().parent.parent
ENV = {k: v for k, v in os.environ.items() if k not in ("PYTHONDONTWRITEBYTECODE", "PYTHONPATH")}

HOOK = """
import json, os, sys, time
import emaspec.profile.record as record

def first_read(*args, **kwargs):
    with open(os.environ["EMASPEC_FIRST_READ"], "w") as f:
        json.dump({"modules": len(sys.modules), "names": sorted(sys.modules)}, f)
    sys.stderr.flush()
    os._exit(0)

record.record_stream = first_read
sys.argv = ["emaspec", *sys.argv[1:]]
from emaspec.__main__ import main
main()
"""

ACTUATOR_SPEC = """\
emaspec: 1
actuator: {id: A, name: Cold start, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
thermal: {model: one_body, time_constant: 15 min}
mission:
  profiles:
    - {id: flight, file: f.parquet, count: 1, at: actuator, columns: {time: t, position: x, load: f},
       adapt: {dynamics: false}}
"""


def _env(src: Path | None) -> dict:
    env = dict(ENV)
    if src is not None:
        env["PYTHONPATH"] = str(src)
    return env


def _first_read(spec: Path, src: Path | None, importtime: bool, scratch: Path) -> tuple[float, float, float, int]:
    """(wall to the first read [s], its CPU time [s], the top-level imports' sum [s] or nan, modules then)."""
    listing = scratch / "modules.json"
    listing.unlink(missing_ok=True)
    env = _env(src) | {"EMASPEC_FIRST_READ": str(listing)}
    command = [sys.executable, "-P", *(["-X", "importtime"] if importtime else []), "-c", HOOK]
    command += ["reduce", "--no-config", str(spec), "-o", str(scratch / "out.yaml")]
    log = scratch / "stderr.txt"
    with open(log, "wb") as err:
        start = time.perf_counter()
        proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=err, env=env, cwd=scratch)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - start
    text = log.read_text(errors="replace")
    if status != 0 or not listing.exists():
        raise SystemExit(f"{' '.join(command)} failed:\n{text[-3000:]}")
    total = float("nan")
    if importtime:
        pattern = r"^import time:\s+\d+ \|\s+(\d+) \| (\S+)$"
        total = 1e-6 * sum(int(m[1]) for m in re.finditer(pattern, text, re.MULTILINE))
    return wall, usage.ru_utime + usage.ru_stime, total, json.loads(listing.read_text())["modules"]


def _timed(command: list[str], env: dict) -> tuple[float, float]:
    """(wall [s], CPU user+system [s]) of a child process."""
    start = time.perf_counter()
    proc = subprocess.Popen(command, env=env, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    if status != 0:
        raise SystemExit(f"{' '.join(command)} failed: {proc.stderr.read().decode()[-2000:]}")
    return wall, usage.ru_utime + usage.ru_stime


PARTS = {
    "the interpreter (python -c pass)": "pass",
    "numpy": "import numpy",
    "pyarrow.parquet": "import pyarrow.parquet",
    "pydantic and the spec model": "import emaspec.spec.model",
    "typer (the command line)": "import typer",
    "the floor: numpy, pyarrow.parquet, pydantic, yaml (no emaspec)": "import numpy, pyarrow.parquet, pydantic, yaml",
    "numpy and the compiled kernels (ctypes, every library loaded)": "import emaspec.physics.saturated_kernel, "
    "emaspec.reduction.kernel, emaspec.physics.rainflow, emaspec.physics.junction, emaspec.physics.front_kernel, "
    "emaspec.physics.thermal_kernel",
}


def parts(runs: int) -> dict[str, float]:
    """CPU time [s] of a fresh interpreter doing each of PARTS (median of ``runs``, interleaved)."""
    times: dict[str, list[float]] = {k: [] for k in PARTS}
    for _ in range(runs):
        for label, code in PARTS.items():
            times[label].append(_timed([sys.executable, "-P", "-c", code], ENV)[1])
    return {k: statistics.median(v) for k, v in times.items()}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--baseline", type=Path, default=None, help="another source tree (emaspec/) to run beside")
    parser.add_argument("--cold", action="store_true", help="also time the first run after an install")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--parts", action="store_true", help="also the CPU time of each import a reduction needs")
    args = parser.parse_args()
    print(header(), flush=True)
    trees = {"this": None, **({"baseline": args.baseline.resolve()} if args.baseline else {})}
    figures: dict = {}
    with tempfile.TemporaryDirectory(prefix="emaspec-cold-") as tmp:
        scratch = Path(tmp)
        subprocess.run(
            [sys.executable, "-c", "import numpy as np; from emaspec.profile.readers import write_parquet; "
             "t = np.arange(20000) * 0.01; write_parquet('f.parquet', {'t': t, 'x': 0.01 * np.sin(t), "
             "'f': 1e3 * np.sin(3 * t)})"], cwd=scratch, check=True, env=ENV,
        )  # fmt: skip
        (scratch / "spec.yaml").write_text(ACTUATOR_SPEC)
        specs = {"actuator": scratch / "spec.yaml", "aileron": ROOT / "specs" / "aileron.yaml"}
        for src in trees.values():  # warm: the bytecode of each tree
            for spec in specs.values():
                subprocess.run(
                    [sys.executable, "-P", "-m", "emaspec", "reduce", "--no-config", str(spec), "-o",
                     str(scratch / "warm.yaml")], env=_env(src), cwd=scratch, check=True,
                )  # fmt: skip
        rows = {(s, t): {"wall": [], "cpu": [], "imports": [], "modules": 0} for s in specs for t in trees}
        for _ in range(args.runs):
            for s, spec in specs.items():
                for t, src in trees.items():
                    _, _, imports, modules = _first_read(spec, src, True, scratch)
                    wall, cpu, _, _ = _first_read(spec, src, False, scratch)
                    row = rows[(s, t)]
                    row["wall"].append(wall)
                    row["cpu"].append(cpu)
                    row["imports"].append(imports)
                    row["modules"] = modules
        print("\n| spec | tree | imports before the first read (-X importtime) | to the first read: wall | CPU "
              "| modules |\n|---|---|---|---|---|---|")  # fmt: skip
        for (s, t), row in rows.items():
            imports, wall, cpu = (statistics.median(row[k]) for k in ("imports", "wall", "cpu"))
            figures[f"{s} {t}"] = {"imports": imports, "wall": wall, "cpu": cpu, "modules": row["modules"], "runs": row}
            print(f"| {s} | {t} | {imports:.3f} s | {wall:.3f} s | {cpu:.3f} s | {row['modules']} |")
        if args.parts:
            figures["parts"] = parts(args.runs)
            print("\n| a fresh interpreter that imports | CPU (median) |\n|---|---|")
            for label, cpu in figures["parts"].items():
                print(f"| {label} | {cpu:.3f} s |")
        if args.cold:
            command = [sys.executable, "-P", "-m", "emaspec", "reduce", "--no-config", str(specs["aileron"]), "-o",
                       str(scratch / "cold.yaml")]  # fmt: skip
            runs: dict[str, list] = {"package": [], "package warm": [], "all": [], "all warm": []}
            for k in range(args.runs):  # interleaved, each first run on a new copy of the package
                copy = scratch / f"copy-{k}"
                shutil.copytree(ROOT / "emaspec", copy / "emaspec", ignore=shutil.ignore_patterns("__pycache__"))
                env = _env(copy)
                runs["package"].append(_timed(command, env))
                runs["package warm"].append(_timed(command, env))
                shutil.rmtree(copy / "emaspec")
                shutil.copytree(ROOT / "emaspec", copy / "emaspec", ignore=shutil.ignore_patterns("__pycache__"))
                env = env | {"PYTHONPYCACHEPREFIX": str(copy / "pycache")}
                runs["all"].append(_timed(command, env))
                runs["all warm"].append(_timed(command, env))
                shutil.rmtree(copy)
            med = {key: statistics.median_low(v) for key, v in runs.items()}
            print("\n| `reduce specs/aileron.yaml`, medians | first run: wall | CPU | warm: wall | CPU | ratio |")
            print("|---|---|---|---|---|---|")
            for label, key in (("emaspec's bytecode absent", "package"), ("every bytecode absent", "all")):
                (w, c), (ww, wc) = med[key], med[f"{key} warm"]
                print(f"| {label} | {w:.2f} s | {c:.2f} s | {ww:.2f} s | {wc:.2f} s | {c / wc:.2f} |")
            figures["cold"] = {"medians": med, "runs": runs}
    if args.json:
        print(json.dumps(figures, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
