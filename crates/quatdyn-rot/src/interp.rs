//! Interpolation between rotations: slerp (Shoemake 1985), nlerp, and squad (Shoemake 1987).
//!
//! All take the short path (the sign of the second quaternion is chosen so q₀·q₁ ≥ 0).

use crate::quaternion::{atan2_over, sinc};
use crate::{Quaternion, Real, UnitQuaternion};

/// Vector part of log q for a unit q (half the rotation vector, sign as stored). 180° branch: axis x̂.
fn log_unit<T: Real>(q: Quaternion<T>) -> Quaternion<T> {
    let v = q.vector();
    let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if s == T::zero() && q.w < T::zero() {
        return Quaternion::new(T::zero(), T::PI(), T::zero(), T::zero());
    }
    Quaternion::pure(crate::vector::scale(&v, atan2_over(s, q.w)))
}

impl<T: Real> UnitQuaternion<T> {
    /// Spherical linear interpolation q(t) = q₀ ⊗ (q₀* ⊗ q₁)ᵗ, evaluated as
    /// [sin((1−t)Ω)·q₀ + sin(tΩ)·q₁]/sin Ω with Ω = 2·atan2(|q₁ − q₀|, |q₁ + q₀|) (accurate for tiny Ω) and
    /// the sin ratios written with sinc so Ω → 0 is exact. Ω ≤ π/2 on the short path, so 180° separations
    /// (Ω = π/2) are regular. t outside [0, 1] extrapolates at the same constant rate.
    pub fn slerp(&self, other: &Self, t: T) -> Self {
        let q0 = self.quaternion();
        // short path by a sign multiply rather than a branch
        let q1 = other.quaternion() * T::one().copysign(q0.dot(&other.quaternion()));
        // a = |q1 − q0| = 2 sin(Ω/2) and b = |q1 + q0| = 2 cos(Ω/2) = √(4 − a²) for unit q's: Ω without the loss of
        // acos near 1; then sin Ω = a·b/2 and cos Ω = 1 − a²/2
        let a2 = (q1 - q0).norm_squared();
        let a = a2.sqrt();
        let b = (T::c(4.0) - a2).sqrt();
        let omega = T::c(2.0) * a.atan2(b);
        let (k0, k1) = if omega < T::epsilon().sqrt().sqrt() {
            // 0° branch: sin(xΩ)/sin Ω = x·sinc(xΩ)/sinc(Ω)
            let s = T::one() - t;
            let so = sinc(omega);
            (s * sinc(s * omega) / so, t * sinc(t * omega) / so)
        } else {
            // sin((1 − t)Ω) = sin Ω cos tΩ − cos Ω sin tΩ: one sin_cos instead of two sines
            let (st, ct) = (t * omega).sin_cos();
            let k1 = st * T::c(2.0) / (a * b);
            (ct - (T::one() - a2 * T::c(0.5)) * k1, k1)
        };
        UnitQuaternion::new_unchecked(q0 * k0 + q1 * k1)
    }

    /// Normalized linear interpolation: normalize((1 − t)·q₀ + t·q₁) on the short path. Not constant-rate;
    /// cheaper than slerp. At exactly 180° and t = ½ the sum is zero; the 180° branch returns slerp there.
    pub fn nlerp(&self, other: &Self, t: T) -> Self {
        let q0 = self.quaternion();
        let mut q1 = other.quaternion();
        if q0.dot(&q1) < T::zero() {
            q1 = -q1;
        }
        let q = q0 * (T::one() - t) + q1 * t;
        match q.normalize() {
            Ok(u) if q.norm() > T::sqrt_eps() => UnitQuaternion::new_unchecked(u),
            _ => self.slerp(other, t),
        }
    }

    /// Squad control point s_i = q_i ⊗ exp(−(log(q_i⁻¹ q_{i+1}) + log(q_i⁻¹ q_{i−1}))/4)
    /// (Shoemake 1987; Dam, Koch & Lillholm 1998, eq. 6.22) for the key `self` between `prev` and `next`.
    /// The keys are first brought to the hemisphere of `self`.
    pub fn squad_control_point(&self, prev: &Self, next: &Self) -> Self {
        let q = self.quaternion();
        let hemi = |p: &Self| {
            let p = p.quaternion();
            if q.dot(&p) < T::zero() {
                -p
            } else {
                p
            }
        };
        let qi = q.conj();
        let a = log_unit(qi * hemi(next));
        let b = log_unit(qi * hemi(prev));
        let e = ((a + b) * T::c(-0.25)).exp();
        UnitQuaternion::new_unchecked(q * e).renormalized()
    }

    /// Spherical cubic (squad) between keys `self` = q_i and `next` = q_{i+1} with control points s_i, s_{i+1}:
    /// squad = slerp(slerp(q_i, q_{i+1}, t), slerp(s_i, s_{i+1}, t), 2t(1 − t)).
    pub fn squad(&self, next: &Self, s_i: &Self, s_next: &Self, t: T) -> Self {
        let a = self.slerp(next, t);
        let b = s_i.slerp(s_next, t);
        a.slerp(&b, T::c(2.0) * t * (T::one() - t))
    }
}
