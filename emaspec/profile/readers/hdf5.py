"""HDF5: one 1-D dataset per column (a path group/name for a nested one), and MATLAB v7.3 files.

HDF5 can take a dataset's values from other files: an external link (a group or dataset of
another file), external raw storage (the values in a plain file beside or anywhere), a
virtual dataset (slices of datasets in other files). HDF5 follows each to any path, so
here nothing is left to HDF5's own lookup: every link is followed by this module, one
component at a time, after checking where it leads, and a dataset is opened with its
external-storage and virtual-source prefixes pinned to its own file's folder
(``${ORIGIN}``). With a ``root`` (the spec's folder), every file reached that way must lie
inside it and be a regular file; a virtual source that does not exist is an error in any
case (HDF5 would fill its slice with zeros without a word). Relative names are taken from
the folder of the file that names them.

Columns are read a slice at a time (``hdf5_stream``), so memory is one chunk of rows; a
dataset whose HDF5 chunk inflates beyond MAX_CHUNK_BYTES is refused before it is read.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator, Mapping
from contextlib import ExitStack

import numpy as np

from emaspec.profile.readers.base import MAX_CHUNK_BYTES, MAX_LABEL, MAX_LINK_HOPS, ProfileError
from emaspec.profile.readers.validate import (
    check_whole,
    checked_labels,
    concatenated,
    inside,
    labels_from_codes,
    missing_column,
    size_text,
)

# environment variables through which HDF5 would look up relative names elsewhere than we pin
_PREFIX_VARIABLES = ("HDF5_EXT_PREFIX", "HDF5_EXTFILE_PREFIX", "HDF5_VDS_PREFIX")


def _h5py(file: str):
    try:
        import h5py  # imported on use: only HDF5 and v7.3 .mat files need it
    except ImportError:
        raise ProfileError(file, "reading HDF5 (and MATLAB v7.3) needs h5py, which is not installed") from None
    return h5py


class _Files:
    """The HDF5 files one read opens (the profile's, and those its links lead to), closed together."""

    def __init__(self, file: str, h5py, stack: ExitStack, root) -> None:
        self.file, self.h5py, self.stack, self.root = file, h5py, stack, root
        self.opened: dict[str, object] = {}

    def open(self, path: str):
        real = os.path.realpath(path)
        if real not in self.opened:
            try:
                self.opened[real] = self.stack.enter_context(self.h5py.File(real, "r"))
            except OSError as exc:
                raise ProfileError(self.file, f"not a readable HDF5 file ({path}): {exc}") from None
        return self.opened[real]

    def dataset(self, handle, name: str, column: str, hops: int = 0):
        """The dataset at ``name`` in ``handle``, every link on the way checked before it is followed."""
        h5py = self.h5py
        group, parts = handle["/"] if name.startswith("/") else handle, [p for p in name.split("/") if p]
        while parts:
            part, parts = parts[0], parts[1:]
            if not isinstance(group, h5py.Group):
                return None
            link = group.get(part, getlink=True)
            if link is None:
                return None
            if isinstance(link, (h5py.SoftLink, h5py.ExternalLink)):
                hops += 1
                if hops > MAX_LINK_HOPS:
                    raise ProfileError(self.file, f"more than {MAX_LINK_HOPS} links to follow (a loop?)", column)
            if isinstance(link, h5py.SoftLink):
                target = [p for p in link.path.split("/") if p]
                group, parts = (group.file["/"] if link.path.startswith("/") else group), target + parts
            elif isinstance(link, h5py.ExternalLink):
                linked = self._named(group.file.filename, link.filename, "an external link to", column)
                group, parts = self.open(linked)["/"], [p for p in link.path.split("/") if p] + parts
            elif isinstance(link, h5py.HardLink):
                if not parts and group.get(part, getclass=True) is h5py.Dataset:
                    return self._pinned(group, part, column, hops)
                group = group[part]
            else:
                raise ProfileError(self.file, f"'{part}' is a {type(link).__name__}, which is not read", column)
        return group if isinstance(group, h5py.Dataset) else None

    def _named(self, referring: str, target: str, what: str, column: str) -> str:
        """A file another names: relative to the referring file's folder; inside root; regular."""
        if "%" in target:  # a printf-style pattern (virtual sources) names files no check can list
            raise ProfileError(self.file, f"{what} {target}: a file-name pattern, which is not read", column)
        if self.root is not None and any(os.environ.get(v) for v in _PREFIX_VARIABLES):
            where = "/".join(_PREFIX_VARIABLES)
            message = f"{what} {target}: {where} is set, so where HDF5 looks cannot be checked"
            raise ProfileError(self.file, message + " (unset it, or use --allow-outside)", column)
        path = target if os.path.isabs(target) else os.path.join(os.path.dirname(referring), target)
        return inside(self.file, path, self.root, what, column, written=target)

    def _pinned(self, group, part: str, column: str, hops: int):
        """Open a dataset with external storage and virtual sources looked up beside its own file."""
        h5py = self.h5py
        access = h5py.h5p.create(h5py.h5p.DATASET_ACCESS)
        access.set_efile_prefix(b"${ORIGIN}")
        access.set_virtual_prefix(b"${ORIGIN}")
        dataset = h5py.Dataset(h5py.h5d.open(group.id, part.encode(), access))
        own = dataset.file.filename
        for name, _, _ in dataset.external or ():
            self._named(own, os.fsdecode(name), "its external raw storage", column)
        if dataset.is_virtual:
            for source in dataset.virtual_sources():
                if "%" in source.dset_name:
                    message = f"a virtual-dataset source pattern {source.dset_name!r}, which is not read"
                    raise ProfileError(self.file, message, column)
                named = source.file_name
                linked = own if named == "." else self._named(own, named, "a virtual-dataset source", column)
                found = self.dataset(self.open(linked), source.dset_name, column, hops + 1)
                if found is None:
                    raise ProfileError(self.file, f"virtual source {source.dset_name} not found in {linked}", column)
        return dataset


def read_hdf5(file: str, path: str, columns: Mapping[str, str], root=None, matlab: bool = False) -> dict:
    """The whole file, role -> array (see hdf5_stream); v7.3 .mat when ``matlab``."""
    return concatenated(list(_stream(file, path, columns, None, root, matlab)) or [_empty(columns)])


def hdf5_stream(file: str, path: str, columns: Mapping[str, str], chunk_rows, root=None) -> Iterator[dict]:
    return _stream(file, path, columns, chunk_rows, root, matlab=False)


def _stream(file, path, columns, chunk_rows, root, matlab) -> Iterator[dict]:
    h5py = _h5py(file)
    with ExitStack() as stack:
        files = _Files(file, h5py, stack, root)
        handle = files.open(path)
        try:
            readers = {role: _column(file, h5py, files, handle, role, name, matlab) for role, name in columns.items()}
        except ProfileError:
            raise
        except (OSError, KeyError, ValueError, RuntimeError) as exc:
            raise ProfileError(file, f"not a readable HDF5 file: {exc}") from None
        rows = readers["time"].rows
        for role, column in readers.items():
            if column.rows != rows:
                message = f"has {column.rows} rows, the time column '{columns['time']}' has {rows}"
                raise ProfileError(file, message, columns[role], min(column.rows, rows) + 1)
        if chunk_rows is None:
            check_whole(file, "the profile", sum(c.width for c in readers.values()) * rows)
        step = chunk_rows or max(rows, 1)
        for start in range(0, rows, step):
            try:
                yield {role: column.read(start, min(start + step, rows)) for role, column in readers.items()}
            except OSError as exc:
                raise ProfileError(file, f"cannot read rows {start + 1}-{min(start + step, rows)}: {exc}") from None


def _empty(columns: Mapping[str, str]) -> dict[str, np.ndarray]:
    return {role: np.array([], dtype=str if role == "phase" else np.float64) for role in columns}


class _Column:
    """One dataset as a column: its row count and its rows start:stop, converted and checked."""

    def __init__(self, file: str, name: str, role: str, dataset, encoding: str | None, empty: bool) -> None:
        """``encoding``: that of a text dataset of phase labels, None for numbers."""
        self.file, self.name, self.role, self.dataset, self.encoding = file, name, role, dataset, encoding
        text = encoding is not None
        shape = dataset.shape or (1,)
        self.axis = int(np.argmax(shape)) if len(shape) == 2 else 0
        self.rows = 0 if empty else (math.prod(shape) if shape else 1)
        self.width = MAX_LABEL * 4 if text else 8  # bytes a row takes once read [bytes]

    def read(self, start: int, stop: int) -> np.ndarray:
        d = self.dataset
        if d.shape == ():
            values = d[()]
        elif d.ndim == 1:
            values = d[start:stop]
        else:
            values = d[(slice(start, stop), 0) if self.axis == 0 else (0, slice(start, stop))]
        values = np.asarray(values).reshape(-1)
        if self.role != "phase":
            return values.astype(np.float64)
        if self.encoding is not None:
            return self._decoded(values, start)
        return labels_from_codes(self.file, self.name, values, offset=start)

    def _decoded(self, raw: np.ndarray, start: int) -> np.ndarray:
        """Text rows (bytes as stored) decoded once per distinct word with the dataset's declared encoding."""
        if raw.size == 0:
            return np.array([], dtype=str)
        encoding = self.encoding
        words, inverse = np.unique(raw, return_inverse=True)
        decoded = []
        for k, word in enumerate(words):
            try:
                decoded.append(bytes(word).decode(encoding))
            except UnicodeDecodeError as exc:
                row = start + int(np.argmax(inverse.reshape(-1) == k)) + 1
                message = f"phase label is not {encoding} text (byte {exc.object[exc.start]:#04x} at {exc.start})"
                raise ProfileError(self.file, message, self.name, row) from None
        return checked_labels(self.file, self.name, np.array(decoded, dtype=object)[inverse.reshape(-1)], offset=start)


def _column(file: str, h5py, files: _Files, handle, role: str, name: str, matlab: bool) -> _Column:
    dataset = files.dataset(handle, name, name)
    if dataset is None:
        raise missing_column(file, role, name, _datasets(h5py, handle))
    matlab_class = dataset.attrs.get("MATLAB_class", b"")
    matlab_class = matlab_class.decode() if isinstance(matlab_class, bytes) else str(matlab_class)
    if matlab and matlab_class in ("char", "cell", "struct", "string"):
        limit = " (v7.3 phase labels must be integer codes; or save with -v7)" if role == "phase" else ""
        raise ProfileError(file, f"is MATLAB class {matlab_class}, not numeric{limit}", name)
    empty = bool(matlab and dataset.attrs.get("MATLAB_empty", 0))  # MATLAB stores [] as its shape
    string = h5py.check_string_dtype(dataset.dtype)
    text = role == "phase" and not matlab and string is not None
    if text and string.length is not None and string.length > 4 * MAX_LABEL:
        raise ProfileError(file, f"holds strings of {string.length} bytes; a phase label is at most {MAX_LABEL}", name)
    if not text and dataset.dtype.kind not in "iuf":
        what = "text" if string is not None else f"of type {dataset.dtype}"
        raise ProfileError(file, f"is {what}, not a real numeric vector", name)
    shape = dataset.shape or ()
    if len(shape) > 2 or (len(shape) == 2 and min(shape) > 1):
        sizes = "×".join(str(size) for size in shape)
        raise ProfileError(file, f"the dataset is a {sizes} array; a vector (N, N×1 or 1×N) is needed", name)
    if dataset.chunks is not None:
        size = math.prod(dataset.chunks) * dataset.dtype.itemsize
        if size > MAX_CHUNK_BYTES:
            raise ProfileError(
                file,
                f"its HDF5 chunks inflate to {size_text(size)} each (at most {size_text(MAX_CHUNK_BYTES)});"
                " write it with smaller chunks",
                name,
            )
    return _Column(file, name, role, dataset, string.encoding if text else None, empty)


def _datasets(h5py, handle) -> list[str]:
    """The datasets' paths, by name only (opening them would fix their access properties)."""
    names: list[str] = []

    def visit(name):
        # MATLAB keeps the contents of cells and objects under '#refs#' and '#subsystem#'
        if not name.startswith("#") and handle.get(name, getclass=True) is h5py.Dataset:
            names.append(name)

    handle.visit(visit)
    return names
