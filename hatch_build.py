"""The wheel's build hook: compiles emaspec's C kernels (emaspec/native/build.py) into the package.

For an editable install (``pip install -e``) it also compiles the package's bytecode in the
source tree, as pip does a wheel's at install: the first run after installing is a warm one
(benchmarks/cold_start.py --cold). Python rewrites a module's bytecode when its source changes.

Without a C compiler the build goes on with a warning and no kernels: the gate (``check``,
``rules``, ``schema``, ``init``) needs none, and a command that does says how to build them
(emaspec.native.KernelsMissing, exit 2).
"""

from __future__ import annotations

import compileall
import importlib.util
import subprocess
import sys
from pathlib import Path

from hatchling.builders.hooks.plugin.interface import BuildHookInterface


class KernelsHook(BuildHookInterface):
    PLUGIN_NAME = "custom"

    def initialize(self, version: str, build_data: dict) -> None:
        if version == "editable":
            compileall.compile_dir(Path(self.root) / "emaspec", quiet=1)
        spec = importlib.util.spec_from_file_location("_emaspec_build", Path(self.root) / "emaspec/native/build.py")
        build = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(build)
        try:
            built = build.build_all()
        except (OSError, subprocess.CalledProcessError) as exc:
            sys.stderr.write(f"emaspec: the C kernels were not compiled ({exc}); reduce and --deep need them\n")
            return
        build_data["pure_python"] = False
        build_data["infer_tag"] = True
        build_data["artifacts"].extend(str(p.relative_to(self.root)) for p in built)
