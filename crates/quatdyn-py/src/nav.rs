//! Kernels of `quatdyn.navigation`: a whole strapdown run, or the generator's, in one call without the GIL.
//! A navigation state crosses as 11 numbers: lat, lon (rad), h (m), v_ned (m/s), q_nb (w, x, y, z), wander (rad).

use pyo3::prelude::*;
use quatdyn_est::filter::Method;
use quatdyn_nav::increments::{rotation_vector, Coning};
use quatdyn_nav::ins_gnss::{self, GnssFix, ImuNoise, InsGnssError, Settings};
use quatdyn_nav::trajectory::{generate, Segment, Start};
use quatdyn_nav::{Increment, Ins, NavError, NavState, Vertical};
use quatdyn_rot::{Quaternion, UnitQuaternion};

use crate::errors;
use crate::ffi::{guarded, ro, slice, to_py, Out};

fn nav_message(e: NavError) -> &'static str {
    match e {
        NavError::NonFinite => "NaN or infinity, or a time step that is not positive",
        NavError::Samples => "the number of samples does not fit the coning algorithm",
        NavError::BadState => "a latitude beyond ±90° or a zero attitude quaternion",
    }
}

fn coning(n: i64) -> PyResult<Coning> {
    match n {
        0 => Ok(Coning::PreviousSample),
        1..=4 => Ok(Coning::Samples(n as usize)),
        _ => Err(errors::input(format!("coning must be 1–4 samples per update (or 0: previous sample), got {n}"))),
    }
}

/// The 10 numbers of a start (lat, lon rad, h m, v_ned m/s, q_nb w x y z) as a state; q_nb normalized here.
fn start_state(initial: &[f64; 10]) -> PyResult<NavState<f64>> {
    let q = Quaternion::new(initial[6], initial[7], initial[8], initial[9]);
    let q_nb = UnitQuaternion::new_normalize(q).map_err(|_| errors::input("q_nb has zero norm"))?;
    NavState::from_geodetic(initial[0], initial[1], initial[2], [initial[3], initial[4], initial[5]], q_nb)
        .map_err(|e| errors::input(format!("initial state: {}", nav_message(e))))
}

fn row(s: &NavState<f64>) -> [f64; 11] {
    let (lat, lon, wander, v, q_nb) = s.geodetic();
    let q = q_nb.to_array();
    [lat, lon, s.h, v[0], v[1], v[2], q[0], q[1], q[2], q[3], wander]
}

/// Strapdown over the increments (N, 3) with sample times t (N+1,): one row per update, the initial state first.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn nav_strapdown<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    delta_theta_b: &Bound<'py, PyAny>,
    delta_v_b: &Bound<'py, PyAny>,
    initial: [f64; 10],
    samples: i64,
    sculling: bool,
    exact: bool,
    wander: bool,
    held: bool,
    baro: Option<&Bound<'py, PyAny>>,
    tau: f64,
) -> PyResult<Out<'py>> {
    let c = coning(samples)?;
    let mut ba = baro.map(ro).transpose()?;
    if let Some(b) = ba.as_mut() {
        b.hold()?;
    }
    let bh: Option<Vec<f64>> = match ba.as_ref() {
        Some(b) => Some(slice(b, "baro", &[])?.to_vec()),
        None => None,
    };
    let (mut ta, mut tha, mut dva) = (ro(t)?, ro(delta_theta_b)?, ro(delta_v_b)?);
    ta.hold()?;
    tha.hold()?;
    dva.hold()?;
    let (ts, th, dv) = (slice(&ta, "t", &[])?, slice(&tha, "delta_theta_b", &[3])?, slice(&dva, "delta_v_b", &[3])?);
    let n = th.len() / 3;
    if bh.as_ref().is_some_and(|b| b.len() != n + 1) {
        return Err(errors::input("baro needs one height per sample time, like t"));
    }
    if dv.len() != th.len() || ts.len() != n + 1 {
        return Err(errors::input(format!(
            "t has {} times, delta_theta_b {} and delta_v_b {} samples: t needs one more time than samples",
            ts.len(),
            n,
            dv.len() / 3
        )));
    }
    let start = start_state(&initial)?;
    let per = c.samples();
    let updates = n / per;
    let res = guarded(py, "strapdown", move || -> Result<Vec<f64>, (usize, NavError)> {
        let mut ins = Ins::new(start, c);
        ins.sculling = sculling;
        ins.exact_rotation = exact;
        ins.wander_azimuth = wander;
        if held {
            ins.vertical = Vertical::Held;
        } else if bh.is_some() {
            ins.vertical = Vertical::Baro { tau };
        }
        let mut out = Vec::with_capacity((updates + 1) * 11);
        out.extend_from_slice(&row(&ins.state));
        let mut buf = [Increment::default(); 4];
        for k in 0..updates {
            for (i, b) in buf.iter_mut().take(per).enumerate() {
                let j = k * per + i;
                *b = Increment {
                    delta_theta_b: [th[3 * j], th[3 * j + 1], th[3 * j + 2]],
                    delta_v_b: [dv[3 * j], dv[3 * j + 1], dv[3 * j + 2]],
                };
            }
            let dt = ts[(k + 1) * per] - ts[k * per];
            let baro_h = bh.as_ref().map(|b| b[(k + 1) * per]);
            ins.step(&buf[..per], dt, baro_h).map_err(|e| (k * per, e))?;
            out.extend_from_slice(&row(&ins.state));
        }
        Ok(out)
    })?;
    match res {
        Ok(v) => to_py(py, v, &[updates + 1, 11]),
        Err((j, e)) => Err(errors::input(format!("sample {j}: {}", nav_message(e)))),
    }
}

