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

Bounds. A local cluster has at most one worker a file and one a core (worker_count): more
only start threads that wait (``--workers 1024`` on four files ran past two minutes). A
running cluster's address is checked before anything connects to it (check_address):
``tcp://HOST:PORT`` or ``HOST:PORT`` only, the transports emaspec can open without
further configuration; and the service there must greet as a Dask scheduler does, within
HANDSHAKE_TIMEOUT, before dask.distributed is handed the address (probe): Dask reads the
length of the peer's first message from its first 8 bytes and allocates it, so a service
that answers with other bytes made it ask for exabytes (MemoryError).
"""

from __future__ import annotations

import os
from collections import deque
from collections.abc import Callable, Iterator
from pathlib import Path

from emaspec.errors import EmaspecError, UsageError

WINDOW_PER_WORKER = 2  # tasks in flight a worker: one running, one queued
HANDSHAKE_TIMEOUT = 10.0  # [s] to connect to a running scheduler and read its greeting
MAX_HANDSHAKE = 1 << 20  # [bytes] a scheduler's greeting is a small msgpack message (about 200 bytes)
ADDRESS_FORM = "tcp://HOST:PORT (or HOST:PORT)"


def cores() -> int:
    """The cores this process may run on (its CPU affinity, else the machine's count)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def worker_count(requested: int, files: int) -> int:
    """The workers of a local cluster for ``requested`` and ``files``: at most one a file and one a core.

    A file is one task, reduced by one worker thread, and each thread's compiled pass keeps a
    core busy: a worker past either count has nothing to do but start up and wait.
    """
    return max(1, min(int(requested), max(1, files), cores()))


def workers_note(requested: int, files: int) -> str | None:
    """What ``--workers`` became when capped (worker_count), in one line; None when it was not."""
    used = worker_count(requested, files)
    if used >= requested or files == 0:  # no file: the reduction refuses the mission, nothing to cap
        return None
    return (
        f"--workers {requested}: {used} worker{'s' if used > 1 else ''} started, at most one a file"
        f" ({files}) and one a core ({cores()})"
    )


def check_address(address: str) -> tuple[str, int]:
    """(host, port) of a running scheduler's ``address``; UsageError for any other form.

    ``tcp://HOST:PORT`` or ``HOST:PORT`` (Dask's default transport), an IPv6 host in brackets.
    Refused: another transport (``inproc://`` lives in one process, ``tls://`` needs
    certificates emaspec is not given, ``ucx://`` its own library, ``file://`` is none), a
    missing or out-of-range port, a path, a user name, an empty host.
    """
    from urllib.parse import urlsplit

    text = address.strip() if isinstance(address, str) else ""
    where = f"--scheduler (or DASK_SCHEDULER_ADDRESS) {address!r}"
    scheme, sep, rest = text.partition("://")
    if not sep:
        scheme, rest = "tcp", text
    if scheme.lower() != "tcp":
        raise UsageError(
            f"{where}: the {scheme}:// transport is not supported; give {ADDRESS_FORM}, a scheduler started"
            " with `dask scheduler` (its default transport)"
        )
    try:
        parts = urlsplit(f"tcp://{rest}")
        host, port = parts.hostname, parts.port
    except ValueError as exc:
        raise UsageError(f"{where}: not an address ({exc}); give {ADDRESS_FORM}") from None
    if not host or port is None or port == 0 or parts.path or parts.query or parts.fragment or "@" in rest:
        raise UsageError(f"{where}: not an address with a host and a port from 1 to 65535; give {ADDRESS_FORM}")
    return host, port


def probe(address: str, timeout: float | None = None) -> None:
    """Check that a Dask scheduler answers at ``address`` before dask.distributed connects to it.

    A scheduler writes its handshake as soon as a connection opens: an 8-byte length, then
    that many bytes of frames (distributed.comm.tcp). Anything else within ``timeout``
    (HANDSHAKE_TIMEOUT) seconds, as a whole (no answer, a length past MAX_HANDSHAKE, frames
    that do not parse, the connection refused or closed), is a UsageError naming the address.
    """
    import socket
    import struct
    import time

    host, port = check_address(address)
    timeout = HANDSHAKE_TIMEOUT if timeout is None else timeout
    where = f"--scheduler {address}"
    deadline = time.monotonic() + timeout

    def receive(sock, n: int) -> bytes:
        data = bytearray()
        while len(data) < n:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError
            sock.settimeout(left)
            chunk = sock.recv(min(n - len(data), 65536))
            if not chunk:
                raise UsageError(f"{where}: the connection closed before a Dask scheduler's greeting")
            data += chunk
        return bytes(data)

    try:
        with socket.create_connection((host, port), timeout=timeout) as sock:
            (size,) = struct.unpack("<Q", receive(sock, 8))
            if not 0 < size <= MAX_HANDSHAKE:
                raise UsageError(
                    f"{where}: not a Dask scheduler: its first message claims {size} bytes (a scheduler's"
                    f" greeting is under {MAX_HANDSHAKE})"
                )
            greeting = receive(sock, size)
    except TimeoutError:
        raise UsageError(f"{where}: no Dask scheduler's greeting within {timeout:g} s") from None
    except OSError as exc:
        raise UsageError(f"{where}: cannot connect: {exc.strerror or exc}") from None
    try:
        from distributed.protocol.utils import unpack_frames

        frames, missing = unpack_frames(greeting, partial=True)
        if missing or not frames:
            raise ValueError("frames missing")
    except Exception:  # whatever the bytes make the parser raise: they are not a scheduler's
        raise UsageError(f"{where}: not a Dask scheduler: its greeting is not Dask frames") from None


def _client(workers: int | None, scheduler: str | None, files: int = 1):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise UsageError(
            "parallel reduction needs dask.distributed, which is not installed (pip install 'emaspec[parallel]')"
        ) from None
    address = scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS") if workers is None else None
    if address:
        probe(address)
        try:
            return Client(address, timeout=f"{HANDSHAKE_TIMEOUT:g}s"), None
        except (OSError, TimeoutError) as exc:
            raise UsageError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
        except Exception as exc:  # it greeted, then spoke otherwise (MemoryError, a decoding error)
            raise UsageError(
                f"the service at {address} is not a Dask scheduler emaspec can use: {type(exc).__name__}: {exc}"
            ) from None
    cluster = LocalCluster(
        n_workers=worker_count(workers or 1, files),
        threads_per_worker=1,
        processes=False,
        dashboard_address=None,
        silence_logs=50,
    )
    return Client(cluster), cluster


def reduce_files(
    spec, folder: Path, files: list, args: tuple, workers: int | None, scheduler: str | None, progress: Callable | None
) -> Iterator:
    """The results of reduce_file for ``files`` (emaspec.profile.files.DataFile), in their order."""
    from emaspec.reduction import reduce_file

    client, cluster = _client(workers, scheduler, len(files))
    try:
        n_workers = max(1, len(client.scheduler_info().get("workers", {})) or worker_count(workers or 1, len(files)))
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
