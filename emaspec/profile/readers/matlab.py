"""MATLAB v5 (and v4) through scipy.io; v7.3 files are HDF5 inside and go to the HDF5 reader.

scipy reads a v5 variable whole (inflating it if compressed), so the sizes are checked
first: a numeric variable by the shape it declares, text and cell arrays by the bytes its
compressed element inflates to (counted by a streaming inflate that keeps nothing).
"""

from __future__ import annotations

import math
import os
import struct
import zlib
from collections.abc import Iterator, Mapping

import numpy as np

from emaspec.profile.readers.base import MAX_WHOLE_BYTES, ProfileError
from emaspec.profile.readers.hdf5 import _stream, read_hdf5
from emaspec.profile.readers.validate import (
    check_names,
    check_whole,
    checked_labels,
    distinct,
    labels_from_codes,
    same_length,
    vector,
)

_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
_MI_COMPRESSED = 15
_CELL_BYTES = 120  # what numpy and scipy spend on one cell of a cell array besides its text [bytes]


def is_hdf5(file: str, path: str) -> bool:
    """HDF5 signature at offset 0, 512, 1024, 2048, ... (v7.3 .mat files have a 512-byte header)."""
    try:
        with open(path, "rb") as handle:
            size = os.fstat(handle.fileno()).st_size
            offset = 0
            while offset + len(_HDF5_SIGNATURE) <= size:
                handle.seek(offset)
                if handle.read(len(_HDF5_SIGNATURE)) == _HDF5_SIGNATURE:
                    return True
                offset = 512 if offset == 0 else offset * 2
    except OSError as exc:
        raise ProfileError(file, f"cannot read: {exc.strerror}") from None
    return False


def mat_stream(file: str, path: str, columns: Mapping[str, str], chunk_rows: int, root=None) -> Iterator[dict]:
    """v7.3 slice by slice (HDF5); v5 whole (scipy reads a variable whole)."""
    if is_hdf5(file, path):
        yield from _stream(file, path, columns, chunk_rows, root, matlab=True)
        return
    yield read_mat(file, path, columns, root)


def read_mat(file: str, path: str, columns: Mapping[str, str], root=None) -> dict[str, np.ndarray]:
    if is_hdf5(file, path):
        return read_hdf5(file, path, columns, root, matlab=True)
    import scipy.io  # imported on use, like pyarrow and h5py

    try:
        listing = scipy.io.whosmat(path, appendmat=False)
        check_names(file, columns, [entry[0] for entry in listing])
        _check_sizes(file, path, listing, distinct(columns.values()))
        values = scipy.io.loadmat(path, appendmat=False, variable_names=distinct(columns.values()))
    except ProfileError:
        raise
    except NotImplementedError:
        # scipy's answer to a v7.3 file whose HDF5 signature the scan above did not find
        return read_hdf5(file, path, columns, root, matlab=True)
    except Exception as exc:
        # a corrupt file can make scipy's parser raise nearly anything; it is a located error here
        raise ProfileError(file, f"not a readable MATLAB file: {exc}") from None
    data = {role: _mat_column(file, role, name, values[name]) for role, name in columns.items()}
    same_length(file, columns, data)
    return data


def _check_sizes(file: str, path: str, listing: list[tuple], names: list[str]) -> None:
    """What loading ``names`` would allocate, from the sizes the file declares, within MAX_WHOLE_BYTES."""
    import scipy.io.matlab

    stored = None
    total = 0
    for name, shape, kind in listing:
        if name not in names:
            continue
        cost = 8 * math.prod(shape)
        if kind in ("char", "cell") and scipy.io.matlab.matfile_version(path)[0] == 1:
            # the declared shape does not say how long the texts are: count the bytes they inflate to
            stored = stored if stored is not None else _element_sizes(file, path)
            cost = 2 * stored.get(name, MAX_WHOLE_BYTES) + (_CELL_BYTES * math.prod(shape) if kind == "cell" else 0)
        check_whole(file, f"variable {name!r} ({'x'.join(map(str, shape))} {kind})", cost)
        total += cost
    check_whole(file, "the profile's variables", total)


