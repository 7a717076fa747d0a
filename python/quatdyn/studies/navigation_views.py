"""Views of navigation results: the track over a latitude/longitude map (estimate and truth), the position,
velocity and attitude errors against the filter's ±3σ, the bias estimates against the drawn biases, the NIS of
the fixes against its 95 % χ² band, and report.html with them, the summary and the resolved scenario.

Examples
--------
>>> import pathlib, tempfile
>>> from quatdyn.studies.framework import get
>>> st = get("navigation")
>>> res = st.run(st.load('[trajectory]\\nsegments = ["straight 30 s"]'))
>>> with tempfile.TemporaryDirectory() as d:
...     print([p.name for p in navigation_report([res], pathlib.Path(d), "nav")][-1])
report.html
"""

from __future__ import annotations

import html
import math
import pathlib
from typing import Any, Callable, Sequence

import numpy as np

from quatdyn._core.files import write_text_atomic
from quatdyn.views import plotting as _plots
from quatdyn.views.report import _page, _png, _table

__all__ = ["navigation_report"]


def _errors(plt: Any, results: Sequence[Any], stem: str, unit: str, label: str, out: pathlib.Path) -> pathlib.Path:
    """Three panels (north, east, down) of the ``err_<stem><axis>`` columns inside ±3 ``sigma_<stem><axis>``."""
    fig, axes = plt.subplots(3, 1, figsize=(8.0, 6.6), sharex=True)
    for ax, a, name in zip(axes, "ned", ("north", "east", "down")):
        for r in results:
            t = r["t"]
            ax.plot(t, r[f"err_{stem}{a}"], lw=1.0, label=f"{r.case} error")
            s = r[f"sigma_{stem}{a}"]
            if np.isfinite(s).any():
                ax.fill_between(t, -3 * s, 3 * s, alpha=0.15, label=f"{r.case} ±3σ")
        ax.set_ylabel(f"{name} ({unit})")
        ax.grid(True, alpha=0.3)
    axes[0].set_title(f"{label} error, true minus estimate, against the filter's ±3σ")
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("t (s)")
    return _plots._save(fig, out / f"{label}_errors.png")


def navigation_report(results: Sequence[Any], out: pathlib.Path, title: str,
                      log: Callable[[str], Any] | None = None) -> list[pathlib.Path]:
    """The PNGs and ``report.html`` of navigation results in ``out``; the report last."""
    say = log or (lambda m: None)
    plt = _plots._pyplot()
    out.mkdir(parents=True, exist_ok=True)
    written = []
    say("plotting the track")
    fig, ax = plt.subplots(figsize=(7.0, 6.0))
    for r in results:
        ax.plot(r["lon_true"], r["lat_true"], "k-", lw=2.0, alpha=0.4, label=f"{r.case} truth")
        ax.plot(r["lon"], r["lat"], lw=1.0, label=f"{r.case} estimate")
    lat_mid = float(np.nanmean(results[0]["lat_true"]))
    ax.set_aspect(1.0 / max(math.cos(math.radians(lat_mid)), 1e-3))
    ax.set_xlabel("longitude (°)")
    ax.set_ylabel("latitude (°)")
    ax.set_title("track")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    written.append(_plots._save(fig, out / "track.png"))
    say("plotting the errors")
    written.append(_errors(plt, results, "", "m", "position", out))
    written.append(_errors(plt, results, "v", "m/s", "velocity", out))
    written.append(_errors(plt, results, "att_", "rad", "attitude", out))
    say("plotting the biases")
    fig, axes = plt.subplots(2, 3, figsize=(10.0, 5.4), sharex=True)
    for row, (kind, unit) in enumerate((("gyro", "rad/s"), ("accel", "m/s²"))):
        for col, a in enumerate("xyz"):
            ax = axes[row][col]
            for r in results:
                ax.plot(r["t"], r[f"{kind}_bias_true_{a}"], "k-", lw=2.0, alpha=0.4)
                ax.plot(r["t"], r[f"{kind}_bias_{a}"], lw=1.0, label=r.case)
            ax.set_title(f"{kind} bias {a} ({unit})", fontsize=9)
            ax.grid(True, alpha=0.3)
    axes[0][0].legend(loc="best", fontsize=8)
    fig.suptitle("bias estimates (coloured) against the drawn biases (grey)")
    written.append(_plots._save(fig, out / "biases.png"))
    fixes = [(r, np.isfinite(r["nis"])) for r in results]
    if any(m.any() for _, m in fixes):
        from scipy import stats  # type: ignore[import-untyped]

        say("plotting the NIS")
        fig, ax = plt.subplots(figsize=(8.0, 3.6))
        for r, m in fixes:
            ax.plot(r["t"][m], r["nis"][m], ".", ms=3, label=r.case)
            dof = r["nis_dof"][m]
            if dof.size:
                lo, hi = stats.chi2.ppf([0.025, 0.975], dof[0])
                ax.axhspan(lo, hi, alpha=0.1, color="green")
                ax.axhline(dof[0], color="green", lw=0.8)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("NIS")
        ax.set_title("normalized innovation squared of the fixes, with the 95 % χ² band of one fix")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
        written.append(_plots._save(fig, out / "nis.png"))
    first = results[0]
    keys = list(dict.fromkeys(k for r in results for k in r.summary))
    cell = lambda v: "-" if not math.isfinite(v) else f"{v:.6g}"  # noqa: E731
    summary = _table(["quantity", "unit"] + [r.case for r in results],
                     [[k, first.summary_units.get(k, ""), *[cell(r.summary.get(k, math.nan)) for r in results]]
                      for k in keys], numeric_from=2)
    columns = _table(["column", "unit", "description"],
                     [[n, first.units.get(n, ""), first.descriptions.get(n, "")] for n in first.columns], 9)
    scenarios = "".join(f"<details><summary>{html.escape(r.case)}</summary><pre>{html.escape(r.scenario)}</pre>"
                        "</details>" for r in results)
    sections = [("summary", "Summary", summary),
                ("plots", "Track, errors, biases, NIS", "".join(_png(p, p.stem) for p in written)),
                ("columns", "Columns", columns), ("scenario", "Scenarios (resolved)", scenarios)]
    say("writing report.html")
    report = out / "report.html"
    write_text_atomic(report, _page(title, sections, ""))
    return [*written, report]
