"""EMA-DYN rules: the dynamic requirements against each other and against the model (paper 4.1)."""

from __future__ import annotations

import math
from collections.abc import Iterator

from emaspec.analyses.constraints import parse_path
from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule


class DampingBreaksBound(Rule):
    """The spec's damping breaks a requirement that bounds the damping (an overshoot limit).

    Why: the second-order model's overshoot depends on the damping alone,
    exp(-pi xi / sqrt(1 - xi^2)); a damping of 0.7 gives 4.6 %, so a 3 % limit cannot
    be met. The message names the requirement and the least damping that meets it.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics:
          damping: 0.7
          steps:
            - {from: 0 mm, to: 1 mm, response_time: 0.2 s, overshoot: 3 %}
    """

    code, name, level, stage = "EMA-DYN-001", "dynamics.damping-breaks-bound", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        result = ctx.dynamics()
        for b in result.damping_breaks if result else ():
            c = b.constraint
            yield self.at(
                ctx,
                ("dynamics", "damping"),
                f"damping {result.damping.value:g} gives {ctx.show(c.source, b.value)} overshoot, above the "
                f"{ctx.show(c.source, b.limit)} of {c.path} ({ctx.where(c.source)}); "
                f"it needs damping >= {b.needed:.4f}",
                value=b.value,
                limit=b.limit,
                unit="-",
            )


class Conflict(Rule):
    """No second-order model meets the dynamic requirements together.

    Why: the requirements contradict each other (e.g. a phase lag that needs a high
    natural frequency and a gain attenuation that needs a low one, or an overshoot
    limit that needs more damping than the other bounds allow); no actuator can meet
    them. The message names every requirement of the conflict with its location; each
    of them takes part (removing any one lifts it).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics:
          harmonic:
            amplitude: 1 mm
            bands:
              - {from: 0 Hz, to: 2 Hz, phase: {min: -10 deg}}
              - {from: 3 Hz, to: 4 Hz, gain: {max: -6 dB}}
    """

    code, name, level, stage = "EMA-DYN-002", "dynamics.conflict", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        result = ctx.dynamics()
        if not result or not result.conflict:
            return
        names = "; ".join(f"{c.path} {_stated(ctx, c.source)} ({ctx.where(c.source)})" for c in result.conflict)
        if result.damping_given:
            yield self.at(
                ctx,
                ("dynamics", "damping"),
                f"at damping {result.damping.value:g}, no natural frequency meets together: {names}",
            )
        else:
            yield self.at(
                ctx, result.conflict[0].source, f"no second-order model (damping 0.02-3) meets together: {names}"
            )


class DampingDerived(Rule):
    """The spec gives no damping and 0.7, the paper's choice, is not feasible: another was derived.

    Why: the paper takes xi = 0.7 for the least response time; where a requirement
    forbids it, the nearest feasible damping is used and the requirement that moved it
    is named, so the reader knows the model's damping is not a free choice.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics:
          steps:
            - {from: 0 mm, to: 1 mm, response_time: 0.2 s, overshoot: 2 %}
    """

    code, name, level, stage = "EMA-DYN-003", "dynamics.damping-derived", "info", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        result = ctx.dynamics()
        if not result or result.damping_given or not result.damping or result.damping.governed_by == "assumption":
            return
        d = result.damping
        yield self.at(
            ctx,
            parse_path(d.governed_by),
            f"damping derived as {d.value:.4f}: 0.7 (paper 4.1.1) would break {d.governed_by}",
            value=d.value,
            limit=0.7,
            unit="-",
        )


class MotorSaturation(Rule):
    """A harmonic point beyond the motor's current or voltage limit (paper eq 2-4).

    Why: past K_m I_max / (J w^2) or U_max / (K_m w) the actuator no longer responds
    linearly, so the Bode requirements are at risk (warning); past 4/pi of those (eq 4,
    the fully saturated response) it cannot reach the amplitude at all (error). The
    limits are reflected to the output through the screw lead and reducer ratio.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: rotary}
        motor: {torque_constant: 0.1 N*m/A, max_current: 1 A, rotor_inertia: 1e-3 kg*m^2, max_voltage: 270 V}
        dynamics:
          harmonic:
            amplitude: 10 deg
            bands:
              - {from: 0 Hz, to: 5 Hz, gain: {min: -3 dB}}
    """

    code, name, level, stage = "EMA-DYN-004", "dynamics.motor-saturation", "warning", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        result = ctx.dynamics()
        motor = result.motor if result else None
        if not motor or not motor.margins:
            return
        worst: dict[int, tuple[float, str, float]] = {}
        for m in motor.margins:
            for margin, what in ((m.current_linear, "current (eq 2)"), (m.voltage_linear, "voltage (eq 3)")):
                if margin < worst.get(m.band, (0.0,))[0]:
                    worst[m.band] = (margin, what, m.omega)
        for band, (margin, what, omega) in sorted(worst.items()):
            nonlinear = min(
                (x.current_nonlinear, x.voltage_nonlinear) for x in motor.margins if x.band == band and x.omega == omega
            )
            level = "error" if min(nonlinear) < 0 else "warning"
            reach = "beyond even the saturated 4/pi bound (eq 4)" if level == "error" else "the response saturates"
            path = ("dynamics", "harmonic", "bands", band)
            finding = self.at(
                ctx,
                path,
                f"{ctx.name(path)}: at {ctx.show((*path, 'to'), omega / (2 * math.pi))} the amplitude is "
                f"{-margin * 100:.0f} % above the motor's {what} limit: {reach}",
                value=1.0,
                limit=1.0 + margin,
                unit="-",
            )
            yield Finding(**{**finding.__dict__, "level": level})


