//! Kernels of `quatdyn.Rotation` (scipy's scalar-last (x, y, z, w) order) and `quatdyn.Quaternion` (the `q_*`
//! kernels, scalar-first (w, x, y, z)), on the shared machinery of [`crate::ffi`].

use std::sync::atomic::{AtomicUsize, Ordering};

use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use quatdyn_rot::{EulerAngles, EulerSequence, Quaternion, RotError, UnitQuaternion};
use rayon::prelude::*;

use crate::errors;
use crate::ffi::*;

/// Item i of a flat (x, y, z, w) slice as a rotation.
#[inline(always)]
fn uq(s: &[f64], i: usize) -> UnitQuaternion<f64> {
    uq4(rd::<4>(s, i))
}

#[inline(always)]
fn xyzw(q: UnitQuaternion<f64>) -> [f64; 4] {
    let [w, x, y, z] = q.to_array();
    [x, y, z, w]
}

/// (x, y, z, w) with scipy's sign for a quaternion found from a matrix (Markley's branch choice in
/// `Rotation.from_matrix`): the component of largest magnitude positive, ties to the first of x, y, z, w.
#[inline(always)]
fn xyzw_markley(q: UnitQuaternion<f64>) -> [f64; 4] {
    xyzw(markley_sign(q))
}

/// q or −q, whichever has the component of largest magnitude positive (ties to the first of x, y, z, w).
#[inline(always)]
pub(crate) fn markley_sign(q: UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let v = xyzw(q);
    let k = (1..4).fold(0, |k, i| if v[i].abs() > v[k].abs() { i } else { k });
    if v[k] < 0.0 {
        UnitQuaternion::new_unchecked(-q.quaternion())
    } else {
        q
    }
}

/// (x, y, z, w) → rotation, trusting the Python layer that it is unit.
#[inline(always)]
fn uq4([x, y, z, w]: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z))
}

/// Normalizes (..., 4) quaternions; zero norm or non-finite is an error.
#[pyfunction]
fn normalize_quat<'py>(py: Python<'py>, quat: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map1::<4, 4, _>(
        py,
        quat,
        "quat",
        &[4],
        &[4],
        #[inline(always)]
        |q| Ok(Quaternion::from_array(q).normalize()?.to_array()),
    )
}

#[pyfunction]
fn as_matrix<'py>(py: Python<'py>, quat: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map1::<4, 9, _>(
        py,
        quat,
        "quat",
        &[4],
        &[3, 3],
        #[inline(always)]
        |q| {
            let [r0, r1, r2] = uq4(q).to_matrix().0;
            Ok([r0[0], r0[1], r0[2], r1[0], r1[1], r1[2], r2[0], r2[1], r2[2]])
        },
    )
}

/// Matrices (..., 3, 3) → quaternions. det ≤ 0 is an error unless `assume_valid`; a matrix whose Gram matrix is
/// not the identity within 1e-12 is first replaced by its nearest rotation (the polar factor, as scipy does).
#[pyfunction]
fn from_matrix<'py>(py: Python<'py>, matrix: &Bound<'py, PyAny>, assume_valid: bool) -> PyResult<Out<'py>> {
    map1::<9, 4, _>(
        py,
        matrix,
        "matrix",
        &[3, 3],
        &[4],
        #[inline(always)]
        |v| {
            let m = [[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]];
            if assume_valid {
                return Ok(xyzw_markley(UnitQuaternion::from_matrix_unchecked(&m).renormalized()));
            }
            match UnitQuaternion::from_matrix_tol(&m, 1e-12) {
                Err(RotError::NotOrthogonal) => nearest_rotation(&m),
                other => other,
            }
            .map(xyzw_markley)
        },
    )
}

/// The SVD projection, kept out of line: it is rare, and inlined it would bloat the per-item loop.
#[cold]
#[inline(never)]
fn nearest_rotation(m: &[[f64; 3]; 3]) -> Result<UnitQuaternion<f64>, RotError> {
    UnitQuaternion::from_matrix_nearest(m)
}

