"""Fleets (issue 12): a profile that names many files, merged in bounded memory, independent of order and of
how the work was split.

References: each file reduced alone (a one-file profile, the path tested against closed forms
elsewhere): a fleet's life totals are the sum of its files' times their counts, its profile's
figures the sum (or the worst) of its files'. The parallel run (dask.distributed's
LocalCluster, a test extra) must give the serial run's bytes.
"""

from __future__ import annotations

import numpy as np
import pytest
import rainflow

import emaspec
from emaspec import reduced as out
from emaspec.profile.readers import write_parquet
from emaspec.reduction import reduce_spec

SPEC = """emaspec: 1
actuator: {{id: FL, name: Fleet, motion: linear}}
limits: {{actuator: {{travel: [-40 mm, 40 mm]}}}}
transmission: {{screw_pitch: 5 mm}}
thermal: {{model: one_body, time_constant: 15 min}}
mission:
  profiles:
    - {{id: fleet, {files}, at: actuator, columns: {{time: t, position: x, load: f}}, adapt: {{dynamics: false}}}}
  equivalents: {{step_phase: null}}
"""


def _load(i: int) -> np.ndarray:
    """Flight i's load column, as the fixture writes it [N]."""
    rng = np.random.default_rng(i)
    n = 5000 + 1000 * i
    t = np.arange(n) * 0.01
    rng.standard_normal(n)  # the position's noise, drawn first
    return (6e3 + 1e3 * i) * np.sin(2 * np.pi * 0.1 * t + i) + 500 * rng.standard_normal(n)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fleet")
    (folder / "flights").mkdir()
    for i in range(4):
        rng = np.random.default_rng(i)
        n = 5000 + 1000 * i  # flights of different lengths
        t = np.arange(n) * 0.01
        x = 0.01 * np.sin(2 * np.pi * 0.2 * t + i) + 1e-5 * rng.standard_normal(n).cumsum()
        f = (6e3 + 1e3 * i) * np.sin(2 * np.pi * 0.1 * t + i) + 500 * rng.standard_normal(n)
        write_parquet(folder / "flights" / f"f{i}.parquet", {"t": t, "x": x, "f": f})
    return folder


def _reduce(folder, name, files, **kw):
    path = folder / name
    path.write_text(SPEC.format(files=files))
    r = emaspec.compute_drivers(path, verify=False)
    assert not [f for f in r.check.findings if f.level == "error"], r.check.findings
    return reduce_spec(r.check.loaded.spec, path, r.dynamics, **kw)


def test_a_fleet_is_the_sum_of_its_flights(folder):
    fleet = _reduce(folder, "glob.yaml", 'files: ["flights/*.parquet"], count: 10')
    alone = [_reduce(folder, f"one{i}.yaml", f"file: flights/f{i}.parquet, count: 10") for i in range(4)]
    p = fleet.profiles[0]
    assert [f.file for f in p.provenance.files] == [f"flights/f{i}.parquet" for i in range(4)]
    assert p.provenance.samples == sum(a.profiles[0].provenance.samples for a in alone)
    assert p.provenance.count == fleet.mission.life_count == 40
    # sums add (rtol: the rounding of a few sums), maxima are the largest, the worst overheat wins
    for key in ("q_plus", "q_minus"):
        total = sum(getattr(a.profiles[0].fatigue, key) for a in alone)
        assert getattr(p.fatigue, key) == pytest.approx(total, rel=1e-12)
        assert getattr(fleet.mission.fatigue, key) == pytest.approx(10 * total, rel=1e-12)
    assert p.extremes.max_force.value == max(a.profiles[0].extremes.max_force.value for a in alone)
    assert p.thermal.rms_filtered == max(a.profiles[0].thermal.rms_filtered for a in alone)
    # the rainflow count is the history's: each flight 10 times in a row, file after file, the residues
    # joined (issue 23); the reference: the rainflow package on that history, exactly (a count of halves)
    history = np.concatenate([np.tile(_load(i), 10) for i in range(4)])
    assert fleet.mission.cycles.load.cycles == sum(c for _, c in rainflow.count_cycles(history))
    step = max(a.mission.equivalent_step.load for a in alone)
    assert fleet.mission.equivalent_step.load == pytest.approx(step, rel=1e-12)


def test_the_order_of_the_files_does_not_matter(folder):
    listed = _reduce(folder, "list.yaml", "files: [flights/f2.parquet, flights/f0.parquet, flights/f3.parquet, "
                     "flights/f1.parquet], count: 10")  # fmt: skip
    globbed = _reduce(folder, "glob.yaml", 'files: ["flights/*.parquet"], count: 10')
    a, b = out.as_data(listed), out.as_data(globbed)
    for d in (a, b):
        d["profiles"][0]["provenance"]["file"] = "-"  # the text the spec wrote
        d["spec"] = {}
        d.pop("content_sha256")  # the digest of what differs above
    assert a == b


def test_per_file_counts(folder):
    each = _reduce(folder, "counts.yaml", "files: [{file: flights/f0.parquet, count: 3}, flights/f1.parquet], count: 5")
    assert [f.count for f in each.profiles[0].provenance.files] == [3, 5] and each.mission.life_count == 8
    one = _reduce(folder, "c0.yaml", "file: flights/f0.parquet, count: 3")
    two = _reduce(folder, "c1.yaml", "file: flights/f1.parquet, count: 5")
    want = one.mission.wear.q_plus + two.mission.wear.q_plus
    assert each.mission.wear.q_plus == pytest.approx(want, rel=1e-12)


def test_parallel_on_a_local_dask_cluster_gives_the_serial_bytes(folder):
    pytest.importorskip("distributed")
    serial = _reduce(folder, "glob.yaml", 'files: ["flights/*.parquet"], count: 10')
    parallel = _reduce(folder, "glob.yaml", 'files: ["flights/*.parquet"], count: 10', workers=2)
    assert out.to_yaml(parallel) == out.to_yaml(serial)
