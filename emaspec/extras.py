"""The optional parts of the install, and the one line that names the missing one.

``pip install emaspec`` is the gate: ``check`` (without --deep), ``rules``, ``schema``,
``init``. The commands that simulate, reduce or draw need an extra (pyproject.toml):

- ``analysis``: scipy, pyarrow, h5py (check --deep, drivers, compare, synth, reduce; the compiled
  kernels these need are C built with the package, emaspec.native);
- ``render``: the analysis extra, matplotlib, typst, jinja2 (render);
- ``parallel``: dask.distributed (reduce --workers, --scheduler);
- ``model``: the render extra, python-control and fmpy (export; emaspec.model.actuator); ``all``: every one.

A command asks :func:`need` before it imports anything of its extra, so a missing one is
a UsageError (exit 2, one line) and never a traceback from deep inside the run;
:func:`missing_extra` says the same of an import that failed anyway (emaspec.commands).
"""

from __future__ import annotations

from emaspec.errors import UsageError

#: extra -> the top-level modules it installs (as imported)
EXTRAS: dict[str, tuple[str, ...]] = {
    "analysis": ("scipy", "pyarrow", "h5py"),
    "render": ("scipy", "pyarrow", "h5py", "matplotlib", "typst", "jinja2"),
    "parallel": ("distributed",),
    "model": ("control", "fmpy"),
}

#: a module -> the smallest extra that brings it
_EXTRA_OF = {m: extra for extra in ("model", "parallel", "render", "analysis") for m in EXTRAS[extra]}


class MissingExtra(UsageError):
    """A command needs a part of the install that is not there: exit 2, the pip command said."""


def _installed(module: str) -> bool:
    import importlib.util

    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):  # a broken install, or a finder that refuses it
        return False


def message(what: str, module: str, extra: str) -> str:
    return f"{what} needs {module}, which is not installed: pip install 'emaspec[{extra}]'"


def need(extra: str, what: str) -> None:
    """Raise MissingExtra naming ``extra`` when a module of it is not installed; ``what``:
    the command that needs it (``"emaspec render"``)."""
    for module in EXTRAS[extra]:
        if not _installed(module):
            raise MissingExtra(message(what, module, extra))


def missing_extra(exc: BaseException) -> str | None:
    """The one-line message for an ImportError of a module an extra brings, else None."""
    name = getattr(exc, "name", None) or ""
    module = name.split(".")[0]
    extra = _EXTRA_OF.get(module)
    if not isinstance(exc, ImportError) or extra is None:
        return None
    return message("this command", module, extra)
