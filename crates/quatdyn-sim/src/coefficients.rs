//! Aerodynamics from a table of coefficients, for any rigid vehicle (the form of the NESC 6-DOF check cases,
//! NASA/TM-2015-218675, and of most flight-dynamics data packages).
//!
//! Air data from the air-relative velocity in body axes v_b = (u, v, w), V = |v_b|:
//! α = atan2(w, u), β = asin(v/V) (Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed.,
//! eq. 2.3-6). Wind axes: x_w along v_b, z_w = (−sin α, 0, cos α) in the body's x–z plane, y_w = z_w × x_w.
//! Forces: drag C_D along −x_w, side force C_Y along +y_w, lift C_L along −z_w, all times q̄S. Moments in body
//! axes about the CG: C_l q̄Sb, C_m q̄Sc, C_n q̄Sb. Static derivatives add C_L_α·α, C_Y_β·β, C_m_α·α, C_n_β·β;
//! the damping derivatives add C_lp·pb/(2V), C_mq·qc/(2V), C_nr·rb/(2V). The damping moments are evaluated
//! in their dimensional form q̄S·b·C_lp·pb/(2V) = ¼ρVSb²·C_lp·p, which has no division by V, so every load
//! vanishes smoothly at zero airspeed.
//!
//! A coefficient is a constant, a table in Mach, or a table in Mach and α, linearly interpolated and clamped at
//! the ends of each axis (no extrapolation).

use crate::error::{invalid, Field, SimError};
use quatdyn_rot::display::G;
use quatdyn_rot::vector::Vec3;

/// Linear interpolation in sorted `x` (strictly increasing), clamped at both ends; returns (index, weight).
fn bracket(x: &[f64], v: f64) -> (usize, f64) {
    if x.len() == 1 || v <= x[0] {
        return (0, 0.0);
    }
    let last = x.len() - 1;
    if v >= x[last] {
        return (last - 1, 1.0);
    }
    // partition_point: first index with x[i] > v, so x[i-1] <= v < x[i]
    let i = x.partition_point(|&xi| xi <= v).clamp(1, last);
    (i - 1, (v - x[i - 1]) / (x[i] - x[i - 1]))
}

/// One aerodynamic coefficient.
#[derive(Clone, Debug, PartialEq)]
pub enum Coefficient {
    Constant(f64),
    /// Values at Mach numbers `mach` (strictly increasing).
    Mach {
        mach: Vec<f64>,
        values: Vec<f64>,
    },
    /// `values[i][j]` at `mach[i]` and `alpha[j]` (rad), both strictly increasing.
    MachAlpha {
        mach: Vec<f64>,
        alpha: Vec<f64>,
        values: Vec<Vec<f64>>,
    },
}

impl Default for Coefficient {
    fn default() -> Self {
        Coefficient::Constant(0.0)
    }
}

fn check_axis(name: &'static str, axis: &'static str, x: &[f64]) -> Result<(), SimError> {
    let field = Field::Coefficient(name, Some(axis));
    if x.is_empty() {
        return Err(invalid(field, "is empty"));
    }
    if let Some(v) = x.iter().find(|v| !v.is_finite()) {
        return Err(invalid(field, format!("has a value that is not finite ({})", G(*v))));
    }
    if let Some(i) = (1..x.len()).find(|&i| x[i] <= x[i - 1]) {
        return Err(invalid(
            field,
            format!("must be strictly increasing: entry {i} ({}) follows {}", G(x[i]), G(x[i - 1])),
        ));
    }
    Ok(())
}

fn check_values(name: &'static str, v: &[f64]) -> Result<(), SimError> {
    match v.iter().find(|v| !v.is_finite()) {
        Some(x) => Err(invalid(
            Field::Coefficient(name, Some("values")),
            format!("has a value that is not finite ({})", G(*x)),
        )),
        None => Ok(()),
    }
}

