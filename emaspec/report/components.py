"""The component design drivers of paper section 2 as requirements (emaspec.analyses.components).

One requirement per driver: what the actuator's requirements ask of the screw, the rod end, the
housing and the power electronics, derived from the mission and the spec whether or not the spec
states the component; where it does, the rationale gives the stated component's figure and the
margin (the check, EMA-CMP-001 to -008, stands on the same comparison).

``b`` is the document builder (emaspec.report.build._Builder).
"""

from __future__ import annotations

import math

from emaspec.analyses.constraints import path_text
from emaspec.physics.power_electronics import CIPS_HEATING
from emaspec.physics.screw import RPM
from emaspec.report.citations import ASTM_E1049, CIPS_2008, ISO_3408_5, ISO_12240_1, LESIT
from emaspec.report.display import _g, show, shown_unit
from emaspec.report.model import Section, Table
from emaspec.spec import ids


def _shown(si: float, unit: str) -> str:
    """A component figure in its datasheet unit: rpm, mm·rpm, MPa, degC, kN, V, A, Hz."""
    if unit == "rad/s":
        return f"{_g(si / RPM)} rpm"
    if unit == "m*rad/s":
        return f"{_g(si / (1e-3 * RPM))} mm·rpm"
    if unit == "Pa":
        return f"{_g(si / 1e6)} MPa"
    if unit == "K":
        return f"{_g(si - 273.15)} °C"
    if unit in ("N", "N*m", "m"):
        return show(si, unit)
    if unit == "Pa*m":
        return f"{_g(si / 1e6)} MPa·m"
    if unit == "m^2/N":
        return f"{_g(si)} m³/(N·m)"
    return f"{_g(si)} {unit}"


def _figure(si: float, unit: str) -> str:
    if unit == "K":  # a temperature rise
        return f"{_g(si)} K"
    if unit == "m":
        return f"{_g(si * 1e3)} mm"
    # a table cell: a dimensionless figure (a Miner damage) says so, beside the others' units
    return f"{_g(si)} (dimensionless)" if unit == "-" else _shown(si, unit)


def _id(b, tag: str) -> str:
    return ids.component_id(b.spec, tag)


def _margin(d) -> str:
    return f"margin {show(d.margin, '%')}" if d.margin is not None else ""


def _screw_speed(b, d):
    s = b.spec.screw
    factor = s.speed_factor if s else 0.8
    n = d.demand
    critical = n / factor
    text = (
        f"The screw shall reach {_shown(n, 'rad/s')} without whirling: its critical (whirling) speed at the "
        f"longest extension shall be at least {_shown(critical, 'rad/s')}, the screw speed being at most "
        f"{_g(100 * factor)} % of it."
    )
    why = (
        "Rolling mechanisms: the maximum reachable speed is linked to stability and vibration (paper section 2). "
        f"Derived from {path_text(d.source)} through the screw lead (n = 2 pi V / p)."
    )
    if d.capacity is not None:
        why += (
            f" The stated screw (root diameter {show(s.root_diameter, 'm')}, free length {show(s.free_length, 'm')}, "
            f"{s.end_fixity}) whirls at {_shown(d.detail('critical_speed'), 'rad/s')} (Euler-Bernoulli; the "
            f"catalogue form of {ISO_3408_5.ref} screws is its 80 %); {_margin(d)}."
        )
    return "SCREW-SPEED", text, critical, "rad/s", "critical speed of the screw", why


def _screw_dn(b, d):
    text = (
        f"The nut shall accept a d·n of at least {_shown(d.demand, 'm*rad/s')} (nominal diameter "
        f"{show(b.spec.screw.nominal_diameter, 'm')} at {_shown(d.detail('screw_speed'), 'rad/s')})."
    )
    why = (
        "Rolling mechanisms: the maximum reachable speed is linked to centrifugal and inertial forces "
        f"(paper section 2), the recirculation's d·n limit. Derived from {path_text(d.source)}."
    )
    if d.capacity is not None:
        why += f" The stated nut's limit is {_shown(d.capacity, 'm*rad/s')}; {_margin(d)}."
    return "SCREW-DN", text, d.demand, "m*rad/s", "d·n of the nut", why


