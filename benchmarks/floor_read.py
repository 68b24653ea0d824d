"""Anchor: the floor of a reduction, imports plus one streaming read of the record and a pass over it.

What no reduction of a Parquet record can beat on this machine: the imports emaspec's
reduce needs (numpy, pyarrow, numba, pydantic), the file read batch by batch as emaspec
reads it (pyarrow, no pre-buffering), and one compiled pass over every numeric column
(a sum and a maximum). Usage:

    python benchmarks/floor_read.py FILE.parquet [--columns t,x,f] [--batch 1000000]
"""

from __future__ import annotations

import argparse
import sys

import numba
import numpy as np
import pyarrow.parquet as pq
import pydantic  # noqa: F401  (emaspec reduce imports it: part of the floor)


@numba.njit(cache=True)
def _pass(values):  # pragma: no cover - compiled
    s, m = 0.0, -np.inf
    for v in values:
        s += v
        if v > m:
            m = v
    return s, m


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file")
    parser.add_argument("--columns", default="t,x,f")
    parser.add_argument("--batch", type=int, default=1_000_000)
    args = parser.parse_args()
    columns = args.columns.split(",")
    handle = pq.ParquetFile(args.file, pre_buffer=False)
    rows, total = 0, 0.0
    for batch in handle.iter_batches(batch_size=args.batch, columns=columns):
        for name in columns:
            s, _ = _pass(batch.column(name).to_numpy())
            total += s
        rows += batch.num_rows
    print(f"rows {rows}, checksum {total:.6g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
