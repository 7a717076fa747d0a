//! Dual quaternions and rigid transforms SE(3).
//!
//! Conventions (CONVENTIONS.md): Hamilton quaternions stored (w, x, y, z); a dual quaternion is σ = r + ε d with
//! ε² = 0, stored real part first. A rigid transform `T_ab` maps points of frame b to frame a,
//! p_a = R_ab·p_b + t_a, and is the unit dual quaternion σ_ab = q_ab + ε ½ t_a ⊗ q_ab (t as a pure quaternion);
//! composition T_ac = T_ab ∘ T_bc is σ_ac = σ_ab ⊗ σ_bc (the right factor acts first), as for rotations.
//! The tangent space (twists, scipy's "exponential coordinates") is ξ = (φ, ρ): φ the rotation vector, ρ the
//! translation part, with Exp(φ, ρ) = (Exp(φ), J_l(φ)·ρ) (Solà, Deray & Atchuthan 2018, arXiv:1812.01537,
//! eq. 172); perturbations are right (local): T ⊕ δ = T ∘ Exp(δ), T₁ ⊖ T₂ = Log(T₂⁻¹ ∘ T₁).
//!
//! Sources: Clifford (1873) for the algebra; Kavan, Collins, Žára & O'Sullivan (2008), "Geometric skinning with
//! approximate dual quaternion blending", ACM TOG 27(4), for ScLERP and the blend (DLB); Plücker lines and screws
//! after Daniilidis (1999), "Hand-eye calibration using dual quaternions", IJRR 18(3), §3.
//!
//! ```
//! use quatdyn_rot::{RigidTransform, UnitQuaternion, Vec3};
//! // 90° about z, then 1 m along x: the point (1, 0, 0) goes to (1, 1, 0)
//! let q = UnitQuaternion::about_axis(2, core::f64::consts::FRAC_PI_2);
//! let t = RigidTransform::from_rotation_translation(q, [1.0, 0.0, 0.0]);
//! let p = t.transform_point([1.0, 0.0, 0.0]);
//! assert!((p[0] - 1.0).abs() < 1e-15 && (p[1] - 1.0).abs() < 1e-15 && p[2].abs() < 1e-15);
//! ```

use core::ops::{Add, Mul, Neg, Sub};

use crate::lie::{left_jacobian, left_jacobian_inv, right_jacobian};
use crate::vector::{cross, dot, norm, skew, Mat3, Vec3};
use crate::{Quaternion, Real, RotError, UnitQuaternion};

/// A dual number a + ε b (ε² = 0): the norm of a dual quaternion.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DualNumber<T> {
    pub re: T,
    pub du: T,
}

/// A dual quaternion σ = real + ε·dual.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DualQuaternion<T> {
    pub real: Quaternion<T>,
    pub dual: Quaternion<T>,
}

impl<T: Real> DualQuaternion<T> {
    #[must_use]
    pub const fn new(real: Quaternion<T>, dual: Quaternion<T>) -> Self {
        Self { real, dual }
    }

    /// From `[r_w, r_x, r_y, r_z, d_w, d_x, d_y, d_z]`.
    #[must_use]
    pub fn from_array(a: [T; 8]) -> Self {
        Self::new(Quaternion::new(a[0], a[1], a[2], a[3]), Quaternion::new(a[4], a[5], a[6], a[7]))
    }

    #[must_use]
    pub fn to_array(&self) -> [T; 8] {
        let (r, d) = (self.real, self.dual);
        [r.w, r.x, r.y, r.z, d.w, d.x, d.y, d.z]
    }

    #[must_use]
    pub fn zero() -> Self {
        Self::new(Quaternion::zero(), Quaternion::zero())
    }

    #[must_use]
    pub fn one() -> Self {
        Self::new(Quaternion::one(), Quaternion::zero())
    }

