//! quatdyn-frames: time scales, inertial and Earth-fixed frames, WGS-84 geodesy, local and radar frames,
//! orbital elements and gravity.
//!
//! Conventions (CONVENTIONS.md): SI units and radians; frame rotations are returned as the core's
//! `UnitQuaternion` q_ab mapping frame-b vectors into frame a; ECEF = ITRS (WGS-84 axes), ECI = GCRS, or the
//! launch-epoch inertial frame for simulations.
//!
//! ```
//! use quatdyn_frames::earth::{ecef_to_geodetic, geodetic_to_ecef};
//! let r = geodetic_to_ecef(0.0, 0.0, 0.0).unwrap();
//! assert_eq!(r, [6_378_137.0, 0.0, 0.0]);
//! let back = ecef_to_geodetic(&r).unwrap();
//! assert!(back[0].abs() < 1e-15 && back[2].abs() < 1e-8);
//! ```

#![warn(clippy::must_use_candidate)]

pub mod earth;
pub mod eci;
pub mod error;
pub mod gravity;
mod nut2000b;
pub mod orbit;
pub mod sensor;
pub mod time;

pub use error::FrameError;
