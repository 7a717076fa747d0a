#!/usr/bin/env python3
"""Records the bits of the shipped scenarios' and studies' results (python/tests/data/bit_reference.json), so that
python/tests/test_bit_identity.py can show a change of the scenario or study machinery leaves every number as it
was: the re-entry presets' default entries, NESC check cases 1–10, and three Monte Carlo studies (the example
warhead study, its LHS variant, and a rigid vehicle with vector dispersions), each column's float64 bytes hashed.

Run it before such a change, on the code it must be compared against: python tools/record_bit_reference.py
(in the venv that make test builds). It records; it does not compare.
"""

from __future__ import annotations

import hashlib
import json
import pathlib
import sys
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "python" / "tests" / "data" / "bit_reference.json"
sys.path.insert(0, str(ROOT / "python" / "tests"))

from bit_cases import STUDIES, flights  # noqa: E402


def digest(a: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(a, dtype=np.float64).tobytes()).hexdigest()


def flight_record(res) -> dict[str, str]:
    rec = {f"column {n}": digest(v) for n, v in res.columns.items()}
    rec.update({f"summary {k}": digest(np.array([v])) for k, v in res.summary.items()})
    return rec


def study_record(res) -> dict[str, str]:
    t = res.table
    rec = {}
    for name in t.column_names:
        col = t.column(name)
        if str(col.type) == "string":
            rec[f"column {name}"] = hashlib.sha256("\n".join(col.to_pylist()).encode()).hexdigest()
        else:
            rec[f"column {name}"] = digest(col.to_numpy(zero_copy_only=False).astype(np.float64))
    return rec


def main() -> None:
    import quatdyn
    from quatdyn import montecarlo as mc

    record: dict[str, object] = {"quatdyn": quatdyn.__version__, "flights": {}, "studies": {}}
    for name, run in flights():
        record["flights"][name] = flight_record(run())  # type: ignore[index]
        print("recorded", name, flush=True)
    with tempfile.TemporaryDirectory() as d:
        for name, (text, runs, chunk) in STUDIES.items():
            res = mc.run(text, runs=runs, chunk=chunk, out=pathlib.Path(d) / name, workers=2)
            record["studies"][name] = study_record(res)  # type: ignore[index]
            print("recorded", name, flush=True)
    OUT.write_text(json.dumps(record, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
