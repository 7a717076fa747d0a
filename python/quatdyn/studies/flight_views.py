"""Views of flight results (the flight and re-entry studies'): the re-entry plots and dashboards, the cone — or a
rigid vehicle's equivalent box — in 3-D, and the report page of a set of flights, drawn with quatdyn.views'
primitives. ``quatdyn.plotting``, ``quatdyn.viz`` and ``quatdyn.report`` re-export them.

Conventions (CONVENTIONS.md): velocity frame w with x_w along the air-relative velocity and z_w toward local
down in the vertical plane, so R_nw = R_z(heading)·R_y(flight-path angle) from NED; body axes x_b out of the
nose; ``q_wb`` rotates body vectors into w.

Examples
--------
>>> import quatdyn.reentry as reentry
>>> from quatdyn.studies import flight_views
>>> scene = flight_views.reentry_scene(reentry.run(case="warhead"), n_frames=20)
>>> scene.frame_name, len(scene.frames)
('w', 20)
"""

from __future__ import annotations

import html
import math
import pathlib
from typing import Any, Callable, Sequence

import numpy as np
from numpy.typing import NDArray

from quatdyn._core.extras import needs
from quatdyn._core.files import write_text_atomic
from quatdyn.errors import InputError
from quatdyn.studies.flight import CONVENTIONS, FlightResult, Scenario, VehicleProperties, summary_rows, vehicle
from quatdyn.transform.rotation import Rotation
from quatdyn.views import plotting as _plots
from quatdyn.views.report import _figure_div, _page, _png, _table, _video_targets, check_view_options
from quatdyn.views.viz import (Scene, _check_exaggerate, _frame_indices, box_mesh, equivalent_box, plotly_animation,
                               sphere_cone_mesh, write_animation)

__all__ = ["REENTRY_FIGURES", "exaggerate_swing", "flight_scene", "nose_rosette_deg", "plot_flight", "plot_reentry",
           "reentry_report", "reentry_scene", "velocity_frame_attitude", "write_reentry_views"]

EntryResult = FlightResult
F64 = NDArray[np.float64]

#: The overlaid figures of :func:`plot_reentry`: file stem → panels (left to right).
REENTRY_FIGURES: dict[str, tuple[str, ...]] = {
    "trajectory": ("altitude_time", "speed_time"),
    "speed_altitude": ("speed_altitude",),
    "load": ("load_altitude",),
    "alpha": ("alpha_time", "alpha_q"),
    "rates": ("spin", "transverse_rates"),
    "frequencies": ("frequencies",),
    "rosette": (),
    "ground_track": ("ground_track",),
}


def _km(x: Any) -> Any:
    return x / 1e3


def _allen_eggers(r: Any) -> tuple[Any, Any, str]:
    """Allen & Eggers (NACA TR 1381, 1958, eq. 17 generalised to any ρ(h)): on a straight path at the entry
    flight-path angle γ_E with constant ballistic coefficient β = m/(C_D S) and no gravity,
    V(h) = V_E exp(−∫_h^{h_E} ρ dh' / (2 β sin|γ_E|)); ρ(h) is the run's own density column. β is the summary's
    m/(C_A S) at α = 0, or for other aerodynamics q/(n_x g0) at peak deceleration (n_x = C_A q S/(m g0))."""
    import numpy as np

    h, rho = r["altitude"], r["density"]
    beta = r.summary.get("ballistic_coefficient", float("nan"))
    if not np.isfinite(beta):
        i = int(np.argmax(r["axial_load"]))
        beta = float(r["dynamic_pressure"][i] / (r["axial_load"][i] * 9.80665))
    gamma = math.radians(abs(float(r["flight_path_angle"][0])))
    column = np.concatenate([[0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * np.abs(np.diff(h)))])
    v = float(r["speed"][0]) * np.exp(-column / (2.0 * beta * max(math.sin(gamma), 1e-6)))
    return h, v, f"Allen–Eggers, β = {beta / 1e3:.1f} t/m², γ_E = {-math.degrees(gamma):.0f}°"


