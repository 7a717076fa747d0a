//! Attitude determination and estimation from vector measurements.
//!
//! Conventions (CONVENTIONS.md, "Attitude estimation"): the attitude is `q_nb`, body → reference frame n
//! (v_n = q_nb ⊗ v_b ⊗ q_nb*, Hamilton product); a body measurement of a reference direction r_n is
//! b = R_bn·r_n + noise. The attitude error is the body-axes rotation vector δθ_b of the right perturbation
//!
//! ```text
//! q_nb,true = q_nb,est ⊗ Exp(δθ_b),   δθ_b = Log(q_nb,est* ⊗ q_nb,true),
//! ```
//!
//! the same quantity as Markley & Crassidis's δϑ (A_true = A(δq)·A_est with A = R_bn). Covariances are of δθ_b
//! (rad²); measurement weights are inverse variances wᵢ = 1/σᵢ² (rad⁻²), σᵢ the noise per axis perpendicular to
//! the measured direction (Shuster's QUEST measurement model).
//!
//! - [`wahba`]: TRIAD, Davenport's q-method, QUEST, FOAM and the SVD solution, each with its covariance and loss.
//! - [`mekf`]: the multiplicative EKF of Lefferts, Markley & Shuster with gyro bias.

pub mod bingham;
pub mod mekf;
pub mod wahba;

use nalgebra::{Matrix3, Vector3};

/// [v×]: the matrix with [v×]·u = v × u.
#[must_use]
#[inline]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v[2], v[1], v[2], 0.0, -v[0], -v[1], v[0], 0.0)
}
