//! Seed 001's slides under their correct names, SO(3) Jacobians against finite differences, and kinematics
//! against analytic solutions (constant-rate rotation; logistic decay of |q| − 1 under the stabilizing term).

mod common;
use common::*;
use quatdyn_rot::kinematics::*;
use quatdyn_rot::lie::*;
use quatdyn_rot::seed::*;
use quatdyn_rot::vector::*;
use quatdyn_rot::{EulerSequence, Quaternion, UnitQuaternion};

const ANGLES: [(f64, f64, f64); 4] = [(0.3, -0.7, 1.9), (-2.5, 0.2, -0.4), (1.0, 1.2, 3.0), (0.01, -1.5, -2.9)];

fn xyz(phi: f64, gamma: f64, psi: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler(EulerSequence::parse("XYZ").unwrap(), [phi, gamma, psi]).unwrap()
}

#[test]
fn seed_euler_quaternion_slide_is_intrinsic_xyz_and_the_clockwise_frame_rotation() {
    for &(phi, gamma, psi) in &ANGLES {
        let slide = UnitQuaternion::new_normalize(quaternion_from_euler_slide(phi, gamma, psi)).unwrap();
        assert!((quaternion_from_euler_slide(phi, gamma, psi).norm() - 1.0).abs() < 1e-15);
        assert!(ang(&slide, &xyz(phi, gamma, psi)) < 1e-15 * 4.0);
        // with Beard's clockwise angles it is q_bn = (q_z(ψ) q_y(γ) q_x(φ))* of the standard 3-2-1 sequence
        let q_nb = UnitQuaternion::from_yaw_pitch_roll(-psi, -gamma, -phi).unwrap();
        assert!(ang(&slide, &q_nb.inverse()) < 1e-15 * 4.0);
        // and it is *not* the product q_yaw ⊗ q_pitch ⊗ q_roll that the slide's text names
        let text = UnitQuaternion::about_axis(2, psi)
            * UnitQuaternion::about_axis(1, gamma)
            * UnitQuaternion::about_axis(0, phi);
        assert!(ang(&slide, &text) > 1e-3);
        assert!(ang(&text, &UnitQuaternion::from_yaw_pitch_roll(psi, gamma, phi).unwrap()) < 1e-15 * 4.0);
    }
}

#[test]
fn seed_matrix_slide_is_roll_pitch_yaw_product_and_its_yaw_line_has_the_sign_slip() {
    for &(phi, gamma, psi) in &ANGLES {
        let a = matrix_from_euler_slide(phi, gamma, psi);
        assert!(max_abs(a.as_flattened(), xyz(phi, gamma, psi).to_matrix().as_flattened()) < 1e-15 * 4.0);
        // A_Roll·A_Pitch·A_Yaw from the three elementary slides
        let (sf, cf) = phi.sin_cos();
        let (sg, cg) = gamma.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let a_roll = [[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]];
        let a_pitch = [[cg, 0.0, sg], [0.0, 1.0, 0.0], [-sg, 0.0, cg]];
        let a_yaw = [[cp, -sp, 0.0], [sp, cp, 0.0], [0.0, 0.0, 1.0]];
        let prod = mat_mul(&mat_mul(&a_roll, &a_pitch), &a_yaw);
        assert!(max_abs(a.as_flattened(), prod.as_flattened()) < 1e-15 * 4.0);
        // the slide's ψ = atan2(A12, A11) gives −ψ; the corrected line gives ψ
        assert!(wrap_diff(a[0][1].atan2(a[0][0]), -psi) < 1e-14);
        let (r, p, y) = euler_from_matrix_slide(&a);
        assert!(wrap_diff(r, phi) < 1e-14 && (p - gamma).abs() < 1e-14 && wrap_diff(y, psi) < 1e-14);
    }
}

