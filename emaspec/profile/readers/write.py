"""Writing profiles (CSV, Parquet): whole or not at all."""

from __future__ import annotations

import csv
import gzip
import os
import uuid
from collections.abc import Mapping
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from emaspec.fileio import short_name
from emaspec.profile.readers import arrow
from emaspec.profile.readers.base import ProfileError


def write_csv(path: str | os.PathLike, profile_columns: Mapping[str, np.ndarray]) -> None:
    """Write columns name -> 1-D array (numbers or str) as a CSV file with a header row.

    ``.csv.gz`` is gzip compressed. Floats are written in their shortest round-trip form, so
    reading the file back gives the same float64 values. The file appears whole or not at all.
    """
    file = os.fspath(path)
    table = _columns_to_write(file, profile_columns)
    pa = arrow.load()
    with _replacing(file) as tmp:
        if pa is not None:
            compression = "gzip" if file.lower().endswith(".gz") else None
            with pa.output_stream(tmp, compression=compression) as stream:
                pa.csv.write_csv(pa.table(table), stream)
        else:
            _write_csv_stdlib(tmp, file.lower().endswith(".gz"), table)


def write_parquet(path: str | os.PathLike, profile_columns: Mapping[str, np.ndarray]) -> None:
    """Write columns name -> 1-D array (numbers or str) as a Parquet file (needs pyarrow).

    The file appears whole or not at all.
    """
    file = os.fspath(path)
    table = _columns_to_write(file, profile_columns)
    pa = arrow.required(file, "writing Parquet")
    with _replacing(file) as tmp:
        pa.parquet.write_table(pa.table(table), tmp)


def _write_csv_stdlib(tmp: str, compressed: bool, table: dict[str, np.ndarray]) -> None:
    opener = gzip.open if compressed else open
    with opener(tmp, "wt", encoding="utf-8", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(list(table))
        # tolist() gives Python floats, whose str() is the shortest round-trip form
        writer.writerows(zip(*(values.tolist() for values in table.values()), strict=True))


def _columns_to_write(file: str, profile_columns: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    if not profile_columns:
        raise ProfileError(file, "nothing to write: no columns")
    table: dict[str, np.ndarray] = {}
    rows = None
    for name, values in profile_columns.items():
        if not isinstance(name, str) or not name:
            raise ProfileError(file, f"a column name must be a non-empty string, not {name!r}")
        values = np.asarray(values)
        if values.ndim != 1:
            raise ProfileError(file, f"must be 1-D, not of shape {values.shape}", name)
        if values.dtype.kind in "OS":
            values = values.astype(str)
        if values.dtype.kind not in "biufU":
            raise ProfileError(file, f"cannot write values of type {values.dtype}", name)
        if rows is not None and values.size != rows:
            raise ProfileError(file, f"has {values.size} rows, the first column has {rows}", name)
        rows = values.size
        table[name] = values
    return table


@contextmanager
def _replacing(file: str):
    """A temporary path in the file's folder, renamed onto ``file`` when the block succeeds."""
    target = Path(file)
    # fits NAME_MAX whenever the profile's own name does (38 bytes more: shortened, as fileio does)
    tmp = target.with_name(f".{short_name(target.name, 2 + 32 + 4)}.{uuid.uuid4().hex}.tmp")
    try:
        # 0o666 through the umask, as a plain write would create it; an existing file keeps its mode
        os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
        if target.exists():
            os.chmod(tmp, target.stat().st_mode & 0o777)
    except OSError as exc:
        raise ProfileError(file, f"cannot write: {exc.strerror}") from None
    try:
        yield str(tmp)
        os.replace(tmp, target)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise ProfileError(file, f"cannot write: {exc}") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
