"""What a test bench and a catalogue need (issue 14): the root-mean-cube load and the rainflow count.

References: the six-block endurance profile's F_RMC in closed form (each block a constant
load F_i over N_i cycles of x = A_i (1 - cos w_i t), distance 4 A_i N_i a block); the
`rainflow` package (ASTM E1049-85, section 5.4.4) for every cycle count, on the standard's
own example and on the reduced profiles' series.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import rainflow

import emaspec
from emaspec.physics import rainflow as rf
from emaspec.profile.readers import ProfileError, write_csv
from emaspec.reduction import reduce_spec

# (frequency [Hz], amplitude A [m], load [N], cycles): the classic six-block sizing profile
BLOCKS = [(0.3, 0.030, 2e3, 3), (0.5, 0.020, 6e3, 5), (1.0, 0.010, 12e3, 10), (2.0, 0.004, 18e3, 20)]
BLOCKS += [(3.0, 0.002, 9e3, 30), (5.0, 0.001, 4e3, 50)]
RATE = 5000.0  # [Hz]: (2 pi f dt)^2 / 6 = 7e-6 at 5 Hz, the differences' error on the distance

SPEC = """emaspec: 1
actuator: {id: BENCH, name: Endurance bench, motion: linear}
limits: {actuator: {travel: [-70 mm, 70 mm]}}
transmission: {screw_pitch: 5 mm}
mission:
  profiles:
    - id: blocks
      file: blocks.csv
      count: 1000
      at: actuator
      columns: {time: t, position: x, load: f, phase: block}
      adapt: {dynamics: false}
  equivalents: {step_phase: null}
