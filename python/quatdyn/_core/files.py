"""The Parquet files quatdyn writes and reads (re-entry and attitude results): float64 columns carrying their
unit and description, file metadata as str → str. Every data page carries a CRC-32 written and verified on read,
so a flipped byte is an error, not a silently different number."""

from __future__ import annotations

import contextlib
import errno
import os
import pathlib
import uuid
from typing import Any, Iterable, Iterator

from quatdyn.errors import InputError, ResultFileError
from quatdyn._core.extras import needs


@contextlib.contextmanager
def atomic_path(path: str | pathlib.Path) -> Iterator[pathlib.Path]:
    """A temporary name beside ``path`` (hidden: dot-prefixed, so dataset readers skip it; ending in ``path``'s
    suffix, so writers that pick the format from it still do) renamed onto ``path`` when the block succeeds and
    removed when it fails or is interrupted: readers see the old file or the whole new one."""
    p = pathlib.Path(path)
    tmp = p.with_name(f".{p.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp{p.suffix}")
    try:
        yield tmp
        os.replace(tmp, p)
    finally:
        tmp.unlink(missing_ok=True)


@contextlib.contextmanager
def atomic_set(paths: Iterable[str | pathlib.Path], stale: Iterable[str | pathlib.Path] = ()) -> Iterator[
        list[pathlib.Path]]:
    """Temporaries beside each of ``paths`` (as :func:`atomic_path`), renamed onto them together when the block
    succeeds, and the files of the set that were not rewritten (``stale``) removed: the set is replaced as a whole.
    Ctrl-C and SIGTERM are held back while the names change, so an interrupt leaves the old set or the new one,
    never a mix; on a failure or an interrupt inside the block every temporary is removed and the old set stays.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from quatdyn._core.files import atomic_set
    >>> with tempfile.TemporaryDirectory() as d:
    ...     a, b = pathlib.Path(d) / "run.csv", pathlib.Path(d) / "run.json"
    ...     with atomic_set([a, b]) as (ta, tb):
    ...         _ = ta.write_text("t"), tb.write_text("{}")
    ...     sorted(p.name for p in pathlib.Path(d).iterdir())
    ['run.csv', 'run.json']
    """
    import signal
    import threading

    targets = [pathlib.Path(p) for p in paths]
    temps = [p.with_name(f".{p.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp{p.suffix}") for p in targets]
    try:
        yield temps
        held = {signal.SIGINT, signal.SIGTERM}
        # only the main thread receives signals in CPython; elsewhere nothing can interrupt between the renames
        block = hasattr(signal, "pthread_sigmask") and threading.current_thread() is threading.main_thread()
        old = signal.pthread_sigmask(signal.SIG_BLOCK, held) if block else None
        try:
            for tmp, p in zip(temps, targets):
                os.replace(tmp, p)
            for old_file in stale:
                pathlib.Path(old_file).unlink(missing_ok=True)
        finally:
            if old is not None:
                signal.pthread_sigmask(signal.SIG_SETMASK, old)
    finally:
        for tmp in temps:
            tmp.unlink(missing_ok=True)


def writable_dir(path: str | pathlib.Path) -> pathlib.Path:
    """``path`` as an output directory, created, checked writable before any work: an ``InputError`` naming it
    otherwise (a file in the way, no permission)."""
    import tempfile

    d = pathlib.Path(path)
    if d.exists() and not d.is_dir():
        raise InputError(f"output directory {d} is a file", argument="out")
    try:
        d.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=d):
            pass
    except OSError as e:
        raise InputError(f"cannot write into {d}: {e.strerror}", argument="out") from None
    return d


def write_text_atomic(path: str | pathlib.Path, text: str) -> pathlib.Path:
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return pathlib.Path(path)


def save_figure(fig: Any, path: str | pathlib.Path, dpi: int = 100) -> pathlib.Path:
    """``fig.savefig`` through :func:`atomic_path` (the parent directory is created)."""
    p = pathlib.Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(p) as tmp:
        fig.savefig(tmp, dpi=dpi)
    return p


def read_parquet(path: str | pathlib.Path) -> tuple[Any, dict[str, str]]:
    """(pyarrow table, file metadata as str → str); a ValueError naming the file when it is not Parquet."""
    with needs("study", "reading and writing Parquet files"):
        import pyarrow as pa  # type: ignore[import-untyped]
        import pyarrow.parquet as pq  # type: ignore[import-untyped]

    p = pathlib.Path(path)
    if p.is_dir():  # pyarrow would read every file below it as one table
        raise ResultFileError(f"{p} is a directory: give one result file", path=str(p))
    try:
        table = pq.read_table(p, page_checksum_verification=True)
        meta = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}
        wrong = [f.name for f in table.schema if str(f.type) != "double"]
        _ = table.column_names  # decodes every name: damaged bytes raise here, not in a caller
    except (OSError, ValueError, pa.ArrowException) as e:  # damaged names and metadata (UnicodeDecodeError) too
        raise ResultFileError(f"cannot read {p} as Parquet: {e}", path=str(p)) from None
    if wrong:
        raise ResultFileError(f"{p}: columns {', '.join(wrong)} are not float64, as quatdyn writes them", path=str(p))
    return table, meta


def parquet_metadata(path: str | pathlib.Path) -> dict[str, str]:
    """A Parquet file's metadata (str → str) without reading its data; a ResultFileError when it is not one."""
    with needs("study", "reading Parquet files"):
        import pyarrow.parquet as pq  # type: ignore[import-untyped]

    p = pathlib.Path(path)
    try:
        meta = pq.read_schema(p).metadata or {}
        return {k.decode(): v.decode() for k, v in meta.items()}
    except (OSError, ValueError) as e:  # a damaged footer, or metadata that is not UTF-8
        raise ResultFileError(f"cannot read {p} as Parquet: {e}", path=str(p)) from None


def meta_json(meta: dict[str, str], key: str, path: pathlib.Path, default: Any) -> Any:
    """The JSON value stored under ``key`` in a result file's metadata (``default`` when absent); damaged JSON is
    a ResultFileError naming the file and key."""
    import json

    if key not in meta:
        return default
    try:
        return json.loads(meta[key])
    except ValueError as e:
        raise ResultFileError(f"{path}: metadata {key!r} is damaged ({e})", path=str(path)) from None


def write_parquet(path: str | pathlib.Path, columns: Iterable[tuple[str, str, str, Any]],
                  metadata: dict[str, str]) -> pathlib.Path:
    """Writes (name, unit, description, values) columns as float64 with the file ``metadata``."""
    with needs("study", "reading and writing Parquet files"):
        import pyarrow as pa  # type: ignore[import-untyped]
        import pyarrow.parquet as pq  # type: ignore[import-untyped]

    cols = list(columns)
    fields = [pa.field(n, pa.float64(), metadata={"unit": u, "description": d}) for n, u, d, _ in cols]
    table = pa.Table.from_arrays([pa.array(v) for *_, v in cols], schema=pa.schema(fields, metadata=metadata))
    p = pathlib.Path(path)
    with atomic_path(p) as tmp:
        pq.write_table(table, tmp, write_page_checksum=True)
    return p


def refuse_existing(paths: Iterable[pathlib.Path], force: bool) -> None:
    """Refuses, before any work, to replace files that exist (the command line's ``--force`` allows it)."""
    if force:
        return
    for p in paths:
        if p.exists():
            raise FileExistsError(errno.EEXIST, "exists; pass --force to replace it", str(p))
