//! `quatdyn._quatdyn`: the native kernels behind the Python package. The only crate that knows pyo3.
//!
//! Every kernel takes C-contiguous, aligned float64 arrays (the Python layer guarantees it with
//! `quatdyn._arrays.f64c`, which copies anything else — misaligned buffers from unpickling included), checks it
//! again, releases the GIL, and maps item by item; batches of ≥ 1e5 items are split over threads with rayon, and
//! each item is computed by the same code either way, so results do not depend on the thread count.
//! Rotation kernels use scipy's scalar-last (x, y, z, w) order; `q_*` kernels for `Quaternion` use (w, x, y, z).
//! Bad input becomes a `ValueError` naming the argument and the first offending index; nothing panics.

use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quatdyn_rot::{EulerSequence, Quaternion, RotError, UnitQuaternion};
use rayon::prelude::*;

const PAR_MIN: usize = 100_000;

type Arr<'py> = PyReadonlyArrayDyn<'py, f64>;
type Out<'py> = Bound<'py, PyArrayDyn<f64>>;

/// A failed item: its index and why.
struct ItemError(usize, RotError);

fn slice<'a>(a: &'a Arr<'_>, name: &str, last: usize) -> PyResult<&'a [f64]> {
    if !a.is_aligned() {
        return Err(PyValueError::new_err(format!("`{name}` is not aligned (internal: pass it through f64c)")));
    }
    let s = a.as_slice().map_err(|_| PyValueError::new_err(format!("`{name}` must be C-contiguous")))?;
    if last > 0 && s.len() % last != 0 {
        return Err(PyValueError::new_err(format!("`{name}` must have a last dimension of {last}")));
    }
    Ok(s)
}

/// Runs `f(i)` for i in 0..n without the GIL, in parallel for large n, collecting O outputs per item.
fn run<const O: usize, F>(py: Python<'_>, n: usize, f: F) -> Result<Vec<f64>, ItemError>
where
    F: Fn(usize) -> Result<[f64; O], ItemError> + Sync + Send,
{
    py.detach(|| {
        let mut out = vec![0.0; n * O];
        if n >= PAR_MIN {
            out.par_chunks_mut(O).with_min_len(4096).enumerate().try_for_each(|(i, o)| {
                o.copy_from_slice(&f(i)?);
                Ok(())
            })?;
        } else {
            for (i, o) in out.chunks_exact_mut(O).enumerate() {
                o.copy_from_slice(&f(i)?);
            }
        }
        Ok(out)
    })
}

fn to_py<'py>(py: Python<'py>, v: Vec<f64>, shape: &[usize]) -> PyResult<Out<'py>> {
    PyArray1::from_vec(py, v).reshape(shape)
}

fn err(what: &str, e: ItemError) -> PyErr {
    let ItemError(i, kind) = e;
    let msg = match kind {
        RotError::ZeroNorm => format!("Found zero norm quaternions in `{what}` (first at index {i})."),
        RotError::NonFinite => format!("`{what}` contains NaN or infinity (first at index {i})."),
        RotError::Reflection => {
            format!("Non-positive determinant (left-handed or null coordinate frame) in rotation matrix {i}.")
        }
        other => format!("`{what}` item {i}: {other}"),
    };
    PyValueError::new_err(msg)
}

#[inline(always)]
fn rd<const K: usize>(s: &[f64], i: usize) -> [f64; K] {
    let mut o = [0.0; K];
    o.copy_from_slice(&s[i * K..i * K + K]);
    o
}

/// (x, y, z, w) → rotation, trusting the Python layer that it is unit.
#[inline(always)]
fn uq(s: &[f64], i: usize) -> UnitQuaternion<f64> {
    let [x, y, z, w] = rd::<4>(s, i);
    UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z))
}

#[inline(always)]
fn xyzw(q: UnitQuaternion<f64>) -> [f64; 4] {
    let [w, x, y, z] = q.to_array();
    [x, y, z, w]
}

/// Index into an operand that is either one item (broadcast) or n items.
#[inline(always)]
fn bi(len: usize, i: usize) -> usize {
    if len == 1 {
        0
    } else {
        i
    }
}

fn shape_of(a: &Arr<'_>) -> Vec<usize> {
    a.shape().to_vec()
}

fn with_last(shape: &[usize], drop: usize, add: &[usize]) -> Vec<usize> {
    let mut s = shape[..shape.len() - drop].to_vec();
    s.extend_from_slice(add);
    s
}

