//! # quatdyn-rot — the rotation core of quatdyn
//!
//! `no_std` quaternion algebra and rotation representations, generic over `f32` and `f64`.
//!
//! Conventions (written once in CONVENTIONS.md at the repository root):
//! - Hamilton product, ij = k; storage (w, x, y, z), scalar first.
//! - `q_ab` maps vectors in frame b to frame a: v_a = q_ab ⊗ v_b ⊗ q_ab* ([`UnitQuaternion::rotate_vector`],
//!   seed 000's point rotation L_Q); the frame reading L_Q*(v) = q* ⊗ v ⊗ q is
//!   [`UnitQuaternion::transform_frame`].
//! - Composition q_ac = q_ab ⊗ q_bc. Matrices are row-major with v_a = R_ab·v_b.
//! - Euler sequences as scipy: `"ZYX"` intrinsic, `"xyz"` extrinsic.
//!
//! ```
//! use quatdyn_rot::UnitQuaternion;
//! // 90° about z maps x̂ to ŷ
//! let q = UnitQuaternion::from_rotation_vector([0.0, 0.0, core::f64::consts::FRAC_PI_2]).unwrap();
//! let v = q.rotate_vector([1.0, 0.0, 0.0]);
//! assert!(v[0].abs() < 1e-15 && (v[1] - 1.0).abs() < 1e-15 && v[2].abs() < 1e-15);
//! ```
#![warn(clippy::must_use_candidate)]
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod branchless;
mod convert;
pub mod display;
pub mod dual;
pub mod eom;
mod error;
mod estimate;
mod euler;
mod group;
mod interp;
pub mod kinematics;
pub mod lie;
mod quaternion;
#[cfg(feature = "rand")]
mod random;
mod real;
mod rotation;
pub mod seed;
pub mod vector;

pub use dual::{DualNumber, DualQuaternion, Line, RigidTransform, Screw, Twist};
pub use error::RotError;
pub use estimate::Alignment;
pub use euler::{EulerAngles, EulerSequence};
pub use group::LieGroup;
pub use quaternion::Quaternion;
pub use real::Real;
pub use rotation::UnitQuaternion;
pub use vector::{Mat3, Vec3};
