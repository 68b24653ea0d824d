"""Ctrl-C for the program: stop the run, say so in one line, exit 130, write nothing more.

Standard library only: the program (emaspec.__main__) installs this before it imports the
command line, so an interrupt while typer and numpy are being imported is handled too.
The library never installs it; only the program does.
"""

from __future__ import annotations

import atexit
import os
import signal
import sys
from collections.abc import Callable

EXIT = 130  # 128 + SIGINT, the shell's convention
MESSAGE = "emaspec: interrupted\n"
_REPEAT = 0.2  # [s] between KeyboardInterrupts raised again until one lands

_interrupted = False
_quick_exit = False


def interrupted() -> bool:
    """Whether Ctrl-C was pressed during this run."""
    return _interrupted


def check() -> None:
    """Raise KeyboardInterrupt if Ctrl-C was pressed: call before writing anything."""
    if _interrupted:
        raise KeyboardInterrupt


def exit_quickly() -> None:
    """Let :func:`run` end the process as soon as the output is flushed, without the
    interpreter's teardown of every module (0.06 s once numpy and pydantic are in, a sixth of
    a `check`), where the run leaves that teardown nothing that shows: no atexit callback
    (logging's, a finalizer's) and no thread to wait for. Else it exits as usual."""
    global _quick_exit
    _quick_exit = True


def _nothing_at_exit() -> bool:
    """No atexit callback and no thread but this one (CPython's atexit counts its callbacks)."""
    callbacks = getattr(atexit, "_ncallbacks", None)
    threading = sys.modules.get("threading")
    return callbacks is not None and callbacks() == 0 and (threading is None or threading.active_count() == 1)


def run(program: Callable[[], int | None]) -> None:
    """Run ``program`` (it returns an exit code) under the Ctrl-C handling, then exit."""
    sys.unraisablehook = _unraisable(sys.unraisablehook)
    signal.signal(signal.SIGINT, _on_sigint)
    try:
        code = program()
    except KeyboardInterrupt:
        code = EXIT
    if _interrupted:
        _calm()
        sys.stderr.write(MESSAGE)
        # not sys.exit: where a KeyboardInterrupt once crossed code run through PyRun_* (a C
        # extension's), CPython ends an exiting interpreter by SIGINT itself (status -2, not 130)
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(EXIT)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the run is over: a late Ctrl-C changes nothing
    if _quick_exit and _nothing_at_exit():
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        except (OSError, ValueError):
            pass  # a stream that cannot take its output: the usual exit says so, as it always has
        else:
            os._exit(code or 0)
    sys.exit(code or 0)


def _on_sigint(signum, frame) -> None:
    """First Ctrl-C: stop the run (KeyboardInterrupt); a second one ends the process at once."""
    global _interrupted
    if _interrupted:
        sys.stderr.write(MESSAGE)
        os._exit(EXIT)
    _interrupted = True
    if hasattr(signal, "setitimer"):
        # a KeyboardInterrupt raised inside a callback (a finalizer, an import lock) is
        # printed as "Exception ignored" and swallowed: raise it again until it lands
        signal.signal(signal.SIGALRM, _on_alarm)
        signal.setitimer(signal.ITIMER_REAL, _REPEAT, _REPEAT)
    _raise_outside_run(frame)


def _on_alarm(signum, frame) -> None:
    if _interrupted:
        _raise_outside_run(frame)


def _raise_outside_run(frame) -> None:
    # run() itself, outside its try, reads the flag instead: a KeyboardInterrupt escaping it
    # would end the process by SIGINT, without the message and the exit code
    if frame is None or frame.f_code not in (run.__code__, _calm.__code__):
        raise KeyboardInterrupt


def _calm() -> None:
    """Once the interrupt has landed: no more alarms, and a second Ctrl-C is ignored while we exit."""
    if hasattr(signal, "setitimer"):
        signal.signal(signal.SIGALRM, signal.SIG_IGN)
        signal.setitimer(signal.ITIMER_REAL, 0)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _unraisable(previous):
    def hook(unraisable) -> None:
        if not isinstance(unraisable.exc_value, KeyboardInterrupt):
            previous(unraisable)

    return hook