def _envelope(r: Any) -> tuple[Any, Any, float] | None:
    """The slowly-varying amplitude law α ∝ (q|C_mα|)^(−1/4) (Allen 1957; Tobak & Allen, NASA TR R-19, 1959,
    undamped) on the descent to peak q. q|C_mα| ∝ f_pitch², so the law is α ∝ f_pitch^(−1/2); anchored at the
    largest α_t over the pitch period after q first reaches 10⁻³ of its peak."""
    import numpy as np

    q, f, a, t = r["dynamic_pressure"], r["pitch_frequency"], r["alpha_total"], r["t"]
    i_peak = int(np.argmax(q))
    start = np.nonzero(q[: i_peak + 1] >= 1e-3 * q[i_peak])[0]
    if len(start) == 0 or not np.isfinite(f[start[0]]) or f[start[0]] <= 0:
        return None
    i0 = int(start[0])
    window = (t >= t[i0]) & (t <= t[i0] + 1.0 / f[i0])
    a0 = float(np.max(a[window]))
    sl = slice(i0, i_peak + 1)
    return q[sl], a0 * np.sqrt(f[i0] / f[sl]), float(q[i0])


def _p_altitude_time(ax: Any, rs: Sequence[Any], colors: Sequence[str]) -> None:
    for r, c in zip(rs, colors):
        ax.plot(r["t"], _km(r["altitude"]), color=c, lw=1.2, label=r.case)
    ax.set(xlabel="time (s)", ylabel="altitude (km)", title="altitude")


def _p_speed_time(ax: Any, rs: Sequence[Any], colors: Sequence[str]) -> None:
    for r, c in zip(rs, colors):
        ax.plot(r["t"], _km(r["speed"]), color=c, lw=1.2, label=r.case)
    ax.set(xlabel="time (s)", ylabel="air-relative speed (km/s)", title="speed")


def _p_speed_altitude(ax: Any, rs: Sequence[Any], colors: Sequence[str]) -> None:
    for r, c in zip(rs, colors):
        # the run as a broad translucent band, the law as a thin dashed line on top: both stay visible where
        # they agree
        ax.plot(_km(r["speed"]), _km(r["altitude"]), color=c, lw=3.0, alpha=0.45, label=r.case)
        h, v, label = _allen_eggers(r)
        ax.plot(_km(v), _km(h), color=c, lw=1.0, ls="--", zorder=3,
                label=f"{label} ({r.case})" if len(rs) > 1 else label)
    ax.set(xlabel="air-relative speed (km/s)", ylabel="altitude (km)", title="speed vs altitude")


def _p_load_altitude(ax: Any, rs: Sequence[Any], colors: Sequence[str]) -> None:
    for r, c in zip(rs, colors):
        ax.plot(r["axial_load"], _km(r["altitude"]), color=c, lw=1.2, label=r.case)
        i = int(r["axial_load"].argmax())
        ax.plot(r["axial_load"][i], _km(r["altitude"][i]), "o", color=c, ms=4)
        ax.annotate(f"{r['axial_load'][i]:.1f} g", (r["axial_load"][i], _km(r["altitude"][i])),
                    textcoords="offset points", xytext=(4, 4), fontsize=8, color=c)
    ax.set(xlabel="axial load factor, deceleration (g)", ylabel="altitude (km)", title="axial load factor")


def _p_alpha_time(ax: Any, rs: Sequence[Any], colors: Sequence[str]) -> None:
    for r, c in zip(rs, colors):
        ax.plot(r["t"], r["alpha_total"], color=c, lw=0.6, label=r.case)
    ax.set(xlabel="time (s)", ylabel="total angle of attack α_t (deg)", title="total angle of attack")


def _p_alpha_q(ax: Any, rs: Sequence[Any], colors: Sequence[str]) -> None:
    for r, c in zip(rs, colors):
        q = r["dynamic_pressure"]
        ok = q > 0
        ax.semilogx(_km(q[ok]), r["alpha_total"][ok], color=c, lw=0.6, label=r.case)
        env = _envelope(r)
        if env is not None:
            qe, ae, q0 = env
            ax.semilogx(_km(qe), ae, color=c, lw=1.4, ls="--",
                        label=f"(q|C_mα|)^(−1/4) from q = {q0 / 1e3:.2g} kPa" + (f" ({r.case})" if len(rs) > 1 else ""))
    ax.set(xlabel="dynamic pressure q (kPa)", ylabel="α_t (deg)", title="α_t vs dynamic pressure")


