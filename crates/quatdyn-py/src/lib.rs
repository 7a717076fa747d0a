//! `quatdyn._quatdyn`: the native kernels behind the Python package. The only crate that knows pyo3.
//!
//! Every kernel reads its inputs through `ro`, which passes C-contiguous, aligned float64 arrays through and has
//! numpy copy anything else (misaligned buffers from unpickling included); releases the GIL for more than a few
//! items; and maps item by item. Batches of ≥ 1e5 items are split over threads with rayon, and each item is
//! computed by the same code either way, so results do not depend on the thread count.
//! Rotation kernels use scipy's scalar-last (x, y, z, w) order; `q_*` kernels for `Quaternion` use (w, x, y, z).
//! Bad input becomes a `ValueError` naming the argument and the first offending index; nothing panics.

use numpy::ndarray::IxDyn;
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::IntoPyDict;
use quatdyn_rot::{EulerAngles, EulerSequence, Quaternion, RotError, UnitQuaternion};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

mod dynamics;
mod errors;
mod frames;
mod montecarlo;
mod reentry;
mod tracking;

const PAR_MIN: usize = 100_000;

type Arr<'py> = PyReadonlyArrayDyn<'py, f64>;
type Out<'py> = Bound<'py, PyArrayDyn<f64>>;

/// A failed item: its index and why.
struct ItemError<E = RotError>(usize, E);

/// How a kernel's per-item error reads as a Python exception message.
trait ItemReason: Send {
    fn message(self, what: &str, i: usize) -> String;
}

impl ItemReason for RotError {
    fn message(self, what: &str, i: usize) -> String {
        match self {
            RotError::ZeroNorm => format!("Found zero norm quaternions in `{what}` (first at index {i})."),
            RotError::NonFinite => format!("`{what}` contains NaN or infinity (first at index {i})."),
            RotError::Reflection => {
                format!("Non-positive determinant (left-handed or null coordinate frame) in rotation matrix {i}.")
            }
            other => format!("`{what}` item {i}: {other}"),
        }
    }
}

fn slice<'a>(a: &'a Arr<'_>, name: &str, tail: &[usize]) -> PyResult<&'a [f64]> {
    let shape = a.shape();
    if shape.len() < tail.len().max(1) || shape[shape.len() - tail.len()..] != *tail {
        let want: Vec<String> = tail.iter().map(|d| d.to_string()).collect();
        let got: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
        let got = if got.len() == 1 { format!("({},)", got[0]) } else { format!("({})", got.join(", ")) };
        return Err(errors::input(format!("Expected `{name}` to have shape (..., {}), got {got}.", want.join(", "))));
    }
    if !a.is_aligned() {
        return Err(errors::input(format!("`{name}` is not aligned")));
    }
    a.as_slice().map_err(|_| errors::input(format!("`{name}` must be C-contiguous")))
}

static NP_ARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static NP_ASCONTIGUOUS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

fn numpy_fn<'py>(py: Python<'py>, cell: &'static PyOnceLock<Py<PyAny>>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    Ok(cell.get_or_try_init(py, || py.import("numpy")?.getattr(name).map(Bound::unbind))?.bind(py).clone())
}

/// `obj` as a C-contiguous, aligned float64 array: the object itself when it already is one (no copy), else
/// numpy's conversion — other dtypes, lists, Fortran order, strided views and misaligned buffers (arrays
/// unpickled on Dask workers, where rust-numpy's as_array would panic) are copied, so kernels read a plain
/// aligned slice.
fn ro<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    let py = obj.py();
    let arr: Bound<'py, PyArrayDyn<f64>> = match obj.cast::<PyArrayDyn<f64>>() {
        Ok(a) if a.is_c_contiguous() && a.is_aligned() => a.clone(),
        Ok(_) => {
            let kw = [("dtype", "float64"), ("order", "C")].into_py_dict(py)?;
            kw.set_item("copy", true)?;
            numpy_fn(py, &NP_ARRAY, "array")?.call((obj,), Some(&kw))?.cast_into()?
        }
        Err(_) => numpy_fn(py, &NP_ASCONTIGUOUS, "ascontiguousarray")?.call1((obj, "float64"))?.cast_into()?,
    };
    arr.try_readonly().map_err(|e| errors::input(format!("array is not readable: {e}")))
}

