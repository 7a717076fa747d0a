"""The Parquet files quatdyn writes and reads (re-entry and attitude results): float64 columns carrying their
unit and description, file metadata as str → str."""

from __future__ import annotations

import contextlib
import os
import pathlib
import uuid
from typing import Any, Iterable, Iterator

from .errors import ResultFileError


@contextlib.contextmanager
def atomic_path(path: str | pathlib.Path) -> Iterator[pathlib.Path]:
    """A temporary name beside ``path`` (hidden: dot-prefixed, so dataset readers skip it) renamed onto ``path``
    when the block succeeds and removed when it fails: readers see the old file or the whole new one."""
    p = pathlib.Path(path)
    tmp = p.with_name(f".{p.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp")
    try:
        yield tmp
        os.replace(tmp, p)
    finally:
        tmp.unlink(missing_ok=True)


def write_text_atomic(path: str | pathlib.Path, text: str) -> pathlib.Path:
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return pathlib.Path(path)


def read_parquet(path: str | pathlib.Path) -> tuple[Any, dict[str, str]]:
    """(pyarrow table, file metadata as str → str); a ValueError naming the file when it is not Parquet."""
    import pyarrow.parquet as pq  # type: ignore[import-untyped]

    p = pathlib.Path(path)
    try:
        table = pq.read_table(p)
    except (OSError, ValueError) as e:
        raise ResultFileError(f"cannot read {p} as Parquet: {e}", path=str(p)) from None
    return table, {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}


def write_parquet(path: str | pathlib.Path, columns: Iterable[tuple[str, str, str, Any]],
                  metadata: dict[str, str]) -> pathlib.Path:
    """Writes (name, unit, description, values) columns as float64 with the file ``metadata``."""
    import pyarrow as pa  # type: ignore[import-untyped]
    import pyarrow.parquet as pq  # type: ignore[import-untyped]

    cols = list(columns)
    fields = [pa.field(n, pa.float64(), metadata={"unit": u, "description": d}) for n, u, d, _ in cols]
    table = pa.Table.from_arrays([pa.array(v) for *_, v in cols], schema=pa.schema(fields, metadata=metadata))
    p = pathlib.Path(path)
    with atomic_path(p) as tmp:
        pq.write_table(table, tmp)
    return p
