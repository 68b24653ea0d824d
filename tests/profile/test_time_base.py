"""Records as they come (issue 14 item 1): joint duplicates, rates, jitter, multi-rate channels, segments.

References: the values written are read back bit for bit (the readers' round trip); np.interp
for every channel put on another grid (the readers' stated interpolation: linear between a
channel's own samples, a label held until the next); the jitter bound of times written with
9 significant digits in closed form (each written time off by at most half its last digit, a
step, the difference of two, by at most one digit). Each refusal asserts its file, column and
row.
"""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from emaspec.profile.readers import JITTER, ProfileError, Sampling, iter_chunks, read_profile, write_csv, write_parquet

BASIC = {"time": "t", "position": "x", "load": "F"}


def _record(t: np.ndarray) -> dict[str, np.ndarray]:
    return {"t": t, "x": 0.02 * np.sin(2.0 * np.pi * 0.7 * t), "F": 1e3 * np.cos(1.3 * t)}


def _raises(path, columns=BASIC, **options) -> ProfileError:
    with pytest.raises(ProfileError) as info:
        read_profile(path, columns, **options)
    return info.value


def _at(exc: ProfileError, file, column, row) -> None:
    assert (str(exc.file), exc.column, exc.row) == (str(file), column, row), str(exc)


# ---- duplicates at joints ------------------------------------------------------------------


@pytest.mark.parametrize("chunk_rows", [None, 100, 101])
def test_blocks_written_one_after_another_drop_their_exact_joint_repeats(tmp_path, chunk_rows):
    # four blocks of 100 steps, each block's file ending on the sample the next begins with
    whole = _record(np.arange(401) * 0.01)
    rows = np.concatenate([np.arange(k * 100, k * 100 + 101) for k in range(4)])
    write_csv(tmp_path / "p.csv", {c: v[rows] for c, v in whole.items()})
    if chunk_rows is None:  # read whole
        p = read_profile(tmp_path / "p.csv", BASIC)
        got, stats = {"t": p.time, "x": p.position, "F": p.load}, p.stats
    else:  # streamed, a chunk boundary at (101) or beside (100) a repeat
        stream = iter_chunks(tmp_path / "p.csv", BASIC, chunk_rows=chunk_rows)
        parts = list(stream)
        got = {name: np.concatenate([part[role] for part in parts]) for role, name in BASIC.items()}
        stats = stream.stats
    for column in ("t", "x", "F"):
        assert np.array_equal(got[column], whole[column])  # the record as if written once
    assert stats.dropped == 3 and stats.samples == 401 and stats.duplicates == "drop-exact"
    # the policy "error" refuses the first repeat, naming both rows
    exc = _raises(tmp_path / "p.csv", sampling=Sampling(duplicates="error"))
    _at(exc, tmp_path / "p.csv", "t", 102)
    assert "duplicate time 1 s (the same as row 101)" in exc.message


def test_a_conflicting_duplicate_is_one_error_naming_both_rows_and_the_column(tmp_path):
    whole = _record(np.arange(201) * 0.01)
    rows = np.concatenate([np.arange(0, 101), np.arange(100, 201)])
    table = {c: v[rows].copy() for c, v in whole.items()}
    table["x"][101] += 1e-3  # the second copy of the joint (data row 102) moved by 1 mm
    write_csv(tmp_path / "p.csv", table)
    exc = _raises(tmp_path / "p.csv")
    _at(exc, tmp_path / "p.csv", "t", 102)
    assert "(the same as row 101) with another value in column 'x'" in exc.message
    assert f"({table['x'][101]:.9g} here, {table['x'][100]:.9g} there)" in exc.message


@pytest.mark.parametrize("name", ["p.csv", "p.parquet"])
def test_a_duplicate_with_another_phase_label_names_both_labels(tmp_path, name):
    # a stream carries phase labels as codes (validate.Phases): the message still shows the words
    whole = _record(np.arange(201) * 0.01)
    rows = np.concatenate([np.arange(0, 101), np.arange(100, 201)])
    table = {c: v[rows].copy() for c, v in whole.items()}
    table["phase"] = np.array(["climb"] * 101 + ["cruise"] * 101)
    (write_csv if name.endswith(".csv") else write_parquet)(tmp_path / name, table)
    exc = _raises(tmp_path / name, {**BASIC, "phase": "phase"})
    _at(exc, tmp_path / name, "t", 102)
    assert "with another value in column 'phase' ('cruise' here, 'climb' there)" in exc.message


# ---- several rates on one time column, resample and max_gap -----------------------------------


