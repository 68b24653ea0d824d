"""A record's thermal block means, held in memory while short and on disk once long.

The thermal figures (paper 4.6) filter the square load's means over short blocks of the
record (emaspec.reduction.kernel: a block is as long as the fastest thermal mode allows,
often a few samples), and a periodic start needs the whole series before the peak is known
(emaspec.reduction.document._thermal_peaks). Kept in memory, the series grows with the record:
8 bytes a block, 130 MB for 100 M samples of six-sample blocks. ``BlockSeries`` keeps the
first IN_MEMORY values in memory and the rest in an unnamed temporary file (in the system's
temporary folder, TMPDIR; deleted when closed, or by the system when the process ends), so a
record's memory stays that of a chunk whatever its length. It is read back a slice at a time
(``series[lo:hi]``, SEGMENT blocks at a time by the filters), the same float64 values that were
appended: the figures do not depend on where the values were kept.
"""

from __future__ import annotations

import os
import tempfile

import numpy as np

from emaspec.errors import UsageError

IN_MEMORY = 1 << 22  # values kept in memory (32 MB) before the series goes to a temporary file


class BlockSeries:
    """Float64 values appended in order, read back by slices; ``size`` of them (module docstring)."""

    def __init__(self, in_memory: int | None = None) -> None:
        self.size = 0
        self._limit = IN_MEMORY if in_memory is None else in_memory
        self._buffer = np.empty(0)  # the values while in memory (a doubling buffer; its tail unused)
        self._file = None  # the temporary file, once spilled

    def __len__(self) -> int:
        return self.size

    def append(self, values: np.ndarray) -> None:
        values = np.ascontiguousarray(values, dtype=np.float64)
        if self._file is None and self.size + values.size <= self._limit:
            if self._buffer.size < self.size + values.size:
                grown = np.empty(max(self.size + values.size, 2 * self._buffer.size))
                grown[: self.size] = self._buffer[: self.size]
                self._buffer = grown
            self._buffer[self.size : self.size + values.size] = values
        else:
            if self._file is None:
                self._spill()
            self._write(values)
        self.size += values.size

    def __getitem__(self, index: slice) -> np.ndarray:
        if not isinstance(index, slice):
            raise TypeError("a BlockSeries is read by slices")
        lo, hi, step = index.indices(self.size)
        if step != 1:
            raise ValueError("a BlockSeries is read by contiguous slices")
        if hi <= lo:
            return np.zeros(0)
        if self._file is None:
            return self._buffer[lo:hi]
        data = os.pread(self._file.fileno(), 8 * (hi - lo), 8 * lo)
        if len(data) != 8 * (hi - lo):  # pragma: no cover - the file is ours and unnamed
            raise UsageError(f"the thermal block series' temporary file came back short ({len(data)} bytes)")
        return np.frombuffer(data, dtype=np.float64)

    def __array__(self, dtype=None, copy=None) -> np.ndarray:
        """The whole series as one array (for small series and tests; the filters read slices)."""
        out = np.array(self[0 : self.size], dtype=np.float64)
        return out if dtype is None else out.astype(dtype)

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None
            self.size = 0

    def _spill(self) -> None:
        try:
            self._file = tempfile.TemporaryFile(prefix="emaspec-blocks-")
        except OSError as exc:
            raise UsageError(self._why(exc)) from None
        self._write(self._buffer[: self.size])
        self._buffer = np.empty(0)

    def _write(self, values: np.ndarray) -> None:
        try:
            self._file.write(values.tobytes())
            self._file.flush()
        except OSError as exc:
            raise UsageError(self._why(exc)) from None

    @staticmethod
    def _why(exc: OSError) -> str:
        return (
            f"cannot keep a long record's thermal block series in a temporary file in {tempfile.gettempdir()}:"
            f" {exc.strerror or exc} (set TMPDIR to a folder with room)"
        )

    # a worker's results travel to the client whole (dask.distributed pickles them)
    def __getstate__(self) -> dict:
        return {"values": np.array(self)}

    def __setstate__(self, state: dict) -> None:
        self.__init__(in_memory=max(IN_MEMORY, state["values"].size))
        self.append(state["values"])