    /// The dual quaternion 1 + ε·x of a point x.
    #[must_use]
    pub fn point(x: impl Into<Vec3<T>>) -> Self {
        Self::new(Quaternion::one(), Quaternion::pure(x))
    }

    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.real.is_finite() && self.dual.is_finite()
    }

    /// Quaternion conjugate σ* = r* + ε d* (reverses products: (σ₁σ₂)* = σ₂*σ₁*).
    #[must_use]
    pub fn conj(self) -> Self {
        Self::new(self.real.conj(), self.dual.conj())
    }

    /// Dual conjugate σ̄ = r − ε d.
    #[must_use]
    pub fn dual_conj(self) -> Self {
        Self::new(self.real, -self.dual)
    }

    /// Both conjugates, σ̄* = r* − ε d* (the one that transforms points: σ (1 + εx) σ̄*).
    #[must_use]
    pub fn full_conj(self) -> Self {
        Self::new(self.real.conj(), -self.dual.conj())
    }

    /// The squared norm σσ* = |r|² + ε·2⟨r, d⟩, a dual number (scalar parts only).
    #[must_use]
    pub fn norm_squared(&self) -> DualNumber<T> {
        DualNumber { re: self.real.norm_squared(), du: T::c(2.0) * self.real.dot(&self.dual) }
    }

    /// The norm √(σσ*) = |r| + ε ⟨r, d⟩/|r| (|r| > 0; zero dual part at r = 0).
    #[must_use]
    pub fn norm(&self) -> DualNumber<T> {
        let re = self.real.norm();
        let du = if re > T::zero() { self.real.dot(&self.dual) / re } else { T::zero() };
        DualNumber { re, du }
    }

    /// σ⁻¹ = r⁻¹ − ε r⁻¹ d r⁻¹. Error: the real part is zero (a pure dual quaternion has no inverse).
    pub fn inverse(self) -> Result<Self, RotError> {
        let ri = self.real.inverse()?;
        Ok(Self::new(ri, -(ri * self.dual * ri)))
    }

    /// The nearest unit dual quaternion as a rigid transform: r/|r| and the dual part divided by |r| with its
    /// component along r removed (the norm's dual part set to zero). Errors: non-finite input, zero real part.
    pub fn normalize(self) -> Result<RigidTransform<T>, RotError> {
        if !self.is_finite() {
            return Err(RotError::NonFinite);
        }
        // scale by the largest real component first, element by element: a subnormal |r| has no finite reciprocal
        let r0 = self.real;
        let big = r0.w.abs().max(r0.x.abs()).max(r0.y.abs()).max(r0.z.abs());
        if big == T::zero() {
            return Err(RotError::ZeroNorm);
        }
        let each = |q: Quaternion<T>, s: T| Quaternion::new(q.w / s, q.x / s, q.y / s, q.z / s);
        let (r, d) = (each(self.real, big), each(self.dual, big));
        let n = r.norm();
        let (r, d) = (each(r, n), each(d, n));
        if !(r.is_finite() && d.is_finite()) {
            return Err(RotError::NonFinite);
        }
        let d = d - r * r.dot(&d);
        Ok(RigidTransform { dq: Self::new(r, d) })
    }

    /// Componentwise closeness of the eight numbers.
    #[must_use]
    pub fn approx_eq(&self, o: &Self, tol: T) -> bool {
        self.real.approx_eq(&o.real, tol) && self.dual.approx_eq(&o.dual, tol)
    }
}

impl<T: Real> Mul for DualQuaternion<T> {
    type Output = Self;
    /// (r₁ + εd₁)(r₂ + εd₂) = r₁r₂ + ε(r₁d₂ + d₁r₂).
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self::new(self.real * o.real, self.real * o.dual + self.dual * o.real)
    }
}

impl<T: Real> Mul<T> for DualQuaternion<T> {
    type Output = Self;
    #[inline]
    fn mul(self, s: T) -> Self {
        Self::new(self.real * s, self.dual * s)
    }
}

impl<T: Real> Add for DualQuaternion<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.real + o.real, self.dual + o.dual)
    }
}

impl<T: Real> Sub for DualQuaternion<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.real - o.real, self.dual - o.dual)
    }
}

impl<T: Real> Neg for DualQuaternion<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.real, -self.dual)
    }
}

/// A line in Plücker coordinates: unit `direction` l and `moment` m = p × l for any point p on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line<T> {
    pub direction: Vec3<T>,
    pub moment: Vec3<T>,
}

