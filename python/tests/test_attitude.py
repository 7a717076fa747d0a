"""quatdyn.attitude against independent oracles: scipy's align_vectors (the optimum of Wahba's problem), scipy's
discrete algebraic Riccati solver for Farrenkopf's single-axis steady state, and Monte Carlo consistency against
scipy.stats' χ² bands (the covariances claimed checked by sampling). Tolerances in radians."""

from __future__ import annotations

import doctest
import pickle

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are
from scipy.spatial.transform import Rotation as SR
from scipy.stats import chi2

import quatdyn.attitude as att
from quatdyn import InputError, Rotation

ARCSEC = np.pi / 180 / 3600


def test_docstring_examples_run() -> None:
    assert doctest.testmod(att).failed == 0


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


@pytest.mark.parametrize("method", ["davenport", "quest", "foam", "svd"])
def test_optimal_solvers_agree_with_scipy_align_vectors(method: str) -> None:
    # every optimal solver minimizes the same loss: its answer is scipy's to rounding, on noisy data too
    rng = np.random.default_rng(190)
    for trial in range(200):
        n = 2 + trial % 6
        q = SR.random(rng=rng)
        reference = unit(rng.normal(size=(n, 3)))
        sigma = rng.uniform(1e-4, 1e-2, n)
        body = att.simulate_vectors(q.as_quat(scalar_first=True)[None], reference, sigma, seed=rng)[0]
        s = att.solve(method, body, reference, sigma=sigma)
        want, _ = SR.align_vectors(reference, body, weights=1 / sigma**2)
        err = (want.inv() * SR.from_quat(s.q_nb, scalar_first=True)).magnitude()
        assert err < 1e-10, (method, trial, err)
        # the loss as scipy's rssd gives it: L = ½ Σ wᵢ|rᵢ − R bᵢ|² (R orthogonal, so the same as in body axes)
        r = want.apply(body) - reference
        assert s.loss == pytest.approx(0.5 * np.sum(np.sum(r * r, axis=1) / sigma**2), rel=1e-6)


def test_half_turns_are_exact_for_every_solver() -> None:
    rng = np.random.default_rng(3)
    for axis in np.eye(3).tolist() + [[1.0, -2.0, 0.5]]:
        q = SR.from_rotvec(np.pi * unit(np.array(axis)))
        reference = unit(rng.normal(size=(3, 3)))
        body = q.apply(reference, inverse=True)
        for method in att.METHODS:
            n = 2 if method == "triad" else 3
            s = att.solve(method, body[:n], reference[:n], sigma=1e-3)
            assert (q.inv() * SR.from_quat(s.q_nb, scalar_first=True)).magnitude() < 1e-12, (method, axis)


def farrenkopf_steady_state(sigma_v: float, sigma_u: float, sigma_n: float, dt: float) -> np.ndarray:
    """Post-update steady state of the single-axis gyro + angle-sensor filter (Farrenkopf 1978), solved here
    with scipy's DARE rather than his closed form: Φ = [[1, −dt], [0, 1]], his Q, H = [1, 0], R = σ_n²."""
    phi = np.array([[1.0, -dt], [0.0, 1.0]])
    q = np.array([[sigma_v**2 * dt + sigma_u**2 * dt**3 / 3, -sigma_u**2 * dt**2 / 2],
                  [-sigma_u**2 * dt**2 / 2, sigma_u**2 * dt]])
    h = np.array([[1.0, 0.0]])
    p = solve_discrete_are(phi.T, h.T, q, np.array([[sigma_n**2]]))
    k = p @ h.T / (h @ p @ h.T + sigma_n**2)
    return p - k @ h @ p


