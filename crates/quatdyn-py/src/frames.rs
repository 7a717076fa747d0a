//! Kernels of `quatdyn.frames`. Angles arrive in radians times `scale` (so degrees cost no extra pass); an item
//! that fails names its index and the reason.

use pyo3::prelude::*;
use quatdyn_frames::earth::{self, RadarFace, RadarMeasurement, Site};
use quatdyn_frames::eci;
use quatdyn_frames::gravity::ZonalGravity;
use quatdyn_frames::orbit::{self, Elements};
use quatdyn_frames::sensor::{FieldOfView, Sensor, Spheroid};
use quatdyn_frames::time::{self, Epoch, TimeOffsets};
use quatdyn_frames::FrameError;

use crate::errors;
use crate::ffi::{map_items, ItemReason, Out};

impl ItemReason for FrameError {
    fn message(self, what: &str, i: usize) -> String {
        format!("`{what}` item {i}: {self}")
    }
}

/// Each item of `obj` (K numbers, trailing dims `tail`) to O numbers; the lowest failing index is reported.
fn map_frames<'py, const K: usize, const O: usize, F>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    name: &str,
    tail: &[usize],
    out_tail: &[usize],
    f: F,
) -> PyResult<Out<'py>>
where
    F: Fn([f64; K]) -> Result<[f64; O], FrameError> + Sync + Send,
{
    map_items(py, obj, name, tail, out_tail, f)
}

fn frame_err(e: FrameError) -> PyErr {
    errors::input(e.to_string())
}

#[pyfunction]
pub fn geodetic_to_ecef<'py>(py: Python<'py>, lla: &Bound<'py, PyAny>, scale: f64) -> PyResult<Out<'py>> {
    map_frames::<3, 3, _>(py, lla, "lat, lon, h", &[3], &[3], |[la, lo, h]| {
        earth::geodetic_to_ecef(la * scale, lo * scale, h).map(Into::into)
    })
}

#[pyfunction]
pub fn ecef_to_geodetic<'py>(py: Python<'py>, xyz: &Bound<'py, PyAny>, scale: f64) -> PyResult<Out<'py>> {
    map_frames::<3, 3, _>(py, xyz, "xyz", &[3], &[3], |r| {
        let [la, lo, h] = earth::ecef_to_geodetic(&r)?.0;
        Ok([la / scale, lo / scale, h])
    })
}

/// ECEF → local (ENU, or NED with `ned`) at a site given in radians.
#[pyfunction]
#[pyo3(signature = (xyz, site, ned, vector=false))]
pub fn ecef_to_local<'py>(
    py: Python<'py>,
    xyz: &Bound<'py, PyAny>,
    site: [f64; 3],
    ned: bool,
    vector: bool,
) -> PyResult<Out<'py>> {
    let s = Site::new(site[0], site[1], site[2]).map_err(frame_err)?;
    map_frames::<3, 3, _>(py, xyz, "xyz", &[3], &[3], move |r| {
        // points are relative to the site; free vectors (velocities) only rotate
        let [e, n, u] = if vector { s.ecef_to_enu_vector(&r) } else { s.ecef_to_enu(&r) }.0;
        Ok(if ned { [n, e, -u] } else { [e, n, u] })
    })
}

#[pyfunction]
pub fn local_to_ecef<'py>(py: Python<'py>, local: &Bound<'py, PyAny>, site: [f64; 3], ned: bool) -> PyResult<Out<'py>> {
    let s = Site::new(site[0], site[1], site[2]).map_err(frame_err)?;
    map_frames::<3, 3, _>(py, local, "local", &[3], &[3], move |v| {
        let enu = if ned { [v[1], v[0], -v[2]] } else { v };
        Ok(*s.enu_to_ecef(&enu))
    })
}

#[pyfunction]
pub fn enu_to_aer<'py>(py: Python<'py>, enu: &Bound<'py, PyAny>, scale: f64) -> PyResult<Out<'py>> {
    map_frames::<3, 3, _>(py, enu, "enu", &[3], &[3], |v| {
        let [a, e, r] = earth::enu_to_aer(&v).0;
        Ok([a / scale, e / scale, r])
    })
}

#[pyfunction]
pub fn aer_to_enu<'py>(py: Python<'py>, aer: &Bound<'py, PyAny>, scale: f64) -> PyResult<Out<'py>> {
    map_frames::<3, 3, _>(py, aer, "aer", &[3], &[3], |[a, e, r]| {
        if !(a.is_finite() && e.is_finite() && r.is_finite()) {
            return Err(FrameError::NonFinite("aer"));
        }
        Ok(*earth::aer_to_enu(&[a * scale, e * scale, r]))
    })
}

