"""pyarrow, imported on use, and its tables as numpy columns (shared by CSV and Parquet)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from emaspec.profile.readers.base import ProfileError
from emaspec.profile.readers.validate import Labels, checked_words, labels_from_codes


def load():
    """pyarrow with its compute, csv and parquet modules, or None when it is not installed."""
    # imported on use: it costs a fraction of a second at start-up and only some formats need it
    try:
        import pyarrow
        import pyarrow.compute
        import pyarrow.csv
        import pyarrow.parquet
    except ImportError:
        return None
    return pyarrow


def required(file: str, task: str):
    pa = load()
    if pa is None:
        raise ProfileError(file, f"{task} needs pyarrow, which is not installed (pip install 'emaspec[analysis]')")
    return pa


_NUMPY = {"double": np.float64, "int64": np.int64, "int32": np.int32, "int16": np.int16, "int8": np.int8}


def to_numpy(pa, column) -> np.ndarray:
    """A numpy array of a column; a view of its buffer for a number type without nulls.

    The view is taken here because pyarrow's own conversion imports pandas (0.4 s), even
    ``zero_copy_only`` for a float column.
    """
    if isinstance(column, pa.ChunkedArray):
        column = column.combine_chunks()
    dtype = _NUMPY.get(str(column.type))
    if dtype is not None and column.null_count == 0:
        data = column.buffers()[1]
        if data is None:  # no rows
            return np.empty(0, dtype=dtype)
        itemsize = np.dtype(dtype).itemsize
        return np.frombuffer(data, dtype=dtype, count=len(column), offset=column.offset * itemsize)
    return column.to_numpy(zero_copy_only=False)


def columns_from(file: str, columns: Mapping[str, str], table, offset: int, missing: bool = False) -> dict:
    """Role -> numpy array from a pyarrow Table or RecordBatch; ``offset`` rows came before.

    A null is an error, or with ``missing`` no value (NaN; an empty phase label).
    """
    pa = load()
    data = {}
    for role, name in columns.items():
        column = table.column(name)
        if column.null_count and missing and role == "phase" and not _is_number(pa, column.type):
            column = pa.compute.fill_null(pa.compute.cast(column, pa.string()), "")
        elif column.null_count and not missing:
            first = int(np.argmax(to_numpy(pa, pa.compute.is_null(column))))
            span = f"rows {offset + 1}-{offset + len(column)}"
            raise ProfileError(file, f"missing value (null; {column.null_count} in {span})", name, offset + first + 1)
        kind = column.type
        is_number = _is_number(pa, kind)
        if role == "phase" and is_number:
            whole = pa.types.is_integer(kind) and not column.null_count
            codes = column if whole else _floats(pa, column)
            data[role] = labels_from_codes(file, name, to_numpy(pa, codes), offset, missing)
        elif role == "phase":
            data[role] = labels(file, name, pa, column, offset, missing)
        elif is_number:
            try:
                data[role] = to_numpy(pa, _floats(pa, column))
            except pa.ArrowException as exc:
                raise ProfileError(file, f"cannot convert to float64: {exc}", name) from None
        else:
            raise ProfileError(file, f"has type {kind}, not a number", name)
    return data


def _floats(pa, column):
    """A column cast to float64, a null (a multi-rate channel's padding) as NaN: the buffer view stays."""
    column = pa.compute.cast(column, pa.float64())
    return pa.compute.fill_null(column, float("nan")) if column.null_count else column


def _is_number(pa, kind) -> bool:
    return pa.types.is_integer(kind) or pa.types.is_floating(kind) or pa.types.is_decimal(kind)


def labels(file: str, name: str, pa, column, offset: int, missing: bool = False) -> Labels:
    """Phase labels from a string or dictionary column: its dictionary, checked once per distinct label,
    and the row codes (the stream codes them into its Phases, validate.Phases)."""
    kind = column.type
    if isinstance(column, pa.ChunkedArray):
        column = column.combine_chunks()
    if not pa.types.is_dictionary(kind):
        if not (pa.types.is_string(kind) or pa.types.is_large_string(kind)):
            raise ProfileError(file, f"has type {kind}: phase labels must be strings or integer codes", name)
        column = pa.compute.dictionary_encode(column)
    elif not (pa.types.is_string(kind.value_type) or pa.types.is_large_string(kind.value_type)):
        raise ProfileError(file, f"has type {kind}: phase labels must be strings or integer codes", name)
    # labels repeat: the few distinct ones are checked, the rows stay codes (no string per row)
    words = column.dictionary.to_pylist()
    codes = to_numpy(pa, column.indices)
    return checked_words(file, name, words, codes, offset, missing)
