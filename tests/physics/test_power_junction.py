"""The junction temperature streamed over a mission and its rainflow cycles (emaspec.physics.junction).

The hand case: a square-wave current, I for half a period T / 2 then none, through a one-cell
Foster network (R, tau), losses r I^2. Exact per step (ZOH), so the sampled junction follows the
continuous one at the switching instants; periodic steady state: heating from T_lo to T_hi,
T_hi = T_lo x + R P (1 - x), cooling T_lo = T_hi x, x = e^(-T / (2 tau)), so
T_hi = R P / (1 + x), T_lo = R P x / (1 + x), dT_j = R P (1 - x) / (1 + x), mean R P / 2, and one
cycle a period of heating time T / 2.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from emaspec.physics import power_electronics as pe
from emaspec.physics.junction import JunctionCount, JunctionModel

R, TAU, T, DT, CURRENT, COOLANT = 0.5, 0.2, 1.0, 1e-3, 10.0, 300.0
P = CURRENT**2 * 1.0  # r = 1 ohm
X = math.exp(-T / (2 * TAU))
SWING = R * P * (1 - X) / (1 + X)  # 42.4142 K


def _model(model="CoffinManson", params=(1.0, 1.0)):
    # Coffin-Manson A = 1, n = 1: N_f = 1 / dT, so the damage is the sum of the swings
    return JunctionModel(1.0, 0.0, 0.0, 1.0, 0.0, (R,), (TAU,), COOLANT, model, params)


def _square(periods):
    n = round(T / DT)
    return np.tile(np.r_[np.full(n // 2, CURRENT), np.zeros(n // 2)], periods)


def _count(load, model=None, chunk=None):
    c = JunctionCount(model or _model())
    chunk = chunk or load.size
    for i in range(0, load.size, chunk):
        part = load[i : i + chunk]
        c.add(part, np.zeros(part.size), DT)
    c.finish()
    return c


def test_square_wave_swing_closed_form():
    # the transient of the first periods is the same in both records and decays as x^2 per period
    # (x^2 = 0.0067): after 100 periods the two records differ by 100 steady cycles, to rounding
    # (tolerance 1e-9: the sums of 100-200 floats of 40 K)
    a, b = _count(_square(100)), _count(_square(200))
    assert (b.damage - a.damage) / 100 == pytest.approx(SWING, rel=1e-9)
    assert SWING == pytest.approx(42.414182, rel=1e-7)  # the closed form, evaluated by hand
    # cycles = periods: the full ones and the residue's two half cycles (the rest point to the first
    # peak, and the last cooling) once the history ends; exact (counts of 1 and 0.5)
    assert b.final().cycles == 200.0
    # the 1 K class up to 43 K; the mean 300 + R P / 2 = 325 K = 51.85 degC in the 5 K class [50, 55) degC
    swing, mean, n, t_on = b.classes()[0]
    assert (swing, n) == (43.0, 199.0)
    assert mean == pytest.approx(273.15 + 52.5, abs=1e-12)
    assert t_on == pytest.approx(T / 2, abs=1e-12)  # the heating time, from the integer sample times


def test_square_wave_lifetime_models():
    # CIPS 2008 with T_j,min = T_c + R P x / (1 + x) and t_on = T / 2; LESIT with T_j,mean = T_c + R P / 2
    # (tolerance 1e-9 as above: the same 100 steady cycles)
    low, mean = COOLANT + R * P * X / (1 + X), COOLANT + R * P / 2
    for name, expected in (
        ("CIPS2008", 1.0 / pe.cips08_cycles(SWING, low, T / 2)),
        ("LESIT", 1.0 / pe.lesit_cycles(SWING, mean)),
    ):
        a, b = _count(_square(100), _model(name, ())), _count(_square(200), _model(name, ()))
        assert (b.damage - a.damage) / 100 == pytest.approx(expected, rel=1e-9)


def test_single_pulse_bounds_the_periodic_swing():
    # the single-pulse estimate (Z_th at the heating time, from a cold junction) is R P (1 - x) >= the
    # periodic steady swing R P (1 - x) / (1 + x): an upper bound where a load repeats (exact comparison)
    single = P * pe.foster_impedance([R], [TAU], T / 2)
    assert single == pytest.approx(R * P * (1 - X), rel=1e-12)
    b = _count(_square(50))
    assert max(s for s, *_ in b.classes()) - 1.0 <= SWING <= single


def _noisy(n=20_000, seed=3):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * DT
    return 8.0 * np.abs(np.sin(2 * np.pi * 0.7 * t)) + rng.normal(0.0, 0.5, n)


@pytest.mark.parametrize("chunk", [1, 7, 1000, 4096])
def test_chunk_split_invariance_bit_for_bit(chunk):
    # the state (Foster cells, candidate reversal and its time, stack) carries across chunks, times are
    # k dt from the integer k and the damage is summed cycle by cycle in order: the same bits
    load = _noisy()
    whole, split = _count(load, _model("CIPS2008", ())), _count(load, _model("CIPS2008", ()), chunk)
    assert split.damage == whole.damage
    assert split.hist == whole.hist
    assert np.array_equal(split.residue[0], whole.residue[0]) and np.array_equal(split.residue[1], whole.residue[1])
    assert split.final().damage == whole.final().damage


def test_repeated_flights_as_merged_flights():
    # n copies in a row counted at once (the residue stable after two) against copy after copy merged;
    # the class counts are exact; the heating times differ by the rounding of the flights' time offsets
    # (1e-9 s), the damage is the same sums in another order (tolerance 1e-12)
    one = _count(_noisy(5000), _model("CIPS2008", ()))
    merged = one
    for _ in range(4):
        merged = merged.merge(one)
    rep = one.repeated(5)
    assert rep.hist.keys() == merged.hist.keys()
    for key, (n, t_on) in rep.hist.items():
        assert n == merged.hist[key][0]
        assert t_on == pytest.approx(merged.hist[key][1], abs=1e-9)
    assert rep.final().cycles == merged.final().cycles
    assert rep.final().damage == pytest.approx(merged.final().damage, rel=1e-12)
    assert rep.final().cycles > 5 * one.cycles  # the flights' joints close cycles of their own


def test_memory_is_reversals_only():
    # a long monotone-then-flat record leaves a residue of a few points, not its samples
    c = _count(np.r_[np.linspace(0, 10, 50_000), np.full(50_000, 10.0)])
    assert c.residue[0].size <= 3


def test_the_streamed_junction_is_the_reference_recursion():
    # emaspec.physics.power_electronics.junction_temperature (the per-step recursion, tested on its own)
    # and the streamed count run the same exact ZOH recursion: the same hottest junction, three cells
    # (tolerance 1e-12: the same operations, summed in the same cell order)
    load = _noisy(3000)
    model = JunctionModel(1.0, 0.0, 1.0, 0.01, 0.0, (0.05, 0.25, 0.4), (2e-3, 5e-2, 0.5), COOLANT, "LESIT", ())
    losses = np.array([pe.switch_losses(i, 1.0, 0.01) for i in np.abs(load)])
    tj = pe.junction_temperature(losses, DT, model.resistances, model.time_constants, COOLANT)
    c = _count(load, model)
    assert c.highest == pytest.approx(float(tj.max()), rel=1e-12)


@pytest.mark.parametrize("chunk", [1, 401])
def test_a_last_step_that_closes_every_held_cycle(chunk):
    """A ring-down of T_j (each swing below the last: every reversal held on the stack) then a step
    above all of them, as the last sample: the end of the record closes the 400 held reversals in
    pairs, 200 full cycles (the three-point rule, the starting point frozen), far more than the
    fixed 4 slots the end's output once had (it wrote past them). tau of 1 us: T_j follows the
    losses sample for sample (x = e^(-dt/tau) = 0), so T_j - T_coolant = R r I^2 exactly."""
    m = JunctionModel(1.0, 0.0, 0.0, 1.0, 0.0, (0.5,), (1e-6,), COOLANT, "CoffinManson", (1.0, 1.0))
    load = np.r_[20 + np.cos(np.arange(400) * np.pi) * np.linspace(19, 1, 400), 60.0]
    c = _count(load, m, chunk)
    assert c.cycles == 200.0
    assert c.residue[0].size == 2
