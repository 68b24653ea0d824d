"""Time and peak memory of emaspec on the hostile inputs of issue 13 (items 4, 10, 12).

Each case is built in a temporary folder (specs written here, profiles with numpy, h5py,
the readers' own writer), then run as a whole process (``python -m emaspec ...``); the
figures are its wall time and its peak resident memory (os.wait4's ru_maxrss, Linux: kB),
with the exit code and the first line it printed. Each of them once hung, allocated
gigabytes or ended in a traceback. Stdlib plus what emaspec itself depends on; run from
the repository root inside the venv:

    python benchmarks/hostile_inputs.py            # --json for the figures as JSON
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HEAD = "emaspec: 1\nactuator: {id: A-1, name: Aileron, motion: linear}\n"
TRAVEL = "limits:\n  actuator: {travel: [-10 mm, 10 mm]}\n"
PROFILE = "mission:\n  profiles:\n    - {id: flight, file: %s, count: 10, at: actuator%s}\n"


def _csv_flight(path: Path, rows: int = 3000, edit=None) -> None:
    lines = ["time,position,load,phase"] + [f"{i * 0.01:.2f},0.0,1.0,cruise" for i in range(rows)]
    if edit:
        edit(lines)
    path.write_text("\n".join(lines) + "\n")


def _bands(n: int, nowhere: bool) -> str:
    out = ["dynamics:", "  harmonic:", "    amplitude: 0.1 mm", "    bands:"]
    for i in range(n):
        gain = "{min: 1 dB, max: 1.5 dB}" if nowhere and i == n - 1 else "{max: 1.5 dB}"
        out.append(
            f"      - {{from: {i * 0.01:.2f} Hz, to: {i * 0.01 + 0.01:.2f} Hz, gain: {gain}, phase: {{min: -75 deg}}}}"
        )
    out += ["  steps:", "    - {from: 0 mm, to: 1 mm, response_time: 10 s, overshoot: 0 %}"]
    return "\n".join(out) + "\n"


def cases(folder: Path) -> list[tuple[str, list[str]]]:
    import h5py
    import numpy as np

    from emaspec.profile.readers import write_csv

    def spec(name: str, text: str) -> str:
        (folder / name).write_text(text)
        return str(folder / name)

    out = []
    step = "dynamics:\n  steps:\n    - {from: 0 mm, to: 1 mm, response_time: %s}\n"
    out.append(
        (
            "unit of 40 letters then '-' (regex backtracking)",
            ["check", spec("u.yaml", HEAD + step % ('"1 ' + "s" * 40 + '-"'))],
        )
    )
    out.append(
        ("unit of 1000 factors (RecursionError)", ["check", spec("f.yaml", HEAD + step % ('"1 ' + "s*" * 999 + 's"'))])
    )
    damping = "dynamics:\n  damping: 1e-300\n  steps:\n    - {from: 0 mm, to: 1 mm, response_time: 0.12 s}\n"
    out.append(("damping 1e-300 (check never returned)", ["check", spec("d.yaml", HEAD + damping)]))
    out.append(("1 600 harmonic bands (17 s)", ["check", spec("b1600.yaml", HEAD + _bands(1600, False))]))
    out.append(
        ("200 bands infeasible at every damping (120 s)", ["check", spec("b200.yaml", HEAD + _bands(200, True))])
    )
    rate = (
        "dynamics:\n  harmonic:\n    amplitude: 0.1 mm\n    bands:\n"
        "      - {from: 0 Hz, to: 2 Hz, phase: {min: -40 deg}}\n"
        "  steps:\n    - {from: 0 mm, to: 1 mm, response_time: 0.12 s}\n  verification: {sample_rate: 1e9 Hz}\n"
    )
    out.append(("sample_rate 1e9 Hz, check --deep (15 GB)", ["check", "--deep", spec("r.yaml", HEAD + rate)]))
    n = 2000
    t = np.arange(n) * 0.01
    write_csv(folder / "flight.csv", {"time": t, "position": 0.001 * np.sin(t), "load": 100 * np.cos(t)})
    long_step = HEAD + TRAVEL + PROFILE % ("flight.csv", "") + "  equivalents: {step_duration: 3e9 s}\n"
    out.append(
        (
            "step_duration 3e9 s, reduce --test-profiles (22 GB)",
            [
                "reduce",
                spec("s.yaml", long_step),
                "-o",
                str(folder / "r1.yaml"),
                "--test-profiles",
                str(folder / "bench"),
            ],
        )
    )
    fine = HEAD + TRAVEL + PROFILE % ("flight.csv", "") + "  equivalents: {time_interval: 1e-6 s}\n"
    out.append(("time_interval 1e-6 s, reduce", ["reduce", spec("ti.yaml", fine), "-o", str(folder / "r2.yaml")]))

    def quote(lines):
        lines[428] = lines[428].replace("cruise", '"cruise')

    _csv_flight(folder / "quote.csv", edit=quote)
    phased = ", columns: {time: time, position: position, load: load, phase: phase}"
    out.append(
        (
            "unclosed quote at row 428 of 3 000, reduce",
            ["reduce", spec("q.yaml", HEAD + TRAVEL + PROFILE % ("quote.csv", phased)), "-o", str(folder / "r3.yaml")],
        )
    )

    def label(lines):
        lines[1000] = lines[1000].replace("cruise", "x" * 200_000)

    _csv_flight(folder / "label.csv", edit=label)
    out.append(
        (
            "200 000-character label in a 1 MB CSV, check --deep (2.24 GB)",
            ["check", "--deep", spec("l.yaml", HEAD + TRAVEL + PROFILE % ("label.csv", phased))],
        )
    )
    with h5py.File(folder / "chunk.h5", "w") as f:
        f["time"], f["load"] = np.arange(100) * 1e-3, np.zeros(100)  # refused before the lengths compare
        f.create_dataset("position", shape=(40_000_000,), chunks=(40_000_000,), dtype="f8", compression="gzip")
    out.append(
        (
            "HDF5 gzip chunk inflating to 320 MB, check --deep",
            ["check", "--deep", spec("h.yaml", HEAD + TRAVEL + PROFILE % ("chunk.h5", ""))],
        )
    )
    load = 100 * np.cos(t)
    load[1234] = 1e307
    write_csv(folder / "huge.csv", {"time": t, "position": 0.001 * np.sin(t), "load": load})
    out.append(
        (
            "a load of 1e307 N, check --deep (internal error)",
            ["check", "--deep", spec("o.yaml", HEAD + TRAVEL + PROFILE % ("huge.csv", ""))],
        )
    )
    return out


def run(args: list[str]) -> dict:
    start = time.perf_counter()
    child = subprocess.Popen([sys.executable, "-m", "emaspec", *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    output = child.stdout.read().decode(errors="replace")
    _, status, usage = os.wait4(child.pid, 0)
    child.returncode = os.waitstatus_to_exitcode(status)
    return {
        "wall_s": round(time.perf_counter() - start, 2),
        "peak_mb": round(usage.ru_maxrss / 1024, 1),
        "exit": child.returncode,
        "says": output.strip().splitlines()[0][:150] if output.strip() else "",
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    options = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        figures = [{"case": name, **run(args)} for name, args in cases(Path(tmp))]
    if options.json:
        print(json.dumps(figures, indent=2))
    else:
        for f in figures:
            print(f"{f['case']:<62} {f['wall_s']:>6.2f} s {f['peak_mb']:>7.1f} MB  exit {f['exit']}  {f['says']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
