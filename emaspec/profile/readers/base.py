"""What every reader shares: the roles, the located error, the checked profile."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from emaspec.errors import EmaspecError

ROLES = ("time", "position", "load", "q", "alpha", "phase")
REQUIRED_ROLES = ("time", "position", "load")
NUMERIC_ROLES = ("time", "position", "load", "q", "alpha")
EXTENSIONS = (".csv", ".csv.gz", ".parquet", ".mat", ".h5", ".hdf5")

UNIFORM_TOLERANCE = 1e-6  # max relative deviation of a step from the median step [-]
MAX_RESAMPLED = 500_000_000  # samples; beyond this a resampled grid would not fit in memory

# A phase label is a name, not text: it is matched against load.phases and printed in the
# reduced document, which carries no raw data. Letters, digits and _ . + -, 1 to 64 of them
# (integer codes such as "3" or "-1" pass). Anything else in a phase column is refused at its
# file, column and row: a stray quote that swallowed the following rows, a free-text note.
LABEL_PATTERN = r"^[A-Za-z0-9_.+-]{1,64}$"
MAX_LABEL = 64  # characters

# Memory a reader may allocate at once, checked against the sizes a file declares before it
# is read (a compressed dataset can inflate a thousandfold): the values a whole read holds
# (read_profile, and MAT v5, which scipy reads a variable at a time), and one HDF5 chunk,
# which HDF5 inflates whole to read any row of it. A fleet's long flights stream instead.
MAX_WHOLE_BYTES = 2 << 30  # 2 GiB
MAX_CHUNK_BYTES = 256 << 20  # 256 MiB
MAX_LINK_HOPS = 16  # soft and external links followed to reach one HDF5 dataset (HDF5's own default)


class ProfileError(EmaspecError, ValueError):
    """A located problem in a data file: file, column (name or None), row (1-based data row, or None)."""

    def __init__(self, file: str, message: str, column: str | None = None, row: int | None = None) -> None:
        self.file = file
        self.message = message
        self.column = column
        self.row = row
        super().__init__(self._text())

    def _text(self) -> str:
        where = []
        if self.column is not None:
            where.append(f"column '{self.column}'")
        if self.row is not None:
            where.append(f"row {self.row}")
        head = f"{self.file}: {', '.join(where)}" if where else self.file
        return f"{head}: {self.message}"

    def __str__(self) -> str:
        return self._text()

    def __reduce__(self):
        # the default would call __init__ with the formatted text only (breaks pickling)
        return (type(self), (self.file, self.message, self.column, self.row))


@dataclass(frozen=True, eq=False)
class Profile:
    """A checked mission profile in SI units. Arrays are read-only; equality is identity.

    time [s] is strictly increasing with the uniform sample ``step`` [s]; position, load, q
    and alpha are float64 arrays in the SI units the caller's scale factors produce (e.g.
    position [m] or [rad], load [N] or [N m], q [Pa], alpha [rad]); phase is an array of str
    whose labels match LABEL_PATTERN (so its fixed width is at most MAX_LABEL characters).
    ``sha256`` is the hex digest of the file's bytes; ``resampled`` says whether the samples
    were interpolated onto a grid of step ``resample_step``.
    """

    file: str
    sha256: str
    time: np.ndarray
    position: np.ndarray
    load: np.ndarray
    q: np.ndarray | None
    alpha: np.ndarray | None
    phase: np.ndarray | None
    step: float
    resampled: bool

    @property
    def samples(self) -> int:
        """Number of samples [-]."""
        return int(self.time.size)
