//! Kernels of `quatdyn.RigidTransform` (scipy's 4×4 homogeneous matrices, passed flat as (..., 16), row-major)
//! and `quatdyn.DualQuaternion` ((..., 8): real then dual part, each (w, x, y, z)), on the machinery of
//! [`crate::ffi`]. The rigid-transform math is `quatdyn_rot::RigidTransform`'s.

use numpy::{PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use quatdyn_rot::{DualQuaternion, Quaternion, RigidTransform, RotError, Twist, UnitQuaternion};

use crate::ffi::*;
use crate::simd;

type M16 = [f64; 16];

/// Rotation and translation of a rigid matrix, the quaternion with scipy's sign (Markley's branch: the component
/// of largest magnitude positive, ties to the first of x, y, z, w), so dual quaternions agree with scipy's element
/// for element.
#[inline(always)]
fn rt_of(m: &M16) -> (UnitQuaternion<f64>, [f64; 3]) {
    let r = [[m[0], m[1], m[2]], [m[4], m[5], m[6]], [m[8], m[9], m[10]]];
    let q = crate::rotation::markley_sign(UnitQuaternion::from_matrix_unchecked(&r).renormalized());
    (q, [m[3], m[7], m[11]])
}

#[inline(always)]
fn m16(r: &[[f64; 3]; 3], t: &[f64; 3]) -> M16 {
    [
        r[0][0], r[0][1], r[0][2], t[0], r[1][0], r[1][1], r[1][2], t[1], r[2][0], r[2][1], r[2][2], t[2], 0.0, 0.0,
        0.0, 1.0,
    ]
}

#[inline(always)]
fn m16_of(t: &RigidTransform<f64>) -> M16 {
    m16(&t.rotation().to_matrix(), &t.translation())
}

/// A ⊗ B of two rigid matrices: R = R_a R_b, t = R_a t_b + t_a, the rotation block kept orthonormal by one
/// Newton step of the polar decomposition, R ← (3R − R Rᵀ R)/2 (Higham 1986), as scipy renormalizes its product.
#[pyfunction]
fn rt_compose<'py>(py: Python<'py>, a: &Bound<'py, PyAny>, b: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map2::<16, 16, 16, RotError, _>(py, (a, b), ["a", "b"], ["transforms", "transforms"], &[16], |a, b| {
        let mut r = [[0.0; 3]; 3];
        let mut t = [a[3], a[7], a[11]];
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = a[4 * i] * b[j] + a[4 * i + 1] * b[4 + j] + a[4 * i + 2] * b[8 + j];
            }
            t[i] += a[4 * i] * b[3] + a[4 * i + 1] * b[7] + a[4 * i + 2] * b[11];
        }
        let rrt_r = {
            let rt = quatdyn_rot::vector::transpose(&r);
            quatdyn_rot::vector::mat_mul(&quatdyn_rot::vector::mat_mul(&r, &rt), &r)
        };
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = 1.5 * r[i][j] - 0.5 * rrt_r[i][j];
            }
        }
        Ok(m16(&r, &t))
    })
}

/// R v + t (or Rᵀ(v − t) with `inverse`) for matrices, flat (..., 16) or (..., 4, 4), and vectors, where
/// either may hold one item; a vectorized loop (the matrices are trusted rigid, as stored).
#[pyfunction]
fn rt_apply<'py>(py: Python<'py>, m: &Bound<'py, PyAny>, v: &Bound<'py, PyAny>, inverse: bool) -> PyResult<Out<'py>> {
    let square = m.cast::<PyUntypedArray>().is_ok_and(|a| a.ndim() >= 2 && a.shape()[a.ndim() - 1] == 4);
    let tail: &[usize] = if square { &[4, 4] } else { &[16] };
    if inverse {
        let f = |m: &[f64; 16], v: &[f64; 3]| {
            let d = [v[0] - m[3], v[1] - m[7], v[2] - m[11]];
            [
                m[0] * d[0] + m[4] * d[1] + m[8] * d[2],
                m[1] * d[0] + m[5] * d[1] + m[9] * d[2],
                m[2] * d[0] + m[6] * d[1] + m[10] * d[2],
            ]
        };
        return apply_with(py, m, v, tail, f);
    }
    let f = |m: &[f64; 16], v: &[f64; 3]| {
        [
            m[0] * v[0] + m[1] * v[1] + m[2] * v[2] + m[3],
            m[4] * v[0] + m[5] * v[1] + m[6] * v[2] + m[7],
            m[8] * v[0] + m[9] * v[1] + m[10] * v[2] + m[11],
        ]
    };
    apply_with(py, m, v, tail, f)
}

