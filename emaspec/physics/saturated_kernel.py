"""The saturated second-order model (paper fig 7) as compiled kernels (C, emaspec.native).

- ``ProfileFilter``: a sampled demand filtered chunk by chunk, to adapt recorded profiles
  to the spec's dynamics (paper 4.1.2, 4.2.1: "the position profile has to be filtered by
  using the dynamic model"): RK4 in substeps of the record's step (wn*h <= 0.2), the
  demand taken linear between samples.
- ``step_response``: a step simulated with its metrics taken on the fly, stopped as soon
  as the response is proven settled (or, when asked, proven to miss its limits): the
  time-domain verification runs it at every point of the (V, A) pass region.
- ``sine_response``: a sine demand simulated with its first harmonic taken on the fly.

Both take a memo (a dict the caller keeps for one run, in memory only): a simulation
under limits that act exactly as in an earlier one (each limit the same, or above all the
loop asked of it there) is that simulation, to the last bit, so its answer is reused
where the kernel would give the same; a sine's demand is computed once per frequency.

The loop structure is that of emaspec.physics.saturated (position loop limited to +-V,
speed loop to +-A); the step and sine kernels are its RK4 step for step (the tests compare
them). The kernels are C (emaspec/native/saturated.c, compiled when the package is installed
and called through ctypes, which releases the GIL for each call: see emaspec.native), the
arithmetic of the former numba kernels to the last bit; this module is imported by the
reduction and by ``check --deep``, never by the fast ``emaspec check``.

The state (x, v) carries across chunks: filtering a record in one piece or in chunks
gives the same samples to the last bit.
"""

from __future__ import annotations

import ctypes
import math
import struct

import numpy as np

from emaspec import native

_F64, _I64, _PTR = native.F64, native.I64, native.PTR
_LIB = native.load(
    "saturated",
    {
        "em_run": (None, (_PTR, _I64, *(_F64,) * 4, _I64, *(_F64,) * 4, *(_PTR,) * 4)),
        "em_step": (_I64, (_F64, _F64, _F64, _I64, *(_F64,) * 7, _I64, _PTR)),
        "em_sine": (None, (_F64, _F64, _I64, _I64, *(_F64,) * 7, _PTR, _I64, _PTR)),
    },
)
# bound once: _step and _sine are called thousands of times a verification
_em_run, _em_step, _em_sine = _LIB.em_run, _LIB.em_step, _LIB.em_sine
_F2 = ctypes.c_double * 2
# what em_step and em_sine write, unpacked into _step's and _sine's tuples in one call
_STEP_OUT, _SINE_OUT = ctypes.c_int64 * 12, ctypes.c_double * 4
_step_out = struct.Struct("=q3d3q5d").unpack_from  # last_out, e0, e1, peak, n, saturated, proven, then the trace
_sine_out = struct.Struct("=4d").unpack_from

# The RK4 step of the kernels (rk4 in emaspec/native/saturated.c, inlined into each):
# one classical RK4 step of length h [s] from (x, v), the demand d0, dm, d4 at its start, middle, end.
#
# The loop of emaspec.physics.saturated: v_ref = kp (x* - x) limited to +-vm, a = kv (v_ref - v)
# limited to +-am. It gives (x, v, the largest |v_ref| and the largest |a| asked at a stage before
# the limits: a limit was reached where one is above its limit). The saturations are written
# out inline (no call, no branch on a flag): this is the hot loop of the filter and of the
# verification, and the filter, which ignores the two peaks, compiles them away.


