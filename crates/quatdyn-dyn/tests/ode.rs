//! Integrators: tableau order conditions, observed orders of convergence, dense output, events, conservation laws,
//! and the torque-free closed forms against scipy's DOP853 (tools/gen_dyn_reference.py, scipy 1.17).

use std::f64::consts::PI;

use quatdyn_dyn::attitude::{
    AttitudeOde, BodyTorque, DcmOde, EulerAngleOde, NoTorque, ReferenceTorque, RigidBody, TorqueFn,
};
use quatdyn_dyn::elliptic::{ellip_f, ellip_k, jacobi_sn_cn_dn};
use quatdyn_dyn::ode::tableau::*;
use quatdyn_dyn::ode::{single_step, solve, Event, Method, OdeSystem, Options};
use quatdyn_dyn::oracle::{energy_and_momentum, AxisymmetricTorqueFree, JacobiTorqueFree};
use quatdyn_dyn::sixdof::{NoLoads, PointMassGravity, SixDofOde, UniformGravity};
use quatdyn_dyn::DynError;
use quatdyn_rot::vector::Vec3;
use quatdyn_rot::{Quaternion, UnitQuaternion};
use serde_json::Value;

fn reference() -> Value {
    serde_json::from_str(include_str!("data/scipy_dynamics.json")).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn vec3(v: &Value) -> Vec3<f64> {
    quatdyn_rot::Vec3([f(&v[0]), f(&v[1]), f(&v[2])])
}

fn diag(m: [f64; 3]) -> [[f64; 3]; 3] {
    [[m[0], 0.0, 0.0], [0.0, m[1], 0.0], [0.0, 0.0, m[2]]]
}

fn attitude(m: [f64; 3]) -> AttitudeOde<NoTorque> {
    AttitudeOde { body: RigidBody::new(diag(m)).unwrap(), torque: NoTorque, stabilization: 0.0 }
}

fn state(q: &UnitQuaternion<f64>, w: Vec3<f64>) -> [f64; 7] {
    let a = q.to_array();
    [a[0], a[1], a[2], a[3], w[0], w[1], w[2]]
}

fn norm3(a: Vec3<f64>, b: Vec3<f64>) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn tableaus_satisfy_their_order_conditions() {
    // quadrature conditions Σ bᵢ cᵢ^k = 1/(k+1) and Σ bᵢ aᵢⱼ cⱼ^k = 1/((k+1)(k+2)) (Hairer–Nørsett–Wanner §II.2)
    // up to the method's order, and consistent rows Σⱼ aᵢⱼ = cᵢ
    fn check<const S: usize, const T: usize>(a: &[[f64; T]; S], b: &[f64], c: &[f64], order: i32, tol: f64) {
        for (i, row) in a.iter().enumerate().take(b.len()) {
            assert!((row.iter().sum::<f64>() - c[i]).abs() < tol, "row {i}");
        }
        for k in 0..order {
            let q: f64 = b.iter().zip(c).map(|(bi, ci)| bi * ci.powi(k)).sum();
            assert!((q - 1.0 / (k + 1) as f64).abs() < tol, "quadrature k={k}: {q}");
        }
        for k in 0..order - 1 {
            let mut s = 0.0;
            for i in 0..b.len() {
                for j in 0..b.len() {
                    s += b[i] * a[i][j] * c[j].powi(k);
                }
            }
            assert!((s - 1.0 / ((k + 1) * (k + 2)) as f64).abs() < tol, "k={k}: {s}");
        }
    }
    check(&DP5_A, &DP5_B[..6], &DP5_C, 5, 1e-15);
    check(&DOP853_A, &DOP853_B, &DOP853_C, 8, 1e-13);
    // the dense output reproduces the step at θ = 1
    for (k, row) in DP5_P.iter().enumerate() {
        assert!((row.iter().sum::<f64>() - DP5_B[k]).abs() < 1e-15);
    }
}

/// Observed order p = log2(e(h)/e(h/2)) on the torque-free asymmetric body, error against the Jacobi solution.
#[test]
fn observed_orders_of_convergence() {
    let m = [2.0, 3.0, 4.0];
    let w0 = [0.3, 0.2, 1.5];
    let jac = JacobiTorqueFree::new(m, w0).unwrap();
    let t_end = 4.0;
    let err = |method: Method, h: f64| {
        let mut ode = attitude(m);
        let mut y = state(&UnitQuaternion::identity(), quatdyn_rot::Vec3(w0));
        let n = (t_end / h).round() as usize;
        for i in 0..n {
            y = single_step(&mut ode, method, i as f64 * h, &y, h).unwrap();
        }
        norm3(quatdyn_rot::Vec3([y[4], y[5], y[6]]), jac.omega_b(t_end))
    };
    for (method, order, h) in
        [(Method::Rk4, 4.0, 0.04), (Method::Rkmk4, 4.0, 0.04), (Method::Dopri5, 5.0, 0.1), (Method::Dop853, 8.0, 0.4)]
    {
        let (e1, e2) = (err(method, h), err(method, h / 2.0));
        let p = (e1 / e2).log2();
        assert!(
            (p - order).abs() < 0.1 + if order > 5.0 { 0.3 } else { 0.0 },
            "{method:?}: observed order {p:.3} ({e1:e} → {e2:e})"
        );
    }
}

#[test]
fn rk4_observed_order_on_the_attitude_of_a_spinning_cone() {
    // closed-form attitude of an axisymmetric body (space and body cones): order 4 ± 0.1 in the quaternion too
    let (it, ia) = (3.0, 1.2);
    let q0 = UnitQuaternion::from_wxyz(0.9, 0.1, -0.3, 0.2).unwrap();
    let w0 = [0.4, -0.1, 2.0];
    let exact = AxisymmetricTorqueFree::new(it, ia, w0, q0).unwrap();
    let err = |h: f64| {
        let mut ode = attitude([it, it, ia]);
        let mut y = state(&q0, quatdyn_rot::Vec3(w0));
        let n = (5.0 / h).round() as usize;
        for i in 0..n {
            y = single_step(&mut ode, Method::Rk4, i as f64 * h, &y, h).unwrap();
        }
        let q = UnitQuaternion::new_normalize(Quaternion::new(y[0], y[1], y[2], y[3])).unwrap();
        q.angle_to(&exact.q_nb(5.0))
    };
    let p = (err(0.02) / err(0.01)).log2();
    assert!((p - 4.0).abs() < 0.1, "order {p}");
}

#[test]
fn jacobi_solution_matches_scipy_dop853_and_ours_matches_it_to_1e_10() {
    let r = reference();
    for case in r["torque_free"].as_array().unwrap() {
        let m = vec3(&case["moments"]);
        let w0 = vec3(&case["omega0"]);
        let jac = JacobiTorqueFree::new(*m, w0).unwrap();
        let ts: Vec<f64> = case["t"].as_array().unwrap().iter().map(f).collect();
        let mut ode = attitude(*m);
        let opts = Options {
            method: Method::Dop853,
            rtol: 1e-12,
            atol: 1e-14,
            t_eval: Some(ts.clone()),
            ..Options::default()
        };
        let sol = solve(&mut ode, (0.0, 100.0), state(&UnitQuaternion::identity(), w0), &opts, &mut []).unwrap();
        let mut worst_ref = 0.0f64;
        let mut worst_ours = 0.0f64;
        for (k, w_ref) in case["omega"].as_array().unwrap().iter().enumerate() {
            let w_ref = vec3(w_ref);
            let w_cf = jac.omega_b(ts[k]);
            let y = sol.y[k];
            worst_ref = worst_ref.max(norm3(w_cf, w_ref));
            worst_ours = worst_ours.max(norm3(quatdyn_rot::Vec3([y[4], y[5], y[6]]), w_cf));
        }
        assert!(worst_ref < 1e-10, "{m:?}: Jacobi vs scipy {worst_ref:e} rad/s");
        // the attitude: Landau–Lifshitz Euler angles with φ by quadrature, against scipy's integrated quaternion
        let q0 = &case["q0"];
        let q0 = UnitQuaternion::from_wxyz(f(&q0[0]), f(&q0[1]), f(&q0[2]), f(&q0[3])).unwrap();
        let jac = jac.with_attitude(q0);
        let mut worst_q = 0.0f64;
        for (k, q) in case["q"].as_array().unwrap().iter().enumerate() {
            let q_ref = UnitQuaternion::from_wxyz(f(&q[0]), f(&q[1]), f(&q[2]), f(&q[3])).unwrap();
            worst_q = worst_q.max(jac.q_nb(ts[k]).angle_to(&q_ref));
        }
        assert!(worst_q < 1e-10, "{m:?}: attitude vs scipy {worst_q:e} rad");
        println!(
            "{m:?} (m = {:.6}): omega {worst_ref:.1e} rad/s, attitude {worst_q:.1e} rad, ours {worst_ours:.1e} rad/s",
            jac.parameter()
        );
        assert!(worst_ours < 1e-10, "{m:?}: DOP853 vs Jacobi {worst_ours:e} rad/s");
        // at the measured level, 10× over the worst measured: 2.0e-12 rad/s and 1.2e-12 rad away from the
        // separatrix (ours 2.1e-12 rad/s); the intermediate-axis flip (m = 0.99973) amplifies scipy's own error
        // to 8.8e-11 and 4.4e-11, which the goal assertions above already hold to within 1.2×
        if jac.parameter() < 0.99 {
            assert!(worst_ref < 2e-11, "{m:?}: Jacobi vs scipy {worst_ref:.1e} rad/s (measured ≤ 2.0e-12)");
            assert!(worst_q < 1.2e-11, "{m:?}: attitude vs scipy {worst_q:.1e} rad (measured ≤ 1.2e-12)");
            assert!(worst_ours < 2e-11, "{m:?}: DOP853 vs Jacobi {worst_ours:.1e} rad/s (measured ≤ 2.1e-12)");
        }
    }
}

#[test]
fn axisymmetric_closed_form_matches_scipy() {
    let r = reference();
    let c = &r["axisymmetric"];
    let m = vec3(&c["moments"]);
    let q0 = &c["q0"];
    let q0 = UnitQuaternion::from_wxyz(f(&q0[0]), f(&q0[1]), f(&q0[2]), f(&q0[3])).unwrap();
    let exact = AxisymmetricTorqueFree::new(m[0], m[2], vec3(&c["omega0"]), q0).unwrap();
    for (k, t) in c["t"].as_array().unwrap().iter().enumerate() {
        let t = f(t);
        let q = &c["q"][k];
        let q_ref = UnitQuaternion::from_wxyz(f(&q[0]), f(&q[1]), f(&q[2]), f(&q[3])).unwrap();
        assert!(exact.q_nb(t).angle_to(&q_ref) < 1e-10, "t = {t}");
        assert!(norm3(exact.omega_b(t), vec3(&c["omega"][k])) < 1e-10);
    }
    // the body z axis stays on the space cone about h at the nutation angle
    let h = exact.momentum_n();
    let hn = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
    for t in [0.0, 3.3, 17.0] {
        let z = exact.q_nb(t).rotate_vector([0.0, 0.0, 1.0]);
        let ang = ((z[0] * h[0] + z[1] * h[1] + z[2] * h[2]) / hn).acos();
        assert!((ang - exact.nutation_angle()).abs() < 1e-12);
    }
}

#[test]
fn dzhanibekov_flip_period_is_4k_over_the_rate() {
    // near-intermediate-axis spin: ω_y changes sign twice per period 4K(k)/r
    let m = [1.0, 2.0, 3.0];
    let jac = JacobiTorqueFree::new(m, [0.01, 2.0, 0.02]).unwrap();
    let period = jac.period();
    let mut ode = attitude(m);
    let wy_sign_changes = |t_end: f64, ode: &mut AttitudeOde<NoTorque>| {
        let opts = Options { method: Method::Dop853, rtol: 1e-12, atol: 1e-14, ..Options::default() };
        let mut ev = [Event::new(|_, y: &[f64; 7]| Ok(y[5]), 0, false)];
        let sol = solve(ode, (0.0, t_end), [1.0, 0.0, 0.0, 0.0, 0.01, 2.0, 0.02], &opts, &mut ev).unwrap();
        sol.events.iter().map(|e| e.t).collect::<Vec<_>>()
    };
    let flips = wy_sign_changes(3.0 * period, &mut ode);
    assert_eq!(flips.len(), 6, "{flips:?}");
    for w in flips.windows(3) {
        assert!((w[2] - w[0] - period).abs() < 1e-8 * period, "{} vs {period}", w[2] - w[0]);
    }
}

#[test]
fn elliptic_functions_match_scipy() {
    let r = reference();
    for row in r["elliptic"]["ellipj"].as_array().unwrap() {
        let (sn, cn, dn) = jacobi_sn_cn_dn(f(&row["u"]), f(&row["m"]));
        for (a, b) in [(sn, &row["sn"]), (cn, &row["cn"]), (dn, &row["dn"])] {
            assert!((a - f(b)).abs() < 2e-14 * (1.0 + f(&row["u"]).abs()), "{row}: {a} vs {b}");
        }
    }
    for row in r["elliptic"]["ellipk"].as_array().unwrap() {
        assert!((ellip_k(f(&row["m"])) - f(&row["k"])).abs() < 1e-14 * f(&row["k"]));
    }
    for row in r["elliptic"]["ellipkinc"].as_array().unwrap() {
        let v = ellip_f(f(&row["phi"]), f(&row["m"]));
        assert!((v - f(&row["f"])).abs() < 1e-14 * (1.0 + v.abs()), "{row}: {v}");
    }
}

#[test]
fn conservation_of_energy_and_inertial_momentum() {
    let m = [5.0, 2.5, 3.2];
    let q0 = UnitQuaternion::from_wxyz(0.3, -0.5, 0.7, 0.1).unwrap();
    let w0 = [0.7, -0.3, -0.9];
    let j = diag(m);
    let (e0, h0) = energy_and_momentum(&j, &q0, &w0);
    for (method, dt, tol) in
        [(Method::Dop853, None, 1e-11), (Method::Dopri5, None, 1e-9), (Method::Rkmk4, Some(1e-3), 1e-11)]
    {
        let mut ode = attitude(m);
        let opts = Options { method, rtol: 1e-12, atol: 1e-14, dt, ..Options::default() };
        let sol = solve(&mut ode, (0.0, 100.0), state(&q0, quatdyn_rot::Vec3(w0)), &opts, &mut []).unwrap();
        let y = sol.y.last().unwrap();
        let q = UnitQuaternion::new_normalize(Quaternion::new(y[0], y[1], y[2], y[3])).unwrap();
        let (e, h) = energy_and_momentum(&j, &q, &[y[4], y[5], y[6]]);
        let hn = (h0[0] * h0[0] + h0[1] * h0[1] + h0[2] * h0[2]).sqrt();
        assert!(((e - e0) / e0).abs() < tol, "{method:?}: energy drift {:e}", (e - e0) / e0);
        assert!(norm3(h, h0) / hn < tol, "{method:?}: momentum drift {:e}", norm3(h, h0) / hn);
    }
}

#[test]
fn constant_body_torque_spin_up_is_exact() {
    // τ = (0, 0, τz) from rest about a principal axis: ω_z = τz t/I_z, yaw angle ½ τz t²/I_z
    let mut ode = AttitudeOde {
        body: RigidBody::new(diag([2.0, 3.0, 4.0])).unwrap(),
        torque: BodyTorque(quatdyn_rot::Vec3([0.0, 0.0, 0.8])),
        stabilization: 1.0,
    };
    let opts = Options { method: Method::Dop853, rtol: 1e-12, atol: 1e-14, ..Options::default() };
    let sol = solve(&mut ode, (0.0, 10.0), [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], &opts, &mut []).unwrap();
    let y = sol.y.last().unwrap();
    assert!((y[6] - 2.0).abs() < 1e-12);
    let q = UnitQuaternion::new_normalize(Quaternion::new(y[0], y[1], y[2], y[3])).unwrap();
    let expect = UnitQuaternion::about_axis(2, 0.5 * 0.8 * 100.0 / 4.0);
    assert!(q.angle_to(&expect) < 1e-10, "{}", q.angle_to(&expect));
}

#[test]
fn reference_frame_torque_follows_the_inertial_momentum_law() {
    // τ fixed in the reference frame n: dh_n/dt = τ_n whatever the body does, so h_n(t) = h_n(0) + τ_n t on an
    // asymmetric tumbling body (full tensor, tilted start) where body and reference axes differ throughout
    let j = [[2.0, 0.1, -0.2], [0.1, 3.0, 0.05], [-0.2, 0.05, 4.0]];
    let tau_n = [0.3, -0.2, 0.5];
    let q0 = UnitQuaternion::from_wxyz(0.8, 0.3, -0.4, 0.33).unwrap();
    let w0 = [0.4, -1.1, 0.7];
    let ts: Vec<f64> = (0..=40).map(|k| 0.5 * k as f64).collect();
    let opts = Options { method: Method::Dop853, rtol: 1e-12, atol: 1e-14, t_eval: Some(ts), ..Options::default() };
    let body = RigidBody::new(j).unwrap();
    let mut ode = AttitudeOde { body, torque: ReferenceTorque(quatdyn_rot::Vec3(tau_n)), stabilization: 1.0 };
    let sol = solve(&mut ode, (0.0, 20.0), state(&q0, quatdyn_rot::Vec3(w0)), &opts, &mut []).unwrap();
    let (_, h0) = energy_and_momentum(&j, &q0, &w0);
    let mut worst = 0.0f64;
    for (t, y) in sol.t.iter().zip(&sol.y) {
        let q = UnitQuaternion::new_normalize(Quaternion::new(y[0], y[1], y[2], y[3])).unwrap();
        let (_, h) = energy_and_momentum(&j, &q, &[y[4], y[5], y[6]]);
        worst = worst.max(norm3(h, quatdyn_rot::Vec3(core::array::from_fn(|i| h0[i] + tau_n[i] * t))));
    }
    // the same components as a body torque: another motion (so the frames are really apart here)
    let mut in_body = AttitudeOde { body, torque: BodyTorque(quatdyn_rot::Vec3(tau_n)), stabilization: 1.0 };
    let other = solve(&mut in_body, (0.0, 20.0), state(&q0, quatdyn_rot::Vec3(w0)), &opts, &mut []).unwrap();
    let (a, b) = (sol.y.last().unwrap(), other.y.last().unwrap());
    let apart = norm3(quatdyn_rot::Vec3([a[4], a[5], a[6]]), quatdyn_rot::Vec3([b[4], b[5], b[6]]));
    println!(
        "reference torque: h_n(t) − (h_n(0) + τ_n t) ≤ {worst:.1e} kg·m²/s; body torque ends {apart:.2} rad/s away"
    );
    assert!(worst < 1e-9, "{worst:e} kg·m²/s (measured 5.3e-11)");
    assert!(apart > 0.5);
    // a sphere spun about an inertial axis n with τ_n along n turns about n by θ = |ω0| t + ½ |τ| t²/J:
    // q(t) = exp(θ n/2) ⊗ q0 — closed form, with body axes tilted away from n
    let n = [0.48, -0.6, 0.64];
    let (w, tq, jj) = (0.9, 0.25, 2.0);
    let w0_b = q0.transform_frame(core::array::from_fn(|i| w * n[i]));
    let mut sphere = AttitudeOde {
        body: RigidBody::new(diag([jj; 3])).unwrap(),
        torque: ReferenceTorque(quatdyn_rot::Vec3(core::array::from_fn(|i| tq * n[i]))),
        stabilization: 1.0,
    };
    let o = Options { method: Method::Dop853, rtol: 1e-12, atol: 1e-14, ..Options::default() };
    let y = *solve(&mut sphere, (0.0, 10.0), state(&q0, w0_b), &o, &mut []).unwrap().y.last().unwrap();
    let q = UnitQuaternion::new_normalize(Quaternion::new(y[0], y[1], y[2], y[3])).unwrap();
    let theta = w * 10.0 + 0.5 * tq * 100.0 / jj;
    let expect = UnitQuaternion::from_axis_angle(n, theta).unwrap() * q0;
    assert!(q.angle_to(&expect) < 1e-10, "sphere: {:e} rad", q.angle_to(&expect));
}

#[test]
fn time_varying_torque_through_a_closure() {
    // τ_z = A sin(ωt) from rest: ω_z(t) = A(1 − cos ωt)/(ω I_z)
    let torque =
        TorqueFn(|t: f64, _: &Quaternion<f64>, _: &Vec3<f64>| Ok(quatdyn_rot::Vec3([0.0, 0.0, 0.5 * (3.0 * t).sin()])));
    let mut ode = AttitudeOde { body: RigidBody::new(diag([1.0, 1.0, 2.0])).unwrap(), torque, stabilization: 1.0 };
    let opts = Options {
        method: Method::Dopri5,
        rtol: 1e-11,
        atol: 1e-13,
        t_eval: Some(vec![0.5, 1.0, 7.0]),
        ..Options::default()
    };
    let sol = solve(&mut ode, (0.0, 7.0), [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], &opts, &mut []).unwrap();
    for (t, y) in sol.t.iter().zip(&sol.y) {
        let expect = 0.5 * (1.0 - (3.0 * t).cos()) / (3.0 * 2.0);
        assert!((y[6] - expect).abs() < 1e-9, "t={t}: {} vs {expect}", y[6]);
    }
}

#[test]
fn dense_output_and_events_locate_impact_exactly() {
    // a body dropped from 1000 m in uniform gravity: impact at √(2h/g), speed g·t
    let g = 9.80665;
    let mut ode = SixDofOde::new(
        2.0,
        RigidBody::new(diag([1.0, 1.0, 1.0])).unwrap(),
        UniformGravity(quatdyn_rot::Vec3([0.0, 0.0, -g])),
        1.0,
    )
    .unwrap();
    let y0 = [0.0, 0.0, 1000.0, 30.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3];
    let t_hit = (2.0 * 1000.0 / g).sqrt();
    for method in [Method::Dopri5, Method::Dop853, Method::Rk4] {
        let mut ev = [Event::new(|_, y: &[f64; 13]| Ok(y[2]), -1, true)];
        let opts = Options { method, rtol: 1e-10, atol: 1e-10, dt: Some(0.7), ..Options::default() };
        let sol = solve(&mut ode, (0.0, 100.0), y0, &opts, &mut ev).unwrap();
        assert_eq!(sol.terminated_by, Some(0));
        let hit = &sol.events[0];
        // polynomial exact for each method's interpolant (quadratic motion)
        assert!((hit.t - t_hit).abs() < 1e-9, "{method:?}: {} vs {t_hit}", hit.t);
        assert!(hit.y[2].abs() < 1e-8 && (hit.y[5] + g * t_hit).abs() < 1e-8);
        assert_eq!(*sol.t.last().unwrap(), hit.t);
    }
}

#[test]
fn circular_orbit_returns_after_one_period() {
    let mu = 3.986004418e14f64;
    let a = 7.0e6f64;
    let v = (mu / a).sqrt();
    let period = 2.0 * PI * (a.powi(3) / mu).sqrt();
    let mut ode =
        SixDofOde::new(100.0, RigidBody::new(diag([10.0, 12.0, 8.0])).unwrap(), PointMassGravity { mu }, 1.0).unwrap();
    let y0 = [a, 0.0, 0.0, 0.0, v, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let opts = Options { method: Method::Dop853, rtol: 1e-12, atol: 1e-9, ..Options::default() };
    let sol = solve(&mut ode, (0.0, period), y0, &opts, &mut []).unwrap();
    let y = sol.y.last().unwrap();
    let dr = ((y[0] - a).powi(2) + y[1].powi(2) + y[2].powi(2)).sqrt();
    assert!(dr < 1e-3, "position error after one period {dr} m");
    let _ = NoLoads;
}

#[test]
fn geometric_step_keeps_the_quaternion_unit_and_stabilization_bounds_rk4() {
    let m = [5.0, 2.5, 3.2];
    let y0 = [1.0, 0.0, 0.0, 0.0, 0.7, -0.3, -0.9];
    let run = |method: Method, gain: f64| {
        let mut ode = AttitudeOde { stabilization: gain, ..attitude(m) };
        let opts = Options { method, dt: Some(0.05), ..Options::default() };
        let sol = solve(&mut ode, (0.0, 2000.0), y0, &opts, &mut []).unwrap();
        sol.y
            .iter()
            .map(|y| ((y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3]).sqrt() - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let rkmk = run(Method::Rkmk4, 0.0);
    let rk4_free = run(Method::Rk4, 0.0);
    let rk4_stab = run(Method::Rk4, 1.0);
    assert!(rkmk < 1e-13, "RKMK4 norm error {rkmk:e}");
    assert!(rk4_free > 1e-9, "plain RK4 drifts: {rk4_free:e}");
    assert!(rk4_stab < 1e-7 && rk4_stab * 10.0 < rk4_free, "stabilized {rk4_stab:e} vs free {rk4_free:e}");
}

/// Largest | ‖q‖ − 1 | over `steps` RK4 steps at dt = 0.01 s of the torque-free body [5, 2.5, 3.2] spinning at
/// |ω| = 1.179·`scale` rad/s, with stabilization gain `gain` (1/s); and the value after the first tenth.
fn rk4_norm_drift(gain: f64, scale: f64, steps: u64) -> (f64, f64) {
    let mut ode = AttitudeOde { stabilization: gain, ..attitude([5.0, 2.5, 3.2]) };
    let mut y = [1.0, 0.0, 0.0, 0.0, 0.7 * scale, -0.3 * scale, -0.9 * scale];
    let h = 0.01;
    let (mut worst, mut tenth) = (0.0f64, 0.0);
    for i in 0..steps {
        y = single_step(&mut ode, Method::Rk4, i as f64 * h, &y, h).unwrap();
        let n = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3]).sqrt();
        worst = worst.max((n - 1.0).abs());
        if i + 1 == steps / 10 {
            tenth = worst;
        }
    }
    println!("|ω| = {:.2} rad/s, gain {gain} 1/s: max | |q| - 1 | over {steps} RK4 steps: {worst:.3e}", 1.179 * scale);
    (worst, tenth)
}

/// Seed 001's norm-stabilizing term (E-10) over 10⁶ RK4 steps (a 2.8-hour run): without it the norm error
/// grows linearly in time; with it, it stays at a floor set by RK4's stage norms, ≈ 1e-3·(|ω|·dt)⁴.
#[test]
fn stabilized_rk4_keeps_the_norm_where_the_free_one_drifts() {
    let (free, free_tenth) = rk4_norm_drift(0.0, 1.0, 1_000_000);
    let (stab, _) = rk4_norm_drift(1.0, 1.0, 1_000_000);
    // measured: free 3.7e-10 (a tenth of it after a tenth of the run: linear), stabilized 1.3e-11
    assert!((8.0..12.0).contains(&(free / free_tenth)), "free drift not linear: {free:e} vs {free_tenth:e}");
    assert!(free > 2e-10 && stab < 3e-11 && free > 10.0 * stab, "free {free:e}, stabilized {stab:e}");
}

/// The full claim, 10⁷ RK4 steps at dt = 0.01 s (a 28-hour run): `make soak`. docs/dynamics.md quotes it:
/// free 3.7e-9, stabilized 1.3e-11 at |ω| = 1.18 rad/s and 1.1e-12 at 0.5 rad/s; a large gain is worse: k = 10
/// gives 74× the floor. Fixed steps, so deterministic: asserted in narrow bands around the measured values.
#[test]
#[ignore]
fn stabilized_rk4_keeps_the_norm_for_ten_million_steps() {
    let (free, _) = rk4_norm_drift(0.0, 1.0, 10_000_000);
    let (fast, _) = rk4_norm_drift(1.0, 1.0, 10_000_000);
    let (slow, _) = rk4_norm_drift(1.0, 0.5 / 1.179, 10_000_000);
    let (stiff, _) = rk4_norm_drift(10.0, 1.0, 10_000_000);
    println!("k = 10 1/s: {:.0}× the k = 1 floor", stiff / fast);
    // measured 3.707e-9, 1.290e-11, 1.067e-12 and 74×
    assert!((3.0e-9..4.5e-9).contains(&free), "free {free:e}");
    assert!((1.0e-11..1.6e-11).contains(&fast) && (0.8e-12..1.3e-12).contains(&slow), "{fast:e} {slow:e}");
    assert!((50.0..100.0).contains(&(stiff / fast)), "k = 10: {:.0}×", stiff / fast);
}

/// Issue 16: 10⁸ RK4 steps at dt = 0.01 s (a 278-hour run, `make soak`): the free norm error keeps growing
/// linearly, the stabilized one stays at the floor the 10⁶- and 10⁷-step runs found.
#[test]
#[ignore]
fn stabilized_rk4_keeps_the_norm_for_a_hundred_million_steps() {
    let (free, free_tenth) = rk4_norm_drift(0.0, 1.0, 100_000_000);
    let (stab, stab_tenth) = rk4_norm_drift(1.0, 1.0, 100_000_000);
    println!("free {free:.3e} (a tenth of the run: {free_tenth:.3e}); stabilized {stab:.3e} ({stab_tenth:.3e})");
    assert!((8.0..12.0).contains(&(free / free_tenth)), "free drift not linear: {free:e} vs {free_tenth:e}");
    assert!((2.5e-8..5e-8).contains(&free), "free {free:e}");
    assert!((1.0e-11..1.6e-11).contains(&stab) && stab / stab_tenth < 1.2, "stabilized {stab:e} vs {stab_tenth:e}");
}

#[test]
fn dcm_and_euler_angle_kinematics_agree_with_quaternions_away_from_lock() {
    let m = [2.0, 3.0, 4.0];
    let w0 = [0.2, 0.1, 0.3];
    let q0 = UnitQuaternion::from_yaw_pitch_roll(0.3, 0.2, -0.1).unwrap();
    let opts = Options { method: Method::Dop853, rtol: 1e-12, atol: 1e-14, ..Options::default() };
    let mut qode = attitude(m);
    let sol = solve(&mut qode, (0.0, 3.0), state(&q0, quatdyn_rot::Vec3(w0)), &opts, &mut []).unwrap();
    let y = sol.y.last().unwrap();
    let q = UnitQuaternion::new_normalize(Quaternion::new(y[0], y[1], y[2], y[3])).unwrap();
    let a = q0.to_matrix();
    let mut dode = DcmOde { body: RigidBody::new(diag(m)).unwrap(), torque: NoTorque };
    let d0 = [a[0][0], a[0][1], a[0][2], a[1][0], a[1][1], a[1][2], a[2][0], a[2][1], a[2][2], w0[0], w0[1], w0[2]];
    let ds = solve(&mut dode, (0.0, 3.0), d0, &opts, &mut []).unwrap();
    let d = ds.y.last().unwrap();
    let qd = UnitQuaternion::from_matrix_unchecked(&[[d[0], d[1], d[2]], [d[3], d[4], d[5]], [d[6], d[7], d[8]]]);
    assert!(qd.angle_to(&q) < 1e-10);
    let mut eode = EulerAngleOde { body: RigidBody::new(diag(m)).unwrap(), torque: NoTorque };
    let es = solve(&mut eode, (0.0, 3.0), [0.3, 0.2, -0.1, w0[0], w0[1], w0[2]], &opts, &mut []).unwrap();
    let e = es.y.last().unwrap();
    let qe = UnitQuaternion::from_yaw_pitch_roll(e[0], e[1], e[2]).unwrap();
    assert!(qe.angle_to(&q) < 1e-10);
}

struct Nan;
impl OdeSystem<1> for Nan {
    fn rhs(&mut self, t: f64, _: &[f64; 1]) -> Result<[f64; 1], DynError> {
        Ok([if t > 0.5 { f64::NAN } else { 1.0 }])
    }
}

#[test]
fn bad_options_and_blow_ups_are_errors() {
    let mut ode = attitude([1.0, 2.0, 3.0]);
    let y0 = [1.0, 0.0, 0.0, 0.0, 0.1, 0.2, 0.3];
    let rk4 = Options { method: Method::Rk4, ..Options::default() };
    assert!(matches!(solve(&mut ode, (0.0, 1.0), y0, &rk4, &mut []), Err(DynError::BadOptions(_))));
    assert!(matches!(solve(&mut ode, (1.0, 0.0), y0, &Options::default(), &mut []), Err(DynError::BadOptions(_))));
    let mut bad = y0;
    bad[4] = f64::NAN;
    assert!(matches!(solve(&mut ode, (0.0, 1.0), bad, &Options::default(), &mut []), Err(DynError::NonFinite(_))));
    let unsorted = Options { t_eval: Some(vec![0.5, 0.2]), ..Options::default() };
    assert!(matches!(solve(&mut ode, (0.0, 1.0), y0, &unsorted, &mut []), Err(DynError::BadOptions(_))));
    for method in [Method::Dop853, Method::Dopri5, Method::Rk4] {
        let o = Options { method, dt: Some(0.1), ..Options::default() };
        let r = solve(&mut Nan, (0.0, 1.0), [0.0], &o, &mut []);
        assert!(matches!(r, Err(DynError::StateNotFinite(_))), "{method:?}: {r:?}");
    }
    let few = Options { max_steps: 3, ..Options::default() };
    assert!(matches!(solve(&mut ode, (0.0, 100.0), y0, &few, &mut []), Err(DynError::TooManySteps(3))));
    assert!(RigidBody::new(diag([0.0, 1.0, 1.0])).is_err());
    assert!(JacobiTorqueFree::new([1.0, 1.0, 2.0], [0.1, 0.2, 0.3]).is_err());
}
