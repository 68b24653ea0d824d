"""Time-domain verification of the dynamic drivers with the saturated model (paper fig 7).

Every requirement is simulated at the paper's speed and acceleration bounds (V_p, A_p:
the drivers max_speed and max_acceleration, eq 8-11), which the paper calls optimistic
(figs 10, 11). Then the model's pass region over (V, A) is mapped and its least pair
found (emaspec.analyses.pass_region): the verified model limits, met within the
tolerances of a pass (emaspec.analyses.simulated), which the mission filter takes.
max_speed and max_acceleration stay the paper's bounds; the verified limits are reported
beside them. ``normative_pair``: the pair the document makes normative, at least the least
pair and the limits other sources ask, raised until the model meets every requirement
strictly with it (``Check.strict``: no tolerance, so a response time within one sample of
its limit is a miss).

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

__all__ = [
    "Check",
    "NormativePair",
    "Unresolved",
    "VerificationResult",
    "document_limits",
    "normative_pair",
    "raise_until_strict",
    "run_checks",
    "verify_dynamics",
]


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
    with), "normative" (the pair the document states, ``document_limits``: the specified
    actuator's), "verified" (the least pair of the pass region, where no raise of it passes
    strictly), "linear" (no pair of limits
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
    with them, else the document's normative pair (``document_limits``: the actuator the document
    specifies, the one its FMU carries), else the verified least pair, else the linear loop (no
    limit); never limits the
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
    if stated is not None and all(c.strict for c in v.stated_checks):
        return FilterLimits(*stated, "stated", f"the spec's stated {frame} max_speed and max_acceleration")
    why = ""
    if stated is not None:
        why = f"; the stated {frame} limits miss {next(c.path for c in v.stated_checks if not c.strict)}"
    document = document_limits(spec, result, v)
    if document is not None:  # the specified actuator: the limits its document states (and its FMU carries)
        return FilterLimits(
            document[0],
            document[1],
            "normative",
            "the document's normative limits, the most severe of the stated, the verified least pair and the "
            f"hinge's through the kinematics raised until every dynamic requirement is met strictly{why}",
        )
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
        if not resolution_problems(spec, result) and all(c.strict for c in Simulator(spec, result).checks(*stated)):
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


# the raise's resolution [octave]: 0.07 %, finer than the least pair's 1/256 octave, since it
# only has to clear a margin the tolerances of a pass hid (TVC: 8.7e-5 s on 0.571 s)
RAISE_TOLERANCE = 1.0 / 1024
RAISE_OCTAVES = 10.0  # the furthest a limit is raised: 1024 times; beyond, no pair is given


def raise_until_strict(
    sim: Simulator, speed: float, acceleration: float, axes: tuple[bool, bool]
) -> tuple[float, float, tuple[Check, ...]] | None:
    """The least raise of (V, A) with which every requirement is met strictly (``Check.strict``).

    Raises V [m/s or rad/s] and A [m/s^2 or rad/s^2] by a common factor 2^t along ``axes``
    ((raise V, raise A)): (V 2^(t u), A 2^(t w)), u, w in {0, 1}, the least t >= 0 found by
    doubling from RAISE_TOLERANCE then bisection to it; t = 0 where (V, A) already passes. The
    region is not monotone, so the answer is simulated in full, never inferred: (V, A, its
    checks), or None where no t up to RAISE_OCTAVES passes.
    """
    u, w = (1.0 if a else 0.0 for a in axes)

    def at(t: float) -> tuple[float, float]:
        return speed * 2.0 ** (t * u), acceleration * 2.0 ** (t * w)

    def passes(t: float) -> bool:
        return all(c.strict for c in sim.checks(*at(t), fail_fast=True, quick=True, strict=True))

    if passes(0.0):
        return speed, acceleration, tuple(sim.checks(speed, acceleration))
    lo, hi = 0.0, RAISE_TOLERANCE
    while not passes(hi):
        lo, hi = hi, 2.0 * hi
        if hi > RAISE_OCTAVES:
            return None
    while hi - lo > RAISE_TOLERANCE:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if passes(mid) else (mid, hi)
    checks = tuple(sim.checks(*at(hi)))
    if not all(c.strict for c in checks):  # pragma: no cover - a quick run that passes is a full one
        return None
    return (*at(hi), checks)


@dataclass(frozen=True)
class NormativePair:
    """The speed and acceleration limits the document makes normative, in the dynamics' frame.

    ``speed`` [m/s or rad/s] and ``acceleration`` [m/s^2 or rad/s^2] are at least the
    floors asked (the most severe of every other source: stated limits, the hinge's through
    the kinematics, the verified least pair), raised where the model misses a requirement
    with the floors: ``raised`` says which ("" none, "acceleration", "speed and
    acceleration"). ``checks``: every requirement simulated there, each strictly met.
    """

    speed: float
    acceleration: float
    raised: str
    checks: tuple[Check, ...]
    missed: str = ""  # the requirement the floors miss strictly, where they were raised


def normative_pair(spec: Spec, result: DynamicsResult, speed: float, acceleration: float) -> NormativePair | None:
    """The least pair at or above the floors (V, A) with which every dynamic requirement is met strictly.

    The acceleration alone is raised first (a stated or hinge speed is what the aircraft
    maker needs; more speed with too little acceleration overshoots, paper fig 7), then both
    by a common factor; None where neither passes within RAISE_OCTAVES.
    """
    sim = Simulator(spec, result)
    for axes, what in (((False, True), "acceleration"), ((True, True), "speed and acceleration")):
        found = raise_until_strict(sim, speed, acceleration, axes)
        if found is not None:
            v, a, checks = found
            if (v, a) == (speed, acceleration):
                return NormativePair(v, a, "", checks)
            at_floors = sim.checks(speed, acceleration, fail_fast=True, strict=True)
            missed = next((c.path for c in at_floors if not c.strict), "")
            return NormativePair(v, a, what, checks, missed)
    return None


def in_shown(value: float, unit: str) -> float:
    """A speed or acceleration [SI: m/s, m/s^2, rad/s, rad/s^2] in the unit documents show it in
    (mm/s, mm/s^2, deg/s, deg/s^2): ``unit`` is the motion's, "m" or "rad"."""
    return value * ((180.0 / math.pi) if unit == "rad" else 1e3)


def round_up_shown(value: float, unit: str) -> float:
    """``value`` [SI] rounded up to the four significant digits it is shown with (``in_shown``), in SI."""
    x = in_shown(value, unit)
    if not math.isfinite(x) or x <= 0:
        return value
    step = 10.0 ** (math.floor(math.log10(x)) - 3)
    up = math.ceil(round(x / step, 6)) * step
    return value if up <= x else up / in_shown(1.0, unit)


def shown_pair(spec: Spec, result: DynamicsResult, found: NormativePair, unit: str) -> tuple[float, float, tuple]:
    """(V, A, checks): ``found``'s pair rounded up to the four significant digits shown, where the
    saturated model still meets every dynamic requirement strictly there (a supplier builds to the
    printed value). The region is not monotone: else the pair is raised from the rounded floors and
    rounded again, a few times at most. ``unit`` "m" or "rad", the motion's; V, A [SI]."""
    sim = Simulator(spec, result)
    pair = found
    for _ in range(4):
        speed, accel = round_up_shown(pair.speed, unit), round_up_shown(pair.acceleration, unit)
        if (speed, accel) == (pair.speed, pair.acceleration):
            return speed, accel, pair.checks
        checks = tuple(sim.checks(speed, accel))
        if all(c.strict for c in checks):
            return speed, accel, checks
        again = normative_pair(spec, result, speed, accel)
        if again is None:
            break
        pair = again
    return found.speed, found.acceleration, found.checks  # pragma: no cover - no rounded pair passes


def document_limits(spec: Spec, result: DynamicsResult, v: VerificationResult | None, kinematics=None):
    """(V, A, NormativePair): the speed and acceleration limits the document states (emaspec.report.limits),
    in the dynamics' frame [m/s, m/s^2 or rad/s, rad/s^2]; None without a verified least pair or where
    no raise of the floors passes.

    The floors are the most severe of the dynamics' frame's stated max_speed and max_acceleration,
    the verified least pair and, at the actuator, the hinge's limits through the kinematics
    (``kinematics``: emaspec.analyses.kinematics.analyse_kinematics, found here when None); then
    raised until every dynamic requirement is met strictly (``normative_pair``) and rounded up to the
    digits shown, verified there (``shown_pair``). A mission extreme is a floor of the document only
    where the mission was not filtered: never where these limits filter it.
    """
    if v is None or v.unresolved or v.limits is None:
        return None
    at = spec.dynamics.at
    speed, accel = v.limits.speed, v.limits.acceleration
    section = getattr(spec.limits, at) if spec.limits else None
    if section is not None:
        speed = max(speed, section.max_speed or 0.0)
        accel = max(accel, section.max_acceleration or 0.0)
    if at == "actuator":
        if kinematics is None:
            from emaspec.analyses.kinematics import analyse_kinematics

            kinematics = analyse_kinematics(spec, result)
        for d in kinematics.drivers if kinematics else ():
            if d.name == "actuator_max_speed":
                speed = max(speed, d.value)
            elif d.name == "actuator_max_acceleration":
                accel = max(accel, d.value)
    found = normative_pair(spec, result, speed, accel)
    if found is None:
        return None
    unit = "rad" if at == "hinge" or spec.actuator.motion == "rotary" else "m"
    shown_speed, shown_accel, _ = shown_pair(spec, result, found, unit)
    return shown_speed, shown_accel, found
