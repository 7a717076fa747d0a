//! Kernels of `quatdyn.tracking`: the four-form Kalman filter as a Python object, a whole track in one call,
//! motion models and seed 001's radar-tracker geometry. Matrices cross as C-ordered float64 arrays.

use nalgebra::{DMatrix, DVector};
use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use quatdyn_est::filter::{KalmanFilter, Method};
use quatdyn_est::{batch, consistency, models, radar, EstError};

use crate::errors;
use crate::ffi::{ro, to_py, Out};

fn est_err(e: EstError) -> PyErr {
    errors::input(e.to_string())
}

fn mat(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<DMatrix<f64>> {
    let a = ro(obj)?;
    let shape = a.shape().to_vec();
    let s = a.as_slice().map_err(|_| errors::input(format!("`{name}` must be contiguous")))?;
    match shape.as_slice() {
        [r, c] => Ok(DMatrix::from_row_slice(*r, *c, s)),
        [n] => Ok(DMatrix::from_row_slice(1, *n, s)),
        [] => Ok(DMatrix::from_element(1, 1, s[0])),
        _ => Err(errors::input(format!("Expected `{name}` to be a matrix (2-D), got shape {shape:?}."))),
    }
}

fn vector(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<DVector<f64>> {
    let a = ro(obj)?;
    if a.ndim() > 1 {
        return Err(errors::input(format!("Expected `{name}` to be a vector (1-D), got shape {:?}.", a.shape())));
    }
    let s = a.as_slice().map_err(|_| errors::input(format!("`{name}` must be contiguous")))?;
    Ok(DVector::from_column_slice(s))
}

fn mat_out<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Out<'py>> {
    let (r, c) = m.shape();
    to_py(py, m.transpose().as_slice().to_vec(), &[r, c])
}

fn vec_out<'py>(py: Python<'py>, v: &DVector<f64>) -> PyResult<Out<'py>> {
    to_py(py, v.as_slice().to_vec(), &[v.len()])
}

fn guarded<T>(what: &str, f: impl FnOnce() -> Result<T, EstError>) -> PyResult<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r.map_err(est_err),
        Err(_) => Err(errors::internal(format!("internal error in `{what}` (please report)"))),
    }
}

/// The filter state behind `quatdyn.tracking.KalmanFilter`.
#[pyclass(module = "quatdyn._quatdyn")]
pub struct KalmanCore {
    kf: KalmanFilter,
}

fn method_of(method: &str) -> PyResult<Method> {
    Method::parse(method).ok_or_else(|| {
        errors::input(format!("unknown method `{method}`; use 'conventional', 'joseph', 'ud' or 'srif'"))
    })
}

#[pymethods]
impl KalmanCore {
    #[new]
    fn new(x0: &Bound<'_, PyAny>, p0: &Bound<'_, PyAny>, method: &str) -> PyResult<Self> {
        let m = method_of(method)?;
        let (x, p) = (vector(x0, "x0")?, mat(p0, "P0")?);
        Ok(Self { kf: guarded("KalmanFilter", || KalmanFilter::new(x, p, m))? })
    }

    #[staticmethod]
    fn from_information(r0: &Bound<'_, PyAny>, z0: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (r, z) = (mat(r0, "R0")?, vector(z0, "z0")?);
        Ok(Self { kf: guarded("from_information", || KalmanFilter::from_information(r, z))? })
    }

    fn predict(&mut self, f: &Bound<'_, PyAny>, q: &Bound<'_, PyAny>) -> PyResult<()> {
        let (f, q) = (mat(f, "F")?, mat(q, "Q")?);
        guarded("predict", || self.kf.predict(&f, &q))
    }

    /// Returns the NIS of this update.
    fn update(&mut self, z: &Bound<'_, PyAny>, h: &Bound<'_, PyAny>, r: &Bound<'_, PyAny>) -> PyResult<f64> {
        let (z, h, r) = (vector(z, "z")?, mat(h, "H")?, mat(r, "R")?);
        guarded("update", || self.kf.update(&z, &h, &r).map(|i| i.nis))
    }

    fn set_x(&mut self, x: &Bound<'_, PyAny>) -> PyResult<()> {
        let x = vector(x, "x")?;
        guarded("set_x", || self.kf.set_x(&x))
    }

