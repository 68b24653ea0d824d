"""Records as they come, through the spec (issue 14 item 1): each time-base field changes the result.

References: the same record written cleanly (exact times, one rate, one file) reduced with the
same spec: the figures that do not depend on the time base (the root-mean-cube load over the
distance, which only differences positions) equal to the last bit, and those that do (speeds)
within the written times' error on the record's step; np.interp for a slow channel put on the
fast grid (the readers' stated interpolation).
"""

from __future__ import annotations

import typing

import numpy as np
import pytest

import emaspec
from emaspec.profile.readers import ProfileError, write_csv
from emaspec.reduction import reduce_spec

SPEC = """emaspec: 1
actuator: {id: BENCH, name: Endurance bench, motion: linear}
limits: {actuator: {travel: [-70 mm, 70 mm]}}
transmission: {screw_pitch: 5 mm}
mission:
  profiles:
    - id: rec
      FILE
      count: 100
      at: actuator
      columns: {time: t, position: x, load: f}
      adapt: {dynamics: false}
  equivalents: {step_phase: null}
"""


def _checked(folder, text: str):
    (folder / "bench.yaml").write_text(text)
    return emaspec.compute_drivers(folder / "bench.yaml", verify=False)


def _reduce(folder, fields: str):
    r = _checked(folder, SPEC.replace("FILE", fields))
    assert not [f for f in r.check.findings if f.level == "error"], r.check.findings
    return reduce_spec(r.check.loaded.spec, folder / "bench.yaml", r.dynamics, chunk_rows=40_000).profiles[0]


def _sines(t: np.ndarray) -> dict[str, np.ndarray]:
    return {"t": t, "x": 0.02 * np.sin(2.0 * np.pi * 0.5 * t), "f": 4e3 + 2e3 * np.sin(2.0 * np.pi * 0.2 * t)}


def test_nine_digit_times_reduce_as_the_exact_ones_and_the_jitter_is_in_the_provenance(tmp_path):
    # 100 s at 1024 Hz late in a 10 h record, written with 9 significant digits (4 decimals):
    # the steps jitter up to 1e-4 s / (1/1024 s) = 0.1024 of the step
    h = 1.0 / 1024.0
    table = _sines(35_900.0 + np.arange(100 * 1024 + 1) * h)
    write_csv(tmp_path / "exact.csv", table)
    with open(tmp_path / "written.csv", "w") as out:
        out.write("t,x,f\n")
        out.writelines(f"{a:.9g},{b:.17g},{c:.17g}\n" for a, b, c in zip(*table.values(), strict=True))
    exact = _reduce(tmp_path, "file: exact.csv")
    written = _reduce(tmp_path, "file: written.csv")
    reading = written.provenance.reading
    assert 0.05 < reading.jitter <= 0.1024 + 1e-9 and reading.jitter_tolerance == 0.2
    assert exact.provenance.reading.jitter < 1e-6  # the exact times' own rounding in float64
    # speeds are differences over the record's step (the mean of its first 65 536 steps, off by
    # at most 1e-4 s / 65 536 = 1.6e-6 of it), not over each written step (off by 0.1)
    assert written.provenance.step == pytest.approx(h, rel=1.6e-6)
    assert written.extremes.max_speed.value == pytest.approx(exact.extremes.max_speed.value, rel=2e-6)
    # the integrals over time are trapezoids over the written steps: their rounding telescopes
    # over the record (its 100 s span written to 1e-4 s: 1e-6), measured 8e-8 on F_RMC's distance
    assert written.dynamic_load.distance == pytest.approx(exact.dynamic_load.distance, rel=1e-6)
    assert written.dynamic_load.f_rmc == pytest.approx(exact.dynamic_load.f_rmc, rel=1e-6)
    # the spec's jitter is the tolerance: a tighter one refuses the record, naming resample
    (tmp_path / "bench.yaml").write_text(SPEC.replace("FILE", "file: written.csv\n      jitter: 1e-6"))
    r = emaspec.compute_drivers(tmp_path / "bench.yaml", verify=False)
    with pytest.raises(ProfileError) as info:
        reduce_spec(r.check.loaded.spec, tmp_path / "bench.yaml", r.dynamics)
    assert info.value.column == "t" and "give resample" in info.value.message


def test_a_multi_rate_record_through_the_spec(tmp_path):
    # position at 1 kHz, load at 50 Hz on its own time column (empty cells below its last)
    t = np.arange(20_001) * 1e-3
    tl = np.arange(1001) * 2e-2
    fast, slow = _sines(t), _sines(tl)
    n = t.size  # the slow columns' cells empty below their last sample
    with open(tmp_path / "multi.csv", "w") as out:
        out.write("t,x,tl,f\n")
        for k in range(n):
            slow_cells = f"{float(tl[k])!r},{float(slow['f'][k])!r}" if k < tl.size else ","
            out.write(f"{float(t[k])!r},{float(fast['x'][k])!r},{slow_cells}\n")
    write_csv(tmp_path / "aligned.csv", {"t": t, "x": fast["x"], "f": np.interp(t, tl, slow["f"])})
    multi = _reduce(tmp_path, "file: multi.csv\n      multirate: {load: tl}")
    aligned = _reduce(tmp_path, "file: aligned.csv")
    assert multi.dynamic_load.f_rmc == aligned.dynamic_load.f_rmc  # the very samples np.interp gives
    assert [(c.time, c.channels, c.samples) for c in multi.provenance.reading.clocks] == [
        ("t", ["position"], 20_001),
        ("tl", ["load"], 1001),
    ]
    # without multirate, the load's empty cells are refused where they begin
    r = _checked(tmp_path, SPEC.replace("FILE", "file: multi.csv"))
    with pytest.raises(ProfileError) as info:
        reduce_spec(r.check.loaded.spec, tmp_path / "bench.yaml", r.dynamics)
    assert (info.value.column, info.value.row) == ("f", 1002) and "not a number: ''" in info.value.message


