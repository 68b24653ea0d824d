"""EMA-KIN rules: the mechanism over the hinge range, and hinge against actuator requirements (paper 4.3)."""

from __future__ import annotations

from collections.abc import Iterator

from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule


def _mech(ctx: CheckContext) -> tuple:
    return ("kinematics", ctx.spec.kinematics.mechanism)


def _angle(ctx: CheckContext, x: float) -> str:
    """A deflection [rad] in the unit of the hinge range (or the spec's angles)."""
    rng = ctx.kinematics().range_source if ctx.spec.kinematics else None
    return ctx.show((*rng, 0), x) if rng else ctx.show(None, x, "rad")


class MotionMismatch(Rule):
    """The mechanism does not fit the actuator's motion.

    Why: a 3-bar mechanism is driven by a linear actuator (its length), a 4-bar or a
    fixed ratio by a rotary one (its shaft angle); the other way round every actuator
    figure would be in the wrong unit.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: rotary}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
    """

    code, name, level = "EMA-KIN-001", "kinematics.motion-mismatch", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        k = ctx.spec.kinematics
        if k is None:
            return
        needs = "linear" if k.mechanism == "three_bar" else "rotary"
        if ctx.spec.actuator.motion != needs:
            yield self.at(
                ctx,
                _mech(ctx),
                f"{k.mechanism} needs a {needs} actuator; actuator.motion is "
                f"{ctx.spec.actuator.motion} ({ctx.where(('actuator', 'motion'))})",
            )


class CannotAssemble(Rule):
    """The mechanism cannot assemble somewhere in its hinge range.

    Why: the links cannot close the loop there (a 4-bar whose coupler is too short or
    too long for that position, or a 3-bar whose rod end meets the airframe pivot); the
    surface cannot reach that deflection.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Elevator, motion: rotary}
        kinematics:
          four_bar:
            hinge_range: [-30 deg, 30 deg]
            crank: 50 mm
            coupler: 60 mm
            rocker: 50 mm
            ground: 200 mm
            crank_angle: 0 deg
    """

    code, name, level, stage = "EMA-KIN-002", "kinematics.cannot-assemble", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        k = ctx.kinematics()
        if k and k.unassembled is not None:
            yield self.at(
                ctx,
                _mech(ctx),
                f"the {k.kind} mechanism cannot assemble at a deflection of "
                f"{_angle(ctx, k.unassembled)} (range from {ctx.where(k.range_source)})",
            )


class DeadPoint(Rule):
    """The mechanism passes a dead point (the reduction ratio vanishes) inside its hinge range.

    Why: at a dead point lam = dL/dbeta = 0 (actuator and arm aligned, or a 4-bar toggle):
    the actuator force F = T/lam is unbounded and the surface's motion is lost.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        kinematics:
          three_bar: {hinge_range: [-30 deg, 30 deg], arm: 80 mm, arm_angle: 180 deg, actuator_pivot: [-350 mm, 0 mm]}
    """

    code, name, level, stage = "EMA-KIN-003", "kinematics.dead-point", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        k = ctx.kinematics()
        if k and k.dead_point is not None:
            yield self.at(
                ctx,
                k.range_source,
                f"the reduction ratio vanishes (dead point) at {_angle(ctx, k.dead_point)}, inside the hinge range",
            )


class TransmissionAngle(Rule):
    """The transmission angle falls under ``kinematics.min_transmission_angle`` (default 30 deg).

    Why: near 0 the mechanism approaches a dead point: a small part of the actuator's
    force moves the surface, the rest loads the bearings, and tolerances grow.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 150 deg, actuator_pivot: [-350 mm, 40 mm]}
    """

    code, name, level, stage = "EMA-KIN-004", "kinematics.transmission-angle", "warning", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        k = ctx.kinematics()
        limit = ctx.spec.kinematics.min_transmission_angle if ctx.spec.kinematics else 0.0
        if k and k.dead_point is None and k.min_transmission and k.min_transmission[0] < limit:
            angle, at = k.min_transmission
            minimum = ("kinematics", "min_transmission_angle")
            yield self.at(
                ctx,
                k.range_source,
                f"transmission angle {ctx.show(minimum, angle)} at {_angle(ctx, at)}, under the "
                f"{ctx.show(minimum, limit)} of {ctx.name(minimum)}",
                value=angle,
                limit=limit,
                unit="rad",
            )


