"""Compiles emaspec's C kernels (emaspec/native/*.c) into shared libraries beside them.

Run at install by the wheel's build hook (hatch_build.py at the repository root) and by hand
after editing a kernel: ``python -m emaspec.native.build``. Standard library only: the build
hook loads this file by its path, before emaspec's dependencies are installed.

The flags keep the arithmetic the source's, the same bits on every x86-64 and ARM host: no
contraction of a*b + c into a fused multiply-add (``-ffp-contract=off``; gcc's default for GNU C
contracts wherever the target has FMA), no fast-math, the baseline instruction set (no
``-march=native``: a library built on one CPU runs, and gives the same numbers, on another).
Each library records the SHA-256 of its source (``em_source_digest``), which the loader
(emaspec.native) compares with the source beside it: a kernel edited and not rebuilt is
refused, never run stale.
"""

from __future__ import annotations

import hashlib
import os
import shlex
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
FLAGS = ("-O2", "-std=c11", "-fPIC", "-shared", "-ffp-contract=off", "-fno-fast-math", "-Wall")
WARNINGS_AS_ERRORS = ("-fsyntax-only", "-std=c11", "-Wall", "-Wextra", "-Werror")  # the suite's check of the sources
SUFFIX = ".dll" if sys.platform == "win32" else ".so"


def sources() -> list[Path]:
    return sorted(HERE.glob("*.c"))


def library_path(source: Path) -> Path:
    """emaspec/native/foo.c -> emaspec/native/_foo.so (loaded by ctypes, never imported)."""
    return source.with_name(f"_{source.stem}{SUFFIX}")


def digest(source: Path) -> str:
    return hashlib.sha256(source.read_bytes()).hexdigest()


def compiler() -> list[str]:
    """$CC, else the compiler Python was built with, else cc."""
    return shlex.split(os.environ.get("CC") or sysconfig.get_config_var("CC") or "cc")


def build(source: Path) -> Path:
    """Compile one kernel source into its library (written to a temporary name, then moved into place)."""
    out = library_path(source)
    with tempfile.TemporaryDirectory(prefix="emaspec-build-") as tmp:
        staged = Path(tmp) / out.name
        command = [
            *compiler(),
            *FLAGS,
            f'-DEM_SOURCE_DIGEST="{digest(source)}"',
            str(source),
            "-o",
            str(staged),
            "-lm",
        ]
        subprocess.run(command, check=True)
        os.replace(staged, out)
    return out


def build_all(names: list[str] | None = None) -> list[Path]:
    chosen = [s for s in sources() if not names or s.stem in names]
    return [build(s) for s in chosen]


if __name__ == "__main__":
    try:
        for path in build_all(sys.argv[1:]):
            print(f"built {path}")
    except (OSError, subprocess.CalledProcessError) as exc:
        sys.exit(f"emaspec: could not compile the kernels: {exc}")
