//! WGS-84 for navigation: radii of curvature, normal gravity, the Earth and transport rates, and the position
//! quaternion q_ew (the navigation frame w in ECEF axes: v_e = q_ew ⊗ v_w ⊗ q_ew*).
//!
//! The navigation frame w is local level, z_w down. Its azimuth is NED's turned by the wander angle α about the
//! down axis, x_w = cos α·north + sin α·east. In NED mode α stays 0 (the transport rate has its vertical
//! component −v_E tan φ/(R_E + h), singular at the poles); in wander-azimuth mode that component is 0 and α
//! drifts, so the poles are regular. Latitude, longitude and α are read from q_ew only for output.
//!
//! Sources: NIMA TR8350.2 (3rd ed., 2000): the defining constants (Table 3.1), Somigliana's normal gravity
//! (eq. 4-1) and its height correction (eq. 4-3); Groves (2013): the radii (eqs. 2.105, 2.106), ω_ie (2.123)
//! and the transport rate (5.44).
//!
//! ```
//! use quatdyn_nav::Wgs84;
//! let e = Wgs84::<f64>::new();
//! // normal gravity at the equator and at the pole on the ellipsoid (TR8350.2 Table 3.4)
//! assert!((e.gravity(0.0, 0.0) - 9.7803253359).abs() < 1e-10);
//! assert!((e.gravity(core::f64::consts::FRAC_PI_2, 0.0) - 9.8321849378).abs() < 1e-9);
//! ```

use quatdyn_rot::vector::{cross, Vec3};
use quatdyn_rot::{Real, UnitQuaternion};

/// The WGS-84 constants a navigator needs, in `T`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wgs84<T> {
    /// semi-major axis a, m
    pub a: T,
    /// flattening f
    pub f: T,
    /// first eccentricity squared e² = f(2 − f)
    pub e2: T,
    /// Earth rate ω_ie, rad/s
    pub omega: T,
    /// GM, m³/s²
    pub gm: T,
    /// normal gravity at the equator γ_e, m/s² (TR8350.2 Table 3.4)
    pub gamma_e: T,
    /// Somigliana's constant k = (b γ_p)/(a γ_e) − 1
    pub k: T,
    /// m = ω² a² b / GM
    pub m: T,
}

impl<T: Real> Default for Wgs84<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> Wgs84<T> {
    #[must_use]
    pub fn new() -> Self {
        let f = 1.0 / 298.257_223_563;
        Self {
            a: T::c(6_378_137.0),
            f: T::c(f),
            e2: T::c(f * (2.0 - f)),
            omega: T::c(7.292_115e-5),
            gm: T::c(3.986_004_418e14),
            gamma_e: T::c(9.780_325_335_9),
            k: T::c(0.001_931_852_652_41),
            m: T::c(0.003_449_786_506_84),
        }
    }

    /// (R_N, R_E): the meridian and the transverse (prime-vertical) radius of curvature at latitude φ, m
    /// (Groves eqs. 2.105–2.106).
    #[must_use]
    pub fn radii(&self, lat: T) -> (T, T) {
        let s = lat.sin();
        let w2 = T::one() - self.e2 * s * s;
        let w = w2.sqrt();
        (self.a * (T::one() - self.e2) / (w2 * w), self.a / w)
    }

    /// Normal gravity γ at latitude φ and height h, m/s², along the ellipsoid normal (down): Somigliana's
    /// γ₀ = γ_e (1 + k sin²φ)/√(1 − e² sin²φ) (TR8350.2 eq. 4-1), times 1 − (2/a)(1 + f + m − 2f sin²φ) h
    /// + 3h²/a² (eq. 4-3). It includes the centrifugal acceleration (plumb-line gravity).
    #[must_use]
    pub fn gravity(&self, lat: T, h: T) -> T {
        let s2 = lat.sin() * lat.sin();
        let g0 = self.gamma_e * (T::one() + self.k * s2) / (T::one() - self.e2 * s2).sqrt();
        let two = T::c(2.0);
        g0 * (T::one() - two / self.a * (T::one() + self.f + self.m - two * self.f * s2) * h
            + T::c(3.0) * h * h / (self.a * self.a))
    }
}

/// Where the navigation frame is and how it is turned: latitude, longitude and wander angle (rad), read from
/// q_ew. At a pole the longitude and α are not separately defined; their sum is, and what is returned keeps
/// q_ew exactly (α absorbs the rest).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Position<T> {
    pub lat: T,
    pub lon: T,
    pub wander: T,
}

/// q_ew of latitude φ, longitude λ and wander angle α: R_z(λ)·R_y(−φ − π/2)·R_z(α) (Groves eq. 2.150 for
/// NED, then the wander turn about down).
#[must_use]
pub fn position_quaternion<T: Real>(lat: T, lon: T, wander: T) -> UnitQuaternion<T> {
    let half_pi = T::FRAC_PI_2();
    UnitQuaternion::about_axis(2, lon)
        * UnitQuaternion::about_axis(1, -lat - half_pi)
        * UnitQuaternion::about_axis(2, wander)
}

