"""Rolling fatigue and wear of preloaded screws and bearings (paper section 4.4, eq 17-18).

    Q = integral of |F_side(t)|^j |V(t)|^k dt,   rolling fatigue j = 3, k = 1; wear j = 1, k = 1

per contact side ("thread/tooth side"), per time interval and per stroke interval. F_side
[N] is the load on one of the two contact sets of a preloaded double nut (or bearing pair),
V [m/s] the sliding/rolling speed; Q is in N^j (m/s)^k s (N^j m for k = 1). Pure
functions and a small mergeable accumulator, numpy only, SI units, no I/O.

Derivation (sphere/plane Hertz contact, the paper's "equivalent non-linear stiffness")
---------------------------------------------------------------------------------------
Each contact set follows F_i = c delta_i^(3/2). The preload F_pr sets both to delta_0,
F_pr = c delta_0^(3/2). An external load F moves the nut by x, delta_1 = delta_0 + x,
delta_2 = delta_0 - x, and F = F_1 - F_2. In u = x / delta_0 and phi = F / F_pr:

    F_1 / F_pr = (1 + u)^(3/2),   F_2 / F_pr = (1 - u)^(3/2),   phi = (1 + u)^(3/2) - (1 - u)^(3/2).

* Loss of contact: side 2 unloads completely at u = 1, i.e. F = F_tr = 2^(3/2) F_pr
  = 2.828 F_pr (the paper's 2.8). Beyond, side 1 carries F alone, side 2 nothing (eq 18).
* Exact share: with p = sqrt(1 + u), q = sqrt(1 - u) (p^2 + q^2 = 2) and s = p - q,
  phi = (p - q)(p^2 + pq + q^2) = s (3 - s^2 / 2), the depressed cubic s^3 - 6 s + 2 phi = 0.
  For |phi| < 2^(3/2) it has three real roots; the one in [-sqrt 2, sqrt 2] is
  s = 2 sqrt(2) cos(acos(-phi / 2^(3/2)) / 3 - 2 pi / 3), and u = s sqrt(4 - s^2) / 2.
* Linear law of eq 17: at F = 0 both sides share F equally (tangent slope 1/2); at
  F = F_tr the loaded side carries F_tr, the unloaded one 0. The secant between these two
  points gives the loaded side F_pr + (1 - 2^(-3/2)) F = F_pr + 0.646 F and the unloaded
  side F_pr - 2^(-3/2) F = F_pr - 0.354 F: the paper's 0.64 and 0.36, rounded so that
  their sum stays 1 (force balance F_1 - F_2 = F). F_1 is convex in F, so the secant lies
  above it: the linear law overestimates both sides' loads (conservative), by at most
  0.1226 F_pr, at |F| = 1.598 F_pr where the exact slope dF_1/dF = p / (p + q) is 0.646
  (numbers from tests/physics/test_fatigue.py).

So, for either sign of F, with the derived constants LOADED_SHARE and UNLOADED_SHARE,

    F_relieved = max(F_pr - UNLOADED_SHARE |F|, 0),   F_pressed = F_relieved + |F|,

where the pressed side is "+" for F > 0 and "-" for F < 0. The max(., 0) is the loss of
contact (eq 17's indicator, eq 18 beyond F_tr) and is continuous at F_tr because
UNLOADED_SHARE F_tr = F_pr exactly. With F_pr = 0 this is eq 18: Q+ collects F > 0 only,
Q- collects F < 0 only.

Departures from the converted text of eq 17-18 (the physics above decides)
-------------------------------------------------------------------------
1. Coefficients by role, not by side. The converted eq 17 gives side "+" F_pr + 0.64 F and
   side "-" F_pr - 0.36 F for both signs of F. For F < 0, side "+" is the relieved side: the
   converted form reaches zero at F = -1.56 F_pr and its absolute value then grows again
   (a tensile contact, 0.79 F_pr at F = -2.8 F_pr), although its own indicator says contact
   lasts until -2.8 F_pr. That bound only fits a relieved side losing 0.36 |F|
   (F_pr - 0.36 * 2.8 F_pr = -0.008 F_pr, about 0). So the pressed side takes 0.64 |F| and
   the relieved side loses 0.36 |F| whatever the sign: side "+" is F_pr + 0.36 F for
   F < 0, side "-" is F_pr + 0.64 |F| for F < 0.
2. Beyond contact loss, eq 18 rather than eq 17. The converted eq 17 bounds side "+" only
   from below (F >= -2.8 F_pr), so it would keep F_pr + 0.64 F for F > F_tr; there the
   pressed side carries F alone (eq 18, "when contact is lost"). Eq 17 holds for
   |F| < F_tr and eq 18 beyond, with no jump at F_tr (see above).
3. Exact secant constants 1 - 2^(-3/2), 2^(-3/2), 2^(3/2) instead of the rounded 0.64, 0.36,
   2.8 (under 1 % apart): the rounded ones leave a step of 0.018 F_pr at F_tr. The paper's
   values are tested against these.
4. The absolute values |.| of eq 17-18 are redundant here: every side load is >= 0.

Integration: trapezoidal in time on the (finite) samples given, i.e. the exact integral of
the rate r = F_side^j |V|^k taken as linear in time between samples; the position is taken
as linear in time too. Per time and per stroke interval (paper: "on time intervals" and
"on position intervals"): the simple rule would attribute each sampling interval's
contribution to the bin of its midpoint, which misplaces the part of an interval that
crosses a bin edge. A finer attribution splits such intervals at the edges they cross,
each piece taking the integral of the linear rate over its fraction of the interval. That
split is exact for the trapezoid and cheap (its cost grows with the number of edge
crossings only), so it is what is done here. The bins then add up to the total, up to
rounding, when the edges cover the whole record.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

LOSS_OF_CONTACT_FACTOR = 2.0**1.5  # F_tr / F_pr = 2^(3/2) = 2.828 (paper: 2.8)
UNLOADED_SHARE = 2.0**-1.5  # the relieved side loses 0.354 |F| (paper: 0.36)
LOADED_SHARE = 1.0 - UNLOADED_SHARE  # the pressed side gains 0.646 |F| (paper: 0.64)

# The paper's rounded constants (eq 17, 4.4.1), kept for tests and comparison only.
PAPER_LOADED_SHARE = 0.64
PAPER_UNLOADED_SHARE = 0.36
PAPER_LOSS_OF_CONTACT_FACTOR = 2.8

ROLLING_FATIGUE = (3, 1)  # (j, k), paper 4.4.1
WEAR = (1, 1)

# add() works through its input in blocks of this many samples: bounded temporaries (a few
# times 8 MB) and cache-friendly passes. The result is exact under any split, so this only
# changes speed and memory.
_BLOCK = 1 << 20


# ---- contact loads -----------------------------------------------------------------------------


def loss_of_contact_load(preload: float) -> float:
    """F_tr [N] = 2^(3/2) F_pr: the external load at which the relieved side loses contact (paper 4.4.1)."""
    _check_preload(preload)
    return LOSS_OF_CONTACT_FACTOR * float(preload)


def _check_preload(preload: float) -> None:
    if not preload >= 0.0:  # also rejects NaN
        raise ValueError(f"preload {preload} N must be >= 0")


def _relieved_exact(abs_force: np.ndarray, preload: float) -> np.ndarray:
    """Load [N] of the relieved side, exact Hertz share (see the module notes), for |F| = abs_force."""
    if preload == 0.0:
        return np.zeros_like(abs_force)
    # Clip at contact loss: beyond it the relieved side is unloaded (u = 1), and acos needs
    # its argument in [-1, 1].
    phi = np.minimum(abs_force / preload, LOSS_OF_CONTACT_FACTOR)
    theta = np.arccos(-phi / LOSS_OF_CONTACT_FACTOR)
    s = LOSS_OF_CONTACT_FACTOR * np.cos(theta / 3.0 - 2.0 * math.pi / 3.0)
    # u from s rather than q = (sqrt(4 - s^2) - s) / 2 from s: near contact loss acos is
    # ill-conditioned (s carries ~1e-8 relative error) but du/ds -> 0 there, so u, and hence
    # F_pr (1 - u)^(3/2), stays accurate to rounding.
    u = np.minimum(0.5 * s * np.sqrt(np.maximum(4.0 - s * s, 0.0)), 1.0)
    return preload * (1.0 - u) ** 1.5


def contact_loads(force, preload: float, exact: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """(F_plus_side, F_minus_side) [N], both >= 0, under the external load ``force`` [N] (paper eq 17-18).

    Side "+" is pressed by a positive load, side "-" by a negative one; preload F_pr [N] >= 0.
    Linear law (default): the relieved side carries max(F_pr - 0.354 |F|, 0), the pressed
    side that plus |F| (the secant of the exact law, eq 17 read as in the module notes;
    eq 18 for |F| >= F_tr or F_pr = 0). exact=True: the exact Hertz share. In both,
    F_plus - F_minus = F.
    """
    _check_preload(preload)
    f = np.asarray(force, dtype=float)
    shape = f.shape
    f = f.reshape(-1)  # 1-D, so that the in-place operations below also work on a scalar
    a = np.abs(f)
    if exact:
        relieved = _relieved_exact(a, float(preload))
    else:
        relieved = np.multiply(a, -UNLOADED_SHARE, out=a)  # reuse a's buffer: this runs on every sample
        relieved += preload
        np.maximum(relieved, 0.0, out=relieved)
    # Each side is the relieved load plus the part of |F| that presses it, so that
    # F_plus - F_minus = F. max(F, 0) - F = max(-F, 0) exactly in floating point.
    plus = np.maximum(f, 0.0)
    minus = plus - f
    plus += relieved
    minus += relieved
    return plus.reshape(shape), minus.reshape(shape)


# ---- the accumulator ---------------------------------------------------------------------------


def _power(x: np.ndarray, p: float, out: np.ndarray | None = None) -> np.ndarray:
    """x^p for x >= 0, into out if given. The small integer exponents (the paper's 1 and 3)
    by multiplication, several times faster than np.power."""
    if p == 1:
        if out is None:
            return x
        out[...] = x
        return out
    if p in (2, 3, 4):
        out = np.multiply(x, x, out=out)
        for _ in range(int(p) - 2):
            out *= x
        return out
    return np.power(x, p, out=out)


def _rates(
    speed: np.ndarray, force: np.ndarray, preload: float, j: float, k: float, exact: bool, out: np.ndarray
) -> np.ndarray:
    """Instantaneous damage rates F_side^j |V|^k into out, shape (2, n): row 0 side "+", row 1 side "-"."""
    plus, minus = contact_loads(force, preload, exact)
    _power(plus, j, out=out[0])
    _power(minus, j, out=out[1])
    if k != 0:  # |V|^0 = 1: time at load
        out *= _power(np.abs(speed), k)
    return out


def _bin_index(x: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Bin of each x for bins [e_m, e_m+1), shifted by one: 0 below edges[0], n_bins + 1 above the last edge.

    The last edge itself belongs to the last bin (the np.histogram convention), so that an
    actuator resting exactly on an end-stop edge is counted.
    """
    i = np.searchsorted(edges, x, side="right")
    i[x == edges[-1]] = len(edges) - 1
    return i


def _sorted_bin_index(t: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """_bin_index() for non-decreasing t, from len(edges) searches instead of len(t).

    Sample i is at or above edge m (m < last) from the first index with t >= e_m on, and
    above the last edge from the first index with t > e_last on.
    """
    first = np.empty(len(edges) + 2, dtype=np.intp)
    first[0] = 0
    first[1:-2] = np.searchsorted(t, edges[:-1], side="left")
    first[-2] = np.searchsorted(t, edges[-1], side="right")
    first[-1] = t.size
    return np.repeat(np.arange(len(edges) + 1), np.diff(first))


def _binned(
    coord: np.ndarray, bins: np.ndarray, dt: np.ndarray, r: np.ndarray, c: np.ndarray, edges: np.ndarray
) -> np.ndarray:
    """Per-bin sums, shape (2, n_bins + 2) with an under- and an overflow slot, of the trapezoid intervals.

    Sample i is at coordinate coord[i] (time or position, taken as linear in time between
    samples), in shifted bin bins[i], with rates r[:, i]; interval i (samples i, i + 1)
    lasts dt[i] and contributes c[:, i]. An interval with both ends in one bin goes to that
    bin; runs of such intervals are summed with one reduceat. An interval crossing bin edges
    is split where it crosses them, each piece taking the integral of the interval's linear
    rate over its fraction of the interval: exact, and the pieces sum to the interval's
    trapezoid. Cost: a few passes over the samples, plus one entry per bin edge crossed.
    """
    n_out = len(edges) + 1
    out = np.zeros((2, n_out))
    n = c.shape[1]
    cross = np.flatnonzero(bins[1:] != bins[:-1])
    # One reduceat over [0, K0), [K0, K0 + 1), [K0 + 1, K1), ... for the crossing intervals
    # K: the even slots are runs within one bin, the odd ones the crossing intervals alone.
    idx = np.empty(2 * cross.size + 1, dtype=np.intp)
    idx[0] = 0
    idx[1::2] = cross
    idx[2::2] = cross + 1
    if idx[-1] == n:  # the record ends with a crossing: no run after it
        idx = idx[:-1]
    sums = np.add.reduceat(c, idx, axis=1)
    run_start = idx[0::2]
    run_end = np.append(idx[1::2], n)[: run_start.size]
    runs = sums[:, 0::2]
    runs[:, run_start == run_end] = 0.0  # reduceat gives c[i], not 0, for an empty run [i, i)
    for side in (0, 1):
        out[side] = np.bincount(bins[run_start], weights=runs[side], minlength=n_out)
    if not cross.size:
        return out
    c_cross = sums[:, 1::2]

    # Crossing intervals, split at each bin edge they cross. With l the fraction of the
    # interval and G(l) = dt l (2 r_a + l (r_b - r_a)) / 2 the integral of its linear rate
    # from 0 to l, the piece between two crossed edges is G(l_out) - G(l_in): add G(l_q) to
    # the bin left at edge q, subtract it from the bin entered, and the whole interval
    # to the bin where it ends. Exact for the trapezoid, and the pieces sum to it.
    a, b = bins[cross], bins[cross + 1]
    n_edges = np.abs(b - a)
    step = np.sign(b - a)
    rep = np.repeat(np.arange(cross.size), n_edges)
    q = np.arange(rep.size) - (np.cumsum(n_edges) - n_edges)[rep]  # 0 .. n_edges - 1 per interval
    up = step[rep]
    left = a[rep] + up * q
    entered = left + up
    # Shifted bin m spans [edges[m - 1], edges[m]]: leaving m upwards crosses edges[m],
    # downwards edges[m - 1].
    edge = edges[np.where(up > 0, left, entered)]
    x0 = coord[cross]
    lam = np.clip((edge - x0[rep]) / (coord[cross + 1] - x0)[rep], 0.0, 1.0)  # clip: rounding only
    hdt = 0.5 * dt[cross][rep]
    for side in (0, 1):
        ra = r[side, cross]
        g = hdt * lam * (2.0 * ra[rep] + lam * (r[side, cross + 1] - ra)[rep])
        out[side] += np.bincount(left, weights=g, minlength=n_out)
        out[side] -= np.bincount(entered, weights=g, minlength=n_out)
        out[side] += np.bincount(b, weights=c_cross[side], minlength=n_out)
    return out


def _check_edges(edges, name: str) -> np.ndarray:
    e = np.array(edges, dtype=float)
    if e.ndim != 1 or e.size < 2 or not np.all(np.diff(e) > 0.0):
        raise ValueError(f"{name} must be a 1-D strictly increasing array of at least 2 edges")
    e.setflags(write=False)
    return e


@dataclass(frozen=True)
class Peak:
    """The largest instantaneous damage rate F_side^j |V|^k [N^j (m/s)^k] of one side, where and when."""

    rate: float
    time: float  # [s]
    position: float  # [m]

    def _key(self) -> tuple[float, float, float]:
        # Total order for merging: larger rate first, then earlier, then lower position.
        # Deterministic ties make merge associative and commutative.
        return (-self.rate, self.time, self.position)


def _better(a: Peak | None, b: Peak | None) -> Peak | None:
    if a is None:
        return b
    if b is None:
        return a
    return a if a._key() <= b._key() else b


@dataclass(frozen=True, eq=False)  # eq=False: numpy fields have no truth value
class DamageResult:
    """Accumulated damage Q+ and Q- (paper eq 17-18) [N^j (m/s)^k s], totals and per bin.

    q_*_time[i] is the damage in time_edges[i] .. time_edges[i + 1] [s], q_*_stroke[i] in
    stroke_edges[i] .. stroke_edges[i + 1] [m] (paper fig 17); damage outside the edges is in
    the totals only. peak_plus / peak_minus: the largest instantaneous rate per side (None
    before any sample). preload [N], j, k and exact describe the law (None if empty).
    """

    q_plus: float
    q_minus: float
    time_edges: np.ndarray
    q_plus_time: np.ndarray
    q_minus_time: np.ndarray
    stroke_edges: np.ndarray
    q_plus_stroke: np.ndarray
    q_minus_stroke: np.ndarray
    peak_plus: Peak | None
    peak_minus: Peak | None
    preload: float | None
    j: float | None
    k: float | None
    exact: bool | None


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(eq=False)
class DamageAccumulator:
    """Q+ and Q- (paper eq 17-18) over a record fed a chunk at a time; a small mergeable partial result.

    time_edges [s] and stroke_edges [m] are the bin edges (strictly increasing). One
    accumulator integrates one law (preload, j, k, exact): add() refuses a different one.

    Chunk invariance: the last sample of each chunk is carried to the next add(), so the
    interval across a chunk boundary is integrated exactly once and the result does not
    depend on how a record is cut. merge() is for independent records (flights, workers):
    sums add, the larger peak wins, and no interval is formed between the two records. To
    cut one record between workers exactly, let each worker start with the previous one's
    last sample. A merged accumulator has no carried sample: a further add() starts a new
    record.
    """

    time_edges: np.ndarray
    stroke_edges: np.ndarray
    _total: np.ndarray = field(init=False, repr=False)
    _by_time: np.ndarray = field(init=False, repr=False)
    _by_stroke: np.ndarray = field(init=False, repr=False)
    _peaks: list = field(init=False, repr=False)
    _last: tuple | None = field(init=False, repr=False, default=None)  # (t, x, rates (2,)) of the last sample
    _law: tuple | None = field(init=False, repr=False, default=None)  # (preload, j, k, exact)

    def __post_init__(self) -> None:
        self.time_edges = _check_edges(self.time_edges, "time_edges")
        self.stroke_edges = _check_edges(self.stroke_edges, "stroke_edges")
        self._total = np.zeros(2)
        # Per-bin sums carry an underflow slot first and an overflow slot last (see _binned).
        self._by_time = np.zeros((2, self.time_edges.size + 1))
        self._by_stroke = np.zeros((2, self.stroke_edges.size + 1))
        self._peaks = [None, None]

    def _set_law(self, preload: float, j: float, k: float, exact: bool) -> None:
        _check_preload(preload)
        law = (float(preload), float(j), float(k), bool(exact))
        if self._law is None:
            self._law = law
        elif self._law != law:
            raise ValueError(f"law (preload, j, k, exact) {law} differs from this accumulator's {self._law}")

    def add(self, time, position, speed, force, preload: float, j: float, k: float, exact: bool = False) -> None:
        """Integrate one chunk of samples: time [s] (non-decreasing, after the previous chunk), position [m],
        speed [m/s], force [N] (1-D, same length), preload [N], exponents j, k (paper eq 17-18)."""
        self._set_law(preload, j, k, exact)
        t, x, v, f = (np.asarray(a, dtype=float) for a in (time, position, speed, force))
        if t.ndim != 1 or not t.shape == x.shape == v.shape == f.shape:
            raise ValueError("time, position, speed and force must be 1-D arrays of the same length")
        if t.size == 0:
            return
        for lo in range(0, t.size, _BLOCK):
            self._add_block(t, x, v, f, lo, min(lo + _BLOCK, t.size))

    def _add_block(self, t: np.ndarray, x: np.ndarray, v: np.ndarray, f: np.ndarray, lo: int, hi: int) -> None:
        """Integrate samples lo .. hi - 1 of one add() call, after the carried sample."""
        preload, j, k, exact = self._law
        tb, xb = t[lo:hi], x[lo:hi]
        if np.any(tb[1:] < tb[:-1]):
            raise ValueError("time must be non-decreasing")
        carry = self._last
        if carry is not None and tb[0] < carry[0]:
            raise ValueError(f"chunk starts at {tb[0]} s, before the previous chunk's last sample {carry[0]} s")
        # Slot 0 holds the carried sample's rates, reused rather than recomputed, so that the
        # interval across a chunk boundary is bit-identical to the one of an unsplit record.
        r = np.empty((2, hi - lo + 1))
        _rates(v[lo:hi], f[lo:hi], preload, j, k, exact, out=r[:, 1:])
        # Peaks over the new samples only (the carried one was counted with its own chunk);
        # argmax takes the first, i.e. earliest, of equal maxima, as merge() does.
        for side in (0, 1):
            i = int(np.argmax(r[side, 1:]))
            self._peaks[side] = _better(self._peaks[side], Peak(float(r[side, i + 1]), float(tb[i]), float(xb[i])))
        if carry is None:
            r = r[:, 1:]
        else:
            r[:, 0] = carry[2]
            if lo > 0:  # the carried sample is the previous block's last one, still in the arrays
                tb, xb = t[lo - 1 : hi], x[lo - 1 : hi]
            else:
                tb, xb = np.concatenate(([carry[0]], tb)), np.concatenate(([carry[1]], xb))
        self._last = (float(tb[-1]), float(xb[-1]), r[:, -1].copy())
        if tb.size < 2:
            return
        dt = tb[1:] - tb[:-1]
        c = r[:, :-1] + r[:, 1:]
        c *= 0.5 * dt
        self._total += c.sum(axis=1)
        self._by_time += _binned(tb, _sorted_bin_index(tb, self.time_edges), dt, r, c, self.time_edges)
        self._by_stroke += _binned(xb, _bin_index(xb, self.stroke_edges), dt, r, c, self.stroke_edges)

    def merge(self, other: DamageAccumulator) -> DamageAccumulator:
        """A new accumulator holding both records' damage (sums add, larger peak wins); self, other unchanged.

        Associative and commutative (up to the rounding of the sums); both need the same
        edges and law.
        """
        if not (
            np.array_equal(self.time_edges, other.time_edges) and np.array_equal(self.stroke_edges, other.stroke_edges)
        ):
            raise ValueError("cannot merge accumulators with different bin edges")
        if self._law is not None and other._law is not None and self._law != other._law:
            raise ValueError(f"cannot merge accumulators of different laws {self._law} and {other._law}")
        out = DamageAccumulator(self.time_edges, self.stroke_edges)
        out._law = self._law if self._law is not None else other._law
        out._total = self._total + other._total
        out._by_time = self._by_time + other._by_time
        out._by_stroke = self._by_stroke + other._by_stroke
        out._peaks = [_better(a, b) for a, b in zip(self._peaks, other._peaks, strict=True)]
        return out

    def scaled(self, factor: float) -> DamageAccumulator:
        """A new accumulator with every sum times ``factor`` (a record that occurs ``factor`` times); no carry."""
        out = self.merge(DamageAccumulator(self.time_edges, self.stroke_edges))
        out._total = out._total * factor
        out._by_time = out._by_time * factor
        out._by_stroke = out._by_stroke * factor
        return out

    def result(self) -> DamageResult:
        """A frozen snapshot of the damage so far (paper eq 17-18, fig 17)."""
        law = self._law if self._law is not None else (None, None, None, None)
        return DamageResult(
            q_plus=float(self._total[0]),
            q_minus=float(self._total[1]),
            time_edges=self.time_edges,
            q_plus_time=_frozen(self._by_time[0, 1:-1]),
            q_minus_time=_frozen(self._by_time[1, 1:-1]),
            stroke_edges=self.stroke_edges,
            q_plus_stroke=_frozen(self._by_stroke[0, 1:-1]),
            q_minus_stroke=_frozen(self._by_stroke[1, 1:-1]),
            peak_plus=self._peaks[0],
            peak_minus=self._peaks[1],
            preload=law[0],
            j=law[1],
            k=law[2],
            exact=law[3],
        )


# ---- reading the distribution, and the equivalent profile (paper 4.4.2) ------------------------

# damage_band compares partial sums with share * total: a band counts as holding the share
# when it misses it by at most this many ulps of the total, the rounding of a cumulative
# sum over a few thousand bins, so that share = 1 finds the band of all damaged bins.
_BAND_ULPS = 64


def damage_band(stroke_edges, damage_per_bin, share: float = 0.9) -> tuple[float, float]:
    """(center, half-width) [m] of the narrowest contiguous run of bins holding ``share`` of the damage.

    stroke_edges [m] (n + 1, increasing), damage_per_bin (n, >= 0), 0 < share <= 1. The
    band spans whole bins, from the lower edge of its first to the upper edge of its last;
    among equally narrow bands the one holding more damage, then the lowest, is chosen.
    Paper 4.4.2: fatigue "impacts a very short portion of total stroke" (fig 17).
    """
    e = _check_edges(stroke_edges, "stroke_edges")
    d = np.asarray(damage_per_bin, dtype=float)
    if d.shape != (e.size - 1,):
        raise ValueError(f"damage_per_bin has shape {d.shape}, expected ({e.size - 1},)")
    if not np.all(d >= 0.0):
        raise ValueError("damage_per_bin must be >= 0")
    if not 0.0 < share <= 1.0:
        raise ValueError(f"share {share} must be in (0, 1]")
    c = np.concatenate(([0.0], np.cumsum(d)))  # c[m] = damage of bins 0 .. m-1
    total = c[-1]
    if total <= 0.0:
        raise ValueError("no damage: the band is undefined")
    need = share * total - _BAND_ULPS * np.spacing(total)
    # For each first bin i, the smallest end edge index m > i with c[m] - c[i] >= need.
    start = np.arange(d.size)
    end = np.searchsorted(c, c[start] + need, side="left")
    end = np.maximum(end, start + 1)
    ok = end <= d.size
    start, end = start[ok], end[ok]
    width = e[end] - e[start]
    held = c[end] - c[start]
    best = np.lexsort((start, -held, width))[0]  # narrowest, then most damage, then lowest
    lo, hi = float(e[start[best]]), float(e[end[best]])
    return 0.5 * (lo + hi), 0.5 * (hi - lo)


def _speed_moment(amplitude: float, frequency: float, k: float) -> float:
    """Integral of |V|^k over one cycle of x = c + A sin(2 pi f t) [(m/s)^k s].

    |V| = A w |cos(w t)|, w = 2 pi f, and the mean of |cos|^k over a cycle is
    Gamma((k + 1)/2) / (sqrt(pi) Gamma(k/2 + 1)); for k = 1 the integral is 4 A (the path
    of one cycle), for k = 0 the period 1/f.
    """
    if amplitude < 0.0 or frequency <= 0.0:
        raise ValueError("amplitude must be >= 0 and frequency > 0")
    if k == 1:
        return 4.0 * amplitude  # exact, no rounding through pi and Gamma
    mean = math.gamma(0.5 * (k + 1.0)) / (math.sqrt(math.pi) * math.gamma(0.5 * k + 1.0))
    return (amplitude * 2.0 * math.pi * frequency) ** k * mean / frequency


def sine_damage(
    cycles: float,
    amplitude: float,
    frequency: float,
    load: float,
    preload: float,
    j: float,
    k: float,
    exact: bool = False,
) -> tuple[float, float]:
    """(Q+, Q-) of ``cycles`` cycles of x = c + A sin(2 pi f t) under a constant load [N] (paper 4.4.2), closed form.

    Q_side = cycles * F_side^j * integral over a cycle of |V|^k; amplitude A [m],
    frequency f [Hz], preload [N]; F_side from contact_loads(load, preload, exact).
    """
    per_cycle = _speed_moment(amplitude, frequency, k)
    plus, minus = contact_loads(load, preload, exact)
    return float(cycles * _power(plus, j) * per_cycle), float(cycles * _power(minus, j) * per_cycle)


def equivalent_sine_cycles(
    total_damage: float,
    amplitude: float,
    frequency: float,
    load: float,
    preload: float,
    j: float,
    k: float,
    exact: bool = False,
) -> float:
    """Cycles N of x = c + A sin(2 pi f t) under a constant load [N] with the damage ``total_damage`` (paper 4.4.2).

    The paper's equivalent profile: "1.6 % of the half stroke and a 0.45 Hz sinusoidal
    movement under 1/2 F_max". total_damage is matched on the side the load presses
    (side "+" for load >= 0, side "-" otherwise), the side that wears: N = total / (damage
    of one cycle on that side), see sine_damage(), which gives the other side's damage too.
    """
    plus, minus = sine_damage(1.0, amplitude, frequency, load, preload, j, k, exact)
    per_cycle = plus if load >= 0.0 else minus
    if per_cycle <= 0.0:
        raise ValueError("the equivalent profile does no damage (zero amplitude, or zero load without preload)")
    return total_damage / per_cycle


def sine_amplitude_for_band(band_half_width: float, share: float) -> float:
    """Amplitude A [m] of the sine whose own ``share``-band is ``band_half_width`` wide either side.

    Notes: over a cycle of x = c + A sin(w t) the damage of eq 17-18 per unit stroke is
    F^j |V|^(k-1) (|V| dt = dx): uniform over [c - A, c + A] for k = 1 (the paper's
    fatigue and wear laws), so the narrowest band holding ``share`` of it is
    share * A either side of c, and A = band_half_width / share. (For k != 1 the
    density is (1 - u^2)^((k-1)/2), u = (x - c)/A, and this A is only a first estimate:
    the proof's band shows the difference.)
    """
    if not 0.0 < share <= 1.0:
        raise ValueError(f"share {share} must be in (0, 1]")
    return band_half_width / share


def end_sine_amplitude(half_stroke: float, band_half_width: float, share: float) -> float:
    """Amplitude a [m] of the two end sines whose ``share``-band is ``band_half_width`` wide (k = 1).

    The two-level profile: two sine levels of amplitude a at the two ends of the stroke
    used, centred at c -+ (R - a) (R the half stroke), the same frequency and load, half
    the cycles each; it stays inside [c - R, c + R] and puts the damage at the stroke's
    ends, where a single sine inside the stroke cannot (its band is at most share * R).

    Notes (k = 1, so each level's damage is uniform over its 2a, and each holds half):
    for a <= R/2 the levels do not overlap, and a band holding share >= 1/2 of the damage
    spans both: it leaves out 1 - share of it at the outer ends, each unit of damage
    share being 4a of stroke there, so its half-width is h = R - 2 a (1 - share), and
    a = (R - h) / (2 (1 - share)). At a = R/2 the levels touch and give the full-stroke
    sine's uniform band (h = share R); as a -> 0, h -> R. band_half_width is clipped to
    [share R, R] (a in (0, R/2]); where it reaches R the levels are points (a = 0),
    which the caller bounds by its stroke resolution.
    """
    if not 0.5 <= share < 1.0:
        raise ValueError(f"share {share} must be in [0.5, 1) for the two end sines")
    h = min(max(band_half_width, share * half_stroke), half_stroke)
    return (half_stroke - h) / (2.0 * (1.0 - share))


# ---- S-N curves and counted cycles: Basquin, Palmgren-Miner, the damage-equivalent load ----------
#
# Generic over what S is (a load range [N or N*m], a stress range [Pa]): the curves and sums
# below take S in the unit of the curve, and the cycles' ranges as a rainflow count gives them
# (emaspec.physics.rainflow: RangeLaw sums n_i S_i^m over a band of ranges).


def basquin_cycles(s_range, knee_range: float, knee_cycles: float, exponent: float, exponent_below=None):
    """Cycles to failure N(S) [-] of a Basquin S-N curve with a knee, at ranges ``s_range`` [unit of S].

    Notes: N = N_k (S / S_k)^(-m) for S >= S_k (the knee at range S_k [unit of S] and N_k
    cycles [-], slope m [-]); below the knee N = N_k (S / S_k)^(-m2) with the second slope
    ``exponent_below`` m2 (Haibach's m2 = 2 m - 1, or the IIW/Eurocode 3 m2 = m + 2), or the
    same m where None (one slope). References: Basquin 1910; Haibach, Betriebsfestigkeit (2006) ch 3.
    """
    s = np.asarray(s_range, dtype=float)
    m2 = exponent if exponent_below is None else exponent_below
    with np.errstate(divide="ignore"):
        ratio = s / knee_range
        return knee_cycles * np.where(s >= knee_range, ratio ** (-exponent), ratio ** (-m2))


def sn_bands(knee_range: float, exponent: float, exponent_below=None) -> tuple[tuple[float, float, float], ...]:
    """The range bands (m, low, high) whose sums n S^m give Miner's damage of the curve above (miner_damage)."""
    m2 = exponent if exponent_below is None else exponent_below
    return ((exponent, knee_range, math.inf), (m2, 0.0, knee_range))


def miner_damage(
    sum_above: float, sum_below: float, knee_range: float, knee_cycles: float, exponent: float, exponent_below=None
) -> float:
    """Palmgren-Miner damage D = sum n_i / N(S_i) [-] from the sums of range powers over the two bands.

    Notes: with the curve of basquin_cycles, n / N(S) = n S^m / (N_k S_k^m) above the knee, so
    D = sum_{S >= S_k} n S^m / (N_k S_k^m) + sum_{S < S_k} n S^m2 / (N_k S_k^m2): ``sum_above`` =
    sum_{S >= S_k} n S^m [unit^m], ``sum_below`` = sum_{S < S_k} n S^m2 [unit^m2] (sn_bands).
    D = 1 is the predicted failure. References: Palmgren 1924, Miner 1945.
    """
    m2 = exponent if exponent_below is None else exponent_below
    return sum_above / (knee_cycles * knee_range**exponent) + sum_below / (knee_cycles * knee_range**m2)


def damage_equivalent_load(sum_n_s_m: float, exponent: float, reference_cycles: float) -> float:
    """The damage-equivalent load range L_eq [unit of S] of counted cycles at Wöhler exponent m.

    Notes: L_eq = (sum n_i S_i^m / N_ref)^(1/m), S_i the cycles' ranges, n_i their counts (a
    half cycle 0.5), ``sum_n_s_m`` = sum n_i S_i^m [unit^m], N_ref ``reference_cycles`` [-]: the
    constant range that, N_ref times, does the damage of the spectrum on any S-N curve of slope m
    (wetb.fatigue_tools.fatigue.eq_load; IEC TS 62600-3:2020 eq for the DEL; ranges, not amplitudes).
    """
    if not sum_n_s_m > 0.0:
        return 0.0
    return (sum_n_s_m / reference_cycles) ** (1.0 / exponent)
