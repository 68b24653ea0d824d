"""Issue 23: `emaspec reduce --scheduler` on a real multi-process Dask cluster.

A `dask scheduler` and two `dask worker` processes (no nanny: one process a worker) run on
127.0.0.1 with ephemeral ports (the scheduler's address read from its --scheduler-file), each in
a session of its own; the fixture kills every process group it started, by pid, whatever
happens, and every wait is bounded. The reference is the serial run of the same spec: the
document must be the same bytes (a file's result depends only on the file, and the client
merges in the mission's order). A worker killed mid-run: the scheduler hands its file to the
other worker, and the bytes are still the serial ones. A worker whose emaspec differs: the run
stops before any work, naming the worker and what differs.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from emaspec.profile.synth import write_flight
from emaspec.reduction import parallel

pytest.importorskip("distributed")

ROOT = Path(__file__).resolve().parents[2]
FLIGHTS = 20
START_TIMEOUT = 40.0  # [s] for the scheduler's file and the workers to register (a loaded 2-core host)


class Cluster:
    """The processes of a cluster started for a test; kill() ends each one's process group."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.processes: dict[str, subprocess.Popen] = {}
        self.address = ""

    def start(self, name: str, *args: str, env: dict | None = None) -> subprocess.Popen:
        log = open(self.folder / f"{name}.log", "wb")
        try:
            proc = subprocess.Popen(
                [sys.executable, "-m", "dask", *args],
                stdout=log,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
                cwd=self.folder,
                env=env or _env(),
                start_new_session=True,  # its own process group: killed whole, by its pid
            )
        finally:
            log.close()
        self.processes[name] = proc
        return proc

    def worker(self, name: str, env: dict | None = None) -> subprocess.Popen:
        return self.start(
            name, "worker", self.address, "--name", name, "--nthreads", "1", "--no-nanny", "--host", "127.0.0.1",
            "--no-dashboard", "--death-timeout", "60", env=env,
        )  # fmt: skip

    def wait_for_workers(self, names: set[str]) -> None:
        from distributed import Client

        with Client(self.address, timeout="20s") as client:
            deadline = time.monotonic() + START_TIMEOUT
            while True:
                seen = {w.get("name") for w in client.scheduler_info()["workers"].values()}
                if names <= seen:
                    return
                dead = [n for n in names if self.processes[n].poll() is not None]
                if dead or time.monotonic() > deadline:
                    logs = {n: (self.folder / f"{n}.log").read_text(errors="replace")[-2000:] for n in names}
                    pytest.fail(f"workers {sorted(names - seen)} did not register: {logs}")
                time.sleep(0.2)

    def kill(self, name: str) -> None:
        proc = self.processes.pop(name)
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)


