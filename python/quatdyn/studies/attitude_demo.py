"""The attitude-estimation example: a tumbling spacecraft in a 500 km circular orbit, a gyro (angle and rate random
walk), a star tracker, a sun sensor and a magnetometer in the tilted-dipole field; the MEKF started from a QUEST
solution of the first sun and field directions, and Monte Carlo NEES and NIS against their χ² bands. Used by
``quatdyn attitude``."""

from __future__ import annotations

import math
import pathlib
from typing import Any

import numpy as np

from quatdyn.estimation import attitude as att
from quatdyn import dynamics as dyn
from quatdyn.estimation.tracking import chi2_bounds
from quatdyn._core.files import save_figure
from quatdyn.transform.rotation import Rotation
from quatdyn.errors import InputError
from quatdyn.frames.sensors import dipole_field

ARCSEC = math.pi / 180 / 3600
DT = 0.1  # gyro interval (s)
GYRO = (3e-6, 3e-9)  # σ_v (rad/√s), σ_u (rad/s^1.5)
STAR = (10 * ARCSEC, 80 * ARCSEC)  # cross-boresight, about the boresight
SUN_SIGMA = math.radians(0.05)
MAG_SIGMA = math.radians(0.5)
SUN_ECI = np.array([0.9, 0.4, 0.17]) / np.linalg.norm([0.9, 0.4, 0.17])
OMEGA_EARTH = 7.292115e-5  # rad/s (WGS-84)
# the shortest run with a sun/field pair to start from (0.5 s) and each sensor once after it (1.0 s, 1.5 s), and
# the longest kept in memory (one day at 10 Hz: about 0.4 GB a run)
MIN_DURATION = 2.0
MAX_DURATION = 86400.0


