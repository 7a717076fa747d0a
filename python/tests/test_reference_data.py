"""The committed reference data (issue 16): every JSON file under crates/*/tests/data opens with the one
provenance schema (tools/_provenance.py), names a generator that exists and that `make reference` runs, and is
pretty-printed, so a regeneration's diff shows which numbers moved."""

from __future__ import annotations

import json
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_reference_files_share_one_provenance_schema() -> None:
    makefile = (ROOT / "Makefile").read_text()
    recipe = makefile[makefile.index("\nreference:"):].split("\n\n")[0]
    run_by_make = set(re.findall(r"tools/(gen_\w+\.py)", recipe))
    files = sorted(ROOT.glob("crates/*/tests/data/*.json"))
    assert len(files) >= 6
    for f in files:
        text = f.read_text()
        data = json.loads(text)
        assert next(iter(data)) == "provenance", f
        p = data["provenance"]
        assert set(p) == {"generator", "command", "generated", "python", "oracles", "method"}, f
        assert p["command"] == "make reference" and re.fullmatch(r"\d{4}-\d\d-\d\d", p["generated"]), f
        assert (ROOT / p["generator"]).is_file() and pathlib.Path(p["generator"]).name in run_by_make, f
        assert p["oracles"] and all(isinstance(v, str) and v for v in p["oracles"].values()), f
        assert text.count("\n") > 100 and text.endswith("\n"), f"{f} is not pretty-printed"
    # every generator of data the tests read is run by `make reference`
    assert {p.name for p in (ROOT / "tools").glob("gen_*.py")} <= run_by_make
