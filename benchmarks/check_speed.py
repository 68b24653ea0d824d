#!/usr/bin/env python3
"""Wall time of `emaspec check` on the example specs, beside yamllint as the anchor.

Runs, from the repository root, whole processes of

    emaspec check specs/*.yaml
    yamllint -d relaxed specs/*.yaml
    python -c "import numpy, pydantic, yaml"            (the floor)

interleaved run by run (the order alternates each run), so all see the same
machine noise; prints median, min and interquartile range of the wall time of
each, the ratio of the medians (issue 12 asks at most 2), and whether the emaspec
median is under the target (0.8 s). The floor is the interpreter importing the
third-party packages `check` imports (read off sys.modules after a check of the
shipped specs in a first process, `_floor_imports`) and nothing of emaspec: what
no change inside emaspec can remove while it keeps them. This is a measurement to
run by hand, not a test.

Both run as installed: with their bytecode cached. PYTHONDONTWRITEBYTECODE is left
out of their environment, so the warm-ups write the __pycache__ of an editable
emaspec (yamllint's was written by pip when it was installed); with it, as some
shells and sandboxes set it, emaspec would compile its 9 000 lines of source at
every run (about 0.09 s) and yamllint would not. --source keeps it: a tree with no
__pycache__ then compiles at every run (.pyc files already there are still read).

Exit status: 0 the emaspec median is under the target, 1 it is not, 2 no
measurement (a command not found, no specs, or emaspec did not exit 0).

Usage (inside the venv, from the repository root):

    python benchmarks/check_speed.py [--runs N] [--warmup N] [--emaspec CMD]
                                     [--yamllint CMD] [--target SECONDS] [--json]

By default the emaspec and yamllint executables are the ones next to
sys.executable, i.e. those of the venv whose python runs this script.
Stdlib only.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shlex
import shutil
import statistics
import subprocess
import sys
import time
from datetime import UTC, datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET_S = 0.8
# what a check of the shipped specs imports from outside the standard library, top-level names
# (emaspec's console script, emaspec.__main__.main, which ends by os._exit: made to raise)
_PROBE = """
import os, sys
before = set(sys.modules)
sys.argv = ["emaspec", "check", "--no-config", *sys.argv[1:]]
def _exit(code):
    raise SystemExit(code)
os._exit = _exit
from emaspec.__main__ import main
try:
    main()
except SystemExit:
    pass
