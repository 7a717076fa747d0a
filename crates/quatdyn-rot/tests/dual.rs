//! Dual quaternions and rigid transforms against independent oracles: 4×4 homogeneous-matrix products, the
//! matrix exponential of the se(3) hat matrix by its own power series, finite differences for the Jacobians,
//! transformed points for lines and screws. Laws by proptest (fixed seed, bounded case count).

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use quatdyn_rot::dual::{se3_left_jacobian, se3_right_jacobian};
use quatdyn_rot::vector::{cross, norm};
use quatdyn_rot::{DualQuaternion, Line, Quaternion, RigidTransform, RotError, Screw, Twist, UnitQuaternion, Vec3};

fn runner() -> TestRunner {
    let cfg = Config { cases: 256, failure_persistence: None, ..Config::default() };
    TestRunner::new_with_rng(cfg, TestRng::from_seed(RngAlgorithm::ChaCha, &[11u8; 32]))
}

fn rot() -> impl Strategy<Value = UnitQuaternion<f64>> {
    prop::array::uniform4(-1.0f64..1.0)
        .prop_filter("non-zero", |a| a.iter().map(|x| x * x).sum::<f64>() > 1e-3)
        .prop_map(|a| UnitQuaternion::new_normalize(Quaternion::from_array(a)).unwrap())
}

fn vec3(r: f64) -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-r..r)
}

fn transform() -> impl Strategy<Value = RigidTransform<f64>> {
    (rot(), vec3(10.0)).prop_map(|(q, t)| RigidTransform::from_rotation_translation(q, t))
}

type M4 = [[f64; 4]; 4];

fn mm(a: &M4, b: &M4) -> M4 {
    core::array::from_fn(|i| core::array::from_fn(|j| (0..4).map(|k| a[i][k] * b[k][j]).sum()))
}

fn max_diff(a: &M4, b: &M4) -> f64 {
    (0..4).flat_map(|i| (0..4).map(move |j| (i, j))).map(|(i, j)| (a[i][j] - b[i][j]).abs()).fold(0.0, f64::max)
}

/// exp of the 4×4 hat matrix [[φ×, ρ], [0, 0]] by scaling and squaring of its power series: an oracle that shares
/// nothing with the closed form (Rodrigues and J_l) it checks.
fn expm_hat(xi: &Twist<f64>) -> M4 {
    let (p, r) = (xi.rotation, xi.translation);
    let mut a: M4 = [[0.0, -p[2], p[1], r[0]], [p[2], 0.0, -p[0], r[1]], [-p[1], p[0], 0.0, r[2]], [0.0; 4]];
    let squarings = 10;
    let s = 0.5f64.powi(squarings);
    for row in a.iter_mut() {
        for v in row.iter_mut() {
            *v *= s;
        }
    }
    let mut sum: M4 = core::array::from_fn(|i| core::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }));
    let mut term = sum;
    for k in 1..20 {
        term = mm(&term, &a);
        for (i, row) in term.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v /= k as f64;
                sum[i][j] += *v;
            }
        }
    }
    for _ in 0..squarings {
        sum = mm(&sum, &sum);
    }
    sum
}

#[test]
fn dual_quaternion_algebra_laws() {
    let dq = || prop::array::uniform8(-3.0f64..3.0).prop_map(DualQuaternion::from_array);
    runner()
        .run(&(dq(), dq(), dq()), |(a, b, c)| {
            let close = |x: DualQuaternion<f64>, y: DualQuaternion<f64>| x.approx_eq(&y, 1e-11);
            prop_assert!(close((a * b) * c, a * (b * c)));
            prop_assert!(close((a * b).conj(), b.conj() * a.conj()));
            prop_assert!(close((a * b).dual_conj(), a.dual_conj() * b.dual_conj()));
            prop_assert!(close(a.full_conj(), a.conj().dual_conj()));
            // σσ* is the dual number |r|² + ε 2⟨r, d⟩ (scalar parts only)
            let n = a * a.conj();
            let nn = a.norm_squared();
            prop_assert!(close(
                n,
                DualQuaternion::new(Quaternion::new(nn.re, 0., 0., 0.), Quaternion::new(nn.du, 0., 0., 0.))
            ));
            if a.real.norm() > 0.1 {
                let inv = a.inverse().unwrap();
                prop_assert!((a * inv).approx_eq(&DualQuaternion::one(), 1e-10));
                prop_assert!((inv * a).approx_eq(&DualQuaternion::one(), 1e-10));
            }
            Ok(())
        })
        .unwrap();
    let pure_dual = DualQuaternion::<f64>::new(Quaternion::zero(), Quaternion::one());
    assert_eq!(pure_dual.inverse(), Err(RotError::ZeroNorm));
}

