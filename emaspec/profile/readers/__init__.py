"""Reading mission profiles: recorded or simulated time series of an actuator or a hinge.

A mission profile (paper sections 1 and 3: "load and displacement transient history must be
recorded as specific mission profiles") is a table of samples: time, position and load, and
optionally the dynamic pressure q, the angle of attack alpha and a flight-phase label. This
module reads such a table from a file, scales it to SI and checks it, so that the analyses
downstream can rely on a finite, strictly increasing, uniformly sampled time base.

Formats, chosen by the file's extension:

- ``.csv``, ``.csv.gz``: a header row, then one row per sample, comma separated (gzip by
  extension). Parsed by ``pyarrow.csv`` when pyarrow is installed; when that fast path fails
  (or pyarrow is missing) the stdlib csv module re-reads the file to find the exact row and
  cell, or to read it when only the fast parser objected. A quoted field never spans lines:
  a quote left open is ``row N: unclosed quote`` on both paths (see ``csvfile``).
- ``.parquet``: one column per name (needs pyarrow).
- ``.mat``: MATLAB v5 (and v4) through scipy.io.loadmat; each column is a variable, a vector
  (N, N×1 or 1×N) named like the column. A phase column may be a cell array of strings, a char
  matrix (one row per sample, space padded) or integer codes. MATLAB v7.3 files (HDF5 inside,
  found by the HDF5 signature) are read with h5py: numeric variables only, so phase labels
  must then be integer codes.
- ``.h5``, ``.hdf5``: one 1-D dataset per column name, which may be a path ``group/name``. A
  phase dataset may hold strings or integer codes. External links, external raw storage and
  virtual datasets are followed only after checking where they lead (see ``hdf5``).

Row numbers in errors are 1-based data rows: row 1 is the first sample (in a CSV file, the
first record after the header; blank lines are skipped and not counted, as the parser does).
A step is reported at the row of its later sample.

Checks, in this order; each failure is a :class:`ProfileError` naming the file, and the column
and row where they apply. Nothing is repaired silently.

1. the file exists, has a known extension and can be read; with a ``root``, it and every file
   it refers to lie inside that folder (symlinks and ``..`` resolved); every mapped column
   exists (the message lists the available ones and a close match); columns have the same
   length; what a file declares it holds fits in memory (MAX_WHOLE_BYTES for a whole read,
   MAX_CHUNK_BYTES for one HDF5 chunk or Parquet row group) before it is read;
2. numeric cells parse (CSV: the row and the cell's text) and are finite after scaling;
   phase labels match LABEL_PATTERN (a name of 1-64 letters, digits, _ . + -), checked once
   per distinct label;
3. at least two rows; time strictly increasing (no decrease, no duplicate);
4. no gap: no step larger than ``max_gap`` times the median step;
5. uniform sampling: every step within a relative 1e-6 of the median step, unless
   ``resample_step`` is given, in which case the profile is interpolated onto a uniform grid.

The package has one module a format (``csvfile``, ``parquet``, ``matlab``, ``hdf5``), the
checks they share (``validate``), pyarrow's glue (``arrow``) and the writers (``write``).
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator, Mapping

import numpy as np

from emaspec.profile.readers import csvfile, hdf5, matlab, parquet
from emaspec.profile.readers import validate as v
from emaspec.profile.readers.base import (
    EXTENSIONS,
    MAX_RESAMPLED,
    NUMERIC_ROLES,
    REQUIRED_ROLES,
    ROLES,
    UNIFORM_TOLERANCE,
    Profile,
    ProfileError,
)
from emaspec.profile.readers.write import write_csv, write_parquet


def read_profile(
    path: str | os.PathLike,
    columns: Mapping[str, str],
    scale: Mapping[str, float] | None = None,
    resample_step: float | None = None,
    max_gap: float = 1.5,
    root: str | os.PathLike | None = None,
) -> Profile:
    """Read, scale and check a mission profile (see the module docstring for formats and checks).

    columns: role -> column name in the file, roles from ROLES; time, position, load required.
    scale: role -> multiplicative factor to SI (e.g. {"position": 1e-3} for mm); default 1.0.
    resample_step [s]: when given, interpolate linearly onto t0 + k * resample_step (the
    labels of phase take the nearest earlier sample), even if the file is already uniform.
    max_gap [-]: a step larger than max_gap times the median step is an error.
    root: the folder the data must come from (the spec's folder): the file, once its symlinks
    and ``..`` are resolved, and every file an HDF5 file links to (external links, external
    storage, virtual-dataset sources) must lie inside it. None reads from anywhere.
    """
    file = os.fspath(path)
    v.check_columns(file, columns)
    factors = v.check_scale(file, columns, scale)
    v.check_max_gap(file, max_gap)
    if resample_step is not None and not (v.is_number(resample_step) and 0.0 < resample_step < math.inf):
        raise ProfileError(file, f"resample_step must be a positive number of seconds, not {resample_step!r}")
    reader = _READERS[v.format_of(file)]
    real = v.located(file, root)
    v.check_file(file, real)
    before = v.fingerprint(real)
    digest = v.sha256(real)
    data = v.scaled(reader(file, real, columns, root), factors)
    if v.fingerprint(real) != before:
        raise ProfileError(file, "the file changed while it was read")
    v.check_values(file, columns, data, offset=0)
    time = data["time"]
    v.check_rows(file, time.size)
    steps = v.check_time(file, columns["time"], time, row0=1)
    median = float(np.median(steps))
    v.check_gaps(file, columns["time"], steps, row0=1, reference=median, max_gap=max_gap)
    if resample_step is None:
        v.check_uniform(file, columns["time"], steps, row0=1, reference=median)
        step = float(time[-1] - time[0]) / (time.size - 1)
    else:
        data = v.resampled(file, data, float(resample_step))
        step = float(resample_step)
    data = {role: v.frozen(values) for role, values in data.items()}
    return Profile(
        file=file,
        sha256=digest,
        time=data["time"],
        position=data["position"],
        load=data["load"],
        q=data.get("q"),
        alpha=data.get("alpha"),
        phase=data.get("phase"),
        step=step,
        resampled=resample_step is not None,
    )


def iter_chunks(
    path: str | os.PathLike,
    columns: Mapping[str, str],
    scale: Mapping[str, float] | None = None,
    chunk_rows: int = 1_000_000,
    max_gap: float = 1.5,
    root: str | os.PathLike | None = None,
) -> Iterator[dict[str, np.ndarray]]:
    """Stream a profile as dicts role -> array of ``chunk_rows`` rows (the last may be shorter).

    Parquet is read batch by batch, CSV block by block (pyarrow), HDF5 (and MAT v7.3) slice by
    slice; MAT v5 is read whole and sliced (scipy reads a variable whole). The checks of
    :func:`read_profile` run chunk by chunk with global row numbers, carried across chunk
    boundaries (the first step of a chunk is from the last sample
    of the previous one). Differences, since a stream cannot look ahead: the median step of
    the gap and uniformity checks is that of the first chunk (the same for a uniform profile);
    counts of bad values and the worst non-uniform step are those of the failing chunk; there
    is no resampling, so a non-uniform profile is an error. Arguments are checked on the call,
    the data while iterating. ``root`` as in read_profile.
    """
    file = os.fspath(path)
    v.check_columns(file, columns)
    factors = v.check_scale(file, columns, scale)
    v.check_max_gap(file, max_gap)
    if isinstance(chunk_rows, bool) or not isinstance(chunk_rows, int) or chunk_rows < 2:
        raise ProfileError(file, f"chunk_rows must be an integer >= 2, not {chunk_rows!r}")
    source = _SOURCES[v.format_of(file)]
    real = v.located(file, root)
    v.check_file(file, real)
    parts = source(file, real, columns, chunk_rows, root)
    return v.checked_stream(file, columns, factors, parts, chunk_rows, max_gap)


# reader(file as named in messages, real path to open, columns, root) -> role -> array
_READERS = {"csv": csvfile.read_csv, "parquet": parquet.read_parquet, "mat": matlab.read_mat, "hdf5": hdf5.read_hdf5}
# source(file, real path, columns, chunk_rows, root) -> iterator of role -> array
_SOURCES = {
    "csv": csvfile.csv_stream,
    "parquet": parquet.parquet_stream,
    "mat": matlab.mat_stream,
    "hdf5": hdf5.hdf5_stream,
}

__all__ = [
    "EXTENSIONS",
    "MAX_RESAMPLED",
    "NUMERIC_ROLES",
    "REQUIRED_ROLES",
    "ROLES",
    "UNIFORM_TOLERANCE",
    "Profile",
    "ProfileError",
    "iter_chunks",
    "read_profile",
    "write_csv",
    "write_parquet",
]
