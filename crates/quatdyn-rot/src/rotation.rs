//! Unit-quaternion rotations and their representations: matrix, axis-angle, rotation vector, MRP, Gibbs.
//!
//! Convention (CONVENTIONS.md): `q_ab` maps vectors expressed in frame b to frame a,
//! v_a = q_ab ⊗ v_b ⊗ q_ab* (seed 000's point rotation L_Q); composition q_ac = q_ab ⊗ q_bc;
//! the matrix R_ab = [`UnitQuaternion::to_matrix`] satisfies v_a = R_ab·v_b (row-major `[[T; 3]; 3]`).
//! q and −q are the same rotation; the canonical sign has w ≥ 0.

use core::ops::Mul;

use crate::quaternion::{atan2_over, sinc};
use crate::vector::{self, cross, dot, Mat3, Vec3};
use crate::{Quaternion, Real, RotError};

/// A rotation stored as a unit quaternion (invariant: ‖q‖ = 1 to rounding).
///
/// ```
/// use quatdyn_rot::UnitQuaternion;
/// use core::f64::consts::FRAC_PI_2;
/// // 90° about z maps x̂ to ŷ
/// let q_ab = UnitQuaternion::from_axis_angle([0.0, 0.0, 1.0], FRAC_PI_2).unwrap();
/// let v_a = q_ab.rotate_vector([1.0, 0.0, 0.0]);
/// assert!((v_a[0]).abs() < 1e-15 && (v_a[1] - 1.0).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct UnitQuaternion<T>(pub(crate) Quaternion<T>);

impl<T: Real> Default for UnitQuaternion<T> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<T: Real> UnitQuaternion<T> {
    #[must_use]
    pub fn identity() -> Self {
        UnitQuaternion(Quaternion::one())
    }

    /// Normalizes `q`; error for zero or non-finite input.
    pub fn new_normalize(q: Quaternion<T>) -> Result<Self, RotError> {
        Ok(UnitQuaternion(q.normalize()?))
    }

    /// From (w, x, y, z), normalizing.
    pub fn from_wxyz(w: T, x: T, y: T, z: T) -> Result<Self, RotError> {
        Self::new_normalize(Quaternion::new(w, x, y, z))
    }

    /// Trusts that `q` is unit; no check. For hot loops that keep the invariant themselves.
    #[inline(always)]
    pub const fn new_unchecked(q: Quaternion<T>) -> Self {
        UnitQuaternion(q)
    }

    #[inline(always)]
    pub fn quaternion(&self) -> Quaternion<T> {
        self.0
    }

    /// `[w, x, y, z]`.
    #[inline(always)]
    pub fn to_array(&self) -> [T; 4] {
        self.0.to_array()
    }

    #[inline(always)]
    pub fn w(&self) -> T {
        self.0.w
    }

    /// The same rotation with w ≥ 0; for w = 0 the first non-zero of (x, y, z) is made positive (scipy's rule),
    /// so that every rotation has exactly one canonical quaternion.
    pub fn canonical(self) -> Self {
        let q = self.0;
        let z = T::zero();
        let flip = q.w < z || (q.w == z && (q.x < z || (q.x == z && (q.y < z || (q.y == z && q.z < z)))));
        if flip {
            UnitQuaternion(-q)
        } else {
            self
        }
    }

    /// Inverse rotation q* (q_ba from q_ab).
    #[inline(always)]
    pub fn inverse(self) -> Self {
        UnitQuaternion(self.0.conj())
    }

    /// Rotation through `angle` (rad, right-hand rule) about `axis` (any non-zero length):
    /// q = cos(φ/2) + sin(φ/2)·u (seed 000, "Rotation of Vector using Quaternion").
    pub fn from_axis_angle(axis: impl Into<Vec3<T>>, angle: T) -> Result<Self, RotError> {
        let axis: Vec3<T> = axis.into();
        if !angle.is_finite() {
            return Err(RotError::NonFinite);
        }
        let u = vector::normalize(&axis)?;
        let (s, c) = (angle * T::c(0.5)).sin_cos();
        Ok(UnitQuaternion(Quaternion::from_parts(c, vector::scale(&u, s))))
    }

    /// Elementary rotation about basis axis 0, 1 or 2 (x, y, z); other indices are taken modulo 3.
    #[inline]
    pub fn about_axis(axis: usize, angle: T) -> Self {
        let (s, c) = (angle * T::c(0.5)).sin_cos();
        Self::about_axis_sc(axis % 3, s, c)
    }

    /// Elementary rotation from sin and cos of the half angle.
    #[inline(always)]
    pub(crate) fn about_axis_sc(axis: usize, s: T, c: T) -> Self {
        let mut v = [T::zero(); 3];
        v[axis] = s;
        UnitQuaternion(Quaternion::from_parts(c, v))
    }

