//! Kernels of `quatdyn.attitude`: Wahba's problem with covariance, and the MEKF as a Python object with a
//! whole-run batch call. Quaternions cross scalar first, (w, x, y, z), as `q_nb` (body → reference).

use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use quatdyn_est::attitude::mekf::{CalibratedMekf, GyroNoise, Mekf, MekfN};
use quatdyn_est::attitude::wahba::{solve, Solver};
use quatdyn_est::EstError;
use quatdyn_rot::display::G;
use quatdyn_rot::UnitQuaternion;

use crate::errors;
use crate::ffi::{ro, to_py, Out};

fn est_err(e: EstError) -> PyErr {
    errors::input(e.to_string())
}

fn guarded<T>(what: &str, f: impl FnOnce() -> Result<T, EstError>) -> PyResult<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r.map_err(est_err),
        Err(_) => Err(errors::internal(format!("internal error in `{what}` (please report)"))),
    }
}

/// A shape as numpy prints it, `(10, 3)`, from the leading dimensions `read` returns and the tail.
fn shape_text(lead: &[usize], tail: &[usize]) -> String {
    let dims: Vec<String> = lead.iter().chain(tail).map(usize::to_string).collect();
    match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    }
}

/// The numbers of `obj` and its leading shape, checked to end in `tail`.
fn read(obj: &Bound<'_, PyAny>, name: &str, tail: &[usize]) -> PyResult<(Vec<f64>, Vec<usize>)> {
    let a = ro(obj)?;
    let shape = a.shape().to_vec();
    if shape.len() < tail.len() || shape[shape.len() - tail.len()..] != *tail {
        return Err(errors::input(format!(
            "Expected `{name}` with shape (..., {}), got {}.",
            tail.iter().map(usize::to_string).collect::<Vec<_>>().join(", "),
            shape_text(&shape, &[])
        )));
    }
    let s = a.as_slice().map_err(|_| errors::input(format!("`{name}` must be contiguous")))?;
    Ok((s.to_vec(), shape[..shape.len() - tail.len()].to_vec()))
}

fn vec3s(v: &[f64]) -> Vec<[f64; 3]> {
    v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

fn quat(v: &[f64], name: &str) -> PyResult<UnitQuaternion<f64>> {
    if !v.iter().all(|x| x.is_finite()) {
        return Err(errors::input(format!("`{name}` contains NaN or infinity")));
    }
    UnitQuaternion::from_wxyz(v[0], v[1], v[2], v[3])
        .map_err(|_| errors::input(format!("`{name}` has zero norm; a rotation quaternion (w, x, y, z) is expected")))
}

fn mat3(v: &[f64]) -> [[f64; 3]; 3] {
    core::array::from_fn(|i| core::array::from_fn(|j| v[3 * i + j]))
}

type Solved<'py> = (Out<'py>, Out<'py>, f64);

/// Wahba's problem: (q_nb as (w, x, y, z), 3×3 covariance of δθ_b, loss). `values` are the weights 1/σ², or σ
/// (rad) with `sigma`; one value stands for every pair.
#[pyfunction]
#[pyo3(signature = (method, body, reference, values, sigma=false))]
fn wahba<'py>(
    py: Python<'py>,
    method: &str,
    body: &Bound<'py, PyAny>,
    reference: &Bound<'py, PyAny>,
    values: &Bound<'py, PyAny>,
    sigma: bool,
) -> PyResult<Solved<'py>> {
    let solver = Solver::parse(method).ok_or_else(|| {
        errors::input(format!("unknown method `{method}`; use 'triad', 'davenport', 'quest', 'foam' or 'svd'"))
    })?;
    let (b, _) = read(body, "body", &[3])?;
    let (r, _) = read(reference, "reference", &[3])?;
    let name = if sigma { "sigma" } else { "weights" };
    let (mut v, _) = read(values, name, &[])?;
    let n = b.len() / 3;
    if n < 2 || r.len() != b.len() {
        // the pairs before the weights: with no pairs, a count of weights would name the wrong argument
        let refused = guarded("wahba", || solve(solver, &vec3s(&b), &vec3s(&r), &vec![1.0; n])).err();
        return Err(refused.unwrap_or_else(|| errors::internal("wahba accepted fewer than two pairs (please report)")));
    }
    if v.len() == 1 && n > 1 {
        v = vec![v[0]; n];
    }
    if v.len() != n {
        return Err(errors::input(format!("Expected {n} values of `{name}` (one per vector pair), got {}.", v.len())));
    }
    if sigma {
        for (i, x) in v.iter_mut().enumerate() {
            if !(x.is_finite() && *x > 0.0) {
                return Err(errors::input(format!(
                    "`sigma` item {i} is {}; σ must be positive and finite (rad)",
                    G(*x)
                )));
            }
            let w = 1.0 / (*x * *x);
            if !w.is_finite() {
                return Err(errors::input(format!("`sigma` item {i} = {} rad is too small: 1/σ² overflows", G(*x))));
            }
            if w == 0.0 {
                return Err(errors::input(format!(
                    "`sigma` item {i} = {} rad is too large: 1/σ² underflows to 0",
                    G(*x)
                )));
            }
            *x = w;
        }
    }
    let s = guarded("wahba", || solve(solver, &vec3s(&b), &vec3s(&r), &v))?;
    let cov: Vec<f64> = s.covariance.iter().flatten().copied().collect();
    Ok((to_py(py, s.q_nb.to_array().to_vec(), &[4])?, to_py(py, cov, &[3, 3])?, s.loss))
}