class LimitsBelowDrivers(Rule):
    """A stated max speed or acceleration is below what the dynamic requirements need.

    Why: the steps and the harmonic table need at least the paper's speed and
    acceleration bounds (eq 8-11); a transient limit stated lower in the same frame
    contradicts them.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_speed: 10 mm/s}
        dynamics:
          steps:
            - {from: 0 mm, to: 30 mm, response_time: 0.8 s}
    """

    code, name, level, stage = "EMA-DYN-005", "dynamics.limits-below-drivers", "warning", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        result = ctx.dynamics()
        if not result or not ctx.spec.limits:
            return
        frame = getattr(ctx.spec.limits, ctx.spec.dynamics.at)
        if not frame:
            return
        for key, driver in (("max_speed", result.max_speed), ("max_acceleration", result.max_acceleration)):
            stated = getattr(frame, key)
            if driver and stated is not None and stated < driver.value * (1 - 1e-9):
                path = ("limits", ctx.spec.dynamics.at, key)
                yield self.at(
                    ctx,
                    path,
                    f"{ctx.name(path)} {ctx.show(path, stated)} is below the {ctx.show(path, driver.value)} "
                    f"that {driver.governed_by} needs ({driver.equation})",
                    value=stated,
                    limit=driver.value,
                    unit=driver.unit,
                )


class ModelLimitFactor(Rule):
    """The saturated model misses a requirement at the paper's speed and acceleration bounds (``--deep``).

    Why: the bounds of eq 10 and 11 assume an ideal bang-bang motion (figs 10, 11); the
    saturated second-order model of fig 7 brakes later and overshoots. Its pass region
    over (V, A) is not monotone along a common factor (a larger speed limit makes a large
    step overshoot more), so it is mapped, and the finding gives the least pair of limits
    that meets every requirement by the least max(V/V_p, A/A_p), both factors, and the
    requirement that bounds each side. Where a step requirement is met only by the
    unsaturated loop (an overshoot limit at the linear model's own), no pair of limits
    meets it: the finding (a warning then) names the step and the speed and acceleration
    the loop needs to stay linear on it.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics:
          damping: 0.7
          steps:
            - {from: 0 mm, to: 1 mm, response_time: 0.15 s, overshoot: 9 %}
    """

    code, name, level, stage = "EMA-DYN-006", "dynamics.model-limit-factor", "info", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        v = ctx.verification()
        if not v or v.unresolved or v.failing_unsaturated:
            return
        result = ctx.dynamics()
        unit = result.position_unit
        for lin in v.linear_only:
            finding = self.at(
                ctx,
                parse_path(lin.path),
                f"no pair of speed and acceleration limits meets {lin.path}: the saturated model meets it only "
                f"where it never saturates on that step (V >= {ctx.show(None, lin.speed, f'{unit}/s')} against "
                f"the paper's {ctx.show(None, result.max_speed.value, f'{unit}/s')}, "
                f"A >= {ctx.show(None, lin.acceleration, f'{unit}/s^2')})",
                value=lin.speed,
                limit=result.max_speed.value,
                unit=f"{unit}/s",
            )
            yield Finding(**{**finding.__dict__, "level": "warning"})
        if v.passed or v.limits is None:
            return
        failed = next(c for c in v.checks if not c.passed)
        p = v.limits
        yield self.at(
            ctx,
            parse_path(failed.path),
            f"with the paper's speed and acceleration bounds the saturated model misses {failed.path} "
            f"({_simulated(ctx, failed)}); the least limits that meet every requirement "
            f"(least max(V/V_p, A/A_p)) are V = {ctx.show(None, p.speed, f'{unit}/s')} "
            f"({p.speed_factor:.3g} V_p, bounded by {p.speed_bounded_by}) and "
            f"A = {ctx.show(None, p.acceleration, f'{unit}/s^2')} ({p.acceleration_factor:.3g} A_p, "
            f"bounded by {p.acceleration_bounded_by})",
            value=p.factor,
            limit=1.0,
            unit="-",
        )


