"""The document model to Markdown, HTML, Typst/PDF, ReqIF and JSON (no physics, no analysis here).

Templates are jinja2 files: ``templates/`` in the repository, shipped inside the wheel as
``emaspec/templates``; a ``template_dir`` given by the user overrides any of them by name.
"""

from __future__ import annotations

import base64
import json
import tempfile
from pathlib import Path

from markupsafe import Markup

from emaspec.errors import UsageError
from emaspec.report import markup
from emaspec.report.model import Attachment, Document, Figure, Strong

FORMATS = {".md": "markdown", ".html": "html", ".pdf": "pdf", ".typ": "typst", ".reqif": "reqif", ".json": "json"}


def _template_dirs(template_dir: Path | None) -> list[str]:
    here = Path(__file__).resolve().parent.parent
    dirs = [here / "templates", here.parent / "templates"]  # the wheel's, then the source tree's
    if template_dir is not None:
        if not template_dir.is_dir():
            raise UsageError(f"{template_dir}: no such template folder")
        dirs.insert(0, template_dir)
    return [str(d) for d in dirs if d.is_dir()]


def _finalize(fmt: str):
    """Every value a template prints, escaped for ``fmt``; markup made on purpose (Markup) passes."""

    def finalize(value):
        if isinstance(value, Markup):
            return value
        if isinstance(value, tuple) and all(isinstance(p, (str, Strong)) for p in value):
            return markup.inline(fmt, value)
        if fmt == "html":
            return value  # autoescape escapes it
        return markup.inline(fmt, "" if value is None else str(value))

    return finalize


def _environment(template_dir: Path | None, fmt: str):
    """A sandboxed jinja2 environment: a template (shipped or the user's) cannot reach Python's
    internals, run commands or read files outside its folders, and runs on a budget
    (emaspec.report.templates); it only reads the document model it is given."""
    import jinja2

    from emaspec.report.templates import BoundedEnvironment, FolderLoader

    env = BoundedEnvironment(
        loader=FolderLoader(_template_dirs(template_dir)),
        autoescape=fmt == "html",
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        finalize=_finalize(fmt),
    )
    env.filters.update(
        inline=lambda v: markup.inline(fmt, v),
        code=lambda v: markup.code(fmt, v),
        string=lambda v: Markup(markup.escape_typst_string(v)),  # inside a Typst string literal
        b64=lambda b: Markup(base64.b64encode(b).decode("ascii")),
    )
    env.bound_filters()
    env.globals.update(heading=lambda level: Markup("#" * int(level)))
    return env


_FORMAT_OF_TEMPLATE = {"document.md.j2": "markdown", "document.html.j2": "html", "document.typ.j2": "typst"}


def _render(name: str, doc: Document, template_dir: Path | None, figure_file=lambda f: f.name) -> str:
    import jinja2
    from jinja2.sandbox import SecurityError

    from emaspec.errors import EmaspecError
    from emaspec.report.templates import TemplateRefused, generate_bounded, template_line

    env = _environment(template_dir, _FORMAT_OF_TEMPLATE[name])
    try:
        return generate_bounded(env.get_template(name), doc=doc, figure_file=figure_file)
    except TemplateRefused as exc:
        raise UsageError(f"template {name}: refused: {exc}") from None
    except SecurityError as exc:
        raise UsageError(f"template {name}: refused by the sandbox: {exc}") from None
    except jinja2.TemplateError as exc:
        where = f"{exc.filename}:{exc.lineno}" if getattr(exc, "lineno", None) else name
        raise UsageError(f"template {where}: {exc.message or exc}") from None
    except RecursionError:
        raise UsageError(
            f"template {name}: refused: it includes, extends or calls itself too deeply (Python's recursion limit)"
        ) from None
    except MemoryError:
        raise UsageError(f"template {name}: refused: it ran out of memory") from None
    except EmaspecError:
        raise
    except Exception as exc:  # a template's own error (1/0, a bad operand): located, not a traceback
        where = template_line(exc, env.loader.folders)
        if where is None:
            raise
        raise UsageError(f"template {where}: {type(exc).__name__}: {exc}") from None


def figure_files(doc: Document, stem: str) -> dict[str, bytes]:
    """The figures' files beside a document, named after its stem (``tvc.fig-bode.svg``)."""
    return {f"{stem}.{f.name}": f.data for f in doc.figures()}


def markdown(doc: Document, stem: str, template_dir: Path | None = None) -> tuple[str, dict[str, bytes]]:
    """Markdown text and its figure files {file name: SVG bytes}, named after the document's stem."""
    return _render("document.md.j2", doc, template_dir, lambda f: f"{stem}.{f.name}"), figure_files(doc, stem)


def html(doc: Document, template_dir: Path | None = None) -> str:
    """One self-contained HTML file (figures inline as data URIs)."""
    return _render("document.html.j2", doc, template_dir)


def typst_source(doc: Document, stem: str, template_dir: Path | None = None) -> tuple[str, dict[str, bytes]]:
    """Typst source and its figure files, named after the document's stem."""
    return _render("document.typ.j2", doc, template_dir, lambda f: f"{stem}.{f.name}"), figure_files(doc, stem)


def pdf(doc: Document, template_dir: Path | None = None) -> bytes:
    """The PDF, compiled by Typst in a temporary folder (its figures beside the source).

    The folder is the system's (``TMPDIR``): one that cannot be made or written (full,
    read-only, missing) is a UsageError that says so. ``render`` makes every output before it
    writes one, so the old outputs are then kept whole. A folder that cannot be removed
    afterwards does not cost the PDF made in it.
    """
    import typst

    source, files = typst_source(doc, "document", template_dir)
    try:
        with tempfile.TemporaryDirectory(prefix="emaspec-typst-", ignore_cleanup_errors=True) as tmp:
            folder = Path(tmp)
            (folder / "document.typ").write_text(source, encoding="utf-8")
            for name, data in files.items():
                (folder / name).write_bytes(data)
            try:
                return typst.compile(str(folder / "document.typ"), root=str(folder))
            except Exception as exc:
                first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
                raise UsageError(f"typst could not compile the document: {first}") from None
    except OSError as exc:
        where = exc.filename or tempfile.gettempdir()
        raise UsageError(
            f"cannot make the PDF: its temporary folder (TMPDIR) failed: {where}: {exc.strerror or exc};"
            " nothing written, the old outputs were kept"
        ) from None


def document_json(doc: Document) -> str:
    """The document model as JSON (figures by file name, not inline; bold runs as {"strong": text})."""

    def conv(x):
        if isinstance(x, Figure):
            return {"id": x.id, "number": x.number, "title": x.title, "file": x.name}
        if isinstance(x, Strong):
            return {"strong": x.text}
        if isinstance(x, Attachment):
            return {"file": x.name, "description": x.description, "size": x.size, "sha256": x.sha256}
        if hasattr(x, "__dataclass_fields__"):
            return {k: conv(getattr(x, k)) for k in x.__dataclass_fields__}
        if isinstance(x, (list, tuple)):
            return [conv(v) for v in x]
        return x

    return json.dumps(conv(doc), indent=2, ensure_ascii=False) + "\n"


def reqif(doc: Document) -> str:
    """ReqIF 1.2, its times the document's date: byte-identical for the same inputs and date."""
    from emaspec.report.reqif import render_reqif

    return render_reqif(doc, f"{doc.date}T00:00:00Z")