def test_a_record_sampled_at_several_rates_reads_with_resample_and_holes_over_max_gap_are_refused(tmp_path):
    # 2 s at 1 kHz, then 4 s at 120 Hz (the 8.33 ms steps), then 1 kHz again
    t = np.concatenate([np.arange(2000) * 1e-3, 2.0 + np.arange(480) / 120.0, 6.0 + np.arange(2001) * 1e-3])
    table = _record(t)
    write_csv(tmp_path / "p.csv", table)
    exc = _raises(tmp_path / "p.csv")  # without resample: the first slow step is a gap
    _at(exc, tmp_path / "p.csv", "t", 2002)
    assert "gap of 0.00833333333 s" in exc.message and "give resample (e.g. resample: 1 ms)" in exc.message
    p = read_profile(tmp_path / "p.csv", BASIC, sampling=Sampling(resample=1e-3))
    grid = np.arange(8001) * 1e-3
    assert p.samples == grid.size and np.allclose(p.time, grid, rtol=0, atol=1e-12)
    assert np.array_equal(p.position, np.interp(p.time, t, table["x"]))
    assert np.array_equal(p.load, np.interp(p.time, t, table["F"]))
    assert p.stats.max_gap == 0.05 and p.stats.largest_step == pytest.approx(1 / 120.0)
    # resampled, the jitter is measured, not bounded: the slow step against the mean step (8 s / 4480)
    assert p.stats.jitter is None and p.stats.clocks[0].jitter == pytest.approx((1 / 120.0) / (8.0 / 4480) - 1.0)
    # a hole of 80 ms (samples 3.5 s to 3.58 s lost) is longer than the default max_gap 50 ms
    hole = (t > 3.5) & (t < 3.58)
    write_csv(tmp_path / "p.csv", {c: v[~hole] for c, v in table.items()})
    exc = _raises(tmp_path / "p.csv", sampling=Sampling(resample=1e-3))
    row = int(np.argmax(t[~hole] > 3.5)) + 1  # the sample after the hole, data rows from 1
    _at(exc, tmp_path / "p.csv", "t", row)
    assert "longer than max_gap 0.05 s" in exc.message and "give a larger max_gap" in exc.message
    # ... interpolated across when the spec says it may be: the hole is stated, not silent
    p = read_profile(tmp_path / "p.csv", BASIC, sampling=Sampling(resample=1e-3, max_gap=0.1))
    assert p.samples == grid.size and p.stats.max_gap == 0.1 and p.stats.largest_step > 0.08


# ---- jitter --------------------------------------------------------------------------------


def test_nine_digit_times_late_in_a_long_record_pass_the_default_jitter_and_it_is_measured(tmp_path):
    # the last 150 s of a 10 h record at 1024 Hz, the times written with 9 significant digits
    # (%.9g: 4 decimals at 35 900 s); each written time is off by at most 5e-5 s, so a step is
    # off h = 1/1024 s by at most 1e-4 s: the jitter is at most 1e-4 * 1024 = 0.1024
    h = 1.0 / 1024.0
    t = 35_900.0 + np.arange(150 * 1024) * h
    table = _record(t)
    path = tmp_path / "long.csv"
    with open(path, "w") as out:
        out.write("t,x,F\n")
        out.writelines(f"{a:.9g},{b:.17g},{c:.17g}\n" for a, b, c in zip(t, table["x"], table["F"], strict=True))
    p = read_profile(path, BASIC)
    assert 0.05 < p.stats.jitter <= 0.1024 + 1e-9 and p.stats.jitter_tolerance == JITTER == 0.2
    # the record's step is the mean of its first 65 536 steps: the written error of the two
    # ends over 65 536 steps, at most 1e-4 / 65 536 / h = 1.6e-6 of h
    assert p.step == pytest.approx(h, rel=1.6e-6) and not p.resampled
    # the former tolerance (1e-6) refuses it; the message says how to fix the spec
    exc = _raises(path, sampling=Sampling(jitter=1e-6))
    assert exc.column == "t" and "non-uniform sampling" in exc.message and "jitter 1e-06" in exc.message
    assert "give resample (e.g. resample: 0.000976562 s)" in exc.message and "or a larger jitter" in exc.message


def test_a_drifting_rate_within_the_jitter_is_refused(tmp_path, monkeypatch):
    # every step within 0.2 of h, but the rate 1 % slower after the first window: a clock that changed
    monkeypatch.setattr("emaspec.profile.readers.clock.STEP_WINDOW", 1000)
    t = np.concatenate([np.arange(1000) * 1e-3, 0.999 + np.arange(1, 3001) * 1.01e-3])
    write_csv(tmp_path / "p.csv", _record(t))
    exc = _raises(tmp_path / "p.csv")
    assert exc.column == "t" and "the sampling rate changes" in exc.message and "give resample" in exc.message


