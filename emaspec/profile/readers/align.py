"""A record on one uniform grid, streamed: its clocks joined, segments in order, resampling.

A record is one file, or segments (files that follow one another in time, each read in turn
and checked across the joint as any two chunks are: the step from one's last sample to the
next one's first, and the duplicate policy). Its channels share the record's time column,
or, multi-rate, some have a clock of their own (``Sampling.multirate``: a time column of
their own, or the record's with the channel empty between its samples); each clock is read
and checked on its own (emaspec.profile.readers.clock), in bounded memory, and they meet
on the grid:

- without resample: the grid is the record's time column, checked uniform; a channel on
  its own clock is interpolated at its times, linearly between its own samples (a phase
  label held until the next). Where a channel has not begun or has ended, the grid's
  samples are left out, at most GAP_FACTOR of the channel's own steps at each end (else
  an error: the channel would be invented there); the time left out is ``trimmed``;
- with resample: the grid is t0 + k resample from the latest first sample of the clocks to
  the earliest last, every channel interpolated onto it (labels held), each clock's steps
  bounded by max_gap only; what a clock has beyond those ends is left out, at most its
  max_gap.

Phase labels on a clock of their own are events: the first must come at or before the
grid's first sample. The chunks are dicts role -> array; ``RecordStats`` says what the
read saw, and ``RecordStream.locate`` maps a sample back to its file and row where it is
one of the file's (no resample).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field

import numpy as np

from emaspec.profile.readers.base import GAP_FACTOR, MAX_RESAMPLED, MAX_UPSAMPLING, ProfileError, Sampling
from emaspec.profile.readers.clock import Clock, ClockStats, Part
from emaspec.profile.readers.prefetch import prefetched
from emaspec.profile.readers.validate import Phases

MAX_RUNS = 100_000  # runs of consecutive file rows ``locate`` keeps (a run ends at each dropped sample)
_GRID_ROWS = 1 << 20  # grid samples a chunk of a whole (unchunked) resampled read


@dataclass
class RecordStats:
    """What a record's read saw: the grid's step [s] (None until the first chunk), whether it was
    resampled, the jitter of its time column [-] (the largest relative deviation of a step from
    its step; None when resampled) and the tolerance, the duplicate policy and the exact
    duplicates dropped, the longest step between samples [s], the time left out at the ends
    [s] (multi-rate), the samples given, the rows read from each file (segments in order) and
    each clock's figures."""

    step: float | None = None
    resampled: bool = False
    jitter: float | None = None
    jitter_tolerance: float = 0.0
    duplicates: str = "drop-exact"
    dropped: int = 0
    differences: dict[str, float] = field(default_factory=dict)  # column -> largest |dropped - kept| [SI]
    tolerance: dict[str, float] = field(default_factory=dict)  # column -> drop-exact's absolute tolerance [SI]
    relative: float | None = None  # or drop-exact's tolerance relative to each column's range [-]
    largest_step: float = 0.0
    max_gap: float | None = None
    trimmed: float = 0.0
    samples: int = 0
    files: dict[str, int] = field(default_factory=dict)
    clocks: list[ClockStats] = field(default_factory=list)


def clock_groups(columns: Mapping[str, str], multirate) -> list[tuple[dict, bool, bool]]:
    """(columns, missing, hold) of each clock: the record's, then each channel on a clock of its own.

    A channel padded on the record's time column is a clock of its own (its rows are its samples);
    channels that name the same other time column share one clock (sampled together).
    """
    own = dict(multirate)
    groups = [({role: name for role, name in columns.items() if role not in own}, False, False)]
    shared: dict[str, dict] = {}
    for role in columns:
        time = own.get(role)
        if time is None:
            continue
        if time == columns["time"]:
            groups.append(({"time": time, role: columns[role]}, True, role == "phase"))
        else:
            shared.setdefault(time, {"time": time})[role] = columns[role]
    groups += [(cols, True, set(cols) == {"time", "phase"}) for cols in shared.values()]
    return groups