def _p_spin(ax: Any, rs: Sequence[Any], colors: Sequence[str]) -> None:
    for r, c in zip(rs, colors):
        ax.plot(r["t"], r["p"], color=c, lw=1.0, label=r.case)
    ax.set(xlabel="time (s)", ylabel="spin rate p (rad/s)", title="roll rate p about x_b")


def _p_transverse(ax: Any, rs: Sequence[Any], colors: Sequence[str]) -> None:
    for r, c in zip(rs, colors):
        ax.plot(r["t"], r["q"], color=c, lw=0.5, label=f"q ({r.case})")
        ax.plot(r["t"], r["r"], color=c, lw=0.5, ls=":", label=f"r ({r.case})")
    ax.set(xlabel="time (s)", ylabel="body rate (rad/s)", title="pitch q and yaw r rates")


def _p_frequencies(ax: Any, rs: Sequence[Any], colors: Sequence[str]) -> None:
    import numpy as np

    positive = False
    for r, c in zip(rs, colors):
        h = _km(r["altitude"])
        spin, pitch = np.abs(r["p"]) / (2 * math.pi), r["pitch_frequency"]
        positive = positive or bool(np.any(spin > 0) or np.any(pitch > 0))
        # log axis: zeros (no spin, no static stability) are left out rather than drawn at −∞
        ax.plot(np.where(spin > 0, spin, np.nan), h, color=c, lw=1.2, label=f"spin |p|/2π ({r.case})")
        ax.plot(np.where(pitch > 0, pitch, np.nan), h, color=c, lw=1.2, ls="--",
                label=f"pitch natural frequency ({r.case})")
        hr = r.summary.get("roll_resonance_altitude", float("nan"))
        if np.isfinite(hr):
            i = int(np.argmin(np.abs(r["altitude"] - hr)))
            ax.plot(abs(r["p"][i]) / (2 * math.pi), hr / 1e3, "o", color=c, ms=7, mfc="none", mew=1.5,
                    label=f"roll resonance {hr / 1e3:.1f} km ({r.case})")
    if positive:
        ax.set_xscale("log")
    else:
        ax.text(0.5, 0.5, "no spin and no pitch stiffness in this run", transform=ax.transAxes, ha="center")
    ax.set(xlabel="frequency (Hz)", ylabel="altitude (km)", title="spin vs pitch frequency")


def _p_rosette(ax: Any, r: Any, color: str) -> None:
    """x_b on the unit sphere about the velocity, azimuthal equidistant projection: the distance from the
    centre is α_t; right is +y_w, up is −z_w (local up side of the path)."""
    import numpy as np
    with needs("plot", "plots"):
        from matplotlib.collections import LineCollection


    uv = nose_rosette_deg(velocity_frame_attitude(r))
    u, v = uv[:, 0], uv[:, 1]
    alpha = np.hypot(u, v)
    seg = np.stack([np.column_stack([u[:-1], v[:-1]]), np.column_stack([u[1:], v[1:]])], axis=1)
    lc = LineCollection(seg, array=_km(r["altitude"][:-1]), cmap="viridis", lw=0.6)  # type: ignore[arg-type]
    ax.add_collection(lc)
    lim = max(float(np.max(alpha)) * 1.05, 0.01)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.plot(0, 0, "+", color="k")
    ax.figure.colorbar(lc, ax=ax, label="altitude (km)", shrink=0.8)
    ax.set(xlabel="toward +y_w (deg)", ylabel="toward −z_w, up (deg)", title=f"nose rosette about v_air: {r.case}")


