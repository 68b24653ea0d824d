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