# ---- multi-rate files --------------------------------------------------------------------------


def _multi_rate() -> tuple[dict, dict]:
    """A fast position (1 kHz, 2 s) and a slow load on its own clock (100 Hz from 0.004 s), with labels."""
    t = np.arange(2001) * 1e-3
    tl = 0.004 + np.arange(200) * 1e-2
    x = 0.02 * np.sin(2.0 * np.pi * 1.5 * t)
    load = 1e3 + 5e2 * np.sin(2.0 * np.pi * 0.4 * tl)
    return {"t": t, "x": x}, {"tl": tl, "F": load}


def _padded(fast: dict, slow: dict) -> dict:
    """The two clocks in one table: the slow columns empty below their last sample."""
    n = fast["t"].size
    out = dict(fast)
    for column, values in slow.items():
        out[column] = np.concatenate([values, np.full(n - values.size, np.nan)])
    return out


@pytest.mark.parametrize("kind", ["csv", "parquet", "h5"])
def test_a_multi_rate_file_is_aligned_on_the_record_time(tmp_path, kind):
    fast, slow = _multi_rate()
    path = tmp_path / f"p.{kind}"
    if kind == "h5":  # each dataset of its own length
        with h5py.File(path, "w") as handle:
            for column, values in {**fast, **slow}.items():
                handle[column] = values
    else:  # empty cells (CSV), nulls (Parquet) below the slow channel's last sample
        table = _padded(fast, slow)
        if kind == "parquet":
            import pyarrow as pa
            import pyarrow.parquet as pq

            arrays = {c: pa.array(v, mask=np.isnan(v)) for c, v in table.items()}
            pq.write_table(pa.table(arrays), path)
        else:  # written by hand: write_csv writes NaN as "nan", a logger leaves the cell empty
            with open(path, "w") as out:
                out.write(",".join(table) + "\n")
                for row in zip(*table.values(), strict=True):
                    out.write(",".join("" if np.isnan(v) else repr(float(v)) for v in row) + "\n")
    p = read_profile(path, BASIC, sampling=Sampling(multirate=(("load", "tl"),)))
    # the load's samples span 0.004 s to 1.994 s: the record's samples outside are left out (at
    # most 1.5 of the load's steps at each end), not given an invented load
    assert np.array_equal(p.time, fast["t"][4:1995]) and np.array_equal(p.position, fast["x"][4:1995])
    assert np.array_equal(p.load, np.interp(p.time, slow["tl"], slow["F"]))
    assert p.stats.trimmed == pytest.approx(0.010) and p.stats.step == pytest.approx(1e-3)
    assert [c.time for c in p.stats.clocks] == ["t", "tl"] and p.stats.clocks[1].samples == 200
    # resampled, every channel onto the grid between the latest start and the earliest end
    p = read_profile(path, BASIC, sampling=Sampling(resample=2e-3, multirate=(("load", "tl"),)))
    assert p.time[0] == 0.004 and p.time[-1] <= 1.994 + 1e-12
    assert np.array_equal(p.position, np.interp(p.time, fast["t"], fast["x"]))
    assert np.array_equal(p.load, np.interp(p.time, slow["tl"], slow["F"]))


def test_a_channel_padded_on_the_record_time_and_labels_as_events(tmp_path):
    fast, _ = _multi_rate()
    t = fast["t"]
    load = np.where(np.arange(t.size) % 10 == 0, 1e3 + 100.0 * t, np.nan)  # sampled every 10th row
    phase = np.full(t.size, "", dtype=object)
    phase[0], phase[700] = "climb", "cruise"  # events: each label holds until the next
    write_csv(tmp_path / "p.csv", {"t": t, "x": fast["x"], "F": load, "phase": phase})
    columns = {**BASIC, "phase": "phase"}
    p = read_profile(tmp_path / "p.csv", columns, sampling=Sampling(multirate=(("load", "t"), ("phase", "t"))))
    assert p.samples == t.size and np.allclose(p.load, 1e3 + 100.0 * t, rtol=1e-15, atol=1e-12)
    assert list(p.phase) == ["climb"] * 700 + ["cruise"] * (t.size - 700)
    # the labels alone on a clock of their own (every numeric channel on the record's)
    write_csv(tmp_path / "p.csv", {"t": t, "x": fast["x"], "F": fast["x"] * 1e4, "phase": phase})
    p = read_profile(tmp_path / "p.csv", columns, sampling=Sampling(multirate=(("phase", "t"),)))
    assert p.samples == t.size and list(p.phase) == ["climb"] * 700 + ["cruise"] * (t.size - 700)
    # a missing sample of a padded channel is a gap of its clock, located at the sample after it
    load[20] = np.nan
    write_csv(tmp_path / "p.csv", {"t": t, "x": fast["x"], "F": load, "phase": phase})
    exc = _raises(tmp_path / "p.csv", columns, sampling=Sampling(multirate=(("load", "t"), ("phase", "t"))))
    _at(exc, tmp_path / "p.csv", "t", 31)
    assert "gap of 0.02 s from row 11" in exc.message