def _p_ground_track(ax: Any, rs: Sequence[Any], colors: Sequence[str]) -> None:
    import numpy as np

    flat = all(np.ptp(r["latitude"]) == 0 and np.ptp(r["longitude"]) == 0 for r in rs)
    for r, c in zip(rs, colors):
        if flat:
            x, y = _km(r["x_i"]), _km(r["y_i"])
        else:
            x, y = r["longitude"], r["latitude"]
        ax.plot(x, y, color=c, lw=1.4, label=r.case)
        ax.plot(x[0], y[0], "o", color=c, ms=4)
        ax.plot(x[-1], y[-1], "x", color=c, ms=6)
    if flat:
        ax.set(xlabel="east (km)", ylabel="north (km)", title="ground track (flat Earth; o entry, x end)")
        ax.set_aspect("equal", adjustable="datalim")
    else:
        ax.set(xlabel="longitude (deg)", ylabel="geodetic latitude (deg)", title="ground track (o entry, x end)")


def _finish(ax: Any) -> None:
    ax.grid(True, which="major", lw=0.4)
    ax.grid(True, which="minor", lw=0.2, alpha=0.35)
    handles, _ = ax.get_legend_handles_labels()
    if handles:
        ax.legend(fontsize=7, loc="best")


_PANELS: dict[str, Any] = {
    "altitude_time": _p_altitude_time, "speed_time": _p_speed_time, "speed_altitude": _p_speed_altitude,
    "load_altitude": _p_load_altitude, "alpha_time": _p_alpha_time, "alpha_q": _p_alpha_q, "spin": _p_spin,
    "transverse_rates": _p_transverse, "frequencies": _p_frequencies, "ground_track": _p_ground_track,
}


#: (column group, unit label, panel title) of the flight overview of a vehicle without geometry
_FLIGHT_PANELS: tuple[tuple[tuple[str, ...], str, str], ...] = (
    (("altitude",), "m", "altitude"),
    (("v_north", "v_east", "v_down"), "m/s", "velocity relative to the Earth (NED)"),
    (("yaw", "pitch", "roll"), "deg", "attitude relative to local NED (3-2-1)"),
    (("p", "q", "r"), "rad/s", "body rates relative to the inertial frame"),
    (("mach",), "1", "Mach number"),
    (("dynamic_pressure",), "Pa", "dynamic pressure"),
    (("force_x", "force_y", "force_z"), "N", "aerodynamic force, body axes"),
    (("moment_x", "moment_y", "moment_z"), "N m", "aerodynamic moment about the CG, body axes"),
    (("alpha", "beta"), "deg", "angle of attack and sideslip"),
)


def plot_reentry(results: Sequence[Any], out_dir: str | pathlib.Path, dashboards: bool = True) -> list[pathlib.Path]:
    """PNG plots of re-entry results (:class:`quatdyn.reentry.EntryResult`): ``reentry_<figure>.png`` with every
    case overlaid (figures in :data:`REENTRY_FIGURES`), and with ``dashboards`` one ``<case>_dashboard.png`` of
    all panels per case. Returns the paths.

    Examples
    --------
    >>> import tempfile
    >>> import quatdyn.reentry as reentry
    >>> from quatdyn.plotting import REENTRY_FIGURES, plot_reentry
    >>> with tempfile.TemporaryDirectory() as d:
    ...     pngs = plot_reentry([reentry.run(case="empty"), reentry.run(case="warhead")], d, dashboards=False)
    >>> len(pngs) == len(REENTRY_FIGURES)
    True
    """
    plt = _plots._pyplot()
    rs = list(results)
    if not rs:
        raise InputError("no results to plot")
    out = pathlib.Path(out_dir)
    colors = [f"C{i % 10}" for i in range(len(rs))]
    paths = []
    for stem, panels in REENTRY_FIGURES.items():
        if stem == "rosette":
            fig, axs = plt.subplots(1, len(rs), figsize=(5.2 * len(rs), 4.6), constrained_layout=True, squeeze=False)
            for ax, r, c in zip(axs[0], rs, colors):
                _p_rosette(ax, r, c)
                ax.grid(True, lw=0.3)
        else:
            fig, axs = plt.subplots(1, len(panels), figsize=(6.4 * len(panels), 4.8), constrained_layout=True,
                                    squeeze=False)
            for ax, name in zip(axs[0], panels):
                _PANELS[name](ax, rs, colors)
                _finish(ax)
        paths.append(_plots._save(fig, out / f"reentry_{stem}.png"))
    if dashboards:
        for r, c in zip(rs, colors):
            fig, axs = plt.subplots(3, 4, figsize=(22, 14), constrained_layout=True)
            names = list(_PANELS)
            flat = list(axs.flat)
            for ax, name in zip(flat, names):
                _PANELS[name](ax, [r], [c])
                _finish(ax)
            _p_rosette(flat[len(names)], r, c)
            flat[len(names)].grid(True, lw=0.3)
            for ax in flat[len(names) + 1:]:
                ax.axis("off")
            fig.suptitle(f"re-entry: {r.case} (ended by {r.stop_description})", fontsize=14)
            paths.append(_plots._save(fig, out / f"{r.file_stem}_dashboard.png", dpi=80))
    return paths