/// The filter behind `quatdyn.attitude.MEKF`: 6 error states, or 15 with the gyro's scale factors and
/// misalignments.
#[derive(Clone)]
enum Filter {
    Plain(Box<Mekf>),
    Calibrated(Box<CalibratedMekf>),
}

/// `$body` with `$f` bound to whichever filter is inside.
macro_rules! each {
    ($filter:expr, $f:ident => $body:expr) => {
        match $filter {
            Filter::Plain($f) => $body,
            Filter::Calibrated($f) => $body,
        }
    };
}

#[pyclass(module = "quatdyn._quatdyn")]
#[derive(Clone)]
pub struct MekfCore {
    f: Filter,
}

/// Per-sample outputs of a run: q_nb, bias, covariance (n×n), M, NIS of the vectors and of the star tracker.
struct Recorded {
    q: Vec<f64>,
    b: Vec<f64>,
    p: Vec<f64>,
    m: Vec<f64>,
    nis_v: Vec<f64>,
    nis_s: Vec<f64>,
}

/// The inputs of a run, checked.
struct RunData {
    n: usize,
    gyro: Vec<f64>,
    dt: f64,
    m: usize,
    vb: Vec<f64>,
    vr: Vec<f64>,
    vs: Vec<f64>,
    sq: Vec<f64>,
    sc: [[f64; 3]; 3],
}

fn run_filter<const N: usize>(f: &mut MekfN<N>, d: &RunData) -> Result<Recorded, EstError> {
    let (n, m) = (d.n, d.m);
    let mut out = Recorded {
        q: Vec::with_capacity(4 * n),
        b: Vec::with_capacity(3 * n),
        p: Vec::with_capacity(N * N * n),
        m: Vec::with_capacity(9 * n),
        nis_v: vec![f64::NAN; n * m],
        nis_s: vec![f64::NAN; n],
    };
    // the sample named in front of the core's own message (a value error stays one: no "shape mismatch")
    let at = |k: usize, e: EstError| match e {
        EstError::Shape(w) => EstError::Shape(format!("sample {k}: {w}")),
        other => EstError::Value(format!("sample {k}: {other}")),
    };
    for k in 0..n {
        for j in 0..m {
            let i = 3 * (k * m + j);
            if d.vb[i].is_nan() {
                continue;
            }
            let b = [d.vb[i], d.vb[i + 1], d.vb[i + 2]];
            let r = [d.vr[i], d.vr[i + 1], d.vr[i + 2]];
            out.nis_v[k * m + j] = f.update_vector(b, r, d.vs[j]).map_err(|e| at(k, e))?.nis;
        }
        if !d.sq.is_empty() && !d.sq[4 * k].is_nan() {
            let s = &d.sq[4 * k..4 * k + 4];
            let q =
                UnitQuaternion::from_wxyz(s[0], s[1], s[2], s[3]).map_err(|_| at(k, EstError::NonFinite("st_q")))?;
            out.nis_s[k] = f.update_quaternion(q, d.sc).map_err(|e| at(k, e))?.nis;
        }
        out.q.extend_from_slice(&f.q_nb().to_array());
        out.b.extend_from_slice(&f.bias_b());
        out.p.extend(f.covariance().iter().flatten());
        out.m.extend(f.scale_misalignment().iter().flatten());
        let g = &d.gyro[3 * k..3 * k + 3];
        f.propagate([g[0], g[1], g[2]], d.dt).map_err(|e| at(k, e))?;
    }
    Ok(out)
}

