//! Figures of merit of one entry: peak deceleration, impact, α envelope, spin and pitch frequency at peak
//! dynamic pressure, static margin, trim, and the vehicle's mass properties.

use core::f64::consts::TAU;

use crate::aero::{Aerodynamics, NewtonianAero};
use crate::entry::{EntryCase, Trajectory};
pub use crate::table::column_index;
use crate::table::Row;
use crate::vehicle::principal_axis_tilt;

/// Static aerodynamic derivatives about the CG at one Mach number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derivatives {
    pub mach: f64,
    pub c_a0: f64,
    /// Per radian.
    pub c_n_alpha: f64,
    /// About the CG, per radian.
    pub c_m_alpha: f64,
    /// Newtonian C_mq about the CG (per radian of q d/(2V)).
    pub c_mq: f64,
    /// −C_mα/C_Nα in base diameters (positive = stable).
    pub static_margin: f64,
    /// m/(C_A0 S), kg/m².
    pub ballistic_coefficient: f64,
    /// Static trim angle from the CG offset (rad).
    pub trim_angle: f64,
}

/// Derivatives of a Newtonian vehicle about its CG.
#[must_use]
pub fn derivatives(aero: &NewtonianAero, cg: &[f64; 3], mass: f64, mach: f64) -> Derivatives {
    let c0 = aero.static_coefficients(0.0, cg, mach);
    let (cna, cma) = aero.slopes(cg, mach);
    Derivatives {
        mach,
        c_a0: c0.c_a,
        c_n_alpha: cna,
        c_m_alpha: cma,
        c_mq: aero.newtonian_cmq(cg, mach),
        static_margin: -cma / cna,
        ballistic_coefficient: mass / (c0.c_a * aero.geometry.reference_area()),
        trim_angle: trim_angle(aero, cg, mach),
    }
}

/// The static trim: the direction of the air-relative velocity in body axes, v̂ ∝ (1, a, b), where the
/// moment about the CG (no rotation) vanishes, by Newton's method on (M_y, M_z)(a, b) from (0, 0).
#[must_use]
pub fn trim_angle(aero: &NewtonianAero, cg: &[f64; 3], mach: f64) -> f64 {
    let cp = aero.cp_max_at(mach);
    let m = |a: f64, b: f64| {
        let n = (1.0 + a * a + b * b).sqrt();
        let (_, mc) = aero.coefficients(&[1.0 / n, a / n, b / n], &[0.0; 3], cg, cp);
        (mc[1], mc[2])
    };
    let (mut a, mut b) = (0.0, 0.0);
    let h = 1e-6;
    for _ in 0..30 {
        let (f1, f2) = m(a, b);
        let (fa1, fa2) = m(a + h, b);
        let (fb1, fb2) = m(a, b + h);
        let (j11, j12, j21, j22) = ((fa1 - f1) / h, (fb1 - f1) / h, (fa2 - f2) / h, (fb2 - f2) / h);
        let det = j11 * j22 - j12 * j21;
        if det == 0.0 || !det.is_finite() {
            break;
        }
        let da = (f1 * j22 - f2 * j12) / det;
        let db = (j11 * f2 - j21 * f1) / det;
        a -= da;
        b -= db;
        if da.hypot(db) < 1e-13 {
            break;
        }
    }
    a.hypot(b).atan()
}

/// (row index, value) of the first largest value of `column` ((0, −∞) for no rows).
#[must_use]
pub fn peak(rows: &[Row], column: impl Fn(&Row) -> f64) -> (usize, f64) {
    rows.iter().map(column).enumerate().fold((0, f64::NEG_INFINITY), |acc, (i, v)| if v > acc.1 { (i, v) } else { acc })
}

/// The first altitude where the spin |p|/2π crosses the pitch frequency (linear between samples; NaN if never).
#[must_use]
pub fn roll_resonance_altitude(rows: &[Row]) -> f64 {
    for w in rows.windows(2) {
        let d0 = w[0].p.abs() / TAU - w[0].pitch_frequency;
        let d1 = w[1].p.abs() / TAU - w[1].pitch_frequency;
        if d0.is_finite() && d1.is_finite() && d0.signum() != d1.signum() {
            let f = d0 / (d0 - d1);
            return w[0].altitude + f * (w[1].altitude - w[0].altitude);
        }
    }
    f64::NAN
}

