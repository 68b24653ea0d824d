"""The host a benchmark ran on, in one line at the head of its table (issue 23): figures move with it.

Standard library only; the benchmarks import it from their own folder. What it says, and why:

- the CPU model and its SIMD level (the widest of avx512f, avx2, avx, sse4_2 in /proc/cpuinfo's
  flags): numba compiles for the host CPU (``-march=native``-like), so a loop may vectorise on
  one host and not on another;
- the cores this process may use, and whether two of them are hyperthreads of one core
  (/sys topology): a reduction's reading thread and its work behind the chunks need a second
  *core*, where a single-threaded anchor (benchmarks/expert_reduce.py) does not;
- the CPU numba compiles for (llvmlite's host CPU name, or NUMBA_CPU_NAME) and the CPUs that
  emaspec's numba cache was compiled for (the index files' keys): a cache compiled for another
  CPU is not used, so a run there compiles every kernel again;
- the load average when it started: the figures of a shared machine are only ratios.
"""

from __future__ import annotations

import os
import pickle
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


def numba_cpu(python: str = sys.executable) -> str:
    """The CPU numba compiles for here (NUMBA_CPU_NAME if set, else llvmlite's host CPU name)."""
    if os.environ.get("NUMBA_CPU_NAME"):
        return f"{os.environ['NUMBA_CPU_NAME']} (NUMBA_CPU_NAME)"
    code = "import llvmlite.binding as b; print(b.get_host_cpu_name())"
    run = subprocess.run([python, "-c", code], capture_output=True, text=True, check=False)
    return run.stdout.strip() or "unknown"


def cache_cpus(package: Path = ROOT / "emaspec") -> set[str]:
    """The CPU names emaspec's numba cache (the __pycache__ index files) holds kernels for."""
    names = set()
    folders = [package]
    if os.environ.get("NUMBA_CACHE_DIR"):
        folders.append(Path(os.environ["NUMBA_CACHE_DIR"]))
    for folder in folders:
        for index in folder.rglob("*.nbi"):
            try:
                with open(index, "rb") as f:
                    pickle.load(f)  # numba's version
                    _, overloads = pickle.loads(f.read())
                names.update(key[1][1] for key in overloads if isinstance(key, tuple) and len(key[1]) > 1)
            except Exception:  # another numba's format: not ours to read
                continue
    return names


def header(python: str = sys.executable) -> str:
    """One line: CPU model, SIMD level, cores (and hyperthreads), numba's CPU and its cache's, load."""
    c = cpu()
    threads = "" if c["cores"] == c["cpus"] else f" as {c['cores']} cores with hyperthreads"
    cached = ", ".join(sorted(cache_cpus())) or "empty"
    return (
        f"Host: {c['model']}, {c['simd'].upper()}, {c['cpus']} CPUs{threads}; numba compiles for "
        f"{numba_cpu(python)} (cache: {cached}); load average {c['load']:.2f} at the start"
    )


if __name__ == "__main__":
    print(header())
