"""Spec -> dynamic drivers (paper 4.1.2): natural frequency, damping, max speed and acceleration.

Procedure, as the paper's thrust-vector-control example:

- every harmonic bound and step requirement is a constraint on (xi, wn)
  (emaspec.analyses.constraints); xi is the spec's damping, else 0.7 (the paper's
  minimum-response-time choice) if feasible, else the feasible xi nearest to it;
- natural_frequency is the least wn that meets every constraint at that xi: the most
  severe lower bound, named by ``governed_by``;
- the steps alone give A = max 4 x0/tm^2 (eq 10) and V = max of eq 11 with that A; the
  harmonic table gives V = x0 w and A = x0 w^2 at its highest frequency (eq 8, 9); each
  driver is the larger of the two;
- with motor data, the margins of every harmonic point against eq 2-4; without, the
  least K_m I_max / J and U_max / K_m the table needs.

Values are SI; positions are m or rad as the dynamics frame says (``position_unit``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from emaspec.analyses.constraints import (
    Constraint,
    GainMax,
    GainMin,
    Intervals,
    Overshoot,
    PhaseMax,
    PhaseMin,
    ResponseTime,
    feasible_set,
    minimal_conflict,
    path_text,
)
from emaspec.physics import dynamics as dyn
from emaspec.spec.model import Spec

DEFAULT_DAMPING = 0.7  # paper 4.1.1: "Taking xi = 0.7 (for minimum response time)"
DAMPING_GRID = tuple(round(0.02 + 0.005 * i, 3) for i in range(597))  # 0.02 ... 3.0


@dataclass(frozen=True)
class Candidate:
    """One requirement's value for a driver. ``source`` is a requirement path or ``assumption``."""

    source: str
    value: float


@dataclass(frozen=True)
class Driver:
    """A figure the actuator must reach, the requirement that governs it, and every candidate."""

    name: str
    value: float
    unit: str
    governed_by: str
    candidates: tuple[Candidate, ...] = ()
    equation: str = ""
    at_deflection: float | None = None  # [rad] where over the hinge range it peaks (actuator drivers)


@dataclass(frozen=True)
class HarmonicPoint:
    """A frequency of the harmonic table where the model is checked [rad/s], with its band index."""

    band: int
    omega: float


@dataclass(frozen=True)
class MotorMargin:
    """Margin of one harmonic point against the motor limits (paper eq 2-4): limit/demand - 1 [-].

    Negative: the demanded amplitude is above the limit. ``linear`` margins use eq 2 and 3,
    ``nonlinear`` the 4/pi bounds of eq 4.
    """

    band: int
    omega: float
    current_linear: float
    current_nonlinear: float
    voltage_linear: float
    voltage_nonlinear: float


@dataclass(frozen=True)
class MotorCheck:
    """The motor's limits reflected to the dynamics frame, and the margins of the harmonic table."""

    accel_limit: float | None  # K_m I_max / J at the output [m/s^2 or rad/s^2]
    speed_limit: float | None  # U_max / K_m at the output [m/s or rad/s]
    output_per_motor_radian: float | None  # [m/rad or rad/rad]
    required_accel_constant: float | None  # least K_m I_max / J the table needs [rad/s^2], motor side
    required_speed_constant: float | None  # least U_max / K_m the table needs [rad/s], motor side
    margins: tuple[MotorMargin, ...] = ()
    note: str = ""


@dataclass(frozen=True)
class DampingBreak:
    """The spec's damping breaks a requirement that bounds xi alone (an overshoot limit)."""

    constraint: Constraint
    value: float  # what the damping gives (overshoot) [-]
    limit: float  # the requirement's limit [-]
    needed: float  # the least damping that meets it [-]


@dataclass(frozen=True)
class DynamicsResult:
    """What the dynamic requirements imply. Drivers are None where no requirement bears on them."""

    position_unit: str  # "m" or "rad": the dynamics frame
    constraints: tuple[Constraint, ...]
    damping: Driver | None
    natural_frequency: Driver | None
    max_speed: Driver | None
    max_acceleration: Driver | None
    feasible: bool
    conflict: tuple[Constraint, ...] = ()  # every requirement of a conflict, when infeasible
    damping_breaks: tuple[DampingBreak, ...] = ()
    damping_given: bool = False
    region: Intervals = ()
    harmonic_points: tuple[HarmonicPoint, ...] = ()
    motor: MotorCheck | None = None
    notes: tuple[str, ...] = field(default=())

    def drivers(self) -> list[Driver]:
        return [d for d in (self.natural_frequency, self.damping, self.max_speed, self.max_acceleration) if d]


