"""Issue 19, item 10: ``--workers`` capped at the files and the cores (said on stderr), and
``--scheduler`` checked before dask.distributed connects: the address's form, then the
service's greeting within a time box. Listeners are real sockets on 127.0.0.1, always closed."""

from __future__ import annotations

import socket
import threading

import numpy as np
import pytest

from emaspec.errors import UsageError
from emaspec.profile.readers import write_csv
from emaspec.reduction import parallel

pytest.importorskip("distributed")

SPEC = """\
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
mission:
  profiles:
    - id: flight
      file: "f*.csv"
      count: 1
      at: actuator
      columns: {time: t, position: x, load: f}
      adapt: {dynamics: false}
"""


@pytest.fixture
def fleet(tmp_path):
    """Four small flights of one profile, and the spec naming them by a pattern."""
    t = np.arange(2000) * 0.1
    for i in range(4):
        write_csv(tmp_path / f"f{i}.csv", {"t": t, "x": 0.01 * np.sin(t * (1 + i)), "f": 1e3 * np.sin(3 * t)})
    (tmp_path / "spec.yaml").write_text(SPEC, encoding="utf-8")
    return tmp_path


def test_workers_are_capped_at_the_files_and_the_cores(monkeypatch):
    monkeypatch.setattr(parallel, "cores", lambda: 2)
    assert parallel.worker_count(1024, 4) == 2
    assert parallel.worker_count(1024, 1) == 1
    assert parallel.worker_count(1, 4) == 1
    assert parallel.worker_count(3, 0) == 1
    assert parallel.workers_note(2, 4) is None
    assert (
        parallel.workers_note(1024, 4) == "--workers 1024: 2 workers started, at most one a file (4) and one a core (2)"
    )
    assert parallel.workers_note(8, 1) == "--workers 8: 1 worker started, at most one a file (1) and one a core (2)"


def test_workers_1024_on_four_files_says_what_it_started_and_gives_the_serial_bytes(cli, fleet, monkeypatch):
    monkeypatch.setattr(parallel, "cores", lambda: 2)
    serial = cli("reduce", "--no-config", str(fleet / "spec.yaml"), "-o", str(fleet / "serial.yaml"))
    assert serial.code == 0, serial.err
    run = cli("reduce", "--no-config", str(fleet / "spec.yaml"), "--workers", "1024", "-o", str(fleet / "par.yaml"))
    assert run.code == 0
    assert run.err == (
        "emaspec: --workers 1024: 2 workers started, at most one a file (4) and one a core (2)\n"
        f"wrote {fleet / 'par.yaml'}\n"  # as render, synth and init say what they wrote
    )
    assert (fleet / "par.yaml").read_bytes() == (fleet / "serial.yaml").read_bytes()


BAD_ADDRESSES = [
    ("inproc://x", "the inproc:// transport is not supported"),
    ("tls://127.0.0.1:8786", "the tls:// transport is not supported"),
    ("ucx://127.0.0.1:8786", "the ucx:// transport is not supported"),
    ("file:///tmp/scheduler.json", "the file:// transport is not supported"),
    ("garbage", "not an address with a host and a port from 1 to 65535"),
    ("tcp://127.0.0.1", "not an address with a host and a port"),
    ("tcp://127.0.0.1:0", "not an address with a host and a port"),
    ("tcp://127.0.0.1:99999", "not an address (Port out of range 0-65535)"),
    ("tcp://127.0.0.1:8786/path", "not an address with a host and a port"),
    ("tcp://user@127.0.0.1:8786", "not an address with a host and a port"),
    ("::::", "not an address (Port could not be cast to integer value"),
    ("tcp://[::1:8786", "not an address (Invalid IPv6 URL)"),
    ("", "not an address with a host and a port"),
    ("\x00\n", "not an address with a host and a port"),
]


@pytest.mark.parametrize(("address", "words"), BAD_ADDRESSES, ids=[a for a, _ in BAD_ADDRESSES])
def test_an_address_emaspec_cannot_use_is_refused_in_one_line(cli, fleet, address, words):
    with pytest.raises(UsageError, match="give tcp://HOST:PORT"):
        parallel.check_address(address)
    out = fleet / "r.yaml"
    run = cli("reduce", "--no-config", str(fleet / "spec.yaml"), "--scheduler", address, "-o", str(out))
    assert run.code == 2 and run.out == "" and not out.exists()
    assert run.err.startswith("emaspec: --scheduler (or DASK_SCHEDULER_ADDRESS) ") and words in run.err
    assert len(run.err.splitlines()) == 1


