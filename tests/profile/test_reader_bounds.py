"""Readers against hostile files: the folder rule beyond the path, quotes, labels, sizes (issue 13).

Every file here is built for real (h5py external links, external raw storage and virtual
datasets; scipy.io MAT files; CSV text), and every refusal is asserted by its text and,
where it has one, its column and row. The data outside the folder holds 7.0 (or 9.0) so
that a read that went out would show it.
"""

from __future__ import annotations

import h5py
import numpy as np
import pytest
import scipy.io

from emaspec.profile.readers import ProfileError, arrow, csvfile, iter_chunks, read_profile, write_csv
from emaspec.profile.readers import matlab as mat
from emaspec.profile.readers import parquet as pq_reader
from emaspec.profile.readers import validate as v

BASIC = {"time": "time", "position": "position", "load": "load"}
N = 100


@pytest.fixture
def tree(tmp_path):
    """root/ (the spec's folder) and out/ beside it, with out/secret.h5 and out/raw.bin."""
    root, out = tmp_path / "root", tmp_path / "out"
    root.mkdir()
    out.mkdir()
    with h5py.File(out / "secret.h5", "w") as f:
        _columns(f)
        f["position"][...] = 7.0
    np.full(N, 9.0).tofile(out / "raw.bin")
    return root, out


def _columns(f, skip=()):
    for name, values in (("time", np.arange(N) * 0.01), ("position", np.zeros(N)), ("load", np.ones(N))):
        if name not in skip:
            f[name] = values


def _refused(path, root, says, column="position"):
    for read in (lambda: read_profile(path, BASIC, root=root), lambda: list(iter_chunks(path, BASIC, root=root))):
        with pytest.raises(ProfileError, match=says) as info:
            read()
        assert info.value.column == column
    # the same file reads (outside data and all) once the user allows it
    return read_profile(path, BASIC, root=None)


# ---- the folder rule beyond the path: HDF5 ---------------------------------------------------


@pytest.mark.parametrize("relative", [False, True])
def test_an_external_link_out_of_the_folder_is_refused(tree, relative):
    root, out = tree
    target = "../out/secret.h5" if relative else str(out / "secret.h5")
    with h5py.File(root / "p.h5", "w") as f:
        _columns(f, skip=("position",))
        f["position"] = h5py.ExternalLink(target, "/position")
    profile = _refused(root / "p.h5", root, "external link to .*outside the folder")
    assert profile.position[0] == 7.0


def test_an_external_link_inside_the_folder_is_followed(tree):
    root, _ = tree
    with h5py.File(root / "part.h5", "w") as f:
        f["data/position"] = np.full(N, 3.0)
    with h5py.File(root / "p.h5", "w") as f:
        _columns(f, skip=("position",))
        f["position"] = h5py.ExternalLink("part.h5", "/data/position")
    assert read_profile(root / "p.h5", BASIC, root=root).position[0] == 3.0


def test_a_chain_of_links_is_checked_at_every_hop(tree):
    # p.h5 -> (inside) hop.h5:/g/position, where /g is itself an external link out of the folder
    root, out = tree
    with h5py.File(root / "hop.h5", "w") as f:
        f["g"] = h5py.ExternalLink(str(out / "secret.h5"), "/")
    with h5py.File(root / "p.h5", "w") as f:
        _columns(f, skip=("position",))
        f["position"] = h5py.ExternalLink("hop.h5", "/g/position")
    _refused(root / "p.h5", root, "external link to .*secret.h5 is outside")


@pytest.mark.parametrize("relative", [False, True])
def test_external_raw_storage_out_of_the_folder_is_refused(tree, relative):
    root, out = tree
    name = "../out/raw.bin" if relative else str(out / "raw.bin")
    with h5py.File(root / "p.h5", "w") as f:
        _columns(f, skip=("position",))
        f.create_dataset("position", shape=(N,), dtype="f8", external=[(name, 0, h5py.h5f.UNLIMITED)])
    profile = _refused(root / "p.h5", root, "external raw storage .*outside the folder")
    assert profile.position[0] == 9.0


def test_external_raw_storage_is_pinned_to_the_file_folder(tree, monkeypatch):
    # HDF5 looks a relative name up from the working directory; here from the file's own folder
    root, _ = tree
    np.full(N, 4.0).tofile(root / "raw.bin")
    with h5py.File(root / "p.h5", "w") as f:
        _columns(f, skip=("position",))
        f.create_dataset("position", shape=(N,), dtype="f8", external=[("raw.bin", 0, h5py.h5f.UNLIMITED)])
    monkeypatch.chdir(root.parent)
    assert read_profile(root / "p.h5", BASIC, root=root).position[0] == 4.0