def position_unit(spec: Spec) -> str:
    """The unit of positions in the dynamics frame: rad at the hinge or for a rotary actuator, else m."""
    rotary = spec.dynamics.at == "hinge" or spec.actuator.motion == "rotary"
    return "rad" if rotary else "m"


def build_constraints(spec: Spec) -> list[Constraint]:
    """Every dynamic requirement of the spec as a constraint on (xi, wn)."""
    out: list[Constraint] = []
    dynamics = spec.dynamics
    if dynamics.harmonic:
        for i, band in enumerate(dynamics.harmonic.bands):
            base = ("dynamics", "harmonic", "bands", i)
            w1, w2 = 2 * math.pi * band.from_, 2 * math.pi * band.to
            span = f"over {band.from_:g}-{band.to:g} Hz"
            if band.gain and band.gain.min is not None:
                g = band.gain.min
                out.append(GainMin((*base, "gain", "min"), f"gain >= {_db(g)} {span}", w1, w2, g))
            if band.gain and band.gain.max is not None:
                g = band.gain.max
                out.append(GainMax((*base, "gain", "max"), f"gain <= {_db(g)} {span}", w1, w2, g))
            if band.phase and band.phase.min is not None:
                phi = band.phase.min
                out.append(PhaseMin((*base, "phase", "min"), f"phase >= {math.degrees(phi):g} deg {span}", w2, phi))
            if band.phase and band.phase.max is not None:
                phi = band.phase.max
                out.append(PhaseMax((*base, "phase", "max"), f"phase <= {math.degrees(phi):g} deg {span}", w1, phi))
    for i, step in enumerate(dynamics.steps):
        base = ("dynamics", "steps", i)
        out.append(
            ResponseTime((*base, "response_time"), f"response time <= {step.response_time:g} s", step.response_time)
        )
        if step.overshoot is not None:
            out.append(Overshoot((*base, "overshoot"), f"overshoot <= {100 * step.overshoot:g} %", step.overshoot))
    return out


def _db(g: float) -> str:
    return f"{20 * math.log10(g):.3g} dB"


def _infeasible_at(xi: float, memo: dict | None = None):
    memo = {} if memo is None else memo
    return lambda subset: not feasible_set(subset, xi, memo)


def _infeasible_anywhere(memo: dict):
    def infeasible(subset: list[Constraint]) -> bool:
        decisive = _decisive_first(subset)
        return not any(feasible_set(decisive, xi, memo) for xi in DAMPING_GRID)

    return infeasible


def _decisive_first(constraints: list[Constraint]) -> list[Constraint]:
    """The damping-only bounds (overshoot) first: at most grid points they settle feasibility at once."""
    return sorted(constraints, key=lambda c: c.damping_bound() is None)


def _lower_bound(region: Intervals) -> float:
    return region[0][0] if region else math.nan


def choose_damping(constraints: list[Constraint]) -> tuple[float, str, tuple[Constraint, ...]]:
    """xi [-] when the spec gives none: 0.7 if feasible, else the feasible xi nearest to 0.7.

    Returns (xi, governed_by, conflict); conflict is non-empty when no xi on the grid
    0.02-3.0 is feasible. The boundary next to the nearest feasible grid point is refined
    by bisection (to 1e-6), and governed_by names the requirement that makes the xi just
    beyond it infeasible.
    """
    if feasible_set(constraints, DEFAULT_DAMPING):
        return DEFAULT_DAMPING, "assumption", ()
    memo: dict = {}
    # the grid nearest to 0.7 first: the scan stops at the first feasible xi (the nearest);
    # the damping-only bounds (overshoot) first: they settle most grid points at once
    by_distance = sorted(DAMPING_GRID, key=lambda xi: (abs(xi - DEFAULT_DAMPING), xi))
    decisive = _decisive_first(constraints)
    nearest = next((xi for xi in by_distance if feasible_set(decisive, xi, memo)), None)
    if nearest is None:
        return math.nan, "", tuple(minimal_conflict(constraints, _infeasible_anywhere(memo)))
    good, bad = nearest, nearest + (0.005 if nearest < DEFAULT_DAMPING else -0.005)
    for _ in range(13):
        mid = 0.5 * (good + bad)
        if feasible_set(constraints, mid):
            good = mid
        else:
            bad = mid
    blocking = minimal_conflict(constraints, _infeasible_at(bad, memo))
    alone = [c for c in blocking if c.damping_bound() is not None]
    if alone and feasible_set(constraints, alone[0].damping_bound()):
        good = alone[0].damping_bound()  # exact where one overshoot limit decides
    return good, (alone or blocking)[0].path, ()