impl Coefficient {
    /// Checks the table's axes (sorted, finite) and that the values match them; `name` ("C_D") names it in errors.
    pub fn validate(&self, name: &'static str) -> Result<(), SimError> {
        let field = Field::Coefficient(name, None);
        match self {
            Coefficient::Constant(c) if c.is_finite() => Ok(()),
            Coefficient::Constant(c) => Err(invalid(field, format!("{} is not finite", G(*c)))),
            Coefficient::Mach { mach, values } => {
                check_axis(name, "mach", mach)?;
                if values.len() != mach.len() {
                    return Err(invalid(
                        field,
                        format!("{} values for {} Mach numbers (one value per Mach number)", values.len(), mach.len()),
                    ));
                }
                check_values(name, values)
            }
            Coefficient::MachAlpha { mach, alpha, values } => {
                check_axis(name, "mach", mach)?;
                check_axis(name, "alpha", alpha)?;
                if values.len() != mach.len() {
                    return Err(invalid(
                        field,
                        format!(
                            "{} rows of values for {} Mach numbers (one row per Mach number)",
                            values.len(),
                            mach.len()
                        ),
                    ));
                }
                if let Some((i, r)) = values.iter().enumerate().find(|(_, r)| r.len() != alpha.len()) {
                    return Err(invalid(
                        field,
                        format!("row {i} of values has {} entries for {} angles of attack", r.len(), alpha.len()),
                    ));
                }
                values.iter().try_for_each(|r| check_values(name, r))
            }
        }
    }

    /// The value at Mach `mach` and angle of attack `alpha` (rad).
    #[must_use]
    pub fn at(&self, mach: f64, alpha: f64) -> f64 {
        match self {
            Coefficient::Constant(c) => *c,
            Coefficient::Mach { mach: x, values } => {
                let (i, w) = bracket(x, mach);
                if values.len() == 1 {
                    values[0]
                } else {
                    values[i] + w * (values[i + 1] - values[i])
                }
            }
            Coefficient::MachAlpha { mach: x, alpha: a, values } => {
                let (i, wi) = bracket(x, mach);
                let (j, wj) = bracket(a, alpha);
                let get = |i: usize, j: usize| values[i.min(x.len() - 1)][j.min(a.len() - 1)];
                let lo = get(i, j) + wj * (get(i, j + 1) - get(i, j));
                let hi = get(i + 1, j) + wj * (get(i + 1, j + 1) - get(i + 1, j));
                lo + wi * (hi - lo)
            }
        }
    }

    #[must_use]
    pub fn is_zero(&self) -> bool {
        *self == Coefficient::Constant(0.0)
    }
}

/// Reference area S (m²), span b (m, normalizes p and r) and chord c (m, normalizes q).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    pub area: f64,
    pub span: f64,
    pub chord: f64,
}

impl Reference {
    pub fn validate(&self) -> Result<(), SimError> {
        for (f, v, unit) in [
            (Field::ReferenceArea, self.area, "m^2"),
            (Field::ReferenceSpan, self.span, "m"),
            (Field::ReferenceChord, self.chord, "m"),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(f, format!("must be positive, got {} {unit}", G(v))));
            }
        }
        Ok(())
    }
}

/// The coefficients of a vehicle (see the module docs for axes and signs). Absent ones are zero.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CoefficientAero {
    pub c_d: Coefficient,
    pub c_y: Coefficient,
    pub c_lift: Coefficient,
    /// Rolling, pitching and yawing moment coefficients C_l, C_m, C_n.
    pub c_roll: Coefficient,
    pub c_m: Coefficient,
    pub c_n: Coefficient,
    pub c_lift_alpha: Coefficient,
    pub c_y_beta: Coefficient,
    pub c_m_alpha: Coefficient,
    pub c_n_beta: Coefficient,
    pub c_lp: Coefficient,
    pub c_mq: Coefficient,
    pub c_nr: Coefficient,
}

/// Air data of a body-axis air-relative velocity: (V, α, β); α = β = 0 at V = 0.
#[must_use]
pub fn air_data(v_b: &[f64; 3]) -> (f64, f64, f64) {
    let v = (v_b[0] * v_b[0] + v_b[1] * v_b[1] + v_b[2] * v_b[2]).sqrt();
    if v == 0.0 {
        return (0.0, 0.0, 0.0);
    }
    (v, v_b[2].atan2(v_b[0]), (v_b[1] / v).clamp(-1.0, 1.0).asin())
}