type RunOut<'py> = (Out<'py>, Out<'py>, Out<'py>, Out<'py>, Out<'py>, Out<'py>);

#[pymethods]
impl MekfCore {
    /// `p0` (6, 6), or (15, 15) for the filter with gyro calibration (then `m0`, the initial M, may be given);
    /// `ud` carries the covariance in U-D form.
    #[new]
    #[pyo3(signature = (q0_nb, bias0_b, p0, sigma_v, sigma_u, m0=None, ud=false))]
    fn new(
        q0_nb: &Bound<'_, PyAny>,
        bias0_b: &Bound<'_, PyAny>,
        p0: &Bound<'_, PyAny>,
        sigma_v: f64,
        sigma_u: f64,
        m0: Option<&Bound<'_, PyAny>>,
        ud: bool,
    ) -> PyResult<Self> {
        let (q, _) = read(q0_nb, "q0_nb", &[4])?;
        let (b, _) = read(bias0_b, "bias0_b", &[3])?;
        let (p, lead) = read(p0, "p0", &[])?;
        if q.len() != 4 || b.len() != 3 {
            return Err(errors::input("Expected one `q0_nb` (4,) and one `bias0_b` (3,)."));
        }
        let q = quat(&q, "q0_nb")?;
        let b = [b[0], b[1], b[2]];
        let gyro = GyroNoise::new(sigma_v, sigma_u).map_err(est_err)?;
        let f = match lead.as_slice() {
            [6, 6] if m0.is_none() => {
                let p0 = core::array::from_fn(|i| core::array::from_fn(|j| p[6 * i + j]));
                Filter::Plain(Box::new(guarded("MEKF", || {
                    let f = Mekf::new(q, b, p0, gyro)?;
                    if ud {
                        f.with_ud()
                    } else {
                        Ok(f)
                    }
                })?))
            }
            [15, 15] => {
                let p0 = core::array::from_fn(|i| core::array::from_fn(|j| p[15 * i + j]));
                let m = match m0 {
                    Some(m) => {
                        let (v, l) = read(m, "m0", &[])?;
                        if l != [3, 3] {
                            return Err(errors::input(format!("Expected `m0` of shape (3, 3), got {l:?}.")));
                        }
                        mat3(&v)
                    }
                    None => [[0.0; 3]; 3],
                };
                Filter::Calibrated(Box::new(guarded("MEKF", || {
                    let f = CalibratedMekf::new(q, b, p0, gyro)?.with_calibration(m)?;
                    if ud {
                        f.with_ud()
                    } else {
                        Ok(f)
                    }
                })?))
            }
            [6, 6] => return Err(errors::input("`m0` needs the calibrating filter: a (15, 15) `p0`")),
            _ => return Err(errors::input(format!("Expected `p0` of shape (6, 6) or (15, 15), got {lead:?}."))),
        };
        Ok(Self { f })
    }

    fn copy(&self) -> Self {
        self.clone()
    }

    fn n_states(&self) -> usize {
        match self.f {
            Filter::Plain(_) => 6,
            Filter::Calibrated(_) => 15,
        }
    }

    fn is_ud(&self) -> bool {
        each!(&self.f, f => f.is_ud())
    }

