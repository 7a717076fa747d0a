//! The Earth a run flies over and the wind in its air.
//!
//! Frames. Round Earth (WGS-84 ellipsoid or sphere): the inertial frame i is ECEF frozen at t = 0; at time t,
//! ECEF = R_z(−ω_E t)·i. Flat Earth: i is east-north-up with its origin on the ground below the start point,
//! altitude = z_i. The air moves with the Earth plus the wind: v_air = v_i − ω_E ẑ × r_i − C_i,ned·w_ned(h).
//! Local NED at the sub-vehicle point: geodetic latitude on the ellipsoid, geocentric on the sphere (the two
//! agree there).

use quatdyn_frames::earth::{ecef_to_geodetic, geodetic_to_ecef, q_ecef_ned};
use quatdyn_frames::eci::OMEGA_EARTH_WGS84;
use quatdyn_frames::gravity::ZonalGravity;
use quatdyn_rot::vector::Vec3;
use quatdyn_rot::UnitQuaternion;

use crate::error::{bad, invalid, Field, SimError};
use quatdyn_rot::display::G;

/// The Earth model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Earth {
    /// WGS-84 ellipsoid; `gravity` None = no gravity; `rotation_rate` 0 = non-rotating (rad/s).
    Ellipsoid { gravity: Option<ZonalGravity>, rotation_rate: f64 },
    /// A sphere of `radius` (m); altitude is height above it, latitude geocentric.
    Sphere { radius: f64, gravity: Option<ZonalGravity>, rotation_rate: f64 },
    /// Flat, non-rotating, uniform gravity g (m/s², 0 allowed).
    Flat { g: f64 },
}

impl Default for Earth {
    fn default() -> Self {
        Earth::Ellipsoid { gravity: Some(ZonalGravity::j2()), rotation_rate: OMEGA_EARTH_WGS84 }
    }
}

impl Earth {
    /// Rotation rate about z_i (rad/s).
    #[must_use]
    pub fn omega(&self) -> f64 {
        match self {
            Earth::Ellipsoid { rotation_rate, .. } | Earth::Sphere { rotation_rate, .. } => *rotation_rate,
            Earth::Flat { .. } => 0.0,
        }
    }

    #[must_use]
    pub fn is_flat(&self) -> bool {
        matches!(self, Earth::Flat { .. })
    }

    /// ECEF position at time t of the inertial position r_i (flat: r_i itself).
    #[must_use]
    pub fn fixed_from_inertial(&self, t: f64, r_i: &[f64; 3]) -> Vec3<f64> {
        let th = self.omega() * t;
        if th == 0.0 {
            return Vec3(*r_i);
        }
        let (s, c) = th.sin_cos();
        Vec3([c * r_i[0] + s * r_i[1], -s * r_i[0] + c * r_i[1], r_i[2]])
    }

    #[must_use]
    pub fn inertial_from_fixed(&self, t: f64, v_e: &[f64; 3]) -> Vec3<f64> {
        let th = self.omega() * t;
        if th == 0.0 {
            return Vec3(*v_e);
        }
        let (s, c) = th.sin_cos();
        Vec3([c * v_e[0] - s * v_e[1], s * v_e[0] + c * v_e[1], v_e[2]])
    }

    /// Earth-fixed position of (lat, lon, h) (flat: the point h above the origin).
    pub fn position(&self, lat: f64, lon: f64, h: f64) -> Result<Vec3<f64>, SimError> {
        match self {
            Earth::Ellipsoid { .. } => Ok(geodetic_to_ecef(lat, lon, h)?),
            Earth::Sphere { radius, .. } => {
                let (sp, cp) = lat.sin_cos();
                let (sl, cl) = lon.sin_cos();
                Ok(Vec3([cp * cl, cp * sl, sp]) * (radius + h))
            }
            Earth::Flat { .. } => Ok(Vec3([0.0, 0.0, h])),
        }
    }

