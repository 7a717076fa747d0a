//! Atmospheres: the U.S. Standard Atmosphere 1976 from −5 km to 1000 km, and an exponential atmosphere for
//! analytic checks. Altitude is geometric height above the reference surface (m); SI units throughout.
//!
//! USSA76 (NASA-TM-X-74335, 1976): below 86 km the seven layers in geopotential height H = r0·z/(r0 + z) with
//! linear molecular-scale temperature T_M (§1.2, eqs. 18, 23, 33a/b) and kinetic temperature T = T_M·M/M0 with
//! the M/M0 ratio of Table 8 between 80 and 86 km. Above 86 km the kinetic temperature is the standard's defining
//! profile (eqs. 25–31: isothermal, elliptical, linear, exponential segments) and p, ρ come from the generated
//! table `ussa76_upper` (Table I, see tools/gen_sim_reference.py), interpolated linearly in ln p and ln ρ.

use std::sync::OnceLock;

use crate::error::SimError;
use crate::ussa76_upper::USSA76_UPPER;

/// Ratio of specific heats of air (USSA76 §1.3.8).
pub const GAMMA_AIR: f64 = 1.4;
/// Effective Earth radius r0 of USSA76 (m).
const R0: f64 = 6_356_766.0;
/// g0 (m/s²), R* (J/(kmol·K)) and M0 (kg/kmol) of USSA76 Table 2.
const G0: f64 = 9.806_65;
const R_STAR: f64 = 8_314.32;
const M0: f64 = 28.9644;
/// Layer bases below 86 km: geopotential height (m'), lapse rate of T_M (K/m'), T_M (K) — USSA76 Table 4.
const LAYERS: [(f64, f64, f64); 7] = [
    (0.0, -0.0065, 288.15),
    (11_000.0, 0.0, 216.65),
    (20_000.0, 0.001, 216.65),
    (32_000.0, 0.0028, 228.65),
    (47_000.0, 0.0, 270.65),
    (51_000.0, -0.0028, 270.65),
    (71_000.0, -0.002, 214.65),
];
/// M/M0 between 80 and 86 km geometric altitude at 0.5 km steps (USSA76 Table 8).
const M_RATIO: [f64; 13] = [
    1.0, 0.999996, 0.999988, 0.999969, 0.999938, 0.999904, 0.999864, 0.999822, 0.999778, 0.999731, 0.999681, 0.999631,
    0.999579,
];

/// The state of the air at one altitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirState {
    /// Density (kg/m³).
    pub density: f64,
    /// Pressure (Pa).
    pub pressure: f64,
    /// Kinetic temperature (K).
    pub temperature: f64,
    /// Speed of sound (m/s), √(γ p/ρ).
    pub speed_of_sound: f64,
}

/// An atmosphere model; `density_scale` multiplies the density (and pressure) of either model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Atmosphere {
    /// U.S. Standard Atmosphere 1976; zero density above 1000 km.
    Ussa76 { density_scale: f64 },
    /// ρ = ρ0·exp(−h/H) at a constant temperature (K), for Allen–Eggers-type analytic checks.
    Exponential { rho0: f64, scale_height: f64, temperature: f64, density_scale: f64 },
}

impl Default for Atmosphere {
    fn default() -> Self {
        Atmosphere::Ussa76 { density_scale: 1.0 }
    }
}

impl Atmosphere {
    /// Checks the model's parameters.
    pub fn validate(&self) -> Result<(), SimError> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        match *self {
            Atmosphere::Ussa76 { density_scale } if ok(density_scale) => Ok(()),
            Atmosphere::Exponential { rho0, scale_height, temperature, density_scale }
                if ok(rho0) && ok(scale_height) && ok(temperature) && ok(density_scale) =>
            {
                Ok(())
            }
            _ => Err(crate::error::invalid(crate::error::Field::Atmosphere, "must be finite and positive")),
        }
    }

    /// The air at geometric altitude `h` (m).
    pub fn at(&self, h: f64) -> Result<AirState, SimError> {
        if !h.is_finite() {
            return Err(crate::error::bad("altitude is NaN or infinite"));
        }
        match *self {
            Atmosphere::Ussa76 { density_scale } => {
                let mut s = ussa76(h)?;
                s.density *= density_scale;
                s.pressure *= density_scale;
                Ok(s)
            }
            Atmosphere::Exponential { rho0, scale_height, temperature, density_scale } => {
                let density = density_scale * rho0 * (-h / scale_height).exp();
                let r_air = R_STAR / M0;
                Ok(AirState {
                    density,
                    pressure: density * r_air * temperature,
                    temperature,
                    speed_of_sound: (GAMMA_AIR * r_air * temperature).sqrt(),
                })
            }
        }
    }
}

