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
   repeats too (within the tolerance, absolute or a share of the column's range so far), else
   an error naming both rows, a column that differs and the options that read it; with
   ``keep-first`` or ``keep-last`` the first or the last sample at that time is kept whatever
   the values (keep-last holds each part's last sample back until the next part shows whether
   it repeats: one sample more in memory); with ``error`` any duplicate is; the largest
   difference between a dropped sample and the kept one is counted per column;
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
from dataclasses import dataclass, field, replace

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
    replaces: bool = False  # keep-last: its first sample replaces the one before (held back, dropped)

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
    differences: dict[str, float] = field(default_factory=dict)  # role -> largest |dropped - kept| [SI]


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
        self._range: dict[str, tuple[float, float]] = {}  # role -> (min, max) read so far (relative tolerance)
        self._tolerance = dict(sampling.tolerance)

    # ---- the stream -------------------------------------------------------------------------

    def stream(self, segments: Iterable[tuple[str, Iterable[dict]]]) -> Iterator[Part]:
        """The checked Parts of (file, its parts) in order: one file, or the segments of one record.

        With keep-last each part's last sample is held back until the next part says whether its
        first sample replaces it (a repeated time across a chunk or a segment joint)."""
        if self.sampling.duplicates != "keep-last":
            yield from self._stream(segments)
            return
        held = None
        for part in self._stream(segments):
            if held is not None and not part.replaces:
                yield held
            head, held = _split_last(part)
            if head is not None:
                yield head
        if held is not None:
            yield held

    def _stream(self, segments: Iterable[tuple[str, Iterable[dict]]]) -> Iterator[Part]:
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
        policy = self.sampling.duplicates
        if steps.size and not steps.min() > 0.0:
            zero = steps == 0.0
            if policy == "drop-exact":
                conflict, differs = self._conflicts(part, zero)
            else:
                conflict, differs = (zero if policy == "error" else np.zeros_like(zero)), {}
            bad = (steps < 0.0) | conflict
            if bad.any():
                k = int(np.argmax(bad))
                raise self._order_error(part, joined, steps, k, lead, differs.get(k))
            at = np.flatnonzero(zero)  # pairs (at, at + 1) of joined: the later is sample at + lead
            self._differences(part, at)
            drop = at + lead - 1 if policy == "keep-last" else at + lead
            if drop.size and drop[0] < 0:  # keep-last: the sample before, held back by stream()
                part.replaces = True
                self.stats.samples -= 1
                drop = drop[1:]
            self.stats.dropped += at.size
            part.kept(np.delete(np.arange(part.size), drop))
            steps = steps[~zero]
        if self.sampling.relative is not None:
            self._extend_range(part)
        if part.size:
            self._last = _Sample(
                float(part.data["time"][-1]),
                {role: v[-1] for role, v in part.data.items() if role != "time"},
                part.file,
                part.row(part.size - 1),
            )
        return steps

    def _joined(self, part: Part, role: str) -> np.ndarray:
        values = part.data[role]
        return values if self._last is None else np.concatenate(([self._last.values[role]], values))

    def _limits(self, part: Part, role: str, at: np.ndarray) -> np.ndarray | float:
        """The largest difference [SI] drop-exact takes for the same value at the pairs ``at``: the stated
        absolute one, or the relative one times the range of the role's values so far, each pair included."""
        if role == "phase":
            return 0.0
        if self.sampling.relative is None:
            return self._tolerance.get(role, 0.0)
        joined = self._joined(part, role)
        lo, hi = self._range.get(role, (math.inf, -math.inf))
        low = np.minimum(np.minimum.accumulate(joined), lo)[at + 1]
        high = np.maximum(np.maximum.accumulate(joined), hi)[at + 1]
        return self.sampling.relative * (high - low)

    def _extend_range(self, part: Part) -> None:
        for role, values in part.data.items():
            if role in ("time", "phase") or not values.size:
                continue
            lo, hi = self._range.get(role, (math.inf, -math.inf))
            self._range[role] = (min(lo, float(values.min())), max(hi, float(values.max())))

    def _differences(self, part: Part, at: np.ndarray) -> None:
        """The largest |difference| of each value between the samples of the pairs ``at`` (one is dropped)."""
        for role in part.data:
            if role in ("time", "phase") or not at.size:
                continue
            joined = self._joined(part, role)
            largest = float(np.max(np.abs(joined[at + 1] - joined[at])))
            self.stats.differences[role] = max(self.stats.differences.get(role, 0.0), largest)

    def _conflicts(self, part: Part, zero: np.ndarray) -> tuple[np.ndarray, dict[int, str]]:
        """Which zero steps join samples that differ in some value (beyond the tolerance), and the first
        role that does."""
        conflict = np.zeros(zero.size, dtype=bool)
        differs: dict[int, str] = {}
        at = np.flatnonzero(zero)
        if not at.size:
            return conflict, differs
        for role in part.data:
            if role == "time":
                continue
            joined = self._joined(part, role)
            unequal = ~(np.abs(joined[at] - joined[at + 1]) <= self._limits(part, role, at))
            if role == "phase":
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
                f"duplicate time {t_b:.9g} s (the same as {there}); duplicates: error refuses every repeated time"
                " (drop-exact, the default, drops a sample that repeats every value of the one before; keep-first"
                " or keep-last keeps one of them)"
            )
        else:
            name = self.columns[role]
            here, then = (
                self._shown(role, x) for x in (part.data[role][k + lead], self._value(part, k + lead - 1, role))
            )
            tolerance = "" if role == "phase" else self._tolerance_said(role)
            message = (
                f"duplicate time {t_b:.9g} s (the same as {there}) with another value in column '{name}'"
                f" ({here} here, {then} there): drop-exact drops a repeated sample only when it repeats every"
                f" value{tolerance}; give duplicates: keep-first or keep-last to keep one of the two"
                + ("" if role == "phase" else ", or duplicate_tolerance for values that differ by rounding")
            )
        return ProfileError(part.file, message, self.name, row)

    def _tolerance_said(self, role: str) -> str:
        if self.sampling.relative is not None:
            return f" within {self.sampling.relative:g} of the column's range so far"
        if role in self._tolerance:
            return f" within {self._tolerance[role]:.6g} (SI)"
        return ""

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


def _split_last(part: Part) -> tuple[Part | None, Part]:
    """(the part but its last sample, or None; its last sample as a part of its own)."""
    n = part.size
    keep = part.keep if part.keep is not None else np.arange(n)
    last = Part({r: v[n - 1 :] for r, v in part.data.items()}, part.file, part.row0, keep[n - 1 :], part.before)
    if n == 1:
        return None, replace(last, replaces=part.replaces)
    head = Part({r: v[: n - 1] for r, v in part.data.items()}, part.file, part.row0, keep[: n - 1], part.before)
    head.replaces = part.replaces
    last.before = (part.file, part.row(n - 2))
    return head, last


def _present(values: np.ndarray) -> np.ndarray:
    if values.dtype.kind in "fc":
        return ~np.isnan(values)
    return values != NO_LABEL  # phase codes (validate.Phases)


def _seconds(step: float) -> str:
    """A step as a spec would write it: "1 ms", "0.00125 s"."""
    if 1e-3 <= step < 1.0 and float(f"{step * 1e3:.6g}").is_integer():
        return f"{step * 1e3:.6g} ms"
    return f"{step:.6g} s"