#[test]
fn transforms_compose_as_their_matrices() {
    runner()
        .run(&(transform(), transform(), vec3(10.0)), |(a, b, p)| {
            let (ma, mb) = (a.to_matrix(), b.to_matrix());
            prop_assert!(max_diff(&(a * b).to_matrix(), &mm(&ma, &mb)) < 1e-12);
            prop_assert!(max_diff(&(a * a.inverse()).to_matrix(), &RigidTransform::identity().to_matrix()) < 1e-13);
            let hp = [p[0], p[1], p[2], 1.0];
            let x = a.transform_point(p);
            for i in 0..3 {
                let e: f64 = (0..4).map(|k| ma[i][k] * hp[k]).sum();
                prop_assert!((x[i] - e).abs() < 1e-12);
            }
            // the dual quaternion sandwich σ (1 + εp) σ̄* gives the same point
            let s = a.dual_quaternion();
            let y = s * DualQuaternion::point(p) * s.full_conj();
            prop_assert!(
                (y.dual.vector() - x).iter().all(|d| d.abs() < 1e-12) && y.real.approx_eq(&Quaternion::one(), 1e-14)
            );
            let back = RigidTransform::from_matrix(&ma).unwrap();
            prop_assert!(back.approx_eq(&a, 1e-13, 1e-13));
            // unit after long chains: the product renormalizes
            let mut c = a;
            for _ in 0..1000 {
                c = c * b;
            }
            let n = c.dual_quaternion().norm_squared();
            let scale = 1.0 + norm(&c.translation());
            prop_assert!((n.re - 1.0).abs() < 1e-14 && n.du.abs() < 1e-15 * scale, "{n:?} at |t| = {scale}");
            Ok(())
        })
        .unwrap();
}

