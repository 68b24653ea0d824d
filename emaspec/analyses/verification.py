"""Time-domain verification of the dynamic drivers with the saturated model (paper fig 7).

Every requirement is simulated at the paper's speed and acceleration bounds (V_p, A_p:
the drivers max_speed and max_acceleration, eq 8-11), which the paper calls optimistic
(figs 10, 11). Then the model's pass region over (V, A) is mapped and its least pair
found (emaspec.analyses.pass_region): the verified model limits. max_speed and
max_acceleration stay the paper's bounds; the verified limits are reported beside them.

Outcomes beside the least pair: a requirement the model meets only where it never
saturates (no pair of limits: the loop must stay linear on it); a requirement the model
misses even there (the linear model meets it only on paper, within the simulation's
accuracy); a requirement the fixed simulation step cannot resolve.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from emaspec.analyses import pass_region as pr
from emaspec.analyses.dynamics import DynamicsResult
from emaspec.analyses.simulated import Check, Simulator, Unresolved, resolution_problems, run_checks
from emaspec.spec.model import Spec

# threads that simulate the pass region's nodes (pass_region.map_region; the kernels release
# the GIL); the region is the same for any number. One: with the memo, half of a node's time
# is Python under the GIL and nodes simulated at once cannot reuse each other's runs, so two
# threads were no faster on the 2 shared cores measured (benchmarks/README.md, verify_speed.py)
WORKERS = 1

__all__ = ["Check", "Unresolved", "VerificationResult", "run_checks", "verify_dynamics"]


@dataclass(frozen=True)
class VerificationResult:
    """The checks at the paper's bounds, the pass region over (V, A) and its least pair."""

    checks: tuple[Check, ...]  # at the paper's bounds
    limits: pr.LeastPair | None = None  # the verified model limits; None where no pair passes
    region: pr.PassRegion | None = None
    linear_only: tuple[pr.LinearOnly, ...] = ()  # met only unsaturated: no pair of limits
    failing_unsaturated: tuple[Check, ...] = ()  # missed even where the model never saturates
    unresolved: tuple[Unresolved, ...] = ()
    stated: tuple[float, float] | None = None  # the spec's own (V, A) in the dynamics' frame
    stated_checks: tuple[Check, ...] = ()  # every requirement simulated with them

    @property
    def passed(self) -> bool:
        """Every requirement met at the paper's bounds."""
        return all(c.passed for c in self.checks)

    @property
    def speed_limit(self) -> float:
        """The verified speed limit [m/s or rad/s]; nan where there is none."""
        return self.limits.speed if self.limits else math.nan

    @property
    def acceleration_limit(self) -> float:
        """The verified acceleration limit [m/s^2 or rad/s^2]; nan where there is none."""
        return self.limits.acceleration if self.limits else math.nan


@dataclass(frozen=True)
class FilterLimits:
    """The speed and acceleration limits the mission filter (paper 4.2.1) uses, and why.

    ``source``: "stated" (the spec's own limits, which the model meets every requirement
    with), "verified" (the least pair of the pass region), "linear" (no pair of limits
    meets a step: the loop stays linear, no limit) or "paper" (the verification could not
    run: the paper's bounds, unverified). Frame: the dynamics' (``dynamics.at``).
    """

    speed: float  # [m/s or rad/s]
    acceleration: float  # [m/s^2 or rad/s^2]
    source: str
    note: str  # one sentence for the documents


def stated_limits(spec: Spec) -> tuple[float, float] | None:
    """The spec's max_speed and max_acceleration in the dynamics' frame, where it states both."""
    frame = getattr(spec.limits, spec.dynamics.at) if spec.limits and spec.dynamics else None
    if frame is None or frame.max_speed is None or frame.max_acceleration is None:
        return None
    return frame.max_speed, frame.max_acceleration