impl<T: Real> Line<T> {
    /// The line through `point` along `direction` (normalized). Error: zero or non-finite direction.
    pub fn through(point: impl Into<Vec3<T>>, direction: impl Into<Vec3<T>>) -> Result<Self, RotError> {
        let d = crate::vector::normalize(&direction.into())?;
        let p: Vec3<T> = point.into();
        if !p.iter().all(|c| c.is_finite()) {
            return Err(RotError::NonFinite);
        }
        Ok(Self { direction: d, moment: cross(&p, &d) })
    }

    /// The point of the line nearest the origin, l × m.
    #[must_use]
    pub fn closest_point_to_origin(&self) -> Vec3<T> {
        cross(&self.direction, &self.moment)
    }
}

/// The screw of a rigid transform (Chasles): a rotation by `angle` about the line (`axis`, `moment`) and a
/// translation `translation` along it. `pitch()` = translation/angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Screw<T> {
    pub axis: Vec3<T>,
    pub moment: Vec3<T>,
    pub angle: T,
    pub translation: T,
}

impl<T: Real> Screw<T> {
    /// Translation per radian of rotation; infinite for a pure translation (angle 0), NaN for the identity.
    #[must_use]
    pub fn pitch(&self) -> T {
        self.translation / self.angle
    }
}

/// A tangent vector of SE(3): rotation vector φ and translation part ρ (t = J_l(φ)·ρ). `to_array` is
/// scipy's exponential coordinates [φ, ρ].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist<T> {
    pub rotation: Vec3<T>,
    pub translation: Vec3<T>,
}

impl<T: Real> Twist<T> {
    #[must_use]
    pub fn new(rotation: impl Into<Vec3<T>>, translation: impl Into<Vec3<T>>) -> Self {
        Self { rotation: rotation.into(), translation: translation.into() }
    }

    /// From `[φx, φy, φz, ρx, ρy, ρz]`.
    #[must_use]
    pub fn from_array(a: [T; 6]) -> Self {
        Self::new([a[0], a[1], a[2]], [a[3], a[4], a[5]])
    }

    #[must_use]
    pub fn to_array(&self) -> [T; 6] {
        let (p, r) = (self.rotation, self.translation);
        [p[0], p[1], p[2], r[0], r[1], r[2]]
    }

    fn scaled(&self, s: T) -> Self {
        Self { rotation: self.rotation * s, translation: self.translation * s }
    }
}

/// A rigid transform: a unit dual quaternion (|r| = 1, ⟨r, d⟩ = 0). See the module docs for its meaning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidTransform<T> {
    dq: DualQuaternion<T>,
}

/// Largest deviation of the last row of a 4×4 transform from [0, 0, 0, 1] that is accepted: exact, as scipy's
/// `RigidTransform.from_matrix` asks.
fn last_row_ok<T: Real>(m: &[[T; 4]; 4]) -> bool {
    m[3] == [T::zero(), T::zero(), T::zero(), T::one()]
}

impl<T: Real> RigidTransform<T> {
    #[must_use]
    pub fn identity() -> Self {
        Self { dq: DualQuaternion::one() }
    }

    /// T(x) = R x + t: σ = q + ε ½ t q.
    #[must_use]
    pub fn from_rotation_translation(rotation: UnitQuaternion<T>, translation: impl Into<Vec3<T>>) -> Self {
        let q = rotation.quaternion();
        let t = Quaternion::pure(translation);
        Self { dq: DualQuaternion::new(q, t * q * T::c(0.5)) }
    }

    #[must_use]
    pub fn from_rotation(rotation: UnitQuaternion<T>) -> Self {
        Self::from_rotation_translation(rotation, Vec3::zero())
    }

    #[must_use]
    pub fn from_translation(translation: impl Into<Vec3<T>>) -> Self {
        Self::from_rotation_translation(UnitQuaternion::identity(), translation)
    }

    /// A unit dual quaternion as a transform; it must be unit to `tol` (|r| − 1 and ⟨r, d⟩) and is then
    /// renormalized. Use [`DualQuaternion::normalize`] to accept any non-degenerate one.
    pub fn from_dual_quaternion(dq: DualQuaternion<T>, tol: T) -> Result<Self, RotError> {
        if !dq.is_finite() {
            return Err(RotError::NonFinite);
        }
        let n = dq.norm_squared();
        if (n.re - T::one()).abs() > tol || n.du.abs() > tol {
            return Err(RotError::NotUnit);
        }
        dq.normalize()
    }

