"""The files of a mission reduced on a Dask cluster (dask.distributed): a local one, or a running one.

Each file is one task (emaspec.reduction.reduce_file) whose result is small; the results
come back in the mission's order whatever the order the workers finish in, so the merges,
and the document, are those of the serial run byte for byte. At most a few tasks a worker
are in flight at a time (a sliding window): the client holds a bounded number of results,
whatever the size of the fleet. A worker's failure names the file, cancels what is left
and stops the run (emaspec.errors.UsageError, exit 2): nothing is written.

``workers`` starts a LocalCluster of that many worker threads in this process: the
compiled passes release the GIL (C called through ctypes, emaspec.native), and a thread costs
no start-up, where a spawned worker process imports pyarrow and the rest again (with numba's
kernels, 2-3 s of CPU each: 20 flights of 1 M samples took 8.9 s on two processes against 8.8 s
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

A running cluster's workers must run this emaspec: before the first task, every worker
answers with its identity (identity: emaspec's version, a digest of the package's files,
Python's, numpy's and pyarrow's versions and the C library's, whose libm the kernels call: any
of them changes the numbers) and
whether it sees the spec's folder at the same absolute path; a worker that differs stops
the run before any work (UsageError naming the worker and what differs).

A worker lost mid-run (killed, out of memory, its machine gone): the scheduler hands the
file it was reducing to another worker (Dask's ``distributed.scheduler.allowed-failures``,
3 by default), and since a file's result depends only on the file, the document is the
serial one byte for byte. A file whose workers die more often than that is named and the
run stops (exit 2, nothing written); so it does when no worker is left for NO_WORKER_TIMEOUT,
or the scheduler is lost.
"""

from __future__ import annotations

import functools
import os
from collections import deque
from collections.abc import Callable, Iterator
from pathlib import Path

from emaspec.errors import EmaspecError, UsageError

WINDOW_PER_WORKER = 2  # tasks in flight a worker: one running, one queued
HANDSHAKE_TIMEOUT = 10.0  # [s] to connect to a running scheduler and read its greeting
MAX_HANDSHAKE = 1 << 20  # [bytes] a scheduler's greeting is a small msgpack message (about 200 bytes)
NO_WORKER_TIMEOUT = 120.0  # [s] a running cluster without a worker: the run stops
POLL = 1.0  # [s] how often a wait on a task looks at the cluster's workers
IDENTITY_TIMEOUT = 60.0  # [s] for every worker to answer the identity check (a cold worker imports numpy)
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


PACKAGE_FILES = (".py", ".txt", ".c", ".h")  # what the package's digest covers: its code (the kernels' C), the units


