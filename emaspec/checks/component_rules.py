"""EMA-CMP rules: the components of paper section 2 against what the requirements ask (emaspec.analyses.components).

Each rule compares one demand with the stated component's capacity and stands on the stated
data, naming the requirement that sets the demand and the margin.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

from emaspec.analyses.constraints import path_text
from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule
from emaspec.physics.screw import RPM
from emaspec.spec.shown import number

MM_RPM = 1e-3 * RPM  # [m*rad/s] per mm*rpm


def components(ctx: CheckContext):
    """The component drivers of the spec (emaspec.analyses.components), computed once per spec."""
    from emaspec.analyses.components import analyse_components

    return ctx.analysis("components", lambda: analyse_components(ctx.spec, ctx.dynamics(), ctx.kinematics()))


def shown(si: float, unit: str) -> str:
    """A component figure in the units its datasheets use: rpm, mm*rpm, MPa, degC, kN."""
    if unit == "rad/s":
        return f"{number(si / RPM)} rpm"
    if unit == "m*rad/s":
        return f"{number(si / MM_RPM)} mm*rpm"
    if unit == "Pa":
        return f"{number(si / 1e6)} MPa"
    if unit == "K":
        return f"{number(si - 273.15)} degC"
    if unit == "N" and abs(si) >= 1e3:
        return f"{number(si / 1e3)} kN"
    return f"{number(si)} {unit}"


def _failing(rule: type[Rule], ctx: CheckContext, name: str, lead) -> Iterator[Finding]:
    result = components(ctx)
    d = result.get(name) if result else None
    if d is None or d.capacity is None or d.passed:
        return
    source = f"{path_text(d.source)} ({ctx.where(d.source)})"
    yield rule.at(
        ctx,
        d.capacity_path,
        f"{lead(d, source)}; margin {100 * d.margin:.1f} %",
        value=d.demand,
        limit=d.capacity,
        unit=d.unit,
    )


class ScrewWhirling(Rule):
    """The screw speed the actuator's speed needs is above the screw's whirling limit (paper section 2).

    Why: a rolling mechanism's "maximum reachable speed [is] linked either to stability/vibration";
    a screw turning at its first bending frequency whirls. The speed is 2 pi V / p for the largest
    speed the requirements ask at the actuator (``limits.actuator.max_speed``, the hinge speed
    through the kinematics, the dynamics' own); the limit is ``screw.speed_factor`` times the
    critical speed lambda^2 / L^2 (d_r / 4) sqrt(E / rho) of the root diameter over the free length
    at the longest extension, for the end fixity (Euler-Bernoulli; the catalogues' f d_r / L^2 10^7
    rpm is this with steel and 80 %).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_speed: 70 mm/s}
        transmission: {screw_pitch: 2 mm}
        screw: {root_diameter: 8 mm, free_length: 1.5 m, end_fixity: fixed-free}
    """

    code, name, level, stage = "EMA-CMP-001", "components.screw-whirling", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        def lead(d, source):
            return (
                f"the screw must turn at {shown(d.demand, 'rad/s')} for the speed of {source}, above "
                f"{shown(d.capacity, 'rad/s')} ({100 * ctx.spec.screw.speed_factor:g} % of its critical speed "
                f"{shown(d.detail('critical_speed'), 'rad/s')}: it whirls)"
            )

        yield from _failing(type(self), ctx, "screw_speed", lead)


class ScrewDn(Rule):
    """The nut's d·n at the screw speed the actuator needs is above its stated limit (paper section 2).

    Why: the balls' or rollers' recirculation limits the speed by "centrifugal/inertial induced
    forces"; catalogues state it as the product of the nominal diameter d_0 and the speed n
    (mm*rpm). The speed is the screw's for the largest speed the requirements ask (EMA-CMP-001).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_speed: 70 mm/s}
        transmission: {screw_pitch: 2 mm}
        screw: {nominal_diameter: 40 mm, max_dn: 50000 mm*rpm}
    """

    code, name, level, stage = "EMA-CMP-002", "components.screw-dn", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        def lead(d, source):
            return (
                f"the nut's d·n at {shown(d.detail('screw_speed'), 'rad/s')} (the speed of {source}) is "
                f"{shown(d.demand, 'm*rad/s')}, above screw.max_dn {shown(d.capacity, 'm*rad/s')}"
            )

        yield from _failing(type(self), ctx, "screw_dn", lead)


class ScrewBuckling(Rule):
    """The screw's buckling load from its geometry is under the safety factor times the transient load (section 2).

    Why: a rolling mechanism's "transient maximum static load linked to plastic deformation or
    buckling must not be exceeded". The column is the root diameter over the free length at the
    longest extension with ``screw.column_fixity`` (default ``end_fixity``): Euler's load
    pi^2 E I / (K L)^2, or Johnson's parabola where the slenderness K L / r is under the transition
    sqrt(2 pi^2 E / sigma_y) (``screw.yield_strength`` given); the message says which applied.
    The load is the transient maximum load (as EMA-TRN-001), times ``buckling_safety_factor``.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 28 kN}
        screw: {root_diameter: 12 mm, free_length: 600 mm, end_fixity: pinned-pinned}
    """

    code, name, level, stage = "EMA-CMP-003", "components.screw-buckling", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        def lead(d, source):
            return (
                f"{number(d.detail('safety_factor'))} times the transient load {shown(d.detail('load'), 'N')} of "
                f"{source} is {shown(d.demand, 'N')}, above the screw's buckling load {shown(d.capacity, 'N')} "
                f"({d.formula}, slenderness {number(d.detail('slenderness'))})"
            )

        yield from _failing(type(self), ctx, "screw_buckling", lead)


class RodEndHeating(Rule):
    """The rod end's temperature after the friction energy of the most severe transient is above its limit.

    Why: paper section 2, sliding mechanism: a "critical transient temperature obtained for a
    given energy to be dissipated due to friction". The friction torque of the spherical plain
    bearing is mu F d_k / 2 (ISO 12240-1) under the transient load; over the swing of the most
    severe transient (``rod_end.transient_swing``, default the hinge range's span) it dissipates
    M theta, heating ``heat_capacity`` from the ambient temperature with no heat leaving.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 28 kN}
        rod_end: {ball_diameter: 30 mm, friction_coefficient: 0.15, transient_swing: 45 deg,
                  heat_capacity: 0.5 J/K, max_temperature: 120 degC, ambient_temperature: 70 degC}
    """

    code, name, level, stage = "EMA-CMP-004", "components.rod-end-heating", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        def lead(d, source):
            return (
                f"the friction energy {number(d.detail('energy'))} J of a "
                f"{number(math.degrees(d.detail('swing')))} deg "
                f"swing under the transient load of {source} (friction torque {number(d.detail('friction_torque'))} "
                f"N*m) heats the rod end by {number(d.demand)} K to {shown(d.detail('temperature'), 'K')}, above "
                f"rod_end.max_temperature {shown(d.detail('start') + d.capacity, 'K')}"
            )

        yield from _failing(type(self), ctx, "rod_end_heating", lead)


class HousingStress(Rule):
    """The housing's stress under the transient load and the rod end's flexural torque is above its yield strength.

    Why: paper section 2, static structure: "transient loading that should not lead to a stress
    higher than yield strength". The stress in the stated section is F / A + M / Z (the rod end's
    friction torque M = mu F d_k / 2 bends it), times ``housing.safety_factor``.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 28 kN}
        housing: {section_area: 100 mm^2, yield_strength: 250 MPa}
    """

    code, name, level, stage = "EMA-CMP-005", "components.housing-stress", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        def lead(d, source):
            moment = d.detail("moment")
            with_moment = f" and the rod end's flexural torque {number(moment)} N*m" if moment else ""
            return (
                f"the transient load of {source}{with_moment} stresses the housing to "
                f"{shown(d.detail('stress'), 'Pa')}; "
                f"times {number(d.detail('safety_factor'))} that is {shown(d.demand, 'Pa')}, above "
                f"housing.yield_strength {shown(d.capacity, 'Pa')}"
            )

        yield from _failing(type(self), ctx, "housing_stress", lead)


def deep_components(ctx: CheckContext):
    """The component drivers with the reduced mission (housing fatigue, thermal cycling), once per spec."""
    from emaspec.analyses.components import analyse_components

    reduction = ctx.reduction()
    if reduction is None:
        return None
    return ctx.analysis(
        "components deep", lambda: analyse_components(ctx.spec, ctx.dynamics(), ctx.kinematics(), reduction)
    )


class HousingFatigue(Rule):
    """The housing's Palmgren-Miner damage from the mission's load spectrum is above the allowed damage (``--deep``).

    Why: paper section 2, static structure: "gradual degradation is linked to fatigue". The
    mission's rainflow counts of the actuator load over the life (the reduction's, ASTM E1049-85),
    each range bin taken at its upper edge over ``housing.section_area``, go through the stated
    Basquin curve N = N_ref (S_ref / S)^m; the damage sum n_i / N(S_i) must stay under
    ``housing.max_damage``. No mean-stress correction is made (the ranges of a push-pull actuator
    are nearly centred).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [-35 mm, 35 mm]}
        housing: {section_area: 5 mm^2, sn_range: 100 MPa, sn_cycles: 1000000, sn_slope: 5}
        mission:
          profiles:
            - id: flight
              file: profiles/aileron-flight.csv.gz
              count: 20000
              at: actuator
              columns: {time: t, position: beta, load: moment}
              units: {position: mm}
              adapt: {dynamics: false}
    """

    code, name, level, stage = "EMA-CMP-010", "components.housing-fatigue", "error", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        h = ctx.spec.housing
        if h is None or h.sn_range is None or ctx.spec.actuator.motion != "linear":
            return
        result = deep_components(ctx)
        d = result.get("housing_fatigue") if result else None
        if d is None or d.capacity is None or d.passed:
            return
        yield self.at(
            ctx,
            d.capacity_path,
            f"the mission's {number(d.detail('cycles'))} load cycles over the life (rainflow, ranges up to "
            f"{shown(d.detail('largest_range'), 'N')}, {shown(d.detail('largest_stress_range'), 'Pa')} in the "
            f"section) give a Palmgren-Miner damage of {number(d.demand)} on the stated S-N curve, above "
            f"housing.max_damage {number(d.capacity)}; margin {100 * d.margin:.1f} %",
            value=d.demand,
            limit=d.capacity,
            unit="-",
        )


class BusVoltage(Rule):
    """The DC bus with its overshoot is above the power modules' breakdown voltage (paper section 2).

    Why: "for transient, the modules safe operating area is defined by its breakdown voltage".
    The switches block the bus voltage (``power_electronics.bus_voltage``, default
    ``motor.max_voltage``) plus its overshoot (commutation spikes, regenerated energy).

    Failing example:
        emaspec: 1
        actuator: {id: T, name: TVC, motion: rotary}
        power_electronics: {bus_voltage: 270 V, bus_overshoot: 30 %, breakdown_voltage: 300 V}
    """

    code, name, level, stage = "EMA-CMP-006", "components.bus-voltage", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        def lead(d, source):
            return (
                f"the bus {number(d.detail('bus'))} V of {source} with its {100 * d.detail('overshoot'):g} % "
                f"overshoot reaches {number(d.demand)} V, above power_electronics.breakdown_voltage "
                f"{number(d.capacity)} V"
            )

        yield from _failing(type(self), ctx, "pe_voltage", lead)


class PhaseCurrent(Rule):
    """The peak phase current the transient load needs is above the power modules' current rating (section 2).

    Why: the modules' safe operating area has a "current/thermic limit". The motor torque the
    transient load needs is T = F k / eta (through the screw lead and reducer, driven), and the
    current I = T / K_m (paper eq 2, ``motor.torque_constant``).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 28 kN}
        motor: {torque_constant: 0.1 N*m/A}
        transmission: {screw_pitch: 5 mm, reducer_ratio: 12}
        power_electronics: {current_rating: 10 A}
    """

    code, name, level, stage = "EMA-CMP-007", "components.phase-current", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        def lead(d, source):
            return (
                f"the transient load of {source} needs {number(d.detail('torque'))} N*m at the motor, a phase "
                f"current of {number(d.demand)} A, above power_electronics.current_rating {number(d.capacity)} A"
            )

        yield from _failing(type(self), ctx, "pe_current", lead)


class SwitchingFrequency(Rule):
    """The switching frequency is under the required multiple of the motor's electrical frequency (section 2).

    Why: "the switching frequency is a design parameter which can become critical for high-speed
    motor design": a motor of p pole pairs at omega is fed at f_e = p omega / (2 pi), and the drive
    needs ``min_frequency_ratio`` PWM pulses an electrical period. omega is the motor speed the
    largest output speed needs (through the lead and reducer), else ``motor.max_speed``.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_speed: 70 mm/s}
        transmission: {screw_pitch: 5 mm, reducer_ratio: 12}
        power_electronics: {switching_frequency: 4 kHz, pole_pairs: 5}
    """

    code, name, level, stage = "EMA-CMP-008", "components.switching-frequency", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        def lead(d, source):
            return (
                f"the motor speed {shown(d.detail('motor_speed'), 'rad/s')} of {source} feeds the motor at "
                f"{number(d.detail('electrical_frequency'))} Hz; "
                f"{number(ctx.spec.power_electronics.min_frequency_ratio)} times that is {number(d.demand)} Hz, "
                f"above power_electronics.switching_frequency {number(d.capacity)} Hz"
            )

        yield from _failing(type(self), ctx, "pe_frequency", lead)


class ThermalCycling(Rule):
    """The power modules' Miner damage by junction-temperature cycling over the life is above the allowed (``--deep``).

    Why: paper section 2: the power electronics' "gradual degradation depends on thermo-mechanical
    cycling". The reduction streams every flight of the mission through the module: the phase
    current I = (|F| k / eta + J |a| / k) / K_m of each sample (paper eq 2), the losses
    V_0 I + r I^2 + f_sw E_sw I / I_rated of a switch carrying it, the junction temperature through
    the stated Foster network (the exact recursion per cell, from the coolant), its reversals
    counted by rainflow over the life (each profile's count, residues joined in the mission's order)
    with each cycle's swing, mean, minimum and heating time (half the cycle's duration). Cycles to
    failure: CIPS 2008 (Bayerer et al., with dT_j, T_j,min and t_on held within its 15 s; its
    reference 10 A a wire, 600 V, 300 um), LESIT (dT_j, T_j,mean) or Coffin-Manson (A dT_j^-n);
    the Miner sum must stay under ``power_electronics.max_damage``.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [-35 mm, 35 mm]}
        motor: {torque_constant: 0.05 N*m/A}
        transmission: {screw_pitch: 5 mm}
        power_electronics: {threshold_voltage: 1 V, on_resistance: 50 mohm, foster_resistances: [1 K/W, 4 K/W],
                            foster_time_constants: [50 ms, 1 s], coolant_temperature: 70 degC}
        mission:
          profiles:
            - id: flight
              file: profiles/aileron-flight.csv.gz
              count: 20000
              at: actuator
              columns: {time: t, position: beta, load: moment}
              units: {position: mm}
              adapt: {dynamics: false}
    """

    code, name, level, stage = "EMA-CMP-011", "components.thermal-cycling", "error", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        p = ctx.spec.power_electronics
        if p is None or p.foster_resistances is None:
            return
        result = deep_components(ctx)
        d = result.get("pe_cycling") if result else None
        if d is None or d.capacity is None or d.passed:
            return
        high = d.detail("highest")  # the streamed history's; a reduced document without it: the single-pulse estimate
        hottest = f", hottest {number(high - 273.15)} degC" if high is not None else ""
        yield self.at(
            ctx,
            d.capacity_path,
            f"the mission's junction temperature swings {number(d.detail('cycles'))} cycles over the life (rainflow; "
            f"up to {number(d.detail('largest_swing'))} K{hottest}); "
            f"by {d.formula} their Miner damage is {number(d.demand)}, above power_electronics.max_damage "
            f"{number(d.capacity)}; margin {100 * d.margin:.1f} %",
            value=d.demand,
            limit=d.capacity,
            unit="-",
        )


class RodEndWear(Rule):
    """The rod end's Archard wear over the life is above its free-play allowance (``--deep``; paper section 2).

    Why: a sliding mechanism's "gradual degradation refers to an amount of wear leading to
    unacceptable free play". Archard's law gives the worn depth h = k sum p ds: the liner's
    specific wear rate ``rod_end.wear_rate`` times the wear load, the mean pressure F / A
    (``transmission.rod_end_area``) over the ball's sliding distance d_k / 2 per radian of the
    rod end's rotation. The rotation is the mission's travelled distance (the reduction's) through
    the mechanism's least ratio (on the safe side), and the load's mean over it is bounded by the
    root mean cube F_RMC. The depth must stay under ``rod_end.wear_allowance``.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          hinge: {travel: [-25 deg, 20 deg]}
        transmission: {rod_end_area: 300 mm^2, rod_end_max_pressure: 150 MPa}
        rod_end: {ball_diameter: 30 mm, friction_coefficient: 0.1, wear_rate: 1e-15 m^3/(N*m),
                  wear_allowance: 0.1 mm}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
        mission:
          profiles:
            - id: flight
              file: profiles/aileron-flight.csv.gz
              count: 20000
              columns: {time: t, position: beta, load: moment}
              units: {position: deg, load: N*m}
              adapt: {dynamics: false}
    """

    code, name, level, stage = "EMA-CMP-012", "components.rod-end-wear", "error", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        r = ctx.spec.rod_end
        if r is None or r.wear_rate is None or r.wear_allowance is None:
            return
        result = deep_components(ctx)
        d = result.get("rod_end_wear") if result else None
        if d is None or d.capacity is None or d.passed:
            return
        yield self.at(
            ctx,
            d.capacity_path,
            f"over the life the ball slides {number(d.detail('sliding') / 1e3)} km (the mission's distance through "
            f"the least ratio {number(d.detail('ratio') * 1e3)} mm/rad) under a wear load of "
            f"{number(d.detail('pressure_distance') / 1e6)} MPa*m: Archard's depth {number(d.demand * 1e3)} mm, above "
            f"rod_end.wear_allowance {number(d.capacity * 1e3)} mm; margin {100 * d.margin:.1f} %",
            value=d.demand,
            limit=d.capacity,
            unit="m",
        )


class CoilTransient(Rule):
    """The motor coil's temperature after the most severe transient is above its insulation limit (paper section 2).

    Why: "transient temperature of the coil should not exceed insulator limit". The transient is the
    transient maximum load (as EMA-TRN-001) driven for ``thermal.transient_duration`` from rest at
    ``thermal.ambient_temperature``: the motor torque F k / eta, the copper losses R I^2
    (I = T / K_m, paper eq 2), through the spec's winding model (one or two bodies, paper eq 21-22)
    and its resistance R_th. The limit is ``max_winding_temperature`` or the insulation class's
    (IEC 60085 less the IEC 60034-1 hot-spot allowance). The mission's own heating, from its
    equivalent stall step, is EMA-THM-002's.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 28 kN}
        motor: {torque_constant: 0.1 N*m/A, winding_resistance: 0.5 ohm, insulation_class: F}
        transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
        thermal: {model: one_body, time_constant: 15 min, ambient_temperature: 70 degC, resistance: 2.5 K/W,
                  transient_duration: 10 min}
    """

    code, name, level, stage = "EMA-CMP-013", "components.coil-transient", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        def lead(d, source):
            return (
                f"driving the transient load of {source} for {number(d.detail('duration'))} s from rest "
                f"({number(d.detail('torque'))} N*m, {number(d.detail('losses'))} W of copper losses) takes the "
                f"winding to {shown(d.detail('temperature'), 'K')}, above its limit "
                f"{shown(d.detail('ambient') + d.capacity, 'K')} (a rise of {number(d.demand)} K for "
                f"{number(d.capacity)} K)"
            )

        yield from _failing(type(self), ctx, "coil_transient", lead)


class LinearComponentOnRotary(Rule):
    """A screw, rod end or housing section on a rotary actuator (their loads are forces of a linear one).

    Why: the screw's whirling and buckling, the rod end's friction and the housing's axial stress
    are computed from a linear actuator's force and speed; a rotary actuator's are a torque and an
    angular speed, so these sections would be parsed and then ignored. Remove them, or state the
    actuator linear.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Rudder, motion: rotary}
        screw: {root_diameter: 20 mm, free_length: 300 mm, end_fixity: fixed-pinned}
    """

    code, name, level = "EMA-CMP-009", "components.linear-part-on-rotary", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        if ctx.spec.actuator.motion != "rotary":
            return
        for key in ("screw", "rod_end", "housing"):
            if getattr(ctx.spec, key) is not None:
                yield self.at(
                    ctx,
                    (key,),
                    f"{key} is a linear actuator's section; actuator.motion is rotary "
                    f"({ctx.where(('actuator', 'motion'))})",
                )
