"""EMA-MIS rules: the recorded mission profiles against the spec (``--deep``: they read the data files)."""

from __future__ import annotations

from collections.abc import Iterator

from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule


def _problems(ctx: CheckContext, kind: str):
    from emaspec.analyses.profiles import check_profiles

    found = ctx.analysis("profiles", lambda: check_profiles(ctx.spec, ctx.folder, allow_outside=ctx.allow_outside))
    return [p for p in found if p.kind == kind]


class UnreadableProfile(Rule):
    """A mission profile that cannot be read as the spec describes it (``--deep``).

    Why: a missing column, a non-numeric cell, NaN or infinity, time not strictly
    increasing, duplicate times, gaps or non-uniform sampling: nothing is guessed. The
    message gives the file, column and row (1-based data rows).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        mission:
          profiles:
            - {id: flight, file: example.yaml, count: 1, at: actuator}
    """

    code, name, level, stage = "EMA-MIS-001", "mission.unreadable-profile", "error", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        for p in _problems(ctx, "unreadable"):
            yield self.at(ctx, ("mission", "profiles", p.index, "file"), p.message)


class ProfileBeyondLimits(Rule):
    """A profile goes beyond the spec's limits in its own frame: travel, max load or max speed (``--deep``).

    Why: a record outside the limits contradicts the spec (or the record is wrong); the
    reduction would size the actuator for it. The message names the first such row.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 1 N}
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
            yield self.at(
                ctx, ("mission", "profiles", p.index, "file"), p.message, value=p.value, limit=p.limit, unit=p.unit
            )


class LoadModelDisagrees(Rule):
    """A profile's hinge moment differs from the load model beyond ``mission.load_tolerance`` (``--deep``).

    Why: paper 4.2: load and position must be consistent; if the load model does not
    describe the record, either its coefficients or the record are off. The message gives
    the worst flight phase and the coefficients a least-squares fit finds there.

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
