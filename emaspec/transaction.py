"""Writing a set of files as one transaction: after it, every file is the new one or every file the old.

``render`` writes every output of every spec and format this way (documents, figures, test
profiles), so that a failure at any point, or a kill, never leaves a mix of the old and the
new outputs.

1. Each new file is written to a hidden temporary file beside its target and flushed to
   disk (``.<name>.emaspec-<tx>.tmp``, ``<tx>`` 16 random hex digits); an existing target is
   kept as a hard link (``.<name>.emaspec-<tx>.old``). A failure here removes them: nothing
   visible changed. A name too long for that pattern is shortened (fileio.short_name).
2. In every folder the transaction writes to, the journal ``.emaspec-<tx>.journal`` (the
   renames in that folder) is written whole: from then on the transaction is committed.
3. Each temporary file is renamed over its target. A failure here (an error, an interrupt)
   puts the old files back and removes the new ones that had no old one.
4. The journals and the kept old files are removed.

A process killed during step 3 (it lasts the few renames) leaves its journals: ``recover``,
which every transaction runs first on its folders, finishes the renames, so the folder then
holds the new set. Killed before step 2, only hidden temporary files remain, and ``recover``
removes them. One transaction at a time in a folder (two renders into one folder at once
are not supported). A transaction over several folders commits folder by folder: killed in
the instant between two journals' writes, the folders with a journal get the new set.

**A journal is obeyed only when it proves this user's emaspec wrote it.** An output folder
is often in a checked-out tree, where anyone with a commit can place a file named like a
journal. A journal is ``{"format": "emaspec-transaction-2", "tx": <tx>, "entries": [{"target":
<name>, "tmp": [device, inode, ctime ns, size], "old": [device, inode] or null}, ...]}``. It
is obeyed only if it is a regular file (not a symlink, a FIFO, a folder) of at most 1 MiB,
owned by the user, with one link, of that form, with the id of its own name; if every
target is a file of the journal's folder by its bare name (no ``/``, no ``..``, no absolute
path) and a regular file or missing; and if every temporary and kept file it names (their
names derived from the target and the id, never read from the journal) is a regular file of
the user with the device, inode, change time and size recorded when it was written. A
change time cannot be set by hand and an inode is given at checkout, so a committed or
copied journal never matches. A journal none of whose files is left proves nothing and is
refused too (a process killed in the instant after its last rename leaves one: delete it).
Recovery then renames, in that folder only, those temporary files over their targets and
removes the kept old files and the journal.

Anything else is refused whole and left alone, journal and files: ``recover`` reports it
(``Recovery.refused``, one line a journal) and ``render`` prints it as a warning and goes on.
Not an error: the render writes its own complete set under a fresh id, and a committed file
must not be able to stop every later render into the folder. A leftover of a transaction with no
journal is removed only when it is a regular file of the user with the transaction's
pattern (one link for a ``.tmp``); a symlink, a folder or another user's file of that name
is left alone, never followed.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import stat
from dataclasses import dataclass, field
from pathlib import Path

from emaspec.errors import UsageError
from emaspec.fileio import mode_for, short_name

_JOURNAL = re.compile(r"\.emaspec-([0-9a-f]{16})\.journal", re.DOTALL)
_LEFTOVER = re.compile(r"\..+\.emaspec-([0-9a-f]{16})\.(tmp|old)|\.emaspec-([0-9a-f]{16})\.journal\.tmp", re.DOTALL)
_FORMAT = "emaspec-transaction-2"
_JOURNAL_MAX = 1 << 20  # bytes; a render's journal is a few hundred bytes a file
_ENTRIES_MAX = 10_000
_ROOM = len("..emaspec-") + 16 + len(".tmp")  # what the hidden name adds to the target's


def hidden_name(name: str, tx: str, kind: str) -> str:
    """The hidden name of transaction ``tx`` beside the file ``name``: ``.<name>.emaspec-<tx>.<kind>``.

    ``kind`` is ``tmp`` (the new file) or ``old`` (the kept one). The name is shortened the same
    way every time when the whole would not fit NAME_MAX, so recovery finds it from the journal.
    """
    return f".{short_name(name, _ROOM)}.emaspec-{tx}.{kind}"


@dataclass
class Recovery:
    """What ``recover`` did in a folder: the targets it completed, the journals it refused (one line each)."""

    done: list[Path] = field(default_factory=list)
    refused: list[str] = field(default_factory=list)


@dataclass
class Written:
    """What ``write_files`` wrote, and the journals found in its folders that it refused (left alone)."""

    targets: list[Path] = field(default_factory=list)
    refused: list[str] = field(default_factory=list)


class _Refused(Exception):
    """Why a journal is not obeyed (the message completes "<journal>: ...")."""


def _fsync_folder(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _write_synced(path: Path, data: bytes, mode: int) -> list[int]:
    """Write a new file (never an existing one, never through a symlink); its [device, inode, ctime ns, size]."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, mode)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
            status = os.fstat(handle.fileno())
    except BaseException:
        path.unlink(missing_ok=True)
        raise
    return [status.st_dev, status.st_ino, status.st_ctime_ns, status.st_size]


