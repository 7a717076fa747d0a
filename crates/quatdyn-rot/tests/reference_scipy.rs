//! Against tests/data/scipy_reference.json, made by tools/gen_reference.py from scipy 1.17
//! (spatial.transform.Rotation, Slerp), numpy (polar factor) and sympy (exact products).
//! Tolerances are in radians of rotation unless said otherwise.

mod common;
use common::*;
use quatdyn_rot::{EulerSequence, Quaternion, UnitQuaternion};

#[test]
fn matrix_rotvec_mrp_match_scipy() {
    let r = reference();
    for e in r["conversions"].as_array().unwrap() {
        let q = uq(&e["q"]);
        let m = q.to_matrix();
        let m_ref = m3(&e["matrix"]);
        assert!(max_abs(m.as_flattened(), m_ref.as_flattened()) < 1e-15 * 8.0, "matrix of {q:?}");
        let back = UnitQuaternion::from_matrix(&m_ref).unwrap();
        assert!(ang(&back, &q) < 1e-14, "from_matrix of {q:?}");
        let rv = q.to_rotation_vector();
        assert!(max_abs(rv, v3(&e["rotvec"])) < 1e-14, "rotvec {rv:?} vs {:?}", e["rotvec"]);
        assert!((q.angle() - f(&e["magnitude"])).abs() < 1e-14);
        let p = q.to_mrp();
        assert!(max_abs(p, v3(&e["mrp"])) < 1e-14, "mrp {p:?} vs {:?}", e["mrp"]);
        let back = UnitQuaternion::from_mrp(v3(&e["mrp"])).unwrap();
        assert!(ang(&back, &q) < 1e-14);
    }
}

#[test]
fn euler_all_24_sequences_match_scipy() {
    let r = reference();
    let mut locks = 0;
    for e in r["conversions"].as_array().unwrap() {
        let q = uq(&e["q"]);
        for (s, v) in e["euler"].as_object().unwrap() {
            let seq = EulerSequence::parse(s).unwrap();
            let got = q.to_euler(seq);
            let want = v3(&v["angles"]);
            let lock = v["gimbal_lock"].as_bool().unwrap();
            assert_eq!(got.gimbal_lock, lock, "{s} lock flag for {q:?}");
            locks += lock as usize;
            for k in 0..3 {
                assert!(wrap_diff(got.angles[k], want[k]) < 1e-9, "{s} angle {k}: {:?} vs {want:?}", got.angles);
            }
            // the angles reproduce the rotation (at gimbal lock too: the split is conventional, not the rotation)
            let back = UnitQuaternion::from_euler(seq, got.angles).unwrap();
            // at lock the middle angle snaps to 0/π, losing its ≤ 1e-7 rad offset
            let tol = if lock { 2e-7 } else { 1e-12 };
            assert!(ang(&back, &q) < tol, "{s} round trip {} for {q:?}", ang(&back, &q));
        }
    }
    assert!(locks > 20, "the data set exercises gimbal lock ({locks} cases)");
}

#[test]
fn davenport_matches_scipy() {
    let r = reference();
    for e in r["conversions"].as_array().unwrap() {
        let q = uq(&e["q"]);
        for d in e["davenport"].as_array().unwrap() {
            let ax = d["axes"].as_array().unwrap();
            let axes = [v3(&ax[0]), v3(&ax[1]), v3(&ax[2])];
            let intrinsic = d["order"] == "intrinsic";
            let got = q.to_davenport(axes, intrinsic).unwrap();
            let want = v3(&d["angles"]);
            for k in 0..3 {
                assert!(
                    wrap_diff(got.angles[k], want[k]) < 1e-9,
                    "davenport {axes:?} {intrinsic} {:?} vs {want:?} for {q:?}",
                    got.angles
                );
            }
            let back = UnitQuaternion::from_davenport(axes, intrinsic, got.angles).unwrap();
            let tol = if got.gimbal_lock { 2e-7 } else { 1e-12 };
            assert!(ang(&back, &q) < tol);
        }
    }
}