    /// (unit axis, angle) with angle in [0, π]. 0° branch: at the identity the axis is x̂ by convention.
    pub fn to_axis_angle(&self) -> (Vec3<T>, T) {
        let q = self.canonical().0;
        let v = q.vector();
        let s = vector::norm(&v);
        if s == T::zero() {
            return (Vec3([T::one(), T::zero(), T::zero()]), T::zero());
        }
        (vector::scale(&v, T::one() / s), T::c(2.0) * s.atan2(q.w))
    }

    /// Rotation angle in [0, π] (the geodesic distance from the identity).
    pub fn angle(&self) -> T {
        let v = self.0.vector();
        T::c(2.0) * vector::norm(&v).atan2(self.0.w.abs())
    }

    /// From the rotation vector θ·u (rad): q = exp(θ/2·u), with sin(θ/2)/θ by Taylor series near 0.
    ///
    /// Any finite r whose length θ is finite gives its unit quaternion: where θ² overflows (|r| beyond about
    /// 1e154 in f64, 1e19 in f32) θ is taken from r scaled by its largest component. [`RotError::Overflow`] only
    /// when θ itself is beyond the type's range.
    ///
    /// ```
    /// use quatdyn_rot::{RotError, UnitQuaternion};
    /// let q = UnitQuaternion::from_rotation_vector([1e200, 0.0, 0.0]).unwrap();
    /// assert_eq!(q.to_array(), [(5e199f64).cos(), (5e199f64).sin(), 0.0, 0.0]);
    /// let e = UnitQuaternion::from_rotation_vector([1.7e308, 1.7e308, 0.0]);
    /// assert_eq!(e, Err(RotError::Overflow));
    /// ```
    pub fn from_rotation_vector(r: impl Into<Vec3<T>>) -> Result<Self, RotError> {
        let r: Vec3<T> = r.into();
        if !vector::all_finite(r) {
            return Err(RotError::NonFinite);
        }
        if vector::dot(&r, &r).is_finite() {
            return Ok(Self::exp_map(&r));
        }
        let big = r[0].abs().max(r[1].abs()).max(r[2].abs());
        let u = vector::scale(&r, T::one() / big);
        let n = vector::norm(&u);
        let theta = big * n;
        if !theta.is_finite() {
            return Err(RotError::Overflow);
        }
        let (s, c) = (theta * T::c(0.5)).sin_cos();
        Ok(UnitQuaternion(Quaternion::from_parts(c, vector::scale(&u, s / n))))
    }

    /// Exp map so(3) → SO(3), q = (cos ½θ, sin(½θ)/θ·r), on a rotation vector the caller knows is finite (no check;
    /// [`from_rotation_vector`](Self::from_rotation_vector) is the checked form).
    #[inline(always)]
    pub fn exp_map(r: &[T; 3]) -> Self {
        let half = T::c(0.5);
        let theta = vector::norm(r);
        let k = half * sinc(theta * half);
        UnitQuaternion(Quaternion::new((theta * half).cos(), r[0] * k, r[1] * k, r[2] * k))
    }

    /// The stored quaternion with w ≥ 0 (negated only when w < 0). At exactly w = 0 (the 180° branch) the sign
    /// is kept, as scipy does for MRPs.
    #[inline(always)]
    fn w_nonnegative(&self) -> Quaternion<T> {
        if self.0.w < T::zero() {
            -self.0
        } else {
            self.0
        }
    }

    /// Rotation vector θ·u with θ in [0, π] (the log map). 180° branch: ±π·u are the same rotation; the
    /// canonical quaternion picks one, as scipy does.
    pub fn to_rotation_vector(&self) -> Vec3<T> {
        let q = self.canonical().0;
        let v = q.vector();
        let s = vector::norm(&v);
        vector::scale(&v, T::c(2.0) * atan2_over(s, q.w))
    }

    /// v_a = q ⊗ v_b ⊗ q*: the point (active) rotation L_Q(v) of seed 000; for `q_ab` it maps b-coordinates
    /// to a-coordinates. Evaluated as v + w·t + q×t with t = 2 q×v (15 multiplies).
    #[inline(always)]
    pub fn rotate_vector(&self, v: impl Into<Vec3<T>>) -> Vec3<T> {
        let v: Vec3<T> = v.into();
        let q = &self.0;
        let u = [q.x, q.y, q.z];
        let t = vector::scale(&cross(&u, &v), T::c(2.0));
        let ut = cross(&u, &t);
        Vec3([v[0] + q.w * t[0] + ut[0], v[1] + q.w * t[1] + ut[1], v[2] + q.w * t[2] + ut[2]])
    }

