"""Architecture physics (paper 4.5) against brute force and scipy.optimize."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from emaspec.physics import architecture as ar

REF = ar.ReferenceMotor(1.0, 4e-6, 1570.8, 1.0)


def test_scaling_laws():
    # paper ref [16]: J ~ T^(5/3.5), speed ~ T^(-1/3.5), mass ~ T^(3/3.5)
    assert REF.inertia_at(2.0) == pytest.approx(4e-6 * 2 ** (5 / 3.5), rel=1e-14)
    assert REF.speed_at(2.0) == pytest.approx(1570.8 * 2 ** (-1 / 3.5), rel=1e-14)
    assert REF.mass_at(2.0) == pytest.approx(2 ** (3 / 3.5), rel=1e-14)
    assert REF.speed_at(REF.torque_for_speed(1000.0)) == pytest.approx(1000.0, rel=1e-12)
    with pytest.raises(ValueError):
        ar.ReferenceMotor(0.0, 1e-6, 100.0, 1.0)


def test_motor_torque_needed_solves_its_equation():
    t = ar.motor_torque_needed(REF, 1.5, 3000.0)
    # T = T_load + J(T) a, bisection to 1e-15
    assert t == pytest.approx(1.5 + float(REF.inertia_at(t)) * 3000.0, rel=1e-12)
    assert ar.motor_torque_needed(REF, 1.5, 1e9) == math.inf  # cannot even move its own rotor


def _torque_needed_as_written_first(ref, load_torque, motor_accel):
    """motor_torque_needed as it was first written, g a function (before issue 12 wrote it out)."""
    if motor_accel <= 0:
        return load_torque
    c, e, t_peak = ar._rotor_law(ref, motor_accel)
    if t_peak * (1.0 - 1.0 / e) < load_torque:
        return math.inf
    log_c = math.log(c)

    def g(t):
        power = log_c + e * math.log(t) if t > 0 else -math.inf
        return t - (math.exp(power) if power < 700.0 else math.inf) - load_torque

    hi = max(float(load_torque), 1e-300)
    while hi < t_peak and g(hi) < 0:
        hi = min(2.0 * hi, t_peak)
    lo = 0.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(mid) >= 0:
            hi = mid
        else:
            lo = mid
        if hi - lo <= 1e-15 * hi:
            break
    return hi


def test_motor_torque_needed_bit_for_bit_as_first_written():
    # the fast check's bisection has g written out: the same floats, not merely close ones; over
    # loads and accelerations of 12 decades each, zero load (the bracket halves to 0) included
    rng = np.random.default_rng(12)
    loads = [0.0, *(10.0 ** rng.uniform(-6, 6, 300)).tolist()]
    accels = [0.0, 1e-300, *(10.0 ** rng.uniform(-3, 9, 300)).tolist()]
    for load, accel in zip(loads * 2, accels + accels[::-1], strict=False):
        assert ar.motor_torque_needed(REF, load, accel) == _torque_needed_as_written_first(REF, load, accel)


def test_point_intervals_against_a_scan():
    rng = np.random.default_rng(1)
    a, f = rng.standard_normal(200), rng.standard_normal(200) * 5
    t_star = 6.0
    lo, hi = ar.point_intervals(a, f, t_star)
    n = np.geomspace(1e-3, 1e3, 4001)
    ok = np.abs(n[None, :] * a[:, None] + f[:, None] / n[None, :]) <= t_star
    inside = (n[None, :] >= lo[:, None]) & (n[None, :] <= hi[:, None])
    # the scan and the closed form agree but within one grid step of each end
    mismatch = ok != inside
    with np.errstate(divide="ignore", invalid="ignore"):
        near = np.minimum(np.abs(np.log(n[None, :] / lo[:, None])), np.abs(np.log(n[None, :] / hi[:, None])))
    assert np.all(near[mismatch] < 2 * math.log(n[1] / n[0]))


def _brute_front(x, y):
    keep = []
    for i in range(x.size):
        dominated = np.any((x >= x[i]) & (y >= y[i]) & ((x > x[i]) | (y > y[i])))
        if not dominated:
            keep.append(i)
    return set(keep)


def test_front_is_the_non_dominated_set():
    rng = np.random.default_rng(2)
    x, y = rng.random(500), rng.random(500)
    got = set(ar._front_max_max(x, y).tolist())
    want = _brute_front(x, y)
    # duplicates aside (none here), the O(n log n) sweep keeps exactly the non-dominated points
    assert got == want


def test_fronts_give_the_same_feasible_range_as_every_point():
    # issue 6: on a random mission of a million points the feasible ratio range from the
    # fronts (plus the fastest point) equals the one from all points, exactly (same points bind)
    rng = np.random.default_rng(3)
    n = 1_000_000
    a = rng.standard_normal(n) * 0.2
    f = rng.standard_normal(n) * 1e4 + 3e3
    v = rng.standard_normal(n) * 0.05
    t_star, w_star = 40 / math.sqrt(1.5e-5), math.sqrt(1.5e-5) * 1256 * 50
    everything = ar.feasible_range(a, f, v, t_star, w_star)
    idx = ar.front_indices(a, f)
    fastest = np.argmax(np.abs(v))
    fronts = ar.feasible_range(a[idx], f[idx], v[[fastest]], t_star, w_star)
    assert fronts == everything and not math.isnan(everything[0])
    assert idx.size < 1000  # the fronts are a handful of points


def test_opposite_signs_govern_at_large_ratios():
    # a braking point (a > 0, F < 0) with a large |a| and a small |F| binds the upper end
    a = np.array([1.0, 10.0])
    f = np.array([10.0, -0.1])
    idx = ar.front_indices(a, f)
    assert set(idx.tolist()) == {0, 1}
    hi_all = ar.feasible_range(a, f, np.zeros(2), 30.0, 1e9)[1]
    hi_one = ar.feasible_range(a[:1], f[:1], np.zeros(1), 30.0, 1e9)[1]
    assert hi_all < hi_one  # without the opposite-sign point the range would be too wide


def test_least_torque_ratio_against_scipy():
    rng = np.random.default_rng(4)
    a, f = rng.random(50) * 0.5, rng.random(50) * 2e3 + 100.0
    j = 1.5e-5 * (2 * math.pi / 0.005) ** 2  # rotor inertia in output units per motor radian squared
    best, torque = ar.min_peak_torque_ratio(a, f, j, 0.1, 100.0)

    def peak(n):
        return np.max(np.abs(j * n * a + f / n))

    ref = minimize_scalar(
        lambda x: peak(math.exp(x)), bounds=(math.log(0.1), math.log(100.0)), method="bounded", options={"xatol": 1e-12}
    )
    # both minimise the same envelope; golden section and Brent agree to the torque's 1e-9
    assert torque == pytest.approx(ref.fun, rel=1e-9)
    assert best == pytest.approx(math.exp(ref.x), rel=1e-4)  # the envelope is flat near its minimum
    one_n, one_t = ar.optimal_ratio_one_point(a[0], f[0], j)
    n1, t1 = ar.min_peak_torque_ratio(a[:1], f[:1], j, 0.01, 1e4)
    assert t1 == pytest.approx(one_t, rel=1e-9) and n1 == pytest.approx(one_n, rel=1e-4)
    assert one_t == pytest.approx(2 * math.sqrt(j * a[0] * f[0]), rel=1e-15)


def test_one_point_mission():
    idx = ar.front_indices(np.array([0.1]), np.array([5.0]))
    assert idx.tolist() == [0]


def test_pinned_accelerations_keep_the_prefilter_small_and_the_front_exact():
    # issue 12: a saturated filter pins |a| at its limit on most samples; the prefilter must
    # then keep a handful of points, and the front must be that of every point (the exact
    # sweep on all of them, itself tested against brute force above)
    from emaspec.physics.front_kernel import candidates

    rng = np.random.default_rng(8)
    n = 300_000
    a = np.where(rng.random(n) < 0.86, 0.08, rng.uniform(0.0, 0.08, n))
    f = rng.standard_normal(n) * 1e4
    x, y = np.abs(a[f >= 0]), f[f >= 0]
    kept = np.flatnonzero(candidates(x, y, 4096))
    assert kept.size < 2000
    got = {(x[i], y[i]) for i in kept[ar._front_max_max(x[kept], y[kept])]}
    assert got == {(x[i], y[i]) for i in ar._front_max_max(x, y)}


@pytest.mark.parametrize("case", ["gaussian", "pinned", "one quadrant", "zero a", "ties", "nan"])
def test_large_fronts_in_one_pass_equal_the_quadrant_sweeps(case):
    # issue 12: above 100 000 points the six fronts' prefilters run in one compiled pass; the
    # fronts must be exactly those of the per-quadrant path (each quadrant's own prefilter, or
    # the exact sweep on all its points), whatever the data: ties, one quadrant, a NaN
    rng = np.random.default_rng(12)
    n = 300_000
    a, f = rng.standard_normal(n) * 0.2, rng.standard_normal(n) * 1e4 + 3e3
    if case == "pinned":
        a = np.where(rng.random(n) < 0.86, 0.08, rng.uniform(-0.08, 0.08, n))
    elif case == "one quadrant":
        a, f = np.abs(a), np.abs(f)
    elif case == "zero a":
        a = np.zeros(n)
    elif case == "ties":
        a, f = np.round(a, 1), np.round(f, -3)
    elif case == "nan":
        a[::1000] = np.nan
    want = []
    for sa in (1.0, -1.0):
        for sf in (1.0, -1.0):
            sel = np.flatnonzero(((a >= 0) if sa > 0 else (a < 0)) & ((f >= 0) if sf > 0 else (f < 0)))
            x, y = np.abs(a[sel]), np.abs(f[sel])
            for px, py in [(x, y)] if sa * sf > 0 else [(x, -y), (-x, y)]:
                cand = ar._prefilter(px, py)
                want.append(sel[cand[ar._front_max_max(px[cand], py[cand])]])
    assert np.array_equal(ar.front_indices(a, f), np.unique(np.concatenate(want)))
