"""Writing outputs whole or not at all; resolving the paths a spec names, without surprises."""

from __future__ import annotations

import errno
import hashlib
import os
import tempfile
from pathlib import Path

from emaspec.errors import UsageError


def write_atomic(path: str | Path, text: str) -> None:
    """Write text (UTF-8, newlines as is) whole or not at all; see write_atomic_bytes."""
    write_atomic_bytes(path, text.encode("utf-8"))


def write_atomic_bytes(path: str | Path, data: bytes) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder, then rename.

    A reader never sees a half-written file, and a failure leaves the old file in place.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise UsageError(f"{path}: folder {folder} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    try:
        os.chmod(tmp, _mode_for(path))  # mkstemp makes 0600; keep what a plain write would give
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise UsageError(f"{path}: cannot write: {exc.strerror}") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _mode_for(path: Path) -> int:
    try:
        return path.stat().st_mode & 0o777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def sha256_of(path: str | Path) -> str:
    """The SHA-256 hex digest of a file's bytes (provenance of specs and profiles)."""
    try:
        with open(path, "rb") as handle:
            return hashlib.file_digest(handle, "sha256").hexdigest()
    except OSError as exc:
        raise UsageError(f"{path}: cannot read: {exc.strerror}") from None


class PathProblem(ValueError):
    """A path that cannot name a file: a NUL byte, a name too long, a symlink loop (the message says which)."""


def real_path(path: str | os.PathLike) -> Path:
    """``path`` with every symlink and ``..`` resolved (os.path.realpath), or PathProblem.

    A part of the path that does not exist stays as written (the caller reports the missing
    file); a NUL byte, a name too long for the system and a symlink loop are PathProblem, not
    the ValueError, OSError or RuntimeError that Path.resolve() would raise.
    """
    text = os.fspath(path)
    if "\0" in str(text):
        raise PathProblem("the path contains a NUL byte")
    try:
        # strict: a loop raises ELOOP instead of being returned half-resolved
        return Path(os.path.realpath(text, strict=True))
    except FileNotFoundError:
        pass
    except OSError as exc:
        raise PathProblem(_path_reason(exc)) from None
    resolved = Path(os.path.realpath(text))
    # a missing part stays unresolved; what the system would refuse to open is refused here
    if len(os.fsencode(resolved)) >= _PATH_MAX or any(len(os.fsencode(part)) > _NAME_MAX for part in resolved.parts):
        raise PathProblem(_path_reason(OSError(errno.ENAMETOOLONG, "")))
    return resolved


_PATH_MAX = 4096  # Linux's PATH_MAX and NAME_MAX; macOS has 1024 and 255, which the OS then enforces
_NAME_MAX = 255


def _path_reason(exc: OSError) -> str:
    if exc.errno == errno.ELOOP:
        return "symlink loop (a link that leads back to itself)"
    if exc.errno == errno.ENAMETOOLONG:
        return "the path is too long for the system"
    if exc.errno == errno.ENOTDIR:
        return "a part of the path is not a folder"
    return f"cannot resolve the path: {exc.strerror}"


def is_within(path: Path, root: Path) -> bool:
    """Whether the real ``path`` lies inside the real folder ``root`` (both from real_path)."""
    return path == root or path.is_relative_to(root)
