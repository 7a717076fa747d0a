//! Attitude dynamics: Euler's equations with a torque model, and three kinematics for the seed's accuracy study.
//!
//! Conventions (CONVENTIONS.md): q_nb rotates body vectors into the inertial/reference frame n
//! (v_n = q_nb ⊗ v_b ⊗ q_nb*), ω_b is the body rate relative to n expressed in body axes, torques τ_b are
//! about the CG in body axes, inertia J_b about the CG in body axes.
//!
//! Euler's equations (seed 001 "Equation for Numerical Solutions"; the derivation's middle term is corrected in
//! docs/seed-errata.md E-13): ω̇_b = J⁻¹(τ_b − ω_b × J ω_b).
//! Quaternion kinematics with the sign-corrected stabilizing term (E-9, E-10) in its square-root-free form
//! q̇ = ½ q ⊗ (½k(1 − ‖q‖²), ω_b) (same linear rate k/2 as k(1 − ‖q‖); see `kinematics::qdot_stabilized_sq`).

use quatdyn_rot::eom::Inertia;
use quatdyn_rot::kinematics::{qdot_from_body_rate, qdot_stabilized_sq};
use quatdyn_rot::vector::{dot, mat_vec, Mat3, Vec3};
use quatdyn_rot::{Quaternion, UnitQuaternion};

use crate::error::{check_finite, DynError};
use crate::mass::MassProperties;
use crate::ode::OdeSystem;

/// A rigid body's inertia about its CG and the inverse Euler's equations need (the no_std core's
/// [`Inertia`], whose principal-axis form makes Euler's equations six multiplications).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody {
    inertia: Inertia<f64>,
}

impl RigidBody {
    /// From an inertia tensor about the CG in body axes: validated like [`MassProperties::new`], and it must be
    /// invertible (no zero principal moment).
    pub fn new(inertia_b: impl Into<Mat3<f64>>) -> Result<Self, DynError> {
        let inertia_b: Mat3<f64> = inertia_b.into();
        let mp = MassProperties::new(1.0, [0.0; 3], inertia_b)?;
        Self::from_mass_properties(&mp)
    }

    pub fn from_mass_properties(mp: &MassProperties) -> Result<Self, DynError> {
        let j = mp.inertia_cg_b();
        let m = nalgebra::Matrix3::from(j);
        let moments = mp.principal_axes().moments;
        if moments[0] <= 1e-12 * moments[2] {
            return Err(DynError::SingularInertia);
        }
        let inv = m.try_inverse().ok_or(DynError::SingularInertia)?;
        Ok(Self { inertia: Inertia::from_parts(j.0, core::array::from_fn(|i| core::array::from_fn(|k| inv[(i, k)]))) })
    }

    #[must_use]
    pub fn inertia_b(&self) -> Mat3<f64> {
        self.inertia.j_b()
    }

    /// ω̇_b = J⁻¹(τ_b − ω_b × J ω_b) (Euler's equations).
    #[inline(always)]
    #[must_use]
    pub fn omega_dot(&self, omega_b: &[f64; 3], torque_b: &[f64; 3]) -> Vec3<f64> {
        self.inertia.omega_dot(omega_b, torque_b)
    }

    /// Rotational kinetic energy ½ ω_bᵀ J ω_b (J).
    #[must_use]
    pub fn kinetic_energy(&self, omega_b: &[f64; 3]) -> f64 {
        0.5 * dot(omega_b, &mat_vec(&self.inertia.j_b(), omega_b))
    }

    /// Angular momentum J ω_b in body axes (kg·m²/s).
    #[must_use]
    pub fn momentum_b(&self, omega_b: &[f64; 3]) -> Vec3<f64> {
        mat_vec(&self.inertia.j_b(), omega_b)
    }
}

/// Torque about the CG in body axes, as a function of time and attitude state.
pub trait TorqueModel {
    fn torque_b(&mut self, t: f64, q_nb: &Quaternion<f64>, omega_b: &[f64; 3]) -> Result<Vec3<f64>, DynError>;
}

/// No torque (free rigid body).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoTorque;

impl TorqueModel for NoTorque {
    #[inline(always)]
    fn torque_b(&mut self, _: f64, _: &Quaternion<f64>, _: &[f64; 3]) -> Result<Vec3<f64>, DynError> {
        Ok(quatdyn_rot::Vec3([0.0; 3]))
    }
}

/// A constant torque fixed in body axes (e.g. a thruster pair).
#[derive(Clone, Copy, Debug)]
pub struct BodyTorque(pub Vec3<f64>);

impl TorqueModel for BodyTorque {
    #[inline(always)]
    fn torque_b(&mut self, _: f64, _: &Quaternion<f64>, _: &[f64; 3]) -> Result<Vec3<f64>, DynError> {
        Ok(self.0)
    }
}

/// A constant torque fixed in the reference frame n, rotated into body axes: τ_b = q_nb* ⊗ τ_n ⊗ q_nb
/// (seed 000's frame operator L_q*), using the normalized q.
#[derive(Clone, Copy, Debug)]
pub struct ReferenceTorque(pub Vec3<f64>);

impl TorqueModel for ReferenceTorque {
    #[inline(always)]
    fn torque_b(&mut self, _: f64, q: &Quaternion<f64>, _: &[f64; 3]) -> Result<Vec3<f64>, DynError> {
        Ok(attitude_of(q).transform_frame(self.0))
    }
}

