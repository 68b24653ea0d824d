"""MATLAB v5 (and v4) through scipy.io; v7.3 files are HDF5 inside and go to the HDF5 reader."""

from __future__ import annotations

import os
from collections.abc import Mapping

import numpy as np

from emaspec.profile.readers.base import ProfileError
from emaspec.profile.readers.hdf5 import read_hdf5
from emaspec.profile.readers.validate import check_names, distinct, labels_from_codes, same_length, vector

_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"


def is_hdf5(file: str) -> bool:
    """HDF5 signature at offset 0, 512, 1024, 2048, ... (v7.3 .mat files have a 512-byte header)."""
    try:
        with open(file, "rb") as handle:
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


def read_mat(file: str, columns: Mapping[str, str]) -> dict[str, np.ndarray]:
    if is_hdf5(file):
        return read_hdf5(file, columns, matlab=True)
    import scipy.io  # imported on use, like pyarrow and h5py

    try:
        listing = scipy.io.whosmat(file, appendmat=False)
        check_names(file, columns, [entry[0] for entry in listing])
        values = scipy.io.loadmat(file, appendmat=False, variable_names=distinct(columns.values()))
    except ProfileError:
        raise
    except NotImplementedError:
        # scipy's answer to a v7.3 file whose HDF5 signature the scan above did not find
        return read_hdf5(file, columns, matlab=True)
    except Exception as exc:
        # a corrupt file can make scipy's parser raise nearly anything; it is a located error here
        raise ProfileError(file, f"not a readable MATLAB file: {exc}") from None
    data = {role: _mat_column(file, role, name, values[name]) for role, name in columns.items()}
    same_length(file, columns, data)
    return data


def _mat_column(file: str, role: str, name: str, value) -> np.ndarray:
    if not isinstance(value, np.ndarray):
        raise ProfileError(file, f"is a {type(value).__name__} (sparse?), not a full vector", name)
    kind = value.dtype.kind
    if role == "phase":
        if kind == "O":
            return _cellstr(file, name, vector(file, name, value, "the cell array"))
        if kind == "U":
            # a char matrix: one row per sample, padded with spaces to the longest
            return np.char.rstrip(vector(file, name, value, "the char matrix"), " ")
        if kind in "iuf":
            return labels_from_codes(file, name, vector(file, name, value, "the variable"))
        raise ProfileError(file, "phase labels must be a cell array of strings, a char matrix or integer codes", name)
    if kind not in "iuf":
        what = {"O": "a cell array", "U": "text", "V": "a struct", "c": "complex", "b": "logical"}.get(kind, kind)
        raise ProfileError(file, f"is {what}, not a real numeric vector", name)
    return vector(file, name, value, "the variable").astype(np.float64)


def _cellstr(file: str, name: str, cells: np.ndarray) -> np.ndarray:
    labels = []
    for row, cell in enumerate(cells, start=1):
        if not (isinstance(cell, np.ndarray) and cell.dtype.kind == "U" and cell.size <= 1):
            raise ProfileError(file, "the cell is not a single string", name, row)
        labels.append(str(cell.reshape(-1)[0]) if cell.size else "")
    return np.array(labels, dtype=str)
