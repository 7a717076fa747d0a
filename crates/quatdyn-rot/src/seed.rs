//! Seed 001's aerospace-sequence slides, reproduced exactly under the names of what they really compute.
//!
//! Angles: roll φ about x, pitch γ about y, yaw ψ about z (the seed's letters). What each slide describes is
//! worked out in docs/seed-errata.md (E-4 … E-8); in short, the explicit quaternion and matrix slides are the
//! intrinsic "XYZ" rotation q_x(φ) ⊗ q_y(γ) ⊗ q_z(ψ), which with Beard's clockwise (negative) angles is the
//! frame rotation navigation → body, q_bn = conj(q_z(ψ) ⊗ q_y(γ) ⊗ q_x(φ)).

use crate::vector::Mat3;
use crate::{Quaternion, Real, RotError, UnitQuaternion};

/// The slide "Quaternion from Euler Angles", term by term: equals q_x(φ) ⊗ q_y(γ) ⊗ q_z(ψ) = intrinsic "XYZ".
pub fn quaternion_from_euler_slide<T: Real>(roll: T, pitch: T, yaw: T) -> Quaternion<T> {
    let h = T::c(0.5);
    let (sf, cf) = (roll * h).sin_cos();
    let (sg, cg) = (pitch * h).sin_cos();
    let (sp, cp) = (yaw * h).sin_cos();
    Quaternion::new(
        cf * cg * cp - sf * sg * sp,
        sf * cg * cp + cf * sg * sp,
        cf * sg * cp - sf * cg * sp,
        sf * sg * cp + cf * cg * sp,
    )
}

/// The slide "Rotation Matrix and The Euler Angles": A = A_Roll·A_Pitch·A_Yaw, as printed.
pub fn matrix_from_euler_slide<T: Real>(roll: T, pitch: T, yaw: T) -> Mat3<T> {
    let (sf, cf) = roll.sin_cos();
    let (sg, cg) = pitch.sin_cos();
    let (sp, cp) = yaw.sin_cos();
    Mat3([
        [cg * cp, -cg * sp, sg],
        [sf * sg * cp + cf * sp, -sf * sg * sp + cf * cp, -sf * cg],
        [-cf * sg * cp + sf * sp, cf * sg * sp + sf * cp, cf * cg],
    ])
}

/// (roll, pitch, yaw) from that matrix with the yaw line corrected: ψ = atan2(−A₁₂, A₁₁)
/// (the slide's atan2(A₁₂, A₁₁) returns −ψ, erratum E-6). 1-based A_ij as on the slide.
pub fn euler_from_matrix_slide<T: Real>(a: &[[T; 3]; 3]) -> (T, T, T) {
    let yaw = (-a[0][1]).atan2(a[0][0]);
    let pitch = a[0][2].atan2(a[0][0].hypot(a[0][1]));
    let roll = (-a[1][2]).atan2(a[2][2]);
    (roll, pitch, yaw)
}

/// The slide "Euler Angles from Quaternion" with its 1-based q₁..q₄ read as 0-based q₀..q₃ (erratum E-7):
/// sin γ = 2(q₀q₂ + q₁q₃), cos γ sin ψ = 2(q₀q₃ − q₁q₂), cos γ cos ψ = q₀² + q₁² − q₂² − q₃²; then roll by the
/// "Full Ambiguity Range" slides — from (q₀, q₁) or, with the q₂→q₃ typo fixed (E-8), from (q₂, q₃), using the
/// pair whose determinant 1 ± cos γ cos ψ is larger. Valid away from |γ| = 90°.
pub fn euler_from_quaternion_slide<T: Real>(q: &Quaternion<T>) -> (T, T, T) {
    let two = T::c(2.0);
    let pitch = (two * (q.w * q.y + q.x * q.z)).max(-T::one()).min(T::one()).asin();
    let yaw = (two * (q.w * q.z - q.x * q.y)).atan2(q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z);
    let h = T::c(0.5);
    let (sg, cg) = (pitch * h).sin_cos();
    let (sp, cp) = (yaw * h).sin_cos();
    let cc = pitch.cos() * yaw.cos();
    let half_roll = if cc >= T::zero() {
        (-(sg * sp) * q.w + cg * cp * q.x).atan2(cg * cp * q.w + sg * sp * q.x)
    } else {
        (-(cg * sp) * q.y + sg * cp * q.z).atan2(sg * cp * q.y + cg * sp * q.z)
    };
    let mut roll = two * half_roll;
    if roll > T::PI() {
        roll = roll - two * T::PI();
    } else if roll <= -T::PI() {
        roll = roll + two * T::PI();
    }
    (roll, pitch, yaw)
}

/// The slides "Quaternion from Rotation Matrix", corrected (E-5): the axis from Asym{A} = sin φ·S(u), cos φ from
/// the trace, then q = cos(φ/2) + sin(φ/2)·u via t = tan(φ/4) — the slide builds (1 − z²)/(1 + z²) + 2z/(1 + z²)·u
/// from z = tan(φ/2), which is cos φ + sin φ·u, a rotation through 2φ. Singular at φ = 0 and φ = π (sin φ = 0);
/// use [`UnitQuaternion::from_matrix`] in practice.
pub fn quaternion_from_matrix_slide<T: Real>(a: &[[T; 3]; 3]) -> Result<UnitQuaternion<T>, RotError> {
    let h = T::c(0.5);
    let asv = [(a[2][1] - a[1][2]) * h, (a[0][2] - a[2][0]) * h, (a[1][0] - a[0][1]) * h];
    let sin_phi = (asv[0] * asv[0] + asv[1] * asv[1] + asv[2] * asv[2]).sqrt();
    let cos_phi = (a[0][0] + a[1][1] + a[2][2] - T::one()) * h;
    if sin_phi <= T::sqrt_eps() {
        return Err(RotError::Singular);
    }
    let u = [asv[0] / sin_phi, asv[1] / sin_phi, asv[2] / sin_phi];
    let phi = sin_phi.atan2(cos_phi);
    let t = (phi * T::c(0.25)).tan();
    let d = T::one() + t * t;
    let s = T::c(2.0) * t / d;
    UnitQuaternion::new_normalize(Quaternion::new((T::one() - t * t) / d, u[0] * s, u[1] * s, u[2] * s))
}
