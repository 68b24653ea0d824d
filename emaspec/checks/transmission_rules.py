"""EMA-TRN rules: the transmission's parts under the transient load (paper section 2, rapid degradation)."""

from __future__ import annotations

from collections.abc import Iterator

from emaspec.analyses.constraints import path_text
from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule
from emaspec.spec.shown import number

_LOAD_WORDS = {
    "static_load": ("static load rating", "the rolling parts deform plastically"),
    "buckling": ("buckling load", "the rod buckles"),
    "rod_end_pressure": ("contact pressure limit", "the rod end deforms plastically"),
}


def _part_findings(rule: type[Rule], ctx: CheckContext, name: str) -> Iterator[Finding]:
    result = ctx.strength()
    for part in result.parts if result else ():
        if part.name != name or part.passed:
            continue
        load = result.load
        where = f"{path_text(load.source)} ({ctx.where(load.source)})"
        if load.at_deflection is not None:
            where += " through the kinematics"
        what, consequence = _LOAD_WORDS[name]
        force = ctx.show(None, load.value, "N")
        if name == "rod_end_pressure":
            pressure = ctx.show(("transmission", "rod_end_max_pressure"), part.value)
            lead = f"the transient load {force} of {where} gives {pressure} on the rod end"
        else:
            lead = f"the transient load {force} of {where}"
        yield rule.at(
            ctx,
            part.limit_path,
            f"{lead}, above {ctx.name(part.limit_path)} {ctx.show(part.limit_path, part.limit)} "
            f"({what}: {consequence}); margin {100 * part.margin:.1f} %",
            value=part.value,
            limit=part.limit,
            unit=part.unit,
        )


class StaticLoadRating(Rule):
    """The transient maximum load is above the rolling parts' static load rating (paper section 2).

    Why: a rolling mechanism (screw, bearings, gears) must not deform plastically under
    its transient maximum static load. The load is the most severe of
    ``limits.actuator.max_load``, ``stall_load`` and the hinge's ``max_load`` and
    ``stall_load`` carried through the kinematics (F = T / lam at the worst deflection).
    The finding stands on the rating and names the load's line, with the margin.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 28 kN, stall_load: 32 kN}
        transmission: {rolling_static_load: 30 kN}
    """

    code, name, level, stage = "EMA-TRN-001", "transmission.static-load-rating", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        yield from _part_findings(type(self), ctx, "static_load")


class Buckling(Rule):
    """The rod's stated buckling load is under what the column's requirement asks (paper section 2).

    Why: the transient maximum load (as for EMA-TRN-001) must not buckle the rod; the
    buckling load is the rod's at its longest (full extension), so the comparison is
    made with the largest load wherever over the stroke it occurs. On a linear actuator the
    document states the column's buckling once, as the component driver's requirement
    (EMA-CMP-003, emaspec.report.components): ``screw.buckling_safety_factor`` (default 2)
    times that load, and the stated ``transmission.buckling_load`` is judged against the same
    value, so that the check passes exactly what the document's one shall accepts.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 28 kN}
        transmission: {buckling_load: 5 kN}
    """

    code, name, level, stage = "EMA-TRN-002", "transmission.buckling", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        from emaspec.checks.component_rules import components, shown

        found = components(ctx)
        column = found.get("screw_buckling") if found else None
        stated = ctx.spec.transmission.buckling_load if ctx.spec.transmission else None
        if column is None or stated is None:
            yield from _part_findings(type(self), ctx, "buckling")
            return
        if stated >= column.demand:
            return
        path = ("transmission", "buckling_load")
        yield self.at(
            ctx,
            path,
            f"{number(column.detail('safety_factor'))} times the transient load {shown(column.detail('load'), 'N')} "
            f"of {path_text(column.source)} ({ctx.where(column.source)}) is {shown(column.demand, 'N')}, above "
            f"{ctx.name(path)} {ctx.show(path, stated)} (buckling load: the rod buckles); margin "
            f"{100 * (stated / column.demand - 1):.1f} %",
            value=column.demand,
            limit=stated,
            unit="N",
        )


