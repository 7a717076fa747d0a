"""quatdyn.report: one self-contained HTML page per study — scenario, mass properties, summary table, PNG plots
and the interactive 3D animation (plotly.js inlined, images as data URIs), so it opens with no network.

``write_reentry_views`` is what ``quatdyn reentry --report`` and ``quatdyn view`` run: the PNG plots, the GIF
(and MP4 when an ffmpeg is found) per case, and ``report.html``.

Examples
--------
>>> import quatdyn.report as report
>>> report.VIDEO_CHOICES
('auto', 'gif', 'mp4', 'all', 'none')
"""

from __future__ import annotations

import base64
import datetime
import html
import pathlib
from typing import TYPE_CHECKING, Any, Callable, Sequence

import numpy as np

from quatdyn._core.files import write_text_atomic
from quatdyn.errors import InputError, ResultFileError
from quatdyn._core.extras import needs

if TYPE_CHECKING:
    from quatdyn.dynamics import AttitudeResult

__all__ = ["VIDEO_CHOICES", "attitude_report", "check_view_options", "result_kind", "write_attitude_views"]

#: ``video`` choices: GIF always and MP4 when ffmpeg is found ("auto"), only one, or none.
VIDEO_CHOICES = ("auto", "gif", "mp4", "all", "none")