    /// The unit dual quaternion (real part with the sign it was built with).
    #[must_use]
    pub fn dual_quaternion(&self) -> DualQuaternion<T> {
        self.dq
    }

    #[must_use]
    pub fn rotation(&self) -> UnitQuaternion<T> {
        // the real part is unit by construction (every constructor normalizes)
        UnitQuaternion::new_unchecked(self.dq.real)
    }

    /// t = 2 d r* (vector part).
    #[must_use]
    pub fn translation(&self) -> Vec3<T> {
        (self.dq.dual * self.dq.real.conj() * T::c(2.0)).vector()
    }

    /// The same transform with the real part's scalar ≥ 0 (σ and −σ are the same transform).
    #[must_use]
    pub fn canonical(self) -> Self {
        if self.dq.real.w < T::zero() {
            Self { dq: -self.dq }
        } else {
            self
        }
    }

    /// p ↦ R p + t.
    #[must_use]
    pub fn transform_point(&self, p: impl Into<Vec3<T>>) -> Vec3<T> {
        self.rotation().rotate_vector(p) + self.translation()
    }

    /// A free vector (a direction or velocity) is only rotated: v ↦ R v.
    #[must_use]
    pub fn transform_vector(&self, v: impl Into<Vec3<T>>) -> Vec3<T> {
        self.rotation().rotate_vector(v)
    }

    /// A line: l′ = R l, m′ = R m + t × R l (the dual quaternion sandwich σ (l + εm) σ*).
    #[must_use]
    pub fn transform_line(&self, line: &Line<T>) -> Line<T> {
        let r = self.rotation();
        let l = r.rotate_vector(line.direction);
        Line { direction: l, moment: r.rotate_vector(line.moment) + cross(&self.translation(), &l) }
    }

    /// T⁻¹(x) = Rᵀ(x − t); the dual quaternion's conjugate σ*.
    #[must_use]
    pub fn inverse(self) -> Self {
        Self { dq: self.dq.conj() }
    }

    /// The 4×4 homogeneous matrix [[R, t], [0 0 0 1]] (row-major).
    #[must_use]
    pub fn to_matrix(&self) -> [[T; 4]; 4] {
        let r = self.rotation().to_matrix();
        let t = self.translation();
        let (z, o) = (T::zero(), T::one());
        [
            [r[0][0], r[0][1], r[0][2], t[0]],
            [r[1][0], r[1][1], r[1][2], t[1]],
            [r[2][0], r[2][1], r[2][2], t[2]],
            [z, z, z, o],
        ]
    }

    /// From a 4×4 homogeneous matrix with the strictness of [`UnitQuaternion::from_matrix`] for its rotation
    /// block and a last row of exactly [0, 0, 0, 1]. Errors: non-finite, [`RotError::NotRigid`],
    /// [`RotError::NotOrthogonal`], [`RotError::Reflection`].
    pub fn from_matrix(m: &[[T; 4]; 4]) -> Result<Self, RotError> {
        Self::from_matrix_with(m, |r| UnitQuaternion::from_matrix(r))
    }

    fn from_matrix_with(
        m: &[[T; 4]; 4],
        rot: impl Fn(&[[T; 3]; 3]) -> Result<UnitQuaternion<T>, RotError>,
    ) -> Result<Self, RotError> {
        if !m.iter().all(|r| r.iter().all(|v| v.is_finite())) {
            return Err(RotError::NonFinite);
        }
        if !last_row_ok(m) {
            return Err(RotError::NotRigid);
        }
        let r = [[m[0][0], m[0][1], m[0][2]], [m[1][0], m[1][1], m[1][2]], [m[2][0], m[2][1], m[2][2]]];
        Ok(Self::from_rotation_translation(rot(&r)?, [m[0][3], m[1][3], m[2][3]]))
    }