/// Normalizes (..., 4) quaternions; zero norm or non-finite is an error.
#[pyfunction]
fn normalize_quat<'py>(py: Python<'py>, quat: Arr<'py>) -> PyResult<Out<'py>> {
    let s = slice(&quat, "quat", 4)?;
    let out = run::<4, _>(py, s.len() / 4, |i| {
        let q = Quaternion::from_array(rd::<4>(s, i));
        let n = q.norm();
        if !n.is_finite() {
            return Err(ItemError(i, RotError::NonFinite));
        }
        if n == 0.0 {
            return Err(ItemError(i, RotError::ZeroNorm));
        }
        Ok((q / n).to_array())
    })
    .map_err(|e| err("quat", e))?;
    to_py(py, out, &shape_of(&quat))
}

#[pyfunction]
fn as_matrix<'py>(py: Python<'py>, quat: Arr<'py>) -> PyResult<Out<'py>> {
    let s = slice(&quat, "quat", 4)?;
    let out = run::<9, _>(py, s.len() / 4, |i| {
        let m = uq(s, i).to_matrix();
        Ok([m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]])
    })
    .map_err(|e| err("quat", e))?;
    to_py(py, out, &with_last(&shape_of(&quat), 1, &[3, 3]))
}

/// Matrices (..., 3, 3) → quaternions. det ≤ 0 is an error unless `assume_valid`; a matrix whose Gram matrix is
/// not the identity within 1e-12 is first replaced by its nearest rotation (the polar factor, as scipy does).
#[pyfunction]
fn from_matrix<'py>(py: Python<'py>, matrix: Arr<'py>, assume_valid: bool) -> PyResult<Out<'py>> {
    let s = slice(&matrix, "matrix", 9)?;
    let out = run::<4, _>(py, s.len() / 9, |i| {
        let v = rd::<9>(s, i);
        let m = [[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]];
        if assume_valid {
            return Ok(xyzw(UnitQuaternion::from_matrix_unchecked(&m).renormalized()));
        }
        match UnitQuaternion::from_matrix_tol(&m, 1e-12) {
            Ok(q) => Ok(xyzw(q)),
            Err(RotError::NotOrthogonal) => {
                UnitQuaternion::from_matrix_nearest(&m).map(xyzw).map_err(|e| ItemError(i, e))
            }
            Err(e) => Err(ItemError(i, e)),
        }
    })
    .map_err(|e| err("matrix", e))?;
    to_py(py, out, &with_last(&shape_of(&matrix), 2, &[4]))
}

#[pyfunction]
fn from_rotvec<'py>(py: Python<'py>, rotvec: Arr<'py>, scale: f64) -> PyResult<Out<'py>> {
    let s = slice(&rotvec, "rotvec", 3)?;
    let out = run::<4, _>(py, s.len() / 3, |i| {
        let r = rd::<3>(s, i).map(|x| x * scale);
        UnitQuaternion::from_rotation_vector(r).map(xyzw).map_err(|e| ItemError(i, e))
    })
    .map_err(|e| err("rotvec", e))?;
    to_py(py, out, &with_last(&shape_of(&rotvec), 1, &[4]))
}

#[pyfunction]
fn as_rotvec<'py>(py: Python<'py>, quat: Arr<'py>, scale: f64) -> PyResult<Out<'py>> {
    let s = slice(&quat, "quat", 4)?;
    let out = run::<3, _>(py, s.len() / 4, |i| Ok(uq(s, i).to_rotation_vector().map(|x| x * scale)))
        .map_err(|e| err("quat", e))?;
    to_py(py, out, &with_last(&shape_of(&quat), 1, &[3]))
}

#[pyfunction]
fn from_mrp<'py>(py: Python<'py>, mrp: Arr<'py>) -> PyResult<Out<'py>> {
    let s = slice(&mrp, "mrp", 3)?;
    let out = run::<4, _>(py, s.len() / 3, |i| {
        UnitQuaternion::from_mrp(rd::<3>(s, i)).map(xyzw).map_err(|e| ItemError(i, e))
    })
    .map_err(|e| err("mrp", e))?;
    to_py(py, out, &with_last(&shape_of(&mrp), 1, &[4]))
}

