"""quatdyn.tracking against FilterPy 1.4.5 (test-only oracle), Stone Soup's published Kalman-update vector, exact
posteriors of the numerically hard cases (mpmath, tools/gen_est_reference.py), scipy's expm (Van Loan) and
scipy.stats.chi2."""

from __future__ import annotations

import json
import math
import pathlib

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter as FPKalman
from scipy.linalg import expm
from scipy.stats import chi2

import quatdyn.tracking as tr

METHODS = ("conventional", "joseph", "ud", "srif")
REF = json.loads((pathlib.Path(__file__).resolve().parents[2] / "crates/quatdyn-est/tests/data/reference.json")
                 .read_text())


@pytest.mark.parametrize("method", METHODS)
def test_stone_soup_vector(method):
    kf = tr.KalmanFilter([-6.45, 0.7], [[4.1123, 0.0013], [0.0013, 0.0365]], method=method)
    nis = kf.update([-6.23], [[1.0, 0.0]], [[0.04]])
    k = np.array([0.99036678467355, 3.1307949811e-4])
    assert np.allclose(kf.x, np.array([-6.45, 0.7]) + k * 0.22, atol=1e-12)
    assert nis == pytest.approx(0.22**2 / 4.1523, rel=1e-12)
    assert np.allclose(kf.S, [[4.1523]]) and np.allclose(kf.innovation, [0.22])


def _spd(rng, n, s=1.0):
    a = rng.normal(size=(n, n))
    return s * (a @ a.T + n * np.eye(n))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_all_forms_agree_with_filterpy(seed):
    rng = np.random.default_rng(seed)
    n, m = 6, 4
    x0, P0 = rng.normal(size=n), _spd(rng, n)
    F = np.eye(n) + 0.1 * rng.normal(size=(n, n))
    Q, H, R = _spd(rng, n, 0.01), rng.normal(size=(m, n)), _spd(rng, m, 0.1)
    zs = rng.normal(size=(30, m))
    fp = FPKalman(dim_x=n, dim_z=m)
    fp.x, fp.P, fp.F, fp.Q, fp.H, fp.R = x0.copy(), P0.copy(), F, Q, H, R
    ref_x, ref_p = [], []
    for z in zs:
        fp.predict()
        fp.update(z)
        ref_x.append(fp.x.copy())
        ref_p.append(fp.P.copy())
    ref_x, ref_p = np.array(ref_x), np.array(ref_p)
    for method in METHODS:
        out = tr.run(x0, P0, F, Q, H, R, zs, method=method)
        assert np.max(np.abs(out.x - ref_x)) < 1e-10 * (1 + np.abs(ref_x).max()), method
        assert np.max(np.abs(out.P - ref_p)) < 1e-10 * np.abs(ref_p).max(), method
        kf = tr.KalmanFilter(x0, P0, method=method)  # the object API gives the same numbers
        for z in zs:
            kf.predict(F, Q)
            kf.update(z, H, R)
        assert np.allclose(kf.x, out.x[-1], atol=1e-12) and np.allclose(kf.P, out.P[-1], atol=1e-12)


def test_numerically_hard_cases_separate_the_forms():
    c = REF["hard"]["dyer_mcreynolds"]
    want = np.array(c["P"])
    good = {}
    for method in METHODS:
        kf = tr.KalmanFilter(np.zeros(3), np.eye(3), method=method)
        try:  # the conventional and Joseph forms may also refuse: S is singular in double precision
            kf.update(c["z"], c["H"], np.eye(2) * c["R"])
        except ValueError as e:
            assert "singular" in str(e)
            good[method] = False
            continue
        p = kf.P
        good[method] = np.max(np.abs(p - want)) / np.abs(want).max() < 1e-6 and np.linalg.eigvalsh(p).min() > -1e-15
    assert good == {"conventional": False, "joseph": False, "ud": True, "srif": True}
    c = REF["hard"]["two_state"]
    eps = c["eps"]
    good = {}
    for method in METHODS:
        kf = tr.KalmanFilter(np.zeros(2), np.eye(2) * c["P0"], method=method)
        kf.update(c["z"], [[1.0, eps], [1.0, 1.0]], np.eye(2))
        good[method] = bool(np.allclose(kf.P, c["P"], rtol=1e-6) and np.linalg.eigvalsh(kf.P).min() > 0)
    assert good == {"conventional": False, "joseph": True, "ud": True, "srif": True}
    # infinite initial variance in the information form
    srif = tr.KalmanFilter.from_information(np.zeros((2, 2)), np.zeros(2))
    with pytest.raises(ValueError, match="not determined"):
        _ = srif.x
    srif.update(c["z"], [[1.0, eps], [1.0, 1.0]], np.eye(2))
    assert np.allclose(srif.x, c["x"], rtol=1e-6)


