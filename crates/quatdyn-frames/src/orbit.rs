//! Classical orbital elements ↔ Cartesian state, with seed 001's orbital-element sequence: the orbit frame
//! (x̂ towards the body, ẑ along the angular momentum) is rotated into the inertial frame by intrinsic z-x-z
//! (Ω, i, u), u = ω + ν the argument of latitude (seed errata E-14; `UnitQuaternion::from_orbit_angles`).
//!
//! Elliptic (0 ≤ e < 1, a > 0) and hyperbolic (e > 1, a < 0) orbits; parabolic e = 1 is refused (a is infinite).
//! Singular elements (Vallado, *Fundamentals of Astrodynamics*, 4th ed., Algorithm 9): for a circular orbit
//! (e < 1e-11) ω is set to 0 and ν is the argument of latitude; for an equatorial orbit (i < 1e-11 or within
//! 1e-11 of π) Ω is set to 0 and ω is the longitude of periapsis; both flags are returned.

use quatdyn_rot::vector::{cross, dot, norm, Vec3};
use quatdyn_rot::UnitQuaternion;

use crate::error::{finite, FrameError};

/// Earth's gravitational parameter (m³/s², IERS Conventions 2010 Table 1.1, TT-compatible).
pub const MU_EARTH: f64 = 3.986_004_418e14;

/// Classical elements: semi-major axis a (m; negative for hyperbolic orbits), eccentricity e, inclination i,
/// right ascension of the ascending node Ω, argument of periapsis ω, true anomaly ν (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Elements {
    pub a: f64,
    pub e: f64,
    pub i: f64,
    pub raan: f64,
    pub argp: f64,
    pub nu: f64,
}

/// Elements recovered from a state, with the singular cases flagged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateElements {
    pub elements: Elements,
    /// semi-latus rectum p = h²/μ (m), defined for every orbit
    pub p: f64,
    pub circular: bool,
    pub equatorial: bool,
}

const SINGULAR: f64 = 1e-11;

/// Position and velocity (m, m/s) in the inertial frame from elements.
pub fn elements_to_state(el: &Elements, mu: f64) -> Result<(Vec3<f64>, Vec3<f64>), FrameError> {
    finite("orbital elements", [el.a, el.e, el.i, el.raan, el.argp, el.nu, mu])?;
    if mu <= 0.0 || el.e < 0.0 || (el.e - 1.0).abs() < 1e-12 {
        return Err(FrameError::OutOfRange("need mu > 0, e >= 0 and e != 1 (parabolic orbits are not supported)"));
    }
    if (el.e < 1.0) != (el.a > 0.0) {
        return Err(FrameError::OutOfRange("a must be positive for e < 1 and negative for e > 1"));
    }
    let p = el.a * (1.0 - el.e * el.e);
    let den = 1.0 + el.e * el.nu.cos();
    if den <= 0.0 {
        return Err(FrameError::OutOfRange("true anomaly beyond the asymptote of the hyperbola"));
    }
    let r = p / den;
    let k = (mu / p).sqrt();
    let q = UnitQuaternion::from_orbit_angles(el.raan, el.i, el.argp + el.nu)
        .map_err(|_| FrameError::NonFinite("angles"))?;
    Ok((q.rotate_vector([r, 0.0, 0.0]), q.rotate_vector([k * el.e * el.nu.sin(), k * den, 0.0])))
}

fn angle(a: &[f64; 3], b: &[f64; 3], axis: &[f64; 3]) -> f64 {
    // signed angle from a to b about `axis`, in [0, 2π)
    dot(&cross(a, b), axis).atan2(dot(a, b)).rem_euclid(core::f64::consts::TAU)
}

/// Elements from position and velocity (Vallado Algorithm 9 with atan2 angles; singular cases as in the module
/// docs). A rectilinear state (r ∥ v, zero angular momentum) is refused.
pub fn state_to_elements(r: &[f64; 3], v: &[f64; 3], mu: f64) -> Result<StateElements, FrameError> {
    finite("state", [r[0], r[1], r[2], v[0], v[1], v[2], mu])?;
    let rn = norm(r);
    let h = cross(r, v);
    let hn = norm(&h);
    if rn == 0.0 || mu <= 0.0 || hn <= 1e-12 * rn * norm(v) {
        return Err(FrameError::Singular("zero angular momentum (rectilinear motion) or r = 0"));
    }
    let hhat = h.map(|c| c / hn);
    let v2 = dot(v, v);
    let rv = dot(r, v);
    let evec: Vec3<f64> = quatdyn_rot::Vec3(core::array::from_fn(|k| ((v2 - mu / rn) * r[k] - rv * v[k]) / mu));
    let e = norm(&evec);
    let energy = 0.5 * v2 - mu / rn;
    if (e - 1.0).abs() < 1e-12 {
        return Err(FrameError::Singular("parabolic orbit (e = 1): a is infinite"));
    }
    let a = -mu / (2.0 * energy);
    let p = hn * hn / mu;
    let i = h[0].hypot(h[1]).atan2(h[2]);
    let node = [-h[1], h[0], 0.0];
    let nn = norm(&node);
    let equatorial = i < SINGULAR || (core::f64::consts::PI - i) < SINGULAR;
    let circular = e < SINGULAR;
    let (raan, nhat) = if equatorial {
        (0.0, [1.0, 0.0, 0.0])
    } else {
        (node[1].atan2(node[0]).rem_euclid(core::f64::consts::TAU), node.map(|c| c / nn))
    };
    let (argp, nu) =
        if circular { (0.0, angle(&nhat, r, &hhat)) } else { (angle(&nhat, &evec, &hhat), angle(&evec, r, &hhat)) };
    Ok(StateElements { elements: Elements { a, e, i, raan, argp, nu }, p, circular, equatorial })
}

