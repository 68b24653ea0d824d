"""Parts read ahead on a thread of their own (emaspec.profile.readers.prefetch).

Reference: the source iterated directly; the order of the parts, the place of an error and
the closing of the source are the stream's contract, checked exactly.
"""

from __future__ import annotations

import threading

import pytest

from emaspec.profile.readers.base import ProfileError
from emaspec.profile.readers.prefetch import prefetched


def _source(n, fail_at=None, log=None):
    try:
        for k in range(n):
            if k == fail_at:
                raise ProfileError("p.csv", "not a number: 'x'", "f", k + 1)
            yield {"k": k, "thread": threading.get_ident()}
    finally:
        if log is not None:
            log.append("closed")


def test_parts_come_in_order_from_another_thread():
    parts = list(prefetched(_source(200)))
    assert [p["k"] for p in parts] == list(range(200))
    assert {p["thread"] for p in parts} != {threading.get_ident()}


def test_an_error_comes_after_the_parts_before_it():
    got = []
    with pytest.raises(ProfileError) as info:
        for part in prefetched(_source(50, fail_at=7)):
            got.append(part["k"])
    assert got == list(range(7)) and info.value.row == 8


def test_a_consumer_that_stops_stops_the_reader_and_closes_the_source():
    log = []
    stream = prefetched(_source(10_000, log=log))
    assert next(stream)["k"] == 0
    stream.close()
    assert log == ["closed"]
    assert not any(t.name == "emaspec-read" for t in threading.enumerate())
