//! Algebraic laws and round trips, by proptest with a fixed seed and a bounded case count (see `config`).

mod common;
use common::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use quatdyn_rot::vector::{cross, dot, norm};
use quatdyn_rot::{EulerSequence, Quaternion, UnitQuaternion};

const CASES: u32 = 256;

fn runner() -> TestRunner {
    let cfg = Config { cases: CASES, failure_persistence: None, ..Config::default() };
    TestRunner::new_with_rng(cfg, TestRng::from_seed(RngAlgorithm::ChaCha, &[7u8; 32]))
}

fn quat() -> impl Strategy<Value = Quaternion<f64>> {
    prop::array::uniform4(-10.0f64..10.0).prop_map(Quaternion::from_array)
}

fn vec3() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-10.0f64..10.0)
}

fn rot() -> impl Strategy<Value = UnitQuaternion<f64>> {
    prop::array::uniform4(-1.0f64..1.0)
        .prop_filter("non-zero", |a| a.iter().map(|x| x * x).sum::<f64>() > 1e-3)
        .prop_map(|a| UnitQuaternion::new_normalize(Quaternion::from_array(a)).unwrap())
}

fn close(a: Quaternion<f64>, b: Quaternion<f64>, rel: f64) -> bool {
    let scale = 1.0 + a.norm().max(b.norm());
    (a - b).norm() <= rel * scale
}

#[test]
fn ring_laws() {
    runner()
        .run(&(quat(), quat(), quat()), |(a, b, c)| {
            prop_assert!(close((a * b) * c, a * (b * c), 1e-13 * 1e3));
            prop_assert!(close(a * (b + c), a * b + a * c, 1e-13 * 1e2));
            prop_assert!(close((a + b) * c, a * c + b * c, 1e-13 * 1e2));
            prop_assert!(close((a + b) + c, a + (b + c), 1e-15 * 4.0));
            prop_assert_eq!(a + b, b + a);
            Ok(())
        })
        .unwrap();
}

