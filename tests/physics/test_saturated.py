"""The saturated model's simulation against closed forms and an independent integrator.

References: the exact linear step response (emaspec.physics.dynamics, itself tested
against scipy.signal) where no limit is reached; scipy.integrate.solve_ivp (adaptive
Runge-Kutta, tight tolerances) on the same saturated equations where limits are reached.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from emaspec.physics import dynamics as d
from emaspec.physics import saturated as s

DT = 1e-4


def test_unsaturated_step_is_the_linear_response():
    loop = s.Loop(53.0, 0.7)
    xs = s.simulate_step(loop, 0.0, 1.0, 0.5, DT)
    exact = [d.step_response(i * DT * 53.0, 0.7) for i in range(len(xs))]
    # RK4 global error ~ (wn dt)^4 = 8e-10 here
    assert np.max(np.abs(np.array(xs) - exact)) < 1e-8
    m = s.step_metrics(xs, 0.0, 1.0, DT)
    assert m.response_time == pytest.approx(d.response_time(53.0, 0.7), abs=DT)  # interpolated crossing
    assert m.overshoot == pytest.approx(d.overshoot(0.7), abs=1e-7)


def _reference(loop: s.Loop, x_to: float, t_end: float):
    kp, kv = loop.wn / (2 * loop.xi), 2 * loop.xi * loop.wn

    def rhs(_t, y):
        v_ref = np.clip(kp * (x_to - y[0]), -loop.v_max, loop.v_max)
        return [y[1], np.clip(kv * (v_ref - y[1]), -loop.a_max, loop.a_max)]

    t = np.arange(0.0, t_end + DT / 2, DT)
    sol = solve_ivp(rhs, (0.0, t_end), [0.0, 0.0], t_eval=t, rtol=1e-11, atol=1e-13, max_step=1e-3)
    return sol.y[0]


@pytest.mark.parametrize("v_max, a_max", [(0.2, 100.0), (10.0, 3.0), (0.23, 3.1)])
def test_saturated_step_matches_solve_ivp(v_max, a_max):
    loop = s.Loop(53.0, 0.7, v_max, a_max)
    xs = np.array(s.simulate_step(loop, 0.0, 0.0175, 1.0, DT))
    ref = _reference(loop, 0.0175, 1.0)
    # both integrate the same non-smooth equations; the kinks at saturation limit RK4 to
    # O(dt^2) locally: 1e-8 rad on a 0.0175 rad step (6e-7 relative)
    assert np.max(np.abs(xs - ref)) < 1e-8


def test_limits_hold():
    loop = s.Loop(53.0, 0.7, 0.2, 3.0)
    xs = np.array(s.simulate_step(loop, 0.0, 0.1, 1.0, DT))
    v = np.diff(xs) / DT
    a = np.diff(v) / DT
    assert np.max(np.abs(v)) <= 0.2 * (1 + 1e-6)
    assert np.max(np.abs(a)) <= 3.0 * (1 + 1e-3)  # second differences of RK4 steps


@pytest.mark.parametrize("f", [0.5, 3.0, 7.0, 12.0])
def test_linear_sine_gain_and_phase(f):
    loop = s.Loop(53.0, 0.7)
    w = 2 * math.pi * f
    x0, v0, _, _ = s.linear_steady_state(1e-3, w, 53.0, 0.7)
    xs = s.simulate_sine(loop, 1e-3, w, 3, DT, x0, v0)
    gain, phase = s.first_harmonic(xs, 1e-3, w, DT, 2)
    # projection over whole periods sampled at a non-integer count a period: ~5e-5
    assert gain == pytest.approx(d.gain(w, 53.0, 0.7), rel=2e-4)
    assert phase == pytest.approx(d.phase(w, 53.0, 0.7), abs=2e-4)


def test_steady_state_start_has_no_transient():
    w = 2 * math.pi * 4.0
    x0, v0, _, _ = s.linear_steady_state(1.0, w, 30.0, 0.6)
    xs = s.simulate_sine(s.Loop(30.0, 0.6), 1.0, w, 1, DT, x0, v0)
    g, p = d.gain(w, 30.0, 0.6), d.phase(w, 30.0, 0.6)
    exact = [g * math.sin(w * i * DT + p) for i in range(len(xs))]
    assert np.max(np.abs(np.array(xs) - exact)) < 1e-8


@pytest.mark.parametrize("v_max, a_max", [(math.inf, math.inf), (0.2, 3.0), (0.23, 100.0)])
def test_compiled_step_is_the_python_step(v_max, a_max):
    # the same RK4 in C (emaspec.native): identical to rounding
    from emaspec.physics import saturated_kernel as kernel

    loop = s.Loop(53.0, 0.7, v_max, a_max)
    py = np.array(s.simulate_step(loop, 0.01, 0.03, 0.5, DT))
    fast = kernel.simulate_step(loop, 0.01, 0.03, 0.5, DT)
    assert fast.shape == py.shape and np.max(np.abs(fast - py)) < 1e-15


@pytest.mark.parametrize(
    "v_max, a_max", [(math.inf, math.inf), (0.2, 3.0), (0.23, 100.0), (3.0, 3.0), (0.05, 1e4), (0.01, 0.05)]
)
@pytest.mark.parametrize("x_from, x_to", [(0.0, 0.0175), (0.0175, 0.0785), (0.0, -0.01)])
def test_compiled_step_metrics_are_the_python_metrics(v_max, a_max, x_from, x_to):
    # the kernel takes the metrics on the fly and stops where the rest of the response provably
    # changes neither (energy bound, see saturated_kernel._step): the same response time as the
    # full fixed-length Python simulation to rounding, the overshoot to 1e-9 (the stop's bound)
    from emaspec.physics import saturated_kernel as kernel

    loop = s.Loop(53.0, 0.7, v_max, a_max)
    duration = 8.0
    m = s.step_metrics(s.simulate_step(loop, x_from, x_to, duration, DT), x_from, x_to, DT)
    time, overshoot, saturated, proven = kernel.step_response(loop, x_from, x_to, duration, DT)
    assert time == pytest.approx(m.response_time, rel=1e-12)
    assert overshoot == pytest.approx(m.overshoot, abs=1e-9)
    size = abs(x_to - x_from)
    assert saturated == (v_max < 53.0 / 1.4 * size or a_max < 53.0**2 * size)  # paper eq 6 at t = 0
    assert proven == math.isfinite(time)


def test_compiled_step_stops_once_both_requirements_are_missed():
    # quick mode (the pass-region map): a step far too slow for 0.1 s and overshooting its 1 %
    # stops early, and what it returns still shows both misses
    from emaspec.physics import saturated_kernel as kernel

    loop = s.Loop(53.0, 0.7, 0.05, 0.3)
    full = kernel.step_response(loop, 0.0, 0.02, 20.0, DT)
    quick = kernel.step_response(loop, 0.0, 0.02, 20.0, DT, (0.1, 0.01))
    assert full[0] > 0.1 and full[1] > 0.01
    assert full[3] and not quick[3]  # proven settled; stopped on the misses
    assert quick[0] > 0.1 and 0.01 < quick[1] <= full[1]


@pytest.mark.parametrize("v_max, a_max, f", [(math.inf, math.inf, 7.0), (0.05, 1e3, 7.0), (1.0, 1.0, 2.0)])
def test_compiled_sine_is_the_python_sine(v_max, a_max, f):
    from emaspec.physics import saturated_kernel as kernel

    loop = s.Loop(53.0, 0.7, v_max, a_max)
    w = 2 * math.pi * f
    x0, v0, _, _ = s.linear_steady_state(0.0175, w, 53.0, 0.7)
    gain, phase = s.first_harmonic(s.simulate_sine(loop, 0.0175, w, 5, DT, x0, v0), 0.0175, w, DT, 2)
    g, p, saturated = kernel.sine_response(loop, 0.0175, w, 5, DT, x0, v0, 2)
    assert g == pytest.approx(gain, rel=1e-12) and p == pytest.approx(phase, abs=1e-12)
    assert saturated == math.isfinite(v_max)