#[test]
fn seed_euler_from_quaternion_slides_recover_the_angles() {
    for &(phi, gamma, psi) in &ANGLES {
        for sign in [1.0, -1.0] {
            let q = xyz(phi, gamma, psi).quaternion() * sign;
            let (r, p, y) = euler_from_quaternion_slide(&q);
            assert!(
                wrap_diff(r, phi) < 1e-12 && (p - gamma).abs() < 1e-12 && wrap_diff(y, psi) < 1e-12,
                "{:?}",
                (r, p, y)
            );
        }
    }
}

#[test]
fn seed_matrix_to_quaternion_slide_as_printed_doubles_the_angle() {
    for &(phi, gamma, psi) in &ANGLES {
        let q = xyz(phi, gamma, psi);
        let a = q.to_matrix();
        let fixed = quaternion_from_matrix_slide(&a).unwrap();
        assert!(ang(&fixed, &q) < 1e-12);
        // as printed: z = tan(φ/2), q = (1 − z²)/(1 + z²) + 2z/(1 + z²)·u = cos φ + sin φ·u
        let (axis, angle) = q.to_axis_angle();
        let z = (angle / 2.0).tan();
        let printed = UnitQuaternion::from_wxyz(
            (1.0 - z * z) / (1.0 + z * z),
            2.0 * z / (1.0 + z * z) * axis[0],
            2.0 * z / (1.0 + z * z) * axis[1],
            2.0 * z / (1.0 + z * z) * axis[2],
        )
        .unwrap();
        assert!(ang(&printed, &(q * q)) < 1e-12, "the printed formula is the rotation through 2φ");
    }
    assert!(quaternion_from_matrix_slide(&identity3::<f64>()).is_err());
}

#[test]
fn seed_vector_identities() {
    let v = [0.3, -1.2, 2.0];
    let w = [-0.7, 0.4, 1.1];
    let s = skew(&v);
    let sub = sub_projector(&v).unwrap();
    let vv = dot(&v, &v);
    // S_v² = −(vᵀv)·Sub_v
    assert!(max_abs(mat_mul(&s, &s).as_flattened(), mat_scale(&sub, -vv).as_flattened()) < 1e-14);
    // v × (v × w) = −(vᵀv)·Sub_v·w
    assert!(max_abs(cross(&v, &cross(&v, &w)), scale(&mat_vec(&sub, &w), -vv)) < 1e-14);
    // Sub_v removes the component along v
    assert!(dot(&mat_vec(&sub, &w), &v).abs() < 1e-15);
    // L_Q(v) = (q0² − |q|²)v + 2(q·v)q + 2q0(q × v) (seed 000)
    let q = UnitQuaternion::from_wxyz(0.9, -0.2, 0.3, 0.25).unwrap();
    let (q0, qv) = (q.w(), q.quaternion().vector());
    let lq = add(
        &add(&scale(&w, q0 * q0 - dot(&qv, &qv)), &scale(&qv, 2.0 * dot(&qv, &w))),
        &scale(&cross(&qv, &w), 2.0 * q0),
    );
    assert!(max_abs(lq, q.rotate_vector(w)) < 1e-15 * 4.0);
    // q·v·(1/q) for a non-unit q is the rotation by q/|q| (seed 001, "How Do Quaternions Rotate vectors?")
    let big = Quaternion::new(1.8, -0.4, 0.6, 0.5);
    let r = big * Quaternion::pure(w) * big.inverse().unwrap();
    assert!(max_abs(r.vector(), UnitQuaternion::new_normalize(big).unwrap().rotate_vector(w)) < 1e-14);
}

