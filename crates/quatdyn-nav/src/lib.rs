//! quatdyn-nav: strapdown inertial navigation, "the autopilot and INU keep track of latitude, longitude,
//! altitude" (seed 001). Generic over `f32`/`f64`, `no_std`, and no step allocates.
//!
//! - [`increments`]: the IMU's Δθ and Δv per sample turned into one attitude and velocity update — Savage's
//!   N-sample coning and the matching sculling, and the exact rotation compensation of Δv;
//! - [`earth`]: WGS-84, the radii of curvature, Somigliana's normal gravity with its height correction, the
//!   Earth and transport rates, and the position quaternion q_en;
//! - [`mechanization`]: the NED (or wander-azimuth) mechanization on the position quaternion, regular at the poles
//!   and across the date line, with the vertical channel free, held or barometer-damped;
//! - [`alignment`]: coarse alignment at rest, levelling and gyrocompassing;
//! - `trajectory` (feature `std`): the inverse of the mechanization, exact increments from a segment trajectory.
//!
//! Conventions (CONVENTIONS.md): Hamilton, scalar first; `q_nb` maps body vectors into the navigation frame,
//! v_n = q_nb ⊗ v_b ⊗ q_nb*; NED; `omega_ib_b` is the body's rate relative to inertial space in body axes.
//! Formulas cite Savage, *Strapdown Analytics* (2nd ed., 2007), and Groves, *Principles of GNSS, Inertial, and
//! Multisensor Integrated Navigation Systems* (2nd ed., 2013), by equation number.

#![cfg_attr(not(feature = "std"), no_std)]

pub mod alignment;
pub mod earth;
pub mod increments;
#[cfg(feature = "std")]
pub mod ins_gnss;
pub mod mechanization;
#[cfg(feature = "std")]
pub mod trajectory;

pub use earth::Wgs84;
pub use increments::{Coning, Increment};
pub use mechanization::{Ins, NavError, NavState, Vertical};