/// Latitude, longitude and wander angle of q_ew.
#[must_use]
pub fn position_of<T: Real>(q_ew: &UnitQuaternion<T>) -> Position<T> {
    let c = q_ew.to_matrix(); // columns: x_w, y_w, down in ECEF axes
    let (dx, dy, dz) = (c[0][2], c[1][2], c[2][2]);
    let lat = (-dz).atan2((dx * dx + dy * dy).sqrt());
    let lon = if dx == T::zero() && dy == T::zero() { T::zero() } else { (-dy).atan2(-dx) };
    // north and east at (lat, lon); α from x_w's components along them
    let (sl, cl) = lon.sin_cos();
    let sp = lat.sin();
    let north = [-sp * cl, -sp * sl, lat.cos()];
    let east = [-sl, cl, T::zero()];
    let xw = [c[0][0], c[1][0], c[2][0]];
    let dotp = |a: &[T; 3], b: &[T; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let wander = dotp(&east, &xw).atan2(dotp(&north, &xw));
    Position { lat, lon, wander }
}

/// ω_ie in NED, rad/s: Ω (cos φ, 0, −sin φ) (Groves eq. 2.123).
#[must_use]
pub fn earth_rate_ned<T: Real>(e: &Wgs84<T>, lat: T) -> [T; 3] {
    let (s, c) = lat.sin_cos();
    [e.omega * c, T::zero(), -e.omega * s]
}

/// ω_en in NED of the NED frame, rad/s: (v_E/(R_E + h), −v_N/(R_N + h), −v_E tan φ/(R_E + h)) (Groves eq. 5.44).
#[must_use]
pub fn transport_rate_ned<T: Real>(e: &Wgs84<T>, lat: T, h: T, v_ned: &[T; 3]) -> [T; 3] {
    let (rn, re) = e.radii(lat);
    [v_ned[1] / (re + h), -v_ned[0] / (rn + h), -v_ned[1] * lat.tan() / (re + h)]
}

/// The rates of the frame w of `q_ew` carrying velocity v_w, in w axes, and its latitude: (ω_ie^w, ω_ew^w, φ).
/// The horizontal transport rate is NED's turned by α (its curvature tensor is isotropic at the poles, where α
/// is undefined, so it stays regular there); the vertical component is NED's when `ned` (α held at 0), else 0
/// (wander azimuth). α's sine and cosine come from x_w's components along north and east, with no angle taken.
#[must_use]
pub fn frame_rates<T: Real>(
    e: &Wgs84<T>,
    q_ew: &UnitQuaternion<T>,
    h: T,
    v_w: &[T; 3],
    ned: bool,
) -> ([T; 3], [T; 3], T) {
    let c = q_ew.to_matrix();
    // ω_ie^w = C_we ω_ie^e, ω_ie^e = (0, 0, Ω)
    let w_ie = [e.omega * c[2][0], e.omega * c[2][1], e.omega * c[2][2]];
    let (dx, dy, dz) = (c[0][2], c[1][2], c[2][2]);
    let rho_h = (dx * dx + dy * dy).sqrt();
    let (sp, cp) = (-dz, rho_h); // sin φ, cos φ of the down axis (unit)
    let lat = sp.atan2(cp);
    let (sl, cl) = if rho_h > T::zero() { (-dy / rho_h, -dx / rho_h) } else { (T::zero(), T::one()) };
    let north = [-sp * cl, -sp * sl, cp];
    let east = [-sl, cl, T::zero()];
    let xw = [c[0][0], c[1][0], c[2][0]];
    let ca = north[0] * xw[0] + north[1] * xw[1] + north[2] * xw[2];
    let sa = east[0] * xw[0] + east[1] * xw[1];
    // v in NED: v_n = R_z(α) v_w
    let v_n = [ca * v_w[0] - sa * v_w[1], sa * v_w[0] + ca * v_w[1], v_w[2]];
    let (rn, re) = e.radii(lat);
    let rho_n = [v_n[1] / (re + h), -v_n[0] / (rn + h)];
    // back to w: R_z(−α)
    let mut rho = [ca * rho_n[0] + sa * rho_n[1], -sa * rho_n[0] + ca * rho_n[1], T::zero()];
    if ned {
        rho[2] = -v_n[1] * sp / (cp * (re + h));
    }
    (w_ie, rho, lat)
}

/// The Coriolis and transport term (2ω_ie + ω_ew) × v, m/s² (Groves eq. 5.53).
#[must_use]
pub fn coriolis<T: Real>(w_ie: &[T; 3], w_ew: &[T; 3], v: &[T; 3]) -> Vec3<T> {
    let two = T::c(2.0);
    cross(&[two * w_ie[0] + w_ew[0], two * w_ie[1] + w_ew[1], two * w_ie[2] + w_ew[2]], v)
}