def test_models_smoother_and_missed_measurements():
    F, Q = tr.constant_velocity(0.5, 2.0)
    assert np.allclose(Q, 2.0 * np.array([[0.5**3 / 3, 0.5**2 / 2], [0.5**2 / 2, 0.5]]))
    F2, Q2 = tr.van_loan([[0, 1], [0, 0]], [[0], [1]], [[2.0]], 0.5)
    assert np.allclose(F2, F, atol=1e-14) and np.allclose(Q2, Q, atol=1e-14)
    # Singer against scipy's expm of the Van Loan matrix
    a = np.array([[0, 1, 0], [0, 0, 1], [0, 0, -0.2]])
    M = np.zeros((6, 6))
    M[:3, :3], M[:3, 3:], M[3:, 3:] = -a * 2.0, np.diag([0, 0, 2 * 0.2 * 9.0]) * 2.0, a.T * 2.0
    E = expm(M)
    Fs, Qs = tr.singer(2.0, 0.2, 3.0)
    assert np.allclose(Fs, E[3:, 3:].T, atol=1e-13) and np.allclose(Qs, E[3:, 3:].T @ E[:3, 3:], rtol=1e-10)
    F3, _ = tr.constant_velocity(1.0, 1.0, dims=3)
    assert F3.shape == (6, 6) and F3[0, 3] == 1.0
    rng = np.random.default_rng(4)
    zs = (np.arange(50.0) + rng.normal(size=50))[:, None]
    zs[10:15] = np.nan
    out = tr.run([0.0, 1.0], np.eye(2) * 10, *tr.constant_velocity(1.0, 0.05), [[1.0, 0.0]], [[1.0]], zs,
                 smooth=True)
    assert np.all(np.isnan(out.nis[10:15])) and np.all(np.isfinite(out.nis[15:]))
    assert out.P[12, 0, 0] > out.P[9, 0, 0]  # variance grows while measurements are missing
    assert np.all(out.P_smooth[:-1, 0, 0] < out.P[:-1, 0, 0])
    assert np.allclose(out.x_smooth[-1], out.x[-1])


def test_chi2_bounds_match_scipy():
    lo, hi = tr.chi2_bounds(6, 50, 0.95)
    assert lo == pytest.approx(chi2.ppf(0.025, 300) / 50, rel=1e-3)
    assert hi == pytest.approx(chi2.ppf(0.975, 300) / 50, rel=1e-3)
    assert tr.nees([1.0, 2.0], np.diag([1.0, 4.0])) == pytest.approx(2.0)


