"""Read: a recorded flight's columns, scaled to SI and checked, chunk by chunk (emaspec.profile.record)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from emaspec.profile.readers import RecordStream
from emaspec.profile.record import record_stream
from emaspec.spec.model import ProfileRef, Spec


def raw_chunks(
    spec: Spec,
    ref: ProfileRef,
    folder: Path,
    chunk_rows: int,
    allow_outside: bool = False,
    name: str | Sequence[str] | None = None,
) -> RecordStream:
    """Scaled columns role -> array, ``chunk_rows`` rows at a time, on the record's uniform grid.

    ``name`` is the flight's file, or its segments in order, from ``folder`` (default the
    profile's one flight). The data must come from inside ``folder`` (the spec's), links and
    symlinks resolved, unless ``allow_outside``. The stream's ``step`` is the grid's (the
    record's own step, or resample's), set before its first chunk; its ``stats`` say what the
    read saw (jitter, duplicates dropped, segments) once it is read through.
    """
    return record_stream(spec, ref, folder, name, chunk_rows, allow_outside)