def _screw_buckling(b, d):
    load, factor = d.detail("load"), d.detail("safety_factor")
    text = (
        f"The screw and rod column shall carry {_shown(d.demand, 'N')} in compression at the longest extension "
        f"without buckling ({_g(factor)} times the transient maximum load of {_shown(load, 'N')})."
    )
    why = (
        "Rolling mechanisms: the transient maximum static load is linked to plastic deformation or buckling "
        f"(paper section 2). The load is {path_text(d.source)}."
    )
    if d.capacity is not None:
        s = b.spec.screw
        why += (
            f" The stated column (root diameter {show(s.root_diameter, 'm')}, length {show(s.free_length, 'm')}, "
            f"{s.column_fixity or s.end_fixity}, slenderness {_g(d.detail('slenderness'))}) buckles at "
            f"{_shown(d.capacity, 'N')} by {d.formula}'s formula"
        )
        if d.formula == "Johnson":
            why += f" (under the transition slenderness {_g(d.detail('transition'))})"
        elif s.yield_strength is None:
            why += " (no yield strength stated: Johnson's short-column check not made)"
        why += f"; {_margin(d)}."
    stated = b.spec.transmission.buckling_load if b.spec.transmission else None
    if stated is not None:  # the stated rod rating: this requirement's, not a second shall (one a quantity)
        margin = show(stated / d.demand - 1.0, "%")
        verdict = "meets it" if stated >= d.demand else "falls short of it"
        why += (
            f" The stated buckling load of the rod at full extension, {_shown(stated, 'N')}, {verdict}: "
            f"margin {margin}."
        )
    return "SCREW-BUCKLING", text, d.demand, "N", "buckling load of the screw column", why


def _rod_end_heating(b, d):
    swing = math.degrees(d.detail("swing"))
    energy = d.detail("energy")
    if d.unit == "J":
        text = (
            f"The rod end shall dissipate {_g(energy)} J of friction energy (a {_g(swing)}° swing under the "
            f"transient maximum load, friction torque {_g(d.detail('friction_torque'))} N·m) without exceeding its "
            "liner's temperature limit."
        )
        value, unit = energy, "J"
    else:
        text = (
            f"The rod end's liner shall withstand at least {_shown(d.detail('temperature'), 'K')}, the temperature "
            f"the friction energy of the most severe transient ({_g(energy)} J: a {_g(swing)}° swing under the "
            f"transient maximum load) brings it to from {_shown(d.detail('start'), 'K')}."
        )
        value, unit = d.detail("temperature"), "K"
    why = (
        "Sliding mechanisms: critical transient temperature for the energy dissipated by friction (paper "
        f"section 2); friction torque mu F d_k / 2 ({ISO_12240_1.ref}). The load is {path_text(d.source)}."
    )
    if d.capacity is not None:
        why += (
            f" The stated bearing heats by {_g(d.demand)} K (no heat leaving) where its liner allows "
            f"{_g(d.capacity)} K; {_margin(d)}."
        )
    # what the bound is on: the liner's rating (at least), never the temperature it reaches (which is at most it)
    quantity = "rod-end liner's friction energy capacity" if unit == "J" else "rod-end liner's temperature rating"
    return "ROD-END-HEAT", text, value, unit, quantity, why


def _rod_end_wear(b, d):
    r = b.spec.rod_end
    sliding, wear_load = d.detail("sliding"), d.detail("pressure_distance")
    if d.unit == "m":
        text = (
            f"The rod end shall gain at most {show(r.wear_allowance, 'm')} of free play by wear over the life."
            if r.wear_allowance is not None
            else f"The rod end shall accept {show(d.demand, 'm')} of wear over the life without unacceptable free play."
        )
        value, unit = (r.wear_allowance if r.wear_allowance is not None else d.demand), "m"
        bound = "at most" if r.wear_allowance is not None else "at least"
    elif r.wear_allowance is not None:
        text = (
            f"The rod end's liner shall have a specific wear rate of at most "
            f"{_g(r.wear_allowance / wear_load)} m³/(N·m): {show(r.wear_allowance, 'm')} of free play over the life "
            f"under a wear load of {_g(wear_load / 1e6)} MPa·m ({_g(sliding / 1e3)} km of sliding)."
        )
        value, unit, bound = r.wear_allowance / wear_load, "m^2/N", "at most"
    else:
        text = (
            f"The rod end shall take a wear load of {_g(wear_load / 1e6)} MPa·m over the life "
            f"({_g(sliding / 1e3)} km of sliding at the ball) without unacceptable free play."
        )
        value, unit, bound = wear_load, "Pa*m", "at least"
    why = (
        "Sliding mechanisms: gradual wear leading to free play (paper section 2); Archard's law, the pressure on the "
        "projected area times the sliding at the ball, the mission's distance through the least ratio of the "
        "mechanism, its mean load bounded by F_RMC."
    )
    if d.unit == "m" and d.capacity is not None:
        why += f" Stated liner: {_g(d.demand * 1e3)} mm worn; {_margin(d)}."
    return "ROD-END-WEAR", text, value, unit, "rod-end wear", why, bound


