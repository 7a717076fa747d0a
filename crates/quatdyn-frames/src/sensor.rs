//! What a sensor sees: a sensor frame s mounted on the body by `q_bs` (v_b = q_bs ⊗ v_s ⊗ q_bs*), boresight
//! +z_s, a field of view (a cone about the boresight, or a rectangle of half-angles about x_s and y_s); the
//! intersection of a line of sight with an ellipsoid of revolution (WGS-84 or a sphere), the incidence angle
//! there, and the limb — the visible horizon — from a point outside it.
//!
//! Lengths in m, angles in rad, ECEF axes for positions and directions unless a name says otherwise.

use quatdyn_rot::vector::{cross, dot, norm, normalize, Vec3};
use quatdyn_rot::UnitQuaternion;

use crate::earth::{WGS84_A, WGS84_F};
use crate::error::FrameError;

/// An ellipsoid of revolution about z: equatorial radius `a`, polar `b` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spheroid {
    pub a: f64,
    pub b: f64,
}

/// WGS-84 (NIMA TR8350.2).
pub const WGS84: Spheroid = Spheroid { a: WGS84_A, b: WGS84_A * (1.0 - WGS84_F) };

/// Where a line of sight meets the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Intercept {
    /// The point on the surface (ECEF, m).
    pub point: Vec3<f64>,
    /// Distance from the origin of the ray (m).
    pub range: f64,
    /// Angle between the reversed line of sight and the surface's outward normal there (rad; 0 = straight down).
    pub incidence: f64,
    /// Geodetic latitude of the point on this spheroid (rad): the elevation of its normal above the equator, so
    /// on a sphere the geocentric latitude. Any size of body; exact on the surface (no iteration).
    pub latitude: f64,
    /// Longitude of the point (rad), east of the x axis.
    pub longitude: f64,
}

impl Spheroid {
    /// A sphere of radius r.
    pub fn sphere(r: f64) -> Result<Self, FrameError> {
        Spheroid::new(r, r)
    }

    pub fn new(a: f64, b: f64) -> Result<Self, FrameError> {
        if !(a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0) {
            return Err(FrameError::OutOfRange("spheroid radii must be positive and finite"));
        }
        Ok(Spheroid { a, b })
    }

    fn scaled(&self, v: &[f64; 3]) -> [f64; 3] {
        [v[0] / self.a, v[1] / self.a, v[2] / self.b]
    }

    /// The outward unit normal at a surface point: ∇(x²/a² + y²/a² + z²/b²) normalized (the geodetic vertical).
    #[must_use]
    pub fn normal(&self, p: &[f64; 3]) -> Vec3<f64> {
        let g = [p[0] / (self.a * self.a), p[1] / (self.a * self.a), p[2] / (self.b * self.b)];
        normalize(&g).unwrap_or(Vec3([0.0, 0.0, 1.0]))
    }

    /// The first point where the ray origin + t·dir (t > 0, dir any non-zero length) meets the surface, or None
    /// when it misses or points away. In coordinates scaled to the unit sphere the ray solves
    /// |o' + t d'|² = 1; the near root is taken as C/(−B + √(B² − AC)), which does not cancel when B < 0.
    /// An origin on or inside the surface is an error.
    pub fn intersect(&self, origin: &[f64; 3], dir: &[f64; 3]) -> Result<Option<Intercept>, FrameError> {
        if !origin.iter().chain(dir.iter()).all(|x| x.is_finite()) {
            return Err(FrameError::NonFinite("ray"));
        }
        let u = normalize(dir).map_err(|_| FrameError::OutOfRange("the line of sight has zero length"))?;
        let (o, d) = (self.scaled(origin), self.scaled(&u));
        let (a, b, c) = (dot(&d, &d), dot(&o, &d), dot(&o, &o) - 1.0);
        if c <= 0.0 {
            return Err(FrameError::OutOfRange("the ray starts on or inside the surface"));
        }
        let disc = b * b - a * c;
        if b >= 0.0 || disc < 0.0 {
            return Ok(None);
        }
        let t = c / (-b + disc.sqrt());
        let p = [origin[0] + t * u[0], origin[1] + t * u[1], origin[2] + t * u[2]];
        let n = self.normal(&p);
        let back = [-u[0], -u[1], -u[2]];
        // atan2(|n × d|, n·d): exact at nadir, where arccos of a dot product near 1 errs by √ε
        let incidence = norm(&cross(&n.0, &back)).atan2(dot(&n.0, &back));
        let latitude = n[2].atan2(n[0].hypot(n[1]));
        let longitude = p[1].atan2(p[0]);
        Ok(Some(Intercept { point: Vec3(p), range: t, incidence, latitude, longitude }))
    }

