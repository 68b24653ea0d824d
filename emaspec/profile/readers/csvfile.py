"""CSV and gzip-compressed CSV: pyarrow's streaming reader, and the stdlib path that locates every bad cell."""

from __future__ import annotations

import csv
import gzip
from collections.abc import Iterator, Mapping
from contextlib import contextmanager

import numpy as np

from emaspec.profile.readers import arrow
from emaspec.profile.readers.base import ProfileError
from emaspec.profile.readers.validate import check_names, concatenated, distinct

CAREFUL_ROWS = 65_536  # rows per chunk of the stdlib csv path
CSV_BLOCK = 16 << 20  # bytes per block of the streaming pyarrow CSV reader


@contextmanager
def _text(file: str):
    # utf-8-sig: a byte-order mark (spreadsheets write one) is not part of the first name
    if file.lower().endswith(".gz"):
        handle = gzip.open(file, "rt", encoding="utf-8-sig", newline="")
    else:
        handle = open(file, encoding="utf-8-sig", newline="")
    try:
        yield handle
    finally:
        handle.close()


def _csv_header(file: str) -> list[str]:
    """The first non-blank record (blank lines are skipped, as pyarrow does)."""
    try:
        with _text(file) as handle:
            for record in csv.reader(handle):
                if record:
                    return record
    except (csv.Error, UnicodeDecodeError, OSError, EOFError) as exc:
        raise ProfileError(file, f"cannot read the header: {exc}") from None
    raise ProfileError(file, "empty file: no header row")


def _csv_convert_options(pa, columns: Mapping[str, str]):
    types = {name: pa.float64() for role, name in columns.items() if role != "phase"}
    if "phase" in columns:
        types[columns["phase"]] = pa.string()
    # no null markers: an empty cell or "NA" is an error to locate, not a silent NaN
    return pa.csv.ConvertOptions(
        include_columns=distinct(columns.values()),
        column_types=types,
        null_values=[],
        strings_can_be_null=False,
        quoted_strings_can_be_null=False,
    )


def input_stream(pa, file: str):
    return pa.input_stream(file, compression="gzip" if file.lower().endswith(".gz") else None)


def read_csv(file: str, columns: Mapping[str, str]) -> dict[str, np.ndarray]:
    header = _csv_header(file)
    check_names(file, columns, header)
    pa = arrow.load()
    if pa is not None:
        try:
            with input_stream(pa, file) as stream:
                table = pa.csv.read_csv(stream, convert_options=_csv_convert_options(pa, columns))
        except (pa.ArrowException, OSError):
            pass  # the careful path below finds the row and cell, or reads what pyarrow would not
        else:
            return arrow.columns_from(file, columns, table, offset=0)
    parts = list(_csv_careful(file, header, columns))
    if not parts:
        return {role: np.array([], dtype=str if role == "phase" else np.float64) for role in columns}
    return concatenated(parts)


def csv_stream(file: str, columns: Mapping[str, str], chunk_rows: int) -> Iterator[dict[str, np.ndarray]]:
    header = _csv_header(file)
    check_names(file, columns, header)
    pa = arrow.load()
    delivered = 0
    if pa is not None:
        try:
            with input_stream(pa, file) as stream:
                reader = pa.csv.open_csv(
                    stream,
                    read_options=pa.csv.ReadOptions(block_size=CSV_BLOCK),
                    convert_options=_csv_convert_options(pa, columns),
                )
                for batch in reader:
                    part = arrow.columns_from(file, columns, batch, offset=delivered)
                    delivered += batch.num_rows
                    yield part
            return
        except (pa.ArrowException, OSError):
            pass  # continue with the careful path after the rows already delivered
    yield from _csv_careful(file, header, columns, skip=delivered)


def _csv_careful(
    file: str, header: list[str], columns: Mapping[str, str], skip: int = 0
) -> Iterator[dict[str, np.ndarray]]:
    """The stdlib csv path: every record and cell checked, rows after ``skip`` delivered."""
    width = len(header)
    where = {role: header.index(name) for role, name in columns.items()}
    numeric = [(role, where[role], columns[role]) for role in columns if role != "phase"]
    buffers: dict[str, list] = {role: [] for role in columns}
    row = 0
    try:
        with _text(file) as handle:
            records = csv.reader(handle)
            for record in records:
                if record:
                    break  # the header
            for record in records:
                if not record:
                    continue
                row += 1
                if len(record) != width:
                    raise ProfileError(file, f"has {len(record)} fields, the header has {width}", row=row)
                if row <= skip:
                    continue
                for role, index, name in numeric:
                    buffers[role].append(_number(file, name, row, record[index]))
                if "phase" in where:
                    buffers["phase"].append(record[where["phase"]])
                if len(buffers["time"]) >= CAREFUL_ROWS:
                    yield _buffered(buffers)
                    buffers = {role: [] for role in columns}
    except (csv.Error, UnicodeDecodeError, OSError, EOFError) as exc:
        raise ProfileError(file, f"cannot read: {exc}", row=row + 1) from None
    if buffers["time"]:
        yield _buffered(buffers)


def _number(file: str, name: str, row: int, cell: str) -> float:
    # float() also takes '1_000' and non-ASCII digits, which no data file means (nor pyarrow)
    try:
        if "_" in cell or not cell.isascii():
            raise ValueError(cell)
        return float(cell)
    except ValueError:
        raise ProfileError(file, f"not a number: {cell!r}", name, row) from None


def _buffered(buffers: dict[str, list]) -> dict[str, np.ndarray]:
    return {
        role: np.array(values, dtype=str) if role == "phase" else np.array(values, dtype=np.float64)
        for role, values in buffers.items()
    }
