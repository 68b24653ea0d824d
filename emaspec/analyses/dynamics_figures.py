"""Data for the dynamic figures, apart from any rendering (the document issue plots them).

- the operating area in the frequency plane (paper fig 8): the demanded amplitude against
  the current- and voltage-limited amplitudes, linear (eq 2, 3) and saturated (eq 4);
- the Bode diagram of the derived model with the table's bounds (fig 9);
- the saturated model's step responses against each step's limits.

Arrays are numpy, SI (frequencies in Hz for plotting, phases in rad).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from emaspec.analyses.dynamics import DynamicsResult
from emaspec.physics import dynamics as dyn
from emaspec.physics import saturated as sat
from emaspec.spec.model import Spec

MAX_POINTS = 2000  # any series handed to a document is decimated to this
TRACE_SAMPLES = 200_000  # steps of a step trace at most (the shipped specs use a few thousand)


@dataclass(frozen=True)
class OperatingArea:
    """Amplitudes [m or rad] over frequency [Hz] (fig 8). ``source`` says where the limits come from."""

    frequency: np.ndarray
    demand: np.ndarray
    current_linear: np.ndarray
    current_saturated: np.ndarray
    voltage_linear: np.ndarray
    voltage_saturated: np.ndarray
    source: str  # "motor" (eq 2-4 with the motor reflected) or "drivers" (A/w^2, V/w)


@dataclass(frozen=True)
class BandBounds:
    """One band of the table: [Hz], gain bounds [-], phase bounds [rad]; None where unbounded."""

    f_from: float
    f_to: float
    gain_min: float | None
    gain_max: float | None
    phase_min: float | None
    phase_max: float | None


@dataclass(frozen=True)
class Bode:
    """The model's gain [-] and phase [rad] over frequency [Hz], with the table's bounds (fig 9)."""

    frequency: np.ndarray
    gain: np.ndarray
    phase: np.ndarray
    bands: tuple[BandBounds, ...]


@dataclass(frozen=True)
class StepTrace:
    """A simulated step [s, m or rad] with its limits: the 5 % band and the allowed overshoot."""

    index: int
    time: np.ndarray
    position: np.ndarray
    x_from: float
    x_to: float
    response_time: float  # the requirement [s]
    overshoot: float | None  # the requirement [-]


def _frequencies(spec: Spec, n: int) -> np.ndarray:
    bands = spec.dynamics.harmonic.bands
    top = max(b.to for b in bands)
    low = min((b.from_ for b in bands if b.from_ > 0), default=spec.dynamics.verification.lowest_frequency)
    low = min(low, spec.dynamics.verification.lowest_frequency)
    return np.logspace(math.log10(low), math.log10(top * 3.0), n)


def operating_area(spec: Spec, result: DynamicsResult, n: int = 200) -> OperatingArea | None:
    """The frequency-plane operating area of fig 8, or None without a harmonic table."""
    if spec.dynamics.harmonic is None:
        return None
    f = _frequencies(spec, n)
    w = 2 * np.pi * f
    motor = result.motor
    if motor and motor.accel_limit and motor.speed_limit:
        a, v, source = motor.accel_limit, motor.speed_limit, "motor"
    else:
        a = result.max_acceleration.value if result.max_acceleration else math.inf
        v = result.max_speed.value if result.max_speed else math.inf
        source = "drivers"
    k = dyn.NONLINEAR_FACTOR
    return OperatingArea(
        frequency=f,
        demand=np.full_like(f, spec.dynamics.harmonic.amplitude),
        current_linear=a / w**2,  # eq 2
        current_saturated=k * a / w**2,  # eq 4
        voltage_linear=v / w,  # eq 3
        voltage_saturated=k * v / w,  # eq 4
        source=source,
    )


def bode(spec: Spec, result: DynamicsResult, n: int = 400) -> Bode | None:
    """The derived model's Bode diagram and the table's bounds (fig 9), or None."""
    if spec.dynamics.harmonic is None or result.natural_frequency is None or result.damping is None:
        return None
    f = _frequencies(spec, n)
    wn, xi = result.natural_frequency.value, result.damping.value
    gain = np.array([dyn.gain(2 * math.pi * x, wn, xi) for x in f])
    phase = np.array([dyn.phase(2 * math.pi * x, wn, xi) for x in f])
    bands = tuple(
        BandBounds(
            b.from_,
            b.to,
            b.gain.min if b.gain else None,
            b.gain.max if b.gain else None,
            b.phase.min if b.phase else None,
            b.phase.max if b.phase else None,
        )
        for b in spec.dynamics.harmonic.bands
    )
    return Bode(f, gain, phase, bands)


def step_traces(spec: Spec, result: DynamicsResult, limits: tuple[float, float] | None = None) -> list[StepTrace]:
    """Every step simulated with the saturated model, decimated; ``limits`` (V, A), else the paper's bounds."""
    if result.natural_frequency is None or result.damping is None or not spec.dynamics.steps:
        return []
    dt = 1.0 / spec.dynamics.verification.sample_rate
    if limits is not None:
        v, a = limits
    else:
        v = result.max_speed.value if result.max_speed else math.inf
        a = result.max_acceleration.value if result.max_acceleration else math.inf
    loop = sat.Loop(result.natural_frequency.value, result.damping.value, v, a)
    traces = []
    for i, step in enumerate(spec.dynamics.steps):
        duration = 2.0 * step.response_time
        # a figure of MAX_POINTS points needs no more than TRACE_SAMPLES steps (wn*dt stays far
        # below RK4's 0.2 there); a finer verification rate would only cost memory and time
        step_dt = max(dt, duration / TRACE_SAMPLES)
        xs = np.array(sat.simulate_step(loop, step.from_, step.to, duration, step_dt))
        stride = max(1, math.ceil(len(xs) / MAX_POINTS))
        t = np.arange(len(xs)) * step_dt
        traces.append(StepTrace(i, t[::stride], xs[::stride], step.from_, step.to, step.response_time, step.overshoot))
    return traces