def _keep_old(target: Path, old: Path) -> list[int] | None:
    """Keep the current target as ``old`` (a hard link, else a copy): its [device, inode]; None without a target."""
    if not target.exists():
        return None
    try:
        os.link(target, old)
    except OSError:
        import shutil

        shutil.copy2(target, old)
    status = os.lstat(old)
    return [status.st_dev, status.st_ino]


def recover(folder: Path) -> Recovery:
    """Finish what a killed transaction of this user left in ``folder``; remove its leftovers.

    Only what the module docstring says proves itself is touched; every other journal is
    left alone and named in ``Recovery.refused``.
    """
    folder = Path(folder)
    recovery = Recovery()
    try:
        names = sorted(os.listdir(folder))
    except OSError:
        return recovery
    journals = {m.group(1): n for n in names if (m := _JOURNAL.fullmatch(n))}
    for tx, name in journals.items():
        try:
            entries = _read_journal(folder, name, tx)
            recovery.done += _finish(folder, name, tx, entries)
        except _Refused as why:
            recovery.refused.append(f"{folder / name}: {why}; left alone, with the files it names")
    for n in names:
        m = _LEFTOVER.fullmatch(n)
        if m and (m.group(1) or m.group(3)) not in journals:
            _remove_leftover(folder / n, one_link=m.group(2) != "old")
    return recovery


def _read_journal(folder: Path, name: str, tx: str) -> list[dict]:
    """The entries of the journal ``folder/name`` if it proves itself (module docstring), else _Refused."""
    path = folder / name
    try:
        status = os.lstat(path)
    except OSError as exc:
        raise _Refused(f"cannot be read ({exc.strerror})") from None
    _owned_regular_file(status, "the journal")
    if status.st_size > _JOURNAL_MAX:
        raise _Refused(f"is {status.st_size} bytes, more than a journal's {_JOURNAL_MAX}")
    try:
        # O_NOFOLLOW and O_NONBLOCK: a node swapped in since the lstat is never followed, a FIFO never waited on
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError as exc:
        raise _Refused(f"cannot be read ({exc.strerror})") from None
    with os.fdopen(fd, "rb") as handle:
        opened = os.fstat(handle.fileno())
        if (opened.st_dev, opened.st_ino) != (status.st_dev, status.st_ino):
            raise _Refused("changed while it was read")
        data = handle.read(_JOURNAL_MAX + 1)
    try:
        journal = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError):  # RecursionError: "[[[[..." nested deeper than Python
        raise _Refused("is not a journal (not JSON)") from None
    if not isinstance(journal, dict) or journal.get("format") != _FORMAT:
        raise _Refused(f"is not a journal (no format {_FORMAT!r})")
    if journal.get("tx") != tx or set(journal) != {"format", "tx", "entries"}:
        raise _Refused("is not a journal of the transaction its name gives")
    entries = journal["entries"]
    if not isinstance(entries, list) or not 0 < len(entries) <= _ENTRIES_MAX:
        raise _Refused(f"its entries are not a list of 1 to {_ENTRIES_MAX}")
    seen: set[str] = set()
    proofs = 0
    for entry in entries:
        target = _entry_target(entry)
        if target in seen:
            raise _Refused(f"names {target!r} twice")
        seen.add(target)
        proofs += _proves_itself(folder, tx, entry)
    if not proofs:
        raise _Refused("names no file its transaction left (nothing proves emaspec wrote it)")
    return entries


