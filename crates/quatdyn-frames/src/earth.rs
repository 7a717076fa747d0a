//! WGS-84 geodesy and local frames: geodetic ↔ ECEF, ENU and NED at a site, azimuth–elevation–range, and the
//! radar face frame of seed 001.
//!
//! Angles in rad, lengths in m. ENU: x east, y north, z up; NED: x north, y east, z down; azimuth clockwise from
//! north, elevation above the local horizontal (the ellipsoid's tangent plane), as in pymap3d.

use quatdyn_rot::vector::{dot, norm, Vec3};
use quatdyn_rot::UnitQuaternion;

use crate::error::{finite, FrameError};

/// WGS-84 semi-major axis a (m) and flattening f (NIMA TR8350.2, 3rd ed., Table 3.1).
pub const WGS84_A: f64 = 6_378_137.0;
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
pub const WGS84_E2: f64 = WGS84_F * (2.0 - WGS84_F);
/// a(1 − e²): the deepest height whose geodetic coordinates are unique (6335.439 km).
pub const MIN_HEIGHT: f64 = WGS84_A * (1.0 - WGS84_E2);
/// The farthest point (m, per ECEF component or height) given geodetic coordinates: 1e15 m, 6700 au.
pub const MAX_DISTANCE: f64 = 1e15;

/// Geodetic (lat φ, lon λ, height h above the ellipsoid) → ECEF: (N + h)cos φ cos λ, (N + h)cos φ sin λ,
/// (N(1 − e²) + h) sin φ with N = a/√(1 − e² sin²φ).
pub fn geodetic_to_ecef(lat: f64, lon: f64, h: f64) -> Result<Vec3<f64>, FrameError> {
    finite("geodetic coordinates", [lat, lon, h])?;
    if lat.abs() > core::f64::consts::FRAC_PI_2 * (1.0 + 1e-15) {
        return Err(FrameError::OutOfRange("latitude must be within ±90°"));
    }
    // below −a(1 − e²), the smallest (meridional, equatorial) radius of curvature, the normal through the point
    // has crossed the evolute: another (φ, λ, h) names the same point, so the inverse cannot give these back
    if h < -MIN_HEIGHT {
        return Err(FrameError::OutOfRange(
            "height below -6335.4 km (-a(1 - e²), the smallest radius of curvature): not a unique geodetic point",
        ));
    }
    if h > MAX_DISTANCE {
        return Err(FrameError::OutOfRange("height above 1e15 m: no geodetic coordinates there"));
    }
    let (sp, cp) = lat.sin_cos();
    let (sl, cl) = lon.sin_cos();
    let n = WGS84_A / (1.0 - WGS84_E2 * sp * sp).sqrt();
    Ok(quatdyn_rot::Vec3([(n + h) * cp * cl, (n + h) * cp * sl, (n * (1.0 - WGS84_E2) + h) * sp]))
}

/// ECEF → geodetic (lat, lon, h) in closed form (Vermeille 2004, J. Geodesy 78, 94–95): exact, no iteration,
/// valid everywhere outside the ellipsoid's evolute, i.e. farther than ≈ 43 km (e²a) from the geocentre;
/// nearer points are refused. Longitude by the half-angle form 2·atan2(y, x + ρ) (π on the −x axis);
/// on the polar axis λ = 0.
pub fn ecef_to_geodetic(r: &[f64; 3]) -> Result<Vec3<f64>, FrameError> {
    finite("ECEF position", r)?;
    // the squares below overflow near 1e154 m (1e308 m gave NaN); a bound far beyond any use keeps them finite
    if r.iter().any(|c| c.abs() > MAX_DISTANCE) {
        return Err(FrameError::OutOfRange("ECEF position beyond 1e15 m: no geodetic coordinates there"));
    }
    let [x, y, z] = *r;
    let a2 = WGS84_A * WGS84_A;
    let e4 = WGS84_E2 * WGS84_E2;
    let rho2 = x * x + y * y;
    let p = rho2 / a2;
    let q = (1.0 - WGS84_E2) / a2 * z * z;
    let rr = (p + q - e4) / 6.0;
    if rr <= 0.0 {
        return Err(FrameError::OutOfRange("point within ~43 km of the geocentre (inside the evolute)"));
    }
    let s = e4 * p * q / (4.0 * rr * rr * rr);
    let t = (1.0 + s + (s * (2.0 + s)).sqrt()).cbrt();
    let u = rr * (1.0 + t + 1.0 / t);
    let v = (u * u + e4 * q).sqrt();
    let w = WGS84_E2 * (u + v - q) / (2.0 * v);
    let k = (u + v + w * w).sqrt() - w;
    let rho = rho2.sqrt();
    let d = k * rho / (k + WGS84_E2);
    let dz = (d * d + z * z).sqrt();
    let lat = 2.0 * z.atan2(d + dz);
    let h = (k + WGS84_E2 - 1.0) / k * dz;
    let lon = if rho == 0.0 {
        0.0
    } else if x >= 0.0 {
        2.0 * y.atan2(x + rho)
    } else {
        y.atan2(x)
    };
    Ok(quatdyn_rot::Vec3([lat, lon, h]))
}

