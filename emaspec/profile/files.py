"""The data files a spec's mission names: one file a profile, or many flights (a list, glob patterns).

A profile's ``file`` may be a glob pattern (``flights/*.parquet``), and ``files`` a list of
names or patterns, each with its own ``count`` or the profile's. Every pattern is matched
in the spec's folder (``**`` for sub-folders) and its matches taken in sorted order, so the
files of a profile, and every result computed from them, do not depend on the order the
file system lists them in.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from emaspec.spec.model import ProfileRef, Spec

PATTERN_CHARS = frozenset("*?[")


@dataclass(frozen=True)
class DataFile:
    """One file of a profile: ``name`` as written or matched (from the spec's folder), its count over the life.

    ``index`` is the profile's place in ``mission.profiles``, ``path`` the spec path that names
    it (for located findings), ``pattern`` the pattern it matched (None for a plain name).
    """

    index: int
    name: str
    count: int
    path: tuple
    pattern: str | None = None


def is_pattern(name: str) -> bool:
    return any(c in PATTERN_CHARS for c in name)


def profile_entries(ref: ProfileRef, index: int) -> list[tuple[str, int, tuple]]:
    """(name or pattern, count, spec path) as the profile writes them."""
    base = ("mission", "profiles", index)
    if ref.files is None:
        return [(ref.file, ref.count, (*base, "file"))]
    return [
        (f.file, f.count if f.count is not None else ref.count, (*base, "files", j, "file"))
        for j, f in enumerate(ref.files)
    ]


def matches(folder: Path, pattern: str) -> list[str]:
    """The files a pattern matches in ``folder``, sorted, as names relative to it (none for a bad pattern)."""
    try:
        found = [p for p in Path(folder).glob(pattern) if p.is_file()]
    except (ValueError, NotImplementedError, OSError):  # an absolute or malformed pattern matches nothing here
        return []
    return sorted(p.relative_to(folder).as_posix() for p in found)


def profile_files(ref: ProfileRef, index: int, folder: Path) -> list[DataFile]:
    """Every file of one profile, patterns expanded, sorted by name (the order they are listed in does
    not matter); a pattern that matches nothing gives none, a file named twice is there twice
    (emaspec.checks says so)."""
    out: list[DataFile] = []
    for name, count, path in profile_entries(ref, index):
        if is_pattern(name):
            out += [DataFile(index, m, count, path, name) for m in matches(folder, name)]
        else:
            out.append(DataFile(index, name, count, path))
    return sorted(out, key=lambda f: f.name)


def mission_files(spec: Spec, folder: Path) -> list[DataFile]:
    """Every data file of the spec's mission, profile by profile."""
    mission = spec.mission
    return [f for i, ref in enumerate(mission.profiles if mission else ()) for f in profile_files(ref, i, folder)]