def _entry_target(entry) -> str:
    """The target's bare name of a well-formed entry, else _Refused."""
    if not isinstance(entry, dict) or set(entry) != {"target", "tmp", "old"}:
        raise _Refused("has an entry that is not {target, tmp, old}")
    target = entry["target"]
    if (
        not isinstance(target, str)
        or target in ("", ".", "..")
        or "/" in target
        or "\0" in target
        or (os.altsep and os.altsep in target)
        or len(os.fsencode(target)) > 255
        or _JOURNAL.fullmatch(target)
        or _LEFTOVER.fullmatch(target)
    ):
        raise _Refused(f"names {str(target)[:80]!r}, not a file of its own folder")
    tmp, old = entry["tmp"], entry["old"]
    if not _ints(tmp, 4) or not (old is None or _ints(old, 2)):
        raise _Refused(f"records no identity of the files for {target!r}")
    return target


def _ints(value, n: int) -> bool:
    return isinstance(value, list) and len(value) == n and all(type(x) is int and x >= 0 for x in value)


def _proves_itself(folder: Path, tx: str, entry: dict) -> int:
    """How many of the entry's files are there, each the one its transaction wrote; _Refused if one is not."""
    target = entry["target"]
    tmp = folder / hidden_name(target, tx, "tmp")
    try:
        status = os.lstat(tmp)
    except FileNotFoundError:
        status = None  # renamed already
    except OSError as exc:
        raise _Refused(f"{tmp.name}: cannot be read ({exc.strerror})") from None
    if status is not None:
        _owned_regular_file(status, tmp.name)
        if [status.st_dev, status.st_ino, status.st_ctime_ns, status.st_size] != entry["tmp"]:
            raise _Refused(f"{tmp.name} is not the file its transaction wrote (device, inode, change time, size)")
        try:
            kind = stat.S_IFMT(os.lstat(folder / target).st_mode)
        except FileNotFoundError:
            kind = stat.S_IFREG
        except OSError as exc:
            raise _Refused(f"{target}: cannot be read ({exc.strerror})") from None
        if kind != stat.S_IFREG:
            raise _Refused(f"{target} is not a regular file (render replaces nothing else)")
    proofs = status is not None
    if entry["old"] is not None:
        old = folder / hidden_name(target, tx, "old")
        try:
            kept = os.lstat(old)
        except FileNotFoundError:
            return proofs
        except OSError as exc:
            raise _Refused(f"{old.name}: cannot be read ({exc.strerror})") from None
        _owned_regular_file(kept, old.name, one_link=False)
        if [kept.st_dev, kept.st_ino] != entry["old"]:
            raise _Refused(f"{old.name} is not the file its transaction kept (device, inode)")
        proofs += 1
    return proofs


def _owned_regular_file(status: os.stat_result, what: str, one_link: bool = True) -> None:
    if stat.S_ISLNK(status.st_mode):
        raise _Refused(f"{what} is a symlink")
    if not stat.S_ISREG(status.st_mode):
        raise _Refused(f"{what} is not a regular file")
    if status.st_uid != os.getuid():
        raise _Refused(f"{what} belongs to another user (uid {status.st_uid})")
    if one_link and status.st_nlink != 1:
        raise _Refused(f"{what} has other hard links")


def _finish(folder: Path, name: str, tx: str, entries: list[dict]) -> list[Path]:
    """The renames of a journal that proved itself, in ``folder`` only; then its old files and itself removed."""
    done: list[Path] = []
    try:
        for entry in entries:
            tmp = folder / hidden_name(entry["target"], tx, "tmp")
            if os.path.lexists(tmp):
                os.replace(tmp, folder / entry["target"])
                done.append(folder / entry["target"])
        _fsync_folder(folder)
        for entry in entries:
            if entry["old"] is not None:
                (folder / hidden_name(entry["target"], tx, "old")).unlink(missing_ok=True)
        (folder / name).unlink(missing_ok=True)
    except OSError as exc:
        raise _Refused(f"could not be finished ({exc.strerror})") from None
    return done


