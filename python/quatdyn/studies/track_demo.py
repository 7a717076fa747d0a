"""The tracking example: a radar at a site tracks a simulated ballistic target with seed 001's tracker in each of
the four filter forms; Monte Carlo NEES and NIS against their χ² bands. Used by ``quatdyn track``."""

from __future__ import annotations

import math
import pathlib
from typing import Any

import numpy as np

from quatdyn._core.files import save_figure

from quatdyn import dynamics as dyn
from quatdyn import frames as fr
from quatdyn.estimation import tracking as tr

SITE = (34.0, -117.0, 0.0)  # lat, lon (deg), h (m)
FACE = (30.0, 20.0)  # boresight azimuth and tilt (deg)
SIGMAS = (15.0, 0.5, 5e-4)  # range (m), range rate (m/s), direction cosine
R0 = 100_000.0


def ballistic_truth(duration: float = 60.0, dt: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Target states in the radar face frame: a ballistic arc in uniform gravity over a flat, non-rotating Earth
    (ENU at the site as the inertial frame, adequate for one minute), propagated by quatdyn.dynamics.simulate."""
    t_eval = np.arange(0.0, duration + 0.5 * dt, dt)
    r0_enu = np.array([45_000.0, 70_000.0, 45_000.0])
    v0_enu = np.array([-900.0, -1400.0, -300.0])
    res = dyn.simulate(1.0, np.eye(3), r0_enu, v0_enu, [1, 0, 0, 0], [0, 0, 0], (0.0, duration),
                       gravity=[0.0, 0.0, -9.80665], t_eval=t_eval, rtol=1e-12, atol=1e-9)
    face = fr.RadarFace(*FACE)
    q = face.q_enu_radar  # radar → ENU, so ENU → radar is its frame operator L_q*
    return res.t, q.rotate_frame(res.r_i), q.rotate_frame(res.v_i)


def simulate_tracks(runs: int = 30, seed: int = 7, q_accel: float = 40.0) -> dict[str, Any]:
    """Runs every filter form on `runs` noisy measurement sequences of the same target; returns errors, σ, NEES, NIS."""
    t, r, v = ballistic_truth()
    truth = np.array([tr.RadarTracker.state_from_cartesian(ri, vi, R0) for ri, vi in zip(r, v)])
    sr, srd, su = SIGMAS
    out: dict[str, Any] = {"t": t, "truth": truth, "runs": runs, "forms": {}}
    for method in tr.METHODS:
        rng = np.random.default_rng(seed)
        errs, sig, nees, nis = [], [], [], []
        for _ in range(runs):
            rn = np.linalg.norm(r, axis=1)
            meas = np.stack([rn + sr * rng.normal(size=len(t)), r[:, 0] / rn + su * rng.normal(size=len(t)),
                             r[:, 1] / rn + su * rng.normal(size=len(t)),
                             np.einsum("ij,ij->i", r, v) / rn + srd * rng.normal(size=len(t))], axis=1)
            trk = tr.RadarTracker(R0, sigma_range=sr, sigma_range_rate=srd, sigma_u=su, q_accel=q_accel,
                                  method=method)
            trk.initialize(meas[0, 0], meas[0, 1], meas[0, 2], meas[0, 3], P0=np.diag([(sr / rn[0]) ** 2, su**2, su**2, (2 * srd / rn[0]) ** 2,
                                                 (2e-3) ** 2, (2e-3) ** 2]))
            e_run, s_run, ne_run, ni_run = [], [], [], []
            for k in range(1, len(t)):
                ni_run.append(trk.step(t[k] - t[k - 1], meas[k, 0], meas[k, 1], meas[k, 2], meas[k, 3]))
                e = trk.x - truth[k]
                p = trk.P
                e_run.append(e)
                s_run.append(np.sqrt(np.diag(p)))
                ne_run.append(float(tr.nees(e, p)))
            errs.append(e_run)
            sig.append(s_run)
            nees.append(ne_run)
            nis.append(ni_run)
        out["forms"][method] = {"err": np.array(errs), "sigma": np.array(sig), "nees": np.array(nees),
                                "nis": np.array(nis)}
    out["nees_band"] = tr.chi2_bounds(6, runs, 0.95)
    out["nis_band"] = tr.chi2_bounds(4, runs, 0.95)
    return out


def plot(result: dict[str, Any], out_dir: str | pathlib.Path) -> list[pathlib.Path]:
    from quatdyn.views.plotting import _pyplot

    plt = _pyplot()
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    t = result["t"][1:]
    paths = []
    labels = ["ln(R/R0)", "u_left", "u_up", "Ṙ/R (1/s)", "u̇_left (1/s)", "u̇_up (1/s)"]
    fig, ax = plt.subplots(len(tr.METHODS), 3, figsize=(13, 11), sharex=True, constrained_layout=True)
    for row, method in enumerate(tr.METHODS):
        f = result["forms"][method]
        for col, k in enumerate((0, 1, 3)):
            a = ax[row, col]
            a.plot(t, f["err"][0, :, k], color="C0", lw=1, label="error (run 1)")
            s = f["sigma"][0, :, k]
            a.fill_between(t, -2 * s, 2 * s, color="C0", alpha=0.15, label="±2σ")
            a.set_title(f"{method}: {labels[k]}", fontsize=9)
            if row == len(tr.METHODS) - 1:
                a.set_xlabel("time (s)")
            a.grid(True, lw=0.3)
        ax[row, 0].legend(fontsize=7, loc="upper right")
    fig.suptitle("Seed 001 radar tracker on a ballistic target: estimation error with ±2σ, each filter form")
    p = out_dir / "tracking_errors.png"
    save_figure(fig, p, dpi=100)
    plt.close(fig)
    paths.append(p)
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    for method in tr.METHODS:
        f = result["forms"][method]
        ax[0].plot(t, f["nees"].mean(axis=0), lw=1, label=method)
        ax[1].plot(t, f["nis"].mean(axis=0), lw=1, label=method)
    for a, band, name in ((ax[0], result["nees_band"], "NEES (6 states)"), (ax[1], result["nis_band"],
                                                                             "NIS (4 measurements)")):
        a.axhspan(*band, color="0.85", label="95% χ² band")
        a.set_title(f"average {name} over {result['runs']} runs")
        a.set_xlabel("time (s)")
        a.set_yscale("log")
        a.grid(True, which="both", lw=0.3)
        a.legend(fontsize=8)
    p = out_dir / "tracking_consistency.png"
    save_figure(fig, p, dpi=100)
    plt.close(fig)
    paths.append(p)
    return paths


def summary(result: dict[str, Any]) -> list[str]:
    lines = [f"radar at {SITE[:2]} deg, face az {FACE[0]} deg tilt {FACE[1]} deg; ballistic target "
             f"{result['t'][-1]:.0f} s; {result['runs']} Monte Carlo runs per form",
             f"{'form':<13} {'final range err m':>18} {'2σ m':>8} {'mean NEES':>10} {'mean NIS':>9}"]
    lo, hi = result["nees_band"]
    for method in tr.METHODS:
        f = result["forms"][method]
        rng_err = R0 * math.exp(result["truth"][-1, 0]) * f["err"][:, -1, 0]
        lines.append(f"{method:<13} {np.sqrt(np.mean(rng_err**2)):18.2f} "
                     f"{2 * R0 * math.exp(result['truth'][-1, 0]) * f['sigma'][0, -1, 0]:8.2f} "
                     f"{f['nees'].mean():10.2f} {np.nanmean(f['nis']):9.2f}")
    lines.append(f"(NEES band per step for {result['runs']} runs: {lo:.2f}–{hi:.2f}; NIS band "
                 f"{result['nis_band'][0]:.2f}–{result['nis_band'][1]:.2f})")
    return lines