@dataclass(frozen=True)
class PassRegionMap:
    """The saturated model's pass region over (V, A) [m/s or rad/s, m/s^2 or rad/s^2], log-spaced.

    ``together[j, i]``: every requirement met at (speeds[i], accelerations[j]);
    ``boundaries``: (requirement, its pass mask) for each requirement that alone bounds the
    region somewhere (met everywhere else around it). ``paper``: the paper's bounds
    (V_p, A_p, eq 8-11); ``chosen``: the least pair (None where there is none); ``stated``:
    the spec's own limits where it states both.
    """

    speeds: np.ndarray
    accelerations: np.ndarray
    together: np.ndarray
    boundaries: tuple[tuple[str, np.ndarray], ...]
    paper: tuple[float, float]
    chosen: tuple[float, float] | None
    stated: tuple[float, float] | None
    note: str  # where no pair passes: the step that only the linear loop meets


def pass_region_map(verification, stated: tuple[float, float] | None = None, note: str = "") -> PassRegionMap | None:
    """The figure data of the pass region (emaspec.analyses.pass_region), or None without one."""
    region = verification.region if verification is not None else None
    if region is None:
        return None
    together = region.together
    boundaries = []
    for r, path in enumerate(region.requirements):
        others = np.delete(region.passes, r, axis=0).all(axis=0)
        if (others & ~region.passes[r]).any():  # the only requirement missed somewhere
            boundaries.append((path, region.passes[r].copy()))
    pair = verification.limits
    return PassRegionMap(
        region.speeds,
        region.accelerations,
        together,
        tuple(boundaries),
        (region.paper_speed, region.paper_acceleration),
        None if pair is None else (pair.speed, pair.acceleration),
        stated,
        note,
    )
