"""O(n) prefilter of the Pareto front of a large mission (C, emaspec/native/front.c, compiled when
the package is installed: emaspec.native; used only for large inputs).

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

from emaspec import native

_P, _I = native.PTR, native.I64
_LIB = native.load(
    "front",
    {
        "em_candidates": (_I, (_P, _P, _I, _I, _P)),  # x, y, n, bins, keep
        "em_quadrant_candidates": (_I, (_P, _P, _I, _I, _P, _P, _I, _P, _P)),  # a, f, n, bins, first, signs, m, out
    },
)
_ZERO_DIVISION, _NO_MEMORY = -1, -2  # what a kernel returns for numba's ZeroDivisionError, and for no memory


def _failed(status: int) -> None:
    if status == _ZERO_DIVISION:
        raise ZeroDivisionError("division by zero")
    if status == _NO_MEMORY:
        raise MemoryError("front prefilter: no memory for its bins")


def candidates(x, y, bins):
    """Whether each point (x_i, y_i) is kept (bool, n) by the binned test of the module docstring,
    over ``bins`` bins of x between its smallest and largest value (dropped: only dominated points).
    x, y of n >= 1 points (finite x; a NaN y is never kept)."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    n = x.shape[0]
    if x.ndim != 1 or y.shape != (n,):
        raise ValueError("candidates needs two 1-D arrays of one length")
    if n == 0:
        raise ValueError("zero-size array to reduction operation minimum which has no identity")
    bins = int(bins)
    if bins < 0:
        raise ValueError("negative dimensions not allowed")
    keep = np.empty(n, dtype=np.bool_)
    _failed(_LIB.em_candidates(native.ptr(x), native.ptr(y), n, bins, native.ptr(keep, "bool")))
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


def quadrant_candidates(a, f, bins, first, signs):
    """The points that may lie on any of the six fronts, and for each a bit set of those fronts.

    The binned test of ``candidates`` for each front over its own quadrant, in three passes
    over the points and no copy of them: the quadrants' |a| ranges (a front's x range is its
    quadrant's, or its negation), each bin's best point, the test. Like ``candidates`` it
    drops only points some other point dominates, so the exact sweep on what it keeps gives
    each front whole; returns (indices, bits): bit k set where the point is kept for front k.
    a [m/s^2 or rad/s^2] and f [N or N*m] of n points (finite a; a NaN in either: in no
    quadrant); first and signs as FIRST and SIGNS (x signs +-1).
    """
    a = np.ascontiguousarray(a, dtype=np.float64)
    f = np.ascontiguousarray(f, dtype=np.float64)
    first = np.ascontiguousarray(first, dtype=np.int64)
    signs = np.ascontiguousarray(signs, dtype=np.float64)
    n, m, bins = a.shape[0], signs.shape[0], int(bins)
    if a.ndim != 1 or f.shape != (n,):
        raise ValueError("quadrant_candidates needs two 1-D arrays of one length")
    if first.shape != (6,) or signs.shape != (m, 2) or not (0 <= first.min() and first.max() <= m < 63):
        raise ValueError("quadrant_candidates needs first of 6 front indices and signs of (sx, sy) per front")
    if not np.all(np.abs(signs[:, 0]) == 1.0) or bins < 0:
        raise ValueError("quadrant_candidates needs x signs of +-1 and bins >= 0")
    index = np.empty(n, dtype=np.int64)
    bits = np.empty(n, dtype=np.int64)
    count = _LIB.em_quadrant_candidates(
        native.ptr(a),
        native.ptr(f),
        n,
        bins,
        native.ptr(first, "int64"),
        native.ptr(signs),
        m,
        native.ptr(index, "int64"),
        native.ptr(bits, "int64"),
    )
    _failed(count)
    return index[:count].copy(), bits[:count].copy()
