"""The verification's shortcuts give the answers of the plain simulations, to the last bit.

What is compared: the kernels' memo (emaspec.physics.saturated_kernel.step_response and
sine_response with a memo, against the same calls without one), Simulator.flags (against
the flags of Simulator.checks, as the pass region took them before), the refinement of
the pass region in arrays (against the cell-by-cell loop it replaced, kept below as the
reference) and the map on two threads (against one). Every comparison is equality, not a
tolerance: the documents must stay byte-identical (benchmarks/verify_identity.py compares
whole outputs between two trees).
"""

from __future__ import annotations

import itertools
import math
import random

import numpy as np
import pytest

import emaspec
from emaspec.analyses import pass_region as pr
from emaspec.analyses import simulated
from emaspec.analyses.dynamics import analyse_dynamics
from emaspec.physics import saturated as sat
from emaspec.physics import saturated_kernel as kernel
from tests.conftest import SPECS

DT = 1e-4


@pytest.fixture(scope="module", params=["tvc.yaml", "aileron.yaml"])
def shipped(request):
    spec = emaspec.load_spec(SPECS / request.param).spec
    return spec, analyse_dynamics(spec)


def _limits(rng: random.Random, n: int) -> list[tuple[float, float]]:
    """(V, A) pairs on a coarse log grid (rows and columns repeat, as on the map) and off it."""
    grid = [2.0**k for k in range(-6, 5)]
    pairs = [(0.2 * v, 3.0 * a) for v, a in itertools.product(grid, grid)]
    pairs += [(0.2 * 2 ** rng.uniform(-6, 4), 3.0 * 2 ** rng.uniform(-6, 4)) for _ in range(n)]
    pairs += [(math.inf, math.inf), (math.inf, 3.0), (0.2, math.inf)]
    rng.shuffle(pairs)
    return pairs


@pytest.mark.parametrize(
    "x_from, x_to, limits",
    [(0.0, 0.0175, None), (0.0, 0.0175, (0.1, 0.05)), (-0.1, 0.1, (0.3, 0.02)), (0.0, 0.001, (0.05, None))],
)
def test_step_memo_gives_the_answer_of_a_fresh_simulation(x_from, x_to, limits):
    # every pair in a shuffled order, each with the duration step_duration gives it (so n_max
    # varies with the limits, as in the verification) and with a fixed one
    rng = random.Random(12)
    memo: dict = {}
    calls = 0
    for speed, acceleration in _limits(rng, 60):
        loop = sat.Loop(53.0, 0.7, speed, acceleration)
        finite = math.isfinite(speed * acceleration)
        for duration in (2.0, 0.6 + (abs(x_to - x_from) / speed + speed / acceleration if finite else 0.0)):
            fresh = kernel.step_response(loop, x_from, x_to, duration, DT, limits)
            assert kernel.step_response(loop, x_from, x_to, duration, DT, limits, memo) == fresh
            calls += 1
    runs = memo[next(iter(memo))]
    kept = len(runs["free"]) + sum(
        len(v) for d in ("speed_free", "acceleration_free", "both") for v in runs[d].values()
    )
    assert kept < calls  # some answers came from the memo


def test_step_memo_answers_without_simulating(monkeypatch):
    # a step the limits never touch is the same under any higher limits: the second call does
    # not run the kernel
    memo: dict = {}
    loop = sat.Loop(53.0, 0.7, 10.0, 1e4)
    first = kernel.step_response(loop, 0.0, 0.01, 2.0, DT, None, memo)
    assert not first[2] and first[3]  # unsaturated, proven settled

    def fail(*args):
        raise AssertionError("simulated again")

    monkeypatch.setattr(kernel, "_step", fail)
    assert kernel.step_response(sat.Loop(53.0, 0.7, 20.0, 2e4), 0.0, 0.01, 2.0, DT, None, memo) == first


@pytest.mark.parametrize("f", [2.0, 7.0])
def test_sine_memo_gives_the_answer_of_a_fresh_simulation(f):
    # the demand's sines read from the table, and answers of runs whose limits act the same way
    rng = random.Random(5)
    w = 2 * math.pi * f
    x0, v0, _, _ = sat.linear_steady_state(0.0175, w, 53.0, 0.7)
    memo: dict = {}
    for speed, acceleration in _limits(rng, 20)[:60]:
        loop = sat.Loop(53.0, 0.7, speed, acceleration)
        fresh = kernel.sine_response(loop, 0.0175, w, 5, DT, x0, v0, 2)
        assert kernel.sine_response(loop, 0.0175, w, 5, DT, x0, v0, 2, memo) == fresh
    assert sum(1 for k in memo if k[0] == "sine") == 1 and sum(len(v) for k, v in memo.items() if k[0] == "sine") < 60


