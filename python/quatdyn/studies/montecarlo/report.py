"""Pictures and tables of a Monte Carlo study: the footprint with its χ² ellipses and CEP circles, histograms and
CDFs of the figures of merit, the rank-correlation tornado, the convergence of a percentile, and the report's
Monte Carlo section (report.html in the study directory)."""

from __future__ import annotations

import html
import math
import pathlib
from typing import TYPE_CHECKING, Any, Callable, Sequence

import numpy as np

from quatdyn.studies.montecarlo import stats as st
from quatdyn._core.files import save_figure
from quatdyn._core.extras import needs

if TYPE_CHECKING:
    from quatdyn.studies.montecarlo.results import MonteCarloResult

#: figures shown in tables and plots, with the unit and scale they are shown in
SHOWN = (("downrange", "m", 1.0), ("crossrange", "m", 1.0), ("impact_speed", "m/s", 1.0),
         ("impact_time", "s", 1.0), ("peak_axial_load", "g", 1.0), ("peak_axial_load_altitude", "km", 1e-3),
         ("peak_dynamic_pressure", "kPa", 1e-3), ("spin_at_impact", "Hz", 1.0),
         ("roll_resonance_altitude", "km", 1e-3), ("flight_time", "s", 1.0))


def _fmt(v: float) -> str:
    if v is None or not math.isfinite(v):
        return "–"
    a = abs(v)
    return f"{v:.4g}" if a >= 1e4 or 0 < a < 1e-2 else f"{v:.4f}" if a < 10 else f"{v:.2f}" if a < 1e3 else f"{v:.0f}"


def _shown(s: dict[str, Any], main: Sequence[str] | None = None) -> list[tuple[str, str, float]]:
    """(figure, unit shown, scale from SI) of the study's main figures (the flight study's: :data:`SHOWN`, then
    its α_t envelopes); a study without main figures shows them all, in SI."""
    if main is None:
        extra = [(n, "deg", 1.0) for n in s["figures"] if n.startswith("alpha_envelope_")]
        return [r for r in SHOWN if r[0] in s["figures"]] + extra
    scaled = {r[0]: r for r in SHOWN}
    names = [n for n in main if n in s["figures"]] or list(s["figures"])
    rows = [scaled.get(n, (n, s["units"].get(n, ""), 1.0)) for n in names]
    return rows + [(n, "deg", 1.0) for n in s["figures"] if n.startswith("alpha_envelope_") and n not in names]


def _main(res: "MonteCarloResult") -> list[str] | None:
    m = res.manifest.get("main_figures")
    return None if m is None or res.manifest.get("study", "flight") == "flight" else list(m)


def summary_rows(s: dict[str, Any], main: Sequence[str] | None = None) -> list[tuple[str, ...]]:
    """(figure, unit, mean, σ, p1, p50, p99 [interval], min, max) for the figures shown."""
    rows: list[tuple[str, ...]] = []
    for name, unit, k in _shown(s, main):
        d = s["figures"][name]
        p = d["percentiles"]
        p99 = f"{_fmt(p['p99'][0] * k)} [{_fmt(p['p99'][1] * k)}, {_fmt(p['p99'][2] * k)}]"
        rows.append((name, unit, _fmt(d["mean"] * k), _fmt(d["std"] * k), _fmt(p["p1"][0] * k),
                     _fmt(p["p50"][0] * k), p99, _fmt(d["min"] * k), _fmt(d["max"] * k)))
    return rows


def _plt() -> Any:
    with needs("plot", "Monte Carlo plots"):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    return plt


