"""Spec + drivers -> architecture indications (paper 4.5): power figures, technology, inertia, Van de Straete.

The actuator-level figures come from the most severe source the spec has: the stated
actuator limits, the kinematics-derived actuator drivers, and the dynamic drivers when
they are stated at the actuator; each figure keeps the path of its source.

Technology selection (fig 18): for each reducer technology and ratio N in its range,
the motor must give the load torque plus the torque to accelerate its own rotor,
T >= F k + J(T) a / k with k = lead/(2 pi N) (or 1/N), and reach w = V/k; the rotor
inertia, speed and mass of a motor of peak torque T follow the scaling laws from a
reference motor. A technology is feasible where some ratio meets both; its lightest
motor is the one of least torque. The suitable technology is the simplest (the first
of the table) whose lightest motor is within 1 % of the lightest of all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from emaspec.physics import architecture as arch
from emaspec.spec.model import Spec

RATIO_POINTS = 400  # log-spaced ratios a technology (fig 18; the figures are refined off the grid)
RATIO_TOL = 1e-12  # of the log ratio, for the feasible range's ends and the lightest motor


@dataclass(frozen=True)
class Figure:
    """An actuator-level figure [SI] and the requirement it comes from."""

    value: float
    source: str


@dataclass(frozen=True)
class Technology:
    """One reducer technology over its ratios: feasibility and the lightest motor."""

    name: str
    min_ratio: float
    max_ratio: float
    feasible: tuple[float, float] | None  # [lo, hi] ratios meeting torque and speed
    ratio: float | None  # of the lightest motor
    motor_torque: float | None  # [N*m]
    motor_speed: float | None  # the scaled motor's max speed [rad/s]
    motor_mass: float | None  # [kg]
    motor_inertia: float | None  # [kg*m^2]
    # data for fig 18, over RATIO_POINTS ratios: needed torque [N*m], motor speed [rad/s], mass [kg]
    ratios: np.ndarray
    torque_needed: np.ndarray
    speed_needed: np.ndarray
    mass: np.ndarray
    ok: np.ndarray


@dataclass(frozen=True)
class InertiaShare:
    """The share of the motor's peak torque spent on its own rotor at the chosen ratio [-]."""

    share: float
    ratio: float
    ratio_source: str
    motor_torque: float  # [N*m]
    inertial_torque: float  # [N*m]
    motor_source: str  # "spec motor" or "scaled reference motor"


@dataclass(frozen=True)
class VanDeStraete:
    """Feasible transmission ratios of the spec's motor over the severe points (paper eq 19)."""

    n_star_range: tuple[float, float] | None  # [sqrt(kg*m^2)]
    ratio_range: tuple[float, float] | None  # N = n* / sqrt(J_m) [-]
    best_ratio: float | None  # least peak motor torque within the range
    best_torque: float | None  # [N*m]
    points: int


@dataclass(frozen=True)
class ArchitectureResult:
    force: Figure
    speed: Figure
    acceleration: Figure | None
    output_per_rev: float  # screw lead [m/rev], or 2 pi rad/rev for a rotary actuator
    peak_power: float  # [W]
    power_rate: float | None  # [W/s]
    technologies: tuple[Technology, ...]
    suitable: str | None
    inertia: InertiaShare | None
    van_de_straete: VanDeStraete | None
    # fig 20: the motor family along the scaling law, power and power rate [W, W/s]
    family_power: np.ndarray
    family_power_rate: np.ndarray


def _largest(items: list[tuple[float | None, str]]) -> Figure | None:
    found = [(v, s) for v, s in items if v is not None and math.isfinite(v)]
    if not found:
        return None
    value, source = max(found, key=lambda x: x[0])
    return Figure(value, source)


def actuator_figures(spec: Spec, dynamics=None, kinematics=None) -> tuple[Figure | None, Figure | None, Figure | None]:
    """(F_max, V_max, A_max) at the actuator, each the largest of the sources the spec has."""
    limits = spec.limits.actuator if spec.limits and spec.limits.actuator else None
    kin = {d.name: d for d in kinematics.drivers} if kinematics else {}
    forces = [(limits.max_load if limits else None, "limits.actuator.max_load")]
    speeds = [(limits.max_speed if limits else None, "limits.actuator.max_speed")]
    accels = [(limits.max_acceleration if limits else None, "limits.actuator.max_acceleration")]
    for name, bucket in (
        ("actuator_max_force", forces),
        ("actuator_max_speed", speeds),
        ("actuator_max_acceleration", accels),
    ):
        if name in kin:
            bucket.append((kin[name].value, kin[name].governed_by))
    if dynamics is not None and spec.dynamics.at == "actuator":
        if dynamics.max_speed:
            speeds.append((dynamics.max_speed.value, dynamics.max_speed.governed_by))
        if dynamics.max_acceleration:
            accels.append((dynamics.max_acceleration.value, dynamics.max_acceleration.governed_by))
    return _largest(forces), _largest(speeds), _largest(accels)