/// Fills a new numpy array of `shape` (n·O elements) with `f(i)` for i in 0..n, without the GIL, in parallel for
/// large n. The output is numpy's allocation (with its huge-page hint), not a Rust Vec: for outputs above
/// glibc's 32 MiB mmap threshold, page faults on fresh 4 KiB pages otherwise cost more than the arithmetic.
/// A failing item is reported by the lowest index that failed, also when the batch ran in parallel.
#[inline(always)]
fn run<'py, const O: usize, E, F>(py: Python<'py>, shape: &[usize], n: usize, what: &str, f: F) -> PyResult<Out<'py>>
where
    E: ItemReason,
    F: Fn(usize) -> Result<[f64; O], ItemError<E>> + Sync + Send,
{
    let arr = PyArrayDyn::<f64>::zeros(py, IxDyn(shape), false);
    {
        let mut rw = arr.readwrite();
        let out = rw.as_slice_mut().map_err(|_| errors::internal("internal: output not contiguous"))?;
        if out.len() != n * O {
            return Err(errors::internal(format!("internal: output shape {shape:?} for {n} items")));
        }
        // a bug must surface as a ValueError, not as pyo3's PanicException (a BaseException that kills Dask tasks)
        let mut work = || {
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                if n >= PAR_MIN {
                    // every chunk reports its first failure; chunks are in index order
                    let per_chunk: Vec<Result<(), ItemError<E>>> =
                        out.par_chunks_mut(O * CHUNK).enumerate().map(|(c, ch)| fill(c * CHUNK, ch, &f)).collect();
                    per_chunk.into_iter().find(Result::is_err).unwrap_or(Ok(()))
                } else {
                    fill(0, out, &f)
                }
            }))
        };
        // releasing and re-taking the GIL costs more than a few items of work
        let res = if n >= DETACH_MIN { py.detach(work) } else { work() };
        match res {
            Err(_) => {
                return Err(errors::internal(format!("internal error in the kernel for `{what}` (please report)")))
            }
            Ok(Err(ItemError(i, e))) => return Err(errors::input(e.message(what, i))),
            Ok(Ok(())) => {}
        }
    }
    Ok(arr)
}

/// Batches smaller than this keep the GIL (a release/re-acquire pair costs ~0.1 µs).
const DETACH_MIN: usize = 256;

/// Items per parallel task.
const CHUNK: usize = 8192;

/// The per-item loop, inlined into each kernel so the item function inlines into it (a call per item costs
/// more than the quaternion arithmetic).
#[inline(always)]
fn fill<const O: usize, E, F>(start: usize, chunk: &mut [f64], f: &F) -> Result<(), ItemError<E>>
where
    F: Fn(usize) -> Result<[f64; O], ItemError<E>>,
{
    for (k, o) in chunk.chunks_exact_mut(O).enumerate() {
        o.copy_from_slice(&f(start + k)?);
    }
    Ok(())
}

/// Runs `f` without the GIL; a panic becomes an `InternalError` instead of crossing into Python.
fn guarded<T: Send, F: FnOnce() -> T + Send>(py: Python<'_>, what: &str, f: F) -> PyResult<T> {
    py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)))
        .map_err(|_| errors::internal(format!("internal error in the kernel for `{what}` (please report)")))
}

/// Panics inside the boundary on purpose: the test that a caught panic arrives as `quatdyn.InternalError`.
#[pyfunction]
fn _internal_panic_probe(py: Python<'_>) -> PyResult<()> {
    guarded(py, "the panic probe", || -> () { panic!("the panic probe panics by design") })
}

fn to_py<'py>(py: Python<'py>, v: Vec<f64>, shape: &[usize]) -> PyResult<Out<'py>> {
    PyArray1::from_vec(py, v).reshape(shape)
}

#[inline(always)]
fn rd<const K: usize>(s: &[f64], i: usize) -> [f64; K] {
    let mut o = [0.0; K];
    o.copy_from_slice(&s[i * K..i * K + K]);
    o
}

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

/// Index into an operand that is either one item (broadcast) or n items.
#[inline(always)]
fn bi(len: usize, i: usize) -> usize {
    if len == 1 {
        0
    } else {
        i
    }
}

/// The item count of a kernel pairing n_a with n_b items (equal counts, or one side a single item).
fn paired(na: usize, nb: usize, what_a: &str, what_b: &str) -> PyResult<usize> {
    match (na, nb) {
        _ if na == nb => Ok(na),
        (1, _) => Ok(nb),
        (_, 1) => Ok(na),
        _ => Err(errors::input(format!("Cannot broadcast {na} {what_a} to {nb} {what_b}."))),
    }
}

