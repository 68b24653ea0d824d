"""The generated C is portable C99: it compiles with -std=c99 -Wall -Wextra -pedantic -Werror for every
linkage and frame (a receiver's compiler must not stop on it), and its constants are the model's."""

from __future__ import annotations

import subprocess

import pytest

from emaspec.model.fmu import find_compiler, fmi_headers, identifier_of, render_sources
from tests.model.conftest import needs_compiler


@needs_compiler
def test_every_source_compiles_as_strict_c99(built, generated, tmp_path):
    for b in (*built.values(), *generated.values()):
        ident = identifier_of(b.model)
        src = tmp_path / f"{ident}.c"
        src.write_bytes(render_sources(b.model)[f"sources/{ident}.c"])
        flags = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O2", "-c"]
        done = subprocess.run(
            [find_compiler(), *flags, f"-I{fmi_headers()}", "-o", str(tmp_path / "x.o"), str(src)],
            capture_output=True,
            text=True,
        )
        assert done.returncode == 0, (ident, done.stderr[:2000])


def test_no_compiler_on_path(monkeypatch, tmp_path):
    """With $CC unset and no cc, gcc or clang on PATH there is no compiler (the source-only case)."""
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setenv("PATH", str(tmp_path))
    assert find_compiler() is None
    pytest.importorskip("fmpy")