def _lead(spec: Spec) -> float:
    """Output per motor-side revolution of the screw [m/rev] (rotary: 2 pi rad/rev)."""
    if spec.actuator.motion == "rotary":
        return 2 * math.pi
    if spec.architecture.screw_pitch:
        return spec.architecture.screw_pitch
    if spec.transmission and spec.transmission.screw_pitch:
        return spec.transmission.screw_pitch
    return 0.005  # paper 4.5.1: "a nut-screw pitch value of 5 mm"


def _technology(ref, name, lo, hi, force, speed, accel, lead) -> Technology:
    """The technology over its ratios: the grid for fig 18, its figures refined off the grid.

    The feasible ratios' ends are found by bisection on the margin (physics.architecture
    .ratio_margin) between the grid's last feasible and first infeasible ratio; the
    lightest motor by golden-section search of the torque over the grid's best cell, its
    ends compared too (the optimum often sits on the speed limit, an end of the feasible
    range): both to RATIO_TOL, so the figures do not depend on the grid.
    """
    ratios = np.geomspace(lo, hi, RATIO_POINTS) if hi > lo else np.array([lo])
    k = lead / (2 * math.pi * ratios)  # output per motor radian
    load_torque = force * k
    motor_speed = speed / k
    motor_accel = accel / k
    # Python floats, not numpy scalars, into the bisection: the same IEEE arithmetic, faster
    pairs = zip(load_torque.tolist(), motor_accel.tolist(), strict=True)
    needed = np.array([arch.motor_torque_needed(ref, t, a) for t, a in pairs])
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(needed) & (ref.speed_at(np.where(np.isfinite(needed), needed, 1.0)) >= motor_speed)
    mass = np.where(np.isfinite(needed), ref.mass_at(np.where(np.isfinite(needed), needed, 1.0)), np.inf)

    def per_rad(x: float) -> float:  # output per motor radian at log ratio x
        return lead / (2 * math.pi * math.exp(x))

    def margin(x: float) -> float:
        kk = per_rad(x)
        return arch.ratio_margin(ref, force * kk, accel / kk, speed / kk)

    def torque(x: float) -> float:
        kk = per_rad(x)
        return arch.motor_torque_needed(ref, force * kk, accel / kk)

    def ok_at(x: float) -> bool:
        return margin(x) >= 0

    logs = np.log(ratios)
    idx = np.flatnonzero(ok)
    if idx.size:
        first, last = logs[idx[0]], logs[idx[-1]]
        i = int(idx[np.argmin(needed[idx])])
        cell = (logs[max(i - 1, 0)], logs[min(i + 1, len(logs) - 1)])
    else:  # none on the grid: a feasible window narrower than its cells, where the margin peaks
        first = last = arch.golden_minimum(lambda x: -margin(x), logs[0], logs[-1], RATIO_TOL)
        if not ok_at(first):
            return Technology(name, lo, hi, None, None, None, None, None, None, ratios, needed, motor_speed, mass, ok)
        cell = (logs[0], logs[-1])
    below = logs[max(int(np.searchsorted(logs, first)) - 1, 0)]
    above = logs[min(int(np.searchsorted(logs, last, "right")), len(logs) - 1)]
    x_lo = logs[0] if ok_at(logs[0]) else arch.bisect_edge(ok_at, first, below, RATIO_TOL)
    x_hi = logs[-1] if ok_at(logs[-1]) else arch.bisect_edge(ok_at, last, above, RATIO_TOL)
    cell = (max(cell[0], x_lo), min(cell[1], x_hi))
    return _refined(name, lo, hi, x_lo, x_hi, cell, margin, torque, ref, ratios, needed, motor_speed, mass, ok)


def _refined(name, lo, hi, x_lo, x_hi, cell, margin, torque, ref, ratios, needed, motor_speed, mass, ok):
    """The technology with its feasible range [x_lo, x_hi] (log ratios) and the least torque over ``cell``."""
    best = arch.golden_minimum(torque, cell[0], cell[1], RATIO_TOL)
    best = min((best, x_lo, x_hi), key=lambda x: torque(x) if margin(x) >= 0 else math.inf)
    t = torque(best)
    return Technology(
        name,
        lo,
        hi,
        (math.exp(x_lo), math.exp(x_hi)),
        math.exp(best),
        t,
        float(ref.speed_at(t)),
        float(ref.mass_at(t)),
        float(ref.inertia_at(t)),
        ratios,
        needed,
        motor_speed,
        mass,
        ok,
    )


