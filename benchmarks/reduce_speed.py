"""Benchmark: `emaspec reduce` end to end on long records and fleets, beside its anchors (issue 12).

Not a test: run by hand from the repository root, inside the venv, on a quiet machine:

    python benchmarks/reduce_speed.py [--runs 3] [--cases actuator,hinge,sizes,csv,fleet] [--dir DIR] [--baseline BIN]

Every case runs as a fresh process (the command line a user types), timed by wall clock
with its peak resident memory (GNU time's maximum RSS); each is run ``--runs`` times,
interleaved with its anchors so that both see the same machine noise, and the medians are
printed. One untimed run first (the bytecode, the OS file cache: a user's second run). Cases:

- ``actuator``: 10 M samples at the actuator (t, x, f) from Parquet, with the dynamic filter;
  anchors: the expert script (benchmarks/expert_reduce.py: pyarrow + lfilter) and the floor
  (benchmarks/floor_read.py: imports, one streaming read, one pass);
- ``hinge``: 10 M samples at the hinge with phase labels (the ``emaspec synth`` output at
  1 kHz, the aileron spec: 3-bar, filter, load columns);
- ``sizes``: peak memory of 10 M, 30 M and 100 M samples at the actuator (flat is the target);
- ``csv``: the 10 M actuator record as CSV, beside a bare pyarrow CSV read of the same file;
- ``fleet``: 20 flights of 1 M samples (``--flight-samples``), serial and with ``--workers 2`` (a
  local Dask cluster), and 1 000 flights of 100 k samples (memory flat in the number of flights);
- ``cluster``: the 20 flights serially and through ``--scheduler`` on a multi-process cluster
  started for the case (a `dask scheduler` and two `dask worker` processes on 127.0.0.1, killed
  after), and the throughput per worker against the serial run's.

Each row also gives the CPU time (user + system) and the cores it kept busy (CPU / wall). The
host (CPU model, SIMD level, the kernels' compiler: benchmarks/host.py) heads the
output and the table.

The files are written once into ``--dir`` (default: a temporary folder, removed after).
``--baseline BIN`` (another install's bin folder, e.g. a clone of main's venv) runs each
emaspec command with that install too, interleaved: before and after in the same run.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent

ACTUATOR_SPEC = """emaspec: 1
actuator: {{id: BENCH, name: Benchmark actuator, motion: linear}}
dynamics:
  damping: 0.7
  steps:
    - {{from: 0 mm, to: 1 mm, response_time: 0.15 s, overshoot: 5 %}}
    - {{from: -15 mm, to: 15 mm, response_time: 0.85 s}}
limits:
  actuator: {{travel: [-40 mm, 40 mm], max_load: 30 kN, max_speed: 120 mm/s, max_acceleration: 2 m/s^2}}
transmission: {{preload: 2 kN, screw_pitch: 5 mm}}
thermal: {{model: two_body, time_constant: 15 min, k_R: 0.5, k_C: 0.25}}
endurance: {{life_flights: {life}}}
mission:
  profiles:
{profiles}
  equivalents: {{step_phase: null}}
"""
PROFILE = "    - {{id: {id}, {files}, count: {count}, at: actuator, columns: {{time: t, position: x, load: f}}}}"


def _write_actuator(path: Path, samples: int, seed: int = 7, rate: float = 100.0) -> None:
    """A random walk of position with slow manoeuvres and a load correlated with it, written by row groups."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    rng = np.random.Generator(np.random.PCG64(seed))
    schema = pa.schema([("t", pa.float64()), ("x", pa.float64()), ("f", pa.float64())])
    block = 1_000_000
    walk = 0.0
    with pq.ParquetWriter(path, schema) as writer:
        for lo in range(0, samples, block):
            n = min(block, samples - lo)
            t = (lo + np.arange(n)) / rate
            steps = 0.002 * rng.standard_normal(n) / np.sqrt(max(samples, 1))
            w = walk + np.cumsum(steps)
            walk = float(w[-1])
            x = np.clip(0.02 * np.sin(2 * np.pi * 0.05 * t) + w, -0.035, 0.035)
            f = 15e3 * np.sin(2 * np.pi * 0.05 * t + 0.3) + 1e3 * rng.standard_normal(n)
            writer.write_table(pa.table({"t": t, "x": x, "f": f}, schema=schema))


def _spec(folder: Path, name: str, profiles: list[tuple[str, str, int]]) -> Path:
    entries = "\n".join(PROFILE.format(id=i, files=files, count=c) for i, files, c in profiles)
    path = folder / name
    life = sum(c for _, _, c in profiles)
    path.write_text(ACTUATOR_SPEC.format(profiles=entries, life=life))
    return path


# as installed: the bytecode cached (this machine's environment sets PYTHONDONTWRITEBYTECODE,
# with which every run would compile emaspec's modules again, 0.1 s; check_speed.py does the same)
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def _timed(command: list[str]) -> tuple[float, float, float]:
    """(wall [s], peak RSS [MB], CPU user+system [s]) of a fresh process (GNU time)."""
    start = time.perf_counter()
    proc = subprocess.run(
        ["/usr/bin/time", "-f", "%M %U %S", *command], capture_output=True, text=True, cwd=ROOT, check=False, env=ENV
    )
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed:\n{proc.stdout}\n{proc.stderr}")
    rss, user, system = proc.stderr.strip().splitlines()[-1].split()
    return wall, int(rss) / 1024.0, float(user) + float(system)


