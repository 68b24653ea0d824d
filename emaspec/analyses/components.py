"""Spec -> the component design drivers of paper section 2: screw, rod end, housing, power electronics.

Each driver is a demand the actuator's requirements put on a component and, where the spec
states the component, its capacity: ``demand <= capacity`` holds, ``margin = capacity / demand - 1``.
Where the component is not stated the demand is still the requirement the supplier must meet
(the document writes it); a check compares them only where both are known.

- screw_speed: the screw speed the actuator's largest speed needs, omega_s = 2 pi V / p, against
  the speed factor times the whirling speed (emaspec.physics.screw, Euler-Bernoulli);
- screw_dn: d_0 omega_s against the nut's d·n limit;
- screw_buckling: the buckling safety factor times the transient load (in compression) against
  the column's buckling load, Euler or Johnson (which applied is said);
- rod_end_wear (with a reduced mission and the kinematics): Archard's worn depth k sum p ds over the
  life (the mission's distance through the mechanism's least ratio, at the ball) against
  ``rod_end.wear_allowance``; without a wear rate, the wear load sum p ds the liner must take;
- housing_stress: the safety factor times F / A + M / Z (M: the rod end's friction torque) against
  the yield strength; without a section, the load and moment the housing must carry;
- housing_fatigue (with a reduced mission): the Palmgren-Miner damage of the mission's rainflow
  counts of the load (each range bin at its upper edge, over the section area; mean stress not
  corrected) on the stated Basquin S-N curve, against ``housing.max_damage``; without a curve, the
  spectrum the housing must withstand;
- rod_end_heating: the rod end's temperature rise M theta / C from the friction energy of the most
  severe transient (theta: a full-stroke swing) against its liner's limit less the ambient;
- pe_voltage: the DC bus with its overshoot against the modules' breakdown voltage;
- pe_current: the peak phase current T / K_m (paper eq 2) for the motor torque the transient load
  needs, T = F k / eta, against the modules' rating;
- pe_cycling (with a reduced mission): the rainflow cycles of the mission's junction-temperature
  history (the reduction's, emaspec.physics.junction: current, losses, the stated Foster network),
  cycles to failure by CIPS 2008, LESIT or Coffin-Manson, summed by Palmgren-Miner against
  ``power_electronics.max_damage``; without a network, the spectrum of current cycles;
- coil_transient: the winding's temperature after the transient maximum load driven for
  ``thermal.transient_duration`` from rest at the ambient, through the spec's thermal model, against
  the insulation limit (the mission's own heating is EMA-THM-002's);
- pe_frequency: min_frequency_ratio times the electrical frequency p omega / (2 pi) at the motor
  speed the largest output speed needs, against the switching frequency.

The speed is the largest the requirements ask at the actuator: ``limits.actuator.max_speed``, the
hinge speed through the kinematics, the dynamics' own (paper eq 8-11) where written at the actuator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from emaspec.analyses.constraints import parse_path
from emaspec.analyses.motor import efficiency, output_ratio
from emaspec.analyses.strength import transient_load
from emaspec.physics import housing as hs
from emaspec.physics import motor as motor_phys
from emaspec.physics import power_electronics as pe
from emaspec.physics import rod_end as re_
from emaspec.physics import screw as sc
from emaspec.spec.model import Spec


@dataclass(frozen=True)
class Demand:
    """A figure the requirements ask [SI] and where it comes from (a spec path)."""

    value: float
    source: tuple


@dataclass(frozen=True)
class ComponentDriver:
    """One component driver: the demand, the stated capacity (None: not stated), their unit and how."""

    name: str
    demand: float
    capacity: float | None
    unit: str  # SI label of demand and capacity
    source: tuple  # spec path of what sets the demand
    capacity_path: tuple | None  # spec path of the stated data (where a finding stands)
    equation: str
    formula: str = ""  # which formula applied (Euler, Johnson)
    details: tuple[tuple[str, float, str], ...] = ()  # intermediate figures: (name, SI value, SI unit)
    # junction cycle classes: (dT_j [K], T_j mean [K], cycles, longest t_on [s])
    classes: tuple[tuple[float, float, float, float], ...] = ()

    @property
    def margin(self) -> float | None:
        if self.capacity is None or self.demand == 0:
            return None
        return self.capacity / self.demand - 1.0

    @property
    def passed(self) -> bool:
        return self.capacity is None or self.demand <= self.capacity * (1 + 1e-12)

    def detail(self, name: str) -> float | None:
        return next((v for n, v, _ in self.details if n == name), None)


@dataclass(frozen=True)
class ComponentsResult:
    drivers: tuple[ComponentDriver, ...]

    def get(self, name: str) -> ComponentDriver | None:
        return next((d for d in self.drivers if d.name == name), None)


def required_speed(spec: Spec, dynamics=None, kinematics=None) -> Demand | None:
    """The largest speed the requirements ask at the actuator output [m/s or rad/s], or None."""
    found: list[Demand] = []
    lim = spec.limits.actuator if spec.limits else None
    if lim is not None and lim.max_speed is not None:
        found.append(Demand(lim.max_speed, ("limits", "actuator", "max_speed")))
    for d in kinematics.drivers if kinematics else ():
        if d.name == "actuator_max_speed":
            found.append(Demand(d.value, parse_path(d.governed_by)))
    if (
        dynamics is not None
        and dynamics.feasible
        and dynamics.max_speed is not None
        and spec.dynamics is not None
        and spec.dynamics.at == "actuator"
    ):
        found.append(Demand(dynamics.max_speed.value, parse_path(dynamics.max_speed.governed_by)))
    return max(found, key=lambda d: d.value) if found else None


def _screw(spec: Spec, speed: Demand | None, load) -> list[ComponentDriver]:
    out = []
    s, t = spec.screw, spec.transmission
    lead = t.screw_pitch if t else None
    factor = s.speed_factor if s else 0.8
    if speed is not None and lead is not None:
        n = sc.screw_speed(speed.value, lead)
        capacity, path, details = None, None, (("screw_speed", n, "rad/s"),)
        if s is not None and s.root_diameter is not None:
            w_cr = sc.critical_speed(s.root_diameter, s.free_length, s.end_fixity, s.youngs_modulus, s.density)
            capacity, path = factor * w_cr, ("screw", "root_diameter")
            details += (("critical_speed", w_cr, "rad/s"),)
        out.append(
            ComponentDriver(
                "screw_speed",
                n,
                capacity,
                "rad/s",
                speed.source,
                path,
                "omega_s = 2 pi V / p <= k_s omega_cr, omega_cr = lambda^2 / L^2 (d_r / 4) sqrt(E / rho) "
                "(Euler-Bernoulli whirling; catalogue form of ISO 3408-5 screws)",
                details=details,
            )
        )
        if s is not None and s.nominal_diameter is not None:
            out.append(
                ComponentDriver(
                    "screw_dn",
                    sc.dn_product(s.nominal_diameter, n),
                    s.max_dn,
                    "m*rad/s",
                    speed.source,
                    ("screw", "max_dn") if s.max_dn is not None else None,
                    "d_0 n <= (d n)_max (the nut's recirculation limit)",
                    details=(("screw_speed", n, "rad/s"),),
                )
            )
    if load is not None:
        safety = s.buckling_safety_factor if s else 2.0
        capacity, path, formula, details = None, None, "", ()
        if s is not None and s.root_diameter is not None:
            fixity = s.column_fixity or s.end_fixity
            capacity, formula = sc.buckling_load(
                s.root_diameter, s.free_length, fixity, s.youngs_modulus, s.yield_strength
            )
            path = ("screw", "root_diameter")
            details = (
                ("slenderness", sc.slenderness(s.root_diameter, s.free_length, fixity), "-"),
                ("euler_load", sc.euler_load(s.root_diameter, s.free_length, fixity, s.youngs_modulus), "N"),
            )
            if s.yield_strength is not None:
                details += (("transition", sc.transition_slenderness(s.youngs_modulus, s.yield_strength), "-"),)
        out.append(
            ComponentDriver(
                "screw_buckling",
                safety * load.value,
                capacity,
                "N",
                load.source,
                path,
                "S F_max <= P_cr: Euler pi^2 E I / (K L)^2, or Johnson A (sigma_y - (sigma_y K L / (2 pi r))^2 / E) "
                "under the transition slenderness sqrt(2 pi^2 E / sigma_y)",
                formula=formula,
                details=(("load", load.value, "N"), ("safety_factor", safety, "-"), *details),
            )
        )
    return out


def _friction(spec: Spec, load) -> float | None:
    r = spec.rod_end
    if r is None or r.ball_diameter is None or load is None:
        return None
    return re_.friction_torque(load.value, r.friction_coefficient, r.ball_diameter)


def _swing(spec: Spec, kinematics) -> tuple[float, tuple] | None:
    r = spec.rod_end
    if r is not None and r.transient_swing is not None:
        return r.transient_swing, ("rod_end", "transient_swing")
    if kinematics is not None and len(kinematics.beta):
        return float(kinematics.beta.max() - kinematics.beta.min()), tuple(kinematics.range_source)
    return None


def _rod_end(spec: Spec, load, kinematics) -> list[ComponentDriver]:
    r, m = spec.rod_end, _friction(spec, load)
    if m is None:
        return []
    out = []
    swing = _swing(spec, kinematics)
    if swing is not None:
        energy = re_.friction_energy(m, swing[0])
        start = r.ambient_temperature
        if start is None and spec.thermal is not None and spec.thermal.ambient_temperature is not None:
            start = spec.thermal.ambient_temperature
        details = (("friction_torque", m, "N*m"), ("swing", swing[0], "rad"), ("energy", energy, "J"))
        if r.heat_capacity is not None:
            rise = re_.adiabatic_rise(energy, r.heat_capacity)
            base = start if start is not None else 293.15
            out.append(
                ComponentDriver(
                    "rod_end_heating",
                    rise,
                    r.max_temperature - base,
                    "K",
                    load.source,
                    ("rod_end", "max_temperature"),
                    "Delta T = M theta / C <= T_max - T_0, M = mu F d_k / 2 (ISO 12240-1 friction moment; adiabatic)",
                    details=(*details, ("temperature", base + rise, "K"), ("start", base, "K")),
                    formula="" if start is not None else "start 20 degC (no ambient stated)",
                )
            )
        else:
            out.append(
                ComponentDriver(
                    "rod_end_heating",
                    energy,
                    None,
                    "J",
                    load.source,
                    None,
                    "E = M theta, M = mu F d_k / 2 (ISO 12240-1 friction moment)",
                    details=details,
                )
            )
    return out


def _rod_end_wear(spec: Spec, kinematics, reduction) -> list[ComponentDriver]:
    """The rod end's Archard wear over the life from the mission's travelled distance (emaspec.physics.rod_end).

    The ball slides d_k / 2 per radian of the rod end's rotation, taken as the surface's: dtheta =
    dx / lambda, lambda the mechanism's ratio [m/rad] (its least over the hinge range: on the safe side).
    Under the mean pressure F / A on the projected area A (transmission.rod_end_area), the wear load
    is sum p ds = d_k / (2 A lambda_min) integral |F| |V| dt, bounded by F_RMC times the distance
    (the root mean cube is at least the mean: on the safe side, whatever the wear exponents).
    """
    r, t = spec.rod_end, spec.transmission
    dl = reduction.mission.dynamic_load if reduction is not None else None
    if r is None or r.ball_diameter is None or dl is None or kinematics is None or t is None:
        return []
    if t.rod_end_area is None or not len(kinematics.ratio):
        return []
    lam = float(min(abs(x) for x in kinematics.ratio))
    if lam <= 0:
        return []
    work = dl.f_rmc * dl.distance  # [N*m] bound of integral |F| |V| dt
    pressure_distance = r.ball_diameter / (2.0 * t.rod_end_area * lam) * work  # [Pa*m]
    sliding = r.ball_diameter / 2.0 * dl.distance / lam  # [m] at the ball's surface
    details = (("sliding", sliding, "m"), ("pressure_distance", pressure_distance, "Pa*m"), ("ratio", lam, "m/rad"))
    if r.wear_rate is None:
        return [
            ComponentDriver(
                "rod_end_wear",
                pressure_distance,
                None,
                "Pa*m",
                ("mission", "profiles"),
                ("rod_end", "wear_allowance") if r.wear_allowance is not None else None,
                "sum p ds = d_k / (2 A lambda_min) F_RMC x (Archard's wear load)",
                details=details,
            )
        ]
    depth = re_.archard_wear(r.wear_rate, 1.0, pressure_distance)
    return [
        ComponentDriver(
            "rod_end_wear",
            depth,
            r.wear_allowance,
            "m",
            ("mission", "profiles"),
            ("rod_end", "wear_allowance") if r.wear_allowance is not None else None,
            "h = k sum p ds <= h_allowed, sum p ds = d_k / (2 A lambda_min) F_RMC x (Archard 1953)",
            details=details,
        )
    ]


def _housing(spec: Spec, load) -> list[ComponentDriver]:
    if load is None:
        return []
    h, m = spec.housing, _friction(spec, load)
    if h is None and m is None:
        return []  # nothing beyond the transient load itself, which the limits section states
    moment = m or 0.0
    details = (("load", load.value, "N"), ("moment", moment, "N*m"))
    if h is not None and h.section_area is not None:
        z = h.section_modulus  # without it the axial stress alone (a rod end without friction has no moment)
        sigma = hs.section_stress(load.value, moment if z else 0.0, h.section_area, z or 1.0)
        return [
            ComponentDriver(
                "housing_stress",
                h.safety_factor * sigma,
                h.yield_strength,
                "Pa",
                load.source,
                ("housing", "yield_strength") if h.yield_strength is not None else None,
                "S (F / A + M / Z) <= sigma_y (Roark 8.1: axial load and bending superposed)",
                details=(*details, ("stress", sigma, "Pa"), ("safety_factor", h.safety_factor, "-")),
            )
        ]
    return [
        ComponentDriver(
            "housing_stress",
            load.value,
            None,
            "N",
            load.source,
            None,
            "F_max with the rod end's flexural torque M = mu F d_k / 2",
            details=details,
        )
    ]


def _housing_fatigue(spec: Spec, reduction) -> list[ComponentDriver]:
    """The housing's Palmgren-Miner damage over the life from the mission's rainflow counts of the load."""
    cycles = reduction.mission.cycles if reduction is not None else None
    count = cycles.load if cycles is not None else None
    if count is None or count.width is None or not count.cells:
        return []
    h = spec.housing
    ranges = [(cell[0] + 1) * count.width for cell in count.cells]  # upper edge of each range bin: conservative
    n = [cell[2] for cell in count.cells]
    details = (("cycles", count.cycles, "-"), ("largest_range", max(ranges), "N"))
    if h is None or h.sn_range is None:
        return [
            ComponentDriver(
                "housing_fatigue",
                count.cycles,
                None,
                "-",
                ("mission", "profiles"),
                None,
                "the rainflow count of the mission's load over the life (ASTM E1049-85)",
                details=details,
            )
        ]
    stress = [r / h.section_area for r in ranges]
    damage = hs.miner_damage(n, stress, h.sn_range, h.sn_cycles, h.sn_slope)
    return [
        ComponentDriver(
            "housing_fatigue",
            damage,
            h.max_damage,
            "-",
            ("mission", "profiles"),
            ("housing", "sn_range"),
            "D = sum n_i / N(S_i), S_i = Delta F_i / A, N = N_ref (S_ref / S)^m (Basquin, Palmgren-Miner)",
            details=(*details, ("largest_stress_range", max(stress), "Pa")),
        )
    ]


def _current_per_load(spec: Spec) -> float | None:
    """c [A/N or A/(N*m)]: the phase current per output load, k / (eta K_m) (paper eq 2), or None."""
    k, m = output_ratio(spec), spec.motor
    if k is None or m is None or m.torque_constant is None:
        return None
    eta, _ = efficiency(spec)
    return k / (eta * m.torque_constant)


def _current_levels(high: float, low: float) -> tuple[float, float]:
    """The |I| levels of a load cycle from ``low`` to ``high``: through zero the current swings from 0."""
    if low < 0.0 < high:
        return max(abs(high), abs(low)), 0.0
    return max(abs(high), abs(low)), min(abs(high), abs(low))


def coolant_temperature(spec: Spec) -> float:
    """T_c [K]: power_electronics.coolant_temperature, else thermal.ambient_temperature, else 20 degC."""
    p = spec.power_electronics
    if p is not None and p.coolant_temperature is not None:
        return p.coolant_temperature
    if spec.thermal is not None and spec.thermal.ambient_temperature is not None:
        return spec.thermal.ambient_temperature
    return 293.15


def junction_model(spec: Spec):
    """The module's junction model over the mission (emaspec.physics.junction.JunctionModel), or None.

    Needs the Foster network, the motor's K_m and the transmission's ratio (paper eq 2: I = T / K_m,
    T = |F| k / eta + J |a| / k); the rotor inertia where stated.
    """
    from emaspec.physics.junction import JunctionModel

    p, m, k = spec.power_electronics, spec.motor, output_ratio(spec)
    if p is None or p.foster_resistances is None or k is None or m is None or m.torque_constant is None:
        return None
    eta, _ = efficiency(spec)
    inertia = m.rotor_inertia or 0.0
    switching = 0.0
    if p.switching_energy:
        switching = p.switching_frequency * p.switching_energy / p.current_rating
    params = ()
    if p.lifetime_model == "CoffinManson":
        params = (p.coffin_manson_coefficient, p.coffin_manson_exponent)
    return JunctionModel(
        per_load=k / (eta * m.torque_constant),
        per_accel=inertia / (k * m.torque_constant),
        v0=p.threshold_voltage or 0.0,
        r_on=p.on_resistance or 0.0,
        switching=switching,
        resistances=tuple(p.foster_resistances),
        time_constants=tuple(p.foster_time_constants),
        coolant=coolant_temperature(spec),
        model=p.lifetime_model,
        params=params,
    )


def _thermal_cycling(spec: Spec, reduction) -> list[ComponentDriver]:
    """The power modules' junction cycles over the life, from the junction-temperature history of the mission.

    The reduction streamed each flight's load and acceleration through the module (emaspec.physics.junction:
    phase current by paper eq 2, switch losses, the Foster network's exact recursion) and counted its
    reversals by rainflow over the life (each profile's count, residues joined in the mission's order),
    cycles to failure by the stated lifetime model with each cycle's dT_j, T_j mean or minimum and heating
    time. Without a Foster network (no history), the load's rainflow count as current cycles (the
    single-pulse path below).
    """
    j = getattr(reduction.mission, "junction", None) if reduction is not None else None
    p = spec.power_electronics
    if j is None or p is None:
        return single_pulse_cycling(spec, reduction)
    top = j.classes[0] if j.classes else None
    details = (
        ("cycles", j.cycles, "-"),
        ("largest_swing", top.swing if top else 0.0, "K"),
        ("largest_swing_cycles", top.cycles if top else 0.0, "-"),
        ("largest_swing_mean", top.mean if top else j.coolant, "K"),
        ("heating_time", top.heating_time if top else 0.0, "s"),
        ("highest", j.highest, "K"),
        ("coolant", j.coolant, "K"),
    )
    formula = {"CIPS2008": "CIPS 2008", "LESIT": "LESIT", "CoffinManson": "Coffin-Manson"}[j.model]
    return [
        ComponentDriver(
            "pe_cycling",
            j.damage,
            p.max_damage,
            "-",
            ("mission", "profiles"),
            ("power_electronics", "foster_resistances"),
            "D = sum n_i / N_f(dT_j,i, T_j,i, t_on,i) over the rainflow cycles of T_j(t) = T_c + sum T_i, "
            "T_i[k+1] = T_i[k] e^(-dt/tau_i) + R_i P[k] (1 - e^(-dt/tau_i)), P = V_0 I + r I^2 + f_sw E_sw I / I_r, "
            "I = (|F| k / eta + J |a| / k) / K_m",
            formula=formula,
            details=details,
            classes=tuple((c.swing, c.mean, c.cycles, c.heating_time) for c in j.classes),
        )
    ]


def single_pulse_cycling(spec: Spec, reduction) -> list[ComponentDriver]:
    """The single-pulse estimate of the junction cycles (a cross-check of the streamed history, no longer the driver).

    Each load cycle (range bin at its upper edge, mean at its bin's centre) is a swing of the
    phase current I = c |F| (paper eq 2, through the transmission) between two levels; a switch
    carrying each level (the held-load case) dissipates P(I) (V_0 I + r I^2 + switching); the junction
    swings by (P_hi - P_lo) Z_th(t_on) (the Foster network's single-pulse response at the heating
    time) from T_cool + P_lo R_th. The lifetime model gives the cycles to failure of each; Miner sums.
    """
    cycles = reduction.mission.cycles if reduction is not None else None
    count = cycles.load if cycles is not None else None
    c = _current_per_load(spec)
    if count is None or count.width is None or not count.cells or c is None:
        return []
    w = count.width
    levels = []
    for ri, mi, n in count.cells:
        half, mean = (ri + 1) * w / 2.0, (mi - 15.5) * w
        hi, lo = _current_levels(mean + half, mean - half)
        levels.append((c * hi, c * lo, n))
    largest = max(hi for hi, _, _ in levels)
    details = (("cycles", count.cycles, "-"), ("largest_current", largest, "A"))
    p = spec.power_electronics
    if p is None or p.foster_resistances is None:
        return [
            ComponentDriver(
                "pe_cycling",
                count.cycles,
                None,
                "-",
                ("mission", "profiles"),
                None,
                "the rainflow count of the mission's load over the life, as phase-current cycles I = c |F|",
                details=details,
            )
        ]
    t_on = p.heating_time
    if t_on is None:
        f = spec.mission.equivalents.sine_frequency if spec.mission else 0.45
        t_on = 0.5 / f
    cool = p.coolant_temperature
    if cool is None:
        cool = spec.thermal.ambient_temperature if spec.thermal and spec.thermal.ambient_temperature else 293.15
    z = pe.foster_impedance(p.foster_resistances, p.foster_time_constants, t_on)
    r_th = sum(p.foster_resistances)

    def losses(i: float) -> float:
        return pe.switch_losses(
            i,
            p.threshold_voltage or 0.0,
            p.on_resistance or 0.0,
            p.switching_frequency or 0.0,
            p.switching_energy or 0.0,
            p.current_rating or 1.0,
        )

    damage, swing_max = 0.0, 0.0
    for hi, lo, n in levels:
        p_hi, p_lo = losses(hi), losses(lo)
        swing = (p_hi - p_lo) * z
        t_min = cool + p_lo * r_th
        swing_max = max(swing_max, swing)
        if swing <= 0:
            continue
        if p.lifetime_model == "LESIT":
            life = pe.lesit_cycles(swing, t_min + swing / 2.0)
        elif p.lifetime_model == "CoffinManson":
            life = pe.coffin_manson_cycles(swing, p.coffin_manson_coefficient, p.coffin_manson_exponent)
        else:
            life = pe.cips08_cycles(swing, t_min, t_on)
        damage += n / life
    return [
        ComponentDriver(
            "pe_cycling",
            damage,
            p.max_damage,
            "-",
            ("mission", "profiles"),
            ("power_electronics", "foster_resistances"),
            "D = sum n_i / N_f(dT_j,i), dT_j = (P(I_hi) - P(I_lo)) Z_th(t_on), P = V_0 I + r I^2 + f_sw E_sw I / I_r",
            formula={"CIPS2008": "CIPS 2008", "LESIT": "LESIT", "CoffinManson": "Coffin-Manson"}[p.lifetime_model],
            details=(*details, ("largest_swing", swing_max, "K"), ("heating_time", t_on, "s"), ("coolant", cool, "K")),
        )
    ]


def _winding_model(spec: Spec):
    """The spec's own winding thermal model (paper eq 21-22), or None."""
    from emaspec.physics import thermal

    th = spec.thermal
    if th is None:
        return None
    if th.model == "one_body":
        return thermal.one_body(th.time_constant)
    if th.time_constant is not None:
        return thermal.two_body(th.time_constant, th.k_R, th.k_C)
    return thermal.two_body_rc(th.R1, th.R2, th.C1, th.C2)


def _coil_transient(spec: Spec, load) -> list[ComponentDriver]:
    """The winding's temperature at the end of the most severe transient (paper section 2, electric motor).

    The transient maximum load driven (T = F k / eta) for ``thermal.transient_duration`` from rest at
    the ambient: copper losses P = R I^2, I = T / K_m, through the stated thermal model,
    T_w = T_amb + R_th P s(t_d), s the model's unit step response (emaspec.physics.thermal).
    """
    from emaspec.analyses.motor import thermal_resistance, winding_limit
    from emaspec.physics import thermal

    th, m = spec.thermal, spec.motor
    if th is None or th.transient_duration is None or m is None or load is None:
        return []
    k, limit, r_th = output_ratio(spec), winding_limit(spec), thermal_resistance(spec)
    if k is None or None in (m.torque_constant, m.winding_resistance, th.ambient_temperature, r_th):
        return []
    eta, _ = efficiency(spec)
    torque = motor_phys.motor_torque(load.value, k, eta)
    losses = motor_phys.copper_losses(torque, m.torque_constant, m.winding_resistance)
    share = float(thermal.step_response(_winding_model(spec), th.transient_duration))
    rise = r_th * losses * share
    return [
        ComponentDriver(
            "coil_transient",
            rise,
            limit.value - th.ambient_temperature if limit else None,
            "K",
            load.source,
            limit.path if limit else None,
            "T_w - T_amb = R_th R I^2 s(t_d) <= T_limit - T_amb, I = T / K_m, T = F k / eta (paper eq 2, eq 21-22)",
            details=(
                ("torque", torque, "N*m"),
                ("losses", losses, "W"),
                ("duration", th.transient_duration, "s"),
                ("share", share, "-"),
                ("temperature", th.ambient_temperature + rise, "K"),
                ("ambient", th.ambient_temperature, "K"),
            ),
        )
    ]


def motor_speed_needed(spec: Spec, speed: Demand | None) -> float | None:
    """The motor speed [rad/s] the largest output speed needs (omega = V / k), or None."""
    k = output_ratio(spec)
    if speed is None or k is None:
        return None
    return speed.value / k


def _power_electronics(spec: Spec, speed: Demand | None, load) -> list[ComponentDriver]:
    p, m = spec.power_electronics, spec.motor
    out = []
    bus = p.bus_voltage if p and p.bus_voltage is not None else (m.max_voltage if m else None)
    if bus is not None:
        overshoot = p.bus_overshoot if p else 0.0
        source = ("power_electronics", "bus_voltage") if p and p.bus_voltage is not None else ("motor", "max_voltage")
        out.append(
            ComponentDriver(
                "pe_voltage",
                pe.bus_peak_voltage(bus, overshoot),
                p.breakdown_voltage if p else None,
                "V",
                source,
                ("power_electronics", "breakdown_voltage") if p and p.breakdown_voltage is not None else None,
                "U_bus (1 + o) <= V_breakdown",
                details=(("bus", bus, "V"), ("overshoot", overshoot, "-")),
            )
        )
    k = output_ratio(spec)
    if load is not None and k is not None and m is not None and m.torque_constant is not None:
        eta, _ = efficiency(spec)
        torque = motor_phys.motor_torque(load.value, k, eta)
        out.append(
            ComponentDriver(
                "pe_current",
                pe.phase_current(torque, m.torque_constant),
                p.current_rating if p else None,
                "A",
                load.source,
                ("power_electronics", "current_rating") if p and p.current_rating is not None else None,
                "I = T / K_m (paper eq 2), T = F k / eta <= I_rated",
                details=(("torque", torque, "N*m"),),
            )
        )
    w = motor_speed_needed(spec, speed)
    source = speed.source if speed is not None else None
    if w is None and m is not None and m.max_speed is not None:
        w, source = m.max_speed, ("motor", "max_speed")
    if p is not None and p.pole_pairs is not None and w is not None:
        f_e = pe.electrical_frequency(p.pole_pairs, w)
        out.append(
            ComponentDriver(
                "pe_frequency",
                p.min_frequency_ratio * f_e,
                p.switching_frequency,
                "Hz",
                source,
                ("power_electronics", "switching_frequency") if p.switching_frequency is not None else None,
                "r f_e <= f_sw, f_e = p omega / (2 pi)",
                details=(("electrical_frequency", f_e, "Hz"), ("motor_speed", w, "rad/s")),
            )
        )
    return out


def analyse_components(spec: Spec, dynamics=None, kinematics=None, reduction=None) -> ComponentsResult | None:
    """Every component driver the spec lets emaspec derive; None where there is none.

    ``reduction`` (an emaspec.reduced.ReducedDocument) adds the housing's fatigue from the mission's
    rainflow counts of the load (check --deep, render with the mission).
    """
    speed = required_speed(spec, dynamics, kinematics)
    load = transient_load(spec, kinematics)
    drivers: list[ComponentDriver] = []
    if spec.actuator.motion == "linear":
        drivers += _screw(spec, speed, load)
        drivers += _rod_end(spec, load, kinematics)
        drivers += _housing(spec, load)
        drivers += _rod_end_wear(spec, kinematics, reduction)
        drivers += _housing_fatigue(spec, reduction)
    drivers += _power_electronics(spec, speed, load)
    drivers += _thermal_cycling(spec, reduction)
    drivers += _coil_transient(spec, load)
    drivers = [d for d in drivers if math.isfinite(d.demand)]
    return ComponentsResult(tuple(drivers)) if drivers else None