#[test]
fn conjugate_norm_inverse_laws() {
    runner()
        .run(&(quat(), quat()), |(p, q)| {
            // (pq)* = q* p*
            prop_assert!(close((p * q).conj(), q.conj() * p.conj(), 1e-13));
            // N(pq) = N(p) N(q)
            let (np, nq) = (p.norm_squared(), q.norm_squared());
            prop_assert!(((p * q).norm_squared() - np * nq).abs() <= 1e-12 * (1.0 + np * nq));
            // q q* = q* q = N(q), real
            prop_assert!(close(q * q.conj(), Quaternion::new(nq, 0.0, 0.0, 0.0), 1e-14));
            prop_assert!(close(q.conj() * q, Quaternion::new(nq, 0.0, 0.0, 0.0), 1e-14));
            if nq > 1e-6 {
                let qi = q.inverse().unwrap();
                prop_assert!(close(q * qi, Quaternion::one(), 1e-12));
                prop_assert!(close(qi * q, Quaternion::one(), 1e-12));
                prop_assert!(close(p.div_right(q).unwrap() * q, p, 1e-11));
                prop_assert!(close(q * p.div_left(q).unwrap(), p, 1e-11));
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn commutator_of_pure_parts_is_twice_the_cross_product() {
    runner()
        .run(&(vec3(), vec3()), |(u, v)| {
            let (p, q) = (Quaternion::pure(u), Quaternion::pure(v));
            let c = p * q - q * p;
            let x = cross(&u, &v);
            prop_assert!(close(c, Quaternion::pure([2.0 * x[0], 2.0 * x[1], 2.0 * x[2]]), 1e-13));
            Ok(())
        })
        .unwrap();
}

#[test]
fn left_right_matrices_reproduce_the_product() {
    runner()
        .run(&(quat(), quat()), |(q, p)| {
            let pq = q * p;
            let l = q.left_matrix();
            let r = p.right_matrix();
            let (pa, qa) = (p.to_array(), q.to_array());
            let lp: [f64; 4] = std::array::from_fn(|i| (0..4).map(|j| l[i][j] * pa[j]).sum());
            let rq: [f64; 4] = std::array::from_fn(|i| (0..4).map(|j| r[i][j] * qa[j]).sum());
            prop_assert!(close(Quaternion::from_array(lp), pq, 1e-14));
            prop_assert!(close(Quaternion::from_array(rq), pq, 1e-14));
            Ok(())
        })
        .unwrap();
}

#[test]
fn exp_log_pow_sqrt() {
    runner()
        .run(&quat(), |q| {
            prop_assume!(q.norm() > 1e-3);
            let l = q.log().unwrap();
            prop_assert!(close(l.exp(), q, 1e-13));
            let s = q.sqrt().unwrap();
            prop_assert!(s.w >= 0.0);
            prop_assert!(close(s * s, q, 1e-13));
            prop_assert!(close(q.powf(2.0).unwrap(), q * q, 1e-12));
            prop_assert!(close(q.powf(0.5).unwrap(), s, 1e-12));
            prop_assert!(close(q.powf(-1.0).unwrap(), q.inverse().unwrap(), 1e-12));
            Ok(())
        })
        .unwrap();
}

#[test]
fn coaxial_quaternions_multiply_like_complex_numbers() {
    runner()
        .run(&(vec3(), -5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0), |(axis, a, b, c, d)| {
            prop_assume!(norm(&axis) > 1e-3);
            let n = norm(&axis);
            let u = [axis[0] / n, axis[1] / n, axis[2] / n];
            let (p, q) = (Quaternion::from_complex(a, b, &u), Quaternion::from_complex(c, d, &u));
            let (re, im) = (p * q).to_complex(&u);
            // (a + bi)(c + di) = (ac − bd) + (ad + bc)i (seed 000)
            prop_assert!((re - (a * c - b * d)).abs() < 1e-12 && (im - (a * d + b * c)).abs() < 1e-12);
            prop_assert!((p * q).is_coaxial(&u, 1e-12));
            prop_assert!(close(p * q, q * p, 1e-13)); // coaxial quaternions commute
                                                      // exp matches the complex exponential e^a (cos b + i sin b)
            let (er, ei) = p.exp().to_complex(&u);
            prop_assert!((er - a.exp() * b.cos()).abs() < 1e-10 * a.exp().max(1.0));
            prop_assert!((ei - a.exp() * b.sin()).abs() < 1e-10 * a.exp().max(1.0));
            Ok(())
        })
        .unwrap();
}

#[test]
fn rotations_preserve_length_and_axis_and_sign_does_not_matter() {
    runner()
        .run(&(rot(), vec3()), |(q, v)| {
            let w = q.rotate_vector(v);
            prop_assert!((norm(&w) - norm(&v)).abs() < 1e-13 * (1.0 + norm(&v)));
            // the axis is fixed
            let (axis, _) = q.to_axis_angle();
            prop_assert!(max_abs(q.rotate_vector(axis), axis) < 1e-14);
            // L_{−Q} = L_Q
            let qn = UnitQuaternion::new_unchecked(-q.quaternion());
            prop_assert!(max_abs(qn.rotate_vector(v), w) < 1e-13);
            // rotate_vector = q v q*; transform_frame = q* v q
            let full = q.quaternion() * Quaternion::pure(v) * q.quaternion().conj();
            prop_assert!(max_abs(full.vector(), w) < 1e-13);
            let back = q.quaternion().conj() * Quaternion::pure(v) * q.quaternion();
            prop_assert!(max_abs(back.vector(), q.transform_frame(v)) < 1e-13);
            // the matrix acts the same way
            let m = q.to_matrix();
            let mv = quatdyn_rot::vector::mat_vec(&m, &v);
            prop_assert!(max_abs(mv, w) < 1e-13);
            Ok(())
        })
        .unwrap();
}

#[test]
fn matrix_is_orthonormal_with_det_plus_one() {
    runner()
        .run(&rot(), |q| {
            let m = q.to_matrix();
            let mtm = quatdyn_rot::vector::mat_mul(&quatdyn_rot::vector::transpose(&m), &m);
            prop_assert!(
                max_abs(mtm.as_flattened(), quatdyn_rot::vector::identity3::<f64>().as_flattened()) < 1e-15 * 4.0
            );
            prop_assert!((quatdyn_rot::vector::det(&m) - 1.0).abs() < 1e-14);
            Ok(())
        })
        .unwrap();
}

#[test]
fn representation_round_trips() {
    runner()
        .run(&rot(), |q| {
            prop_assert!(ang(&UnitQuaternion::from_matrix(&q.to_matrix()).unwrap(), &q) < 1e-14);
            prop_assert!(ang(&UnitQuaternion::from_rotation_vector(q.to_rotation_vector()).unwrap(), &q) < 1e-14);
            prop_assert!(ang(&UnitQuaternion::from_mrp(q.to_mrp()).unwrap(), &q) < 1e-14);
            if q.angle() > 1e-6 {
                prop_assert!(ang(&UnitQuaternion::from_mrp(q.to_mrp_shadow().unwrap()).unwrap(), &q) < 1e-13);
            }
            if q.angle() < 3.1 {
                prop_assert!(ang(&UnitQuaternion::from_gibbs(q.to_gibbs().unwrap()).unwrap(), &q) < 1e-13);
            }
            let (axis, angle) = q.to_axis_angle();
            prop_assert!(ang(&UnitQuaternion::from_axis_angle(axis, angle).unwrap(), &q) < 1e-14);
            prop_assert!(q.to_mrp().iter().map(|x| x * x).sum::<f64>() <= 1.0 + 1e-15);
            prop_assert!(ang(&UnitQuaternion::exp(q.log()).unwrap(), &q) < 1e-14);
            Ok(())
        })
        .unwrap();
}

const SEQS: [&str; 24] = [
    "xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz", "XYZ", "XZY", "YXZ", "YZX",
    "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ",
];

#[test]
fn euler_round_trips_all_24_including_within_1e9_of_gimbal_lock() {
    let offsets = prop::sample::select(vec![0.0f64, 1e-9, -1e-9, 1e-6, 0.3]);
    runner()
        .run(&(0usize..24, -3.1f64..3.1, -3.1f64..3.1, offsets, -1.0f64..1.0), |(s, a, c, off, mid)| {
            let seq = EulerSequence::parse(SEQS[s]).unwrap();
            // middle angle: regular, or `off` from a singular value (0 or π for proper, ±π/2 for Tait–Bryan)
            let (pi, half_pi) = (std::f64::consts::PI, std::f64::consts::FRAC_PI_2);
            let b = match (off == 0.3, seq.is_proper()) {
                (true, true) => 1.5 + mid,
                (true, false) => mid,
                (false, true) => {
                    if mid > 0.0 {
                        pi - off.abs()
                    } else {
                        off.abs()
                    }
                }
                (false, false) => mid.signum() * (half_pi - off.abs()),
            };
            let q = UnitQuaternion::from_euler(seq, [a, b, c]).unwrap();
            let e = q.to_euler(seq);
            let back = UnitQuaternion::from_euler(seq, e.angles).unwrap();
            let tol = if e.gimbal_lock { 2e-7 } else { 1e-12 };
            prop_assert!(ang(&back, &q) < tol, "{} {:?} -> {:?}", SEQS[s], [a, b, c], e);
            // the middle angle's range
            if seq.is_proper() {
                prop_assert!((0.0..=std::f64::consts::PI).contains(&e.angles[1]));
            } else {
                prop_assert!(e.angles[1].abs() <= std::f64::consts::FRAC_PI_2 + 1e-15);
            }
            if !e.gimbal_lock && off == 0.3 {
                prop_assert!(wrap_diff(e.angles[0], a) < 1e-9 && wrap_diff(e.angles[2], c) < 1e-9);
            }
            prop_assert_eq!(e.gimbal_lock, off.abs() <= 1e-9);
            Ok(())
        })
        .unwrap();
}

#[test]
fn slerp_endpoints_and_constant_rate() {
    runner()
        .run(&(rot(), rot(), 0.0f64..1.0), |(q0, q1, t)| {
            prop_assert!(ang(&q0.slerp(&q1, 0.0), &q0) < 1e-14);
            prop_assert!(ang(&q0.slerp(&q1, 1.0), &q1) < 1e-12);
            let total = q0.angle_to(&q1);
            let qt = q0.slerp(&q1, t);
            prop_assert!((q0.angle_to(&qt) - t * total).abs() < 1e-12);
            prop_assert!((qt.angle_to(&q1) - (1.0 - t) * total).abs() < 1e-12);
            // nlerp lies on the same geodesic
            let n = q0.nlerp(&q1, t);
            prop_assert!((q0.angle_to(&n) + n.angle_to(&q1) - total).abs() < 1e-12);
            Ok(())
        })
        .unwrap();
}

#[test]
fn composition_is_associative_and_inverse_undoes() {
    runner()
        .run(&(rot(), rot(), rot(), vec3()), |(a, b, c, v)| {
            prop_assert!(ang(&((a * b) * c), &(a * (b * c))) < 1e-14);
            prop_assert!(ang(&(a * a.inverse()), &UnitQuaternion::identity()) < 1e-14);
            // (a ⊗ b) applies b first
            prop_assert!(max_abs((a * b).rotate_vector(v), a.rotate_vector(b.rotate_vector(v))) < 1e-12);
            prop_assert!(ang(&(a * a.rotation_to(&b)), &b) < 1e-14);
            prop_assert!((a.angle_to(&b) - b.angle_to(&a)).abs() < 1e-14);
            // rotations keep lengths: |R v|² = |v|² (to rounding of the product)
            let (rv, d) = (a.rotate_vector(v), dot(&v, &v));
            prop_assert!((dot(&rv, &rv) - d).abs() <= 1e-14 * d.max(1e-300), "{} vs {d}", dot(&rv, &rv));
            Ok(())
        })
        .unwrap();
}

#[test]
fn f32_round_trips_hold_to_f32_precision() {
    let strat = prop::array::uniform4(-1.0f32..1.0)
        .prop_filter("non-zero", |a| a.iter().map(|x| x * x).sum::<f32>() > 1e-2)
        .prop_map(|a| UnitQuaternion::new_normalize(Quaternion::from_array(a)).unwrap());
    runner()
        .run(&(strat, 0usize..24), |(q, s)| {
            // 1e-5 rad ≈ 100 ulp of f32 at 1
            prop_assert!(UnitQuaternion::from_matrix(&q.to_matrix()).unwrap().angle_to(&q) < 1e-5);
            prop_assert!(UnitQuaternion::from_rotation_vector(q.to_rotation_vector()).unwrap().angle_to(&q) < 1e-5);
            let seq = EulerSequence::parse(SEQS[s]).unwrap();
            let e = q.to_euler(seq);
            let back = UnitQuaternion::from_euler(seq, e.angles).unwrap();
            let tol = if e.gimbal_lock { 2e-3 } else { 1e-4 };
            prop_assert!(back.angle_to(&q) < tol);
            Ok(())
        })
        .unwrap();
}
