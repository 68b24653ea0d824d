"""The saturated model's pass region over (V, A), per requirement and together, and its least pair.

The region is not monotone along a common factor of the paper's bounds (V_p, A_p): a
larger speed limit makes a large step overshoot more, since the loop leaves the speed
limit nearer the target and brakes on the acceleration limit. So it is mapped over a
log-spaced grid of V/V_p and A/A_p:

1. the grid: one node an octave, from an octave under the largest necessary bound
   (``floors``) to an octave above the corner where the model never saturates
   (``linear_corner``); every requirement is simulated at every node;
2. refined at its boundaries: a cell whose corners differ for a step's requirements or for
   the harmonic table's is split in four (its new nodes simulated), a uniform cell passes
   its corners' flags to its inner nodes; twice (1/4 octave, the figure's lines), then
   once more where every requirement together changes (1/8 octave, 9 %). A feature
   thinner than an octave that touches no node of the coarse grid can be missed; the
   chosen pair is simulated whatever the grid says;
3. the least pair by the criterion c = max(V/V_p, A/A_p) (the least k such that limits of
   at most k times the paper's bounds suffice): the passing node of least c, then c
   bisected along the box path (V, A) = (min(V*, c V_p), min(A*, c A_p)) from the node
   below, then each limit lowered alone while every requirement is still met (so each
   side is bounded by a requirement, named), to 1/256 octave (0.3 %).

A requirement that the model meets only where it does not saturate (at every node
where it passes, no limit is reached in its simulation) has no pair of limits: the
model must stay linear on it. Then no pair is reported, and the requirement is named.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from emaspec.analyses.constraints import path_text
from emaspec.analyses.dynamics import DynamicsResult
from emaspec.physics import saturated as sat
from emaspec.spec.model import Spec

LEVELS = 3  # halvings of the one-octave grid: 1/8 octave
TOLERANCE = 1.0 / 256  # of the least pair's factors [octave]
CRITERION = "least max(V/V_paper, A/A_paper), then each limit lowered alone"

# (V, A) -> (met, met with a limit reached) per requirement of requirement_paths, as Simulator.flags
Flags = Callable[[float, float], tuple[np.ndarray, np.ndarray]]
Missed = Callable[[float, float], "str | None"]  # (V, A) -> the first requirement missed, None if all met


@dataclass(frozen=True)
class PassRegion:
    """Where the saturated model meets each requirement over a grid of speed and acceleration limits.

    ``passes[r, j, i]``: requirement ``requirements[r]`` is met with V = speed_factors[i] V_p
    and A = acceleration_factors[j] A_p (simulated where ``evaluated[j, i]``, else taken
    from the uniform coarser cell around it). ``saturated[r, j, i]``: met there with a limit
    reached (simulated nodes only).
    """

    paper_speed: float  # V_p, the paper's bound [m/s or rad/s]
    paper_acceleration: float  # A_p [m/s^2 or rad/s^2]
    speed_factors: np.ndarray  # [-], log-spaced, columns
    acceleration_factors: np.ndarray  # [-], rows
    requirements: tuple[str, ...]
    passes: np.ndarray
    saturated: np.ndarray
    evaluated: np.ndarray
    simulations: int  # pairs simulated, the least pair's search included

    @property
    def together(self) -> np.ndarray:
        """Every requirement met [row, column]."""
        return self.passes.all(axis=0)

    @property
    def speeds(self) -> np.ndarray:
        return self.speed_factors * self.paper_speed

    @property
    def accelerations(self) -> np.ndarray:
        return self.acceleration_factors * self.paper_acceleration


@dataclass(frozen=True)
class LeastPair:
    """The least pair of limits with which the model meets every requirement, by CRITERION."""

    speed: float  # [m/s or rad/s]
    acceleration: float  # [m/s^2 or rad/s^2]
    speed_factor: float  # V / V_p [-]
    acceleration_factor: float  # A / A_p [-]
    speed_bounded_by: str  # the requirement missed just below the speed ("grid" at the grid's edge)
    acceleration_bounded_by: str
    simulations: int  # pairs simulated by the search
    checks: tuple = ()  # every requirement simulated at the pair, in full (all met)

    @property
    def factor(self) -> float:
        """The criterion's value max(V/V_p, A/A_p) [-]."""
        return max(self.speed_factor, self.acceleration_factor)