def _housing_stress(b, d):
    load, moment = d.detail("load"), d.detail("moment")
    bending = f" and the rod end's flexural torque of {_g(moment)} N·m" if moment else ""
    h = b.spec.housing
    if d.unit == "N":
        text = (
            f"The housing shall carry the transient maximum load of {_shown(load, 'N')}{bending} without a stress "
            "above its yield strength."
        )
        value = load
    else:
        text = (
            f"The housing's material shall have a yield strength of at least {_shown(d.demand, 'Pa')} in its most "
            f"loaded section, under the transient maximum load of {_shown(load, 'N')}{bending} "
            f"({_g(h.safety_factor)} times the section's stress)."
        )
        value = d.demand
    why = (
        "Static structure: transient loading shall not lead to a stress higher than yield strength (paper "
        f"section 2). The load is {path_text(d.source)}; the moment is the rod end's friction, mu F d_k / 2."
    )
    if d.unit == "Pa":
        why += f" Stated section: {_shown(d.detail('stress'), 'Pa')} (F / A + M / Z)"
        why += f" against {_shown(d.capacity, 'Pa')}; {_margin(d)}." if d.capacity is not None else "."
    # the bound is on the capacity (at least): the material's yield strength, or the load the housing carries
    quantity = "housing material's yield strength" if d.unit == "Pa" else "housing's load capacity"
    return "HOUSING-STRESS", text, value, d.unit, quantity, why


def _housing_fatigue(b, d):
    h = b.spec.housing
    cycles, largest = d.detail("cycles"), d.detail("largest_range")
    if d.capacity is None:
        text = (
            f"The housing shall withstand the mission's load spectrum over the life without a fatigue failure: "
            f"{_g(cycles)} load cycles (rainflow, {ASTM_E1049.ref}), ranges up to {_shown(largest, 'N')}, as the "
            "rainflow count of the mission profiles section gives them."
        )
        value, unit = cycles, "cycles"
    else:
        text = (
            f"The housing's most loaded section shall withstand the mission's {_g(cycles)} load cycles over the life "
            f"with a Palmgren-Miner damage of at most {_g(h.max_damage)}."
        )
        value, unit = h.max_damage, "-"
    why = (
        "Static structure: gradual degradation by fatigue (paper section 2). The spectrum is the reduction's "
        "rainflow count of the actuator load, every profile times its count."
    )
    if d.capacity is not None:
        why += (
            f" On the stated S-N curve ({_shown(h.sn_range, 'Pa')} at {_g(h.sn_cycles)} cycles, slope "
            f"{_g(h.sn_slope)}; each range bin at its upper edge, {_shown(d.detail('largest_stress_range'), 'Pa')} "
            f"the largest) the damage is {_g(d.demand)}; {_margin(d)}."
        )
    bound = "at least" if d.capacity is None else "at most"
    return "HOUSING-FATIGUE", text, value, unit, "housing fatigue", why, bound


def _coil_transient(b, d):
    duration = d.detail("duration")
    limit_k = d.detail("ambient") + d.capacity if d.capacity is not None else None
    limit = f" of at most {_shown(limit_k, 'K')}" if limit_k is not None else ""
    text = (
        f"The motor winding shall keep a temperature{limit} while the actuator drives its transient maximum load "
        f"for {_g(duration)} s from rest at the ambient temperature (the most severe transient)."
    )
    why = (
        "Electric motor: the coil's transient temperature shall not exceed the insulation's limit (paper section "
        f"2). The load is {path_text(d.source)}: {_g(d.detail('torque'))} N·m at the motor, "
        f"{_g(d.detail('losses'))} W of copper losses through the spec's thermal model (paper eq 21-22), which "
        f"gives {_shown(d.detail('temperature'), 'K')} (a rise of {_g(d.demand)} K)"
    )
    why += f"; {_margin(d)}." if d.capacity is not None else "."
    value = limit_k if limit_k is not None else d.detail("temperature")
    return "COIL-TRANSIENT", text, value, "K", "winding transient temperature", why, "at most"


