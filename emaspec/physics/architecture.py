"""Architecture choice tools (paper 4.5): power figures, motor scaling laws, Van de Straete, Pareto fronts.

Pure functions, SI units. Conventions: the actuator output moves x [m] (or an angle
[rad]) per motor radian k [m/rad]: k = lead / (2 pi N) for a screw of lead [m/rev]
behind a reducer of ratio N, k = 1/N for a rotary actuator. The motor torque for an
output load F and acceleration a is T = F k + J_m a / k (inertia of the rotor reflected),
its speed w = V / k. Efficiency and friction are neglected, as the paper does at this
stage.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# ---- power figures (paper 4.5.1, fig 20) -----------------------------------------------------


def peak_power(f_max: float, v_max: float) -> float:
    """P_m = F_max V_max [W] (paper 4.5.1). F [N or N*m], V [m/s or rad/s]."""
    return abs(f_max) * abs(v_max)


def nominal_power(f_rms: float, v_max: float) -> float:
    """P_n = F_rms V_max [W], F_rms the filtered RMS load (paper 4.5.1, 4.6)."""
    return abs(f_rms) * abs(v_max)


def power_rate(a_max: float, f_max: float) -> float:
    """P_r = A_max F_max [W/s] (paper 4.5.1, fig 20). A [m/s^2 or rad/s^2]."""
    return abs(a_max) * abs(f_max)


# ---- motor scaling laws (paper [16]) ----------------------------------------------------------


@dataclass(frozen=True)
class ReferenceMotor:
    """The motor the scaling laws start from: peak torque [N*m], rotor inertia [kg*m^2], speed [rad/s], mass [kg]."""

    torque: float
    inertia: float
    max_speed: float
    mass: float

    def __post_init__(self) -> None:
        for name in ("torque", "inertia", "max_speed", "mass"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"reference motor {name} must be positive and finite, got {value}")

    def inertia_at(self, torque):
        """J = J_ref (T/T_ref)^(5/3.5) [kg*m^2] (scaling law of paper ref [16])."""
        with np.errstate(over="ignore"):  # beyond the float range: inf, no warning
            return self.inertia * (np.asarray(torque, dtype=float) / self.torque) ** (5 / 3.5)

    def speed_at(self, torque):
        """Omega_max = Omega_ref (T/T_ref)^(-1/3.5) [rad/s]."""
        return self.max_speed * (np.asarray(torque, dtype=float) / self.torque) ** (-1 / 3.5)

    def mass_at(self, torque):
        """M = M_ref (T/T_ref)^(3/3.5) [kg]."""
        with np.errstate(over="ignore"):
            return self.mass * (np.asarray(torque, dtype=float) / self.torque) ** (3 / 3.5)

    def torque_for_speed(self, speed: float) -> float:
        """The largest torque [N*m] whose scaled motor still reaches ``speed`` [rad/s]."""
        return self.torque * (self.max_speed / speed) ** 3.5


def _rotor_law(ref: ReferenceMotor, motor_accel: float) -> tuple[float, float, float]:
    """(c, e, T_peak) of J(T) a = c T^e and of the torque where g(T) = T - c T^e - T_load peaks.

    g'(T) = 1 - c e T^(e-1) = 0 at T_peak = (c e)^(-1/(e-1)), where c T^e = T/e, so
    g(T_peak) = T_peak (1 - 1/e) - T_load with no power to overflow. T_peak is inf where
    it passes the float range (a negligible rotor).
    """
    e = 5 / 3.5
    c = ref.inertia * motor_accel / ref.torque**e
    log_peak = -math.log(c * e) / (e - 1.0) if c > 0 else math.inf
    return c, e, math.exp(log_peak) if log_peak < 700.0 else math.inf


def motor_torque_needed(ref: ReferenceMotor, load_torque: float, motor_accel: float) -> float:
    """Least peak torque T [N*m] of a scaled motor with T >= load_torque + J(T) motor_accel.

    load_torque [N*m] the load reflected to the motor, motor_accel [rad/s^2]. J(T) grows
    as T^1.43, so g(T) = T - J(T) a - T_load is concave: its smallest root, if any, is found
    by bisection below the maximum of g (from a bracket doubled up from T_load); inf when
    no motor of this family is strong enough to accelerate even its own rotor.
    """
    if motor_accel <= 0:
        return load_torque
    c, e, t_peak = _rotor_law(ref, motor_accel)
    if t_peak * (1.0 - 1.0 / e) < load_torque:
        return math.inf
    log_c = math.log(c)

    def g(t: float) -> float:  # in logs: c t^e passes the float range long before g's root does
        power = log_c + e * math.log(t) if t > 0 else -math.inf
        return t - (math.exp(power) if power < 700.0 else math.inf) - load_torque

    hi = max(float(load_torque), 1e-300)
    while hi < t_peak and g(hi) < 0:
        hi = min(2.0 * hi, t_peak)
    lo = 0.0
    # g(mid) >= 0 written out, the same operations in the same order: the architecture analysis
    # bisects at every ratio of its grids on `check`'s fast path, where the call cost a sixth of it
    log, exp, inf = math.log, math.exp, math.inf
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        power = log_c + e * log(mid) if mid > 0 else -inf
        if mid - (exp(power) if power < 700.0 else inf) - load_torque >= 0:
            hi = mid
        else:
            lo = mid
        if hi - lo <= 1e-15 * hi:
            break
    return hi


def ratio_margin(ref: ReferenceMotor, load_torque: float, motor_accel: float, motor_speed: float) -> float:
    """How far the scaled motor for one ratio is from infeasible [-]: >= 0 feasible, < 0 not.

    load_torque [N*m] and motor_accel [rad/s^2] as motor_torque_needed, motor_speed [rad/s]
    the speed the output asks at the motor. Where a motor exists (g(T) = T - J(T) a - T_load
    reaches 0, see motor_torque_needed) the margin is its speed's: Omega(T)/motor_speed - 1;
    where none does, g's largest value over its own torque (negative). Continuous in the
    ratio except where both are negative, so a root finder brackets each end of the
    feasible ratios.
    """
    if motor_accel > 0:
        _, e, t_peak = _rotor_law(ref, motor_accel)
        if t_peak * (1.0 - 1.0 / e) < load_torque:
            return (1.0 - 1.0 / e) - load_torque / t_peak
    torque = motor_torque_needed(ref, load_torque, motor_accel)
    if motor_speed <= 0:
        return math.inf
    return float(ref.speed_at(torque)) / motor_speed - 1.0


def golden_minimum(f, lo: float, hi: float, xtol: float) -> float:
    """The x in [lo, hi] where a unimodal f is least, by golden-section search to xtol (ends compared too)."""
    g = (math.sqrt(5) - 1) / 2
    x0, x1 = lo, hi
    c, d = x1 - g * (x1 - x0), x0 + g * (x1 - x0)
    fc, fd = f(c), f(d)
    for _ in range(300):
        if x1 - x0 <= xtol:
            break
        if fc <= fd:
            x1, d, fd = d, c, fc
            c = x1 - g * (x1 - x0)
            fc = f(c)
        else:
            x0, c, fc = c, d, fd
            d = x0 + g * (x1 - x0)
            fd = f(d)
    return min((0.5 * (x0 + x1), lo, hi), key=f)


def bisect_edge(ok, inside: float, outside: float, xtol: float) -> float:
    """The edge between ``inside`` (ok(x) true) and ``outside`` (false), to xtol, on the inside."""
    for _ in range(300):
        if abs(outside - inside) <= xtol:
            break
        mid = 0.5 * (inside + outside)
        if ok(mid):
            inside = mid
        else:
            outside = mid
    return inside


# ---- Van de Straete (paper eq 19) ------------------------------------------------------------


def normalised_load(n_star, a, f):
    """T*(n*) = n* a + F / n* [N*m/sqrt(kg*m^2)] (paper eq 19); n* = sqrt(J_m) N, a, F at the output."""
    n_star = np.asarray(n_star, dtype=float)
    return n_star * a + f / n_star


def normalised_speed(n_star, v):
    """Omega*(n*) = n* V (paper eq 19)."""
    return np.asarray(n_star, dtype=float) * v


def point_intervals(a, f, t_star: float) -> tuple[np.ndarray, np.ndarray]:
    """Per point (a, F) the interval [lo, hi] of n* > 0 with |n* a + F / n*| <= T* (paper eq 19).

    Multiplying by n* > 0: -T* n* <= a n*^2 + F <= T* n*. With s the sign of a F:
    same signs (|a| n*^2 - T* n* + |F| <= 0): n* between the roots
    (T* -+ sqrt(T*^2 - 4|a||F|)) / (2|a|), empty when the root is imaginary; opposite
    signs: (-T* + sqrt(T*^2 + 4|a||F|)) / (2|a|) <= n* <= (T* + sqrt(...)) / (2|a|).
    Where a = 0 the bound is |F| / T* <= n*. Empty intervals have lo > hi.
    """
    a = np.asarray(a, dtype=float)
    f = np.asarray(f, dtype=float)
    aa, ff = np.abs(a), np.abs(f)
    same = a * f >= 0
    with np.errstate(invalid="ignore", divide="ignore"):
        disc_same = t_star * t_star - 4 * aa * ff
        root_same = np.sqrt(np.where(disc_same >= 0, disc_same, np.nan))
        root_opp = np.sqrt(t_star * t_star + 4 * aa * ff)
        lo = np.where(same, (t_star - root_same) / (2 * aa), (root_opp - t_star) / (2 * aa))
        hi = np.where(same, (t_star + root_same) / (2 * aa), (t_star + root_opp) / (2 * aa))
        # a = 0: |F| / n* <= T*; the same-sign lower root tends to |F|/T* as a -> 0
        zero = aa == 0
        lo = np.where(zero, ff / t_star, lo)
        hi = np.where(zero, np.inf, hi)
        empty = same & ~zero & (disc_same < 0)
        lo = np.where(empty, np.inf, lo)
        hi = np.where(empty, -np.inf, hi)
    return lo, hi


def feasible_range(a, f, v, t_star: float, w_star: float) -> tuple[float, float]:
    """The n* range [lo, hi] (paper eq 19) meeting every point's torque and speed; (nan, nan) if empty."""
    lo, hi = point_intervals(a, f, t_star)
    v_max = float(np.max(np.abs(v))) if np.size(v) else 0.0
    top = w_star / v_max if v_max > 0 else math.inf
    low, high = float(np.max(lo)), min(float(np.min(hi)), top)
    if not low <= high:
        return math.nan, math.nan
    return low, high