@dataclass(frozen=True)
class LinearOnly:
    """A requirement the model meets only where it never saturates on it, and the limits that takes."""

    path: str
    speed: float  # the least V at which it is unsaturated [m/s or rad/s]
    acceleration: float  # [m/s^2 or rad/s^2]


def requirement_paths(spec: Spec) -> tuple[str, ...]:
    """Every simulated requirement's path, in spec order."""
    d = spec.dynamics
    out = []
    for i, step in enumerate(d.steps):
        out.append(path_text(("dynamics", "steps", i, "response_time")))
        if step.overshoot is not None:
            out.append(path_text(("dynamics", "steps", i, "overshoot")))
    for i, band in enumerate(d.harmonic.bands if d.harmonic else ()):
        for part in ("gain", "phase"):
            bounds = getattr(band, part)
            for bound in ("min", "max"):
                if bounds is not None and getattr(bounds, bound) is not None:
                    out.append(path_text(("dynamics", "harmonic", "bands", i, part, bound)))
    return tuple(out)


def floors(spec: Spec) -> tuple[float, float]:
    """The largest necessary speed and acceleration limits [m/s, m/s^2 or rad] any requirement shows.

    Notes (bounds any limited motion obeys, not the model's): a step of size x0 from rest
    with |v| <= V and |a| <= A is at most min(V t, A t^2 / 2) from its start at t, so
    reaching 95 % of it by its response time t_r needs V >= 0.95 x0 / t_r and
    A >= 1.9 x0 / t_r^2. The first harmonic of a periodic x with |x'| <= V, |x''| <= A is at
    most (4/pi) V / omega and (4/pi) A / omega^2 (integration by parts; paper eq 4), so a
    least gain g at omega under an amplitude x0 needs V >= (pi/4) g x0 omega and
    A >= (pi/4) g x0 omega^2.
    """
    v = a = 0.0
    for s in spec.dynamics.steps:
        x0 = 0.95 * abs(s.to - s.from_)
        v, a = max(v, x0 / s.response_time), max(a, 2.0 * x0 / s.response_time**2)
    h = spec.dynamics.harmonic
    for band in h.bands if h else ():
        if band.gain is not None and band.gain.min is not None:
            w = 2 * math.pi * band.to
            g = math.pi / 4 * band.gain.min * abs(h.amplitude)
            v, a = max(v, g * w), max(a, g * w * w)
    return v, a


def linear_corner(spec: Spec, result: DynamicsResult) -> tuple[float, float]:
    """The least (V, A) at which the model never saturates on any requirement [m/s, m/s^2 or rad].

    Notes: a step of size x0 asks its largest speed kp x0 = wn x0 / (2 xi) and acceleration
    wn^2 x0 at t = 0 (paper eq 6); a sine, the peaks of its linear steady state.
    """
    wn, xi = result.natural_frequency.value, result.damping.value
    v = a = 0.0
    for s in spec.dynamics.steps:
        x0 = abs(s.to - s.from_)
        v, a = max(v, wn * x0 / (2 * xi)), max(a, wn * wn * x0)
    h = spec.dynamics.harmonic
    for p in result.harmonic_points if h else ():
        _, _, vp, ap = sat.linear_steady_state(h.amplitude, p.omega, wn, xi)
        v, a = max(v, vp), max(a, ap)
    return v, a


def _group(path: str) -> str:
    """A step's requirements refine together (``dynamics.steps[1]``), the harmonic table's too."""
    return path.rsplit(".", 1)[0] if ".steps[" in path else "dynamics.harmonic"


