"""The files of a mission reduced on a Dask cluster (dask.distributed): a local one, or a running one.

Each file is one task (emaspec.reduction.reduce_file) whose result is small; the results
come back in the mission's order whatever the order the workers finish in, so the merges,
and the document, are those of the serial run byte for byte. At most a few tasks a worker
are in flight at a time (a sliding window): the client holds a bounded number of results,
whatever the size of the fleet. A worker's failure names the file, cancels what is left
and stops the run (emaspec.errors.UsageError, exit 2): nothing is written.

``workers`` starts a LocalCluster of that many worker threads in this process: the
compiled passes release the GIL (numba ``nogil``), and a thread costs no start-up, where a
spawned worker process imports numba and pyarrow and loads every compiled kernel again
(2-3 s of CPU each: 20 flights of 1 M samples took 8.9 s on two processes against 8.8 s
serially, 7.3 s on two threads); ``scheduler`` (or DASK_SCHEDULER_ADDRESS) is the address of a
running cluster, whose workers must have emaspec installed and read the files at the same
paths.
"""

from __future__ import annotations

import os
from collections import deque
from collections.abc import Callable, Iterator
from pathlib import Path

from emaspec.errors import EmaspecError, UsageError

WINDOW_PER_WORKER = 2  # tasks in flight a worker: one running, one queued


def _client(workers: int | None, scheduler: str | None):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise UsageError(
            "parallel reduction needs dask.distributed, which is not installed (pip install 'emaspec[parallel]')"
        ) from None
    address = scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS") if workers is None else None
    if address:
        try:
            return Client(address, timeout="30s"), None
        except (OSError, TimeoutError) as exc:
            raise UsageError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
    cluster = LocalCluster(
        n_workers=workers or 1, threads_per_worker=1, processes=False, dashboard_address=None, silence_logs=50
    )
    return Client(cluster), cluster


def reduce_files(
    spec, folder: Path, files: list, args: tuple, workers: int | None, scheduler: str | None, progress: Callable | None
) -> Iterator:
    """The results of reduce_file for ``files`` (emaspec.profile.files.DataFile), in their order."""
    from emaspec.reduction import reduce_file

    client, cluster = _client(workers, scheduler)
    try:
        n_workers = max(1, len(client.scheduler_info().get("workers", {})) or (workers or 1))
        window = WINDOW_PER_WORKER * n_workers
        pending: deque = deque()
        todo = iter(files)

        def submit() -> None:
            f = next(todo, None)
            if f is not None:
                future = client.submit(reduce_file, spec, f.index, folder, f.names, f.count, *args, None, pure=False)
                pending.append((f, future))

        for _ in range(window):
            submit()
        while pending:
            f, future = pending.popleft()
            try:
                result = future.result()
            except EmaspecError as exc:
                _cancel(client, pending)
                raise UsageError(str(exc)) from None
            except Exception as exc:  # a worker died, or something it raised that is not ours
                _cancel(client, pending)
                raise UsageError(f"{f.name}: the worker failed: {type(exc).__name__}: {exc}") from None
            submit()
            if progress:
                progress(result.stream.samples, 1)
            yield result
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _cancel(client, pending: deque) -> None:
    client.cancel([future for _, future in pending])
    pending.clear()