class Unverifiable(Rule):
    """A requirement the time-domain verification cannot confirm (``--deep``).

    Why: with fewer than 20 samples a period, or wn * dt above 0.2, the simulated gain,
    phase and response time are not accurate enough to judge a requirement: raise
    ``dynamics.verification.sample_rate``. And a requirement the saturated model misses
    even where it never saturates (the linear loop, limits out of reach) is met by the
    linear model only on paper, within the simulation's accuracy: the finding names it.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics:
          verification: {sample_rate: 100 Hz}
          harmonic:
            amplitude: 1 mm
            bands:
              - {from: 0 Hz, to: 20 Hz, gain: {min: -3 dB}}
    """

    code, name, level, stage = "EMA-DYN-007", "dynamics.unverifiable", "error", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        v = ctx.verification()
        for u in v.unresolved if v else ():
            yield self.at(ctx, u.path, u.message)
        for c in v.failing_unsaturated if v else ():
            yield self.at(
                ctx,
                parse_path(c.path),
                f"the saturated model misses {c.path} even where it never saturates (the linear loop): "
                f"{_simulated(ctx, c)}",
                value=c.simulated,
                limit=c.limit,
            )


def _stated(ctx: CheckContext, path: tuple) -> str:
    """A requirement as the spec states it: ``-75 deg over 0 Hz to 7 Hz``, ``0.12 s``."""
    text = ctx.stated(path)
    if "bands" in path:
        band = path[: path.index("bands") + 2]
        text += f" over {ctx.stated((*band, 'from'))} to {ctx.stated((*band, 'to'))}"
    return text


def _simulated(ctx: CheckContext, c) -> str:
    """What the simulation gave against the limit, both in the spec's units (and at which frequency)."""
    path = parse_path(c.path)
    at = f" at {ctx.show((*path[:4], 'to'), c.frequency)}" if c.frequency is not None else ""
    return f"{ctx.show(path, c.simulated)} against {ctx.show(path, c.limit)}{at}"


class StatedLimitsMiss(Rule):
    """The spec's stated speed and acceleration limits, as the saturated model's, miss a requirement (``--deep``).

    Why: the document never makes normative a value its own verification fails. With the
    stated ``max_speed`` and ``max_acceleration`` (in the frame of ``dynamics.at``) as its
    limits the saturated model (paper fig 7) misses a dynamic requirement, strictly (no
    tolerance of the simulation), so the document raises them to the least pair at or
    above them (and above the verified least pair and the hinge's limits through the
    kinematics) with which the model meets every dynamic requirement strictly, and says so
    in its transient limits; the mission filter (paper 4.2.1) takes the same pair, the specified
    actuator's. A warning: the requirement the aircraft maker wrote is not the one the supplier
    receives. The message names the stated values, the raised ones and the requirement missed.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_speed: 2 mm/s, max_acceleration: 1 m/s^2}
        dynamics:
          steps:
            - {from: 0 mm, to: 1 mm, response_time: 0.2 s, overshoot: 5 %}
    """

    code, name, level, stage = "EMA-DYN-008", "dynamics.stated-limits-miss", "warning", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        v = ctx.verification()
        if not v or not v.stated_checks:
            return
        missed = next((c for c in v.stated_checks if not c.strict), None)
        if missed is None:
            return
        at = ctx.spec.dynamics.at
        speed_path, accel_path = ("limits", at, "max_speed"), ("limits", at, "max_acceleration")
        stated = f"{ctx.show(speed_path, v.stated[0])} and {ctx.show(accel_path, v.stated[1])}"
        yield self.at(
            ctx,
            speed_path,
            f"with the stated limits.{at} max_speed and max_acceleration ({stated}) as its limits the saturated "
            f"model misses {missed.path} ({ctx.where(parse_path(missed.path))}: {_simulated(ctx, missed)}); "
            f"{_raised(ctx, v, speed_path, accel_path)}",
            value=missed.simulated,
            limit=missed.limit,
            unit={"response_time": "s", "phase": "rad"}.get(missed.quantity, "-"),
        )


def _raised(ctx: CheckContext, v, speed_path: tuple, accel_path: tuple) -> str:
    """What the document states instead (emaspec.analyses.verification.document_limits), which the mission
    filter takes too."""
    from emaspec.analyses.verification import document_limits

    if v.limits is None:
        return "no pair of limits meets every requirement (the linear loop only): the mission filter takes no limit"
    found = document_limits(ctx.spec, ctx.dynamics(), v, ctx.kinematics())
    least = f"{ctx.show(speed_path, v.limits.speed)} and {ctx.show(accel_path, v.limits.acceleration)}"
    if found is None:
        return f"no pair at or above them meets every requirement; the mission filter takes the verified {least}"
    raised = f"{ctx.show(speed_path, found[0])} and {ctx.show(accel_path, found[1])}"
    return f"the document and the mission filter raise them to {raised} (the verified least pair is {least})"
