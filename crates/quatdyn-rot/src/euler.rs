//! Euler angles (12 sequences × intrinsic/extrinsic) and Davenport angles (three arbitrary axes).
//!
//! Naming as scipy: upper-case `"ZYX"` is intrinsic (each rotation about the axes of the frame moved by the
//! rotations before it), lower-case `"xyz"` is extrinsic (about the fixed axes). Angles in radians.
//! Intrinsic "ABC" with angles (a, b, c) is q = q_A(a) ⊗ q_B(b) ⊗ q_C(c); extrinsic "abc" is
//! q = q_c(c) ⊗ q_b(b) ⊗ q_a(a). Ranges returned: first and third in (−π, π]; second in [0, π] for proper
//! Euler sequences (first axis = third) and [−π/2, π/2] for Tait–Bryan sequences.
//!
//! Quaternion → angles: Bernardes & Viollet (2022), "Quaternion to Euler angles conversion: A direct, general and
//! computationally efficient method", PLoS ONE 17(11) e0276302 — the method scipy uses, so gimbal-lock
//! conventions (third angle set to 0 for extrinsic, first for intrinsic) agree with scipy.

use crate::vector::{self, cross, dot, Vec3};
use crate::{Quaternion, Real, RotError, UnitQuaternion};

/// An Euler-angle sequence: three basis axes (0 = x, 1 = y, 2 = z) and whether the rotations are intrinsic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct EulerSequence {
    axes: [u8; 3],
    intrinsic: bool,
}

impl EulerSequence {
    /// Parses `"ZYX"` (intrinsic) or `"zyx"` (extrinsic). Mixed case, other letters, or a repeated consecutive
    /// axis are [`RotError::BadSequence`].
    pub fn parse(s: &str) -> Result<Self, RotError> {
        let b = s.as_bytes();
        if b.len() != 3 {
            return Err(RotError::BadSequence);
        }
        let upper = b.iter().all(|c| matches!(c, b'X' | b'Y' | b'Z'));
        let lower = b.iter().all(|c| matches!(c, b'x' | b'y' | b'z'));
        if !(upper || lower) {
            return Err(RotError::BadSequence);
        }
        let ax = |c: u8| c.to_ascii_lowercase() - b'x';
        let axes = [ax(b[0]), ax(b[1]), ax(b[2])];
        Self::new(axes, upper)
    }

    pub fn new(axes: [u8; 3], intrinsic: bool) -> Result<Self, RotError> {
        if axes.iter().any(|&a| a > 2) || axes[0] == axes[1] || axes[1] == axes[2] {
            return Err(RotError::BadSequence);
        }
        Ok(EulerSequence { axes, intrinsic })
    }

    /// The three axes, 0 = x, 1 = y, 2 = z.
    #[must_use]
    pub fn axes(&self) -> [u8; 3] {
        self.axes
    }

    #[must_use]
    pub fn is_intrinsic(&self) -> bool {
        self.intrinsic
    }

    /// Proper Euler (first axis = third, e.g. zxz) rather than Tait–Bryan (e.g. zyx).
    #[must_use]
    pub fn is_proper(&self) -> bool {
        self.axes[0] == self.axes[2]
    }
}

/// Angles from a quaternion → Euler conversion, with the gimbal-lock flag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerAngles<T> {
    pub angles: [T; 3],
    /// The middle angle is within 1e-7 rad of its singular value: the first and third angles are then not
    /// separable; their sum (or difference) is put into one of them and the other set to 0, as scipy does.
    pub gimbal_lock: bool,
}