/// One entry's summary (SI units; angles in rad, frequencies in Hz).
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub case: String,
    pub mass: f64,
    /// CG station aft of the nose tip (m) and its distance from the axis (m).
    pub cg_station: f64,
    pub cg_offset: f64,
    pub principal_moments: [f64; 3],
    pub principal_axis_tilt: f64,
    pub length: f64,
    pub peak_axial_load_g: f64,
    pub peak_axial_load_altitude: f64,
    pub peak_axial_load_time: f64,
    pub peak_dynamic_pressure: f64,
    pub peak_dynamic_pressure_altitude: f64,
    pub spin_at_peak_q_hz: f64,
    pub pitch_frequency_at_peak_q_hz: f64,
    /// Altitude where |p| crosses the pitch frequency (roll resonance), NaN if it does not.
    pub roll_resonance_altitude: f64,
    /// Altitude and time where the fuze boresight's slant range first falls to the window's `fuze_range`
    /// (the integrator's event on its dense output; NaN without one, or if never reached).
    pub fuze_altitude: f64,
    pub fuze_time: f64,
    /// Whether the vehicle's window sets a fuze range (the two figures above are listed only then).
    pub fuze_range_set: bool,
    pub final_speed: f64,
    pub flight_time: f64,
    pub final_latitude_deg: f64,
    pub final_longitude_deg: f64,
    pub final_altitude: f64,
    pub stopped_by: &'static str,
    /// (altitude, max α_t within ±1 km) at 60, 30, 10 km.
    pub alpha_envelope: [(f64, f64); 3],
    pub derivatives: Option<Derivatives>,
    pub n_steps: usize,
    pub n_rejected: usize,
    pub n_rhs: usize,
}

impl Summary {
    /// The summary of a run from `rows`, the run's [`EntryCase::step_table`] (every integrator step), so that no
    /// figure depends on the output interval.
    #[must_use]
    pub fn new(case: &EntryCase, traj: &Trajectory, rows: &[Row]) -> Summary {
        let (i_al, al) = peak(rows, |r| r.axial_load);
        let (i_q, qmax) = peak(rows, |r| r.dynamic_pressure);
        let last = rows.last().copied().unwrap_or(Row::NAN);
        let envelope = [60e3, 30e3, 10e3].map(|h| (h, alpha_envelope(rows, h)));
        let resonance = roll_resonance_altitude(rows);
        let m = &case.vehicle.mass;
        let cg = m.cg_b();
        let mach_q = if rows.is_empty() { 20.0 } else { rows[i_q].mach };
        let derivatives = match &case.aero {
            Aerodynamics::Newtonian(n) => Some(derivatives(n, &cg, m.mass(), mach_q)),
            Aerodynamics::ConstantDrag { .. } | Aerodynamics::Coefficients { .. } => None,
        };
        let at = |i: usize| rows.get(i).copied().unwrap_or(Row::NAN);
        let (fuze_time, fuze_altitude) = traj.fuze.unwrap_or((f64::NAN, f64::NAN));
        let fuze_range_set = case.fuze_range().is_some();
        Summary {
            case: case.vehicle.name.clone(),
            mass: m.mass(),
            cg_station: -cg[0],
            cg_offset: cg[1].hypot(cg[2]),
            principal_moments: m.principal_axes().moments,
            principal_axis_tilt: principal_axis_tilt(m),
            length: case.vehicle.geometry().map_or(f64::NAN, |g| g.length()),
            peak_axial_load_g: al,
            peak_axial_load_altitude: at(i_al).altitude,
            peak_axial_load_time: at(i_al).t,
            peak_dynamic_pressure: qmax,
            peak_dynamic_pressure_altitude: at(i_q).altitude,
            spin_at_peak_q_hz: at(i_q).p / TAU,
            pitch_frequency_at_peak_q_hz: at(i_q).pitch_frequency,
            roll_resonance_altitude: resonance,
            fuze_altitude,
            fuze_time,
            fuze_range_set,
            final_speed: last.speed,
            flight_time: last.t,
            final_latitude_deg: last.latitude,
            final_longitude_deg: last.longitude,
            final_altitude: last.altitude,
            stopped_by: traj.stopped_by.as_str(),
            alpha_envelope: envelope,
            derivatives,
            n_steps: traj.n_steps,
            n_rejected: traj.n_rejected,
            n_rhs: traj.n_rhs,
        }
    }