class RodEndPressure(Rule):
    """The rod end's contact pressure F / A under the transient maximum load is above its limit (paper section 2).

    Why: a sliding mechanism (a rod end, a plain spherical bearing) has a maximum
    contact pressure against plastic deformation; the mean pressure is the transient
    maximum load (as for EMA-TRN-001) over the projected bearing area.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {max_load: 28 kN}
        transmission: {rod_end_area: 100 mm^2, rod_end_max_pressure: 150 MPa}
    """

    code, name, level, stage = "EMA-TRN-003", "transmission.rod-end-pressure", "error", "analysis"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        yield from _part_findings(type(self), ctx, "rod_end_pressure")


class LinearPartOnRotary(Rule):
    """A linear actuator's part limit (load ratings, buckling, rod end, screw lead) on a rotary actuator.

    Why: these limits are forces, areas and a lead of a screw-and-rod actuator; a rotary
    actuator's loads are torques, so nothing could compare them and they would be parsed
    and then ignored. State them on a linear actuator, or remove them.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Rudder, motion: rotary}
        transmission: {buckling_load: 50 kN}
    """

    code, name, level = "EMA-TRN-004", "transmission.linear-part-on-rotary", "error"

    KEYS = (
        "screw_pitch",
        "rolling_static_load",
        "dynamic_load_rating",
        "buckling_load",
        "rod_end_area",
        "rod_end_max_pressure",
    )

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        t = ctx.spec.transmission
        if t is None or ctx.spec.actuator.motion != "rotary":
            return
        for key in self.KEYS:
            if getattr(t, key) is not None:
                yield self.at(
                    ctx,
                    ("transmission", key),
                    f"transmission.{key} is a linear actuator's; actuator.motion is rotary "
                    f"({ctx.where(('actuator', 'motion'))})",
                )


class DynamicLoadRating(Rule):
    """The screw's basic dynamic load rating is below what the mission's life needs (``--deep``; ISO 3408-5).

    Why: gradual degradation (paper section 2): a rolling screw's life in revolutions is
    L10 = (C_a / F)^3 10^6 for a constant load F (the cube law of screw and bearing
    catalogues); over a varying load the equivalent is F_RMC, the root mean cube of the
    load over the distance travelled. The life's L revolutions then need
    C_a >= F_RMC (L / 10^6)^(1/3), the figure the reduction gives (mission.dynamic_load).
    A screw below it wears out (90 % reliability) before the stated life.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [-35 mm, 35 mm]}
        transmission: {screw_pitch: 5 mm, dynamic_load_rating: 500 N}
        endurance: {life_flights: 20000}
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

    code, name, level, stage = "EMA-TRN-005", "transmission.dynamic-load-rating", "error", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        t = ctx.spec.transmission
        stated = t.dynamic_load_rating if t else None
        reduced = ctx.reduction() if stated is not None else None
        dl = reduced.mission.dynamic_load if reduced is not None else None
        if dl is None or dl.rating is None or stated >= dl.rating:
            return
        path = ("transmission", "dynamic_load_rating")
        life = (stated / dl.f_rmc) ** 3 * 1e6  # [revolutions] L10 at F_RMC
        yield self.at(
            ctx,
            path,
            f"{ctx.name(path)} {ctx.show(path, stated)} is below the {ctx.show(path, dl.rating)} the mission's "
            f"life needs (F_RMC {ctx.show(path, dl.f_rmc)} over {number(dl.revolutions)} screw revolutions: "
            f"C_a >= F_RMC (L / 10^6)^(1/3)); it lasts {number(life)} revolutions (L10, ISO 3408-5); "
            f"margin {100 * (stated / dl.rating - 1):.1f} %",
            value=stated,
            limit=dl.rating,
            unit="N",
        )