class SimplifiedError(Rule):
    """The paper's simplified ratio lam ~ R sin(beta_i - beta) (eq 15-16) errs beyond its tolerance.

    Why: the simplification neglects the actuator's own rotation; it holds for a long
    actuator and a small range. Beyond ``kinematics.simplified_tolerance`` (default 5 %
    of the largest ratio) use the exact form, which emaspec does anyway.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Spoiler, motion: linear}
        kinematics:
          three_bar: {hinge_range: [-30 deg, 40 deg], arm: 100 mm, arm_angle: 90 deg, actuator_pivot: [-200 mm, 0 mm]}
    """

    code, name, level, stage = "EMA-KIN-005", "kinematics.simplified-error", "warning", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        k = ctx.kinematics()
        tol = ctx.spec.kinematics.simplified_tolerance if ctx.spec.kinematics else 1.0
        if k and k.simplified_error and k.simplified_error[0] > tol:
            err, at = k.simplified_error
            tolerance = ("kinematics", "simplified_tolerance")
            yield self.at(
                ctx,
                _mech(ctx),
                f"the simplified ratio (eq 15-16) errs by {ctx.show(tolerance, err)} at {_angle(ctx, at)}, "
                f"above the {ctx.show(tolerance, tol)} of {ctx.name(tolerance)}; the exact geometry is used",
                value=err,
                limit=tol,
                unit="-",
            )


class StrokeOutsideTravel(Rule):
    """The actuator stroke the hinge range needs lies outside ``limits.actuator.travel``.

    Why: travel is the actuator's output range about its position at zero deflection; the
    mechanism needs L(beta) - L(0) over the whole hinge range inside it.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [-20 mm, 20 mm]}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
    """

    code, name, level, stage = "EMA-KIN-006", "kinematics.stroke-outside-travel", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        k = ctx.kinematics()
        limits = ctx.spec.limits and ctx.spec.limits.actuator
        if not k or k.drivers == () or not limits or not limits.travel:
            return
        import numpy as np

        zero = float(np.interp(0.0, k.beta, k.output)) if k.beta[0] <= 0.0 <= k.beta[-1] else float(k.output[0])
        low, high = float(k.output.min()) - zero, float(k.output.max()) - zero
        t_low, t_high = limits.travel
        if low < t_low or high > t_high:
            travel = ("limits", "actuator", "travel")
            yield self.at(
                ctx,
                travel,
                f"the hinge range ({ctx.where(k.range_source)}) needs the actuator from "
                f"{ctx.show((*travel, 0), low)} to {ctx.show((*travel, 1), high)} about its zero-deflection "
                f"position, outside {ctx.name(travel)} {ctx.range(travel, t_low, t_high)}",
                value=high if high > t_high else low,
                limit=t_high if high > t_high else t_low,
                unit=k.unit,
            )


class HingeTravelOutsideRange(Rule):
    """``limits.hinge.travel`` reaches beyond the mechanism's hinge range.

    Why: the kinematics is only known (and checked) over its hinge range; a travel beyond
    it is a deflection no actuator figure covers.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          hinge: {travel: [-30 deg, 20 deg]}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
    """

    code, name, level = "EMA-KIN-007", "kinematics.hinge-travel-outside-range", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        k, limits = ctx.spec.kinematics, ctx.spec.limits
        travel = limits and limits.hinge and limits.hinge.travel
        mech = getattr(k, k.mechanism) if k else None
        rng = getattr(mech, "hinge_range", None)
        if travel and rng and (travel[0] < rng[0] - 1e-12 or travel[1] > rng[1] + 1e-12):
            path, range_path = ("limits", "hinge", "travel"), ("kinematics", k.mechanism, "hinge_range")
            yield self.at(
                ctx,
                path,
                f"{ctx.name(path)} {ctx.range(path, *travel)} reaches beyond {ctx.name(range_path)} "
                f"{ctx.range(range_path, *rng)} ({ctx.where(range_path)})",
            )


class ActuatorLimitsBelow(Rule):
    """A stated actuator limit is below what the hinge requirements imply through the kinematics.

    Why: the hinge moment, rate and acceleration carried through the reduction ratio
    (F = T/lam, V = lam beta_dot, a = lam beta_ddot + lam' beta_dot^2) are what the
    actuator must deliver at the worst deflection; a lower actuator limit contradicts them.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          hinge: {max_load: 2.2 kN*m}
          actuator: {max_load: 20 kN}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
    """

    code, name, level, stage = "EMA-KIN-008", "kinematics.actuator-limits-below", "warning", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        k = ctx.kinematics()
        limits = ctx.spec.limits and ctx.spec.limits.actuator
        if not k or not limits:
            return
        keys = {
            "actuator_max_force": "max_load",
            "actuator_max_speed": "max_speed",
            "actuator_max_acceleration": "max_acceleration",
        }
        for d in k.drivers:
            key = keys.get(d.name)
            stated = getattr(limits, key) if key else None
            if stated is not None and stated < d.value * (1 - 1e-9):
                path = ("limits", "actuator", key)
                yield self.at(
                    ctx,
                    path,
                    f"{ctx.name(path)} {ctx.show(path, stated)} is below the {ctx.show(path, d.value)} that "
                    f"{d.governed_by} needs at {_angle(ctx, d.at_deflection)} ({d.equation})",
                    value=stated,
                    limit=d.value,
                    unit=d.unit,
                )
