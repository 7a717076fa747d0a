"""The views any study's results get without drawing their own: each column against time, one PNG per column
(matplotlib), and a self-contained report.html with the summary table, the plots, the conventions and the
resolved scenario (quatdyn.views.report's page).

Examples
--------
>>> import pathlib, tempfile
>>> import numpy as np
>>> from quatdyn.studies.framework import StudyResult
>>> t = np.linspace(0.0, 1.0, 11)
>>> r = StudyResult("toy", "a", {"t": t, "x": t**2}, {"t": "s", "x": "m"}, {"t": "time", "x": "height"},
...                 {"peak": 1.0}, {"peak": "m"}, "", "time")
>>> with tempfile.TemporaryDirectory() as d:
...     print([p.name for p in time_series_report([r], pathlib.Path(d), "toy study")])
['x.png', 'report.html']
"""

from __future__ import annotations

import html
import math
import pathlib
from typing import Any, Callable, Sequence

from quatdyn._core.files import write_text_atomic
from quatdyn.views import plotting as _plots
from quatdyn.views.report import _page, _png, _table

__all__ = ["time_series_report"]


def _cell(v: float) -> str:
    return "-" if not math.isfinite(v) else f"{v:.6g}"


def time_series_report(results: Sequence[Any], out: pathlib.Path, title: str,
                       log: Callable[[str], Any] | None = None) -> list[pathlib.Path]:
    """``<column>.png`` for each column but ``t`` (every result overlaid, labelled by case) and ``report.html``
    in ``out``; returns the files, the report last."""
    say = log or (lambda m: None)
    plt = _plots._pyplot()
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    first = results[0]
    written = []
    for name in first.columns:
        if name == "t":
            continue
        say(f"plotting {name}")
        fig, ax = plt.subplots(figsize=(7.0, 3.6))
        for r in results:
            if name in r.columns and "t" in r.columns:
                ax.plot(r["t"], r[name], label=r.case)
        ax.set_xlabel(f"t ({first.units.get('t', 's')})")
        unit = first.units.get(name, "")
        ax.set_ylabel(f"{name} ({unit})" if unit else name)
        ax.set_title(first.descriptions.get(name, name))
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
        written.append(_plots._save(fig, out / f"{name}.png"))
    keys = list(dict.fromkeys(k for r in results for k in r.summary))
    summary = _table(["quantity", "unit"] + [r.case for r in results],
                     [[k, first.summary_units.get(k, ""), *[_cell(r.summary.get(k, math.nan)) for r in results]]
                      for k in keys], numeric_from=2)
    columns = _table(["column", "unit", "description"],
                     [[n, first.units.get(n, ""), first.descriptions.get(n, "")] for n in first.columns], 9)
    conventions = _table(["item", "convention"], [[k, v] for k, v in first.conventions.items()], numeric_from=9)
    scenarios = "".join(f"<details><summary>{html.escape(r.case)}</summary><pre>{html.escape(r.scenario)}</pre>"
                        "</details>" for r in results)
    sections = [("summary", "Summary", summary), ("plots", "Time series", "".join(_png(p, p.stem) for p in written)),
                ("columns", "Columns", columns), ("conventions", "Conventions", conventions),
                ("scenario", "Scenarios (resolved)", scenarios)]
    say("writing report.html")
    report = out / "report.html"
    write_text_atomic(report, _page(title, sections, ""))
    return [*written, report]
