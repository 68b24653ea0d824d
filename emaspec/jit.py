"""numba's start in an emaspec process: its checks of scipy skipped, since no emaspec kernel calls scipy.

The first compiled kernel a process loads (from numba's cache or compiled) makes numba load
every implementation it has (``CPUContext.load_additional_registries``), numba.np.arraymath
among them, whose import checks that a BLAS is there for ``np.dot`` by importing
``scipy.linalg.cython_blas``: the whole of scipy.linalg, about 0.2 s of a reduction's start
(benchmarks/cold_start.py) for a library none of emaspec's kernels calls (they are loops:
emaspec/physics/*_kernel.py, rainflow.py, emaspec/reduction/kernel.py; a kernel that did would
fail to compile, so the suite would say). numba's own import checks scipy's version the same
way (``import scipy``, 0.03-0.1 s), for the same BLAS.

skip_blas_check() makes scipy's modules not imported yet absent for the thread that executes
those two modules, while it does (scipy.linalg.cython_blas at least: scipy imported already
costs nothing more), which numba takes as "no
BLAS" (``_HAVE_BLAS = False``: np.dot and np.linalg unavailable *inside numba-compiled code*
of this process); scipy.linalg itself imports as usual before and after (MAT files read
through scipy.io). It is for the command line's process only (emaspec.__main__), never
done on import of the library: a notebook that uses emaspec may compile its own np.dot.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import sys
import threading

_TARGETS = ("numba", "numba.np.arraymath")  # numba's version check of scipy; its BLAS check
_HIDING: set[int] = set()  # the threads executing one of _TARGETS: scipy is absent for them alone


class _Finder(importlib.abc.MetaPathFinder):
    """Finds numba and numba.np.arraymath as the path finder does and executes them with scipy hidden
    from the thread that executes them (another thread importing scipy meanwhile gets it as usual)."""

    def find_spec(self, name, path, target=None):
        if (name == "scipy" or name.startswith("scipy.")) and threading.get_ident() in _HIDING:
            raise ModuleNotFoundError(f"{name} hidden from numba's start (emaspec.jit)", name=name)
        if name not in _TARGETS:
            return None
        spec = self._next_spec(name, path, target)
        if spec is None or spec.loader is None:
            return spec
        spec.loader = _HidingLoader(spec.loader)
        return spec

    def _next_spec(self, name, path, target):
        """The spec the finders after this one give (another import hook, an editable install's, the path
        finder): this finder only wraps what they find, it never finds a module they would not."""
        finders = sys.meta_path
        after = finders[finders.index(self) + 1 :] if self in finders else [importlib.machinery.PathFinder]
        for finder in after:
            find = getattr(finder, "find_spec", None)
            spec = find(name, path, target) if find is not None else None
            if spec is not None:
                return spec
        return None


class _HidingLoader(importlib.abc.Loader):
    def __init__(self, loader) -> None:
        self.loader = loader

    def __getattr__(self, name: str):  # the rest of the loader's protocol (resources, source): the real one's
        return getattr(self.loader, name)

    def create_module(self, spec):
        return self.loader.create_module(spec)

    def exec_module(self, module) -> None:
        me = threading.get_ident()
        _HIDING.add(me)  # import scipy.linalg.cython_blas -> ImportError -> _HAVE_BLAS = False
        try:
            self.loader.exec_module(module)
        finally:
            _HIDING.discard(me)
            if all(t in sys.modules for t in _TARGETS) and _FINDER in sys.meta_path:
                sys.meta_path.remove(_FINDER)


_FINDER = _Finder()


def skip_blas_check() -> None:
    """Skip numba's scipy checks in this process (before numba loads its implementations; else nothing)."""
    if _TARGETS[-1] not in sys.modules and _FINDER not in sys.meta_path:
        sys.meta_path.insert(0, _FINDER)