def analyse_dynamics(spec: Spec) -> DynamicsResult | None:
    """The dynamic drivers of a validated spec, or None when it states no dynamics."""
    dynamics = spec.dynamics
    if dynamics is None or (dynamics.harmonic is None and not dynamics.steps):
        return None
    unit = position_unit(spec)
    constraints = build_constraints(spec)
    breaks: list[DampingBreak] = []
    conflict: tuple[Constraint, ...] = ()
    if dynamics.damping is not None:
        xi = dynamics.damping
        governed = "dynamics.damping"
        for c in constraints:
            if isinstance(c, Overshoot) and dyn.overshoot(xi) > c.limit:
                breaks.append(DampingBreak(c, dyn.overshoot(xi), c.limit, c.damping_bound()))
        others = [c for c in constraints if not any(b.constraint is c for b in breaks)]
        if not feasible_set(others, xi):
            conflict = tuple(minimal_conflict(others, _infeasible_at(xi)))
    else:
        xi, governed, conflict = choose_damping(constraints)
    region = feasible_set(constraints, xi) if not math.isnan(xi) else ()
    damping = _damping_driver(xi, governed, constraints) if not math.isnan(xi) else None
    natural = _natural_frequency(constraints, xi, region) if region else None
    speed, accel = _speed_and_acceleration(spec, unit)
    points = harmonic_points(spec)
    return DynamicsResult(
        position_unit=unit,
        constraints=tuple(constraints),
        damping=damping,
        natural_frequency=natural,
        max_speed=speed,
        max_acceleration=accel,
        feasible=bool(region) and not breaks,
        conflict=conflict,
        damping_breaks=tuple(breaks),
        damping_given=dynamics.damping is not None,
        region=region,
        harmonic_points=points,
        motor=motor_check(spec, unit, points),
    )


def _damping_driver(xi: float, governed: str, constraints: list[Constraint]) -> Driver:
    candidates = [Candidate(c.path, c.damping_bound()) for c in constraints if c.damping_bound() is not None]
    if governed == "dynamics.damping":
        candidates.insert(0, Candidate("dynamics.damping", xi))
    else:
        candidates.insert(0, Candidate("assumption", DEFAULT_DAMPING))
    return Driver("damping", xi, "1", governed, tuple(candidates), "paper 4.1.1 (xi = 0.7); overshoot bound")


def _natural_frequency(constraints: list[Constraint], xi: float, region: Intervals) -> Driver:
    wn = _lower_bound(region)
    candidates = []
    governing = ""
    for c in constraints:
        allowed = c.allowed(xi)
        if allowed and allowed[0][0] > 0.0:
            candidates.append(Candidate(c.path, allowed[0][0]))
        if not governing and any(abs(lo - wn) <= 1e-12 * max(wn, 1.0) for lo, _ in allowed):
            governing = c.path
    if wn <= 0.0:
        return Driver("natural_frequency", 0.0, "rad/s", "assumption", tuple(candidates), "no lower bound on wn")
    return Driver("natural_frequency", wn, "rad/s", governing, tuple(candidates), "paper fig 9, eq 5 (exact)")


def _speed_and_acceleration(spec: Spec, unit: str) -> tuple[Driver | None, Driver | None]:
    dynamics = spec.dynamics
    speed_c: list[Candidate] = []
    accel_c: list[Candidate] = []
    steps = dynamics.steps
    if steps:
        accels = [dyn.step_acceleration_bound(s.to - s.from_, s.response_time) for s in steps]
        a_steps = max(accels)
        for i, (s, a) in enumerate(zip(steps, accels, strict=True)):
            accel_c.append(Candidate(f"dynamics.steps[{i}]", a))
            speed_c.append(
                Candidate(f"dynamics.steps[{i}]", dyn.step_speed_bound(s.to - s.from_, s.response_time, a_steps))
            )
    if dynamics.harmonic:
        top = max(range(len(dynamics.harmonic.bands)), key=lambda i: dynamics.harmonic.bands[i].to)
        omega = 2 * math.pi * dynamics.harmonic.bands[top].to
        x0 = dynamics.harmonic.amplitude
        source = f"dynamics.harmonic.bands[{top}].to"
        speed_c.append(Candidate(source, dyn.harmonic_speed(x0, omega)))
        accel_c.append(Candidate(source, dyn.harmonic_acceleration(x0, omega)))
    speed = _largest("max_speed", speed_c, f"{unit}/s", "paper eq 8, 10, 11")
    accel = _largest("max_acceleration", accel_c, f"{unit}/s^2", "paper eq 9, 10")
    return speed, accel


