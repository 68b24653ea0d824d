"""Issue 23: what `emaspec reduce` imports before it reads the first sample (its cold start).

A fresh interpreter runs the command line (emaspec.__main__.main) with the reading stage's
entry (emaspec.profile.record.record_stream) replaced by one that writes ``sys.modules`` to a
file and ends the process: the modules listed are those imported before the first read. The
lists below are the packages a reduction needs (the kernels are C loaded through ctypes,
emaspec.native: no package; the readers: pyarrow; the spec and the document: pydantic, yaml;
the command line: typer), and none of those it does not (scipy, numba; matplotlib, jinja2
and the renderers; h5py and scipy.io for other formats; Dask).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from emaspec.profile.readers import write_parquet
from tests.conftest import SPECS

# third-party (and emaspec) top-level packages `reduce` may hold when it starts reading
MAY_IMPORT = {
    "emaspec",
    "numpy",
    "pyarrow",
    "cloudpickle",  # pyarrow imports it
    "pydantic",
    "pydantic_core",
    "annotated_types",
    "typing_extensions",
    "typing_inspection",
    "yaml",
    "typer",  # the command line
    "click",
    "shellingham",
    "annotated_doc",
    "rich",
    "pint",  # a unit emaspec's own parser leaves to pint
}
NEVER = ("scipy", "numba", "llvmlite", "matplotlib", "jinja2", "h5py", "distributed", "dask", "typst", "pandas")
NEVER += ("emaspec.report",)

HOOK = """
import json, os, sys
import emaspec.profile.record as record

def first_read(*args, **kwargs):
    with open(os.environ["EMASPEC_FIRST_READ"], "w") as f:
        json.dump(sorted(sys.modules), f)
    os._exit(0)

record.record_stream = first_read
sys.argv = ["emaspec", *sys.argv[1:]]
from emaspec.__main__ import main
main()
"""

SPEC = """\
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
thermal: {model: one_body, time_constant: 15 min}
mission:
  profiles:
    - id: flight
      file: f.parquet
      count: 1
      at: actuator
      columns: {time: t, position: x, load: f}
      adapt: {dynamics: false}
"""


def _imported_before_reading(tmp_path, spec) -> list[str]:
    listing = tmp_path / "modules.json"
    env = {**os.environ, "EMASPEC_FIRST_READ": str(listing)}
    run = subprocess.run(
        [sys.executable, "-c", HOOK, "reduce", "--no-config", str(spec), "-o", str(tmp_path / "out.yaml")],
        capture_output=True, text=True, env=env, timeout=120, check=False,
    )  # fmt: skip
    assert run.returncode == 0 and listing.exists(), run.stderr
    return json.loads(listing.read_text())


def _outside(modules: list[str]) -> set[str]:
    top = {m.split(".")[0] for m in modules}
    return {
        m for m in top - set(sys.stdlib_module_names) - MAY_IMPORT if not m.startswith("_") and m != "cython_runtime"
    }


def test_a_reduction_at_the_actuator_imports_only_what_it_needs_before_reading(tmp_path):
    t = np.arange(2000) * 0.01
    write_parquet(tmp_path / "f.parquet", {"t": t, "x": 0.01 * np.sin(t), "f": 1e3 * np.sin(3 * t)})
    (tmp_path / "spec.yaml").write_text(SPEC)
    modules = _imported_before_reading(tmp_path, tmp_path / "spec.yaml")
    assert not _outside(modules)
    assert not [m for m in modules if m.startswith(NEVER)]


@pytest.mark.parametrize("name", ["aileron.yaml"])
def test_a_reduction_with_the_dynamic_filter_verified_first_imports_no_scipy(tmp_path, name):
    """The verification's simulations (the saturated model's C kernels) run before the first read."""
    modules = _imported_before_reading(tmp_path, SPECS / name)
    assert not _outside(modules)
    assert not [m for m in modules if m.startswith(NEVER)]
    assert "emaspec.physics.saturated_kernel" in modules  # the kernels ran, without numba or scipy


def test_the_chunk_size_is_the_readers():
    from emaspec import reduction
    from emaspec.profile.readers import base

    assert reduction.CHUNK_ROWS == base.CHUNK_ROWS
