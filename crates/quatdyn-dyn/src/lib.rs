//! quatdyn-dyn: rigid-body dynamics on quaternions.
//!
//! - [`mass`]: mass properties, parallel-axis composition, cut-outs, principal axes, closed-form primitives and
//!   seed 001's inertia integral;
//! - [`attitude`]: Euler's equations with torque models, quaternion (stabilized), DCM and Euler-angle kinematics;
//! - [`sixdof`]: translational + rotational motion in an inertial frame with pluggable load models;
//! - [`ode`]: RK4, RKMK4 (unit quaternion by construction), DOPRI5 and DOP853 with dense output and events;
//! - [`oracle`] and [`elliptic`]: closed-form torque-free motion (axisymmetric; Jacobi for asymmetric bodies).
//!
//! Conventions are those of CONVENTIONS.md: Hamilton product, scalar-first q_nb (body → reference),
//! ω_b in body axes, SI units. Double precision throughout.
//!
//! ```
//! use quatdyn_dyn::attitude::{AttitudeOde, NoTorque, RigidBody};
//! use quatdyn_dyn::ode::{solve, Method, Options};
//! // spin at 1 rad/s about body z for π/2 s: body x̂ ends up along reference ŷ (90° about z maps x̂ to ŷ)
//! let body = RigidBody::new([[2.0, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, 4.0]]).unwrap();
//! let mut ode = AttitudeOde { body, torque: NoTorque, stabilization: 1.0 };
//! let opts = Options { method: Method::Dop853, rtol: 1e-12, atol: 1e-14, ..Options::default() };
//! let sol = solve(&mut ode, (0.0, core::f64::consts::FRAC_PI_2), [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], &opts, &mut []).unwrap();
//! let y = sol.y.last().unwrap();
//! let q = quatdyn_rot::UnitQuaternion::from_wxyz(y[0], y[1], y[2], y[3]).unwrap();
//! let x_n = q.rotate_vector([1.0, 0.0, 0.0]);
//! assert!((x_n[0]).abs() < 1e-10 && (x_n[1] - 1.0).abs() < 1e-10);
//! ```

#![warn(clippy::must_use_candidate)]

pub mod attitude;
pub mod elliptic;
pub mod error;
pub mod mass;
pub mod ode;
pub mod oracle;
pub mod sixdof;

pub use error::DynError;
pub use mass::{MassProperties, PrincipalAxes};