#[pyfunction]
fn as_mrp<'py>(py: Python<'py>, quat: Arr<'py>) -> PyResult<Out<'py>> {
    let s = slice(&quat, "quat", 4)?;
    let out = run::<3, _>(py, s.len() / 4, |i| Ok(uq(s, i).to_mrp())).map_err(|e| err("quat", e))?;
    to_py(py, out, &with_last(&shape_of(&quat), 1, &[3]))
}

fn sequence(axes: [u8; 3], intrinsic: bool) -> PyResult<EulerSequence> {
    EulerSequence::new(axes, intrinsic).map_err(|e| PyValueError::new_err(format!("seq: {e}")))
}

#[pyfunction]
fn from_euler<'py>(
    py: Python<'py>,
    axes: [u8; 3],
    intrinsic: bool,
    angles: Arr<'py>,
    scale: f64,
) -> PyResult<Out<'py>> {
    let seq = sequence(axes, intrinsic)?;
    let s = slice(&angles, "angles", 3)?;
    let out = run::<4, _>(py, s.len() / 3, |i| {
        UnitQuaternion::from_euler(seq, rd::<3>(s, i).map(|x| x * scale)).map(xyzw).map_err(|e| ItemError(i, e))
    })
    .map_err(|e| err("angles", e))?;
    to_py(py, out, &with_last(&shape_of(&angles), 1, &[4]))
}

/// Returns (angles, number of rotations at gimbal lock).
#[pyfunction]
fn as_euler<'py>(
    py: Python<'py>,
    quat: Arr<'py>,
    axes: [u8; 3],
    intrinsic: bool,
    scale: f64,
) -> PyResult<(Out<'py>, usize)> {
    let seq = sequence(axes, intrinsic)?;
    let s = slice(&quat, "quat", 4)?;
    let out = run::<4, _>(py, s.len() / 4, |i| {
        let e = uq(s, i).to_euler(seq);
        let [a, b, c] = e.angles;
        Ok([a * scale, b * scale, c * scale, e.gimbal_lock as u8 as f64])
    })
    .map_err(|e| err("quat", e))?;
    split_locks(py, out, &with_last(&shape_of(&quat), 1, &[3]))
}

fn split_locks<'py>(py: Python<'py>, out: Vec<f64>, shape: &[usize]) -> PyResult<(Out<'py>, usize)> {
    let locks = out.chunks_exact(4).filter(|c| c[3] != 0.0).count();
    let angles: Vec<f64> = out.chunks_exact(4).flat_map(|c| [c[0], c[1], c[2]]).collect();
    Ok((to_py(py, angles, shape)?, locks))
}

/// Davenport angles about `axes` (3, 3) (rows are the axes), with the number of locked rotations.
#[pyfunction]
fn as_davenport<'py>(
    py: Python<'py>,
    quat: Arr<'py>,
    axes: Arr<'py>,
    intrinsic: bool,
    scale: f64,
) -> PyResult<(Out<'py>, usize)> {
    let s = slice(&quat, "quat", 4)?;
    let a = slice(&axes, "axes", 9)?;
    if a.len() != 9 {
        return Err(PyValueError::new_err("`axes` must be one set of 3 axes, shape (3, 3)"));
    }
    let ax = [[a[0], a[1], a[2]], [a[3], a[4], a[5]], [a[6], a[7], a[8]]];
    UnitQuaternion::<f64>::identity()
        .to_davenport(ax, intrinsic)
        .map_err(|_| PyValueError::new_err("Consecutive axes must be orthogonal."))?;
    let out = run::<4, _>(py, s.len() / 4, |i| {
        let e = uq(s, i).to_davenport(ax, intrinsic).map_err(|e| ItemError(i, e))?;
        let [a, b, c] = e.angles;
        Ok([a * scale, b * scale, c * scale, e.gimbal_lock as u8 as f64])
    })
    .map_err(|e| err("axes", e))?;
    split_locks(py, out, &with_last(&shape_of(&quat), 1, &[3]))
}