@pytest.mark.parametrize("relative", [False, True])
def test_a_virtual_dataset_source_out_of_the_folder_is_refused(tree, relative):
    root, out = tree
    layout = h5py.VirtualLayout(shape=(N,), dtype="f8")
    layout[:] = h5py.VirtualSource("../out/secret.h5" if relative else str(out / "secret.h5"), "position", (N,))
    with h5py.File(root / "p.h5", "w") as f:
        _columns(f, skip=("position",))
        f.create_virtual_dataset("position", layout)
    profile = _refused(root / "p.h5", root, "virtual-dataset source .*outside the folder")
    assert profile.position[0] == 7.0


def test_a_virtual_source_that_links_out_is_refused(tree):
    root, out = tree
    with h5py.File(root / "src.h5", "w") as f:
        f["position"] = h5py.ExternalLink(str(out / "secret.h5"), "/position")
    layout = h5py.VirtualLayout(shape=(N,), dtype="f8")
    layout[:] = h5py.VirtualSource("src.h5", "position", (N,))
    with h5py.File(root / "p.h5", "w") as f:
        _columns(f, skip=("position",))
        f.create_virtual_dataset("position", layout)
    _refused(root / "p.h5", root, "external link to .*outside the folder")


def test_a_missing_virtual_source_is_an_error_even_outside_the_folder_rule(tree):
    # HDF5 would fill the slice with zeros and say nothing
    root, _ = tree
    layout = h5py.VirtualLayout(shape=(N,), dtype="f8")
    layout[:] = h5py.VirtualSource("gone.h5", "position", (N,))
    with h5py.File(root / "p.h5", "w") as f:
        _columns(f, skip=("position",))
        f.create_virtual_dataset("position", layout)
    for root_ in (root, None):
        with pytest.raises(ProfileError, match=r"virtual-dataset source gone\.h5 is not found"):
            read_profile(root / "p.h5", BASIC, root=root_)


def test_a_soft_link_loop_is_bounded(tree):
    root, _ = tree
    with h5py.File(root / "p.h5", "w") as f:
        _columns(f, skip=("position",))
        f["position"] = h5py.SoftLink("/a")
        f["a"] = h5py.SoftLink("/position")
    with pytest.raises(ProfileError, match="more than 16 links"):
        read_profile(root / "p.h5", BASIC, root=root)


def test_a_matlab_v73_file_is_held_to_the_same_rule(tree):
    root, out = tree
    with h5py.File(root / "p.mat", "w", userblock_size=512) as f:
        _columns(f, skip=("position",))
        f["position"] = h5py.ExternalLink(str(out / "secret.h5"), "/position")
    with open(root / "p.mat", "r+b") as handle:
        handle.write(b"MATLAB 7.3 MAT-file".ljust(116) + b"\0" * 8 + b"\x00\x02IM")
    _refused(root / "p.mat", root, "external link to .*outside the folder")


# ---- the folder rule: the path itself --------------------------------------------------------


def test_a_symlink_in_the_folder_that_points_out_is_refused(tree):
    root, out = tree
    write_csv(out / "flight.csv", {"time": np.arange(3.0), "position": np.zeros(3), "load": np.ones(3)})
    (root / "flight.csv").symlink_to(out / "flight.csv")
    with pytest.raises(ProfileError, match="outside the folder") as info:
        read_profile(root / "flight.csv", BASIC, root=root)
    assert str(root / "flight.csv") in str(info.value)  # named as written, not as resolved
    assert read_profile(root / "flight.csv", BASIC).samples == 3


def test_dot_dot_counts_after_normalisation(tree):
    root, out = tree
    write_csv(out / "flight.csv", {"time": np.arange(3.0), "position": np.zeros(3), "load": np.ones(3)})
    (root / "sub").mkdir()
    write_csv(root / "in.csv", {"time": np.arange(3.0), "position": np.zeros(3), "load": np.ones(3)})
    assert read_profile(root / "sub" / ".." / "in.csv", BASIC, root=root).samples == 3
    with pytest.raises(ProfileError, match="outside the folder"):
        read_profile(root / "sub" / ".." / ".." / "out" / "flight.csv", BASIC, root=root)


def test_a_symlink_loop_is_a_located_error(tree):
    root, _ = tree
    (root / "loop.csv").symlink_to(root / "loop.csv")
    with pytest.raises(ProfileError, match="symlink loop"):
        read_profile(root / "loop.csv", BASIC, root=root)
    with pytest.raises(ProfileError, match="symlink loop"):
        read_profile(root / "loop.csv", BASIC)


# ---- CSV: quotes -----------------------------------------------------------------------------


def _flight_csv(path, rows=3000, edit=None, header="time,position,load,phase"):
    lines = [header] + [f"{i * 0.1:.1f},0.0,1.0,cruise" + ("" if header.count(",") == 3 else ",x") for i in range(rows)]
    if edit:
        edit(lines)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


