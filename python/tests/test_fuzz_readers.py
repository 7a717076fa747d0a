"""A short run of the result-reader fuzzer (tools/fuzz_readers.py; `make fuzz` runs 10⁶): damaged Parquet files
are read or refused as ResultFileError, never another exception; the saved regressions replay the same way."""

from __future__ import annotations

import importlib.util
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_damaged_result_files_are_refused_as_result_file_errors() -> None:
    spec = importlib.util.spec_from_file_location("fuzz_readers", ROOT / "tools" / "fuzz_readers.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.replay()
    assert sorted(p.name.split("-")[0] for p in (ROOT / "fuzz" / "regressions" / "readers").glob("*.parquet"))
    assert mod.run(3000, seed=7, quiet=True) == 0