/// ENU state (..., 6) → radar (R, u_left, u_up, Ṙ, u̇_left, u̇_up) for a face at (azimuth, tilt) in radians.
#[pyfunction]
pub fn radar_measure<'py>(py: Python<'py>, state: &Bound<'py, PyAny>, azimuth: f64, tilt: f64) -> PyResult<Out<'py>> {
    let face = RadarFace::new(azimuth, tilt).map_err(frame_err)?;
    map_frames::<6, 6, _>(py, state, "state", &[6], &[6], move |s| {
        let m = face.measure(&[s[0], s[1], s[2]], &[s[3], s[4], s[5]])?;
        Ok([m.range, m.u_left, m.u_up, m.range_rate, m.u_left_rate, m.u_up_rate])
    })
}

#[pyfunction]
pub fn radar_unmeasure<'py>(py: Python<'py>, meas: &Bound<'py, PyAny>, azimuth: f64, tilt: f64) -> PyResult<Out<'py>> {
    let face = RadarFace::new(azimuth, tilt).map_err(frame_err)?;
    map_frames::<6, 6, _>(py, meas, "measurement", &[6], &[6], move |m| {
        let m = RadarMeasurement {
            range: m[0],
            u_left: m[1],
            u_up: m[2],
            range_rate: m[3],
            u_left_rate: m[4],
            u_up_rate: m[5],
        };
        let (r, v) = face.unmeasure(&m)?;
        Ok([r[0], r[1], r[2], v[0], v[1], v[2]])
    })
}

/// q_enu_radar (scalar-first) of a face at (azimuth, tilt) in radians.
#[pyfunction]
pub fn radar_attitude(azimuth: f64, tilt: f64) -> PyResult<[f64; 4]> {
    Ok(RadarFace::new(azimuth, tilt).map_err(frame_err)?.q_enu_radar.to_array())
}

/// Epochs (..., 4) = (tt1, tt2, ut1_1, ut1_2) from (..., 4) = (UTC MJD, UTC seconds of the day, UT1 − UTC,
/// TAI − UTC); a NaN in the last column takes the built-in leap-second table.
#[pyfunction]
pub fn epochs_from_utc<'py>(py: Python<'py>, items: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map_frames::<4, 4, _>(py, items, "utc", &[4], &[4], |[mjd, sec, dut1, dat]| {
        if !mjd.is_finite() || mjd.fract() != 0.0 {
            return Err(FrameError::NonFinite("MJD"));
        }
        let offsets = TimeOffsets { ut1_minus_utc: Some(dut1), tai_minus_utc: (!dat.is_nan()).then_some(dat) };
        let e = Epoch::from_utc_mjd(mjd as i64, sec, offsets)?;
        Ok([e.tt.0, e.tt.1, e.ut1.0, e.ut1.1])
    })
}

fn epoch_of(e: [f64; 4]) -> Result<Epoch, FrameError> {
    if e.iter().any(|x| !x.is_finite()) {
        return Err(FrameError::NonFinite("epoch"));
    }
    Ok(Epoch { tt: (e[0], e[1]), ut1: (e[2], e[3]), ut1_assumed: false })
}

/// Earth rotation angle (what = 0), GMST (1) or GAST (2), rad, of epochs (..., 4) = (tt1, tt2, ut1_1, ut1_2).
#[pyfunction]
pub fn sidereal<'py>(py: Python<'py>, epochs: &Bound<'py, PyAny>, what: u8) -> PyResult<Out<'py>> {
    map_frames::<4, 1, _>(py, epochs, "epochs", &[4], &[], move |e| {
        let e = epoch_of(e)?;
        Ok([match what {
            0 => time::earth_rotation_angle(&e),
            1 => time::gmst(&e),
            _ => eci::gast(&e),
        }])
    })
}

/// GCRS → ITRS matrices (..., 3, 3) of epochs (..., 4); polar motion (x_p, y_p) in rad or None.
#[pyfunction]
#[pyo3(signature = (epochs, polar=None))]
pub fn gcrs_to_itrs_matrix<'py>(
    py: Python<'py>,
    epochs: &Bound<'py, PyAny>,
    polar: Option<(f64, f64)>,
) -> PyResult<Out<'py>> {
    map_frames::<4, 9, _>(py, epochs, "epochs", &[4], &[3, 3], move |e| {
        let c = eci::gcrs_to_itrs_matrix(&epoch_of(e)?, polar);
        Ok([c[0][0], c[0][1], c[0][2], c[1][0], c[1][1], c[1][2], c[2][0], c[2][1], c[2][2]])
    })
}

