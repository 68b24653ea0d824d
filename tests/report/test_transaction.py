"""The render transaction: every output or none, after a failure and after a kill at any moment."""

from __future__ import annotations

import os
import random
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from emaspec import transaction
from emaspec.errors import UsageError
from emaspec.render import render_run
from tests.conftest import ROOT, SPECS


def _visible(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file() and not p.name.startswith(".")}


def _hidden(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def test_all_new_and_no_leftovers(tmp_path):
    (tmp_path / "a.md").write_text("old a")
    transaction.write_files({tmp_path / "a.md": b"new a", tmp_path / "b.png": b"new b"})
    assert _visible(tmp_path) == {"a.md": b"new a", "b.png": b"new b"}
    assert _hidden(tmp_path) == []


def test_a_failure_while_renaming_puts_the_old_files_back(tmp_path, monkeypatch):
    (tmp_path / "a.md").write_text("old a")
    (tmp_path / "b.md").write_text("old b")
    real = os.replace
    calls = []

    def flaky(src, dst):
        calls.append(dst)
        if str(dst).endswith("b.md"):
            raise OSError(28, "No space left on device", str(dst))
        return real(src, dst)

    monkeypatch.setattr(transaction.os, "replace", flaky)
    files = {tmp_path / "a.md": b"new a", tmp_path / "c.md": b"new c", tmp_path / "b.md": b"new b"}
    with pytest.raises(UsageError, match="No space left"):
        transaction.write_files(files)
    monkeypatch.setattr(transaction.os, "replace", real)
    assert _visible(tmp_path) == {"a.md": b"old a", "b.md": b"old b"}  # c.md, new, is gone again
    assert _hidden(tmp_path) == []


def test_an_interrupt_while_renaming_puts_the_old_files_back(tmp_path, monkeypatch):
    (tmp_path / "a.md").write_text("old a")
    real = os.replace

    def interrupted(src, dst):
        if str(dst).endswith("b.md"):  # a.md is renamed already
            raise KeyboardInterrupt
        return real(src, dst)

    monkeypatch.setattr(transaction.os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        transaction.write_files({tmp_path / "a.md": b"new a", tmp_path / "b.md": b"new b"})
    monkeypatch.setattr(transaction.os, "replace", real)
    assert _visible(tmp_path) == {"a.md": b"old a"}
    assert _hidden(tmp_path) == []


def test_symlinks_and_folders_are_refused_never_replaced(tmp_path):
    (tmp_path / "real.md").write_text("kept")
    (tmp_path / "link.md").symlink_to(tmp_path / "real.md")
    with pytest.raises(UsageError, match="is a symlink"):
        transaction.write_files({tmp_path / "link.md": b"x", tmp_path / "other.md": b"y"})
    assert (tmp_path / "link.md").is_symlink() and not (tmp_path / "other.md").exists()


_CHILD = textwrap.dedent(
    """
    import os, sys, time
    from pathlib import Path
    from emaspec import transaction

    folder = Path(sys.argv[1])
    real = os.replace
    def slow(src, dst):
        real(src, dst)
        if str(dst).endswith(".md"):
            print("renamed", flush=True)
            time.sleep(60)  # killed here: after the commit, between two renames
    transaction.os.replace = slow
    transaction.write_files({folder / "a.md": b"new a", folder / "b.png": b"new b", folder / "c.json": b"new c"})
    """
)


def test_killed_between_two_renames_the_next_transaction_finishes_the_set(tmp_path):
    for name in ("a.md", "b.png", "c.json"):
        (tmp_path / name).write_text(f"old {name[0]}")
    child = subprocess.Popen([sys.executable, "-c", _CHILD, str(tmp_path)], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    assert child.stdout.readline().strip() == "renamed"
    child.send_signal(signal.SIGKILL)
    child.wait()
    # a mix for now, and the journal that says how to finish it
    assert _visible(tmp_path)["a.md"] == b"new a" and _visible(tmp_path)["b.png"] == b"old b"
    assert any(n.endswith(".journal") for n in _hidden(tmp_path))
    assert sorted(p.name for p in transaction.recover(tmp_path).done) == ["b.png", "c.json"]
    assert _visible(tmp_path) == {"a.md": b"new a", "b.png": b"new b", "c.json": b"new c"}
    assert _hidden(tmp_path) == []


def _render(spec: Path, out: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "emaspec", "render", str(spec), "-o", str(out), "-f", "md,html,json,reqif"],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


def test_a_render_killed_at_random_points_leaves_the_old_set_or_the_new(tmp_path):
    # the old set: the TVC document of another revision (0.16 s instead of 0.15 s)
    old_spec = tmp_path / "old" / "tvc.yaml"
    old_spec.parent.mkdir()
    old_spec.write_text((SPECS / "tvc.yaml").read_text().replace("response_time: 0.15 s", "response_time: 0.16 s"))
    new_spec = tmp_path / "new" / "tvc.yaml"
    new_spec.parent.mkdir()
    shutil.copy(SPECS / "tvc.yaml", new_spec)
    # the old set made in process; the new one by the command, timed, to aim the kills
    render_run([old_spec], [tmp_path / "old-set"], ["md", "html", "json", "reqif"])
    start = time.monotonic()
    assert _render(new_spec, tmp_path / "new-set").wait() == 0
    took = time.monotonic() - start
    reference = {name: _visible(tmp_path / f"{name}-set") for name in ("old", "new")}
    assert reference["old"] != reference["new"]
    rng = random.Random(20261216)  # seeded: the same kill points every run
    out = tmp_path / "out"
    for i in range(4):
        if out.exists():
            shutil.rmtree(out)
        shutil.copytree(tmp_path / "old-set", out)
        child = _render(new_spec, out)
        # spread over the run, more of them late (where the outputs are made and written)
        time.sleep(took * (0.35 + 0.75 * rng.random() ** 0.5))
        child.send_signal(signal.SIGKILL)
        child.wait()
        # the old set or the new one; a mix only with the journal of a commit cut short (the few
        # renames at the very end), which the next render into the folder finishes first
        journal = any(n.endswith(".journal") for n in _hidden(out))
        assert journal or _visible(out) in (reference["old"], reference["new"]), f"kill {i}: a mix"
        transaction.recover(out)
        assert _visible(out) in (reference["old"], reference["new"]), f"kill {i}: a mix after recovery"
        assert _hidden(out) == []


# ---- names near NAME_MAX (issue 19: "File name too long" on the temporary name) -------------

LONG = ["a" * 252 + ".md", "é" * 125 + ".md", "t" * 222 + ".pass-region.png", "x" * 255]


@pytest.mark.parametrize("name", LONG, ids=["255-ascii", "253-utf8", "238-figure", "255-bare"])
def test_a_target_name_that_fits_gets_a_temporary_name_that_fits(tmp_path, name):
    assert len(os.fsencode(name)) <= 255
    (tmp_path / name).write_bytes(b"old")
    transaction.write_files({tmp_path / name: b"new", tmp_path / "short.md": b"short"})
    assert _visible(tmp_path) == {name: b"new", "short.md": b"short"}
    assert _hidden(tmp_path) == []
    for kind in ("tmp", "old"):
        hidden = transaction.hidden_name(name, "0123456789abcdef", kind)
        assert len(os.fsencode(hidden)) <= 255 and hidden.endswith(f".emaspec-0123456789abcdef.{kind}")
        assert hidden == transaction.hidden_name(name, "0123456789abcdef", kind)  # recovery derives the same


def test_two_long_names_alike_get_two_temporary_names():
    a, b = "a" * 250 + "1.md", "a" * 250 + "2.md"
    assert transaction.hidden_name(a, "0" * 16, "tmp") != transaction.hidden_name(b, "0" * 16, "tmp")


def test_a_kill_with_long_names_is_finished_by_the_next_transaction(tmp_path, monkeypatch):
    names = ["a" * 250 + "1.md", "a" * 250 + "2.md", "é" * 125 + ".md"]
    for name in names:
        (tmp_path / name).write_text("old")
    real = os.replace

    def killed(src, dst):
        if str(dst).endswith("2.md"):
            raise SystemExit("killed")  # after the commit; no rollback, as after a SIGKILL
        return real(src, dst)

    monkeypatch.setattr(transaction.os, "replace", killed)
    monkeypatch.setattr(transaction, "_roll_back", lambda *a: None)
    with pytest.raises(SystemExit):
        transaction.write_files({tmp_path / n: b"new" for n in names})
    monkeypatch.undo()
    recovery = transaction.recover(tmp_path)
    assert recovery.refused == [] and {p.name for p in recovery.done} == set(names[1:])
    assert _visible(tmp_path) == dict.fromkeys(names, b"new")
    assert _hidden(tmp_path) == []


def test_render_of_a_spec_with_a_222_character_name(cli, tmp_path):
    spec = tmp_path / ("t" * 222 + ".yaml")
    shutil.copy(SPECS / "tvc.yaml", spec)
    run = cli("render", str(spec), "-o", str(tmp_path / "out"), "-f", "md,json", "--jobs", "1")
    assert run.code == 0, run.err
    written = _visible(tmp_path / "out")
    assert f"{spec.stem}.md" in written and f"{spec.stem}.json" in written
    assert max(len(n) for n in written) > 255 - 30  # the pattern's 30 bytes would not have fit
    assert _hidden(tmp_path / "out") == []
