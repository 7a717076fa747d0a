//! The C entry points give bit-identical results to the core functions they wrap (same inputs, same build),
//! over random inputs in both precisions. tests/c/test_quatdyn.c asks the same of the static library as a C
//! program links it, on golden values from check/src/main.rs.

use proptest::prelude::*;
use quatdyn_c::*;
use quatdyn_rot::eom::Inertia;
use quatdyn_rot::kinematics::rk4_step_stabilized;
use quatdyn_rot::{EulerSequence, Quaternion, UnitQuaternion};

const SEQUENCES: [&str; 6] = ["ZYX", "XYZ", "ZXZ", "xyz", "zyx", "yxy"];

fn bits64(a: &[f64]) -> Vec<u64> {
    a.iter().map(|v| v.to_bits()).collect()
}
fn bits32(a: &[f32]) -> Vec<u32> {
    a.iter().map(|v| v.to_bits()).collect()
}

fn quat() -> impl Strategy<Value = [f64; 4]> {
    prop::array::uniform4(-1.0f64..1.0).prop_filter("non-zero", |q| q.iter().map(|v| v * v).sum::<f64>() > 1e-6)
}
fn vec3(a: f64) -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-a..a)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, rng_seed: prop::test_runner::RngSeed::Fixed(20), ..ProptestConfig::default() })]

    #[test]
    fn algebra_and_rotation(a in quat(), b in quat(), v in vec3(10.0), t in -0.5f64..1.5) {
        let mut o = [0.0f64; 9];
        unsafe {
            assert_eq!(qd_quat_mul_d(a.as_ptr(), b.as_ptr(), o.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits64(&o[..4]), bits64(&(Quaternion::from_array(a) * Quaternion::from_array(b)).to_array()));
            let u = UnitQuaternion::new_normalize(Quaternion::from_array(a)).unwrap();
            assert_eq!(qd_quat_normalize_d(a.as_ptr(), o.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits64(&o[..4]), bits64(&u.to_array()));
            assert_eq!(qd_quat_rotate_d(a.as_ptr(), v.as_ptr(), o.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits64(&o[..3]), bits64(&u.rotate_vector(v).0));
            assert_eq!(qd_quat_transform_d(a.as_ptr(), v.as_ptr(), o.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits64(&o[..3]), bits64(&u.transform_frame(v).0));
            assert_eq!(qd_quat_to_matrix_d(a.as_ptr(), o.as_mut_ptr()), QdStatus::Ok);
            let m = u.to_matrix().0;
            prop_assert_eq!(bits64(&o), bits64(&m.concat()));
            let mut q = [0.0f64; 4];
            assert_eq!(qd_quat_from_matrix_d(o.as_ptr(), q.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits64(&q), bits64(&UnitQuaternion::from_matrix(&m).unwrap().to_array()));
            assert_eq!(qd_quat_to_rotvec_d(a.as_ptr(), o.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits64(&o[..3]), bits64(&u.to_rotation_vector().0));
            let ub = UnitQuaternion::new_normalize(Quaternion::from_array(b)).unwrap();
            assert_eq!(qd_quat_slerp_d(a.as_ptr(), b.as_ptr(), t, o.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits64(&o[..4]), bits64(&u.slerp(&ub, t).to_array()));
        }
        // single precision, same law
        let (af, bf, vf) = (a.map(|x| x as f32), b.map(|x| x as f32), v.map(|x| x as f32));
        let mut of = [0.0f32; 9];
        unsafe {
            assert_eq!(qd_quat_mul_f(af.as_ptr(), bf.as_ptr(), of.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits32(&of[..4]), bits32(&(Quaternion::from_array(af) * Quaternion::from_array(bf)).to_array()));
            let u = UnitQuaternion::new_normalize(Quaternion::from_array(af)).unwrap();
            assert_eq!(qd_quat_rotate_f(af.as_ptr(), vf.as_ptr(), of.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits32(&of[..3]), bits32(&u.rotate_vector(vf).0));
            assert_eq!(qd_quat_to_matrix_f(af.as_ptr(), of.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits32(&of), bits32(&u.to_matrix().0.concat()));
        }
    }

    #[test]
    fn euler_sequences(a in quat(), k in 0usize..SEQUENCES.len()) {
        let seq = EulerSequence::parse(SEQUENCES[k]).unwrap();
        let cseq = std::ffi::CString::new(SEQUENCES[k]).unwrap();
        let u = UnitQuaternion::new_normalize(Quaternion::from_array(a)).unwrap();
        let (mut ang, mut q, mut lock) = ([0.0f64; 3], [0.0f64; 4], -1i32);
        unsafe {
            assert_eq!(qd_quat_to_euler_d(a.as_ptr(), cseq.as_ptr(), ang.as_mut_ptr(), &mut lock), QdStatus::Ok);
            let e = u.to_euler(seq);
            prop_assert_eq!(bits64(&ang), bits64(&e.angles));
            prop_assert_eq!(lock, i32::from(e.gimbal_lock));
            assert_eq!(qd_quat_from_euler_d(cseq.as_ptr(), ang.as_ptr(), q.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits64(&q), bits64(&UnitQuaternion::from_euler(seq, ang).unwrap().to_array()));
        }
    }

    #[test]
    fn attitude_steps(a in prop::array::uniform4(-1.2f64..1.2), w0 in vec3(5.0), w1 in vec3(5.0), dt in -0.1f64..0.1, gain in 0.0f64..20.0) {
        let mut o = [0.0f64; 4];
        unsafe {
            assert_eq!(qd_attitude_rk4_d(a.as_ptr(), w0.as_ptr(), w1.as_ptr(), dt, gain, o.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits64(&o), bits64(&rk4_step_stabilized(&Quaternion::from_array(a), &w0, &w1, dt, gain).to_array()));
            assert_eq!(qd_attitude_rk4_d(a.as_ptr(), w0.as_ptr(), std::ptr::null(), dt, gain, o.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits64(&o), bits64(&rk4_step_stabilized(&Quaternion::from_array(a), &w0, &w0, dt, gain).to_array()));
            assert_eq!(qd_attitude_exact_d(a.as_ptr(), w0.as_ptr(), dt, o.as_mut_ptr()), QdStatus::Ok);
            let step = UnitQuaternion::exp_map(&w0.map(|w| w * dt)).quaternion();
            prop_assert_eq!(bits64(&o), bits64(&(Quaternion::from_array(a) * step).to_array()));
        }
        let (af, w0f, w1f) = (a.map(|x| x as f32), w0.map(|x| x as f32), w1.map(|x| x as f32));
        let mut of = [0.0f32; 4];
        unsafe {
            assert_eq!(qd_attitude_rk4_f(af.as_ptr(), w0f.as_ptr(), w1f.as_ptr(), dt as f32, gain as f32, of.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits32(&of), bits32(&rk4_step_stabilized(&Quaternion::from_array(af), &w0f, &w1f, dt as f32, gain as f32).to_array()));
        }
    }

    #[test]
    fn rigid_body_steps(j in prop::array::uniform3(1.5f64..2.5), c in vec3(0.2), principal in any::<bool>(), q in quat(), w in vec3(3.0), tau in vec3(0.5), dt in 0.0f64..0.05, gain in 0.0f64..5.0) {
        // principal axes take Euler's equations' six-multiplication path; moments in [2.5, 3.5) ± 0.4 are physical
        let c = if principal { [0.0; 3] } else { c };
        let jm = [[j[0] + 1.0, c[0], c[1]], [c[0], j[1] + 1.0, c[2]], [c[1], c[2], j[2] + 1.0]];
        let flat = jm.concat();
        let mut body =
            QdInertiaD { j_b: [0.0; 9], j_inv_b: [0.0; 9], principal_inv: [0.0; 3], principal_c: [0.0; 3], principal: -1 };
        let (mut wo, mut qo) = ([0.0f64; 3], [0.0f64; 4]);
        let rust = Inertia::new(jm).unwrap();
        unsafe {
            assert_eq!(qd_inertia_init_d(flat.as_ptr(), &mut body), QdStatus::Ok);
            prop_assert_eq!(bits64(&body.j_inv_b), bits64(&rust.j_inv_b().0.concat()));
            prop_assert_eq!(body.principal, i32::from(principal));
            assert_eq!(qd_euler_step_d(&body, w.as_ptr(), tau.as_ptr(), dt, wo.as_mut_ptr()), QdStatus::Ok);
            prop_assert_eq!(bits64(&wo), bits64(&rust.rk4_omega_step(&w, &tau, dt).0));
            assert_eq!(qd_rigid_step_d(&body, q.as_ptr(), w.as_ptr(), tau.as_ptr(), dt, gain, qo.as_mut_ptr(), wo.as_mut_ptr()), QdStatus::Ok);
            let (qr, wr) = rust.rk4_step(&Quaternion::from_array(q), &w, &tau, dt, gain);
            prop_assert_eq!(bits64(&qo), bits64(&qr.to_array()));
            prop_assert_eq!(bits64(&wo), bits64(&wr.0));
        }
    }
}
