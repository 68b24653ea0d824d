"""Writing outputs whole or not at all; resolving the paths a spec names, without surprises."""

from __future__ import annotations

import errno
import hashlib
import os
import stat
import tempfile
from pathlib import Path

from emaspec.errors import UsageError


def as_paths(paths) -> list[Path]:
    """The paths a library entry point was given: one ``str`` or ``os.PathLike`` is one path (never the
    characters of a string), else each item of the iterable (``str`` or ``os.PathLike``) is one."""
    if isinstance(paths, (str, bytes, os.PathLike)):
        paths = [paths]
    return [Path(os.fsdecode(p)) if isinstance(p, bytes) else Path(p) for p in paths]


def write_atomic(path: str | Path, text: str, allow_outside: bool | None = None) -> None:
    """Write text (UTF-8, newlines as is) whole or not at all; see write_atomic_bytes."""
    write_atomic_bytes(path, text.encode("utf-8"), allow_outside)


def write_atomic_bytes(path: str | Path, data: bytes, allow_outside: bool | None = None) -> None:
    """Write ``data`` to ``path`` whole or not at all: a temporary file beside it, then a rename.

    A reader never sees a half-written file, and a failure leaves the old file in place.
    What is not a regular file is never replaced by one: a character device or a FIFO
    (``-o /dev/stdout``, a pipe) is written through; a symlink keeps pointing where it
    did, the file it names being replaced atomically; a folder, a socket or a block device
    is refused. Missing parent folders are created. A path in the working tree that a
    symlink leads out of it is refused unless ``allow_outside`` (refuse_leaving_tree).
    """
    path = Path(path)
    refuse_leaving_tree(path, allow_outside)
    try:
        status = os.stat(path)  # follows a symlink: what the path leads to
    except FileNotFoundError:
        status = None
    except OSError as exc:
        raise UsageError(f"{path}: cannot write: {exc.strerror}") from None
    if status is not None and not stat.S_ISREG(status.st_mode):
        _write_through(path, status.st_mode, data)
        return
    target = _resolved_link(path) if path.is_symlink() else path
    folder = target.parent if str(target.parent) else Path(".")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{path}: cannot create the folder {folder}: {exc.strerror}") from None
    tmp = None
    try:
        # mkstemp adds 8 random characters: the hidden name fits NAME_MAX whenever the output's name does
        stem = short_name(target.name, len("..") + 8 + len(".tmp"))
        fd, tmp = tempfile.mkstemp(prefix=f".{stem}.", suffix=".tmp", dir=folder)
        os.chmod(tmp, mode_for(target))  # mkstemp makes 0600; keep what a plain write would give
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.replace(tmp, target)
    except OSError as exc:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise UsageError(f"{path}: cannot write: {exc.strerror or exc}") from None
    except BaseException:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise


def refuse_leaving_tree(path: str | Path | None, allow_outside: bool | None = None) -> None:
    """UsageError when a symlink in the working tree leads ``path`` out of it.

    The working tree is the current folder's real path. A committed symlink
    (``docs/report.sarif -> ../victim/bashrc``, or a linked ``docs/``) must not choose which
    file outside the tree an output replaces: the path is walked a part at a time, each
    symlink met resolved, and one that lies in the tree and leads out of it is refused,
    however the path is written (relative, absolute, through a link to the tree itself). A
    link that stays in the tree is followed; a path outside the tree without such a link
    (``-o /tmp/report.sarif``, ``-o /dev/stdout``) is the user's own choice. ``allow_outside``
    True lets it through (``--allow-outside``); None means the command has no such option (the
    message then does not offer it). No path (stdout) is nothing to check.
    """
    if allow_outside or path is None:
        return
    try:
        tree = real_path(os.getcwd())
        link = _link_out_of(Path(os.getcwd()) / path, tree)  # not normalised: a link before a .. counts
        if link is None:
            return
        real = real_path(path)
    except (PathProblem, OSError):
        return  # the writer reports what cannot be written
    offer = ", or give --allow-outside" if allow_outside is False else ""
    raise UsageError(
        f"{path}: a symlink leads it out of the working tree {tree} ({link[0]} -> {link[1]}): refused (a link"
        f" in the tree must not choose what emaspec overwrites); name {real} itself{offer}"
    )


