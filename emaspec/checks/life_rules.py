"""EMA-LIFE rules: the stated life against the mission that counts the damage (paper 4.4)."""

from __future__ import annotations

from collections.abc import Iterator

from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule

# Tolerance between the stated flight duration or life hours and what the mission gives:
# the life damage scales with the flown time, so 10 % off is 10 % of damage, the same
# accuracy as the load model's default tolerance (mission.load_tolerance); flights vary,
# and a typical flight is rounded ("2 h"), so closer than that is not a contradiction.
LIFE_TOLERANCE = 0.10


class LifeCount(Rule):
    """The mission's profile counts do not add up to ``endurance.life_flights``.

    Why: the life damage (fatigue, wear) is every profile's damage times its ``count``;
    every mission profile counts as flights of the life. Fewer flights than the stated
    life under-count the damage a supplier sizes for (error); more over-count it
    (warning: conservative, but the document then states two lives).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        endurance: {life_flights: 20000}
        mission:
          profiles:
            - {id: flight, file: example.yaml, count: 10000, at: actuator}
    """

    code, name, level = "EMA-LIFE-001", "life.count", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        e, mission = ctx.spec.endurance, ctx.spec.mission
        if e is None or e.life_flights is None or mission is None:
            return
        total = sum(p.count for p in mission.profiles)
        if total == e.life_flights:
            return
        counts = ", ".join(
            f"{p.id} {p.count} ({ctx.where(('mission', 'profiles', i, 'count'))})"
            for i, p in enumerate(mission.profiles)
        )
        under = total < e.life_flights
        finding = self.at(
            ctx,
            ("endurance", "life_flights"),
            f"the mission's profiles count {total} flights ({counts}) against this life of {e.life_flights}: "
            + ("the life damage is under-counted" if under else "the life damage is over-counted"),
            value=float(total),
            limit=float(e.life_flights),
            unit="flights",
        )
        yield finding if under else Finding(**{**finding.__dict__, "level": "warning"})


class FlightDuration(Rule):
    """The mission's flights do not last ``endurance.flight_duration`` (``--deep``).

    Why: the profiles stand for the life's flights: their mean duration, weighted by
    their counts, is the typical flight (several profiles may differ, as flights do).
    Beyond 10 % off, the stated duration and the recorded one contradict each other (a
    75 min record stated as a 2 h flight counts 38 % less damage than 2 h flights would);
    the message gives each profile's duration.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        endurance: {life_flights: 20000, flight_duration: 2 h}
        mission:
          profiles:
            - id: flight
              file: profiles/aileron-flight.csv.gz
              count: 20000
              columns: {time: t, position: beta, load: moment}
              units: {position: deg}
    """

    code, name, level, stage = "EMA-LIFE-002", "life.flight-duration", "warning", "deep"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        from emaspec.analyses.profiles import check_profiles

        e, mission = ctx.spec.endurance, ctx.spec.mission
        if e is None or e.flight_duration is None or mission is None:
            return
        summaries = ctx.analysis("profiles", lambda: check_profiles(ctx.spec, ctx.folder)).summaries
        if len(summaries) != len(mission.profiles):
            return  # a profile could not be read: EMA-MIS-001 says so
        counts = [mission.profiles[s.index].count for s in summaries]
        mean = sum(s.duration * c for s, c in zip(summaries, counts, strict=True)) / sum(counts)
        off = mean / e.flight_duration - 1.0
        if abs(off) <= LIFE_TOLERANCE:
            return
        here = ("endurance", "flight_duration")
        each = ", ".join(
            f"{mission.profiles[s.index].id} {ctx.show(here, s.duration)} "
            f"({ctx.where(('mission', 'profiles', s.index, 'file'))})"
            for s in summaries
        )
        yield self.at(
            ctx,
            here,
            f"the mission's flights last {ctx.show(here, mean)} on average ({each}), {100 * off:+.1f} % "
            f"from this {ctx.stated(here)} flight (tolerance {100 * LIFE_TOLERANCE:g} %)",
            value=mean,
            limit=e.flight_duration,
            unit="s",
        )


class LifeHours(Rule):
    """``endurance.life_hours`` disagrees with ``life_flights`` times ``flight_duration``.

    Why: the three state one life; beyond 10 % apart (rounding, ground time) they are two
    different lives, and the document would send both to the supplier.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        endurance: {life_flights: 20000, flight_duration: 2 h, life_hours: 60000 h}
    """

    code, name, level = "EMA-LIFE-003", "life.hours", "warning"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        e = ctx.spec.endurance
        if e is None or None in (e.life_hours, e.life_flights, e.flight_duration):
            return
        product = e.life_flights * e.flight_duration
        off = e.life_hours / product - 1.0
        if abs(off) <= LIFE_TOLERANCE:
            return
        yield self.at(
            ctx,
            ("endurance", "life_hours"),
            f"{ctx.stated(('endurance', 'life_hours'))} is {100 * off:+.1f} % from life_flights x flight_duration = "
            f"{e.life_flights} x {ctx.stated(('endurance', 'flight_duration'))} = "
            f"{ctx.show(('endurance', 'life_hours'), product)} ({ctx.where(('endurance', 'life_flights'))}, "
            f"{ctx.where(('endurance', 'flight_duration'))}; tolerance {100 * LIFE_TOLERANCE:g} %)",
            value=e.life_hours,
            limit=product,
            unit="s",
        )