def plot_footprint(res: "MonteCarloResult", path: pathlib.Path) -> pathlib.Path:
    plt = _plt()
    s = res.summary()
    x, y = res.column("downrange"), res.column("crossrange")
    ok = np.isfinite(x) & np.isfinite(y)
    fig, ax = plt.subplots(figsize=(7.5, 6))
    ax.scatter(x[ok], y[ok], s=6, alpha=0.5, color="#3465a4", label=f"impacts ({ok.sum()})")
    fp = s["footprint"]
    t = np.linspace(0, 2 * np.pi, 256)
    if "ellipses" in fp:
        for e, c in zip(fp["ellipses"], ("#4e9a06", "#c4a000", "#cc0000")):
            a, b = e["semi_axes"]
            ang = math.radians(e["angle_deg"])
            ex, ey = a * np.cos(t), b * np.sin(t)
            ax.plot(e["center"][0] + ex * math.cos(ang) - ey * math.sin(ang),
                    e["center"][1] + ex * math.sin(ang) + ey * math.cos(ang), color=c,
                    label=f"{e['probability'] * 100:g} % ellipse (χ²₂ = {e['chi2']:.2f})")
        m = fp["mean_point"]
        for key, ls in (("cep50", "--"), ("cep90", ":")):
            r = fp[key][0]
            ax.plot(m[0] + r * np.cos(t), m[1] + r * np.sin(t), color="k", ls=ls, lw=1,
                    label=f"{key.upper()} = {r:.1f} m")
        ax.plot(*m, "k+", ms=12, label="mean point of impact")
    ax.plot(0, 0, "rx", ms=10, label="nominal impact")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("downrange (m)")
    ax.set_ylabel("crossrange, right of track (m)")
    ax.set_title("impact footprint")
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path


