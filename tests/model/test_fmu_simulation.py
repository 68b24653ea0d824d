"""The FMU against emaspec's own saturated simulation (paper fig 7), in Co-Simulation and Model Exchange.

References: emaspec.physics.saturated_kernel (the verification's compiled RK4) and
emaspec.physics.saturated (its pure-Python twin), run at the spec's verification step.
Tolerances: Co-Simulation at that step runs the same RK4 expressions, so 1e-9 of the step
size (or of the amplitude) leaves room only for libm's last bit; Model Exchange under
CVode at rtol 1e-8 is another integrator, and its error against RK4 at 1e-4 s (~1e-9
here) and the kinks of the saturations stay well under 1e-4 of the step.
"""

from __future__ import annotations

import math

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from emaspec.analyses.simulated import GAIN_RTOL, OVERSHOOT_ATOL, PHASE_ATOL, step_duration
from emaspec.model.control import _inverse
from emaspec.physics import saturated as sat
from emaspec.physics import saturated_kernel as kernel
from tests.model.conftest import SPEC_NAMES, needs_compiler
from tests.model.generated import CASES

EVERY = (*SPEC_NAMES, *("-".join(map(str, c)) for c in CASES))  # specs/ and the generated ones


@pytest.fixture(scope="session")
def every(built, generated):
    return {**built, **{"-".join(map(str, c)): b for c, b in generated.items()}}


pytestmark = needs_compiler


def _loop(b, speed=None, acceleration=None):
    m = b.model
    return sat.Loop(
        m.wn.value,
        m.xi.value,
        m.speed_limit.value if speed is None else speed,
        m.acceleration_limit.value if acceleration is None else acceleration,
    )


def _model_checks(b):
    """emaspec's own checks at the model's limits (the verified least pair raised until strict, or the
    stated pair): what the FMU must reproduce."""
    from emaspec.analyses.simulated import Simulator

    return tuple(Simulator(b.spec, b.dynamics).checks(b.model.speed_limit.value, b.model.acceleration_limit.value))


def _demand(b, target: float) -> float:
    """The demand input that asks the loop for ``target`` (through the inverse kinematics for a hinge demand)."""
    m = b.model
    return _inverse(m, target) if m.demand_frame == "hinge" and m.frame == "actuator" else target


@pytest.mark.parametrize("name", EVERY)
def test_fmu_validates_and_has_the_standard_layout(every, name):
    b = every[name]
    assert validate_fmu(str(b.fmu)) == []
    import zipfile

    names = zipfile.ZipFile(b.fmu).namelist()
    ident = b.md.coSimulation.modelIdentifier
    assert "modelDescription.xml" in names and f"sources/{ident}.c" in names
    assert f"binaries/linux64/{ident}.so" in names
    assert b.md.modelExchange is not None and b.md.coSimulation is not None
    assert b.md.guid == b.model.guid


def _step_run(b, step, speed=None, acceleration=None):
    """(FMU positions, the loop's demand, reference positions) of one step requirement from rest."""
    loop = _loop(b, speed, acceleration)
    dt = b.model.step
    n = round(step_duration(step, loop) / dt)
    cs = b.slave()
    values = {"initial_position": step.from_, "demand": _demand(b, step.to)}
    if speed is not None:
        values.update(speed_limit=speed, acceleration_limit=acceleration)
    cs.start(**values)
    target = cs.get("actuator_demand")[0] if "actuator_demand" in b.vr else step.to
    got = np.array(cs.run(n, dt))
    cs.close()
    ref = kernel.simulate_step(loop, step.from_, target, n * dt, dt)
    return got, target, ref