def _emaspec(*args: str) -> list[str]:
    return [str(BIN / "emaspec"), *args]


def _python(script: str, *args: str) -> list[str]:
    return [sys.executable, str(ROOT / "benchmarks" / script), *args]


BASELINE: Path | None = None  # --baseline: another install's bin folder, run beside this one's


def _measure(rows: list, label: str, commands: dict[str, list[str]], runs: int) -> None:
    """Each command ``runs`` times, interleaved; medians of wall and the largest RSS into ``rows``.

    With --baseline, every emaspec command also runs with the baseline's emaspec (the same
    arguments, the same files), interleaved with it: a before/after in one run."""
    if BASELINE is not None:
        commands = dict(commands)
        for name, command in list(commands.items()):
            if command[0] == str(BIN / "emaspec"):
                commands[f"{name} [baseline]"] = [str(BASELINE / "emaspec"), *command[1:]]
    walls = {k: [] for k in commands}
    cpus = {k: [] for k in commands}
    rss = dict.fromkeys(commands, 0.0)
    for _ in range(runs):
        for name, command in commands.items():
            wall, peak, cpu = _timed(command)
            walls[name].append(wall)
            cpus[name].append(cpu)
            rss[name] = max(rss[name], peak)
    for name in commands:
        wall, cpu = statistics.median(walls[name]), statistics.median(cpus[name])
        rows.append((label, name, wall, rss[name], walls[name], cpu))
        line = f"  {label:<28} {name:<34} {wall:7.2f} s  {rss[name]:7.0f} MB"
        print(f"{line}  CPU {cpu:6.2f} s ({cpu / wall:4.2f} cores)", flush=True)


