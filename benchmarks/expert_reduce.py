"""Anchor: what an expert writes by hand to reduce one record (pyarrow + scipy.signal.lfilter).

Not emaspec: the script a specialist would write in an afternoon for one profile at the
actuator, to put emaspec's figures beside. It reads the Parquet file whole with pyarrow,
filters the position through a *linear* second-order model (lfilter on its bilinear
discretisation: no saturation, which is the part emaspec adds), takes the speed by
np.gradient, integrates the rolling-fatigue damage sum |F|^3 |V| dt (no preload, no bins),
filters F^2 through a one-body thermal model (lfilter) and prints the extremes. Usage:

    python benchmarks/expert_reduce.py FILE.parquet [--time t --position x --load f]
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np
import pyarrow.parquet as pq
from scipy import signal


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file")
    parser.add_argument("--time", default="t")
    parser.add_argument("--position", default="x")
    parser.add_argument("--load", default="f")
    parser.add_argument("--wn", type=float, default=20.0, help="natural frequency [rad/s]")
    parser.add_argument("--xi", type=float, default=0.7)
    parser.add_argument("--tau", type=float, default=900.0, help="thermal time constant [s]")
    args = parser.parse_args()
    table = pq.read_table(args.file, columns=[args.time, args.position, args.load])
    t = table.column(args.time).to_numpy()
    x = table.column(args.position).to_numpy()
    f = table.column(args.load).to_numpy()
    dt = float(t[1] - t[0])
    # wn^2 / (p^2 + 2 xi wn p + wn^2), bilinear
    b, a = signal.bilinear([args.wn**2], [1.0, 2 * args.xi * args.wn, args.wn**2], fs=1.0 / dt)
    xf = signal.lfilter(b, a, x - x[0]) + x[0]
    v = np.gradient(xf, dt)
    acc = np.gradient(v, dt)
    rate = np.abs(f) ** 3 * np.abs(v)
    q = float(np.sum(0.5 * (rate[1:] + rate[:-1])) * dt)
    c = math.exp(-dt / args.tau)
    heat = signal.lfilter([1.0 - c], [1.0, -c], f * f)
    print(
        f"samples {t.size}, Q {q:.6g}, max |F| {np.max(np.abs(f)):.6g}, max |V| {np.max(np.abs(v)):.6g}, "
        f"max |a| {np.max(np.abs(acc)):.6g}, F_rms {math.sqrt(float(heat.max())):.6g}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