/// Launch-frame ↔ ECEF states (..., 7) = (t, r, v) → (..., 6).
#[pyfunction]
pub fn launch_ecef<'py>(py: Python<'py>, trv: &Bound<'py, PyAny>, to_ecef: bool) -> PyResult<Out<'py>> {
    map_frames::<7, 6, _>(py, trv, "t, r, v", &[7], &[6], move |s| {
        if s.iter().any(|x| !x.is_finite()) {
            return Err(FrameError::NonFinite("state"));
        }
        let (r, v) = ([s[1], s[2], s[3]], [s[4], s[5], s[6]]);
        let (a, b) =
            if to_ecef { eci::launch_to_ecef_state(s[0], &r, &v) } else { eci::ecef_to_launch_state(s[0], &r, &v) };
        Ok([a[0], a[1], a[2], b[0], b[1], b[2]])
    })
}

/// Elements (..., 6) = (a, e, i, Ω, ω, ν) → state (..., 6).
#[pyfunction]
pub fn elements_to_state<'py>(py: Python<'py>, el: &Bound<'py, PyAny>, mu: f64) -> PyResult<Out<'py>> {
    map_frames::<6, 6, _>(py, el, "elements", &[6], &[6], move |e| {
        let el = Elements { a: e[0], e: e[1], i: e[2], raan: e[3], argp: e[4], nu: e[5] };
        let (r, v) = orbit::elements_to_state(&el, mu)?;
        Ok([r[0], r[1], r[2], v[0], v[1], v[2]])
    })
}

/// State (..., 6) → (a, e, i, Ω, ω, ν, p, circular, equatorial) (..., 9).
#[pyfunction]
pub fn state_to_elements<'py>(py: Python<'py>, rv: &Bound<'py, PyAny>, mu: f64) -> PyResult<Out<'py>> {
    map_frames::<6, 9, _>(py, rv, "state", &[6], &[9], move |s| {
        let o = orbit::state_to_elements(&[s[0], s[1], s[2]], &[s[3], s[4], s[5]], mu)?;
        let e = o.elements;
        Ok([
            e.a,
            e.e,
            e.i,
            e.raan,
            e.argp,
            e.nu,
            o.p,
            f64::from(u8::from(o.circular)),
            f64::from(u8::from(o.equatorial)),
        ])
    })
}

/// (M, e) (..., 2) → eccentric or hyperbolic anomaly (kind 0) or true anomaly (kind 1).
#[pyfunction]
pub fn kepler<'py>(py: Python<'py>, me: &Bound<'py, PyAny>, kind: u8) -> PyResult<Out<'py>> {
    map_frames::<2, 1, _>(py, me, "mean anomaly, e", &[2], &[], move |[m, e]| {
        Ok([if kind == 0 { orbit::solve_kepler(m, e)? } else { orbit::mean_to_true_anomaly(m, e)? }])
    })
}

/// Zonal gravity (point mass, J2, or J2–J4 for degree 1, 2, 4) at ECEF positions (..., 3), m/s².
#[pyfunction]
pub fn gravity_ecef<'py>(py: Python<'py>, xyz: &Bound<'py, PyAny>, degree: usize, mu: f64) -> PyResult<Out<'py>> {
    if !(1..=4).contains(&degree) {
        return Err(errors::input("gravity degree must be 1 (point mass), 2 (J2), 3 (J3) or 4 (J4)"));
    }
    let g = ZonalGravity { degree, mu, ..ZonalGravity::j4() };
    map_frames::<3, 3, _>(py, xyz, "xyz", &[3], &[3], move |r| g.acceleration(&r).map(Into::into))
}

