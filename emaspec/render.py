"""``emaspec render``: specs -> document model -> files, each written whole or not at all.

The library behind the command: check each spec (errors stop it), derive its drivers,
reduce its mission (or read ``--reduced``), build the document, and write every asked
format. Outputs are first made in memory, then written through temporary files and
renamed; a failure writes nothing more and removes what this render had written.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from emaspec.errors import UsageError
from emaspec.fileio import sha256_of, write_atomic, write_atomic_bytes


@dataclass(frozen=True)
class Rendered:
    spec: str
    files: tuple[Path, ...]


def load_reduced(path: Path):
    """A reduced-profile document written by ``emaspec reduce`` (YAML or JSON), validated."""
    import yaml
    from pydantic import ValidationError

    from emaspec.output.reduced import ReducedDocument

    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise UsageError(f"{path}: cannot read the reduced document: {str(exc).splitlines()[0]}") from None
    if not isinstance(data, dict) or data.get("emaspec_reduced") != 1:
        raise UsageError(f"{path}: not a reduced document (emaspec_reduced: 1)")
    try:
        return ReducedDocument.model_validate(data)
    except ValidationError as exc:
        first = exc.errors()[0]
        raise UsageError(f"{path}: {'.'.join(map(str, first['loc']))}: {first['msg']}") from None


def build(spec_path: Path, reduced=None, reduce: bool = True, use_config: bool = True, allow_outside: bool = False):
    """(FileReport, Document or None): the document of one spec, None when it has errors."""
    from emaspec.reduction import reduce_spec
    from emaspec.report.build import build_document
    from emaspec.runner import CheckOptions, compute_drivers

    drivers = compute_drivers(spec_path, CheckOptions(use_config=use_config, allow_outside=allow_outside), verify=True)
    report = drivers.check
    if any(f.level == "error" for f in report.findings):
        return report, None
    spec = report.loaded.spec
    if reduced is None and reduce and spec.mission is not None:
        limits = None
        if drivers.dynamics is not None and drivers.dynamics.feasible and drivers.dynamics.natural_frequency:
            from emaspec.analyses.verification import filter_limits

            limits = filter_limits(spec, drivers.dynamics, drivers.verification)
        reduced = reduce_spec(spec, spec_path, drivers.dynamics, limits=limits)
    sha = sha256_of(spec_path)
    doc = build_document(spec, report.loaded.source, spec_path.name, sha, drivers, reduced)
    return report, doc


def outputs_for(doc, stem: str, fmt: str, template_dir: Path | None) -> dict[str, bytes]:
    """{file name: bytes} of one format (Markdown brings its figure files)."""
    from emaspec.report import render as r

    if fmt == "markdown":
        text, figures = r.markdown(doc, stem, template_dir)
        return {f"{stem}.md": text.encode(), **figures}
    if fmt == "html":
        return {f"{stem}.html": r.html(doc, template_dir).encode()}
    if fmt == "typst":
        text, figures = r.typst_source(doc, stem, template_dir)
        return {f"{stem}.typ": text.encode(), **figures}
    if fmt == "pdf":
        return {f"{stem}.pdf": r.pdf(doc, template_dir)}
    if fmt == "reqif":
        return {f"{stem}.reqif": r.reqif(doc).encode()}
    if fmt == "json":
        return {f"{stem}.json": r.document_json(doc).encode()}
    raise UsageError(f"unknown format {fmt!r}")


def write_all(folder: Path, files: dict[str, bytes]) -> list[Path]:
    """Write every file whole; if one fails, remove the ones this call wrote, then raise."""
    written: list[Path] = []
    try:
        for name, data in files.items():
            path = folder / name
            write_atomic_bytes(path, data)
            written.append(path)
    except BaseException:
        for path in written:
            path.unlink(missing_ok=True)
        raise
    return written


__all__ = ["Rendered", "build", "load_reduced", "outputs_for", "write_all", "write_atomic"]
