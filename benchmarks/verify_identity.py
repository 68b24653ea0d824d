"""Before/after identity of the time-domain verification (not a test, not a benchmark of speed).

Run from the repository root: `python benchmarks/verify_identity.py OUT [--src SRC]`.
Writes into the folder OUT, for every spec under specs/ and every rule case under
tests/rule_cases/ with a dynamics section: the verification in process (the pass region's
maps and factors, the least pair, every check, the FilterLimits of filter_limits and of
mission_filter_limits, floats as their hex so that a last bit shows), then the outputs of
`emaspec check --deep`, `emaspec drivers -f json` and `emaspec render -f markdown,json`.
``--src SRC``: the emaspec to run (a source tree, e.g. ``git archive main | tar -x -C SRC``),
imported with PYTHONPATH=SRC; default this tree. Compare two runs with ``diff -r OUT1 OUT2``.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# -P: the working directory (ROOT, for the specs' relative paths) is not put first on
# sys.path, so PYTHONPATH decides which emaspec runs (without it a --baseline run imports
# this tree's emaspec from the working directory, not the baseline's)
PYTHON = (sys.executable, "-P")

# In process: every field of the verification, recursively; arrays as dtype, shape and bytes' sha256.
DUMP = r"""
import dataclasses, hashlib, math, sys
import numpy as np
import emaspec
from emaspec.analyses.dynamics import analyse_dynamics
from emaspec.analyses import verification as ver

def text(x, indent=""):
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        inner = indent + "  "
        body = "".join(f"{inner}{f.name}: {text(getattr(x, f.name), inner)}\n" for f in dataclasses.fields(x))
        return f"{type(x).__name__}\n{body}".rstrip("\n")
    if isinstance(x, np.ndarray):
        digest = hashlib.sha256(np.ascontiguousarray(x).tobytes()).hexdigest()
        head = f"ndarray {x.dtype} {x.shape} sha256 {digest}"
        if x.dtype == bool and x.ndim == 2:
            return head + "".join(f"\n{indent}  " + "".join("#" if b else "." for b in row) for row in x[::-1])
        if x.dtype == bool and x.ndim == 3:
            return head + "".join(f"\n{indent}  [{r}] " + text(x[r], indent + "  ") for r in range(x.shape[0]))
        return head + (" " + " ".join(v.hex() for v in x.tolist()) if x.dtype.kind == "f" else "")
    if isinstance(x, float):
        return x.hex()
    if isinstance(x, (tuple, list)):
        return "[" + "".join(f"\n{indent}  " + text(v, indent + "  ") for v in x) + (f"\n{indent}]" if x else "]")
    return repr(x)

spec = emaspec.load_spec(sys.argv[1]).spec
result = analyse_dynamics(spec)
v = ver.verify_dynamics(spec, result)
print("verify_dynamics:", text(v))
print("filter_limits:", text(ver.filter_limits(spec, result, v)) if v is not None else "-")
print("mission_filter_limits:", text(ver.mission_filter_limits(spec, result)) if result.feasible else "-")
"""


def _specs() -> list[Path]:
    out = []
    for path in sorted((ROOT / "specs").glob("*.yaml")) + sorted((ROOT / "tests" / "rule_cases").glob("*.yaml")):
        if any(line.startswith("dynamics:") for line in path.read_text().splitlines()):
            out.append(path)
    return out


def _run(args: list[str], env: dict) -> str:
    proc = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, env=env)
    return f"exit {proc.returncode}\n--- stdout\n{proc.stdout}--- stderr\n{proc.stderr}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--src", type=Path, default=ROOT, help="source tree of the emaspec to run")
    args = parser.parse_args()
    env = {**os.environ, "PYTHONPATH": str(args.src.resolve())}
    args.out.mkdir(parents=True, exist_ok=True)
    emaspec = [*PYTHON, "-m", "emaspec"]
    for spec in _specs():
        name = str(spec.relative_to(ROOT))
        parts = [f"# {name}", "## in process", _run([*PYTHON, "-c", DUMP, name], env)]
        parts += ["## check --deep", _run([*emaspec, "check", "--no-config", "--deep", name], env)]
        parts += ["## drivers -f json", _run([*emaspec, "drivers", "--no-config", "-f", "json", name], env)]
        with tempfile.TemporaryDirectory() as tmp:
            parts += [
                "## render -f markdown,json",
                _run([*emaspec, "render", "--no-config", "-f", "markdown,json", "-o", tmp, name], env).replace(
                    tmp, "OUT"
                ),
            ]
            for out in sorted(Path(tmp).rglob("*")):
                if out.is_file():
                    data = out.read_bytes()
                    try:
                        body = data.decode()
                    except UnicodeDecodeError:  # a figure: its bytes' digest
                        body = f"sha256 {hashlib.sha256(data).hexdigest()}"
                    parts += [f"### {out.relative_to(tmp)}", body]
        (args.out / (name.replace("/", "__") + ".txt")).write_text("\n".join(parts) + "\n")
        print(name, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
