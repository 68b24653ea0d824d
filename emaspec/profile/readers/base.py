"""What every reader shares: the roles, the located error, the checked profile."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from emaspec.errors import EmaspecError
from emaspec.profile.grid import MAX_RESAMPLED, MIN_RESAMPLE  # noqa: F401 - the readers import them from here

ROLES = ("time", "position", "load", "q", "alpha", "phase")
REQUIRED_ROLES = ("time", "position", "load")
NUMERIC_ROLES = ("time", "position", "load", "q", "alpha")
EXTENSIONS = (".csv", ".csv.gz", ".parquet", ".mat", ".h5", ".hdf5")

# The time base (README, "Data files"). A record is taken as uniformly sampled at its step h
# (the mean of its first STEP_WINDOW steps) when every step is within JITTER of h: a written
# time is off by at most half its last digit, so a step (a difference of two) by one digit;
# 9 significant digits on a 10 h record (36 000 s: the last digit 1e-4 s) at 1 kHz leave the
# steps within 0.1 of h, and a logger's sampling clock (a crystal: under 1 us, 1e-3 of a
# 1 ms step) far less; 0.2 allows twice that written resolution and stays well below a lost
# sample (a step of 2 h) and the gap factor 1.5. The speeds are differences over h, so the
# written times' rounding does not enter them; RATE_TOLERANCE catches a rate that drifts
# within JITTER (the mean step of each further window of STEP_WINDOW steps against h).
JITTER = 0.2  # default largest relative deviation of a step from the record's step [-]
STEP_WINDOW = 65_536  # steps the record's step is the mean of, and the windows of the rate check [-]
# rows a stream reads and hands on at a time: a chunk's float64 column (960 kB) and each
# temporary of its size stay under the 1 MiB at which malloc maps a block on its own
# (emaspec.reduction.heap.MMAP_THRESHOLD), so they are served from and freed to the heap:
# no page fault on every page of every temporary (a million-row chunk spent a fifth of a
# reduction's time in the kernel, faulting 8 MB blocks in), and a smaller working set
CHUNK_ROWS = 120_000
RATE_TOLERANCE = 1e-3  # largest relative change of the mean step from window to window [-]
GAP_FACTOR = 1.5  # without resample: a step over 1.5 record steps is a gap (a lost sample at least) [-]
# With resample: the longest step interpolated across, by default; half the period of the
# fastest position loop the paper names (10 Hz, section 4.1.1), so no hole can hide a cycle
# of it (Nyquist); or GAP_FACTOR times a clock's own step where that is longer (a slow
# channel's regular samples are not holes).
MAX_GAP = 0.05  # [s]
# policies for a sample repeating the time of the one before (pandas' drop_duplicates words)
DUPLICATES = ("drop-exact", "keep-first", "keep-last", "error")
MAX_UPSAMPLING = 100  # [-] record step / resample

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


@dataclass(frozen=True)
class Sampling:
    """How a record's time base is read: the spec's ``mission.profiles[]`` fields of the same names.

    duplicates: "drop-exact" drops a sample that repeats the time and every value of the one
    before it (counted), each value within ``tolerance``; one that repeats the time only is an
    error naming both rows; "keep-first" and "keep-last" keep the first or the last of the
    samples at one time whatever their values; "error" refuses any repeated time. tolerance:
    role -> the largest difference [SI unit of the role] drop-exact takes for the same value
    (absolute); relative [-]: or a share of the range (max - min) of the role's values read
    so far, the pair included. jitter [-]: the largest deviation of a step from the
    record's step, as a share of it, taken as uniform sampling (without resample).
    resample [s]: interpolate every channel onto t0 + k resample; the record's steps may then
    vary, up to max_gap [s] (default MAX_GAP, or GAP_FACTOR times a clock's own step where
    longer). multirate: role -> the time column of a channel sampled on its own clock
    (columns.time itself for a channel left empty between its samples), interpolated onto
    the record's grid (emaspec.profile.readers.align).
    """

    duplicates: str = "drop-exact"
    tolerance: tuple[tuple[str, float], ...] = field(default=())
    relative: float | None = None
    jitter: float = JITTER
    resample: float | None = None
    max_gap: float | None = None
    multirate: tuple[tuple[str, str], ...] = field(default=())


@dataclass(frozen=True, eq=False)
class Profile:
    """A checked mission profile in SI units. Arrays are read-only; equality is identity.

    time [s] is strictly increasing with the uniform sample ``step`` [s]; position, load, q
    and alpha are float64 arrays in the SI units the caller's scale factors produce (e.g.
    position [m] or [rad], load [N] or [N m], q [Pa], alpha [rad]); phase is an array of str
    whose labels match LABEL_PATTERN (so its fixed width is at most MAX_LABEL characters).
    ``sha256`` is the hex digest of the file's bytes (of a record in segments, of their digests
    and names in order); ``resampled`` says whether the samples were interpolated onto a grid
    of step ``Sampling.resample``; ``stats`` what the read saw (emaspec.profile.readers.align
    .RecordStats: the measured jitter, duplicates dropped, segments, clocks).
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
    stats: object | None = None

    @property
    def samples(self) -> int:
        """Number of samples [-]."""
        return int(self.time.size)
