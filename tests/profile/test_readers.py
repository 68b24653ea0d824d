"""Mission profile readers: round trips in every format, scaling, checks, resampling, streaming.

References: the values written (write_csv/write_parquet, scipy.io.savemat, h5py) are read
back bit for bit; hashlib for the digest; np.interp for the resampled grid. Each bad case
asserts the error's column and row, and that its text names them.
"""

from __future__ import annotations

import gzip
import hashlib
import pickle

import h5py
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import scipy.io

from emaspec.errors import EmaspecError
from emaspec.profile import readers as r
from emaspec.profile.readers import ProfileError, Sampling, iter_chunks, read_profile, write_csv, write_parquet

COLUMNS = {"time": "t", "position": "x_mm", "load": "F", "q": "q", "alpha": "aoa", "phase": "phase"}
BASIC = {"time": "t", "position": "x_mm", "load": "F"}


def _table(n: int = 200, step: float = 0.01) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(7)
    t = 3.0 + np.arange(n) * step
    return {
        "t": t,
        "x_mm": 40.0 * np.sin(t),
        "F": rng.normal(0.0, 1e4, n),
        "q": rng.uniform(1e3, 2e4, n),
        "aoa": rng.uniform(-0.1, 0.2, n),
        "phase": np.array(["taxi"] * (n // 4) + ["climb"] * (n // 4) + ["cruise"] * (n - 2 * (n // 4))),
    }


def _write_h5(path, table, group: str = "") -> None:
    with h5py.File(path, "w") as handle:
        for column, values in table.items():
            if values.dtype.kind == "U":
                handle.create_dataset(group + column, data=values.astype(object), dtype=h5py.string_dtype())
            else:
                handle[group + column] = values


def _write_csv_text(path, text: str):
    path.write_text(text, encoding="utf-8")
    return path


def _raises(path, columns=BASIC, **options) -> ProfileError:
    with pytest.raises(ProfileError) as info:
        read_profile(path, columns, **options)
    return info.value


def _located(exc: ProfileError, column, row) -> None:
    assert (exc.column, exc.row) == (column, row)
    if column is not None:
        assert f"column '{column}'" in str(exc)
    if row is not None:
        assert f"row {row}" in str(exc)


def _assert_same(profile, table, phase=None):
    assert np.array_equal(profile.time, table["t"])
    assert np.array_equal(profile.position, table["x_mm"])
    assert np.array_equal(profile.load, table["F"])
    assert np.array_equal(profile.q, table["q"])
    assert np.array_equal(profile.alpha, table["aoa"])
    assert profile.phase.dtype.kind == "U"
    assert list(profile.phase) == list(table["phase"] if phase is None else phase)


# ---- round trips ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["p.csv", "p.csv.gz", "p.parquet"])
def test_round_trip_csv_and_parquet(tmp_path, name):
    table = _table()
    path = tmp_path / name
    (write_parquet if name.endswith("parquet") else write_csv)(path, table)
    profile = read_profile(path, COLUMNS)
    _assert_same(profile, table)
    assert profile.samples == 200
    assert profile.step == pytest.approx(0.01, rel=1e-12)
    assert not profile.resampled
    assert profile.file == str(path)
    if name.endswith(".gz"):
        assert gzip.decompress(path.read_bytes()).startswith(b'"t","x_mm"')


def test_csv_without_pyarrow_reads_and_writes_the_same(tmp_path, monkeypatch):
    table = _table()
    write_csv(tmp_path / "fast.csv", table)
    monkeypatch.setattr(r.arrow, "load", lambda: None)
    write_csv(tmp_path / "slow.csv.gz", table)
    for name in ("fast.csv", "slow.csv.gz"):
        _assert_same(read_profile(tmp_path / name, COLUMNS), table)


def test_round_trip_mat_v5_cellstr_and_char_matrix(tmp_path):
    table = _table()
    path = tmp_path / "p.mat"
    variables = {name: values for name, values in table.items() if name != "phase"}
    variables["phase"] = np.array(list(table["phase"]), dtype=object)  # a cell array of strings
    variables["phase_char"] = table["phase"]  # a char matrix, rows padded with spaces
    variables["F"] = table["F"][None, :]  # a 1×N row
    scipy.io.savemat(path, variables, oned_as="column")
    _assert_same(read_profile(path, COLUMNS), table)
    _assert_same(read_profile(path, {**COLUMNS, "phase": "phase_char"}), table)


def test_mat_v5_integer_phase_codes(tmp_path):
    table = _table(20)
    codes = np.repeat([1.0, 2.0], 10)
    scipy.io.savemat(tmp_path / "p.mat", {"t": table["t"], "x_mm": table["x_mm"], "F": table["F"], "ph": codes})
    profile = read_profile(tmp_path / "p.mat", {**BASIC, "phase": "ph"})
    assert list(profile.phase) == ["1"] * 10 + ["2"] * 10


def _write_v73(path, table, userblock=False):
    # MATLAB stores an N×1 vector as a 1×N dataset (column-major); phase as numeric codes
    kwargs = {"userblock_size": 512} if userblock else {}
    with h5py.File(path, "w", **kwargs) as handle:
        for name in ("t", "x_mm", "F", "q", "aoa"):
            handle[name] = table[name][None, :]
            handle[name].attrs["MATLAB_class"] = np.bytes_("double")
        handle["phase"] = np.unique(table["phase"], return_inverse=True)[1][None, :].astype(np.float64) + 1
        handle["phase"].attrs["MATLAB_class"] = np.bytes_("double")
    if userblock:
        with open(path, "r+b") as handle:
            handle.write(b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: test HDF5 schema 1.00 .")


@pytest.mark.parametrize("userblock", [False, True])
def test_round_trip_mat_v73(tmp_path, userblock):
    table = _table()
    path = tmp_path / "p73.mat"
    _write_v73(path, table, userblock)
    codes = np.unique(table["phase"], return_inverse=True)[1] + 1
    _assert_same(read_profile(path, COLUMNS), table, phase=codes.astype(str))


def test_round_trip_hdf5_in_a_group(tmp_path):
    table = _table()
    for name in ("p.h5", "p.hdf5"):
        path = tmp_path / name
        _write_h5(path, table, group="run1/")
        columns = {role: f"run1/{column}" for role, column in COLUMNS.items()}
        _assert_same(read_profile(path, columns), table)


def test_scale_to_si_and_sha256(tmp_path):
    table = _table(50)
    table["t"] = np.arange(50) * 10.0  # milliseconds
    path = tmp_path / "p.csv"
    write_csv(path, table)
    profile = read_profile(path, BASIC, scale={"time": 1e-3, "position": 1e-3})
    assert np.array_equal(profile.time, table["t"] * 1e-3)
    assert np.array_equal(profile.position, table["x_mm"] * 1e-3)
    assert np.array_equal(profile.load, table["F"])  # no factor: 1.0
    assert profile.step == pytest.approx(0.01, rel=1e-12)
    assert profile.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()
    assert profile.q is None and profile.alpha is None and profile.phase is None


def test_profile_is_frozen_with_read_only_arrays(tmp_path):
    write_csv(tmp_path / "p.csv", _table(10))
    profile = read_profile(tmp_path / "p.csv", BASIC)
    with pytest.raises(AttributeError):
        profile.step = 1.0
    with pytest.raises(ValueError):
        profile.time[0] = 1.0


def test_csv_bom_blank_lines_and_quotes(tmp_path):
    path = tmp_path / "p.csv"
    path.write_bytes(b'\xef\xbb\xbft,"x_mm",F\n0,1,2\n\n0.5,"3",4\n1.0,5,6\n\n')
    profile = read_profile(path, BASIC)
    assert list(profile.time) == [0.0, 0.5, 1.0]
    assert list(profile.position) == [1.0, 3.0, 5.0]


# ---- errors: arguments and files -----------------------------------------------------------


def test_profile_error_text_and_types():
    assert str(ProfileError("f.csv", "bad", "x", 3)) == "f.csv: column 'x', row 3: bad"
    assert str(ProfileError("f.csv", "bad", row=3)) == "f.csv: row 3: bad"
    assert str(ProfileError("f.csv", "bad", "x")) == "f.csv: column 'x': bad"
    assert str(ProfileError("f.csv", "bad")) == "f.csv: bad"
    exc = ProfileError("f.csv", "bad", "x", 3)
    assert isinstance(exc, EmaspecError) and isinstance(exc, ValueError)
    back = pickle.loads(pickle.dumps(exc))
    assert (back.file, back.message, back.column, back.row) == ("f.csv", "bad", "x", 3)


def test_file_not_found_and_unknown_extension(tmp_path):
    exc = _raises(tmp_path / "none.csv")
    _located(exc, None, None)
    assert "not found" in str(exc)
    (tmp_path / "p.txt").write_text("t,x_mm,F\n0,0,0\n")
    assert ".parquet" in str(_raises(tmp_path / "p.txt"))
    (tmp_path / "folder.csv").mkdir()
    assert "not a regular file" in str(_raises(tmp_path / "folder.csv"))


@pytest.mark.parametrize("name, phrase", [("p.parquet", "Parquet"), ("p.mat", "MATLAB"), ("p.h5", "HDF5")])
def test_unreadable_files(tmp_path, name, phrase):
    (tmp_path / name).write_bytes(b"this is not a data file\n" * 20)
    exc = _raises(tmp_path / name)
    _located(exc, None, None)
    assert f"not a readable {phrase} file" in str(exc)


@pytest.mark.parametrize(
    "columns, scale, options, phrase",
    [
        ({"time": "t", "position": "x"}, None, {}, "load"),
        ({**BASIC, "speed": "v"}, None, {}, "unknown role"),
        ({**BASIC, "q": ""}, None, {}, "non-empty"),
        (BASIC, {"phase": 2.0}, {}, "not a numeric role"),
        (BASIC, {"load": 0.0}, {}, "non-zero"),
        (BASIC, {"time": -1.0}, {}, "positive"),
        (BASIC, {"q": 2.0}, {}, "no column"),
        (BASIC, None, {"sampling": Sampling(max_gap=1.0)}, "give resample too"),
        (BASIC, None, {"sampling": Sampling(resample=0.0)}, "resample must be a positive"),
        (BASIC, None, {"sampling": Sampling(duplicates="keep")}, "drop-exact, keep-first, keep-last, error"),
        (BASIC, None, {"sampling": Sampling(jitter=2.0)}, "jitter must be"),
        (BASIC, None, {"sampling": Sampling(multirate=(("time", "t2"),))}, "not a mapped channel"),
    ],
)
def test_bad_arguments(tmp_path, columns, scale, options, phrase):
    write_csv(tmp_path / "p.csv", _table(10))
    exc = _raises(tmp_path / "p.csv", columns, scale=scale, **options)
    assert phrase in str(exc)


def test_bad_chunk_rows(tmp_path):
    write_csv(tmp_path / "p.csv", _table(10))
    with pytest.raises(ProfileError, match="chunk_rows"):
        iter_chunks(tmp_path / "p.csv", BASIC, chunk_rows=1)


@pytest.mark.parametrize("name", ["p.csv", "p.parquet", "p.mat", "p.h5"])
def test_missing_column_lists_the_available_ones(tmp_path, name):
    table = _table(10)
    path = tmp_path / name
    if name.endswith(".csv"):
        write_csv(path, table)
    elif name.endswith(".parquet"):
        write_parquet(path, table)
    elif name.endswith(".mat"):
        scipy.io.savemat(path, {k: v for k, v in table.items() if k != "phase"})
    else:
        with h5py.File(path, "w") as handle:
            for column in ("t", "x_mm", "F"):
                handle[column] = table[column]
    exc = _raises(path, {**BASIC, "load": "f"})
    _located(exc, "f", None)
    assert "available: " in str(exc) and "x_mm" in str(exc)
    assert "did you mean 'F'?" in str(exc)


def test_missing_column_hints_at_the_separator(tmp_path):
    exc = _raises(_write_csv_text(tmp_path / "p.csv", "t;x_mm;F\n0;1;2\n"))
    assert "comma separated" in str(exc)


def test_duplicate_header_name(tmp_path):
    exc = _raises(_write_csv_text(tmp_path / "p.csv", "t,x_mm,F,F\n0,1,2,3\n"))
    _located(exc, "F", None)
    assert "2 times" in str(exc)


# ---- errors: values ------------------------------------------------------------------------


def _csv_rows(rows: list[str]) -> str:
    return "t,x_mm,F\n" + "".join(f"{row}\n" for row in rows)


def _good_rows(n: int = 10) -> list[str]:
    return [f"{i * 0.1:.1f},{i},{2 * i}" for i in range(n)]


@pytest.mark.parametrize("cell", ["abc", "", "1,5", "1_0"])
def test_non_numeric_cell_gives_row_and_text(tmp_path, cell):
    rows = _good_rows()
    rows[4] = f'0.4,"{cell}",8'
    exc = _raises(_write_csv_text(tmp_path / "p.csv", _csv_rows(rows)))
    _located(exc, "x_mm", 5)
    assert repr(cell) in str(exc)


def test_non_numeric_cell_in_a_gzip_file(tmp_path):
    rows = _good_rows()
    rows[6] = "0.6,6,twelve"
    path = tmp_path / "p.csv.gz"
    path.write_bytes(gzip.compress(_csv_rows(rows).encode()))
    _located(_raises(path), "F", 7)


def test_ragged_row(tmp_path):
    rows = _good_rows()
    rows[2] = "0.2,2"
    exc = _raises(_write_csv_text(tmp_path / "p.csv", _csv_rows(rows)))
    _located(exc, None, 3)
    assert "2 fields" in str(exc)


def test_nan_and_inf_first_row_and_count(tmp_path):
    rows = _good_rows()
    rows[2] = "0.2,nan,4"
    rows[7] = "0.7,inf,14"
    exc = _raises(_write_csv_text(tmp_path / "p.csv", _csv_rows(rows)))
    _located(exc, "x_mm", 3)
    assert "2 NaN or inf" in str(exc)


def test_inf_in_parquet_and_after_scaling(tmp_path):
    table = _table(10)
    table["F"][5] = np.inf
    write_parquet(tmp_path / "p.parquet", table)
    _located(_raises(tmp_path / "p.parquet"), "F", 6)
    table["F"][5] = 1e12
    write_parquet(tmp_path / "p.parquet", table)
    assert read_profile(tmp_path / "p.parquet", BASIC).load[5] == 1e12
    # beyond the bound once scaled (1e22 > 1e15 SI, emaspec.units.MAGNITUDE); 1e300 itself, whose
    # cube the fatigue integral would take to inf, is refused the same way (issue 13)
    exc = _raises(tmp_path / "p.parquet", scale={"load": 1e10})
    _located(exc, "F", 6)
    assert "beyond the 1e+15" in str(exc)


def test_parquet_nulls_and_types(tmp_path):
    t = np.arange(10) * 0.1
    x = pa.array([0.0, 1.0, None, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
    pq.write_table(pa.table({"t": t, "x_mm": x, "F": t.astype(str)}), tmp_path / "p.parquet")
    exc = _raises(tmp_path / "p.parquet")
    _located(exc, "x_mm", 3)
    assert "missing value" in str(exc)
    exc = _raises(tmp_path / "p.parquet", {**BASIC, "position": "t"})
    _located(exc, "F", None)
    assert "type string" in str(exc)


def test_parquet_phase_codes_and_no_pyarrow(tmp_path, monkeypatch):
    table = _table(10)
    table["phase"] = np.repeat([3, 4], 5)
    write_parquet(tmp_path / "p.parquet", table)
    assert list(read_profile(tmp_path / "p.parquet", COLUMNS).phase) == ["3"] * 5 + ["4"] * 5
    monkeypatch.setattr(r.arrow, "load", lambda: None)
    assert "needs pyarrow" in str(_raises(tmp_path / "p.parquet"))


def test_empty_file_header_only_and_one_row(tmp_path):
    _located(_raises(_write_csv_text(tmp_path / "a.csv", "")), None, None)
    exc = _raises(_write_csv_text(tmp_path / "b.csv", "t,x_mm,F\n"))
    assert "no data rows" in str(exc)
    exc = _raises(_write_csv_text(tmp_path / "c.csv", "t,x_mm,F\n0,1,2\n"))
    _located(exc, None, 1)
    write_parquet(tmp_path / "d.parquet", {"t": np.array([]), "x_mm": np.array([]), "F": np.array([])})
    assert "no data rows" in str(_raises(tmp_path / "d.parquet"))


def test_time_decreases(tmp_path):
    rows = _good_rows()
    rows[6] = "0.45,6,12"
    exc = _raises(_write_csv_text(tmp_path / "p.csv", _csv_rows(rows)))
    _located(exc, "t", 7)
    assert "decreases" in str(exc)


def test_duplicate_time(tmp_path):
    rows = _good_rows()
    rows[3] = "0.2,3,6"
    exc = _raises(_write_csv_text(tmp_path / "p.csv", _csv_rows(rows)))
    _located(exc, "t", 4)
    assert "duplicate time 0.2 s" in str(exc) and "row 3" in str(exc)


def test_a_gap_is_an_error_and_resample_interpolates_up_to_max_gap(tmp_path):
    table = _table(100)
    table["t"][60:] += 0.05  # the step to row 61 is 0.06 s, six median steps
    write_csv(tmp_path / "p.csv", table)
    exc = _raises(tmp_path / "p.csv")
    _located(exc, "t", 61)
    assert "gap of 0.06 s" in str(exc) and "give resample" in str(exc)
    # resample: the gap check is max_gap's only, default 0.05 s (the step's 1.5 times is less)
    exc = _raises(tmp_path / "p.csv", sampling=Sampling(resample=0.01))
    _located(exc, "t", 61)
    assert "longer than max_gap 0.05 s" in str(exc) and "larger max_gap" in str(exc)
    profile = read_profile(tmp_path / "p.csv", BASIC, sampling=Sampling(resample=0.01, max_gap=0.1))
    assert profile.samples == 105 and profile.stats.largest_step == pytest.approx(0.06)
    assert profile.stats.max_gap == 0.1 and profile.stats.jitter is None


def test_non_uniform_names_the_worst_step(tmp_path):
    table = _table(100)
    table["t"][30] += 0.001  # steps 0.011 then 0.009: within the default jitter 0.2
    table["t"][70] += 0.003  # steps 0.013 then 0.007: the worst, to row 71
    write_csv(tmp_path / "p.csv", table)
    exc = _raises(tmp_path / "p.csv")
    _located(exc, "t", 71)
    assert "give resample (e.g. resample: 10 ms)" in str(exc) and "jitter 0.2" in str(exc)
    table["t"][70] -= 0.003
    write_csv(tmp_path / "p.csv", table)
    exc = _raises(tmp_path / "p.csv", sampling=Sampling(jitter=0.05))
    _located(exc, "t", 31)  # beyond a tighter tolerance
    assert "a relative 0.1 from the record's step 0.01 s" in str(exc) and "jitter 0.05" in str(exc)
    table["t"][70] += 0.003
    write_csv(tmp_path / "p.csv", table)
    profile = read_profile(tmp_path / "p.csv", BASIC, sampling=Sampling(jitter=0.35))
    assert profile.stats.jitter == pytest.approx(0.3, rel=1e-9) and profile.step == pytest.approx(0.01)


def test_columns_of_different_lengths(tmp_path):
    t = np.arange(10) * 0.1
    scipy.io.savemat(tmp_path / "p.mat", {"t": t, "x_mm": t[:8], "F": t})
    exc = _raises(tmp_path / "p.mat")
    _located(exc, "x_mm", 9)
    with h5py.File(tmp_path / "p.h5", "w") as handle:
        handle["t"], handle["x_mm"], handle["F"] = t, t, np.arange(12.0)
    exc = _raises(tmp_path / "p.h5")
    _located(exc, "F", 11)
    assert "has 12 rows" in str(exc)


def test_mat_matrix_cells_and_text(tmp_path):
    t = np.arange(10) * 0.1
    cells = np.empty(10, dtype=object)
    cells[:9] = "a"
    cells[9] = np.array([1.0])
    scipy.io.savemat(tmp_path / "p.mat", {"t": t, "x_mm": np.ones((10, 2)), "F": t, "ph": cells, "name": "x"})
    exc = _raises(tmp_path / "p.mat")
    _located(exc, "x_mm", None)
    assert "10×2" in str(exc)
    exc = _raises(tmp_path / "p.mat", {**BASIC, "position": "t", "phase": "ph"})
    _located(exc, "ph", 10)
    _located(_raises(tmp_path / "p.mat", {**BASIC, "position": "name"}), "name", None)


def test_v73_text_phase_is_refused(tmp_path):
    table = _table(10)
    _write_v73(tmp_path / "p.mat", table)
    with h5py.File(tmp_path / "p.mat", "a") as handle:
        handle["label"] = np.zeros((4, 10), dtype=np.uint16)
        handle["label"].attrs["MATLAB_class"] = np.bytes_("char")
    exc = _raises(tmp_path / "p.mat", {**BASIC, "phase": "label"})
    _located(exc, "label", None)
    assert "integer codes" in str(exc)


def test_phase_empty_label_and_non_integer_code(tmp_path):
    table = _table(10)
    table["phase"][4] = ""
    write_parquet(tmp_path / "p.parquet", table)
    _located(_raises(tmp_path / "p.parquet", COLUMNS), "phase", 5)
    with h5py.File(tmp_path / "p.h5", "w") as handle:
        handle["t"], handle["x_mm"], handle["F"] = table["t"], table["x_mm"], table["F"]
        handle["ph"] = np.r_[np.ones(7), 1.5, np.ones(2)]
    _located(_raises(tmp_path / "p.h5", {**BASIC, "phase": "ph"}), "ph", 8)


# ---- resampling ----------------------------------------------------------------------------


def test_resampling_matches_np_interp(tmp_path):
    rng = np.random.default_rng(3)
    n = 500
    t = np.cumsum(rng.uniform(0.006, 0.014, n))  # jittered beyond 0.2, never a gap (1.5 median steps)
    table = {"t": t, "x_mm": np.sin(3 * t), "F": np.cos(t), "q": t**2, "aoa": -t}
    table["phase"] = np.where(t < t[n // 2], "climb", "cruise")
    write_parquet(tmp_path / "p.parquet", table)
    assert "non-uniform" in str(_raises(tmp_path / "p.parquet", COLUMNS))
    profile = read_profile(tmp_path / "p.parquet", COLUMNS, sampling=Sampling(resample=0.005))
    grid = t[0] + np.arange(int((t[-1] - t[0]) / 0.005) + 1) * 0.005
    assert profile.resampled and profile.step == 0.005
    assert np.array_equal(profile.time, grid)
    for role in ("position", "load", "q", "alpha"):
        assert np.array_equal(getattr(profile, role), np.interp(grid, t, table[COLUMNS[role]]))
    earlier = np.searchsorted(t, grid, side="right") - 1
    assert list(profile.phase) == list(table["phase"][earlier])


def test_resampling_a_uniform_profile_keeps_its_samples(tmp_path):
    table = _table(100, step=0.25)
    write_csv(tmp_path / "p.csv", table)
    profile = read_profile(tmp_path / "p.csv", COLUMNS, sampling=Sampling(resample=0.25))
    assert profile.resampled and profile.samples == 100
    assert profile.time == pytest.approx(table["t"], abs=1e-12)
    assert profile.position == pytest.approx(table["x_mm"], abs=1e-9)
    assert list(profile.phase) == list(table["phase"])
    exc = _raises(tmp_path / "p.csv", sampling=Sampling(resample=1e3))
    assert "longer than the record" in str(exc)


# ---- streaming -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["p.csv", "p.parquet", "p.mat", "p.h5"])
def test_chunked_read_equals_whole_read(tmp_path, name):
    table = _table(10_000, step=1e-3)
    path = tmp_path / name
    if name.endswith(".csv"):
        write_csv(path, table)
    elif name.endswith(".parquet"):
        write_parquet(path, table)
    elif name.endswith(".mat"):
        scipy.io.savemat(path, {**table, "phase": np.array(list(table["phase"]), dtype=object)})
    else:
        _write_h5(path, table)
    scale = {"position": 1e-3}
    whole = read_profile(path, COLUMNS, scale)
    stream = iter_chunks(path, COLUMNS, scale, chunk_rows=1000)
    chunks = list(stream)
    assert [chunk["time"].size for chunk in chunks] == [1000] * 10
    for role in COLUMNS:
        joined = np.concatenate([chunk[role] for chunk in chunks])
        if role == "phase":  # a stream's labels are codes of its Phases
            assert joined.dtype == np.int32
            joined = stream.phases.strings(joined)
        assert np.array_equal(joined, getattr(whole, role))


@pytest.mark.parametrize("name", ["p.csv", "p.parquet"])
def test_duplicate_time_at_a_chunk_boundary(tmp_path, name):
    table = _table(10_000, step=1e-3)
    table["t"][1000:] -= 1e-3  # row 1001, the first of the second chunk, repeats row 1000
    path = tmp_path / name
    (write_parquet if name.endswith("parquet") else write_csv)(path, table)
    with pytest.raises(ProfileError) as info:
        list(iter_chunks(path, BASIC, chunk_rows=1000))
    _located(info.value, "t", 1001)
    assert "row 1000" in info.value.message and "another value in column 'x_mm'" in info.value.message
    _located(_raises(path), "t", 1001)  # the whole read agrees


def test_stream_checks_with_global_rows(tmp_path):
    table = _table(10_000, step=1e-3)
    table["F"][4321] = np.nan
    table["t"][7000:] += 0.01  # a gap to row 7001
    write_parquet(tmp_path / "p.parquet", table)

    def error(**options):
        with pytest.raises(ProfileError) as info:
            for _ in iter_chunks(tmp_path / "p.parquet", BASIC, chunk_rows=1000, **options):
                pass
        return info.value

    _located(error(), "F", 4322)
    table["F"][4321] = 0.0
    write_parquet(tmp_path / "p.parquet", table)
    _located(error(), "t", 7001)
    _located(error(sampling=Sampling(resample=1e-3, max_gap=5e-3)), "t", 7001)  # the 11 ms step
    stream = iter_chunks(tmp_path / "p.parquet", BASIC, chunk_rows=1000, sampling=Sampling(resample=1e-3))
    assert sum(chunk["time"].size for chunk in stream) == 10_010 and stream.stats.largest_step == pytest.approx(0.011)


def test_stream_csv_falls_back_after_the_delivered_rows(tmp_path, monkeypatch):
    # small pyarrow blocks: several batches are delivered before the bad cell's batch fails
    monkeypatch.setattr(r.csvfile, "CSV_BLOCK", 8192)
    monkeypatch.setattr(r.clock, "STEP_WINDOW", 500)  # the record's step from its first 500 steps: chunks go on
    table = _table(10_000, step=1e-3)
    write_csv(tmp_path / "p.csv", table)
    good = list(iter_chunks(tmp_path / "p.csv", COLUMNS, chunk_rows=1000))
    assert np.array_equal(np.concatenate([chunk["load"] for chunk in good]), table["F"])
    text = (tmp_path / "p.csv").read_text().splitlines()
    text[9000] = text[9000].replace(",", ",bad", 1)  # line 9001 is data row 9000
    (tmp_path / "p.csv").write_text("\n".join(text) + "\n")
    seen = []
    with pytest.raises(ProfileError) as info:
        for chunk in iter_chunks(tmp_path / "p.csv", COLUMNS, chunk_rows=1000):
            seen.append(chunk)
    _located(info.value, "x_mm", 9000)
    assert len(seen) == 8
    assert np.array_equal(np.concatenate([chunk["position"] for chunk in seen]), table["x_mm"][:8000])


def test_stream_of_an_empty_file(tmp_path):
    _write_csv_text(tmp_path / "p.csv", "t,x_mm,F\n")
    with pytest.raises(ProfileError, match="no data rows"):
        list(iter_chunks(tmp_path / "p.csv", BASIC))


# ---- writing -------------------------------------------------------------------------------


def test_writers_replace_whole_or_not_at_all(tmp_path, monkeypatch):
    path = tmp_path / "p.csv"
    write_csv(path, _table(10))
    before = path.read_bytes()
    with pytest.raises(ProfileError) as info:
        write_csv(path, {"t": np.arange(3.0), "x": np.arange(4.0)})
    _located(info.value, "x", None)

    def fail(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(pa.csv, "write_csv", fail)
    with pytest.raises(ProfileError, match="disk full"):
        write_csv(path, _table(20))
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.csv"]


def test_hdf5_phase_text_in_its_declared_encoding(tmp_path):
    # A fixed-length HDF5 string is declared ASCII (or UTF-8); a byte outside it is located,
    # not a UnicodeDecodeError (campaign of issue 13: byte 0xf5 in an ASCII label).
    t = np.arange(10) * 0.1
    labels = np.array([b"climb"] * 6 + [b"cr\xf5ise"] + [b"climb"] * 3, dtype="S8")
    with h5py.File(tmp_path / "p.h5", "w") as handle:
        handle["t"], handle["x_mm"], handle["F"], handle["ph"] = t, t, t, labels
    exc = _raises(tmp_path / "p.h5", {**BASIC, "phase": "ph"})
    _located(exc, "ph", 7)
    assert "not ascii text" in str(exc)
    # declared UTF-8 and valid, it decodes, and is then refused as any label that is not a name
    with h5py.File(tmp_path / "q.h5", "w") as handle:
        handle["t"], handle["x_mm"], handle["F"] = t, t, t
        handle.create_dataset("ph", data=["climb"] * 3 + ["montée"] * 7, dtype=h5py.string_dtype("utf-8"))
    exc = _raises(tmp_path / "q.h5", {**BASIC, "phase": "ph"})
    _located(exc, "ph", 4)
    assert "'montée' is not a name" in str(exc)