type Residual = fn(f64, f64, f64) -> f64;
type Slope = fn(f64, f64) -> f64;

/// Eccentric (e < 1) or hyperbolic (e > 1) anomaly from the mean anomaly: Newton's method on
/// E − e sin E = M or e sinh H − H = M, safeguarded by bisection on a bracket, to 4ε relative.
pub fn solve_kepler(mean_anomaly: f64, e: f64) -> Result<f64, FrameError> {
    finite("Kepler inputs", [mean_anomaly, e])?;
    if e < 0.0 || (e - 1.0).abs() < 1e-12 {
        return Err(FrameError::OutOfRange("eccentricity must be >= 0 and != 1"));
    }
    let (f, df): (Residual, Slope);
    let (mut lo, mut hi, mut x);
    if e < 1.0 {
        let m = (mean_anomaly + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU) - core::f64::consts::PI;
        f = |x, e, m| x - e * x.sin() - m;
        df = |x, e| 1.0 - e * x.cos();
        lo = m - e;
        hi = m + e;
        x = m + e * m.sin(); // inside the bracket [m − e, m + e]
        let turns = mean_anomaly - m;
        let r = newton(f, df, e, m, &mut lo, &mut hi, &mut x)?;
        return Ok(r + turns);
    }
    let m = mean_anomaly;
    f = |x, e, m| e * x.sinh() - x - m;
    df = |x, e| e * x.cosh() - 1.0;
    let bound = (2.0 * m.abs() / e + 1.0).asinh() + 1.0;
    lo = -bound;
    hi = bound;
    x = (m / e).asinh();
    newton(f, df, e, m, &mut lo, &mut hi, &mut x)
}

fn newton(f: Residual, df: Slope, e: f64, m: f64, lo: &mut f64, hi: &mut f64, x: &mut f64) -> Result<f64, FrameError> {
    for _ in 0..200 {
        let fx = f(*x, e, m);
        if fx == 0.0 {
            return Ok(*x);
        }
        if fx < 0.0 {
            *lo = *x;
        } else {
            *hi = *x;
        }
        let step = fx / df(*x, e);
        let mut next = *x - step;
        if !(next > *lo && next < *hi && next.is_finite()) {
            next = 0.5 * (*lo + *hi);
        }
        if (next - *x).abs() <= 4.0 * f64::EPSILON * x.abs().max(1.0) {
            return Ok(next);
        }
        *x = next;
    }
    Err(FrameError::NoConvergence)
}

/// True anomaly from the mean anomaly.
pub fn mean_to_true_anomaly(mean_anomaly: f64, e: f64) -> Result<f64, FrameError> {
    let x = solve_kepler(mean_anomaly, e)?;
    Ok(if e < 1.0 {
        2.0 * ((1.0 + e).sqrt() * (0.5 * x).sin()).atan2((1.0 - e).sqrt() * (0.5 * x).cos())
    } else {
        2.0 * (((e + 1.0) / (e - 1.0)).sqrt() * (0.5 * x).tanh()).atan()
    })
}

/// Mean anomaly from the true anomaly.
pub fn true_to_mean_anomaly(nu: f64, e: f64) -> Result<f64, FrameError> {
    finite("anomaly", [nu, e])?;
    if e < 1.0 {
        let ecc = 2.0 * ((1.0 - e).sqrt() * (0.5 * nu).sin()).atan2((1.0 + e).sqrt() * (0.5 * nu).cos());
        Ok(ecc - e * ecc.sin())
    } else if e > 1.0 {
        let hyp = 2.0 * (((e - 1.0) / (e + 1.0)).sqrt() * (0.5 * nu).tan()).atanh();
        Ok(e * hyp.sinh() - hyp)
    } else {
        Err(FrameError::OutOfRange("eccentricity must be != 1"))
    }
}
