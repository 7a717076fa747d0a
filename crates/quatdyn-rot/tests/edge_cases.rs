//! Singular branches and bad input: angle 0, 1e-12, π, π − 1e-9, w ≈ −1, NaN, zero, reflections.
//! Expected values are analytic (closed forms of the rotation about a known axis).

mod common;
use common::*;
use quatdyn_rot::vector::any_perpendicular;
use quatdyn_rot::{EulerSequence, Quaternion, RotError, UnitQuaternion};
use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};

const AX: [f64; 3] = [0.48, -0.6, 0.64]; // unit: 0.2304 + 0.36 + 0.4096 = 1

#[test]
fn small_and_large_angles_round_trip_analytically() {
    for &theta in &[0.0, 1e-300, 1e-12, 1e-8, 1e-4, 0.5, PI - 1e-6, PI - 1e-9, PI] {
        let q = UnitQuaternion::from_axis_angle(AX, theta).unwrap();
        // analytic: q = (cos θ/2, sin θ/2 · u)
        let want = Quaternion::new(
            (theta / 2.0).cos(),
            0.48 * (theta / 2.0).sin(),
            -0.6 * (theta / 2.0).sin(),
            0.64 * (theta / 2.0).sin(),
        );
        assert!(q.quaternion().approx_eq(&want, 1e-16 * 4.0), "θ = {theta}");
        let rv = q.to_rotation_vector();
        assert!(
            max_abs(rv, [0.48 * theta, -0.6 * theta, 0.64 * theta]) <= 4e-16 * theta.max(1e-300) + 1e-300,
            "rotvec at θ = {theta}: {rv:?}"
        );
        assert!((q.angle() - theta).abs() <= 1e-15 * theta.max(1.0), "angle at {theta}");
        let m = q.to_matrix();
        let back = UnitQuaternion::from_matrix(&m).unwrap();
        assert!(back.angle_to(&q) <= 4e-15, "matrix round trip at {theta}: {}", back.angle_to(&q));
        let mrp = q.to_mrp();
        assert!(UnitQuaternion::from_mrp(mrp).unwrap().angle_to(&q) < 1e-15 * 8.0);
        let r2 = UnitQuaternion::from_rotation_vector(rv).unwrap();
        assert!(r2.angle_to(&q) < 1e-15 * 8.0);
    }
}

#[test]
fn half_turn_from_matrix_is_exact_on_every_axis() {
    // R = 2uuᵀ − I for a half turn about u (Rodrigues with θ = π)
    for u in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], AX] {
        let m: [[f64; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|j| 2.0 * u[i] * u[j] - if i == j { 1.0 } else { 0.0 }));
        let q = UnitQuaternion::from_matrix(&m).unwrap();
        assert!(q.w().abs() < 1e-16);
        let (axis, angle) = q.to_axis_angle();
        assert!((angle - PI).abs() < 1e-15);
        assert!(max_abs(axis, u) < 1e-15 || max_abs(axis, u.map(|x| -x)) < 1e-15);
    }
}

