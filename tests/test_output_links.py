"""An output onto a symlink that leads out of the working tree is refused unless --allow-outside (issue 19).

The working tree is the current folder (``repo/``); ``victim/`` beside it holds what a
committed link would have had emaspec overwrite. Each refusal: exit 2, one line naming the
path and the way out, the link and the victim byte-identical, no folder made outside.
"""

from __future__ import annotations

import os

import pytest

from emaspec.errors import UsageError
from emaspec.fileio import refuse_leaving_tree, write_atomic_bytes
from tests.conftest import SPECS

TVC = str(SPECS / "tvc.yaml")
AILERON = str(SPECS / "aileron.yaml")


@pytest.fixture
def tree(tmp_path, monkeypatch):
    """repo/ (the working tree) with docs/report.sarif -> ../victim/bashrc and linked -> ../victim."""
    repo, victim = tmp_path / "repo", tmp_path / "victim"
    (repo / "docs").mkdir(parents=True)
    victim.mkdir()
    (victim / "bashrc").write_bytes(b"export PATH=/usr/bin\n")
    (repo / "docs" / "report.sarif").symlink_to("../../victim/bashrc")
    (repo / "linked").symlink_to("../victim", target_is_directory=True)
    monkeypatch.chdir(repo)
    return tmp_path


def _victim(tree) -> dict[str, bytes]:
    return {str(p.relative_to(tree / "victim")): p.read_bytes() for p in sorted((tree / "victim").rglob("*"))}


def _assert_refused(run, tree, before, path) -> None:
    assert run.code == 2, (run.out, run.err)
    lines = run.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"emaspec: {path}: a symlink leads it out of the working tree")
    assert "Traceback" not in run.err
    assert _victim(tree) == before
    assert os.readlink(tree / "repo" / "docs" / "report.sarif") == "../../victim/bashrc"


OUTPUTS = ["docs/report.sarif", "linked/report.sarif", "linked/new/sub/report.sarif", "docs/../linked/x.txt"]


@pytest.mark.parametrize("path", OUTPUTS)
@pytest.mark.parametrize(
    "command",
    [
        ["check", TVC, "-f", "sarif"],
        ["drivers", TVC, "--no-verify"],
        ["reduce", AILERON],
        ["compare", TVC, AILERON],
        ["schema"],
    ],
    ids=["check", "drivers", "reduce", "compare", "schema"],
)
def test_every_o_onto_a_link_out_of_the_tree_is_refused(cli, tree, command, path):
    before = _victim(tree)
    run = cli(*command, "-o", path)
    _assert_refused(run, tree, before, path)
    offered = command[0] in ("check", "drivers", "reduce")
    assert run.err.rstrip().endswith("or give --allow-outside") == offered
    assert not (tree / "victim" / "new").exists()  # no folder made through the link either


def test_synth_o_onto_a_link_out_of_the_tree_is_refused(cli, tree):
    (tree / "victim" / "flight.csv").write_bytes(b"time,position\n0,0\n")
    (tree / "repo" / "docs" / "flight.csv").symlink_to("../../victim/flight.csv")
    before = _victim(tree)
    for path in ("docs/flight.csv", "linked/other.csv"):
        _assert_refused(cli("synth", AILERON, "-o", path), tree, before, path)
        assert not (tree / "victim" / "other.csv").exists()


def test_drivers_figures_and_reduce_test_profiles_through_a_link_are_refused(cli, tree):
    before = _victim(tree)
    run = cli("drivers", TVC, "--figures", "linked/figures")
    _assert_refused(run, tree, before, "linked/figures/tvc.pass-region.png")
    run = cli("reduce", AILERON, "--test-profiles", "linked/bench")
    assert run.code == 2 and "linked/bench/" in run.err and "out of the working tree" in run.err
    assert _victim(tree) == before and not (tree / "victim" / "figures").exists()
    assert not (tree / "victim" / "bench").exists()