_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0 auto;max-width:1400px;padding:0 24px 48px;
color:#1d2330;line-height:1.4}
h1{font-size:1.6em;margin:24px 0 4px}h2{margin-top:36px;border-bottom:1px solid #d5d9e0;padding-bottom:4px}
table{border-collapse:collapse;font-size:0.92em;margin:8px 0}td,th{padding:3px 10px;border-bottom:1px solid #e6e9ee}
th{background:#f3f5f8;text-align:left}td.n{text-align:right;font-variant-numeric:tabular-nums}
img{max-width:100%;border:1px solid #e6e9ee;margin:6px 0}pre{background:#f6f8fa;padding:10px;overflow:auto;
font-size:0.85em}details{margin:6px 0}summary{cursor:pointer;font-weight:600}.meta{color:#5a6272;font-size:0.9em}
nav a{margin-right:14px}.fig3d{border:1px solid #e6e9ee;margin:10px 0}
"""


# Pausing interrupts Plotly.animate, which then rejects its promise with no reason; nothing failed, so keep it out
# of the console (any other rejection still reaches it).
_QUIET_PAUSE = ("<script>window.addEventListener('unhandledrejection', function (e) {"
                " if (e.reason === undefined) { e.preventDefault(); } });</script>")


def _png(path: pathlib.Path, alt: str) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'


def _table(header: Sequence[str], rows: Sequence[Sequence[str]], numeric_from: int = 1) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f'<td class="n">{html.escape(c)}</td>' if j >= numeric_from else
                                    f"<td>{html.escape(c)}</td>" for j, c in enumerate(row)) + "</tr>"
                   for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _page(title: str, sections: list[tuple[str, str, str]], intro: str) -> str:
    from quatdyn import __version__
    from quatdyn.views.viz import _plotly_go

    _plotly_go()
    with needs("plot", "the HTML report"):
        import plotly.offline  # type: ignore[import-untyped]

    nav = "".join(f'<a href="#{sid}">{html.escape(name)}</a>' for sid, name, _ in sections)
    body = "".join(f'<h2 id="{sid}">{html.escape(name)}</h2>{content}' for sid, name, content in sections)
    created = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    return (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{html.escape(title)}</title>'
            f'<meta name="viewport" content="width=device-width, initial-scale=1"><style>{_CSS}</style>'
            f'<script type="text/javascript">{plotly.offline.get_plotlyjs()}</script>{_QUIET_PAUSE}</head><body>'
            f'<h1>{html.escape(title)}</h1><p class="meta">quatdyn {html.escape(__version__)} · written {created} · '
            f'self-contained: opens offline</p>{intro}<nav>{nav}</nav>{body}</body></html>')


def _figure_div(fig: Any, div_id: str) -> str:
    div = fig.to_html(full_html=False, include_plotlyjs=False, div_id=div_id, auto_play=False,
                      config={"displaylogo": False, "responsive": True})
    return f'<div class="fig3d">{div}</div>'


def check_view_options(video: str, n_frames: int, exaggerate: float = 1.0, report: bool = True) -> None:
    """Fails before any work when the pictures cannot be made: an unknown ``video`` choice, fewer than two
    frames, an exaggeration outside 1–100, matplotlib missing (or plotly, for the report).

    Examples
    --------
    >>> from quatdyn.report import check_view_options
    >>> check_view_options("gif", 30)                          # fine: returns None
    >>> try:
    ...     check_view_options("avi", 30)
    ... except ValueError as e:
    ...     print(type(e).__name__)
    InputError
    """
    from quatdyn.views.plotting import _pyplot
    from quatdyn.views.viz import _check_exaggerate, _check_frames, _plotly_go

    if video not in VIDEO_CHOICES:
        raise InputError(f"unknown video choice {video!r}: expected one of {', '.join(VIDEO_CHOICES)}")
    _check_frames(n_frames)
    _check_exaggerate(exaggerate)
    _pyplot()
    if report:
        _plotly_go()


def _video_targets(video: str, say: Callable[[str], Any]) -> tuple[bool, bool]:
    """(write a GIF, write an MP4) for a ``video`` choice; "auto" writes the MP4 only when ffmpeg is found."""
    from quatdyn.views.viz import ffmpeg_executable

    gif = video in ("gif", "all", "auto")
    mp4 = video in ("mp4", "all") or (video == "auto" and ffmpeg_executable() is not None)
    if video == "auto" and not mp4:
        say("no ffmpeg found: MP4 skipped (apt install ffmpeg, or pip install 'quatdyn[video]')")
    return gif, mp4


def result_kind(path: str | pathlib.Path) -> str:
    """"attitude" or "reentry" for a Parquet file written by quatdyn (ValueError otherwise).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import quatdyn.dynamics as dyn
    >>> from quatdyn.report import result_kind
    >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.0, 0.0], (0.0, 1.0), t_eval=[0.0, 1.0])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     print(result_kind(res.to_parquet(pathlib.Path(d) / "spin.parquet")))
    attitude
    """
    with needs("study", "the HTML report"):
        import pyarrow.parquet as pq  # type: ignore[import-untyped]

    p = pathlib.Path(path)
    try:
        meta = pq.read_schema(p).metadata or {}
    except (OSError, ValueError) as e:
        raise ResultFileError(f"cannot read {p} as Parquet: {e}", path=str(p)) from None
    kind = meta.get(b"quatdyn.kind", b"").decode()
    if kind == "attitude":
        return kind
    if b"quatdyn.units" in meta:
        return "reentry"
    raise ResultFileError(f"{p} is not a quatdyn result (no quatdyn metadata)", path=str(p))


def write_attitude_views(result: "AttitudeResult", out_dir: str | pathlib.Path, inertia: Any = None,
                         video: str = "auto", n_frames: int = 150, title: str = "quatdyn attitude simulation",
                         log: Callable[[str], Any] | None = None) -> list[pathlib.Path]:
    """``attitude.png``, the GIF/MP4 of the body in the reference frame and ``report.html`` into ``out_dir``.

    Examples
    --------
    >>> import tempfile
    >>> import quatdyn.dynamics as dyn
    >>> from quatdyn.report import write_attitude_views
    >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 2.0, 0.1], (0.0, 10.0))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     names = sorted(p.name for p in write_attitude_views(res, d, inertia=[1.0, 2.0, 3.0], video="none", n_frames=4))
    >>> names
    ['attitude.png', 'report.html']
    """
    from quatdyn.views.plotting import plot_attitude
    from quatdyn.views.viz import attitude_scene, write_animation

    check_view_options(video, n_frames)
    say = log or (lambda _m: None)
    out = pathlib.Path(out_dir)
    say("writing plots")
    written = [plot_attitude(result, out / "attitude.png", title=title)]
    want_gif, want_mp4 = _video_targets(video, say)
    if want_gif or want_mp4:
        say("writing animation")
        written += write_animation(attitude_scene(result, inertia, n_frames, title=title),
                                   gif=out / "attitude.gif" if want_gif else None,
                                   mp4=out / "attitude.mp4" if want_mp4 else None)
    say("writing report.html")
    written.append(attitude_report(result, out / "report.html", inertia, title, n_frames, png=written[0]))
    return written


def attitude_report(result: "AttitudeResult", path: str | pathlib.Path, inertia: Any = None,
                    title: str = "quatdyn attitude simulation", n_frames: int = 150,
                    png: pathlib.Path | None = None) -> pathlib.Path:
    """A self-contained HTML page for an attitude-only simulation: the quaternion, ‖q‖ − 1, energy and
    momentum-error plot (``png`` if already drawn) and the body (a box with the inertia's proportions) animated
    in the reference frame.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import quatdyn.dynamics as dyn
    >>> from quatdyn.report import attitude_report
    >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 2.0, 0.1], (0.0, 10.0))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     page = attitude_report(res, pathlib.Path(d) / "spin.html", inertia=[1.0, 2.0, 3.0], n_frames=4)
    ...     print(page.name, page.stat().st_size > 100_000)
    spin.html True
    """
    import tempfile

    from quatdyn.views.plotting import plot_attitude
    from quatdyn.views.viz import attitude_scene, plotly_animation

    path = pathlib.Path(path)
    if png is not None:
        img = _png(png, "attitude")
    else:
        with tempfile.TemporaryDirectory() as tmp:
            img = _png(plot_attitude(result, pathlib.Path(tmp) / "attitude.png", title=title), "attitude")
    q = np.asarray(result.q_nb)
    e = np.asarray(result.energy)
    h = np.asarray(result.momentum_ref)
    rows = [["samples", "", str(len(result.t))], ["time span", "s", f"{result.t[0]:.6g} – {result.t[-1]:.6g}"],
            ["max |‖q‖ − 1|", "", f"{np.max(np.abs(np.linalg.norm(q, axis=1) - 1)):.3e}"],
            ["max |E − E₀|/E₀", "", f"{np.max(np.abs(e - e[0])) / (abs(e[0]) or 1.0):.3e}"],
            ["max ‖H − H₀‖/‖H₀‖", "", f"{np.max(np.linalg.norm(h - h[0], axis=1)) / (np.linalg.norm(h[0]) or 1.0):.3e}"],
            ["integrator steps / rejected / RHS", "", f"{result.n_steps} / {result.n_rejected} / {result.nfev}"]]
    anim = _figure_div(plotly_animation(attitude_scene(result, inertia, n_frames, title=title)), "anim-0")
    sections = [("summary", "Summary", _table(["quantity", "unit", "value"], rows, numeric_from=2)),
                ("animation", "3D animation", "<p>Body (box with the inertia's proportions) in the reference "
                 "frame; the dashed arrow is the angular momentum H.</p>" + anim), ("plots", "Plots", img)]
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, _page(title, sections, ""))
    return path

