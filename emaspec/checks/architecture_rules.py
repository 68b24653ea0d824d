"""EMA-ARC rules: architecture indications (paper 4.5)."""

from __future__ import annotations

from collections.abc import Iterator

from emaspec.analyses.constraints import parse_path
from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule


class RatioRangeEmpty(Rule):
    """A reducer technology whose ``min_ratio`` is above its ``max_ratio``.

    Why: the technology can then reach no ratio at all; most likely the two are swapped.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        architecture:
          reducers:
            - {name: spur, min_ratio: 25, max_ratio: 2}
    """

    code, name, level = "EMA-ARC-001", "architecture.ratio-range-empty", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        for i, r in enumerate(ctx.spec.architecture.reducers):
            if r.min_ratio > r.max_ratio:
                path = ("architecture", "reducers", i)
                yield self.at(
                    ctx,
                    (*path, "max_ratio"),
                    f"{ctx.name(path)} ({r.name}): max_ratio {r.max_ratio:g} is below min_ratio {r.min_ratio:g}",
                    value=r.max_ratio,
                    limit=r.min_ratio,
                    unit="-",
                )


class NoTechnology(Rule):
    """No reducer technology of the table meets the actuator's force, speed and acceleration (paper fig 18).

    Why: with the screw lead and the scaling laws of the reference motor, no ratio of any
    technology gives a motor both strong and fast enough (or one strong enough to
    accelerate its own rotor): the requirements, the lead or the table need a look.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 2000 kN, max_speed: 2 m/s, max_acceleration: 50 m/s^2}
    """

    code, name, level, stage = "EMA-ARC-002", "architecture.no-technology", "warning", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        a = ctx.architecture()
        if a is not None and a.suitable is None:
            where = ("architecture",) if ("architecture",) in ctx.source.keys else parse_path(a.force.source)
            linear = ctx.spec.actuator.motion == "linear"
            load, speed = ("N", "m/s") if linear else ("N*m", "rad/s")
            yield self.at(
                ctx,
                where,
                f"no reducer technology ({', '.join(t.name for t in a.technologies)}) meets "
                f"{ctx.show(None, a.force.value, load)} (from {a.force.source}) at "
                f"{ctx.show(None, a.speed.value, speed)} (from {a.speed.source})",
            )


class InertiaShare(Rule):
    """The share of the motor's peak torque spent accelerating its own rotor (paper 4.5.1-4.5.2).

    Why: under ``architecture.inertia_threshold`` (paper: 1 %) inertia is negligible and no
    inertial mission profile is needed (info); above it, the motor must be checked on the
    mission's acceleration points too (warning). The warning is for the spec's own motor or
    reducer ratio; a share of the scaled reference motor at a ratio emaspec chose, with neither
    given, is an info.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 28 kN, max_speed: 70 mm/s, max_acceleration: 5 m/s^2}
        transmission: {screw_pitch: 5 mm, reducer_ratio: 12}
    """

    code, name, level, stage = "EMA-ARC-003", "architecture.inertia-share", "warning", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        a = ctx.architecture()
        if a is None or a.inertia is None:
            return
        share, limit = a.inertia.share, ctx.spec.architecture.inertia_threshold
        threshold = ("architecture", "inertia_threshold")
        text = (
            f"the {a.inertia.motor_source} spends {ctx.show(threshold, share)} of its "
            f"{ctx.show(('motor', 'peak_torque'), a.inertia.motor_torque)} peak torque on its own rotor at ratio "
            f"{a.inertia.ratio:.4g} ({a.inertia.ratio_source})"
        )
        path = parse_path(a.acceleration.source) if a.acceleration else ("transmission",)
        # a warning concerns the spec's own architecture (its motor or reducer); with neither, the share is
        # of a motor and a ratio emaspec chose itself (the scaled reference motor): an indication, info
        own = ctx.spec.motor is not None or bool(ctx.spec.transmission and ctx.spec.transmission.reducer_ratio)
        if share < limit:
            advice = ": inertia is negligible"
        elif own:
            advice = ": check the motor on the mission's acceleration points"
        else:
            advice = ": not negligible for that motor; give the candidate motor (motor, transmission) to check it"
        finding = self.at(ctx, path, text + advice, value=share, limit=limit, unit="-")
        yield finding if share >= limit and own else Finding(**{**finding.__dict__, "level": "info"})