/// Step 2–3 of Bernardes & Viollet (2022) on the permuted quaternion (a, b, c, d); `lamb` is the angle between
/// the first and third axes of a Davenport set (π/2 for Tait–Bryan), subtracted from the middle angle.
#[inline(always)]
fn angles_from_abcd<T: Real>(extrinsic: bool, proper: bool, sign: T, lamb: T, q: [T; 4]) -> EulerAngles<T> {
    let [a, b, c, d] = q;
    let two = T::c(2.0);
    let pi = T::PI();
    let (first, third) = if extrinsic { (0, 2) } else { (2, 0) };
    let mut ang = [T::zero(); 3];
    // plain √(a² + b²): the entries are bounded by 2, hypot's overflow guard only costs time
    ang[1] = two * (c * c + d * d).sqrt().atan2((a * a + b * b).sqrt());
    let eps = T::c(1e-7).max(T::c(1000.0) * T::epsilon()); // scipy's 1e-7 for f64
    let case = if ang[1].abs() <= eps {
        1 // 0° branch of the middle angle
    } else if (ang[1] - pi).abs() <= eps {
        2 // 180° branch of the middle angle
    } else {
        0
    };
    let half_sum = b.atan2(a);
    let half_diff = d.atan2(c);
    if case == 0 {
        ang[first] = half_sum - half_diff;
        ang[third] = half_sum + half_diff;
    } else {
        ang[2] = T::zero();
        ang[0] =
            if case == 1 { two * half_sum } else { two * half_diff * if extrinsic { -T::one() } else { T::one() } };
    }
    if !proper {
        ang[third] = ang[third] * sign;
        ang[1] = ang[1] - lamb;
    }
    for a in ang.iter_mut() {
        if *a < -pi {
            *a = *a + two * pi;
        } else if *a > pi {
            *a = *a - two * pi;
        }
    }
    EulerAngles { angles: ang, gimbal_lock: case != 0 }
}

/// Calls `$body` with the sequence's axes and intrinsic flag as constants in each of the 24 arms, so the
/// `#[inline(always)]` kernels below are specialized per sequence (their index arithmetic folds away).
macro_rules! with_const_seq {
    ($seq:expr, |$ax:ident, $intr:ident| $body:expr) => {{
        macro_rules! arm {
            ($a:literal, $b:literal, $c:literal, $i:literal) => {{
                let $ax: [usize; 3] = [$a, $b, $c];
                let $intr = $i;
                $body
            }};
        }
        match ($seq.axes, $seq.intrinsic) {
            ([0, 1, 2], false) => arm!(0, 1, 2, false),
            ([0, 2, 1], false) => arm!(0, 2, 1, false),
            ([1, 0, 2], false) => arm!(1, 0, 2, false),
            ([1, 2, 0], false) => arm!(1, 2, 0, false),
            ([2, 0, 1], false) => arm!(2, 0, 1, false),
            ([2, 1, 0], false) => arm!(2, 1, 0, false),
            ([0, 1, 0], false) => arm!(0, 1, 0, false),
            ([0, 2, 0], false) => arm!(0, 2, 0, false),
            ([1, 0, 1], false) => arm!(1, 0, 1, false),
            ([1, 2, 1], false) => arm!(1, 2, 1, false),
            ([2, 0, 2], false) => arm!(2, 0, 2, false),
            ([2, 1, 2], false) => arm!(2, 1, 2, false),
            ([0, 1, 2], true) => arm!(0, 1, 2, true),
            ([0, 2, 1], true) => arm!(0, 2, 1, true),
            ([1, 0, 2], true) => arm!(1, 0, 2, true),
            ([1, 2, 0], true) => arm!(1, 2, 0, true),
            ([2, 0, 1], true) => arm!(2, 0, 1, true),
            ([2, 1, 0], true) => arm!(2, 1, 0, true),
            ([0, 1, 0], true) => arm!(0, 1, 0, true),
            ([0, 2, 0], true) => arm!(0, 2, 0, true),
            ([1, 0, 1], true) => arm!(1, 0, 1, true),
            ([1, 2, 1], true) => arm!(1, 2, 1, true),
            ([2, 0, 2], true) => arm!(2, 0, 2, true),
            ([2, 1, 2], true) => arm!(2, 1, 2, true),
            // unreachable for a validated sequence; the generic kernel is still correct
            (a, i) => {
                let $ax = [a[0] as usize, a[1] as usize, a[2] as usize];
                let $intr = i;
                $body
            }
        }
    }};
}

/// Intrinsic "ABC" = q_A ⊗ q_B ⊗ q_C; extrinsic "abc" = q_c ⊗ q_b ⊗ q_a.
#[inline(always)]
fn quat_from_euler<T: Real>(ax: [usize; 3], intrinsic: bool, angles: &[T; 3]) -> Quaternion<T> {
    let h = T::c(0.5);
    let (s0, c0) = (angles[0] * h).sin_cos();
    let (s1, c1) = (angles[1] * h).sin_cos();
    let (s2, c2) = (angles[2] * h).sin_cos();
    let q = UnitQuaternion::about_axis_sc(ax[0], s0, c0).0;
    if intrinsic {
        mul_axis_right(mul_axis_right(q, ax[1], s1, c1), ax[2], s2, c2)
    } else {
        mul_axis_left(ax[2], s2, c2, mul_axis_left(ax[1], s1, c1, q))
    }
}