def _pe_voltage(b, d):
    text = (
        f"The power modules shall block at least {_g(d.demand)} V: the DC bus of {_g(d.detail('bus'))} V with its "
        f"{_g(100 * d.detail('overshoot'))} % overshoot."
    )
    why = (
        "Power electronics: the modules' safe operating area is bounded by the breakdown voltage (paper "
        f"section 2). Bus: {path_text(d.source)}."
    )
    if d.capacity is not None:
        why += f" Stated breakdown voltage {_g(d.capacity)} V; {_margin(d)}."
    return "PE-VOLTAGE", text, d.demand, "V", "breakdown voltage of the power modules", why


def _pe_current(b, d):
    text = (
        f"The power modules shall carry a peak phase current of at least {_g(d.demand)} A (the motor torque "
        f"{_g(d.detail('torque'))} N·m the transient maximum load needs, I = T / K_m)."
    )
    why = (
        "Power electronics: current limit of the modules (paper section 2), the motor's torque balance "
        f"(paper eq 2). The load is {path_text(d.source)}, driven through the lead, reducer and efficiency."
    )
    if d.capacity is not None:
        why += f" Stated rating {_g(d.capacity)} A; {_margin(d)}."
    return "PE-CURRENT", text, d.demand, "A", "peak phase current of the power modules", why


def _pe_cycling(b, d):
    p = b.spec.power_electronics
    cycles = d.detail("cycles")
    if d.classes:
        return _junction_cycling(b, d, p)
    current = d.detail("largest_current")
    if d.capacity is None:
        text = (
            f"The power modules shall withstand, by thermo-mechanical cycling, the mission's {_g(cycles)} phase-"
            f"current cycles over the life (the rainflow count of the load, {ASTM_E1049.ref}; currents up to "
            f"{_g(current)} A)."
        )
        value, unit, bound = cycles, "cycles", "at least"
    else:
        text = (
            f"The power modules shall withstand the mission's junction-temperature cycles over the life ({_g(cycles)} "
            f"cycles, swings up to {_g(d.detail('largest_swing'))} K at a heating time of "
            f"{_g(d.detail('heating_time'))} s) with a Palmgren-Miner damage of at most {_g(p.max_damage)}."
        )
        value, unit, bound = p.max_damage, "-", "at most"
    model = CIPS_2008.ref if d.formula == "CIPS 2008" else LESIT.ref
    why = (
        "Power electronics: gradual degradation by thermo-mechanical cycling (paper section 2). The cycles are "
        "the reduction's rainflow count of the actuator load as phase currents I = |F| k / (eta K_m) (paper eq 2)."
    )
    if d.capacity is not None:
        why += (
            f" Losses V_0 I + r I^2 + f_sw E_sw I / I_rated of a switch carrying each level, through the stated "
            f"Foster network from {_shown(d.detail('coolant'), 'K')}; cycles to failure by {model}; the damage is "
            f"{_g(d.demand)}; {_margin(d)}."
        )
    return "PE-CYCLING", text, value, unit, "power-module thermal cycling", why, bound


def _junction_cycling(b, d, p):
    """The requirement from the mission's junction-temperature history (its largest swing class)."""
    n, swing = d.detail("largest_swing_cycles"), d.detail("largest_swing")
    mean, t_on = d.detail("largest_swing_mean"), d.detail("heating_time")
    heating = f"heating time up to {_g(t_on)} s"
    if d.formula == "CIPS 2008" and t_on > CIPS_HEATING[1]:
        heating = f"half-cycle duration up to {_g(t_on)} s, taken as {_g(CIPS_HEATING[1])} s by {CIPS_2008.ref}"
    text = (
        f"The power modules shall withstand {_g(n)} junction cycles of dT_j = {_g(swing)} K at T_j,mean = "
        f"{_shown(mean, 'K')} ({heating}), with the mission's other junction cycles over the "
        f"life ({_g(d.detail('cycles'))} in all; the table of the largest classes), at a Palmgren-Miner damage of "
        f"at most {_g(p.max_damage)}."
    )
    model = {"CIPS 2008": CIPS_2008.ref, "LESIT": LESIT.ref}.get(d.formula, "Coffin-Manson N_f = A dT_j^-n")
    why = (
        "Power electronics: gradual degradation by thermo-mechanical cycling (paper section 2). The junction "
        "temperature of the mission, streamed by the reduction: the phase current I = (|F| k / eta + J |a| / k) / K_m "
        "(paper eq 2) of every sample, the losses V_0 I + r I^2 + f_sw E_sw I / I_rated of a switch carrying it, "
        f"through the stated Foster network from {_shown(d.detail('coolant'), 'K')} (exact per step; up to "
        f"{_shown(d.detail('highest'), 'K')}); its swings counted by rainflow ({ASTM_E1049.ref}) with their mean and "
        f"heating time over the life; cycles to failure by {model}; the Miner damage is {_g(d.demand)}"
        + (f"; {_margin(d)}." if d.capacity is not None else ".")
    )
    return "PE-CYCLING", text, p.max_damage, "-", "power-module thermal cycling", why, "at most"


