"""emaspec.native: the compiled kernels are those of the source beside them, or refused in one line.

The kernels' numbers are tested where they are used (tests/physics, tests/reduction: every one
against a numpy or closed-form reference, and the documents byte for byte); here, the loader.
"""

from __future__ import annotations

import shutil
import subprocess
import sys

import numpy as np
import pytest

from emaspec import native
from emaspec.native import build


def test_every_kernel_source_has_its_library_built_from_it():
    sources = build.sources()
    assert {s.stem for s in sources} >= {"reduction", "saturated", "rainflow", "junction", "front", "thermal"}
    for source in sources:
        lib = native.load(source.stem, {})  # refused if missing or older than its source
        assert lib is not None


def test_a_kernel_edited_and_not_rebuilt_is_refused(tmp_path, monkeypatch):
    for name in ("thermal.c", "_thermal" + native.SUFFIX, "digest.h"):
        shutil.copy(native.HERE / name, tmp_path / name)
    (tmp_path / "thermal.c").write_text((tmp_path / "thermal.c").read_text() + "\n/* edited */\n")
    monkeypatch.setattr(native, "HERE", tmp_path)
    monkeypatch.setattr(native, "_LOADED", {})
    with pytest.raises(native.KernelsMissing, match=r"older than their source \(_thermal.so\).*emaspec.native.build"):
        native.load("thermal", {})


def test_a_missing_library_is_one_line_naming_the_build(tmp_path, monkeypatch):
    monkeypatch.setattr(native, "HERE", tmp_path)
    monkeypatch.setattr(native, "_LOADED", {})
    with pytest.raises(native.KernelsMissing, match=r"missing \(_thermal.so\): reinstall emaspec with a C compiler"):
        native.load("thermal", {})


def test_the_reduce_command_without_its_kernels_exits_2_in_one_line(tmp_path):
    """A copy of the package without its libraries, run as the command line: exit 2, one line, nothing written."""
    package = tmp_path / "emaspec"
    shutil.copytree(native.HERE.parent, package, ignore=shutil.ignore_patterns("_*.so", "__pycache__"))
    out = tmp_path / "out.yaml"
    spec = native.HERE.parent.parent / "specs" / "aileron.yaml"
    run = subprocess.run(
        [sys.executable, "-m", "emaspec", "reduce", "--no-config", str(spec), "-o", str(out)],
        capture_output=True, text=True, cwd=tmp_path, env={"PYTHONPATH": str(tmp_path), "PATH": ""}, timeout=120,
    )  # fmt: skip
    assert run.returncode == 2, run.stderr
    assert len(run.stderr.splitlines()) == 1 and "compiled kernels are missing" in run.stderr
    assert not out.exists()


def test_ptr_refuses_what_a_kernel_cannot_write_through():
    with pytest.raises(TypeError, match="C-contiguous float64"):
        native.ptr(np.zeros((4, 4))[:, 1])
    with pytest.raises(TypeError, match="C-contiguous float64"):
        native.ptr(np.zeros(3, dtype=np.float32))
    a = np.zeros(3)
    assert native.ptr(a) == a.ctypes.data
    assert native.ptr(a[1:]) == a.ctypes.data + 8  # a view: its own first element


@pytest.mark.parametrize("source", build.sources(), ids=lambda s: s.name)
def test_every_kernel_source_compiles_without_a_warning(source):
    """The install builds with warnings shown, not fatal (another compiler may warn of more); here they fail."""
    command = [*build.compiler(), *build.WARNINGS_AS_ERRORS, '-DEM_SOURCE_DIGEST="0"', str(source)]
    run = subprocess.run(command, capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