def test_the_environment_address_is_checked_alike(cli, fleet):
    run = cli(
        "reduce",
        "--no-config",
        str(fleet / "spec.yaml"),
        "-o",
        str(fleet / "r.yaml"),
        env={"DASK_SCHEDULER_ADDRESS": "inproc://elsewhere", "GITHUB_ACTIONS": ""},
    )
    assert run.code == 2 and "'inproc://elsewhere': the inproc:// transport is not supported" in run.err


def test_good_addresses_parse():
    assert parallel.check_address("tcp://127.0.0.1:8786") == ("127.0.0.1", 8786)
    assert parallel.check_address("127.0.0.1:8786") == ("127.0.0.1", 8786)
    assert parallel.check_address(" TCP://[::1]:8786 ") == ("::1", 8786)
    assert parallel.check_address("scheduler.example:1") == ("scheduler.example", 1)


class _Listener:
    """A TCP server on 127.0.0.1 that greets every connection with ``greeting`` (None: says nothing),
    then holds it open, or closes it at once (``close``)."""

    def __init__(self, greeting: bytes | None, close: bool = False) -> None:
        self.greeting, self.close_at_once = greeting, close
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(8)
        self.conns: list[socket.socket] = []
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    @property
    def address(self) -> str:
        return f"tcp://127.0.0.1:{self.sock.getsockname()[1]}"

    def _serve(self) -> None:
        while True:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            self.conns.append(conn)
            if self.greeting:
                conn.sendall(self.greeting)
            if self.close_at_once:
                conn.close()

    def stop(self) -> None:
        for conn in self.conns:
            conn.close()
        self.sock.close()
        self.thread.join(5)


@pytest.fixture
def listener():
    made: list[_Listener] = []

    def make(greeting: bytes | None, close: bool = False) -> _Listener:
        made.append(_Listener(greeting, close))
        return made[-1]

    yield make
    for server in made:
        server.stop()


SERVICES = [
    # an HTTP server's answer: its first 8 bytes read as a length of 2.82 EiB (was: MemoryError)
    (b"HTTP/1.1 400 Bad Request\r\n\r\n" * 4, False, "not a Dask scheduler: its first message claims"),
    (b"\x00" * 8, False, "not a Dask scheduler: its first message claims 0 bytes"),
    (
        b"\x10\x00\x00\x00\x00\x00\x00\x00" + b"\xff" * 16,
        False,
        "not a Dask scheduler: its greeting is not Dask frames",
    ),
    (b"\x10\x00\x00\x00", True, "the connection closed before a Dask scheduler's greeting"),
    (None, True, "the connection closed before a Dask scheduler's greeting"),
    (None, False, "no Dask scheduler's greeting within 0.5 s"),  # accepts, never answers
]


@pytest.mark.parametrize(("greeting", "close", "words"), SERVICES, ids=lambda x: repr(x)[:24])
def test_a_service_that_is_not_a_scheduler_is_refused(cli, fleet, listener, monkeypatch, greeting, close, words):
    monkeypatch.setattr(parallel, "HANDSHAKE_TIMEOUT", 0.5)  # the time box, short for the suite
    server = listener(greeting, close)
    with pytest.raises(UsageError, match=words.replace("(", r"\(")):
        parallel.probe(server.address)
    out = fleet / "r.yaml"
    run = cli("reduce", "--no-config", str(fleet / "spec.yaml"), "--scheduler", server.address, "-o", str(out))
    assert run.code == 2 and run.out == "" and not out.exists()
    assert run.err == f"emaspec: --scheduler {server.address}: {run.err.split(': ', 2)[2]}"
    assert words in run.err and len(run.err.splitlines()) == 1


def test_nothing_listening_is_refused(cli, fleet):
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    sock.close()  # a port nothing listens on
    run = cli("reduce", "--no-config", str(fleet / "spec.yaml"), "--scheduler", f"127.0.0.1:{port}")
    assert run.code == 2 and run.err == f"emaspec: --scheduler 127.0.0.1:{port}: cannot connect: Connection refused\n"


def test_a_real_scheduler_passes_the_probe_and_reduces_as_serially(cli, fleet):
    from distributed import LocalCluster

    serial = cli("reduce", "--no-config", str(fleet / "spec.yaml"), "-o", str(fleet / "serial.yaml"))
    cluster = LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        protocol="tcp://",
        host="127.0.0.1",
        scheduler_port=0,
        dashboard_address=None,
        silence_logs=50,
    )
    try:
        parallel.probe(cluster.scheduler_address)
        run = cli(
            "reduce", "--no-config", str(fleet / "spec.yaml"), "--scheduler", cluster.scheduler_address, "-o",
            str(fleet / "remote.yaml"),
        )  # fmt: skip
    finally:
        cluster.close()
    assert serial.code == 0 and run.code == 0, run.err
    assert (fleet / "remote.yaml").read_bytes() == (fleet / "serial.yaml").read_bytes()
