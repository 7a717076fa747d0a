"""Views of flight results (the flight and re-entry studies'): the report page of a set of flights and every view
of them written at once, from the plots (:mod:`~quatdyn.studies.flight_plots`) and the 3-D scenes
(:mod:`~quatdyn.studies.flight_scenes`). ``quatdyn.plotting``, ``quatdyn.viz`` and ``quatdyn.report`` re-export
them.

Conventions (CONVENTIONS.md): velocity frame w with x_w along the air-relative velocity and z_w toward local
down in the vertical plane, so R_nw = R_z(heading)·R_y(flight-path angle) from NED; body axes x_b out of the
nose; ``q_wb`` rotates body vectors into w.

Examples
--------
>>> import quatdyn.reentry as reentry
>>> import pathlib, tempfile
>>> from quatdyn.studies import flight_views
>>> with tempfile.TemporaryDirectory() as d:
...     page = flight_views.reentry_report([reentry.run(case="warhead")], pathlib.Path(d) / "report.html")
...     page.name
'report.html'
"""

from __future__ import annotations

import html
import math
import pathlib
from typing import Any, Callable, Sequence


from quatdyn._core.files import write_text_atomic
from quatdyn.errors import InputError
from quatdyn.studies.flight import CONVENTIONS, FlightResult, Scenario, VehicleProperties, summary_rows
from quatdyn.views.report import _figure_div, _page, _png, _table, _video_targets, check_view_options
from quatdyn.views.viz import plotly_animation, write_animation
from quatdyn.studies.flight_plots import plot_flight, plot_reentry
from quatdyn.studies.flight_scenes import reentry_scene, vehicle_of

__all__ = ["reentry_report", "write_reentry_views"]

EntryResult = FlightResult


def _is_rigid(result: "EntryResult") -> bool:
    """Whether a result's vehicle was given by its mass properties (no geometry: its length is NaN)."""
    return not math.isfinite(result.summary.get("length", math.nan))


def _mass_properties(v: "VehicleProperties") -> str:
    if not math.isfinite(v.length):
        rows = [
            ("mass", "kg", f"{v.mass:.6g}"),
            ("CG x_b / y_b / z_b", "m", " / ".join(f"{c:.5g}" for c in v.cg_b)),
            ("principal moments I1 / I2 / I3", "kg m²", " / ".join(f"{c:.5g}" for c in v.principal_moments)),
            ("reference area S / length", "m², m", f"{v.reference_area:.5g} / {v.reference_length:.4g}"),
        ]
        inertia = _table(["", "x_b", "y_b", "z_b"], [[axis] + [f"{c:.6g}" for c in row]
                                                    for axis, row in zip(("x_b", "y_b", "z_b"), v.inertia_cg_b)])
        return (_table(["quantity", "unit", "value"], rows, numeric_from=2)
                + f"<p>Inertia tensor about the CG, body axes (kg m²):</p>{inertia}")
    rows = [
        ("mass", "kg", f"{v.mass:.4f}"),
        ("CG x_b / y_b / z_b (nose-tip origin)", "m", " / ".join(f"{c:.5f}" for c in v.cg_b)),
        ("CG aft of nose", "m", f"{v.cg_station:.4f}"),
        ("CG off axis", "mm", f"{v.cg_offset * 1e3:.3f}"),
        ("principal moments I1 / I2 / I3", "kg m²", " / ".join(f"{c:.5g}" for c in v.principal_moments)),
        ("principal-axis tilt from x_b", "deg", f"{v.principal_axis_tilt_deg:.4f}"),
        ("half angle / base radius / nose radius / length", "deg, m",
         f"{v.half_angle_deg:.3g} / {v.base_radius:.4g} / {v.nose_radius:.4g} / {v.length:.4f}"),
        ("reference area S / length d", "m², m", f"{v.reference_area:.5g} / {v.reference_length:.4g}"),
    ]
    rows += [(f"derivative {k}", "", f"{val:.5g}") for k, val in v.derivatives.items()]
    inertia = _table(["", "x_b", "y_b", "z_b"],
                     [[axis] + [f"{c:.6g}" for c in row] for axis, row in zip(("x_b", "y_b", "z_b"), v.inertia_cg_b)])
    parts = _table(["part", "mass (kg)", "CG x_b (m)", "CG y_b (m)", "CG z_b (m)"],
                   [[n, f"{m:.4f}"] + [f"{c:.5f}" for c in cg] for n, m, cg in v.parts])
    return (_table(["quantity", "unit", "value"], rows, numeric_from=2)
            + f"<p>Inertia tensor about the CG, body axes (kg m²):</p>{inertia}<p>Parts:</p>{parts}")