#[pyfunction]
fn from_rotvec<'py>(py: Python<'py>, rotvec: &Bound<'py, PyAny>, scale: f64) -> PyResult<Out<'py>> {
    map1::<3, 4, _>(
        py,
        rotvec,
        "rot_vec",
        &[3],
        &[4],
        #[inline(always)]
        |r| UnitQuaternion::from_rotation_vector(r.map(|x| x * scale)).map(xyzw),
    )
}

#[pyfunction]
fn as_rotvec<'py>(py: Python<'py>, quat: &Bound<'py, PyAny>, scale: f64) -> PyResult<Out<'py>> {
    map1::<4, 3, _>(
        py,
        quat,
        "quat",
        &[4],
        &[3],
        #[inline(always)]
        |q| Ok(uq4(q).to_rotation_vector().map(|x| x * scale)),
    )
}

#[pyfunction]
fn from_mrp<'py>(py: Python<'py>, mrp: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map1::<3, 4, _>(
        py,
        mrp,
        "mrp",
        &[3],
        &[4],
        #[inline(always)]
        |p| UnitQuaternion::from_mrp(p).map(xyzw),
    )
}

#[pyfunction]
fn as_mrp<'py>(py: Python<'py>, quat: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map1::<4, 3, _>(
        py,
        quat,
        "quat",
        &[4],
        &[3],
        #[inline(always)]
        |q| Ok(*uq4(q).to_mrp()),
    )
}

fn sequence(axes: [u8; 3], intrinsic: bool) -> PyResult<EulerSequence> {
    EulerSequence::new(axes, intrinsic).map_err(|e| errors::input(format!("seq: {e}")))
}

#[pyfunction]
fn from_euler<'py>(
    py: Python<'py>,
    axes: [u8; 3],
    intrinsic: bool,
    angles: &Bound<'py, PyAny>,
    scale: f64,
) -> PyResult<Out<'py>> {
    let seq = sequence(axes, intrinsic)?;
    map1::<3, 4, _>(
        py,
        angles,
        "angles",
        &[3],
        &[4],
        #[inline(always)]
        |a| UnitQuaternion::from_euler(seq, a.map(|x| x * scale)).map(xyzw),
    )
}

/// Returns (angles, number of rotations at gimbal lock).
#[pyfunction]
fn as_euler<'py>(
    py: Python<'py>,
    quat: &Bound<'py, PyAny>,
    axes: [u8; 3],
    intrinsic: bool,
    scale: f64,
) -> PyResult<(Out<'py>, usize)> {
    let seq = sequence(axes, intrinsic)?;
    angles_with_locks(
        py,
        quat,
        scale,
        #[inline(always)]
        |q| Ok(q.to_euler(seq)),
    )
}

/// Angles of each rotation (scaled) and how many were at gimbal lock.
#[inline(always)]
fn angles_with_locks<'py, F>(py: Python<'py>, quat: &Bound<'py, PyAny>, scale: f64, f: F) -> PyResult<(Out<'py>, usize)>
where
    F: Fn(UnitQuaternion<f64>) -> Result<EulerAngles<f64>, RotError> + Sync + Send,
{
    let locks = AtomicUsize::new(0);
    let out = map1::<4, 3, _>(
        py,
        quat,
        "quat",
        &[4],
        &[3],
        #[inline(always)]
        |q| {
            let e = f(uq4(q))?;
            if e.gimbal_lock {
                locks.fetch_add(1, Ordering::Relaxed);
            }
            Ok(e.angles.map(|x| x * scale))
        },
    )?;
    Ok((out, locks.into_inner()))
}

