"""HDF5: one 1-D dataset per column (a path group/name for a nested one), and MATLAB v7.3 files."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from emaspec.profile.readers.base import ProfileError
from emaspec.profile.readers.validate import labels_from_codes, missing_column, same_length, vector


def _h5py(file: str):
    try:
        import h5py  # imported on use: only HDF5 and v7.3 .mat files need it
    except ImportError:
        raise ProfileError(file, "reading HDF5 (and MATLAB v7.3) needs h5py, which is not installed") from None
    return h5py


def read_hdf5(file: str, columns: Mapping[str, str], matlab: bool = False) -> dict[str, np.ndarray]:
    """One dataset per column (a path 'group/name' for a nested one); v7.3 .mat when ``matlab``."""
    h5py = _h5py(file)
    try:
        with h5py.File(file, "r") as handle:
            data = {role: _hdf5_column(file, h5py, handle, role, name, matlab) for role, name in columns.items()}
    except OSError as exc:
        raise ProfileError(file, f"not a readable HDF5 file: {exc}") from None
    same_length(file, columns, data)
    return data


def _hdf5_datasets(h5py, handle) -> list[str]:
    names: list[str] = []

    def visit(name, obj):
        # MATLAB keeps the contents of cells and objects under '#refs#' and '#subsystem#'
        if isinstance(obj, h5py.Dataset) and not name.startswith("#"):
            names.append(name)

    handle.visititems(visit)
    return names


def _hdf5_column(file: str, h5py, handle, role: str, name: str, matlab: bool) -> np.ndarray:
    dataset = handle.get(name)
    if not isinstance(dataset, h5py.Dataset):
        raise missing_column(file, role, name, _hdf5_datasets(h5py, handle))
    matlab_class = dataset.attrs.get("MATLAB_class", b"")
    matlab_class = matlab_class.decode() if isinstance(matlab_class, bytes) else str(matlab_class)
    if matlab and matlab_class in ("char", "cell", "struct", "string"):
        limit = " (v7.3 phase labels must be integer codes; or save with -v7)" if role == "phase" else ""
        raise ProfileError(file, f"is MATLAB class {matlab_class}, not numeric{limit}", name)
    if matlab and dataset.attrs.get("MATLAB_empty", 0):
        return np.array([], dtype=str if role == "phase" else np.float64)  # MATLAB stores [] as its shape
    if role == "phase" and not matlab and h5py.check_string_dtype(dataset.dtype) is not None:
        return np.array(vector(file, name, dataset.asstr()[()], "the dataset"), dtype=str)
    if dataset.dtype.kind not in "iuf":
        what = "text" if h5py.check_string_dtype(dataset.dtype) is not None else f"of type {dataset.dtype}"
        raise ProfileError(file, f"is {what}, not a real numeric vector", name)
    values = vector(file, name, np.asarray(dataset[()]), "the dataset")
    if role == "phase":
        return labels_from_codes(file, name, values)
    return values.astype(np.float64)