tops = {m.split(".")[0] for m in set(sys.modules) - before} - {"emaspec"}
third = sorted(t for t in tops if "site-packages" in (getattr(sys.modules.get(t), "__file__", None) or ""))
print(" ".join(third), file=sys.__stderr__)
"""


def _floor_imports(specs: list[str]) -> list[str]:
    """The third-party top-level packages a check of ``specs`` imports (sys.executable's emaspec)."""
    proc = subprocess.run([sys.executable, "-c", _PROBE, *specs], capture_output=True, text=True, cwd=ROOT, check=False)
    found = proc.stderr.strip().splitlines()
    if not found:
        _die(f"cannot tell what a check imports: {proc.stdout.strip()} {proc.stderr.strip()}")
    return [m for m in found[-1].split() if not m.startswith("_")]


def _next_to_python(name: str) -> str | None:
    """The executable `name` in the folder of sys.executable (not resolved: a venv's
    python is often a symlink to the base interpreter, whose folder is the wrong one)."""
    folder = Path(sys.executable).parent
    return shutil.which(name, path=str(folder))


def _die(message: str) -> None:
    print(f"check_speed: {message}", file=sys.stderr)
    raise SystemExit(2)  # not 1: that means "over the target"


def _command(given: str | None, name: str) -> list[str]:
    if given is not None:
        argv = shlex.split(given)
        if not argv:
            _die(f"empty --{name} command")
        return argv
    found = _next_to_python(name)
    if found is None:
        _die(f"no {name!r} next to {sys.executable}; pass --{name} CMD")
    return [found]


def _time_once(argv: list[str], env: dict[str, str]) -> tuple[float, int, str]:
    start = time.perf_counter()
    proc = subprocess.run(argv, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, check=False)
    wall = time.perf_counter() - start
    return wall, proc.returncode, proc.stdout.decode("utf-8", "replace")


def _stats(times: list[float]) -> dict[str, float]:
    q1, _, q3 = statistics.quantiles(times, n=4, method="inclusive")
    return {
        "median_s": statistics.median(times),
        "min_s": min(times),
        "q1_s": q1,
        "q3_s": q3,
        "iqr_s": q3 - q1,
        "max_s": max(times),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=21, help="timed runs of each command (default 21)")
    parser.add_argument("--warmup", type=int, default=2, help="untimed runs of each first (default 2)")
    parser.add_argument("--emaspec", metavar="CMD", help="emaspec command (default: the one next to sys.executable)")
    parser.add_argument("--yamllint", metavar="CMD", help="yamllint command (default: the one next to sys.executable)")
    parser.add_argument("--target", type=float, default=TARGET_S, help=f"target median, seconds (default {TARGET_S})")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument(
        "--source", action="store_true", help="keep PYTHONDONTWRITEBYTECODE as the environment has it (no new .pyc)"
    )
    args = parser.parse_args(argv)
    if args.runs < 2:
        parser.error("--runs must be at least 2")
    if args.warmup < 0:
        parser.error("--warmup must be >= 0")

    specs = [p.relative_to(ROOT).as_posix() for p in sorted((ROOT / "specs").glob("*.yaml"))]
    if not specs:
        print(f"check_speed: no specs/*.yaml under {ROOT}", file=sys.stderr)
        return 2
    floor = _floor_imports(specs)
    commands = {
        "emaspec": [*_command(args.emaspec, "emaspec"), "check", *specs],
        "yamllint": [*_command(args.yamllint, "yamllint"), "-d", "relaxed", *specs],
        "floor": [sys.executable, "-c", f"import {', '.join(floor)}"],
    }

    env = dict(os.environ)
    if not args.source:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
    load_before = os.getloadavg() if hasattr(os, "getloadavg") else None
    times: dict[str, list[float]] = {name: [] for name in commands}
    codes: dict[str, set[int]] = {name: set() for name in commands}
    failed_output: dict[str, str] = {}  # the output of the first run that did not exit 0
    order = list(commands)
    for i in range(args.warmup + args.runs):
        for name in order if i % 2 == 0 else reversed(order):  # alternate who goes first
            try:
                wall, code, out = _time_once(commands[name], env)
            except OSError as exc:
                print(f"check_speed: cannot run {shlex.join(commands[name])}: {exc}", file=sys.stderr)
                return 2
            if code != 0:
                failed_output.setdefault(name, out)
            if i >= args.warmup:
                times[name].append(wall)
                codes[name].add(code)

    figures = {name: _stats(times[name]) for name in commands}
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from host import header

    host = header()
    ratio = figures["emaspec"]["median_s"] / figures["yamllint"]["median_s"]
    met = figures["emaspec"]["median_s"] < args.target
    emaspec_ok = codes["emaspec"] == {0}
    result = {
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": {
            "nproc": os.cpu_count(),
            "python": platform.python_version(),
            "platform": platform.platform(),
            "loadavg_before": load_before,
        },
        "host": host,
        "root": str(ROOT),
        "specs": specs,
        "runs": args.runs,
        "warmup": args.warmup,
        "bytecode_cache": "PYTHONDONTWRITEBYTECODE" not in env,
        "commands": {name: shlex.join(argv) for name, argv in commands.items()},
        "exit_codes": {name: sorted(c) for name, c in codes.items()},
        "figures": figures,
        "ratio_of_medians": ratio,
        "floor_imports": floor,
        "floor_ratio": figures["floor"]["median_s"] / figures["yamllint"]["median_s"],
        "own_s": figures["emaspec"]["median_s"] - figures["floor"]["median_s"],
        "target_s": args.target,
        "target_met": met,
        "times_s": times,
    }

    if args.json:
        print(json.dumps(result, indent=2))
    else:
        m = result["machine"]
        print(host)
        print(f"{len(specs)} spec(s): {' '.join(specs)}")
        print(f"{args.runs} interleaved runs each after {args.warmup} warm-up(s)", end="; ")
        print(f"nproc {m['nproc']}, python {m['python']}", end="; ")
        print("bytecode cached" if result["bytecode_cache"] else "compiled from source (PYTHONDONTWRITEBYTECODE)")
        print(f"{'command':<10} {'median':>8} {'min':>8} {'IQR':>8}   exit")
        for name in commands:
            f = figures[name]
            exits = ",".join(map(str, sorted(codes[name])))
            print(f"{name:<10} {f['median_s']:7.3f}s {f['min_s']:7.3f}s {f['iqr_s']:7.3f}s   {exits}")
        print(f"ratio of medians emaspec/yamllint: {ratio:.2f} ({'within' if ratio <= 2 else 'NOT within'} 2x)")
        print(
            f"floor/yamllint: {result['floor_ratio']:.2f} (the imports {', '.join(floor)} alone); "
            f"emaspec's own part {result['own_s']:.3f} s"
        )
        verdict = "under" if met else "NOT under"
        caveat = "" if emaspec_ok else " (but emaspec did not exit 0: no valid measurement)"
        print(f"emaspec median {figures['emaspec']['median_s']:.3f} s is {verdict} the {args.target} s target{caveat}")

    if not emaspec_ok:
        print(
            f"check_speed: emaspec exited {sorted(codes['emaspec'])}, expected 0; "
            "the timings are not of a clean check. Its output:\n" + failed_output["emaspec"],
            file=sys.stderr,
        )
        return 2
    return 0 if met else 1


if __name__ == "__main__":
    sys.exit(main())