def test_steady_state_matches_farrenkopf_about_the_spin_axis() -> None:
    # a body spinning about z: the z error decouples into Farrenkopf's single-axis problem exactly
    sigma_v, sigma_u, sigma_n, dt = 1e-5, 1e-8, 5 * ARCSEC, 0.5
    n = 4000
    omega = np.array([0.0, 0.0, 0.02])
    t = dt * np.arange(n)
    q_true = Rotation.from_rotvec(t[:, None] * omega).as_quat(scalar_first=True)
    gyro, _ = att.simulate_gyro(np.tile(omega, (n, 1)), dt, sigma_v=sigma_v, sigma_u=sigma_u, seed=1)
    st, cov = att.simulate_star_tracker(q_true, sigma_cross=sigma_n, sigma_boresight=sigma_n, seed=2)
    f = att.MEKF(q_true[0], sigma_v=sigma_v, sigma_u=sigma_u, sigma_attitude0=1e-3, sigma_bias0=1e-5)
    run = f.run(gyro, dt, star_tracker=(st, cov))
    want = farrenkopf_steady_state(sigma_v, sigma_u, sigma_n, dt)
    p = run.covariance[-1]
    assert p[2, 2] == pytest.approx(want[0, 0], rel=1e-6)
    assert p[5, 5] == pytest.approx(want[1, 1], rel=1e-6)
    assert p[2, 5] == pytest.approx(want[0, 1], rel=1e-6)


def monte_carlo(runs: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[att.MEKFRun]]:
    """Gyro at 10 Hz, star tracker at 1 Hz (20″ cross, 100″ about the boresight), a sun sensor at 1 Hz
    (0.01°), tumbling body; the initial errors drawn from P0."""
    rng = np.random.default_rng(seed)
    dt, n = 0.1, 3000
    sigma_v, sigma_u = 3e-6, 3e-9
    p0_att, p0_bias = 0.5 * np.pi / 180, 0.05 * np.pi / 180
    omega = np.array([0.01, -0.005, 0.02])
    t = dt * np.arange(n)
    sun = unit(np.array([1.0, 0.3, -0.2]))
    nees, nis_st, nis_sun, out = [], [], [], []
    for _ in range(runs):
        q0 = SR.random(rng=rng)
        q_true = (q0 * Rotation.from_rotvec(t[:, None] * omega).to_scipy()).as_quat(scalar_first=True)
        bias0 = rng.normal(size=3) * p0_bias
        gyro, bias = att.simulate_gyro(np.tile(omega, (n, 1)), dt, sigma_v=sigma_v, sigma_u=sigma_u,
                                       bias0_b=bias0, seed=rng)
        st, cov = att.simulate_star_tracker(q_true, sigma_cross=20 * ARCSEC, sigma_boresight=100 * ARCSEC, seed=rng)
        st[np.arange(n) % 10 != 0] = np.nan
        body = att.simulate_vectors(q_true, sun[None], [1e-2 * np.pi / 180], seed=rng)
        body[np.arange(n) % 10 != 5] = np.nan
        q_start = (q0 * SR.from_rotvec(rng.normal(size=3) * p0_att)).as_quat(scalar_first=True)
        f = att.MEKF(q_start, sigma_v=sigma_v, sigma_u=sigma_u, sigma_attitude0=p0_att, sigma_bias0=p0_bias)
        run = f.run(gyro, dt, vectors=(body, sun[None], [1e-2 * np.pi / 180]), star_tracker=(st, cov))
        e = np.hstack([run.attitude_error(q_true), bias - run.bias_b])
        nees.append(np.einsum("ki,kij,kj->k", e, np.linalg.inv(run.covariance), e))
        nis_st.append(run.nis_star_tracker[~np.isnan(run.nis_star_tracker)])
        nis_sun.append(run.nis_vectors[~np.isnan(run.nis_vectors)])
        out.append(run)
    return np.array(nees), np.concatenate(nis_st), np.concatenate(nis_sun), out


def test_mekf_is_consistent_over_50_monte_carlo_runs_and_the_bias_converges() -> None:
    runs = 50
    nees, nis_st, nis_sun, out = monte_carlo(runs, 1919)
    avg = nees.mean(axis=0)
    lo, hi = chi2.ppf([0.025, 0.975], 6 * runs) / runs
    inside = np.mean((avg > lo) & (avg < hi))
    assert inside > 0.9, f"average NEES inside the 95 % band at {inside:.1%} of the times"
    assert lo < avg.mean() < hi + 0.1
    for nis, dof in ((nis_st, 3), (nis_sun, 2)):
        lo, hi = chi2.ppf([0.005, 0.995], dof * nis.size) / nis.size
        assert lo < nis.mean() < hi, (dof, nis.mean(), lo, hi)
    sb = out[0].sigma_bias
    assert np.all(sb[-1] < sb[0] / 10)