def _run(demand, prev, x, v, dt, sub, kp, kv, vm, am, out_x, out_v, out_a):
    """The filter over ``demand`` (C em_run): RK4 in ``sub`` substeps of each sample step dt [s].

    The demand is linear between samples, from ``prev`` (the sample before the first) on;
    (x, v) the state at the start. Writes the position, speed and the acceleration the loop
    asks at each sample into out_x, out_v, out_a (C-contiguous float64, at least as long as
    the demand); returns the final (x, v).
    """
    n = demand.shape[0]
    if out_x.shape[0] < n or out_v.shape[0] < n or out_a.shape[0] < n:
        raise ValueError(f"the filter's outputs are shorter than its {n} demand samples")
    if sub == 0:
        raise ZeroDivisionError("division by zero")  # as the numba kernel did (dt / sub)
    state = _F2()
    _em_run(
        native.ptr(demand),
        n,
        prev,
        x,
        v,
        dt,
        sub,
        kp,
        kv,
        vm,
        am,
        native.ptr(out_x),
        native.ptr(out_v),
        native.ptr(out_a),
        state,
    )
    return state[0], state[1]


MAX_WN_H = 0.2  # RK4 substep: wn*h at most 0.2 (as the time-domain verification)


class ProfileFilter:
    """Filters a sampled position demand [m or rad] through the saturated model, chunk by chunk.

    wn [rad/s], xi [-], v_max [m/s or rad/s], a_max [m/s^2 or rad/s^2], dt [s] the sample step.
    The first sample starts the model at rest at the demand (no start-up transient).
    """

    def __init__(self, wn: float, xi: float, v_max: float, a_max: float, dt: float) -> None:
        self.kp, self.kv = wn / (2.0 * xi), 2.0 * xi * wn
        self.vm, self.am, self.dt = float(v_max), float(a_max), float(dt)
        # a record's step can be far coarser than the model's time constant: substeps keep RK4 accurate
        self.sub = max(1, math.ceil(wn * dt / MAX_WN_H))
        self.x = self.v = self.prev = None

    def __call__(self, demand: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, speed and acceleration of the model at each sample of this chunk."""
        demand = np.ascontiguousarray(demand, dtype=np.float64)
        n = demand.shape[0]
        out = (np.empty(n), np.empty(n), np.empty(n))
        if n == 0:
            return out
        if self.x is None:
            self.x, self.v, self.prev = float(demand[0]), 0.0, float(demand[0])
        self.x, self.v = _run(
            demand, self.prev, self.x, self.v, self.dt, self.sub, self.kp, self.kv, self.vm, self.am, *out
        )
        self.prev = float(demand[-1])
        return out


def simulate_step(loop, x_from: float, x_to: float, duration: float, dt: float) -> np.ndarray:
    """Compiled twin of emaspec.physics.saturated.simulate_step: positions at 0, dt, ... duration [s].

    The demand held at x_to from t = 0 is a sampled demand equal to x_to whose value
    before the first sample is x_to too, so the kernel's stages see exactly the held
    step; one RK4 step a sample, as the pure-Python version (the tests compare them).
    """
    n = round(duration / dt)
    demand = np.full(n, float(x_to))
    out = (np.empty(n + 1), np.empty(n), np.empty(n))
    out[0][0] = x_from
    kp, kv = loop.wn / (2.0 * loop.xi), 2.0 * loop.xi * loop.wn
    x_view = out[0][1:]
    _run(
        demand,
        float(x_to),
        float(x_from),
        0.0,
        float(dt),
        1,
        kp,
        kv,
        float(loop.v_max),
        float(loop.a_max),
        x_view,
        out[1],
        out[2],
    )
    return out[0]


def _step(x_from, x_to, dt, n_max, wn, kp, kv, vm, am, t_limit, overshoot_limit, stop_on_fail):
    """RK4 of a held step from rest; returns (last_out, e0, e1, peak, n, saturated, proven) and a trace.

    last_out: the last sample index outside the 5 % band (-1: none), e0 and e1 the band
    distances there and at the next sample (for the interpolated crossing); peak the largest
    (x - x_to)/size; n the last sample index simulated; saturated whether a limit was
    reached; proven 1 where the rest of the response provably changes neither metric.

    Stopping rule (proof): in the linear region the error e = x - x_to obeys
    e'' = -wn^2 e - 2 xi wn e', whose energy E = e^2 + (e'/wn)^2 never grows
    (dE/dt = -4 xi e'^2 / wn). So from a state with sqrt(E) <= r, |e| <= r and
    |e'| <= wn r for ever after; if kp r <= V and kv (kp + wn) r <= A the loop never
    saturates again, the bound holds for ever, and with r below the band and below
    peak * |size| neither the response time nor the overshoot can change.
    With stop_on_fail, it stops once both requirements are known to be missed (a sample
    outside the band after t_limit + dt, and a peak above overshoot_limit + 1e-6, or no
    overshoot limit when overshoot_limit < 0): the metrics are then lower bounds.

    The trace, for step_response's memo (what another run along the same trajectory would
    do): peak_v and peak_a, the largest |v_ref| and |a| asked at a stage before the limits;
    r_before, the least r at the samples before the last one at which the metrics changed
    or a limit was reached, among those where r is below the band and below peak * |size|
    (the stop's limit-free part; inf: none); r_all the same over every sample simulated;
    r_end the r at the last one.
    """
    out = _STEP_OUT()
    if _em_step(x_from, x_to, dt, n_max, wn, kp, kv, vm, am, t_limit, overshoot_limit, stop_on_fail, out):
        raise ZeroDivisionError("division by zero")  # as the numba kernel did: a step of size 0, or wn 0
    return _step_out(out)


def _reuse(run, n_max: int, kp: float, kva: float, vm: float, am: float):
    """An earlier step run's answer where the kernel would give the same under (vm, am) and n_max, else None.

    ``run``: (v1, a1, n_max1, answer, n, proven, peak_v, peak_a, r_before, r_all, r_end)
    of a run under (v1, a1), ended at sample n (proven: by the stopping rule; else on the
    misses or at n_max1). Where no limit acts differently (``_unchanged``), both runs are
    the same trajectory up to where either stops, and at each sample their metrics and the
    limit-free part of the stop agree; only where they stop differs. The stop's limit part,
    kp r <= vm and kva r <= am (kva = kv (kp + wn), as the kernel computes it), grows with
    r, so a run stops at some sample of a set iff it does at the set's least r. The other
    run stops:
    - on the stopping rule at or before n (proven): not before the last sample at which
      the metrics changed or a limit was reached (r_before fails its limits) but by n
      (r_end meets them, n_max >= n); from that sample on nothing the answer holds
      changes, so the answer is the same;
    - on the misses or at n_max1 (not proven): never on the stopping rule up to n (the
      least r of all fails its limits), and at the same n (n_max >= n on the misses, the
      same n_max otherwise).
    """
    v1, a1, n_max1, answer, n, proven, peak_v, peak_a, r_before, r_all, r_end = run
    if not _unchanged(v1, a1, peak_v, peak_a, vm, am):
        return None

    def stops(r: float) -> bool:
        return kp * r <= vm and kva * r <= am

    if proven:
        ok = n_max >= n and stops(r_end) and not stops(r_before)
    else:
        ok = (n_max == n_max1 if n == n_max1 else n_max >= n) and not stops(r_all)
    return answer if ok else None  # the same limits act, at the same samples: the same saturated flag


def _candidates(runs: dict, vm: float, am: float) -> list:
    """The runs of ``runs`` that can be ``_unchanged`` under (vm, am), by how their limits acted.

    A run in which the speed limit never acted is kept under its acceleration limit (only a
    run under the same one, or one where that does not act either, can match), and the
    other way round; one where neither acted under both; one where both did under the pair.
    """
    return [
        *runs["free"],
        *runs["speed_free"].get(am, ()),
        *runs["acceleration_free"].get(vm, ()),
        *runs["both"].get((vm, am), ()),
    ]


def _keep(runs: dict, run) -> None:
    vm, am, peak_v, peak_a = run[0], run[1], run[6], run[7]
    if peak_v <= vm and peak_a <= am:
        runs["free"].append(run)
    elif peak_v <= vm:  # only the acceleration limit acted
        runs["speed_free"].setdefault(am, []).append(run)
    elif peak_a <= am:  # only the speed limit acted
        runs["acceleration_free"].setdefault(vm, []).append(run)
    else:
        runs["both"].setdefault((vm, am), []).append(run)


def step_response(
    loop,
    x_from: float,
    x_to: float,
    max_duration: float,
    dt: float,
    limits: tuple[float, float] | None = None,
    memo: dict | None = None,
) -> tuple[float, float, bool, bool]:
    """Response time [s] and overshoot [-] of a step (as emaspec.physics.saturated.step_metrics).

    Returns (response_time, overshoot, saturated, proven): the simulation runs until the
    response provably stays in the 5 % band with no further overshoot (``proven``; see
    ``_step``), or ``max_duration`` [s]; response_time is inf when still outside the band
    then. ``saturated``: whether the speed or acceleration limit was reached. With
    ``limits`` = (response time limit [s], overshoot limit [-] or None) it stops as soon
    as both are known to be missed: the returned metrics then only show the misses.

    ``memo``: a dict the caller keeps for one run (never written to disk): a step with the
    same positions, loop, step and limits of the requirement, under speed and acceleration
    limits that act as in an earlier run, gets that run's answer where the kernel would
    stop so as to give the same (``_reuse``), without simulating again.
    """
    n_max = max(1, round(max_duration / dt))
    t_lim, o_lim = limits if limits is not None else (math.inf, None)
    kp, kv = loop.wn / (2.0 * loop.xi), 2.0 * loop.xi * loop.wn
    wn, vm, am = float(loop.wn), float(loop.v_max), float(loop.a_max)
    key = ("step", float(x_from), float(x_to), float(dt), wn, kp, kv, limits)
    runs = memo.get(key) if memo is not None else None
    if runs is None and memo is not None:
        runs = memo.setdefault(key, {"free": [], "speed_free": {}, "acceleration_free": {}, "both": {}})
    kva = kv * (kp + wn)
    for run in _candidates(runs, vm, am) if runs is not None else ():
        answer = _reuse(run, n_max, kp, kva, vm, am)
        if answer is not None:
            return answer
    last, e0, e1, peak, n, saturated, proven, *trace = _step(
        float(x_from),
        float(x_to),
        float(dt),
        n_max,
        wn,
        kp,
        kv,
        vm,
        am,
        float(t_lim),
        -1.0 if o_lim is None else float(o_lim),
        limits is not None,
    )
    if last == n and not proven:
        answer = (math.inf, peak, bool(saturated), False)
    elif last < 0:
        answer = (0.0, peak, bool(saturated), bool(proven))
    else:
        frac = e0 / (e0 - e1) if e0 != e1 else 0.0
        answer = ((last + frac) * dt, max(peak, 0.0), bool(saturated), bool(proven))
    if runs is not None:
        _keep(runs, (vm, am, n_max, answer, n, proven, *trace))
    return answer


def _sine(amplitude, omega, n, n_avg, dt, x, v, kp, kv, vm, am, table, mode):
    """RK4 under amplitude*sin(omega t) from (x, v) over n steps; first-harmonic sums over the last n_avg.

    The demand's sines, which depend neither on the state nor on the limits, at t_i = i dt [s]:
    sin(omega t_i), sin(omega (t_i + dt/2)), sin(omega (t_i + dt)), cos(omega t_i). ``mode``
    0: computed; 1: computed and written into table[i]; 2: read from a table written by an
    earlier run at the same omega, n, n_avg and dt (the same values to the last bit: the same
    expressions computed them). Returns the sums and the largest |v_ref| and |a| asked at a
    stage before the limits (a limit was reached where one is above its limit).
    """
    if mode and (table.ndim != 2 or table.shape[0] <= n or table.shape[1] != 4):
        raise ValueError(f"the sine table must be ({n + 1}, 4), got {table.shape}")
    out = _SINE_OUT()
    _em_sine(amplitude, omega, n, n_avg, dt, x, v, kp, kv, vm, am, native.ptr(table), mode, out)
    return _sine_out(out)


SINE_TABLE_BYTES = 64 * 2**20  # the demand sines one memo keeps, all frequencies together [byte]


def _unchanged(v1: float, a1: float, peak_v: float, peak_a: float, v2: float, a2: float) -> bool:
    """Whether no limit acts differently under (v2, a2) than under (v1, a1) on a run that asked at most the peaks.

    A saturation leaves a value within its limit as it is (``r > vm`` is false), so at a
    stage whose asks are within both runs' limits both compute the same numbers. Each
    limit must be the same in both runs or above the largest value the run asked of it.
    """
    return (v1 == v2 or peak_v <= min(v1, v2)) and (a1 == a2 or peak_a <= min(a1, a2))


def sine_response(
    loop,
    amplitude: float,
    omega: float,
    periods: int,
    dt: float,
    x0: float,
    v0: float,
    measured: int,
    memo: dict | None = None,
) -> tuple[float, float, bool]:
    """Gain [-], phase [rad] and saturation of the first harmonic over the last ``measured`` periods.

    The compiled twin of emaspec.physics.saturated.simulate_sine followed by first_harmonic:
    ``periods`` periods of amplitude*sin(omega t) [m or rad, rad/s] from (x0, v0).

    ``memo``: a dict the caller keeps for one run (never written to disk). The demand's sines
    are computed once for each (omega, periods, dt, measured) and read by later calls (up to
    SINE_TABLE_BYTES of them in one memo; beyond, computed each time); a run
    with the same demand, start and loop whose limits act the same way (``_unchanged``: each
    limit the same, or above the largest value the loop asked of it) is the earlier run to
    the last bit, and its answer is returned without simulating again.
    """
    n = round(periods * 2.0 * math.pi / omega / dt)
    n_avg = round(measured * 2.0 * math.pi / omega / dt)
    kp, kv = loop.wn / (2.0 * loop.xi), 2.0 * loop.xi * loop.wn
    vm, am = float(loop.v_max), float(loop.a_max)
    demand = (float(omega), n, n_avg, float(dt))
    key = ("sine", float(amplitude), *demand, float(x0), float(v0), kp, kv)
    runs = memo.setdefault(key, []) if memo is not None else []
    for v1, a1, peak_v, peak_a, answer in runs:
        if _unchanged(v1, a1, peak_v, peak_a, vm, am):
            return answer[0], answer[1], peak_v > vm or peak_a > am
    table = memo.get(demand) if memo is not None else None
    mode = 2
    if table is None:
        size = (n + 1) * 4 * 8
        used = memo.get("sine table bytes", 0) if memo is not None else 0
        mode = 1 if memo is not None and used + size <= SINE_TABLE_BYTES else 0
        table = np.empty((n + 1, 4) if mode else (1, 4))
    s, c, peak_v, peak_a = _sine(
        float(amplitude), float(omega), n, n_avg, float(dt), float(x0), float(v0), kp, kv, vm, am, table, mode
    )
    if mode == 1:  # published once complete: a concurrent caller computes its own
        memo[demand] = table
        memo["sine table bytes"] = memo.get("sine table bytes", 0) + table.nbytes
    span = n_avg * dt
    a1, b1 = 2.0 * s * dt / span, 2.0 * c * dt / span
    answer = (math.hypot(a1, b1) / amplitude, math.atan2(b1, a1))
    runs.append((vm, am, peak_v, peak_a, answer))
    return answer[0], answer[1], peak_v > vm or peak_a > am