/// Davenport angles about `axes` (3, 3) (rows are the axes), with the number of locked rotations.
#[pyfunction]
fn as_davenport<'py>(
    py: Python<'py>,
    quat: &Bound<'py, PyAny>,
    axes: &Bound<'py, PyAny>,
    intrinsic: bool,
    scale: f64,
) -> PyResult<(Out<'py>, usize)> {
    let axes = ro(axes)?;
    let a = slice(&axes, "axes", &[3, 3])?;
    if a.len() != 9 {
        return Err(errors::input("`axes` must be one set of 3 axes, shape (3, 3)"));
    }
    let ax = [[a[0], a[1], a[2]], [a[3], a[4], a[5]], [a[6], a[7], a[8]]];
    UnitQuaternion::<f64>::identity()
        .to_davenport(ax, intrinsic)
        .map_err(|_| errors::input("Consecutive axes must be orthogonal."))?;
    angles_with_locks(
        py,
        quat,
        scale,
        #[inline(always)]
        |q| q.to_davenport(ax, intrinsic),
    )
}

/// p ⊗ q where either operand may hold one rotation (broadcast); renormalized as scipy does.
#[pyfunction]
fn compose<'py>(py: Python<'py>, p: &Bound<'py, PyAny>, q: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map2::<4, 4, 4, _>(py, (p, q), ["p", "q"], ["rotations", "rotations"], &[4], |a, b| {
        let r = (uq4(a) * uq4(b)).quaternion();
        Ok(xyzw(UnitQuaternion::new_unchecked(r / r.norm())))
    })
}

/// Rotates vectors (..., 3) by rotations (..., 4) where either may hold one item (broadcast).
#[pyfunction]
fn apply<'py>(
    py: Python<'py>,
    quat: &Bound<'py, PyAny>,
    vectors: &Bound<'py, PyAny>,
    inverse: bool,
) -> PyResult<Out<'py>> {
    // the inverse rotation is the conjugate: one code path, no branch per item
    let s = if inverse { -1.0 } else { 1.0 };
    map2::<4, 3, 3, _>(py, (quat, vectors), ["quat", "vectors"], ["rotations", "vectors"], &[3], |[x, y, z, w], v| {
        Ok(*UnitQuaternion::new_unchecked(Quaternion::new(w, s * x, s * y, s * z)).rotate_vector(v))
    })
}

#[pyfunction]
fn inv<'py>(py: Python<'py>, quat: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map1::<4, 4, _>(
        py,
        quat,
        "quat",
        &[4],
        &[4],
        #[inline(always)]
        |[x, y, z, w]| Ok([-x, -y, -z, w]),
    )
}

#[pyfunction]
fn magnitude<'py>(py: Python<'py>, quat: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map1::<4, 1, _>(
        py,
        quat,
        "quat",
        &[4],
        &[],
        #[inline(always)]
        |q| Ok([uq4(q).angle()]),
    )
}

/// scipy's `Slerp.__call__` in one pass: for each time t (any shape), the interval i with
/// times[i] ≤ t ≤ times[i + 1] (t = times[0] takes the first), α = (t − tᵢ)/(tᵢ₊₁ − tᵢ), and the short-path
/// slerp between keys i and i + 1. `times` must be strictly increasing (checked by the caller).
#[pyfunction]
fn slerp<'py>(
    py: Python<'py>,
    keys: &Bound<'py, PyAny>,
    times: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
) -> PyResult<Out<'py>> {
    let (keys, times, t) = (ro(keys)?, ro(times)?, ro(t)?);
    let k = slice(&keys, "keys", &[4])?;
    let tk = slice(&times, "times", &[])?;
    let ts = t.as_slice().map_err(|_| errors::input("`times` must be C-contiguous"))?;
    if tk.len() != k.len() / 4 || tk.len() < 2 {
        return Err(errors::input("slerp: need one time per key and at least 2 keys"));
    }
    let (first, last) = (tk[0], tk[tk.len() - 1]);
    if let Some(bad) = ts.iter().find(|&&x| !(first..=last).contains(&x)) {
        return Err(errors::input(format!(
            "Interpolation times must be within the range [{first}, {last}], both inclusive (got {bad})."
        )));
    }
    let shape = with_last(t.shape(), 0, &[4]);
    run::<4, RotError, _>(
        py,
        &shape,
        ts.len(),
        "times",
        #[inline(always)]
        |i| {
            let x = ts[i];
            let j = tk.partition_point(|&v| v < x).saturating_sub(1).min(tk.len() - 2);
            let alpha = (x - tk[j]) / (tk[j + 1] - tk[j]);
            Ok(xyzw(uq(k, j).slerp(&uq(k, j + 1), alpha)))
        },
    )
}