    /// `n` points of the limb seen from `origin` (outside): where the lines of sight graze the surface. In the
    /// coordinates scaled to the unit sphere they are the circle p'·o' = 1, |p'| = 1 (centre o'/|o'|², radius
    /// √(1 − 1/|o'|²)); the scaling is affine, so tangency carries back.
    pub fn limb(&self, origin: &[f64; 3], n: usize) -> Result<Vec<Vec3<f64>>, FrameError> {
        if !origin.iter().all(|x| x.is_finite()) {
            return Err(FrameError::NonFinite("origin"));
        }
        let o = self.scaled(origin);
        let r2 = dot(&o, &o);
        if r2 <= 1.0 {
            return Err(FrameError::OutOfRange("the limb is seen only from outside the surface"));
        }
        let axis = normalize(&o).map_err(|_| FrameError::OutOfRange("origin"))?;
        let helper = if axis[2].abs() < 0.9 { [0.0, 0.0, 1.0] } else { [1.0, 0.0, 0.0] };
        let e1 = normalize(&cross(&helper, &axis)).map_err(|_| FrameError::OutOfRange("origin"))?;
        let e2 = cross(&axis, &e1);
        let (centre, rho) = (1.0 / r2.sqrt(), (1.0 - 1.0 / r2).sqrt());
        Ok((0..n)
            .map(|k| {
                let th = 2.0 * core::f64::consts::PI * k as f64 / n as f64;
                let (s, c) = th.sin_cos();
                let p: [f64; 3] = core::array::from_fn(|i| axis[i] * centre + rho * (c * e1[i] + s * e2[i]));
                Vec3([p[0] * self.a, p[1] * self.a, p[2] * self.b])
            })
            .collect())
    }
}

/// A field of view about the boresight +z_s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FieldOfView {
    /// Directions within `half_angle` of the boresight.
    Cone { half_angle: f64 },
    /// |atan2(x_s, z_s)| ≤ `half_x` and |atan2(y_s, z_s)| ≤ `half_y`, z_s > 0 (a rectangular detector).
    Rectangle { half_x: f64, half_y: f64 },
}

/// A sensor mounted on a body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensor {
    /// Sensor → body (v_b = q_bs ⊗ v_s ⊗ q_bs*).
    pub q_bs: UnitQuaternion<f64>,
    pub fov: FieldOfView,
}

/// A direction's angles in the sensor frame: off the boresight (rad, [0, π]) and the clock angle about it from
/// +x_s toward +y_s (rad, (−π, π]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Look {
    pub off_boresight: f64,
    pub clock: f64,
    /// The unit direction in sensor axes.
    pub direction_s: Vec3<f64>,
}

impl Sensor {
    pub fn new(q_bs: UnitQuaternion<f64>, fov: FieldOfView) -> Result<Self, FrameError> {
        let ok = match fov {
            FieldOfView::Cone { half_angle } => half_angle > 0.0 && half_angle <= core::f64::consts::PI,
            FieldOfView::Rectangle { half_x, half_y } => {
                half_x > 0.0
                    && half_y > 0.0
                    && half_x < core::f64::consts::FRAC_PI_2
                    && half_y < core::f64::consts::FRAC_PI_2
            }
        };
        if !ok {
            return Err(FrameError::OutOfRange(
                "field of view: a cone's half-angle in (0, π], a rectangle's half-angles in (0, π/2)",
            ));
        }
        Ok(Sensor { q_bs, fov })
    }

    /// The boresight in body axes.
    #[must_use]
    pub fn boresight_b(&self) -> Vec3<f64> {
        self.q_bs.rotate_vector([0.0, 0.0, 1.0])
    }

    /// Angles of a body-axes direction (any non-zero length).
    pub fn look(&self, dir_b: &[f64; 3]) -> Result<Look, FrameError> {
        if !dir_b.iter().all(|x| x.is_finite()) {
            return Err(FrameError::NonFinite("direction"));
        }
        let u = normalize(dir_b).map_err(|_| FrameError::OutOfRange("the direction has zero length"))?;
        let d = self.q_bs.transform_frame(u);
        let off = norm(&[d[0], d[1], 0.0]).atan2(d[2]);
        Ok(Look { off_boresight: off, clock: d[1].atan2(d[0]), direction_s: d })
    }

    /// Whether a body-axes direction is inside the field of view (its edge included).
    pub fn contains(&self, dir_b: &[f64; 3]) -> Result<bool, FrameError> {
        let l = self.look(dir_b)?;
        let d = l.direction_s;
        Ok(match self.fov {
            FieldOfView::Cone { half_angle } => l.off_boresight <= half_angle,
            FieldOfView::Rectangle { half_x, half_y } => {
                d[2] > 0.0 && d[0].atan2(d[2]).abs() <= half_x && d[1].atan2(d[2]).abs() <= half_y
            }
        })
    }

    /// Where the boresight meets the spheroid from the body at `r_ecef` with attitude `q_eb` (body → ECEF).
    pub fn boresight_intercept(
        &self,
        spheroid: &Spheroid,
        r_ecef: &[f64; 3],
        q_eb: &UnitQuaternion<f64>,
    ) -> Result<Option<Intercept>, FrameError> {
        let d = q_eb.rotate_vector(self.boresight_b());
        spheroid.intersect(r_ecef, &d.0)
    }
}
