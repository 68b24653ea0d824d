"""O(n) prefilter of the Pareto front of a large mission (numba; imported only for large inputs).

For points (x, y) where larger is more severe in both: bin x into B bins, take the largest
y of each bin, and the largest y over all bins strictly above each bin; a point whose y
is below that is dominated (some point has a larger x and a larger y) and is dropped.
Within its own bin, a point is also dropped when the bin's best point (its largest y,
and of those the largest x) dominates it: x no larger and y no larger, not both equal.
The exact front drops such points too (it keeps a point only for a strictly larger y
than every point of larger or equal x), so the front is unchanged; what the second test
saves is the bins where many points share one x, as when a saturated filter pins |a| at
its limit on most samples. What remains (a few points a bin) goes to the exact
O(m log m) front.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def candidates(x, y, bins):  # pragma: no cover - compiled
    n = x.shape[0]
    lo = x.min()
    hi = x.max()
    width = (hi - lo) / bins if hi > lo else 1.0
    best = np.full(bins + 1, -np.inf)
    best_x = np.full(bins + 1, -np.inf)  # the largest x among the points of the bin's largest y
    idx = np.empty(n, dtype=np.int64)
    for i in range(n):
        b = int((x[i] - lo) / width)
        if b > bins:
            b = bins
        idx[i] = b
        if y[i] > best[b] or (y[i] == best[b] and x[i] > best_x[b]):
            best[b] = y[i]
            best_x[b] = x[i]
    above = np.full(bins + 1, -np.inf)  # largest y in the bins strictly above
    run = -np.inf
    for b in range(bins, -1, -1):
        above[b] = run
        if best[b] > run:
            run = best[b]
    keep = np.empty(n, dtype=np.bool_)
    for i in range(n):
        b = idx[i]
        keep[i] = y[i] >= above[b] and (x[i] > best_x[b] or (x[i] == best_x[b] and y[i] == best[b]))
    return keep


# The six fronts of front_indices (emaspec.physics.architecture), each a max-max front of
# (sx |a|, sy |F|) over one sign quadrant q = 2 [a < 0] + [F < 0], whose fronts are
# SIGNS[FIRST[q]] to SIGNS[FIRST[q + 1] - 1]: (sx, sy) of each.
SIGNS = np.array(
    [
        [1.0, 1.0],  # q 0 (a >= 0, F >= 0), same signs: largest |a| and largest |F|
        [1.0, -1.0],  # q 1 (a >= 0, F < 0), opposite signs: largest |a| with smallest |F| ...
        [-1.0, 1.0],  # ... and largest |F| with smallest |a|
        [1.0, -1.0],  # q 2 (a < 0, F >= 0)
        [-1.0, 1.0],
        [1.0, 1.0],  # q 3 (a < 0, F < 0)
    ]
)
FIRST = np.array([0, 1, 3, 5, 6, 6])  # q = 4: a NaN, in no quadrant (as the masks of front_indices)


@njit(cache=True, nogil=True)
def quadrant_candidates(a, f, bins, first, signs):  # pragma: no cover - compiled
    """The points that may lie on any of the six fronts, and for each a bit set of those fronts.

    The binned test of ``candidates`` for each front over its own quadrant, in three passes
    over the points and no copy of them: the quadrants' |a| ranges (a front's x range is its
    quadrant's, or its negation), each bin's best point, the test. Like ``candidates`` it
    drops only points some other point dominates, so the exact sweep on what it keeps gives
    each front whole; returns (indices, bits): bit k set where the point is kept for front k.
    """
    n = a.shape[0]
    m = signs.shape[0]
    quadrant = np.empty(n, dtype=np.int8)
    qlo = np.full(5, np.inf)
    qhi = np.full(5, -np.inf)
    for i in range(n):
        ai = a[i]
        fi = f[i]
        q = (2 if ai < 0.0 else 0) + (1 if fi < 0.0 else 0)
        if ai != ai or fi != fi:
            q = 4  # a NaN: in no quadrant (as the masks of front_indices)
        quadrant[i] = q
        x = abs(ai)
        qlo[q] = min(qlo[q], x)
        qhi[q] = max(qhi[q], x)
    lo = np.zeros(m)
    scale = np.zeros(m)  # bins per unit of x
    for q in range(4):
        for k in range(first[q], first[q + 1]):
            lo[k] = qlo[q] if signs[k, 0] > 0.0 else -qhi[q]
            if qhi[q] > qlo[q]:
                scale[k] = bins / (qhi[q] - qlo[q])
    best = np.full((m, bins + 1), -np.inf)
    best_x = np.full((m, bins + 1), -np.inf)
    for i in range(n):
        q = quadrant[i]
        ax = abs(a[i])
        fy = abs(f[i])
        for k in range(first[q], first[q + 1]):
            x = signs[k, 0] * ax
            y = signs[k, 1] * fy
            b = min(int((x - lo[k]) * scale[k]), bins)
            if y > best[k, b] or (y == best[k, b] and x > best_x[k, b]):
                best[k, b] = y
                best_x[k, b] = x
    above = np.full((m, bins + 1), -np.inf)
    for k in range(m):
        run = -np.inf
        for b in range(bins, -1, -1):
            above[k, b] = run
            run = max(run, best[k, b])
    index = np.empty(n, dtype=np.int64)
    bits = np.empty(n, dtype=np.int64)
    count = 0
    for i in range(n):
        q = quadrant[i]
        ax = abs(a[i])
        fy = abs(f[i])
        mask = 0
        for k in range(first[q], first[q + 1]):
            x = signs[k, 0] * ax
            y = signs[k, 1] * fy
            b = min(int((x - lo[k]) * scale[k]), bins)
            if y >= above[k, b] and (x > best_x[k, b] or (x == best_x[k, b] and y == best[k, b])):
                mask |= 1 << k
        if mask:
            index[count] = i
            bits[count] = mask
            count += 1
    return index[:count].copy(), bits[:count].copy()
