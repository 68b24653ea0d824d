"""The chunk work done behind the reading thread (emaspec.reduction.accumulate._Behind).

Reference: the same calls made in a loop on one thread; the order of the calls is the
accumulators' contract (a rainflow count and a front are sequential), so it is checked
exactly, as are the error's and the thread's fate.
"""

from __future__ import annotations

import threading

import pytest

from emaspec.reduction.accumulate import _Behind


def test_work_runs_in_order_on_another_thread():
    seen, threads = [], set()

    def work(k):
        seen.append(k)
        threads.add(threading.get_ident())

    with _Behind() as behind:
        for k in range(500):
            behind.submit(work, k)
        behind.wait()
    assert seen == list(range(500))
    assert threads and threading.get_ident() not in threads


def test_an_error_behind_is_raised_in_the_reading_thread_and_later_work_skipped():
    seen = []

    def work(k):
        if k == 3:
            raise ValueError("bad chunk")
        seen.append(k)

    with pytest.raises(ValueError, match="bad chunk"), _Behind() as behind:
        for k in range(100):
            behind.submit(work, k)
        behind.wait()
    assert seen == [0, 1, 2]  # nothing after the failed chunk is added


def test_the_thread_ends_when_the_reading_fails():
    with pytest.raises(RuntimeError), _Behind() as behind:
        behind.submit(lambda: None)
        raise RuntimeError("the stream failed")
    assert not behind._thread.is_alive()