/// `rt_apply`'s loop for one direction.
#[inline(always)]
fn apply_with<'py, F>(
    py: Python<'py>,
    m: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tail: &[usize],
    f: F,
) -> PyResult<Out<'py>>
where
    F: Fn(&[f64; 16], &[f64; 3]) -> [f64; 3] + Copy + Sync + Send,
{
    simd::map2_vectorized::<16, 3, 3, _, _>(
        py,
        (m, v),
        ["matrix", "vector"],
        ["transforms", "vectors"],
        [tail, &[3]],
        &[3],
        simd::Width::Avx2,
        #[inline(always)]
        move |m, v| (f(m, v), true),
        move |m, v| Ok(f(&m, &v)),
    )
}

/// [Rᵀ, −Rᵀt; 0, 1].
#[pyfunction]
fn rt_inv<'py>(py: Python<'py>, m: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map1::<16, 16, _>(py, m, "matrix", &[16], &[16], |m| {
        let r = [[m[0], m[4], m[8]], [m[1], m[5], m[9]], [m[2], m[6], m[10]]];
        let t = [
            -(r[0][0] * m[3] + r[0][1] * m[7] + r[0][2] * m[11]),
            -(r[1][0] * m[3] + r[1][1] * m[7] + r[1][2] * m[11]),
            -(r[2][0] * m[3] + r[2][1] * m[7] + r[2][2] * m[11]),
        ];
        Ok(m16(&r, &t))
    })
}

/// Rigid matrices checked (last row exactly [0, 0, 0, 1]: else an error naming the first bad item) and, with
/// `normalize`, their rotation block replaced by that of its quaternion (scipy's orthonormalization: the
/// polar factor when the Gram matrix is off by more than 1e-12).
#[pyfunction]
fn rt_from_matrix<'py>(py: Python<'py>, m: &Bound<'py, PyAny>, normalize: bool) -> PyResult<Out<'py>> {
    map1::<16, 16, _>(py, m, "matrix", &[16], &[16], |m| {
        if m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0 {
            return Err(RotError::NotRigid);
        }
        if !normalize {
            return Ok(m);
        }
        let r = [[m[0], m[1], m[2]], [m[4], m[5], m[6]], [m[8], m[9], m[10]]];
        let q = match UnitQuaternion::from_matrix_tol(&r, 1e-12) {
            Err(RotError::NotOrthogonal) => UnitQuaternion::from_matrix_nearest(&r)?,
            other => other?,
        };
        Ok(m16(&q.to_matrix(), &[m[3], m[7], m[11]]))
    })
}

/// Exponential coordinates [φ, ρ] (scipy's order) of rigid matrices.
#[pyfunction]
fn rt_as_exp_coords<'py>(py: Python<'py>, m: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map1::<16, 6, _>(py, m, "matrix", &[16], &[6], |m| {
        let (q, t) = rt_of(&m);
        Ok(RigidTransform::from_rotation_translation(q, t).log().to_array())
    })
}

#[pyfunction]
fn rt_from_exp_coords<'py>(py: Python<'py>, xi: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map1::<6, 16, _>(py, xi, "exp_coords", &[6], &[16], |x| Ok(m16_of(&RigidTransform::exp(&Twist::from_array(x))?)))
}

/// Unit dual quaternions (real then dual part, each scalar-last (x, y, z, w) as scipy, or scalar-first).
#[pyfunction]
fn rt_as_dual_quat<'py>(py: Python<'py>, m: &Bound<'py, PyAny>, scalar_first: bool) -> PyResult<Out<'py>> {
    map1::<16, 8, _>(py, m, "matrix", &[16], &[8], |m| {
        let (q, t) = rt_of(&m);
        let d = RigidTransform::from_rotation_translation(q, t).dual_quaternion().to_array();
        Ok(if scalar_first { d } else { [d[1], d[2], d[3], d[0], d[5], d[6], d[7], d[4]] })
    })
}

/// Any dual quaternion with a non-zero real part, normalized (as scipy; a zero real part becomes the identity
/// rotation, as scipy does).
#[pyfunction]
fn rt_from_dual_quat<'py>(py: Python<'py>, dq: &Bound<'py, PyAny>, scalar_first: bool) -> PyResult<Out<'py>> {
    map1::<8, 16, _>(py, dq, "dual_quat", &[8], &[16], |d| {
        let d = if scalar_first { d } else { [d[3], d[0], d[1], d[2], d[7], d[4], d[5], d[6]] };
        let mut dq = DualQuaternion::from_array(d);
        if !dq.is_finite() {
            return Err(RotError::NonFinite);
        }
        if dq.real.norm_squared() == 0.0 {
            dq.real = Quaternion::one();
        }
        Ok(m16_of(&dq.normalize()?))
    })
}