def test_radar_tracker_is_consistent_and_its_dynamics_exact():
    R0 = 50_000.0
    r, v = np.array([8000.0, 5000.0, 60000.0]), np.array([-150.0, 40.0, -900.0])
    x0 = tr.RadarTracker.state_from_cartesian(r, v, R0)
    from quatdyn import _quatdyn as k

    x10, _ = k.radar_transition(x0, 10.0)
    assert np.allclose(x10, tr.RadarTracker.state_from_cartesian(r + 10 * v, v, R0), atol=1e-13)
    runs, total = 50, 0.0
    sr, srd, su = 15.0, 0.5, 5e-4
    for seed in range(runs):
        rng = np.random.default_rng(100 + seed)
        rt = np.array([6000.0, 4000.0, 55000.0]) + rng.normal(size=3) * [500, 500, 1000]
        vt = np.array([-120.0, 30.0, -800.0]) + rng.normal(size=3) * [10, 10, 20]
        trk = tr.RadarTracker(R0, sigma_range=sr, sigma_range_rate=srd, sigma_u=su, q_accel=1e-6, method="ud")
        rn = np.linalg.norm(rt)
        trk.initialize(rn + sr * rng.normal(), rt[0] / rn + su * rng.normal(), rt[1] / rn + su * rng.normal(),
                       rt @ vt / rn + srd * rng.normal(),
                       P0=np.diag([(sr / rn) ** 2, su**2, su**2, (2 * srd / rn) ** 2, (3e-4) ** 2, (3e-4) ** 2]))
        # the initial error of the rates is drawn from the same P0 as the filter assumes
        x = trk.x.copy()
        truth = tr.RadarTracker.state_from_cartesian(rt, vt, R0)
        x[4:] = truth[4:] + 3e-4 * rng.normal(size=2)
        trk.kf.x = x
        for _ in range(40):
            rt = rt + vt
            rn = np.linalg.norm(rt)
            trk.step(1.0, rn + sr * rng.normal(), rt[0] / rn + su * rng.normal(), rt[1] / rn + su * rng.normal(),
                     rt @ vt / rn + srd * rng.normal())
        total += float(tr.nees(trk.x - tr.RadarTracker.state_from_cartesian(rt, vt, R0), trk.P))
    lo, hi = tr.chi2_bounds(6, runs, 0.95)
    assert lo < total / runs < hi, (total / runs, lo, hi)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: tr.KalmanFilter([0, 0], np.eye(3)), "P0 must be 2×2"),
        (lambda: tr.KalmanFilter([0, 0], [[1, 0], [0, -1]]), "positive definite"),
        (lambda: tr.KalmanFilter([0, 0], np.eye(2), method="kalman"), "unknown method"),
        (lambda: tr.KalmanFilter([0, np.nan], np.eye(2)), "NaN"),
        (lambda: tr.KalmanFilter([0, 0], np.eye(2)).update([1.0], [[1, 0, 0]], [[1]]), "H must have 2 columns"),
        (lambda: tr.KalmanFilter([0, 0], np.eye(2)).update([1.0], [[1, 0]], [[-1]]), "positive definite"),
        (lambda: tr.KalmanFilter([0, 0], np.eye(2), method="srif").predict(np.zeros((2, 2)), np.eye(2)),
         "singular"),
        (lambda: tr.run([0, 0], np.eye(2), np.eye(2), np.eye(2), [[1, 0]], [[1]], np.zeros((3, 2))), "elements"),
        (lambda: tr.chi2_bounds(0, 1), "dim"),
    ],
)
def test_bad_input_is_a_clear_value_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_nees_is_vectorized():
    e = np.array([[1.0, 0.0], [0.0, 2.0]])
    p = np.broadcast_to(np.eye(2), (2, 2, 2))
    assert np.allclose(tr.nees(e, p), [1.0, 4.0])
    assert math.isclose(float(tr.nees(e[0], np.eye(2))), 1.0)


def test_cli_track_writes_plots(tmp_path):
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "quatdyn", "track", "--runs", "3", "--out", str(tmp_path)],
                         capture_output=True, text=True, check=True)
    assert "srif" in out.stdout and "mean NEES" in out.stdout
    import matplotlib.image as mpimg

    for name in ("tracking_errors.png", "tracking_consistency.png"):
        img = mpimg.imread(tmp_path / name)
        assert img.shape[0] > 300 and float(np.std(img[..., :3])) > 0.05


def test_seed_gain_identity_holds_with_the_posterior_covariance():
    # seed 001 prints K = P Hᵀ R⁻¹ beside the prior P̃ (errata E-20): it holds for the posterior P⁺ only
    rng = np.random.default_rng(9)
    P0 = _spd(rng, 4)
    H, R = rng.normal(size=(2, 4)), _spd(rng, 2, 0.5)
    kf = tr.KalmanFilter(np.zeros(4), P0, method="joseph")
    kf.update([0.3, -0.2], H, R)
    k_true = P0 @ H.T @ np.linalg.inv(H @ P0 @ H.T + R)
    assert np.allclose(kf.P @ H.T @ np.linalg.inv(R), k_true, atol=1e-12)
    assert not np.allclose(P0 @ H.T @ np.linalg.inv(R), k_true, atol=1e-3)