    fn x<'py>(&self, py: Python<'py>) -> PyResult<Out<'py>> {
        vec_out(py, &self.kf.x().map_err(est_err)?)
    }

    #[allow(non_snake_case)]
    fn P<'py>(&self, py: Python<'py>) -> PyResult<Out<'py>> {
        mat_out(py, &self.kf.p().map_err(est_err)?)
    }

    /// (innovation, S, NIS) of the last update, or None.
    fn last_update<'py>(&self, py: Python<'py>) -> PyResult<Option<(Out<'py>, Out<'py>, f64)>> {
        match self.kf.last_update() {
            None => Ok(None),
            Some(i) => Ok(Some((vec_out(py, &i.innovation)?, mat_out(py, &i.innovation_cov)?, i.nis))),
        }
    }

    fn ud<'py>(&self, py: Python<'py>) -> PyResult<Option<(Out<'py>, Out<'py>)>> {
        match self.kf.ud() {
            None => Ok(None),
            Some((u, d)) => Ok(Some((mat_out(py, &u)?, vec_out(py, &d)?))),
        }
    }

    fn information<'py>(&self, py: Python<'py>) -> PyResult<Option<(Out<'py>, Out<'py>)>> {
        match self.kf.information() {
            None => Ok(None),
            Some((r, z)) => Ok(Some((mat_out(py, &r)?, vec_out(py, &z)?))),
        }
    }

    #[getter]
    fn method(&self) -> &'static str {
        match self.kf.method() {
            Method::Conventional => "conventional",
            Method::Joseph => "joseph",
            Method::Ud => "ud",
            Method::Srif => "srif",
        }
    }
}

type TrackOut<'py> = (Out<'py>, Out<'py>, Out<'py>, Out<'py>, Option<(Out<'py>, Out<'py>)>);

/// A whole track: predict/update over the rows of `zs` (N, m) with constant F, Q, H, R; NaN rows skip the
/// update. Returns (x (N, n), P (N, n, n), innovation (N, m), nis (N,), smoothed (x, P) or None).
#[pyfunction]
#[pyo3(signature = (x0, p0, method, f, q, h, r, zs, smooth=false))]
#[allow(clippy::too_many_arguments)]
pub fn kf_run<'py>(
    py: Python<'py>,
    x0: &Bound<'py, PyAny>,
    p0: &Bound<'py, PyAny>,
    method: &str,
    f: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    h: &Bound<'py, PyAny>,
    r: &Bound<'py, PyAny>,
    zs: &Bound<'py, PyAny>,
    smooth: bool,
) -> PyResult<TrackOut<'py>> {
    let m = method_of(method)?;
    let (x0, p0, f, q, h, r) =
        (vector(x0, "x0")?, mat(p0, "P0")?, mat(f, "F")?, mat(q, "Q")?, mat(h, "H")?, mat(r, "R")?);
    let za = ro(zs)?;
    let shape = za.shape().to_vec();
    let (nz, mz) = match shape.as_slice() {
        [n, m] => (*n, *m),
        _ => return Err(errors::input(format!("Expected `zs` with shape (N, m), got {shape:?}."))),
    };
    if mz != h.nrows() {
        return Err(errors::input(format!(
            "each measurement must have {} elements (H has {} rows), `zs` has {mz} columns",
            h.nrows(),
            h.nrows()
        )));
    }
    let zsl = za.as_slice().map_err(|_| errors::input("`zs` must be contiguous"))?.to_vec();
    if !smooth {
        // small problems run allocation-free; larger ones fall through to the general path
        let fast = py.detach(|| guarded("run", || quatdyn_est::fast::run(&x0, &p0, m, &f, &q, &h, &r, &zsl)))?;
        if let Some(t) = fast {
            let n = x0.len();
            return Ok((
                to_py(py, t.x, &[nz, n])?,
                to_py(py, t.p, &[nz, n, n])?,
                to_py(py, t.innovation, &[nz, mz])?,
                to_py(py, t.nis, &[nz])?,
                None,
            ));
        }
    }
    let zv: Vec<DVector<f64>> = (0..nz).map(|k| DVector::from_column_slice(&zsl[k * mz..(k + 1) * mz])).collect();
    let (track, smoothed) = py.detach(|| {
        guarded("run", || {
            let mut kf = KalmanFilter::new(x0, p0, m)?;
            let t = batch::run(&mut kf, &zv, &f, &q, &h, &r, smooth)?;
            let s = if smooth { Some(batch::rts(&t, &f)?) } else { None };
            Ok((t, s))
        })
    })?;
    let n = f.nrows();
    let flat = |v: &[DVector<f64>]| v.iter().flat_map(|x| x.iter().copied()).collect::<Vec<f64>>();
    let flat_m = |v: &[DMatrix<f64>]| v.iter().flat_map(|p| p.transpose().as_slice().to_vec()).collect::<Vec<f64>>();
    let xs = to_py(py, flat(&track.x), &[nz, n])?;
    let ps = to_py(py, flat_m(&track.p), &[nz, n, n])?;
    let inn = to_py(py, flat(&track.innovation), &[nz, mz])?;
    let nis = to_py(py, track.nis.clone(), &[nz])?;
    let sm = match smoothed {
        Some((sx, sp)) => Some((to_py(py, flat(&sx), &[nz, n])?, to_py(py, flat_m(&sp), &[nz, n, n])?)),
        None => None,
    };
    Ok((xs, ps, inn, nis, sm))
}