    /// The screw (Chasles' theorem): axis u and angle θ of the rotation, translation d = t·u along the axis, and
    /// the axis line through p = ½(t⊥ + cot(θ/2)·u × t) with moment m = p × u. Pure translation (θ below √ε,
    /// where the axis line would lie beyond |t|/√ε): angle 0, the axis along t through the origin (m = 0),
    /// d = |t|; the identity: axis x̂, d = 0.
    #[must_use]
    pub fn to_screw(&self) -> Screw<T> {
        let q = self.canonical().rotation().quaternion();
        let t = self.translation();
        let s = norm(&q.vector());
        let angle = T::c(2.0) * s.atan2(q.w);
        // below √ε the axis line lies beyond |t|/√ε and rebuilding from it would cost more digits than dropping the
        // rotation (< √ε rad) does: the screw of a pure translation
        if angle < T::sqrt_eps() {
            let n = norm(&t);
            let axis = if n > T::zero() { t / n } else { Vec3([T::one(), T::zero(), T::zero()]) };
            return Screw { axis, moment: Vec3::zero(), angle: T::zero(), translation: n };
        }
        let u = q.vector() / s;
        let d = dot(&t, &u);
        let t_perp = t - u * d;
        // cot(θ/2) = w/s for the canonical q (w ≥ 0): 0 at θ = π, no tangent evaluated
        let p = (t_perp + cross(&u, &t) * (q.w / s)) * T::c(0.5);
        Screw { axis: u, moment: cross(&p, &u), angle, translation: d }
    }

    /// The transform of a screw: rotation by `angle` about the line (`axis`, `moment`) and `translation` along
    /// it. The axis is normalized; the moment's part along it is ignored (p = u × m). Error: zero axis.
    pub fn from_screw(screw: &Screw<T>) -> Result<Self, RotError> {
        let u = crate::vector::normalize(&screw.axis)?;
        let p = cross(&u, &screw.moment);
        let r = UnitQuaternion::from_axis_angle(u, screw.angle)?;
        Ok(Self::from_rotation_translation(r, p - r.rotate_vector(p) + u * screw.translation))
    }

    /// Exp: se(3) → SE(3), (φ, ρ) ↦ (Exp(φ), J_l(φ)·ρ). Error: non-finite input.
    pub fn exp(xi: &Twist<T>) -> Result<Self, RotError> {
        let r = UnitQuaternion::from_rotation_vector(xi.rotation)?;
        let t = left_jacobian(&xi.rotation) * xi.translation;
        if !t.iter().all(|c| c.is_finite()) {
            return Err(RotError::NonFinite);
        }
        Ok(Self::from_rotation_translation(r, t))
    }

    /// Log: SE(3) → se(3), |φ| ≤ π, ρ = J_l(φ)⁻¹·t (finite at π).
    #[must_use]
    pub fn log(&self) -> Twist<T> {
        let phi = self.rotation().to_rotation_vector();
        Twist { rotation: phi, translation: left_jacobian_inv(&phi) * self.translation() }
    }

    /// T ⊕ δ = T ∘ Exp(δ).
    pub fn boxplus(&self, delta: &Twist<T>) -> Result<Self, RotError> {
        Ok(*self * Self::exp(delta)?)
    }

    /// T₁ ⊖ T₂ = Log(T₂⁻¹ ∘ T₁), so that T₂ ⊕ (T₁ ⊖ T₂) = T₁.
    #[must_use]
    pub fn boxminus(&self, other: &Self) -> Twist<T> {
        (other.inverse() * *self).log()
    }

    /// Tⁿ = Exp(n·Log T) for any real n (the screw motion scaled: n = ½ is halfway along it).
    pub fn powf(&self, n: T) -> Result<Self, RotError> {
        Self::exp(&self.log().scaled(n))
    }

    /// Screw linear interpolation T(s) = T₀ ∘ (T₀⁻¹ ∘ T₁)ˢ (Kavan et al. 2008): constant rates of rotation and
    /// translation along the screw, the shorter way round (the relative rotation is at most π).
    pub fn sclerp(&self, other: &Self, s: T) -> Result<Self, RotError> {
        Ok(*self * (self.inverse() * *other).powf(s)?)
    }