/// q_ecef_enu: ENU vectors at (lat, lon) → ECEF vectors; the columns of its matrix are east, north, up.
#[must_use]
pub fn q_ecef_enu(lat: f64, lon: f64) -> UnitQuaternion<f64> {
    // R = R_z(λ + 90°)·R_x(90° − φ) as vector rotations (intrinsic "ZX")
    let qz = UnitQuaternion::about_axis(2, lon + core::f64::consts::FRAC_PI_2);
    let qx = UnitQuaternion::about_axis(0, core::f64::consts::FRAC_PI_2 - lat);
    qz * qx
}

/// q_ecef_ned: NED vectors → ECEF vectors (= q_ecef_enu ⊗ q_enu_ned, q_enu_ned the 180° turn about (1,1,0)/√2).
#[must_use]
pub fn q_ecef_ned(lat: f64, lon: f64) -> UnitQuaternion<f64> {
    let h = core::f64::consts::FRAC_1_SQRT_2;
    let q_enu_ned = UnitQuaternion::from_wxyz(0.0, h, h, 0.0).unwrap_or(UnitQuaternion::identity());
    q_ecef_enu(lat, lon) * q_enu_ned
}

/// A local site: its ECEF origin and ENU attitude, precomputed for many conversions.
#[derive(Clone, Copy, Debug)]
pub struct Site {
    pub origin_ecef: Vec3<f64>,
    pub q_ecef_enu: UnitQuaternion<f64>,
}

impl Site {
    pub fn new(lat: f64, lon: f64, h: f64) -> Result<Self, FrameError> {
        Ok(Self { origin_ecef: geodetic_to_ecef(lat, lon, h)?, q_ecef_enu: q_ecef_enu(lat, lon) })
    }

    #[must_use]
    pub fn ecef_to_enu(&self, r: &[f64; 3]) -> Vec3<f64> {
        let d = [r[0] - self.origin_ecef[0], r[1] - self.origin_ecef[1], r[2] - self.origin_ecef[2]];
        self.ecef_to_enu_vector(&d)
    }

    /// A free vector (a velocity, a direction) from ECEF to ENU axes: rotation only.
    #[must_use]
    pub fn ecef_to_enu_vector(&self, v: &[f64; 3]) -> Vec3<f64> {
        self.q_ecef_enu.transform_frame(*v)
    }

    #[must_use]
    pub fn enu_to_ecef(&self, enu: &[f64; 3]) -> Vec3<f64> {
        let d = self.q_ecef_enu.rotate_vector(*enu);
        quatdyn_rot::Vec3([d[0] + self.origin_ecef[0], d[1] + self.origin_ecef[1], d[2] + self.origin_ecef[2]])
    }
}

/// ENU → (azimuth clockwise from north in [0, 2π), elevation, slant range).
#[must_use]
pub fn enu_to_aer(enu: &[f64; 3]) -> Vec3<f64> {
    let [e, n, u] = *enu;
    let horiz = e.hypot(n);
    quatdyn_rot::Vec3([e.atan2(n).rem_euclid(core::f64::consts::TAU), u.atan2(horiz), norm(enu)])
}

/// (azimuth, elevation, range) → ENU.
#[must_use]
pub fn aer_to_enu(aer: &[f64; 3]) -> Vec3<f64> {
    let [az, el, r] = *aer;
    let (se, ce) = el.sin_cos();
    let (sa, ca) = az.sin_cos();
    quatdyn_rot::Vec3([r * ce * sa, r * ce * ca, r * se])
}