    /// (key, value, unit) rows for tables and metadata.
    #[must_use]
    pub fn items(&self) -> Vec<(String, f64, &'static str)> {
        let mut v: Vec<(String, f64, &'static str)> = vec![
            ("mass".into(), self.mass, "kg"),
            ("length".into(), self.length, "m"),
            ("cg_station".into(), self.cg_station, "m"),
            ("cg_offset".into(), self.cg_offset, "m"),
            ("principal_moment_1".into(), self.principal_moments[0], "kg*m^2"),
            ("principal_moment_2".into(), self.principal_moments[1], "kg*m^2"),
            ("principal_moment_3".into(), self.principal_moments[2], "kg*m^2"),
            ("principal_axis_tilt".into(), self.principal_axis_tilt.to_degrees(), "deg"),
            ("peak_axial_load".into(), self.peak_axial_load_g, "g"),
            ("peak_axial_load_altitude".into(), self.peak_axial_load_altitude, "m"),
            ("peak_axial_load_time".into(), self.peak_axial_load_time, "s"),
            ("peak_dynamic_pressure".into(), self.peak_dynamic_pressure, "Pa"),
            ("peak_dynamic_pressure_altitude".into(), self.peak_dynamic_pressure_altitude, "m"),
            ("spin_at_peak_q".into(), self.spin_at_peak_q_hz, "Hz"),
            ("pitch_frequency_at_peak_q".into(), self.pitch_frequency_at_peak_q_hz, "Hz"),
            ("roll_resonance_altitude".into(), self.roll_resonance_altitude, "m"),
            ("final_speed".into(), self.final_speed, "m/s"),
            ("flight_time".into(), self.flight_time, "s"),
            ("final_latitude".into(), self.final_latitude_deg, "deg"),
            ("final_longitude".into(), self.final_longitude_deg, "deg"),
            ("final_altitude".into(), self.final_altitude, "m"),
        ];
        if self.fuze_range_set {
            v.push(("fuze_altitude".into(), self.fuze_altitude, "m"));
            v.push(("fuze_time".into(), self.fuze_time, "s"));
        }
        for (h, a) in self.alpha_envelope {
            v.push((format!("alpha_envelope_{}km", (h / 1e3).round()), a.to_degrees(), "deg"));
        }
        if let Some(d) = &self.derivatives {
            v.extend([
                ("derivatives_mach".into(), d.mach, "1"),
                ("c_a0".into(), d.c_a0, "1"),
                ("c_n_alpha".into(), d.c_n_alpha, "1/rad"),
                ("c_m_alpha".into(), d.c_m_alpha, "1/rad"),
                ("c_mq".into(), d.c_mq, "1/rad"),
                ("static_margin".into(), d.static_margin, "calibers"),
                ("ballistic_coefficient".into(), d.ballistic_coefficient, "kg/m^2"),
                ("trim_angle".into(), d.trim_angle.to_degrees(), "deg"),
            ]);
        }
        v.extend([
            ("n_steps".into(), self.n_steps as f64, "1"),
            ("n_rejected".into(), self.n_rejected as f64, "1"),
            ("n_rhs".into(), self.n_rhs as f64, "1"),
        ]);
        v
    }
}

/// The largest α_t (rad) among samples within ±1 km of `altitude` (NaN when the run never passed there).
#[must_use]
pub fn alpha_envelope(rows: &[Row], altitude: f64) -> f64 {
    rows.iter()
        .filter(|r| (r.altitude - altitude).abs() <= 1e3)
        .map(|r| r.alpha_total)
        .fold(f64::NAN, f64::max)
        .to_radians()
}