#[test]
fn from_euler_matches_scipy() {
    let r = reference();
    for e in r["from_euler"].as_array().unwrap() {
        let seq = EulerSequence::parse(e["seq"].as_str().unwrap()).unwrap();
        let q = UnitQuaternion::from_euler(seq, v3(&e["angles"])).unwrap();
        assert!(ang(&q, &uq(&e["q"])) < 1e-14, "{:?}", e["seq"]);
    }
}

#[test]
fn composition_apply_and_distance_match_scipy() {
    let r = reference();
    for e in r["composition"].as_array().unwrap() {
        let (p, q) = (uq(&e["p"]), uq(&e["q"]));
        assert!(ang(&(p * q), &uq(&e["pq"])) < 1e-14);
        let v = v3(&e["v"]);
        assert!(max_abs(p.rotate_vector(v), v3(&e["p_apply_v"])) < 1e-14);
        assert!(max_abs(p.transform_frame(v), v3(&e["p_inv_apply_v"])) < 1e-14);
        assert!((p.angle_to(&q) - f(&e["angle_between"])).abs() < 1e-13);
    }
}

#[test]
fn slerp_matches_scipy() {
    let r = reference();
    for e in r["slerp"].as_array().unwrap() {
        let (q0, q1) = (uq(&e["q0"]), uq(&e["q1"]));
        for (t, want) in e["t"].as_array().unwrap().iter().zip(e["q"].as_array().unwrap()) {
            let got = q0.slerp(&q1, f(t));
            assert!(ang(&got, &uq(want)) < 1e-12, "t = {t}");
        }
    }
}

#[test]
fn mean_matches_scipy() {
    let r = reference();
    for e in r["mean"].as_array().unwrap() {
        let qs: Vec<_> = e["q"].as_array().unwrap().iter().map(uq).collect();
        let w: Vec<f64> = e["weights"].as_array().unwrap().iter().map(f).collect();
        let m = UnitQuaternion::mean(&qs, None).unwrap();
        assert!(ang(&m, &uq(&e["mean"])) < 1e-10);
        let mw = UnitQuaternion::mean(&qs, Some(&w)).unwrap();
        assert!(ang(&mw, &uq(&e["mean_weighted"])) < 1e-10);
    }
}

#[test]
fn align_vectors_matches_scipy() {
    let r = reference();
    for e in r["align_vectors"].as_array().unwrap() {
        let a: Vec<_> = e["a"].as_array().unwrap().iter().map(v3).collect();
        let b: Vec<_> = e["b"].as_array().unwrap().iter().map(v3).collect();
        let w: Vec<f64> = e["weights"].as_array().unwrap().iter().map(f).collect();
        let out = UnitQuaternion::align_vectors(&a, &b, Some(&w)).unwrap();
        assert!(ang(&out.rotation, &uq(&e["q"])) < 1e-10, "n = {}, w = {w:?}", a.len());
        if w.iter().all(|x| x.is_finite()) {
            assert!((out.rssd - f(&e["rssd"])).abs() < 1e-10);
        }
    }
}

#[test]
fn nearest_rotation_is_the_polar_factor() {
    let r = reference();
    for e in r["nearest_rotation"].as_array().unwrap() {
        let m = m3(&e["m"]);
        let q = UnitQuaternion::from_matrix_nearest(&m).unwrap();
        assert!(max_abs(q.to_matrix().as_flattened(), m3(&e["nearest"]).as_flattened()) < 1e-13);
        // 1e-3 noise is far outside the strict check's 1e-6
        assert!(UnitQuaternion::from_matrix(&m).is_err());
    }
}

#[test]
fn exact_products_match_sympy() {
    let r = reference();
    for e in r["sympy_products"].as_array().unwrap() {
        let (a, b) = (q4(&e["a"]), q4(&e["b"]));
        assert_eq!(a * b, q4(&e["ab"]));
    }
    // seed 000's worked example
    let q = Quaternion::new(3.0, 1.0, -2.0, 1.0);
    let s = Quaternion::new(2.0, -1.0, 2.0, 3.0);
    assert_eq!(q * s, Quaternion::new(8.0, -9.0, -2.0, 11.0));
}
