"""EMA-MIS rules: the recorded mission profiles against the spec (``--deep``: they read the data files)."""

from __future__ import annotations

from collections.abc import Iterator

from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule


def _problems(ctx: CheckContext, kind: str):
    from emaspec.analyses.profiles import check_profiles

    found = ctx.analysis("profiles", lambda: check_profiles(ctx.spec, ctx.folder, allow_outside=ctx.allow_outside))
    return found.of(kind)


class UnreadableProfile(Rule):
    """A mission profile that cannot be read as the spec describes it (``--deep``).

    Why: a missing column, a non-numeric cell, NaN or infinity, time not strictly
    increasing, duplicate times, gaps or non-uniform sampling: nothing is guessed. The
    message gives the file, column and row (1-based data rows).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [-1 m, 1 m]}
        mission:
          profiles:
            - {id: flight, file: example.yaml, count: 1, at: actuator}
    """

    code, name, level, stage = "EMA-MIS-001", "mission.unreadable-profile", "error", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        for p in _problems(ctx, "unreadable"):
            yield self.at(ctx, p.path or ("mission", "profiles", p.index, "file"), p.message)


class ProfileBeyondLimits(Rule):
    """A profile goes beyond the spec's limits in its own frame: travel, max load or max speed (``--deep``).

    Why: a record outside the limits contradicts the spec (or the record is wrong); the
    reduction would size the actuator for it. The message names the first such row.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 1 N, travel: [-1 m, 1 m]}
        mission:
          profiles:
            - id: flight
              file: profiles/aileron-flight.csv.gz
              count: 1
              at: actuator
              columns: {time: t, position: beta, load: moment}
              units: {position: mm}
    """

    code, name, level, stage = "EMA-MIS-002", "mission.beyond-limits", "error", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        for p in _problems(ctx, "limit"):
            limit = p.limit_path
            key = ".".join(str(k) for k in limit[:3])
            # the sample in the limit's own unit (a speed beyond a length's unit says it per second)
            kind = None if limit[2] != "max_speed" else p.unit
            yield self.at(
                ctx,
                p.path or ("mission", "profiles", p.index, "file"),
                f"{p.where}: {ctx.show(limit, p.value, kind)} beyond {key} ({ctx.show(limit, p.limit, kind)}); "
                f"{p.count} such samples in this chunk",
                value=p.value,
                limit=p.limit,
                unit=p.unit,
            )


class LoadModelDisagrees(Rule):
    """A profile's hinge moment differs from the load model beyond ``mission.load_tolerance`` (``--deep``).

    Why: paper 4.2: load and position must be consistent; if the load model does not
    describe the record, either its coefficients or the record are off. The message gives
    the worst flight phase and the coefficients a least-squares fit finds there. Within
    the tolerance the same figures come as an info (how well the model fits its record).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
        load:
          phases:
            - {name: cruise, k_c: 0 N*m/Pa, k_alpha: 0 N*m/Pa/rad, k_beta: -5 N*m/Pa/rad}
        mission:
          profiles:
            - id: flight
              file: profiles/aileron-flight.csv.gz
              count: 1
              columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
              units: {position: deg, alpha: deg}
    """

    code, name, level, stage = "EMA-MIS-003", "mission.load-model", "warning", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        for p in _problems(ctx, "load-model"):
            yield self.at(ctx, ("mission", "profiles", p.index), p.message, value=p.value, limit=p.limit, unit="-")
        for p in _problems(ctx, "load-model-agrees"):
            # within the tolerance: said as an info, so the fit of the model to its record stays visible
            text = p.message.replace("differs from load.phases by", "agrees with load.phases within", 1)
            f = self.at(ctx, ("mission", "profiles", p.index), text, value=p.value, limit=p.limit, unit="-")
            yield Finding(**{**f.__dict__, "level": "info"})


class PhasesNotInLoadModel(Rule):
    """A profile labels flight phases that ``load.phases`` lacks (``--deep``).

    Why: the load model (eq 12) is per flight phase; in a phase it lacks, the record's
    hinge moment is neither compared with the model (EMA-MIS-003 sees only the phases it
    has) nor recomputed by ``adapt.load_model`` (the recorded moment is kept), and
    ``emaspec synth`` would write a zero moment there. Add the phases to ``load.phases``,
    or check the labels for a typo.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
        load:
          phases:
            - {name: cruise, k_c: 0.02 N*m/Pa, k_alpha: -0.1 N*m/Pa/rad, k_beta: -0.6 N*m/Pa/rad}
        mission:
          profiles:
            - id: flight
              file: profiles/aileron-flight.csv.gz
              count: 1
              columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
              units: {position: deg, alpha: deg}
    """

    code, name, level, stage = "EMA-MIS-004", "mission.phases-not-in-load-model", "warning", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        for p in _problems(ctx, "phases"):
            yield self.at(
                ctx,
                ("mission", "profiles", p.index, "columns", "phase"),
                f"{p.message} are not in load.phases ({ctx.where(('load', 'phases'))}): their hinge moment is "
                "neither compared with the load model nor recomputed by it",
                value=p.value,
                limit=p.limit,
                unit=p.unit,
            )


