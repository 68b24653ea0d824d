"""The fused per-sample pass of the reduction: one loop a chunk over what the stages need, in C.

The C is emaspec/native/reduction.c, compiled when the package is installed (emaspec.native).

The numpy stages each made their own passes over a chunk (contact loads and damage rates
twice, time and stroke binning twice, phase masks, extremes, square-load blocks): the C
loop makes one. For each sample i of a chunk, after the carried last sample of the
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

The functions below are thin wrappers: they check the arrays' layouts and call the C through
ctypes (the GIL released for the call: the reduction calls them from threads). The small
integer exponents of the damage laws (1 to 4) are multiplications, any other a libm ``pow``;
a division by zero raises ZeroDivisionError, as the numba kernels these replace did.
"""

from __future__ import annotations

import numpy as np

from emaspec import native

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

_P, _I, _F = native.PTR, native.I64, native.F64
_LIB = native.load(
    "reduction",
    {
        # t, x, v, a, f, code, n, t_first, laws, time_edges, n, stroke_edges, n, carry, total,
        # by_time, columns, by_stroke, columns, phase_time, phase_damage, phase_max, phases, extremes, heat, blocks
        "em_accumulate": (
            _I,
            (_P, _P, _P, _P, _P, _P, _I, _F, _P, _P, _I, _P, _I, _P, _P, _P, _I, _P, _I, _P, _P, _P, _I, _P, _P, _P),
        ),
        "em_three_bar": (_I, (_P, _P, _P, _P, _I, _F, _F, _F, _F, _F, _P, _P, _P, _P)),
        "em_change_sums": (None, (_P, _P, _P, _P, _I, _P)),
    },
)
_ZERO_DIVISION = -1  # what a kernel returns where numba raised ZeroDivisionError


def new_carry() -> np.ndarray:
    return np.zeros(CARRY_SIZE)


def new_extremes() -> np.ndarray:
    e = np.full(EXTREMES_SIZE, np.nan)
    for base in (E_F, E_V, E_A):
        e[base] = -1.0  # below any magnitude: the first sample replaces it
        e[base + 3] = -1.0
    e[E_XMIN], e[E_XMAX] = np.inf, -np.inf
    return e


def _inputs(n: int, *arrays, dtype=np.float64) -> list[np.ndarray]:
    """Arrays a kernel reads: C-contiguous ``dtype`` (copied only if not), each of ``n`` samples."""
    out = [np.ascontiguousarray(v, dtype=dtype) for v in arrays]
    if any(v.shape != (n,) for v in out):
        raise ValueError(f"a kernel needs arrays of {n} samples, got {[v.shape for v in out]}")
    return out


def _shape(array: np.ndarray, shape: tuple[int, ...], name: str) -> None:
    if array.shape != shape:
        raise ValueError(f"{name} of shape {shape} expected, got {array.shape}")


def accumulate(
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
    Every array after stroke_edges is updated in place (C-contiguous float64).
    """
    n = np.shape(t)[0]
    t, x, v, a, f = _inputs(n, t, x, v, a, f)
    (code,) = _inputs(n, code, dtype=np.int64)
    laws = np.ascontiguousarray(laws, dtype=np.float64)
    time_edges = np.ascontiguousarray(time_edges, dtype=np.float64)
    stroke_edges = np.ascontiguousarray(stroke_edges, dtype=np.float64)
    phases = phase_time.shape[0]
    if (
        laws.shape != (5,)
        or time_edges.ndim != 1
        or stroke_edges.ndim != 1
        or not (time_edges.size and stroke_edges.size)
    ):
        raise ValueError("laws of 5 numbers and non-empty 1-D bin edges expected")
    _shape(carry, (CARRY_SIZE,), "carry")
    _shape(total, (ROWS,), "total")
    _shape(by_time, (BINNED, time_edges.size + 1), "by_time")
    _shape(by_stroke, (BINNED, stroke_edges.size + 1), "by_stroke")
    _shape(phase_damage, (ROWS, phases), "phase_damage")
    _shape(phase_max, (3, phases), "phase_max")
    _shape(extremes, (EXTREMES_SIZE,), "extremes")
    _shape(heat, (5,), "heat")
    per_block = int(heat[0])
    if per_block > 0 and blocks.shape[0] < (int(heat[2]) + n) // per_block:
        raise ValueError(f"blocks of at least {(int(heat[2]) + n) // per_block} entries expected, got {blocks.shape}")
    done = _LIB.em_accumulate(
        *(native.ptr(w) for w in (t, x, v, a, f)),
        native.ptr(code, "int64"),
        n,
        float(t_first),
        native.ptr(laws),
        native.ptr(time_edges),
        time_edges.size,
        native.ptr(stroke_edges),
        stroke_edges.size,
        native.ptr(carry),
        native.ptr(total),
        native.ptr(by_time),
        by_time.shape[1],
        native.ptr(by_stroke),
        by_stroke.shape[1],
        native.ptr(phase_time),
        native.ptr(phase_damage),
        native.ptr(phase_max),
        phases,
        native.ptr(extremes),
        native.ptr(heat),
        native.ptr(blocks),
    )
    if done == _ZERO_DIVISION:
        raise ZeroDivisionError("division by zero")
    return done


def three_bar(beta, rate, acc, moment, arm, arm_angle, ax, ay, zero, out_x, out_v, out_a, out_f):
    """Hinge -> actuator through the exact 3-bar (module docstring), in place into out_*.

    beta [rad], rate [rad/s], acc [rad/s^2], moment [N*m]; arm R [m], arm_angle [rad], the
    pivot A = (ax, ay) [m], zero = L(0) [m]. out_x = L - L(0) [m], out_v = lam beta_dot,
    out_a = lam beta_ddot + lam' beta_dot^2, out_f = T / lam [N] (C-contiguous float64).
    """
    n = np.shape(beta)[0]
    arrays = _inputs(n, beta, rate, acc, moment)
    for out in (out_x, out_v, out_a, out_f):
        _shape(out, (n,), "an output")
    status = _LIB.em_three_bar(
        *(native.ptr(w) for w in arrays),
        n,
        float(arm),
        float(arm_angle),
        float(ax),
        float(ay),
        float(zero),
        *(native.ptr(w) for w in (out_x, out_v, out_a, out_f)),
    )
    if status == _ZERO_DIVISION:
        raise ZeroDivisionError("division by zero")


def change_sums(before_x, after_x, before_f, after_f, out):
    """Into ``out`` (added in, maxima kept): sum dx^2, sum df^2, sum x^2, sum F^2, max |dx|, max |df|
    with dx = after_x - before_x, df = after_f - before_f (units of the record squared, then of it)."""
    n = np.shape(before_x)[0]
    arrays = _inputs(n, before_x, after_x, before_f, after_f)
    _shape(out, (6,), "out")
    _LIB.em_change_sums(*(native.ptr(w) for w in arrays), n, native.ptr(out))