def _remove_leftover(path: Path, one_link: bool) -> None:
    """Remove a hidden file of a transaction killed before its commit, if it is one this user's emaspec made."""
    try:
        _owned_regular_file(os.lstat(path), path.name, one_link)
        path.unlink()
    except (OSError, _Refused):
        pass  # not ours, or gone: left alone


def write_files(files: dict[Path, bytes]) -> Written:
    """Write every file of ``files`` (path -> bytes) or none; see the module docstring. Folders must exist.

    Raises UsageError when a target is not a regular file (a folder, a symlink, a device: it is
    refused, never replaced) or a file cannot be written; the old files are then untouched.
    The journals of other transactions found in the folders and refused are in ``refused``.
    """
    targets = [Path(p) for p in files]
    for target in targets:
        if target.is_symlink() or (target.exists() and not target.is_file()):
            what = "a symlink" if target.is_symlink() else "not a regular file"
            raise UsageError(f"{target}: is {what}; render writes regular files only and replaces nothing else")
        if not target.parent.is_dir():
            raise UsageError(f"{target}: folder {target.parent} does not exist")
    folders = sorted({t.parent for t in targets})
    written = Written(targets=targets)
    for folder in folders:
        written.refused += recover(folder).refused
    tx = secrets.token_hex(8)
    entries: list[tuple[Path, dict]] = []  # (folder, journal entry)
    try:
        for target, data in zip(targets, files.values(), strict=True):
            entry = {"target": target.name, "tmp": None, "old": None}
            entries.append((target.parent, entry))
            entry["tmp"] = _write_synced(target.parent / hidden_name(target.name, tx, "tmp"), data, mode_for(target))
            entry["old"] = _keep_old(target, target.parent / hidden_name(target.name, tx, "old"))
        for folder in folders:
            mine = [e for f, e in entries if f == folder]
            journal = json.dumps({"format": _FORMAT, "tx": tx, "entries": mine}, indent=1).encode("utf-8")
            staged = folder / f".emaspec-{tx}.journal.tmp"
            _write_synced(staged, journal, 0o600)
            os.replace(staged, folder / f".emaspec-{tx}.journal")
            _fsync_folder(folder)
    except OSError as exc:
        _discard(entries, folders, tx)
        raise UsageError(f"cannot write the outputs: {exc.filename or ''}: {exc.strerror}") from None
    except BaseException:
        _discard(entries, folders, tx)
        raise
    renamed: list[tuple[Path, dict]] = []
    try:
        for folder, entry in entries:
            os.replace(folder / hidden_name(entry["target"], tx, "tmp"), folder / entry["target"])
            renamed.append((folder, entry))
        for folder in folders:
            _fsync_folder(folder)
    except BaseException as exc:
        _roll_back(renamed, entries, folders, tx)
        if isinstance(exc, OSError):
            raise UsageError(f"cannot write the outputs: {exc.filename or ''}: {exc.strerror}") from None
        raise
    _discard(entries, folders, tx)
    return written


def _discard(entries: list[tuple[Path, dict]], folders: list[Path], tx: str) -> None:
    """Remove the hidden files of this transaction (its own names only: each was created with O_EXCL)."""
    for folder, entry in entries:
        if entry["tmp"] is not None:
            (folder / hidden_name(entry["target"], tx, "tmp")).unlink(missing_ok=True)
        if entry["old"] is not None:
            (folder / hidden_name(entry["target"], tx, "old")).unlink(missing_ok=True)
    for folder in folders:
        (folder / f".emaspec-{tx}.journal").unlink(missing_ok=True)
        (folder / f".emaspec-{tx}.journal.tmp").unlink(missing_ok=True)


def _roll_back(
    renamed: list[tuple[Path, dict]], entries: list[tuple[Path, dict]], folders: list[Path], tx: str
) -> None:
    """Put the old files back (or remove the new ones that had none), then forget the transaction."""
    for folder, entry in renamed:
        target = folder / entry["target"]
        if entry["old"] is not None:
            os.replace(folder / hidden_name(entry["target"], tx, "old"), target)
        else:
            target.unlink(missing_ok=True)
    _discard(entries, folders, tx)
