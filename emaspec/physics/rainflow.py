"""Rainflow counting (ASTM E1049-85, section 5.4.4), streamed and mergeable across flights; the cycle
matrix, the load spectrum and the sums of range powers.

A fatigue test bench and a screw or bearing catalogue count a load history as cycles of a
range and a mean. The standard's rainflow count, as implemented by the ``rainflow``
package (the tests compare with it on the standard's example and on recorded-style data):

- reversals: the points where the first difference changes sign, plateaus skipped (an
  equal next sample is no reversal); the first and the last sample count as reversals;
- each reversal is pushed on a stack; while the stack holds three or more points, with
  X the range of the last two and Y the range of the two before: if X < Y read the next
  reversal; else if the stack is exactly three points (Y holds the starting point S) count Y
  as a half cycle and drop the first point; else count Y as one cycle and drop its two
  points;
- at the end, every range left on the stack counts as a half cycle.

A cycle of points a and b has the range |a - b| and the mean (a + b) / 2, in the unit of the
series (N, N*m, m or rad). The count streams: the state (the stack, the last sample and
its direction) carries across chunks, so a record read in chunks gives the cycles of the
whole record.

Residues (a record made of many flights). The half cycles of the standard's step 5 and of
its end depend on what comes before and after the record: the ranges left unclosed by one
flight close with the next one's into full cycles of larger ranges (the ground-air-ground
cycle). So a flight's count is kept open: step 5 *keeps* the starting point instead of
counting the half cycle (the point is frozen below the stack's live part), and the end
pushes the last sample but counts nothing. What a flight leaves is its full cycles and its
residue: the frozen points (ranges growing) then the live stack (ranges shrinking), a
reversal sequence that contains the flight's largest and smallest values. Two flights in a
row (``merge``) count as the concatenated record: the first one's residue and the second
one's, joined (reversals taken again over the joint: an equal or monotone joint point is
no reversal) and counted again, give the cycles that close across the joint and the
residue of both (fatpack and py-fatigue count a history so; pushing a residue on an empty
stack closes nothing, and a cycle closed inside a flight stays closed whatever comes
before: its neighbour ranges can only grow). ``final`` then counts the residue's ranges
as half cycles, as the standard's steps 5 and 6 do: the result is the standard's count of
the concatenated record, cycle for cycle, and merging is associative (any grouping of
flights in their order gives the same cycles; the order matters).

A flight repeated ``n`` times (``repeated``): the residue Q joined with itself gives the
cycles C_2 that close across one joint and a residue Q_2; from there each further copy adds
the same cycles C_3 and leaves Q_2 again. Why: Q holds the flight's extremes, so Q_2 is Q's
head up to the first copy's reach of the whole range, then the second copy's tail after
it; joining Q once more, the third copy meets the second's tail exactly as the second met
the first's (the head below the whole range takes part in nothing, no range exceeds it),
so Q_3 = Q_2 and C_3 repeats. The count of n copies is n H + C_2 + (n - 2) C_3 (n >= 2),
without O(n) work; the loop below checks Q_{i+1} = Q_i rather than assuming it. One tie
needs care: where the whole range recurs exactly (a record that starts and ends on its
minimum, x = A (1 - cos w t)), each copy would freeze one more pair x, y, x, y of it, and
the residue would grow with n; such a repeated pair is counted at once as the one cycle it
becomes in any future (``_compressed``), so Q_2 stays a few points long (tested on random
records rounded to make ties common, and against the ``rainflow`` package on n copies).

Binning: ``bins`` range bins [k w, (k + 1) w) and ``bins`` mean bins [(k - bins/2) w,
(k + 1 - bins/2) w) of one width w. By default (32 bins) w = 2^e (SI units), e the least
integer that holds every cycle so far; a cycle outside doubles w (adjacent bins add up), so
counts of different records merge exactly by bringing both to the larger w. A stated
``width`` fixes the edges (the same bins for every flight of a fleet): a larger range goes
to the last range bin, a mean outside to the first or last mean bin. The load spectrum is
the count of cycles whose range reaches each range edge (cumulative from the largest range
down). ``laws`` are sums of range powers over range bands, sum n_i S_i^m over lo <= S_i < hi
(the damage-equivalent load and Miner's damage, emaspec.physics.fatigue), counted from the
exact ranges, not the bins.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from emaspec import native

BINS = 32  # range bins, and mean bins (centred on zero), by default
MAX_BINS = 1024  # a stated number of bins: at most this (a matrix of 1024 x 1024 cells, 8 MB)
_EMPTY = -(2**62)  # the bin exponent of a histogram with no cycle

# state: samples seen, the first sample, the current candidate reversal, its incoming direction,
# stack size, frozen points (the residue's growing part, below the live stack)
S_N, S_FIRST, S_X, S_D, S_SIZE, S_FLOOR = 0, 1, 2, 3, 4, 5
STATE_SIZE = 6


_P, _I = native.PTR, native.I64
_LIB = native.load(
    "rainflow",
    {
        "em_rainflow_feed": (_I, (_P, _I, _P, _I, _P, _I, _P, _P, _P, _I)),
        "em_rainflow_finish": (_I, (_P, _I, _P, _I, _P, _P, _P, _I)),
    },
)


def _counted(k: int) -> int:
    """The kernel's count, or the error it stopped on (it never writes past the arrays it is given)."""
    if k < 0:
        room = "stack" if k == -2 else "out arrays"
        raise RuntimeError(f"rainflow: the {room} given to the kernel are too small for the cycles counted")
    return k