def test_sine_table_is_the_computed_demand():
    # a second run at the same frequency reads the sines the first computed: the same bits as a
    # run that computes them (not merely close)
    w = 2 * math.pi * 3.0
    x0, v0, _, _ = sat.linear_steady_state(0.01, w, 40.0, 0.6)
    memo: dict = {}
    kernel.sine_response(sat.Loop(40.0, 0.6, 0.1, 5.0), 0.01, w, 6, DT, x0, v0, 2, memo)
    other = sat.Loop(40.0, 0.6, 0.07, 4.0)  # limits that act differently: simulated, from the table
    assert kernel.sine_response(other, 0.01, w, 6, DT, x0, v0, 2, memo) == kernel.sine_response(
        other, 0.01, w, 6, DT, x0, v0, 2
    )


class _FlagsOf:
    """Simulator.flags in the requirement order of the pass region."""

    def __init__(self, spec, result, memo: bool = True) -> None:
        self.sim, self.paths = simulated.Simulator(spec, result, memo), pr.requirement_paths(spec)

    def __call__(self, speed: float, acceleration: float):
        return self.sim.flags(speed, acceleration, self.paths)


def _flags_from_checks(checks, paths):
    """The pass region's flags as it took them from Simulator.checks before Simulator.flags."""
    index = {p: r for r, p in enumerate(paths)}
    rows = np.array([index[c.path] for c in checks], dtype=np.intp)
    missed = np.array([not c.passed for c in checks], dtype=float)
    limited = np.array([c.saturated for c in checks], dtype=float)
    met = np.bincount(rows, weights=missed, minlength=len(paths)) == 0
    return met, (np.bincount(rows, weights=limited, minlength=len(paths)) > 0) & met


