//! Kernels of `quatdyn.attitude`: Wahba's problem with covariance, and the MEKF as a Python object with a
//! whole-run batch call. Quaternions cross scalar first, (w, x, y, z), as `q_nb` (body → reference).

use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use quatdyn_est::attitude::mekf::{GyroNoise, Mekf};
use quatdyn_est::attitude::wahba::{solve, Solver};
use quatdyn_est::EstError;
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

/// The numbers of `obj` and its leading shape, checked to end in `tail`.
fn read(obj: &Bound<'_, PyAny>, name: &str, tail: &[usize]) -> PyResult<(Vec<f64>, Vec<usize>)> {
    let a = ro(obj)?;
    let shape = a.shape().to_vec();
    if shape.len() < tail.len() || shape[shape.len() - tail.len()..] != *tail {
        return Err(errors::input(format!("Expected `{name}` with shape (..., {tail:?}), got {shape:?}.")));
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

/// Wahba's problem: (q_nb as (w, x, y, z), 3×3 covariance of δθ_b, loss).
#[pyfunction]
fn wahba<'py>(
    py: Python<'py>,
    method: &str,
    body: &Bound<'py, PyAny>,
    reference: &Bound<'py, PyAny>,
    weights: &Bound<'py, PyAny>,
) -> PyResult<Solved<'py>> {
    let solver = Solver::parse(method).ok_or_else(|| {
        errors::input(format!("unknown method `{method}`; use 'triad', 'davenport', 'quest', 'foam' or 'svd'"))
    })?;
    let (b, _) = read(body, "body", &[3])?;
    let (r, _) = read(reference, "reference", &[3])?;
    let (w, _) = read(weights, "weights", &[])?;
    let s = guarded("wahba", || solve(solver, &vec3s(&b), &vec3s(&r), &w))?;
    let cov: Vec<f64> = s.covariance.iter().flatten().copied().collect();
    Ok((to_py(py, s.q_nb.to_array().to_vec(), &[4])?, to_py(py, cov, &[3, 3])?, s.loss))
}

/// The filter behind `quatdyn.attitude.MEKF`.
#[pyclass(module = "quatdyn._quatdyn")]
#[derive(Clone)]
pub struct MekfCore {
    f: Mekf,
}

type RunOut<'py> = (Out<'py>, Out<'py>, Out<'py>, Out<'py>, Out<'py>);

#[pymethods]
impl MekfCore {
    #[new]
    fn new(
        q0_nb: &Bound<'_, PyAny>,
        bias0_b: &Bound<'_, PyAny>,
        p0: &Bound<'_, PyAny>,
        sigma_v: f64,
        sigma_u: f64,
    ) -> PyResult<Self> {
        let (q, _) = read(q0_nb, "q0_nb", &[4])?;
        let (b, _) = read(bias0_b, "bias0_b", &[3])?;
        let (p, _) = read(p0, "p0", &[6, 6])?;
        if q.len() != 4 || b.len() != 3 || p.len() != 36 {
            return Err(errors::input("Expected one `q0_nb` (4,), one `bias0_b` (3,) and one `p0` (6, 6)."));
        }
        let q = quat(&q, "q0_nb")?;
        let p0: [[f64; 6]; 6] = core::array::from_fn(|i| core::array::from_fn(|j| p[6 * i + j]));
        let f = guarded("MEKF", || Mekf::new(q, [b[0], b[1], b[2]], p0, GyroNoise::new(sigma_v, sigma_u)?))?;
        Ok(Self { f })
    }

    fn copy(&self) -> Self {
        self.clone()
    }