def _feed(values, stack, state, hold, out_r, out_m, out_c) -> int:
    """Samples into the count; the cycles counted go to out_* (their number is returned).

    The state is read into locals once and written back at the end (kept in registers, the
    loop costs a few ns a sample; through the array it cost 30). Each reversal is pushed by the
    standard's three-point rule; with ``hold``, its step 5 freezes the starting point instead of
    counting the half cycle (module docstring). The stack needs room for state[S_SIZE] +
    values.size + 1 points, out_* for state[S_SIZE] + values.size cycles (C: emaspec/native/rainflow.c).
    """
    return _counted(
        _LIB.em_rainflow_feed(
            native.ptr(values),
            values.shape[0],
            native.ptr(stack),
            stack.shape[0],
            native.ptr(state),
            int(bool(hold)),
            native.ptr(out_r),
            native.ptr(out_m),
            native.ptr(out_c),
            min(out_r.shape[0], out_m.shape[0], out_c.shape[0]),
        )
    )


def _finish(stack, state, hold, out_r, out_m, out_c) -> int:
    """The last sample as a reversal; then, unless ``hold``, every range left as a half cycle.

    out_* need room for state[S_SIZE] + 2 cycles (C: emaspec/native/rainflow.c).
    """
    return _counted(
        _LIB.em_rainflow_finish(
            native.ptr(stack),
            stack.shape[0],
            native.ptr(state),
            int(bool(hold)),
            native.ptr(out_r),
            native.ptr(out_m),
            native.ptr(out_c),
            min(out_r.shape[0], out_m.shape[0], out_c.shape[0]),
        )
    )


def _exponent(largest_range: float, largest_mean: float, bins: int = BINS) -> int:
    """The least e with every range < bins * 2^e and every |mean| < bins/2 * 2^e."""
    need = max(largest_range / bins, largest_mean / (bins / 2))
    if need <= 0.0:
        return -1074  # only zero ranges about zero: the finest width (any bin holds them)
    e = math.floor(math.log2(need))
    while need >= 2.0**e:
        e += 1
    return e


def _coarsened(hist: np.ndarray, steps: int) -> np.ndarray:
    """The histogram with bins ``steps`` times twice as wide (range bins k//2, mean bins (k - n/2)//2 + n/2
    each time: the bin of the mean floor(m / w) + n/2 becomes floor(m / 2w) + n/2)."""
    n = hist.shape[0]
    half = n // 2
    for _ in range(min(steps, 64)):
        out = np.zeros_like(hist)
        np.add.at(out, (np.arange(n)[:, None] // 2, (np.arange(n)[None, :] - half) // 2 + half), hist)
        hist = out
    return hist


def _compressed(residue: np.ndarray) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """The residue with each repeated pair x, y, x, y kept once, and a full cycle (|x - y|, (x + y) / 2)
    for each pair taken out: a residue of bounded length however many times a record repeats.

    Why it is the same count: the pair can only sit where the ranges tie at the largest range so far
    (the live part's ranges shrink strictly), and pushed again after any prefix, a second x, y either
    closes as one full cycle of the first pair's range or is frozen as two half cycles of it, which
    ``final`` counts as one cycle too (the same bin, the same range powers).
    """
    out: list[float] = []
    ranges: list[float] = []
    for p in residue.tolist():
        out.append(p)
        if len(out) >= 4 and out[-1] == out[-3] and out[-2] == out[-4]:
            x, y = out.pop(), out.pop()
            ranges.append((abs(y - x), 0.5 * (y + x)))
    if not ranges:
        return residue, (np.zeros(0), np.zeros(0), np.zeros(0))
    r, m = (np.array(v) for v in zip(*ranges, strict=True))
    return np.array(out), (r, m, np.ones(r.size))


def _closed(points: np.ndarray) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray], np.ndarray]:
    """The cycles that ``points`` (residues joined in order) close, held open as a flight's are; and
    their residue. The points are read as samples, so a joint that is no reversal goes."""
    state, stack = np.zeros(STATE_SIZE), np.zeros(points.size + 2)
    n = points.size + 2
    out = (np.empty(n), np.empty(n), np.empty(n))
    k = _feed(points, stack, state, True, *out)
    k2 = _finish(stack, state, True, *(o[k:] for o in out))
    residue, pairs = _compressed(stack[: int(state[S_SIZE])].copy())
    return tuple(np.concatenate((o[: k + k2], q)) for o, q in zip(out, pairs, strict=True)), residue