def plot_flight(results: Sequence[Any], out_dir: str | pathlib.Path) -> list[pathlib.Path]:
    """One ``<case>_flight.png`` per result (:class:`quatdyn.reentry.EntryResult` of any vehicle): altitude,
    NED velocity, Euler angles, body rates, Mach, dynamic pressure, aerodynamic loads, α and β against time,
    and the ground track. Returns the paths.

    Examples
    --------
    >>> import tempfile
    >>> import quatdyn.flight as flight
    >>> from quatdyn.plotting import plot_flight
    >>> with tempfile.TemporaryDirectory() as d:
    ...     print([p.name for p in plot_flight([flight.run("examples/nesc/case02.toml")], d)])
    ['nesc-02-tumbling-brick_flight.png']
    """
    plt = _plots._pyplot()
    rs = list(results)
    if not rs:
        raise InputError("no results to plot")
    out = pathlib.Path(out_dir)
    paths = []
    for r in rs:
        fig, axs = plt.subplots(2, 5, figsize=(26, 9), constrained_layout=True)
        flat = list(axs.flat)
        for ax, (cols, unit, title) in zip(flat, _FLIGHT_PANELS):
            for c in cols:
                ax.plot(r["t"], r[c], lw=1.1, label=c)
            ax.set_title(title, fontsize=10)
            ax.set_xlabel("t [s]")
            ax.set_ylabel(unit)
            _finish(ax)
        ax = flat[len(_FLIGHT_PANELS)]
        ax.plot(r["longitude"], r["latitude"], lw=1.2)
        ax.plot(r["longitude"][:1], r["latitude"][:1], "go", label="start")
        ax.plot(r["longitude"][-1:], r["latitude"][-1:], "rs", label="end")
        ax.set_title("ground track", fontsize=10)
        ax.set_xlabel("longitude [deg]")
        ax.set_ylabel("latitude [deg]")
        ax.ticklabel_format(useOffset=False)
        _finish(ax)
        fig.suptitle(f"flight: {r.case} (ended by {r.stop_description})", fontsize=14)
        paths.append(_plots._save(fig, out / f"{r.file_stem}_flight.png", dpi=80))
    return paths


def velocity_frame_attitude(result: "EntryResult") -> Rotation:
    """R_wb per sample of a re-entry result: body → velocity frame w, from the table's yaw/pitch/roll (q_ned_b)
    and air-relative heading/flight-path angle (R_ned_w = R_z(ψ)·R_y(γ), CONVENTIONS.md "Re-entry study").

    The angle between x_b and x_w is the total angle of attack: 90° nose-right of the velocity puts x_w on −y_b.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.reentry as reentry
    >>> import quatdyn.viz as viz
    >>> res = reentry.run(case="warhead")
    >>> r_wb = viz.velocity_frame_attitude(res)
    >>> x_b = r_wb.apply([1.0, 0.0, 0.0])                   # the nose in the velocity frame
    >>> bool(np.allclose(np.degrees(np.arccos(x_b[:, 0])), res["alpha_total"], atol=1e-6))   # its angle is α_t
    True
    """
    deg = np.radians
    r_nb = Rotation.from_euler("ZYX", np.column_stack([deg(result["yaw"]), deg(result["pitch"]),
                                                        deg(result["roll"])]))
    r_nw = Rotation.from_euler("ZYX", np.column_stack([deg(result["heading"]), deg(result["flight_path_angle"]),
                                                        np.zeros(len(result))]))
    return r_nw.inv() * r_nb


