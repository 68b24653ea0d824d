"""SOURCE_DATE_EPOCH, the date of a reproducible build: checked before anything reads it.

The variable is read by more than emaspec's document date. numpy reads it when numpy.f2py is
imported (``numpy/f2py/rules.py``: ``int(os.environ.get('SOURCE_DATE_EPOCH', time.time()))``,
then ``time.gmtime``), and scipy imports that at its own import (its array-API layer clones
the numpy namespace, f2py included): a value that is not an integer (or is empty) raised
ValueError there, and a 23-digit one OverflowError, an internal error of ``check --deep``,
``drivers``, ``reduce`` and ``render`` before emaspec could say a word. matplotlib's PDF and
SVG backends and typst read it too. So the program (emaspec.__main__) checks it before it
imports any of them, and the document date reads it through :func:`source_date`, which
refuses what it does not take instead of falling back to today's date.

The form taken is the one reproducible-builds.org specifies: ASCII digits, the seconds since
1970-01-01 00:00 UTC, here at most those of 9999-12-31 (the last day a date holds).
Standard library only: this runs before numpy is imported.
"""

from __future__ import annotations

import datetime
import os
import re
from collections.abc import Mapping

from emaspec.errors import UsageError

VARIABLE = "SOURCE_DATE_EPOCH"
LATEST = 253_402_300_799  # [s] 9999-12-31T23:59:59Z
_DIGITS = re.compile(r"[0-9]{1,12}")


def source_date(environ: Mapping[str, str] | None = None) -> datetime.date | None:
    """The UTC date SOURCE_DATE_EPOCH gives, None where it is unset; UsageError where it is set
    to anything but seconds since 1970 up to 9999-12-31 (empty, signed, fractional, too large)."""
    value = (os.environ if environ is None else environ).get(VARIABLE)
    if value is None:
        return None
    seconds = int(value) if _DIGITS.fullmatch(value) else None
    if seconds is None or seconds > LATEST:
        shown = repr(value) if len(value) <= 40 else f"{value[:40]!r}... ({len(value)} characters)"
        raise UsageError(
            f"{VARIABLE}={shown} is not a date: it must be the seconds since 1970-01-01 UTC, digits only, "
            f"at most {LATEST} (9999-12-31); set it so (e.g. $(git log -1 --format=%ct)) or unset it"
        )
    return datetime.datetime.fromtimestamp(seconds, datetime.UTC).date()
