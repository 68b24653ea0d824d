"""A long record's thermal figures a segment of blocks at a time (memory flat in its length).

References: the whole-record computations they replace (filter_block_means over all the
blocks at once, block maxima of the whole series, the step's closed-form response on the
union of the block ends and the step's end), computed here directly.
"""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from emaspec.errors import UsageError
from emaspec.physics import thermal
from emaspec.reduction.blocks import BlockSeries
from emaspec.reduction.document import _BlockEnds, _Decimated, _step_series

MODEL = thermal.two_body(900.0, 0.5, 0.25)


def _means(n: int, seed: int = 3) -> np.ndarray:
    rng = np.random.Generator(np.random.PCG64(seed))
    return (1e3 * (1 + np.sin(np.arange(n) / 500.0)) + 200 * rng.standard_normal(n)) ** 2


@pytest.mark.parametrize("last", [None, 0.37])
def test_segments_give_the_whole_calls_response_and_peak(last):
    means = _means(10_007)
    whole, end = thermal.filter_block_means(MODEL, means, 0.5, thermal.initial_state(MODEL), last)
    parts = list(thermal.filter_block_means_segments(MODEL, means, 0.5, thermal.initial_state(MODEL), last, 1000))
    assert len(parts) == 11
    y = np.concatenate([p for p, _ in parts])
    state = parts[-1][1]
    # the same recurrence split at the segment ends: rounding only (1e-12 of the response)
    np.testing.assert_allclose(y, whole, rtol=1e-12)
    assert state.x == pytest.approx(end.x, rel=1e-12)
    assert state.peak == pytest.approx(end.peak, rel=1e-12)
    assert state.peak_time == pytest.approx(end.peak_time, rel=1e-12)
    assert state.origin == pytest.approx(end.origin, rel=1e-12)


@pytest.mark.parametrize("n", [7, 500, 501, 10_007])
def test_decimated_in_segments_is_the_block_maxima_of_the_whole(n):
    y = _means(n)
    d = _Decimated(n, 500)
    for lo in range(0, n, 333):  # segments that do not fall on the blocks' edges
        d.add(y[lo : lo + 333])
    size = 1 if n <= 500 else math.ceil(n / 500)
    blocks = [y[k : k + size].max() for k in range(0, n, size)]
    assert d.values() == blocks  # maxima are exact
    assert d.first.tolist() == list(range(0, n, size))


@pytest.mark.parametrize(("last", "duration"), [(None, 1234.5), (0.25, 1000.0), (None, 1000.0), (None, 1e6)])
def test_step_series_is_the_closed_form_on_the_union_of_the_grids(last, duration, monkeypatch):
    monkeypatch.setattr(thermal, "SEGMENT", 1000)  # several segments, none on a block's edge
    n = 4001
    means = np.zeros(n)
    ends = _BlockEnds((means, 0.5, last))
    whole = 0.5 * np.arange(1, n + 1)
    if last is not None:
        whole[-1] = 0.5 * (n - 1) + last
    assert ends.at(np.arange(n)).tolist() == whole.tolist()
    grid = np.union1d(whole, [duration])
    response = 9.0 * (thermal.step_response(MODEL, grid) - thermal.step_response(MODEL, grid - duration))
    size = math.ceil(grid.size / 500)
    t, y = _step_series(MODEL, 3.0, duration, ends)
    assert t == grid[::size].tolist()
    assert y == [response[k : k + size].max() for k in range(0, grid.size, size)]


@pytest.mark.parametrize("last", [None, 0.37])
def test_many_models_in_one_pass_give_each_ones_state_and_peak(last):
    # reference: filter_block_means (vectorised, one model at a time) on the same series; the
    # compiled pass sums the same recurrence in order, so they agree to rounding
    means = _means(5_003)
    models = [thermal.one_body(600.0), MODEL, thermal.two_body(1200.0, 2.0, 0.5), thermal.one_body(20.0)]
    start = [thermal.initial_state(m) for m in models]
    start[1] = thermal.FilterState(x=(3e5, 2e5), origin=10.0, samples=7, peak=4e6, peak_time=3.0)
    states = thermal.block_means_states(models, means, 0.5, start, last)
    for m, s0, got in zip(models, start, states, strict=True):
        _, want = thermal.filter_block_means(m, means, 0.5, s0, last)
        assert got.x == pytest.approx(want.x, rel=1e-12)
        assert got.peak == pytest.approx(want.peak, rel=1e-12)
        assert got.peak_time == want.peak_time  # the same block end (block ends are computed alike)
        assert (got.origin, got.samples, got.dt, got.last_input) == (
            want.origin,
            want.samples,
            want.dt,
            want.last_input,
        )


@pytest.mark.parametrize("last", [None, 0.37])
def test_the_compiled_pass_in_segments_equals_it_in_one(last, monkeypatch):
    # the segments carry the modes' states and index the peak from the series' start: the same
    # operations in the same order as one call over the whole series, so equal to the bit
    means = _means(5_003)
    models = [thermal.one_body(600.0), MODEL, thermal.two_body(1200.0, 2.0, 0.5), thermal.one_body(20.0)]
    start = [thermal.initial_state(m) for m in models]
    whole = thermal.block_means_states(models, means, 0.5, start, last)
    monkeypatch.setattr(thermal, "SEGMENT", 1000)
    assert thermal.block_means_states(models, means, 0.5, start, last) == whole


def test_a_block_series_kept_on_disk_reads_back_what_was_appended():
    # issue 12: past its memory limit the series goes to a temporary file; every slice must
    # give back the very float64 values appended (the filters read SEGMENT blocks at a time)
    means = _means(10_007)
    kept, spilled = BlockSeries(), BlockSeries(in_memory=3000)
    for lo in range(0, means.size, 777):
        kept.append(means[lo : lo + 777])
        spilled.append(means[lo : lo + 777])
    assert spilled._file is not None and kept._file is None
    for s in (kept, spilled):
        assert len(s) == s.size == means.size
        for lo, hi in [(0, 10_007), (0, 1), (2999, 3001), (10_000, 20_000), (5, 5)]:
            assert s[lo:hi].tobytes() == means[lo:hi].tobytes()
        assert np.array(s).tobytes() == means.tobytes()
        assert pickle.loads(pickle.dumps(s))[0:10_007].tobytes() == means.tobytes()  # a worker's result
    with pytest.raises(TypeError):
        spilled[3]
    spilled.close()
    assert spilled._file is None


def test_the_filters_read_a_spilled_series_as_they_read_an_array(monkeypatch):
    monkeypatch.setattr(thermal, "SEGMENT", 1000)
    means = _means(4_321)
    series = BlockSeries(in_memory=100)
    series.append(means)
    models = [thermal.one_body(600.0), MODEL]
    start = [thermal.initial_state(m) for m in models]
    assert thermal.block_means_states(models, series, 0.5, start, 0.2) == thermal.block_means_states(
        models, means, 0.5, start, 0.2
    )
    a = list(thermal.filter_block_means_segments(MODEL, series, 0.5, start[1], 0.2))
    b = list(thermal.filter_block_means_segments(MODEL, means, 0.5, start[1], 0.2))
    assert [(y.tobytes(), s) for y, s in a] == [(y.tobytes(), s) for y, s in b]


def test_no_room_for_the_temporary_file_is_a_usage_error(tmp_path, monkeypatch):
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "missing"))
    series = BlockSeries(in_memory=10)
    with pytest.raises(UsageError, match=r"temporary file in .*missing.*TMPDIR"):
        series.append(np.zeros(11))
