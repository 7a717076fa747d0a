//! Monte Carlo support: a scenario resolved once, runs with some of its numbers replaced, and one run's figures
//! of merit (impact point relative to the nominal's, peaks, α_t envelope at chosen altitudes). Sampling and
//! the engine live in Python (`quatdyn.montecarlo`, on Dask); a chunk of runs is one call into [`run_chunk`].
//!
//! Keys are those of the resolved scenario ([`crate::scenario::params`]): `entry.flight_path_angle`,
//! `vehicle.shell.thickness_nose`, a component by name, `vehicle.component.warhead.mass`. Values are SI.
//!
//! ```
//! use quatdyn_sim::montecarlo::Template;
//! use quatdyn_sim::scenario::Scenario;
//! let t = Template::new(&Scenario::default()).unwrap();
//! let set = t.setters(&["entry.flight_path_angle".to_string()]).unwrap();
//! let s = t.scenario(&set, &[-0.5]);
//! assert_eq!(s.entry.unwrap().flight_path_angle.0, -0.5);
//! ```

use core::f64::consts::TAU;

use quatdyn_frames::earth::q_ecef_enu;
use quatdyn_rot::vector::{dot, Vec3};

use crate::entry::{Earth, EntryCase, Trajectory};
use crate::error::SimError;
pub use crate::scenario::params::{Parameter, Setter};
use crate::scenario::Scenario;
pub use crate::summary::alpha_envelope;
use crate::table::Row;

/// A scenario resolved once (every default written in, the vehicle expanded), copied per run.
#[derive(Clone, Debug)]
pub struct Template {
    resolved: Scenario,
}

impl Template {
    pub fn new(s: &Scenario) -> Result<Self, SimError> {
        Ok(Self { resolved: s.resolved(None)? })
    }

    /// The resolved scenario.
    #[must_use]
    pub fn resolved(&self) -> &Scenario {
        &self.resolved
    }

    /// Every number of the resolved scenario, sorted by key.
    #[must_use]
    pub fn parameters(&self) -> Vec<Parameter> {
        self.resolved.parameters()
    }

    /// The setter of each key (once, at load).
    pub fn setters(&self, keys: &[String]) -> Result<Vec<Setter>, SimError> {
        self.resolved.setters(keys)
    }

    /// The resolved scenario with `values` at `setters`.
    #[must_use]
    pub fn scenario(&self, setters: &[Setter], values: &[f64]) -> Scenario {
        let mut s = self.resolved.clone();
        s.apply(setters, values);
        s
    }

    /// The runnable case with `values` at `setters`, validated as a parsed file is.
    pub fn case(&self, setters: &[Setter], values: &[f64]) -> Result<EntryCase, SimError> {
        self.scenario(setters, values).to_case(None)
    }

    /// The scenario with `values` (key, SI value) replacing the resolved ones, validated as a parsed file is.
    pub fn with_values(&self, values: &[(String, f64)]) -> Result<Scenario, SimError> {
        let keys: Vec<String> = values.iter().map(|(k, _)| k.clone()).collect();
        let v: Vec<f64> = values.iter().map(|(_, v)| *v).collect();
        let s = self.scenario(&self.setters(&keys)?, &v);
        s.to_case(None)?;
        Ok(s)
    }
}

/// Where downrange and crossrange are measured: the nominal impact point and the local horizontal directions
/// along and to the right of its final air-relative heading, all in Earth-fixed axes (flat Earth: the plane's
/// east-north-up axes). Offsets are projections on this tangent plane (for a 10 km miss on the round Earth
/// the difference from the geodesic distance is a few centimetres, ≈ d³/R²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactFrame {
    pub origin_e: Vec3<f64>,
    pub downrange_e: Vec3<f64>,
    pub crossrange_e: Vec3<f64>,
}