PHASED = {**BASIC, "phase": "phase"}


@pytest.fixture(params=["pyarrow", "stdlib"])
def parser(request, monkeypatch):
    """Each CSV case on both paths: pyarrow's (small blocks, so that a block boundary falls inside) and the stdlib's."""
    if request.param == "stdlib":
        monkeypatch.setattr(arrow, "load", lambda: None)
    else:
        monkeypatch.setattr(csvfile, "CSV_BLOCK", 4096)
    return request.param


def _quote_at(row, column, close_at=None):
    def edit(lines):
        cells = lines[row].split(",")
        cells[column] = '"' + cells[column]
        lines[row] = ",".join(cells)
        if close_at:
            cells = lines[close_at].split(",")
            cells[column] += '"'
            lines[close_at] = ",".join(cells)

    return edit


@pytest.mark.parametrize(
    "edit, header",
    [
        (_quote_at(428, 3), "time,position,load,phase"),  # issue 13 item 4: rows 428-3000 were one label
        (_quote_at(428, 3, close_at=600), "time,position,load,phase"),  # closed 172 lines later
        (_quote_at(428, 0), "time,position,load,phase"),  # in a number
        (_quote_at(428, 4), "time,position,load,phase,note"),  # in a column the spec does not map
    ],
)
def test_an_unclosed_quote_is_refused_at_its_row(tmp_path, parser, edit, header):
    path = _flight_csv(tmp_path / "p.csv", edit=edit, header=header)
    for read in (lambda: read_profile(path, PHASED), lambda: list(iter_chunks(path, PHASED, chunk_rows=1000))):
        with pytest.raises(ProfileError, match="unclosed quote") as info:
            read()
        assert info.value.row == 428
        assert "row 428: unclosed quote" in str(info.value)


def test_an_unclosed_quote_on_the_last_line_is_refused(tmp_path, parser):
    path = tmp_path / "p.csv"
    path.write_text('time,position,load\n0,0,1\n0.1,0,"1', encoding="utf-8")  # pyarrow alone reads 1.0
    with pytest.raises(ProfileError, match="row 2: unclosed quote"):
        read_profile(path, BASIC)


def test_quoted_cells_read_as_their_values(tmp_path, parser):
    # pyarrow's own writer quotes every name and label; R's write.csv does too
    plain = _flight_csv(tmp_path / "plain.csv", rows=500)
    quoted = tmp_path / "quoted.csv"
    quoted.write_text(
        "\n".join(",".join(f'"{c}"' for c in line.split(",")) for line in plain.read_text().splitlines()) + "\n"
    )
    a, b = read_profile(plain, PHASED), read_profile(quoted, PHASED)
    assert np.array_equal(a.time, b.time) and list(a.phase) == list(b.phase) == ["cruise"] * 500


def test_a_corrupt_gzip_stream_is_a_located_error(tmp_path, parser):
    n = 200_000
    write_csv(tmp_path / "p.csv.gz", {"time": np.arange(n) * 1e-3, "position": np.zeros(n), "load": np.ones(n)})
    data = bytearray((tmp_path / "p.csv.gz").read_bytes())
    data[len(data) // 3] ^= 0xFF  # inside the deflate stream: zlib's "invalid ..." or the CRC check
    (tmp_path / "bad.csv.gz").write_bytes(bytes(data))
    for read in (
        lambda: read_profile(tmp_path / "bad.csv.gz", BASIC),
        lambda: list(iter_chunks(tmp_path / "bad.csv.gz", BASIC)),
    ):
        with pytest.raises(ProfileError) as info:
            read()
        assert info.value.row is not None


# ---- phase labels ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "label, says",
    [
        ("x" * 100_000, "a phase label of 100000 characters \\(at most 64\\)"),  # issue 13 item 12: <U200000
        ("x" * 200_000, "a phase label of 200000 characters|a cell of more than 131072 characters"),
        ("take off", "is not a name"),
        ("<script>", "is not a name"),
        ("", "empty phase label"),
    ],
)
def test_a_phase_label_must_be_a_name(tmp_path, parser, label, says):
    def edit(lines):
        lines[428] = lines[428].replace("cruise", label)

    path = _flight_csv(tmp_path / "p.csv", edit=edit)
    with pytest.raises(ProfileError, match=says) as info:
        read_profile(path, PHASED)
    assert info.value.row == 428
    # the csv module's own bound (131072 characters a cell) stops it before any column is known
    assert info.value.column == (None if "a cell of more" in str(info.value) else "phase")
    assert len(str(info.value)) < 300  # the label is quoted cut, not whole