/// p ⊗ q for flat (n, 4) operands where either may have one item; renormalized as scipy does.
#[pyfunction]
fn compose<'py>(py: Python<'py>, p: Arr<'py>, q: Arr<'py>) -> PyResult<Out<'py>> {
    let (a, b) = (slice(&p, "p", 4)?, slice(&q, "q", 4)?);
    let (na, nb) = (a.len() / 4, b.len() / 4);
    if na != nb && na != 1 && nb != 1 {
        return Err(PyValueError::new_err(format!("Cannot broadcast {na} rotations to {nb} rotations.")));
    }
    let n = if na == 1 { nb } else { na };
    let out = run::<4, _>(py, n, |i| {
        let r = (uq(a, bi(na, i)) * uq(b, bi(nb, i))).quaternion();
        Ok(xyzw(UnitQuaternion::new_unchecked(r / r.norm())))
    })
    .map_err(|e| err("q", e))?;
    to_py(py, out, &[n, 4])
}

/// Rotates flat (n, 3) vectors by flat (m, 4) rotations (one of n, m may be 1).
#[pyfunction]
fn apply<'py>(py: Python<'py>, quat: Arr<'py>, vectors: Arr<'py>, inverse: bool) -> PyResult<Out<'py>> {
    let (a, v) = (slice(&quat, "quat", 4)?, slice(&vectors, "vectors", 3)?);
    let (na, nv) = (a.len() / 4, v.len() / 3);
    if na != nv && na != 1 && nv != 1 {
        return Err(PyValueError::new_err(format!("Cannot broadcast {na} rotations to {nv} vectors.")));
    }
    let n = if na == 1 { nv } else { na };
    let out = run::<3, _>(py, n, |i| {
        let q = uq(a, bi(na, i));
        let x = rd::<3>(v, bi(nv, i));
        Ok(if inverse { q.transform_frame(x) } else { q.rotate_vector(x) })
    })
    .map_err(|e| err("vectors", e))?;
    to_py(py, out, &[n, 3])
}

#[pyfunction]
fn inv<'py>(py: Python<'py>, quat: Arr<'py>) -> PyResult<Out<'py>> {
    let s = slice(&quat, "quat", 4)?;
    let out = run::<4, _>(py, s.len() / 4, |i| {
        let [x, y, z, w] = rd::<4>(s, i);
        Ok([-x, -y, -z, w])
    })
    .map_err(|e| err("quat", e))?;
    to_py(py, out, &shape_of(&quat))
}

#[pyfunction]
fn magnitude<'py>(py: Python<'py>, quat: Arr<'py>) -> PyResult<Out<'py>> {
    let s = slice(&quat, "quat", 4)?;
    let out = run::<1, _>(py, s.len() / 4, |i| Ok([uq(s, i).angle()])).map_err(|e| err("quat", e))?;
    to_py(py, out, &with_last(&shape_of(&quat), 1, &[]))
}

/// Slerp between paired flat (n, 4) rotations at times t (n,) in [0, 1].
#[pyfunction]
fn slerp<'py>(py: Python<'py>, q0: Arr<'py>, q1: Arr<'py>, t: Arr<'py>) -> PyResult<Out<'py>> {
    let (a, b, ts) = (slice(&q0, "q0", 4)?, slice(&q1, "q1", 4)?, slice(&t, "t", 1)?);
    let n = ts.len();
    if a.len() != 4 * n || b.len() != 4 * n {
        return Err(PyValueError::new_err("q0, q1 and t must have the same length"));
    }
    let out = run::<4, _>(py, n, |i| Ok(xyzw(uq(a, i).slerp(&uq(b, i), ts[i])))).map_err(|e| err("t", e))?;
    to_py(py, out, &[n, 4])
}

/// Markley's weighted mean of flat (n, 4) rotations.
#[pyfunction]
#[pyo3(signature = (quat, weights=None))]
fn mean<'py>(py: Python<'py>, quat: Arr<'py>, weights: Option<Arr<'py>>) -> PyResult<Out<'py>> {
    let s = slice(&quat, "quat", 4)?;
    let qs: Vec<UnitQuaternion<f64>> = (0..s.len() / 4).map(|i| uq(s, i)).collect();
    let w = match &weights {
        Some(w) => Some(slice(w, "weights", 1)?),
        None => None,
    };
    let m = py.detach(|| UnitQuaternion::mean(&qs, w)).map_err(|e| PyValueError::new_err(format!("mean: {e}")))?;
    to_py(py, xyzw(m).to_vec(), &[4])
}