impl ImpactFrame {
    #[must_use]
    pub fn to_array(&self) -> [f64; 9] {
        let (a, b, c) = (self.origin_e, self.downrange_e, self.crossrange_e);
        [a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]]
    }

    #[must_use]
    pub fn from_array(v: &[f64; 9]) -> Self {
        Self {
            origin_e: quatdyn_rot::Vec3([v[0], v[1], v[2]]),
            downrange_e: quatdyn_rot::Vec3([v[3], v[4], v[5]]),
            crossrange_e: quatdyn_rot::Vec3([v[6], v[7], v[8]]),
        }
    }

    /// The frame at the last row of a run table (the nominal run's).
    pub fn at_end(case: &EntryCase, rows: &[Row]) -> Result<Self, SimError> {
        let last = rows.last().ok_or_else(|| SimError::BadParameter("the nominal run has no samples".into()))?;
        let (s_az, c_az) = last.heading.to_radians().sin_cos();
        // ENU: downrange (sin az, cos az, 0), right of track (cos az, −sin az, 0)
        let (d_enu, x_enu) = ([s_az, c_az, 0.0], [c_az, -s_az, 0.0]);
        let (d, x) = match case.earth {
            // on the sphere the latitude is geocentric, which is what the ENU formula then takes
            Earth::Ellipsoid { .. } | Earth::Sphere { .. } => {
                let q = q_ecef_enu(last.latitude.to_radians(), last.longitude.to_radians());
                (q.rotate_vector(d_enu), q.rotate_vector(x_enu))
            }
            Earth::Flat { .. } => (Vec3(d_enu), Vec3(x_enu)),
        };
        Ok(Self {
            origin_e: quatdyn_rot::Vec3([last.x_ecef, last.y_ecef, last.z_ecef]),
            downrange_e: d,
            crossrange_e: x,
        })
    }

    /// (downrange, crossrange) of an Earth-fixed position (m).
    #[must_use]
    pub fn offsets(&self, r_e: &[f64; 3]) -> (f64, f64) {
        let d = [r_e[0] - self.origin_e[0], r_e[1] - self.origin_e[1], r_e[2] - self.origin_e[2]];
        (dot(&d, &self.downrange_e), dot(&d, &self.crossrange_e))
    }
}

/// Name of the α_t-envelope figure at `altitude` (m): `alpha_envelope_30km`, `alpha_envelope_2.5km`.
#[must_use]
pub fn envelope_name(altitude: f64) -> String {
    format!("alpha_envelope_{}km", altitude / 1e3)
}

/// The figures of merit of a run, in this order (name, unit, description), then one α_t envelope per chosen
/// altitude (deg). Impact values are NaN when the run did not end at the stop altitude.
pub const FIGURES: &[(&str, &str, &str)] = &[
    ("impact_latitude", "deg", "geodetic latitude at impact"),
    ("impact_longitude", "deg", "longitude at impact"),
    ("impact_time", "s", "time of impact"),
    ("impact_speed", "m/s", "air-relative speed at impact"),
    ("downrange", "m", "impact point along the nominal impact heading from the nominal impact point"),
    ("crossrange", "m", "impact point to the right of the nominal impact heading"),
    ("peak_axial_load", "g", "largest axial deceleration"),
    ("peak_axial_load_altitude", "m", "altitude of the largest axial deceleration"),
    ("peak_dynamic_pressure", "Pa", "largest dynamic pressure"),
    ("peak_dynamic_pressure_altitude", "m", "altitude of the largest dynamic pressure"),
    ("spin_at_impact", "Hz", "body spin rate p / 2 pi at the end of the run"),
    ("roll_resonance_altitude", "m", "altitude where |p| crosses the pitch frequency (NaN if it does not)"),
    ("flight_time", "s", "time at the end of the run"),
    ("final_altitude", "m", "altitude at the end of the run"),
    ("mass", "kg", "vehicle mass"),
    ("cg_offset", "m", "CG distance from the symmetry axis"),
];