def nose_rosette_deg(r_wb: Rotation) -> F64:
    """x_b on the unit sphere about the velocity in azimuthal equidistant projection (N, 2) in degrees: the
    distance from the centre is α_t, first column toward +y_w, second toward −z_w (up).

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation
    >>> import quatdyn.viz as viz
    >>> r_wb = Rotation.from_euler("z", [[5.0]], degrees=True)          # nose 5° to the right of the velocity
    >>> np.round(viz.nose_rosette_deg(r_wb), 9)
    array([[ 5., -0.]])
    """
    x_b_w = np.asarray(r_wb.as_matrix())[:, :, 0]
    lateral = np.hypot(x_b_w[:, 1], x_b_w[:, 2])
    alpha = np.degrees(np.arctan2(lateral, x_b_w[:, 0]))
    scale = np.where(lateral > 0, alpha / np.where(lateral > 0, lateral, 1.0), 0.0)  # 0° branch: the centre
    return np.column_stack([x_b_w[:, 1] * scale, -x_b_w[:, 2] * scale])


def _vehicle_of(result: "EntryResult") -> "VehicleProperties":
    """The vehicle a result flew, rebuilt from the scenario it carries."""
    if not result.scenario.strip():
        raise InputError(f"result {result.case!r} carries no scenario, so its vehicle is unknown: pass vehicle=")
    return vehicle(None, Scenario(result.scenario))


def exaggerate_swing(r_wb: Rotation, factor: float) -> Rotation:
    """R_wb with the tilt of x_b away from x_w (the swing, angle α_t) multiplied by ``factor`` and the rotation
    about x_b (the twist) kept: R = R_swing·R_twist, R_swing the shortest rotation taking x_w to x_b.

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation
    >>> import quatdyn.viz as viz
    >>> r = viz.exaggerate_swing(Rotation.from_euler("zx", [[0.5, 30.0]], degrees=True), 10.0)
    >>> x_b = r.apply([1.0, 0.0, 0.0])
    >>> np.round(np.degrees(np.arccos(x_b[:, 0])), 9)           # the 0.5° tilt drawn as 5°
    array([5.])
    """
    if factor == 1.0:
        return r_wb
    x_b = np.asarray(r_wb.as_matrix())[:, :, 0]
    axis = np.cross([1.0, 0.0, 0.0], x_b)
    s = np.linalg.norm(axis, axis=1)
    alpha = np.arctan2(s, x_b[:, 0])
    unit = np.where(s[:, None] > 0, axis / np.where(s > 0, s, 1.0)[:, None], 0.0)  # 0° branch: no swing
    swing = Rotation.from_rotvec(unit * alpha[:, None])
    twist = swing.inv() * r_wb
    return Rotation.from_rotvec(unit * np.minimum(factor * alpha, math.pi)[:, None]) * twist


