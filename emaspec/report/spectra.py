"""The mission's figures a test bench and a screw catalogue work with, as document parts.

From the reduced document (emaspec.reduced: DynamicLoad, CycleCount), nothing
recomputed: the equivalent dynamic load F_RMC with the basic dynamic load rating the life
needs (one normative requirement), and the rainflow counts (ASTM E1049-85) of the actuator
load and stroke as load spectra over the life, with their bin edges stated.

The rating: a rolling screw's catalogue states C_a, the axial load it carries for 10^6
revolutions with 90 % reliability (ISO 3408-5, the Lundberg-Palmgren cube law): its life
under a constant load F is L10 = (C_a / F)^3 10^6 revolutions. A variable load over a
distance is the constant F_m that does the same damage, the cube mean weighted by
revolutions (ISO 3408-5 eq for F_m), which is the reduced document's F_RMC weighted by
distance (distance and revolutions are proportional through the lead). The life's
revolutions L then need C_a >= F_RMC (L / 10^6)^(1/3): the reduced document's ``rating``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from emaspec.reduced import SIGNIFICANT
from emaspec.reduction import bench
from emaspec.report.citations import ASTM_E1049, ISO_3408_5
from emaspec.report.display import _g, show, shown_unit, superscript
from emaspec.report.model import Requirement, Table
from emaspec.spec import ids


def count(cycles: float) -> str:
    """A rainflow count as written, to the digit: whole and half cycles (ASTM E1049-85 counts a
    half cycle 0.5; over the life, times whole flight counts), thousands grouped."""
    whole = math.floor(cycles)
    rest = cycles - whole
    if rest == 0.0:
        return bench.grouped(int(whole))
    if rest == 0.5:
        return f"{bench.grouped(int(whole))}.5"
    return _g(cycles, 6)  # not a multiple of a half cycle (a merged or rounded document)


def width_text(width: float, unit: str) -> str:
    """A bin width (a power of two in SI units) in the display unit and exactly, e.g. "0.9766 mm (2⁻¹⁰ m)"."""
    # the written reduced document rounds every number to SIGNIFICANT digits (2^-9 m is 0.00195312
    # there): the power of two it was is the one that rounds to the same digits
    exponent = round(math.log2(width))
    si = unit.replace("*", "·")
    same = f"{2.0**exponent:.{SIGNIFICANT}g}" == f"{width:.{SIGNIFICANT}g}"
    exact = f"2{superscript(exponent)} {si}" if same else f"{_g(width, SIGNIFICANT)} {si}"
    return f"{show(width, unit)} ({exact})"


def dynamic_load_requirement(b, reduced, derived_from: tuple[str, ...]) -> Requirement | None:
    """The screw's basic dynamic load rating over the life: at least F_RMC (L / 10^6)^(1/3), or None
    where the reduced document gives no rating (rotary, or no screw lead to count turns)."""
    dl = reduced.mission.dynamic_load
    if dl is None or dl.rating is None or dl.revolutions is None:
        return None
    lu = reduced.load_unit
    limit = show(dl.rating, lu)
    turns = _g(dl.revolutions)
    t = b.spec.transmission
    stated = ""
    if t is not None and t.dynamic_load_rating is not None and not dl.f_rmc > 0:
        # a mission whose load is zero (or underflows): no rolling fatigue, L10 has no bound
        stated = (
            f" The screw stated (transmission.dynamic_load_rating) has C_a = {show(t.dynamic_load_rating, lu)}:"
            " the mission loads it with no force, so its L10 life has no bound."
        )
    elif t is not None and t.dynamic_load_rating is not None:
        c = t.dynamic_load_rating
        stated = (
            f" The screw stated (transmission.dynamic_load_rating) has C_a = {show(c, lu)}: L10 = "
            f"{_g((c / dl.f_rmc) ** 3 * 1e6)} revolutions, a margin of {100 * (c / dl.rating - 1):+.1f} % "
            "on the rating."
        )
    return b.req(
        ids.dynamic_load_id(b.spec),
        ("mission", "profiles"),
        f"The rolling screw shall have a basic dynamic load rating C_a (the catalogue value for 10⁶ "
        f"revolutions at 90 % reliability, {ISO_3408_5.ref}) of at least {limit}: the life's {turns} screw "
        f"revolutions under the equivalent dynamic load F_RMC = {show(dl.f_rmc, lu)}.",
        limit,
        shown_unit(limit),
        "at least",
        "Rolling fatigue of the screw over the mission's life (L10 = (C_a / F_RMC)³ 10⁶ revolutions); F_RMC "
        f"is the root mean cube of the actuator load over the {distance(dl.distance, reduced.position_unit)} "
        f"travelled.{stated}",
        "analysis",
        f"F_RMC = (integral |F|^3 |V| dt / integral |V| dt)^(1/3); C_a >= F_RMC (L / 10^6)^(1/3), {ISO_3408_5.ref}",
        acceptance=f"The screw's catalogue basic dynamic load rating C_a ({ISO_3408_5.ref}) is at least the stated "
        "value.",
        quantity="basic dynamic load rating",
        si=dl.rating,
        si_unit=lu,
        severity=+1,
        derived_from=derived_from,
    )


def distance(value: float, position_unit: str) -> str:
    """A distance travelled: in m from 1 m (mm below), in degrees for a rotary actuator."""
    if position_unit == "m" and value >= 1.0:
        return f"{_g(value)} m"
    return show(value, position_unit)


def _dynamic_row(label: str, flights: str, dl, pu: str, lu: str) -> tuple[str, ...]:
    return (
        label,
        flights,
        distance(dl.distance, pu),
        "—" if dl.revolutions is None else _g(dl.revolutions),
        show(dl.f_rmc, lu),
        "—" if dl.rating is None else show(dl.rating, lu),
    )


def dynamic_load_table(reduced) -> Table | None:
    """F_RMC over the life, each profile (one flight) and each of its phases, with the rating each needs."""
    m, pu, lu = reduced.mission, reduced.position_unit, reduced.load_unit
    rows = []
    if m.dynamic_load is not None:
        rows.append(_dynamic_row("life", bench.grouped(m.life_count), m.dynamic_load, pu, lu))
    for p in reduced.profiles:
        if p.dynamic_load is not None:
            rows.append(_dynamic_row(p.id, "1", p.dynamic_load, pu, lu))
        for ph in p.phases:
            if ph.dynamic_load is not None:
                rows.append(_dynamic_row(f"{p.id}: {ph.phase}", "1", ph.dynamic_load, pu, lu))
    if not rows:
        return None
    return Table(
        "Equivalent dynamic load (root mean cube over the distance) and the dynamic load rating it needs",
        ("over", "flights [-]", "distance", "screw revolutions [-]", "F_RMC", "C_a needed"),
        tuple(rows),
        informative=True,
    )


def spectrum_table(c, what: str, unit: str) -> Table | None:
    """The rainflow count ``c`` (a CycleCount over the life) by range bin: the cycles in each bin that
    holds some (over every mean) and the cycles of at least its lower edge (the load spectrum)."""
    if c.width is None or not c.cells:
        return None
    by_range: dict[int, float] = {}
    for i, _j, n in c.cells:
        by_range[int(i)] = by_range.get(int(i), 0.0) + n
    rows = tuple(
        (
            f"{show(c.range_edges[k], unit)} to {show(c.range_edges[k + 1], unit)}",
            count(by_range[k]),
            count(c.spectrum[k]),
        )
        for k in sorted(by_range)
    )
    return Table(
        f"Rainflow count of the actuator {what} over the life by range ({ASTM_E1049.ref}; bins of "
        f"{width_text(c.width, unit)})",
        ("range", "cycles [-]", "cycles of at least this range [-]"),
        rows,
        informative=True,
    )


def load_figures_table(reduced) -> Table | None:
    """The damage-equivalent loads and the Palmgren-Miner damage the spec asks for, over the life and each
    profile (its flights once each, in a row)."""
    lu = reduced.load_unit
    entries = [("life", reduced.mission.cycles)] + [(p.id, p.cycles) for p in reduced.profiles]
    rows = []
    for who, cy in entries:
        if cy is None:
            continue
        for e in cy.equivalent_loads:
            rows.append(
                (who, f"damage-equivalent load range, m = {_g(e.exponent)}, N_ref = {_g(e.cycles)}", show(e.load, lu))
            )
        if cy.miner is not None:
            share = f"{100 * cy.miner.above_knee:.1f} % above the knee"
            rows.append((who, "Palmgren-Miner damage against the S-N curve", f"{_g(cy.miner.damage)} ({share})"))
    if not rows:
        return None
    curve = reduced.settings.get("sn_curve")
    said = ""
    if curve:
        below = curve["exponent_below"] if curve["exponent_below"] is not None else curve["exponent"]
        said = (
            f"; S-N curve N = {_g(curve['knee_cycles'])} (S / {show(curve['knee_range'], lu)})^-m, m = "
            f"{_g(curve['exponent'])} above the knee, {_g(below)} below"
        )
    return Table(
        "Load spectrum figures of the actuator load's rainflow count: L_eq = (sum n_i S_i^m / N_ref)^(1/m) over "
        f"the ranges S_i; D = sum n_i / N(S_i){said}",
        ("over", "figure", "value"),
        tuple(rows),
        informative=True,
    )


def cycles_paragraph(reduced) -> str | None:
    """What the counts are and their bin edges, stated."""
    cy = reduced.mission.cycles
    if cy is None:
        return None
    parts = []
    for what, c, unit in (("load", cy.load, reduced.load_unit), ("stroke", cy.stroke, reduced.position_unit)):
        if c.width is None:
            parts.append(f"the {what} has no cycle")
            continue
        parts.append(
            f"the {what}'s ({count(c.cycles)} cycles) in range bins of width w = {width_text(c.width, unit)} "
            f"(edges k w, k = 0 to {len(c.range_edges) - 1}) and mean bins of the same width (edges "
            f"(k − {(len(c.mean_edges) - 1) // 2}) w)"
        )
    return (
        "Informative: the actuator load and stroke are counted in cycles by the rainflow method "
        f"({ASTM_E1049.ref}, a half cycle counting 0.5) over the life as one history: each flight as often as it "
        "occurs, in a row, file after file, the ranges one flight leaves open closing with the next one's (the "
        "ground-air-ground cycle), those left at the end counted as half cycles; each flight phase as one series "
        f"in time order: {'; '.join(parts)}. The full matrices are in the reduced document."
    )


SEVERE_POINTS_LISTED = 40  # rows of the severe points' table (all are drawn, and in the reduced document)


@dataclass(frozen=True)
class SeverePoints:
    """The mission's severe points (acceleration, force, speed) [SI], heaviest first: the table lists
    ``listed``, the Van de Straete figure draws ``points`` (all of them). The one place their counts come from."""

    points: tuple[tuple[float, float, float], ...]
    listed: tuple[tuple[float, float, float], ...]

    @property
    def listed_words(self) -> str:
        """What the table lists, in words: "the 40 of largest load of 85", or "all 12"."""
        if len(self.listed) == len(self.points):
            return f"all {len(self.points)}"
        return f"the {len(self.listed)} of largest load of {len(self.points)}"


def severe_points(sp) -> SeverePoints:
    """The reduced document's severe points (Pareto fronts, paper eq 19), the heaviest first: the points
    a motor is most likely sized on; ties by the larger acceleration."""
    points = sorted(zip(sp.acceleration, sp.force, sp.speed, strict=True), key=lambda p: (-abs(p[1]), -abs(p[0])))
    return SeverePoints(tuple(points), tuple(points[:SEVERE_POINTS_LISTED]))
