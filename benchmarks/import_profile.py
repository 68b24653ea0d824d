#!/usr/bin/env python3
"""Import profile of `emaspec check` on the example specs.

Runs, from the repository root,

    python -X importtime -m emaspec check specs/*.yaml

in a subprocess (python is sys.executable, so the venv that runs this script),
parses the `import time:` lines it writes to stderr and prints the top modules
by cumulative import time (module, self µs, cumulative µs, nesting level), and
the total (the sum of the cumulative times of the top-level imports, level 0).
With --by-package it prints instead the self times summed by top-level package
name (all of pint.*, all of numpy.*, ...): where the time goes, without the
nesting that makes one chain (pint > pint.delegates > ...) fill the table.

Import time is noisy; with --runs N (default 5, after one untimed warm-up that
also refreshes the .pyc files) each module's figures are the medians over the N
runs. Modules imported inside functions at run time (pint, by emaspec.units.registry)
appear as top-level imports too.

Usage (inside the venv, from the repository root):

    python benchmarks/import_profile.py [--top 15] [--runs 5] [--top-level | --by-package] [--json]

Stdlib only.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
_LINE = re.compile(r"^import time:\s+(\d+)\s+\|\s+(\d+)\s+\|( *)(\S+)\s*$")


def profile_once(specs: list[str]) -> tuple[list[tuple[str, int, int, int]], int]:
    """One run: [(module, self_us, cumulative_us, level)] in import order, and the exit code.

    Without PYTHONDONTWRITEBYTECODE, as check_speed.py: the modules load from their cached
    bytecode, as installed, not compiled from source at every run."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "emaspec", "check", *specs],
        cwd=ROOT,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        check=False,
    )
    rows = []
    for line in proc.stderr.decode("utf-8", "replace").splitlines():
        m = _LINE.match(line)
        if m:
            self_us, cum_us, indent, module = m.groups()
            rows.append((module, int(self_us), int(cum_us), (len(indent) - 1) // 2))
    return rows, proc.returncode


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--top", type=int, default=15, help="how many modules to list (default 15)")
    parser.add_argument("--runs", type=int, default=5, help="profiled runs; figures are per-module medians (default 5)")
    parser.add_argument("--top-level", action="store_true", help="list only top-level (level 0) imports")
    parser.add_argument(
        "--by-package", action="store_true", help="instead, sum self time by top-level package (pint, numpy, ...)"
    )
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error("--runs must be at least 1")

    specs = [p.relative_to(ROOT).as_posix() for p in sorted((ROOT / "specs").glob("*.yaml"))]
    if not specs:
        print(f"import_profile: no specs/*.yaml under {ROOT}", file=sys.stderr)
        return 2

    profile_once(specs)  # warm-up: .pyc files, disk cache
    # The same module can be reported twice in one run (a package's submodule asked for
    # again while the package is still initialising, as pint does), so a row is named by
    # (module, level, occurrence); collect each row's figures over the runs.
    samples: dict[tuple[str, int, int], dict] = {}
    totals: list[int] = []
    by_package: dict[str, list[int]] = {}
    codes: set[int] = set()
    for _ in range(args.runs):
        rows, code = profile_once(specs)
        codes.add(code)
        totals.append(sum(cum for _, _, cum, level in rows if level == 0))
        package_self: dict[str, int] = {}
        for module, self_us, _, _ in rows:
            package_self[module.split(".")[0]] = package_self.get(module.split(".")[0], 0) + self_us
        for package, self_us in package_self.items():
            by_package.setdefault(package, []).append(self_us)
        seen: dict[tuple[str, int], int] = {}
        for module, self_us, cum_us, level in rows:
            nth = seen[module, level] = seen.get((module, level), 0) + 1
            entry = samples.setdefault((module, level, nth), {"self": [], "cum": []})
            entry["self"].append(self_us)
            entry["cum"].append(cum_us)

    table = [
        {
            "module": module,
            "level": level,
            "self_us": round(statistics.median(e["self"])),
            "cumulative_us": round(statistics.median(e["cum"])),
        }
        for (module, level, _), e in samples.items()
        if not args.top_level or level == 0
    ]
    table.sort(key=lambda r: r["cumulative_us"], reverse=True)
    table = table[: args.top]
    total_us = round(statistics.median(totals))
    packages = sorted(
        ({"package": p, "self_us": round(statistics.median(v))} for p, v in by_package.items()),
        key=lambda r: r["self_us"],
        reverse=True,
    )[: args.top]
    n_modules = len({module for module, _, _ in samples})

    if args.json:
        print(
            json.dumps(
                {
                    "specs": specs,
                    "runs": args.runs,
                    "exit_codes": sorted(codes),
                    "total_us": total_us,
                    "modules_imported": n_modules,
                    "top": table,
                    "by_package": packages,
                },
                indent=2,
            )
        )
    elif args.by_package:
        print(f"python -X importtime -m emaspec check {' '.join(specs)}  (medians of {args.runs} runs)")
        width = max(len("package"), *(len(r["package"]) for r in packages))
        print(f"{'package':<{width}}  {'self µs':>9}  {'share':>6}")
        for r in packages:
            print(f"{r['package']:<{width}}  {r['self_us']:>9}  {r['self_us'] / total_us:>6.1%}")
        print(f"total (top-level imports): {total_us} µs = {total_us / 1e6:.3f} s; {n_modules} modules imported")
    else:
        print(f"python -X importtime -m emaspec check {' '.join(specs)}  (medians of {args.runs} runs)")
        width = max(len("module"), *(len(r["module"]) for r in table))
        print(f"{'module':<{width}}  {'level':>5}  {'self µs':>9}  {'cumulative µs':>13}")
        for r in table:
            print(f"{r['module']:<{width}}  {r['level']:>5}  {r['self_us']:>9}  {r['cumulative_us']:>13}")
        print(f"total (top-level imports): {total_us} µs = {total_us / 1e6:.3f} s; {n_modules} modules imported")
    if codes != {0}:
        print(f"import_profile: emaspec exited {sorted(codes)}, expected 0", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