@pytest.mark.parametrize("name", EVERY)
def test_cs_steps_reproduce_emaspec_and_its_verdicts(every, name):
    """Every step requirement at the model's pair: positions to 1e-9 of the step; metrics and pass/miss as drivers'."""
    b = every[name]
    dt = b.model.step
    checks = {c.path: c for c in _model_checks(b)}
    for i, step in enumerate(b.spec.dynamics.steps):
        got, target, ref = _step_run(b, step)
        size = abs(step.to - step.from_)
        assert abs(target - step.to) <= 1e-12 * size  # the hinge demand's round trip through the kinematics
        assert np.max(np.abs(got - ref)) <= 1e-9 * size
        metrics = sat.step_metrics(list(got), step.from_, step.to, dt)
        c = checks[f"dynamics.steps[{i}].response_time"]
        assert metrics.response_time == pytest.approx(c.simulated, rel=1e-9)
        assert (metrics.response_time <= step.response_time + dt) == c.passed
        if step.overshoot is not None:
            o = checks[f"dynamics.steps[{i}].overshoot"]
            assert metrics.overshoot == pytest.approx(o.simulated, rel=1e-9, abs=1e-12)
            assert (metrics.overshoot <= step.overshoot + OVERSHOOT_ATOL) == o.passed


def test_cs_limits_are_parameters_verdicts_at_the_paper_bounds(built):
    """The limits as parameters: at the paper's bounds (eq 8-11) the aileron misses what drivers says it misses."""
    b = built["aileron"]
    dt = b.model.step
    speed, accel = b.dynamics.max_speed.value, b.dynamics.max_acceleration.value
    checks = {c.path: c for c in b.verification.checks}
    missed = 0
    for i, step in enumerate(b.spec.dynamics.steps):
        got, _, ref = _step_run(b, step, speed, accel)
        assert np.max(np.abs(got - ref)) <= 1e-9 * abs(step.to - step.from_)
        metrics = sat.step_metrics(list(got), step.from_, step.to, dt)
        c = checks[f"dynamics.steps[{i}].response_time"]
        assert (metrics.response_time <= step.response_time + dt) == c.passed
        missed += not c.passed
    assert missed  # the paper's bounds are optimistic (figs 10, 11): drivers reports a miss, so does the FMU


SINE_STEPS = 600  # 60 ms of each harmonic point at 10 kHz: every stage of the sine demand is exercised


@pytest.mark.parametrize("name", SPEC_NAMES)
def test_cs_harmonic_points_reproduce_emaspec(built, name):
    """Every harmonic band point from the linear steady state (as emaspec's verification starts it), to 1e-9."""
    b = built[name]
    m, dt = b.model, b.model.step
    amp = b.spec.dynamics.harmonic.amplitude
    loop = _loop(b)
    cs = b.slave()
    for p in b.dynamics.harmonic_points:
        x0, v0, _, _ = sat.linear_steady_state(amp, p.omega, m.wn.value, m.xi.value)
        cs.start(
            initial_position=x0, initial_speed=v0, test_amplitude=amp, test_frequency=p.omega, demand=_demand(b, 0.0)
        )
        got = np.array(cs.run(SINE_STEPS, dt))

        def demand(i, omega=p.omega, h2=dt / 2.0):  # emaspec.physics.saturated.simulate_sine's demand, verbatim
            t = i * dt
            return amp * math.sin(omega * t), amp * math.sin(omega * (t + h2)), amp * math.sin(omega * (t + dt))

        ref = np.array(sat._integrate(loop, demand, x0, v0, SINE_STEPS, dt))
        assert np.max(np.abs(got - ref)) <= 1e-9 * amp, p
    cs.close()


