"""Anchor: the floor of a reduction, imports plus one streaming read of the record and a pass over it.

What no reduction of a Parquet record can beat on this machine: the imports emaspec's
reduce needs (numpy, pyarrow, pydantic), the file read batch by batch as emaspec
reads it (pyarrow, no pre-buffering), and numpy's vectorised sum and maximum of every
numeric column (two passes at the host's SIMD width: below any per-sample loop). Usage:

    python benchmarks/floor_read.py FILE.parquet [--columns t,x,f] [--batch 1000000]
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
import pyarrow.parquet as pq
import pydantic  # noqa: F401  (emaspec reduce imports it: part of the floor)


def _pass(values: np.ndarray) -> tuple[float, float]:
    return float(values.sum()), float(values.max())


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