def analyse_architecture(spec: Spec, dynamics=None, kinematics=None, points=None) -> ArchitectureResult | None:
    """Architecture indications, or None where the spec has no actuator force and speed.

    ``points``: (a, F, V) arrays of the mission's severe points (from a reduction); without
    them the drivers' single point (A_max, F_max, V_max) is used for Van de Straete.
    """
    force, speed, accel = actuator_figures(spec, dynamics, kinematics)
    if force is None or speed is None:
        return None
    a = accel.value if accel else 0.0
    m = spec.architecture.reference_motor
    ref = arch.ReferenceMotor(m.peak_torque, m.rotor_inertia, m.max_speed, m.mass)
    lead = _lead(spec)
    techs = tuple(
        _technology(ref, r.name, r.min_ratio, r.max_ratio, force.value, speed.value, a, lead)
        for r in spec.architecture.reducers
    )
    masses = [t.motor_mass for t in techs if t.motor_mass is not None]
    suitable = None
    if masses:
        lightest = min(masses)
        suitable = next(t.name for t in techs if t.motor_mass is not None and t.motor_mass <= lightest * 1.01)
    torque = np.geomspace(ref.torque / 100, ref.torque * 100, 200)
    return ArchitectureResult(
        force=force,
        speed=speed,
        acceleration=accel,
        output_per_rev=lead,
        peak_power=arch.peak_power(force.value, speed.value),
        power_rate=arch.power_rate(a, force.value) if accel else None,
        technologies=techs,
        suitable=suitable,
        inertia=_inertia_share(spec, techs, suitable, ref, force.value, a, lead),
        van_de_straete=_van_de_straete(spec, force.value, speed.value, a, lead, points),
        family_power=torque * ref.speed_at(torque),
        family_power_rate=torque**2 / ref.inertia_at(torque),
    )


def _inertia_share(spec, techs, suitable, ref, force, accel, lead) -> InertiaShare | None:
    """At the spec's reducer ratio (or the suitable technology's), with the spec's motor (or the scaled one)."""
    t = spec.transmission
    if t and t.reducer_ratio:
        ratio, source = t.reducer_ratio, "transmission.reducer_ratio"
    else:
        best = next((x for x in techs if x.name == suitable), None)
        if best is None:
            return None
        ratio, source = best.ratio, f"lightest {suitable} motor"
    k = lead / (2 * math.pi * ratio)
    motor = spec.motor
    if motor and motor.rotor_inertia and motor.peak_torque:
        inertia, peak, which = motor.rotor_inertia, motor.peak_torque, "spec motor"
    else:
        peak = arch.motor_torque_needed(ref, force * k, accel / k)
        if not math.isfinite(peak):
            return None
        inertia, which = float(ref.inertia_at(peak)), "scaled reference motor"
    inertial = inertia * accel / k
    return InertiaShare(inertial / peak, ratio, source, peak, inertial, which)


def _van_de_straete(spec, force, speed, accel, lead, points) -> VanDeStraete | None:
    motor = spec.motor
    if not (motor and motor.peak_torque and motor.rotor_inertia and motor.max_speed):
        return None
    j = motor.rotor_inertia
    # eq 19 in output units: n* = sqrt(J) N with the screw's k = lead/(2 pi N): a and V at the
    # motor are a/k, V/k, so the load seen by eq 19 is F k / 1 -> use motor-side rad per output unit
    per = 2 * math.pi / lead  # motor radians per output unit at N = 1
    if points is None:
        a_arr, f_arr, v_arr = np.array([accel]), np.array([force]), np.array([speed])
    else:
        a_arr, f_arr, v_arr = (np.asarray(x, dtype=float) for x in points)
    # the transmission's losses (the paper neglects them): the motor drives the load through
    # the screw and reducer with F k / eta where F V >= 0 (power to the load, holding
    # included), and is driven back by it with F k eta where F V < 0; eta = 1 unless stated
    from emaspec.analyses.motor import efficiency

    eta, _ = efficiency(spec)
    f_arr = np.where(f_arr * v_arr >= 0, f_arr / eta, f_arr * eta)
    t_star = motor.peak_torque / math.sqrt(j)
    w_star = math.sqrt(j) * motor.max_speed
    lo, hi = arch.feasible_range(a_arr * per, f_arr / per, v_arr * per, t_star, w_star)
    if math.isnan(lo):
        return VanDeStraete(None, None, None, None, a_arr.size)
    n_lo, n_hi = lo / math.sqrt(j), hi / math.sqrt(j)
    if not math.isfinite(n_hi):
        # no point moves (a record whose position stays put: no speed, no acceleration): every
        # ratio above lo holds the loads, and the torque F/N only falls as N grows, so there is
        # no least-torque ratio to give (a search would evaluate inf * 0)
        return VanDeStraete((lo, hi), (n_lo, n_hi), None, None, a_arr.size)
    best, torque = arch.min_peak_torque_ratio(a_arr * per, f_arr / per, j, max(n_lo, 1e-9), n_hi)
    return VanDeStraete((lo, hi), (n_lo, n_hi), best, torque, a_arr.size)


def severe_points_van_de_straete(spec: Spec, a, f, v) -> VanDeStraete | None:
    """The spec motor's feasible ratios (eq 19) over severe points (a, F, V) of a mission, or None without a motor."""
    return _van_de_straete(spec, 0.0, 0.0, 0.0, _lead(spec), (a, f, v))