/// USSA76 at geometric altitude z (m), −5 km ≤ z; above 1000 km the density and pressure are zero.
pub fn ussa76(z: f64) -> Result<AirState, SimError> {
    if z < -5_000.0 {
        return Err(SimError::Altitude(z));
    }
    if z < 86_000.0 {
        return Ok(lower(z));
    }
    let t = upper_temperature(z);
    if z > 1_000_000.0 {
        return Ok(AirState { density: 0.0, pressure: 0.0, temperature: t, speed_of_sound: upper_sound(t) });
    }
    let (lp, lr) = upper_interp(z);
    let (pressure, density) = (lp.exp(), lr.exp());
    Ok(AirState { density, pressure, temperature: t, speed_of_sound: (GAMMA_AIR * pressure / density).sqrt() })
}

const GMR: f64 = G0 * M0 / R_STAR;

/// Pressure at each layer base, chained upward from 101 325 Pa by continuity (computed once).
fn base_pressures() -> &'static [f64; 7] {
    static P: OnceLock<[f64; 7]> = OnceLock::new();
    P.get_or_init(|| {
        let mut p = [101_325.0; 7];
        for i in 1..7 {
            p[i] = layer_pressure(LAYERS[i - 1], p[i - 1], LAYERS[i].0, GMR);
        }
        p
    })
}

fn lower(z: f64) -> AirState {
    let h = R0 * z / (R0 + z);
    // the layer containing h (below the first base: the first layer, extended down to −5 km)
    let i = LAYERS.iter().rposition(|l| h >= l.0).unwrap_or(0);
    let base = LAYERS[i];
    let p = layer_pressure(base, base_pressures()[i], h, GMR);
    let t_m = base.2 + base.1 * (h - base.0);
    AirState {
        density: p * M0 / (R_STAR * t_m),
        pressure: p,
        temperature: t_m * m_ratio(z),
        speed_of_sound: (GAMMA_AIR * R_STAR * t_m / M0).sqrt(),
    }
}

/// Pressure at geopotential height h inside the layer with base (H_b, L_b, T_b) and base pressure p_b
/// (USSA76 eq. 33a for L ≠ 0, eq. 33b for the isothermal layers).
fn layer_pressure((h_b, l_b, t_b): (f64, f64, f64), p_b: f64, h: f64, gmr: f64) -> f64 {
    if l_b == 0.0 {
        p_b * (-gmr * (h - h_b) / t_b).exp()
    } else {
        p_b * (t_b / (t_b + l_b * (h - h_b))).powf(gmr / l_b)
    }
}

fn m_ratio(z: f64) -> f64 {
    if z <= 80_000.0 {
        return 1.0;
    }
    let x = ((z - 80_000.0) / 500.0).min(12.0);
    let i = (x.floor() as usize).min(11);
    let f = x - i as f64;
    M_RATIO[i] + f * (M_RATIO[i + 1] - M_RATIO[i])
}

/// Kinetic temperature above 86 km (USSA76 eqs. 25–31).
fn upper_temperature(z: f64) -> f64 {
    let zk = z / 1000.0;
    if zk < 91.0 {
        186.8673
    } else if zk < 110.0 {
        let u = (zk - 91.0) / -19.9429;
        263.1905 - 76.3232 * (1.0 - u * u).max(0.0).sqrt()
    } else if zk < 120.0 {
        240.0 + 12.0 * (zk - 110.0)
    } else {
        let r0k = R0 / 1000.0;
        let xi = (zk - 120.0) * (r0k + 120.0) / (r0k + zk);
        1000.0 - 640.0 * (-0.01875 * xi).exp()
    }
}

fn upper_sound(t: f64) -> f64 {
    (GAMMA_AIR * R_STAR * t / M0).sqrt()
}

fn upper_interp(z: f64) -> (f64, f64) {
    let tab = &USSA76_UPPER;
    let mut lo = 0;
    let mut hi = tab.len() - 1;
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if tab[mid][0] <= z {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let (a, b) = (&tab[lo], &tab[hi]);
    let f = ((z - a[0]) / (b[0] - a[0])).clamp(0.0, 1.0);
    (a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]))
}