/// Seed 001's radar face frame: origin at the antenna, X horizontal to the left looking out, Y up along the face,
/// Z out of the face along the radar axis (X = Y × Z). The boresight points at `azimuth` (clockwise from north)
/// and `tilt` (elevation of the boresight, the face leaning back by it): in ENU
/// Z = (sin A cos T, cos A cos T, sin T), Y = (−sin A sin T, −cos A sin T, cos T), X = (−cos A, sin A, 0).
#[derive(Clone, Copy, Debug)]
pub struct RadarFace {
    /// radar-face vectors → ENU vectors
    pub q_enu_radar: UnitQuaternion<f64>,
}

/// A radar measurement: range R, direction cosines of the line of sight on X and Y, range rate and the
/// direction-cosine rates (zero when no velocity was given).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadarMeasurement {
    pub range: f64,
    pub u_left: f64,
    pub u_up: f64,
    pub range_rate: f64,
    pub u_left_rate: f64,
    pub u_up_rate: f64,
}

impl RadarFace {
    pub fn new(azimuth: f64, tilt: f64) -> Result<Self, FrameError> {
        finite("radar azimuth/tilt", [azimuth, tilt])?;
        if tilt.abs() >= core::f64::consts::FRAC_PI_2 {
            return Err(FrameError::OutOfRange("radar tilt must be within (−90°, 90°)"));
        }
        let (sa, ca) = azimuth.sin_cos();
        let (st, ct) = tilt.sin_cos();
        let x = [-ca, sa, 0.0];
        let y = [-sa * st, -ca * st, ct];
        let z = [sa * ct, ca * ct, st];
        let m = [[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]];
        Ok(Self { q_enu_radar: UnitQuaternion::from_matrix_unchecked(&m).renormalized() })
    }

    /// From a target position (and velocity) in the radar's ENU frame.
    pub fn measure(&self, r_enu: &[f64; 3], v_enu: &[f64; 3]) -> Result<RadarMeasurement, FrameError> {
        finite("target state", [r_enu[0], r_enu[1], r_enu[2], v_enu[0], v_enu[1], v_enu[2]])?;
        let r = self.q_enu_radar.transform_frame(*r_enu);
        let v = self.q_enu_radar.transform_frame(*v_enu);
        let range = norm(&r);
        if range == 0.0 {
            return Err(FrameError::OutOfRange("target at the antenna: direction cosines undefined"));
        }
        let rdot = dot(&r, &v) / range;
        let u = [r[0] / range, r[1] / range];
        // d(x/R)/dt = (ẋ − u·Ṙ)/R
        Ok(RadarMeasurement {
            range,
            u_left: u[0],
            u_up: u[1],
            range_rate: rdot,
            u_left_rate: (v[0] - u[0] * rdot) / range,
            u_up_rate: (v[1] - u[1] * rdot) / range,
        })
    }

    /// Inverse of [`measure`](Self::measure): position and velocity in ENU from (R, u, v, Ṙ, u̇, v̇), the target
    /// in front of the face (w = √(1 − u² − v²) > 0). u² + v² > 1 is refused.
    pub fn unmeasure(&self, m: &RadarMeasurement) -> Result<(Vec3<f64>, Vec3<f64>), FrameError> {
        let (u, v) = (m.u_left, m.u_up);
        finite("radar measurement", [m.range, u, v, m.range_rate, m.u_left_rate, m.u_up_rate])?;
        let w2 = 1.0 - u * u - v * v;
        if w2 < 0.0 || m.range < 0.0 {
            return Err(FrameError::OutOfRange("direction cosines need u² + v² ≤ 1 and range ≥ 0"));
        }
        let w = w2.sqrt();
        let los = [u, v, w];
        // ẇ = −(u u̇ + v v̇)/w (unit line of sight); at w = 0 the rate is taken as 0
        let wdot = if w > 0.0 { -(u * m.u_left_rate + v * m.u_up_rate) / w } else { 0.0 };
        let r = los.map(|c| c * m.range);
        let vel = [
            m.range_rate * u + m.range * m.u_left_rate,
            m.range_rate * v + m.range * m.u_up_rate,
            m.range_rate * w + m.range * wdot,
        ];
        Ok((self.q_enu_radar.rotate_vector(r), self.q_enu_radar.rotate_vector(vel)))
    }
}
