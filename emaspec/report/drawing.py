"""Where the document's figures are drawn: here and now, or in worker processes beside the analyses.

Drawing (matplotlib) is most of a document's time, and each figure is independent of the
others and of everything computed after its data. Inside ``workers(n)``, every figure the
document builder asks for is handed to a pool of ``n`` processes and the builder goes on
(the next section, the next spec's analyses); ``finished(doc)`` then waits for the figures.
Outside it, a figure is drawn at once, here. The pool is the standard library's: a run
draws a handful of small figures, not the fleets' data (those go to Dask). The workers
are started by a fork server that has imported matplotlib once, so neither this process
nor each worker pays that import; they start at once, while this process checks and
verifies. A figure drawn in a worker is the same bytes as one drawn here (tested): the
drawing functions fix their style, size and metadata, whatever the process.
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import math
import multiprocessing
import os
import signal
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

from emaspec.errors import UsageError

_POOL: contextvars.ContextVar[ProcessPoolExecutor | None] = contextvars.ContextVar("emaspec_drawing", default=None)
# what a worker imports before its first figure (the fork server's, inherited by every worker)
PRELOAD = ("matplotlib.figure", "matplotlib.backends.backend_agg", "emaspec.report.figures")


def default_workers(load: float | None = None) -> int:
    """Worker processes for the figures: one a core this process may use that the last minute's
    load average leaves idle, at most 4 (a document has about a dozen figures; more processes
    would cost more in start-up than they save); 1 (drawn here) when none is idle.

    The workers cost CPU of their own (a fork server importing matplotlib, each worker loading
    the fonts: about 0.5 s), which pays where a core is free and is lost where none is: the
    aileron's PDF on this 2-core machine at a load of 2, 4.9 s with one process, 5.6 s with two
    (benchmarks/README.md). ``load``: the load average to use (default os.getloadavg's).
    """
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    if load is None:
        try:
            load = os.getloadavg()[0]
        except (AttributeError, OSError):  # not on this system: every core counted idle
            load = 0.0
    return max(1, min(4, cores, math.floor(cores - load + 0.5)))


def draw(fn: Callable[..., bytes], *args, **kwargs) -> bytes | Future:
    """``fn(*args, **kwargs)``, a figure's bytes: drawn now, or a Future of them inside ``workers``."""
    pool = _POOL.get()
    if pool is None:
        return fn(*args, **kwargs)
    return pool.submit(fn, *args, **kwargs)


@contextlib.contextmanager
def workers(n: int) -> Iterator[None]:
    """Figures asked for inside this block are drawn by ``n`` worker processes (``n`` <= 1: here).

    The workers start at once. Leaving the block ends them, the figures not yet drawn
    cancelled: collect them with ``finished`` inside it."""
    if n <= 1:
        yield
        return
    pool = ProcessPoolExecutor(n, mp_context=_context(), initializer=_start_worker)
    for _ in range(n):  # each submit starts a worker while none is idle: all n start now
        pool.submit(_ready)
    token = _POOL.set(pool)
    try:
        yield
    finally:
        _POOL.reset(token)
        pool.shutdown(wait=False, cancel_futures=True)


def finished(doc):
    """``doc`` (an emaspec.report.model.Document) with every figure drawn: waits for the workers."""
    from emaspec.report.model import Section

    def section(s: Section) -> Section:
        figures = tuple(dataclasses.replace(f, data=_result(f.data)) for f in s.figures)
        return dataclasses.replace(s, figures=figures, subsections=tuple(section(x) for x in s.subsections))

    return dataclasses.replace(doc, sections=tuple(section(s) for s in doc.sections))


def _result(data: bytes | Future) -> bytes:
    if not isinstance(data, Future):
        return data
    try:
        return data.result()
    except BrokenProcessPool:
        raise UsageError("a figure could not be drawn: its worker process ended (out of memory?)") from None


def _context():
    """A fork server where the system has one (it imports matplotlib once for every worker), else spawn.

    Not plain fork: this process may run threads (BLAS, the reduction's) by the time it asks for workers."""
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(["__main__", *PRELOAD])
    return context


def _start_worker() -> None:
    # Ctrl-C is the main process's: it stops the run and ends the pool; a worker says nothing
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _ready() -> None:
    """A first job: starts a worker and has it import what it draws with."""
    import emaspec.report.figures  # noqa: F401


__all__ = ["default_workers", "draw", "finished", "workers"]
