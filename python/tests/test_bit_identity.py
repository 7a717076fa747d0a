"""Every number of the shipped scenarios and studies as tools/record_bit_reference.py recorded it before the
scenario and study machinery was rebuilt (issue 32): the re-entry presets, NESC check cases 1–10, and three Monte
Carlo studies, column by column (SHA-256 of the float64 bytes; text columns of their lines)."""

from __future__ import annotations

import json
import pathlib

import pytest

from bit_cases import STUDIES, flights

REFERENCE = json.loads((pathlib.Path(__file__).parent / "data" / "bit_reference.json").read_text(encoding="utf-8"))


def _record_tool():
    import importlib.util

    path = pathlib.Path(__file__).resolve().parents[2] / "tools" / "record_bit_reference.py"
    spec = importlib.util.spec_from_file_location("record_bit_reference", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


TOOL = _record_tool()


@pytest.mark.parametrize(("name", "run"), list(flights()), ids=[n for n, _ in flights()])
def test_flight_bits_are_as_recorded(name, run) -> None:
    got, want = TOOL.flight_record(run()), REFERENCE["flights"][name]
    assert sorted(got) == sorted(want)
    assert [k for k in want if got[k] != want[k]] == []


@pytest.mark.parametrize("name", list(STUDIES))
def test_study_bits_are_as_recorded(name, tmp_path, dask_client) -> None:
    from quatdyn import montecarlo as mc

    text, runs, chunk = STUDIES[name]
    got = TOOL.study_record(mc.run(text, runs=runs, chunk=chunk, out=tmp_path / name, client=dask_client))
    want = REFERENCE["studies"][name]
    assert sorted(got) == sorted(want)
    assert [k for k in want if got[k] != want[k]] == []