class Feed:
    """A clock's channels at given times: linear between its samples, a label held until the next."""

    def __init__(self, clock: Clock, parts: Iterator[Part], slack: float) -> None:
        self.clock, self.parts, self.slack = clock, parts, slack
        self.t: np.ndarray | None = None
        self.values: dict[str, np.ndarray] = {}
        self.done = False

    @property
    def allowance(self) -> float:
        """How much of the grid may lie beyond this clock's samples at each end [s]."""
        s = self.clock.stats
        return s.max_gap if s.max_gap is not None else GAP_FACTOR * s.step

    def start(self) -> float:
        if not self._next():
            raise AssertionError("a clock with no samples ends its stream with an error")  # pragma: no cover
        return float(self.t[0])

    def _next(self) -> bool:
        part = next(self.parts, None)
        if part is None:
            self.done = True
            return False
        t = part.data["time"]
        values = {role: v for role, v in part.data.items() if role != "time"}
        if self.t is None:
            self.t, self.values = t, values
        else:  # the last sample stays: the interval across the parts' boundary
            self.t = np.concatenate((self.t[-1:], t))
            self.values = {role: np.concatenate((self.values[role][-1:], v)) for role, v in values.items()}
        return True

    def end(self) -> float:
        return math.inf if self.done and self.clock.hold else float(self.t[-1])

    def at(self, times: np.ndarray) -> tuple[int, dict[str, np.ndarray]]:
        """(how many of ``times`` it covers, from the first, their values): times sorted, none before its first."""
        pieces: dict[str, list] = {role: [] for role in self.values}
        i, n = 0, times.size
        while i < n:
            if times[i] > self.end() + self.slack:
                if self.done or not self._next():
                    if not self.clock.hold:
                        break
                continue
            j = int(np.searchsorted(times, self.end() + self.slack, side="right"))
            span = times[i:j]
            for role, v in self.values.items():
                if self.clock.hold or role == "phase":
                    index = np.searchsorted(self.t, span + self.slack, side="right") - 1
                    pieces[role].append(v[np.maximum(index, 0)])
                else:
                    pieces[role].append(np.interp(span, self.t, v))
            i = j
        return i, {role: np.concatenate(p) if p else self.values[role][:0] for role, p in pieces.items()}

    def beyond(self, end: float) -> float:
        """The clock's last time, read on while it stays within ``end`` + its allowance (else the first beyond)."""
        bound = end + self.allowance + self.slack
        while self.t[-1] <= bound and self._next():
            pass
        return float(self.t[-1])


