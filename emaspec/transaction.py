"""Writing a set of files as one transaction: after it, every file is the new one or every file the old.

``render`` writes every output of every spec and format this way (documents, figures, test
profiles), so that a failure at any point, or a kill, never leaves a mix of the old and the
new outputs.

1. Each new file is written to a hidden temporary file beside its target and flushed to
   disk (``.<name>.emaspec-<tx>.tmp``); an existing target is kept as a hard link
   (``.<name>.emaspec-<tx>.old``). A failure here removes them: nothing visible changed.
2. The journal ``.emaspec-<tx>.journal`` (the list of renames, in every folder the
   transaction writes to) is written whole: from then on the transaction is committed.
3. Each temporary file is renamed over its target. A failure here (an error, an interrupt)
   puts the old files back and removes the new ones that had no old one.
4. The journal and the kept old files are removed.

A process killed during step 3 (it lasts the few renames) leaves its journal: ``recover``,
which every transaction runs first on its folders, finishes the renames, so the folder then
holds the new set. Killed before step 2, only hidden temporary files remain, and ``recover``
removes them. One transaction at a time in a folder (two renders into one folder at once
are not supported).
"""

from __future__ import annotations

import json
import os
import re
import secrets
from pathlib import Path

from emaspec.errors import UsageError
from emaspec.fileio import mode_for

_JOURNAL = re.compile(r"\.emaspec-([0-9a-f]{16})\.journal")
_LEFTOVER = re.compile(r"\..+\.emaspec-([0-9a-f]{16})\.(tmp|old)")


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


def _write_synced(path: Path, data: bytes, mode: int) -> None:
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, mode)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
    except BaseException:
        path.unlink(missing_ok=True)
        raise


def _keep_old(target: Path, old: Path) -> bool:
    """Keep the current target as ``old`` (a hard link, else a copy); False if there is no target."""
    if not target.exists():
        return False
    try:
        os.link(target, old)
    except OSError:
        import shutil

        shutil.copy2(target, old)
    return True


def recover(folder: Path) -> list[Path]:
    """Finish a transaction a killed process left in ``folder``; remove its leftovers. The files it completed."""
    folder = Path(folder)
    done: list[Path] = []
    try:
        names = sorted(os.listdir(folder))
    except OSError:
        return done
    journals = {m.group(1): folder / n for n in names if (m := _JOURNAL.fullmatch(n))}
    for tx, journal in journals.items():
        try:
            entries = json.loads(journal.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            entries = []
        for entry in entries:
            tmp, target = Path(entry["tmp"]), Path(entry["target"])
            if tmp.exists():
                os.replace(tmp, target)
                done.append(target)
        for entry in entries:
            if entry.get("old"):
                Path(entry["old"]).unlink(missing_ok=True)
        for other in {Path(e["target"]).parent for e in entries} | {folder}:
            (other / f".emaspec-{tx}.journal").unlink(missing_ok=True)
    for n in names:
        m = _LEFTOVER.fullmatch(n)
        if m and m.group(1) not in journals:
            (folder / n).unlink(missing_ok=True)  # a transaction killed before its commit: never visible
    return done


def write_files(files: dict[Path, bytes]) -> list[Path]:
    """Write every file of ``files`` (path -> bytes) or none; see the module docstring. Folders must exist.

    Raises UsageError when a target is not a regular file (a folder, a symlink, a device: it is
    refused, never replaced) or a file cannot be written; the old files are then untouched.
    """
    targets = [Path(p) for p in files]
    for target in targets:
        if target.is_symlink() or (target.exists() and not target.is_file()):
            what = "a symlink" if target.is_symlink() else "not a regular file"
            raise UsageError(f"{target}: is {what}; render writes regular files only and replaces nothing else")
        if not target.parent.is_dir():
            raise UsageError(f"{target}: folder {target.parent} does not exist")
    folders = sorted({t.parent for t in targets})
    for folder in folders:
        recover(folder)
    tx = secrets.token_hex(8)
    entries: list[dict] = []
    try:
        for target, data in zip(targets, files.values(), strict=True):
            tmp = target.parent / f".{target.name}.emaspec-{tx}.tmp"
            old = target.parent / f".{target.name}.emaspec-{tx}.old"
            entry = {"tmp": str(tmp), "target": str(target), "old": None}
            entries.append(entry)
            _write_synced(tmp, data, mode_for(target))
            if _keep_old(target, old):
                entry["old"] = str(old)
        journal = json.dumps(entries, indent=1).encode("utf-8")
        for folder in folders:
            path = folder / f".emaspec-{tx}.journal"
            staged = folder / f".emaspec-{tx}.journal.tmp"
            _write_synced(staged, journal, 0o644)
            os.replace(staged, path)
            _fsync_folder(folder)
    except OSError as exc:
        _discard(entries, folders, tx)
        raise UsageError(f"cannot write the outputs: {exc.filename or ''}: {exc.strerror}") from None
    except BaseException:
        _discard(entries, folders, tx)
        raise
    renamed: list[dict] = []
    try:
        for entry in entries:
            os.replace(entry["tmp"], entry["target"])
            renamed.append(entry)
        for folder in folders:
            _fsync_folder(folder)
    except BaseException as exc:
        _roll_back(renamed, entries, folders, tx)
        if isinstance(exc, OSError):
            raise UsageError(f"cannot write the outputs: {exc.filename or ''}: {exc.strerror}") from None
        raise
    for entry in entries:
        if entry["old"]:
            Path(entry["old"]).unlink(missing_ok=True)
    for folder in folders:
        (folder / f".emaspec-{tx}.journal").unlink(missing_ok=True)
    return targets


def _discard(entries: list[dict], folders: list[Path], tx: str) -> None:
    for entry in entries:
        Path(entry["tmp"]).unlink(missing_ok=True)
        if entry["old"]:
            Path(entry["old"]).unlink(missing_ok=True)
    for folder in folders:
        (folder / f".emaspec-{tx}.journal").unlink(missing_ok=True)
        (folder / f".emaspec-{tx}.journal.tmp").unlink(missing_ok=True)


def _roll_back(renamed: list[dict], entries: list[dict], folders: list[Path], tx: str) -> None:
    """Put the old files back (or remove the new ones that had none), then forget the transaction."""
    for entry in renamed:
        if entry["old"]:
            os.replace(entry["old"], entry["target"])
        else:
            Path(entry["target"]).unlink(missing_ok=True)
    _discard(entries, folders, tx)