def optimal_ratio_one_point(a: float, f: float, inertia: float) -> tuple[float, float]:
    """For one point with a, F of the same sign: N* = sqrt(F / (J a)) and T_min = 2 sqrt(J a F) [closed form].

    d/dN (J N a + F / N) = 0 at N^2 = F / (J a), with k = 1/N in output units per motor
    radian. Raises for opposite signs (then |T| has no interior minimum: it is 0 at N*).
    """
    if a * f <= 0:
        raise ValueError("closed form only for a and F of the same sign")
    n = math.sqrt(abs(f) / (inertia * abs(a)))
    return n, 2.0 * math.sqrt(inertia * abs(a) * abs(f))


def min_peak_torque_ratio(a, f, inertia: float, lo: float, hi: float) -> tuple[float, float]:
    """The ratio N in [lo, hi] minimising max_i |J N a_i + F_i / N| [N*m], and that torque.

    The objective is the upper envelope of |J N a_i + F_i/N|, each convex in log N for
    same-sign points; golden-section search in log N on the (few) severe points, then a
    check of both ends. With one same-sign point it is the closed form above.
    """
    a = np.asarray(a, dtype=float)
    f = np.asarray(f, dtype=float)

    def peak(n: float) -> float:
        return float(np.max(np.abs(inertia * n * a + f / n)))

    best = math.exp(golden_minimum(lambda x: peak(math.exp(x)), math.log(lo), math.log(hi), 1e-12))
    return best, peak(best)