def plot_distributions(res: "MonteCarloResult", path: pathlib.Path) -> pathlib.Path:
    plt = _plt()
    shown = _shown(res.summary(), _main(res))
    n = len(shown)
    cols = 4
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3 * rows), squeeze=False)
    for ax, (name, unit, k) in zip(axes.flat, shown):
        v = res.column(name) * k
        v = v[np.isfinite(v)]
        if v.size:
            ax.hist(v, bins=min(40, max(5, v.size // 10)), color="#729fcf", density=True)
            ax2 = ax.twinx()
            ax2.plot(np.sort(v), np.arange(1, v.size + 1) / v.size, color="#204a87")
            ax2.set_ylim(0, 1)
            ax2.tick_params(labelsize=7)
        ax.set_title(f"{name} ({unit})", fontsize=9)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.suptitle("figures of merit: histogram (density) and empirical CDF")
    fig.tight_layout()
    save_figure(fig, path, dpi=100)
    plt.close(fig)
    return path


def plot_tornado(res: "MonteCarloResult", path: pathlib.Path, outputs: tuple[str, ...] | None = None) -> pathlib.Path:
    plt = _plt()
    sens = res.summary()["sensitivity"]
    if outputs is None:
        main = _main(res)
        outputs = ("downrange", "crossrange", "peak_axial_load", "impact_speed") if main is None else tuple(main[:4])
    outs = [o for o in outputs if o in sens]
    fig, axes = plt.subplots(1, max(1, len(outs)), figsize=(4.2 * max(1, len(outs)), 0.4 * len(res.inputs) + 1.8),
                             squeeze=False)
    for ax, o in zip(axes.flat, outs):
        # constant inputs (NaN ρ, e.g. the roll axis of a cone dispersion) are left out
        items = sorted(((k, v) for k, v in sens[o].items() if math.isfinite(v)), key=lambda kv: abs(kv[1]))
        names = [k for k, _ in items]
        vals = [v for _, v in items]
        ax.barh(names, vals, color=["#cc0000" if v < 0 else "#3465a4" for v in vals])
        ax.set_xlim(-1, 1)
        ax.axvline(0, color="k", lw=0.8)
        ax.set_title(f"{o}: Spearman ρ", fontsize=10)
        ax.tick_params(labelsize=8)
    fig.suptitle("sensitivity: rank correlation of each output with each input")
    fig.tight_layout()
    save_figure(fig, path, dpi=100)
    plt.close(fig)
    return path


def plot_convergence(res: "MonteCarloResult", path: pathlib.Path, name: str | None = None,
                     p: float = 0.99) -> pathlib.Path | None:
    """The percentile's estimate and interval against the number of runs (of the study's first main figure, the
    flight study's peak axial load); None (no picture) when no run gave the figure a value (every run failed)."""
    if name is None:
        main = _main(res)
        name = "peak_axial_load" if main is None else (main or res.figures)[0]
    v = res.column(name)
    if not np.isfinite(v).any():
        return None
    plt = _plt()
    c = st.convergence(v, p, res.confidence)
    fig, ax = plt.subplots(figsize=(7, 4))
    n = np.array(c["n"])
    ax.plot(n, c["estimate"], "o-", ms=3, label=f"p{p * 100:g} estimate")
    ax.fill_between(n, np.array(c["lower"], dtype=float), np.array(c["upper"], dtype=float), alpha=0.25,
                    label=f"{res.confidence * 100:g} % order-statistic interval (open where missing)")
    ax.set_xscale("log")
    ax.set_xlabel("runs")
    ax.set_ylabel(f"{name} ({res.units.get(name, '')})")
    ax.set_title(f"convergence of the {p * 100:g}th percentile of {name}")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path


def footprint_figure(res: "MonteCarloResult") -> Any:
    """Interactive footprint (plotly): hover shows each impact's run id, the one to pass to ``--rerun``."""
    from quatdyn.views.viz import _plotly_go

    go = _plotly_go()
    x, y = res.column("downrange"), res.column("crossrange")
    ids = res.column("run_id").astype(np.int64)
    ok = np.isfinite(x) & np.isfinite(y)
    fig = go.Figure(go.Scattergl(x=x[ok], y=y[ok], mode="markers", marker={"size": 5, "opacity": 0.6},
                                 text=[f"run {i}" for i in ids[ok]], name="impacts",
                                 hovertemplate="%{text}<br>downrange %{x:.1f} m<br>crossrange %{y:.1f} m"))
    fp = res.summary()["footprint"]
    t = np.linspace(0, 2 * np.pi, 200)
    for e in fp.get("ellipses", []):
        a, b = e["semi_axes"]
        ang = math.radians(e["angle_deg"])
        ex, ey = a * np.cos(t), b * np.sin(t)
        fig.add_trace(go.Scatter(x=e["center"][0] + ex * math.cos(ang) - ey * math.sin(ang),
                                 y=e["center"][1] + ex * math.sin(ang) + ey * math.cos(ang), mode="lines",
                                 name=f"{e['probability'] * 100:g} % ellipse", hoverinfo="skip"))
    fig.update_layout(xaxis_title="downrange (m)", yaxis_title="crossrange, right of track (m)", height=520,
                      yaxis={"scaleanchor": "x"}, margin={"l": 60, "r": 20, "t": 30, "b": 50})
    return fig


def montecarlo_section(res: "MonteCarloResult", pngs: list[pathlib.Path]) -> str:
    """The report's Monte Carlo section: spec, summary with intervals, footprint figures, failures, PNGs."""
    from quatdyn.views.report import _png, _table

    s = res.summary()
    m = res.manifest
    spec = [(d, v.get("key", ""), v.get("distribution", ""), ", ".join(f"{k} = {_fmt(x) if isinstance(x, float) else x}"
                                                                      for k, x in v.get("params", {}).items()),
             v.get("unit", ""))
            for d, v in _spec(res).items()]
    head = (f"<p>{s['runs']} runs ({m['sampling']} sampling, seed {m['seed']}, {m['n_chunks']} chunks of "
            f"{m['chunk']}), {s['failed']} failed; spec hash <code>{html.escape(m['spec_hash'][:16])}</code>.</p>")
    if s["failed"] == s["runs"]:
        head += (f"<p><b>0 of {s['runs']} runs succeeded</b>: every run failed, so there are no figures of merit "
                 "to plot; the failures are listed below.</p>")
    parts = [head, "<h3>Dispersions (SI)</h3>",
             _table(["name", "key", "distribution", "parameters", "unit"], spec, numeric_from=9)]
    parts += ["<h3>Figures of merit</h3>",
              _table(["figure", "unit", "mean", "σ", "p1", "p50", f"p99 [{res.confidence * 100:g} % interval]",
                      "min", "max"], summary_rows(s, _main(res)), numeric_from=2)]
    fp = s["footprint"]
    if "cep50" in fp:
        rows = [("CEP50 (about the mean point)", "m", *(_fmt(x) for x in fp["cep50"])),
                ("CEP90 (about the mean point)", "m", *(_fmt(x) for x in fp["cep90"])),
                ("mean point from nominal", "m", _fmt(fp["bias"]), "", "")]
        rows += [(f"{e['probability'] * 100:g} % ellipse semi-axes", "m",
                  f"{_fmt(e['semi_axes'][0])} × {_fmt(e['semi_axes'][1])}", "", "") for e in fp["ellipses"]]
        parts += ["<h3>Footprint</h3>", _table(["quantity", "unit", "value", "lower", "upper"], rows, numeric_from=2)]
    if s["failures"]:
        more = s["failed"] - len(s["failures"])
        parts += ["<h3>Failed runs</h3>", _table(["run id", "message"], [(str(i), msg) for i, msg in s["failures"]],
                                                  numeric_from=9)]
        if more > 0:
            parts.append(f"<p>… and {more} more (the runs table's <code>message</code> column has them all).</p>")
    from quatdyn.views.report import _figure_div

    if "downrange" in res.figures and "crossrange" in res.figures:
        parts += ["<h3>Footprint (interactive: hover for the run id to pass to <code>--rerun</code>)</h3>",
                  _figure_div(footprint_figure(res), "mc-footprint")]
    parts += [_png(p, p.stem) for p in pngs]
    return "".join(parts)


def nominal_section(res: "MonteCarloResult") -> str:
    """The nominal run's summary (the study's reference run), as its study type tabulates it."""
    from quatdyn.studies import framework
    from quatdyn.views.report import _table

    kind = framework.load_study(res.manifest.get("study", "flight"))
    nom = kind.read_result(res.path / "nominal.parquet")
    rows = [(label, unit, *cells) for label, unit, cells in kind.summary_rows([nom])]
    origin = "; its impact point is the footprint's origin" if "downrange" in res.figures else ""
    return (f"<p>The undispersed scenario, ended by {html.escape(nom.stop_description)}{origin}.</p>"
            + _table(["quantity", "unit", "nominal"], rows, numeric_from=2))


def _spec(res: "MonteCarloResult") -> dict[str, Any]:
    import json

    return dict(json.loads((res.path / "spec.json").read_text(encoding="utf-8"))["dispersions"])


def write_report(res: "MonteCarloResult", out: pathlib.Path,
                 log: Callable[[str], Any] = lambda m: None) -> list[pathlib.Path]:
    """PNGs and report.html (the Monte Carlo section and the nominal run's summary) into ``out``."""
    from quatdyn._core.files import write_text_atomic
    from quatdyn.views.report import _page

    out = pathlib.Path(out)
    pngs = []
    plots = ((plot_footprint, "footprint"), (plot_distributions, "distributions"), (plot_tornado, "tornado"),
             (plot_convergence, "convergence"))
    for fn, name in plots:
        if name == "footprint" and "downrange" not in res.figures:
            continue
        log(f"plotting {name}")
        png = fn(res, out / f"{name}.png")
        if png is not None:
            pngs.append(png)
    intro = (f"<p>Monte Carlo dispersion study of <code>{html.escape(str(res.path))}</code>. Inputs in SI; "
             "ellipses from the sample covariance with the two-dimensional χ² scale; percentile intervals from "
             "order statistics (docs/montecarlo.md).</p>")
    page = _page("quatdyn Monte Carlo study", [("montecarlo", "Monte Carlo", montecarlo_section(res, pngs)),
                                                ("nominal", "Nominal run", nominal_section(res))], intro)
    report = write_text_atomic(out / "report.html", page)
    return pngs + [report]
