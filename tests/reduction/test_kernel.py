"""The fused per-sample pass (emaspec.reduction.kernel) against the numpy implementations it replaces.

References: emaspec.physics.fatigue.DamageAccumulator (eq 17-18, trapezoids split exactly at
bin edges) and emaspec.physics.kinematics (the 3-bar by angles), both tested against closed
forms in tests/physics. The kernel does the same arithmetic per interval; only the order of
the sums differs (sequential here, pairwise in numpy), so the tolerance is a relative 1e-11:
about n * eps for the million-term sums below, far under the 6 significant digits the
reduced document keeps.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from emaspec.physics import fatigue
from emaspec.physics import kinematics as kin
from emaspec.reduction import kernel

RTOL = 1e-11


def _record(n=200_000, seed=3):
    rng = np.random.Generator(np.random.PCG64(seed))
    t = 10.0 + np.arange(n) * 1e-3  # starts at 10 s: damage time bins count from the first sample
    x = 0.03 * np.sin(2 * np.pi * 0.2 * t) + 0.004 * np.cumsum(rng.standard_normal(n)) / math.sqrt(n)
    v = np.gradient(x, t)
    a = np.gradient(v, t)
    f = 12e3 * np.sin(2 * np.pi * 0.05 * t + 0.4) + 3e3 * rng.standard_normal(n)
    codes = np.repeat(np.arange(4), n // 4 + 1)[:n]
    return t, x, v, a, f, codes


def _run(chunks, preload, laws, time_edges, stroke_edges, per_block, phases=4):
    total = np.zeros(kernel.ROWS)
    by_time = np.zeros((kernel.BINNED, time_edges.size + 1))
    by_stroke = np.zeros((kernel.BINNED, stroke_edges.size + 1))
    carry, extremes = kernel.new_carry(), kernel.new_extremes()
    phase_time, phase_damage, phase_max = np.zeros(phases), np.zeros((kernel.ROWS, phases)), np.zeros((3, phases))
    heat = np.array([per_block, 0.0, 0.0, 0.0, 0.0])
    blocks = []
    law_array = np.array([preload, *laws[0], *laws[1]])
    t_first = chunks[0][0][0]
    for t, x, v, a, f, codes in chunks:
        out = np.empty(t.size // per_block + 1)
        done = kernel.accumulate(
            t, x, v, a, f, codes, t_first, law_array, time_edges, stroke_edges, carry, total, by_time,
            by_stroke, phase_time, phase_damage, phase_max, extremes, heat, out,
        )  # fmt: skip
        blocks.append(out[:done])
    return total, by_time, by_stroke, phase_time, phase_damage, phase_max, extremes, heat, np.concatenate(blocks)


def _chunks(record, sizes):
    bounds = np.cumsum([0, *sizes])
    return [tuple(c[lo:hi] for c in record) for lo, hi in itertools.pairwise(bounds) if hi > lo]


@pytest.mark.parametrize(("preload", "laws"), [(2e3, ((3.0, 1.0), (1.0, 1.0))), (0.0, ((3.333, 1.0), (1.0, 0.5)))])
def test_damage_equals_the_numpy_accumulator(preload, laws):
    t, x, v, _a, f, _codes = record = _record()
    time_edges = np.arange(4) * 60.0
    stroke_edges = np.linspace(-0.04, 0.04, 101)
    got = _run([record], preload, laws, time_edges, stroke_edges, 1000)
    for law, (j, k) in enumerate(laws):
        acc = fatigue.DamageAccumulator(time_edges, stroke_edges)
        acc.add(t - t[0], x, v, f, preload, j, k)
        ref = acc.result()
        rows = slice(2 * law, 2 * law + 2)
        np.testing.assert_allclose(got[0][rows], [ref.q_plus, ref.q_minus], rtol=RTOL)
        # the equivalent dynamic load's integrals, |F|^3 |V| and |V|, by the same trapezoids
        cube, speed = np.abs(f) ** 3 * np.abs(v), np.abs(v)
        for row, rate in ((kernel.R_CUBE, cube), (kernel.R_SPEED, speed)):
            assert got[0][row] == pytest.approx(float(np.sum(0.5 * (rate[:-1] + rate[1:]) * np.diff(t))), rel=RTOL)
        np.testing.assert_allclose(got[1][rows, 1:-1], [ref.q_plus_time, ref.q_minus_time], rtol=RTOL, atol=0)
        scale = max(ref.q_plus, ref.q_minus)  # bins near zero: relative to the total
        np.testing.assert_allclose(
            got[2][rows, 1:-1], [ref.q_plus_stroke, ref.q_minus_stroke], rtol=0, atol=RTOL * scale
        )


def test_chunk_boundaries_change_nothing():
    record = _record()
    edges = np.arange(4) * 60.0, np.linspace(-0.04, 0.04, 101)
    laws = ((3.0, 1.0), (1.0, 1.0))
    whole = _run([record], 1e3, laws, *edges, 1000)
    cut = _run(_chunks(record, [7, 1, 99_991, 333, 50_000, 49_668]), 1e3, laws, *edges, 1000)
    for w, c in zip(whole, cut, strict=True):
        np.testing.assert_allclose(c, w, rtol=RTOL, atol=1e-300)


def test_phases_extremes_and_thermal_blocks():
    t, x, v, a, f, codes = record = _record(100_000)
    _, _, _, phase_time, phase_damage, phase_max, e, heat, blocks = _run(
        [record], 0.0, ((3.0, 1.0), (1.0, 1.0)), np.arange(3) * 60.0, np.linspace(-0.04, 0.04, 11), 1000
    )
    # each interval belongs to its start sample's phase: durations are the label's span
    for p in range(4):
        sel = np.flatnonzero(codes == p)
        end = min(sel[-1] + 1, t.size - 1)  # the interval leaving the phase's last sample counts too
        assert phase_time[p] == pytest.approx(t[end] - t[sel[0]], rel=1e-12)
        assert phase_max[0, p] == np.max(np.abs(f[sel]))
        assert phase_max[1, p] == np.max(np.abs(v[sel]))
        assert phase_max[2, p] == np.max(np.abs(a[sel]))
    plus, _minus = fatigue.contact_loads(f, 0.0)
    rates = plus**3 * np.abs(v)
    c = 0.5 * (rates[:-1] + rates[1:]) * np.diff(t)
    np.testing.assert_allclose(phase_damage[0], [c[codes[:-1] == p].sum() for p in range(4)], rtol=RTOL)
    i = int(np.argmax(np.abs(f)))
    assert tuple(e[kernel.E_F : kernel.E_F + 4]) == (abs(f[i]), t[i], x[i], codes[i])
    assert (e[kernel.E_XMIN], e[kernel.E_XMAX]) == (x.min(), x.max())
    # thermal blocks: the exact mean of F^2, linear between samples, over 1000 intervals each;
    # the 999 intervals after the last whole block stay partial (summed in sampling steps)
    intervals = 0.5 * (f[:-1] ** 2 + f[1:] ** 2)
    np.testing.assert_allclose(blocks, intervals[:99_000].reshape(99, 1000).mean(axis=1), rtol=RTOL)
    assert heat[2] == 999 and heat[1] == pytest.approx(intervals[99_000:].sum(), rel=RTOL)
    assert heat[3] == pytest.approx(float(np.sum(f * f)), rel=RTOL) and heat[4] == f.size


def test_three_bar_equals_the_angle_form():
    bar = kin.ThreeBar(0.08, math.radians(90), -0.35, 0.04)
    rng = np.random.Generator(np.random.PCG64(5))
    beta = rng.uniform(math.radians(-25), math.radians(20), 10_000)
    rate, acc, moment = (rng.standard_normal(beta.size) for _ in range(3))
    zero = float(kin.actuator_length(bar, 0.0))
    out = [np.empty_like(beta) for _ in range(4)]
    kernel.three_bar(beta, rate, acc, moment, bar.arm, bar.arm_angle, bar.pivot_x, bar.pivot_y, zero, *out)
    lam = kin.reduction_ratio(bar, beta)
    slope = kin.reduction_ratio_slope(bar, beta)
    np.testing.assert_allclose(out[0], kin.actuator_length(bar, beta) - zero, rtol=0, atol=1e-15)
    np.testing.assert_allclose(out[1], lam * rate, rtol=1e-12)
    np.testing.assert_allclose(out[2], lam * acc + slope * rate**2, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(out[3], moment / lam, rtol=1e-12)
