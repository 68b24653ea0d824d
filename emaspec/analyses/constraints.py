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


def feasible_set(constraints: list[Constraint], xi: float) -> Intervals:
    """The natural frequencies [rad/s] meeting every constraint at damping xi."""
    region = ALL
    for c in constraints:
        region = intersect(region, c.allowed(xi))
        if not region:
            return NONE
    return region


def minimal_conflict(constraints: list[Constraint], infeasible) -> list[Constraint]:
    """A smallest-by-deletion subset that is still infeasible (every member takes part).

    ``infeasible(subset) -> bool``. Deletion filter: drop each constraint whose removal
    leaves the rest infeasible; what remains is a conflict in which every member matters.
    """
    kept = list(constraints)
    for c in list(constraints):
        trial = [k for k in kept if k is not c]
        if infeasible(trial):
            kept = trial
    return kept
