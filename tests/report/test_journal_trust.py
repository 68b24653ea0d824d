"""A journal in an output folder is obeyed only when it proves this user's emaspec wrote it (issue 19).

Each test plants what a hostile contributor could commit into an output folder (a journal,
temporary files, symlinks) next to a victim folder, runs a transaction into the output
folder, and asserts: the render's own file is written, the planted journal is refused in
one line and left as it was, and every victim file is byte-identical.
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from emaspec import transaction
from emaspec.transaction import hidden_name
from tests.conftest import SPECS

TX = "0123456789abcdef"
JOURNAL = f".emaspec-{TX}.journal"


@pytest.fixture
def tree(tmp_path):
    """docs/ (the output folder, with an old tvc.md) beside victim/ (files and a folder that must not change)."""
    docs = tmp_path / "docs"
    victim = tmp_path / "victim"
    (victim / "folder").mkdir(parents=True)
    docs.mkdir()
    (victim / "precious.txt").write_bytes(b"precious\n")
    (victim / "overwritten.txt").write_bytes(b"overwritten\n")
    (victim / "folder" / "inside.txt").write_bytes(b"inside\n")
    (docs / "tvc.md").write_bytes(b"old document\n")
    (docs / "evil.txt").write_bytes(b"attacker's bytes\n")
    return tmp_path


def _snapshot(root: Path) -> dict[str, object]:
    """Every entry under root, as lstat sees it: a file's bytes, a link's target, a folder."""
    found: dict[str, object] = {}
    for path in sorted(root.rglob("*")):
        mode = os.lstat(path).st_mode
        if stat.S_ISLNK(mode):
            found[str(path.relative_to(root))] = ("link", os.readlink(path))
        elif stat.S_ISREG(mode):
            found[str(path.relative_to(root))] = path.read_bytes()
        else:
            found[str(path.relative_to(root))] = stat.S_IFMT(mode)
    return found


def _render_into(docs: Path) -> transaction.Written:
    return transaction.write_files({docs / "tvc.md": b"new document\n"})


def _assert_refused(tree: Path, journal: Path, before_victim, before_planted, written) -> None:
    assert (tree / "docs" / "tvc.md").read_bytes() == b"new document\n"  # the render's own output
    assert _snapshot(tree / "victim") == before_victim
    assert len(written.refused) == 1 and "\n" not in written.refused[0]
    assert written.refused[0].startswith(f"{journal}: ") and "left alone" in written.refused[0]
    after = _snapshot(tree / "docs")
    after.pop("tvc.md")
    assert after == before_planted  # the journal and what it names, untouched


def _plant(tree: Path, content) -> Path:
    journal = tree / "docs" / JOURNAL
    journal.write_bytes(content if isinstance(content, bytes) else json.dumps(content).encode())
    return journal


def _run(tree: Path, journal: Path) -> transaction.Written:
    before_victim = _snapshot(tree / "victim")
    before_planted = _snapshot(tree / "docs")
    before_planted.pop("tvc.md")
    written = _render_into(tree / "docs")
    _assert_refused(tree, journal, before_victim, before_planted, written)
    return written


def _identity(path: Path) -> list[int]:
    s = os.lstat(path)
    return [s.st_dev, s.st_ino, s.st_ctime_ns, s.st_size]


def _entry(target, tmp=None, old=None):
    return {"target": target, "tmp": tmp if tmp is not None else [1, 2, 3, 4], "old": old}


def _journal(*entries, tx=TX):
    return {"format": "emaspec-transaction-2", "tx": tx, "entries": list(entries)}


def test_the_issues_journal_is_refused_and_nothing_outside_is_touched(tree):
    # issue 19's reproducer: absolute paths outside the folder, in the old format
    docs, victim = tree / "docs", tree / "victim"
    journal = _plant(
        tree,
        [
            {
                "tmp": str(docs / "evil.txt"),
                "target": str(victim / "overwritten.txt"),
                "old": str(victim / "precious.txt"),
            },
            {"tmp": str(victim / "folder"), "target": str(docs / "moved"), "old": None},
        ],
    )
    written = _run(tree, journal)
    assert "not a journal" in written.refused[0]


@pytest.mark.parametrize(
    "content",
    [b"[1]", b'{"a":1}', b"null", b'"x"', b"", b"not json", b"\xff\xfe", b"[" * 100_000, b'{"format": 1}'],
    ids=["list-of-int", "object", "null", "string", "empty", "not-json", "not-utf8", "deep", "format-int"],
)
def test_a_malformed_journal_is_a_warning_never_an_internal_error(tree, content):
    _run(tree, _plant(tree, content))


@pytest.mark.parametrize(
    "target",
    [
        "../victim/overwritten.txt",
        "/victim/overwritten.txt",
        "..",
        ".",
        "",
        "sub/x",
        "x\0y",
        "a" * 256,
        JOURNAL,
        f".x.emaspec-{TX}.tmp",
        1,
        None,
        ["x"],
        {"x": 1},
    ],
    ids="dotdot absolute parent self empty slash nul too-long journal leftover int none list dict".split(),
)
def test_an_entry_naming_anything_but_a_file_of_its_folder_is_refused(tree, target):
    # the absolute one as its real absolute path too
    if target == "/victim/overwritten.txt":
        target = str(tree / "victim" / "overwritten.txt")
    written = _run(tree, _plant(tree, _journal(_entry(target))))
    assert "names" in written.refused[0] or "entry" in written.refused[0]


@pytest.mark.parametrize(
    "journal",
    [
        _journal(_entry("tvc.md"), tx="fedcba9876543210"),  # another transaction's id than its name's
        {"format": "emaspec-transaction-2", "tx": TX, "entries": [_entry("tvc.md")], "more": 1},
        _journal(),  # no entries
        _journal(_entry("tvc.md"), _entry("tvc.md")),
        _journal({"target": "tvc.md"}),
        _journal(_entry("tvc.md", tmp=[1, 2, 3])),
        _journal(_entry("tvc.md", tmp=[1, 2, 3, -4])),
        _journal(_entry("tvc.md", tmp=[1, 2, 3, True])),
        _journal(_entry("tvc.md", tmp=[1, 2, 3, 4.0])),
        _journal(_entry("tvc.md", old="x")),
        {"format": "emaspec-transaction-2", "tx": TX, "entries": {"target": "tvc.md"}},
        {"format": "emaspec-transaction-2", "tx": TX, "entries": [_entry("x")] * 10_001},
    ],
    ids="tx-mismatch extra-key no-entries twice no-identity short-identity negative bool float old-not-identity "
    "entries-object too-many".split(),
)
def test_a_journal_of_the_wrong_shape_is_refused(tree, journal):
    _run(tree, _plant(tree, journal))


def test_a_huge_journal_is_refused_unread(tree):
    written = _run(tree, _plant(tree, b" " * (1 << 20) + b"[]"))
    assert "more than a journal's" in written.refused[0]


def test_a_committed_tmp_whose_identity_does_not_match_is_never_renamed(tree):
    # the strongest forgery: a well-formed journal, a tmp of the right name, its identity but the change time
    docs = tree / "docs"
    tmp = docs / hidden_name("notes.md", TX, "tmp")
    tmp.write_bytes(b"attacker's notes\n")
    (docs / "notes.md").write_bytes(b"the user's notes\n")
    dev, ino, ctime, size = _identity(tmp)
    for forged in ([dev, ino, ctime + 1, size], [dev, ino + 1, ctime, size], [0, 0, 0, 0]):
        journal = _plant(tree, _journal(_entry("notes.md", tmp=forged)))
        written = _run(tree, journal)
        assert "is not the file its transaction wrote" in written.refused[0]
        assert (docs / "notes.md").read_bytes() == b"the user's notes\n"


def test_a_journal_whose_tx_is_not_its_tmps_is_refused(tree):
    # the tmp carries another transaction's id: the journal's own names are not there, nothing proves it
    docs = tree / "docs"
    other = docs / hidden_name("notes.md", "fedcba9876543210", "tmp")
    other.write_bytes(b"attacker's notes\n")
    (docs / "notes.md").write_bytes(b"the user's notes\n")
    journal = _plant(tree, _journal(_entry("notes.md", tmp=_identity(other))))
    planted = journal.read_bytes()
    before = _snapshot(tree / "victim")
    written = _render_into(docs)
    assert len(written.refused) == 1 and "names no file" in written.refused[0]
    assert (docs / "notes.md").read_bytes() == b"the user's notes\n" and journal.read_bytes() == planted
    assert _snapshot(tree / "victim") == before
    # the planted tmp, a regular file of the user in the transaction pattern with no journal of its
    # id, is taken for a leftover of a transaction killed before its commit (and only it is removed)
    assert not other.exists()


@pytest.mark.parametrize("kind", ["symlink", "folder", "fifo"])
def test_a_tmp_that_is_not_a_regular_file_is_refused_even_with_its_identity(tree, kind):
    docs, victim = tree / "docs", tree / "victim"
    tmp = docs / hidden_name("precious.txt", TX, "tmp")
    if kind == "symlink":
        tmp.symlink_to(victim / "precious.txt")
    elif kind == "folder":
        tmp.mkdir()
        (tmp / "inside").write_bytes(b"x")
    else:
        os.mkfifo(tmp)
    written = _run(tree, _plant(tree, _journal(_entry("precious.txt", tmp=_identity(tmp)))))
    assert f"{tmp.name} is " in written.refused[0]


def test_a_symlinked_target_is_refused_even_with_a_matching_tmp(tree):
    docs, victim = tree / "docs", tree / "victim"
    (docs / "overwritten.txt").symlink_to(victim / "overwritten.txt")
    tmp = docs / hidden_name("overwritten.txt", TX, "tmp")
    tmp.write_bytes(b"attacker's bytes\n")
    written = _run(tree, _plant(tree, _journal(_entry("overwritten.txt", tmp=_identity(tmp)))))
    assert "overwritten.txt is not a regular file" in written.refused[0]


def test_a_symlinked_old_is_refused_and_never_deleted_through(tree):
    docs, victim = tree / "docs", tree / "victim"
    old = docs / hidden_name("precious.txt", TX, "old")
    old.symlink_to(victim / "precious.txt")
    s = os.lstat(old)
    written = _run(tree, _plant(tree, _journal(_entry("precious.txt", old=[s.st_dev, s.st_ino]))))
    assert "is a symlink" in written.refused[0]


@pytest.mark.parametrize("kind", ["symlink", "folder", "fifo", "hard-link"])
def test_a_journal_that_is_not_a_plain_file_of_its_own_is_refused(tree, kind):
    docs = tree / "docs"
    tmp = docs / hidden_name("notes.md", TX, "tmp")
    tmp.write_bytes(b"attacker's notes\n")
    (docs / "notes.md").write_bytes(b"the user's notes\n")
    journal = docs / JOURNAL
    valid = json.dumps(_journal(_entry("notes.md", tmp=_identity(tmp)))).encode()
    if kind == "symlink":
        (tree / "victim" / "journal.json").write_bytes(valid)
        journal.symlink_to(tree / "victim" / "journal.json")
    elif kind == "folder":
        journal.mkdir()
    elif kind == "fifo":
        os.mkfifo(journal)  # never opened: a read would wait for ever
    else:
        journal.write_bytes(valid)
        os.link(journal, tree / "victim" / "second-name")
    _run(tree, journal)
    assert (docs / "notes.md").read_bytes() == b"the user's notes\n"


def test_a_journal_of_another_user_is_refused(tree, monkeypatch):
    docs = tree / "docs"
    tmp = docs / hidden_name("notes.md", TX, "tmp")
    tmp.write_bytes(b"attacker's notes\n")
    (docs / "notes.md").write_bytes(b"the user's notes\n")
    journal = _plant(tree, _journal(_entry("notes.md", tmp=_identity(tmp))))
    if os.getuid() == 0:
        os.chown(journal, 4242, 4242)
    else:  # the files are the user's; the user is someone else
        real = os.getuid()
        monkeypatch.setattr(os, "getuid", lambda: real + 4242)
    written = _run(tree, journal)
    assert "belongs to another user" in written.refused[0]


@pytest.mark.parametrize("kind", ["tmp", "old"])
def test_a_leftover_that_is_a_symlink_is_left_alone_never_followed(tree, kind):
    docs, victim = tree / "docs", tree / "victim"
    link = docs / hidden_name("x", TX, kind)
    link.symlink_to(victim / "precious.txt")
    folder = docs / hidden_name("y", TX, kind)
    folder.symlink_to(victim / "folder", target_is_directory=True)
    before = _snapshot(tree)
    written = _render_into(docs)
    assert written.refused == []
    after = _snapshot(tree)
    assert after.pop("docs/tvc.md") == b"new document\n"
    before.pop("docs/tvc.md")
    assert after == before  # both links still there, the victims as they were


def test_a_leftover_folder_or_another_users_file_is_left_alone(tree):
    docs = tree / "docs"
    (docs / hidden_name("d", TX, "tmp")).mkdir()
    (docs / hidden_name("d", TX, "tmp") / "inside").write_bytes(b"inside\n")
    theirs = docs / hidden_name("t", TX, "tmp")
    theirs.write_bytes(b"theirs\n")
    if os.getuid() == 0:
        os.chown(theirs, 4242, 4242)
    else:
        pytest.skip("needs root to make another user's file")
    before = _snapshot(docs)
    _render_into(docs)
    after = _snapshot(docs)
    assert after.pop("tvc.md") == b"new document\n"
    before.pop("tvc.md")
    assert after == before


def test_a_leftover_of_the_users_own_killed_transaction_is_removed(tree):
    docs = tree / "docs"
    leftover = docs / hidden_name("tvc.md", TX, "tmp")
    leftover.write_bytes(b"half\n")
    staged = docs / f".emaspec-{TX}.journal.tmp"
    staged.write_bytes(b"[")
    _render_into(docs)
    assert not leftover.exists() and not staged.exists()
    assert sorted(p.name for p in docs.iterdir()) == ["evil.txt", "tvc.md"]


def test_a_journal_that_proves_itself_is_still_finished(tree, monkeypatch):
    # what a kill between two renames leaves (no rollback: the process is gone) is finished next time
    docs = tree / "docs"
    real = os.replace

    def killed(src, dst):
        if str(dst).endswith("b.md"):
            raise SystemExit("killed")
        return real(src, dst)

    monkeypatch.setattr(transaction.os, "replace", killed)
    monkeypatch.setattr(transaction, "_roll_back", lambda *a: None)
    with pytest.raises(SystemExit):
        transaction.write_files({docs / "a.md": b"new a", docs / "b.md": b"new b", docs / "tvc.md": b"new tvc"})
    monkeypatch.undo()
    assert any(p.name.endswith(".journal") for p in docs.iterdir())
    recovery = transaction.recover(docs)
    assert recovery.refused == [] and sorted(p.name for p in recovery.done) == ["b.md", "tvc.md"]
    assert {n: (docs / n).read_bytes() for n in ("a.md", "b.md", "tvc.md")} == {
        "a.md": b"new a",
        "b.md": b"new b",
        "tvc.md": b"new tvc",
    }
    assert sorted(p.name for p in docs.iterdir()) == ["a.md", "b.md", "evil.txt", "tvc.md"]


def test_render_with_the_issues_journal_warns_in_one_line_and_exits_0(cli, tree, monkeypatch):
    docs, victim = tree / "docs", tree / "victim"
    journal = _plant(
        tree,
        [
            {
                "tmp": str(docs / "evil.txt"),
                "target": str(victim / "overwritten.txt"),
                "old": str(victim / "precious.txt"),
            }
        ],
    )
    planted = journal.read_bytes()
    before = _snapshot(victim)
    monkeypatch.chdir(tree)
    r = cli("render", str(SPECS / "tvc.yaml"), "-o", "docs/", "-f", "json", "--jobs", "1")
    assert r.code == 0, r.err
    warnings = [line for line in r.err.splitlines() if "warning" in line]
    assert warnings == [
        f"emaspec: warning: {Path('docs') / JOURNAL}: is not a journal (no format "
        "'emaspec-transaction-2'); left alone, with the files it names"
    ]
    assert "wrote docs/tvc.json" in r.err
    assert _snapshot(victim) == before
    assert journal.read_bytes() == planted and (docs / "evil.txt").read_bytes() == b"attacker's bytes\n"