/// (Φ, Q) of a one-axis motion model: "cv" (params [q]), "ca" ([q]) or "singer" ([alpha, sigma_m]).
#[pyfunction]
pub fn motion_model<'py>(py: Python<'py>, kind: &str, dt: f64, params: Vec<f64>) -> PyResult<(Out<'py>, Out<'py>)> {
    if !dt.is_finite() || dt <= 0.0 {
        return Err(errors::input("dt must be positive"));
    }
    let (phi, q) = match (kind, params.as_slice()) {
        ("cv", [q]) => models::constant_velocity(dt, *q),
        ("ca", [q]) => models::constant_acceleration(dt, *q),
        ("singer", [a, s]) => guarded("singer", || models::singer(dt, *a, *s))?,
        _ => return Err(errors::input(format!("unknown motion model `{kind}` or wrong parameters"))),
    };
    Ok((mat_out(py, &phi)?, mat_out(py, &q)?))
}

#[pyfunction]
pub fn van_loan<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    g: &Bound<'py, PyAny>,
    qc: &Bound<'py, PyAny>,
    dt: f64,
) -> PyResult<(Out<'py>, Out<'py>)> {
    let (a, g, qc) = (mat(a, "A")?, mat(g, "G")?, mat(qc, "Qc")?);
    let (phi, q) = guarded("van_loan", || models::van_loan(&a, &g, &qc, dt))?;
    Ok((mat_out(py, &phi)?, mat_out(py, &q)?))
}

/// Two-sided χ² bounds for an average over `runs` of a `dim`-dimensional NEES/NIS.
#[pyfunction]
pub fn chi2_bounds(dim: usize, runs: usize, confidence: f64) -> PyResult<(f64, f64)> {
    if dim == 0 || runs == 0 || !(confidence > 0.0 && confidence < 1.0) {
        return Err(errors::input("need dim >= 1, runs >= 1 and 0 < confidence < 1"));
    }
    Ok(consistency::average_bounds(dim, runs, confidence))
}

#[pyfunction]
pub fn radar_transition<'py>(py: Python<'py>, x: &Bound<'py, PyAny>, dt: f64) -> PyResult<(Out<'py>, Out<'py>)> {
    let x = vector(x, "x")?;
    let (xn, phi) = guarded("radar_transition", || radar::transition(&x, dt))?;
    Ok((vec_out(py, &xn)?, mat_out(py, &phi)?))
}

#[pyfunction]
pub fn radar_measurement<'py>(py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<(Out<'py>, Out<'py>)> {
    let x = vector(x, "x")?;
    if x.len() != 6 {
        return Err(errors::input("the radar-tracker state has 6 elements"));
    }
    let (y, h) = radar::measurement(&x);
    Ok((vec_out(py, &y)?, mat_out(py, &h)?))
}

#[pyfunction]
pub fn radar_measurement_cov<'py>(
    py: Python<'py>,
    range: f64,
    range_rate: f64,
    sigma_r: f64,
    sigma_rdot: f64,
    sigma_u: f64,
    r0: f64,
) -> PyResult<Out<'py>> {
    mat_out(py, &radar::measurement_covariance(range, range_rate, sigma_r, sigma_rdot, sigma_u, r0))
}

#[pyfunction]
pub fn radar_process_noise<'py>(py: Python<'py>, range: f64, dt: f64, q: f64) -> PyResult<Out<'py>> {
    mat_out(py, &radar::process_noise(range, dt, q))
}

#[pyfunction]
pub fn radar_state_from_cartesian<'py>(py: Python<'py>, r: [f64; 3], v: [f64; 3], r0: f64) -> PyResult<Out<'py>> {
    vec_out(py, &radar::state_from_cartesian(&r, &v, r0))
}

/// The tracker state with u_left² + u_up² ≤ 1 − 1e-12 enforced, and whether it had to move.
#[pyfunction]
pub fn radar_guard<'py>(py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<(Out<'py>, bool)> {
    let mut x = vector(x, "x")?;
    if x.len() != 6 {
        return Err(errors::input("the radar-tracker state has 6 elements"));
    }
    let moved = radar::guard(&mut x);
    Ok((vec_out(py, &x)?, moved))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<KalmanCore>()?;
    m.add_function(wrap_pyfunction!(kf_run, m)?)?;
    m.add_function(wrap_pyfunction!(motion_model, m)?)?;
    m.add_function(wrap_pyfunction!(van_loan, m)?)?;
    m.add_function(wrap_pyfunction!(chi2_bounds, m)?)?;
    m.add_function(wrap_pyfunction!(radar_transition, m)?)?;
    m.add_function(wrap_pyfunction!(radar_measurement, m)?)?;
    m.add_function(wrap_pyfunction!(radar_measurement_cov, m)?)?;
    m.add_function(wrap_pyfunction!(radar_process_noise, m)?)?;
    m.add_function(wrap_pyfunction!(radar_state_from_cartesian, m)?)?;
    m.add_function(wrap_pyfunction!(radar_guard, m)?)?;
    Ok(())
}