@dataclass(frozen=True)
class Binning:
    """How a count is binned: ``bins`` range bins (and as many mean bins, centred on zero), of a
    stated ``width`` [unit of the series], or None for the power of two that holds every cycle."""

    bins: int = BINS
    width: float | None = None


@dataclass(frozen=True)
class RangeLaw:
    """A sum of range powers, sum n_i S_i^m over the cycles with low <= S_i < high. [unit^m]"""

    exponent: float
    low: float = 0.0
    high: float = math.inf


@dataclass(eq=False)
class Rainflow:
    """A streamed rainflow count of one series, its binned full cycles and its residue (module
    docstring); ``merge`` joins counts in the order of their records, ``final`` ends the history."""

    binning: Binning = field(default_factory=Binning)
    laws: tuple[RangeLaw, ...] = ()
    hist: np.ndarray | None = None  # [range bin, mean bin] cycles
    exponent: int = _EMPTY  # bin width 2^exponent [unit of the series] (binning.width None)
    sums: np.ndarray | None = None  # one a law: sum n S^m [unit^m]
    residue: np.ndarray = field(default_factory=lambda: np.zeros(0))  # the unclosed reversals, in order
    _state: np.ndarray = field(default_factory=lambda: np.zeros(STATE_SIZE), repr=False)
    _stack: np.ndarray = field(default_factory=lambda: np.zeros(64), repr=False)
    finished: bool = False
    closed: bool = False  # the residue counted as half cycles: the end of the history

    def __post_init__(self) -> None:
        n = self.binning.bins
        if self.hist is None:
            self.hist = np.zeros((n, n))
        if self.sums is None:
            self.sums = np.zeros(len(self.laws))
        if self.binning.width is not None:
            self.exponent = 0  # unused: the width is stated

    def _empty(self) -> Rainflow:
        return Rainflow(self.binning, self.laws, finished=True)

    def add(self, values: np.ndarray) -> None:
        """The next samples of the series (any chunk size)."""
        if self.finished:
            raise ValueError("the count is finished: a finished record takes no more samples")
        values = np.ascontiguousarray(values, dtype=np.float64)
        if values.size == 0:
            return
        size = int(self._state[S_SIZE])
        need = size + values.size + 2  # the most the stack can hold after these samples
        if self._stack.size < need:
            # room for the worst case, but only the points pushed are written (and resident)
            grown = np.empty(max(need, 2 * self._stack.size))
            grown[:size] = self._stack[:size]
            self._stack = grown
        # a push can close cycles of the points already on the stack too: room for all of them
        out = (np.empty(need), np.empty(need), np.empty(need))
        k = _feed(values, self._stack, self._state, True, *out)
        self._bin(*(o[:k] for o in out))

    def finish(self) -> None:
        """The end of the record: the last sample is a reversal; the residue stays open (``merge``, ``final``)."""
        if self.finished:
            return
        n = int(self._state[S_SIZE]) + 2
        out = (np.empty(n), np.empty(n), np.empty(n))
        k = _finish(self._stack, self._state, True, *out)
        self._bin(*(o[:k] for o in out))
        self.residue, pairs = _compressed(self._stack[: int(self._state[S_SIZE])].copy())
        self._bin(*pairs)
        self._stack = np.zeros(0)
        self.finished = True

    def _bin(self, ranges: np.ndarray, means: np.ndarray, counts: np.ndarray) -> None:
        if ranges.size == 0:
            return
        n = self.binning.bins
        if self.binning.width is None:
            e = _exponent(float(ranges.max()), float(np.abs(means).max()), n)
            if self.exponent == _EMPTY:
                self.exponent = e
            elif e > self.exponent:
                self.hist = _coarsened(self.hist, e - self.exponent)
                self.exponent = e
            w = 2.0**self.exponent
        else:
            w = self.binning.width
        i = np.minimum((ranges / w).astype(np.int64), n - 1)
        j = np.clip(np.floor(means / w).astype(np.int64) + n // 2, 0, n - 1)
        np.add.at(self.hist, (i, j), counts)
        for k, law in enumerate(self.laws):
            band = (ranges >= law.low) & (ranges < law.high)
            self.sums[k] += float(np.sum(counts[band] * ranges[band] ** law.exponent))

    def _joined(self, other: Rainflow, factor: float = 1.0) -> Rainflow:
        """Both counts' full cycles (``other``'s ``factor`` times), at the coarser of the two widths."""
        if self.binning != other.binning or self.laws != other.laws:
            raise ValueError("counts binned differently do not merge")
        out = self._empty()
        out.sums = self.sums + factor * other.sums
        if self.exponent == _EMPTY or other.exponent == _EMPTY:
            base = other if self.exponent == _EMPTY else self
            out.exponent = base.exponent
            out.hist = (factor * other.hist if base is other else self.hist).copy()
            return out
        e = max(self.exponent, other.exponent)
        out.exponent = e
        out.hist = _coarsened(self.hist, e - self.exponent) + factor * _coarsened(other.hist, e - other.exponent)
        return out

    def merge(self, other: Rainflow) -> Rainflow:
        """This record, then ``other`` (both finished): the count of the two concatenated (module docstring)."""
        return self._then(other, other.residue, 1.0)

    def _then(self, other: Rainflow, other_residue: np.ndarray, factor: float) -> Rainflow:
        out = self._joined(other, factor)
        if self.residue.size and other_residue.size:
            cycles, out.residue = _closed(np.concatenate((self.residue, other_residue)))
            out._bin(*cycles)
        else:
            out.residue = (self.residue if self.residue.size else other_residue).copy()
        return out

    def repeated(self, n: int) -> Rainflow:
        """The record ``n`` times in a row (a finished count): n times its full cycles, and what its
        residue closes joined with itself (module docstring: the residue stabilises after two)."""
        n = int(n)
        out = self._joined(self._empty(), 1.0)
        out.hist, out.sums = self.hist * n, self.sums * n
        out.residue = self.residue.copy()
        if n < 2 or self.residue.size < 2:
            return out
        residue, done = self.residue, 1
        while done < n:
            cycles, after = _closed(np.concatenate((residue, self.residue)))
            once = self._empty()
            once._bin(*cycles)
            stable = np.array_equal(after, residue)
            if not stable and done > 8:  # the docstring's derivation says two copies; never loop n times
                raise RuntimeError(f"the residue of a record repeated {done} times is still changing")
            times = (n - done) if stable else 1  # from a stable residue on, each copy closes the same cycles
            out = out._joined(once, float(times))
            done += times
            residue = after
        out.residue = residue
        return out

    def final(self) -> Rainflow:
        """The end of the history: the residue's ranges counted as half cycles (the standard's steps 5, 6)."""
        if self.closed:
            return self
        out = self._joined(self._empty(), 1.0)
        r = self.residue
        if r.size >= 2:
            out._bin(np.abs(np.diff(r)), 0.5 * (r[:-1] + r[1:]), np.full(r.size - 1, 0.5))
        out.closed = True
        return out

    @property
    def width(self) -> float | None:
        """The bin width [unit of the series], or None with no cycle (and no stated width)."""
        if self.binning.width is not None:
            return self.binning.width
        return None if self.exponent == _EMPTY else 2.0**self.exponent

    def range_edges(self) -> np.ndarray:
        return np.arange(self.binning.bins + 1) * (self.width or 0.0)

    def mean_edges(self) -> np.ndarray:
        n = self.binning.bins
        return (np.arange(n + 1) - n // 2) * (self.width or 0.0)

    def spectrum(self) -> tuple[np.ndarray, np.ndarray]:
        """(range edges, cycles whose range is at least that edge): the cumulative load spectrum."""
        per_range = self.hist.sum(axis=1)
        return self.range_edges()[:-1], np.cumsum(per_range[::-1])[::-1]


def extract_cycles(series) -> list[tuple[float, float, float]]:
    """Every cycle of ``series`` as (range, mean, count 1 or 0.5), in the standard's counting order."""
    values = np.ascontiguousarray(series, dtype=np.float64)
    state, stack = np.zeros(STATE_SIZE), np.zeros(values.size + 2)
    n = values.size + 2
    out = (np.empty(n), np.empty(n), np.empty(n))
    k = _feed(values, stack, state, False, *out)
    cycles = list(zip(*(o[:k].tolist() for o in out), strict=True))
    k = _finish(stack, state, False, *out)
    return cycles + list(zip(*(o[:k].tolist() for o in out), strict=True))