impl CoefficientAero {
    /// The coefficients by scenario key, for validation messages and the writer.
    #[must_use]
    pub fn named(&self) -> [(&'static str, &Coefficient); 13] {
        [
            ("C_D", &self.c_d),
            ("C_Y", &self.c_y),
            ("C_L", &self.c_lift),
            ("C_l", &self.c_roll),
            ("C_m", &self.c_m),
            ("C_n", &self.c_n),
            ("C_L_alpha", &self.c_lift_alpha),
            ("C_Y_beta", &self.c_y_beta),
            ("C_m_alpha", &self.c_m_alpha),
            ("C_n_beta", &self.c_n_beta),
            ("C_lp", &self.c_lp),
            ("C_mq", &self.c_mq),
            ("C_nr", &self.c_nr),
        ]
    }

    pub fn validate(&self) -> Result<(), SimError> {
        self.named().iter().try_for_each(|(k, c)| c.validate(k))
    }

    /// Force (N, body axes) and moment about the CG (N·m, body axes) for the air-relative velocity `v_b`
    /// (m/s, body axes), body rates `omega_b` (rad/s) in air of density `rho` and speed of sound `a`.
    #[must_use]
    pub fn loads(&self, r: &Reference, v_b: &[f64; 3], omega_b: &[f64; 3], rho: f64, a: f64) -> (Vec3<f64>, Vec3<f64>) {
        let (v, alpha, beta) = air_data(v_b);
        if v == 0.0 || rho == 0.0 {
            return (Vec3::zero(), Vec3::zero());
        }
        let mach = v / a;
        let c = |k: &Coefficient| k.at(mach, alpha);
        let qs = 0.5 * rho * v * v * r.area;
        let c_d = c(&self.c_d);
        let c_y = c(&self.c_y) + c(&self.c_y_beta) * beta;
        let c_l = c(&self.c_lift) + c(&self.c_lift_alpha) * alpha;
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        let x_w = [ca * cb, sb, sa * cb];
        let y_w = [-ca * sb, cb, -sa * sb];
        let z_w = [-sa, 0.0, ca];
        let force_b = Vec3(core::array::from_fn(|k| qs * (-c_d * x_w[k] + c_y * y_w[k] - c_l * z_w[k])));
        // damping in dimensional form: q̄S·b·C_lp·pb/(2V) = ¼ρVSb²·C_lp·p (no 1/V)
        let damp = 0.25 * rho * v * r.area;
        let moment_b = Vec3([
            qs * r.span * c(&self.c_roll) + damp * r.span * r.span * c(&self.c_lp) * omega_b[0],
            qs * r.chord * (c(&self.c_m) + c(&self.c_m_alpha) * alpha)
                + damp * r.chord * r.chord * c(&self.c_mq) * omega_b[1],
            qs * r.span * (c(&self.c_n) + c(&self.c_n_beta) * beta)
                + damp * r.span * r.span * c(&self.c_nr) * omega_b[2],
        ]);
        (force_b, moment_b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_interpolate_linearly_and_clamp() {
        let t = Coefficient::Mach { mach: vec![0.5, 1.0, 2.0], values: vec![1.0, 2.0, 4.0] };
        assert_eq!(t.at(0.1, 0.0), 1.0);
        assert_eq!(t.at(0.75, 0.0), 1.5);
        assert_eq!(t.at(1.5, 0.0), 3.0);
        assert_eq!(t.at(9.0, 0.0), 4.0);
        let t2 = Coefficient::MachAlpha {
            mach: vec![0.0, 1.0],
            alpha: vec![0.0, 0.2],
            values: vec![vec![0.0, 1.0], vec![2.0, 3.0]],
        };
        // bilinear: f(0.5, 0.1) is the mean of the four corners
        assert!((t2.at(0.5, 0.1) - 1.5).abs() < 1e-15);
        assert_eq!(t2.at(-1.0, 1.0), 1.0);
    }
}