    /// (lat, lon, h) of the inertial position at t. Flat: (0, 0, z) — the run reports its start point's.
    pub fn geodetic(&self, t: f64, r_i: &[f64; 3]) -> Result<Vec3<f64>, SimError> {
        match self {
            Earth::Ellipsoid { .. } => Ok(ecef_to_geodetic(&self.fixed_from_inertial(t, r_i))?),
            Earth::Sphere { radius, .. } => {
                let r = self.fixed_from_inertial(t, r_i);
                let rho = r[0].hypot(r[1]);
                if !(rho.is_finite() && r[2].is_finite()) {
                    return Err(bad("position is not finite"));
                }
                let lon = if rho == 0.0 { 0.0 } else { r[1].atan2(r[0]) };
                Ok(Vec3([r[2].atan2(rho), lon, rho.hypot(r[2]) - radius]))
            }
            Earth::Flat { .. } => Ok(Vec3([0.0, 0.0, r_i[2]])),
        }
    }

    /// Gravitational acceleration in i (m/s²).
    pub fn gravity_i(&self, t: f64, r_i: &[f64; 3]) -> Result<Vec3<f64>, SimError> {
        match self {
            Earth::Ellipsoid { gravity: None, .. } | Earth::Sphere { gravity: None, .. } => Ok(Vec3::zero()),
            Earth::Ellipsoid { gravity: Some(g), .. } | Earth::Sphere { gravity: Some(g), .. } => {
                let a_e = g.acceleration(&self.fixed_from_inertial(t, r_i))?;
                Ok(self.inertial_from_fixed(t, &a_e))
            }
            Earth::Flat { g } => Ok(Vec3([0.0, 0.0, -g])),
        }
    }

    /// Velocity relative to the Earth's surface, in i axes: v_i − ω_E ẑ × r_i.
    #[must_use]
    pub fn v_earth_relative(&self, r_i: &[f64; 3], v_i: &[f64; 3]) -> Vec3<f64> {
        let w = self.omega();
        Vec3([v_i[0] + w * r_i[1], v_i[1] - w * r_i[0], v_i[2]])
    }

