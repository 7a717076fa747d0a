//! The no_std fixed-capacity kernels (`quatdyn_est::fixed`, behind quatdyn's C ABI) against filterpy 1.4.5's
//! KalmanFilter on the seeded cases of tests/data/reference.json (tools/gen_est_reference.py): Joseph and U-D
//! forms, in f64 to 1e-10 and in f32 to the precision f32 carries through 25 steps.

use quatdyn_est::fixed::{self, FixedError, Sq, CAPACITY};
use quatdyn_rot::Real;
use serde_json::Value;

fn reference() -> Value {
    serde_json::from_str(include_str!("data/reference.json")).unwrap()
}

fn vecv<T: Real>(v: &Value) -> [T; CAPACITY] {
    let mut a = [T::zero(); CAPACITY];
    for (i, x) in v.as_array().unwrap().iter().enumerate() {
        a[i] = T::c(x.as_f64().unwrap());
    }
    a
}

fn matv<T: Real>(v: &Value) -> Sq<T, CAPACITY> {
    let mut a = [[T::zero(); CAPACITY]; CAPACITY];
    for (i, row) in v.as_array().unwrap().iter().enumerate() {
        a[i] = vecv(row);
    }
    a
}

/// Largest error of the fixed kernels' x, P and NIS against filterpy, relative to (1 + |reference|).
fn worst<T: Real>(ud: bool) -> f64 {
    let r = reference();
    let mut worst = 0.0f64;
    for case in r["filterpy_cases"].as_array().unwrap() {
        let n = case["x0"].as_array().unwrap().len();
        let m = case["R"].as_array().unwrap().len();
        let (f, q, h, rr) =
            (matv::<T>(&case["F"]), matv::<T>(&case["Q"]), matv::<T>(&case["H"]), matv::<T>(&case["R"]));
        let mut x = vecv::<T>(&case["x0"]);
        let mut p = matv::<T>(&case["P0"]);
        let (mut u, mut d) = fixed::ud_factor(&p, n).unwrap();
        for (k, zv) in case["z"].as_array().unwrap().iter().enumerate() {
            let z = vecv::<T>(zv);
            let nis = if ud {
                let pr = fixed::ud_predict(&x, &u, &d, &f, &q, n).unwrap();
                let s = fixed::ud_update(&pr.x, &pr.u, &pr.d, &z, &h, &rr, n, m).unwrap();
                (x, u, d) = (s.x, s.u, s.d);
                p = fixed::ud_covariance(&u, &d, n);
                s.nis
            } else {
                let (xp, pp) = fixed::predict(&x, &p, &f, &q, n).unwrap();
                let s = fixed::joseph_update(&xp, &pp, &z, &h, &rr, n, m).unwrap();
                (x, p) = (s.x, s.p);
                s.nis
            };
            let (xr, pr) = (vecv::<f64>(&case["x"][k]), matv::<f64>(&case["P"][k]));
            let nis_ref = case["nis"][k].as_f64().unwrap();
            for i in 0..n {
                worst = worst.max((x[i].to_f64_lossy() - xr[i]).abs() / (1.0 + xr[i].abs()));
                for j in 0..n {
                    worst = worst.max((p[i][j].to_f64_lossy() - pr[i][j]).abs() / (1.0 + pr[i][j].abs()));
                }
            }
            worst = worst.max((nis.to_f64_lossy() - nis_ref).abs() / (1.0 + nis_ref));
        }
    }
    worst
}

#[test]
fn joseph_and_ud_kernels_match_filterpy_in_f64() {
    for ud in [false, true] {
        let w = worst::<f64>(ud);
        assert!(w < 1e-10, "ud = {ud}: {w:e}");
    }
}

#[test]
fn joseph_and_ud_kernels_match_filterpy_in_f32() {
    // f32 carries 6e-8 per operation; 25 steps of 6-state algebra stay near 1e-5 relative
    for ud in [false, true] {
        let w = worst::<f32>(ud);
        assert!(w < 1e-4, "ud = {ud}: {w:e}");
    }
}

