"""Parquet, batch by batch (needs pyarrow)."""

from __future__ import annotations

from collections.abc import Iterator, Mapping

import numpy as np

from emaspec.profile.readers import arrow
from emaspec.profile.readers.base import ProfileError
from emaspec.profile.readers.validate import check_names, distinct


def _parquet_file(file: str, columns: Mapping[str, str]):
    pa = arrow.required(file, "reading Parquet")
    try:
        handle = pa.parquet.ParquetFile(file)
    except (pa.ArrowException, OSError) as exc:
        raise ProfileError(file, f"not a readable Parquet file: {exc}") from None
    try:
        check_names(file, columns, list(handle.schema_arrow.names))
    except ProfileError:
        handle.close()
        raise
    return pa, handle


def read_parquet(file: str, columns: Mapping[str, str]) -> dict[str, np.ndarray]:
    pa, handle = _parquet_file(file, columns)
    with handle:
        try:
            table = handle.read(columns=distinct(columns.values()))
        except (pa.ArrowException, OSError) as exc:
            raise ProfileError(file, f"cannot read: {exc}") from None
    return arrow.columns_from(file, columns, table, offset=0)


def parquet_stream(file: str, columns: Mapping[str, str], chunk_rows: int) -> Iterator[dict[str, np.ndarray]]:
    pa, handle = _parquet_file(file, columns)
    delivered = 0
    with handle:
        batches = handle.iter_batches(batch_size=chunk_rows, columns=distinct(columns.values()))
        while True:
            try:
                batch = next(batches, None)
            except (pa.ArrowException, OSError) as exc:
                raise ProfileError(file, f"cannot read after row {delivered}: {exc}", row=delivered + 1) from None
            if batch is None:
                return
            part = arrow.columns_from(file, columns, batch, offset=delivered)
            delivered += batch.num_rows
            yield part