/// One run's figures of merit ([`FIGURES`], then the envelopes at `alpha_altitudes`) from `rows`, the run's
/// [`EntryCase::step_table`] (every integrator step: no figure depends on the output interval).
#[must_use]
pub fn figures(
    case: &EntryCase,
    traj: &Trajectory,
    rows: &[Row],
    frame: Option<&ImpactFrame>,
    alpha_altitudes: &[f64],
) -> Vec<f64> {
    let nan = f64::NAN;
    let last = rows.last().copied().unwrap_or(Row::NAN);
    let peak = |column: fn(&Row) -> f64| {
        let (i, v) = crate::summary::peak(rows, column);
        (rows.get(i).map_or(nan, |r| r.altitude), v)
    };
    let (h_al, al) = peak(|r| r.axial_load);
    let (h_q, q) = peak(|r| r.dynamic_pressure);
    let impact = traj.stopped_by.as_str() == "altitude" && !rows.is_empty();
    let only = |x: f64| if impact { x } else { nan };
    let (down, cross) = match frame {
        Some(f) if impact => f.offsets(&[last.x_ecef, last.y_ecef, last.z_ecef]),
        _ => (nan, nan),
    };
    let resonance = crate::summary::roll_resonance_altitude(rows);
    let cg = case.vehicle.mass.cg_b();
    let mut v = vec![
        only(last.latitude),
        only(last.longitude),
        only(last.t),
        only(last.speed),
        down,
        cross,
        al,
        h_al,
        q,
        h_q,
        last.p / TAU,
        resonance,
        last.t,
        last.altitude,
        case.vehicle.mass.mass(),
        cg[1].hypot(cg[2]),
    ];
    v.extend(alpha_altitudes.iter().map(|&h| alpha_envelope(rows, h).to_degrees()));
    v
}

/// Rows at least `interval` apart in time (the first and last always kept): a kept history's decimation.
#[must_use]
pub fn decimate(rows: &[Row], interval: f64) -> Vec<Row> {
    let mut out = Vec::new();
    let mut next = f64::NEG_INFINITY;
    for (i, r) in rows.iter().enumerate() {
        // a relative slack so sample times k·dt that round below the next multiple are not skipped
        if r.t >= next - 1e-9 * interval.max(1.0) || i + 1 == rows.len() {
            out.push(*r);
            next = r.t + interval;
        }
    }
    out
}

/// One run of a chunk: its figures (NaN-filled for a failed run), stop reason or error, kept history.
#[derive(Clone, Debug)]
pub struct RunOutput {
    pub figures: Vec<f64>,
    pub result: Result<&'static str, String>,
    pub history: Option<Vec<Row>>,
}

/// What a chunk needs besides its values: the setters of the dispersed numbers, the impact frame, the envelope
/// altitudes.
#[derive(Clone, Debug)]
pub struct ChunkSpec<'a> {
    pub setters: &'a [Setter],
    pub frame: Option<ImpactFrame>,
    pub alpha_altitudes: &'a [f64],
}

type Outcome = (Vec<f64>, &'static str, Option<Vec<Row>>);

/// Runs one set of values (one per key); a failure is an `Err` message in the output, never a panic.
#[must_use]
pub fn run_values(t: &Template, spec: &ChunkSpec<'_>, values: &[f64], keep: Option<f64>) -> RunOutput {
    let n_fig = FIGURES.len() + spec.alpha_altitudes.len();
    let attempt = || -> Result<Outcome, SimError> {
        let mut case = t.case(spec.setters, values)?;
        // the figures come from the integrator's steps; output samples are only worth their dense-output work
        // when the run's history is kept (the steps, and so the figures, are the same either way)
        if keep.is_none() {
            case.output_dt = None;
        }
        let traj = case.run()?;
        let f = figures(&case, &traj, &case.step_table(&traj)?, spec.frame.as_ref(), spec.alpha_altitudes);
        let history = match keep {
            Some(dt) => Some(decimate(&case.table(&traj)?, dt)),
            None => None,
        };
        Ok((f, traj.stopped_by.as_str(), history))
    };
    match attempt() {
        Ok((figures, stop, history)) => RunOutput { figures, result: Ok(stop), history },
        Err(e) => RunOutput { figures: vec![f64::NAN; n_fig], result: Err(e.to_string()), history: None },
    }
}

/// Runs `keep.len()` runs in order: run i takes `values[i·k .. (i+1)·k]` for the k keys (a short `values` makes
/// the runs it cannot fill fail); `keep[i]` = keep run i's history at that interval.
#[must_use]
pub fn run_chunk(t: &Template, spec: &ChunkSpec<'_>, values: &[f64], keep: &[Option<f64>]) -> Vec<RunOutput> {
    let k = spec.setters.len();
    let n_fig = FIGURES.len() + spec.alpha_altitudes.len();
    keep.iter()
        .enumerate()
        .map(|(i, kp)| match values.get(i * k..(i + 1) * k) {
            Some(v) => run_values(t, spec, v, *kp),
            None => RunOutput {
                figures: vec![f64::NAN; n_fig],
                result: Err(format!("run {i} of the chunk has no values")),
                history: None,
            },
        })
        .collect()
}
