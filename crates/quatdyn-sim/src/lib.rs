//! quatdyn-sim: seed 001's re-entry cone study as an analysis tool.
//!
//! - [`atmosphere`]: U.S. Standard Atmosphere 1976 to 1000 km, exponential atmosphere;
//! - [`aero`]: modified-Newtonian sphere-cone aerodynamics with shadowing, rotation (pitch damping) and base;
//! - [`coefficients`]: any rigid vehicle's aerodynamics from constant or tabulated coefficients;
//! - [`vehicle`]: vehicles from geometry (tapered heat shield, base, radar-fuze window, components), presets,
//!   or a rigid body given by its mass properties;
//! - [`environment`]: the Earth models (WGS-84, sphere, flat) and the wind;
//! - [`entry`]: the 6-DOF entry run on quatdyn-dyn's integrators, with impact/time/Mach stops and output table;
//! - [`summary`]: the study's figures of merit (peak deceleration, α envelope, pitch frequency, trim);
//! - [`scenario`]: TOML scenarios with explicit units: schema, build, resolve, write, parameters by key;
//! - [`montecarlo`]: a scenario resolved once, runs with replaced values and their figures of merit (Monte Carlo);
//! - [`sampling`]: each run's unit uniforms, numpy's `SeedSequence` and PCG64 bit for bit.
//!
//! Conventions (CONVENTIONS.md): body axes x_b forward (out of the nose), origin at the nose tip; q_ib
//! scalar-first Hamilton, body → inertial; SI units.
//!
//! ```
//! use quatdyn_sim::vehicle::preset;
//! let v = preset("warhead").unwrap().build().unwrap();
//! // the warhead moves the CG forward of the empty shell's
//! let e = preset("empty").unwrap().build().unwrap();
//! assert!(v.mass.cg_b()[0] > e.mass.cg_b()[0]);
//! ```

#![warn(clippy::must_use_candidate)]

pub mod aero;
pub mod atmosphere;
pub mod coefficients;
pub mod entry;
pub mod environment;
pub mod error;
pub mod montecarlo;
pub mod sampling;
pub mod scenario;
pub mod summary;
pub mod table;
pub mod units;
pub mod vehicle;
#[rustfmt::skip]
#[allow(clippy::excessive_precision)]
mod ussa76_upper;

pub use error::SimError;
