"""``emaspec render``: specs -> document models -> files, every output of the run written or none.

The library behind the command: check each spec (errors stop the run), derive its drivers,
reduce its mission (or read ``--reduced``, which must come from the same spec), build the
document, make every asked format in memory, then write all of it as one transaction
(emaspec.transaction): a failure, an interrupt or a kill never leaves a mix of old and new
outputs. Two outputs that would land on the same file (two specs called ``actuator.yaml``
in different folders, an output over an input) are refused before anything is written.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path

from emaspec.errors import UsageError
from emaspec.fileio import PathProblem, real_path, refuse_overwriting, sha256_of
from emaspec.report import drawing

# format name -> its file extension; every name and alias the command line accepts
EXTENSIONS = {"markdown": ".md", "html": ".html", "pdf": ".pdf", "typst": ".typ", "reqif": ".reqif", "json": ".json"}
ALIASES = {"md": "markdown", "htm": "html", "typ": "typst", "xml": "reqif"}
SUFFIXES = {**{ext: fmt for fmt, ext in EXTENSIONS.items()}, ".markdown": "markdown", ".htm": "html"}
FIGURED = ("markdown", "html", "typst", "pdf")  # the formats that show the figures


def format_name(name: str) -> str:
    """A format as named on the command line (``md``, ``Markdown``, ``typ``...) -> its canonical name."""
    key = name.strip().lower()
    key = ALIASES.get(key, key)
    if key not in EXTENSIONS:
        known = ", ".join(sorted(EXTENSIONS))
        raise UsageError(f"unknown format {name!r}; known: {known} (aliases: {', '.join(sorted(ALIASES))})")
    return key


@dataclass(frozen=True)
class Target:
    """Where one format goes: a folder, and the file stem (None: each spec's own stem)."""

    folder: Path
    stem: str | None
    fmt: str
    given: Path  # the -o as given, for messages


def plan_targets(outputs: list[Path], formats: list[str], n_specs: int) -> list[Target]:
    """The targets of ``-o`` and ``-f``: a file output takes its format from its extension, a folder
    output every ``-f`` format. A conflict (``-o x.pdf -f html``) is a usage error."""
    formats = list(dict.fromkeys(format_name(f) for f in formats))
    targets: list[Target] = []
    for out in outputs:
        suffix = out.suffix.lower()
        if out.is_dir() or not suffix:
            if not formats:
                raise UsageError(f"{out}: a folder output needs --format")
            targets += [Target(out, None, f, out) for f in formats]
            continue
        if suffix not in SUFFIXES:
            known = ", ".join(sorted(SUFFIXES))
            raise UsageError(f"{out}: unknown output extension {suffix}; known: {known} (or a folder)")
        if n_specs > 1:
            raise UsageError(f"{out}: several specs need a folder as output (with --format)")
        fmt = SUFFIXES[suffix]
        if formats and fmt not in formats:
            raise UsageError(
                f"-o {out} is {fmt} by its extension, but --format asks {', '.join(formats)}: "
                "give a folder for --format, or drop --format"
            )
        targets.append(Target(out.parent, out.stem, fmt, out))
    if formats and not any(t.stem is None for t in targets):
        missing = [f for f in formats if f not in {t.fmt for t in targets}]
        if missing:
            raise UsageError(f"--format {', '.join(missing)} has no output: give a folder (-o DIR)")
    return targets


def load_reduced(path: Path):
    """A reduced-profile document written by ``emaspec reduce`` (YAML or JSON), validated
    (its numbers and its content digest: emaspec.reduced.read_reduced)."""
    from emaspec.reduced import read_reduced

    return read_reduced(path)


def check_reduced_matches(reduced, reduced_path: Path, spec, spec_path: Path, sha: str) -> str | None:
    """None when ``reduced`` was made from this very spec (same actuator id, same file digest);
    else the mismatch in words, naming both."""
    recorded = reduced.spec or {}
    same = recorded.get("id") == spec.actuator.id and recorded.get("sha256") == sha
    if same:
        return None
    return (
        f"{reduced_path} was reduced from {recorded.get('id')} ({recorded.get('file')}, sha256 "
        f"{str(recorded.get('sha256'))[:12]}…), but the spec rendered is {spec.actuator.id} "
        f"({spec_path}, sha256 {sha[:12]}…)"
    )


def build(
    spec_path: Path,
    reduced=None,
    reduce: bool = True,
    use_config: bool = True,
    allow_outside: bool = False,
    reduced_note: str | None = None,
    figures: bool = True,
    config: Path | None = None,
):
    """(FileReport, Document or None): the document of one spec, None when it has errors.

    ``figures`` False leaves the figures out (ReqIF and JSON carry none): much faster. Inside
    emaspec.report.drawing.workers the figures are Futures until emaspec.report.drawing.finished."""
    from emaspec.reduction import reduce_spec
    from emaspec.report.build import build_document
    from emaspec.runner import CheckOptions, compute_drivers

    options = CheckOptions(use_config=use_config, allow_outside=allow_outside, config=config)
    drivers = compute_drivers(spec_path, options, verify=True)
    report = drivers.check
    if any(f.level == "error" for f in report.findings):
        return report, None
    spec = report.loaded.spec
    if reduced is None and reduce and spec.mission is not None:
        limits = None
        if drivers.dynamics is not None and drivers.dynamics.feasible and drivers.dynamics.natural_frequency:
            from emaspec.analyses.verification import filter_limits

            limits = filter_limits(spec, drivers.dynamics, drivers.verification)
        reduced = reduce_spec(spec, spec_path, drivers.dynamics, limits=limits, allow_outside=allow_outside)
    sha = sha256_of(spec_path)
    doc = build_document(
        spec, report.loaded.source, spec_path.name, sha, drivers, reduced, figures=figures, reduced_note=reduced_note
    )
    return report, doc


def outputs_for(doc, stem: str, fmt: str, template_dir: Path | None) -> dict[str, bytes]:
    """{file name: bytes} of one format (Markdown and Typst bring their figure files), and the files the
    document cites (its equivalent test profiles)."""
    from emaspec.report import render as r

    attached = {a.name: a.data for a in doc.attachments}
    return {**_format_files(r, doc, stem, fmt, template_dir), **attached}


def _format_files(r, doc, stem: str, fmt: str, template_dir: Path | None) -> dict[str, bytes]:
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


@dataclass
class RenderRun:
    """What a render run did: the specs with errors (nothing written then), the files written."""

    failed: list = field(default_factory=list)  # FileReports of specs with error-level findings
    written: list[Path] = field(default_factory=list)
    documents: list[Path] = field(default_factory=list)  # the documents among them (no figures)
    attachments: list[Path] = field(default_factory=list)  # the files the documents cite (test profiles)
    warnings: list[str] = field(default_factory=list)  # journals of other transactions refused, left alone


def render_run(
    spec_paths: str | os.PathLike | Iterable[str | os.PathLike],
    outputs: str | os.PathLike | Iterable[str | os.PathLike],
    formats: str | Iterable[str] | None = None,
    *,
    reduced_path: str | os.PathLike | None = None,
    reduced_mismatch_ok: bool = False,
    reduce: bool = True,
    template_dir: str | os.PathLike | None = None,
    use_config: bool = True,
    allow_outside: bool = False,
    jobs: int | None = None,
    config: str | os.PathLike | None = None,
    progress: Callable[[str], None] | None = None,
) -> RenderRun:
    """Render every spec to every target as one transaction; a spec with errors means nothing is written.

    ``emaspec render PATH... -o OUT... -f FORMATS`` with the same defaults: ``spec_paths`` spec files
    or folders of specs, ``outputs`` files or folders, each a ``str`` or ``os.PathLike`` or a list
    of them (one ``str`` is one path); ``formats`` names, comma-separated or a list (``-f``).

    The figures are drawn by ``jobs`` worker processes (default: one an idle core, at most 4,
    emaspec.report.drawing.default_workers; 1 draws them in this process) while the next spec
    is checked, verified and reduced; the bytes are the same either way. ``config``: the
    configuration file (``--config``) instead of the nearest one; ``progress(stage)`` is told of
    each stage as it starts (``"tvc.yaml (2 of 2): check and analyses"``, ``"tvc.yaml: figures"``).

    Raises UsageError (exit 2) before writing anything for: a bad option, a reduced document
    of another spec (unless ``reduced_mismatch_ok``), two outputs on one file, an output over
    an input, a failed format (template, Typst), or files that cannot be written.
    """
    from emaspec import transaction
    from emaspec.fileio import as_paths
    from emaspec.runner import spec_files

    spec_paths = spec_files(spec_paths)  # folders to their specs, as the command line's PATH
    outputs = as_paths(outputs)
    formats = [f for v in ([formats] if isinstance(formats, str) else formats or ()) for f in v.split(",") if f.strip()]
    reduced_path = None if reduced_path is None else Path(reduced_path)
    template_dir = None if template_dir is None else Path(template_dir)
    if not spec_paths:
        raise UsageError("no spec files to render")
    targets = plan_targets(outputs, formats, len(spec_paths))
    shared = load_reduced(reduced_path) if reduced_path else None
    if shared is not None and len(spec_paths) > 1:
        raise UsageError("--reduced applies to one spec")
    config = None if config is None else Path(config)
    tell = progress or (lambda stage: None)
    run = RenderRun()
    files: dict[Path, tuple[bytes, Path]] = {}  # resolved target -> (bytes, the spec it is of)
    shown: dict[Path, Path] = {}  # resolved target -> the path as the user will read it
    inputs = _inputs(spec_paths, reduced_path, template_dir)
    figured = any(t.fmt in FIGURED for t in targets)
    workers = (jobs if jobs is not None else drawing.default_workers()) if figured else 1
    with drawing.workers(workers):
        built = _build_all(
            run,
            spec_paths,
            shared,
            reduced_path,
            reduced_mismatch_ok,
            (reduce, use_config, allow_outside, figured, config),
            tell,
        )
        if run.failed:
            return run  # all or nothing: a spec with errors writes nothing for any spec
        for path, doc in built:
            if figured:
                tell(f"{path.name}: figures")
            doc = drawing.finished(doc)
            tell(f"{path.name}: {', '.join(dict.fromkeys(t.fmt for t in targets))}")
            _collect(doc, path, targets, template_dir, inputs, files, shown, run)
    from emaspec.fileio import refuse_leaving_tree

    for target in shown.values():  # a linked output folder must not take the outputs out of the tree
        refuse_leaving_tree(target, allow_outside)
    for folder in sorted({p.parent for p in shown.values()}):
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UsageError(f"{folder}: cannot create: {exc.strerror}") from None
    tell(f"writing {len(shown)} files")
    written = transaction.write_files({shown[k]: data for k, (data, _) in files.items()})
    run.written = list(shown.values())
    run.warnings = written.refused
    return run


def _build_all(run, spec_paths, shared, reduced_path, mismatch_ok, how, tell):
    """[(spec, document)] of every spec without errors; the others' reports go to ``run.failed``.
    ``how``: (reduce, use_config, allow_outside, figures, config) as :func:`build` takes them."""
    reduce, use_config, allow_outside, figures, config = how
    built = []
    for i, path in enumerate(spec_paths, 1):
        counted = f" ({i} of {len(spec_paths)})" if len(spec_paths) > 1 else ""
        tell(f"{path.name}{counted}: check and analyses")
        note = None
        if shared is not None:
            from emaspec.spec.load import parse_spec

            parsed = parse_spec(path)
            if parsed.spec is not None:
                mismatch = check_reduced_matches(shared, reduced_path, parsed.spec, path, sha256_of(path))
                if mismatch and not mismatch_ok:
                    raise UsageError(f"{mismatch}; give --reduced-mismatch-ok to render it anyway")
                note = mismatch
        report, doc = build(
            path,
            shared,
            reduce=reduce,
            use_config=use_config,
            allow_outside=allow_outside,
            reduced_note=note,
            figures=figures,
            config=config,
        )
        if doc is None:
            run.failed.append(report)
        else:
            built.append((path, doc))
    return built


def _collect(doc, path: Path, targets, template_dir, inputs, files: dict, shown: dict, run: RenderRun) -> None:
    """Every file of ``doc`` for every target, in memory (``files``, ``shown``), refused where two
    outputs would land on one file or an output on an input."""
    attached = {a.name for a in doc.attachments}
    for t in targets:
        made = outputs_for(doc, t.stem or path.stem, t.fmt, template_dir)
        refuse_overwriting([t.folder / name for name in made], inputs)
        for name, data in made.items():
            target = t.folder / name
            try:
                key = real_path(target)
            except PathProblem as exc:
                raise UsageError(f"{target}: cannot write: {exc}") from None
            if key in files and (files[key][1] != path or files[key][0] != data):
                other = files[key][1]
                raise UsageError(
                    f"{other} and {path} would both write {target}: render specs of the same file name "
                    "to separate folders (one -o each), or rename one"
                )
            files[key] = (data, path)
            shown[key] = target
            if name in attached and target not in run.attachments:
                run.attachments.append(target)
        run.documents.append(t.folder / f"{t.stem or path.stem}{EXTENSIONS[t.fmt]}")


def _inputs(spec_paths: list[Path], reduced_path: Path | None, template_dir: Path | None) -> list[Path]:
    """Every file the run reads: the specs, their profiles, the reduced document, the templates.

    Compared with the outputs by emaspec.fileio.refuse_overwriting (symlinks, ``..`` and hard
    links resolved; a path no system opens is left to the check that reports it).
    """
    from emaspec.spec.load import parse_spec

    found: list[Path] = []
    for path in spec_paths:
        found.append(path)
        try:
            spec = parse_spec(path).spec
        except UsageError:
            spec = None
        if spec is not None:
            from emaspec.profile.files import mission_files

            found += [path.parent / name for f in mission_files(spec, path.parent) for name in f.names]
    if reduced_path is not None:
        found.append(reduced_path)
    if template_dir is not None and template_dir.is_dir():
        found += list(template_dir.iterdir())
    return found


__all__ = ["RenderRun", "build", "format_name", "load_reduced", "outputs_for", "plan_targets", "render_run"]
