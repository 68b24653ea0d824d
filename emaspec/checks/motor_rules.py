"""EMA-MOT rules: the stated motor against what the actuator must do (paper section 2, eq 2-3, 10-11, 19, 4.5)."""

from __future__ import annotations

import math
from collections.abc import Iterator

from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule


def _through(ctx: CheckContext, efficiency: bool = False) -> str:
    m = ctx.motor()
    t = ctx.spec.transmission
    parts = []
    if t and t.reducer_ratio:
        parts.append(f"ratio {t.reducer_ratio:g}")
    if ctx.spec.actuator.motion == "linear":
        parts.append(f"lead {ctx.show(('transmission', 'screw_pitch'), t.screw_pitch)}")
    if efficiency:
        efficiency = ctx.show(("transmission", "efficiency"), m.efficiency)
        parts.append(f"efficiency {efficiency}" + ("" if m.efficiency_given else " (not stated: 100 % taken)"))
    return ", ".join(parts)


def _limit_findings(rule: type[Rule], ctx: CheckContext, keys: tuple[str, ...]) -> Iterator[Finding]:
    m = ctx.motor()
    for c in m.limits if m else ():
        if c.key not in keys or c.passed:
            continue
        path = ("limits", "actuator", c.key)
        yield rule.at(
            ctx,
            path,
            f"the motor gives {ctx.show(path, c.available)} at the output ({c.equation}; {c.capability.source} "
            f"{ctx.where(c.capability.path)}, {_through(ctx, c.key.endswith('load'))}), below "
            f"{ctx.name(path)} {ctx.show(path, c.needed)}; margin {100 * c.margin:.1f} %",
            value=c.needed,
            limit=c.available,
            unit=c.unit,
        )


class MotorLoad(Rule):
    """The stated motor cannot drive ``limits.actuator.max_load`` or hold ``stall_load`` (paper section 2, fig 2).

    Why: the motor's transient torque (``peak_torque``, or K_m I_max where the drive's
    current limit is lower) through the reducer, the screw and the efficiency drives at
    most F = T eta / k at the output (k = lead / (2 pi N)) and holds at most
    F = T / (k eta) at stall (the held load back-drives the screw, the losses help).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 28 kN}
        motor: {peak_torque: 1 N*m}
        transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
    """

    code, name, level, stage = "EMA-MOT-001", "motor.load", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        yield from _limit_findings(type(self), ctx, ("max_load", "stall_load"))


class MotorSpeed(Rule):
    """The stated motor cannot reach ``limits.actuator.max_speed`` (paper section 2, eq 3).

    Why: the motor's speed limit (``max_speed``: bearings, magnet retention; and U_max/K_m,
    eq 3, the back-EMF reaching the bus voltage) through the reducer and the screw gives
    at most V = w k at the output.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_speed: 70 mm/s}
        motor: {max_speed: 3000 rpm}
        transmission: {screw_pitch: 5 mm, reducer_ratio: 12}
    """

    code, name, level, stage = "EMA-MOT-002", "motor.speed", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        yield from _limit_findings(type(self), ctx, ("max_speed",))


class MotorAcceleration(Rule):
    """The stated motor cannot give ``limits.actuator.max_acceleration`` even to its own rotor (paper eq 2).

    Why: the motor's transient torque accelerates its rotor inertia J at most T/J; at the
    output that is a = T k / J (load torque neglected, as eq 2 does: an upper bound).
    Below the stated acceleration no load could be accelerated as required.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_acceleration: 5 m/s^2}
        motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-3 kg*m^2}
        transmission: {screw_pitch: 5 mm, reducer_ratio: 12}
    """

    code, name, level, stage = "EMA-MOT-003", "motor.acceleration", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        yield from _limit_findings(type(self), ctx, ("max_acceleration",))


class MotorStep(Rule):
    """A step the stated motor cannot make in its response time (paper eq 10, 11).

    Why: the least a step x0 in tm needs is the bang-bang motion of figs 10-11: an
    acceleration A >= 4 x0 / tm^2 (eq 10) and, with the acceleration A the motor gives
    (T k / J, eq 2; unbounded without a rotor inertia), a speed
    V >= A (tm - sqrt(tm^2 - 4 x0/A)) / 2 (eq 11). Below either, no controller can make
    the step in time with this motor. A step stated at the hinge is the actuator's step from
    lambda(from) to lambda(to) through the kinematics, in the same response time.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-5 kg*m^2, max_speed: 1000 rpm}
        transmission: {screw_pitch: 5 mm, reducer_ratio: 12}
        dynamics:
          steps:
            - {from: -15 mm, to: 15 mm, response_time: 1.6 s}
    """

    code, name, level, stage = "EMA-MOT-004", "motor.step", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        m = ctx.motor()
        for s in m.steps if m else ():
            if s.passed:
                continue
            path = ("dynamics", "steps", s.index)
            name = ctx.name(path)
            if s.stated_at == "hinge":
                name += f" ({ctx.show(None, abs(s.stroke), m.unit)} at the actuator through the kinematics)"
            if s.acceleration_available < s.acceleration_needed * (1 - 1e-9):
                yield self.at(
                    ctx,
                    (*path, "response_time"),
                    f"{name} needs {ctx.show(None, s.acceleration_needed, f'{m.unit}/s^2')} "
                    f"(eq 10: 4 x0 / tm^2); the motor gives its rotor alone "
                    f"{ctx.show(None, s.acceleration_available, f'{m.unit}/s^2')} (T k / J, {m.torque.source} "
                    f"{ctx.where(m.torque.path)}, {_through(ctx)})",
                    value=s.acceleration_needed,
                    limit=s.acceleration_available,
                    unit=f"{m.unit}/s^2",
                )
            else:
                accel = (
                    "unbounded (no rotor_inertia)"
                    if math.isinf(s.acceleration_available)
                    else ctx.show(None, s.acceleration_available, f"{m.unit}/s^2")
                )
                yield self.at(
                    ctx,
                    (*path, "response_time"),
                    f"{name} needs {ctx.show(None, s.speed_needed, f'{m.unit}/s')} (eq 11 with the "
                    f"motor's acceleration, {accel}); the motor reaches "
                    f"{ctx.show(None, s.speed_available, f'{m.unit}/s')} "
                    f"({m.speed.source} {ctx.where(m.speed.path)}, {_through(ctx)})",
                    value=s.speed_needed,
                    limit=s.speed_available,
                    unit=f"{m.unit}/s",
                )