#[test]
fn w_near_minus_one_is_canonicalized() {
    let q = UnitQuaternion::from_wxyz(-1.0, 1e-9, -2e-9, 1e-9).unwrap();
    let c = q.canonical();
    assert!(c.w() > 0.0);
    assert!(c.angle() < 5e-9);
    let rv = q.to_rotation_vector();
    assert!(max_abs(rv, [-2e-9, 4e-9, -2e-9]) < 1e-22);
    // canonical rule at w = 0: first non-zero component positive
    let h = UnitQuaternion::from_wxyz(0.0, 0.0, -1.0, 0.0).unwrap().canonical();
    assert_eq!(h.to_array(), [0.0, 0.0, 1.0, 0.0]);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let nan = f64::NAN;
    assert_eq!(Quaternion::new(0.0, 0.0, 0.0, 0.0).inverse(), Err(RotError::ZeroNorm));
    assert_eq!(Quaternion::new(0.0, 0.0, 0.0, 0.0).normalize(), Err(RotError::ZeroNorm));
    assert_eq!(Quaternion::new(nan, 0.0, 0.0, 1.0).normalize(), Err(RotError::NonFinite));
    assert_eq!(Quaternion::new(1.0, f64::INFINITY, 0.0, 0.0).inverse(), Err(RotError::NonFinite));
    assert_eq!(Quaternion::<f64>::zero().log(), Err(RotError::ZeroNorm));
    assert_eq!(Quaternion::<f64>::zero().powf(-1.0), Err(RotError::ZeroNorm));
    assert_eq!(Quaternion::new(1.0, 2.0, 3.0, 4.0).div_right(Quaternion::zero()), Err(RotError::ZeroNorm));
    assert_eq!(UnitQuaternion::from_wxyz(0.0, 0.0, 0.0, 0.0), Err(RotError::ZeroNorm));
    assert_eq!(UnitQuaternion::from_axis_angle([0.0, 0.0, 0.0], 1.0), Err(RotError::ZeroNorm));
    assert_eq!(UnitQuaternion::from_axis_angle([1.0, 0.0, 0.0], nan), Err(RotError::NonFinite));
    assert_eq!(UnitQuaternion::from_rotation_vector([nan, 0.0, 0.0]), Err(RotError::NonFinite));
    assert_eq!(UnitQuaternion::from_mrp([0.0, nan, 0.0]), Err(RotError::NonFinite));
    let reflection = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
    assert_eq!(UnitQuaternion::from_matrix(&reflection), Err(RotError::Reflection));
    assert_eq!(UnitQuaternion::from_matrix_nearest(&reflection), Err(RotError::Reflection));
    let skewed = [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert_eq!(UnitQuaternion::from_matrix(&skewed), Err(RotError::NotOrthogonal));
    assert!(UnitQuaternion::from_matrix_nearest(&skewed).is_ok());
    let with_nan = [[1.0, 0.0, 0.0], [0.0, nan, 0.0], [0.0, 0.0, 1.0]];
    assert_eq!(UnitQuaternion::from_matrix(&with_nan), Err(RotError::NonFinite));
    assert_eq!(
        UnitQuaternion::from_euler(EulerSequence::parse("ZYX").unwrap(), [nan, 0.0, 0.0]),
        Err(RotError::NonFinite)
    );
    for bad in ["", "xy", "xyzz", "xxy", "xYz", "abc", "XYY", "zz z"] {
        assert_eq!(EulerSequence::parse(bad), Err(RotError::BadSequence), "{bad:?}");
    }
    let not_orth = [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert_eq!(UnitQuaternion::identity().to_davenport(not_orth, false), Err(RotError::BadAxes));
    assert_eq!(UnitQuaternion::from_axis_angle([1.0, 0.0, 0.0], PI).unwrap().to_gibbs(), Err(RotError::Singular));
    assert_eq!(UnitQuaternion::<f64>::identity().to_mrp_shadow(), Err(RotError::Singular));
    assert_eq!(UnitQuaternion::<f64>::mean(&[], None), Err(RotError::Degenerate));
    let one = [UnitQuaternion::identity()];
    assert_eq!(UnitQuaternion::mean(&one, Some(&[-1.0])), Err(RotError::Degenerate));
    assert_eq!(UnitQuaternion::mean(&one, Some(&[0.0])), Err(RotError::Degenerate));
    assert_eq!(UnitQuaternion::mean(&one, Some(&[nan])), Err(RotError::NonFinite));
    assert_eq!(
        UnitQuaternion::<f64>::align_vectors(&[[1.0, 0.0, 0.0]], &[] as &[[f64; 3]], None),
        Err(RotError::Degenerate)
    );
    let two_inf = [f64::INFINITY, f64::INFINITY];
    let a = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    assert_eq!(UnitQuaternion::align_vectors(&a, &a, Some(&two_inf)), Err(RotError::Degenerate));
}

#[test]
fn log_sqrt_at_the_negative_real_axis() {
    // 180° branch: documented choice of the i axis
    let q = Quaternion::new(-4.0, 0.0, 0.0, 0.0);
    let l = q.log().unwrap();
    assert_eq!(l, Quaternion::new(4.0f64.ln(), PI, 0.0, 0.0));
    assert!(l.exp().approx_eq(&q, 1e-14));
    let s = q.sqrt().unwrap();
    assert_eq!(s, Quaternion::new(0.0, 2.0, 0.0, 0.0));
    // just off the axis the root is continuous and accurate (no cancellation in r + w)
    let q = Quaternion::new(-1.0f64, 1e-10, 0.0, 0.0);
    let s = q.sqrt().unwrap();
    assert!((s * s).approx_eq(&q, 1e-16 * 4.0));
    assert!((s.w - 5e-11).abs() < 1e-24);
}

#[test]
fn exp_log_near_zero_angle_use_the_series() {
    let q = Quaternion::new(0.0, 1e-9, -1e-9, 2e-9);
    let e = q.exp();
    assert!(e.approx_eq(&Quaternion::new(1.0 - 3e-18, 1e-9, -1e-9, 2e-9), 1e-24));
    assert!(e.log().unwrap().approx_eq(&q, 1e-24));
}

#[test]
fn two_vector_rotation_including_opposite_vectors() {
    let q = UnitQuaternion::from_two_vectors([1.0, 0.0, 0.0], [0.0, 2.0, 0.0]).unwrap();
    assert!(q.angle_to(&UnitQuaternion::from_axis_angle([0.0, 0.0, 1.0], FRAC_PI_2).unwrap()) < 1e-15);
    for v in [[1.0, 0.0, 0.0], AX, [0.0, 0.0, -3.0]] {
        let q = UnitQuaternion::from_two_vectors(v, v.map(|x| -x)).unwrap();
        assert!((q.angle() - PI).abs() < 1e-15);
        let out = q.rotate_vector(v);
        assert!(max_abs(out, v.map(|x| -x)) < 1e-14);
        let p = any_perpendicular(&v);
        assert!(quatdyn_rot::vector::dot(&p, &v).abs() < 1e-15);
    }
}

#[test]
fn slerp_at_180_degrees_and_tiny_separation() {
    let q0 = UnitQuaternion::identity();
    let q1 = UnitQuaternion::from_axis_angle(AX, PI).unwrap();
    let mid = q0.slerp(&q1, 0.5);
    assert!((mid.angle() - FRAC_PI_2).abs() < 1e-15);
    let q2 = UnitQuaternion::from_axis_angle(AX, 1e-13).unwrap();
    let m = q0.slerp(&q2, 0.25);
    assert!((m.angle() - 0.25e-13).abs() < 1e-28);
    // nlerp's degenerate point (sum zero) falls back to slerp
    let opp = UnitQuaternion::new_unchecked(Quaternion::new(0.0, 1.0, 0.0, 0.0));
    let half = UnitQuaternion::new_unchecked(Quaternion::new(1.0, 0.0, 0.0, 0.0)).nlerp(&opp, 0.5);
    assert!((half.angle() - FRAC_PI_2).abs() < 1e-15);
}

#[test]
fn squad_passes_through_keys_and_is_smooth() {
    let keys: Vec<_> =
        (0..5).map(|i| UnitQuaternion::from_axis_angle([1.0, 0.2 * i as f64, 0.3], 0.4 * i as f64).unwrap()).collect();
    let s: Vec<_> = (1..4).map(|i| keys[i].squad_control_point(&keys[i - 1], &keys[i + 1])).collect();
    let seg = |t: f64| keys[1].squad(&keys[2], &s[0], &s[1], t);
    assert!(seg(0.0).angle_to(&keys[1]) < 1e-14);
    assert!(seg(1.0).angle_to(&keys[2]) < 1e-14);
    // C¹ at the key: the angular rate just before and after keys[2] agree (finite differences)
    let next = |t: f64| keys[2].squad(&keys[3], &s[1], &s[2], t);
    let h = 1e-5;
    let w_in = seg(1.0 - h).rotation_to(&seg(1.0)).to_rotation_vector();
    let w_out = next(0.0).rotation_to(&next(h)).to_rotation_vector();
    assert!(max_abs(w_in, w_out) < 1e-8, "{w_in:?} vs {w_out:?}");
    // a constant-rate rotation about a fixed axis is reproduced exactly
    let line: Vec<_> = (0..4).map(|i| UnitQuaternion::from_axis_angle(AX, 0.3 * i as f64).unwrap()).collect();
    let c1 = line[1].squad_control_point(&line[0], &line[2]);
    let c2 = line[2].squad_control_point(&line[1], &line[3]);
    let mid = line[1].squad(&line[2], &c1, &c2, 0.5);
    assert!(mid.angle_to(&UnitQuaternion::from_axis_angle(AX, 0.45).unwrap()) < 1e-14);
}

#[test]
fn degenerate_alignments() {
    let c = UnitQuaternion::from_axis_angle(AX, 1.1).unwrap();
    // one pair: the shortest arc, flagged non-unique
    let b = [[1.0, 2.0, 3.0]];
    let a = [c.rotate_vector(b[0])];
    let out = UnitQuaternion::align_vectors(&a, &b, None).unwrap();
    assert!(!out.unique && out.rssd < 1e-14);
    assert!(max_abs(out.rotation.rotate_vector(b[0]), a[0]) < 1e-14);
    let shortest = UnitQuaternion::from_two_vectors(b[0], a[0]).unwrap();
    assert!(out.rotation.angle_to(&shortest) < 1e-14);
    // two non-parallel exact pairs: the rotation itself
    let b = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let a = [c.rotate_vector(b[0]), c.rotate_vector(b[1])];
    let out = UnitQuaternion::align_vectors(&a, &b, None).unwrap();
    assert!(out.unique && out.rotation.angle_to(&c) < 1e-14 && out.rssd < 1e-14);
    // infinite weight: the primary is matched exactly even when the secondary disagrees
    let a2 = [a[0], quatdyn_rot::Vec3([0.3, 0.9, 0.1])];
    let out = UnitQuaternion::align_vectors(&a2, &b, Some(&[f64::INFINITY, 1.0])).unwrap();
    assert!(max_abs(out.rotation.rotate_vector(b[0]), a2[0]) < 1e-14);
    // parallel vectors of several pairs
    let b = [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
    let a = [c.rotate_vector(b[0]), c.rotate_vector(b[1])];
    let out = UnitQuaternion::align_vectors(&a, &b, None).unwrap();
    assert!(!out.unique && out.rssd < 1e-13);
}

#[test]
fn f32_works_with_f32_tolerances() {
    let q = UnitQuaternion::<f32>::from_axis_angle([0.0, 0.0, 1.0], std::f32::consts::FRAC_PI_2).unwrap();
    let v = q.rotate_vector([1.0, 0.0, 0.0]);
    assert!(v[0].abs() < 1e-7 && (v[1] - 1.0).abs() < 1e-7);
    let e = q.to_euler(EulerSequence::parse("ZYX").unwrap());
    assert!((e.angles[0] - std::f32::consts::FRAC_PI_2).abs() < 1e-6 && !e.gimbal_lock);
    let m = q.to_matrix();
    assert!(UnitQuaternion::from_matrix(&m).unwrap().angle_to(&q) < 1e-6);
    assert!(UnitQuaternion::from_rotation_vector([1e-20f32, 0.0, 0.0]).unwrap().angle() < 1e-19);
    let mean = UnitQuaternion::mean(&[q, q], None).unwrap();
    assert!(mean.angle_to(&q) < 1e-6);
}

#[test]
fn norm_and_normalize_survive_tiny_and_huge_components() {
    // |(a, a, 0, 0)| = a√2 exactly by hand; the plain sum of squares underflows (a = 1e-160) or overflows
    // (a = 1e155) in f64, and at 1e-20 / 1e20 in f32
    for a in [1e-160, 1e-200, 1e155, 1e300, f64::MIN_POSITIVE] {
        let q = Quaternion::new(a, a, 0.0, 0.0);
        assert!((q.norm() / (a * 2f64.sqrt()) - 1.0).abs() < 4e-16, "{a}: {}", q.norm());
        let u = q.normalize().unwrap();
        assert!((u.w - FRAC_1_SQRT_2).abs() < 2e-16 && (u.x - FRAC_1_SQRT_2).abs() < 2e-16, "{a}: {u:?}");
        assert!(UnitQuaternion::from_wxyz(a, 0.0, 0.0, a).is_ok());
    }
    let q = Quaternion::new(1e-25f32, 1e-25, 0.0, 0.0);
    assert!((q.normalize().unwrap().w - core::f32::consts::FRAC_1_SQRT_2).abs() < 1e-7);
    assert_eq!(Quaternion::new(0.0, 0.0, 0.0, 0.0).normalize().unwrap_err(), RotError::ZeroNorm);
    assert!(Quaternion::new(f64::MAX, f64::MAX, 0.0, 0.0).norm().is_infinite());
}
#[test]
fn norm_normalize_and_inverse_hold_over_the_whole_f64_range() {
    // found by the conversions fuzz target: 1.86e-314 (subnormal) normalized to NaN, because q/m was computed as
    // q·(1/m) and 1/m is infinite; |q|² underflowing to 0 also made the inverse of 1e-200 a ZeroNorm error
    for w in [1.8620797597e-314, 5e-324, 1e-200, 1e-160, 1e160, 1e200, 1e300] {
        let q = Quaternion::new(w, 0.0, 0.0, 0.0);
        let u = q.normalize().unwrap();
        assert_eq!(u, Quaternion::new(1.0, 0.0, 0.0, 0.0), "{w}");
        let two = Quaternion::new(w, w, 0.0, 0.0);
        let n = two.norm();
        assert!((n / (w * 2f64.sqrt()) - 1.0).abs() < 1e-15, "|({w}, {w}, 0, 0)| = {n}");
        let inv = Quaternion::new(w, w, 0.0, 0.0).inverse();
        if 1.0 / w < f64::MAX / 2.0 {
            let p = two * inv.unwrap();
            assert!((p.w - 1.0).abs() < 1e-15 && p.x.abs() < 1e-15, "q·q⁻¹ = {p:?} for {w}");
        } else {
            assert!(inv.is_err(), "the inverse of {w} is not representable");
        }
    }
}

#[test]
fn wahba_with_weights_ten_orders_apart_matches_the_exact_primary_solution() {
    // a pair weighted 1e10 beside one weighted 1: the SVD must resolve the small singular value (nalgebra's lost
    // 1.5 % of it); the oracle is the other branch, which matches an infinite-weight pair exactly and turns
    // about it (a different algorithm, no SVD)
    let a = [[0.3, -0.8, 0.52], [1.2, 0.4, -1.1]];
    let b = [[-0.6, 0.5, 0.62], [0.7, -1.6, 0.35]];
    let svd = UnitQuaternion::align_vectors(&a, &b, Some(&[1e10, 1.0])).unwrap().rotation;
    let exact = UnitQuaternion::align_vectors(&a, &b, Some(&[f64::INFINITY, 1.0])).unwrap().rotation;
    // conditioning bound ε·σ₁/σ₂ ≈ 1e-6 (it was 0.1 rad before)
    assert!(svd.angle_to(&exact) < 1e-6, "{}", svd.angle_to(&exact));
}

#[test]
fn exact_inputs_give_exact_outputs() {
    // q* ⊗ q has an exactly zero vector part; 90° about z has exact zeros on the diagonal (as scipy's)
    let q = UnitQuaternion::from_rotation_vector([1.0, 1.0, 1.0]).unwrap().quaternion();
    let p = q.conj() * q;
    assert_eq!([p.x, p.y, p.z], [0.0; 3]);
    let h = core::f64::consts::FRAC_1_SQRT_2;
    let m = UnitQuaternion::new_normalize(Quaternion::new(h, 0.0, 0.0, h)).unwrap().to_matrix();
    assert_eq!((m[0][0], m[1][1]), (0.0, 0.0));
    assert!((m[2][2] - 1.0).abs() <= f64::EPSILON);
}

#[test]
fn wahba_with_zero_vectors_is_the_identity() {
    // B = Σ w a bᵀ = 0: every rotation fits equally well; the identity, as scipy returns, and not unique
    let a = [[0.0; 3], [0.0; 3]];
    let b = [[1.0, 2.0, 2.0], [0.0, 3.0, 4.0]];
    let out = UnitQuaternion::align_vectors(&a, &b, None).unwrap();
    assert_eq!(out.rotation, UnitQuaternion::identity());
    assert!(!out.unique && (out.rssd - (9.0f64 + 25.0).sqrt()).abs() < 1e-15);
}

mod embedded_steps {
    //! The no_std steps behind the C ABI (`kinematics::rk4_step_stabilized`, `eom::Inertia`) against analytic
    //! solutions: the exact constant-rate rotation, the logistic law of the stabilizing term, and the closed-form
    //! torque-free motion of an axisymmetric body (Landau & Lifshitz, Mechanics §33).
    use quatdyn_rot::eom::Inertia;
    use quatdyn_rot::kinematics::rk4_step_stabilized;
    use quatdyn_rot::{Quaternion, RotError, UnitQuaternion};

    #[test]
    fn rk4_converges_at_fourth_order_to_the_exact_constant_rate_rotation() {
        let w = [0.3, -0.7, 1.1];
        let t_end = 2.0;
        let exact = UnitQuaternion::exp_map(&w.map(|v| v * t_end)).quaternion();
        let err = |steps: usize| {
            let dt = t_end / steps as f64;
            let mut q = Quaternion::one();
            for _ in 0..steps {
                q = rk4_step_stabilized(&q, &w, &w, dt, 0.0);
            }
            (q - exact).norm()
        };
        let (e1, e2) = (err(50), err(100));
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.1, "observed order {order}");
        assert!(e2 < 1e-8);
    }

    #[test]
    fn linear_rates_are_integrated_to_fourth_order() {
        // ω = (0, 0, a t): the rotation is about z by a t²/2, so q(2) = (cos(a), 0, 0, sin(a)) (half angle a t²/4)
        let a = 0.8f64;
        let err = |steps: usize| {
            let dt = 2.0 / steps as f64;
            let mut q = Quaternion::one();
            for k in 0..steps {
                let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
                q = rk4_step_stabilized(&q, &[0.0, 0.0, a * t0], &[0.0, 0.0, a * t1], dt, 0.0);
            }
            (q - Quaternion::new(a.cos(), 0.0, 0.0, a.sin())).norm()
        };
        let (e1, e2) = (err(100), err(200));
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.15 && e2 < 1e-9, "order {order}, error {e2:e}");
    }

    #[test]
    fn the_stabilizing_term_follows_the_logistic_law() {
        // d‖q‖²/dt = ½k‖q‖²(1 − ‖q‖²) for any ω: ‖q‖²(t) = 1/(1 + (1/n₀ − 1)e^(−kt/2)) with n₀ = ‖q₀‖²
        let (k, n0) = (2.0, 1.2f64 * 1.2);
        let q0 = Quaternion::new(1.2, 0.0, 0.0, 0.0);
        let mut q = q0;
        let dt = 0.001;
        for _ in 0..3000 {
            q = rk4_step_stabilized(&q, &[1.0, 2.0, -0.5], &[1.0, 2.0, -0.5], dt, k);
        }
        let logistic = 1.0 / (1.0 + (1.0 / n0 - 1.0) * (-k * 3.0 / 2.0f64).exp());
        assert!((q.norm_squared() - logistic).abs() < 1e-12, "{} vs {logistic}", q.norm_squared());
    }

    #[test]
    fn torque_free_axisymmetric_body_cones_at_the_closed_form_rate() {
        // J = diag(A, A, C): ω_z constant, (ω_x, ω_y) turning at λ = (C − A)/A · ω_z
        let (a, c, wz) = (2.0f64, 3.0, 1.5);
        let body = Inertia::new([[a, 0.0, 0.0], [0.0, a, 0.0], [0.0, 0.0, c]]).unwrap();
        let lambda = (c - a) / a * wz;
        let mut w = [0.2, 0.0, wz];
        let dt = 0.001;
        for _ in 0..5000 {
            w = body.rk4_omega_step(&w, &[0.0; 3], dt).0;
        }
        let t = 5.0;
        let want = [0.2 * (lambda * t).cos(), 0.2 * (lambda * t).sin(), wz];
        for i in 0..3 {
            assert!((w[i] - want[i]).abs() < 1e-12, "{i}: {} vs {}", w[i], want[i]);
        }
    }

    #[test]
    fn a_rotated_inertia_gives_the_rotated_motion() {
        // J_b = R diag R^T with ω_b = R ω_p: the general path must reproduce the principal-axis one
        let r = UnitQuaternion::from_axis_angle([1.0, 2.0, 3.0], 0.7).unwrap();
        let m = r.to_matrix().0;
        let diag = [1.0, 2.0, 3.0];
        let j: [[f64; 3]; 3] =
            core::array::from_fn(|i| core::array::from_fn(|k| (0..3).map(|l| m[i][l] * diag[l] * m[k][l]).sum()));
        let principal = Inertia::new([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]]).unwrap();
        let general = Inertia::new(j).unwrap();
        let (wp, tp) = ([0.4, -1.0, 0.3], [0.01, 0.02, -0.03]);
        let wb = r.rotate_vector(wp).0;
        let tb = r.rotate_vector(tp).0;
        let a = r.rotate_vector(principal.rk4_omega_step(&wp, &tp, 0.01)).0;
        let b = general.rk4_omega_step(&wb, &tb, 0.01).0;
        for i in 0..3 {
            assert!((a[i] - b[i]).abs() < 1e-14);
        }
        let product = quatdyn_rot::vector::mat_mul(&j, &general.j_inv_b().0);
        assert!(quatdyn_rot::vector::mat_max_abs_diff(&product, &quatdyn_rot::vector::identity3()) < 1e-14);
    }

    #[test]
    fn bad_inertia_is_refused() {
        let e = |j| Inertia::<f64>::new(j).unwrap_err();
        assert_eq!(e([[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), RotError::BadInertia);
        assert_eq!(e([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]), RotError::BadInertia);
        assert_eq!(e([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), RotError::BadInertia);
        assert_eq!(e([[f64::NAN, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), RotError::NonFinite);
        // positive definite, but no body: one moment above the sum of the other two (the defect report's cases)
        assert_eq!(e([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]]), RotError::BadInertia);
        assert_eq!(e([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 100.0]]), RotError::BadInertia);
        assert_eq!(e([[1e300, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1e-10]]), RotError::BadInertia);
        // physical, but 1/J overflows: refused rather than stored as ∞ (the step would then fail on its own)
        assert_eq!(e([[1e-310, 0.0, 0.0], [0.0, 1e-310, 0.0], [0.0, 0.0, 1e-310]]), RotError::Overflow);
        let f = |j| Inertia::<f32>::new(j).unwrap_err();
        assert_eq!(f([[1e30, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1e-10]]), RotError::BadInertia);
        assert_eq!(f([[1e-40, 0.0, 0.0], [0.0, 1e-40, 0.0], [0.0, 0.0, 1e-40]]), RotError::Overflow);
    }

    #[test]
    fn extreme_but_physical_inertias_are_kept() {
        // a thin disc (I_z = I_x + I_y exactly), rotated so that the minors carry rounding; and magnitudes far
        // from 1, whose determinant alone would under- or overflow (1e-120³, 1e120³)
        let r = UnitQuaternion::from_axis_angle([1.0, 2.0, 3.0], 0.7).unwrap().to_matrix().0;
        let rotated = |d: [f64; 3]| -> [[f64; 3]; 3] {
            core::array::from_fn(|i| core::array::from_fn(|k| (0..3).map(|l| r[i][l] * d[l] * r[k][l]).sum()))
        };
        for scale in [1e-120, 1.0, 1e120] {
            let disc = Inertia::new(rotated([scale, scale, 2.0 * scale])).unwrap();
            let product = quatdyn_rot::vector::mat_mul(&disc.j_b().0, &disc.j_inv_b().0);
            assert!(quatdyn_rot::vector::mat_max_abs_diff(&product, &quatdyn_rot::vector::identity3()) < 1e-13);
        }
        // 1 + 1e-10 above the sum is inside the 1e-9·tr(J) tolerance, 1 + 1e-8 is not
        assert!(Inertia::new([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0 + 1e-10]]).is_ok());
        assert_eq!(
            Inertia::new([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0 + 1e-8]]).unwrap_err(),
            RotError::BadInertia
        );
    }

    #[test]
    fn the_sylvester_rule_is_the_triangle_inequality_of_the_moments() {
        // independent of the rule's algebra: J = R·diag(λ)·Rᵀ with λ chosen, compared with λ_max ≤ λ_a + λ_b
        // directly, away from the tolerance band; 2000 seeded draws
        use quatdyn_rot::eom::is_physical;
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2000 {
            let lam = [next() * 10.0 + 1e-3, next() * 10.0 + 1e-3, next() * 20.0 + 1e-3];
            let axis = [next() - 0.5, next() - 0.5, next() - 0.5];
            let r = UnitQuaternion::from_axis_angle(axis, next() * 6.0).unwrap().to_matrix().0;
            let j: [[f64; 3]; 3] =
                core::array::from_fn(|i| core::array::from_fn(|k| (0..3).map(|l| r[i][l] * lam[l] * r[k][l]).sum()));
            let mut s = lam;
            s.sort_by(f64::total_cmp);
            let margin = s[0] + s[1] - s[2];
            if margin.abs() > 1e-6 * (s[0] + s[1] + s[2]) {
                assert_eq!(is_physical(&j), margin > 0.0, "λ = {lam:?}");
            }
        }
    }
}

#[test]
fn a_rotation_vector_beyond_the_squared_range_gives_its_quaternion() {
    // |r|² overflows beyond ~1.3e154 (f64) and ~1.8e19 (f32); θ itself is still representable, and for r on one
    // axis it is exact, so q = (cos θ/2, sin θ/2, 0, 0) with libm's own cos and sin of that θ/2
    let q = UnitQuaternion::from_rotation_vector([1e200, 0.0, 0.0]).unwrap().to_array();
    assert_eq!(q, [(5e199f64).cos(), (5e199f64).sin(), 0.0, 0.0]);
    let q = UnitQuaternion::<f32>::from_rotation_vector([0.0, 0.0, -1e20]).unwrap().to_array();
    assert_eq!(q, [(5e19f32).cos(), 0.0, 0.0, -(5e19f32).sin()]);
    // any direction: unit norm and the vector part along r
    for r in [[1e308, 1e308, 1e308], [1.7e308, -1e300, 3e200], [2e154, 2e154, -2e154]] {
        let q = UnitQuaternion::from_rotation_vector(r).unwrap().to_array();
        let n: f64 = q.iter().map(|v| v * v).sum();
        assert!((n - 1.0).abs() < 4e-16, "{r:?}: |q|² = {n}");
        let big = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let u = r.map(|v| v / big);
        let cross = [q[2] * u[2] - q[3] * u[1], q[3] * u[0] - q[1] * u[2], q[1] * u[1] - q[2] * u[0]];
        assert!(cross.iter().all(|c| c.abs() < 1e-15), "{r:?}: {q:?}");
    }
    // θ itself beyond the range
    assert_eq!(UnitQuaternion::from_rotation_vector([1.7e308, 1.7e308, 0.0]), Err(RotError::Overflow));
    assert_eq!(UnitQuaternion::<f32>::from_rotation_vector([3e38, 3e38, 0.0]), Err(RotError::Overflow));
}
