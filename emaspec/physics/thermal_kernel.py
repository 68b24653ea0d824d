"""The thermal filters of many models over one series of block means in one compiled pass.

C twin (emaspec/native/thermal.c, compiled when the package is installed: emaspec.native) of
emaspec.physics.thermal.filter_block_means for the peak alone: each mode obeys
s <- a s + (1 - a) u over a whole block (a = exp(-h / tau)) and s <- s + c (u - s) over the
last, partial one (c = 1 - exp(-last / tau)); a model's output is sum w_i s_i, and its peak
the first largest output at a block end. The same recurrence as the vectorised one, summed
in order (equal to it to rounding).
"""

from __future__ import annotations

import numpy as np

from emaspec import native

_P, _I = native.PTR, native.I64
_LIB = native.load(
    "thermal",
    {
        # u, n, a, g, c, w, s, m, owner, models, whole, offset, peak, peak_index
        "em_modal_peaks": (_I, (_P, _I, _P, _P, _P, _P, _P, _I, _P, _I, _I, _I, _P, _P)),
    },
)


def modal_peaks(u, a, g, c, w, s, owner, models, whole, offset, peak, peak_index):
    """Filter ``u`` [N^2] (n block means, the first ``whole`` of full length) through every mode.

    a, g = 1 - a, c (the last block's gain), w [-]: per mode; s [N^2]: the modes' states, updated
    in place; owner: the model of each mode; peak [N^2], peak_index: per model, updated in
    place where a block end's output is strictly above it (the first occurrence kept), the
    index counted from ``offset`` (u a segment of a longer series, its states carried in s).
    s, peak (float64) and peak_index (int64) C-contiguous, as they are written in place.
    """
    u = np.ascontiguousarray(u, dtype=np.float64)
    m = np.shape(a)[0]
    a, g, c, w = (np.ascontiguousarray(v, dtype=np.float64) for v in (a, g, c, w))
    owner = np.ascontiguousarray(owner, dtype=np.int64)
    models = int(models)
    if u.ndim != 1 or any(v.shape != (m,) for v in (a, g, c, w, s, owner)):
        raise ValueError(f"modal_peaks needs a 1-D u and {m} entries a mode")
    if peak.shape != (models,) or peak_index.shape != (models,):
        raise ValueError(f"modal_peaks needs {models} peaks and indices")
    if m and not (0 <= owner.min() and owner.max() < models):
        raise ValueError(f"modal_peaks needs owners in 0 .. {models - 1}")
    status = _LIB.em_modal_peaks(
        native.ptr(u),
        u.size,
        native.ptr(a),
        native.ptr(g),
        native.ptr(c),
        native.ptr(w),
        native.ptr(s),
        m,
        native.ptr(owner, "int64"),
        models,
        int(whole),
        int(offset),
        native.ptr(peak),
        native.ptr(peak_index, "int64"),
    )
    if status < 0:
        raise MemoryError("modal_peaks: no memory for the models' outputs")
