"""Checks shared by every format: arguments, the file, values, time base, and the checked stream.

Row numbers are 1-based data rows; each failure is a ProfileError naming the file, and the
column and row where they apply. Nothing is repaired silently.
"""

from __future__ import annotations

import difflib
import hashlib
import math
import os
import re
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import NamedTuple

import numpy as np

from emaspec.fileio import PathProblem, is_within, real_path
from emaspec.profile.readers.base import (
    DUPLICATES,
    EXTENSIONS,
    LABEL_PATTERN,
    MAX_LABEL,
    MAX_WHOLE_BYTES,
    MIN_RESAMPLE,
    NUMERIC_ROLES,
    REQUIRED_ROLES,
    ROLES,
    ProfileError,
    Sampling,
)
from emaspec.units import MAGNITUDE

_LISTED = 40  # available columns named in a "missing column" message
_SHOWN = 40  # characters of a cell's text quoted in a message
_LABEL_RE = re.compile(LABEL_PATTERN)


# ---- arguments and the file ----------------------------------------------------------------


def check_columns(file: str, columns: Mapping[str, str]) -> None:
    if not isinstance(columns, Mapping):
        raise ProfileError(file, f"columns must map roles to column names, not {type(columns).__name__}")
    unknown = [role for role in columns if role not in ROLES]
    if unknown:
        raise ProfileError(
            file, f"unknown role(s) {', '.join(map(repr, unknown))} in columns; roles: {', '.join(ROLES)}"
        )
    missing = [role for role in REQUIRED_ROLES if role not in columns]
    if missing:
        raise ProfileError(file, f"columns must give a column for {', '.join(missing)}")
    for role, name in columns.items():
        if not isinstance(name, str) or not name:
            raise ProfileError(file, f"the column of {role} must be a non-empty name, not {name!r}")


def check_scale(file: str, columns: Mapping[str, str], scale: Mapping[str, float] | None) -> dict[str, float]:
    factors = dict.fromkeys(NUMERIC_ROLES, 1.0)
    for role, factor in (scale or {}).items():
        if role not in NUMERIC_ROLES:
            raise ProfileError(file, f"scale: {role!r} is not a numeric role ({', '.join(NUMERIC_ROLES)})")
        if not (is_number(factor) and math.isfinite(factor) and factor != 0.0):
            raise ProfileError(file, f"scale: the factor of {role} must be a finite non-zero number, not {factor!r}")
        if role == "time" and factor < 0.0:
            raise ProfileError(file, f"scale: the factor of time must be positive, not {factor!r}")
        if role not in columns:
            raise ProfileError(file, f"scale: {role} has a factor but no column")
        factors[role] = float(factor)
    return factors


def check_sampling(file: str, columns: Mapping[str, str], sampling: Sampling | None) -> Sampling:
    """The Sampling options checked (base.Sampling); None is the defaults."""
    s = Sampling() if sampling is None else sampling
    if s.duplicates not in DUPLICATES:
        raise ProfileError(file, f"duplicates must be one of {', '.join(DUPLICATES)}, not {s.duplicates!r}")
    tolerances = [v for _, v in s.tolerance] + ([s.relative] if s.relative is not None else [])
    if not all(is_number(v) and 0.0 <= v < math.inf for v in tolerances):
        raise ProfileError(file, "a duplicate tolerance must be a finite number at least 0")
    if tolerances and s.duplicates != "drop-exact":
        raise ProfileError(file, "a duplicate tolerance is drop-exact's: give duplicates: drop-exact")
    if not (is_number(s.jitter) and 0.0 <= s.jitter <= 1.0):
        raise ProfileError(file, f"jitter must be a share of the step from 0 to 1, not {s.jitter!r}")
    for name in ("resample", "max_gap"):
        value = getattr(s, name)
        if value is not None and not (is_number(value) and 0.0 < value < math.inf):
            raise ProfileError(file, f"{name} must be a positive number of seconds, not {value!r}")
    if s.max_gap is not None and s.resample is None:
        raise ProfileError(file, "max_gap is the longest hole resample interpolates across: give resample too")
    if s.resample is not None and s.resample < MIN_RESAMPLE * (1 - 1e-9):  # "10 us" parses a hair under
        raise ProfileError(
            file,
            f"resample {s.resample:.6g} s is finer than {MIN_RESAMPLE:g} s, the step of 100 kHz (the highest rate"
            " a record is read at): give a longer one",
        )
    for role, time in s.multirate:
        if role not in columns or role == "time":
            raise ProfileError(file, f"multirate: {role!r} is not a mapped channel ({', '.join(columns)})")
        if not isinstance(time, str) or not time:
            raise ProfileError(file, f"multirate: the time column of {role} must be a non-empty name, not {time!r}")
        if time == columns[role]:
            raise ProfileError(file, f"multirate: {role}'s time column is its own column '{time}'", time)
    return s