/// The Hamilton product of dual quaternions (..., 8), scalar-first parts, either side one item.
#[pyfunction]
fn dq_mul<'py>(py: Python<'py>, a: &Bound<'py, PyAny>, b: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map2::<8, 8, 8, RotError, _>(py, (a, b), ["a", "b"], ["dual quaternions", "dual quaternions"], &[8], |a, b| {
        Ok((DualQuaternion::from_array(a) * DualQuaternion::from_array(b)).to_array())
    })
}

/// Unary dual-quaternion operations by name: conj, dual_conj, full_conj, inverse, normalize.
#[pyfunction]
fn dq_unary<'py>(py: Python<'py>, a: &Bound<'py, PyAny>, op: &str) -> PyResult<Out<'py>> {
    let f: fn(DualQuaternion<f64>) -> Result<DualQuaternion<f64>, RotError> = match op {
        "conj" => |d| Ok(d.conj()),
        "dual_conj" => |d| Ok(d.dual_conj()),
        "full_conj" => |d| Ok(d.full_conj()),
        "inverse" => |d| d.inverse(),
        "normalize" => |d| d.normalize().map(|t| t.dual_quaternion()),
        _ => return Err(crate::errors::input(format!("unknown dual-quaternion operation {op:?}"))),
    };
    map1::<8, 8, _>(py, a, "dual_quat", &[8], &[8], |d| Ok(f(DualQuaternion::from_array(d))?.to_array()))
}

/// The dual-number norm (real, dual) of dual quaternions.
#[pyfunction]
fn dq_norm<'py>(py: Python<'py>, a: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map1::<8, 2, _>(py, a, "dual_quat", &[8], &[2], |d| {
        let n = DualQuaternion::from_array(d).norm();
        Ok([n.re, n.du])
    })
}

/// Points (..., 3) moved by unit dual quaternions (..., 8): σ (1 + εp) σ̄*.
#[pyfunction]
fn dq_transform_point<'py>(py: Python<'py>, a: &Bound<'py, PyAny>, p: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map2::<8, 3, 3, _, _>(py, (a, p), ["dual_quat", "points"], ["dual quaternions", "points"], &[3], |d, p| {
        // normalized first, as to_rigid and scipy's from_dual_quat do; a zero real part is the dual
        // quaternion's fault, not the points'
        let tf = DualQuaternion::from_array(d).normalize().map_err(|e| Blame("dual_quat", e))?;
        if !p.iter().all(|v| v.is_finite()) {
            return Err(Blame("points", RotError::NonFinite));
        }
        Ok(*tf.transform_point(p))
    })
}

/// ScLERP between unit dual quaternions at fractions s (paired, either side one item).
#[pyfunction]
fn dq_sclerp<'py>(py: Python<'py>, a: &Bound<'py, PyAny>, b: &Bound<'py, PyAny>, s: f64) -> PyResult<Out<'py>> {
    map2::<8, 8, 8, RotError, _>(py, (a, b), ["a", "b"], ["dual quaternions", "dual quaternions"], &[8], |a, b| {
        let ta = DualQuaternion::from_array(a).normalize()?;
        let tb = DualQuaternion::from_array(b).normalize()?;
        Ok(ta.sclerp(&tb, s)?.dual_quaternion().to_array())
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rt_compose, m)?)?;
    m.add_function(wrap_pyfunction!(rt_apply, m)?)?;
    m.add_function(wrap_pyfunction!(rt_inv, m)?)?;
    m.add_function(wrap_pyfunction!(rt_from_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(rt_as_exp_coords, m)?)?;
    m.add_function(wrap_pyfunction!(rt_from_exp_coords, m)?)?;
    m.add_function(wrap_pyfunction!(rt_as_dual_quat, m)?)?;
    m.add_function(wrap_pyfunction!(rt_from_dual_quat, m)?)?;
    m.add_function(wrap_pyfunction!(dq_mul, m)?)?;
    m.add_function(wrap_pyfunction!(dq_unary, m)?)?;
    m.add_function(wrap_pyfunction!(dq_norm, m)?)?;
    m.add_function(wrap_pyfunction!(dq_transform_point, m)?)?;
    m.add_function(wrap_pyfunction!(dq_sclerp, m)?)?;
    Ok(())
}