    /// v_b = q* ⊗ v_a ⊗ q: the frame (passive) reading L_Q*(v) of seed 000 — the coordinates of a fixed vector in
    /// the frame rotated by q. For `q_ab` it maps a-coordinates to b-coordinates. Equals `inverse().rotate_vector`.
    #[inline(always)]
    pub fn transform_frame(&self, v: impl Into<Vec3<T>>) -> Vec3<T> {
        let v: Vec3<T> = v.into();
        self.inverse().rotate_vector(v)
    }

    /// Rotation matrix R with R·v = q ⊗ v ⊗ q* (seed 001 "Why are Quaternions Simpler?", A_Rot with |q| = 1):
    /// R = (w² − |v|²)I + 2(w·S(v) + v·vᵀ). The diagonal is written in that homogeneous form, w² + x² − y² − z²,
    /// not as 1 − 2(y² + z²): exact inputs such as 90° about an axis then give exact zeros, as scipy's do.
    pub fn to_matrix(&self) -> Mat3<T> {
        let Quaternion { w, x, y, z } = self.0;
        let two = T::c(2.0);
        let (ww, xx, yy, zz) = (w * w, x * x, y * y, z * z);
        let (xy, xz, yz) = (x * y, x * z, y * z);
        let (wx, wy, wz) = (w * x, w * y, w * z);
        Mat3([
            [ww + xx - yy - zz, two * (xy - wz), two * (xz + wy)],
            [two * (xy + wz), ww - xx + yy - zz, two * (yz - wx)],
            [two * (xz - wy), two * (yz + wx), ww - xx - yy + zz],
        ])
    }

    /// From a rotation matrix, checking ‖RᵀR − I‖_max ≤ 1e-6 (f64; 100 ε for f32) and det R > 0.
    pub fn from_matrix(m: &[[T; 3]; 3]) -> Result<Self, RotError> {
        Self::from_matrix_tol(m, T::c(1e-6).max(T::c(100.0) * T::epsilon()))
    }

    /// From a rotation matrix with a chosen orthogonality tolerance (max-abs entry of RᵀR − I).
    pub fn from_matrix_tol(m: &[[T; 3]; 3], tol: T) -> Result<Self, RotError> {
        if !m.iter().all(|r| vector::all_finite(r)) {
            return Err(RotError::NonFinite);
        }
        if vector::det(m) <= T::zero() {
            return Err(RotError::Reflection);
        }
        let mtm = vector::mat_mul(&vector::transpose(m), m);
        if vector::mat_max_abs_diff(&mtm, &vector::identity3()) > tol {
            return Err(RotError::NotOrthogonal);
        }
        Ok(Self::from_matrix_unchecked(m).renormalized())
    }

