//! Quaternion kinematics for q_nb (body → navigation/reference frame), seed 001 "Time Derivative of the
//! Rotation Quaternion": ω_b = 2·q*⊗q̇, hence q̇ = ½·q ⊗ ω_b. The seed's "Equation for Numerical Solutions"
//! prints q̇ = ½·q*·ω_b, which contradicts this (docs/seed-errata.md, E-9).

use crate::vector::Vec3;
use crate::{Quaternion, Real, RotError, UnitQuaternion};

/// q̇ = ½·q ⊗ (0, ω_b) with ω_b the body rate expressed in body axes (Kuipers 1999, eq. 11.21).
#[inline]
pub fn qdot_from_body_rate<T: Real>(q_nb: &Quaternion<T>, omega_b: &[T; 3]) -> Quaternion<T> {
    (*q_nb * Quaternion::pure(*omega_b)) * T::c(0.5)
}

/// q̇ = ½·(0, ω_n) ⊗ q with the same angular velocity expressed in the navigation frame.
#[inline]
pub fn qdot_from_nav_rate<T: Real>(q_nb: &Quaternion<T>, omega_n: &[T; 3]) -> Quaternion<T> {
    (Quaternion::pure(*omega_n) * *q_nb) * T::c(0.5)
}

/// ω_b = 2·vec(q⁻¹ ⊗ q̇) (seed 001; q⁻¹ = q*/N(q) so a slightly non-unit q is handled).
pub fn body_rate_from_qdot<T: Real>(q_nb: &Quaternion<T>, qdot: &Quaternion<T>) -> Result<Vec3<T>, RotError> {
    let p = q_nb.inverse()? * *qdot;
    Ok(Vec3([p.x * T::c(2.0), p.y * T::c(2.0), p.z * T::c(2.0)]))
}

/// ω_n = 2·vec(q̇ ⊗ q⁻¹).
pub fn nav_rate_from_qdot<T: Real>(q_nb: &Quaternion<T>, qdot: &Quaternion<T>) -> Result<Vec3<T>, RotError> {
    let p = *qdot * q_nb.inverse()?;
    Ok(Vec3([p.x * T::c(2.0), p.y * T::c(2.0), p.z * T::c(2.0)]))
}

/// q̇ with the seed's normalization term, sign corrected: q̇ = ½·q ⊗ (k·(1 − |q|), ω_b).
///
/// Then d|q|/dt = ½·k·|q|·(1 − |q|): |q| → 1 logistically, |q| − 1 decaying as e^(−k t/2) near 1.
/// The seed's qstab = k·(|q| − 1) drives |q| away from 1 (docs/seed-errata.md, E-10). `gain` = 0 disables it.
#[inline]
pub fn qdot_stabilized<T: Real>(q_nb: &Quaternion<T>, omega_b: &[T; 3], gain: T) -> Quaternion<T> {
    let s = gain * (T::one() - q_nb.norm());
    (*q_nb * Quaternion::from_parts(s, *omega_b)) * T::c(0.5)
}

/// The square-root-free form used by the integrators: q̇ = ½·q ⊗ (½k·(1 − ‖q‖²), ω_b).
///
/// Then d‖q‖²/dt = ½k·‖q‖²·(1 − ‖q‖²): ‖q‖² follows the logistic law exactly, with the same linear rate as
/// [`qdot_stabilized`] near ‖q‖ = 1 (both give d(‖q‖ − 1)/dt ≈ −½k(‖q‖ − 1)) but no square root on the
/// critical path of every stage. `gain` = 0 disables it.
#[inline(always)]
pub fn qdot_stabilized_sq<T: Real>(q_nb: &Quaternion<T>, omega_b: &[T; 3], gain: T) -> Quaternion<T> {
    let s = T::c(0.5) * gain * (T::one() - q_nb.norm_squared());
    (*q_nb * Quaternion::from_parts(s, *omega_b)) * T::c(0.5)
}

/// Exact propagation over `dt` at constant body rate: q(t + dt) = q ⊗ exp(½·ω_b·dt).
#[inline]
pub fn step_constant_rate<T: Real>(q_nb: &UnitQuaternion<T>, omega_b: &[T; 3], dt: T) -> UnitQuaternion<T> {
    let r = [omega_b[0] * dt, omega_b[1] * dt, omega_b[2] * dt];
    *q_nb * UnitQuaternion::exp_map(&r)
}
