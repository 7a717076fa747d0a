"""Static plots (matplotlib, Agg backend, PNG). matplotlib is an optional dependency: ``pip install quatdyn[plot]``."""

from __future__ import annotations

import pathlib
from typing import Any


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - exercised only without matplotlib
        raise ImportError("plots need matplotlib: pip install 'quatdyn[plot]'") from e
    return plt


_STYLE = {
    "quaternion": ("quaternion, k = 0", "C0", "-"),
    "quaternion_stabilized": ("quaternion, stabilized", "C2", "--"),
    "dcm": ("direction cosines", "C1", "-"),
    "euler": ("yaw-pitch-roll angles", "C3", "-"),
}


def plot_kinematics_accuracy(result: dict[str, Any], path: str | pathlib.Path) -> pathlib.Path:
    """Three panels from :func:`quatdyn.dynamics.kinematics_accuracy`: the exact pitch angle, the attitude error of
    each kinematics and its constraint error (‖q‖ − 1, ‖AᵀA − I‖), on log scales. Returns the PNG path."""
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
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