/// The N-sample algorithm's rotation vectors of consecutive groups of `samples` increments: (len // N, 3).
#[pyfunction]
pub fn nav_rotation_increments<'py>(
    py: Python<'py>,
    delta_theta_b: &Bound<'py, PyAny>,
    samples: i64,
) -> PyResult<Out<'py>> {
    let c = coning(samples)?;
    let mut a = ro(delta_theta_b)?;
    a.hold()?;
    let th = slice(&a, "delta_theta_b", &[3])?;
    let per = c.samples();
    let groups = th.len() / 3 / per;
    let v = guarded(py, "rotation_increments", move || {
        let mut out = Vec::with_capacity(groups * 3);
        let mut prev: Option<[f64; 3]> = None;
        for k in 0..groups {
            let d: Vec<[f64; 3]> = (0..per)
                .map(|i| {
                    let j = k * per + i;
                    [th[3 * j], th[3 * j + 1], th[3 * j + 2]]
                })
                .collect();
            out.extend_from_slice(&rotation_vector(c, &d, prev.as_ref()));
            prev = d.last().copied();
        }
        out
    })?;
    to_py(py, v, &[groups, 3])
}

/// The generator: start (lat, lon rad, h m, speed m/s, heading, pitch rad), segments (K, 4) of (duration s,
/// accel m/s², yaw rate, pitch rate rad/s), rate Hz → (delta_theta_b (N, 3), delta_v_b (N, 3), truth (N+1, 11)).
#[pyfunction]
pub fn nav_imu_from_trajectory<'py>(
    py: Python<'py>,
    start: [f64; 6],
    segments: &Bound<'py, PyAny>,
    rate_hz: f64,
) -> PyResult<(Out<'py>, Out<'py>, Out<'py>)> {
    let a = ro(segments)?;
    let s = slice(&a, "segments", &[4])?;
    let segs: Vec<Segment> =
        s.chunks_exact(4).map(|c| Segment { duration: c[0], accel: c[1], yaw_rate: c[2], pitch_rate: c[3] }).collect();
    let st = Start { lat: start[0], lon: start[1], h: start[2], speed: start[3], heading: start[4], pitch: start[5] };
    let g = guarded(py, "imu_from_trajectory", move || generate(&st, &segs, rate_hz))?
        .map_err(|e| errors::input(format!("trajectory: {}", nav_message(e))))?;
    let n = g.increments.len();
    let th: Vec<f64> = g.increments.iter().flat_map(|i| i.delta_theta_b).collect();
    let dv: Vec<f64> = g.increments.iter().flat_map(|i| i.delta_v_b).collect();
    let truth: Vec<f64> = g.truth.iter().flat_map(row).collect();
    Ok((to_py(py, th, &[n, 3])?, to_py(py, dv, &[n, 3])?, to_py(py, truth, &[n + 1, 11])?))
}

fn ins_gnss_message(e: InsGnssError) -> String {
    match e {
        InsGnssError::Imu(j, e) => format!("IMU sample {j}: {}", nav_message(e)),
        InsGnssError::Gnss(i, why) => format!("GNSS fix {i}: {why}"),
        InsGnssError::Filter(why) => format!("the filter failed: {why}"),
        InsGnssError::Setting(why) => why.to_string(),
    }
}

