"""The python-control system against the FMU, and its linearisation against the second-order loop.

References: the FMU's Co-Simulation (itself equal to emaspec's RK4 to 1e-9, test_fmu_simulation)
and the transfer function wn^2 / (s^2 + 2 xi wn s + wn^2) of paper fig 6 with emaspec's
emaspec.physics.dynamics.gain and phase. Tolerances: the control system is integrated by
scipy's RK45 at rtol 1e-10 (through the saturations' kinks, with max_step = 1 ms), the FMU by
RK4 at 1e-4 s (error ~1e-10 of the step): 1e-6 of the step leaves room for both.
"""

from __future__ import annotations

import control
import numpy as np
import pytest

from emaspec.model import actuator
from emaspec.model.control import _inverse
from emaspec.physics import dynamics as dyn
from tests.model.conftest import SPEC_NAMES, needs_compiler


@needs_compiler
@pytest.mark.parametrize("name", SPEC_NAMES)
def test_control_step_equals_the_fmu(built, name):
    b = built[name]
    m = b.model
    sys = actuator(m)
    dt = m.step
    n = 3000  # 0.3 s: through both saturations and the overshoot of each step
    for step in b.spec.dynamics.steps:
        demand = _inverse(m, step.to) if m.demand_frame == "hinge" and m.frame == "actuator" else step.to
        cs = b.slave()
        cs.start(initial_position=step.from_, demand=demand)
        fmu = np.array(cs.run(n, dt))
        cs.close()
        t = np.arange(0, n + 1, 10) * dt
        u = np.zeros((len(sys.input_labels), len(t)))
        u[sys.input_labels.index("demand")] = demand
        resp = control.input_output_response(
            sys,
            t,
            u,
            X0=[step.from_, 0.0],
            solve_ivp_method="RK45",
            solve_ivp_kwargs={"rtol": 1e-10, "atol": 1e-12 * abs(step.to - step.from_), "max_step": 1e-3},
        )
        assert np.max(np.abs(resp.states[0] - fmu[::10])) <= 1e-6 * abs(step.to - step.from_)


@pytest.mark.parametrize("name", SPEC_NAMES)
def test_linearised_is_the_unsaturated_second_order_loop(built, name):
    b = built[name]
    m = b.model
    sys = actuator(m)
    wn, xi = m.wn.value, m.xi.value
    tf = sys.linearised()
    assert np.allclose(tf.num[0][0], [wn * wn], rtol=1e-15)
    assert np.allclose(tf.den[0][0], [1.0, 2 * xi * wn, wn * wn], rtol=1e-15)
    for p in b.dynamics.harmonic_points:  # its Bode is the document's (physics.dynamics gain, phase)
        g = complex(tf(1j * p.omega))
        assert abs(g) == pytest.approx(dyn.gain(p.omega, wn, xi), rel=1e-12)
        assert np.angle(g) == pytest.approx(dyn.phase(p.omega, wn, xi), abs=1e-12)
    # python-control's own linearisation of the nonlinear system at rest, limits inactive: the same loop
    u0 = np.zeros(len(sys.input_labels))
    lin = control.linearize(sys, [0.0, 0.0], u0)
    i = sys.input_labels.index("demand")
    loop = control.ss2tf(lin.A, lin.B[:, [i]], np.array([[1.0, 0.0]]), np.zeros((1, 1)))
    den = np.array(loop.den[0][0]) / loop.den[0][0][0]
    assert np.allclose(den, [1.0, 2 * xi * wn, wn * wn], rtol=1e-6)  # finite differences of linearize: 1e-6
    gain = m.kinematics.ratio(0.0) if m.demand_frame == "hinge" and m.frame == "actuator" else 1.0
    assert loop.num[0][0][-1] / loop.den[0][0][0] == pytest.approx(gain * wn * wn, rel=1e-6)
