"""How many samples a profile file holds, estimated without reading it: the total of a progress bar.

Cheap by design (a few kB read a file): a CSV's size over the length of its first lines (a
gzip's from its trailer, the uncompressed size modulo 4 GiB, placed by the compression
ratio of its first block), a Parquet file's row count from its footer. Nothing else relies
on it: a bar whose estimate is off ends at the samples counted.
"""

from __future__ import annotations

import os
from pathlib import Path

_HEAD = 1 << 16  # bytes looked at: enough lines for a mean of their length


def estimated_rows(path: str | os.PathLike) -> int | None:
    """Data rows of the profile file at ``path``, estimated; None for a format (HDF5, MAT) or file it cannot say."""
    path = Path(path)
    name = path.name.lower()
    try:
        if name.endswith(".csv"):
            size = path.stat().st_size
            with path.open("rb") as f:
                head = f.read(_HEAD)
            return _rows(head, size)
        if name.endswith(".csv.gz"):
            return _gzip_rows(path)
        if name.endswith(".parquet"):
            return _parquet_rows(path)
    except (OSError, ValueError, EOFError):
        return None
    return None


def _rows(head: bytes, size: int) -> int | None:
    """Rows of a text of ``size`` bytes beginning with ``head``, its first line the header."""
    lines = head.split(b"\n")
    whole = lines[1:-1] if len(head) < size else [x for x in lines[1:] if x]
    if not whole:
        return 0 if len(head) >= size else None
    body = sum(len(x) + 1 for x in whole) / len(whole)
    return max(0, round((size - len(lines[0]) - 1) / body))


def _gzip_rows(path: Path) -> int | None:
    import zlib

    size = path.stat().st_size
    with path.open("rb") as f:
        compressed = f.read(_HEAD)
        f.seek(max(0, size - 4))
        trailer = f.read(4)
    if len(trailer) < 4:
        return None
    inflate = zlib.decompressobj(16 + zlib.MAX_WBITS)
    head = inflate.decompress(compressed, _HEAD)
    used = len(compressed) - len(inflate.unconsumed_tail) - len(inflate.unused_data)
    modulo = int.from_bytes(trailer, "little")  # ISIZE, RFC 1952: the input's size modulo 2**32
    if used <= 0 or not head:
        return None
    guess = size * len(head) / used
    wraps = max(0, round((guess - modulo) / 2**32))
    return _rows(head, modulo + wraps * 2**32)


def _parquet_rows(path: Path) -> int | None:
    try:
        import pyarrow.parquet
    except ImportError:
        return None
    return int(pyarrow.parquet.ParquetFile(path).metadata.num_rows)


def total_rows(names: list[str | os.PathLike], folder: str | os.PathLike) -> int | None:
    """The estimated rows of every file of ``names`` (from ``folder``): a file that cannot say counts
    as the mean of those that can; None when none can."""
    rows = [estimated_rows(Path(folder) / n) for n in names]
    known = [r for r in rows if r is not None]
    if not known:
        return None
    return sum(known) + round(sum(known) / len(known)) * (len(rows) - len(known))