    fn q_nb<'py>(&self, py: Python<'py>) -> PyResult<Out<'py>> {
        to_py(py, self.f.q_nb().to_array().to_vec(), &[4])
    }

    fn bias_b<'py>(&self, py: Python<'py>) -> PyResult<Out<'py>> {
        to_py(py, self.f.bias_b().to_vec(), &[3])
    }

    fn covariance<'py>(&self, py: Python<'py>) -> PyResult<Out<'py>> {
        to_py(py, self.f.covariance().iter().flatten().copied().collect(), &[6, 6])
    }

    fn noise(&self) -> (f64, f64) {
        let g = self.f.gyro();
        (g.sigma_v, g.sigma_u)
    }

    fn propagate(&mut self, omega_meas_b: &Bound<'_, PyAny>, dt: f64) -> PyResult<()> {
        let (w, _) = read(omega_meas_b, "omega_meas_b", &[3])?;
        if w.len() != 3 {
            return Err(errors::input("Expected one `omega_meas_b` of shape (3,)."));
        }
        guarded("propagate", || self.f.propagate([w[0], w[1], w[2]], dt))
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
        let u = guarded("update_vector", || self.f.update_vector([b[0], b[1], b[2]], [r[0], r[1], r[2]], sigma))?;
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
        let u = guarded("update_quaternion", || self.f.update_quaternion(q, mat3(&c)))?;
        Ok((to_py(py, u.residual.to_vec(), &[3])?, u.nis, u.dof))
    }

    /// A whole run. Sample k: the measurements at t_k (rows whose first number is NaN are absent), the posterior
    /// recorded, then propagation over dt with gyro sample k. Returns (q_nb (N, 4), bias_b (N, 3), P (N, 6, 6),
    /// NIS of the vectors (N, M), NIS of the star tracker (N,)), NaN where there was no measurement. The filter
    /// ends at t_N; on an error it is left as it was and the message names the sample.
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
            return Err(errors::input(format!("Expected `gyro` with shape (N, 3), got {lead:?} + (3,).")));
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
                         of shape (M,); got {lb:?}, {lr:?} and {ls:?}."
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
                        "Expected `st_q` of shape ({n}, 4) and `st_cov` (3, 3); got {lq:?} and {lc:?}."
                    )));
                }
                (sq, mat3(&sc))
            }
            (None, None) => (vec![], [[0.0; 3]; 3]),
            _ => return Err(errors::input("`st_q` and `st_cov` go together")),
        };
        let mut f = self.f.clone();
        let out = py.detach(|| {
            let mut q_out = Vec::with_capacity(4 * n);
            let mut b_out = Vec::with_capacity(3 * n);
            let mut p_out = Vec::with_capacity(36 * n);
            let mut nis_v = vec![f64::NAN; n * m];
            let mut nis_s = vec![f64::NAN; n];
            let at = |k: usize, e: EstError| EstError::Shape(format!("sample {k}: {e}"));
            for k in 0..n {
                for j in 0..m {
                    let i = 3 * (k * m + j);
                    if vb[i].is_nan() {
                        continue;
                    }
                    let b = [vb[i], vb[i + 1], vb[i + 2]];
                    let r = [vr[i], vr[i + 1], vr[i + 2]];
                    nis_v[k * m + j] = f.update_vector(b, r, vs[j]).map_err(|e| at(k, e))?.nis;
                }
                if !sq.is_empty() && !sq[4 * k].is_nan() {
                    let s = &sq[4 * k..4 * k + 4];
                    let q = UnitQuaternion::from_wxyz(s[0], s[1], s[2], s[3])
                        .map_err(|_| at(k, EstError::NonFinite("st_q")))?;
                    nis_s[k] = f.update_quaternion(q, sc).map_err(|e| at(k, e))?.nis;
                }
                q_out.extend_from_slice(&f.q_nb().to_array());
                b_out.extend_from_slice(&f.bias_b());
                p_out.extend(f.covariance().iter().flatten());
                f.propagate([g[3 * k], g[3 * k + 1], g[3 * k + 2]], dt).map_err(|e| at(k, e))?;
            }
            Ok::<_, EstError>((q_out, b_out, p_out, nis_v, nis_s))
        });
        let (q_out, b_out, p_out, nis_v, nis_s) = out.map_err(est_err)?;
        self.f = f;
        Ok((
            to_py(py, q_out, &[n, 4])?,
            to_py(py, b_out, &[n, 3])?,
            to_py(py, p_out, &[n, 6, 6])?,
            to_py(py, nis_v, &[n, m])?,
            to_py(py, nis_s, &[n])?,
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