def _largest(name: str, candidates: list[Candidate], unit: str, equation: str) -> Driver | None:
    if not candidates:
        return None
    best = max(candidates, key=lambda c: c.value)  # the first of equals: steps before harmonic
    return Driver(name, best.value, unit, best.source, tuple(candidates), equation)


def harmonic_points(spec: Spec) -> tuple[HarmonicPoint, ...]:
    """The band edges and a log-spaced grid inside each band [rad/s] (0 Hz starts at lowest_frequency)."""
    harmonic = spec.dynamics.harmonic
    if harmonic is None:
        return ()
    settings = spec.dynamics.verification
    n = settings.points_per_band
    points = []
    for i, band in enumerate(harmonic.bands):
        f1 = band.from_ if band.from_ > 0 else min(settings.lowest_frequency, band.to)
        f2 = band.to
        for k in range(n):
            f = f1 * (f2 / f1) ** (k / (n - 1)) if f2 > f1 else f1
            points.append(HarmonicPoint(i, 2 * math.pi * f))
    return tuple(points)


def motor_check(spec: Spec, unit: str, points: tuple[HarmonicPoint, ...]) -> MotorCheck | None:
    """Harmonic table against the motor's current and voltage limits (paper eq 2-4)."""
    harmonic = spec.dynamics.harmonic
    if harmonic is None or not points:
        return None
    x0 = harmonic.amplitude
    ratio, note = _output_per_motor_radian(spec)
    need_accel = max(dyn.harmonic_acceleration(x0, p.omega) for p in points)
    need_speed = max(dyn.harmonic_speed(x0, p.omega) for p in points)
    req_a = need_accel / ratio if ratio else None
    req_v = need_speed / ratio if ratio else None
    motor = spec.motor
    accel_limit = speed_limit = None
    if motor and ratio:
        if motor.torque_constant and motor.max_current and motor.rotor_inertia:
            accel_limit = motor.torque_constant * motor.max_current / motor.rotor_inertia * ratio
        if motor.max_voltage and motor.torque_constant:
            speed_limit = motor.max_voltage / motor.torque_constant * ratio
    margins = []
    for p in points:
        ca = dyn.current_limited_amplitude(p.omega, accel_limit) if accel_limit else math.inf
        cn = dyn.current_limited_amplitude(p.omega, accel_limit, True) if accel_limit else math.inf
        va = dyn.voltage_limited_amplitude(p.omega, speed_limit) if speed_limit else math.inf
        vn = dyn.voltage_limited_amplitude(p.omega, speed_limit, True) if speed_limit else math.inf
        margins.append(MotorMargin(p.band, p.omega, ca / x0 - 1, cn / x0 - 1, va / x0 - 1, vn / x0 - 1))
    if motor is None:
        note = "; ".join(x for x in (note, "no motor data: the least motor constants the table needs are given") if x)
    return MotorCheck(accel_limit, speed_limit, ratio, req_a, req_v, tuple(margins) if motor else (), note)


def _output_per_motor_radian(spec: Spec) -> tuple[float | None, str]:
    """Output motion per motor radian [m/rad or rad/rad]: lead/(2 pi N) for a screw, 1/N for a rotary."""
    if spec.dynamics.at == "hinge":
        return None, "dynamics at the hinge: reflecting the motor needs the kinematics"
    t = spec.transmission
    n = t.reducer_ratio if t and t.reducer_ratio else 1.0
    if spec.actuator.motion == "rotary":
        return (
            1.0 / n,
            "" if t and t.reducer_ratio else "no transmission.reducer_ratio: the motor drives the output directly",
        )
    if t and t.screw_pitch:
        return t.screw_pitch / (2 * math.pi) / n, ""
    return None, "linear actuator without transmission.screw_pitch: the motor cannot be reflected"


__all__ = ["Candidate", "Driver", "DynamicsResult", "analyse_dynamics", "path_text"]