#[test]
fn orbital_and_aerospace_helpers() {
    use std::f64::consts::FRAC_PI_2;
    // satellite at argument of latitude 90° on a 90°-inclined orbit with Ω = 0 is over the pole: r = ẑ
    let q = UnitQuaternion::from_orbit_angles(0.0, FRAC_PI_2, FRAC_PI_2).unwrap();
    assert!(max_abs(q.rotate_vector([1.0, 0.0, 0.0]), [0.0, 0.0, 1.0]) < 1e-15 * 4.0);
    let e = UnitQuaternion::from_orbit_angles(0.4, 0.9, -2.0).unwrap().to_orbit_angles();
    assert!(max_abs(e.angles, [0.4, 0.9, -2.0]) < 1e-14);
    // 90° yaw (NED) turns the nose from north to east
    let q_nb = UnitQuaternion::from_yaw_pitch_roll(FRAC_PI_2, 0.0, 0.0).unwrap();
    assert!(max_abs(q_nb.rotate_vector([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]) < 1e-15 * 4.0);
    // nose-up pitch lifts the nose: NED z is down, so the nose gets a negative z component
    let q_nb = UnitQuaternion::from_yaw_pitch_roll(0.0, 0.1, 0.0).unwrap();
    assert!(q_nb.rotate_vector([1.0, 0.0, 0.0])[2] < 0.0);
    let e = UnitQuaternion::from_yaw_pitch_roll(-2.0, 0.5, 3.0).unwrap().to_yaw_pitch_roll();
    assert!(max_abs(e.angles, [-2.0, 0.5, 3.0]) < 1e-14);
}

fn fd_jacobian(phi: [f64; 3], left: bool) -> [[f64; 3]; 3] {
    let h = 1e-6;
    let r0 = UnitQuaternion::exp(phi).unwrap();
    let mut j = [[0.0; 3]; 3];
    for k in 0..3 {
        let mut p = phi;
        let mut m = phi;
        p[k] += h;
        m[k] -= h;
        let (rp, rm) = (UnitQuaternion::exp(p).unwrap(), UnitQuaternion::exp(m).unwrap());
        // right: Log(R0⁻¹ R(φ ± h)), left: Log(R(φ ± h) R0⁻¹)
        let (dp, dm) = if left {
            ((rp * r0.inverse()).log(), (rm * r0.inverse()).log())
        } else {
            ((r0.inverse() * rp).log(), (r0.inverse() * rm).log())
        };
        for i in 0..3 {
            j[i][k] = (dp[i] - dm[i]) / (2.0 * h);
        }
    }
    j
}

#[test]
fn jacobians_match_finite_differences_and_invert() {
    for phi in [[0.0, 0.0, 0.0], [1e-9, -2e-9, 0.0], [0.05, 0.1, -0.08], [0.3, -1.0, 0.6], [2.0, 1.5, -1.0]] {
        let jr = right_jacobian(&phi);
        let jl = left_jacobian(&phi);
        assert!(max_abs(jr.as_flattened(), fd_jacobian(phi, false).as_flattened()) < 1e-8, "J_r at {phi:?}");
        assert!(max_abs(jl.as_flattened(), fd_jacobian(phi, true).as_flattened()) < 1e-8, "J_l at {phi:?}");
        let i3 = identity3::<f64>();
        assert!(max_abs(mat_mul(&jr, &right_jacobian_inv(&phi)).as_flattened(), i3.as_flattened()) < 1e-13);
        assert!(max_abs(mat_mul(&jl, &left_jacobian_inv(&phi)).as_flattened(), i3.as_flattened()) < 1e-13);
        // J_l(φ) = J_r(−φ)
        assert!(max_abs(jl.as_flattened(), right_jacobian(&phi.map(|x| -x)).as_flattened()) < 1e-15 * 4.0);
    }
    // the series and the closed form meet at the switch-over (0.16 rad for f64)
    for t in [0.159, 0.161] {
        let phi = [t, 0.0, 0.0];
        assert!(max_abs(right_jacobian_inv(&phi).as_flattened(), fd_inv(phi).as_flattened()) < 1e-7);
    }
}

fn fd_inv(phi: [f64; 3]) -> [[f64; 3]; 3] {
    let j = fd_jacobian(phi, false);
    let d = det(&j);
    let c = |r: usize, k: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
        j[r1][k1] * j[r2][k2] - j[r1][k2] * j[r2][k1]
    };
    std::array::from_fn(|i| std::array::from_fn(|k| c(k, i) / d))
}