def _link_out_of(path: Path, tree: Path) -> tuple[Path, Path] | None:
    """The first symlink along ``path`` (absolute) that lies in ``tree`` and leads out of it, with where it leads."""
    current = Path(path.anchor)
    for part in path.parts[1:]:
        if part == "..":
            current = current.parent  # current is resolved: ".." as the system takes it
            continue
        step = current / part
        if not os.path.islink(step):
            current = step
            continue
        target = real_path(step)
        if is_within(current, tree) and not is_within(target, tree):
            return step, target
        current = target
    return None


def _write_through(path: Path, mode: int, data: bytes) -> None:
    """A character device or a FIFO is written in place (a rename would replace the node)."""
    if stat.S_ISDIR(mode):
        raise UsageError(f"{path}: cannot write: is a folder, not a file")
    if not (stat.S_ISCHR(mode) or stat.S_ISFIFO(mode)):
        kind = "a socket" if stat.S_ISSOCK(mode) else "a block device" if stat.S_ISBLK(mode) else "not a file"
        raise UsageError(f"{path}: cannot write: is {kind}; write the output to a file, a pipe or a terminal")
    try:
        with open(path, "wb", buffering=0) as handle:
            view = memoryview(data)
            while view:
                view = view[handle.write(view) :]
    except OSError as exc:
        raise UsageError(f"{path}: cannot write: {exc.strerror or exc}") from None


def _resolved_link(path: Path) -> Path:
    """The file a symlink leads to (through every link), which is written instead of the link."""
    try:
        return real_path(path)
    except PathProblem as exc:
        raise UsageError(f"{path}: cannot write: {exc}") from None


def short_name(name: str, room: int) -> str:
    """``name``, or a shortened ``<start of name>~<8 hex of its SHA-256>``, so that ``room`` more bytes fit NAME_MAX.

    A hidden temporary name (``.<name>.emaspec-<tx>.tmp``) is up to 30 bytes longer than its
    output's: an output name of 226 to 255 bytes, which the system accepts, would fail with
    "File name too long" on its temporary name. The shortened form keeps the name
    recognisable, and is the same for the same name (a recovery finds it again); the digest
    keeps two long names that start alike apart.
    """
    raw = os.fsencode(name)
    if len(raw) + room <= _NAME_MAX:
        return name
    digest = hashlib.sha256(raw).hexdigest()[:8]
    keep = max(_NAME_MAX - room - len(digest) - 1, 1)
    start = raw[:keep]
    while start and (start[-1] & 0xC0) == 0x80:  # no UTF-8 character cut in two
        start = start[:-1]
    if start and start[-1] >= 0xC0:
        start = start[:-1]
    return f"{os.fsdecode(start)}~{digest}"


def mode_for(path: Path) -> int:
    """The permission bits a file written at ``path`` gets: the current file's, else 0666 less the umask."""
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


def refuse_overwriting(outputs, inputs) -> None:
    """UsageError when an output would land on an input of the run (a spec, a profile, a configuration).

    Compared after resolving symlinks and ``..`` (real_path), and by device and inode, so a
    hard link or a second name of the same file is caught too. Outputs that are devices or
    FIFOs (``/dev/stdout``) are written through, never replaced, and are not compared.
    """
    seen: dict[object, Path] = {}
    for item in inputs:
        for key in _identities(Path(item)):
            seen.setdefault(key, Path(item))
    for out in outputs:
        out = Path(out)
        try:
            if not stat.S_ISREG(os.stat(out).st_mode):
                continue
        except OSError:
            pass
        clash = next((seen[key] for key in _identities(out) if key in seen), None)
        if clash is not None:
            same = "" if str(clash) == str(out) else f" ({clash})"
            raise UsageError(f"{out}: is an input of this run{same}; write the output elsewhere")


def _identities(path: Path) -> list[object]:
    keys: list[object] = []
    try:
        keys.append(real_path(path))
    except PathProblem:
        return keys
    try:
        status = os.stat(path)
        keys.append((status.st_dev, status.st_ino))
    except OSError:
        pass
    return keys
