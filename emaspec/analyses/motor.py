"""Spec -> the stated motor at the actuator output (paper section 2, eq 2-3, eq 10-11, eq 19).

The motor's transient capabilities, reflected through the reducer ratio N, the screw lead
and the efficiency eta (emaspec.physics.motor: k = lead / (2 pi N), or 1/N rotary):

- torque T: ``motor.peak_torque``, and K_m I_max where the drive's current limit is given
  (the smaller of the two: the drive may limit the motor below its own peak);
- speed w: ``motor.max_speed``, and U_max / K_m (eq 3, winding R and L neglected);
- at the output: the load it drives F = T eta / k, the load it holds at stall
  F = T / (k eta) (a held load back-drives the screw: the losses help), the speed w k, and
  the acceleration of its rotor alone T k / J (eq 2, load torque neglected).

Against them: the stated ``limits.actuator`` max_load, stall_load, max_speed and
max_acceleration (each on its own: the combined working point is eq 19's, checked by the
spec's reducer ratio inside the Van de Straete feasible range), and each step of the
dynamics at the actuator: it needs A = 4 x0 / tm^2 (eq 10) and, with the motor's
acceleration, V = A (tm - sqrt(tm^2 - 4 x0 / A)) / 2 (eq 11).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from emaspec.physics import dynamics as dyn
from emaspec.physics import motor as phys
from emaspec.spec.model import Spec


@dataclass(frozen=True)
class Capability:
    """A motor figure [SI], the text of its source, and the spec path to locate it."""

    value: float
    source: str
    path: tuple


@dataclass(frozen=True)
class LimitCheck:
    """A stated actuator limit against what the motor gives at the output (``margin`` = available/needed - 1)."""

    key: str  # max_load, stall_load, max_speed, max_acceleration
    needed: float
    available: float
    unit: str
    margin: float
    capability: Capability
    equation: str

    @property
    def passed(self) -> bool:
        return self.available >= self.needed * (1 - 1e-9)


@dataclass(frozen=True)
class StepCheck:
    """A step against the motor, at the actuator: eq 10 on acceleration, then eq 11 on speed.

    A step stated at the hinge is the actuator's step from lambda(from) to lambda(to) [m or
    rad] (the mechanism's output at each end) in the same response time: the motor moves the
    actuator, and the least motion that gets it there in tm is eq 10-11's bang-bang motion
    in the actuator's own coordinate, whatever the ratio does on the way.
    """

    index: int
    #: x0 at the actuator [m or rad]; "hinge" when mapped through the kinematics
    stroke: float
    stated_at: str
    acceleration_needed: float  # eq 10 [m/s^2 or rad/s^2]
    acceleration_available: float  # inf without a rotor inertia
    speed_needed: float | None  # eq 11 with the motor's acceleration; None when eq 10 already fails
    speed_available: float | None

    @property
    def passed(self) -> bool:
        if self.acceleration_available < self.acceleration_needed * (1 - 1e-9):
            return False
        return self.speed_available is None or self.speed_available >= self.speed_needed * (1 - 1e-9)


@dataclass(frozen=True)
class RatioCheck:
    """The spec's reducer ratio against the Van de Straete feasible range of its motor (eq 19)."""

    ratio: float
    feasible: tuple[float, float] | None  # None: no ratio meets the working point


@dataclass(frozen=True)
class MotorResult:
    """The stated motor at the output; None fields where the spec lacks the data."""

    unit: str  # of the output: m or rad
    k: float  # output per motor radian [m/rad or rad/rad]
    efficiency: float
    efficiency_given: bool
    torque: Capability | None
    speed: Capability | None
    inertia: float | None  # [kg*m^2]
    driven_load: float | None  # T eta / k [N or N*m]
    held_load: float | None  # T / (k eta)
    output_speed: float | None  # w k
    output_acceleration: float | None  # T k / J
    limits: tuple[LimitCheck, ...]
    steps: tuple[StepCheck, ...]
    ratio: RatioCheck | None


def output_ratio(spec: Spec) -> float | None:
    """k [m/rad or rad/rad]: the output's motion per motor radian, or None (a linear actuator without a lead)."""
    t = spec.transmission
    n = t.reducer_ratio if t and t.reducer_ratio else 1.0
    rotary = spec.actuator.motion == "rotary"
    lead = t.screw_pitch if t else None
    if not rotary and lead is None:
        return None
    return phys.output_per_motor_radian(lead, n, rotary)


def efficiency(spec: Spec) -> tuple[float, bool]:
    """(eta, given): the spec's transmission efficiency, else 1 (no losses: the least torque, said so)."""
    t = spec.transmission
    if t and t.efficiency is not None:
        return t.efficiency, True
    return 1.0, False


def _torque(spec: Spec) -> Capability | None:
    m = spec.motor
    found = []
    if m.peak_torque is not None:
        found.append(Capability(m.peak_torque, "motor.peak_torque", ("motor", "peak_torque")))
    if m.torque_constant is not None and m.max_current is not None:
        found.append(
            Capability(
                m.torque_constant * m.max_current, "motor.torque_constant x motor.max_current", ("motor", "max_current")
            )
        )
    return min(found, key=lambda c: c.value) if found else None


def _speed(spec: Spec) -> Capability | None:
    m = spec.motor
    found = []
    if m.max_speed is not None:
        found.append(Capability(m.max_speed, "motor.max_speed", ("motor", "max_speed")))
    if m.max_voltage is not None and m.torque_constant is not None:
        found.append(
            Capability(
                m.max_voltage / m.torque_constant,
                "motor.max_voltage / motor.torque_constant (eq 3)",
                ("motor", "max_voltage"),
            )
        )
    return min(found, key=lambda c: c.value) if found else None


def analyse_motor(spec: Spec, architecture=None) -> MotorResult | None:
    """The motor at the output against the stated limits and steps; None without a motor or a way to reflect it.

    ``architecture`` (emaspec.analyses.architecture.ArchitectureResult) gives the Van de
    Straete feasible ratios of the motor over the actuator's working point.
    """
    if spec.motor is None:
        return None
    k = output_ratio(spec)
    if k is None:
        return None
    eta, given = efficiency(spec)
    unit = "rad" if spec.actuator.motion == "rotary" else "m"
    load_unit = "N*m" if unit == "rad" else "N"
    torque, speed = _torque(spec), _speed(spec)
    inertia = spec.motor.rotor_inertia
    driven = phys.driven_load(torque.value, k, eta) if torque else None
    held = phys.driven_load(torque.value, k, 1.0 / eta) if torque else None
    v_out = phys.output_speed(speed.value, k) if speed else None
    a_out = phys.output_acceleration(torque.value, inertia, k) if torque and inertia else None
    checks = []
    stated = spec.limits.actuator if spec.limits else None
    rows = (
        ("max_load", driven, torque, load_unit, "F = T eta / k"),
        ("stall_load", held, torque, load_unit, "F = T / (k eta) (held: the load back-drives)"),
        ("max_speed", v_out, speed, f"{unit}/s", "V = w k"),
        ("max_acceleration", a_out, torque, f"{unit}/s^2", "a = T k / J (eq 2, rotor alone)"),
    )
    for key, available, capability, u, equation in rows:
        needed = getattr(stated, key) if stated else None
        if needed is None or available is None:
            continue
        checks.append(LimitCheck(key, needed, available, u, available / needed - 1.0, capability, equation))
    return MotorResult(
        unit=unit,
        k=k,
        efficiency=eta,
        efficiency_given=given,
        torque=torque,
        speed=speed,
        inertia=inertia,
        driven_load=driven,
        held_load=held,
        output_speed=v_out,
        output_acceleration=a_out,
        limits=tuple(checks),
        steps=_steps(spec, a_out, v_out, unit),
        ratio=_ratio(spec, architecture),
    )


def _steps(spec: Spec, a_out: float | None, v_out: float | None, unit: str) -> tuple[StepCheck, ...]:
    """Each step at the actuator: as stated there, or from the hinge through the kinematics
    (none for a step at the hinge without kinematics, or whose output is not the motor's unit)."""
    dynamics = spec.dynamics
    if dynamics is None or (a_out is None and v_out is None):
        return ()
    strokes = [s.to - s.from_ for s in dynamics.steps]
    if dynamics.at == "hinge":
        from emaspec.analyses.kinematics import linkage

        link = linkage(spec)
        if link is None or link.unit != unit:
            return ()
        strokes = [float(link.output(s.to) - link.output(s.from_)) for s in dynamics.steps]
    out = []
    a_avail = a_out if a_out is not None else math.inf
    for i, (s, x0) in enumerate(zip(dynamics.steps, strokes, strict=True)):
        tm = s.response_time
        if x0 == 0.0:
            continue  # a zero step is EMA-SPEC-016's
        a_need = dyn.step_acceleration_bound(x0, tm)
        v_need = None
        if a_avail >= a_need * (1 - 1e-9) and v_out is not None:
            # eq 11 with the motor's acceleration; an unbounded one leaves x0 / tm (its limit)
            v_need = abs(x0) / tm if math.isinf(a_avail) else dyn.step_speed_bound(x0, tm, max(a_avail, a_need))
        out.append(StepCheck(i, x0, dynamics.at, a_need, a_avail, v_need, v_out if v_need is not None else None))
    return tuple(out)


def _ratio(spec: Spec, architecture) -> RatioCheck | None:
    t = spec.transmission
    vds = architecture.van_de_straete if architecture is not None else None
    if t is None or t.reducer_ratio is None or vds is None:
        return None
    return RatioCheck(t.reducer_ratio, vds.ratio_range)


# ---- continuous duty: the mission's filtered RMS load and its equivalent stall step (paper 4.5, 4.6) ----


@dataclass(frozen=True)
class WindingLimit:
    """The winding temperature limit [K] and where it comes from (an IEC 60085 class less its hot-spot allowance)."""

    value: float
    source: str
    path: tuple


@dataclass(frozen=True)
class MotorDuty:
    """The stated motor under the mission's continuous duty; None fields where the spec lacks the data.

    rms_load [N or N*m]: the filtered RMS load (the square root of the largest filtered F^2,
    paper 4.5: P_n = F_rms V_max) of the spec's thermal model, else of the paper's envelope;
    rms_torque [N*m] = F_rms k / eta, against ``motor.nominal_torque``. The stall step
    (load [N or N*m], duration [s]) is the reduced document's; its copper losses [W] at the
    motor, P_J = R_ll (F_eq k / (eta K_m))^2, and the winding temperature [K] it reaches from
    cold through the spec's thermal model: T_amb + R_th P_J s(D), s the model's unit-step
    response (the filter has unit DC gain on F^2, so R_th P_J s(D) is the temperature rise).
    """

    rms_load: float
    rms_load_source: str  # "spec model" or "envelope"
    rms_torque: float
    nominal_torque: float | None
    torque_margin: float | None  # nominal / rms_torque - 1
    step_load: float | None
    step_duration: float | None
    step_losses: float | None  # [W] at the step load
    thermal_resistance: float | None  # R_th [K/W]
    ambient_temperature: float | None  # [K]
    peak_temperature: float | None  # [K]
    steady_temperature: float | None  # [K] the step held for ever: T_amb + R_th P_J
    temperature_limit: WindingLimit | None
    temperature_margin: float | None  # limit - peak [K]


def winding_limit(spec: Spec) -> WindingLimit | None:
    """The winding temperature limit: ``motor.max_winding_temperature``, or the insulation class's (IEC 60034-1)."""
    m = spec.motor
    if m is None:
        return None
    if m.max_winding_temperature is not None:
        return WindingLimit(
            m.max_winding_temperature, "motor.max_winding_temperature", ("motor", "max_winding_temperature")
        )
    if m.insulation_class is not None:
        klass, allowance, limit = phys.insulation_limit(m.insulation_class)
        return WindingLimit(
            limit,
            f"insulation class {m.insulation_class}: {klass - phys.ZERO_CELSIUS:g} degC less its {allowance:g} K "
            "hot-spot allowance",
            ("motor", "insulation_class"),
        )
    return None


def thermal_resistance(spec: Spec) -> float | None:
    """R_th winding to ambient [K/W]: ``thermal.resistance``, or R1 + R2 of the two-body circuit."""
    th = spec.thermal
    if th is None:
        return None
    if th.resistance is not None:
        return th.resistance
    if th.R1 is not None and th.R2 is not None:
        return th.R1 + th.R2
    return None


def motor_duty(
    spec: Spec, rms_load: float, rms_source: str, step_load: float | None, step_duration: float | None, model=None
) -> MotorDuty | None:
    """The motor's continuous duty from the reduced mission's figures; None without a motor to reflect.

    ``model`` is the spec's thermal model (emaspec.physics.thermal.ThermalModel), needed
    for the winding temperature.
    """
    from emaspec.physics import thermal

    k = output_ratio(spec) if spec.motor is not None else None
    if k is None:
        return None
    m = spec.motor
    eta, _ = efficiency(spec)
    rms_torque = phys.motor_torque(rms_load, k, eta)
    nominal = m.nominal_torque
    losses = peak = steady = margin = None
    r_th = thermal_resistance(spec)
    ambient = spec.thermal.ambient_temperature if spec.thermal else None
    limit = winding_limit(spec)
    if step_load is not None and m.torque_constant is not None and m.winding_resistance is not None:
        losses = phys.copper_losses(phys.motor_torque(step_load, k, eta), m.torque_constant, m.winding_resistance)
        if r_th is not None and ambient is not None and model is not None and step_duration:
            rise = float(thermal.step_response(model, [step_duration])[0])
            steady = phys.winding_temperature(ambient, r_th, losses)
            peak = phys.winding_temperature(ambient, r_th, losses * rise)
            margin = limit.value - peak if limit is not None else None
    return MotorDuty(
        rms_load=rms_load,
        rms_load_source=rms_source,
        rms_torque=rms_torque,
        nominal_torque=nominal,
        torque_margin=nominal / rms_torque - 1.0 if nominal is not None and rms_torque > 0 else None,
        step_load=step_load,
        step_duration=step_duration,
        step_losses=losses,
        thermal_resistance=r_th,
        ambient_temperature=ambient,
        peak_temperature=peak,
        steady_temperature=steady,
        temperature_limit=limit,
        temperature_margin=margin,
    )
