"""Dynamic requirements as constraints on the second-order model's (xi, wn) (paper 4.1).

Each harmonic bound and each step requirement becomes a constraint: for a damping xi it
allows a set of natural frequencies wn, a union of intervals [rad/s]. The requirements
are met by (xi, wn) when wn lies in every constraint's set. This is exact for the linear
model: the phase is monotone in frequency and the gain's level sets are closed forms
(emaspec.physics.dynamics), so the worst point of a band is known without sampling.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from emaspec.physics import dynamics as dyn
from emaspec.spec.yamlsource import parse_path, path_text  # noqa: F401  (the one naming of an item)

Intervals = tuple[tuple[float, float], ...]
ALL: Intervals = ((0.0, math.inf),)
NONE: Intervals = ()


def intersect(a: Intervals, b: Intervals) -> Intervals:
    """Intersection of two sorted unions of closed intervals."""
    out = []
    for lo1, hi1 in a:
        for lo2, hi2 in b:
            lo, hi = max(lo1, lo2), min(hi1, hi2)
            if lo <= hi and hi > 0.0:
                out.append((lo, hi))
    return tuple(sorted(out))


@dataclass(frozen=True)
class Constraint:
    """One requirement as a constraint on (xi, wn). ``source`` is its path in the spec."""

    source: tuple
    text: str

    def allowed(self, xi: float) -> Intervals:
        """The natural frequencies [rad/s] that meet the requirement at damping xi [-]."""
        raise NotImplementedError

    def damping_bound(self) -> float | None:
        """The least xi [-] the requirement needs whatever wn, or None if it bounds wn only."""
        return None

    @property
    def path(self) -> str:
        return path_text(self.source)


@dataclass(frozen=True)
class PhaseMin(Constraint):
    """phase >= phi over [w1, w2] [rad/s]: the lag at w2, the worst point, is bounded."""

    w2: float
    phi: float

    def allowed(self, xi: float) -> Intervals:
        if self.phi <= -math.pi:
            return ALL
        if self.phi >= 0.0:
            return NONE if self.w2 > 0.0 else ALL
        return ((self.w2 / dyn.ratio_at_phase(self.phi, xi), math.inf),)


@dataclass(frozen=True)
class PhaseMax(Constraint):
    """phase <= phi over [w1, w2]: at least that lag already at w1, the worst point."""

    w1: float
    phi: float

    def allowed(self, xi: float) -> Intervals:
        if self.phi >= 0.0:
            return ALL
        if self.phi <= -math.pi or self.w1 <= 0.0:
            return NONE
        return ((0.0, self.w1 / dyn.ratio_at_phase(self.phi, xi)),)


@dataclass(frozen=True)
class GainMin(Constraint):
    """|G| >= g over [w1, w2]: the band must lie where |G| >= g, an interval of r around the peak."""

    w1: float
    w2: float
    g: float

    def allowed(self, xi: float) -> Intervals:
        above = dyn.ratios_above_gain(self.g, xi)
        if above is None:
            return NONE
        r_lo, r_hi = above
        upper = self.w1 / r_lo if r_lo > 0.0 else math.inf
        return intersect(((self.w2 / r_hi, math.inf),), ((0.0, upper),))


@dataclass(frozen=True)
class GainMax(Constraint):
    """|G| <= g over [w1, w2]: the band must miss the interval of r where |G| > g (the resonance)."""

    w1: float
    w2: float
    g: float

    def allowed(self, xi: float) -> Intervals:
        above = dyn.ratios_above_gain(self.g, xi)
        if above is None:
            return ALL
        r_lo, r_hi = above
        parts = []
        if self.w1 > 0.0:
            parts.append((0.0, self.w1 / r_hi))  # the band lies above the excess region
        if r_lo > 0.0:
            parts.append((self.w2 / r_lo, math.inf))  # the band lies below it
        return tuple(sorted(parts))


@dataclass(frozen=True)
class ResponseTime(Constraint):
    """t_r <= tm: wn >= tau_r(xi) / tm, tau_r the exact normalised 5 % response time."""

    tm: float

    def allowed(self, xi: float) -> Intervals:
        return ((dyn.normalised_response_time(xi) / self.tm, math.inf),)


@dataclass(frozen=True)
class Overshoot(Constraint):
    """overshoot <= limit: xi >= xi_min(limit), whatever wn."""

    limit: float

    def allowed(self, xi: float) -> Intervals:
        return ALL if dyn.overshoot(xi) <= self.limit else NONE

    def damping_bound(self) -> float:
        return dyn.damping_for_overshoot(self.limit)


def feasible_set(constraints: list[Constraint], xi: float, memo: dict | None = None) -> Intervals:
    """The natural frequencies [rad/s] meeting every constraint at damping xi.

    ``memo``: a dict that keeps each constraint's allowed set at each xi across calls (a
    conflict search asks the same ones many times); keyed by the constraint's identity.
    """
    region = ALL
    for c in constraints:
        if memo is None:
            allowed = c.allowed(xi)
        else:
            allowed = memo.get((id(c), xi))
            if allowed is None:
                allowed = memo[(id(c), xi)] = c.allowed(xi)
        region = intersect(region, allowed)
        if not region:
            return NONE
    return region


def minimal_conflict(constraints: list[Constraint], infeasible) -> list[Constraint]:
    """A smallest-by-deletion subset that is still infeasible (every member takes part).

    ``infeasible(subset) -> bool``, monotone (a superset of an infeasible set is infeasible).
    The conflict is the one a deletion filter in list order finds (drop each constraint whose
    removal leaves the rest infeasible): the conflict that keeps the latest constraints. It
    is found by QuickXplain (Junker, AAAI 2004) on the reversed list, which gives that same
    conflict in O(k log(n/k)) checks for a conflict of k among n constraints, where the
    deletion filter takes n checks of up to n constraints each (1 600 harmonic bands took
    17 s in the fast check). Recursion depth: log2(n).
    """
    ordered = list(reversed(constraints))  # QuickXplain keeps the earliest: the deletion filter's latest
    if not infeasible(ordered):
        return list(constraints)
    found = _quickxplain([], False, ordered, infeasible)
    chosen = {id(c) for c in found}
    return [c for c in constraints if id(c) in chosen]


def _quickxplain(background: list, changed: bool, candidates: list, infeasible) -> list:
    """The preferred conflict of ``candidates`` given an infeasible-with-them ``background``."""
    if changed and infeasible(background):
        return []
    if len(candidates) == 1:
        return list(candidates)
    half = len(candidates) // 2
    first, second = candidates[:half], candidates[half:]
    tail = _quickxplain(background + first, bool(first), second, infeasible)
    head = _quickxplain(background + tail, bool(tail), first, infeasible)
    return head + tail