def junction_table(d) -> Table:
    """The largest classes of the mission's junction cycles (swing, mean, cycles over the life, heating time)."""
    rows = tuple((f"{_g(swing)} K", _shown(mean, "K"), _g(n), f"{_g(t_on)} s") for swing, mean, n, t_on in d.classes)
    return Table(
        "Junction-temperature cycles over the life, largest swings (swing classes 1 K wide, shown by their upper "
        "edge; mean classes 5 °C wide, by their centre)",
        ("dT_j", "T_j,mean", "cycles [-]", "longest half-cycle duration"),
        rows,
        informative=True,
    )


def _pe_frequency(b, d):
    p = b.spec.power_electronics
    text = (
        f"The switching frequency shall be at least {_g(d.demand)} Hz: {_g(p.min_frequency_ratio)} times the "
        f"electrical frequency {_g(d.detail('electrical_frequency'))} Hz of the motor at "
        f"{_shown(d.detail('motor_speed'), 'rad/s')} ({p.pole_pairs} pole pairs)."
    )
    why = (
        "Power electronics: the switching frequency can become critical for high-speed motors (paper section 2). "
        f"The speed is {path_text(d.source)}, through the lead and reducer."
    )
    if d.capacity is not None:
        why += f" Stated {_g(d.capacity)} Hz; {_margin(d)}."
    return "PE-FREQUENCY", text, d.demand, "Hz", "switching frequency", why


_BUILD = {
    "screw_speed": _screw_speed,
    "screw_dn": _screw_dn,
    "screw_buckling": _screw_buckling,
    "rod_end_heating": _rod_end_heating,
    "rod_end_wear": _rod_end_wear,
    "housing_stress": _housing_stress,
    "housing_fatigue": _housing_fatigue,
    "coil_transient": _coil_transient,
    "pe_voltage": _pe_voltage,
    "pe_current": _pe_current,
    "pe_cycling": _pe_cycling,
    "pe_frequency": _pe_frequency,
}


def components_section(b, result) -> Section | None:
    """The section "Component design drivers" (paper section 2) of ``result`` (emaspec.analyses.components
    .analyse_components), or None where none can be derived."""
    if result is None:
        return None
    reqs, rows = [], []
    for d in result.drivers:
        tag, text, value, unit, quantity, why, *bound = _BUILD[d.name](b, d)
        shown = (
            _shown(value, unit) if unit not in ("-", "cycles") else _g(value) + (" cycles" if unit == "cycles" else "")
        )
        reqs.append(
            b.req(
                _id(b, tag),
                d.capacity_path or d.source,
                text,
                shown,
                shown_unit(shown),
                bound[0] if bound else "at least",
                why,
                "analysis",
                d.equation + (f"; {d.formula}" if d.formula else ""),
                quantity=quantity,
                si=value,
                si_unit="-" if unit == "cycles" else unit,
                severity=-1 if bound == ["at most"] else +1,
                derived_from=tuple(b.cite(path_text(d.source))),
            )
        )
        if d.capacity is not None:
            asked, stated = d.demand, d.capacity
            if d.name == "screw_speed":  # as its requirement states it: the critical speed, not 80 % of it
                asked, stated = value, d.detail("critical_speed")
            rows.append(
                (
                    _id(b, tag),
                    _figure(asked, d.unit),
                    f"{_figure(stated, d.unit)} ({path_text(d.capacity_path)})",
                    show(d.margin, "%"),
                    d.formula or "—",
                )
            )
    tables = ()
    cycling = result.get("pe_cycling")
    if cycling is not None and cycling.classes:
        tables += (junction_table(cycling),)
    if rows:
        tables += (
            Table(
                "Component design drivers against the stated components",
                ("requirement", "asked", "stated component", "margin", "formula"),
                tuple(rows),
                informative=True,
            ),
        )
    return Section(
        "",
        "Component design drivers",
        (
            "What the requirements above ask of the components of paper section 2 (rolling and sliding "
            "mechanisms, static structure, power electronics), derived whether or not the spec states the "
            "component; where it does, the table compares the stated component with what is asked, and each "
            "requirement's rationale says how.",
        ),
        tables=tables,
        requirements=tuple(reqs),
    )
