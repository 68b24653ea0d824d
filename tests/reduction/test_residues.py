"""A fleet's rainflow count is the count of its history (issue 23): residues kept, joined in order.

References: the `rainflow` package (ASTM E1049-85, section 5.4.4; a test extra) on the
concatenated record, every cycle binned as emaspec bins it. Counts are sums of halves and
wholes, exact in floating point, so the comparisons are exact (==), not approximate.
"""

from __future__ import annotations

import itertools
import math
from functools import reduce

import numpy as np
import pytest
import rainflow

import emaspec
from emaspec import reduced as out
from emaspec.physics import rainflow as rf
from emaspec.profile.readers import write_parquet
from emaspec.reduction import reduce_spec


def _binned(series, width, bins=rf.BINS) -> np.ndarray:
    """The rainflow package's cycles of ``series`` in emaspec's bins (module docstring of emaspec.physics.rainflow)."""
    h = np.zeros((bins, bins))
    for r, m, c, _, _ in rainflow.extract_cycles(series):
        h[min(int(r / width), bins - 1), min(max(math.floor(m / width) + bins // 2, 0), bins - 1)] += c
    return h


def _count(x) -> rf.Rainflow:
    c = rf.Rainflow()
    c.add(x)
    c.finish()
    return c


def _series(rng, n):
    # a random walk rounded to 0 or 1 decimal: plateaus and equal values at joints, the ties of the rule
    return np.round(rng.standard_normal(n).cumsum(), int(rng.integers(0, 2)))


def _tree(counts, rng):
    """The counts merged in their order, in a random grouping (merge is associative, not commutative)."""
    if len(counts) == 1:
        return counts[0]
    k = int(rng.integers(1, len(counts)))
    return _tree(counts[:k], rng).merge(_tree(counts[k:], rng))


def test_a_record_cut_anywhere_counts_as_the_whole_in_any_grouping():
    rng = np.random.default_rng(23)
    for _ in range(200):
        x = _series(rng, int(rng.integers(2, 400)))
        k = int(rng.integers(2, min(20, x.size) + 1))
        cuts = np.sort(rng.choice(np.arange(1, x.size), size=k - 1, replace=False))
        parts = np.split(x, cuts)
        if rng.random() < 0.3:  # each file ends on the sample the next begins with (a bench's joint)
            parts = [np.concatenate((p, q[:1])) for p, q in itertools.pairwise(parts)] + [parts[-1]]
        counts = [_count(p) for p in parts]
        whole = _count(x).final()
        for merged in (reduce(rf.Rainflow.merge, counts), _tree(counts, rng)):
            merged = merged.final()
            assert merged.width == whole.width
            assert np.array_equal(merged.hist, whole.hist)
            assert np.array_equal(merged.hist, _binned(x, whole.width))


def test_the_residue_of_a_repeated_record_stabilises_after_two_copies():
    # derivation: emaspec.physics.rainflow's module docstring; checked here on random records
    rng = np.random.default_rng(24)
    for _ in range(300):
        q = _count(_series(rng, int(rng.integers(2, 300)))).residue
        _, q2 = rf._closed(np.concatenate((q, q)))
        c3, q3 = rf._closed(np.concatenate((q2, q)))
        c4, q4 = rf._closed(np.concatenate((q3, q)))
        assert np.array_equal(q3, q2) and np.array_equal(q4, q3)
        assert all(np.array_equal(a, b) for a, b in zip(c3, c4, strict=True))


def test_a_record_repeated_n_times_counts_as_n_copies_in_a_row():
    rng = np.random.default_rng(25)
    for _ in range(150):
        x = _series(rng, int(rng.integers(2, 150)))
        n = int(rng.integers(1, 8))
        got = _count(x).repeated(n).final()
        assert np.array_equal(got.hist, _binned(np.tile(x, n), got.width))
    # n large without O(n) work: n copies = n H + C_2 + (n - 2) C_3, the cycles of the copies
    # 1..8 extrapolated linearly from the eighth on (exact: counts are halves, far below 2^53)
    x = _series(rng, 500)
    c = _count(x)
    eight, nine = c.repeated(8).final(), c.repeated(9).final()
    big = c.repeated(10**9).final()
    assert big.width == eight.width == nine.width
    assert np.array_equal(big.hist, eight.hist + (10**9 - 8) * (nine.hist - eight.hist))


def test_a_flight_alone_still_counts_its_residue_as_half_cycles():
    # the document's count of one flight (count 1) is the standard's: the residue as half cycles
    rng = np.random.default_rng(26)
    for _ in range(50):
        x = _series(rng, int(rng.integers(0, 200)))
        got = _count(x).final()
        want = {}
        for r, m, c in rf.extract_cycles(x):
            want[r, m] = want.get((r, m), 0.0) + c
        assert got.hist.sum() == sum(want.values())
        if x.size:
            assert np.array_equal(got.hist, _binned(x, got.width)) or got.width is None


def test_stated_bins_and_range_power_sums():
    # a stated width fixes the edges (the same for every file); the sums of range powers are the
    # package's cycles' sums (rtol 1e-12: the same products, summed in another order)
    rng = np.random.default_rng(27)
    x = _series(rng, 3000)
    laws = (rf.RangeLaw(3.0), rf.RangeLaw(5.0, 4.0), rf.RangeLaw(9.0, 0.0, 4.0))
    c = rf.Rainflow(rf.Binning(64, 0.5), laws)
    c.add(x)
    c.finish()
    c = c.final()
    assert c.width == 0.5 and c.range_edges().size == 65 and c.mean_edges()[0] == -16.0
    assert np.array_equal(c.hist, _binned(x, 0.5, 64))
    cycles = [(r, n) for r, _, n, _, _ in rainflow.extract_cycles(x)]
    for law, got in zip(laws, c.sums, strict=True):
        want = sum(n * r**law.exponent for r, n in cycles if law.low <= r < law.high)
        assert got == pytest.approx(want, rel=1e-12)


# ---- through the reduction: files of a fleet, serial and on a local Dask cluster ------------------

SPEC = """emaspec: 1
actuator: {{id: FL, name: Fleet, motion: linear}}
limits: {{actuator: {{travel: [-40 mm, 40 mm]}}}}
transmission: {{screw_pitch: 5 mm}}
mission:
  profiles:
    - {{id: fleet, {files}, at: actuator, columns: {{time: t, position: x, load: f}}, adapt: {{dynamics: false}}}}
  equivalents: {{step_phase: null{extra}}}
"""


def _reduce(folder, name, files, extra="", **kw):
    path = folder / name
    path.write_text(SPEC.format(files=files, extra=extra))
    r = emaspec.compute_drivers(path, verify=False)
    assert not [f for f in r.check.findings if f.level == "error"], r.check.findings
    return reduce_spec(r.check.loaded.spec, path, r.dynamics, **kw)


def _record(n: int, seed: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 0.01
    x = 0.01 * np.sin(2 * np.pi * 0.3 * t) + 2e-4 * rng.standard_normal(n).cumsum()
    f = 6e3 * np.sin(2 * np.pi * 0.13 * t) + 800 * rng.standard_normal(n).cumsum() / math.sqrt(n)
    return {"t": t, "x": x, "f": f}


@pytest.fixture(scope="module")
def split(tmp_path_factory):
    """One record, and the same record cut at random points into k files (k = 2, 7, 20), in name order."""
    folder = tmp_path_factory.mktemp("split")
    table = _record(6000, 1)
    write_parquet(folder / "whole.parquet", table)
    rng = np.random.default_rng(2)
    for k in (2, 7, 20):
        cuts = np.sort(rng.choice(np.arange(10, 5990), size=k - 1, replace=False))
        (folder / f"k{k}").mkdir()
        for i, rows in enumerate(np.split(np.arange(6000), cuts)):
            write_parquet(folder / f"k{k}" / f"part-{i:02d}.parquet", {c: v[rows] for c, v in table.items()})
    return folder, table


@pytest.mark.parametrize("k", [2, 7, 20])
def test_a_record_split_into_k_flights_counts_as_the_single_file(split, k):
    folder, table = split
    whole = _reduce(folder, "whole.yaml", "file: whole.parquet, count: 1").mission.cycles
    fleet = _reduce(folder, f"k{k}.yaml", f'files: ["k{k}/*.parquet"], count: 1')
    assert fleet.mission.cycles == whole  # the matrices, the edges, the spectra, bit for bit
    assert fleet.profiles[0].cycles == whole
    assert np.array_equal(_matrix(whole.load), _binned(table["f"], whole.load.width))
    assert np.array_equal(_matrix(whole.stroke), _binned(table["x"], whole.stroke.width))
    if k == 20:  # the same on two worker threads (dask.distributed's LocalCluster, a test extra)
        pytest.importorskip("distributed")
        parallel = _reduce(folder, f"k{k}.yaml", f'files: ["k{k}/*.parquet"], count: 1', workers=2)
        assert out.to_yaml(parallel) == out.to_yaml(fleet)


@pytest.mark.parametrize("k", [2, 20])
def test_a_record_split_into_k_segments_is_the_single_file_byte_for_byte(split, k):
    # segments are one flight's files joined into one record: every figure the single file's,
    # F_RMC included (its sums add in the same order); the document differs only in its provenance
    folder, _ = split
    whole = _reduce(folder, "whole.yaml", "file: whole.parquet, count: 3")
    seg = _reduce(folder, f"s{k}.yaml", f'segments: ["k{k}/*.parquet"], count: 3')
    assert seg.mission.dynamic_load == whole.mission.dynamic_load
    assert seg.profiles[0].dynamic_load == whole.profiles[0].dynamic_load
    assert seg.mission.cycles == whole.mission.cycles and seg.mission.fatigue == whole.mission.fatigue


def _matrix(count) -> np.ndarray:
    h = np.zeros((len(count.range_edges) - 1,) * 2)
    for i, j, c in count.cells:
        h[int(i), int(j)] = c
    return h


def _gag_flight(rng) -> np.ndarray:
    """A flight's load (any unit): from 0 up to about +8, down to about -3, back to 0, with noise."""
    legs = [np.linspace(0, 8, 300), np.linspace(8, -3, 400), np.linspace(-3, 0, 300)]
    return np.concatenate(legs) + 0.3 * rng.standard_normal(1000)


def test_the_ground_air_ground_cycle_of_a_fleet_is_in_the_matrix(tmp_path):
    # issue 23's fleet: 20 flights of +8 then -3 with noise. The reference is the rainflow package
    # on the 20 flights in a row; counted flight by flight (the old way) sum n S^3 is 1.34 times less.
    rng = np.random.default_rng(3)
    flights = [_gag_flight(rng) for _ in range(20)]
    (tmp_path / "gag").mkdir()
    for i, f in enumerate(flights):
        t = np.arange(f.size) * 0.01
        write_parquet(tmp_path / "gag" / f"f{i:02d}.parquet", {"t": t, "x": 1e-3 * np.sin(t), "f": f})
    eq = ", equivalent_loads: [{exponent: 3, cycles: 1}]"
    doc = _reduce(tmp_path, "gag.yaml", 'files: ["gag/*.parquet"], count: 1', eq)
    history = np.concatenate(flights)
    cycles = list(rainflow.extract_cycles(history))
    s3 = sum(c * r**3 for r, _, c, _, _ in cycles)
    alone = sum(c * r**3 for f in flights for r, _, c, _, _ in rainflow.extract_cycles(f))
    assert s3 / alone == pytest.approx(1.34, abs=0.01)  # the figure, measured again here
    # L_eq^3 = sum n S^3 / 1 (rtol 1e-12: the same products in another order, then a cube root)
    assert doc.mission.cycles.equivalent_loads[0].load ** 3 == pytest.approx(s3, rel=1e-12)
    load = doc.mission.cycles.load
    assert np.array_equal(_matrix(load), _binned(history, load.width))
    # the ground-air-ground cycles: whole cycles of the fleet's largest ranges (about 11 plus noise),
    # one a joint but where a flight outgrows every one before it (17 of the 19 joints here); a flight
    # counted alone has only its two half cycles there
    gag = [c for r, _, c, _, _ in cycles if r > 10.0]
    assert sum(c for c in gag if c == 1.0) == 17
    assert all(c == 0.5 for f in flights for r, _, c, _, _ in rainflow.extract_cycles(f) if r > 10.0)
    top = int(10.0 / load.width)
    assert _matrix(load)[top:].sum() == sum(gag)


@pytest.mark.parametrize("bins", [4, 6, 10, 32, 64])
def test_any_even_number_of_bins_coarsens_exactly(bins):
    # a count of the power-of-two width grows its width as cycles come (adjacent bins add up): the
    # matrix is the package's cycles binned at the final width, for n/2 odd as well as even
    rng = np.random.default_rng(28)
    x = _series(rng, 2000) * np.linspace(0.01, 10.0, 2000)  # ranges and means growing: several doublings
    c = rf.Rainflow(rf.Binning(bins))
    for lo in range(0, x.size, 100):
        c.add(x[lo : lo + 100])
    c.finish()
    c = c.final()
    assert np.array_equal(c.hist, _binned(x, c.width, bins))


def test_a_ring_down_fed_a_sample_at_a_time_is_counted_as_the_whole_record():
    """One push can close a cycle of every point on the stack: a decaying oscillation (each range
    below the last, all held) and then a step past all of them closes about 200 cycles with one
    sample. The cycles' output was once sized by the chunk (one sample here) and the count wrote
    past it (heap corruption, "double free"); it is sized by the stack now, and the C kernel stops
    rather than write past what it was given. Reference: the rainflow package on the same series."""
    x = np.r_[np.cos(np.arange(400) * np.pi) * np.linspace(100, 1, 400), 500.0, -500.0]
    whole = rf.Rainflow()
    whole.add(x)
    whole.finish()
    by_sample = rf.Rainflow()
    for v in x:
        by_sample.add(np.array([v]))
    by_sample.finish()
    assert np.array_equal(by_sample.residue, whole.residue)
    by_sample, whole = by_sample.final(), whole.final()  # the residue's ranges as half cycles, as the package
    assert by_sample.width == whole.width
    assert np.array_equal(by_sample.hist, whole.hist)
    assert np.array_equal(whole.hist, _binned(x, whole.width))
