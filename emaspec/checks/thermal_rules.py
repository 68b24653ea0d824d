"""EMA-THM rules: the motor's thermal requirements (paper 4.6): the rest between flights, the winding temperature."""

from __future__ import annotations

from collections.abc import Iterator

from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule


class RestWithoutEffect(Rule):
    """A rest after each flight is stated, but each flight starts cold: the rest changes nothing.

    Why: from cold the overheat peaks during the flight; the rest after it only cools
    the motor, so ``rest_time`` or ``rest_share`` can change the peak only when flights
    repeat, each from the state the previous one and its rest left (``start: periodic``,
    the default where a rest is stated). With ``start: cold`` the stated rest is parsed
    and then ignored: remove it, or remove ``start: cold``.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        thermal: {model: one_body, time_constant: 15 min, rest_share: 50 %, start: cold}
    """

    code, name, level = "EMA-THM-001", "thermal.rest-without-effect", "warning"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        th = ctx.spec.thermal
        if th is None or th.start != "cold":
            return
        for key in ("rest_time", "rest_share"):
            value = getattr(th, key)
            if value is not None:
                unit = "s" if key == "rest_time" else "-"
                yield self.at(
                    ctx,
                    ("thermal", key),
                    f"thermal.{key} has no effect: each flight starts cold ({ctx.where(('thermal', 'start'))}), "
                    "and a rest after the peak cannot change it; remove start: cold to count the rest "
                    "between repeated flights",
                    value=value,
                    limit=0.0,
                    unit=unit,
                )


class WindingOverheat(Rule):
    """The equivalent stall step overheats the stated motor's winding (paper 4.6.2, ``--deep``).

    Why: the reduced mission's equivalent stall step (the constant load that, held for
    the cruise, reaches the mission's worst overheat) must keep the winding under its
    limit: ``motor.max_winding_temperature``, or the insulation class (IEC 60085: B 130,
    F 155, H 180 degC) less its hot-spot allowance (IEC 60034-1: 10, 10, 15 K), since the
    thermal model gives a winding mean. Copper losses P_J = R_ll I^2, I = T / K_m,
    T = F_eq k / eta (R_ll the phase-to-phase resistance, emaspec.physics.motor); the
    filters have unit DC gain on F^2, so the winding reaches T_amb + R_th P_J s(D) after
    the step of duration D from cold (s the spec model's step response).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [-35 mm, 35 mm]}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
        motor: {torque_constant: 0.1 N*m/A, winding_resistance: 0.5 ohm, insulation_class: B}
        transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
        thermal: {model: one_body, time_constant: 15 min, ambient_temperature: 70 degC, resistance: 7 K/W}
        mission:
          profiles:
            - id: flight
              file: profiles/aileron-flight.csv.gz
              count: 20000
              columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
              units: {position: deg, alpha: deg}
              adapt: {dynamics: false}
    """

    code, name, level, stage = "EMA-THM-002", "thermal.winding-overheat", "error", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        d = ctx.motor_duty()
        if d is None or d.peak_temperature is None or d.temperature_limit is None or d.temperature_margin >= 0:
            return
        limit = d.temperature_limit
        load = "N*m" if ctx.spec.actuator.motion == "rotary" else "N"
        ambient = ("thermal", "ambient_temperature")

        def temperature(x: float) -> str:
            return ctx.show(ambient, x)

        yield self.at(
            ctx,
            limit.path,
            f"the equivalent stall step of the reduced mission ({ctx.show(None, d.step_load, load)} for "
            f"{ctx.show(None, d.step_duration, 's')}) loses {ctx.show(None, d.step_losses, 'W')} in the winding "
            f"(R_ll I^2) and takes it from the {temperature(d.ambient_temperature)} ambient ({ctx.where(ambient)}) "
            f"to {temperature(d.peak_temperature)} (+ R_th P_J s(D), "
            f"R_th {ctx.show(None, d.thermal_resistance, 'K/W')}), "
            f"above the {temperature(limit.value)} of {limit.source}; margin {d.temperature_margin:.4g} K",
            value=d.peak_temperature,
            limit=limit.value,
            unit="K",
        )


class MotorDataUnused(Rule):
    """A motor or thermal figure that nothing can use for want of another: it would be parsed and ignored.

    Why: the copper losses need ``motor.winding_resistance`` and ``torque_constant``; the
    winding temperature needs a limit (``motor.insulation_class`` or
    ``max_winding_temperature``), ``thermal.ambient_temperature``, a thermal resistance
    (``thermal.resistance``, or ``R1`` and ``R2``) and the copper losses; the continuous
    duty (``motor.nominal_torque``, the losses, the temperature) comes from the reduced
    mission, so it needs ``mission`` and a way to reflect the load to the motor (the screw
    lead of a linear actuator); the losses and the temperature serve the most severe transient
    too (``thermal.transient_duration``, EMA-CMP-013), which needs no mission. The finding names
    what is missing.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        motor: {insulation_class: F, winding_resistance: 0.5 ohm}
    """

    code, name, level = "EMA-THM-003", "thermal.motor-data-unused", "warning"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        spec = ctx.spec
        m, th, t = spec.motor, spec.thermal, spec.transmission
        if m is None and th is None:
            return
        reflect = spec.actuator.motion == "rotary" or (t is not None and t.screw_pitch is not None)
        duty = [] if spec.mission else ["mission"]
        if not reflect:
            duty.append("transmission.screw_pitch")
        # the copper losses and the winding temperature also serve the most severe transient (EMA-CMP-013)
        transient = th is not None and th.transient_duration is not None
        heat = [] if spec.mission or transient else ["mission"]
        heat += [] if reflect else ["transmission.screw_pitch"]
        losses = heat + (["motor.torque_constant"] if m is None or m.torque_constant is None else [])
        losses += ["motor.winding_resistance"] if m is None or m.winding_resistance is None else []
        has_rth = th is not None and (th.resistance is not None or th.R1 is not None)
        has_limit = m is not None and (m.insulation_class is not None or m.max_winding_temperature is not None)
        temperature = losses + ([] if has_limit else ["motor.insulation_class or max_winding_temperature"])
        temperature += [] if th is not None and th.ambient_temperature is not None else ["thermal.ambient_temperature"]
        temperature += [] if has_rth else ["thermal.resistance"]
        given = []
        if m is not None:
            given += [(("motor", "nominal_torque"), duty, "the continuous duty")] if m.nominal_torque else []
            given += [(("motor", "winding_resistance"), losses, "the copper losses")] if m.winding_resistance else []
            for key in ("insulation_class", "max_winding_temperature"):
                if getattr(m, key) is not None:
                    given.append((("motor", key), temperature, "the winding temperature"))
        for key in ("ambient_temperature", "resistance", "transient_duration"):
            if th is not None and getattr(th, key) is not None:
                given.append((("thermal", key), temperature, "the winding temperature"))
        for path, missing, what in given:
            missing = [x for x in missing if x != ".".join(path)]
            if missing:
                verb = "need" if what.endswith("losses") else "needs"
                yield self.at(
                    ctx,
                    path,
                    f"{'.'.join(path)} has no effect: {what} {verb} {', '.join(dict.fromkeys(missing))} as well",
                )