def truth(duration: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Attitude q_nb (n = ECI) of a torque-free tumbling body from quatdyn.dynamics, the mean body rate over each
    gyro interval (Log(q_k* ⊗ q_{k+1})/dt, which a rate-integrating gyro measures), and the field direction in
    ECI along a 500 km, 51.6° circular orbit (ECEF = R_z(−ω_E t)·ECI)."""
    t = np.arange(0.0, duration + 0.5 * DT, DT)
    res = dyn.simulate_attitude([90.0, 120.0, 70.0], [1.0, 0.0, 0.0, 0.0], [0.02, 0.06, -0.03], (0.0, t[-1]),
                                t_eval=t, rtol=1e-12, atol=1e-14)
    q = res.q_nb / np.linalg.norm(res.q_nb, axis=1, keepdims=True)
    r = Rotation.from_quat(q, scalar_first=True)
    omega = (r[:-1].inv() * r[1:]).as_rotvec() / DT
    a, inc = 6878.137e3, math.radians(51.6)
    u = math.sqrt(3.986004418e14 / a**3) * t
    r_eci = a * np.column_stack([np.cos(u), np.sin(u) * math.cos(inc), np.sin(u) * math.sin(inc)])
    c, s = np.cos(OMEGA_EARTH * t), np.sin(OMEGA_EARTH * t)
    r_ecef = np.column_stack([c * r_eci[:, 0] + s * r_eci[:, 1], -s * r_eci[:, 0] + c * r_eci[:, 1], r_eci[:, 2]])
    b = dipole_field(r_ecef)
    b_eci = np.column_stack([c * b[:, 0] - s * b[:, 1], s * b[:, 0] + c * b[:, 1], b[:, 2]])
    return q[:-1], omega, b_eci[:-1] / np.linalg.norm(b_eci[:-1], axis=1, keepdims=True)


def one_run(q_true: np.ndarray, omega: np.ndarray, field: np.ndarray, rng: np.random.Generator,
            bias0: np.ndarray) -> tuple[att.MEKFRun, np.ndarray]:
    n = len(q_true)
    gyro, bias = att.simulate_gyro(omega, DT, sigma_v=GYRO[0], sigma_u=GYRO[1], bias0_b=bias0, seed=rng)
    st, cov = att.simulate_star_tracker(q_true, sigma_cross=STAR[0], sigma_boresight=STAR[1], seed=rng)
    st[np.arange(n) % 10 != 0] = np.nan
    refs = np.stack([np.broadcast_to(SUN_ECI, (n, 3)), field], axis=1)
    body = np.concatenate([att.simulate_vectors(q_true, refs[:, :1], [SUN_SIGMA], seed=rng),
                           att.simulate_vectors(q_true, refs[:, 1:], [MAG_SIGMA], seed=rng)], axis=1)
    body[np.arange(n) % 10 != 5] = np.nan
    # start from the first simultaneous sun and field directions: no initial guess
    f = att.MEKF.from_vectors(body[5], refs[5], sigma=[SUN_SIGMA, MAG_SIGMA], sigma_v=GYRO[0], sigma_u=GYRO[1],
                              sigma_bias0=math.radians(0.1))
    run = f.run(gyro[5:], DT, vectors=(body[5:], refs[5:], [SUN_SIGMA, MAG_SIGMA]), star_tracker=(st[5:], cov),
                t0=5 * DT)
    return run, bias[5:]


def simulate(runs: int = 20, duration: float = 1200.0, seed: int = 19) -> dict[str, Any]:
    """``runs`` Monte Carlo runs on the same truth; the first is kept for the time plots. ``duration`` in
    [MIN_DURATION, MAX_DURATION] s."""
    if not MIN_DURATION <= duration <= MAX_DURATION:
        raise InputError(f"`duration` is {duration:g} s; the demo runs from {MIN_DURATION:g} s to "
                         f"{MAX_DURATION:g} s", argument="duration")
    q_true, omega, field = truth(duration)
    rng = np.random.default_rng(seed)
    nees, first, first_bias = [], None, None
    nis: dict[str, list[np.ndarray]] = {"star tracker": [], "sun sensor": [], "magnetometer": []}
    for k in range(runs):
        bias0 = rng.normal(size=3) * math.radians(0.1)
        run, bias = one_run(q_true, omega, field, rng, bias0)
        e = np.hstack([run.attitude_error(q_true[5:]), bias - run.bias_b])
        nees.append(np.einsum("ki,kij,kj->k", e, np.linalg.inv(run.covariance), e))
        nis["star tracker"].append(run.nis_star_tracker)
        nis["sun sensor"].append(run.nis_vectors[:, 0])
        nis["magnetometer"].append(run.nis_vectors[:, 1])
        if k == 0:
            first, first_bias = run, bias
    assert first is not None and first_bias is not None
    return {"run": first, "bias": first_bias, "q_true": q_true[5:], "nees": np.array(nees), "runs": runs,
            "nis": {k: np.concatenate(v) for k, v in nis.items()}}


def plot(result: dict[str, Any], out_dir: str | pathlib.Path) -> list[pathlib.Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    run: att.MEKFRun = result["run"]
    t = run.t / 60.0
    err = run.attitude_error(result["q_true"]) / ARCSEC
    sig = run.sigma_attitude / ARCSEC
    out = pathlib.Path(out_dir)
    paths = []
    fig, ax = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    to_dph = 180 / math.pi * 3600
    for i, name in enumerate("xyz"):
        a = ax[i, 0]
        a.plot(t, err[:, i], lw=0.6, label="error")
        a.fill_between(t, -3 * sig[:, i], 3 * sig[:, i], color="C1", alpha=0.25, label="±3σ")
        a.set_ylim(-6 * np.median(sig[:, i]), 6 * np.median(sig[:, i]))
        a.set_ylabel(f"δθ_{name} (arcsec)")
        b = ax[i, 1]
        b.plot(t, run.bias_b[:, i] * to_dph, lw=0.8, label="estimate")
        b.plot(t, result["bias"][:, i] * to_dph, "k--", lw=0.8, label="truth")
        sb = run.sigma_bias[:, i] * to_dph
        b.fill_between(t, run.bias_b[:, i] * to_dph - 3 * sb, run.bias_b[:, i] * to_dph + 3 * sb, color="C1",
                       alpha=0.25)
        # zoom on the converged estimate: the initial σ (0.1 °/s = 360 °/h) would flatten it
        centre, half = result["bias"][:, i].mean() * to_dph, max(8 * 3 * sb[-1], 0.5)
        b.set_ylim(centre - half, centre + half)
        b.set_ylabel(f"β_{name} (°/h)")
    ax[0, 0].legend(loc="upper right", fontsize=8)
    ax[0, 1].legend(loc="upper right", fontsize=8)
    ax[2, 0].set_xlabel("time (min)")
    ax[2, 1].set_xlabel("time (min)")
    fig.suptitle("MEKF on a tumbling spacecraft: attitude error and gyro bias (one run, ±3σ)")
    paths.append(save_figure(fig, out / "attitude_estimate.png"))
    plt.close(fig)

    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    nees = result["nees"].mean(axis=0)
    lo, hi = chi2_bounds(6, result["runs"])
    ax[0].plot(t, nees, lw=0.6)
    ax[0].axhline(lo, color="k", ls="--", lw=0.8)
    ax[0].axhline(hi, color="k", ls="--", lw=0.8, label="95 % band")
    ax[0].set_xlabel("time (min)")
    ax[0].set_ylabel(f"average NEES over {result['runs']} runs (6 states)")
    ax[0].legend()
    names, means, bands = [], [], []
    for (name, v), dof in zip(result["nis"].items(), (3, 2, 2)):
        v = v[np.isfinite(v)]
        names.append(f"{name}\n({dof} dof)")
        means.append(v.mean() / dof)
        bands.append(np.array(chi2_bounds(dof, len(v))) / dof)
    x = np.arange(len(names))
    ax[1].bar(x, means, color="C0")
    for i, (lo_b, hi_b) in enumerate(bands):
        ax[1].plot([i - 0.4, i + 0.4], [lo_b, lo_b], "k--", lw=0.8)
        ax[1].plot([i - 0.4, i + 0.4], [hi_b, hi_b], "k--", lw=0.8)
    ax[1].set_xticks(x, names)
    ax[1].set_ylim(0.9, 1.1)
    ax[1].set_ylabel("average NIS / dof (95 % band dashed)")
    fig.suptitle("Consistency: NEES and NIS against their χ² bands")
    paths.append(save_figure(fig, out / "attitude_consistency.png"))
    plt.close(fig)
    return paths


def summary(result: dict[str, Any]) -> list[str]:
    run: att.MEKFRun = result["run"]
    err = run.attitude_error(result["q_true"]) / ARCSEC
    half = len(err) // 2
    lo, hi = chi2_bounds(6, result["runs"])
    nees = result["nees"].mean(axis=0)
    lines = [
        f"MEKF, {result['runs']} runs of {run.t[-1] / 60:.0f} min: gyro at {1 / DT:.0f} Hz, star tracker, sun sensor"
        " and magnetometer at 1 Hz",
        "second half of run 1, RMS attitude error (arcsec) x/y/z: "
        + " / ".join(f"{v:.2f}" for v in np.sqrt(np.mean(err[half:] ** 2, axis=0)))
        + ";  mean 1σ: " + " / ".join(f"{v:.2f}" for v in run.sigma_attitude[half:].mean(axis=0) / ARCSEC),
        f"average NEES {nees.mean():.2f} (6 states; 95 % band of the average {lo:.2f}–{hi:.2f}), inside the band "
        f"{np.mean((nees > lo) & (nees < hi)):.1%} of the time",
    ]
    for (name, v), dof in zip(result["nis"].items(), (3, 2, 2)):
        v = v[np.isfinite(v)]
        lo_n, hi_n = chi2_bounds(dof, len(v))
        lines.append(f"{name}: average NIS {v.mean():.3f} ({dof} dof; band {lo_n:.3f}–{hi_n:.3f}, {len(v)} updates)")
    return lines