@pytest.mark.parametrize("label", ["cruise", "take-off", "1", "-1", "climb_2", "A320.flaps+1"])
def test_names_and_codes_pass_as_labels(tmp_path, parser, label):
    path = _flight_csv(tmp_path / "p.csv", rows=5, edit=lambda lines: lines.__setitem__(2, f"0.1,0.0,1.0,{label}"))
    assert read_profile(path, PHASED).phase[1] == label


def test_labels_from_every_format_are_checked(tmp_path):
    t, zeros = np.arange(4.0), np.zeros(4)
    bad = np.array(["cruise", "cruise", "two words", "cruise"])
    with h5py.File(tmp_path / "p.h5", "w") as f:
        f["time"], f["position"], f["load"] = t, zeros, zeros
        f.create_dataset("phase", data=bad.astype(object), dtype=h5py.string_dtype())
    scipy.io.savemat(tmp_path / "p.mat", {"time": t, "position": zeros, "load": zeros, "phase": bad.astype(object)})
    from emaspec.profile.readers import write_parquet

    write_parquet(tmp_path / "p.parquet", {"time": t, "position": zeros, "load": zeros, "phase": bad})
    for name in ("p.h5", "p.mat", "p.parquet"):
        with pytest.raises(ProfileError, match="is not a name") as info:
            read_profile(tmp_path / name, PHASED)
        assert (info.value.column, info.value.row) == ("phase", 3), name


def test_fixed_length_hdf5_strings_wider_than_a_label_are_refused_before_reading(tmp_path):
    with h5py.File(tmp_path / "p.h5", "w") as f:
        _columns(f)
        f.create_dataset("phase", shape=(N,), dtype="S200000")  # 20 MB a row group once read, nothing stored
    with pytest.raises(ProfileError, match="strings of 200000 bytes"):
        read_profile(tmp_path / "p.h5", PHASED)


# ---- sizes declared before they are allocated -------------------------------------------------


def test_an_hdf5_chunk_that_inflates_beyond_the_bound_is_refused(tmp_path):
    with h5py.File(tmp_path / "p.h5", "w") as f:
        _columns(f, skip=("position",))
        # 40 M float64 in one gzip chunk: 320 MB to inflate for any row; the file stores none of it
        f.create_dataset("position", shape=(40_000_000,), chunks=(40_000_000,), dtype="f8", compression="gzip")
    with pytest.raises(ProfileError, match="chunks inflate to 305 MiB each \\(at most 256 MiB\\)") as info:
        list(iter_chunks(tmp_path / "p.h5", BASIC))
    assert info.value.column == "position"


def test_a_whole_read_is_bounded_by_the_sizes_the_file_declares(tmp_path, monkeypatch):
    monkeypatch.setattr(v, "MAX_WHOLE_BYTES", 1 << 20)
    monkeypatch.setattr(mat, "MAX_WHOLE_BYTES", 1 << 20)
    n = 200_000  # 1.6 MB a column once read, a few kB compressed
    table = {"time": np.zeros(n), "position": np.zeros(n), "load": np.zeros(n)}
    scipy.io.savemat(tmp_path / "p.mat", table, do_compression=True)
    assert (tmp_path / "p.mat").stat().st_size < 100_000
    with pytest.raises(ProfileError, match=r"variable 'time' \(1x200000 double\) would take 1.53 MiB"):
        read_profile(tmp_path / "p.mat", BASIC)
    labels = np.array(["cruise"] * 30_000, dtype=object)  # a cell array: its size is what it inflates to
    scipy.io.savemat(tmp_path / "c.mat", {**{k: x[:30_000] for k, x in table.items()}, "phase": labels})
    with pytest.raises(ProfileError, match="variable 'phase' \\(1x30000 cell\\)"):
        read_profile(tmp_path / "c.mat", PHASED)
    table["time"] = np.arange(n) * 1e-3
    with h5py.File(tmp_path / "p.h5", "w") as f:
        for name, values in table.items():
            f.create_dataset(name, data=values, compression="gzip")
    with pytest.raises(ProfileError, match=r"the profile would take 4\.58 MiB"):
        read_profile(tmp_path / "p.h5", BASIC)
    assert sum(c["time"].size for c in iter_chunks(tmp_path / "p.h5", BASIC, chunk_rows=10_000)) == n


def test_a_parquet_row_group_is_bounded(tmp_path, monkeypatch):
    from emaspec.profile.readers import write_parquet

    n = 100_000
    write_parquet(tmp_path / "p.parquet", {"time": np.arange(n) * 1e-3, "position": np.zeros(n), "load": np.zeros(n)})
    monkeypatch.setattr(pq_reader, "MAX_CHUNK_BYTES", 1 << 19)
    with pytest.raises(ProfileError, match=r"row group 1 holds .* MiB of the columns once inflated"):
        list(iter_chunks(tmp_path / "p.parquet", BASIC))