/// INS/GNSS over a whole run. gnss (K, 13): t, lat, lon (rad), h, σ_pos (3), v_ned (3, NaN if none), σ_vel (3);
/// noise: arw, vrw, gyro_bias, gyro_bias_tau, accel_bias, accel_bias_tau. Returns (t (M,), rows (M, 11),
/// biases (M, 6), sigma (M, 15), nis (K, 3): t, NIS, dimension).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn nav_ins_gnss<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    delta_theta_b: &Bound<'py, PyAny>,
    delta_v_b: &Bound<'py, PyAny>,
    initial: [f64; 10],
    sigma0: [f64; 15],
    gnss: &Bound<'py, PyAny>,
    noise: [f64; 6],
    samples: i64,
    method: &str,
    lever_arm_b: [f64; 3],
    interval: f64,
    smooth: bool,
) -> PyResult<(Out<'py>, Out<'py>, Out<'py>, Out<'py>, Out<'py>)> {
    let c = coning(samples)?;
    let method = match method {
        "joseph" => Method::Joseph,
        "ud" => Method::Ud,
        other => return Err(errors::input(format!("method must be 'joseph' or 'ud', got {other:?}"))),
    };
    let (mut ta, mut tha, mut dva, mut ga) = (ro(t)?, ro(delta_theta_b)?, ro(delta_v_b)?, ro(gnss)?);
    ta.hold()?;
    tha.hold()?;
    dva.hold()?;
    ga.hold()?;
    let (ts, th, dv) = (slice(&ta, "t", &[])?, slice(&tha, "delta_theta_b", &[3])?, slice(&dva, "delta_v_b", &[3])?);
    let gs = slice(&ga, "gnss", &[13])?;
    let imu: Vec<Increment<f64>> = th
        .chunks_exact(3)
        .zip(dv.chunks_exact(3))
        .map(|(a, b)| Increment { delta_theta_b: [a[0], a[1], a[2]], delta_v_b: [b[0], b[1], b[2]] })
        .collect();
    let fixes: Vec<GnssFix> = gs
        .chunks_exact(13)
        .map(|g| GnssFix {
            t: g[0],
            lat: g[1],
            lon: g[2],
            h: g[3],
            sigma_pos: [g[4], g[5], g[6]],
            v_ned: if g[7].is_nan() { None } else { Some([g[7], g[8], g[9]]) },
            sigma_vel: [g[10], g[11], g[12]],
        })
        .collect();
    let start = start_state(&initial)?;
    let noise = ImuNoise {
        arw: noise[0],
        vrw: noise[1],
        gyro_bias: noise[2],
        gyro_bias_tau: noise[3],
        accel_bias: noise[4],
        accel_bias_tau: noise[5],
    };
    let settings = Settings { coning: c, method, lever_arm_b, interval, smooth };
    let out = guarded(py, "ins_gnss", move || ins_gnss::run(start, &sigma0, ts, &imu, &fixes, &noise, &settings))?
        .map_err(|e| errors::input(ins_gnss_message(e)))?;
    let m = out.epochs.len();
    let tt: Vec<f64> = out.epochs.iter().map(|e| e.t).collect();
    let rows: Vec<f64> = out.epochs.iter().flat_map(|e| row(&e.state)).collect();
    let bias: Vec<f64> = out.epochs.iter().flat_map(|e| e.gyro_bias.into_iter().chain(e.accel_bias)).collect();
    let sigma: Vec<f64> = out.epochs.iter().flat_map(|e| e.sigma).collect();
    let nis: Vec<f64> = out.nis.iter().flat_map(|(t, n, d)| [*t, *n, *d as f64]).collect();
    Ok((
        to_py(py, tt, &[m])?,
        to_py(py, rows, &[m, 11])?,
        to_py(py, bias, &[m, 6])?,
        to_py(py, sigma, &[m, 15])?,
        to_py(py, nis, &[out.nis.len(), 3])?,
    ))
}

/// Coarse alignment at rest from the mean specific force and rate (body axes): q_nb (w, x, y, z).
#[pyfunction]
pub fn nav_coarse_align(f_b: [f64; 3], omega_b: [f64; 3]) -> PyResult<[f64; 4]> {
    quatdyn_nav::alignment::coarse_align(&f_b, &omega_b).map(|q| q.to_array()).map_err(|_| {
        errors::input("coarse alignment needs finite means, gravity, and a horizontal Earth rate (none at a pole)")
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(nav_coarse_align, m)?)?;
    m.add_function(wrap_pyfunction!(nav_ins_gnss, m)?)?;
    m.add_function(wrap_pyfunction!(nav_strapdown, m)?)?;
    m.add_function(wrap_pyfunction!(nav_rotation_increments, m)?)?;
    m.add_function(wrap_pyfunction!(nav_imu_from_trajectory, m)?)?;
    Ok(())
}