    /// Quaternion of a matrix assumed orthonormal with det +1, without normalizing. Pivot choice after Day (2015),
    /// "Converting a Rotation Matrix to a Quaternion": one of 4w², 4x², 4y², 4z² (each 1 + tr or 1 + 2·R_ii − tr)
    /// that is ≥ 1 is used, so there is one square root, no cancellation and no division by a small number at
    /// any angle, 180° included. The seed's tan(φ/2) route divides by sin φ and fails there (docs/seed-errata.md,
    /// E-5). The result has w ≥ 0.
    #[inline]
    pub fn from_matrix_unchecked(m: &[[T; 3]; 3]) -> Self {
        let one = T::one();
        let (t, q) = if m[2][2] < T::zero() {
            if m[0][0] > m[1][1] {
                let t = one + m[0][0] - m[1][1] - m[2][2]; // 4x²
                (t, Quaternion::new(m[2][1] - m[1][2], t, m[0][1] + m[1][0], m[0][2] + m[2][0]))
            } else {
                let t = one - m[0][0] + m[1][1] - m[2][2]; // 4y²
                (t, Quaternion::new(m[0][2] - m[2][0], m[0][1] + m[1][0], t, m[1][2] + m[2][1]))
            }
        } else if m[0][0] < -m[1][1] {
            let t = one - m[0][0] - m[1][1] + m[2][2]; // 4z²
            (t, Quaternion::new(m[1][0] - m[0][1], m[0][2] + m[2][0], m[1][2] + m[2][1], t))
        } else {
            let t = one + m[0][0] + m[1][1] + m[2][2]; // 4w²
            (t, Quaternion::new(t, m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]))
        };
        // w ≥ 0 by a sign multiply, not a branch (random data would mispredict it half the time)
        UnitQuaternion(q * (T::c(0.5) / t.sqrt()).copysign(q.w))
    }

    /// Modified Rodrigues parameters p = v/(1 + w) with the sign making w ≥ 0, so |p| ≤ 1 (angle ≤ 180°).
    pub fn to_mrp(&self) -> Vec3<T> {
        let q = self.w_nonnegative();
        vector::scale(&q.vector(), T::one() / (T::one() + q.w))
    }

    /// The MRP shadow set p_s = −p/|p|² (the same rotation through the long way, |p_s| ≥ 1).
    /// Singular at the identity (p = 0).
    pub fn to_mrp_shadow(&self) -> Result<Vec3<T>, RotError> {
        let p = self.to_mrp();
        let n2 = dot(&p, &p);
        if n2 == T::zero() {
            return Err(RotError::Singular);
        }
        Ok(vector::scale(&p, -T::one() / n2))
    }

    /// From MRPs (either set): q = ((1 − |p|²), 2p)/(1 + |p|²) (Schaub & Junkins, Analytical Mechanics of Space
    /// Systems, eq. 3.150).
    pub fn from_mrp(p: impl Into<Vec3<T>>) -> Result<Self, RotError> {
        let p: Vec3<T> = p.into();
        if !vector::all_finite(p) {
            return Err(RotError::NonFinite);
        }
        let n2 = dot(&p, &p);
        let d = T::one() / (T::one() + n2);
        let q = Quaternion::from_parts((T::one() - n2) * d, vector::scale(&p, T::c(2.0) * d));
        Ok(UnitQuaternion(q).renormalized())
    }

    /// Gibbs / classical Rodrigues vector g = v/w = tan(θ/2)·u. Singular at 180° (w = 0).
    pub fn to_gibbs(&self) -> Result<Vec3<T>, RotError> {
        let q = self.0;
        if q.w.abs() <= T::epsilon() * q.norm() {
            return Err(RotError::Singular);
        }
        Ok(vector::scale(&q.vector(), T::one() / q.w))
    }

    /// From a Gibbs vector: q = (1, g)/√(1 + |g|²).
    pub fn from_gibbs(g: impl Into<Vec3<T>>) -> Result<Self, RotError> {
        let g: Vec3<T> = g.into();
        if !vector::all_finite(g) {
            return Err(RotError::NonFinite);
        }
        Self::new_normalize(Quaternion::from_parts(T::one(), g))
    }

    /// Rescales to unit norm, removing accumulated rounding drift (no checks: the value must be finite and
    /// non-zero, which every `UnitQuaternion` built by this crate is).
    #[inline(always)]
    pub fn renormalized(self) -> Self {
        let n = self.0.norm();
        UnitQuaternion(self.0 / n)
    }

    /// The rotation from `self` to `other` expressed in self's frame: self⁻¹ ⊗ other (so self ⊗ d = other).
    pub fn rotation_to(&self, other: &Self) -> Self {
        self.inverse() * *other
    }

    /// Geodesic distance on SO(3): the angle in [0, π] of self⁻¹ ⊗ other; insensitive to the sign of either.
    pub fn angle_to(&self, other: &Self) -> T {
        self.rotation_to(other).angle()
    }

    /// Same rotation within `tol` radians (q and −q count as equal).
    pub fn approx_eq(&self, other: &Self, tol_rad: T) -> bool {
        self.angle_to(other) <= tol_rad
    }

    /// The shortest-arc rotation taking direction `from` onto direction `to` (both non-zero).
    /// 180° branch: for opposite vectors the axis is a unit vector perpendicular to `from`.
    pub fn from_two_vectors(from: impl Into<Vec3<T>>, to: impl Into<Vec3<T>>) -> Result<Self, RotError> {
        let from: Vec3<T> = from.into();
        let to: Vec3<T> = to.into();
        let a = vector::normalize(&from)?;
        let b = vector::normalize(&to)?;
        let c = dot(&a, &b);
        if c < T::c(-1.0) + T::c(8.0) * T::epsilon() {
            let axis = vector::any_perpendicular(&a);
            return Ok(UnitQuaternion(Quaternion::from_parts(T::zero(), axis)));
        }
        // q ∝ (1 + a·b, a × b): the half-way construction, |q|² = 2(1 + c); 1 + c as |a + b|²/2, which keeps its
        // relative accuracy near antiparallel vectors where 1 + c cancels
        let s = a + b;
        Self::new_normalize(Quaternion::from_parts(T::c(0.5) * dot(&s, &s), cross(&a, &b)))
    }
}

/// Composition: (q_ab ⊗ q_bc) = q_ac, applying q_bc first.
impl<T: Real> Mul for UnitQuaternion<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        UnitQuaternion(self.0 * o.0)
    }
}

impl<T: Real> From<UnitQuaternion<T>> for Quaternion<T> {
    fn from(q: UnitQuaternion<T>) -> Self {
        q.0
    }
}