    fn q_nb<'py>(&self, py: Python<'py>) -> PyResult<Out<'py>> {
        to_py(py, each!(&self.f, f => f.q_nb().to_array().to_vec()), &[4])
    }

    fn bias_b<'py>(&self, py: Python<'py>) -> PyResult<Out<'py>> {
        to_py(py, each!(&self.f, f => f.bias_b().to_vec()), &[3])
    }

    fn scale_misalignment<'py>(&self, py: Python<'py>) -> PyResult<Out<'py>> {
        to_py(py, each!(&self.f, f => f.scale_misalignment().iter().flatten().copied().collect()), &[3, 3])
    }

    fn covariance<'py>(&self, py: Python<'py>) -> PyResult<Out<'py>> {
        let n = self.n_states();
        to_py(py, each!(&self.f, f => f.covariance().iter().flatten().copied().collect()), &[n, n])
    }

    fn noise(&self) -> (f64, f64) {
        let g = each!(&self.f, f => f.gyro());
        (g.sigma_v, g.sigma_u)
    }

    fn propagate(&mut self, omega_meas_b: &Bound<'_, PyAny>, dt: f64) -> PyResult<()> {
        let (w, _) = read(omega_meas_b, "omega_meas_b", &[3])?;
        if w.len() != 3 {
            return Err(errors::input("Expected one `omega_meas_b` of shape (3,)."));
        }
        guarded("propagate", || each!(&mut self.f, f => f.propagate([w[0], w[1], w[2]], dt)))
    }

    /// (residual, NIS, degrees of freedom)
    fn update_vector<'py>(
        &mut self,
        py: Python<'py>,
        body: &Bound<'py, PyAny>,
        reference: &Bound<'py, PyAny>,
        sigma: f64,
    ) -> PyResult<(Out<'py>, f64, usize)> {
        let (b, _) = read(body, "body", &[3])?;
        let (r, _) = read(reference, "reference", &[3])?;
        if b.len() != 3 || r.len() != 3 {
            return Err(errors::input("Expected one `body` and one `reference` vector of shape (3,)."));
        }
        let (b, r) = ([b[0], b[1], b[2]], [r[0], r[1], r[2]]);
        let u = guarded("update_vector", || each!(&mut self.f, f => f.update_vector(b, r, sigma)))?;
        Ok((to_py(py, u.residual.to_vec(), &[3])?, u.nis, u.dof))
    }

    fn update_quaternion<'py>(
        &mut self,
        py: Python<'py>,
        q_meas_nb: &Bound<'py, PyAny>,
        cov: &Bound<'py, PyAny>,
    ) -> PyResult<(Out<'py>, f64, usize)> {
        let (q, _) = read(q_meas_nb, "q_meas_nb", &[4])?;
        let (c, _) = read(cov, "cov", &[3, 3])?;
        if q.len() != 4 || c.len() != 9 {
            return Err(errors::input("Expected one `q_meas_nb` (4,) and one `cov` (3, 3)."));
        }
        let q = quat(&q, "q_meas_nb")?;
        let c = mat3(&c);
        let u = guarded("update_quaternion", || each!(&mut self.f, f => f.update_quaternion(q, c)))?;
        Ok((to_py(py, u.residual.to_vec(), &[3])?, u.nis, u.dof))
    }

    /// A whole run. Sample k: the measurements at t_k (rows whose first number is NaN are absent), the posterior
    /// recorded, then propagation over dt with gyro sample k. Returns (q_nb (N, 4), bias_b (N, 3), P (N, n, n),
    /// M (N, 3, 3), NIS of the vectors (N, M), NIS of the star tracker (N,)), NaN where there was no
    /// measurement. The filter ends at t_N; on an error it is left as it was and the message names the sample.
    #[pyo3(signature = (gyro, dt, vec_body=None, vec_reference=None, vec_sigma=None, st_q=None, st_cov=None))]
    #[allow(clippy::too_many_arguments)]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        gyro: &Bound<'py, PyAny>,
        dt: f64,
        vec_body: Option<&Bound<'py, PyAny>>,
        vec_reference: Option<&Bound<'py, PyAny>>,
        vec_sigma: Option<&Bound<'py, PyAny>>,
        st_q: Option<&Bound<'py, PyAny>>,
        st_cov: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<RunOut<'py>> {
        let (g, lead) = read(gyro, "gyro", &[3])?;
        if lead.len() != 1 {
            return Err(errors::input(format!("Expected `gyro` with shape (N, 3), got {}.", shape_text(&lead, &[3]))));
        }
        let n = lead[0];
        let (vb, vr, vs, m) = match (vec_body, vec_reference, vec_sigma) {
            (Some(b), Some(r), Some(s)) => {
                let (vb, lb) = read(b, "vec_body", &[3])?;
                let (vr, lr) = read(r, "vec_reference", &[3])?;
                let (vs, ls) = read(s, "vec_sigma", &[])?;
                if lb.len() != 2 || lb[0] != n || lr != lb || ls != [lb[1]] {
                    return Err(errors::input(format!(
                        "Expected `vec_body` and `vec_reference` of shape (N, M, 3) with N = {n} and `vec_sigma` \
                         of shape (M,); got {}, {} and {}.",
                        shape_text(&lb, &[3]),
                        shape_text(&lr, &[3]),
                        shape_text(&ls, &[])
                    )));
                }
                (vb, vr, vs, lb[1])
            }
            (None, None, None) => (vec![], vec![], vec![], 0),
            _ => return Err(errors::input("`vec_body`, `vec_reference` and `vec_sigma` go together")),
        };
        let (sq, sc) = match (st_q, st_cov) {
            (Some(q), Some(c)) => {
                let (sq, lq) = read(q, "st_q", &[4])?;
                let (sc, lc) = read(c, "st_cov", &[3, 3])?;
                if lq != [n] || !lc.is_empty() {
                    return Err(errors::input(format!(
                        "Expected `st_q` of shape ({n}, 4) and `st_cov` (3, 3); got {} and {}.",
                        shape_text(&lq, &[4]),
                        shape_text(&lc, &[3, 3])
                    )));
                }
                (sq, mat3(&sc))
            }
            (None, None) => (vec![], [[0.0; 3]; 3]),
            _ => return Err(errors::input("`st_q` and `st_cov` go together")),
        };
        let data = RunData { n, gyro: g, dt, m, vb, vr, vs, sq, sc };
        let mut f = self.f.clone();
        let out = py.detach(|| {
            guarded("run", || match &mut f {
                Filter::Plain(f) => run_filter(f.as_mut(), &data),
                Filter::Calibrated(f) => run_filter(f.as_mut(), &data),
            })
        })?;
        self.f = f;
        let ns = self.n_states();
        Ok((
            to_py(py, out.q, &[n, 4])?,
            to_py(py, out.b, &[n, 3])?,
            to_py(py, out.p, &[n, ns, ns])?,
            to_py(py, out.m, &[n, 3, 3])?,
            to_py(py, out.nis_v, &[n, m])?,
            to_py(py, out.nis_s, &[n])?,
        ))
    }
}

/// (log F(Z), E[qᵢ²]) of the Bingham distribution with parameters `z` (4,).
#[pyfunction]
fn bingham_log_normalizer(z: [f64; 4]) -> PyResult<(f64, [f64; 4])> {
    guarded("bingham_log_normalizer", || quatdyn_est::attitude::bingham::log_normalizer(z))
}

/// The maximum-likelihood z for the scatter eigenvalues `s` (4,).
#[pyfunction]
fn bingham_fit_z(s: [f64; 4]) -> PyResult<[f64; 4]> {
    guarded("bingham_fit_z", || quatdyn_est::attitude::bingham::fit_z(s))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<MekfCore>()?;
    m.add_function(wrap_pyfunction!(bingham_log_normalizer, m)?)?;
    m.add_function(wrap_pyfunction!(bingham_fit_z, m)?)?;
    m.add_function(wrap_pyfunction!(wahba, m)?)?;
    Ok(())
}
