"""A file's parts read on a thread of their own, a part ahead of the stream that checks them.

Decoding a Parquet batch or parsing a CSV block is C++ work that releases the GIL (Arrow's
own threads add nothing on one column chunk at a time), so on a machine of two cores the
next part is read while the stream checks, filters and reduces the current one. The parts
arrive in their order, each exactly as the source made it; an error of the source (a
ProfileError at its row) is raised in the consuming thread at the place of the part it
stopped at, after the parts before it. When the consumer stops early (its own error, or
it stops iterating), the reading thread stops too and the source is closed (its files).
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Iterable, Iterator

_POLL = 0.05  # [s] how often a reader blocked on a full queue looks whether the consumer left


def prefetched(parts: Iterable[dict], ahead: int = 1) -> Iterator[dict]:
    """``parts`` in order, read ``ahead`` parts ahead on a thread of their own (module docstring)."""
    slots: queue.Queue = queue.Queue(maxsize=ahead)
    stop = threading.Event()

    def put(item) -> bool:
        while not stop.is_set():
            try:
                slots.put(item, timeout=_POLL)
                return True
            except queue.Full:
                continue
        return False

    def read() -> None:
        source = iter(parts)
        try:
            for part in source:
                if not put(("part", part)):
                    return
            put(("end", None))
        except BaseException as exc:  # handed to the consumer, raised there in order
            put(("error", exc))
        finally:
            close = getattr(source, "close", None)
            if close is not None:
                close()

    reader = threading.Thread(target=read, daemon=True, name="emaspec-read")
    reader.start()
    try:
        while True:
            kind, value = slots.get()
            if kind == "part":
                yield value
            elif kind == "end":
                return
            else:
                raise value
    finally:
        stop.set()
        reader.join()