/// Bernardes & Viollet (2022), step 1: permute the quaternion for the sequence, then steps 2–3.
#[inline(always)]
fn euler_from_quat<T: Real>(q: &Quaternion<T>, axes: [usize; 3], intrinsic: bool) -> EulerAngles<T> {
    let extrinsic = !intrinsic;
    let mut ax = axes;
    if intrinsic {
        ax.reverse(); // intrinsic "ABC" = extrinsic "cba" with angles reversed
    }
    let (i, j) = (ax[0], ax[1]);
    let proper = ax[0] == ax[2];
    let k = if proper { 3 - i - j } else { ax[2] };
    // Levi-Civita sign of the permutation (i, j, k)
    let sign = if NEXT[i] == j { T::one() } else { -T::one() };
    let e = [q.x, q.y, q.z];
    let abcd = if proper {
        [q.w, e[i], e[j], e[k] * sign]
    } else {
        [q.w - e[j], e[i] + e[k] * sign, e[j] + q.w, e[k] * sign - e[i]]
    };
    angles_from_abcd(extrinsic, proper, sign, T::FRAC_PI_2(), abcd)
}

impl<T: Real> UnitQuaternion<T> {
    /// From Euler angles (rad) in `seq`.
    ///
    /// ```
    /// use quatdyn_rot::{UnitQuaternion, EulerSequence};
    /// let seq = EulerSequence::parse("ZYX").unwrap();
    /// let q = UnitQuaternion::from_euler(seq, [core::f64::consts::FRAC_PI_2, 0.0, 0.0]).unwrap();
    /// let v = q.rotate_vector([1.0, 0.0, 0.0]); // 90° yaw maps x̂ to ŷ
    /// assert!((v[1] - 1.0).abs() < 1e-15);
    /// ```
    pub fn from_euler(seq: EulerSequence, angles: [T; 3]) -> Result<Self, RotError> {
        if !vector::all_finite(angles) {
            return Err(RotError::NonFinite);
        }
        Ok(UnitQuaternion(with_const_seq!(seq, |ax, intr| quat_from_euler(ax, intr, &angles))))
    }

    /// Euler angles in `seq` (ranges in the module docs) and whether the rotation is at gimbal lock.
    pub fn to_euler(&self, seq: EulerSequence) -> EulerAngles<T> {
        let q = self.0;
        with_const_seq!(seq, |ax, intr| euler_from_quat(&q, ax, intr))
    }

    /// From Davenport angles about three axes (any non-zero length; normalized here) with axis 1 ⟂ axis 2 and
    /// axis 2 ⟂ axis 3 (|cos| ≤ 1e-7). `intrinsic` as for Euler sequences.
    pub fn from_davenport(axes: [[T; 3]; 3], intrinsic: bool, angles: [T; 3]) -> Result<Self, RotError> {
        let n = check_davenport_axes(&axes)?;
        if !vector::all_finite(angles) {
            return Err(RotError::NonFinite);
        }
        let r: [Self; 3] = core::array::from_fn(|i| Self::exp_map(&vector::scale(&n[i], angles[i])));
        Ok(if intrinsic { r[0] * r[1] * r[2] } else { r[2] * r[1] * r[0] })
    }

    /// Davenport angles about `axes` (Bernardes & Viollet 2022, general form). The middle angle lies in
    /// [−λ, π − λ] where λ is the angle from axis 1 to axis 3 about axis 2 (λ = π/2 reproduces Tait–Bryan).
    pub fn to_davenport(&self, axes: [[T; 3]; 3], intrinsic: bool) -> Result<EulerAngles<T>, RotError> {
        let [mut n1, mut n2, mut n3] = check_davenport_axes(&axes)?;
        let extrinsic = !intrinsic;
        if !extrinsic {
            core::mem::swap(&mut n1, &mut n3);
        }
        let mut n_cross = cross(&n1, &n2);
        let mut lamb = dot(&n3, &n_cross).atan2(dot(&n1, &n3));
        let flipped = lamb < T::zero();
        if flipped {
            // the alternative set, matching the Euler-sequence ranges
            n2 = vector::scale(&n2, -T::one());
            n_cross = vector::scale(&n_cross, -T::one());
            lamb = -lamb;
        }
        let (s, c) = (lamb * T::c(0.5)).sin_cos();
        let q_lamb = Quaternion::from_parts(c, vector::scale(&n2, s));
        let qt = q_lamb * self.quaternion();
        let v = qt.vector();
        let abcd = [qt.w, dot(&v, &n1), dot(&v, &n2), dot(&v, &n_cross)];
        let mut out = angles_from_abcd(extrinsic, false, T::one(), lamb, abcd);
        if flipped {
            out.angles[1] = -out.angles[1];
        }
        Ok(out)
    }

