"""The one provenance schema of the reference data (`make reference`), and the one way it is written.

Every generated JSON file opens with

    "provenance": {"generator": "tools/gen_….py", "command": "make reference", "generated": "YYYY-MM-DD",
                   "python": "3.11.7", "oracles": {"scipy": "1.17.1", …}, "method": "what was computed and how"}

and is pretty-printed (one-space indent, keys in the generator's order, a final newline), so a regeneration's
diff shows which numbers moved.
"""

from __future__ import annotations

import datetime
import json
import pathlib
import platform
from typing import Any


def provenance(generator: str, oracles: dict[str, str], method: str) -> dict[str, Any]:
    return {"generator": f"tools/{pathlib.Path(generator).name}", "command": "make reference",
            "generated": datetime.date.today().isoformat(), "python": platform.python_version(),
            "oracles": oracles, "method": method}


def write(path: pathlib.Path, data: dict[str, Any]) -> None:
    if next(iter(data), None) != "provenance":
        raise ValueError(f"{path}: reference data must open with its provenance")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1) + "\n")