def test_channels_that_share_a_time_column_are_sampled_together(tmp_path):
    fast, slow = _multi_rate()
    table = _padded(fast, {**slow, "q": 5e3 + slow["F"]})
    table["q"][20] = np.nan  # the load has a sample at row 21, the dynamic pressure not
    write_csv(tmp_path / "p.csv", table)
    columns = {**BASIC, "q": "q"}
    exc = _raises(tmp_path / "p.csv", columns, sampling=Sampling(multirate=(("load", "tl"), ("q", "tl"))))
    _at(exc, tmp_path / "p.csv", "q", 21)
    assert "empty where column 'F', sampled with it at 'tl', has a value" in exc.message
    exc = _raises(tmp_path / "p.csv", columns, sampling=Sampling(multirate=(("load", "t2"),)))
    assert "t2" in str(exc)


def test_a_channel_that_begins_late_is_refused(tmp_path):
    fast, slow = _multi_rate()
    slow = {"tl": slow["tl"] + 0.5, "F": slow["F"]}  # its first sample 0.504 s after the record's
    write_csv(tmp_path / "p.csv", _padded(fast, slow))
    exc = _raises(tmp_path / "p.csv", sampling=Sampling(multirate=(("load", "tl"),)))
    assert exc.column == "F" and "begins at 0.504 s" in exc.message


# ---- segments ------------------------------------------------------------------------------


def test_segments_are_joined_and_each_joint_checked(tmp_path):
    whole = _record(np.arange(300) * 0.01)
    a, b, c = (tmp_path / f"{k}.csv" for k in "abc")
    write_csv(a, {k: v[:100] for k, v in whole.items()})
    write_csv(b, {k: v[99:200] for k, v in whole.items()})  # begins with a's last sample again
    write_csv(c, {k: v[200:] for k, v in whole.items()})
    p = read_profile([a, b, c], BASIC)
    assert np.array_equal(p.time, whole["t"]) and np.array_equal(p.load, whole["F"])
    assert p.stats.dropped == 1 and p.stats.files == {str(a): 100, str(b): 101, str(c): 100}
    assert p.file == f"{a} + {b} + {c}"
    stream = iter_chunks([a, b, c], BASIC, chunk_rows=64)
    assert np.array_equal(np.concatenate([part["time"] for part in stream]), whole["t"])
    assert stream.locate(150) == (str(b), 52) and stream.locate(250) == (str(c), 51)
    # segments out of order: the time goes back at the joint, located in the later file
    exc = _raises([a, c, b], BASIC)
    _at(exc, b, "t", 1)
    assert f"after 2.99 s at {c} row 100 (the segments must follow one another in time)" in exc.message
    # a segment missing: the joint is a gap, located in the file after it, naming the one before
    exc = _raises([a, c], BASIC)
    _at(exc, c, "t", 1)
    assert f"gap of 1.01 s from {a} row 100, the segment before" in exc.message
    # a joint repeated with another value: both rows named, in their files
    table = {k: v[99:200].copy() for k, v in whole.items()}
    table["F"][0] += 1.0
    write_csv(b, table)
    exc = _raises([a, b, c], BASIC)
    _at(exc, b, "t", 1)
    assert f"(the same as {a} row 100) with another value in column 'F'" in exc.message


def test_segments_stream_in_parquet_too(tmp_path):
    whole = _record(np.arange(300) * 0.01)
    names = [tmp_path / "s1.parquet", tmp_path / "s2.parquet"]
    write_parquet(names[0], {k: v[:150] for k, v in whole.items()})
    write_parquet(names[1], {k: v[150:] for k, v in whole.items()})
    stream = iter_chunks(names, BASIC, chunk_rows=32)
    assert np.array_equal(np.concatenate([part["position"] for part in stream]), whole["x"])
    assert stream.stats.files == {str(names[0]): 150, str(names[1]): 150} and stream.stats.dropped == 0
