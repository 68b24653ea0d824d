"""The thermal filters of many models over one series of block means in one compiled pass.

numba twin of emaspec.physics.thermal.filter_block_means for the peak alone: each mode obeys
s <- a s + (1 - a) u over a whole block (a = exp(-h / tau)) and s <- s + c (u - s) over the
last, partial one (c = 1 - exp(-last / tau)); a model's output is sum w_i s_i, and its peak
the first largest output at a block end. The same recurrence as the vectorised one, summed
in order (equal to it to rounding).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def modal_peaks(u, a, g, c, w, s, owner, models, whole, offset, peak, peak_index):  # pragma: no cover - compiled
    """Filter ``u`` [N^2] (n block means, the first ``whole`` of full length) through every mode.

    a, g = 1 - a, c (the last block's gain), w [-]: per mode; s [N^2]: the modes' states, updated
    in place; owner: the model of each mode; peak [N^2], peak_index: per model, updated in
    place where a block end's output is strictly above it (the first occurrence kept), the
    index counted from ``offset`` (u a segment of a longer series, its states carried in s).
    """
    n = u.size
    m = a.size
    y = np.zeros(models)
    for k in range(n):
        for i in range(models):
            y[i] = 0.0
        uk = u[k]
        if k < whole:
            for j in range(m):
                s[j] = a[j] * s[j] + g[j] * uk
                y[owner[j]] += w[j] * s[j]
        else:
            for j in range(m):
                s[j] += c[j] * (uk - s[j])
                y[owner[j]] += w[j] * s[j]
        for i in range(models):
            if y[i] > peak[i]:
                peak[i] = y[i]
                peak_index[i] = offset + k