    /// Dual-quaternion linear blending (DLB, Kavan et al. 2008, eq. 5): Σ wᵢσᵢ with each σᵢ's sign turned to
    /// the first's hemisphere, normalized. Errors: empty input, lengths differ, negative or non-finite weights,
    /// a blend with zero real part (transforms cancelling).
    pub fn blend(transforms: &[Self], weights: &[T]) -> Result<Self, RotError> {
        if transforms.is_empty() || transforms.len() != weights.len() {
            return Err(RotError::Degenerate);
        }
        let pivot = transforms[0].dq.real;
        let mut sum = DualQuaternion::zero();
        for (t, &w) in transforms.iter().zip(weights) {
            if !w.is_finite() {
                return Err(RotError::NonFinite);
            }
            if w < T::zero() {
                return Err(RotError::Degenerate);
            }
            let s = if t.dq.real.dot(&pivot) < T::zero() { -T::one() } else { T::one() };
            sum = sum + t.dq * (w * s);
        }
        sum.normalize().map_err(|e| if e == RotError::ZeroNorm { RotError::Degenerate } else { e })
    }

    /// Componentwise closeness of the rotation (angle, rad) and translation.
    #[must_use]
    pub fn approx_eq(&self, o: &Self, tol_rad: T, tol_translation: T) -> bool {
        self.rotation().approx_eq(&o.rotation(), tol_rad)
            && norm(&(self.translation() - o.translation())) <= tol_translation
    }
}

/// The parts that need an eigen- or singular-value decomposition (nalgebra), as the rotation estimators do.
impl<T: Real + nalgebra::RealField> RigidTransform<T> {
    /// As [`from_matrix`](Self::from_matrix) with the rotation block projected onto SO(3) (nearest in the
    /// Frobenius norm, any matrix with det > 0), as scipy's `RigidTransform.from_matrix` does by default.
    pub fn from_matrix_nearest(m: &[[T; 4]; 4]) -> Result<Self, RotError> {
        Self::from_matrix_with(m, |r| UnitQuaternion::from_matrix_nearest(r))
    }

    /// The mean of rigid transforms as scipy's `RigidTransform.mean`: the mean rotation
    /// ([`UnitQuaternion::mean`], Markley et al. 2007) and the weighted mean translation. Errors as that.
    pub fn mean(transforms: &[Self], weights: Option<&[T]>) -> Result<Self, RotError> {
        if weights.is_some_and(|w| w.len() != transforms.len()) {
            return Err(RotError::Degenerate);
        }
        let weight = |i: usize| weights.map_or(T::one(), |w| w[i]);
        let r = UnitQuaternion::mean_of(transforms.iter().enumerate().map(|(i, x)| (x.rotation(), weight(i))))?;
        let mut t = Vec3::zero();
        let mut total = T::zero();
        for (i, x) in transforms.iter().enumerate() {
            t += x.translation() * weight(i);
            total += weight(i);
        }
        Ok(Self::from_rotation_translation(r, t / total))
    }
}

impl<T: Real> Mul for RigidTransform<T> {
    type Output = Self;
    /// T_ac = T_ab ∘ T_bc (the right factor acts first), renormalized against drift.
    #[inline]
    fn mul(self, o: Self) -> Self {
        let dq = self.dq * o.dq;
        // a product of unit dual quaternions is unit to rounding; a cheap first-order fix keeps long chains unit
        let n2 = dq.real.norm_squared();
        let k = (T::c(3.0) - n2) * T::c(0.5);
        let r = dq.real * k;
        let d = dq.dual * k;
        Self { dq: DualQuaternion::new(r, d - r * (r.dot(&d) / r.norm_squared())) }
    }
}

/// The 6×6 right Jacobian of Exp at ξ = (φ, ρ) in that order: Exp(ξ + δ) ≈ Exp(ξ) ∘ Exp(J_r(ξ)·δ), with
/// J_r = [[J_r(φ), 0], [Q(−ρ, −φ), J_r(φ)]] (Solà et al. 2018, eqs. 179–180, blocks reordered to (φ, ρ)).
#[must_use]
pub fn se3_right_jacobian<T: Real>(xi: &Twist<T>) -> [[T; 6]; 6] {
    let j = right_jacobian(&xi.rotation);
    blocks(&j, &q_block(&(-xi.translation), &(-xi.rotation)))
}

