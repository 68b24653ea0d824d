"""Every dynamic requirement simulated with the saturated model at one pair of limits (paper fig 7).

Every step requirement is simulated, and the harmonic table at each band's edges and a
log-spaced grid inside (emaspec.analyses.dynamics.harmonic_points), with the derived
natural frequency and damping and a speed limit V and acceleration limit A. The
simulations are the compiled kernels of emaspec.physics.saturated_kernel (the same RK4 as
emaspec.physics.saturated, step for step).

Tolerances of a pass (the model sits on its bounds by construction, so equality must pass):
response time: one sample (the crossing is interpolated between samples); overshoot: 1e-6;
gain: 0.1 % relative and phase 1e-3 rad (the first-harmonic projection over a
non-integer number of samples per period errs by about 5e-5, measured in the tests).
``Check.strict`` is the pass without those tolerances (an exact, linear check keeps its
1e-9 of rounding): what a pair of limits the document makes normative must meet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from emaspec.analyses.constraints import path_text
from emaspec.analyses.dynamics import DynamicsResult
from emaspec.physics import dynamics as dyn
from emaspec.physics import saturated as sat
from emaspec.physics import saturated_kernel as kernel
from emaspec.spec.model import Spec

GAIN_RTOL = 1e-3
PHASE_ATOL = 1e-3
OVERSHOOT_ATOL = 1e-6
SAMPLES_PER_PERIOD = 20  # the least at the highest frequency of the table
MAX_WN_DT = 0.2  # RK4 at wn*dt = 0.2 errs by about 1e-5 per period on the linear model
# RK4 steps one simulation may take (bounded time): about 0.3 s compiled, and the pass region
# runs each requirement a few hundred times; at the default 10 kHz it is 2000 s of response
MAX_SAMPLES = 20_000_000


@dataclass(frozen=True)
class Check:
    """One simulated requirement: what the model gives against the limit of ``path``."""

    path: str
    quantity: str  # response_time [s], overshoot [-], gain [-], phase [rad]
    simulated: float
    limit: float
    bound: str  # "max": simulated must not exceed limit; "min": must not fall below
    passed: bool
    method: str  # "simulated", or "linear" where no saturation is reached (then exact)
    frequency: float | None = None  # [Hz] for harmonic points
    saturated: bool = False  # a limit was reached in this simulation

    @property
    def margin(self) -> float:
        """How far inside its limit the simulated value is, in the quantity's unit [s, -, -, rad].

        limit - simulated for a "max" bound, simulated - limit for a "min" one: negative
        outside the limit (then only the tolerance of ``passed`` can let it pass).
        """
        return self.limit - self.simulated if self.bound == "max" else self.simulated - self.limit

    @property
    def strict(self) -> bool:
        """Met with no tolerance of the simulation: margin >= 0 (a linear check: ``passed``, 1e-9 of rounding)."""
        return self.passed if self.method == "linear" else self.passed and self.margin >= 0.0


@dataclass(frozen=True)
class Unresolved:
    """A requirement the fixed simulation step cannot resolve."""

    path: tuple
    message: str


def resolution_problems(spec: Spec, result: DynamicsResult) -> list[Unresolved]:
    """Requirements above what the fixed step resolves: <20 samples a period, or wn*dt > 0.2."""
    settings = spec.dynamics.verification
    dt = 1.0 / settings.sample_rate
    out = []
    harmonic = spec.dynamics.harmonic
    for i, band in enumerate(harmonic.bands if harmonic else ()):
        if band.to * dt > 1.0 / SAMPLES_PER_PERIOD:
            out.append(
                Unresolved(
                    ("dynamics", "harmonic", "bands", i, "to"),
                    f"{band.to:g} Hz has fewer than {SAMPLES_PER_PERIOD} samples a period at the "
                    f"{settings.sample_rate:g} Hz simulation rate (dynamics.verification.sample_rate)",
                )
            )
    wn = result.natural_frequency.value if result.natural_frequency else 0.0
    if wn * dt > MAX_WN_DT:
        out.append(
            Unresolved(
                ("dynamics", "verification", "sample_rate"),
                f"the {settings.sample_rate:g} Hz simulation rate is too low for wn = {wn:.4g} rad/s "
                f"(needs wn*dt <= {MAX_WN_DT}, at least {wn / MAX_WN_DT:.4g} Hz)",
            )
        )
    if not out and result.damping is not None:
        out.extend(_too_long(spec, result, dt))
    return out


def _too_long(spec: Spec, result: DynamicsResult, dt: float) -> list[Unresolved]:
    """Requirements whose simulation would take more than MAX_SAMPLES steps of dt [s] (bounded time)."""
    wn, xi = result.natural_frequency.value, result.damping.value
    speed = result.max_speed.value if result.max_speed else math.inf
    acceleration = result.max_acceleration.value if result.max_acceleration else math.inf
    model = sat.Loop(wn, xi, speed, acceleration)
    rate = f"{1.0 / dt:g} Hz"
    out = []
    for i, step in enumerate(spec.dynamics.steps):
        samples = step_duration(step, model) / dt
        if samples > MAX_SAMPLES:
            why = f"{samples:.3g} samples at {rate} (at most {MAX_SAMPLES:g}); lower dynamics.verification.sample_rate"
            out.append(Unresolved(("dynamics", "steps", i, "response_time"), f"the step's simulation would take {why}"))
    for point in result.harmonic_points:
        period = 2 * math.pi / point.omega
        samples = (max(3, math.ceil(10.0 / (xi * wn) / period)) + 2) * period / dt
        if samples > MAX_SAMPLES:
            f = point.omega / (2 * math.pi)
            out.append(
                Unresolved(
                    ("dynamics", "harmonic", "bands", point.band),
                    f"the simulation at {f:.4g} Hz ({samples * dt / period:.3g} periods, until the transient"
                    f" has gone) would take {samples:.3g} samples at {rate} (at most {MAX_SAMPLES:g}); lower"
                    " dynamics.verification.sample_rate or raise lowest_frequency",
                )
            )
            break
    return out


def step_duration(step, model: sat.Loop) -> float:
    """The longest a step is simulated [s]: three response times, twice the traverse, 10 time constants.

    The kernel stops well before where the response is proven settled; a response still
    outside the band at the end misses (response time inf).
    """
    size = abs(step.to - step.from_)
    finite = math.isfinite(model.v_max * model.a_max)
    traverse = size / model.v_max + model.v_max / model.a_max if finite else 0.0
    return min(3.0 * step.response_time + 2.0 * traverse + 10.0 / (model.xi * model.wn), 120.0)


def harmonic_response(
    model: sat.Loop, amplitude: float, omega: float, dt: float, memo: dict | None = None
) -> tuple[float, float, str]:
    """Gain [-], phase [rad] and method of the saturated model under amplitude*sin(omega t).

    Starts from the linear steady state; if its speed demand and acceleration stay within
    the limits, the linear solution is the saturated model's own, so gain and phase are
    exact (method "linear"). Else it is simulated until the transient has gone (at least
    3 periods and 10 time constants 1/(xi wn)), and the first harmonic of 2 more periods
    is measured (method "simulated": the model then saturates). ``memo``: the kernel's
    memo of one run (kernel.sine_response), kept by the caller.
    """
    x0, v0, v_ref_peak, a_peak = sat.linear_steady_state(amplitude, omega, model.wn, model.xi)
    if v_ref_peak <= model.v_max and a_peak <= model.a_max:
        return dyn.gain(omega, model.wn, model.xi), dyn.phase(omega, model.wn, model.xi), "linear"
    period = 2 * math.pi / omega
    settle = max(3, math.ceil(10.0 / (model.xi * model.wn) / period))
    gain, phase, _ = kernel.sine_response(model, amplitude, omega, settle + 2, dt, x0, v0, 2, memo)
    return gain, phase, "simulated"


@dataclass(frozen=True)
class _Point:
    """A harmonic point, its bounds as (path, part, bound, limit), and its linear peaks and checks."""

    omega: float
    bounds: tuple[tuple[str, str, str, float], ...]
    v_peak: float  # largest speed demand of the linear steady state [m/s or rad/s]
    a_peak: float  # and acceleration
    linear: tuple[Check, ...]  # the exact checks where no limit is reached


class Simulator:
    """Every dynamic requirement of a spec, simulated at any pair of limits (V, A).

    What does not depend on the limits is prepared once: the requirement paths, and the
    harmonic points' linear steady state, whose checks hold wherever V and A are at
    least its peaks. What it has simulated is kept in memory (the kernels' memo, never on
    disk), so that a later pair under which no limit acts differently gets the earlier
    simulation's answer, the same to the last bit (kernel.sine_response, step_response).
    Safe to call from several threads at once (the kernels release the GIL). ``memo``
    False: every pair simulated afresh (the reference the tests compare the memo with).
    """

    def __init__(self, spec: Spec, result: DynamicsResult, memo: bool = True) -> None:
        self.dt = 1.0 / spec.dynamics.verification.sample_rate
        self.wn, self.xi = result.natural_frequency.value, result.damping.value
        self.steps = tuple(
            (s, path_text(("dynamics", "steps", i, "response_time")), path_text(("dynamics", "steps", i, "overshoot")))
            for i, s in enumerate(spec.dynamics.steps)
        )
        h = spec.dynamics.harmonic
        self.amplitude = h.amplitude if h else 0.0
        points = sorted(result.harmonic_points if h else (), key=lambda p: -p.omega)  # high first: fail fast
        self.points = tuple(self._point(h.bands[p.band], p.band, p.omega) for p in points)
        self._memo: dict | None = {} if memo else None  # kernel.sine_response and step_response keep runs here
        self._rows: dict = {}  # flags' row layout by requirement order

    def _point(self, band, index: int, omega: float) -> _Point:
        bounds = []
        for part in ("gain", "phase"):
            b = getattr(band, part)
            for name in ("min", "max"):
                if b is not None and getattr(b, name) is not None:
                    path = path_text(("dynamics", "harmonic", "bands", index, part, name))
                    bounds.append((path, part, name, getattr(b, name)))
        _, _, v_peak, a_peak = sat.linear_steady_state(self.amplitude, omega, self.wn, self.xi)
        gain, phase = dyn.gain(omega, self.wn, self.xi), dyn.phase(omega, self.wn, self.xi)
        linear = tuple(self._checks(bounds, gain, phase, "linear", omega))
        return _Point(omega, tuple(bounds), v_peak, a_peak, linear)

    @staticmethod
    def _checks(bounds, gain: float, phase: float, method: str, omega: float):
        simulated = method == "simulated"
        f = omega / (2 * math.pi)
        for path, part, name, limit in bounds:
            value = gain if part == "gain" else phase
            if part == "gain":
                tol = GAIN_RTOL if simulated else 1e-9
                ok = value >= limit * (1 - tol) if name == "min" else value <= limit * (1 + tol)
            else:
                tol = PHASE_ATOL if simulated else 1e-9
                ok = value >= limit - tol if name == "min" else value <= limit + tol
            yield Check(path, part, value, limit, name, ok, method, f, simulated)

    def _step_outcomes(self, model: sat.Loop, quick: bool):
        """Per step, in order: (response time [s], met, overshoot [-], met or None without a limit, saturated)."""
        dt = self.dt
        for step, _, _ in self.steps:
            limits = (step.response_time, step.overshoot) if quick else None
            time, overshoot, saturated, _ = kernel.step_response(
                model, step.from_, step.to, step_duration(step, model), dt, limits, self._memo
            )
            time_ok = time <= step.response_time + dt
            overshoot_ok = None if step.overshoot is None else overshoot <= step.overshoot + OVERSHOOT_ATOL
            yield time, time_ok, overshoot, overshoot_ok, saturated

    def _step_checks(self, model: sat.Loop, quick: bool):
        outcomes = zip(self.steps, self._step_outcomes(model, quick), strict=True)
        for (step, time_path, overshoot_path), (time, time_ok, overshoot, overshoot_ok, saturated) in outcomes:
            yield Check(
                time_path, "response_time", time, step.response_time, "max", time_ok, "simulated", saturated=saturated
            )
            if overshoot_ok is not None:
                yield Check(
                    overshoot_path,
                    "overshoot",
                    overshoot,
                    step.overshoot,
                    "max",
                    overshoot_ok,
                    "simulated",
                    saturated=saturated,
                )

    def _harmonic_checks(self, model: sat.Loop):
        for p in self.points:
            if p.v_peak <= model.v_max and p.a_peak <= model.a_max:
                yield from p.linear
                continue
            gain, phase, _ = harmonic_response(model, self.amplitude, p.omega, self.dt, self._memo)
            yield from self._checks(p.bounds, gain, phase, "simulated", p.omega)

    def checks(
        self, speed: float, acceleration: float, fail_fast: bool = False, quick: bool = False, strict: bool = False
    ) -> list[Check]:
        """Every simulated requirement with limits V [m/s or rad/s] and A [m/s^2 or rad/s^2].

        ``fail_fast``: stop at the first miss (with ``strict``, the first check not ``Check.strict``).
        ``quick``: a step simulation stops as soon as both of its requirements are known to be
        missed (then its values only show the miss, beyond every tolerance), for the
        pass-region map where only pass or miss counts.
        """
        model = sat.Loop(self.wn, self.xi, speed, acceleration)
        out = []
        for gen in (self._step_checks(model, quick), self._harmonic_checks(model)):
            for check in gen:
                out.append(check)
                if fail_fast and not (check.strict if strict else check.passed):
                    return out
        return out

    def flags(self, speed: float, acceleration: float, paths: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
        """Which requirements of ``paths`` are met at (V, A), and which are met with a limit reached.

        The pass-region map's view of ``checks(speed, acceleration, quick=True)``: met[r]
        where no check of paths[r] misses, saturated[r] where one of them reached a limit
        and it is met. The harmonic points the linear steady state answers (their peaks
        under both limits) are taken together from their prepared checks, not one by one.
        """
        rows = self._rows.get(paths)
        if rows is None:
            rows = self._rows[paths] = self._layout(paths)
        index, step_rows, v_peaks, a_peaks, linear_missed = rows
        missed, limited = [False] * len(paths), [False] * len(paths)
        model = sat.Loop(self.wn, self.xi, speed, acceleration)
        for (t, o), (_, time_ok, _, overshoot_ok, saturated) in zip(
            step_rows, self._step_outcomes(model, True), strict=True
        ):
            missed[t], limited[t] = missed[t] or not time_ok, limited[t] or saturated
            if overshoot_ok is not None:
                missed[o], limited[o] = missed[o] or not overshoot_ok, limited[o] or saturated
        linear = (v_peaks <= speed) & (a_peaks <= acceleration)
        for k in np.flatnonzero(~linear):
            p = self.points[k]
            gain, phase, _ = harmonic_response(model, self.amplitude, p.omega, self.dt, self._memo)
            for c in self._checks(p.bounds, gain, phase, "simulated", p.omega):
                r = index[c.path]
                missed[r], limited[r] = missed[r] or not c.passed, True
        met = ~(np.array(missed) | linear_missed[linear].any(axis=0))  # linear checks never reach a limit
        return met, np.array(limited) & met

    def _layout(self, paths: tuple[str, ...]):
        index = {p: r for r, p in enumerate(paths)}
        linear_missed = np.zeros((len(self.points), len(paths)), dtype=bool)
        for k, p in enumerate(self.points):
            for c in p.linear:
                linear_missed[k, index[c.path]] |= not c.passed
        step_rows = [(index[t], index.get(o)) for _, t, o in self.steps]
        v_peaks = np.array([p.v_peak for p in self.points])
        a_peaks = np.array([p.a_peak for p in self.points])
        return index, step_rows, v_peaks, a_peaks, linear_missed


def run_checks(
    spec: Spec, result: DynamicsResult, speed: float, acceleration: float, fail_fast: bool = False, quick: bool = False
) -> list[Check]:
    """Every simulated requirement with limits V and A (see Simulator.checks)."""
    return Simulator(spec, result).checks(speed, acceleration, fail_fast, quick)
