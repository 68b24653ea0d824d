"""A profile's record as the spec says to read it: its file (or segments), columns, units and time base.

The one place the spec's ``mission.profiles[]`` fields become the readers' arguments, so that
``check --deep`` and ``reduce`` read a record the same way: the column map and the factors
to SI (emaspec.profile.columns), the time base (duplicates, jitter, resample, max_gap,
multirate: emaspec.profile.readers.Sampling) and the files of one flight (its one file, or
its segments joined in order; emaspec.profile.files).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from emaspec.profile.columns import column_map, column_scales
from emaspec.profile.readers import CHUNK_ROWS, RecordStream, Sampling, iter_chunks
from emaspec.spec.model import ProfileRef, Spec


def sampling_of(ref: ProfileRef, scales: dict[str, float] | None = None) -> Sampling:
    """The readers' Sampling of a profile's fields; ``scales`` (role -> factor to SI, column_scales)
    carry duplicate_tolerance's absolute values from the columns' units to SI."""
    multirate = ref.multirate.model_dump() if ref.multirate is not None else {}
    tol = ref.duplicate_tolerance
    absolute = {} if tol is None else {k: v for k, v in tol.model_dump().items() if k != "relative" and v is not None}
    return Sampling(
        duplicates=ref.duplicates,
        tolerance=tuple((role, v * abs((scales or {}).get(role, 1.0))) for role, v in sorted(absolute.items())),
        relative=tol.relative if tol is not None else None,
        jitter=ref.jitter,
        resample=ref.resample,
        max_gap=ref.max_gap,
        multirate=tuple((role, time) for role, time in multirate.items() if time is not None),
    )


def flight_names(ref: ProfileRef, folder: Path) -> tuple[str, ...]:
    """The files of a profile's one flight, from ``folder``: its file, or its segments in order."""
    if ref.file is not None:
        return (ref.file,)
    from emaspec.profile.files import profile_files

    flights = profile_files(ref, 0, folder)
    return flights[0].names if flights else tuple(ref.segments or ())


def record_stream(
    spec: Spec,
    ref: ProfileRef,
    folder: Path,
    names: Sequence[str] | str | None = None,
    chunk_rows: int | None = None,
    allow_outside: bool = False,
) -> RecordStream:
    """One flight's record, scaled to SI and checked chunk by chunk (emaspec.profile.readers.iter_chunks).

    ``names``: the flight's file, or its segments in order, from ``folder`` (default the
    profile's one flight); ``chunk_rows`` default CHUNK_ROWS. The data must come from inside
    ``folder`` (the spec's), links and symlinks resolved, unless ``allow_outside``.
    """
    names = flight_names(ref, folder) if names is None else (names,) if isinstance(names, str) else tuple(names)
    paths = [folder / name for name in names]
    root = None if allow_outside else folder
    rows = CHUNK_ROWS if chunk_rows is None else chunk_rows
    scales = column_scales(spec, ref)
    return iter_chunks(paths, column_map(ref), scales, rows, sampling_of(ref, scales), root)