#[test]
fn matrices_are_checked_as_strictly_as_rotations() {
    let t = RigidTransform::from_rotation_translation(UnitQuaternion::about_axis(0, 0.3), [1.0, 2.0, 3.0]);
    let mut m = t.to_matrix();
    m[3][0] = 1e-12;
    assert_eq!(RigidTransform::from_matrix(&m), Err(RotError::NotRigid));
    let mut m = t.to_matrix();
    m[0][0] *= 1.01;
    assert_eq!(RigidTransform::from_matrix(&m), Err(RotError::NotOrthogonal));
    assert!(RigidTransform::from_matrix_nearest(&m).is_ok());
    let mut m = t.to_matrix();
    for r in m.iter_mut().take(3) {
        r[2] = -r[2];
    }
    assert_eq!(RigidTransform::from_matrix_nearest(&m), Err(RotError::Reflection));
    let mut m = t.to_matrix();
    m[1][3] = f64::NAN;
    assert_eq!(RigidTransform::from_matrix(&m), Err(RotError::NonFinite));
    let dq = DualQuaternion::<f64>::from_array([2.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    assert_eq!(RigidTransform::from_dual_quaternion(dq, 1e-9), Err(RotError::NotUnit));
    let n = dq.normalize().unwrap();
    assert!((n.translation()[0] - 1.0).abs() < 1e-15);
}

#[test]
fn exp_matches_the_matrix_exponential_and_log_inverts_it() {
    // rotation angles up to 3 rad, so Log is unique (|φ| < π)
    let twist = (prop::array::uniform3(-1.7f64..1.7), vec3(5.0))
        .prop_filter("|φ| < 3", |(p, _)| norm(p) < 3.0)
        .prop_map(|(p, r)| Twist::new(p, r));
    runner()
        .run(&twist, |xi| {
            let t = RigidTransform::exp(&xi).unwrap();
            prop_assert!(max_diff(&t.to_matrix(), &expm_hat(&xi)) < 1e-12, "{:?}", xi);
            let back = t.log();
            let d = back.to_array().iter().zip(xi.to_array()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            prop_assert!(d < 1e-11, "{d}");
            Ok(())
        })
        .unwrap();
}

#[test]
fn exp_and_log_are_regular_at_zero_at_pi_and_for_pure_translations() {
    let zero = RigidTransform::exp(&Twist::new([0.0; 3], [0.0; 3])).unwrap();
    assert_eq!(zero.to_matrix(), RigidTransform::<f64>::identity().to_matrix());
    let pure = RigidTransform::<f64>::from_translation([1.0, -2.0, 0.5]);
    let xi = pure.log();
    assert_eq!(xi.rotation.0, [0.0; 3]);
    assert!((xi.translation - Vec3([1.0, -2.0, 0.5])).iter().all(|d| d.abs() < 1e-15));
    for axis in [[1.0, 0.0, 0.0], [0.0, 0.6, 0.8]] {
        let half = UnitQuaternion::from_axis_angle(axis, core::f64::consts::PI).unwrap();
        let t = RigidTransform::from_rotation_translation(half, [0.3, 0.2, -0.1]);
        let xi = t.log();
        assert!((norm(&xi.rotation) - core::f64::consts::PI).abs() < 1e-12);
        assert!(RigidTransform::exp(&xi).unwrap().approx_eq(&t, 1e-12, 1e-12), "{xi:?}");
        assert!(max_diff(&t.to_matrix(), &expm_hat(&xi)) < 1e-11);
    }
    // tiny angles, where the series take over
    for a in [1e-9, 1e-6, 1e-3, 0.2, 0.3] {
        let xi = Twist::new([a, -0.5 * a, 0.25 * a], [1.0, 2.0, 3.0]);
        let t = RigidTransform::exp(&xi).unwrap();
        assert!(max_diff(&t.to_matrix(), &expm_hat(&xi)) < 1e-13, "{a}");
        let d = t.log().to_array().iter().zip(xi.to_array()).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(d < 1e-13, "{a}: {d}");
    }
}

#[test]
fn jacobians_match_finite_differences() {
    let xis = [
        Twist::<f64>::new([0.3, -0.2, 0.9], [1.0, -0.5, 2.0]),
        Twist::new([1e-5, 2e-5, -1e-5], [0.3, 0.1, -0.2]),
        Twist::new([0.0, 0.0, 0.0], [1.0, 2.0, 3.0]),
        Twist::new([2.0, -1.0, 1.5], [-1.0, 0.5, 0.25]),
        Twist::new([0.12, 0.1, -0.15], [2.0, 1.0, -1.0]),
    ];
    let h = 1e-6;
    for xi in xis {
        let t0 = RigidTransform::exp(&xi).unwrap();
        let (jr, jl) = (se3_right_jacobian(&xi), se3_left_jacobian(&xi));
        for k in 0..6 {
            let mut a = xi.to_array();
            a[k] += h;
            let mut b = xi.to_array();
            b[k] -= h;
            let (tp, tm) = (
                RigidTransform::exp(&Twist::from_array(a)).unwrap(),
                RigidTransform::exp(&Twist::from_array(b)).unwrap(),
            );
            // right: Log(T0⁻¹ T(ξ ± h e_k)) / h; left: Log(T(ξ ± h e_k) T0⁻¹) / h; central differences
            let r = (t0.inverse() * tp).log().to_array();
            let rm = (t0.inverse() * tm).log().to_array();
            let l = (tp * t0.inverse()).log().to_array();
            let lm = (tm * t0.inverse()).log().to_array();
            for i in 0..6 {
                let dr = (r[i] - rm[i]) / (2.0 * h);
                let dl = (l[i] - lm[i]) / (2.0 * h);
                assert!((dr - jr[i][k]).abs() < 2e-8, "J_r[{i}][{k}] at {xi:?}: {} vs {dr}", jr[i][k]);
                assert!((dl - jl[i][k]).abs() < 2e-8, "J_l[{i}][{k}] at {xi:?}: {} vs {dl}", jl[i][k]);
            }
        }
    }
}

#[test]
fn boxplus_and_boxminus_are_inverse() {
    runner()
        .run(&(transform(), transform()), |(a, b)| {
            let d = a.boxminus(&b);
            prop_assert!(b.boxplus(&d).unwrap().approx_eq(&a, 1e-11, 1e-10));
            Ok(())
        })
        .unwrap();
}

#[test]
fn lines_move_with_their_points() {
    runner()
        .run(&(transform(), vec3(5.0), vec3(1.0)), |(t, p, d)| {
            prop_assume!(norm(&d) > 0.1);
            let line = Line::through(p, d).unwrap();
            let moved = t.transform_line(&line);
            let expect = Line::through(t.transform_point(p), t.transform_vector(d)).unwrap();
            prop_assert!((moved.direction - expect.direction).iter().all(|x| x.abs() < 1e-12));
            prop_assert!((moved.moment - expect.moment).iter().all(|x| x.abs() < 1e-11));
            // and the dual quaternion sandwich σ (l + εm) σ* agrees
            let s = t.dual_quaternion();
            let l = DualQuaternion::new(Quaternion::pure(line.direction), Quaternion::pure(line.moment));
            let y = s * l * s.conj();
            prop_assert!((y.real.vector() - moved.direction).iter().all(|x| x.abs() < 1e-12));
            prop_assert!((y.dual.vector() - moved.moment).iter().all(|x| x.abs() < 1e-11));
            Ok(())
        })
        .unwrap();
}

#[test]
fn screws_rebuild_their_transforms() {
    runner()
        .run(&transform(), |t| {
            let s = t.to_screw();
            prop_assert!(RigidTransform::from_screw(&s).unwrap().approx_eq(&t, 1e-10, 1e-9));
            // the axis line is fixed by the motion except for the slide along it: a point on it moves by d·u
            let p = cross(&s.axis, &s.moment);
            let moved = t.transform_point(p);
            prop_assert!((moved - p - s.axis * s.translation).iter().all(|x| x.abs() < 1e-9));
            Ok(())
        })
        .unwrap();
    // pure translation: axis along t, no moment, infinite pitch; the identity has zero translation
    let s = RigidTransform::<f64>::from_translation([0.0, 3.0, 4.0]).to_screw();
    assert_eq!((s.axis.0, s.moment.0, s.angle, s.translation), ([0.0, 0.6, 0.8], [0.0; 3], 0.0, 5.0));
    assert!(s.pitch().is_infinite());
    let half = RigidTransform::from_rotation_translation(
        UnitQuaternion::about_axis(2, core::f64::consts::PI),
        [2.0, 0.0, 1.0],
    );
    let s = half.to_screw();
    assert!((s.angle - core::f64::consts::PI).abs() < 1e-15 && (s.translation - 1.0).abs() < 1e-15);
    // a half turn about z with a shift of 2 along x: the axis passes through (1, 0, 0)
    assert!((cross(&s.axis, &s.moment) - Vec3([1.0, 0.0, 0.0])).iter().all(|x| x.abs() < 1e-15));
    let screw =
        Screw::<f64> { axis: Vec3([0.0, 0.0, 2.0]), moment: Vec3([0.0, -1.0, 0.0]), angle: 0.5, translation: 0.25 };
    let t = RigidTransform::from_screw(&screw).unwrap();
    assert!((t.to_screw().pitch() - 0.5).abs() < 1e-15);
}

#[test]
fn sclerp_moves_at_constant_screw_rate_and_blends_agree() {
    runner()
        .run(&(transform(), transform()), |(a, b)| {
            prop_assert!(a.sclerp(&b, 0.0).unwrap().approx_eq(&a, 1e-12, 1e-11));
            prop_assert!(a.sclerp(&b, 1.0).unwrap().approx_eq(&b, 1e-10, 1e-9));
            // equal steps along the screw: the relative motion of each quarter is the same
            let steps: Vec<_> = (0..=4).map(|k| a.sclerp(&b, k as f64 / 4.0).unwrap()).collect();
            let first = steps[1].boxminus(&steps[0]);
            for w in steps.windows(2) {
                let d = w[1].boxminus(&w[0]);
                let e = d.to_array().iter().zip(first.to_array()).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
                prop_assert!(e < 1e-9, "{e}");
            }
            // DLB with weights (1 − s, s) is ScLERP to second order in the separation
            let c = a * RigidTransform::exp(&Twist::new([0.01, -0.02, 0.015], [0.01, 0.0, -0.01])).unwrap();
            let blend = RigidTransform::blend(&[a, c], &[0.7, 0.3]).unwrap();
            prop_assert!(blend.approx_eq(&a.sclerp(&c, 0.3).unwrap(), 1e-5, 1e-4));
            // the sign of a dual quaternion does not matter to the blend
            let neg = RigidTransform::from_dual_quaternion(-c.dual_quaternion(), 1e-12).unwrap();
            prop_assert!(RigidTransform::blend(&[a, neg], &[0.7, 0.3]).unwrap().approx_eq(&blend, 1e-12, 1e-11));
            Ok(())
        })
        .unwrap();
    let a = RigidTransform::<f64>::identity();
    assert_eq!(RigidTransform::blend(&[a], &[-1.0]), Err(RotError::Degenerate));
    assert_eq!(RigidTransform::<f64>::blend(&[], &[]), Err(RotError::Degenerate));
}

#[test]
fn mean_is_the_rotation_mean_and_the_translation_mean() {
    let ts: [RigidTransform<f64>; 2] = [
        RigidTransform::from_rotation_translation(UnitQuaternion::about_axis(2, 0.1), [1.0, 0.0, 0.0]),
        RigidTransform::from_rotation_translation(UnitQuaternion::about_axis(2, 0.3), [3.0, 2.0, 0.0]),
    ];
    let m = RigidTransform::mean(&ts, Some(&[1.0, 3.0])).unwrap();
    assert!((m.translation() - Vec3([2.5, 1.5, 0.0])).iter().all(|x| x.abs() < 1e-15));
    // two rotations about one axis, weights 1:3: Σ wᵢqᵢqᵢᵀ restricted to the (w, z) plane has its top eigenvector
    // at half the angle of Σ wᵢ(cos 2aᵢ, sin 2aᵢ) (aᵢ the half angles), so the mean angle is atan2(Σ w sin θ, Σ w cos θ)
    let expect = (0.1f64.sin() + 3.0 * 0.3f64.sin()).atan2(0.1f64.cos() + 3.0 * 0.3f64.cos());
    assert!((m.rotation().angle() - expect).abs() < 1e-14, "{} vs {expect}", m.rotation().angle());
    assert_eq!(RigidTransform::<f64>::mean(&[], None), Err(RotError::Degenerate));
}

#[test]
fn single_precision_works_the_same() {
    let t = RigidTransform::<f32>::from_rotation_translation(UnitQuaternion::about_axis(1, 0.7), [1.0, 2.0, 3.0]);
    let back = RigidTransform::exp(&t.log()).unwrap();
    assert!(back.approx_eq(&t, 1e-6, 1e-5));
    let s = t.to_screw();
    assert!(RigidTransform::from_screw(&s).unwrap().approx_eq(&t, 1e-5, 1e-5));
}
