"""The fused per-sample pass of the reduction (numba): one loop a chunk over what the stages need.

The numpy stages each made their own passes over a chunk (contact loads and damage rates
twice, time and stroke binning twice, phase masks, extremes, square-load blocks): the
loop below makes one. For each sample i of a chunk, after the carried last sample of the
previous chunk:

- the damage rates r[L, s] = F_s^j_L |V|^k_L of both laws L (rolling fatigue, wear) on both
  contact sides s, with the linear contact law of emaspec.physics.fatigue.contact_loads
  (paper eq 17-18: F_relieved = max(F_pr - 0.354 |F|, 0), F_pressed = F_relieved + |F|);
- the trapezoid c = (r_{i-1} + r_i) dt / 2 of the interval ending at i, added to the totals,
  to its time bin and to its stroke bin, an interval that crosses bin edges split where it
  crosses them, each piece taking the integral of the interval's linear rate over its
  fraction of the interval (as emaspec.physics.fatigue._binned: exact for the trapezoid);
  and to the flight phase of its start sample, with its duration;
- the integrals of |F|^3 |V| and |V| (the equivalent dynamic load of a rolling screw over
  the travelled distance), totals and per phase;
- the extremes of |F|, |V|, |a| (first occurrence), the stroke used, per-phase maxima;
- the square load F^2, linear between samples (the thermal filter's first-order hold),
  integrated by trapezoids into thermal blocks of ``per_block`` sampling intervals: each
  block's mean is the exact mean of that interpolant over the block (paper eq 20-22).

Also the 3-bar kinematics per sample (paper 4.3, exact geometry, C at the origin):
B = R (cos phi, sin phi), phi = arm_angle + beta, d = B - A, L = |d|,
lam = dL/dbeta = (b_x d_y - b_y d_x) / L, dlam/dbeta = (R^2 - d.B - lam^2) / L
(emaspec.physics.kinematics gives the same by angles). The state is carried across chunks,
so results do not depend on the chunk size (up to the rounding order of the sums); the
tests compare every figure with the numpy implementations of emaspec.physics.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

UNLOADED_SHARE = 2.0**-1.5  # emaspec.physics.fatigue.UNLOADED_SHARE: the relieved side loses 0.354 |F|

# integrands, one row each: the damage rates of both laws and sides (binned over time and stroke),
# then |F|^3 |V| and |V| (the equivalent dynamic load, totals and per phase only)
ROWS, BINNED = 6, 4
R_CUBE, R_SPEED = 4, 5
# carry: the last sample of the previous chunk
C_HAS, C_T, C_X, C_CODE, C_F2, C_R = 0, 1, 2, 3, 4, 5  # C_F2: its F^2; C_R .. C_R + 5: its integrands
CARRY_SIZE = C_R + ROWS
# extremes: value, time, position, phase code of |F|, |V|, |a|; then stroke min, max
E_F, E_V, E_A, E_XMIN, E_XMAX = 0, 4, 8, 12, 13
EXTREMES_SIZE = 14


def new_carry() -> np.ndarray:
    return np.zeros(CARRY_SIZE)


def new_extremes() -> np.ndarray:
    e = np.full(EXTREMES_SIZE, np.nan)
    for base in (E_F, E_V, E_A):
        e[base] = -1.0  # below any magnitude: the first sample replaces it
        e[base + 3] = -1.0
    e[E_XMIN], e[E_XMAX] = np.inf, -np.inf
    return e


@njit(cache=True, inline="always")
def _power(x, p):  # pragma: no cover - compiled
    # the paper's small integer exponents by multiplication, as emaspec.physics.fatigue._power
    if p == 1.0:
        return x
    if p == 2.0:
        return x * x
    if p == 3.0:
        return x * x * x
    if p == 4.0:
        return x * x * x * x
    return x**p


@njit(cache=True, inline="always")
def _bin(c, edges):  # pragma: no cover - compiled
    """Shifted bin of c: 0 below edges[0], m for edges[m-1] <= c < edges[m], n+1 above; the last edge in bin n."""
    n = edges.shape[0] - 1
    if c < edges[0]:
        return 0
    if c >= edges[n]:
        return n if c == edges[n] else n + 1
    width = (edges[n] - edges[0]) / n
    k = int((c - edges[0]) / width)  # uniform edges: the right bin, give or take rounding
    if k > n - 1:
        k = n - 1
    while k > 0 and c < edges[k]:
        k -= 1
    while k < n - 1 and c >= edges[k + 1]:
        k += 1
    return k + 1


@njit(cache=True, inline="always")
def _split(out, row, ca, cb, ba, bb, edges, hdt, ra, rb, whole):  # pragma: no cover - compiled
    """An interval from coordinate ca (bin ba) to cb (bin bb != ba), split exactly at the edges it crosses."""
    step = 1 if bb > ba else -1
    left = ba
    for _ in range(abs(bb - ba)):
        entered = left + step
        edge = edges[left] if step > 0 else edges[entered]  # shifted bin m spans [edges[m-1], edges[m]]
        lam = (edge - ca) / (cb - ca)
        lam = 0.0 if lam < 0.0 else (1.0 if lam > 1.0 else lam)  # rounding only
        g = hdt * lam * (2.0 * ra + lam * (rb - ra))
        out[row, left] += g
        out[row, entered] -= g
        left = entered
    out[row, bb] += whole


@njit(cache=True, nogil=True)
def accumulate(  # pragma: no cover - compiled
    t,
    x,
    v,
    a,
    f,
    code,
    t_first,
    laws,
    time_edges,
    stroke_edges,
    carry,
    total,
    by_time,
    by_stroke,
    phase_time,
    phase_damage,
    phase_max,
    extremes,
    heat,
    blocks,
):
    """One chunk into the partial results (module docstring); returns the number of thermal blocks completed.

    t [s] (absolute, non-decreasing), x [m or rad], v, a, f [N or N*m] float64 arrays of the
    chunk; code the global phase code of each sample (-1: none); t_first [s] the record's
    first time (damage time bins count from it); laws [preload N, j0, k0, j1, k1];
    total (ROWS,) with rows law-major (fatigue +, fatigue -, wear +, wear -) then |F|^3 |V|
    and |V|; by_time (4, n_time + 2), by_stroke (4, n_stroke + 2) for the damage rows, with
    under- and overflow slots; phase_time (P,), phase_damage (ROWS, P), phase_max (3, P) for
    |F|, |V|, |a|; extremes and carry as laid out
    above; heat [per_block, partial_sum, partial_n, sum_sq, samples]: the trapezoids of F^2
    over the current block's intervals (in units of the sampling step), their count, and the
    plain sums; blocks receives the means of the completed thermal blocks [N^2].
    """
    preload = laws[0]
    n = t.shape[0]
    per_block = int(heat[0])
    nb = 0
    r = np.empty(ROWS)
    for i in range(n):
        fi = f[i]
        vi = v[i]
        ai = a[i]
        xi = x[i]
        ti = t[i] - t_first
        ci = code[i]
        # contact loads and damage rates
        af = abs(fi)
        relieved = af * (-UNLOADED_SHARE) + preload
        if relieved < 0.0:
            relieved = 0.0
        plus = fi if fi > 0.0 else 0.0
        minus = plus - fi
        plus += relieved
        minus += relieved
        av = abs(vi)
        for law in range(2):
            j = laws[1 + 2 * law]
            k = laws[2 + 2 * law]
            rp = _power(plus, j)
            rm = _power(minus, j)
            if k != 0.0:
                s = _power(av, k)
                rp *= s
                rm *= s
            r[2 * law] = rp
            r[2 * law + 1] = rm
        r[R_CUBE] = af * af * af * av
        r[R_SPEED] = av
        # the interval from the previous sample
        bt = _bin(ti, time_edges)
        bs = _bin(xi, stroke_edges)
        if carry[C_HAS] != 0.0:
            t0 = carry[C_T]
            x0 = carry[C_X]
            dt = ti - t0
            hdt = 0.5 * dt
            bt0 = _bin(t0, time_edges)
            bs0 = _bin(x0, stroke_edges)
            c0 = int(carry[C_CODE])
            if c0 >= 0:
                phase_time[c0] += dt
            for row in range(ROWS):
                ra = carry[C_R + row]
                rb = r[row]
                c = (ra + rb) * hdt
                total[row] += c
                if c0 >= 0:
                    phase_damage[row, c0] += c
                if row >= BINNED:
                    continue
                if bt == bt0:
                    by_time[row, bt] += c
                else:
                    _split(by_time, row, t0, ti, bt0, bt, time_edges, hdt, ra, rb, c)
                if bs == bs0:
                    by_stroke[row, bs] += c
                else:
                    _split(by_stroke, row, x0, xi, bs0, bs, stroke_edges, hdt, ra, rb, c)
        sq = fi * fi
        if carry[C_HAS] != 0.0:
            # square-load blocks: the trapezoid of the interval ending here, in sampling steps
            heat[1] += 0.5 * (carry[C_F2] + sq)
            heat[2] += 1.0
            if heat[2] == per_block:
                blocks[nb] = heat[1] / per_block
                nb += 1
                heat[1] = 0.0
                heat[2] = 0.0
        carry[C_HAS] = 1.0
        carry[C_T] = ti
        carry[C_X] = xi
        for row in range(ROWS):
            carry[C_R + row] = r[row]
        carry[C_CODE] = ci
        carry[C_F2] = sq
        # extremes (the first of equal maxima) and per-phase maxima
        aa = abs(ai)
        if af > extremes[E_F]:
            extremes[E_F], extremes[E_F + 1], extremes[E_F + 2], extremes[E_F + 3] = af, t[i], xi, ci
        if av > extremes[E_V]:
            extremes[E_V], extremes[E_V + 1], extremes[E_V + 2], extremes[E_V + 3] = av, t[i], xi, ci
        if aa > extremes[E_A]:
            extremes[E_A], extremes[E_A + 1], extremes[E_A + 2], extremes[E_A + 3] = aa, t[i], xi, ci
        if xi < extremes[E_XMIN]:
            extremes[E_XMIN] = xi
        if xi > extremes[E_XMAX]:
            extremes[E_XMAX] = xi
        if ci >= 0:
            if af > phase_max[0, ci]:
                phase_max[0, ci] = af
            if av > phase_max[1, ci]:
                phase_max[1, ci] = av
            if aa > phase_max[2, ci]:
                phase_max[2, ci] = aa
        heat[3] += sq
    heat[4] += n
    return nb


@njit(cache=True, nogil=True)
def three_bar(beta, rate, acc, moment, arm, arm_angle, ax, ay, zero, out_x, out_v, out_a, out_f):  # pragma: no cover
    """Hinge -> actuator through the exact 3-bar (module docstring), in place into out_*.

    beta [rad], rate [rad/s], acc [rad/s^2], moment [N*m]; arm R [m], arm_angle [rad], the
    pivot A = (ax, ay) [m], zero = L(0) [m]. out_x = L - L(0) [m], out_v = lam beta_dot,
    out_a = lam beta_ddot + lam' beta_dot^2, out_f = T / lam [N].
    """
    r2 = arm * arm
    for i in range(beta.shape[0]):
        phi = arm_angle + beta[i]
        bx = arm * math.cos(phi)
        by = arm * math.sin(phi)
        dx = bx - ax
        dy = by - ay
        length = math.sqrt(dx * dx + dy * dy)
        lam = (bx * dy - by * dx) / length
        slope = (r2 - (dx * bx + dy * by) - lam * lam) / length
        w = rate[i]
        out_x[i] = length - zero
        out_v[i] = lam * w
        out_a[i] = lam * acc[i] + slope * w * w
        out_f[i] = moment[i] / lam


@njit(cache=True, nogil=True)
def change_sums(before_x, after_x, before_f, after_f, out):  # pragma: no cover - compiled
    """Into ``out`` (added in, maxima kept): sum dx^2, sum df^2, sum x^2, sum F^2, max |dx|, max |df|
    with dx = after_x - before_x, df = after_f - before_f (units of the record squared, then of it)."""
    sdx = sdf = sx = sf = 0.0
    mdx, mdf = out[4], out[5]
    for i in range(before_x.shape[0]):
        dx = after_x[i] - before_x[i]
        df = after_f[i] - before_f[i]
        sdx += dx * dx
        sdf += df * df
        sx += before_x[i] * before_x[i]
        sf += before_f[i] * before_f[i]
        mdx = max(mdx, abs(dx))
        mdf = max(mdf, abs(df))
    out[0] += sdx
    out[1] += sdf
    out[2] += sx
    out[3] += sf
    out[4] = mdx
    out[5] = mdf