def filter_limits(spec: Spec, result: DynamicsResult, v: VerificationResult | None) -> FilterLimits:
    """The limits of the mission filter: the spec's stated ones where the model meets every requirement
    with them, else the verified least pair, else the linear loop (no limit); never limits the
    verification shows to miss a requirement. Without a verification (it could not run): the stated
    limits, else the paper's bounds, each said to be unverified.
    """
    frame = f"limits.{spec.dynamics.at}"
    stated = stated_limits(spec)
    if v is None or v.unresolved:
        if stated is not None:
            return FilterLimits(*stated, "stated", f"the spec's stated {frame} limits, not verified in the time domain")
        speed = result.max_speed.value if result.max_speed else math.inf
        accel = result.max_acceleration.value if result.max_acceleration else math.inf
        return FilterLimits(speed, accel, "paper", "the paper's bounds (eq 8-11), not verified in the time domain")
    if stated is not None and all(c.passed for c in v.stated_checks):
        return FilterLimits(*stated, "stated", f"the spec's stated {frame} max_speed and max_acceleration")
    why = ""
    if stated is not None:
        why = f"; the stated {frame} limits miss {next(c.path for c in v.stated_checks if not c.passed)}"
    if v.limits is not None:
        return FilterLimits(v.limits.speed, v.limits.acceleration, "verified", f"the verified model limits{why}")
    what = v.linear_only[0].path if v.linear_only else "every requirement"
    return FilterLimits(math.inf, math.inf, "linear", f"no limit: only the linear loop meets {what}{why}")


def mission_filter_limits(spec: Spec, result: DynamicsResult) -> FilterLimits:
    """``filter_limits(spec, result, verify_dynamics(spec, result))``, without mapping the pass region
    when the stated limits meet every requirement (the first answer filter_limits gives; the
    mapping only matters when they do not)."""
    stated = stated_limits(spec)
    natural = result.natural_frequency
    if stated is not None and result.feasible and natural is not None and natural.value > 0:
        if not resolution_problems(spec, result) and all(c.passed for c in Simulator(spec, result).checks(*stated)):
            frame = f"limits.{spec.dynamics.at}"
            return FilterLimits(*stated, "stated", f"the spec's stated {frame} max_speed and max_acceleration")
    return filter_limits(spec, result, verify_dynamics(spec, result))


def verify_dynamics(spec: Spec, result: DynamicsResult) -> VerificationResult | None:
    """Simulate every dynamic requirement and map the pass region; None when the drivers are infeasible."""
    if not result.feasible or result.natural_frequency is None or result.natural_frequency.value <= 0:
        return None
    unresolved = resolution_problems(spec, result)
    if unresolved:
        return VerificationResult((), unresolved=tuple(unresolved))
    sim = Simulator(spec, result)
    if result.max_speed is None or result.max_acceleration is None:
        return VerificationResult(tuple(sim.checks(math.inf, math.inf)))
    checks = tuple(sim.checks(result.max_speed.value, result.max_acceleration.value))

    paths = pr.requirement_paths(spec)

    def flags(speed: float, acceleration: float):
        return sim.flags(speed, acceleration, paths)

    def missed(speed: float, acceleration: float) -> str | None:
        checks = sim.checks(speed, acceleration, fail_fast=True, quick=True)
        return next((c.path for c in checks if not c.passed), None)

    region = pr.map_region(spec, result, flags, WORKERS)
    unsaturated = tuple(c for c in sim.checks(math.inf, math.inf) if not c.passed)
    linear = pr.linear_only(region, spec, result)
    pair = None
    if not unsaturated and not linear:
        pair = pr.least_pair(region, missed)
        if pair is not None:
            pair = dataclasses.replace(pair, checks=tuple(sim.checks(pair.speed, pair.acceleration)))
    stated = stated_limits(spec)
    stated_checks = tuple(sim.checks(*stated)) if stated else ()
    return VerificationResult(checks, pair, region, linear, unsaturated, (), stated, stated_checks)