def _env() -> dict:
    env = dict(os.environ)
    env.update(OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", DASK_DISTRIBUTED__WORKER__DAEMON="False")
    env.pop("DASK_SCHEDULER_ADDRESS", None)
    return env


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    cluster = Cluster(tmp_path_factory.mktemp("cluster"))
    address_file = cluster.folder / "scheduler.json"
    try:
        cluster.start(
            "scheduler", "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
            "--scheduler-file", str(address_file),
        )  # fmt: skip
        deadline = time.monotonic() + START_TIMEOUT
        while not address_file.exists() or not address_file.read_text().strip():
            if time.monotonic() > deadline or cluster.processes["scheduler"].poll() is not None:
                pytest.fail(f"no scheduler: {(cluster.folder / 'scheduler.log').read_text(errors='replace')[-2000:]}")
            time.sleep(0.1)
        time.sleep(0.1)  # the file is written whole, but give a partial write its chance
        cluster.address = json.loads(address_file.read_text())["address"]
        cluster.worker("w1")
        cluster.worker("w2")
        cluster.wait_for_workers({"w1", "w2"})
        yield cluster
    finally:
        for name in list(cluster.processes):
            cluster.kill(name)


@pytest.fixture(scope="module")
def fleet(tmp_path_factory):
    """20 short synthetic flights at the hinge (emaspec synth's generator, one seed a flight) under the
    aileron spec (3-bar, dynamic filter, phases), and the serial run's document."""
    import emaspec

    folder = tmp_path_factory.mktemp("fleet")
    (folder / "flights").mkdir()
    text = (ROOT / "specs" / "aileron.yaml").read_text()
    text = text.replace("file: profiles/aileron-flight.csv.gz", 'files: ["flights/f*.parquet"]')
    text = text.replace("count: 20000 ", "count: 1000 ")
    assert 'files: ["flights/f*.parquet"]' in text and "count: 1000 " in text
    (folder / "spec.yaml").write_text(text)
    spec = emaspec.load_spec(folder / "spec.yaml").spec
    for i in range(FLIGHTS):
        write_flight(spec, folder / "flights" / f"f{i:02d}.parquet", rate=10.0, seed=i + 1, scale=0.15)
    return folder


def _reduce(cli, folder: Path, out: str, *extra: str):
    return cli("reduce", "--no-config", str(folder / "spec.yaml"), "-o", str(folder / out), *extra)


@pytest.fixture(scope="module")
def serial(fleet):
    from typer.testing import CliRunner

    from emaspec.cli import app

    run = CliRunner().invoke(app, ["reduce", "--no-config", str(fleet / "spec.yaml"), "-o", str(fleet / "serial.yaml")])
    assert run.exit_code == 0, run.output
    return (fleet / "serial.yaml").read_bytes()


def test_a_fleet_on_a_cluster_of_two_worker_processes_gives_the_serial_bytes(cli, cluster, fleet, serial):
    run = _reduce(cli, fleet, "cluster.yaml", "--scheduler", cluster.address)
    assert run.code == 0, run.err
    assert (fleet / "cluster.yaml").read_bytes() == serial


def test_a_worker_killed_mid_run_its_flights_go_to_the_other_and_the_bytes_are_the_serial_ones(cluster, fleet, serial):
    from distributed import Client

    import emaspec
    from emaspec import reduced as out
    from emaspec.reduction import reduce_spec

    drivers = emaspec.compute_drivers(fleet / "spec.yaml", verify=False)
    done, lost, killed = [], [], []

    def progress(samples: int, files: int) -> None:
        done.append(files)
        if len(done) == 1:  # the first flight back: the window's other flights are on the workers
            with Client(cluster.address, timeout="20s") as watcher:
                deadline = time.monotonic() + START_TIMEOUT
                while not lost and time.monotonic() < deadline:  # a worker is reducing a flight when it dies
                    names = {a: w.get("name") for a, w in watcher.scheduler_info()["workers"].items()}
                    for address, keys in watcher.processing().items():
                        if keys and not lost:  # whichever holds one: a flight lasts ~50 ms, the poll 20 ms
                            lost.extend(keys)
                            killed.append(names.get(address))
                    time.sleep(0.02)
            if killed:
                cluster.kill(killed[0])

    document = reduce_spec(
        drivers.check.loaded.spec, fleet / "spec.yaml", drivers.dynamics, progress=progress,
        scheduler=cluster.address,
    )  # fmt: skip
    assert lost and killed[0] in ("w1", "w2") and killed[0] not in cluster.processes and len(done) == FLIGHTS
    assert out.to_yaml(document).encode() == serial
    cluster.worker("w3")  # two workers again for what follows
    cluster.wait_for_workers({"w1", "w2", "w3"} - {killed[0]})


def test_a_worker_with_another_emaspec_stops_the_run_before_any_work(cli, cluster, fleet, tmp_path):
    import emaspec

    other = tmp_path / "other"
    shutil.copytree(Path(emaspec.__file__).parent, other / "emaspec", ignore=shutil.ignore_patterns("__pycache__"))
    init = other / "emaspec" / "__init__.py"
    init.write_text(init.read_text().replace(f'__version__ = "{emaspec.__version__}"', '__version__ = "0.0.1"'))
    env = _env()
    env["PYTHONPATH"] = str(other)
    cluster.worker("old", env=env)
    try:
        cluster.wait_for_workers({"old"})
        run = _reduce(cli, fleet, "mixed.yaml", "--scheduler", cluster.address)
    finally:
        cluster.kill("old")
    assert run.code == 2 and not (fleet / "mixed.yaml").exists()
    line = run.err.strip()
    assert "\n" not in line and f"--scheduler {cluster.address}: worker tcp://127.0.0.1:" in line, line
    assert f"runs emaspec 0.0.1 (here {emaspec.__version__}), digest " in line
    assert "every worker needs the same emaspec" in line


def test_the_identity_is_the_versions_and_a_digest_of_the_package(tmp_path):
    mine = parallel.identity(str(tmp_path))
    assert mine["folder"] is True and len(mine["digest"]) == 16
    assert parallel.identity(str(tmp_path / "missing"))["folder"] is False
    assert set(mine) == {"emaspec", "digest", "python", "numpy", "pyarrow", "libc", "folder"}


def test_a_scheduler_without_workers_is_refused_in_one_line(cli, fleet, tmp_path):
    alone = Cluster(tmp_path)
    address_file = tmp_path / "alone.json"
    try:
        alone.start(
            "alone", "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
            "--scheduler-file", str(address_file),
        )  # fmt: skip
        deadline = time.monotonic() + START_TIMEOUT
        while not (address_file.exists() and address_file.read_text().strip()) and time.monotonic() < deadline:
            time.sleep(0.1)
        time.sleep(0.1)
        address = json.loads(address_file.read_text())["address"]
        run = _reduce(cli, fleet, "alone.yaml", "--scheduler", address)
    finally:
        for name in list(alone.processes):
            alone.kill(name)
    assert run.code == 2 and not (fleet / "alone.yaml").exists()
    assert run.err == f"emaspec: --scheduler {address}: the cluster has no worker (start one: dask worker {address})\n"
