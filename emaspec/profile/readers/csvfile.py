"""CSV and gzip-compressed CSV: pyarrow's streaming reader, and the stdlib path that locates every bad cell.

Quoting. A record is one line: a quoted field may hold commas and doubled quotes, never a
line break. A quote left open (``"cruise`` at row 428) would otherwise swallow every
following row into one cell, and pyarrow's block reader resynchronises at its next block
without a word, dropping rows. So the bytes pyarrow reads are watched as they go by (lines,
empty lines, quotes): its rows are taken only if there is one a non-empty line after the
header and the quotes pair up. Otherwise the stdlib csv module reads the file again (in
strict mode, skipping the rows already delivered) and refuses a record that spans lines as
``row N: unclosed quote``. Both paths give the same rows, with or without pyarrow.
"""

from __future__ import annotations

import csv
import gzip
import math
import zlib
from collections.abc import Iterator, Mapping
from contextlib import contextmanager

import numpy as np

from emaspec.profile.readers import arrow
from emaspec.profile.readers.base import ProfileError
from emaspec.profile.readers.validate import check_names, concatenated, distinct, label_problem, shown

CAREFUL_ROWS = 65_536  # rows per chunk of the stdlib csv path
# bytes per block of the streaming pyarrow CSV reader: the block and its columns stay under the
# 1 MiB mmap threshold, as a chunk's do (readers.base.CHUNK_ROWS; 16 MiB blocks cost 100-300 MB
# more peak RSS on 10 M rows, and a block of exactly 1 MiB was mapped afresh each time)
CSV_BLOCK = 960 << 10
# what a damaged gzip stream or file raises while it is read
_READ_ERRORS = (csv.Error, UnicodeDecodeError, OSError, EOFError, zlib.error)


@contextmanager
def _text(file: str, path: str):
    # utf-8-sig: a byte-order mark (spreadsheets write one) is not part of the first name
    try:
        if file.lower().endswith(".gz"):
            handle = gzip.open(path, "rt", encoding="utf-8-sig", newline="")
        else:
            handle = open(path, encoding="utf-8-sig", newline="")
    except OSError as exc:
        raise ProfileError(file, f"cannot read: {exc.strerror or exc}") from None
    try:
        yield handle
    finally:
        handle.close()


class _Watched:
    """The file's bytes (inflated for .gz) as pyarrow reads them, counting lines, empty lines and quotes."""

    def __init__(self, file: str, path: str) -> None:
        self.handle = gzip.open(path, "rb") if file.lower().endswith(".gz") else open(path, "rb")
        self.lines = self.empty = self.quotes = 0
        self.tail = b"\n"  # the previous bytes (a file starts as if after a line break)
        self.closed = False

    def read(self, size: int = -1) -> bytes:
        data = self.handle.read(size)
        if data:
            self.quotes += data.count(b'"')
            self.lines += data.count(b"\n")
            # an empty line: a line break right after another (a CR between them allowed)
            joined = np.frombuffer(self.tail[-2:] + data, dtype=np.uint8)
            breaks = joined == 10
            after = breaks[2:] & (breaks[1:-1] | ((joined[1:-1] == 13) & breaks[:-2]))
            self.empty += int(np.count_nonzero(after))
            self.tail = (self.tail + data)[-2:]
        return data

    def records(self) -> int:
        """The data rows a file of one record a line holds: non-empty lines less the header."""
        last = 0 if self.tail.endswith(b"\n") else 1  # a last line without its line break
        return self.lines + last - self.empty - 1

    def readable(self) -> bool:
        return True

    def seekable(self) -> bool:
        return False

    def close(self) -> None:
        self.closed = True
        self.handle.close()

    def __enter__(self) -> _Watched:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class _Mismatch(Exception):
    """pyarrow's rows are not one a line, or a quote is left open: the stdlib path decides."""


def _csv_header(file: str, path: str) -> list[str]:
    """The first non-blank record (blank lines are skipped, as pyarrow does)."""
    try:
        with _text(file, path) as handle:
            for record in csv.reader(handle, strict=True):
                if record:
                    if any("\n" in name or "\r" in name for name in record):
                        raise ProfileError(file, "unclosed quote in the header (a name runs past its line)")
                    return record
    except _READ_ERRORS as exc:
        raise ProfileError(file, f"cannot read the header: {exc}") from None
    raise ProfileError(file, "empty file: no header row")


def _csv_options(pa, columns: Mapping[str, str], missing: bool):
    types = {name: pa.float64() for role, name in columns.items() if role != "phase"}
    if "phase" in columns:
        types[columns["phase"]] = pa.dictionary(pa.int32(), pa.string())
    # no null markers: an empty cell or "NA" is an error to locate, not a silent NaN; a
    # multi-rate channel's empty cells (``missing``) are no sample of it
    return pa.csv.ConvertOptions(
        include_columns=distinct(columns.values()),
        column_types=types,
        null_values=[""] if missing else [],
        strings_can_be_null=missing,
        quoted_strings_can_be_null=False,
    )


