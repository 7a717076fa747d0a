"""quatdyn.dynamics against independent oracles: scipy's solve_ivp (DOP853) on Euler's equations written here in
numpy, published closed forms (Meriam & Kraige Table D/4; Kepler's third law; free fall), and numpy Monte Carlo
integration of seed 001's inertia integral."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
from scipy.spatial.transform import Rotation as SR
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

import quatdyn.dynamics as dyn
from quatdyn import _quatdyn as _k
from quatdyn import Quaternion


def euler_rhs(t, y, j):
    q, w = y[:4], y[4:]
    qw, qx, qy, qz = q
    p, r1, r2 = w
    qd = 0.5 * np.array([-qx * p - qy * r1 - qz * r2, qw * p + qy * r2 - qz * r1, qw * r1 - qx * r2 + qz * p,
                         qw * r2 + qx * r1 - qy * p])
    wd = np.linalg.solve(j, -np.cross(w, j @ w))
    return np.concatenate([qd, wd])


J_FULL = np.array([[4.0, 0.3, -0.2], [0.3, 3.0, 0.1], [-0.2, 0.1, 2.5]])


def test_simulate_attitude_matches_scipy_dop853_for_a_full_inertia_tensor():
    q0 = np.array([0.8, 0.2, -0.4, 0.4])
    q0 /= np.linalg.norm(q0)
    w0 = np.array([0.4, -1.2, 0.9])
    t_eval = np.linspace(0, 30, 61)
    ref = solve_ivp(euler_rhs, (0, 30), np.concatenate([q0, w0]), method="DOP853", rtol=1e-13, atol=1e-14,
                    t_eval=t_eval, args=(J_FULL,))
    for method, kw in (("dop853", {}), ("rk45", {"rtol": 1e-11, "atol": 1e-13}), ("rk4", {"dt": 1e-3}),
                       ("rkmk4", {"dt": 1e-3})):
        res = dyn.simulate_attitude(J_FULL, q0, w0, (0, 30), method=method, t_eval=t_eval,
                                    **({"rtol": 1e-12, "atol": 1e-14} | kw))
        assert res.q_nb.shape == (61, 4) and res.omega_b.shape == (61, 3)
        err_w = np.max(np.abs(res.omega_b - ref.y[4:].T))
        err_q = np.max(np.abs(res.q_nb - ref.y[:4].T))
        assert err_w < 1e-8 and err_q < 1e-8, (method, err_w, err_q)
        # energy and inertial momentum are invariants of the torque-free motion
        assert np.ptp(res.energy) / res.energy[0] < 1e-9
        assert np.max(np.ptp(res.momentum_ref, axis=0)) / np.linalg.norm(res.momentum_ref[0]) < 1e-9
    assert np.max(np.abs(res.q_norm_error)) < 1e-13  # rkmk4: unit by construction


def test_jacobi_and_axisymmetric_closed_forms_match_scipy():
    t = np.linspace(0, 50, 101)
    w0 = np.array([0.3, -0.2, 1.5])
    j = np.diag([2.0, 3.0, 4.0])
    q0 = np.array([0.5, 0.5, -0.5, 0.5])
    ref = solve_ivp(euler_rhs, (0, 50), np.concatenate([q0, w0]), method="DOP853", rtol=1e-13,
                    atol=1e-15, t_eval=t, args=(j,))
    jac = dyn.torque_free_jacobi([2.0, 3.0, 4.0], w0, t, q0_nb=q0)
    assert np.max(np.abs(jac["omega_b"] - ref.y[4:].T)) < 1e-10
    sign = np.sign(np.sum(jac["q"] * ref.y[:4].T, axis=1, keepdims=True))
    assert np.max(np.abs(jac["q"] - sign * ref.y[:4].T)) < 1e-10
    assert 0 < jac["parameter"] < 1 and jac["period"] > 0
    ja = np.diag([3.0, 3.0, 1.2])
    w0 = np.array([0.4, -0.1, 12.0])
    ref = solve_ivp(euler_rhs, (0, 5), np.concatenate([[1, 0, 0, 0], w0]), method="DOP853", rtol=1e-13, atol=1e-15,
                    t_eval=t / 10, args=(ja,))
    ax = dyn.torque_free_axisymmetric(3.0, 1.2, w0, [1, 0, 0, 0], t / 10)
    assert np.max(np.abs(ax["q"] - ref.y[:4].T)) < 1e-10
    assert ax["body_precession_rate"] == pytest.approx((1.2 - 3.0) * 12.0 / 3.0, rel=1e-15)


def test_mass_properties_match_monte_carlo_and_published_forms():
    rng = np.random.default_rng(5)
    n = 400_000
    # solid cylinder r = 0.3, L = 1.2, m = 20 by rejection sampling of the inertia integral
    pts = rng.uniform([-0.3, -0.3, -0.6], [0.3, 0.3, 0.6], size=(3 * n, 3))
    pts = pts[pts[:, 0] ** 2 + pts[:, 1] ** 2 <= 0.09][:n]
    m_i = np.full(len(pts), 20.0 / len(pts))
    mc = dyn.MassProperties.from_mass_elements(m_i, pts)
    cyl = dyn.MassProperties.solid_cylinder(20.0, 0.3, 1.2)
    assert np.allclose(cyl.inertia_cg_b, mc.inertia_cg_b, atol=0.01 * cyl.inertia_cg_b.max())
    assert np.allclose(np.diag(cyl.inertia_cg_b), [20 * (3 * 0.09 + 1.44) / 12] * 2 + [20 * 0.09 / 2])
    # hollow cone body: shell minus window under-skin plus heavier window; frames are checked
    shell = dyn.MassProperties.conical_shell_patch(10.0, 10, 0.0, 1.8, 0, 360, deg=True)
    window = dyn.MassProperties.conical_shell_patch(25.0, 10, 1.0, 1.4, -20, 20, deg=True)
    under = dyn.MassProperties.conical_shell_patch(10.0, 10, 1.0, 1.4, -20, 20, deg=True)
    body = shell - under + window
    assert body.mass == pytest.approx(shell.mass + 15.0 / 10.0 * under.mass, rel=1e-14)
    assert body.cg_b[0] > 0 and abs(body.cg_b[1]) < 1e-15
    pa = body.principal_axes()
    assert np.allclose(pa.axes_b @ np.diag(pa.moments) @ pa.axes_b.T, body.inertia_cg_b, atol=1e-14)
    assert np.isclose(np.linalg.det(pa.axes_b), 1.0)
    cone = dyn.MassProperties.solid_cone(5.0, 0.2, 1.0)
    along_x = cone.placed(Quaternion(math.cos(math.pi / 4), 0, math.sin(math.pi / 4), 0), (0.1, 0, 0))
    assert np.allclose(along_x.cg_b, [0.85, 0, 0], atol=1e-15)
    # about the apex, transverse (3/5) m (r²/4 + h²) (Meriam & Kraige Table D/4)
    assert along_x.inertia_about([0.1, 0, 0])[1, 1] == pytest.approx(0.6 * 5.0 * (0.01 + 1.0), rel=1e-14)
    with pytest.raises(ValueError, match="different frames"):
        _ = cone + dyn.MassProperties.point_mass(1.0, frame="other")


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: dyn.MassProperties(-1.0), "mass must be positive"),
        (lambda: dyn.MassProperties(1.0, inertia_cg_b=[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]), "not symmetric"),
        (lambda: dyn.MassProperties(1.0, inertia_cg_b=np.diag([1, 1, 3])), "triangle inequality"),
        (lambda: dyn.MassProperties(1.0, inertia_cg_b=np.diag([1, -1, 1])), "positive semi-definite"),
        (lambda: dyn.MassProperties.solid_sphere(1, 0.1) - dyn.MassProperties.solid_sphere(2, 0.2), "positive"),
        (lambda: dyn.MassProperties.conical_shell_patch(1, 95, 0, 1, 0, 1, deg=True), "half-angle"),
        (lambda: dyn.simulate_attitude(np.diag([1, 2, 3]), [1, 0, 0, 0], [0, 0, 1], (0, 1), method="rk4"), "dt"),
        (lambda: dyn.simulate_attitude(np.diag([1, 2, 3]), [1, 0, 0, 0], [0, 0, 1], (0, 1), method="euler"),
         "unknown method"),
        (lambda: dyn.simulate_attitude(np.diag([1, 2, 3]), [0, 0, 0, 0], [0, 0, 1], (0, 1)), "zero norm"),
        (lambda: dyn.simulate_attitude(np.diag([1, 2, 3]), [1, 0, 0, 0], [0, np.nan, 1], (0, 1)), "NaN"),
        (lambda: dyn.simulate_attitude(np.diag([1, 2, 3]), [1, 0, 0, 0], [0, 0], (0, 1)), "shape"),
        (lambda: dyn.simulate_attitude(np.diag([0, 1, 1]), [1, 0, 0, 0], [0, 0, 1], (0, 1)), "singular"),
        (lambda: dyn.simulate_attitude(np.diag([1, 2, 3]), [1, 0, 0, 0], [0, 0, 1], (1, 0)), "t_span"),
        (lambda: dyn.simulate_attitude(np.diag([1, 2, 3]), [1, 0, 0, 0], [0, 0, 1], (0, 1), max_steps=2),
         "max_steps"),
        (lambda: dyn.torque_free_jacobi([1, 1, 2], [0.1, 0.2, 0.3], [0.0]), "distinct"),
    ],
)
def test_bad_input_is_a_clear_value_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_python_callbacks_torque_events_and_their_exceptions():
    # constant body torque about z from rest: ω_z = τ t / I_z (exact), via the array path and the callable path
    j = np.diag([2.0, 3.0, 4.0])
    a = dyn.simulate_attitude(j, [1, 0, 0, 0], [0, 0, 0], (0, 10), torque=[0, 0, 0.8], rtol=1e-12, atol=1e-14)
    b = dyn.simulate_attitude(j, [1, 0, 0, 0], [0, 0, 0], (0, 10), torque=lambda t, q, w: np.array([0, 0, 0.8]),
                              rtol=1e-12, atol=1e-14)
    assert a.omega_b[-1, 2] == pytest.approx(2.0, abs=1e-12) and b.omega_b[-1, 2] == pytest.approx(2.0, abs=1e-12)

    def boom(t, q, w):
        raise RuntimeError("torque model failed")

    with pytest.raises(RuntimeError, match="torque model failed"):
        dyn.simulate_attitude(j, [1, 0, 0, 0], [0, 0, 0], (0, 1), torque=boom)

    def half_turn(t, y):  # yaw reaches 90°: ½ τ t²/I_z = π/2 ⇒ t = √(π I_z/τ)
        return y[3] - math.sin(math.pi / 4)

    half_turn.terminal = True  # type: ignore[attr-defined]
    half_turn.direction = 1  # type: ignore[attr-defined]
    r = dyn.simulate_attitude(j, [1, 0, 0, 0], [0, 0, 0], (0, 10), torque=[0, 0, 0.8], events=[half_turn],
                              rtol=1e-12, atol=1e-14)
    assert r.terminated_by == 0 and r.t[-1] == pytest.approx(math.sqrt(math.pi * 4.0 / 0.8), abs=1e-9)

    def bad_event(t, y):
        raise KeyError("event")

    with pytest.raises(KeyError):
        dyn.simulate_attitude(j, [1, 0, 0, 0], [0, 0, 1], (0, 1), events=[bad_event])


def test_six_dof_orbit_free_fall_and_loads():
    mu = 3.986004418e14
    a = 7.0e6
    period = 2 * math.pi * math.sqrt(a**3 / mu)  # Kepler's third law
    r = dyn.simulate(100.0, np.diag([10.0, 12.0, 8.0]), [a, 0, 0], [0, math.sqrt(mu / a), 0], [1, 0, 0, 0],
                     [0, 0, 0.01], (0, period), mu=mu, rtol=1e-12, atol=1e-9)
    assert np.linalg.norm(r.r_i[-1] - [a, 0, 0]) < 1e-3
    # free fall with a terminal impact event: t = √(2h/g)
    g = 9.80665
    f = dyn.simulate(2.0, np.eye(3), [0, 0, 1000.0], [30, 0, 0], [1, 0, 0, 0], [0, 0, 0.3], (0, 100),
                     gravity=[0, 0, -g], events=[_ground()], rtol=1e-11)
    assert f.terminated_by == 0 and f.t[-1] == pytest.approx(math.sqrt(2000 / g), abs=1e-9)
    # radial infall from rest under point-mass gravity to |r| = R (terminal event):
    # t = √(r0³/2μ)·(√(x(1−x)) + arccos √x), x = R/r0 (radial Kepler orbit, e.g. Battin 1999 §4.7)
    r0, rr = 7.0e6, 6.5e6
    x = rr / r0
    t_fall = math.sqrt(r0**3 / (2 * mu)) * (math.sqrt(x * (1 - x)) + math.acos(math.sqrt(x)))
    fall = dyn.simulate(1.0, np.eye(3), [0, r0, 0], [0, 0, 0], [1, 0, 0, 0], [0, 0, 0], (0, 1e5), mu=mu,
                        events=[dyn.stop_below_radius(rr)], rtol=1e-12, atol=1e-6)
    assert fall.terminated_by == 0 and fall.t[-1] == pytest.approx(t_fall, rel=1e-10)
    # a body-axis thrust on a body at rest accelerates along the rotated body x
    q = np.array([math.cos(0.4), 0, 0, math.sin(0.4)])  # 0.8 rad about z
    th = dyn.simulate(4.0, np.eye(3), [0, 0, 0], [0, 0, 0], q, [0, 0, 0], (0, 2), force_b=[8.0, 0, 0])
    assert np.allclose(th.v_i[-1], [4 * math.cos(0.8), 4 * math.sin(0.8), 0], atol=1e-9)
    # the same through a Python loads callable
    cb = dyn.simulate(4.0, np.eye(3), [0, 0, 0], [0, 0, 0], [1, 0, 0, 0], [0, 0, 0], (0, 2),
                      loads=lambda t, y: (np.array([0.0, 8.0, 0.0]), np.zeros(3)))
    assert np.allclose(cb.v_i[-1], [0, 4, 0], atol=1e-9)


def _ground():
    def g(t, y):
        return y[2]

    g.terminal = True  # type: ignore[attr-defined]
    g.direction = -1  # type: ignore[attr-defined]
    return g


def test_kinematics_accuracy_ranks_the_representations_and_plots(tmp_path):
    # docs/dynamics.md's table (600 s of RK4 at 0.02 s against the closed form): 1.9e-9 / 1.9e-9 / 3.1e-8 /
    # 2.2e-2 rad, constraint errors 4.3e-12 / 2.0e-11 / 7.8e-10, "17× more accurate than the DCM and 10⁷× more
    # than Euler angles" — fixed-step and deterministic, so asserted to the printed digits
    res = dyn.kinematics_accuracy(t_end=600.0, dt=0.02)
    q = np.max(res["quaternion"]["attitude_error"])
    qs = np.max(res["quaternion_stabilized"]["attitude_error"])
    d = np.max(res["dcm"]["attitude_error"])
    e = np.nanmax(res["euler"]["attitude_error"])
    print(f"max attitude errors: quaternion {q:.3e}, stabilized {qs:.3e}, DCM {d:.3e} ({d / q:.1f}×), "
          f"Euler {e:.3e} ({e / q:.2e}×)")
    two = lambda x: float(f"{x:.2g}")
    assert (two(q), two(qs), two(d), two(e)) == (1.9e-9, 1.9e-9, 3.1e-8, 2.2e-2)
    constraint = [abs(res[k]["constraint_error"][-1]) for k in ("quaternion", "quaternion_stabilized", "dcm")]
    assert [two(c) for c in constraint] == [4.3e-12, 2.0e-11, 7.8e-10]
    assert 16.5 <= d / q < 17.5 and 0.5e7 <= e / q < 5e7
    assert np.max(np.abs(np.degrees(res["pitch"]))) > 89.7
    from quatdyn.plotting import plot_kinematics_accuracy

    png = plot_kinematics_accuracy(res, tmp_path / "acc.png")
    import matplotlib.image as mpimg

    img = mpimg.imread(png)
    assert img.shape[0] > 500 and img.shape[1] > 500 and float(np.std(img[..., :3])) > 0.05


def test_cli_accuracy_writes_the_plot(tmp_path):
    out = subprocess.run([sys.executable, "-m", "quatdyn", "accuracy", "--t-end", "20", "--out", str(tmp_path)],
                         capture_output=True, text=True, check=True)
    assert "direction cosines" in out.stdout
    assert (tmp_path / "kinematics_accuracy.png").stat().st_size > 10_000
    bad = subprocess.run([sys.executable, "-m", "quatdyn", "accuracy", "--dt", "-1", "--out", str(tmp_path)],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "error" in bad.stderr


_coord = st.floats(-2.0, 2.0, allow_nan=False)
_part = st.tuples(st.floats(0.1, 10.0), st.floats(0.05, 1.0), st.tuples(_coord, _coord, _coord))


@settings(max_examples=60, deadline=None)
@given(st.lists(_part, min_size=3, max_size=3),
       st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(
           lambda q: sum(x * x for x in q) > 0.01))
def test_composition_laws_and_placement_round_trip(parts, q):
    a, b, c = (dyn.MassProperties.solid_sphere(m, r).translated(p) for m, r, p in parts)
    left, right = (a + b) + c, a + (b + c)
    assert left.mass == pytest.approx(right.mass, rel=1e-14)
    assert np.allclose(left.cg_b, right.cg_b, atol=1e-12)
    assert np.allclose(left.inertia_cg_b, right.inertia_cg_b, atol=1e-11 * np.abs(left.inertia_cg_b).max())
    assert np.allclose((a + b).inertia_cg_b, (b + a).inertia_cg_b, rtol=1e-13, atol=1e-13)
    # removing a part again gives the rest back
    rest = left - c
    assert np.allclose(rest.inertia_cg_b, (a + b).inertia_cg_b, atol=1e-9 * np.abs(left.inertia_cg_b).max())
    qa = np.array(q) / np.linalg.norm(q)
    there = left.placed(qa, (0.3, -0.2, 0.1), frame="a")
    back = there.placed(qa * [1, -1, -1, -1], [0, 0, 0], frame="body").translated(
        -np.asarray(_k.q_rotate(np.ascontiguousarray(qa * [1, -1, -1, -1]), np.array([0.3, -0.2, 0.1]), False)))
    assert np.allclose(back.cg_b, left.cg_b, atol=1e-12)
    assert np.allclose(back.inertia_cg_b, left.inertia_cg_b, atol=1e-12 * np.abs(left.inertia_cg_b).max())
    pa = there.principal_axes()
    assert np.allclose(pa.moments, left.principal_axes().moments, rtol=1e-10, atol=1e-12)


def test_reference_frame_torque_where_body_and_reference_differ():
    # A tumbling asymmetric body (full inertia tensor, tilted start) under a torque fixed in the reference frame.
    # Oracles: the law dh_n/dt = τ_n, so h_n(t) = h_n(0) + τ_n t exactly whatever the body does; and scipy's
    # solve_ivp (DOP853) on q̇ = ½ q ⊗ ω_b, I ω̇ = τ_b − ω × Iω with τ_b = R_nbᵀ τ_n from scipy's Rotation.
    j = np.array([[2.0, 0.1, -0.2], [0.1, 3.0, 0.05], [-0.2, 0.05, 4.0]])
    q0 = np.array([0.8, 0.3, -0.4, 0.33])
    q0 /= np.linalg.norm(q0)
    w0 = np.array([0.4, -1.1, 0.7])
    tau_n = np.array([0.3, -0.2, 0.5])
    t = np.linspace(0.0, 20.0, 81)
    res = dyn.simulate_attitude(j, q0, w0, (0.0, 20.0), torque=tau_n, torque_frame="reference", rtol=1e-12,
                                atol=1e-14, t_eval=t)
    rot = SR.from_quat(res.q_nb[:, [1, 2, 3, 0]])  # body → reference, scalar last for scipy
    h_n = rot.apply(res.omega_b @ j.T)
    h0 = SR.from_quat(q0[[1, 2, 3, 0]]).apply(j @ w0)
    law = np.max(np.linalg.norm(h_n - (h0 + np.outer(t, tau_n)), axis=1))

    def f(_t, y):
        q, w = y[:4], y[4:]
        tau_b = SR.from_quat(q[[1, 2, 3, 0]]).inv().apply(tau_n)
        qw = np.array([-q[1:] @ w, *(q[0] * w + np.cross(q[1:], w))]) / 2
        return np.concatenate([qw, np.linalg.solve(j, tau_b - np.cross(w, j @ w))])

    sol = solve_ivp(f, (0.0, 20.0), np.concatenate([q0, w0]), method="DOP853", rtol=1e-12, atol=1e-14, t_eval=t)
    dq = np.min([np.linalg.norm(res.q_nb - sol.y[:4].T, axis=1), np.linalg.norm(res.q_nb + sol.y[:4].T, axis=1)], axis=0)
    dw = np.linalg.norm(res.omega_b - sol.y[4:].T, axis=1)
    # the same components in body axes give another motion: the frames do differ here
    body = dyn.simulate_attitude(j, q0, w0, (0.0, 20.0), torque=tau_n, rtol=1e-12, atol=1e-14, t_eval=t)
    apart = np.max(np.linalg.norm(body.omega_b - res.omega_b, axis=1))
    print(f"reference torque: h_n law {law:.1e} kg m²/s, vs scipy q {dq.max():.1e}, ω {dw.max():.1e} rad/s; "
          f"body-frame torque ends {apart:.2f} rad/s away")
    # measured 5.9e-11, 2.8e-12 and 3.0e-12
    assert law < 1e-9 and dq.max() < 5e-11 and dw.max() < 5e-11
    assert apart > 0.5


def test_dop853_norm_error_at_dense_output_is_the_interpolant_not_the_stabilizing_term() -> None:
    # issue 16 asked why DOP853 at rtol 1e-12 showed a larger ‖q‖ − 1 with the stabilizing term (1.1e-11) than
    # without (5.4e-12). Measured: at the integrator's own steps the term lowers the error 25× (8.3e-13 → 3.3e-14
    # after 1000 s); at t_eval points the error is that of the 7th-order dense interpolant between steps
    # (1.6e-12 with or without the term), which the term cannot act on — which run shows more depends on where
    # the samples fall, so either can be the larger by a factor ~2
    j, w0 = [5.0, 2.5, 3.2], [0.7, -0.3, -0.9]
    at_steps = {k: dyn.simulate_attitude(j, [1, 0, 0, 0], w0, (0, 1000.0), rtol=1e-12, atol=1e-14,
                                         stabilization=k) for k in (0.0, 1.0)}
    te = np.linspace(0.0, 1000.0, 20001)
    dense = {k: dyn.simulate_attitude(j, [1, 0, 0, 0], w0, (0, 1000.0), rtol=1e-12, atol=1e-14, stabilization=k,
                                      t_eval=te) for k in (0.0, 1.0)}
    step_err = {k: abs(r.q_norm_error[-1]) for k, r in at_steps.items()}
    dense_max = {k: float(np.max(np.abs(r.q_norm_error))) for k, r in dense.items()}
    assert step_err[1.0] < step_err[0.0] / 10
    assert 0.5 < dense_max[1.0] / dense_max[0.0] < 2.0
    assert dense_max[1.0] > 10 * step_err[1.0]