"""


def six_blocks(rate: float = RATE) -> dict[str, np.ndarray]:
    """The profile, one block after another: x from 0 (at rest) through whole cycles back to 0."""
    xs, fs, names = [], [], []
    for k, (freq, amp, load, cycles) in enumerate(BLOCKS):
        n = round(cycles / freq * rate)
        tau = np.arange(n) / rate
        xs.append(amp * (1.0 - np.cos(2.0 * math.pi * freq * tau)))
        fs.append(np.full(n, load))
        names.append(np.full(n, f"b{k + 1}"))
    x = np.concatenate([*xs, np.zeros(1)])
    f = np.concatenate([*fs, np.full(1, BLOCKS[-1][2])])
    block = np.concatenate([*names, np.array([f"b{len(BLOCKS)}"])])
    return {"t": np.arange(x.size) / rate, "x": x, "f": f, "block": block}


def written_block_after_block(rate: float = RATE) -> tuple[dict[str, np.ndarray], list[np.ndarray]]:
    """The six blocks as a bench writes them one after another: each block's record ends on the joint
    sample, and the next block's begins with it again (the same row twice: same time, same values).

    Gives the whole file's columns and the rows of each block's own file (segments), the joint
    in both of the files it joins.
    """
    table = six_blocks(rate)
    starts = np.cumsum([round(c / f * rate) for f, _, _, c in BLOCKS])  # the first sample of each block after
    starts[-1] = table["t"].size - 1  # ... and the record's last sample, which closes the sixth
    rows = [np.arange(lo, hi + 1) for lo, hi in zip(np.concatenate(([0], starts[:-1])), starts, strict=True)]
    whole = np.concatenate(rows)
    return {k: v[whole] for k, v in table.items()}, rows


def closed_form_rmc() -> float:
    distance = [4.0 * amp * cycles for _, amp, _, cycles in BLOCKS]
    cube = [load**3 * d for (_, _, load, _), d in zip(BLOCKS, distance, strict=True)]
    return (sum(cube) / sum(distance)) ** (1.0 / 3.0)


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    folder = tmp_path_factory.mktemp("blocks")
    write_csv(folder / "blocks.csv", six_blocks())
    (folder / "bench.yaml").write_text(SPEC)
    r = emaspec.compute_drivers(folder / "bench.yaml", verify=False)
    assert not [f for f in r.check.findings if f.level == "error"], r.check.findings
    return reduce_spec(r.check.loaded.spec, folder / "bench.yaml", r.dynamics, chunk_rows=50_000)


def test_root_mean_cube_load_of_the_six_blocks(reduced):
    # tolerance 1e-4 (the issue's): the distance comes from second-order differences at
    # 1 000 samples a cycle or more, (2 pi f dt)^2 / 6 <= 7e-6, and each block's load is constant
    one = reduced.profiles[0].dynamic_load
    assert one.f_rmc == pytest.approx(closed_form_rmc(), rel=1e-4)
    distance = sum(4.0 * amp * cycles for _, amp, _, cycles in BLOCKS)
    assert one.distance == pytest.approx(distance, rel=1e-4)
    assert one.revolutions == pytest.approx(one.distance / 0.005, rel=1e-12)
    assert one.rating == pytest.approx(one.f_rmc * (one.revolutions / 1e6) ** (1 / 3), rel=1e-12)
    life = reduced.mission.dynamic_load  # 1 000 times the same record: the same F_RMC, 1 000 times the turns
    assert life.f_rmc == pytest.approx(one.f_rmc, rel=1e-12)
    assert life.revolutions == pytest.approx(1000 * one.revolutions, rel=1e-12)
    # per phase: one block each, a constant load; 1e-6: the interval across a joint goes to its
    # start's block with the next block's load at its end, at a speed near zero there
    for k, phase in enumerate(sorted(reduced.profiles[0].phases, key=lambda p: p.phase)):
        _, amp, load, cycles = BLOCKS[k]
        assert phase.dynamic_load.f_rmc == pytest.approx(load, rel=1e-6)
        assert phase.dynamic_load.distance == pytest.approx(4.0 * amp * cycles, rel=1e-4)


def _reduce(folder, spec_text: str):
    (folder / "bench.yaml").write_text(spec_text)
    r = emaspec.compute_drivers(folder / "bench.yaml", verify=False)
    assert not [f for f in r.check.findings if f.level == "error"], r.check.findings
    return reduce_spec(r.check.loaded.spec, folder / "bench.yaml", r.dynamics, chunk_rows=50_000)


def test_the_six_blocks_written_block_after_block_drop_their_joint_duplicates(tmp_path, reduced):
    # issue 14: the file written block after block repeats each joint sample; the exact repeats are
    # dropped (duplicates: drop-exact, the default) and counted, and the record is the six blocks':
    # F_RMC within 1e-4 of the closed form (the tolerance of the test above, the same samples)
    table, rows = written_block_after_block()
    assert table["t"].size == six_blocks()["t"].size + 5 and np.count_nonzero(np.diff(table["t"]) == 0) == 5
    write_csv(tmp_path / "joints.csv", table)
    one = _reduce(tmp_path, SPEC.replace("file: blocks.csv", "file: joints.csv")).profiles[0]
    assert one.dynamic_load.f_rmc == pytest.approx(closed_form_rmc(), rel=1e-4)
    assert one.dynamic_load.f_rmc == reduced.profiles[0].dynamic_load.f_rmc  # the very samples of the clean file
    assert one.provenance.reading.duplicates_dropped == 5 and one.provenance.samples == six_blocks()["t"].size
    assert one.provenance.reading.jitter < 1e-9 and one.provenance.reading.jitter_tolerance == 0.2
    # one file a block (segments joined in order), each joint in both files: the same record
    for k, index in enumerate(rows):
        write_csv(tmp_path / f"block-{k + 1}.csv", {c: v[index] for c, v in six_blocks().items()})
    segmented = SPEC.replace("file: blocks.csv", "segments: [block-*.csv]")
    seg = _reduce(tmp_path, segmented).profiles[0]
    assert seg.dynamic_load.f_rmc == one.dynamic_load.f_rmc
    assert seg.provenance.reading.duplicates_dropped == 5
    assert [s.file for s in seg.provenance.segments] == [f"block-{k + 1}.csv" for k in range(6)]
    assert [s.rows for s in seg.provenance.segments] == [index.size for index in rows]


def test_a_joint_duplicate_is_refused_when_it_differs_or_the_policy_says_so(tmp_path):
    table, rows = written_block_after_block(1000.0)
    joint = rows[0].size  # the second copy of the first joint: data row joint + 1
    strict = SPEC.replace("file: blocks.csv", "file: joints.csv\n      duplicates: error")
    write_csv(tmp_path / "joints.csv", table)
    with pytest.raises(ProfileError) as info:
        _reduce(tmp_path, strict)
    assert (info.value.column, info.value.row) == ("t", joint + 1)
    assert f"the same as row {joint}" in info.value.message and "drop-exact" in info.value.message
    table["f"][joint] = 2.5e3  # the joint written with the first block's load: another value
    write_csv(tmp_path / "joints.csv", table)
    with pytest.raises(ProfileError) as info:
        _reduce(tmp_path, SPEC.replace("file: blocks.csv", "file: joints.csv"))
    assert (info.value.column, info.value.row) == ("t", joint + 1)
    assert f"(the same as row {joint}) with another value in column 'f' (2500 here, 6000 there)" in str(info.value)


def test_the_standard_example_and_random_series_count_as_the_rainflow_package():
    # ASTM E1049-85 fig 6 series; and random walks with plateaus (equal samples are skipped)
    series = [[-2, 1, -3, 5, -1, 3, -4, 4, -2], [], [1.0], [1.0, 1.0], [0, 1, 1, 0]]
    rng = np.random.default_rng(9)
    series += [np.round(rng.standard_normal(n).cumsum(), 1).tolist() for n in (3, 10, 5_000)]
    for s in series:
        assert rf.extract_cycles(s) == [(r, m, c) for r, m, c, _, _ in rainflow.extract_cycles(s)]
    assert rainflow.count_cycles([-2, 1, -3, 5, -1, 3, -4, 4, -2]) == [(3, 0.5), (4, 1.5), (6, 0.5), (8, 1.0), (9, 0.5)]


def _binned(series, width):
    h = np.zeros((rf.BINS, rf.BINS))
    for r, m, c, _, _ in rainflow.extract_cycles(series):
        h[min(int(r / width), rf.BINS - 1), math.floor(m / width) + rf.BINS // 2] += c
    return h


def test_streamed_counts_in_any_chunking_are_the_whole_series():
    rng = np.random.default_rng(10)
    x = np.round(rng.standard_normal(100_000).cumsum(), 2)
    whole, cut = rf.Rainflow(), rf.Rainflow()
    whole.add(x)
    whole.finish()
    for lo in range(0, x.size, 777):
        cut.add(x[lo : lo + 777])
    cut.finish()
    assert np.array_equal(whole.hist, cut.hist) and np.array_equal(whole.residue, cut.residue)
    whole, cut = whole.final(), cut.final()
    assert whole.width == cut.width and np.array_equal(whole.hist, cut.hist)
    assert np.array_equal(whole.hist, _binned(x, whole.width))


def _matrix(count) -> np.ndarray:
    h = np.zeros((rf.BINS, rf.BINS))
    for i, j, c in count.cells:
        h[int(i), int(j)] = c
    return h


def test_reduced_document_counts_load_and_stroke_as_the_rainflow_package(reduced):
    cols = six_blocks()
    load, stroke = reduced.profiles[0].cycles.load, reduced.profiles[0].cycles.stroke
    assert np.array_equal(_matrix(load), _binned(cols["f"], load.width))
    assert np.array_equal(_matrix(stroke), _binned(cols["x"], stroke.width))
    assert load.range_edges == [k * load.width for k in range(rf.BINS + 1)]
    # the spectrum counts the cycles at or above each range edge
    per_range = _matrix(load).sum(axis=1)
    assert load.spectrum == np.cumsum(per_range[::-1])[::-1].tolist() and load.spectrum[0] == load.cycles
    # per phase: each block's samples as one series; over the life, 1 000 times the profile
    b3 = next(p for p in reduced.profiles[0].phases if p.phase == "b3").cycles.stroke
    sel = cols["block"] == "b3"
    assert np.array_equal(_matrix(b3), _binned(cols["x"][sel], b3.width))
    assert reduced.mission.cycles.stroke.cycles == pytest.approx(1000 * stroke.cycles)
