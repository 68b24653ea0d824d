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

import numpy as np

from emaspec.fileio import PathProblem, is_within, real_path
from emaspec.profile.readers.base import (
    EXTENSIONS,
    LABEL_PATTERN,
    MAX_LABEL,
    MAX_RESAMPLED,
    MAX_WHOLE_BYTES,
    NUMERIC_ROLES,
    REQUIRED_ROLES,
    ROLES,
    UNIFORM_TOLERANCE,
    ProfileError,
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


def check_max_gap(file: str, max_gap: float) -> None:
    # max_gap <= 1 would call ordinary steps just above the median a gap
    if not (is_number(max_gap) and 1.0 < max_gap < math.inf):
        raise ProfileError(file, f"max_gap must be a number > 1 (a multiple of the median step), not {max_gap!r}")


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


def check_values(file: str, columns: Mapping[str, str], data: dict[str, np.ndarray], offset: int) -> None:
    """Finite numbers within MAGNITUDE; ``offset`` is the number of rows before ``data``.

    The bound is the spec's own (emaspec.units.MAGNITUDE, 1e15 in SI): no measured load,
    position or time comes near it, and the damage and thermal integrals (F^3 |V|, F^2
    summed over a flight) stay inside the float range. Labels are checked as they are read.
    """
    high = MAGNITUDE[1]
    for role in columns:
        if role == "phase":
            continue
        values = data[role]
        with np.errstate(invalid="ignore"):
            bad = ~(np.abs(values) <= high)  # NaN compares False: caught with inf and the too large
        if not bad.any():
            continue
        first = int(np.argmax(bad))
        span = f"rows {offset + 1}-{offset + values.size}"
        if np.isfinite(values[first]):
            message = f"value {values[first]:.6g} is beyond the {high:g} (SI) any measurement stays under"
        else:
            message = f"value {values[first]} is not finite"
        odd = int(np.count_nonzero(~np.isfinite(values)))
        counts = [f"{odd} NaN or inf"] if odd else []
        counts += [f"{int(bad.sum()) - odd} beyond {high:g}"] if bad.sum() > odd else []
        raise ProfileError(file, f"{message} ({', '.join(counts)} in {span})", columns[role], offset + first + 1)


def label_problem(word: str) -> str | None:
    """Why a phase label is not one (see LABEL_PATTERN), or None."""
    if _LABEL_RE.match(word):
        return None
    if not word:
        return "empty phase label"
    if len(word) > MAX_LABEL:
        return f"a phase label of {len(word)} characters (at most {MAX_LABEL}): {shown(word)}"
    return f"phase label {shown(word)} is not a name: letters, digits and _ . + - only ({LABEL_PATTERN})"


def checked_labels(file: str, name: str, values: np.ndarray, offset: int = 0) -> np.ndarray:
    """Phase labels (str or object array) checked once per distinct label, as a str array.

    Its width is that of the longest label, at most MAX_LABEL characters once checked.
    """
    values = np.asarray(values)
    if values.size == 0:
        return np.array([], dtype=str)
    words, inverse = np.unique(values, return_inverse=True)
    return labels_from_dictionary(file, name, [str(w) for w in words], inverse.reshape(-1), offset)


def labels_from_dictionary(file: str, name: str, words: list[str], codes: np.ndarray, offset: int) -> np.ndarray:
    """Labels given as distinct ``words`` and per-row ``codes`` into them, checked, as a str array."""
    bad = [k for k, word in enumerate(words) if label_problem(word) is not None]
    if bad:
        first = int(np.argmax(np.isin(codes, bad)))
        raise ProfileError(file, label_problem(words[int(codes[first])]), name, offset + first + 1)
    return np.array(words, dtype=str)[codes]


def check_rows(file: str, rows: int) -> None:
    if rows == 0:
        raise ProfileError(file, "no data rows")
    if rows == 1:
        raise ProfileError(file, "only one data row: a sample step needs two", row=1)


def check_time(file: str, name: str, time: np.ndarray, row0: int) -> np.ndarray:
    """The steps [s] of ``time``, checked strictly positive; ``row0`` is the row of time[0]."""
    steps = np.diff(time)
    # min() first: one cheap pass over millions of good steps, the mask only for a bad file
    if steps.size and steps.min() <= 0.0:
        i = int(np.argmax(steps <= 0.0))
        row = row0 + i + 1
        if steps[i] == 0.0:
            message = f"duplicate time {time[i + 1]:.9g} s (the same as row {row - 1})"
        else:
            message = f"time decreases: {time[i + 1]:.9g} s after {time[i]:.9g} s at row {row - 1}"
        raise ProfileError(file, message, name, row)
    return steps


def check_gaps(file: str, name: str, steps: np.ndarray, row0: int, reference: float, max_gap: float) -> None:
    # a gap is lost data, not a sampling choice: resampling across it would invent samples
    if steps.max() <= max_gap * reference:
        return
    gaps = steps > max_gap * reference
    i = int(np.argmax(gaps))
    row = row0 + i + 1
    message = (
        f"gap of {steps[i]:.9g} s from row {row - 1}, {steps[i] / reference:.3g} times the median step"
        f" {reference:.9g} s (max_gap {max_gap:g}; {int(gaps.sum())} gap(s))"
    )
    raise ProfileError(file, message, name, row)


def check_uniform(file: str, name: str, steps: np.ndarray, row0: int, reference: float) -> None:
    if max(steps.max() - reference, reference - steps.min()) / reference <= UNIFORM_TOLERANCE:
        return
    deviation = np.abs(steps - reference) / reference
    worst = int(np.argmax(deviation))
    message = (
        f"non-uniform sampling: the step to this row is {steps[worst]:.9g} s, a relative"
        f" {deviation[worst]:.3g} from the median step {reference:.9g} s (tolerance {UNIFORM_TOLERANCE:g});"
        " give resample_step to interpolate onto a uniform grid"
    )
    raise ProfileError(file, message, name, row0 + worst + 1)


def resampled(file: str, data: dict[str, np.ndarray], step: float) -> dict[str, np.ndarray]:
    """Linear interpolation onto time[0] + k step [s]; a label holds until the next sample."""
    time = data["time"]
    span = float(time[-1] - time[0])
    # the small allowance keeps a last grid point that rounding puts a hair past the end
    count = math.floor(span / step * (1.0 + 1e-12)) + 1
    if count < 2:
        raise ProfileError(file, f"resample_step {step:g} s is longer than the profile ({span:.9g} s)")
    if count > MAX_RESAMPLED:
        raise ProfileError(file, f"resample_step {step:g} s would give {count} samples (at most {MAX_RESAMPLED})")
    grid = time[0] + np.arange(count) * step
    out = {"time": grid}
    for role, values in data.items():
        if role == "phase":
            # a grid point that rounding puts just before its sample still takes that sample's label
            earlier = np.searchsorted(time, grid + 1e-9 * step, side="right") - 1
            out[role] = values[earlier]
        elif role != "time":
            out[role] = np.interp(grid, time, values)
    return out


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


def labels_from_codes(file: str, name: str, codes: np.ndarray, offset: int = 0) -> np.ndarray:
    """Integer phase codes (stored as integers or integral floats) as labels '1', '2', ..."""
    if codes.dtype.kind in "iu":
        return codes.astype(str)  # at most 20 characters: an int64 label always passes LABEL_PATTERN
    bad = ~np.isfinite(codes) | (codes != np.round(codes))
    if bad.any():
        first = int(np.argmax(bad))
        raise ProfileError(file, f"phase code {codes[first]} is not an integer", name, offset + first + 1)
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
    return {role: np.concatenate([part[role] for part in parts]) for role in parts[0]}


def checked_stream(
    file: str,
    columns: Mapping[str, str],
    factors: Mapping[str, float],
    parts: Iterator[dict[str, np.ndarray]],
    chunk_rows: int,
    max_gap: float,
) -> Iterator[dict[str, np.ndarray]]:
    rows = 0
    last: float | None = None  # the last time of the previous chunk [s]
    reference: float | None = None  # the median step of the first chunk [s]
    name = columns["time"]
    for chunk in rechunk(parts, chunk_rows):
        chunk = scaled(chunk, factors)
        check_values(file, columns, chunk, offset=rows)
        time = chunk["time"]
        # prepend the previous chunk's last sample so that the boundary step is checked too
        joined = time if last is None else np.concatenate(([last], time))
        row0 = rows + 1 if last is None else rows
        steps = check_time(file, name, joined, row0)
        if reference is None and steps.size:
            reference = float(np.median(steps))
        if steps.size:
            check_gaps(file, name, steps, row0, reference, max_gap)
            check_uniform(file, name, steps, row0, reference)
        rows += time.size
        last = float(time[-1])
        yield chunk
    check_rows(file, rows)


def vector(file: str, name: str, values: np.ndarray, what: str) -> np.ndarray:
    """A vector (N, N×1, 1×N; scalars as one row) as 1-D; a matrix is an error."""
    if values.ndim <= 1 or (values.ndim == 2 and min(values.shape) <= 1):
        return values.reshape(-1)
    shape = "×".join(str(size) for size in values.shape)
    raise ProfileError(file, f"{what} is a {shape} array; a vector (N, N×1 or 1×N) is needed", name)
