"""The package's layers: imports only point down (DESIGN.md, Layers; issue 12 item 6).

Every ``import emaspec...`` and ``from emaspec... import`` of every module, at module level
or inside a function (a deferred import is still a dependency), is read from the source.
A module may import its own package and any package of a lower layer, never one above.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "emaspec"

#: lowest first; the packages of one layer do not import each other upward either
LAYERS = (
    ("errors", "extras", "units", "fileio", "interrupt", "transaction", "sourcedate", "native"),  # native: C kernels
    ("physics", "spec", "reduced"),  # reduced: the `emaspec_reduced: 1` document's model, a file format as the spec is
    ("profile",),  # readers, validation, synthetic flights: handed what they need, never an analysis
    ("analyses",),
    ("reduction",),  # the pipeline: read, filter, transform, accumulate, merge, document
    ("checks",),
    ("runner",),
    ("model",),  # the specified actuator as an FMU and a python-control system (issue 21)
    ("output", "report"),
    ("render",),
    ("compare",),  # compiles each spec by render's own build (the documents it compares are render's)
    ("commands",),  # the commands' shared steps, and check without typer (the program's fast path)
    ("cli", "__main__"),
)
RANK = {name: rank for rank, names in enumerate(LAYERS) for name in names}
#: physics is pure (numpy, scipy, its C kernels): it reads no spec or document, and the formats import no physics
APART = {("physics", "spec"), ("spec", "physics"), ("physics", "reduced"), ("reduced", "physics")}


def _part(module: str) -> str:
    """The first-level part of an emaspec module name: emaspec.report.build -> report."""
    return module.split(".")[1] if "." in module else ""


def _imports(path: Path) -> list[tuple[int, str]]:
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            if node.module == "emaspec":
                out += [(node.lineno, f"emaspec.{a.name}") for a in node.names]
            elif node.module.startswith("emaspec."):
                out.append((node.lineno, node.module))
        elif isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names if a.name.startswith("emaspec.")]
    return out


def _modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE)
        if rel.parts[0] == "__init__.py":
            continue  # the lazy public API: it names the library's entry points, above every layer
        yield pytest.param(path, rel.parts[0].removesuffix(".py"), id=str(rel))


@pytest.mark.parametrize(("path", "part"), list(_modules()))
def test_imports_point_down(path, part):
    assert part in RANK, f"{part}: not in LAYERS; give it its layer"
    upward = []
    for line, module in _imports(path):
        target = _part(module)
        if target in ("", part, "__version__"):
            continue  # its own package, or the package's version
        assert target in RANK, f"{path.name}:{line}: {module} is in no layer"
        if RANK[target] > RANK[part] or (part, target) in APART:
            upward.append(f"{path.name}:{line} imports {module} ({part} -> {target})")
    assert not upward, "; ".join(upward)