def is_number(value) -> bool:
    return isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool)


def format_of(file: str) -> str:
    name = Path(file).name.lower()
    for extension, kind in ((".csv.gz", "csv"), (".csv", "csv"), (".parquet", "parquet"), (".mat", "mat")):
        if name.endswith(extension):
            return kind
    if name.endswith((".h5", ".hdf5")):
        return "hdf5"
    raise ProfileError(file, f"unknown file type; supported extensions: {', '.join(EXTENSIONS)}")


def located(file: str, root: str | os.PathLike | None) -> str:
    """The real path to open (symlinks and ``..`` resolved), inside ``root`` unless it is None.

    The file is then opened by this path, so a symlink changed after the check is not followed.
    """
    try:
        real = real_path(file)
    except PathProblem as exc:
        raise ProfileError(file, str(exc)) from None
    if root is not None:
        top = real_path(root)
        if not is_within(real, top):
            raise ProfileError(file, f"resolves to {real}, outside the folder {top} (use --allow-outside to read it)")
    return os.fspath(real)


def inside(file: str, target: str, root, what: str, column: str | None = None, written: str | None = None) -> str:
    """A file another one refers to (an HDF5 link, storage or source): real, inside ``root``, a regular file.

    ``written`` is the name as the referring file gives it (for messages; default ``target``).
    """
    written = target if written is None else written
    try:
        real = real_path(target)
    except PathProblem as exc:
        raise ProfileError(file, f"{what} {written}: {exc}", column) from None
    if root is not None and not is_within(real, real_path(root)):
        message = f"{what} {written} is outside the folder {real_path(root)} (use --allow-outside to read it)"
        raise ProfileError(file, message, column)
    if not real.is_file():
        message = f"{what} {written} is {'not a regular file' if real.exists() else 'not found'} (looked for {real})"
        raise ProfileError(file, message, column)
    return os.fspath(real)


def check_file(file: str, real: str) -> None:
    if not os.path.exists(real):
        raise ProfileError(file, "file not found")
    if not os.path.isfile(real):
        raise ProfileError(file, "is not a regular file")


def check_whole(file: str, what: str, size: int, limit: int | None = None) -> None:
    """Refuse to allocate more than ``limit`` (MAX_WHOLE_BYTES) for values read at once; ``size`` [bytes]."""
    limit = MAX_WHOLE_BYTES if limit is None else limit
    if size > limit:
        raise ProfileError(
            file,
            f"{what} would take {size_text(size)} once read (at most {size_text(limit)} at once);"
            " stream it (iter_chunks reads HDF5, CSV and Parquet in chunks)",
        )


def size_text(size: int) -> str:
    """A byte count for a message: "3.2 GiB", "256 MiB"."""
    if size >= 2**30:
        return f"{size / 2**30:.3g} GiB"
    return f"{size / 2**20:.3g} MiB"