/// Markley's weighted mean of flat (n, 4) rotations: M = Σ wᵢ qᵢ qᵢᵀ accumulated in parallel chunks, then its
/// dominant eigenvector.
#[pyfunction]
#[pyo3(signature = (quat, weights=None))]
fn mean<'py>(py: Python<'py>, quat: &Bound<'py, PyAny>, weights: Option<&Bound<'py, PyAny>>) -> PyResult<Out<'py>> {
    let quat = ro(quat)?;
    let s = slice(&quat, "quat", &[4])?;
    let n = s.len() / 4;
    let weights = weights.map(ro).transpose()?;
    let w = match &weights {
        Some(w) => Some(slice(w, "weights", &[])?),
        None => None,
    };
    if n == 0 || w.is_some_and(|w| w.len() != n) {
        return Err(errors::input("mean: need at least one rotation and one weight per rotation"));
    }
    if w.is_some_and(|w| w.iter().any(|x| !x.is_finite() || *x < 0.0)) {
        return Err(errors::input("`weights` must be finite and non-negative."));
    }
    let moment = |lo: usize, hi: usize| {
        let mut m = [[0.0f64; 4]; 4];
        for i in lo..hi {
            let [x, y, z, qw] = rd::<4>(s, i);
            let a = [qw, x, y, z];
            let wi = w.map_or(1.0, |w| w[i]);
            for r in 0..4 {
                for c in r..4 {
                    m[r][c] += wi * a[r] * a[c];
                }
            }
        }
        m
    };
    let m = guarded(py, "quat", || {
        let parts: Vec<[[f64; 4]; 4]> = if n >= PAR_MIN {
            let chunk = n.div_ceil(rayon::current_num_threads() * 4);
            (0..n.div_ceil(chunk)).into_par_iter().map(|c| moment(c * chunk, ((c + 1) * chunk).min(n))).collect()
        } else {
            vec![moment(0, n)]
        };
        // sum the upper triangles, then mirror
        let mut u = [[0.0f64; 4]; 4];
        for p in parts {
            for (ur, pr) in u.iter_mut().zip(p) {
                for (e, x) in ur.iter_mut().zip(pr) {
                    *e += x;
                }
            }
        }
        let m: [[f64; 4]; 4] = std::array::from_fn(|r| std::array::from_fn(|c| u[r.min(c)][r.max(c)]));
        m
    })?;
    let q = UnitQuaternion::mean_from_moment(&m).map_err(|e| errors::input(format!("mean: {e}")))?;
    to_py(py, xyzw(q).to_vec(), &[4])
}

/// Wahba's problem without copies: (quaternion xyzw, rssd over the finite weights). `weights` may hold one +inf.
#[pyfunction]
fn align_vectors<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    weights: &Bound<'py, PyAny>,
) -> PyResult<(Out<'py>, f64)> {
    let a = ro(a)?;
    let b = ro(b)?;
    let weights = ro(weights)?;
    let (sa, sb, w) = (slice(&a, "a", &[3])?, slice(&b, "b", &[3])?, slice(&weights, "weights", &[])?);
    let (va, vb) = (sa.as_chunks::<3>().0, sb.as_chunks::<3>().0);
    let out = guarded(py, "a", || UnitQuaternion::align_vectors(va, vb, Some(w)))?
        .map_err(|e| errors::input(format!("align_vectors: {e}")))?;
    // the SVD branch ends in a matrix, whose quaternion takes scipy's from_matrix sign
    let q =
        if w.iter().all(|x| x.is_finite()) && va.len() > 1 { xyzw_markley(out.rotation) } else { xyzw(out.rotation) };
    Ok((to_py(py, q.to_vec(), &[4])?, out.rssd))
}