def reentry_report(results: Sequence["EntryResult"], path: str | pathlib.Path, pngs: Sequence[pathlib.Path] = (),
                   n_frames: int = 150, files: Sequence[pathlib.Path] = (),
                   title: str = "quatdyn re-entry study", exaggerate: float = 1.0) -> pathlib.Path:
    """Writes the self-contained ``report.html`` for re-entry results: summary table, mass properties, the PNGs
    given (embedded), one interactive 3D animation per case (``n_frames`` frames), the scenarios, and a list of
    the other ``files`` written beside it.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import quatdyn.reentry as reentry
    >>> from quatdyn.report import reentry_report
    >>> with tempfile.TemporaryDirectory() as d:
    ...     page = reentry_report([reentry.run(case="empty")], pathlib.Path(d) / "report.html", n_frames=4)
    ...     html = page.read_text()
    >>> import re
    >>> "Plotly.newPlot" in html, re.search(r'<script[^>]+src="https?:', html) is None   # plotly.js inlined
    (True, True)
    """

    rs = list(results)
    if not rs:
        raise InputError("no results to report")
    path = pathlib.Path(path)
    vehicles = [vehicle_of(r) for r in rs]
    summary = _table(["quantity", "unit"] + [r.case for r in rs],
                     [[label, unit, *cells] for label, unit, cells in summary_rows(rs)]
                     + [["stopped by", "", *(r.stop_description for r in rs)],
                        ["samples", "", *(str(len(r)) for r in rs)]], numeric_from=2)
    mass = "".join(f"<h3>{html.escape(r.case)}</h3>{_mass_properties(v)}" for r, v in zip(rs, vehicles))
    overlay = [p for p in pngs if p.name.startswith("reentry_")]
    dash = [p for p in pngs if not p.name.startswith("reentry_")]
    flights = [p for p in dash if p.stem.endswith("_flight")]
    dash = [p for p in dash if p not in flights]
    plots = "".join(_png(p, p.stem) for p in overlay + flights)
    plots += "".join(f"<details><summary>{html.escape(p.stem)}</summary>{_png(p, p.stem)}</details>" for p in dash)
    anim = ("<p>A cone is drawn in its velocity frame w (x_w along the air-relative velocity, z_w toward local "
            "down); a vehicle given by its mass properties as its equivalent uniform box in local NED. "
            "▶ play, ❚❚ pause, drag the slider to scrub, drag the scene to rotate, scroll to zoom. The orange "
            "line is the nose's (the box's x_b tip's) path since the previous frame.</p>")
    for k, (r, v) in enumerate(zip(rs, vehicles)):
        anim += f"<h3>{html.escape(r.case)}</h3>"
        if len(r) < 2:  # a flight that stopped where it started (on the ground, not climbing)
            anim += f"<p>{html.escape(r.stop_description)} at t = 0: one sample, nothing to animate.</p>"
            continue
        anim += _figure_div(plotly_animation(reentry_scene(r, v, n_frames, exaggerate)), f"anim-{k}")
    conventions = _table(["item", "convention"], [[k, v] for k, v in CONVENTIONS.items()], numeric_from=9)
    scen = "".join(f"<details><summary>{html.escape(r.case)} (resolved, every default filled in)</summary>"
                   f"<pre>{html.escape(r.scenario)}</pre></details>" for r in rs)
    listing = ""
    if files:
        listing = "<ul>" + "".join(f'<li><a href="{html.escape(f.name)}">{html.escape(f.name)}</a></li>'
                                   for f in files) + "</ul>"
    sections = [("summary", "Summary", summary), ("animation", "3D animation", anim), ("plots", "Plots", plots),
                ("mass", "Mass properties", mass), ("scenario", "Scenario", scen),
                ("conventions", "Conventions", conventions)]
    if listing:
        sections.append(("files", "Files beside this report", listing))
    intro = f"<p>Cases: {html.escape(', '.join(r.case for r in rs))}.</p>"
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, _page(title, sections, intro))
    return path


def write_reentry_views(results: Sequence["EntryResult"], out_dir: str | pathlib.Path, video: str = "auto",
                        n_frames: int = 150, report: bool = True, exaggerate: float = 1.0,
                        log: Callable[[str], Any] | None = None) -> list[pathlib.Path]:
    """PNG plots, per-case GIF/MP4 (``video`` in :data:`VIDEO_CHOICES`) and ``report.html`` into ``out_dir``;
    ``exaggerate`` multiplies the drawn tilt from the velocity in the animations. ``log(message)`` is told what
    is being written. Returns every path written.

    Examples
    --------
    >>> import tempfile
    >>> import quatdyn.reentry as reentry
    >>> from quatdyn.report import write_reentry_views
    >>> with tempfile.TemporaryDirectory() as d:
    ...     paths = write_reentry_views([reentry.run(case="empty")], d, video="none", n_frames=4)
    ...     names = sorted(p.name for p in paths)
    >>> "report.html" in names, any(n.endswith(".png") for n in names)
    (True, True)
    """

    check_view_options(video, n_frames, exaggerate, report)
    say = log or (lambda _m: None)
    out = pathlib.Path(out_dir)
    rs = list(results)
    if not rs:
        raise InputError("no results to plot")
    say("writing plots")
    cones = [r for r in rs if not _is_rigid(r)]
    rigid = [r for r in rs if _is_rigid(r)]
    pngs = (plot_reentry(cones, out) if cones else []) + (plot_flight(rigid, out) if rigid else [])
    written: list[pathlib.Path] = list(pngs)
    want_gif, want_mp4 = _video_targets(video, say)
    for r in rs:
        if (want_gif or want_mp4) and len(r) < 2:
            say(f"no animation of {r.case}: it stopped where it started (one sample)")
        elif want_gif or want_mp4:
            say(f"writing animation {r.case}")
            written += write_animation(reentry_scene(r, n_frames=n_frames, exaggerate=exaggerate),
                                       gif=out / f"{r.file_stem}.gif" if want_gif else None,
                                       mp4=out / f"{r.file_stem}.mp4" if want_mp4 else None)
    if report:
        say("writing report.html")
        written.append(reentry_report(rs, out / "report.html", pngs, n_frames=n_frames, exaggerate=exaggerate,
                                      files=[p for p in written if p.suffix in (".gif", ".mp4")]))
    return written
