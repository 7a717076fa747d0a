"""Reading the Parquet files quatdyn writes (re-entry and attitude results)."""

from __future__ import annotations

import pathlib
from typing import Any


def read_parquet(path: str | pathlib.Path) -> tuple[Any, dict[str, str]]:
    """(pyarrow table, file metadata as str → str); a ValueError naming the file when it is not Parquet."""
    import pyarrow.parquet as pq  # type: ignore[import-untyped]

    p = pathlib.Path(path)
    try:
        table = pq.read_table(p)
    except (OSError, ValueError) as e:
        raise ValueError(f"cannot read {p} as Parquet: {e}") from None
    return table, {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}