/// Hamilton products of (w, x, y, z) quaternions, either operand may have one item.
#[pyfunction]
fn q_mul<'py>(py: Python<'py>, p: &Bound<'py, PyAny>, q: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map2::<4, 4, 4, _>(py, (p, q), ["p", "q"], ["quaternions", "quaternions"], &[4], |a, b| {
        Ok((Quaternion::from_array(a) * Quaternion::from_array(b)).to_array())
    })
}

/// Elementwise exp, log, sqrt, or pow (`op` = "exp" | "log" | "sqrt" | "pow") of (w, x, y, z) quaternions.
#[pyfunction]
fn q_unary<'py>(py: Python<'py>, q: &Bound<'py, PyAny>, op: &str, exponent: f64) -> PyResult<Out<'py>> {
    let f: fn(Quaternion<f64>, f64) -> Result<Quaternion<f64>, RotError> = match op {
        "exp" => |q, _| Ok(q.exp()),
        "log" => |q, _| q.log(),
        "sqrt" => |q, _| q.sqrt(),
        "pow" => |q, t| q.powf(t),
        _ => return Err(errors::input(format!("unknown operation {op:?}"))),
    };
    map1::<4, 4, _>(
        py,
        q,
        "q",
        &[4],
        &[4],
        #[inline(always)]
        |a| f(Quaternion::from_array(a), exponent).map(|r| r.to_array()),
    )
}

/// L_Q(v) = q v q⁻¹ (or the frame form q⁻¹ v q) for (w, x, y, z) quaternions of any non-zero norm.
#[pyfunction]
fn q_rotate<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    vectors: &Bound<'py, PyAny>,
    frame: bool,
) -> PyResult<Out<'py>> {
    map2::<4, 3, 3, _>(py, (q, vectors), ["q", "v"], ["quaternions", "vectors"], &[3], |a, v| {
        let u = UnitQuaternion::new_normalize(Quaternion::from_array(a))?;
        Ok(if frame { *u.transform_frame(v) } else { *u.rotate_vector(v) })
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(normalize_quat, m)?)?;
    m.add_function(wrap_pyfunction!(as_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(from_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(from_rotvec, m)?)?;
    m.add_function(wrap_pyfunction!(as_rotvec, m)?)?;
    m.add_function(wrap_pyfunction!(from_mrp, m)?)?;
    m.add_function(wrap_pyfunction!(as_mrp, m)?)?;
    m.add_function(wrap_pyfunction!(from_euler, m)?)?;
    m.add_function(wrap_pyfunction!(as_euler, m)?)?;
    m.add_function(wrap_pyfunction!(as_davenport, m)?)?;
    m.add_function(wrap_pyfunction!(compose, m)?)?;
    m.add_function(wrap_pyfunction!(apply, m)?)?;
    m.add_function(wrap_pyfunction!(inv, m)?)?;
    m.add_function(wrap_pyfunction!(magnitude, m)?)?;
    m.add_function(wrap_pyfunction!(slerp, m)?)?;
    m.add_function(wrap_pyfunction!(mean, m)?)?;
    m.add_function(wrap_pyfunction!(align_vectors, m)?)?;
    m.add_function(wrap_pyfunction!(q_mul, m)?)?;
    m.add_function(wrap_pyfunction!(q_unary, m)?)?;
    m.add_function(wrap_pyfunction!(q_rotate, m)?)?;
    Ok(())
}
