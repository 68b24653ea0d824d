"""Freed memory goes back to the system while a long record streams (peak RSS flat in its length).

A reduction allocates and frees a chunk's columns and temporaries (megabytes each) once a
chunk. glibc's malloc serves such blocks by mmap at first, but raises its mmap threshold
after each free (up to 32 MiB), so later chunks land on the heap, which fragments and does
not shrink; Arrow's default pool (mimalloc) keeps freed pages for reuse too. Peak RSS then
creeps with the number of chunks instead of staying at one chunk's working set.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools

_M_MMAP_THRESHOLD = -3  # glibc <malloc.h>
#: blocks of at least this many bytes are mapped and unmapped on their own (a 128 k-row column)
MMAP_THRESHOLD = 1 << 20


@functools.cache
def release_freed_memory() -> bool:
    """Once a process: a fixed mmap threshold for glibc's malloc, and Arrow through malloc.

    Returns whether glibc took the threshold (False on another C library: nothing changed
    there, the reduction is the same, only its peak memory may creep).
    """
    import pyarrow as pa

    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        if not libc.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD):
            return False
    except (OSError, AttributeError):
        return False
    pa.set_memory_pool(pa.system_memory_pool())
    return True
