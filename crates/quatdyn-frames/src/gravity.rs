//! Gravity of the Earth in ECEF: point mass and zonal harmonics J2–J4, and the apparent accelerations of a
//! rotating frame.
//!
//! U = μ/r·[1 − Σₙ Jₙ (R/r)ⁿ Pₙ(sin φ)] (Vallado, *Fundamentals of Astrodynamics*, 4th ed., eq. 8-16), and
//! a = ∇U term by term: with s = z/r, ∇(r^−(n+1) Pₙ(s)) = r^−(n+2)·[(−(n+1)Pₙ − s Pₙ′) r̂ + Pₙ′ ẑ].

use quatdyn_rot::vector::{cross, Vec3};

use crate::earth::WGS84_A;
use crate::error::{finite, FrameError};
use crate::orbit::MU_EARTH;

/// Zonal coefficients of EGM96 (Lemoine et al. 1998, NASA/TP-1998-206861), unnormalized: J2, J3, J4.
pub const EGM96_J: [f64; 3] = [1.082_626_683_553_15e-3, -2.532_656_485_33e-6, -1.619_621_591_37e-6];

/// A zonal gravity model: μ, reference radius and J2..Jn (up to J4; an empty list is the point mass).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZonalGravity {
    pub mu: f64,
    pub radius: f64,
    pub j: [f64; 3],
    pub degree: usize,
}

impl ZonalGravity {
    #[must_use]
    pub const fn point_mass() -> Self {
        Self { mu: MU_EARTH, radius: WGS84_A, j: EGM96_J, degree: 1 }
    }

    #[must_use]
    pub const fn j2() -> Self {
        Self { mu: MU_EARTH, radius: WGS84_A, j: EGM96_J, degree: 2 }
    }

    #[must_use]
    pub const fn j4() -> Self {
        Self { mu: MU_EARTH, radius: WGS84_A, j: EGM96_J, degree: 4 }
    }

    /// Gravitational acceleration (m/s²) at r in the Earth-fixed frame (z along the pole).
    pub fn acceleration(&self, r: &[f64; 3]) -> Result<Vec3<f64>, FrameError> {
        finite("position", r)?;
        let rn = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        if rn < 1.0 {
            return Err(FrameError::OutOfRange("gravity at the geocentre is undefined"));
        }
        let rhat = r.map(|c| c / rn);
        let s = rhat[2];
        let mut a = rhat.map(|c| -self.mu * c / (rn * rn));
        // Legendre P_n(s) and P_n'(s) by Bonnet's recurrence
        let (mut p_prev, mut p) = (1.0, s);
        let (mut dp_prev, mut dp) = (0.0, 1.0);
        for n in 2..=self.degree.min(4) {
            let nf = n as f64;
            let p_next = ((2.0 * nf - 1.0) * s * p - (nf - 1.0) * p_prev) / nf;
            let dp_next = dp_prev + (2.0 * nf - 1.0) * p;
            (p_prev, p, dp_prev, dp) = (p, p_next, dp, dp_next);
            let k = -self.mu * self.j[n - 2] * self.radius.powi(n as i32) / rn.powi(n as i32 + 2);
            let radial = -(nf + 1.0) * p - s * dp;
            for c in 0..3 {
                a[c] += k * radial * rhat[c];
            }
            a[2] += k * dp;
        }
        Ok(quatdyn_rot::Vec3(a))
    }

    /// The potential U (m²/s²), for energy checks.
    #[must_use]
    pub fn potential(&self, r: &[f64; 3]) -> f64 {
        let rn = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let s = r[2] / rn;
        let p = [
            1.0,
            s,
            0.5 * (3.0 * s * s - 1.0),
            0.5 * (5.0 * s.powi(3) - 3.0 * s),
            (35.0 * s.powi(4) - 30.0 * s * s + 3.0) / 8.0,
        ];
        let mut sum = 1.0;
        for (n, pn) in p.iter().enumerate().take(self.degree.min(4) + 1).skip(2) {
            sum -= self.j[n - 2] * (self.radius / rn).powi(n as i32) * pn;
        }
        self.mu / rn * sum
    }
}

/// Apparent acceleration in a frame rotating at ω (rad/s, in that frame): Coriolis −2ω × v and
/// centrifugal −ω × (ω × r).
#[must_use]
pub fn rotating_frame_acceleration(omega: &[f64; 3], r: &[f64; 3], v: &[f64; 3]) -> Vec3<f64> {
    let cor = cross(omega, v);
    let cen = cross(omega, &cross(omega, r));
    quatdyn_rot::Vec3(core::array::from_fn(|k| -2.0 * cor[k] - cen[k]))
}
