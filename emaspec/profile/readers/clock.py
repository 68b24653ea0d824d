"""One time column and the channels sampled with it, checked as they stream: a clock.

A record has one clock (its time column and every channel), or, multi-rate, several: a
channel on a time column of its own, or left empty between its samples on the record's
(emaspec.profile.readers.align puts them on one grid). A clock's samples come from one
file or from segments joined in order; each chunk is checked with the last sample of the
chunk before it (of the previous segment, at a joint), so nothing depends on the chunk
size. In this order, each failure a ProfileError at the file, column and row:

1. a multi-rate channel's padding: a row whose channels are all empty (an empty CSV cell,
   a null, NaN) is no sample of the clock; one with some empty and some not, or with
   values and no time, is an error;
2. values finite and within MAGNITUDE (emaspec.profile.readers.validate.check_values);
3. order: a time below the one before is an error naming both rows; the same time again is
   a duplicate: with ``duplicates: drop-exact`` it is dropped (and counted) when every value
   repeats too, else an error naming both rows and a column that differs; with ``error``
   any duplicate is;
4. the clock's step h: the mean of its first STEP_WINDOW steps (the chunks are held until
   they are read), and their median m for the gaps;
5. without resample: a step over GAP_FACTOR m is a gap; a step more than ``jitter`` from h
   is non-uniform sampling; the mean step of each further window of STEP_WINDOW steps
   within RATE_TOLERANCE of h. With resample: a step over max_gap (default MAX_GAP, or
   GAP_FACTOR m where that is longer) is a gap; the jitter is measured, not bounded.

A clock of phase labels alone holds each label until the next: its samples are events,
checked for order and duplicates only.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field

import numpy as np

from emaspec.profile.readers.base import (
    GAP_FACTOR,
    MAX_GAP,
    RATE_TOLERANCE,
    STEP_WINDOW,
    ProfileError,
    Sampling,
)
from emaspec.profile.readers.validate import NO_LABEL, Phases, check_values, rechunk, scaled


@dataclass
class Part:
    """A chunk of a clock's samples and where they came from: ``file``, the file row of its first
    input row ``row0``, the input rows kept (``keep``, offsets from row0; None: every one), and
    the sample before it (``before``: (file, row), None at the clock's first)."""

    data: dict[str, np.ndarray]
    file: str
    row0: int
    keep: np.ndarray | None = None
    before: tuple[str, int] | None = None

    @property
    def size(self) -> int:
        return int(self.data["time"].size)

    def row(self, i: int) -> int:
        return self.row0 + (int(self.keep[i]) if self.keep is not None else i)

    def kept(self, mask_or_index: np.ndarray) -> None:
        """Keep the samples a boolean mask or an index array selects."""
        index = np.flatnonzero(mask_or_index) if mask_or_index.dtype == bool else mask_or_index
        self.data = {role: values[index] for role, values in self.data.items()}
        self.keep = index if self.keep is None else self.keep[index]


@dataclass
class ClockStats:
    """What a clock saw: its time column and channels, samples kept, step h and median step m [s],
    the largest relative deviation of a step from h (jitter [-]) and the longest step [s],
    exact duplicates dropped, its first and last times [s], the rows read from each file."""

    time: str
    roles: tuple[str, ...]
    samples: int = 0
    step: float = math.nan
    median: float = math.nan
    jitter: float = 0.0
    largest_step: float = 0.0
    dropped: int = 0
    first: float = math.nan
    last: float = math.nan
    max_gap: float | None = None
    rows: dict[str, int] = field(default_factory=dict)


@dataclass
class _Sample:
    time: float
    values: dict
    file: str
    row: int


class Clock:
    """A time column and its channels, checked chunk by chunk (module docstring).

    ``columns``: role -> column name, "time" among them; ``factors``: role -> factor to SI;
    ``missing``: rows with every channel empty are padding (a multi-rate channel); ``hold``:
    a clock of labels (events); ``phases``: the record's label codes (validate.Phases), for messages.
    ``stream(segments)`` yields checked Parts; ``stats`` fills in.
    """

    def __init__(
        self,
        columns: Mapping[str, str],
        factors: Mapping[str, float],
        sampling: Sampling,
        chunk_rows: int,
        missing: bool = False,
        hold: bool = False,
        phases: Phases | None = None,
    ) -> None:
        self.columns = dict(columns)
        self.name = columns["time"]
        self.factors = factors
        self.sampling = sampling
        self.chunk_rows = chunk_rows
        self.missing = missing
        self.hold = hold
        self.phases = phases or Phases()  # the record's phase labels (a phase channel's values are codes)
        self.stats = ClockStats(self.name, tuple(role for role in columns if role != "time"))
        self._last: _Sample | None = None
        self._steps = 0  # steps seen, after duplicates are dropped
        self._window = [0.0, 0]  # sum and count of the steps of the current rate window

    # ---- the stream -------------------------------------------------------------------------

    def stream(self, segments: Iterable[tuple[str, Iterable[dict]]]) -> Iterator[Part]:
        """The checked Parts of (file, its parts) in order: one file, or the segments of one record."""
        pending: list[tuple[Part, np.ndarray]] = []
        held = 0
        for file, parts in segments:
            rows = 0
            for chunk in rechunk(parts, self.chunk_rows) if self.chunk_rows else parts:
                part = Part(scaled(chunk, self.factors), file, rows + 1)
                rows += chunk["time"].size
                self.stats.rows[file] = rows
                steps = self._read(part)
                if part.size == 0:
                    continue
                if self.hold:
                    yield part
                elif math.isnan(self.stats.step):
                    pending.append((part, steps))
                    held += steps.size
                    if held >= STEP_WINDOW:
                        yield from self._release(pending)
                        pending = []
                else:
                    self._check(part, steps)
                    yield part
            self.stats.rows.setdefault(file, rows)
        if pending:
            yield from self._release(pending)
        self._check_count()

    def _release(self, pending: list[tuple[Part, np.ndarray]]) -> Iterator[Part]:
        steps = np.concatenate([s for _, s in pending])[:STEP_WINDOW]
        if steps.size:
            self.stats.step = float(np.sum(steps)) / steps.size
            self.stats.median = float(np.median(steps))
            if self.sampling.resample is not None:
                self.stats.max_gap = self.max_gap()
        # the gaps of the whole window first: a hole (a bad joint) among the steps h is the mean of
        # is reported as the gap it is, not as the other steps' deviation from a mean it shifted
        for part, s in pending:
            self._gaps(part, s)
        for part, s in pending:
            self._check(part, s)
            yield part

    def max_gap(self) -> float:
        """The longest step interpolated across with resample [s]: stated, or the default."""
        if self.sampling.max_gap is not None:
            return float(self.sampling.max_gap)
        return max(MAX_GAP, GAP_FACTOR * self.stats.median) if math.isfinite(self.stats.median) else MAX_GAP

    def _check_count(self) -> None:
        n = self.stats.samples
        if n == 0:
            raise ProfileError(self._first_file(), "no data rows" if not self.missing else "no sample", self._column())
        if n == 1 and not self.hold:
            last = self._last
            message = "only one data row: a sample step needs two" if not self.missing else "only one sample"
            raise ProfileError(last.file, message, self._column() if self.missing else None, last.row)

    def _first_file(self) -> str:
        return next(iter(self.stats.rows), "")

    def _column(self) -> str | None:
        """The column a message about the clock as a whole names: a padded channel's own."""
        roles = self.stats.roles
        return self.columns[roles[0]] if self.missing and roles else None

    # ---- one part: padding, values, order and duplicates -------------------------------------

    def _read(self, part: Part) -> np.ndarray:
        """Drop the padding and the exact duplicates, check values and order; the steps to the kept samples."""
        if self.missing:
            self._drop_padding(part)
        else:
            check_values(part.file, self.columns, part.data, offset=part.row0 - 1)
        if part.size == 0:
            return np.zeros(0)
        if self.missing:
            check_values(part.file, self.columns, part.data, offset=part.row0 - 1, row_of=part.row)
        steps = self._ordered(part)
        if part.size:
            self.stats.samples += part.size
            if math.isnan(self.stats.first):
                self.stats.first = float(part.data["time"][0])
            self.stats.last = float(part.data["time"][-1])
        return steps

    def _drop_padding(self, part: Part) -> None:
        channels = [role for role in self.columns if role != "time"]
        present = [_present(part.data[role]) for role in channels]
        every = np.logical_and.reduce(present) if present else np.ones(part.size, dtype=bool)
        some = np.logical_or.reduce(present) if present else every
        partial = some & ~every
        if partial.any():
            i = int(np.argmax(partial))
            empty = next(role for role, p in zip(channels, present, strict=True) if not p[i])
            full = next(role for role, p in zip(channels, present, strict=True) if p[i])
            message = (
                f"empty where column '{self.columns[full]}', sampled with it at '{self.name}', has a value:"
                " the channels of one time column are sampled together (give them their own in multirate)"
            )
            raise ProfileError(part.file, message, self.columns[empty], part.row(i))
        untimed = every & np.isnan(part.data["time"])
        if untimed.any():
            i = int(np.argmax(untimed))
            raise ProfileError(part.file, "a sample without its time (the cell is empty)", self.name, part.row(i))
        if not every.all():
            part.kept(every)

    def _ordered(self, part: Part) -> np.ndarray:
        t = part.data["time"]
        last = self._last
        part.before = None if last is None else (last.file, last.row)
        lead = 1 if last is None else 0  # steps[k] is the step to sample k + lead
        joined = t if last is None else np.concatenate(([last.time], t))
        steps = np.diff(joined)
        # min() first: one cheap pass over millions of good steps, the masks only for a bad chunk
        if steps.size and not steps.min() > 0.0:
            zero = steps == 0.0
            conflict, differs = self._conflicts(part, zero) if self.sampling.duplicates == "drop-exact" else (zero, {})
            bad = (steps < 0.0) | conflict
            if bad.any():
                k = int(np.argmax(bad))
                raise self._order_error(part, joined, steps, k, lead, differs.get(k))
            drop = np.flatnonzero(zero) + lead
            self.stats.dropped += drop.size
            part.kept(np.delete(np.arange(part.size), drop))
            steps = steps[~zero]
        if part.size:
            self._last = _Sample(
                float(part.data["time"][-1]),
                {role: v[-1] for role, v in part.data.items() if role != "time"},
                part.file,
                part.row(part.size - 1),
            )
        return steps

    def _conflicts(self, part: Part, zero: np.ndarray) -> tuple[np.ndarray, dict[int, str]]:
        """Which zero steps join samples that differ in some value, and the first role that does."""
        conflict = np.zeros(zero.size, dtype=bool)
        differs: dict[int, str] = {}
        at = np.flatnonzero(zero)
        if not at.size:
            return conflict, differs
        for role, values in part.data.items():
            if role == "time":
                continue
            joined = values if self._last is None else np.concatenate(([self._last.values[role]], values))
            unequal = joined[at] != joined[at + 1]
            for k in at[unequal]:
                differs.setdefault(int(k), role)
            conflict[at[unequal]] = True
        return conflict, differs

    def _where(self, part: Part, i: int) -> tuple[str, int]:
        """(file, row) of sample i of the part; -1 is the sample before it."""
        return part.before if i < 0 else (part.file, part.row(i))

    def _order_error(self, part: Part, joined, steps, k: int, lead: int, role: str | None) -> ProfileError:
        row = part.row(k + lead)
        file, before = self._where(part, k + lead - 1)
        there = f"row {before}" if file == part.file else f"{file} row {before}"
        joint = " (the segments must follow one another in time)" if file != part.file else ""
        t_a, t_b = joined[k], joined[k + 1]
        if steps[k] < 0.0:
            message = f"time decreases: {t_b:.9g} s after {t_a:.9g} s at {there}{joint}"
        elif role is None:
            message = (
                f"duplicate time {t_b:.9g} s (the same as {there}); duplicates: drop-exact drops a sample that"
                " repeats every value of the one before"
            )
        else:
            name = self.columns[role]
            here, then = (
                self._shown(role, x) for x in (part.data[role][k + lead], self._value(part, k + lead - 1, role))
            )
            message = (
                f"duplicate time {t_b:.9g} s (the same as {there}) with another value in column '{name}'"
                f" ({here} here, {then} there): a repeated sample is dropped only when it repeats every value;"
                " remove one of the two rows"
            )
        return ProfileError(part.file, message, self.name, row)

    def _shown(self, role: str, value) -> str:
        if role == "phase":
            return repr(self.phases.word(int(value)))
        return f"{value:.9g}"

    def _value(self, part: Part, i: int, role: str):
        return self._last.values[role] if i < 0 else part.data[role][i]

    # ---- one part's steps ------------------------------------------------------------------

    def _check(self, part: Part, steps: np.ndarray) -> None:
        first = self._steps
        self._steps += steps.size
        if steps.size == 0:
            return
        s = self.stats
        lead = 1 if part.before is None else 0
        largest, least = float(steps.max()), float(steps.min())
        s.largest_step = max(s.largest_step, largest)
        deviation = max(largest / s.step - 1.0, 1.0 - least / s.step)
        self._gaps(part, steps)
        if self.sampling.resample is not None:
            s.jitter = max(s.jitter, deviation)
            return
        if deviation > self.sampling.jitter:
            relative = np.abs(steps / s.step - 1.0)
            k = int(np.argmax(relative))
            message = (
                f"non-uniform sampling: the step to this row is {steps[k]:.9g} s, a relative {relative[k]:.3g}"
                f" from the record's step {s.step:.9g} s (the mean of its first {STEP_WINDOW} steps; jitter"
                f" {self.sampling.jitter:g}); give resample (e.g. resample: {_seconds(s.step)}) to interpolate"
                " onto a uniform grid, or a larger jitter if only the written times are coarse"
            )
            raise ProfileError(part.file, message, self.name, part.row(k + lead))
        s.jitter = max(s.jitter, deviation)
        self._rate(part, steps, lead, first)

    def _gaps(self, part: Part, steps: np.ndarray) -> None:
        """A step over max_gap (with resample) or GAP_FACTOR median steps (without) is a gap: an error."""
        if steps.size == 0:
            return
        lead = 1 if part.before is None else 0
        resampled = self.sampling.resample is not None
        limit = self.stats.max_gap if resampled else GAP_FACTOR * self.stats.median
        if float(steps.max()) > limit:
            self._gap(part, steps, lead, limit, resampled)

    def _gap(self, part: Part, steps: np.ndarray, lead: int, limit: float, resampled: bool) -> None:
        s = self.stats
        gaps = steps > limit
        k = int(np.argmax(gaps))
        file, before = self._where(part, k + lead - 1)
        there = f"row {before}" if file == part.file else f"{file} row {before}, the segment before"
        rows = f"rows {part.row(lead)}-{part.row(part.size - 1)}"
        if resampled:
            stated = self.sampling.max_gap is not None
            what = f"max_gap {limit:.6g} s" + (
                "" if stated else f" (its default: {MAX_GAP:g} s or {GAP_FACTOR:g} steps)"
            )
            message = (
                f"gap of {steps[k]:.9g} s from {there}, longer than {what}: lost data ({int(gaps.sum())} such"
                f" in {rows}); give a larger max_gap to interpolate across it"
            )
        else:
            message = (
                f"gap of {steps[k]:.9g} s from {there}, {steps[k] / s.median:.3g} times the median step"
                f" {s.median:.9g} s (over {GAP_FACTOR:g} is a lost sample; {int(gaps.sum())} in {rows});"
                f" give resample (e.g. resample: {_seconds(s.median)}) to interpolate across holes up to"
                f" max_gap (default {MAX_GAP:g} s), as a record sampled at several rates needs"
            )
        raise ProfileError(part.file, message, self.name, part.row(k + lead))

    def _rate(self, part: Part, steps: np.ndarray, lead: int, first: int) -> None:
        """The mean step of each window of STEP_WINDOW steps after the first against the record's step."""
        pos = max(0, STEP_WINDOW - first)  # the first window is the one the step is the mean of
        window = self._window
        while pos < steps.size:
            take = min(STEP_WINDOW - window[1], steps.size - pos)
            window[0] += float(np.sum(steps[pos : pos + take]))
            window[1] += take
            pos += take
            if window[1] < STEP_WINDOW:
                break
            mean, step = window[0] / STEP_WINDOW, self.stats.step
            window[0], window[1] = 0.0, 0
            if abs(mean / step - 1.0) > RATE_TOLERANCE:
                message = (
                    f"the sampling rate changes: the mean of the {STEP_WINDOW} steps to this row is {mean:.9g} s,"
                    f" a relative {mean / step - 1.0:.3g} from the record's step {step:.9g} s (the mean of its first"
                    f" {STEP_WINDOW}; at most {RATE_TOLERANCE:g}); give resample (e.g. resample:"
                    f" {_seconds(step)}) to interpolate onto a uniform grid"
                )
                raise ProfileError(part.file, message, self.name, part.row(pos - 1 + lead))


def _present(values: np.ndarray) -> np.ndarray:
    if values.dtype.kind in "fc":
        return ~np.isnan(values)
    return values != NO_LABEL  # phase codes (validate.Phases)


def _seconds(step: float) -> str:
    """A step as a spec would write it: "1 ms", "0.00125 s"."""
    if 1e-3 <= step < 1.0 and float(f"{step * 1e3:.6g}").is_integer():
        return f"{step * 1e3:.6g} ms"
    return f"{step:.6g} s"
