//! One set of Lie-group operations over SO(3) and SE(3), so that an estimator, an interpolator or a test is
//! written once for both: [`LieGroup`], implemented by [`UnitQuaternion`] (SO(3), N = 3, tangent φ) and
//! [`RigidTransform`] (SE(3), N = 6, tangent ξ = [φ, ρ], scipy's exponential-coordinate order).
//!
//! Conventions (Solà, Deray & Atchuthan 2018, "A micro Lie theory for state estimation in robotics",
//! arXiv:1812.01537): right perturbations, X ⊕ τ = X ∘ Exp(τ) (eq. 25) and Y ⊖ X = Log(X⁻¹ ∘ Y) (eq. 26); the
//! adjoint Ad_X maps a right perturbation to the left one, X ∘ Exp(τ) = Exp(Ad_X·τ) ∘ X (eqs. 29–30); the
//! Jacobians satisfy Exp(τ + δ) ≈ Exp(τ) ∘ Exp(J_r(τ)·δ) ≈ Exp(J_l(τ)·δ) ∘ Exp(τ) (eqs. 41–44), and
//! J_l(τ) = Ad_{Exp τ}·J_r(τ) (eq. 46). `tests/lie_group_laws.rs` checks every law on both groups.
//!
//! ```
//! use quatdyn_rot::{LieGroup, RigidTransform, UnitQuaternion};
//! fn halfway<G: LieGroup<f64, N>, const N: usize>(a: &G, b: &G) -> G {
//!     let d = b.boxminus(a); // b ⊖ a
//!     a.boxplus(&d.map(|x| 0.5 * x)).unwrap()
//! }
//! let q = halfway(&UnitQuaternion::identity(), &UnitQuaternion::from_rotation_vector([0.0, 0.0, 1.0]).unwrap());
//! assert!((q.to_rotation_vector()[2] - 0.5).abs() < 1e-15);
//! let t = RigidTransform::from_translation([2.0, 0.0, 0.0]);
//! assert!((halfway(&RigidTransform::identity(), &t).translation()[0] - 1.0).abs() < 1e-15);
//! ```

use crate::dual::{blocks, se3_left_jacobian, se3_right_jacobian, RigidTransform, Twist};
use crate::lie::{left_jacobian, right_jacobian};
use crate::vector::{skew, Vec3};
use crate::{Real, RotError, UnitQuaternion};

/// A matrix Lie group of dimension `N` acting on 3-D points. The tangent is `[T; N]`, its matrices `[[T; N]; N]`.
pub trait LieGroup<T: Real, const N: usize>: Copy + Sized {
    /// The identity element.
    fn identity() -> Self;
    /// self ∘ other.
    fn compose(&self, other: &Self) -> Self;
    /// self⁻¹.
    fn inverse(&self) -> Self;
    /// Exp: tangent → group. Error: a non-finite tangent.
    fn exp(tau: &[T; N]) -> Result<Self, RotError>;
    /// Log: group → tangent, rotation angle in [0, π].
    fn log(&self) -> [T; N];
    /// Ad_X, with X ∘ Exp(τ) = Exp(Ad_X·τ) ∘ X.
    fn adjoint(&self) -> [[T; N]; N];
    /// J_r(τ): Exp(τ + δ) ≈ Exp(τ) ∘ Exp(J_r(τ)·δ).
    fn right_jacobian(tau: &[T; N]) -> [[T; N]; N];
    /// J_l(τ): Exp(τ + δ) ≈ Exp(J_l(τ)·δ) ∘ Exp(τ).
    fn left_jacobian(tau: &[T; N]) -> [[T; N]; N];
    /// The group's action on a point: R·p for SO(3), R·p + t for SE(3).
    fn act(&self, p: &Vec3<T>) -> Vec3<T>;

    /// X ⊕ τ = X ∘ Exp(τ).
    fn boxplus(&self, tau: &[T; N]) -> Result<Self, RotError> {
        Ok(self.compose(&Self::exp(tau)?))
    }

    /// Y ⊖ X = Log(X⁻¹ ∘ Y), so that X ⊕ (Y ⊖ X) = Y.
    fn boxminus(&self, other: &Self) -> [T; N] {
        other.inverse().compose(self).log()
    }
}

impl<T: Real> LieGroup<T, 3> for UnitQuaternion<T> {
    fn identity() -> Self {
        UnitQuaternion::identity()
    }

    fn compose(&self, other: &Self) -> Self {
        *self * *other
    }

    fn inverse(&self) -> Self {
        UnitQuaternion::inverse(*self)
    }

    fn exp(tau: &[T; 3]) -> Result<Self, RotError> {
        UnitQuaternion::from_rotation_vector(*tau)
    }

    fn log(&self) -> [T; 3] {
        self.to_rotation_vector().into()
    }

    /// Ad_R = R (Solà eq. 140).
    fn adjoint(&self) -> [[T; 3]; 3] {
        self.to_matrix().into()
    }

    fn right_jacobian(tau: &[T; 3]) -> [[T; 3]; 3] {
        right_jacobian(tau).into()
    }

    fn left_jacobian(tau: &[T; 3]) -> [[T; 3]; 3] {
        left_jacobian(tau).into()
    }

    fn act(&self, p: &Vec3<T>) -> Vec3<T> {
        self.rotate_vector(*p)
    }
}

impl<T: Real> LieGroup<T, 6> for RigidTransform<T> {
    fn identity() -> Self {
        RigidTransform::identity()
    }

    fn compose(&self, other: &Self) -> Self {
        *self * *other
    }

    fn inverse(&self) -> Self {
        RigidTransform::inverse(*self)
    }

    fn exp(tau: &[T; 6]) -> Result<Self, RotError> {
        RigidTransform::exp(&Twist::from_array(*tau))
    }

    fn log(&self) -> [T; 6] {
        RigidTransform::log(self).to_array()
    }

    /// Ad_(R, t) = [[R, 0], [t×·R, R]] in the (φ, ρ) order (Solà eq. 174, blocks reordered).
    fn adjoint(&self) -> [[T; 6]; 6] {
        let r = self.rotation().to_matrix();
        blocks(&r, &(skew(&self.translation()) * r))
    }

    fn right_jacobian(tau: &[T; 6]) -> [[T; 6]; 6] {
        se3_right_jacobian(&Twist::from_array(*tau))
    }

    fn left_jacobian(tau: &[T; 6]) -> [[T; 6]; 6] {
        se3_left_jacobian(&Twist::from_array(*tau))
    }

    fn act(&self, p: &Vec3<T>) -> Vec3<T> {
        self.transform_point(*p)
    }
}