/// Any closure (t, q_nb, ω_b) → τ_b.
pub struct TorqueFn<F>(pub F);

impl<F> TorqueModel for TorqueFn<F>
where
    F: FnMut(f64, &Quaternion<f64>, &Vec3<f64>) -> Result<Vec3<f64>, DynError>,
{
    #[inline(always)]
    fn torque_b(&mut self, t: f64, q: &Quaternion<f64>, w: &[f64; 3]) -> Result<Vec3<f64>, DynError> {
        (self.0)(t, q, &Vec3(*w))
    }
}

/// Attitude-only dynamics, state `[q_w, q_x, q_y, q_z, ω_x, ω_y, ω_z]` (q_nb scalar-first, ω_b in rad/s).
pub struct AttitudeOde<M> {
    pub body: RigidBody,
    pub torque: M,
    /// Gain k (1/s) of the stabilizing term; 0 disables it. Seed 001 uses 1.0 ("adjust for application").
    pub stabilization: f64,
}

impl<M: TorqueModel> OdeSystem<7> for AttitudeOde<M> {
    #[inline(always)]
    fn rhs(&mut self, t: f64, y: &[f64; 7]) -> Result<[f64; 7], DynError> {
        let q = Quaternion::new(y[0], y[1], y[2], y[3]);
        let w = [y[4], y[5], y[6]];
        let tau = self.torque.torque_b(t, &q, &w)?;
        // k = 0 skips the norm and its latency on every stage
        let qd = if self.stabilization == 0.0 {
            qdot_from_body_rate(&q, &w)
        } else {
            qdot_stabilized_sq(&q, &w, self.stabilization)
        };
        let wd = self.body.omega_dot(&w, &tau);
        Ok([qd.w, qd.x, qd.y, qd.z, wd[0], wd[1], wd[2]])
    }

    fn quaternion_slot(&self) -> Option<usize> {
        Some(0)
    }
}

/// Direction-cosine kinematics Ȧ = A·S(ω_b) (seed 001 "Equation for Numerical Solutions") with A = R_nb,
/// state `[A row-major (9), ω_b (3)]`. Nothing keeps A orthogonal: that is the point of the comparison.
pub struct DcmOde<M> {
    pub body: RigidBody,
    pub torque: M,
}

impl<M: TorqueModel> OdeSystem<12> for DcmOde<M> {
    fn rhs(&mut self, t: f64, y: &[f64; 12]) -> Result<[f64; 12], DynError> {
        let a: Mat3<f64> = quatdyn_rot::Mat3([[y[0], y[1], y[2]], [y[3], y[4], y[5]], [y[6], y[7], y[8]]]);
        let w = [y[9], y[10], y[11]];
        let q = UnitQuaternion::from_matrix_unchecked(&a).quaternion();
        let tau = self.torque.torque_b(t, &q, &w)?;
        let wd = self.body.omega_dot(&w, &tau);
        let s = quatdyn_rot::vector::skew(&w);
        let mut out = [0.0; 12];
        for i in 0..3 {
            for k in 0..3 {
                out[3 * i + k] = (0..3).map(|j| a[i][j] * s[j][k]).sum();
            }
        }
        out[9..12].copy_from_slice(&*wd);
        Ok(out)
    }
}

/// Yaw-pitch-roll kinematics (intrinsic Z-Y-X, q_nb = q_z(ψ) q_y(θ) q_x(φ)), state `[ψ, θ, φ, ω_b (3)]`:
/// φ̇ = p + tan θ (q sin φ + r cos φ), θ̇ = q cos φ − r sin φ, ψ̇ = (q sin φ + r cos φ)/cos θ
/// (Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed., §1.4). Singular at θ = ±90°.
pub struct EulerAngleOde<M> {
    pub body: RigidBody,
    pub torque: M,
}

impl<M: TorqueModel> OdeSystem<6> for EulerAngleOde<M> {
    fn rhs(&mut self, t: f64, y: &[f64; 6]) -> Result<[f64; 6], DynError> {
        let (psi, theta, phi) = (y[0], y[1], y[2]);
        let w = [y[3], y[4], y[5]];
        let q =
            UnitQuaternion::from_yaw_pitch_roll(psi, theta, phi).map_err(|_| DynError::StateNotFinite(t))?.quaternion();
        let tau = self.torque.torque_b(t, &q, &w)?;
        let wd = self.body.omega_dot(&w, &tau);
        let (sp, cp) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let qs_rc = w[1] * sp + w[2] * cp;
        Ok([qs_rc / ct, w[1] * cp - w[2] * sp, w[0] + st / ct * qs_rc, wd[0], wd[1], wd[2]])
    }
}

/// The rotation an integrated (slightly non-unit) quaternion stands for: q/‖q‖, the identity for q = 0.
#[inline]
#[must_use]
pub fn attitude_of(q: &Quaternion<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(q.normalize().unwrap_or(Quaternion::one()))
}

/// Checks and normalizes an initial quaternion: finite, non-zero; returns it divided by its norm.
pub fn initial_quaternion(q: [f64; 4]) -> Result<UnitQuaternion<f64>, DynError> {
    check_finite("q0", q)?;
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if n == 0.0 {
        return Err(DynError::NotUnitQuaternion(0.0));
    }
    Ok(UnitQuaternion::new_unchecked(Quaternion::new(q[0] / n, q[1] / n, q[2] / n, q[3] / n)))
}