def shown(cell: str) -> str:
    """A cell's text for a message: quoted, control characters escaped, long text cut."""
    if len(cell) <= _SHOWN:
        return repr(cell)
    return f"{cell[:_SHOWN]!r}... ({len(cell)} characters)"


def fingerprint(file: str) -> tuple[int, int]:
    try:
        status = os.stat(file)
    except OSError as exc:
        raise ProfileError(file, f"cannot read: {exc.strerror}") from None
    return status.st_size, status.st_mtime_ns


def sha256(file: str) -> str:
    try:
        with open(file, "rb") as handle:
            return hashlib.file_digest(handle, "sha256").hexdigest()
    except OSError as exc:
        raise ProfileError(file, f"cannot read: {exc.strerror}") from None


def missing_column(file: str, role: str, name: str, available: list[str]) -> ProfileError:
    listed = ", ".join(available[:_LISTED]) + (f", ... ({len(available)} in all)" if len(available) > _LISTED else "")
    message = f"not found (the {role} column); available: {listed or 'none'}"
    folded = {candidate.lower(): candidate for candidate in available}
    close = difflib.get_close_matches(name.lower(), list(folded), n=1, cutoff=0.6)
    if close:
        message += f"; did you mean '{folded[close[0]]}'?"
    if len(available) == 1 and any(mark in available[0] for mark in ";\t"):
        message += "; the file must be comma separated"
    return ProfileError(file, message, column=name)


def check_names(file: str, columns: Mapping[str, str], available: list[str]) -> None:
    for role, name in columns.items():
        count = available.count(name)
        if count == 0:
            raise missing_column(file, role, name, available)
        if count > 1:
            raise ProfileError(file, f"appears {count} times in the header: which one is meant is unclear", name)


def distinct(names: Iterable[str]) -> list[str]:
    return list(dict.fromkeys(names))


# ---- checks shared by the whole read and the stream ----------------------------------------


def scaled(data: dict[str, np.ndarray], factors: Mapping[str, float]) -> dict[str, np.ndarray]:
    # an overflow to inf is not warned about here: the finiteness check reports its row
    with np.errstate(over="ignore"):
        return {
            role: values if role == "phase" or factors[role] == 1.0 else values * factors[role]
            for role, values in data.items()
        }


def check_values(file: str, columns: Mapping[str, str], data: dict[str, np.ndarray], offset: int, row_of=None) -> None:
    """Finite numbers within MAGNITUDE; ``offset`` is the number of rows before ``data`` (or
    ``row_of(i)`` the file row of its sample i, where some rows were left out).

    The bound is the spec's own (emaspec.units.MAGNITUDE, 1e15 in SI): no measured load,
    position or time comes near it, and the damage and thermal integrals (F^3 |V|, F^2
    summed over a flight) stay inside the float range. Labels are checked as they are read.
    """
    high = MAGNITUDE[1]
    for role in columns:
        if role == "phase":
            continue
        values = data[role]
        if values.size == 0 or (values.max() <= high and values.min() >= -high):
            continue  # two reductions and no temporary: a NaN makes the max NaN, which compares False
        with np.errstate(invalid="ignore"):
            bad = ~(np.abs(values) <= high)  # NaN compares False: caught with inf and the too large
        if not bad.any():
            continue
        first = int(np.argmax(bad))
        row = (lambda i: offset + i + 1) if row_of is None else row_of
        span = f"rows {row(0)}-{row(values.size - 1)}"
        if np.isfinite(values[first]):
            message = f"value {values[first]:.6g} is beyond the {high:g} (SI) any measurement stays under"
        else:
            message = f"value {values[first]} is not finite"
        odd = int(np.count_nonzero(~np.isfinite(values)))
        counts = [f"{odd} NaN or inf"] if odd else []
        counts += [f"{int(bad.sum()) - odd} beyond {high:g}"] if bad.sum() > odd else []
        raise ProfileError(file, f"{message} ({', '.join(counts)} in {span})", columns[role], row(first))