def test_a_half_turn_initial_error_is_handled_by_starting_from_vectors() -> None:
    rng = np.random.default_rng(5)
    q = SR.random(rng=rng)
    reference = unit(rng.normal(size=(2, 3)))
    body = att.simulate_vectors(q.as_quat(scalar_first=True)[None], reference, [1e-3, 1e-3], seed=rng)[0]
    wrong = (q * SR.from_rotvec([np.pi, 0, 0])).as_quat(scalar_first=True)
    f = att.MEKF.from_vectors(body, reference, sigma=[1e-3, 1e-3], sigma_v=1e-5, sigma_u=1e-8, sigma_bias0=1e-4)
    assert (q.inv() * f.rotation.to_scipy()).magnitude() < 1e-2
    assert (q.inv() * SR.from_quat(wrong, scalar_first=True)).magnitude() == pytest.approx(np.pi)
    np.testing.assert_allclose(f.covariance[:3, :3], att.quest(body, reference, sigma=1e-3).covariance)


def test_bad_input_is_a_clear_error_and_the_filter_keeps_its_state() -> None:
    x, y = [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]
    with pytest.raises(InputError, match="parallel"):
        att.quest([x, x], [y, y])
    with pytest.raises(InputError, match="norm"):
        att.quest([x, [0.0, 0.0, 0.0]], [x, y])
    with pytest.raises(InputError, match="norm"):
        att.quest([x, [0.0, 2.0, 0.0]], [x, y])
    with pytest.raises(InputError, match="counts must match"):
        att.quest([x, y], [x])
    with pytest.raises(InputError, match="sigma"):
        att.quest([x, y], [x, y], sigma=[1e-3, -1.0])
    with pytest.raises(InputError, match="TRIAD takes exactly two"):
        att.triad([x, y, [0, 0, 1.0]], [x, y, [0, 0, 1.0]])
    with pytest.raises(InputError, match="unknown method"):
        att.solve("esoq", [x, y], [x, y])
    with pytest.raises(InputError, match="positive definite"):
        att.MEKF([1.0, 0, 0, 0], p0=-np.eye(6), sigma_v=1e-5, sigma_u=1e-8)
    with pytest.raises(InputError, match="sigma_v"):
        att.MEKF([1.0, 0, 0, 0], sigma_v=-1.0, sigma_u=1e-8, sigma_attitude0=0.1, sigma_bias0=0.1)
    f = att.MEKF([1.0, 0, 0, 0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.1, sigma_bias0=1e-3)
    before = f.covariance
    with pytest.raises(InputError, match="dt"):
        f.propagate([0.0, 0.0, 0.0], 0.0)
    with pytest.raises(InputError, match="sigma"):
        f.update_vector(x, x, sigma=0.0)
    with pytest.raises(InputError, match="positive definite"):
        f.update_quaternion([1.0, 0, 0, 0], -np.eye(3))
    body = np.full((5, 1, 3), np.nan)
    body[3, 0] = [0.0, 3.0, 0.0]
    with pytest.raises(InputError, match="sample 3"):
        f.run(np.zeros((5, 3)), 0.1, vectors=(body, np.array([x]), [1e-3]))
    np.testing.assert_array_equal(f.covariance, before)
    np.testing.assert_array_equal(f.q_nb, [1.0, 0, 0, 0])


def test_the_filter_pickles_and_copies() -> None:
    f = att.MEKF([1.0, 0, 0, 0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.1, sigma_bias0=1e-3)
    f.propagate([0.01, 0.02, 0.03], 1.0)
    for g in (pickle.loads(pickle.dumps(f)), f.copy()):
        np.testing.assert_array_equal(g.q_nb, f.q_nb)
        np.testing.assert_array_equal(g.covariance, f.covariance)
    g = f.copy()
    g.propagate([0.0, 0.0, 0.0], 1.0)
    assert not np.array_equal(g.covariance, f.covariance)


def quadrature_bingham(z: np.ndarray, weight: int | None = None, nodes: int = 96) -> float:
    """∫_{S³} qᵢ² exp(Σ zⱼ qⱼ²) dS (or without qᵢ²) by a tensor Gauss–Legendre rule (numpy's nodes) in
    hyperspherical coordinates: a three-dimensional quadrature that shares nothing with quatdyn's Bessel
    reduction (converged: 96 and 128 nodes per axis agree to 3e-14 for these z)."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    a = 0.5 * np.pi * (x + 1)
    c = np.pi * (x + 1)
    wa, wc = 0.5 * np.pi * w, np.pi * w
    A, B, C = np.meshgrid(a, a, c, indexing="ij")
    W = wa[:, None, None] * wa[None, :, None] * wc[None, None, :]
    q = np.stack([np.cos(A), np.sin(A) * np.cos(B), np.sin(A) * np.sin(B) * np.cos(C),
                  np.sin(A) * np.sin(B) * np.sin(C)])
    f = np.exp(np.tensordot(z, q * q, axes=1)) * np.sin(A) ** 2 * np.sin(B)
    if weight is not None:
        f = f * q[weight] ** 2
    return float(np.sum(W * f))


@pytest.mark.parametrize("z", [[0.0, 0.0, 0.0, 0.0], [-10.0, -5.0, -0.5, 0.0], [-20.0, -20.0, -1.0, 0.0]])
def test_bingham_normalizer_and_moments_match_quadrature_over_s3(z: list[float]) -> None:
    b = att.Bingham(np.eye(4), z)
    assert b.normalizer == pytest.approx(quadrature_bingham(np.array(z)), rel=1e-13)
    want = quadrature_bingham(np.array(z), weight=0) / quadrature_bingham(np.array(z))
    assert b.scatter[0, 0] == pytest.approx(want, rel=1e-13)


def test_bingham_normalizer_in_the_concentrated_limit() -> None:
    # Laplace at the two modes ±e₄: F → 2π^{3/2}/√|z₁z₂z₃|, with a relative correction of order Σ 1/|zᵢ|
    for z in ([-1e6, -1e5, -1e4, 0.0], [-1e4, -1e4, -1e4, 0.0], [-3e5, -2e5, -1e5, 0.0]):
        b = att.Bingham(np.eye(4), z)
        laplace = np.log(2 * np.pi**1.5 / np.sqrt(-z[0] * z[1] * z[2]))
        assert abs(b.log_normalizer - laplace) < sum(1 / -v for v in z[:3])
        np.testing.assert_allclose(np.diag(b.scatter)[:3], [-0.5 / v for v in z[:3]], rtol=1e-3)


def test_bingham_sampling_moments_and_maximum_likelihood_fit() -> None:
    rng = np.random.default_rng(190)
    m, _ = np.linalg.qr(rng.normal(size=(4, 4)))
    b = att.Bingham(m, [-20.0, -8.0, -2.0, 0.0])
    x = b.sample(100_000, seed=1)
    assert x.shape == (100_000, 4)
    np.testing.assert_allclose(np.linalg.norm(x, axis=1), 1.0, atol=1e-15)
    y2 = (x @ m) ** 2
    se = y2.std(axis=0) / np.sqrt(len(x))
    assert np.all(np.abs(y2.mean(axis=0) - np.diag(m.T @ b.scatter @ m)) < 5 * se)
    fit = att.Bingham.fit(x)
    np.testing.assert_allclose(np.sort(fit.z)[:3], [-20.0, -8.0, -2.0], rtol=0.03)
    assert abs(fit.mode @ b.mode) > np.cos(1e-2)


def test_bingham_and_the_tangent_normal_agree_in_the_concentrated_limit() -> None:
    rng = np.random.default_rng(7)
    cov = np.diag(np.radians([1.0, 2.0, 0.5]) ** 2)
    r, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    d = att.TangentNormal(SR.random(rng=rng).as_quat(scalar_first=True), r @ cov @ r.T)
    b = att.Bingham.from_tangent_normal(d)
    e = d.errors(b.sample(100_000, seed=3))
    np.testing.assert_allclose(np.cov(e.T), d.cov, atol=0.03 * cov.max())
    back = b.to_tangent_normal()
    np.testing.assert_allclose(back.cov, d.cov, rtol=1e-12, atol=1e-20)
    fit = att.TangentNormal.fit(d.sample(100_000, seed=4))
    # the mean to five standard errors of the largest axis
    assert (fit.rotation.inv() * d.rotation).magnitude() < 5 * np.sqrt(np.linalg.eigvalsh(d.cov).max() / 100_000)
    np.testing.assert_allclose(fit.cov, d.cov, atol=0.03 * cov.max())
    fb = att.Bingham.fit(d.sample(100_000, seed=5))
    np.testing.assert_allclose(np.sort(fb.z)[:3], np.sort(b.z)[:3], rtol=0.03)


def test_tangent_normal_sigma_points_carry_the_mean_and_covariance() -> None:
    cov = np.array([[4e-4, 1e-4, 0.0], [1e-4, 2e-4, -5e-5], [0.0, -5e-5, 1e-4]])
    d = att.TangentNormal(SR.from_euler("ZYX", [30, 20, 10], degrees=True).as_quat(scalar_first=True), cov)
    for alpha, kappa in ((1.0, 0.0), (0.5, 1.0)):
        pts, wm, wc = d.sigma_points(alpha=alpha, kappa=kappa)
        e = d.errors(pts)
        np.testing.assert_allclose(wm @ e, 0.0, atol=1e-15)
        np.testing.assert_allclose((e.T * wc) @ e, cov, rtol=1e-10, atol=1e-18)


def test_distribution_bad_input() -> None:
    with pytest.raises(InputError, match="orthogonal"):
        att.Bingham(np.ones((4, 4)), [0, 0, 0, 0])
    with pytest.raises(InputError, match="finite"):
        att.Bingham(np.eye(4), [0, np.nan, 0, 0])
    with pytest.raises(InputError, match="positive definite"):
        att.TangentNormal([1.0, 0, 0, 0], -np.eye(3))
    with pytest.raises(InputError, match="zero"):
        att.TangentNormal([0.0, 0, 0, 0], np.eye(3))
    with pytest.raises(InputError, match="at least 4"):
        att.Bingham.fit(np.eye(4)[:2])


def test_cli_attitude_writes_plots_and_is_consistent(tmp_path) -> None:  # type: ignore[no-untyped-def]
    import subprocess
    import sys

    import matplotlib.image as mpimg

    cmd = [sys.executable, "-m", "quatdyn", "attitude", "--runs", "4", "--duration", "300", "--out", str(tmp_path)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True)
    assert "average NEES" in out.stdout and "magnetometer" in out.stdout
    for name in ("attitude_estimate.png", "attitude_consistency.png"):
        img = mpimg.imread(tmp_path / name)
        assert img.shape[0] > 300 and float(np.std(img[..., :3])) > 0.05
    again = subprocess.run(cmd, capture_output=True, text=True)
    assert again.returncode != 0 and len(again.stderr.strip().splitlines()) == 1
    bad = subprocess.run(cmd[:3] + ["--duration", "-1"], capture_output=True, text=True)
    assert bad.returncode == 2


def test_calibrating_mekf_is_consistent_and_finds_scale_factors_and_misalignments() -> None:
    # a torque-free tumbling body (quatdyn.dynamics) seen by a gyro with M and a star tracker: 20 runs, the
    # 15-state NEES against its χ² band, and M within 3σ
    from quatdyn import dynamics as dyn

    dt, n = 0.1, 18_000
    t = dt * np.arange(n + 1)
    res = dyn.simulate_attitude([90.0, 120.0, 70.0], [1.0, 0, 0, 0], [0.02, 0.06, -0.03], (0.0, t[-1]), t_eval=t,
                                rtol=1e-12, atol=1e-14)
    r = Rotation.from_quat(res.q_nb / np.linalg.norm(res.q_nb, axis=1, keepdims=True), scalar_first=True)
    omega = (r[:-1].inv() * r[1:]).as_rotvec() / dt
    q_true = r[:-1].as_quat(scalar_first=True)
    m_true = np.array([[8e-4, 3e-4, -2e-4], [-4e-4, -6e-4, 1e-4], [2e-4, -3e-4, 5e-4]])
    rng = np.random.default_rng(15)
    runs, nees, inside = 20, [], 0
    for _ in range(runs):
        b0 = rng.normal(size=3) * 1e-4
        gyro, bias = att.simulate_gyro(omega, dt, sigma_v=1e-6, sigma_u=1e-9, bias0_b=b0, scale_misalignment=m_true,
                                       seed=rng)
        st, cov = att.simulate_star_tracker(q_true, sigma_cross=5 * ARCSEC, sigma_boresight=30 * ARCSEC, seed=rng)
        st[np.arange(n) % 10 != 0] = np.nan
        f = att.MEKF(q_true[0], sigma_v=1e-6, sigma_u=1e-9, sigma_attitude0=1e-4, sigma_bias0=1e-4, calibrate=True,
                     sigma_scale0=1e-3, sigma_misalignment0=1e-3)
        run = f.run(gyro, dt, star_tracker=(st, cov))
        assert run.scale_misalignment is not None and run.covariance.shape == (n, 15, 15)
        e = np.hstack([run.attitude_error(q_true), bias - run.bias_b,
                       (m_true - run.scale_misalignment).reshape(n, 9)])
        nees.append(np.einsum("ki,kij,kj->k", e, np.linalg.inv(run.covariance), e))
        sm = np.sqrt(np.diag(run.covariance[-1])[6:])
        inside += int(np.sum(np.abs(e[-1, 6:]) < 3 * sm))
        assert np.all(sm < 1e-3 / 5)
    avg = np.mean(nees, axis=0)
    lo, hi = chi2.ppf([0.025, 0.975], 15 * runs) / runs
    assert np.mean((avg > lo) & (avg < hi)) > 0.85, np.mean((avg > lo) & (avg < hi))
    assert inside >= 0.95 * 9 * runs
    g = pickle.loads(pickle.dumps(f))
    np.testing.assert_array_equal(g.scale_misalignment, f.scale_misalignment)
    np.testing.assert_array_equal(g.covariance, f.covariance)
    with pytest.raises(InputError, match="calibrate"):
        att.MEKF([1.0, 0, 0, 0], sigma_v=1e-6, sigma_u=1e-9, sigma_attitude0=1e-4, sigma_bias0=1e-4,
                 sigma_scale0=1e-3, sigma_misalignment0=1e-3)
    with pytest.raises(InputError, match="sigma_scale0"):
        att.MEKF([1.0, 0, 0, 0], sigma_v=1e-6, sigma_u=1e-9, sigma_attitude0=1e-4, sigma_bias0=1e-4, calibrate=True)


def test_ud_form_matches_the_joseph_form_and_pickles() -> None:
    # the same run through both covariance forms: algebraically identical, so the difference is rounding
    rng = np.random.default_rng(3)
    n = 3000
    gyro = rng.normal(size=(n, 3)) * 1e-3
    st = Rotation.from_rotvec(np.cumsum(gyro, axis=0) * 0.1).as_quat(scalar_first=True)
    out = {}
    for form in ("joseph", "ud"):
        f = att.MEKF([1.0, 0, 0, 0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=1e-2, sigma_bias0=1e-3, form=form)
        assert f.form == form and pickle.loads(pickle.dumps(f)).form == form
        out[form] = f.run(gyro, 0.1, star_tracker=(st, np.diag([1e-8, 1e-8, 4e-8])))
    a, b = out["joseph"], out["ud"]
    np.testing.assert_allclose(a.attitude_error(b.q_nb), 0.0, atol=1e-12)
    np.testing.assert_allclose(a.covariance, b.covariance, rtol=1e-8, atol=1e-22)
    np.testing.assert_allclose(a.nis_star_tracker, b.nis_star_tracker, rtol=1e-8)
    with pytest.raises(InputError, match="form"):
        att.MEKF([1.0, 0, 0, 0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=1e-2, sigma_bias0=1e-3, form="srif")