    /// Local NED → i at the sub-vehicle point (flat: ENU axes of i give NED = (y, x, −z)).
    #[must_use]
    pub fn q_i_ned(&self, t: f64, lat: f64, lon: f64) -> UnitQuaternion<f64> {
        match self {
            Earth::Ellipsoid { .. } | Earth::Sphere { .. } => {
                UnitQuaternion::about_axis(2, self.omega() * t) * q_ecef_ned(lat, lon)
            }
            Earth::Flat { .. } => {
                UnitQuaternion::from_matrix_unchecked(&[[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
            }
        }
    }
}

/// Where a line of sight from the vehicle meets the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundHit {
    /// Slant range (m).
    pub range: f64,
    /// Angle between the reversed line of sight and the ground's normal (rad).
    pub incidence: f64,
    /// (lat, lon) of the point (rad; geodetic on the ellipsoid, geocentric on the sphere; NaN on a flat Earth).
    pub lat_lon: (f64, f64),
    /// The point north and east of the point below the vehicle (m; local NED there, flat Earth: i's axes).
    pub north_east: (f64, f64),
}

impl Earth {
    /// The first point where the ray r_i + s·dir_i (s > 0, i axes at time t) meets the surface, or None:
    /// `quatdyn_frames::sensor::Spheroid::intersect` on the ellipsoid or sphere in Earth-fixed axes, the plane
    /// z_i = 0 on a flat Earth. `lat`, `lon` are the vehicle's (as from [`Earth::geodetic`]).
    pub fn ground_hit(
        &self,
        t: f64,
        r_i: &[f64; 3],
        dir_i: &[f64; 3],
        lat: f64,
        lon: f64,
    ) -> Result<Option<GroundHit>, SimError> {
        use quatdyn_frames::sensor::{Spheroid, WGS84};
        let sph = match self {
            Earth::Ellipsoid { .. } => WGS84,
            Earth::Sphere { radius, .. } => Spheroid::sphere(*radius)?,
            Earth::Flat { .. } => {
                let n = (dir_i[0] * dir_i[0] + dir_i[1] * dir_i[1] + dir_i[2] * dir_i[2]).sqrt();
                if n.is_nan() || n == 0.0 || dir_i[2] >= 0.0 || r_i[2] <= 0.0 {
                    return Ok(None);
                }
                let s = -r_i[2] / dir_i[2];
                let p = [r_i[0] + s * dir_i[0], r_i[1] + s * dir_i[1]];
                return Ok(Some(GroundHit {
                    range: s * n,
                    incidence: (-dir_i[2] / n).clamp(-1.0, 1.0).acos(),
                    lat_lon: (f64::NAN, f64::NAN),
                    north_east: (p[1] - r_i[1], p[0] - r_i[0]),
                }));
            }
        };
        let r_e = self.fixed_from_inertial(t, r_i);
        let d_e = self.fixed_from_inertial(t, dir_i);
        let Some(hit) = sph.intersect(&r_e.0, &d_e.0).ok().flatten() else {
            return Ok(None);
        };
        let p = hit.point;
        let lat_lon = match self {
            Earth::Ellipsoid { .. } => {
                let g = ecef_to_geodetic(&p.0)?;
                (g[0], g[1])
            }
            _ => (p[2].atan2(p[0].hypot(p[1])), p[1].atan2(p[0])),
        };
        let below = self.position(lat, lon, 0.0)?;
        let ned = q_ecef_ned(lat, lon).transform_frame([p[0] - below[0], p[1] - below[1], p[2] - below[2]]);
        Ok(Some(GroundHit { range: hit.range, incidence: hit.incidence, lat_lon, north_east: (ned[0], ned[1]) }))
    }
}

/// The wind: the air's velocity relative to the Earth in local NED (m/s).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Wind {
    #[default]
    Calm,
    Steady(Vec3<f64>),
    /// Linear in altitude between the given heights (strictly increasing, m), clamped outside them.
    Profile {
        altitude: Vec<f64>,
        ned: Vec<Vec3<f64>>,
    },
}

impl Wind {
    pub fn validate(&self) -> Result<(), SimError> {
        match self {
            Wind::Calm => Ok(()),
            Wind::Steady(w) if w.iter().all(|c| c.is_finite()) => Ok(()),
            Wind::Steady(_) => Err(invalid(Field::SteadyWind, "must be finite")),
            Wind::Profile { altitude, ned } => {
                if altitude.is_empty() || altitude.len() != ned.len() {
                    return Err(invalid(
                        Field::WindProfile,
                        format!(
                            "{} altitudes for {} wind vectors (north, east and down need one value per altitude)",
                            altitude.len(),
                            ned.len()
                        ),
                    ));
                }
                if altitude.iter().chain(ned.iter().flat_map(|w| w.0.iter())).any(|v| !v.is_finite()) {
                    return Err(invalid(Field::WindProfile, "has a value that is not finite"));
                }
                if let Some(i) = (1..altitude.len()).find(|&i| altitude[i] <= altitude[i - 1]) {
                    return Err(invalid(
                        Field::WindProfile,
                        format!(
                            "the altitudes must be strictly increasing: entry {i} ({} m) follows {} m",
                            G(altitude[i]),
                            G(altitude[i - 1])
                        ),
                    ));
                }
                Ok(())
            }
        }
    }

    #[must_use]
    pub fn is_calm(&self) -> bool {
        *self == Wind::Calm
    }

    /// The wind at altitude h (m), NED.
    #[must_use]
    pub fn ned_at(&self, h: f64) -> Vec3<f64> {
        match self {
            Wind::Calm => Vec3::zero(),
            Wind::Steady(w) => *w,
            Wind::Profile { altitude: x, ned } => {
                let last = x.len() - 1;
                if h <= x[0] {
                    return ned[0];
                }
                if h >= x[last] {
                    return ned[last];
                }
                let i = x.partition_point(|&xi| xi <= h).clamp(1, last);
                let w = (h - x[i - 1]) / (x[i] - x[i - 1]);
                ned[i - 1] + (ned[i] - ned[i - 1]) * w
            }
        }
    }
}