class TooManyTimeIntervals(Rule):
    """A record cut into more intervals of ``mission.equivalents.time_interval`` than the reduction holds (``--deep``).

    Why: the reduction sums the damage integrals (eq 17-18) over time intervals of that
    length, four sums an interval, for the damage over time of each profile; past
    1 000 000 intervals in one record (emaspec.reduction.accumulate.MAX_TIME_INTERVALS)
    ``reduce`` and ``render`` refuse it. A 16 h flight at the default 60 s is 960: only a
    time_interval far below the record's length reaches it, or a time column in another
    unit than ``units.time`` says (a 10^6 s sample step). The message gives the record's
    duration and the interval the limit allows.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
        mission:
          profiles:
            - id: flight
              file: profiles/aileron-flight.csv.gz
              count: 1
              columns: {time: t, position: beta, load: moment}
              units: {position: deg}
              adapt: {dynamics: false}
          equivalents: {time_interval: 1 ms}
    """

    code, name, level, stage = "EMA-MIS-005", "mission.time-intervals", "error", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        import math

        from emaspec.analyses.profiles import check_profiles
        from emaspec.profile.files import mission_files
        from emaspec.reduction.accumulate import MAX_TIME_INTERVALS

        if ctx.spec.mission is None:
            return
        found = ctx.analysis("profiles", lambda: check_profiles(ctx.spec, ctx.folder, allow_outside=ctx.allow_outside))
        interval = ctx.spec.mission.equivalents.time_interval
        stated = ("mission", "equivalents", "time_interval")
        paths = {(f.index, f.name): f.path for f in mission_files(ctx.spec, ctx.folder)}
        for s in found.summaries:
            need = max(1, math.ceil(s.duration / interval))  # as emaspec.reduction.accumulate counts them
            if need <= MAX_TIME_INTERVALS:
                continue
            ref = ctx.spec.mission.profiles[s.index]
            yield self.at(
                ctx,
                stated
                if stated in ctx.source.values
                else paths.get((s.index, s.name), ("mission", "profiles", s.index)),
                f"profile {ref.id} {s.name}: mission.equivalents.time_interval {ctx.show(stated, interval)} cuts its "
                f"{ctx.show(None, s.duration, 's')} into {need} intervals, more than the {MAX_TIME_INTERVALS} "
                f"the reduction holds; give at least {ctx.show(None, s.duration / MAX_TIME_INTERVALS, 's')} "
                "(or check the time column's unit)",
                value=float(need),
                limit=float(MAX_TIME_INTERVALS),
                unit="-",
            )


class MissionWithoutDamage(Rule):
    """A mission whose damage is zero: no profile both moves and carries a load (``--deep``).

    Why: the damage integrals of eq 17-18 sum |F|^j |V|^k over time: a record whose position
    never moves (no speed), or whose load is zero throughout, adds nothing to them. A mission
    of such records has no damage to match, so the reduced document has no equivalent sine
    or two-level profile (paper 4.4.2); with a position that never moves, the severe points
    have no speed and no acceleration either, and eq 19 no least-torque ratio (the torque
    F/N falls without end as the ratio grows). Usually a column is the wrong one, or a load
    model's coefficients are zero. The message names each profile and what it lacks.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        kinematics:
          three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
        load:
          phases:
            - {name: taxi, k_c: 0 N*m/Pa, k_alpha: 0 N*m/Pa/rad, k_beta: 0 N*m/Pa/rad}
            - {name: take-off, k_c: 0 N*m/Pa, k_alpha: 0 N*m/Pa/rad, k_beta: 0 N*m/Pa/rad}
            - {name: climb, k_c: 0 N*m/Pa, k_alpha: 0 N*m/Pa/rad, k_beta: 0 N*m/Pa/rad}
            - {name: cruise, k_c: 0 N*m/Pa, k_alpha: 0 N*m/Pa/rad, k_beta: 0 N*m/Pa/rad}
            - {name: descent, k_c: 0 N*m/Pa, k_alpha: 0 N*m/Pa/rad, k_beta: 0 N*m/Pa/rad}
            - {name: approach, k_c: 0 N*m/Pa, k_alpha: 0 N*m/Pa/rad, k_beta: 0 N*m/Pa/rad}
            - {name: landing, k_c: 0 N*m/Pa, k_alpha: 0 N*m/Pa/rad, k_beta: 0 N*m/Pa/rad}
        mission:
          profiles:
            - id: flight
              file: profiles/aileron-flight.csv.gz
              count: 1
              columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
              units: {position: deg, alpha: deg}
              adapt: {dynamics: false, load_model: true}
    """

    code, name, level, stage = "EMA-MIS-006", "mission.no-damage", "warning", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        reduced = ctx.reduction() if ctx.spec.mission is not None else None
        if reduced is None or not reduced.profiles:
            return
        m = reduced.mission
        if any(d.q_plus > 0 or d.q_minus > 0 for d in (m.fatigue, m.wear)):
            return
        load = "N*m" if reduced.load_unit != "N" else "N"
        lacks = []
        for p in reduced.profiles:
            still = p.extremes.stroke_used == 0 and p.extremes.max_speed.value == 0
            unloaded = p.extremes.max_force.value == 0
            what = " and ".join(w for w, yes in (("never moves", still), ("carries no load", unloaded)) if yes)
            # else its load is so small that |F|^j |V|^k underflows (a subnormal moment)
            small = f"carries at most {ctx.show(None, p.extremes.max_force.value, load)}, whose damage rounds to zero"
            lacks.append(f"profile {p.id} {what or small}")
        still = all(
            p.extremes.max_speed.value == 0 and p.extremes.max_acceleration.value == 0 for p in reduced.profiles
        )
        undefined = "no equivalent sine nor two-level profile" + (
            ", and no least-torque ratio over the severe points (eq 19: with no speed nor acceleration the torque "
            "F/N only falls as the ratio grows)"
            if still
            else ""
        )
        yield self.at(
            ctx,
            ("mission", "profiles"),
            f"the mission's fatigue and wear damage are zero ({'; '.join(lacks)}): the reduction gives {undefined};"
            " check the position and load columns",
            value=0.0,
            limit=0.0,
            unit="-",
        )