/// Lines of sight (N, 6) = (origin, direction) against the spheroid (a, b): (N, 7) = (point, range, incidence,
/// geodetic latitude and longitude on that spheroid in rad),
/// NaN where the line misses or points away.
#[pyfunction]
pub fn spheroid_intersect<'py>(py: Python<'py>, rays: &Bound<'py, PyAny>, a: f64, b: f64) -> PyResult<Out<'py>> {
    let sph = Spheroid::new(a, b).map_err(frame_err)?;
    map_frames::<6, 7, _>(py, rays, "rays", &[6], &[7], move |r| {
        Ok(match sph.intersect(&[r[0], r[1], r[2]], &[r[3], r[4], r[5]])? {
            Some(i) => [i.point[0], i.point[1], i.point[2], i.range, i.incidence, i.latitude, i.longitude],
            None => [f64::NAN; 7],
        })
    })
}

/// `n` limb points (n, 3) seen from `origin` (3,).
#[pyfunction]
pub fn spheroid_limb<'py>(py: Python<'py>, origin: [f64; 3], n: usize, a: f64, b: f64) -> PyResult<Out<'py>> {
    let sph = Spheroid::new(a, b).map_err(frame_err)?;
    let pts = sph.limb(&origin, n).map_err(frame_err)?;
    crate::ffi::to_py(py, pts.iter().flat_map(|p| p.0).collect(), &[n, 3])
}

/// Body-axes directions (N, 3) seen by a sensor mounted by `q_bs` (w, x, y, z) with field of view `fov`
/// ("cone", half-angle, unused) or ("rectangle", half_x, half_y): (N, 6) = (off-boresight, clock, direction in
/// sensor axes, 1 inside the field of view else 0).
#[pyfunction]
pub fn sensor_look<'py>(
    py: Python<'py>,
    q_bs: [f64; 4],
    fov: (String, f64, f64),
    dirs_b: &Bound<'py, PyAny>,
) -> PyResult<Out<'py>> {
    let q = quatdyn_rot::UnitQuaternion::from_wxyz(q_bs[0], q_bs[1], q_bs[2], q_bs[3])
        .map_err(|_| errors::input("`q_bs` must be a finite non-zero quaternion (w, x, y, z)"))?;
    let f = match fov.0.as_str() {
        "cone" => FieldOfView::Cone { half_angle: fov.1 },
        "rectangle" => FieldOfView::Rectangle { half_x: fov.1, half_y: fov.2 },
        other => return Err(errors::input(format!("unknown field of view `{other}`; use 'cone' or 'rectangle'"))),
    };
    let sensor = Sensor::new(q, f).map_err(frame_err)?;
    map_frames::<3, 6, _>(py, dirs_b, "dirs_b", &[3], &[6], move |d| {
        let l = sensor.look(&d)?;
        let inside = if sensor.contains(&d)? { 1.0 } else { 0.0 };
        Ok([l.off_boresight, l.clock, l.direction_s[0], l.direction_s[1], l.direction_s[2], inside])
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(spheroid_intersect, m)?)?;
    m.add_function(wrap_pyfunction!(spheroid_limb, m)?)?;
    m.add_function(wrap_pyfunction!(sensor_look, m)?)?;
    m.add_function(wrap_pyfunction!(geodetic_to_ecef, m)?)?;
    m.add_function(wrap_pyfunction!(ecef_to_geodetic, m)?)?;
    m.add_function(wrap_pyfunction!(ecef_to_local, m)?)?;
    m.add_function(wrap_pyfunction!(local_to_ecef, m)?)?;
    m.add_function(wrap_pyfunction!(enu_to_aer, m)?)?;
    m.add_function(wrap_pyfunction!(aer_to_enu, m)?)?;
    m.add_function(wrap_pyfunction!(radar_measure, m)?)?;
    m.add_function(wrap_pyfunction!(radar_unmeasure, m)?)?;
    m.add_function(wrap_pyfunction!(radar_attitude, m)?)?;
    m.add_function(wrap_pyfunction!(epochs_from_utc, m)?)?;
    m.add_function(wrap_pyfunction!(sidereal, m)?)?;
    m.add_function(wrap_pyfunction!(gcrs_to_itrs_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(launch_ecef, m)?)?;
    m.add_function(wrap_pyfunction!(elements_to_state, m)?)?;
    m.add_function(wrap_pyfunction!(state_to_elements, m)?)?;
    m.add_function(wrap_pyfunction!(kepler, m)?)?;
    m.add_function(wrap_pyfunction!(gravity_ecef, m)?)?;
    m.add("OMEGA_EARTH_WGS84", eci::OMEGA_EARTH_WGS84)?;
    m.add("OMEGA_EARTH_ERA", eci::OMEGA_EARTH_ERA)?;
    m.add("MU_EARTH", orbit::MU_EARTH)?;
    Ok(())
}