def _element_sizes(file: str, path: str) -> dict[str, int]:
    """Variable name -> the bytes its top-level data element holds once inflated (a v5 file)."""
    sizes = {}
    try:
        with open(path, "rb") as handle:
            header = handle.read(128)
            order = "<" if header[126:128] == b"IM" else ">"
            while len(tag := handle.read(8)) == 8:
                kind, nbytes = struct.unpack(order + "II", tag)
                if kind == _MI_COMPRESSED:
                    head, size = _inflated(handle, nbytes)
                else:
                    head, size = handle.read(min(nbytes, 256)), nbytes
                    handle.seek(nbytes - len(head), os.SEEK_CUR)
                    head = tag + head
                name = _array_name(head, order)
                if name is not None:
                    sizes[name] = max(size, sizes.get(name, 0))
    except (OSError, zlib.error, struct.error) as exc:
        raise ProfileError(file, f"not a readable MATLAB file: {exc}") from None
    return sizes


def _inflated(handle, nbytes: int) -> tuple[bytes, int]:
    """(first bytes, byte count) a zlib stream of ``nbytes`` inflates to, 1 MiB at a time, nothing kept.

    The count stops a little past MAX_WHOLE_BYTES: that is enough to refuse the variable.
    """
    inflater = zlib.decompressobj()
    head, count, left = b"", 0, nbytes
    while left > 0 and count <= MAX_WHOLE_BYTES:
        data = handle.read(min(left, 1 << 20))
        if not data:
            break
        left -= len(data)
        while data and count <= MAX_WHOLE_BYTES:
            out = inflater.decompress(data, 1 << 20)
            head = head or out[:256]
            count += len(out)
            data = inflater.unconsumed_tail
    handle.seek(left, os.SEEK_CUR)
    return head, count


def _array_name(head: bytes, order: str) -> str | None:
    """The name of a miMATRIX element from its first bytes: tag, array flags, dimensions, name."""

    def element(at: int) -> tuple[int, int, int]:  # (data offset, byte count, next element offset)
        first, second = struct.unpack_from(order + "II", head, at)
        if first >> 16:  # small data element: size in the upper half, data in the tag's second word
            return at + 4, first >> 16, at + 8
        return at + 8, second, at + 8 + -(-second // 8) * 8

    try:
        _, _, at = element(8)  # array flags (after the miMATRIX tag)
        _, _, at = element(at)  # dimensions
        start, count, _ = element(at)
        return head[start : start + count].decode("ascii")
    except (struct.error, UnicodeDecodeError):
        return None


def _mat_column(file: str, role: str, name: str, value) -> np.ndarray:
    if not isinstance(value, np.ndarray):
        raise ProfileError(file, f"is a {type(value).__name__} (sparse?), not a full vector", name)
    kind = value.dtype.kind
    if role == "phase":
        if kind == "O":
            return checked_labels(file, name, _cellstr(file, name, vector(file, name, value, "the cell array")))
        if kind == "U":
            # a char matrix: one row per sample, padded with spaces to the longest
            padded = vector(file, name, value, "the char matrix")
            return checked_labels(file, name, np.char.rstrip(padded, " "))
        if kind in "iuf":
            return labels_from_codes(file, name, vector(file, name, value, "the variable"))
        raise ProfileError(file, "phase labels must be a cell array of strings, a char matrix or integer codes", name)
    if kind not in "iuf":
        what = {"O": "a cell array", "U": "text", "V": "a struct", "c": "complex", "b": "logical"}.get(kind, kind)
        raise ProfileError(file, f"is {what}, not a real numeric vector", name)
    return vector(file, name, value, "the variable").astype(np.float64)


def _cellstr(file: str, name: str, cells: np.ndarray) -> np.ndarray:
    labels = np.empty(cells.size, dtype=object)
    for row, cell in enumerate(cells, start=1):
        if not (isinstance(cell, np.ndarray) and cell.dtype.kind == "U" and cell.size <= 1):
            raise ProfileError(file, "the cell is not a single string", name, row)
        labels[row - 1] = str(cell.reshape(-1)[0]) if cell.size else ""
    return labels
