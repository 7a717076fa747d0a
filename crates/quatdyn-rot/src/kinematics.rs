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

/// One classical RK4 step (Kutta 1901; Hairer, Nørsett & Wanner, *Solving ODEs I*, Table 1.2) of
/// q̇ = ½·q ⊗ (½k·(1 − ‖q‖²), ω_b(t)) ([`qdot_stabilized_sq`]), with ω_b linear over the step from
/// `omega_b_start` to `omega_b_end` (pass the same rate twice for a constant one). q is not renormalized: the
/// gain `k` (1/s, 0 disables it) is what keeps ‖q‖ at 1, decaying ‖q‖ − 1 at the rate k/2.
///
/// ```
/// use quatdyn_rot::{kinematics::rk4_step_stabilized, Quaternion};
/// // 0.01 s at 1 rad/s about z from identity: (cos 0.005, 0, 0, sin 0.005) to RK4's local error 0.005⁵/120
/// let q = rk4_step_stabilized(&Quaternion::one(), &[0.0, 0.0, 1.0], &[0.0, 0.0, 1.0], 0.01, 1.0);
/// assert!((q.w - 0.005f64.cos()).abs() < 1e-13 && (q.z - 0.005f64.sin()).abs() < 1e-13);
/// ```
#[inline]
pub fn rk4_step_stabilized<T: Real>(
    q_nb: &Quaternion<T>,
    omega_b_start: &[T; 3],
    omega_b_end: &[T; 3],
    dt: T,
    gain: T,
) -> Quaternion<T> {
    let half = T::c(0.5);
    let mid = core::array::from_fn(|i| (omega_b_start[i] + omega_b_end[i]) * half);
    let k1 = qdot_stabilized_sq(q_nb, omega_b_start, gain);
    let k2 = qdot_stabilized_sq(&(*q_nb + k1 * (dt * half)), &mid, gain);
    let k3 = qdot_stabilized_sq(&(*q_nb + k2 * (dt * half)), &mid, gain);
    let k4 = qdot_stabilized_sq(&(*q_nb + k3 * dt), omega_b_end, gain);
    *q_nb + (k1 + (k2 + k3) * T::c(2.0) + k4) * (dt / T::c(6.0))
}
