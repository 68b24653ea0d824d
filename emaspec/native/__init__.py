"""emaspec's compiled kernels: C compiled when the package is installed, called through ctypes.

The loops of a reduction and of the time-domain verification (the saturated filter, the
fused accumulation, the 3-bar, rainflow, the junction history, the fronts' prefilter, the
thermal peaks) are C in emaspec/native/*.c, compiled at install by the build hook
(hatch_build.py, emaspec.native.build) into one shared library each. ctypes releases the GIL
for the length of every call, so the reading and work-behind threads run beside them.

:func:`load` finds a library, checks that it was built from the source beside it (the digest
it records), and gives it with the prototypes of its functions set; a missing or stale one is
a UsageError naming the command that builds it. Nothing is compiled at run time.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

from emaspec.errors import UsageError

HERE = Path(__file__).resolve().parent
SUFFIX = ".dll" if __import__("sys").platform == "win32" else ".so"

# ctypes types for the prototypes: pointers are passed as integers (ndarray.ctypes.data)
F64 = ctypes.c_double
I64 = ctypes.c_int64
PTR = ctypes.c_void_p


class KernelsMissing(UsageError):
    """The compiled kernels are absent or older than their source: exit 2, the build command said."""


_LOADED: dict[str, ctypes.CDLL] = {}


def load(name: str, prototypes: dict[str, tuple[object, tuple[object, ...]]]) -> ctypes.CDLL:
    """The library built from emaspec/native/``name``.c, with ``prototypes``: function -> (restype, argtypes)."""
    lib = _LOADED.get(name)
    if lib is not None:
        return lib
    import hashlib

    source = HERE / f"{name}.c"
    path = HERE / f"_{name}{SUFFIX}"
    rebuild = "reinstall emaspec with a C compiler on the PATH, or run: python -m emaspec.native.build"
    if not path.exists():
        raise KernelsMissing(f"emaspec's compiled kernels are missing ({path.name}): {rebuild}")
    try:
        lib = ctypes.CDLL(str(path))
    except OSError as exc:
        raise KernelsMissing(f"emaspec's compiled kernels do not load ({path.name}: {exc}): {rebuild}") from None
    digest = (ctypes.c_char * 65).in_dll(lib, "em_source_digest").value.decode()  # 64 hex digits and a NUL
    if source.exists() and digest != hashlib.sha256(source.read_bytes()).hexdigest():
        raise KernelsMissing(f"emaspec's compiled kernels are older than their source ({path.name}): {rebuild}")
    for function, (restype, argtypes) in prototypes.items():
        f = getattr(lib, function)
        f.restype = restype
        f.argtypes = argtypes
    _LOADED[name] = lib
    return lib


def ptr(array, dtype: str = "float64") -> int:
    """The address of a C-contiguous array of ``dtype`` (a kernel writes through it: never a copy)."""
    if array.dtype != dtype or not array.flags.c_contiguous:
        raise TypeError(f"a kernel needs a C-contiguous {dtype} array, got {array.dtype} {array.shape}")
    return array.__array_interface__["data"][0]  # as array.ctypes.data, in 1.0 us where that takes 1.6
