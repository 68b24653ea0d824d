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
and row where they apply. Nothing is repaired silently (what is dropped is counted).

1. the file exists, has a known extension and can be read; with a ``root``, it and every file
   it refers to lie inside that folder (symlinks and ``..`` resolved); every mapped column
   exists (the message lists the available ones and a close match); columns have the same
   length; what a file declares it holds fits in memory (MAX_WHOLE_BYTES for a whole read,
   MAX_CHUNK_BYTES for one HDF5 chunk or Parquet row group) before it is read;
2. numeric cells parse (CSV: the row and the cell's text) and are finite after scaling;
   phase labels match LABEL_PATTERN (a name of 1-64 letters, digits, _ . + -), checked once
   per distinct label;
3. the time base (emaspec.profile.readers.clock, with ``Sampling``): at least two samples;
   time increasing; a repeated time dropped when its sample repeats every value
   (``duplicates: drop-exact``, counted) else refused; no gap (a step over GAP_FACTOR median
   steps); uniform sampling: every step within ``jitter`` (default JITTER, 0.2) of the
   record's step h, the mean of its first STEP_WINDOW steps, and the rate steady
   (RATE_TOLERANCE). With ``resample``, the steps may vary up to ``max_gap`` and every
   channel is interpolated onto t0 + k resample;
4. multi-rate channels and segments (emaspec.profile.readers.align): each clock checked as
   above, the channels interpolated onto the record's grid; segments joined in order, each
   joint checked as any step.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Mapping, Sequence

from emaspec.profile.readers import csvfile, hdf5, matlab, parquet
from emaspec.profile.readers import validate as v
from emaspec.profile.readers.align import RecordStats, RecordStream
from emaspec.profile.readers.base import (
    CHUNK_ROWS,
    DUPLICATES,
    EXTENSIONS,
    GAP_FACTOR,
    JITTER,
    MAX_GAP,
    MAX_RESAMPLED,
    NUMERIC_ROLES,
    RATE_TOLERANCE,
    REQUIRED_ROLES,
    ROLES,
    STEP_WINDOW,
    Profile,
    ProfileError,
    Sampling,
)
from emaspec.profile.readers.write import write_csv, write_parquet


def read_profile(
    path: str | os.PathLike | Sequence[str | os.PathLike],
    columns: Mapping[str, str],
    scale: Mapping[str, float] | None = None,
    sampling: Sampling | None = None,
    root: str | os.PathLike | None = None,
) -> Profile:
    """Read, scale and check a mission profile whole (see the module docstring for formats and checks).

    path: the file, or the segments of one record in order (joined). columns: role -> column
    name in the file, roles from ROLES; time, position, load required. scale: role ->
    multiplicative factor to SI (e.g. {"position": 1e-3} for mm); default 1.0. sampling: the
    time base's options (base.Sampling: duplicates, jitter, resample [s], max_gap [s],
    multirate); default Sampling(). root: the folder the data must come from (the spec's
    folder): the file, once its symlinks and ``..`` are resolved, and every file an HDF5 file
    links to (external links, external storage, virtual-dataset sources) must lie inside it.
    None reads from anywhere.
    """
    files, columns, factors, sampling = _arguments(path, columns, scale, sampling)
    located = _located(files, root)
    before = [v.fingerprint(real) for _, real in located]
    digests = [v.sha256(real) for _, real in located]
    stream = RecordStream(located, columns, factors, None, sampling, _source(root, whole=True))
    parts = list(stream)
    if [v.fingerprint(real) for _, real in located] != before:
        raise ProfileError(files[0], "the file changed while it was read")
    data = {role: v.frozen(values) for role, values in v.concatenated(parts).items()}
    if len(files) == 1:
        digest = digests[0]
    else:
        digest = hashlib.sha256("".join(f"{d}  {f}\n" for d, f in zip(digests, files, strict=True)).encode())
        digest = digest.hexdigest()
    return Profile(
        file=files[0] if len(files) == 1 else " + ".join(files),
        sha256=digest,
        time=data["time"],
        position=data["position"],
        load=data["load"],
        q=data.get("q"),
        alpha=data.get("alpha"),
        phase=None if "phase" not in data else v.frozen(stream.phases.strings(data["phase"])),
        step=float(stream.stats.step),
        resampled=sampling.resample is not None,
        stats=stream.stats,
    )


def iter_chunks(
    path: str | os.PathLike | Sequence[str | os.PathLike],
    columns: Mapping[str, str],
    scale: Mapping[str, float] | None = None,
    chunk_rows: int = CHUNK_ROWS,
    sampling: Sampling | None = None,
    root: str | os.PathLike | None = None,
) -> RecordStream:
    """Stream a profile as dicts role -> array of ``chunk_rows`` rows (fewer where samples are dropped,
    at a segment's end, and the last chunk).

    Parquet is read batch by batch, CSV block by block (pyarrow), HDF5 (and MAT v7.3) slice by
    slice; MAT v5 is read whole and sliced (scipy reads a variable whole). The checks of
    :func:`read_profile` run chunk by chunk with global row numbers, carried across chunk
    boundaries, to the same results whatever the chunk size (the record's step is that of its
    first STEP_WINDOW steps either way); resampling streams too. Arguments are checked on the
    call, the data while iterating; the RecordStream's ``stats`` fill in as it goes. ``root``
    and ``sampling`` as in read_profile. Phase labels stream as int32 codes of the stream's
    ``phases`` (validate.Phases: ``phases.word(code)``, ``phases.strings(codes)``; -1 no label).
    """
    files, columns, factors, sampling = _arguments(path, columns, scale, sampling)
    if isinstance(chunk_rows, bool) or not isinstance(chunk_rows, int) or chunk_rows < 2:
        raise ProfileError(files[0], f"chunk_rows must be an integer >= 2, not {chunk_rows!r}")
    return RecordStream(_located(files, root), columns, factors, chunk_rows, sampling, _source(root, whole=False))


def _arguments(path, columns, scale, sampling):
    paths = [path] if isinstance(path, str | os.PathLike) else list(path)
    files = [os.fspath(p) for p in paths]
    if not files:
        raise ProfileError("", "no file: give a file, or the segments of a record")
    v.check_columns(files[0], columns)
    factors = v.check_scale(files[0], columns, scale)
    sampling = v.check_sampling(files[0], columns, sampling)
    for file in files:
        v.format_of(file)
    return files, dict(columns), factors, sampling


def _located(files: list[str], root) -> list[tuple[str, str]]:
    out = []
    for file in files:
        real = v.located(file, root)
        v.check_file(file, real)
        out.append((file, real))
    return out


def _source(root, whole: bool):
    """source(file, real path, columns, chunk_rows, missing) -> parts of one clock's columns of one file."""

    def source(file: str, real: str, columns: Mapping[str, str], chunk_rows, missing: bool):
        kind = v.format_of(file)
        if whole:
            yield _READERS[kind](file, real, columns, root, missing=missing)
        else:
            yield from _SOURCES[kind](file, real, columns, chunk_rows, root, missing=missing)

    return source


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
    "CHUNK_ROWS",
    "DUPLICATES",
    "EXTENSIONS",
    "GAP_FACTOR",
    "JITTER",
    "MAX_GAP",
    "MAX_RESAMPLED",
    "NUMERIC_ROLES",
    "RATE_TOLERANCE",
    "REQUIRED_ROLES",
    "ROLES",
    "STEP_WINDOW",
    "Profile",
    "ProfileError",
    "RecordStats",
    "RecordStream",
    "Sampling",
    "iter_chunks",
    "read_profile",
    "write_csv",
    "write_parquet",
]
