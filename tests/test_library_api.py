"""The library entry point of each command, with its defaults, gives what the command gives (issue 20 item 12).

Each is called as a notebook would, with a ``str`` and with a ``Path``, and compared byte for byte
with the command's output for the same spec: the check report, the drivers JSON, the reduced
document, the rendered JSON document, the comparison. Before, ``reduce_spec(spec, path)`` left out
the dynamic filter the spec asks for (aileron: F_RMC 4 506 N against the command's 4 521 N) and
failed on a ``str``, and ``check_paths("specs/")`` checked the string's characters.
"""

from __future__ import annotations

import pytest

import emaspec
from emaspec.errors import UsageError
from emaspec.output.formats import render
from tests.conftest import ROOT, SPECS

NAMES = ("tvc.yaml", "aileron.yaml")


@pytest.mark.parametrize("name", NAMES)
def test_check_paths_is_the_check_command(cli, name):
    path = SPECS / name
    assert render(emaspec.check_paths(str(path)), "json") == cli("check", "-f", "json", str(path)).out
    assert emaspec.check_paths(str(path)) == emaspec.check_paths(path) == emaspec.check_paths([path])


def test_check_paths_takes_one_folder_as_a_str(cli, monkeypatch):
    monkeypatch.chdir(ROOT)  # "specs/" as a user types it, relative
    report = emaspec.check_paths("specs/")
    assert [r.file for r in report.files] == [f"specs/{n}" for n in sorted(NAMES)]
    assert report == emaspec.check_paths(ROOT.joinpath("specs").relative_to(ROOT)) == emaspec.check_paths(["specs"])
    assert render(report, "json") == cli("check", "-f", "json", "specs/").out


@pytest.mark.parametrize("name", NAMES)
def test_compute_drivers_is_the_drivers_command(cli, name):
    from emaspec.output.drivers import drivers_document, to_json

    def json_of(path) -> str:
        r = emaspec.compute_drivers(path)
        doc = drivers_document(
            r.check.file, r.dynamics, r.verification, r.kinematics, r.architecture, spec=r.check.loaded.spec
        )
        return to_json([doc])

    shown = str(SPECS / name)
    assert json_of(shown) == json_of(SPECS / name) == cli("drivers", "-f", "json", shown).out


@pytest.fixture(scope="module")
def aileron_reduced():
    """The aileron's reduced document by the library (from a ``str`` and from a ``Path``), and by the command."""
    from typer.testing import CliRunner

    from emaspec import reduced as out
    from emaspec.cli import app
    from emaspec.reduction import reduce_spec

    path = SPECS / "aileron.yaml"
    spec = emaspec.load_spec(path).spec
    command = CliRunner().invoke(app, ["reduce", str(path)], env={"GITHUB_ACTIONS": ""})
    assert command.exit_code == 0, command.stderr
    return out.to_yaml(reduce_spec(spec, str(path))), out.to_yaml(reduce_spec(spec, path)), command.stdout


def test_reduce_spec_is_the_reduce_command(aileron_reduced):
    from_str, from_path, command = aileron_reduced
    assert from_str == from_path == command


def test_reduce_spec_filters_as_the_spec_asks(aileron_reduced):
    """The aileron's profile asks for the dynamic filter (adapt.dynamics): the library's default
    document went through the spec's model, with the limits the command verifies."""
    import yaml

    spec = emaspec.load_spec(SPECS / "aileron.yaml").spec
    assert any(ref.adapt.dynamics for ref in spec.mission.profiles)
    for profile in yaml.safe_load(aileron_reduced[0])["profiles"]:
        adaptation = profile["adaptation"]
        assert adaptation["dynamics_filtered"] and adaptation["dynamic_filter"]["natural_frequency"] > 0


def test_reduce_spec_without_a_mission_is_the_commands_refusal(cli):
    from emaspec.reduction import reduce_spec

    path = SPECS / "tvc.yaml"
    with pytest.raises(UsageError, match="no mission section") as raised:
        reduce_spec(emaspec.load_spec(path).spec, str(path))
    command = cli("reduce", str(path))
    assert command.code == 2 and str(raised.value) in command.err


def test_render_run_is_the_render_command(cli, tmp_path):
    from emaspec.render import render_run

    path = SPECS / "tvc.yaml"
    assert cli("render", str(path), "-o", str(tmp_path / "cli"), "-f", "json").code == 0
    run = render_run(str(path), str(tmp_path / "lib"), "json")
    assert not run.failed
    render_run([path], [tmp_path / "path"], ["json"])
    made = (tmp_path / "cli" / "tvc.json").read_bytes()
    assert (tmp_path / "lib" / "tvc.json").read_bytes() == made == (tmp_path / "path" / "tvc.json").read_bytes()


def test_compile_spec_is_the_compare_command(cli):
    from emaspec import compare as cmp

    path = SPECS / "tvc.yaml"
    changes = cmp.compare(cmp.compile_spec(str(path)), cmp.compile_spec(path))
    assert cmp.to_json(str(path), str(path), changes) == cli("compare", "-f", "json", str(path), str(path)).out