def test_render_into_a_linked_folder_is_refused(cli, tree):
    before = _victim(tree)
    run = cli("render", TVC, "-o", "linked/", "-f", "json", "--jobs", "1")
    _assert_refused(run, tree, before, "linked/tvc.json")


def test_allow_outside_follows_the_link(cli, tree):
    assert cli("check", TVC, "-f", "sarif", "-o", "docs/report.sarif", "--allow-outside").code == 0
    assert (tree / "victim" / "bashrc").read_bytes().startswith(b"{")  # the user asked for it
    assert (tree / "repo" / "docs" / "report.sarif").is_symlink()
    assert cli("render", TVC, "-o", "linked/", "-f", "json", "--jobs", "1", "--allow-outside").code == 0
    assert (tree / "victim" / "tvc.json").is_file()


def test_a_link_that_stays_in_the_tree_is_followed(cli, tree):
    (tree / "repo" / "reports").mkdir()
    (tree / "repo" / "docs" / "inside.sarif").symlink_to("../reports/r.sarif")  # dangling, inside
    assert cli("check", TVC, "-f", "sarif", "-o", "docs/inside.sarif").code == 0
    assert (tree / "repo" / "reports" / "r.sarif").read_bytes().startswith(b"{")
    assert (tree / "repo" / "docs" / "inside.sarif").is_symlink()


def test_a_path_the_user_writes_outside_the_tree_is_theirs(cli, tree):
    target = tree / "elsewhere" / "report.sarif"
    assert cli("check", TVC, "-f", "sarif", "-o", str(target)).code == 0
    assert target.read_bytes().startswith(b"{")


def test_a_dangling_link_out_of_the_tree_creates_nothing(cli, tree):
    (tree / "repo" / "docs" / "new.sarif").symlink_to("../../victim/created.sarif")
    before = _victim(tree)
    _assert_refused(cli("check", TVC, "-o", "docs/new.sarif"), tree, before, "docs/new.sarif")
    assert not (tree / "victim" / "created.sarif").exists()


def test_the_library_writer_refuses_by_default(tree):
    before = _victim(tree)
    with pytest.raises(UsageError, match="out of the working tree") as caught:
        write_atomic_bytes("docs/report.sarif", b"x")
    assert "--allow-outside" not in str(caught.value)  # a library caller has no such option
    assert _victim(tree) == before
    refuse_leaving_tree("docs/report.sarif", True)  # allowed: no error
    refuse_leaving_tree("docs/absent-and-plain.txt")


def test_init_onto_a_link_out_of_the_tree_is_refused(cli, tree):
    before = _victim(tree)
    _assert_refused(cli("init", "tvc", "-o", "docs/report.sarif", "--force"), tree, before, "docs/report.sarif")
    (tree / "repo" / "docs" / "new.yaml").symlink_to("../../victim/new.yaml")  # dangling: init's own check passes
    _assert_refused(cli("init", "tvc", "-o", "docs/new.yaml"), tree, before, "docs/new.yaml")
    assert not (tree / "victim" / "new.yaml").exists()


def test_a_link_before_a_dotdot_counts_as_the_system_takes_it(cli, tree):
    # linked/../x is tmp_path/x for the system (the link first, then its parent), not repo/x
    before = _victim(tree)
    _assert_refused(cli("check", TVC, "-o", "linked/../x.sarif"), tree, before, "linked/../x.sarif")
    assert not (tree / "x.sarif").exists()


def test_a_link_in_the_tree_is_refused_however_the_path_is_written(cli, tree):
    # the tree reached through a link to it, and the output named absolute through that link
    (tree / "alias").symlink_to("repo", target_is_directory=True)
    before = _victim(tree)
    path = str(tree / "alias" / "docs" / "report.sarif")
    _assert_refused(cli("check", TVC, "-o", path), tree, before, path)
    path = str(tree / "repo" / "linked" / "report.sarif")
    _assert_refused(cli("check", TVC, "-o", path), tree, before, path)
