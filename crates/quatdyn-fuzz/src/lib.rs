//! Fuzz harnesses: each takes arbitrary bytes, drives one input surface a user can reach, and panics only when an
//! invariant breaks (a panic inside the library is a bug by itself: every fallible function returns an error).
//! `fuzz/` runs them under libFuzzer (`make fuzz`); `tests/replay.rs` replays the committed corpus and the
//! regressions, and a seeded random smoke run, in `cargo test`.
//!
//! Invariants checked: a scenario that parses writes a resolved form that parses again to the same text (the
//! Monte Carlo engine relies on that fixed point); a quantity that parses is finite; a unit quaternion's matrix is
//! orthonormal and maps back to the same rotation, as do Euler angles of every sequence and rotation vectors; a
//! Kalman step accepted by any of the four forms leaves a finite state and a symmetric covariance, with a
//! non-negative diagonal in the Joseph, U-D and SRIF forms.

use nalgebra::{DMatrix, DVector};
use quatdyn_est::filter::{KalmanFilter, Method};
use quatdyn_rot::{DualQuaternion, EulerSequence, Quaternion, RigidTransform, Twist, UnitQuaternion};
use quatdyn_sim::scenario::Scenario;
use quatdyn_sim::units::{parse_quantity, Dim};

/// Bytes read as a stream of numbers: f64 from 8 bytes, small integers from one.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn f64(&mut self) -> f64 {
        let mut b = [0u8; 8];
        let n = self.0.len().min(8);
        b[..n].copy_from_slice(&self.0[..n]);
        self.0 = &self.0[n..];
        f64::from_le_bytes(b)
    }

    fn byte(&mut self) -> u8 {
        match self.0.split_first() {
            Some((b, rest)) => {
                self.0 = rest;
                *b
            }
            None => 0,
        }
    }

    fn f64s<const N: usize>(&mut self) -> [f64; N] {
        core::array::from_fn(|_| self.f64())
    }
}

/// The angle (rad) of the rotation between two unit quaternions.
fn angle_between(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let d = a.quaternion().dot(&b.quaternion()).abs().min(1.0);
    2.0 * d.acos()
}

/// The scenario parser and the unit parser on arbitrary text.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    for dim in Dim::ALL {
        if let Ok(v) = parse_quantity(text, dim) {
            assert!(v.is_finite(), "{text:?} parsed as {v} {dim:?}");
        }
    }
    let Ok(s) = Scenario::from_toml(text) else { return };
    let resolved = s.to_toml(None).expect("a valid scenario writes its resolved form");
    let again = Scenario::from_toml(&resolved).expect("the resolved form of a valid scenario parses");
    assert_eq!(again.to_toml(None).expect("and writes again"), resolved, "the resolved form is not a fixed point");
    let _ = s.to_case(None);
}

/// Quaternion, matrix, Euler-angle and rotation-vector conversions on arbitrary floats and sequence strings.
pub fn conversions(data: &[u8]) {
    let mut b = Bytes(data);
    let q = b.f64s::<4>();
    let angles = b.f64s::<3>();
    let seq_text: String = (0..b.byte() % 6).map(|_| (b.byte() % 96 + 32) as char).collect();
    let Ok(u) = Quaternion::new(q[0], q[1], q[2], q[3]).normalize().map(UnitQuaternion::new_unchecked) else {
        return;
    };
    let n = u.quaternion().norm();
    assert!((n - 1.0).abs() < 1e-14, "normalize gave norm {n} for {q:?}");
    let m = u.to_matrix();
    for i in 0..3 {
        for k in 0..3 {
            let dot: f64 = (0..3).map(|j| m[i][j] * m[k][j]).sum();
            let want = if i == k { 1.0 } else { 0.0 };
            assert!((dot - want).abs() < 1e-14, "matrix of {q:?} not orthonormal: {m:?}");
        }
    }
    let back = UnitQuaternion::from_matrix(&m).expect("a rotation matrix converts back");
    assert!(angle_between(&u, &back) < 1e-7, "matrix round trip of {q:?}");
    let rv = u.to_rotation_vector();
    let from_rv = UnitQuaternion::from_rotation_vector(rv).expect("a rotation vector converts back");
    assert!(angle_between(&u, &from_rv) < 1e-7, "rotation-vector round trip of {q:?}");
    if let Ok(seq) = EulerSequence::parse(&seq_text) {
        let e = u.to_euler(seq);
        let again = UnitQuaternion::from_euler(seq, e.angles).expect("angles from to_euler are finite");
        // at gimbal lock (middle angle within 1e-7 rad of singular) the third angle is set to 0, as scipy does:
        // the round trip is then off by up to about twice that (scipy too: 1.5e-7 rad on the regression input)
        let tol = if e.gimbal_lock { 3e-7 } else { 1e-7 };
        assert!(angle_between(&u, &again) < tol, "Euler {seq_text:?} round trip of {q:?}");
        if let Ok(r) = UnitQuaternion::from_euler(seq, angles) {
            assert!((r.quaternion().norm() - 1.0).abs() < 1e-12, "from_euler({angles:?}) not unit");
        }
    }
    rigid(u, &mut b);
    branchless_atan2(&mut b);
}

/// The branch-free atan2 (the batch `as_euler`'s) against libm's for any two doubles: within 1 ulp, and NaN
/// exactly where libm gives NaN.
fn branchless_atan2(b: &mut Bytes<'_>) {
    let [y, x] = b.f64s::<2>();
    let (got, want) = (quatdyn_rot::branchless::atan2(y, x), y.atan2(x));
    if want.is_nan() {
        assert!(got.is_nan(), "atan2({y:e}, {x:e}) = {got:e}, libm NaN");
        return;
    }
    let key = |v: f64| {
        let i = v.to_bits() as i64;
        if i < 0 {
            i64::MIN - i
        } else {
            i
        }
    };
    assert!(key(got).abs_diff(key(want)) <= 1, "atan2({y:e}, {x:e}) = {got:e}, libm {want:e}");
}

