"""The host a benchmark ran on, in one line at the head of its table (issue 23): figures move with it.

Standard library only; the benchmarks import it from their own folder. What it says, and why:

- the CPU model and its SIMD level (the widest of avx512f, avx2, avx, sse4_2 in /proc/cpuinfo's
  flags): the kernels are compiled for the baseline instruction set (emaspec.native.build), so
  the host's wider SIMD units go unused by them, the same on every host, where numpy's own loops
  pick their SIMD level at run time;
- the cores this process may use, and whether two of them are hyperthreads of one core
  (/sys topology): a reduction's reading thread and its work behind the chunks need a second
  *core*, where a single-threaded anchor (benchmarks/expert_reduce.py) does not;
- the compiler the kernels were built with, and its version;
- the load average when it started: the figures of a shared machine are only ratios.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SIMD = ("avx512f", "avx2", "avx", "sse4_2")


def cpu() -> dict:
    """CPU model, SIMD level and topology of this host (Linux); "unknown" where it cannot tell."""
    model, flags = "unknown", set()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name" and model == "unknown":
                model = value.strip()
            elif key.strip() == "flags" and not flags:
                flags = set(value.split())
    except OSError:
        pass
    simd = next((f for f in SIMD if f in flags), "none found")
    try:
        usable = sorted(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        usable = list(range(os.cpu_count() or 1))
    siblings = set()
    for n in usable:
        try:
            siblings.add(Path(f"/sys/devices/system/cpu/cpu{n}/topology/thread_siblings_list").read_text().strip())
        except OSError:
            siblings.add(str(n))
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = float("nan")
    return {"model": model, "simd": simd, "cpus": len(usable), "cores": len(siblings), "load": load}


def kernels_compiler() -> str:
    """The compiler emaspec's C kernels are built with (emaspec.native.build: $CC, else Python's), its version."""
    sys.path.insert(0, str(ROOT))
    try:
        from emaspec.native import build
    finally:
        sys.path.pop(0)
    command = build.compiler()
    run = subprocess.run([*command, "--version"], capture_output=True, text=True, check=False)
    first = run.stdout.splitlines()[0] if run.returncode == 0 and run.stdout else "not found"
    return f"{' '.join(command)} ({first})"


def header() -> str:
    """One line: CPU model, SIMD level, cores (and hyperthreads), the kernels' compiler, load."""
    c = cpu()
    threads = "" if c["cores"] == c["cpus"] else f" as {c['cores']} cores with hyperthreads"
    return (
        f"Host: {c['model']}, {c['simd'].upper()}, {c['cpus']} CPUs{threads}; kernels compiled by "
        f"{kernels_compiler()} for the baseline instruction set; load average {c['load']:.2f} at the start"
    )


if __name__ == "__main__":
    print(header())