def read_csv(file: str, path: str, columns: Mapping[str, str], root=None, missing: bool = False) -> dict:
    """The whole file, role -> array (CSV refers to no other file: ``root`` is the caller's check)."""
    parts = list(csv_stream(file, path, columns, None, root, missing))
    if not parts:
        return {role: np.array([], dtype=str if role == "phase" else np.float64) for role in columns}
    return concatenated(parts)


def csv_stream(
    file: str, path: str, columns: Mapping[str, str], chunk_rows, root=None, missing: bool = False
) -> Iterator[dict]:
    """Blocks of rows, role -> array; the last check of the fast path (one record a line) at its end.

    With ``missing``, an empty cell is no value (NaN; an empty phase label): a multi-rate channel's.
    """
    header = _csv_header(file, path)
    check_names(file, columns, header)
    pa = arrow.load()
    delivered, source = 0, None
    if pa is not None:
        try:
            with _Watched(file, path) as source:
                reader = pa.csv.open_csv(
                    source,
                    read_options=pa.csv.ReadOptions(block_size=CSV_BLOCK),
                    convert_options=_csv_options(pa, columns, missing),
                )
                for batch in reader:
                    part = arrow.columns_from(file, columns, batch, offset=delivered, missing=missing)
                    delivered += batch.num_rows
                    yield part
                if source.quotes % 2 or source.records() != delivered:
                    raise _Mismatch
            return
        except ProfileError:
            if source is not None and not source.quotes:
                raise  # no quote yet: every line was a record, pyarrow's place is the place
        except (_Mismatch, pa.ArrowException, *_READ_ERRORS):
            pass  # the careful path below finds the row and cell (or the quote), after the rows delivered
    yield from _csv_careful(file, path, header, columns, skip=delivered, missing=missing)


def _csv_careful(
    file: str, path: str, header: list[str], columns: Mapping[str, str], skip: int = 0, missing: bool = False
) -> Iterator[dict[str, np.ndarray]]:
    """The stdlib csv path: every record and cell checked, rows after ``skip`` delivered."""
    width = len(header)
    where = {role: header.index(name) for role, name in columns.items()}
    numeric = [(role, where[role], columns[role]) for role in columns if role != "phase"]
    good_labels: set[str] = set()
    buffers: dict[str, list] = {role: [] for role in columns}
    row = 0
    try:
        with _text(file, path) as handle:
            # strict: a quote left open at the end of the file is an error, not a cell to the end
            records = csv.reader(handle, strict=True)
            for record in records:
                if record:
                    break  # the header
            line = records.line_num
            for record in records:
                spanned, line = records.line_num - line > 1, records.line_num
                if not record:
                    continue
                row += 1
                if spanned:
                    # a quoted field ran over a line break: a quote left open swallows the rows after it
                    raise ProfileError(file, "unclosed quote (a quoted field runs past the end of its line)", row=row)
                if len(record) != width:
                    raise ProfileError(file, f"has {len(record)} fields, the header has {width}", row=row)
                if row <= skip:
                    continue
                for role, index, name in numeric:
                    cell = record[index]
                    buffers[role].append(math.nan if missing and cell == "" else _number(file, name, row, cell))
                if "phase" in where:
                    label = record[where["phase"]]
                    if label not in good_labels and not (missing and label == ""):
                        problem = label_problem(label)
                        if problem:
                            raise ProfileError(file, problem, columns["phase"], row)
                        good_labels.add(label)
                    buffers["phase"].append(label)
                if len(buffers["time"]) >= CAREFUL_ROWS:
                    yield _buffered(buffers)
                    buffers = {role: [] for role in columns}
    except _READ_ERRORS as exc:
        if isinstance(exc, csv.Error) and "unexpected end of data" in str(exc):
            raise ProfileError(
                file, "unclosed quote (a quoted field runs to the end of the file)", row=row + 1
            ) from None
        if isinstance(exc, csv.Error) and "field limit" in str(exc):
            message = f"a cell of more than {csv.field_size_limit()} characters (a quote left open?)"
            raise ProfileError(file, message, row=row + 1) from None
        raise ProfileError(file, f"cannot read: {exc}", row=row + 1) from None
    if row < skip:  # pragma: no cover - the watched counts and the strict parser agree on every file tried
        raise ProfileError(file, f"pyarrow read {skip} rows where the csv module reads {row}: write it again")
    if buffers["time"]:
        yield _buffered(buffers)


def _number(file: str, name: str, row: int, cell: str) -> float:
    # float() also takes '1_000' and non-ASCII digits, which no data file means (nor pyarrow)
    try:
        if "_" in cell or not cell.isascii():
            raise ValueError(cell)
        return float(cell)
    except ValueError:
        raise ProfileError(file, f"not a number: {shown(cell)}", name, row) from None


def _buffered(buffers: dict[str, list]) -> dict[str, np.ndarray]:
    return {
        role: np.array(values, dtype=str) if role == "phase" else np.array(values, dtype=np.float64)
        for role, values in buffers.items()
    }