@contextlib.contextmanager
def _cluster(folder: Path, workers: int):
    """A `dask scheduler` and ``workers`` `dask worker` processes (one thread each, no nanny) on 127.0.0.1:
    its address; every process group killed, by pid, on the way out."""
    import json

    procs = []
    address_file = folder / "scheduler.json"
    address_file.unlink(missing_ok=True)

    def start(*args: str) -> None:
        procs.append(subprocess.Popen([sys.executable, "-m", "dask", *args], stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL, env=ENV | {"OMP_NUM_THREADS": "1"},
                                      start_new_session=True))  # fmt: skip

    try:
        start("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file",
              str(address_file))  # fmt: skip
        deadline = time.monotonic() + 60
        while not (address_file.exists() and address_file.read_text().strip()):
            if time.monotonic() > deadline:
                raise SystemExit("the dask scheduler did not start within 60 s")
            time.sleep(0.1)
        address = json.loads(address_file.read_text())["address"]
        for i in range(workers):
            start("worker", address, "--nthreads", "1", "--no-nanny", "--no-dashboard", "--name", f"w{i}",
                  "--host", "127.0.0.1", "--death-timeout", "60")  # fmt: skip
        from distributed import Client

        with Client(address, timeout="30s") as client:
            client.wait_for_workers(workers, timeout=60)
        yield address
    finally:
        for proc in procs:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=10)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--cases", default="actuator,hinge,sizes,csv,fleet")
    parser.add_argument("--dir", type=Path, default=None, help="keep the generated files here")
    parser.add_argument("--baseline", type=Path, default=None, help="bin folder of another install to run beside")
    parser.add_argument("--flight-samples", type=int, default=1_000_000, help="a flight's samples (fleet, cluster)")
    args = parser.parse_args()
    global BASELINE
    BASELINE = args.baseline
    cases = set(args.cases.split(","))
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from host import header

    host = header()
    print(host, flush=True)
    folder = args.dir or Path(tempfile.mkdtemp(prefix="emaspec-bench-"))
    folder.mkdir(parents=True, exist_ok=True)
    rows: list = []
    try:
        warm = folder / "warm.parquet"
        if not warm.exists():
            _write_actuator(warm, 20_000)
        warm_spec = _spec(folder, "warm.yaml", [("warm", "file: warm.parquet", 1)])
        for bin_ in (BIN, BASELINE) if BASELINE is not None else (BIN,):  # the bytecode, the file cache
            warm_cmd = [str(bin_ / "emaspec"), "reduce", str(warm_spec), "-o", str(folder / "warm.out.yaml")]
            subprocess.run(warm_cmd, check=True, env=ENV)
        out = str(folder / "out.yaml")
        if cases & {"actuator", "sizes", "csv"}:
            for n in (10, 30, 100) if "sizes" in cases else (10,):
                path = folder / f"actuator{n}m.parquet"
                if not path.exists():
                    _write_actuator(path, n * 1_000_000)
        if "actuator" in cases:
            spec = _spec(folder, "a10.yaml", [("long", "file: actuator10m.parquet", 1000)])
            _measure(
                rows,
                "10 M, actuator, Parquet",
                {
                    "emaspec reduce": _emaspec("reduce", str(spec), "-o", out),
                    "expert (pyarrow + lfilter)": _python("expert_reduce.py", str(folder / "actuator10m.parquet")),
                    "floor (imports, read, pass)": _python("floor_read.py", str(folder / "actuator10m.parquet")),
                },
                args.runs,
            )
        if "hinge" in cases:
            hinge = folder / "hinge10m.parquet"
            aileron = ROOT / "specs" / "aileron.yaml"
            if not hinge.exists():
                subprocess.run(
                    _emaspec("synth", str(aileron), "-o", str(hinge), "--rate", "1000", "--scale", "2.22"), check=True
                )
            text = aileron.read_text().replace("file: profiles/aileron-flight.csv.gz", "file: hinge10m.parquet")
            text = text.replace("count: 20000", "count: 1")
            (folder / "hinge.yaml").write_text(text.replace("life_flights: 20000", "life_flights: 1"))
            _measure(
                rows,
                "10 M, hinge, phases, Parquet",
                {"emaspec reduce": _emaspec("reduce", str(folder / "hinge.yaml"), "-o", out)},
                args.runs,
            )
        if "sizes" in cases:
            for n in (10, 30, 100):
                spec = _spec(folder, f"a{n}.yaml", [("long", f"file: actuator{n}m.parquet", 1000)])
                command = {"emaspec reduce": _emaspec("reduce", str(spec), "-o", out)}
                _measure(rows, f"{n} M, actuator, Parquet", command, 1)
        if "csv" in cases:
            csv = folder / "actuator10m.csv"
            if not csv.exists():
                import pyarrow.csv as pc
                import pyarrow.parquet as pq

                pc.write_csv(pq.read_table(folder / "actuator10m.parquet"), csv)
            spec = _spec(folder, "c10.yaml", [("long", "file: actuator10m.csv", 1000)])
            bare = [sys.executable, "-c", f"import pyarrow.csv as c; print(c.read_csv({str(csv)!r}).num_rows)"]
            _measure(
                rows,
                "10 M, actuator, CSV",
                {"emaspec reduce": _emaspec("reduce", str(spec), "-o", out), "bare pyarrow CSV read": bare},
                args.runs,
            )
        n = args.flight_samples
        fleet = folder / f"fleet{n}"
        if cases & {"fleet", "cluster"}:
            fleet.mkdir(exist_ok=True)
            for i in range(20):
                path = fleet / f"flight{i:02d}.parquet"
                if not path.exists():
                    _write_actuator(path, n, seed=100 + i)
            spec = _spec(folder, "fleet.yaml", [("fleet", f"files: [{fleet.name}/flight*.parquet]", 1)])
        if "cluster" in cases:
            with _cluster(folder, 2) as address:
                # the workers import emaspec and load its kernels at their first task: one untimed run
                _timed(_emaspec("reduce", str(spec), "-o", out, "--scheduler", address))
                _measure(
                    rows,
                    f"20 flights of {n / 1e6:g} M",
                    {
                        "emaspec reduce (serial)": _emaspec("reduce", str(spec), "-o", out),
                        "emaspec reduce --workers 2 (threads)": _emaspec(
                            "reduce", str(spec), "-o", out, "--workers", "2"
                        ),
                        "emaspec reduce --scheduler (2 worker processes)": _emaspec(
                            "reduce", str(spec), "-o", out, "--scheduler", address
                        ),
                    },
                    args.runs,
                )
            serial, remote = rows[-3], rows[-1]
            print(f"  throughput per worker: {20 / remote[2] / 2:.2f} flights/s against the serial run's "
                  f"{20 / serial[2]:.2f} ({20 / remote[2] / 2 / (20 / serial[2]):.2f}x)")  # fmt: skip
        if "fleet" in cases:
            _measure(
                rows,
                f"20 flights of {n / 1e6:g} M",
                {
                    "emaspec reduce (serial)": _emaspec("reduce", str(spec), "-o", out),
                    "emaspec reduce --workers 2": _emaspec("reduce", str(spec), "-o", out, "--workers", "2"),
                },
                args.runs,
            )
            many = folder / "many"
            many.mkdir(exist_ok=True)
            for i in range(1000):
                path = many / f"f{i:04d}.parquet"
                if not path.exists():
                    _write_actuator(path, 100_000, seed=1000 + i)
            spec = _spec(folder, "many.yaml", [("many", "files: [many/f*.parquet]", 1)])
            _measure(rows, "1 000 flights of 100 k", {"emaspec reduce": _emaspec("reduce", str(spec), "-o", out)}, 1)
    finally:
        if args.dir is None:
            shutil.rmtree(folder, ignore_errors=True)
    print(f"\n{host}\n\n| work | command | median wall | peak RSS | CPU (cores busy) |\n|---|---|---|---|---|")
    for label, name, wall, rss, _, cpu in rows:
        print(f"| {label} | {name} | {wall:.2f} s | {rss:.0f} MB | {cpu:.2f} s ({cpu / wall:.2f}) |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
