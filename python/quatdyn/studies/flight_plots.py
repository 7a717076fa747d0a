"""PNG plots of flight results (the flight and re-entry studies'): every case and all cases overlaid, the
re-entry dashboards, drawn with :mod:`quatdyn.views.plotting`'s primitives.
"""

from __future__ import annotations

import math
import pathlib
from typing import Any, Sequence

import numpy as np

from quatdyn._core.extras import needs
from quatdyn.errors import InputError
from quatdyn.views import plotting as _plots
from quatdyn.studies.flight_scenes import nose_rosette_deg, velocity_frame_attitude

__all__ = ["REENTRY_FIGURES", "plot_flight", "plot_reentry"]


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