def label_problem(word: str) -> str | None:
    """Why a phase label is not one (see LABEL_PATTERN), or None."""
    if _LABEL_RE.match(word):
        return None
    if not word:
        return "empty phase label"
    if len(word) > MAX_LABEL:
        return f"a phase label of {len(word)} characters (at most {MAX_LABEL}): {shown(word)}"
    return f"phase label {shown(word)} is not a name: letters, digits and _ . + - only ({LABEL_PATTERN})"


def checked_labels(file: str, name: str, values: np.ndarray, offset: int = 0, missing: bool = False) -> np.ndarray:
    """Phase labels (str or object array) checked once per distinct label, as a str array.

    Its width is that of the longest label, at most MAX_LABEL characters once checked. With
    ``missing``, an empty label is no label (a multi-rate channel's padding).
    """
    values = np.asarray(values)
    if values.size == 0:
        return np.array([], dtype=str)
    words, inverse = np.unique(values, return_inverse=True)
    return labels_from_dictionary(file, name, [str(w) for w in words], inverse.reshape(-1), offset, missing)


def labels_from_dictionary(
    file: str, name: str, words: list[str], codes: np.ndarray, offset: int, missing: bool = False
) -> np.ndarray:
    """Labels given as distinct ``words`` and per-row ``codes`` into them, checked, as a str array."""
    return checked_words(file, name, words, codes, offset, missing).strings()


class Labels(NamedTuple):
    """Phase labels as their distinct ``words`` and each row's code into them (a dictionary column's
    form): what a reader hands to the stream, which codes them into its Phases."""

    words: list[str]
    codes: np.ndarray

    @property
    def size(self) -> int:
        return int(self.codes.size)

    def strings(self) -> np.ndarray:
        return np.array(self.words, dtype=str)[self.codes]


def checked_words(
    file: str, name: str, words: list[str], codes: np.ndarray, offset: int, missing: bool = False
) -> Labels:
    """``words`` checked (each a label; with ``missing``, an empty one is no label), the first bad row located."""
    bad = [k for k, word in enumerate(words) if label_problem(word) is not None and not (missing and word == "")]
    if bad:
        first = int(np.argmax(np.isin(codes, bad)))
        raise ProfileError(file, label_problem(words[int(codes[first])]), name, offset + first + 1)
    return Labels(words, codes)


NO_LABEL = -1  # the code of an empty label (a multi-rate channel's padding): no label


class Phases:
    """A record's phase labels as small integer codes (int32; NO_LABEL for none), a code a distinct
    label in order of first reading. A stream carries codes, not strings: a chunk of a million
    labels is 4 MB of codes instead of 4 bytes a character of its longest label, and comparing,
    holding and joining them is integer work. ``words[code]`` is the label; the codes depend on
    what was read first, so they never leave the record's reading (the reduction's own phase
    index is kept in order of first appearance in time, emaspec.reduction.accumulate)."""

    def __init__(self) -> None:
        self.words: list[str] = []
        self._index: dict[str, int] = {"": NO_LABEL}

    def coded(self, values) -> np.ndarray:
        """A reader's labels (Labels, or a str or object array of checked labels) as codes."""
        if not isinstance(values, Labels):
            values = np.asarray(values)
            words, inverse = np.unique(values, return_inverse=True) if values.size else ([], np.zeros(0, np.intp))
            values = Labels([str(w) for w in words], inverse.reshape(-1))
        lookup = np.array([self._code(word) for word in values.words], dtype=np.int32)
        if np.array_equal(lookup, np.arange(lookup.size)) and values.codes.dtype == np.int32:
            return values.codes  # the file's dictionary is the record's so far: the codes as they are
        return lookup[values.codes] if lookup.size else np.zeros(values.codes.size, dtype=np.int32)

    def _code(self, word: str) -> int:
        code = self._index.get(word)
        if code is None:
            code = self._index[word] = len(self.words)
            self.words.append(word)
        return code

    def strings(self, codes: np.ndarray) -> np.ndarray:
        """The labels of ``codes`` as a str array (NO_LABEL as an empty label)."""
        return np.array([*self.words, ""], dtype=str)[codes]  # NO_LABEL = -1 takes the last, ""

    def word(self, code: int) -> str:
        return "" if code == NO_LABEL else self.words[code]