/// The 6×6 left Jacobian: Exp(ξ + δ) ≈ Exp(J_l(ξ)·δ) ∘ Exp(ξ); J_l = [[J_l(φ), 0], [Q(ρ, φ), J_l(φ)]].
#[must_use]
pub fn se3_left_jacobian<T: Real>(xi: &Twist<T>) -> [[T; 6]; 6] {
    let j = left_jacobian(&xi.rotation);
    blocks(&j, &q_block(&xi.translation, &xi.rotation))
}

/// [[j, 0], [q, j]] from its 3×3 blocks (the Jacobians' shape here, and the adjoint's in `group`).
pub(crate) fn blocks<T: Real>(j: &Mat3<T>, q: &Mat3<T>) -> [[T; 6]; 6] {
    let mut out = [[T::zero(); 6]; 6];
    for r in 0..3 {
        for c in 0..3 {
            out[r][c] = j[r][c];
            out[r + 3][c + 3] = j[r][c];
            out[r + 3][c] = q[r][c];
        }
    }
    out
}

/// Q(ρ, φ) of Barfoot & Furgale (2014, eq. 102) as Solà eq. 180:
/// ½ρ× + c₁(φ×ρ× + ρ×φ× + φ×ρ×φ×) + c₂(φ×²ρ× + ρ×φ×² − 3φ×ρ×φ×) + c₃(φ×ρ×φ×² + φ×²ρ×φ×), with
/// c₁ = (θ − sin θ)/θ³, c₂ = (θ²/2 + cos θ − 1)/θ⁴, c₃ = ½(c₂ + 3(θ − sin θ − θ³/6)/θ⁵) = (2θ − 3 sin θ +
/// θ cos θ)/(2θ⁵); Taylor series below
/// the cut where their cancellation would cost more than the series' truncation.
fn q_block<T: Real>(rho: &Vec3<T>, phi: &Vec3<T>) -> Mat3<T> {
    let theta = norm(phi);
    let t2 = theta * theta;
    let (c1, c2, d) = if theta < (T::epsilon() / T::c(2.5e-8)).powf(T::one() / T::c(13.0)) {
        let c1 = T::one() / T::c(6.0) - t2 / T::c(120.0) + t2 * t2 / T::c(5040.0) - t2 * t2 * t2 / T::c(362880.0)
            + t2 * t2 * t2 * t2 / T::c(39916800.0);
        let c2 = T::one() / T::c(24.0) - t2 / T::c(720.0) + t2 * t2 / T::c(40320.0) - t2 * t2 * t2 / T::c(3628800.0);
        let d =
            -T::one() / T::c(120.0) + t2 / T::c(5040.0) - t2 * t2 / T::c(362880.0) + t2 * t2 * t2 / T::c(39916800.0);
        (c1, c2, d)
    } else {
        let (s, c) = theta.sin_cos();
        let t3 = t2 * theta;
        ((theta - s) / t3, (t2 * T::c(0.5) + c - T::one()) / (t2 * t2), (theta - s - t3 / T::c(6.0)) / (t3 * t2))
    };
    let c3 = T::c(0.5) * (c2 + T::c(3.0) * d);
    let (p, r) = (skew(phi), skew(rho));
    let pr = p * r;
    let rp = r * p;
    let prp = pr * p;
    let ppr = p * pr;
    let rpp = rp * p;
    r * T::c(0.5) + (pr + rp + prp) * c1 + (ppr + rpp - prp * T::c(3.0)) * c2 + (prp * p + p * prp) * c3
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn q_block_series_and_closed_form_meet_at_the_cut() {
        let cut = (f64::EPSILON / 2.5e-8).powf(1.0 / 13.0);
        let rho = Vec3([0.3, -0.7, 1.1]);
        let dir = Vec3([0.48, 0.6, 0.64]);
        let a = q_block(&rho, &(dir * (cut * (1.0 - 1e-14))));
        let b = q_block(&rho, &(dir * (cut * (1.0 + 1e-14))));
        for r in 0..3 {
            for c in 0..3 {
                assert!((a[r][c] - b[r][c]).abs() < 1e-13, "{r}{c}: {} vs {}", a[r][c], b[r][c]);
            }
        }
    }
}