# ---- severe points: Pareto fronts (paper 4.5.1) -----------------------------------------------


def _front_max_max(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices of the points not dominated when larger x and larger y are both more severe. O(n log n)."""
    if x.size == 0:
        return np.zeros(0, dtype=np.int64)
    order = np.lexsort((-y, -x))  # x descending, then y descending
    ys = y[order]
    best = np.maximum.accumulate(ys)
    keep = np.empty(ys.size, dtype=bool)
    keep[0] = True
    keep[1:] = ys[1:] > best[:-1]
    return order[keep]


_PREFILTER_FROM = 10_000  # points: below, the exact sweep alone (no compiled kernel: the check path's few)


def _prefilter(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices that may be on the (max x, max y) front; O(n) (emaspec.physics.front_kernel) for large inputs."""
    if x.size <= _PREFILTER_FROM:
        return np.arange(x.size)
    from emaspec.physics.front_kernel import candidates

    return np.nonzero(candidates(np.ascontiguousarray(x), np.ascontiguousarray(y), 4096))[0]


def front_indices(a, f) -> np.ndarray:
    """Indices of the severe points of a mission for eq 19, sorted: the union over sign quadrants of

    - a and F of the same sign: the front of largest |a| and largest |F| (the paper's
      (1/|a|, 1/load) front);
    - opposite signs: the front of largest |a| with smallest |F|, and that of largest |F|
      with smallest |a| (|n* a - |F|/n*| is largest at one of their ends).

    With these points feasible_range equals its value on every point (tests). O(n) prefilter
    (one compiled pass for all six fronts on a large input) then O(m log m) on the remainder.
    """
    a = np.asarray(a, dtype=float)
    f = np.asarray(f, dtype=float)
    if a.size > _PREFILTER_FROM:
        return _large_front_indices(a, f)
    out = []
    for sa in (1.0, -1.0):
        for sf in (1.0, -1.0):
            sel = np.nonzero(((a >= 0) if sa > 0 else (a < 0)) & ((f >= 0) if sf > 0 else (f < 0)))[0]
            if sel.size == 0:
                continue
            x, y = np.abs(a[sel]), np.abs(f[sel])
            if sa * sf > 0:
                pairs = [(x, y)]
            else:
                # smallest |F| is most severe for the a-end: negate to use the max-max front
                pairs = [(x, -y), (-x, y)]
            for px, py in pairs:
                cand = _prefilter(px, py)
                keep = cand[_front_max_max(px[cand], py[cand])]
                out.append(sel[keep])
    if not out:
        return np.zeros(0, dtype=np.int64)
    return np.unique(np.concatenate(out))


def _large_front_indices(a: np.ndarray, f: np.ndarray) -> np.ndarray:
    """front_indices of many points: the six fronts' prefilters in one compiled pass over the points
    (front_kernel.quadrant_candidates: the binned test of ``candidates`` on each quadrant, which
    drops only dominated points), then each front's exact sweep on its few candidates."""
    from emaspec.physics.front_kernel import FIRST, SIGNS, quadrant_candidates

    index, bits = quadrant_candidates(np.ascontiguousarray(a), np.ascontiguousarray(f), 4096, FIRST, SIGNS)
    out = []
    for k, (sx, sy) in enumerate(SIGNS):
        sel = index[(bits >> k) & 1 == 1]
        if sel.size:
            out.append(sel[_front_max_max(sx * np.abs(a[sel]), sy * np.abs(f[sel]))])
    if not out:
        return np.zeros(0, dtype=np.int64)
    return np.unique(np.concatenate(out))
