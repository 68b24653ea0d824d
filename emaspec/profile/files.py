"""The data files a spec's mission names: one file a profile, many flights (a fleet), or segments.

A profile's ``file`` may be a glob pattern (``flights/*.parquet``), and ``files`` a list of
names or patterns, each with its own ``count`` or the profile's: every file one flight of
its own (reduced on its own, the results merged; never joined). ``segments`` (of the
profile, or of one entry of ``files``) are the files of one flight, joined in order into
one record. Every pattern is matched in the spec's folder (``**`` for sub-folders) and its
matches taken in sorted order, so the files of a profile, and every result computed from
them, do not depend on the order the file system lists them in.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from emaspec.spec.model import ProfileRef, Spec

PATTERN_CHARS = frozenset("*?[")


@dataclass(frozen=True)
class DataFile:
    """One flight of a profile: ``name`` as written or matched (from the spec's folder), its count over the life.

    ``index`` is the profile's place in ``mission.profiles``, ``path`` the spec path that names
    it (for located findings), ``pattern`` the pattern it matched (None for a plain name). A
    flight in segments has them in ``segments`` ((name, spec path, pattern) each, in order)
    and is named by their names joined with " + ".
    """

    index: int
    name: str
    count: int
    path: tuple
    pattern: str | None = None
    segments: tuple[tuple[str, tuple, str | None], ...] = ()

    @property
    def parts(self) -> tuple[tuple[str, tuple, str | None], ...]:
        """(name, spec path, pattern) of each file of the flight, in order."""
        return self.segments or ((self.name, self.path, self.pattern),)

    @property
    def names(self) -> tuple[str, ...]:
        """The files of the flight in order: its one file, or its segments."""
        return tuple(part[0] for part in self.parts)


def is_pattern(name: str) -> bool:
    return any(c in PATTERN_CHARS for c in name)


def profile_entries(ref: ProfileRef, index: int) -> list[tuple[str, int, tuple]]:
    """(name or pattern, count, spec path) of every file name as the profile writes them (segments each)."""
    base = ("mission", "profiles", index)
    if ref.segments is not None:
        return [(name, ref.count, (*base, "segments", k)) for k, name in enumerate(ref.segments)]
    if ref.files is None:
        return [(ref.file, ref.count, (*base, "file"))]
    out = []
    for j, f in enumerate(ref.files):
        count = f.count if f.count is not None else ref.count
        if f.segments is None:
            out.append((f.file, count, (*base, "files", j, "file")))
        else:
            out += [(name, count, (*base, "files", j, "segments", k)) for k, name in enumerate(f.segments)]
    return out


def matches(folder: Path, pattern: str) -> list[str]:
    """The files a pattern matches in ``folder``, sorted, as names relative to it (none for a bad pattern)."""
    try:
        found = [p for p in Path(folder).glob(pattern) if p.is_file()]
    except (ValueError, NotImplementedError, OSError):  # an absolute or malformed pattern matches nothing here
        return []
    return sorted(p.relative_to(folder).as_posix() for p in found)


def profile_files(ref: ProfileRef, index: int, folder: Path) -> list[DataFile]:
    """Every flight of one profile, patterns expanded, sorted by name (the order they are listed in does
    not matter); a pattern that matches nothing gives none, a file named twice is there twice
    (emaspec.checks says so). The segments of a flight keep their order (a pattern's matches in
    name order); a flight none of whose segments exists gives none."""
    base = ("mission", "profiles", index)
    if ref.segments is not None:
        return _segmented(index, ref.segments, ref.count, (*base, "segments"), folder)
    out: list[DataFile] = []
    flights = [(ref.file, None, ref.count, (*base, "file"))] if ref.files is None else []
    for j, f in enumerate(ref.files or ()):
        count = f.count if f.count is not None else ref.count
        flights.append((f.file, f.segments, count, (*base, "files", j, "file" if f.segments is None else "segments")))
    for name, segments, count, path in flights:
        if segments is not None:
            out += _segmented(index, segments, count, path, folder)
        elif is_pattern(name):
            out += [DataFile(index, m, count, path, name) for m in matches(folder, name)]
        else:
            out.append(DataFile(index, name, count, path))
    return sorted(out, key=lambda f: f.name)


def _segmented(index: int, names: list[str], count: int, path: tuple, folder: Path) -> list[DataFile]:
    """One flight of segments (its patterns expanded in place), or none if no segment is found."""
    parts = []
    for k, name in enumerate(names):
        if is_pattern(name):
            parts += [(m, (*path, k), name) for m in matches(folder, name)]
        else:
            parts.append((name, (*path, k), None))
    if not parts:
        return []
    return [DataFile(index, " + ".join(p[0] for p in parts), count, path, None, tuple(parts))]


def mission_files(spec: Spec, folder: Path) -> list[DataFile]:
    """Every data file of the spec's mission, profile by profile."""
    mission = spec.mission
    return [f for i, ref in enumerate(mission.profiles if mission else ()) for f in profile_files(ref, i, folder)]
