"""Parquet, batch by batch (needs pyarrow)."""

from __future__ import annotations

from collections.abc import Iterator, Mapping

from emaspec.profile.readers import arrow
from emaspec.profile.readers.base import MAX_CHUNK_BYTES, ProfileError
from emaspec.profile.readers.validate import check_names, check_whole, distinct, size_text


def _parquet_file(file: str, path: str, columns: Mapping[str, str]):
    pa = arrow.required(file, "reading Parquet")
    try:
        # no pre-buffering: it holds whole row groups of every column at once (23 bytes a sample more)
        handle = pa.parquet.ParquetFile(path, pre_buffer=False)
    except (pa.ArrowException, OSError) as exc:
        raise ProfileError(file, f"not a readable Parquet file: {exc}") from None
    try:
        check_names(file, columns, list(handle.schema_arrow.names))
        _check_metadata(file, handle.metadata, distinct(columns.values()))
    except ProfileError:
        handle.close()
        raise
    phase = columns.get("phase")
    kind = handle.schema_arrow.field(phase).type if phase is not None else None
    if kind is not None and (pa.types.is_string(kind) or pa.types.is_large_string(kind)):
        # labels read as the file's dictionary and codes (Parquet stores text dictionary-encoded):
        # no string a row decoded then hashed again to code it, which took five times as long
        handle.close()
        try:
            handle = pa.parquet.ParquetFile(path, pre_buffer=False, read_dictionary=[phase])
        except (pa.ArrowException, OSError) as exc:
            raise ProfileError(file, f"not a readable Parquet file: {exc}") from None
    return pa, handle


def _check_metadata(file: str, metadata, names: list[str]) -> None:
    """The data is in this file, and no row group inflates beyond MAX_CHUNK_BYTES (sizes the file declares)."""
    wanted = set(names)
    for g in range(metadata.num_row_groups):
        group = metadata.row_group(g)
        size = 0
        for c in range(group.num_columns):
            chunk = group.column(c)
            if chunk.path_in_schema not in wanted:
                continue
            if chunk.file_path:  # a summary file's column chunks live in other files
                raise ProfileError(file, f"row group {g + 1} keeps column {chunk.path_in_schema!r} in another file")
            size += chunk.total_uncompressed_size
        if size > MAX_CHUNK_BYTES:
            raise ProfileError(
                file,
                f"row group {g + 1} holds {size_text(size)} of the columns once inflated (at most"
                f" {size_text(MAX_CHUNK_BYTES)} a row group); write it with smaller row groups",
                row=sum(metadata.row_group(k).num_rows for k in range(g)) + 1,
            )


def read_parquet(file: str, path: str, columns: Mapping[str, str], root=None, missing: bool = False) -> dict:
    """The whole file (Parquet refers to no other file here: ``root`` is the caller's check)."""
    pa, handle = _parquet_file(file, path, columns)
    with handle:
        metadata = handle.metadata
        check_whole(file, "the profile", 8 * metadata.num_rows * len(distinct(columns.values())))
        try:
            table = handle.read(columns=distinct(columns.values()))
        except (pa.ArrowException, OSError) as exc:
            raise ProfileError(file, f"cannot read: {exc}") from None
    return arrow.columns_from(file, columns, table, offset=0, missing=missing)


def parquet_stream(
    file: str, path: str, columns: Mapping[str, str], chunk_rows: int, root=None, missing: bool = False
) -> Iterator[dict]:
    """Batches of ``chunk_rows`` rows, role -> array (nulls: see arrow.columns_from)."""
    pa, handle = _parquet_file(file, path, columns)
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
            part = arrow.columns_from(file, columns, batch, offset=delivered, missing=missing)
            delivered += batch.num_rows
            yield part