class RatioOutsideRange(Rule):
    """The spec's reducer ratio lies outside the Van de Straete feasible range of its motor (paper eq 19).

    Why: with the motor's peak torque, rotor inertia and speed limit, eq 19 gives the
    ratios N for which the motor meets the actuator's working point (the largest load,
    speed and acceleration together, with the rotor's reflected inertia); ``emaspec
    drivers`` prints that range. A ratio outside it cannot give the load and the
    acceleration, or the speed.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 28 kN, max_speed: 70 mm/s, max_acceleration: 0.08 m/s^2}
        motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-5 kg*m^2, max_speed: 12000 rpm}
        transmission: {screw_pitch: 5 mm, reducer_ratio: 40}
    """

    code, name, level, stage = "EMA-MOT-005", "motor.ratio-outside-range", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        m = ctx.motor()
        r = m.ratio if m else None
        if r is None:
            return
        a = ctx.architecture()
        point = f"{a.force.source}, {a.speed.source}" + (f", {a.acceleration.source}" if a.acceleration else "")
        if r.feasible is None:
            yield self.at(
                ctx,
                ("transmission", "reducer_ratio"),
                f"no reducer ratio lets the motor meet the working point ({point}) by eq 19",
                value=r.ratio,
                limit=0.0,
                unit="-",
            )
            return
        lo, hi = r.feasible
        if lo * (1 - 1e-9) <= r.ratio <= hi * (1 + 1e-9):
            return
        yield self.at(
            ctx,
            ("transmission", "reducer_ratio"),
            f"ratio {r.ratio:g} is outside [{lo:.4g}, {hi:.4g}], the ratios with which the motor meets the "
            f"working point ({point}) by eq 19",
            value=r.ratio,
            limit=hi if r.ratio > hi else lo,
            unit="-",
        )


class NominalTorque(Rule):
    """The motor's nominal torque is below what the mission's filtered RMS load needs (paper 4.5, 4.6, ``--deep``).

    Why: the nominal (continuous) torque is what the motor gives without overheating its
    winding (paper fig 2); the mission's continuous need is the filtered RMS load, the
    largest F^2 through the thermal filter (paper 4.5: P_n = F_rms V_max), here of the
    reduced mission (the spec's thermal model, else the paper's envelope). Through the
    transmission that is T = F_rms k / eta (k = lead / (2 pi N), or 1/N rotary).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [-35 mm, 35 mm]}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
        motor: {peak_torque: 2.5 N*m, nominal_torque: 0.2 N*m}
        transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
        thermal: {model: one_body, time_constant: 15 min}
        mission:
          profiles:
            - id: flight
              file: profiles/aileron-flight.csv.gz
              count: 20000
              columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
              units: {position: deg, alpha: deg}
              adapt: {dynamics: false}
    """

    code, name, level, stage = "EMA-MOT-006", "motor.nominal-torque", "error", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        d = ctx.motor_duty()
        # no margin where the mission needs no torque (a hinge moment all zero, or so small that its
        # square underflows): any nominal torque holds it
        if d is None or d.nominal_torque is None or d.torque_margin is None or d.torque_margin >= -1e-9:
            return
        nominal = ("motor", "nominal_torque")
        load = "N*m" if ctx.spec.actuator.motion == "rotary" else "N"
        yield self.at(
            ctx,
            nominal,
            f"the mission's filtered RMS load {ctx.show(None, d.rms_load, load)} ({d.rms_load_source}, "
            f"mission.profiles {ctx.where(('mission', 'profiles'))}) needs {ctx.show(nominal, d.rms_torque)} at "
            f"the motor ({_through(ctx, True)}), above {ctx.name(nominal)} {ctx.show(nominal, d.nominal_torque)}; "
            f"margin {100 * d.torque_margin:.1f} %",
            value=d.rms_torque,
            limit=d.nominal_torque,
            unit="N*m",
        )