def reentry_scene(result: "EntryResult", vehicle: "VehicleProperties | None" = None, n_frames: int = 150,
                  exaggerate: float = 1.0) -> Scene:
    """The cone in the velocity frame w for a re-entry result (vehicle geometry from its scenario).
    ``exaggerate`` > 1 multiplies the drawn angle between x_b and the velocity (the title says so; the captions
    keep the true α_t) so a coning of tenths of a degree can be seen.

    Examples
    --------
    >>> import quatdyn.reentry as reentry
    >>> import quatdyn.viz as viz
    >>> scene = viz.reentry_scene(reentry.run(case="window"), n_frames=30, exaggerate=5.0)
    >>> len(scene.frames), scene.frame_name, "×5" in scene.title or "5" in scene.title
    (30, 'w', True)
    """
    _check_exaggerate(exaggerate)
    if len(result) < 2:
        raise InputError("the result has fewer than two samples; nothing to animate")
    v = vehicle if vehicle is not None else _vehicle_of(result)
    if not math.isfinite(v.length):
        return flight_scene(result, v, n_frames)
    verts, tris = sphere_cone_mesh(math.radians(v.half_angle_deg), v.base_radius, v.nose_radius, v.length)
    verts = verts - v.cg_b
    r_true = velocity_frame_attitude(result)
    r_wb = exaggerate_swing(r_true, float(exaggerate))
    t = result["t"]
    frames = _frame_indices(t, n_frames)
    nose_w = np.asarray(r_wb.apply(-v.cg_b))
    h, speed, alpha = result["altitude"], result["speed"], result["alpha_total"]
    captions = [f"t = {t[i]:6.2f} s   h = {h[i] / 1e3:6.1f} km   V = {speed[i]:5.0f} m/s   "
                f"α_t = {alpha[i]:5.2f}°" for i in frames]
    title = f"{result.case}: cone in the velocity frame w"
    if exaggerate != 1.0:
        title += f" (tilt from v_air drawn ×{exaggerate:g})"
    return Scene(title=title, frame_name="w", t=t, frames=frames,
                 r_db=r_wb, vertices_b=verts, triangles=tris,
                 axis_lengths=(-float(v.cg_b[0]) + 0.2 * v.length, 2.2 * v.base_radius, 2.2 * v.base_radius),
                 arrow_d=np.tile([1.0, 0.0, 0.0], (len(frames), 1)), arrow_label="v_air", trail_d=nose_w,
                 captions=captions, extent=0.8 * v.length, rosette_deg=nose_rosette_deg(r_true))


def flight_scene(result: "EntryResult", vehicle: "VehicleProperties | None" = None, n_frames: int = 150) -> Scene:
    """A rigid vehicle (no geometry) drawn as its equivalent uniform box (:func:`equivalent_box`) turned by its
    attitude relative to local NED (the yaw/pitch/roll columns); the arrow is the air-relative velocity.

    Examples
    --------
    >>> import quatdyn.flight as flight
    >>> import quatdyn.viz as viz
    >>> scene = viz.flight_scene(flight.run("examples/nesc/case02.toml"), n_frames=12)
    >>> len(scene.frames), scene.triangles.shape
    (12, (12, 3))
    """
    if len(result) < 2:
        raise InputError("the result has fewer than two samples; nothing to animate")
    v = vehicle if vehicle is not None else _vehicle_of(result)
    half, r_bp = equivalent_box(v.mass, v.inertia_cg_b)
    box, tris = box_mesh(half)
    verts = box @ r_bp.T
    ypr = np.column_stack([result["yaw"], result["pitch"], result["roll"]])
    r_nb = Rotation.from_euler("ZYX", ypr, degrees=True)
    t = result["t"]
    frames = _frame_indices(t, n_frames)
    v_ned = np.column_stack([result["v_north"] - result["wind_north"], result["v_east"] - result["wind_east"],
                             result["v_down"] - result["wind_down"]])
    vn = np.linalg.norm(v_ned, axis=1, keepdims=True)
    arrow = np.where(vn > 0, v_ned / np.where(vn > 0, vn, 1.0), np.array([0.0, 0.0, 1.0]))[frames]
    reach = float(np.max(np.linalg.norm(verts, axis=1)))
    tip = np.asarray(r_nb.apply([reach, 0.0, 0.0]))
    h, speed = result["altitude"], result["speed"]
    captions = [f"t = {t[i]:6.2f} s   h = {h[i]:8.1f} m   V_air = {speed[i]:6.1f} m/s" for i in frames]
    return Scene(title=f"{result.case}: attitude relative to local NED (x north, y east, z down)",
                 frame_name="NED", t=t, frames=frames, r_db=r_nb, vertices_b=verts, triangles=tris,
                 axis_lengths=(1.4 * reach, 1.4 * reach, 1.4 * reach), arrow_d=arrow, arrow_label="v_air",
                 trail_d=tip, captions=captions, extent=1.5 * reach)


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
    vehicles = [_vehicle_of(r) for r in rs]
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
