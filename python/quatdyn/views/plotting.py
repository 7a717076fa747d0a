"""Static plots (matplotlib, Agg backend, PNG). matplotlib is an optional dependency: ``pip install quatdyn[plot]``.

Examples
--------
>>> import pathlib, tempfile
>>> import quatdyn.dynamics as dyn
>>> from quatdyn import plotting
>>> with tempfile.TemporaryDirectory() as d:
...     png = plotting.plot_kinematics_accuracy(dyn.kinematics_accuracy(t_end=5.0), pathlib.Path(d) / "k.png")
...     print(png.suffix)
.png
"""

from __future__ import annotations

import pathlib
from typing import Any

from quatdyn._core.extras import needs

__all__ = ["plot_attitude", "plot_kinematics_accuracy"]


def _pyplot() -> Any:
    with needs("plot", "plots"):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    return plt


_STYLE = {
    "quaternion": ("quaternion, k = 0", "C0", "-"),
    "quaternion_stabilized": ("quaternion, stabilized", "C2", "--"),
    "dcm": ("direction cosines", "C1", "-"),
    "euler": ("yaw-pitch-roll angles", "C3", "-"),
}


def plot_kinematics_accuracy(result: dict[str, Any], path: str | pathlib.Path) -> pathlib.Path:
    """Three panels from :func:`quatdyn.dynamics.kinematics_accuracy`: the exact pitch angle, the attitude error of
    each kinematics and its constraint error (‖q‖ − 1, ‖AᵀA − I‖), on log scales. Returns the PNG path.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import quatdyn.dynamics as dyn
    >>> from quatdyn.plotting import plot_kinematics_accuracy
    >>> with tempfile.TemporaryDirectory() as d:
    ...     png = plot_kinematics_accuracy(dyn.kinematics_accuracy(t_end=10.0), pathlib.Path(d) / "accuracy.png")
    ...     print(png.name, png.read_bytes()[1:4])
    accuracy.png b'PNG'
    """
    import numpy as np

    plt = _pyplot()
    t = result["t"]
    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True, constrained_layout=True)
    ax[0].plot(t, np.degrees(result["pitch"]), color="k", lw=1)
    ax[0].axhline(90, color="C3", lw=0.6, ls=":")
    ax[0].axhline(-90, color="C3", lw=0.6, ls=":")
    ax[0].set_ylabel("exact pitch θ (deg)")
    ax[0].set_title(f"Torque-free tumbling body, fixed-step RK4, dt = {result['dt']} s")
    floor = 1e-17
    for key, (label, color, ls) in _STYLE.items():
        r = result[key]
        ax[1].semilogy(t, np.maximum(r["attitude_error"], floor), color=color, ls=ls, lw=1, label=label)
        if r["constraint_error"] is not None:
            ax[2].semilogy(t, np.maximum(np.abs(r["constraint_error"]), floor), color=color, ls=ls, lw=1,
                           label={"dcm": "‖AᵀA − I‖_F"}.get(key, f"|‖q‖ − 1|, {label}"))
    ax[1].set_ylabel("attitude error vs closed form (rad)")
    ax[1].legend(loc="upper left", fontsize=8)
    ax[2].set_ylabel("constraint error")
    ax[2].set_xlabel("time (s)")
    ax[2].legend(loc="upper left", fontsize=8)
    for a in ax:
        a.grid(True, which="both", lw=0.3)
    from quatdyn._core.files import save_figure

    path = save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path


def _save(fig: Any, path: pathlib.Path, dpi: int = 100) -> pathlib.Path:
    from quatdyn._core.files import save_figure

    plt = _pyplot()
    save_figure(fig, path, dpi=dpi)
    plt.close(fig)
    return path


def plot_attitude(result: Any, path: str | pathlib.Path, title: str = "attitude simulation") -> pathlib.Path:
    """Four panels for a :class:`quatdyn.dynamics.AttitudeResult`: the quaternion components (scalar first),
    ‖q‖ − 1, the relative kinetic-energy error (E − E₀)/E₀ and the inertial angular-momentum error
    ‖H − H₀‖/‖H₀‖ (both zero for a torque-free body). Returns the PNG path.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import quatdyn.dynamics as dyn
    >>> from quatdyn.plotting import plot_attitude
    >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 2.0, 0.1], (0.0, 10.0))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     print(plot_attitude(res, pathlib.Path(d) / "spin.png", title="tennis racket").name)
    spin.png
    """
    import numpy as np

    plt = _pyplot()
    t, q = np.asarray(result.t), np.asarray(result.q_nb)
    e, h = np.asarray(result.energy), np.asarray(result.momentum_ref)
    fig, ax = plt.subplots(4, 1, figsize=(9, 10), sharex=True, constrained_layout=True)
    for i, (name, color) in enumerate(zip(("w", "x", "y", "z"), ("k", "C0", "C1", "C2"))):
        ax[0].plot(t, q[:, i], color=color, lw=1, label=f"q_{name}")
    ax[0].set_ylabel("q (scalar first, body → reference)")
    ax[0].legend(loc="upper right", ncol=4, fontsize=8)
    ax[0].set_title(title)
    floor = 1e-17
    ax[1].semilogy(t, np.maximum(np.abs(np.linalg.norm(q, axis=1) - 1.0), floor), color="C3", lw=1)
    ax[1].set_ylabel("|‖q‖ − 1|")
    e0 = e[0] if e[0] != 0 else 1.0
    ax[2].semilogy(t, np.maximum(np.abs((e - e[0]) / e0), floor), color="C4", lw=1)
    ax[2].set_ylabel("|E − E₀| / E₀")
    h0 = float(np.linalg.norm(h[0])) or 1.0
    ax[3].semilogy(t, np.maximum(np.linalg.norm(h - h[0], axis=1) / h0, floor), color="C5", lw=1)
    ax[3].set_ylabel("‖H − H₀‖ / ‖H₀‖ (reference frame)")
    ax[3].set_xlabel("time (s)")
    for a in ax:
        a.grid(True, which="both", lw=0.3)
    return _save(fig, pathlib.Path(path))


