"""The light install (issue 20 item 15): the gate runs without the extras, the others name theirs.

An install without an extra is simulated by a meta-path finder that refuses its modules in
a subprocess (what ``import numba`` does where numba is not installed).
"""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib

import pytest

from emaspec import extras
from tests.conftest import ROOT

HEAVY = ("numba", "pyarrow", "h5py", "matplotlib", "typst", "scipy", "jinja2", "distributed")

_RUN = """
import sys
class Refuse:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {blocked!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
sys.meta_path.insert(0, Refuse())
sys.argv = ["emaspec", *{argv!r}]
from emaspec.__main__ import main
main()
"""


def _run(blocked, *argv, cwd=ROOT):
    code = _RUN.format(blocked=set(blocked), argv=list(argv))
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=cwd, timeout=120)


def test_core_dependencies_leave_the_extras_out():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    core = {re.split(r"[<>=\[ ]", d)[0].lower() for d in project["dependencies"]}
    assert not core & {"numba", "pyarrow", "h5py", "matplotlib", "typst", "scipy", "jinja2", "distributed"}
    optional = project["optional-dependencies"]
    for extra, modules in extras.EXTRAS.items():
        named = {re.split(r"[<>=\[ ]", d)[0].lower() for d in optional[extra]}
        named |= {m for d in optional[extra] if d.startswith("emaspec[") for m in extras.EXTRAS["analysis"]}
        assert set(modules) <= named, extra
    assert optional["all"] == ["emaspec[render,parallel,model]"] and "emaspec[all]" in optional["test"]


def test_the_gate_runs_without_any_extra(tmp_path):
    # the shipped specs pass with every extra refused, on the fast path and through typer
    run = _run(HEAVY, "check", "--no-config", "specs/")
    assert run.returncode == 0, run.stderr
    assert run.stdout == _run((), "check", "--no-config", "specs/").stdout  # the same report as the whole install
    assert _run(HEAVY, "check", "--no-config", "-f", "sarif", "specs/tvc.yaml").returncode == 0
    out = tmp_path / "schema.json"
    for argv in (("rules",), ("rules", "EMA-DYN-001"), ("schema", "-o", str(out)), ("-V",)):
        run = _run(HEAVY, *argv)
        assert run.returncode == 0 and not run.stderr.count("Traceback"), (argv, run.stderr)
    assert _run(HEAVY, "init", "starter", "-o", str(tmp_path / "s.yaml")).returncode == 0
    run = _run(HEAVY, "check", "--no-config", "--strict", str(tmp_path / "s.yaml"))
    assert run.returncode == 0, run.stdout + run.stderr


@pytest.mark.parametrize(
    ("argv", "extra"),
    [
        (("render", "specs/tvc.yaml", "-o", "build/never/"), "render"),
        (("drivers", "specs/tvc.yaml"), "analysis"),
        (("compare", "specs/tvc.yaml", "specs/tvc.yaml"), "analysis"),
        (("reduce", "specs/aileron.yaml"), "analysis"),
        (("check", "--deep", "specs/tvc.yaml"), "analysis"),
    ],
)
def test_a_missing_extra_is_one_line_naming_it(argv, extra):
    run = _run(("scipy", "matplotlib"), *argv)
    assert run.returncode == 2
    assert run.stderr == (
        f"emaspec: emaspec {' '.join(argv[:2]) if argv[1] == '--deep' else argv[0]} needs scipy, which is not "
        f"installed: pip install 'emaspec[{extra}]'\n"
    )
    assert run.stdout == ""


def test_render_names_its_extra_when_only_it_is_missing():
    run = _run(("typst",), "render", "specs/tvc.yaml", "-o", "build/never/")
    assert (run.returncode, run.stderr) == (
        2,
        "emaspec: emaspec render needs typst, which is not installed: pip install 'emaspec[render]'\n",
    )


def test_an_unforeseen_import_of_an_extra_is_named_too():
    exc = ModuleNotFoundError("No module named 'matplotlib.pyplot'", name="matplotlib.pyplot")
    assert extras.missing_extra(exc) == (
        "this command needs matplotlib, which is not installed: pip install 'emaspec[render]'"
    )
    assert extras.missing_extra(ModuleNotFoundError("x", name="pyarrow")).endswith("'emaspec[analysis]'")
    assert extras.missing_extra(ModuleNotFoundError("x", name="yaml")) is None
    assert extras.missing_extra(ValueError("numba")) is None