/// Rigid transforms and dual quaternions from the same bytes: any input is an error or a sound transform (unit,
/// finite); moderate ones survive the matrix, Exp/Log and screw round trips.
fn rigid(u: UnitQuaternion<f64>, b: &mut Bytes<'_>) {
    let (t, xi, d) = (b.f64s::<3>(), b.f64s::<6>(), b.f64s::<8>());
    let moderate = |v: &[f64]| v.iter().all(|x| x.is_finite() && x.abs() < 1e6);
    if let Ok(n) = DualQuaternion::from_array(d).normalize() {
        let s = n.dual_quaternion().norm_squared();
        // the dual part is orthogonalized at its scaled size |d|/|r|: ⟨r, d⟩ vanishes to rounding of that size
        let big = d[..4].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let size = |v: &[f64]| v.iter().map(|x| (x / big) * (x / big)).sum::<f64>().sqrt();
        let scale = 1.0 + size(&d[4..]) / size(&d[..4]);
        assert!((s.re - 1.0).abs() < 1e-12 && s.du.abs() <= 1e-13 * scale, "{d:?}: {s:?}");
    }
    let _ = DualQuaternion::from_array(d).inverse();
    if let Ok(e) = RigidTransform::exp(&Twist::from_array(xi)) {
        assert!(e.to_matrix().iter().flatten().all(|v| v.is_finite()), "Exp({xi:?}) not finite");
    }
    if !moderate(&t) {
        return;
    }
    let tf = RigidTransform::from_rotation_translation(u, t);
    let back = RigidTransform::from_matrix(&tf.to_matrix()).expect("a rigid matrix converts back");
    let scale = 1.0 + tf.translation().norm();
    assert!(back.approx_eq(&tf, 1e-7, 1e-9 * scale), "matrix round trip of {t:?}");
    if tf.rotation().angle() < core::f64::consts::PI - 1e-3 {
        let again = RigidTransform::exp(&tf.log()).expect("Log gives a finite twist");
        assert!(again.approx_eq(&tf, 1e-9, 1e-8 * scale), "Exp/Log round trip of {t:?}");
    }
    let screw = RigidTransform::from_screw(&tf.to_screw()).expect("a screw rebuilds its transform");
    assert!(screw.approx_eq(&tf, 1e-7, 1e-6 * scale), "screw round trip of {t:?}");
}

/// One Kalman predict and update in each of the four forms on arbitrary small matrices.
pub fn filters(data: &[u8]) {
    let mut b = Bytes(data);
    let n = 1 + (b.byte() % 4) as usize;
    let m = 1 + (b.byte() % 3) as usize;
    let method = [Method::Conventional, Method::Joseph, Method::Ud, Method::Srif][(b.byte() % 4) as usize];
    // raw floats test that nothing panics and no non-finite state is accepted; squashed to 0 or 1e-3 ≤ |v| < 10
    // they make well-scaled problems, where the covariance must also stay sound
    let squashed = b.byte() & 1 == 0;
    let squash = |v: f64| match squashed && v.is_finite() {
        true if v == 0.0 => 0.0,
        true => v.signum() * (1e-3 + 10.0 * v.abs() / (1.0 + v.abs())),
        false => v,
    };
    let mut mat = |r: usize, c: usize| DMatrix::from_fn(r, c, |_, _| squash(b.f64()));
    let (x0, a, f, q0, h, z, r0) = (mat(n, 1), mat(n, n), mat(n, n), mat(n, n), mat(m, n), mat(m, 1), mat(m, m));
    // symmetric positive semi-definite forms of the covariances half of the time, raw bytes otherwise
    let p0 = &a * a.transpose() + DMatrix::identity(n, n) * 1e-6;
    let (q, r) = if data.first().is_some_and(|b| b & 1 == 0) {
        (&q0 * q0.transpose(), &r0 * r0.transpose() + DMatrix::identity(m, m) * 1e-9)
    } else {
        (q0, r0)
    };
    let Ok(mut kf) = KalmanFilter::new(DVector::from_column_slice(x0.as_slice()), p0, method) else { return };
    if kf.predict(&f, &q).is_err() {
        return;
    }
    let Ok(prior) = kf.p() else { return };
    let prior_scale = prior.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    if kf.update(&DVector::from_column_slice(z.as_slice()), &h, &r).is_err() {
        return;
    }
    let (Ok(x), Ok(p)) = (kf.x(), kf.p()) else { return };
    assert!(x.iter().all(|v| v.is_finite()), "{method:?} accepted an update and left x = {x}");
    let scale = p.iter().fold(prior_scale, |s, v| s.max(v.abs()));
    // the conventional form (I − KH)P is known to lose definiteness to rounding (Gelb 1974, p. 306): that is why
    // the other three exist; only they must keep the variances non-negative, on well-scaled problems (a 1e235
    // prior can leave a 1e117 posterior with no correct digit in any form)
    for i in 0..n {
        assert!(
            !squashed || method == Method::Conventional || p[(i, i)] >= -1e-9 * scale,
            "{method:?} left a negative variance P[{i},{i}] = {}",
            p[(i, i)]
        );
        for k in 0..n {
            assert!((p[(i, k)] - p[(k, i)]).abs() <= 1e-9 * scale.max(1e-300), "{method:?} left P asymmetric");
        }
    }
}
