//! Monte Carlo support: a scenario's numeric parameters by dotted key, the scenario with some of them replaced,
//! and one run's figures of merit (impact point relative to the nominal's, peaks, α_t envelope at chosen
//! altitudes). Sampling and the engine live in Python (`quatdyn.montecarlo`, on Dask); a chunk of runs is one
//! call into [`run_chunk`].
//!
//! Keys are those of the resolved scenario (every default written out, the vehicle expanded):
//! `entry.flight_path_angle`, `vehicle.shell.thickness_nose`, `atmosphere.density_scale`, and a component by
//! name, `vehicle.component.warhead.mass`. Values are SI (angles in rad).
//!
//! ```
//! use quatdyn_sim::montecarlo::Template;
//! use quatdyn_sim::scenario::Scenario;
//! let t = Template::new(&Scenario::default()).unwrap();
//! let p = t.parameters();
//! let gamma = p.iter().find(|p| p.key == "entry.flight_path_angle").unwrap();
//! assert!((gamma.value - (-25f64).to_radians()).abs() < 1e-15 && gamma.unit == "rad");
//! let s = t.with_values(&[("entry.flight_path_angle".into(), -0.5)]).unwrap();
//! assert_eq!(s.entry.unwrap().flight_path_angle.0, -0.5);
//! ```

use core::f64::consts::TAU;

use quatdyn_frames::earth::q_ecef_enu;
use quatdyn_rot::vector::{dot, Vec3};

use crate::entry::{Earth, EntryCase, Trajectory};
use crate::error::SimError;
use crate::scenario::Scenario;
use crate::table::Row;
use crate::units::parse_any;

fn sc(msg: impl Into<String>) -> SimError {
    SimError::Scenario(msg.into())
}

/// One numeric scenario value: its dotted key, SI unit ("" when dimensionless) and nominal value in SI.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub key: String,
    pub unit: &'static str,
    pub value: f64,
}

/// A resolved scenario as a TOML table, parsed once and copied per run.
#[derive(Clone, Debug)]
pub struct Template {
    table: toml::Table,
}

impl Template {
    pub fn new(s: &Scenario) -> Result<Self, SimError> {
        let text = s.to_toml(None)?;
        let table = text.parse::<toml::Table>().map_err(|e| sc(format!("resolved scenario: {e}")))?;
        Ok(Self { table })
    }

    /// Every number and quantity of the resolved scenario, sorted by key.
    #[must_use]
    pub fn parameters(&self) -> Vec<Parameter> {
        let mut out = Vec::new();
        collect("", &self.table, &mut out);
        out
    }

    /// The scenario with `values` (key, SI value) replacing the resolved ones; validated like a parsed file.
    pub fn with_values(&self, values: &[(String, f64)]) -> Result<Scenario, SimError> {
        let mut t = self.table.clone();
        for (key, v) in values {
            let leaf = find_mut(&mut t, key).ok_or_else(|| sc(format!("unknown parameter key `{key}`")))?;
            *leaf = match leaf {
                toml::Value::String(s) => match parse_any(s) {
                    // `{:e}` is the shortest representation that parses back to the same f64
                    Some((_, dim)) => toml::Value::String(format!("{v:e} {}", dim.si())),
                    None => return Err(sc(format!("`{key}` is not a number"))),
                },
                toml::Value::Float(_) => toml::Value::Float(*v),
                _ => return Err(sc(format!("`{key}` is not a number"))),
            };
        }
        Scenario::from_toml(&toml::to_string(&t).map_err(|e| sc(format!("cannot write the scenario: {e}")))?)
    }
}

fn collect(prefix: &str, t: &toml::Table, out: &mut Vec<Parameter>) {
    for (k, v) in t {
        let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Float(x) => out.push(Parameter { key, unit: "", value: *x }),
            toml::Value::String(s) => {
                if let Some((x, dim)) = parse_any(s) {
                    out.push(Parameter { key, unit: dim.si(), value: x });
                }
            }
            toml::Value::Table(sub) => collect(&key, sub, out),
            // arrays of tables carrying a `name` (the vehicle's components) are addressed by that name
            toml::Value::Array(items) => {
                for it in items {
                    if let Some(sub) = it.as_table() {
                        if let Some(name) = sub.get("name").and_then(|n| n.as_str()) {
                            collect(&format!("{key}.{name}"), sub, out);
                        }
                    }
                }
            }
            _ => {}
        }
    }
}

fn find_mut<'a>(t: &'a mut toml::Table, key: &str) -> Option<&'a mut toml::Value> {
    let (head, rest) = match key.split_once('.') {
        Some((h, r)) => (h, Some(r)),
        None => (key, None),
    };
    let v = t.get_mut(head)?;
    match (v, rest) {
        (v @ (toml::Value::Float(_) | toml::Value::String(_)), None) => Some(v),
        (toml::Value::Table(sub), Some(r)) => find_mut(sub, r),
        (toml::Value::Array(items), Some(r)) => {
            let (name, field) = r.split_once('.')?;
            items
                .iter_mut()
                .filter_map(|i| i.as_table_mut())
                .find(|i| i.get("name").and_then(|n| n.as_str()) == Some(name))
                .and_then(|i| find_mut(i, field))
        }
        _ => None,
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

/// The largest α_t (rad) among samples within ±1 km of `altitude` (NaN when the run never passed there).
#[must_use]
pub fn alpha_envelope(rows: &[Row], altitude: f64) -> f64 {
    rows.iter()
        .filter(|r| (r.altitude - altitude).abs() <= 1e3)
        .map(|r| r.alpha_total)
        .fold(f64::NAN, f64::max)
        .to_radians()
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

/// What a chunk needs besides its values: the parameter keys, the impact frame, the envelope altitudes.
#[derive(Clone, Debug)]
pub struct ChunkSpec<'a> {
    pub keys: &'a [String],
    pub frame: Option<ImpactFrame>,
    pub alpha_altitudes: &'a [f64],
}

type Outcome = (Vec<f64>, &'static str, Option<Vec<Row>>);

/// Runs one set of values (one per key); a failure is an `Err` message in the output, never a panic.
#[must_use]
pub fn run_values(t: &Template, spec: &ChunkSpec<'_>, values: &[f64], keep: Option<f64>) -> RunOutput {
    let n_fig = FIGURES.len() + spec.alpha_altitudes.len();
    let attempt = || -> Result<Outcome, SimError> {
        let kv: Vec<(String, f64)> = spec.keys.iter().cloned().zip(values.iter().copied()).collect();
        let mut case = t.with_values(&kv)?.to_case(None)?;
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
    let k = spec.keys.len();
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