def check_rows(file: str, rows: int) -> None:
    if rows == 0:
        raise ProfileError(file, "no data rows")
    if rows == 1:
        raise ProfileError(file, "only one data row: a sample step needs two", row=1)


def frozen(values: np.ndarray) -> np.ndarray:
    values = np.ascontiguousarray(values)
    values.setflags(write=False)
    return values


def same_length(file: str, columns: Mapping[str, str], data: dict[str, np.ndarray]) -> None:
    rows = data["time"].size
    for role in columns:
        size = data[role].size
        if size != rows:
            message = f"has {size} rows, the time column '{columns['time']}' has {rows}"
            raise ProfileError(file, message, columns[role], min(size, rows) + 1)


def labels_from_codes(file: str, name: str, codes: np.ndarray, offset: int = 0, missing: bool = False) -> np.ndarray:
    """Integer phase codes (stored as integers or integral floats) as labels '1', '2', ...

    With ``missing``, NaN is no label (an empty one).
    """
    if codes.dtype.kind in "iu":
        return codes.astype(str)  # at most 20 characters: an int64 label always passes LABEL_PATTERN
    empty = np.isnan(codes) if missing else np.zeros(codes.shape, dtype=bool)
    bad = ~empty & (~np.isfinite(codes) | (codes != np.round(codes)))
    if bad.any():
        first = int(np.argmax(bad))
        raise ProfileError(file, f"phase code {codes[first]} is not an integer", name, offset + first + 1)
    if empty.any():
        return np.where(empty, "", np.where(empty, 0, codes).astype(np.int64).astype(str))
    return codes.astype(np.int64).astype(str)


# ---- the stream ----------------------------------------------------------------------------


def rechunk(parts: Iterable[dict[str, np.ndarray]], rows: int) -> Iterator[dict[str, np.ndarray]]:
    """Parts of any sizes as chunks of exactly ``rows`` rows (the last may be shorter)."""
    pending: list[dict[str, np.ndarray]] = []
    count = 0
    for part in parts:
        if part["time"].size == 0:
            continue
        pending.append(part)
        count += part["time"].size
        if count < rows:
            continue
        # one concatenation per incoming part; the slices below are views
        merged = concatenated(pending)
        start = 0
        while count - start >= rows:
            yield {role: values[start : start + rows] for role, values in merged.items()}
            start += rows
        count -= start
        pending = [{role: values[start:] for role, values in merged.items()}] if count else []
    if count:
        yield concatenated(pending)


def concatenated(parts: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    if len(parts) == 1:
        return parts[0]
    return {role: _joined([part[role] for part in parts]) for role in parts[0]}


def _joined(values: list):
    """Arrays end to end; a reader's labels (Labels, or str arrays beside them) as one Labels."""
    if not any(isinstance(v, Labels) for v in values):
        return np.concatenate(values)
    phases = Phases()
    codes = np.concatenate([phases.coded(v) for v in values])
    return Labels([*phases.words, ""], codes)  # NO_LABEL (-1) indexes the last word, the empty label


def vector(file: str, name: str, values: np.ndarray, what: str) -> np.ndarray:
    """A vector (N, N×1, 1×N; scalars as one row) as 1-D; a matrix is an error."""
    if values.ndim <= 1 or (values.ndim == 2 and min(values.shape) <= 1):
        return values.reshape(-1)
    shape = "×".join(str(size) for size in values.shape)
    raise ProfileError(file, f"{what} is a {shape} array; a vector (N, N×1 or 1×N) is needed", name)