def _octaves(floor: float, corner: float, paper: float) -> tuple[int, int]:
    lo = math.log2(floor / paper) if floor > 0 else -3.0
    hi = math.log2(corner / paper) if corner > 0 else 0.0
    return max(-12, math.floor(min(lo, 0.0)) - 1), min(16, math.ceil(max(hi, 0.0)) + 1)


class _Mapper:
    """Simulates nodes of the fine grid (index j over A, i over V) and keeps their flags.

    The nodes of one refinement pass are independent: with a pool they are simulated on
    its threads (the kernels release the GIL), each node's flags written to its own
    cells, so the map is the same whatever the order they finish in.
    """

    def __init__(self, flags: Flags, pool, paths, vp, ap, u0, w0, nu, nw) -> None:
        self.flags, self.pool, self.index = flags, pool, {p: r for r, p in enumerate(paths)}
        self.vp, self.ap, self.u0, self.w0 = vp, ap, u0, w0
        # refinement follows each step's boundary and the harmonic table's, not each band bound's
        groups = sorted({_group(p) for p in paths})
        self.groups = np.array([[_group(p) == g for p in paths] for g in groups])
        self.together = np.ones((1, len(paths)), dtype=bool)
        self.passes = np.zeros((len(paths), nw, nu), dtype=bool)
        self.saturated = np.zeros((len(paths), nw, nu), dtype=bool)
        self.known = np.zeros((nw, nu), dtype=bool)
        self.evaluated = np.zeros((nw, nu), dtype=bool)
        self.count = 0

    def factors(self, j: int, i: int) -> tuple[float, float]:
        step = 2.0**-LEVELS
        return 2.0 ** (self.u0 + i * step), 2.0 ** (self.w0 + j * step)

    def _flags(self, node: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
        fu, fw = self.factors(*node)
        return self.flags(fu * self.vp, fw * self.ap)

    def run(self, nodes: list[tuple[int, int]]) -> None:
        """Simulate every node of ``nodes`` (on the pool's threads where there is one)."""
        results = self.pool.map(self._flags, nodes) if self.pool is not None else map(self._flags, nodes)
        for (j, i), (met, limited) in zip(nodes, results, strict=True):
            self.passes[:, j, i] = met
            self.saturated[:, j, i] = limited
            self.known[j, i] = self.evaluated[j, i] = True
        self.count += len(nodes)

    def refine(self) -> None:
        """The coarse grid, then each halving (module docstring, step 2), cell by cell in arrays.

        At a halving of cell size s a cell is uniform where its four corners agree on every
        group (each step's requirements, the harmonic table's; at the last halving, all
        together); the midpoints and centre of every other cell are simulated; then each
        node still unknown takes the flags of the lower-left corner of the first uniform
        cell that has it, in rows of cells from the lowest, each row from the left (so a
        midpoint shared by two cells takes the left one's, or the lower one's).
        """
        nw, nu = self.known.shape
        s = 2**LEVELS
        self.run([(j, i) for j in range(0, nw, s) for i in range(0, nu, s)])
        passes, known = self.passes, self.known
        while s > 1:
            h = s // 2
            groups = self.groups if s > 2 else self.together  # the last halving: together only
            met = np.stack([passes[g].all(axis=0) for g in groups])  # [group, j, i]
            low = met[:, :-1:s, :-1:s]  # each cell's lower-left corner, [group, cell row, cell column]
            uniform = ((low == met[:, :-1:s, s::s]) & (low == met[:, s::s, :-1:s]) & (low == met[:, s::s, s::s])).all(0)
            split = ~uniform
            need = np.zeros_like(known)
            for rows, cols in (
                (np.s_[h::s], np.s_[:-1:s]),  # (j + h, i)
                (np.s_[:-1:s], np.s_[h::s]),  # (j, i + h)
                (np.s_[h::s], np.s_[h::s]),  # (j + h, i + h)
                (np.s_[s::s], np.s_[h::s]),  # (j + s, i + h)
                (np.s_[h::s], np.s_[s::s]),  # (j + h, i + s)
            ):
                need[rows, cols] |= split
            self.run([(int(j), int(i)) for j, i in np.argwhere(need & ~known)])
            corner = passes[:, :-1:s, :-1:s]  # [requirement, cell row, cell column]
            # centres: one cell each
            self._fill(np.s_[h::s], np.s_[h::s], uniform, corner)
            # midpoints of vertical edges (j + h, k s): the cell on the left first, then on the right
            first, second = np.zeros((2, *uniform.shape[:1], uniform.shape[1] + 1), dtype=bool)
            first[:, 1:], second[:, :-1] = uniform, uniform
            value = np.zeros((passes.shape[0], *first.shape), dtype=bool)
            value[:, :, :-1] = corner
            value[:, :, 1:] = np.where(first[:, 1:], corner, value[:, :, 1:])
            self._fill(np.s_[h::s], np.s_[::s], first | second, value)
            # midpoints of horizontal edges (k s, i + h): the cell below first, then above
            first, second = np.zeros((2, uniform.shape[0] + 1, uniform.shape[1]), dtype=bool)
            first[1:], second[:-1] = uniform, uniform
            value = np.zeros((passes.shape[0], *first.shape), dtype=bool)
            value[:, :-1] = corner
            value[:, 1:] = np.where(first[1:], corner, value[:, 1:])
            self._fill(np.s_[::s], np.s_[h::s], first | second, value)
            s = h

    def _fill(self, rows, cols, claimed: np.ndarray, value: np.ndarray) -> None:
        """Nodes [rows, cols] still unknown where claimed take value [requirement, row, column]."""
        known = self.known[rows, cols]  # views: the assignments write the grid
        passes = self.passes[:, rows, cols]
        take = claimed & ~known
        passes[:, take] = value[:, take]
        known[take] = True


def map_region(spec: Spec, result: DynamicsResult, flags: Flags, workers: int = 1) -> PassRegion:
    """The pass region of every requirement over (V, A), refined at its boundaries.

    ``flags`` must be safe to call from ``workers`` threads at once; the region is the same
    for any number of workers (each node is simulated alone, its flags kept in its cells).
    """
    vp, ap = result.max_speed.value, result.max_acceleration.value
    fv, fa = floors(spec)
    cv, ca = linear_corner(spec, result)
    u0, u1 = _octaves(fv, cv * 1.01, vp)
    w0, w1 = _octaves(fa, ca * 1.01, ap)
    n = 2**LEVELS
    nu, nw = (u1 - u0) * n + 1, (w1 - w0) * n + 1
    if workers > 1:
        from concurrent.futures import ThreadPoolExecutor  # only here: its import costs ~50 ms

        with ThreadPoolExecutor(workers, thread_name_prefix="emaspec-region") as pool:
            m = _Mapper(flags, pool, requirement_paths(spec), vp, ap, u0, w0, nu, nw)
            m.refine()
    else:
        m = _Mapper(flags, None, requirement_paths(spec), vp, ap, u0, w0, nu, nw)
        m.refine()
    step = 2.0**-LEVELS
    return PassRegion(
        vp,
        ap,
        2.0 ** (u0 + step * np.arange(nu)),
        2.0 ** (w0 + step * np.arange(nw)),
        tuple(m.index),
        m.passes,
        m.saturated,
        m.evaluated,
        m.count,
    )


def linear_only(region: PassRegion, spec: Spec, result: DynamicsResult) -> tuple[LinearOnly, ...]:
    """The step requirements met only where the model does not saturate on the step (simulated nodes).

    A step is expected to saturate (paper figs 10, 11: its limits are those of a saturated
    motion), so a step requirement that only the linear loop meets (an overshoot limit at
    the linear model's own overshoot, say) leaves no pair of limits: the loop must stay
    linear on that step, V >= kp x0 and A >= wn^2 x0 (``linear_corner``). The harmonic
    table is a small-signal requirement the paper takes as linear (eq 8, 9): its points
    met only unsaturated just bound the limits from below.
    """
    wn, xi = result.natural_frequency.value, result.damping.value
    met = region.passes & region.evaluated[None]
    out = []
    for r, path in enumerate(region.requirements):
        if ".steps[" not in path or not met[r].any() or region.saturated[r].any():
            continue
        step = spec.dynamics.steps[int(path.split("[")[1].split("]")[0])]
        x0 = abs(step.to - step.from_)
        out.append(LinearOnly(path, wn * x0 / (2 * xi), wn * wn * x0))
    return tuple(out)


def _least(mask: np.ndarray, region: PassRegion) -> tuple[int, int]:
    """The node of mask with the least max(V/V_p, A/A_p), then the least other factor."""
    js, is_ = np.nonzero(mask)
    fu, fw = region.speed_factors[is_], region.acceleration_factors[js]
    k = int(np.lexsort((np.minimum(fu, fw), np.maximum(fu, fw)))[0])
    return int(js[k]), int(is_[k])


class _Search:
    """The least pair's polish in log2 factors (u, w), every probe a fail-fast simulation."""

    def __init__(self, missed: Missed, vp: float, ap: float, u_floor: float, w_floor: float) -> None:
        self.first_missed, self.vp, self.ap = missed, vp, ap
        self.floor = (u_floor, w_floor)
        self.count = 0

    def missed(self, u: float, w: float) -> str | None:
        """The first requirement missed at (u, w), or None where every one is met."""
        self.count += 1
        return self.first_missed(2.0**u * self.vp, 2.0**w * self.ap)

    def along_box(self, u: float, w: float, step: float) -> tuple[float, float]:
        """From a passing (u, w): the least c on (min(u, c), min(w, c)) above max(u, w) - step."""
        hi = max(u, w)
        lo = hi - step
        if self.missed(min(u, lo), min(w, lo)) is None:
            return min(u, lo), min(w, lo)
        while hi - lo > TOLERANCE:
            mid = 0.5 * (lo + hi)
            if self.missed(min(u, mid), min(w, mid)) is None:
                hi = mid
            else:
                lo = mid
        return min(u, hi), min(w, hi)

    def lower(self, u: float, w: float, axis: int, step: float) -> tuple[float, str]:
        """From a passing (u, w): the least value of one coordinate alone that still passes, and why not less."""
        pair = [u, w]
        lo, why = pair[axis], None
        while why is None:
            if lo <= self.floor[axis]:
                return lo, "grid"
            hi = lo
            lo = max(lo - step, self.floor[axis])
            pair[axis] = lo
            why = self.missed(*pair)
        while hi - lo > TOLERANCE:
            mid = 0.5 * (lo + hi)
            pair[axis] = mid
            miss = self.missed(*pair)
            if miss is None:
                hi = mid
            else:
                lo, why = mid, miss
        return hi, why


def least_pair(region: PassRegion, missed: Missed) -> LeastPair | None:
    """The least passing pair by CRITERION, simulated at the end; None where no node passes."""
    together = region.together & region.evaluated
    if not together.any():
        return None
    j, i = _least(together, region)
    step = 2.0**-LEVELS
    u, w = math.log2(region.speed_factors[i]), math.log2(region.acceleration_factors[j])
    search = _Search(
        missed,
        region.paper_speed,
        region.paper_acceleration,
        math.log2(region.speed_factors[0]),
        math.log2(region.acceleration_factors[0]),
    )
    pair = list(search.along_box(u, w, step))
    why = ["", ""]
    for axis in (0, 1) if pair[0] <= pair[1] else (1, 0):  # the free side first, then the binding one
        pair[axis], why[axis] = search.lower(pair[0], pair[1], axis, step)
    fu, fw = 2.0 ** pair[0], 2.0 ** pair[1]
    return LeastPair(fu * region.paper_speed, fw * region.paper_acceleration, fu, fw, why[0], why[1], search.count)