    /// The aerospace (yaw–pitch–roll, 3-2-1) sequence of seed 001, standard form:
    /// q_nb = q_z(ψ) ⊗ q_y(θ) ⊗ q_x(φ) (intrinsic "ZYX"), mapping body vectors to the navigation frame
    /// (NED: yaw positive clockwise seen from above, nose-up pitch positive, right-wing-down roll positive).
    pub fn from_yaw_pitch_roll(yaw: T, pitch: T, roll: T) -> Result<Self, RotError> {
        Self::from_euler(EulerSequence { axes: [2, 1, 0], intrinsic: true }, [yaw, pitch, roll])
    }

    /// (yaw ψ ∈ (−π, π], pitch θ ∈ [−π/2, π/2], roll φ ∈ (−π, π]) of q_nb; see [`Self::from_yaw_pitch_roll`].
    pub fn to_yaw_pitch_roll(&self) -> EulerAngles<T> {
        self.to_euler(EulerSequence { axes: [2, 1, 0], intrinsic: true })
    }

    /// The orbital-element (3-1-3, "zxz") sequence of seed 001: q = q_z(Ω) ⊗ q_x(i) ⊗ q_z(u) (intrinsic "ZXZ"),
    /// mapping orbit-frame vectors (x̂ toward the satellite, ẑ along the orbit normal) to the inertial frame;
    /// Ω the right ascension of the ascending node, i the inclination, u the argument of latitude (ω + ν).
    pub fn from_orbit_angles(raan: T, inclination: T, arg_latitude: T) -> Result<Self, RotError> {
        Self::from_euler(EulerSequence { axes: [2, 0, 2], intrinsic: true }, [raan, inclination, arg_latitude])
    }

    /// (Ω, i ∈ [0, π], u) of an orbit-frame rotation; see [`Self::from_orbit_angles`].
    pub fn to_orbit_angles(&self) -> EulerAngles<T> {
        self.to_euler(EulerSequence { axes: [2, 0, 2], intrinsic: true })
    }
}

/// The cyclic successor of a basis index (a table: `%` costs a division in the hot path).
const NEXT: [usize; 3] = [1, 2, 0];

/// p ⊗ (c, s·e_k): the Hamilton product with an elementary rotation about basis axis k, in 8 multiplies.
#[inline(always)]
fn mul_axis_right<T: Real>(p: Quaternion<T>, k: usize, s: T, c: T) -> Quaternion<T> {
    let v = [p.x, p.y, p.z];
    let (k1, k2) = (NEXT[k], NEXT[NEXT[k]]);
    let mut o = [v[0] * c, v[1] * c, v[2] * c];
    o[k] = o[k] + p.w * s;
    // v × s·e_k: component k1 gets s·v[k2], component k2 gets −s·v[k1]
    o[k1] = o[k1] + s * v[k2];
    o[k2] = o[k2] - s * v[k1];
    Quaternion::new(p.w * c - v[k] * s, o[0], o[1], o[2])
}

/// (c, s·e_k) ⊗ p.
#[inline(always)]
fn mul_axis_left<T: Real>(k: usize, s: T, c: T, p: Quaternion<T>) -> Quaternion<T> {
    let v = [p.x, p.y, p.z];
    let (k1, k2) = (NEXT[k], NEXT[NEXT[k]]);
    let mut o = [v[0] * c, v[1] * c, v[2] * c];
    o[k] = o[k] + p.w * s;
    // s·e_k × v: component k1 gets −s·v[k2], component k2 gets s·v[k1]
    o[k1] = o[k1] - s * v[k2];
    o[k2] = o[k2] + s * v[k1];
    Quaternion::new(p.w * c - v[k] * s, o[0], o[1], o[2])
}

fn check_davenport_axes<T: Real>(axes: &[[T; 3]; 3]) -> Result<[Vec3<T>; 3], RotError> {
    let n = [vector::normalize(&axes[0])?, vector::normalize(&axes[1])?, vector::normalize(&axes[2])?];
    let tol = T::c(1e-7).max(T::c(10.0) * T::epsilon());
    if dot(&n[0], &n[1]).abs() > tol || dot(&n[1], &n[2]).abs() > tol {
        return Err(RotError::BadAxes);
    }
    Ok(n)
}
