//! SO(3) as a Lie group on unit quaternions: Exp/Log, Jacobians, ⊕/⊖.
//!
//! Right (local) perturbations: R ⊕ δ = R ⊗ Exp(δ), R₁ ⊖ R₂ = Log(R₂⁻¹ ⊗ R₁).
//! Jacobians from Solà, Deray & Atchuthan (2018), "A micro Lie theory for state estimation in robotics",
//! arXiv:1812.01537, eqs. (143)–(146):
//! J_r(φ) = I − A·S + B·S², J_l(φ) = I + A·S + B·S², J_r⁻¹ = I + ½S + C·S², J_l⁻¹ = I − ½S + C·S²,
//! with S = \[φ\]×, θ = |φ|, A = (1 − cos θ)/θ², B = (θ − sin θ)/θ³, C = 1/θ² − (1 + cos θ)/(2θ sin θ).

use crate::quaternion::sinc;
use crate::vector::{self, identity3, mat_add, mat_mul, mat_scale, skew, Mat3, Vec3};
use crate::{Real, RotError, UnitQuaternion};

/// Where the Taylor series of B and C is more accurate than the closed form: (4e7·ε)^(1/10)
/// (0.16 for f64, 1.2 for f32), balancing truncation against cancellation.
fn taylor_cut<T: Real>() -> T {
    (T::c(4e7) * T::epsilon()).powf(T::c(0.1))
}

/// (A, B, C) of the module docs for angle θ ≥ 0.
fn coefficients<T: Real>(theta: T) -> (T, T, T) {
    let h = sinc(theta * T::c(0.5));
    let a = T::c(0.5) * h * h; // (1 − cos θ)/θ² = ½ sinc²(θ/2), no cancellation
    let t2 = theta * theta;
    if theta < taylor_cut() {
        let b = T::one() / T::c(6.0) - t2 / T::c(120.0) + t2 * t2 / T::c(5040.0) - t2 * t2 * t2 / T::c(362880.0);
        let c = T::one() / T::c(12.0) + t2 / T::c(720.0) + t2 * t2 / T::c(30240.0) + t2 * t2 * t2 / T::c(1209600.0);
        (a, b, c)
    } else {
        let (s, co) = theta.sin_cos();
        let b = (theta - s) / (t2 * theta);
        let c = T::one() / t2 - (T::one() + co) / (T::c(2.0) * theta * s);
        (a, b, c)
    }
}

fn jac<T: Real>(phi: &[T; 3], k1: impl Fn(T, T, T) -> (T, T)) -> Mat3<T> {
    let theta = vector::norm(phi);
    if !(theta * theta * theta).is_finite() {
        return jac_huge(phi, k1);
    }
    let (a, b, c) = coefficients(theta);
    let (c1, c2) = k1(a, b, c);
    let s = skew(phi);
    mat_add(&mat_add(&identity3(), &mat_scale(&s, c1)), &mat_scale(&mat_mul(&s, &s), c2))
}

/// The Jacobians where θ³ (or θ² inside |φ|) overflows: on the unit axis u = φ/θ, with A·θ = (1 − cos θ)/θ and
/// B·θ² = 1 − sin θ/θ, so that J_l = I + (Aθ)[u]× + (Bθ²)[u]×² stays finite (J_l → I + [u]×², the projector's
/// negative, as θ → ∞). C belongs to the inverses, defined only for |φ| < 2π: it is not formed here.
fn jac_huge<T: Real>(phi: &[T; 3], k1: impl Fn(T, T, T) -> (T, T)) -> Mat3<T> {
    let big = phi[0].abs().max(phi[1].abs()).max(phi[2].abs());
    let v = vector::scale(phi, T::one() / big);
    let n = vector::norm(&v);
    let (theta, u) = (big * n, vector::scale(&v, T::one() / n));
    let (s, co) = theta.sin_cos();
    let (c1, c2) = k1((T::one() - co) / theta, T::one() - s / theta, T::nan());
    let su = skew(&u);
    mat_add(&mat_add(&identity3(), &mat_scale(&su, c1)), &mat_scale(&mat_mul(&su, &su), c2))
}

/// Right Jacobian J_r(φ): Exp(φ + δ) ≈ Exp(φ) ⊗ Exp(J_r(φ)·δ).
pub fn right_jacobian<T: Real>(phi: &[T; 3]) -> Mat3<T> {
    jac(phi, |a, b, _| (-a, b))
}

/// Left Jacobian J_l(φ): Exp(φ + δ) ≈ Exp(J_l(φ)·δ) ⊗ Exp(φ).
pub fn left_jacobian<T: Real>(phi: &[T; 3]) -> Mat3<T> {
    jac(phi, |a, b, _| (a, b))
}

/// J_r⁻¹(φ), finite for |φ| < 2π.
pub fn right_jacobian_inv<T: Real>(phi: &[T; 3]) -> Mat3<T> {
    jac(phi, |_, _, c| (T::c(0.5), c))
}

/// J_l⁻¹(φ), finite for |φ| < 2π.
pub fn left_jacobian_inv<T: Real>(phi: &[T; 3]) -> Mat3<T> {
    jac(phi, |_, _, c| (T::c(-0.5), c))
}

impl<T: Real> UnitQuaternion<T> {
    /// Exp: so(3) → SO(3) (same as [`Self::from_rotation_vector`]).
    pub fn exp(phi: impl Into<Vec3<T>>) -> Result<Self, RotError> {
        let phi: Vec3<T> = phi.into();
        Self::from_rotation_vector(phi)
    }

    /// Log: SO(3) → so(3), |φ| ≤ π (same as [`Self::to_rotation_vector`]).
    pub fn log(&self) -> Vec3<T> {
        self.to_rotation_vector()
    }

    /// R ⊕ δ = R ⊗ Exp(δ) (δ in the local frame of R).
    pub fn boxplus(&self, delta: impl Into<Vec3<T>>) -> Result<Self, RotError> {
        let delta: Vec3<T> = delta.into();
        Ok(*self * Self::from_rotation_vector(delta)?)
    }

    /// R₁ ⊖ R₂ = Log(R₂⁻¹ ⊗ R₁), so that R₂ ⊕ (R₁ ⊖ R₂) = R₁.
    pub fn boxminus(&self, other: &Self) -> Vec3<T> {
        other.rotation_to(self).log()
    }
}
