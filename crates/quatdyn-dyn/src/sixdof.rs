//! Six-degree-of-freedom rigid-body motion in an inertial frame i.
//!
//! State `[r_i (3), v_i (3), q_ib (4), ω_b (3)]`: CG position and velocity in i (m, m/s), attitude q_ib
//! (body → inertial, scalar-first), body rate relative to i in body axes (rad/s). Newton for the CG,
//! ṙ = v, v̇ = F_i/m, and Euler's equations about the CG (the lever arm of a torque runs from the CG, seed
//! errata E-15). Load models add forces and torques; later crates plug aerodynamics and Earth models in as
//! further [`LoadModel`]s without touching the integrators.

use quatdyn_rot::kinematics::qdot_stabilized_sq;
use quatdyn_rot::vector::{self, Vec3};
use quatdyn_rot::{Quaternion, UnitQuaternion};

use crate::attitude::RigidBody;
use crate::error::DynError;
use crate::ode::OdeSystem;

/// The typed view of the 6-DOF state buffer (see the module docs): the only place that knows the layout
/// `[r_i, v_i, q_ib (w, x, y, z), ω_b]`; everything else reads and writes named parts.
///
/// ```
/// use quatdyn_dyn::sixdof::RigidState;
/// use quatdyn_rot::Quaternion;
/// let s = RigidState { r_i: [1.0, 2.0, 3.0].into(), v_i: [4.0, 5.0, 6.0].into(),
///                      q_ib: Quaternion::new(1.0, 0.0, 0.0, 0.0), omega_b: [0.1, 0.2, 0.3].into() };
/// let y = s.to_array();
/// assert_eq!(y[6], 1.0); // the scalar part sits after r_i and v_i
/// assert_eq!(RigidState::from_array(&y), s);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidState {
    pub r_i: Vec3<f64>,
    pub v_i: Vec3<f64>,
    pub q_ib: Quaternion<f64>,
    pub omega_b: Vec3<f64>,
}

impl RigidState {
    /// Number of state components.
    pub const LEN: usize = 13;

    #[inline(always)]
    #[must_use]
    pub fn from_array(y: &[f64; 13]) -> Self {
        let [rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz] = *y;
        Self {
            r_i: quatdyn_rot::Vec3([rx, ry, rz]),
            v_i: quatdyn_rot::Vec3([vx, vy, vz]),
            q_ib: Quaternion::new(qw, qx, qy, qz),
            omega_b: quatdyn_rot::Vec3([wx, wy, wz]),
        }
    }

    #[inline(always)]
    #[must_use]
    pub fn to_array(&self) -> [f64; 13] {
        let ([rx, ry, rz], [vx, vy, vz], [wx, wy, wz]) = (self.r_i.0, self.v_i.0, self.omega_b.0);
        let Quaternion { w: qw, x: qx, y: qy, z: qz } = self.q_ib;
        [rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz]
    }

    /// Index of the quaternion's scalar part in the buffer.
    pub const QUATERNION_SLOT: usize = 6;

    /// The attitude as a unit quaternion (normalized: the integrated q may be off by the integrator's error).
    #[must_use]
    pub fn attitude(&self) -> UnitQuaternion<f64> {
        crate::attitude::attitude_of(&self.q_ib)
    }
}

/// Resultant force in inertial axes (N) and torque about the CG in body axes (N·m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loads {
    pub force_i: Vec3<f64>,
    pub torque_b: Vec3<f64>,
}

impl core::ops::Add for Loads {
    type Output = Loads;
    fn add(self, o: Loads) -> Loads {
        Loads { force_i: self.force_i + o.force_i, torque_b: self.torque_b + o.torque_b }
    }
}

/// A force/moment model. `mass` is the body's mass (kg) so gravity-like models can give a force.
pub trait LoadModel {
    fn loads(&mut self, t: f64, s: &RigidState, mass: f64) -> Result<Loads, DynError>;
}

/// Point-mass gravity F = −μ m r/|r|³ (Newton); no gravity-gradient torque.
#[derive(Clone, Copy, Debug)]
pub struct PointMassGravity {
    /// Gravitational parameter μ (m³/s²); Earth's is 3.986004418e14 (IERS Conventions 2010, Table 1.1).
    pub mu: f64,
}

