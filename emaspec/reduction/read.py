"""Read: a recorded profile's columns, scaled to SI, chunk by chunk (a resampled record whole, then sliced)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from emaspec.profile.columns import column_map, column_scales
from emaspec.profile.readers import iter_chunks, read_profile
from emaspec.spec.model import ProfileRef, Spec


def raw_chunks(
    spec: Spec, ref: ProfileRef, folder: Path, chunk_rows: int, allow_outside: bool = False
) -> Iterator[dict]:
    """Scaled columns role -> array, ``chunk_rows`` rows at a time, checked by the readers.

    The data must come from inside ``folder`` (the spec's), links and symlinks resolved,
    unless ``allow_outside``.
    """
    path = folder / ref.file
    scales = column_scales(spec, ref)
    columns = column_map(ref)
    root = None if allow_outside else folder
    if ref.resample is None:
        yield from iter_chunks(path, columns, scales, chunk_rows, root=root)
        return
    p = read_profile(path, columns, scales, resample_step=ref.resample, root=root)
    whole = {"time": p.time, "position": p.position, "load": p.load, "q": p.q, "alpha": p.alpha, "phase": p.phase}
    whole = {k: v for k, v in whole.items() if v is not None and k in columns}
    for i in range(0, p.samples, chunk_rows):
        yield {k: v[i : i + chunk_rows] for k, v in whole.items()}