@pytest.mark.parametrize("name", SPEC_NAMES)
def test_cs_top_harmonic_point_meets_what_drivers_says(built, name):
    """Gain and phase read off the FMU at the table's highest frequency: drivers' values and verdicts.

    drivers' values there are exact (the loop stays linear); the FMU's are a first-harmonic
    projection of a simulation, which errs by about 5e-5 (emaspec.analyses.simulated): hence
    GAIN_RTOL and PHASE_ATOL, the tolerances emaspec itself gives a simulated point.
    """
    b = built[name]
    m, dt = b.model, b.model.step
    amp = b.spec.dynamics.harmonic.amplitude
    top = max(b.dynamics.harmonic_points, key=lambda p: p.omega)
    period = 2 * math.pi / top.omega
    settle = max(3, math.ceil(10.0 / (m.xi.value * m.wn.value) / period))
    n = round((settle + 2) * period / dt)
    x0, v0, _, _ = sat.linear_steady_state(amp, top.omega, m.wn.value, m.xi.value)
    cs = b.slave()
    cs.start(
        initial_position=x0, initial_speed=v0, test_amplitude=amp, test_frequency=top.omega, demand=_demand(b, 0.0)
    )
    got = cs.run(n, dt)
    cs.close()
    gain, phase = sat.first_harmonic(got, amp, top.omega, dt, 2)
    f = top.omega / (2 * math.pi)
    for c in _model_checks(b):
        if c.frequency is None or abs(c.frequency - f) > 1e-12:
            continue
        value, tol = (gain, GAIN_RTOL * c.limit) if c.quantity == "gain" else (phase, PHASE_ATOL)
        assert value == pytest.approx(c.simulated, abs=tol)
        ok = value >= c.limit - tol if c.bound == "min" else value <= c.limit + tol
        assert ok == c.passed, c.path


@pytest.mark.parametrize("name", SPEC_NAMES)
def test_model_exchange_with_cvode_follows_emaspec(built, name):
    b = built[name]
    step = b.spec.dynamics.steps[0]
    loop = _loop(b)
    dt, stop = b.model.step, 0.3
    result = fmpy.simulate_fmu(
        str(b.fmu),
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=1e-8,
        stop_time=stop,
        output_interval=1e-3,
        start_values={"initial_position": step.from_, "demand": _demand(b, step.to)},
        output=["state_position"],
    )
    ref = kernel.simulate_step(loop, step.from_, step.to, stop, dt)
    idx = np.round(result["time"] / dt).astype(int)
    assert np.max(np.abs(result["state_position"] - ref[idx])) <= 1e-4 * abs(step.to - step.from_)


def test_end_stops_hold_the_travel(generated):
    """A demand beyond the travel (here the hinge range, +-12 deg): the position stops at it, at rest."""
    b = generated[("fixed_ratio", "hinge", True, True)]
    hi = b.model.travel[1].value
    cs = b.slave()
    cs.start(demand=2 * hi)
    x = np.array(cs.run(20000, b.model.step))
    assert x.max() == hi and x[-1] == hi and cs.get("state_speed")[0] == 0.0
    cs.close()


def test_initial_unknowns_are_calculated_in_initialization_mode(built):
    """A master may read the outputs before fmi2ExitInitializationMode (FMI 2.0, 3.2.3): they follow what it set."""
    b = built["aileron"]
    cs = b.slave()
    fmu = cs.fmu
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([b.vr["initial_position"]], [0.01])
    assert cs.get("actuator_position")[0] == 0.01
    assert cs.get("hinge_angle")[0] == pytest.approx(float(_inverse(b.model, 0.01)), abs=1e-15)
    fmu.exitInitializationMode()
    cs.close()


def test_model_exchange_end_stops_are_state_events(generated):
    """Under CVode the end stop is a state event: the position reaches the travel, is held there, never beyond.

    Tolerance: CVode locates the crossing to its own tolerance (rtol 1e-8), and the event puts
    the state exactly on the stop: 1e-9 of the travel.
    """
    b = generated[("fixed_ratio", "hinge", True, True)]
    hi = b.model.travel[1].value
    r = fmpy.simulate_fmu(
        str(b.fmu),
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=1e-8,
        stop_time=1.5,
        output_interval=1e-3,
        start_values={"demand": 2 * hi},
        output=["state_position", "state_speed"],
    )
    x = r["state_position"]
    assert x.max() <= hi * (1 + 1e-9) and x[-1] == hi and r["state_speed"][-1] == 0.0
