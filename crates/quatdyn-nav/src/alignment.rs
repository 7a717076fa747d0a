//! Coarse alignment at rest: levelling from the mean specific force and gyrocompassing from the mean body rate
//! (Groves 2013, §5.6.2; Titterton & Weston 2004, §10.2.1).
//!
//! At rest the accelerometers read f_b = C_bn (0, 0, −g) and the gyros ω_b = C_bn ω_ie^n, with
//! ω_ie^n = Ω (cos φ, 0, −sin φ). So the navigation axes in body coordinates are down_b = −f_b/|f_b|,
//! east_b = down_b × ω_b / |down_b × ω_b| (the Earth rate's north component, crossed with down, points east) and
//! north_b = east_b × down_b, and C_nb has these as its rows. An east gyro bias ε_E tilts the horizontal rate by
//! atan(ε_E/(Ω cos φ)): the heading error of gyrocompassing, which grows toward the poles, where the method
//! fails (|down_b × ω_b| → 0).
//!
//! ```
//! use quatdyn_nav::alignment::coarse_align;
//! let (lat, omega, g) = (0.8f64, 7.292115e-5, 9.8);
//! // body axes = NED: f_b = (0, 0, −g), ω_b = ω_ie^n
//! let q = coarse_align(&[0.0, 0.0, -g], &[omega * lat.cos(), 0.0, -omega * lat.sin()]).unwrap();
//! assert!(q.angle() < 1e-12);
//! ```

use quatdyn_rot::vector::{cross, norm};
use quatdyn_rot::{Real, RotError, UnitQuaternion};

/// q_nb from the mean specific force `f_b` (m/s²) and the mean rate `omega_b` (rad/s) of a body at rest.
/// Errors: non-finite input, no gravity, or no horizontal Earth rate (at a pole, or ω_b along f_b).
pub fn coarse_align<T: Real>(f_b: &[T; 3], omega_b: &[T; 3]) -> Result<UnitQuaternion<T>, RotError> {
    if !f_b.iter().chain(omega_b.iter()).all(|v| v.is_finite()) {
        return Err(RotError::NonFinite);
    }
    let nf = norm(f_b);
    if nf <= T::zero() {
        return Err(RotError::ZeroNorm);
    }
    let down = [-f_b[0] / nf, -f_b[1] / nf, -f_b[2] / nf];
    let e = cross(&down, omega_b);
    let ne = norm(&e.0);
    if ne <= T::epsilon() * norm(omega_b) || ne == T::zero() {
        return Err(RotError::ZeroNorm);
    }
    let east = [e[0] / ne, e[1] / ne, e[2] / ne];
    let north = cross(&east, &down).0;
    // C_nb's rows are north_b, east_b, down_b
    Ok(UnitQuaternion::from_matrix_unchecked(&[north, east, down]))
}