#[test]
fn boxplus_boxminus_round_trip() {
    let r = UnitQuaternion::from_wxyz(0.3, -0.5, 0.7, 0.2).unwrap();
    for d in [[0.0, 0.0, 0.0], [1e-10, 0.0, -1e-10], [0.4, -0.2, 1.1], [2.0, 1.0, -1.5]] {
        let s = r.boxplus(d).unwrap();
        assert!(max_abs(s.boxminus(&r), d) < 1e-14);
    }
}

/// RK4 on q̇ = f(q) for a fixed number of steps.
fn rk4(q0: Quaternion<f64>, dt: f64, n: usize, f: impl Fn(&Quaternion<f64>) -> Quaternion<f64>) -> Quaternion<f64> {
    let mut q = q0;
    for _ in 0..n {
        let k1 = f(&q);
        let k2 = f(&(q + k1 * (dt / 2.0)));
        let k3 = f(&(q + k2 * (dt / 2.0)));
        let k4 = f(&(q + k3 * dt));
        q += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    q
}

#[test]
fn kinematics_against_the_constant_rate_solution() {
    let q0 = UnitQuaternion::from_wxyz(0.8, 0.1, -0.5, 0.3).unwrap();
    let w_b = [0.4, -1.1, 2.3];
    let t = 2.0;
    // analytic: q(t) = q0 ⊗ exp(½ ω_b t) for constant body rate (Kuipers 1999, §11.9)
    let (axis, rate) = (normalize(&w_b).unwrap(), norm(&w_b));
    let exact = q0 * UnitQuaternion::from_axis_angle(axis, rate * t).unwrap();
    assert!(ang(&step_constant_rate(&q0, &w_b, t), &exact) < 1e-14);
    let num = rk4(q0.quaternion(), 1e-3, 2000, |q| qdot_from_body_rate(q, &w_b));
    assert!(ang(&UnitQuaternion::new_normalize(num).unwrap(), &exact) < 1e-11);
    // nav-frame rate ω_n = q ω_b q* gives the same derivative
    let qd_b = qdot_from_body_rate(&q0.quaternion(), &w_b);
    let qd_n = qdot_from_nav_rate(&q0.quaternion(), &q0.rotate_vector(w_b));
    assert!(qd_b.approx_eq(&qd_n, 1e-15 * 4.0));
    assert!(max_abs(body_rate_from_qdot(&q0.quaternion(), &qd_b).unwrap(), w_b) < 1e-14);
    assert!(max_abs(nav_rate_from_qdot(&q0.quaternion(), &qd_b).unwrap(), q0.rotate_vector(w_b)) < 1e-14);
}

#[test]
fn stabilizing_term_pulls_the_norm_to_one_logistically_and_the_seed_sign_pushes_it_away() {
    let w_b = [0.4, -1.1, 2.3];
    let k = 1.0;
    for n0 in [1.2, 0.7] {
        let q0 = UnitQuaternion::from_wxyz(0.8, 0.1, -0.5, 0.3).unwrap().quaternion() * n0;
        let t = 3.0;
        let q = rk4(q0, 1e-3, 3000, |q| qdot_stabilized(q, &w_b, k));
        // d|q|/dt = ½ k |q| (1 − |q|)  ⇒  |q|(t) = 1 / (1 + (1/n0 − 1)·e^(−k t/2))
        let want = 1.0 / (1.0 + (1.0 / n0 - 1.0) * (-k * t / 2.0).exp());
        assert!((q.norm() - want).abs() < 1e-10, "{} vs {want}", q.norm());
        // the seed's qstab = k(|q| − 1) is the same equation with −k: the error grows
        let seed = rk4(q0, 1e-3, 3000, |q| qdot_stabilized(q, &w_b, -k));
        assert!((seed.norm() - 1.0).abs() > (n0 - 1.0f64).abs());
        // gain 0 keeps the norm (pure rotation)
        let free = rk4(q0, 1e-3, 3000, |q| qdot_stabilized(q, &w_b, 0.0));
        assert!((free.norm() - n0).abs() < 1e-10);
        // square-root-free form: d‖q‖²/dt = ½k‖q‖²(1 − ‖q‖²) ⇒ ‖q‖²(t) = 1/(1 + (1/n0² − 1)·e^(−kt/2))
        let sq = rk4(q0, 1e-3, 3000, |q| qdot_stabilized_sq(q, &w_b, k));
        let want_sq = 1.0 / (1.0 + (1.0 / (n0 * n0) - 1.0) * (-k * t / 2.0).exp());
        assert!((sq.norm_squared() - want_sq).abs() < 1e-10, "{} vs {want_sq}", sq.norm_squared());
    }
}

/// Kolmogorov–Smirnov statistic of `x` against the continuous CDF `cdf`.
#[cfg(feature = "rand")]
fn ks_statistic(mut x: Vec<f64>, cdf: impl Fn(f64) -> f64) -> f64 {
    x.sort_by(f64::total_cmp);
    let n = x.len() as f64;
    x.iter().enumerate().fold(0.0f64, |d, (i, &v)| {
        let f = cdf(v);
        d.max((f - i as f64 / n).abs()).max(((i + 1) as f64 / n - f).abs())
    })
}

#[cfg(feature = "rand")]
#[test]
fn shoemake_rotations_are_uniform() {
    // Haar measure on SO(3) (Miles 1965): the rotation angle has density (1 − cos θ)/π, so
    // F(θ) = (θ − sin θ)/π; the axis and the image R·e of any fixed unit vector are uniform on the sphere, so
    // their z-components are uniform on [−1, 1] (Archimedes) and their azimuths on [−π, π). Each is a KS test at
    // α = 1e-3 (critical D = 1.949/√n).
    use core::f64::consts::{PI, TAU};
    use rand::RngExt;
    use rand_chacha::rand_core::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
    let n = 20000;
    let d_crit = 1.949 / (n as f64).sqrt();
    let angle_cdf = |t: f64| (t - t.sin()) / PI;
    let qs: Vec<UnitQuaternion<f64>> = (0..n).map(|_| UnitQuaternion::<f64>::random(&mut rng)).collect();
    assert!(qs.iter().all(|q| (q.quaternion().norm() - 1.0).abs() < 1e-15));
    let d_angle = ks_statistic(qs.iter().map(|q| q.angle()).collect(), angle_cdf);
    let axes: Vec<[f64; 3]> = qs.iter().map(|q| q.to_axis_angle().0 .0).collect();
    let mut ds = vec![("angle", d_angle)];
    ds.push(("axis z", ks_statistic(axes.iter().map(|a| a[2]).collect(), |z| (z + 1.0) / 2.0)));
    ds.push(("axis azimuth", ks_statistic(axes.iter().map(|a| a[1].atan2(a[0])).collect(), |p| (p + PI) / TAU)));
    for (k, name) in ["R·x z", "R·y z", "R·z z"].into_iter().enumerate() {
        let e: [f64; 3] = core::array::from_fn(|i| f64::from(i == k));
        ds.push((name, ks_statistic(qs.iter().map(|q| q.rotate_vector(e)[2]).collect(), |z| (z + 1.0) / 2.0)));
    }
    println!("Haar KS statistics (critical {d_crit:.4}): {ds:?}");
    for (name, d) in &ds {
        assert!(*d < d_crit, "{name}: KS D = {d:.4} ≥ {d_crit:.4}");
    }
    // the test has power: normalizing a point drawn uniformly in the cube [−1, 1]⁴ (not uniform on S³) fails it
    let cube: Vec<f64> = (0..n)
        .map(|_| {
            let q = Quaternion::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            UnitQuaternion::new_normalize(q).unwrap().angle()
        })
        .collect();
    let d_cube = ks_statistic(cube, angle_cdf);
    println!("normalized-cube sampler: KS D = {d_cube:.4}");
    assert!(d_cube > 2.0 * d_crit, "cube sampler D = {d_cube:.4}");
}