@functools.cache
def package_digest() -> str:
    """sha256 (hex, 16 digits) of emaspec's own files: their paths and bytes, in sorted order.

    Two installs of the same version with different code (an editable tree, a patched wheel)
    differ here; ``__pycache__`` and templates (not read by a reduction) are not covered.
    """
    import hashlib

    import emaspec

    root = Path(emaspec.__file__).resolve().parent
    h = hashlib.sha256()
    for path in sorted(q for q in root.rglob("*") if q.suffix in PACKAGE_FILES and "__pycache__" not in q.parts):
        h.update(path.relative_to(root).as_posix().encode() + b"\0")
        h.update(path.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def identity(folder: str | None = None) -> dict:
    """What a worker must share with the client: the versions that change a reduction's numbers and the
    package's digest (package_digest); with ``folder``, whether that folder is a directory here."""
    import platform
    import sys
    from importlib.metadata import PackageNotFoundError, version

    import emaspec

    def installed(name: str) -> str:
        try:
            return version(name)
        except PackageNotFoundError:
            return "not installed"

    found = {
        "emaspec": emaspec.__version__,
        "digest": package_digest(),
        "python": ".".join(map(str, sys.version_info[:3])),
        **{name: installed(name) for name in ("numpy", "pyarrow")},
        "libc": " ".join(platform.libc_ver()) or "unknown",  # its libm computes the kernels' exp, pow, sin
    }
    if folder is not None:
        found["folder"] = os.path.isdir(folder)
    return found


# Sent to the workers by value (a module name no worker can import, so cloudpickle ships the code):
# a worker without emaspec, or with one that has no identity(), still answers.
_REMOTE_IDENTITY = """
def remote_identity(folder):
    import sys
    try:
        import emaspec
    except ImportError as exc:
        return {"emaspec": f"not importable ({exc})", "python": ".".join(map(str, sys.version_info[:3]))}
    try:
        from emaspec.reduction.parallel import identity
    except ImportError:
        return {"emaspec": getattr(emaspec, "__version__", "unknown"), "digest": "no identity()"}
    return identity(folder)
"""


def _remote_identity():
    namespace = {"__name__": "emaspec_worker_identity"}
    exec(compile(_REMOTE_IDENTITY, "<emaspec identity>", "exec"), namespace)
    fn = namespace["remote_identity"]
    fn.__module__ = "emaspec_worker_identity"  # not importable: pickled by value
    return fn


def check_workers(client, folder: Path, address: str) -> None:
    """Every worker of the cluster at ``address`` runs this emaspec and sees ``folder``; UsageError otherwise.

    One line a differing worker (at most three named, then how many more), saying what differs.
    """
    import threading

    mine = identity()
    box: dict = {}

    def ask() -> None:
        try:
            box["answers"] = client.run(_remote_identity(), str(folder), on_error="return", wait=True)
        except Exception as exc:  # the scheduler went away, a worker's comm failed
            box["error"] = exc

    asking = threading.Thread(target=ask, daemon=True)  # client.run has no time limit of its own
    asking.start()
    asking.join(IDENTITY_TIMEOUT)
    if "answers" not in box:
        why = f": {box['error']}" if "error" in box else f" within {IDENTITY_TIMEOUT:g} s"
        raise UsageError(f"--scheduler {address}: the workers did not answer the version check{why}")
    answers = box["answers"]
    if not answers:
        raise UsageError(f"--scheduler {address}: the cluster has no worker (start one: dask worker {address})")
    problems, why = [], set()
    for worker, theirs in sorted(answers.items()):
        if isinstance(theirs, BaseException):
            problems.append(f"worker {worker}: the version check failed: {type(theirs).__name__}: {theirs}")
            continue
        differ = [
            f"{key} {theirs.get(key, 'unknown')} (here {value})"
            for key, value in mine.items()
            if theirs.get(key) != value
        ]
        if differ:
            problems.append(f"worker {worker} runs {', '.join(differ)}")
            why.add("every worker needs the same emaspec (and numpy, pyarrow, Python, C library) as the client")
        elif not theirs.get("folder"):
            problems.append(f"worker {worker} does not see {folder}")
            why.add("the workers read the files at the client's paths (a shared file system)")
    if problems:
        more = [f"and {len(problems) - 3} more"] if len(problems) > 3 else []
        raise UsageError(f"--scheduler {address}: " + "; ".join(problems[:3] + more) + ": " + "; ".join(sorted(why)))


def _address(workers: int | None, scheduler: str | None) -> str | None:
    return scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS") if workers is None else None


def _client(workers: int | None, scheduler: str | None, files: int = 1):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise UsageError(
            "parallel reduction needs dask.distributed, which is not installed (pip install 'emaspec[parallel]')"
        ) from None
    address = _address(workers, scheduler)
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
        address = _address(workers, scheduler)
        if address:  # the workers read the files where the client sees them: an absolute folder
            folder = Path(os.path.abspath(folder))
            check_workers(client, folder, address)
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
                result = _wait(client, future, f.name, address)
            except EmaspecError as exc:
                _cancel(client, pending)
                raise UsageError(str(exc)) from None
            except Exception as exc:  # a worker died, or something it raised that is not ours
                _cancel(client, pending)
                raise UsageError(f"{f.name}: {_failure(exc)}; the run stopped, nothing written") from None
            submit()
            if progress:
                progress(result.stream.samples, 1)
            yield result
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _wait(client, future, name: str, address: str | None):
    """``future``'s result; on a running cluster, a UsageError naming ``name`` once no worker is left for
    NO_WORKER_TIMEOUT (Dask would wait for one for ever)."""
    if not address:
        return future.result()
    import time

    from distributed import TimeoutError as DaskTimeout

    alone_since = None
    while True:
        try:
            return future.result(timeout=POLL)
        except (TimeoutError, DaskTimeout):
            pass
        if client.status in ("closing", "closed", "failed"):  # "connecting": reconnecting, Dask's own time limit
            raise UsageError(f"{name}: the connection to the Dask scheduler at {address} was lost; nothing written")
        workers = client.scheduler_info().get("workers", {}) if client.status == "running" else {}
        if workers:
            alone_since = None
        elif alone_since is None:
            alone_since = time.monotonic()
        elif time.monotonic() - alone_since > NO_WORKER_TIMEOUT:
            raise UsageError(
                f"{name}: no Dask worker left on the cluster at {address} for {NO_WORKER_TIMEOUT:g} s; the run"
                " stopped, nothing written"
            )


def _failure(exc: BaseException) -> str:
    """A task's failure in words: a file whose workers kept dying (Dask's KilledWorker), or what was raised."""
    if type(exc).__name__ == "KilledWorker":
        return (
            "every worker that reduced it died (as many times as the scheduler's distributed.scheduler."
            "allowed-failures allows)"
        )
    if type(exc).__name__ == "CancelledError":
        return "the task was cancelled (the scheduler or the client lost it)"
    return f"the worker failed: {type(exc).__name__}: {exc}"


def _cancel(client, pending: deque) -> None:
    try:
        client.cancel([future for _, future in pending])
    except Exception:  # the scheduler is gone: nothing left to cancel
        pass
    pending.clear()
