"""Benchmark: the Pareto fronts of severe points (paper 4.5.1, eq 19) of a 10-million-point mission.

Target (issue 6): under 1 s. Not a test: run by hand from the repository root, inside the
venv: `python benchmarks/front_speed.py`. Times emaspec.physics.architecture.front_indices on
10 million random (a, F) points (Gaussian, the four sign quadrants), after one warm-up on
the same data (the imports, the OS file cache), beside a plain numpy sort of one column as the anchor.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

from emaspec.physics.architecture import front_indices

TARGET = 1.0


def main() -> int:
    rng = np.random.default_rng(11)
    n = 10_000_000
    a = rng.standard_normal(n) * 2
    f = rng.standard_normal(n) * 1e4 + 3e3
    front_indices(a, f)  # warm-up
    fronts, sorts = [], []
    for _ in range(5):
        t0 = time.perf_counter()
        idx = front_indices(a, f)
        fronts.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        np.sort(a)
        sorts.append(time.perf_counter() - t0)
    median = statistics.median(fronts)
    print(
        f"fronts of {n:,} points: median {median:.3f} s over 5 runs ({idx.size} severe points); "
        f"a numpy sort of one column: {statistics.median(sorts):.3f} s"
    )
    print(f"target {TARGET:.0f} s: {'met' if median < TARGET else 'NOT met'}")
    return 0 if median < TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
