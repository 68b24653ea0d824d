"""Rainflow counting (ASTM E1049-85, section 5.4.4), streamed, and the cycle matrix and load spectrum.

A fatigue test bench and a screw or bearing catalogue count a load history as cycles of a
range and a mean. The standard's rainflow count, as implemented by the ``rainflow``
package (the tests compare with it on the standard's example and on recorded-style data):

- reversals: the points where the first difference changes sign, plateaus skipped (an
  equal next sample is no reversal); the first and the last sample count as reversals;
- each reversal is pushed on a stack; while the stack holds three or more points, with
  X the range of the last two and Y the range of the two before: if X < Y read the next
  reversal; else if the stack is exactly three points (Y holds the starting point) count Y
  as a half cycle and drop the first point; else count Y as one cycle and drop its two
  points;
- at the end, every range left on the stack counts as a half cycle.

A cycle of points a and b has the range |a - b| and the mean (a + b) / 2, in the unit of the
series (N, N*m, m or rad). The count streams: the state (the stack, the last sample and
its direction) carries across chunks, so a record read in chunks gives the cycles of the
whole record, in the same order.

Binning: 32 range bins [k w, (k + 1) w) and 32 mean bins [(k - 16) w, (k - 15) w) with one
bin width w = 2^e (SI units), e the least integer that holds every cycle so far; a cycle
outside doubles w (adjacent bins add up), so histograms of different records merge
exactly by bringing both to the larger w. The load spectrum is the count of cycles whose
range reaches each range edge (cumulative from the largest range down).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

BINS = 32  # range bins, and mean bins (centred on zero)
_EMPTY = -(2**62)  # the bin exponent of a histogram with no cycle

# state: samples seen, the first sample, the current candidate reversal, its incoming direction, stack size
S_N, S_FIRST, S_X, S_D, S_SIZE = 0, 1, 2, 3, 4
STATE_SIZE = 5


@njit(cache=True, inline="always")
def _push(p, stack, size, out_r, out_m, out_c, k):  # pragma: no cover - compiled
    """Push reversal p on the stack of ``size`` points and count what the standard's three-point
    rule counts; returns the new size and the cycles written."""
    stack[size] = p
    size += 1
    while size >= 3:
        x1 = stack[size - 3]
        x2 = stack[size - 2]
        x3 = stack[size - 1]
        big_y = abs(x2 - x1)
        if abs(x3 - x2) < big_y:
            break
        out_r[k] = big_y
        out_m[k] = 0.5 * (x1 + x2)
        if size == 3:
            out_c[k] = 0.5
            stack[0] = x2
            stack[1] = x3
            size = 2
        else:
            out_c[k] = 1.0
            stack[size - 3] = x3
            size -= 2
        k += 1
    return size, k


@njit(cache=True, nogil=True)
def _feed(values, stack, state, out_r, out_m, out_c):  # pragma: no cover - compiled
    """Samples into the count; the cycles counted go to out_* (their number is returned).

    The state is read into locals once and written back at the end (kept in registers, the
    loop costs a few ns a sample; through the array it cost 30).
    """
    k = 0
    n = state[S_N]
    x = state[S_X]
    d = state[S_D]
    size = int(state[S_SIZE])
    i = 0
    if n == 0.0 and values.shape[0] > 0:
        state[S_FIRST] = values[0]
        n = 1.0
        i = 1
    if n == 1.0 and i < values.shape[0]:
        # the first sample is a reversal; the direction is that of the first step
        y = values[i]
        x = y
        d = y - state[S_FIRST]
        size, k = _push(state[S_FIRST], stack, size, out_r, out_m, out_c, k)
        n = 2.0
        i += 1
    for j in range(i, values.shape[0]):
        y = values[j]
        if y != x:
            step = y - x
            if d * step < 0.0:
                size, k = _push(x, stack, size, out_r, out_m, out_c, k)
            x = y
            d = step
    n += values.shape[0] - i
    state[S_N] = n
    state[S_X] = x
    state[S_D] = d
    state[S_SIZE] = size
    return k


@njit(cache=True, nogil=True)
def _finish(stack, state, out_r, out_m, out_c):  # pragma: no cover - compiled
    """The last sample as a reversal, then every range left as a half cycle."""
    k = 0
    size = int(state[S_SIZE])
    if state[S_N] >= 2.0:
        size, k = _push(state[S_X], stack, size, out_r, out_m, out_c, k)
    for i in range(size - 1):
        out_r[k] = abs(stack[i] - stack[i + 1])
        out_m[k] = 0.5 * (stack[i] + stack[i + 1])
        out_c[k] = 0.5
        k += 1
    state[S_SIZE] = min(size, 1)
    return k


def _exponent(largest_range: float, largest_mean: float) -> int:
    """The least e with every range < 32 * 2^e and every |mean| < 16 * 2^e."""
    need = max(largest_range / BINS, largest_mean / (BINS / 2))
    if need <= 0.0:
        return -1074  # only zero ranges about zero: the finest width (any bin holds them)
    e = math.floor(math.log2(need))
    while need >= 2.0**e:
        e += 1
    return e


def _coarsened(hist: np.ndarray, steps: int) -> np.ndarray:
    """The histogram with bins ``steps`` times twice as wide (range bins k//2, mean bins k//2 + 8 each time)."""
    for _ in range(min(steps, 64)):
        out = np.zeros_like(hist)
        np.add.at(out, (np.arange(BINS)[:, None] // 2, np.arange(BINS)[None, :] // 2 + BINS // 4), hist)
        hist = out
    return hist


@dataclass(eq=False)
class Rainflow:
    """A streamed rainflow count of one series and its binned cycles (module docstring); mergeable."""

    hist: np.ndarray = field(default_factory=lambda: np.zeros((BINS, BINS)))  # [range bin, mean bin] cycles
    exponent: int = _EMPTY  # bin width 2^exponent [unit of the series]
    _state: np.ndarray = field(default_factory=lambda: np.zeros(STATE_SIZE), repr=False)
    _stack: np.ndarray = field(default_factory=lambda: np.zeros(64), repr=False)
    finished: bool = False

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
        out = (np.empty(values.size), np.empty(values.size), np.empty(values.size))
        k = _feed(values, self._stack, self._state, *out)
        self._bin(*(o[:k] for o in out))

    def finish(self) -> None:
        """The end of the record: the last sample is a reversal, the residue counts as half cycles."""
        if self.finished:
            return
        n = int(self._state[S_SIZE]) + 2
        out = (np.empty(n), np.empty(n), np.empty(n))
        k = _finish(self._stack, self._state, *out)
        self._bin(*(o[:k] for o in out))
        self.finished = True

    def _bin(self, ranges: np.ndarray, means: np.ndarray, counts: np.ndarray) -> None:
        if ranges.size == 0:
            return
        e = _exponent(float(ranges.max()), float(np.abs(means).max()))
        if self.exponent == _EMPTY:
            self.exponent = e
        elif e > self.exponent:
            self.hist = _coarsened(self.hist, e - self.exponent)
            self.exponent = e
        w = 2.0**self.exponent
        i = np.minimum((ranges / w).astype(np.int64), BINS - 1)
        j = np.clip(np.floor(means / w).astype(np.int64) + BINS // 2, 0, BINS - 1)
        np.add.at(self.hist, (i, j), counts)

    def scaled(self, factor: float) -> Rainflow:
        """The counts times ``factor`` (a record that occurs ``factor`` times); a finished copy."""
        return Rainflow(self.hist * factor, self.exponent, finished=True)

    def merge(self, other: Rainflow) -> Rainflow:
        """Both records' cycles (no cycle is formed between them), at the coarser of the two widths."""
        if self.exponent == _EMPTY:
            return Rainflow(other.hist.copy(), other.exponent, finished=True)
        if other.exponent == _EMPTY:
            return Rainflow(self.hist.copy(), self.exponent, finished=True)
        e = max(self.exponent, other.exponent)
        hist = _coarsened(self.hist, e - self.exponent) + _coarsened(other.hist, e - other.exponent)
        return Rainflow(hist, e, finished=True)

    @property
    def width(self) -> float | None:
        """The bin width [unit of the series], or None with no cycle."""
        return None if self.exponent == _EMPTY else 2.0**self.exponent

    def range_edges(self) -> np.ndarray:
        return np.arange(BINS + 1) * (self.width or 0.0)

    def mean_edges(self) -> np.ndarray:
        return (np.arange(BINS + 1) - BINS // 2) * (self.width or 0.0)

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
    k = _feed(values, stack, state, *out)
    cycles = list(zip(*(o[:k].tolist() for o in out), strict=True))
    k = _finish(stack, state, *out)
    return cycles + list(zip(*(o[:k].tolist() for o in out), strict=True))