/// Wahba's problem: (quaternion xyzw, rssd). `weights` may hold one +inf.
#[pyfunction]
fn align_vectors<'py>(py: Python<'py>, a: Arr<'py>, b: Arr<'py>, weights: Arr<'py>) -> PyResult<(Out<'py>, f64)> {
    let (sa, sb, w) = (slice(&a, "a", 3)?, slice(&b, "b", 3)?, slice(&weights, "weights", 1)?);
    let n = sa.len() / 3;
    let va: Vec<[f64; 3]> = (0..n).map(|i| rd::<3>(sa, i)).collect();
    let vb: Vec<[f64; 3]> = (0..sb.len() / 3).map(|i| rd::<3>(sb, i)).collect();
    let out = py
        .detach(|| UnitQuaternion::align_vectors(&va, &vb, Some(w)))
        .map_err(|e| PyValueError::new_err(format!("align_vectors: {e}")))?;
    Ok((to_py(py, xyzw(out.rotation).to_vec(), &[4])?, out.rssd))
}

/// Hamilton products of (w, x, y, z) quaternions, flat (n, 4), either operand may have one item.
#[pyfunction]
fn q_mul<'py>(py: Python<'py>, p: Arr<'py>, q: Arr<'py>) -> PyResult<Out<'py>> {
    let (a, b) = (slice(&p, "p", 4)?, slice(&q, "q", 4)?);
    let (na, nb) = (a.len() / 4, b.len() / 4);
    if na != nb && na != 1 && nb != 1 {
        return Err(PyValueError::new_err(format!("Cannot broadcast {na} quaternions to {nb}.")));
    }
    let n = if na == 1 { nb } else { na };
    let out = run::<4, _>(py, n, |i| {
        Ok((Quaternion::from_array(rd::<4>(a, bi(na, i))) * Quaternion::from_array(rd::<4>(b, bi(nb, i)))).to_array())
    })
    .map_err(|e| err("q", e))?;
    to_py(py, out, &[n, 4])
}

/// Elementwise exp, log, sqrt, or pow (`op` = "exp" | "log" | "sqrt" | "pow") of (w, x, y, z) quaternions.
#[pyfunction]
fn q_unary<'py>(py: Python<'py>, q: Arr<'py>, op: &str, exponent: f64) -> PyResult<Out<'py>> {
    let s = slice(&q, "q", 4)?;
    let f: fn(Quaternion<f64>, f64) -> Result<Quaternion<f64>, RotError> = match op {
        "exp" => |q, _| Ok(q.exp()),
        "log" => |q, _| q.log(),
        "sqrt" => |q, _| q.sqrt(),
        "pow" => |q, t| q.powf(t),
        _ => return Err(PyValueError::new_err(format!("unknown operation {op:?}"))),
    };
    let out = run::<4, _>(py, s.len() / 4, |i| {
        f(Quaternion::from_array(rd::<4>(s, i)), exponent).map(|r| r.to_array()).map_err(|e| ItemError(i, e))
    })
    .map_err(|e| err("q", e))?;
    to_py(py, out, &shape_of(&q))
}

/// L_Q(v) = q v q⁻¹ (or the frame form q⁻¹ v q) for (w, x, y, z) quaternions of any non-zero norm.
#[pyfunction]
fn q_rotate<'py>(py: Python<'py>, q: Arr<'py>, vectors: Arr<'py>, frame: bool) -> PyResult<Out<'py>> {
    let (a, v) = (slice(&q, "q", 4)?, slice(&vectors, "v", 3)?);
    let (na, nv) = (a.len() / 4, v.len() / 3);
    if na != nv && na != 1 && nv != 1 {
        return Err(PyValueError::new_err(format!("Cannot broadcast {na} quaternions to {nv} vectors.")));
    }
    let n = if na == 1 { nv } else { na };
    let out = run::<3, _>(py, n, |i| {
        let u = UnitQuaternion::new_normalize(Quaternion::from_array(rd::<4>(a, bi(na, i))))
            .map_err(|e| ItemError(i, e))?;
        let x = rd::<3>(v, bi(nv, i));
        Ok(if frame { u.transform_frame(x) } else { u.rotate_vector(x) })
    })
    .map_err(|e| err("q", e))?;
    to_py(py, out, &[n, 3])
}

/// Number of worker threads rayon uses for large batches.
#[pyfunction]
fn num_threads() -> usize {
    rayon::current_num_threads()
}

#[pymodule]
fn _quatdyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("PARALLEL_MIN_ITEMS", PAR_MIN)?;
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
    m.add_function(wrap_pyfunction!(num_threads, m)?)?;
    Ok(())
}