class RecordStream:
    """A record's chunks (role -> array) on its grid, checked as they stream (module docstring).

    ``files``: (name for messages, real path) of each file, segments in order; ``source(name,
    real, columns, chunk_rows, missing)`` reads one clock's columns of one file in parts. A
    chunk's phase labels are codes into ``phases`` (validate.Phases: ``phases.words[code]``).
    Iterate it once; ``stats`` fills in as it goes (``step`` is set before the first chunk).
    """

    def __init__(
        self,
        files: list[tuple[str, str]],
        columns: Mapping[str, str],
        factors: Mapping[str, float],
        chunk_rows: int | None,
        sampling: Sampling,
        source: Callable,
    ) -> None:
        self.files, self.columns, self.factors = files, dict(columns), factors
        self.chunk_rows, self.sampling, self.source = chunk_rows, sampling, source
        self.stats = RecordStats(
            resampled=sampling.resample is not None,
            jitter_tolerance=float(sampling.jitter),
            duplicates=sampling.duplicates,
            tolerance={self.columns[role]: v for role, v in sampling.tolerance if role in self.columns},
            relative=sampling.relative,
        )
        self.phases = Phases()  # the phase channel's codes: ``phases.words[code]`` is the label
        self._runs: list[tuple[int, str, int]] = []  # (first sample, file, its row): consecutive rows
        self._chunks: Iterator[dict] | None = None

    @property
    def step(self) -> float | None:
        return self.stats.step

    def __iter__(self) -> RecordStream:
        return self

    def __next__(self) -> dict[str, np.ndarray]:
        if self._chunks is None:
            self._chunks = self._stream()
        return next(self._chunks)

    def locate(self, index: int) -> tuple[str, int] | None:
        """(file, row) of sample ``index`` of the stream, where it is a file's own row (not resampled)."""
        if not self._runs or self.stats.resampled or index < 0 or index >= self.stats.samples:
            return None
        k = bisect.bisect_right(self._runs, (index, "\uffff", 0)) - 1
        if k == len(self._runs) - 1 and len(self._runs) >= MAX_RUNS:
            return None
        first, file, row = self._runs[k]
        return file, row + index - first

    # ---- the grids ------------------------------------------------------------------------

    def _stream(self) -> Iterator[dict[str, np.ndarray]]:
        groups = clock_groups(self.columns, self.sampling.multirate)
        clocks = [
            Clock(cols, self.factors, self.sampling, self.chunk_rows, missing, hold, self.phases)
            for cols, missing, hold in groups
        ]
        self.stats.clocks = [c.stats for c in clocks]
        streams = [
            c.stream(self._segments(cols, missing)) for c, (cols, missing, _) in zip(clocks, groups, strict=True)
        ]
        if self.sampling.resample is not None:
            chunks = self._resampled(clocks, streams)
        elif len(clocks) == 1:
            chunks = self._plain(clocks[0], streams[0])
        else:
            chunks = self._on_main(clocks, streams)
        for chunk in chunks:
            self.stats.samples += chunk["time"].size
            yield chunk
        self._finish(clocks)

    def _segments(self, columns: dict, missing: bool):
        for name, real in self.files:
            parts = self.source(name, real, columns, self.chunk_rows, missing)
            if self.chunk_rows is not None:  # streaming: the next part decoded while this one is used
                parts = prefetched(parts)
            yield name, self._coded(parts)

    def _coded(self, parts: Iterable[dict]) -> Iterator[dict]:
        """A file's parts with their phase labels as the record's codes (from here on, labels are codes)."""
        for part in parts:
            if "phase" in part:
                part = {**part, "phase": self.phases.coded(part["phase"])}
            yield part

    def _finish(self, clocks: list[Clock]) -> None:
        s = self.stats
        s.dropped = sum(c.stats.dropped for c in clocks)
        for c in clocks:
            for role, d in c.stats.differences.items():
                name = c.columns[role]
                s.differences[name] = max(s.differences.get(name, 0.0), d)
        s.differences = dict(sorted(s.differences.items()))
        s.largest_step = max(c.stats.largest_step for c in clocks)
        main = clocks[0].stats
        s.files = dict(main.rows)
        if s.resampled:
            s.max_gap = main.max_gap
        else:
            s.step, s.jitter = main.step, main.jitter

    def _run(self, part: Part, lo: int, hi: int) -> None:
        """Sample runs of consecutive file rows for ``locate``: the part's samples lo:hi as given next."""
        if len(self._runs) >= MAX_RUNS or hi <= lo:
            return
        at = self.stats.samples
        if part.keep is None:
            starts = np.array([lo])
        else:
            keep = part.keep[lo:hi]
            starts = lo + np.concatenate(([0], np.flatnonzero(np.diff(keep) != 1) + 1))
        for s in starts[: MAX_RUNS - len(self._runs)]:
            self._runs.append((at + int(s) - lo, part.file, part.row(int(s))))

    def _plain(self, clock: Clock, parts: Iterator[Part]) -> Iterator[dict]:
        for part in parts:
            self.stats.step = clock.stats.step
            self._run(part, 0, part.size)
            yield part.data

    def _on_main(self, clocks: list[Clock], streams: list[Iterator[Part]]) -> Iterator[dict]:
        """The record's time column as the grid, each other clock interpolated at its times."""
        main = clocks[0]
        feeds = [Feed(c, s, 0.0) for c, s in zip(clocks[1:], streams[1:], strict=True)]
        starts = [(f.start(), f) for f in feeds]
        numeric = [(t, f) for t, f in starts if not f.clock.hold]
        start, late = max(numeric, key=lambda x: x[0]) if numeric else (-math.inf, None)
        first_out = last_out = None
        ended: Feed | None = None
        for part in streams[0]:
            self.stats.step = main.stats.step
            t = part.data["time"]
            if ended is not None:
                self._ended_early(main, ended, part, 0)
                continue
            lo = 0
            if first_out is None:
                lo = int(np.searchsorted(t, start, side="left"))
                if late is not None and min(start, float(t[-1])) - main.stats.first > late.allowance:
                    self._begun_late(main, late, part)
                if lo == t.size:
                    continue
                for held, f in starts:
                    if f.clock.hold and held > t[lo]:
                        self._labels_late(f, t[lo])
            covered, data = part.size - lo, {role: v[lo:] for role, v in part.data.items()}
            for f in feeds:
                c, values = f.at(data["time"])
                covered = min(covered, c)
                data.update(values)
                if c < part.size - lo and ended is None:
                    ended = f
            if covered < part.size - lo:
                self._ended_early(main, ended, part, lo + covered)
            if covered:
                out = {role: v[:covered] for role, v in data.items()}
                self._run(part, lo, lo + covered)
                first_out = float(out["time"][0]) if first_out is None else first_out
                last_out = float(out["time"][-1])
                yield out
        if first_out is None:  # the record ends before a channel begins
            raise ProfileError(
                self.files[0][0],
                f"no time where every channel has a sample (column '{self._named(late)}' begins at {start:.9g} s,"
                f" after the record's last sample at {main.stats.last:.9g} s)",
                self._named(late),
            )
        self.stats.trimmed = (first_out - main.stats.first) + (main.stats.last - last_out)

    def _named(self, feed: Feed | None) -> str:
        roles = feed.clock.stats.roles if feed is not None else ()
        return self.columns[roles[0]] if roles else self.columns["time"]

    def _begun_late(self, main: Clock, late: Feed, part: Part) -> None:
        start = late.clock.stats.first
        message = (
            f"begins at {start:.9g} s, {start - main.stats.first:.9g} s after the record's first sample"
            f" ({main.stats.first:.9g} s): no value to interpolate there (at most {late.allowance:.6g} s,"
            f" {GAP_FACTOR:g} of its steps, is left out at each end)"
        )
        raise ProfileError(part.file, message, self._named(late))

    def _ended_early(self, main: Clock, ended: Feed, part: Part, lo: int) -> None:
        end = ended.end()
        t = part.data["time"]
        over = np.flatnonzero(t[lo:] > end + ended.allowance)
        if over.size:
            i = lo + int(over[0])
            message = (
                f"no value of column '{self._named(ended)}' here: it ends at {end:.9g} s, and the record goes on"
                f" to this row (at most {ended.allowance:.6g} s, {GAP_FACTOR:g} of its steps, is left out at each end)"
            )
            raise ProfileError(part.file, message, self.columns["time"], part.row(i))

    def _labels_late(self, feed: Feed, first: float) -> None:
        name = self._named(feed)
        message = (
            f"the first label comes at {feed.clock.stats.first:.9g} s, after the record's first sample at"
            f" {first:.9g} s: label the record from its start"
        )
        raise ProfileError(self.files[0][0], message, name)

    def _finest(self, step: float, feeds: list[Feed]) -> None:
        """Refuse a resample step finer than the record's finest clock allows (MAX_UPSAMPLING), before
        the grid is made: each clock's median step is known once its first part is read."""
        steps = [(f.clock.stats.median, f) for f in feeds if math.isfinite(f.clock.stats.median)]
        if not steps:
            return
        finest, feed = min(steps, key=lambda x: x[0])
        if step * MAX_UPSAMPLING >= finest:
            return
        message = (
            f"resample {step:.6g} s is {finest / step:.3g} times finer than the record's finest step ({finest:.6g} s,"
            f" the median of this column's first steps), past the {MAX_UPSAMPLING} times a grid may be (finer adds"
            f" no content, only work); give at least {finest / MAX_UPSAMPLING:.6g} s"
        )
        raise ProfileError(self.files[0][0], message, feed.clock.name)

    def _resampled(self, clocks: list[Clock], streams: list[Iterator[Part]]) -> Iterator[dict]:
        """Every clock interpolated onto t0 + k resample over their common span."""
        step = float(self.sampling.resample)
        self.stats.step = step
        slack = 1e-9 * step  # a grid point that rounding puts a hair past a clock's last sample is at it
        feeds = [Feed(c, s, slack) for c, s in zip(clocks, streams, strict=True)]
        starts = [(f.start(), f) for f in feeds]
        self._finest(step, [f for f in feeds if not f.clock.hold])
        numeric = [(t, f) for t, f in starts if not f.clock.hold] or starts
        start, _ = max(numeric, key=lambda x: x[0])
        for t0, f in starts:
            if f.clock.hold and t0 > start:
                self._labels_late(f, start)
            elif start - t0 > f.allowance:
                late = max(numeric, key=lambda x: x[0])[1]
                message = (
                    f"begins at {start:.9g} s, {start - t0:.9g} s after column '{self._named(f)}' begins: no value"
                    f" to interpolate there (at most max_gap {f.allowance:.6g} s is left out at each end)"
                )
                raise ProfileError(self.files[0][0], message, self._named(late))
        rows = self.chunk_rows or _GRID_ROWS
        k = 0
        while True:
            times = start + (k + np.arange(rows)) * step
            covered, data = rows, {"time": times}
            for f in feeds:
                c, values = f.at(times)
                covered = min(covered, c)
                data.update(values)
            if k + covered > MAX_RESAMPLED:
                raise ProfileError(
                    self.files[0][0], f"resample {step:g} s would give more than {MAX_RESAMPLED} samples"
                )
            if covered:
                yield {role: v[:covered] for role, v in data.items()}
            k += covered
            if covered < rows:
                break
        end = start + (k - 1) * step
        if k < 2:
            span = min(f.end() for f in feeds) - start
            raise ProfileError(self.files[0][0], f"resample {step:g} s is longer than the record ({span:.9g} s)")
        for f in feeds:
            if not f.clock.hold and f.beyond(end) > end + step + f.allowance + slack:
                message = (
                    f"goes on to {f.t[-1]:.9g} s, past the end of the other channels' samples ({end:.9g} s on the"
                    f" grid): at most max_gap {f.allowance:.6g} s is left out at each end"
                )
                raise ProfileError(self.files[0][0], message, self._named(f))
        firsts = [f.clock.stats.first for f in feeds]
        lasts = [f.clock.stats.last for f in feeds if not f.clock.hold]
        self.stats.trimmed = max(0.0, start - min(firsts)) + max(0.0, max(lasts) - end)