def _same_region(a: pr.PassRegion, b: pr.PassRegion) -> None:
    assert a.requirements == b.requirements and a.simulations == b.simulations
    for name in ("speed_factors", "acceleration_factors", "passes", "saturated", "evaluated"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_flags_are_the_flags_of_the_checks(shipped):
    # every node the map simulates, in the map's order (the memo warm as in the verification),
    # against the checks of a simulator without a memo
    spec, result = shipped
    flags = _FlagsOf(spec, result)
    region = pr.map_region(spec, result, flags)
    plain = simulated.Simulator(spec, result, memo=False)
    j, i = np.nonzero(region.evaluated)
    for speed, acceleration in zip(region.speeds[i], region.accelerations[j], strict=True):
        met, limited = flags(speed, acceleration)
        ref_met, ref_limited = _flags_from_checks(plain.checks(speed, acceleration, quick=True), flags.paths)
        assert np.array_equal(met, ref_met) and np.array_equal(limited, ref_limited)


def test_verification_with_the_memo_is_the_verification_without(shipped, monkeypatch):
    # the whole result: checks at the paper's bounds, region, least pair (and its search's
    # count), the stated limits' checks, and the filter limits the reduction takes
    from emaspec.analyses import verification

    spec, result = shipped
    with_memo = verification.verify_dynamics(spec, result)
    monkeypatch.setattr(verification, "Simulator", lambda s, r: simulated.Simulator(s, r, memo=False))
    without = verification.verify_dynamics(spec, result)
    _same_region(with_memo.region, without.region)
    assert with_memo.limits == without.limits and with_memo.checks == without.checks
    assert with_memo.stated_checks == without.stated_checks
    assert verification.filter_limits(spec, result, with_memo) == verification.filter_limits(spec, result, without)


def test_map_on_two_threads_is_the_serial_map(shipped):
    spec, result = shipped
    serial = pr.map_region(spec, result, _FlagsOf(spec, result), workers=1)
    _same_region(pr.map_region(spec, result, _FlagsOf(spec, result), workers=2), serial)


class _CellLoop(pr._Mapper):
    """The refinement as it was before it ran in arrays: cell by cell (the reference)."""

    def refine(self) -> None:
        nw, nu = self.known.shape
        s = 2**pr.LEVELS
        self.run([(j, i) for j in range(0, nw, s) for i in range(0, nu, s)])
        while s > 1:
            half = s // 2
            todo, uniform = set(), []
            for j in range(0, nw - 1, s):
                for i in range(0, nu - 1, s):
                    corners = self.passes[:, (j, j, j + s, j + s), (i, i + s, i, i + s)]
                    groups = self.groups if s > 2 else self.together
                    grouped = np.array([corners[g].all(axis=0) for g in groups])
                    if (grouped == grouped[:, :1]).all():
                        uniform.append((j, i))
                    else:
                        todo.update(
                            ((j + half, i), (j, i + half), (j + half, i + half), (j + s, i + half), (j + half, i + s))
                        )
            self.run([(j, i) for j, i in sorted(todo) if not self.known[j, i]])
            for j, i in uniform:
                for jj, ii in (
                    (j + half, i),
                    (j, i + half),
                    (j + half, i + half),
                    (j + s, i + half),
                    (j + half, i + s),
                ):
                    if not self.known[jj, ii]:
                        self.passes[:, jj, ii] = self.passes[:, j, i]
                        self.known[jj, ii] = True
            s = half


PATHS = (
    "dynamics.steps[0].response_time",
    "dynamics.steps[0].overshoot",
    "dynamics.steps[1].response_time",
    "dynamics.harmonic.bands[0].gain.min",
    "dynamics.harmonic.bands[0].phase.min",
)


def _synthetic(seed: int):
    """Flags of five requirements over log2 factors (u, w): bands, rings, stripes, specks (not monotone)."""
    rng = np.random.default_rng(seed)
    centre, radius = rng.uniform(-1, 3, 2), rng.uniform(0.5, 2.5)
    cut, slope, speck = rng.uniform(-2, 2, 3)

    def flags(u: float, w: float) -> tuple[np.ndarray, np.ndarray]:
        ring = abs(math.hypot(u - centre[0], w - centre[1]) - radius) > 0.3
        met = np.array(
            [
                u + w > cut,
                ring,
                w - slope * u > cut or math.sin(3 * u) > 0.8,
                math.floor(2 * u) % 3 != 0,
                abs(math.sin(7 * u + 5 * w + speck)) > 0.05,  # thin features the coarse grid can miss
            ]
        )
        return met, met & (u < 1.0)

    return flags


@pytest.mark.parametrize("seed", range(8))
def test_refinement_in_arrays_is_the_cell_loop(seed):
    flags = _synthetic(seed)
    made = []
    for cls in (pr._Mapper, _CellLoop):
        m = cls(lambda v, a: flags(math.log2(v), math.log2(a)), None, PATHS, 1.0, 1.0, -3, -4, 6 * 8 + 1, 7 * 8 + 1)
        m.refine()
        made.append(m)
    new, old = made
    assert (new.known & ~new.evaluated).any() and new.count > 7 * 8  # cells split and cells filled
    assert new.count == old.count
    for name in ("passes", "saturated", "known", "evaluated"):
        assert np.array_equal(getattr(new, name), getattr(old, name)), name


# _reuse's rules on a hand-made run (what the kernel's trace says; kp = kva = 1, so a run
# stops on the stopping rule at r where r <= V and r <= A): under V = 1, A = 1 it asked at
# most 0.5 of each, so no limit acted and any limits above 0.5 give the same trajectory
ANSWER = (0.3, 0.01, False, True)


def _run(proven: bool, n: int = 100, n_max: int = 1000, r_before: float = 2.0, r_all: float = 0.9, r_end: float = 0.9):
    return (1.0, 1.0, n_max, ANSWER, n, proven, 0.5, 0.5, r_before, r_all, r_end)


@pytest.mark.parametrize(
    "run, limits, n_max, reused",
    [
        (_run(True), (1.5, 1.5), 1000, True),  # stops again between the last change and n
        (_run(True), (0.95, 3.0), 1000, True),  # r_end = 0.9 still meets V = 0.95
        (_run(True), (0.8, 1.0), 1000, False),  # would stop after n: not known to be the same
        (_run(True), (2.5, 2.5), 1000, False),  # r_before = 2 meets them: it could stop before the last change
        (_run(True), (1.5, 1.5), 50, False),  # its own n_max ends it before n
        (_run(True), (0.4, 1.0), 1000, False),  # the speed limit would act (0.5 asked)
        (_run(False, n=100, r_all=0.9), (0.8, 0.8), 1000, True),  # stopped on the misses, no stop on the rule
        (_run(False, n=100, r_all=0.9), (1.5, 1.5), 1000, False),  # would stop on the rule first
        (_run(False, n=1000, r_all=0.9), (0.8, 0.8), 1000, True),  # ran to n_max: the same n_max
        (_run(False, n=1000, r_all=0.9), (0.8, 0.8), 2000, False),  # a longer run could still settle
    ],
)
def test_step_reuse_rules(run, limits, n_max, reused):
    assert (kernel._reuse(run, n_max, 1.0, 1.0, *limits) is not None) == reused


def test_sine_tables_stop_at_their_budget(monkeypatch):
    # beyond SINE_TABLE_BYTES the sines are computed each time (no table kept): the same answers
    w = 2 * math.pi * 4.0
    x0, v0, _, _ = sat.linear_steady_state(0.01, w, 40.0, 0.6)
    loops = [sat.Loop(40.0, 0.6, v, a) for v, a in ((0.1, 5.0), (0.07, 4.0), (0.05, 9.0))]
    kept: dict = {}
    answers = [kernel.sine_response(loop, 0.01, w, 6, DT, x0, v0, 2, kept) for loop in loops]
    monkeypatch.setattr(kernel, "SINE_TABLE_BYTES", 0)
    none: dict = {}
    assert [kernel.sine_response(loop, 0.01, w, 6, DT, x0, v0, 2, none) for loop in loops] == answers
    assert "sine table bytes" in kept and "sine table bytes" not in none
    assert not any(isinstance(v, np.ndarray) for v in none.values())