#[test]
fn ud_factor_reconstructs_p_and_refuses_indefinite_matrices() {
    let p: Sq<f64, CAPACITY> = {
        let mut a = [[0.0; CAPACITY]; CAPACITY];
        a[0][..3].copy_from_slice(&[4.0, 2.0, 0.6]);
        a[1][..3].copy_from_slice(&[2.0, 2.0, 0.5]);
        a[2][..3].copy_from_slice(&[0.6, 0.5, 3.0]);
        a
    };
    let (u, d) = fixed::ud_factor(&p, 3).unwrap();
    let back = fixed::ud_covariance(&u, &d, 3);
    for i in 0..3 {
        assert_eq!(u[i][i], 1.0);
        for j in 0..3 {
            assert!((back[i][j] - p[i][j]).abs() < 1e-15 * 4.0);
            if j < i {
                assert_eq!(u[i][j], 0.0);
            }
        }
    }
    let mut bad = p;
    bad[0][1] = 5.0;
    bad[1][0] = 5.0;
    assert_eq!(fixed::ud_factor(&bad, 3), Err(FixedError::NotPositiveDefinite));
    assert_eq!(fixed::ud_factor(&p, 0), Err(FixedError::Dimension));
    assert_eq!(fixed::ud_factor(&p, CAPACITY + 1), Err(FixedError::Dimension));
}

#[test]
fn refused_updates_name_the_problem() {
    let mut one = [[0.0f64; CAPACITY]; CAPACITY];
    one[0][0] = 1.0;
    let x = [0.0; CAPACITY];
    let z = [1.0; CAPACITY];
    let mut neg = one;
    neg[0][0] = -1.0;
    assert_eq!(fixed::joseph_update(&x, &one, &z, &one, &neg, 1, 1).unwrap_err(), FixedError::NotPositiveDefinite);
    assert_eq!(fixed::joseph_update(&x, &neg, &z, &one, &one, 1, 1).unwrap_err(), FixedError::Singular);
    let mut nan = one;
    nan[0][0] = f64::NAN;
    assert_eq!(fixed::joseph_update(&x, &nan, &z, &one, &one, 1, 1).unwrap_err(), FixedError::NonFinite);
    let mut huge = one;
    huge[0][0] = 1e300;
    assert_eq!(fixed::predict(&x, &one, &huge, &one, 1).unwrap_err(), FixedError::Overflow);
}

#[test]
fn in_place_steps_leave_the_state_alone_when_they_refuse() {
    let mut p = [[0.0f64; CAPACITY]; CAPACITY];
    p[0][0] = 2.0;
    p[1][1] = 3.0;
    let mut h = [[0.0f64; CAPACITY]; CAPACITY];
    h[0][0] = 1.0;
    let mut r = [[0.0f64; CAPACITY]; CAPACITY];
    r[0][0] = -1.0;
    let (mut x, mut pm) = ([1.0; CAPACITY], p);
    let z = [0.5; CAPACITY];
    let e = fixed::joseph_update_in_place(&mut x, &mut pm, &z, &h, &r, 2, 1).unwrap_err();
    assert_eq!(e, FixedError::NotPositiveDefinite);
    assert_eq!((x, pm), ([1.0; CAPACITY], p));
    let (mut u, mut d) = fixed::ud_factor(&p, 2).unwrap();
    let (u0, d0) = (u, d);
    let e = fixed::ud_update_in_place(&mut x, &mut u, &mut d, &z, &h, &r, 2, 1).unwrap_err();
    assert_eq!(e, FixedError::NotPositiveDefinite);
    assert_eq!((x, u, d), ([1.0; CAPACITY], u0, d0));
    let mut bad_q = p;
    bad_q[0][1] = 9.0;
    bad_q[1][0] = 9.0;
    let e = fixed::predict_in_place(&mut x, &mut pm, &p, &bad_q, 2);
    assert!(e.is_ok(), "predict does not factor Q; the U-D prediction does");
    let (mut u, mut d) = (u0, d0);
    let e = fixed::ud_predict_in_place(&mut x, &mut u, &mut d, &p, &bad_q, 2).unwrap_err();
    assert_eq!(e, FixedError::NotPositiveDefinite);
    assert_eq!((u, d), (u0, d0));
}