impl LoadModel for PointMassGravity {
    #[inline(always)]
    fn loads(&mut self, t: f64, s: &RigidState, mass: f64) -> Result<Loads, DynError> {
        let r = vector::norm(&s.r_i);
        if r == 0.0 {
            return Err(DynError::Model(format!("point-mass gravity at the centre (r = 0) at t = {t}")));
        }
        let k = -self.mu * mass / (r * r * r);
        Ok(Loads { force_i: s.r_i * k, torque_b: Vec3::zero() })
    }
}

/// Uniform gravity g_i (m/s², a constant vector in i), for flat-Earth checks.
#[derive(Clone, Copy, Debug)]
pub struct UniformGravity(pub Vec3<f64>);

impl LoadModel for UniformGravity {
    fn loads(&mut self, _: f64, _: &RigidState, mass: f64) -> Result<Loads, DynError> {
        Ok(Loads { force_i: self.0 * mass, torque_b: Vec3::zero() })
    }
}

/// Constant force in body axes (rotated to inertial with the current attitude), constant force in inertial
/// axes, and constant torque in body axes.
#[derive(Clone, Copy, Debug, Default)]
pub struct ConstantLoads {
    pub force_b: Vec3<f64>,
    pub force_i: Vec3<f64>,
    pub torque_b: Vec3<f64>,
}

impl LoadModel for ConstantLoads {
    fn loads(&mut self, _: f64, s: &RigidState, _: f64) -> Result<Loads, DynError> {
        let fb_i = s.attitude().rotate_vector(self.force_b);
        Ok(Loads { force_i: fb_i + self.force_i, torque_b: self.torque_b })
    }
}

/// No loads (free flight in an inertial frame).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoLoads;

impl LoadModel for NoLoads {
    fn loads(&mut self, _: f64, _: &RigidState, _: f64) -> Result<Loads, DynError> {
        Ok(Loads::default())
    }
}

/// Any closure (t, state, mass) → loads.
pub struct LoadFn<F>(pub F);

impl<F> LoadModel for LoadFn<F>
where
    F: FnMut(f64, &RigidState, f64) -> Result<Loads, DynError>,
{
    fn loads(&mut self, t: f64, s: &RigidState, mass: f64) -> Result<Loads, DynError> {
        (self.0)(t, s, mass)
    }
}

impl<A: LoadModel, B: LoadModel> LoadModel for (A, B) {
    #[inline(always)]
    fn loads(&mut self, t: f64, s: &RigidState, mass: f64) -> Result<Loads, DynError> {
        Ok(self.0.loads(t, s, mass)? + self.1.loads(t, s, mass)?)
    }
}

impl<L: LoadModel + ?Sized> LoadModel for Box<L> {
    fn loads(&mut self, t: f64, s: &RigidState, mass: f64) -> Result<Loads, DynError> {
        (**self).loads(t, s, mass)
    }
}

impl<L: LoadModel> LoadModel for Vec<L> {
    fn loads(&mut self, t: f64, s: &RigidState, mass: f64) -> Result<Loads, DynError> {
        let mut total = Loads::default();
        for m in self.iter_mut() {
            total = total + m.loads(t, s, mass)?;
        }
        Ok(total)
    }
}

/// The 6-DOF equations of motion for a body of constant mass.
pub struct SixDofOde<L> {
    pub mass: f64,
    pub body: RigidBody,
    pub loads: L,
    /// Gain (1/s) of the quaternion stabilizing term; 0 disables it.
    pub stabilization: f64,
}

impl<L: LoadModel> SixDofOde<L> {
    pub fn new(mass: f64, body: RigidBody, loads: L, stabilization: f64) -> Result<Self, DynError> {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(DynError::NonPositiveMass(mass));
        }
        Ok(Self { mass, body, loads, stabilization })
    }
}

impl<L: LoadModel> OdeSystem<13> for SixDofOde<L> {
    #[inline(always)]
    fn rhs(&mut self, t: f64, y: &[f64; 13]) -> Result<[f64; 13], DynError> {
        let s = RigidState::from_array(y);
        let l = self.loads.loads(t, &s, self.mass)?;
        let qd = qdot_stabilized_sq(&s.q_ib, &s.omega_b, self.stabilization);
        let wd = self.body.omega_dot(&s.omega_b, &l.torque_b);
        let a = l.force_i * (1.0 / self.mass);
        Ok(RigidState { r_i: s.v_i, v_i: a, q_ib: qd, omega_b: wd }.to_array())
    }

    fn quaternion_slot(&self) -> Option<usize> {
        Some(RigidState::QUATERNION_SLOT)
    }
}