def test_resample_and_max_gap_through_the_spec(tmp_path):
    # 10 s at 1 kHz then 10 s at 120 Hz: a record sampled at two rates, with a 60 ms hole
    t = np.concatenate([np.arange(10_000) * 1e-3, 10.0 + np.arange(1201) / 120.0])
    hole = (t > 15.0) & (t < 15.06)
    write_csv(tmp_path / "rates.csv", {k: v[~hole] for k, v in _sines(t).items()})
    with pytest.raises(ProfileError) as info:  # the default max_gap, 50 ms
        _reduce(tmp_path, "file: rates.csv\n      resample: 1 ms")
    assert info.value.column == "t" and "longer than max_gap 0.05 s" in info.value.message
    one = _reduce(tmp_path, "file: rates.csv\n      resample: 1 ms\n      max_gap: 100 ms")
    reading = one.provenance.reading
    assert one.provenance.resampled and one.provenance.samples == 20_001 and one.provenance.step == 1e-3
    assert reading.max_gap == pytest.approx(0.1) and reading.largest_step == pytest.approx(1 / 120 * 8)
    assert reading.jitter is None and reading.jitter_tolerance is None


@pytest.mark.parametrize(
    ("fields", "phrase"),
    [
        ("file: a.csv\n      max_gap: 10 ms", "give resample too"),
        ("file: a.csv\n      resample: 1 ms\n      jitter: 0.1", "with resample, max_gap bounds them"),
        ("file: a.csv\n      multirate: {q: tq}", "columns maps no q"),
        ("file: a.csv\n      segments: [a.csv]", "give one of file, files"),
        ("file: a.csv\n      duplicates: keep", "drop-exact"),
    ],
)
def test_time_base_fields_that_contradict_are_located_spec_errors(tmp_path, fields, phrase):
    write_csv(tmp_path / "a.csv", _sines(np.arange(100) * 1e-2))
    r = _checked(tmp_path, SPEC.replace("FILE", fields))
    errors = [f for f in r.check.findings if f.level == "error"]
    assert errors and any(phrase in f.message for f in errors), [f.message for f in errors]
    assert all(f.line is not None for f in errors)


def test_the_spec_states_the_readers_defaults():
    # the spec model imports nothing above it: its default and the figures its descriptions
    # state are the readers' constants (emaspec.profile.readers.base), kept equal here
    from emaspec.profile.readers import base
    from emaspec.spec import model

    fields = model.ProfileRef.model_fields
    assert model.JITTER == base.JITTER == fields["jitter"].default
    assert f"{base.STEP_WINDOW:,}".replace(",", " ") in fields["jitter"].description
    assert f"{base.MAX_GAP * 1e3:g} ms" in fields["max_gap"].description
    assert f"{base.GAP_FACTOR:g} times" in fields["max_gap"].description
    assert fields["duplicates"].default == base.DUPLICATES[0]
    assert set(base.DUPLICATES) == set(typing.get_args(fields["duplicates"].annotation))


def test_check_deep_and_reduce_locate_a_bad_joint_and_a_limit_in_the_segment_files(cli, tmp_path):
    t = np.arange(3000) * 1e-2
    table = _sines(t)
    table["x"][2200] = 0.069  # within the travel, but a 1.2 m/s step: beyond max_speed, in segment 2
    write_csv(tmp_path / "seg-1.csv", {k: v[:1500] for k, v in table.items()})
    later = {k: v[1499:].copy() for k, v in table.items()}  # begins with the joint sample again
    later["t"] += 0.5  # ... half a second late: a hole at the joint
    write_csv(tmp_path / "seg-2.csv", later)
    text = SPEC.replace("FILE", "segments: [seg-*.csv]").replace("70 mm]}", "70 mm], max_speed: 0.5 m/s}")
    (tmp_path / "bench.yaml").write_text(text)
    run = cli("check", "--deep", "--no-config", str(tmp_path / "bench.yaml"))
    joint = f"seg-2.csv: column 't', row 1: gap of 0.5 s from {tmp_path / 'seg-1.csv'} row 1500, the segment before"
    assert run.code == 1 and joint in run.out
    out = tmp_path / "reduced.json"
    run = cli("reduce", str(tmp_path / "bench.yaml"), "-o", str(out))
    assert run.code == 2 and joint in run.err and not out.exists()
    later["t"] -= 0.5  # the joint mended: the limit is located in the second file, at its own row
    write_csv(tmp_path / "seg-2.csv", later)
    run = cli("check", "--deep", "--no-config", str(tmp_path / "bench.yaml"))
    assert run.code == 1 and "seg-2.csv: column 'x', row 702:" in run.out and "limits.actuator.max_speed" in run.out