/// Leading shape of a kernel result pairing n_a items of shape `a` (last axis included) with n_b of `b`, where
/// one side is a single item or both have equal shapes: numpy's broadcast for those cases.
fn broadcast_lead(a: &[usize], b: &[usize], na: usize, nb: usize) -> Vec<usize> {
    let (la, lb) = (&a[..a.len() - 1], &b[..b.len() - 1]);
    if na == nb {
        if lb.len() > la.len() {
            lb.to_vec()
        } else {
            la.to_vec()
        }
    } else if na == 1 {
        lb.to_vec()
    } else {
        la.to_vec()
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

/// The shape of every single-input kernel: each item of `obj` (trailing dims `tail`, K numbers) maps to O numbers
/// with trailing dims `out_tail`; an item's error carries its index.
#[inline(always)]
fn map1<'py, const K: usize, const O: usize, F>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    name: &str,
    tail: &[usize],
    out_tail: &[usize],
    f: F,
) -> PyResult<Out<'py>>
where
    F: Fn([f64; K]) -> Result<[f64; O], RotError> + Sync + Send,
{
    map_items(py, obj, name, tail, out_tail, f)
}

/// [`map1`] for any per-item error type (the frames kernels use theirs).
#[inline(always)]
fn map_items<'py, const K: usize, const O: usize, E, F>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    name: &str,
    tail: &[usize],
    out_tail: &[usize],
    f: F,
) -> PyResult<Out<'py>>
where
    E: ItemReason,
    F: Fn([f64; K]) -> Result<[f64; O], E> + Sync + Send,
{
    let arr = ro(obj)?;
    let s = slice(&arr, name, tail)?;
    let shape = with_last(&shape_of(&arr), tail.len(), out_tail);
    run::<O, E, _>(
        py,
        &shape,
        s.len() / K,
        name,
        #[inline(always)]
        |i| f(rd::<K>(s, i)).map_err(|e| ItemError(i, e)),
    )
}

/// The shape of every paired kernel: item i of `a` (KA numbers) with item i of `b` (KB numbers), where either
/// operand may hold a single item that pairs with all; the result has numpy's broadcast leading shape.
#[inline(always)]
fn map2<'py, const KA: usize, const KB: usize, const O: usize, F>(
    py: Python<'py>,
    (a, b): (&Bound<'py, PyAny>, &Bound<'py, PyAny>),
    names: [&str; 2],
    items: [&str; 2],
    out_tail: &[usize],
    f: F,
) -> PyResult<Out<'py>>
where
    F: Fn([f64; KA], [f64; KB]) -> Result<[f64; O], RotError> + Sync + Send,
{
    let (aa, bb) = (ro(a)?, ro(b)?);
    let (sa, sb) = (slice(&aa, names[0], &[KA])?, slice(&bb, names[1], &[KB])?);
    let (na, nb) = (sa.len() / KA, sb.len() / KB);
    let n = paired(na, nb, items[0], items[1])?;
    let shape = with_last(&broadcast_lead(&shape_of(&aa), &shape_of(&bb), na, nb), 0, out_tail);
    run::<O, RotError, _>(
        py,
        &shape,
        n,
        names[1],
        #[inline(always)]
        |i| f(rd::<KA>(sa, bi(na, i)), rd::<KB>(sb, bi(nb, i))).map_err(|e| ItemError(i, e)),
    )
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
            let [r0, r1, r2] = uq4(q).to_matrix();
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
                return Ok(xyzw(UnitQuaternion::from_matrix_unchecked(&m).renormalized()));
            }
            match UnitQuaternion::from_matrix_tol(&m, 1e-12) {
                Err(RotError::NotOrthogonal) => nearest_rotation(&m),
                other => other,
            }
            .map(xyzw)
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
        "rotvec",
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
        |q| Ok(uq4(q).to_mrp()),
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
        Ok(UnitQuaternion::new_unchecked(Quaternion::new(w, s * x, s * y, s * z)).rotate_vector(v))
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
    Ok((to_py(py, xyzw(out.rotation).to_vec(), &[4])?, out.rssd))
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
        Ok(if frame { u.transform_frame(v) } else { u.rotate_vector(v) })
    })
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
    m.add_function(wrap_pyfunction!(_internal_panic_probe, m)?)?;
    dynamics::register(m)?;
    frames::register(m)?;
    tracking::register(m)?;
    reentry::register(m)?;
    montecarlo::register(m)?;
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
