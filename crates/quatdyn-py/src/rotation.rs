//! Kernels of `quatdyn.Rotation` (scipy's scalar-last (x, y, z, w) order) and `quatdyn.Quaternion` (the `q_*`
//! kernels, scalar-first (w, x, y, z)), on the shared machinery of [`crate::ffi`].

use std::sync::atomic::{AtomicUsize, Ordering};

use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use quatdyn_rot::{EulerAngles, EulerSequence, Quaternion, RotError, UnitQuaternion};
use rayon::prelude::*;

use crate::errors;
use crate::ffi::*;
use crate::simd::{self, Width};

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
    let arr = ro(quat)?;
    let s = slice(&arr, "quat", &[4])?;
    let items = s.as_chunks::<4>().0;
    run_chunks::<4, RotError, _>(py, &shape_of(&arr), items.len(), "quat", |start, chunk| {
        let out = chunk.as_chunks_mut::<4>().0;
        let q = &items[start..start + out.len()];
        if simd::normalize_chunk(q, out) {
            return Ok(());
        }
        // an item outside the fast range: the same rule for the others, `Quaternion::normalize` (which rescales
        // tiny and huge ones and names a zero or non-finite one) for it
        fill(start, chunk, &|i| match simd::normalize_item(&q[i - start]) {
            (r, true) => Ok(r),
            _ => Quaternion::from_array(q[i - start]).normalize().map(|q| q.to_array()).map_err(|e| ItemError(i, e)),
        })
    })
}

#[pyfunction]
fn as_matrix<'py>(py: Python<'py>, quat: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    let arr = ro(quat)?;
    let s = slice(&arr, "quat", &[4])?;
    let items = s.as_chunks::<4>().0;
    let shape = with_last(&shape_of(&arr), 1, &[3, 3]);
    run_chunks::<9, RotError, _>(py, &shape, items.len(), "quat", |start, chunk| {
        let out = chunk.as_chunks_mut::<9>().0;
        simd::matrix_chunk(&items[start..start + out.len()], out);
        Ok(())
    })
}

/// Matrices (..., 3, 3) → quaternions. det ≤ 0 is an error unless `assume_valid`; a matrix whose Gram matrix is
/// not the identity within 1e-12 is first replaced by its nearest rotation (the polar factor, as scipy does).
#[pyfunction]
fn from_matrix<'py>(py: Python<'py>, matrix: &Bound<'py, PyAny>, assume_valid: bool) -> PyResult<Out<'py>> {
    let scalar = |v: &[f64; 9]| {
        let m = [[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]];
        if assume_valid {
            return Ok(xyzw_markley(UnitQuaternion::from_matrix_unchecked(&m).renormalized()));
        }
        match UnitQuaternion::from_matrix_tol(&m, 1e-12) {
            Err(RotError::NotOrthogonal) => nearest_rotation(&m),
            other => other,
        }
        .map(xyzw_markley)
    };
    if assume_valid {
        return map1::<9, 4, _>(py, matrix, "matrix", &[3, 3], &[4], |v| scalar(&v));
    }
    // rotation matrices as they come (orthogonal to 1e-12, det +1) in SIMD; a chunk holding any other is
    // recomputed by the scalar path, which projects or names it
    let arr = ro(matrix)?;
    let s = slice(&arr, "matrix", &[3, 3])?;
    let items = s.as_chunks::<9>().0;
    run_chunks::<4, RotError, _>(py, &with_last(&shape_of(&arr), 2, &[4]), items.len(), "matrix", |start, chunk| {
        let out = chunk.as_chunks_mut::<4>().0;
        let m = &items[start..start + out.len()];
        if simd::from_matrix_chunk(m, out) {
            return Ok(());
        }
        fill(start, chunk, &|i| scalar(&m[i - start]).map_err(|e| ItemError(i, e)))
    })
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

/// Axes and intrinsic flag of a 3-letter sequence ("ZYX" intrinsic, "zyx" extrinsic), validated. A string is
/// passed rather than a list of axes: reading a Python str costs a fraction of reading a 3-item sequence.
fn axes_of(seq: &str) -> PyResult<([u8; 3], bool)> {
    let s = EulerSequence::parse(seq).map_err(|e| errors::input(format!("seq: {e}")))?;
    Ok((s.axes(), s.is_intrinsic()))
}

#[pyfunction]
fn from_euler<'py>(py: Python<'py>, seq: &str, angles: &Bound<'py, PyAny>, scale: f64) -> PyResult<Out<'py>> {
    let seq = EulerSequence::parse(seq).map_err(|e| errors::input(format!("seq: {e}")))?;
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

/// Returns (angles, number of rotations at gimbal lock). The 24 sequences are each compiled as constants
/// (`euler_item`), so the per-item loop has no index arithmetic and vectorizes.
#[pyfunction]
fn as_euler<'py>(py: Python<'py>, quat: &Bound<'py, PyAny>, seq: &str, scale: f64) -> PyResult<(Out<'py>, usize)> {
    let (axes, intrinsic) = axes_of(seq)?;
    macro_rules! arms {
        ($(($a:literal, $b:literal, $c:literal)),*) => {
            match (axes, intrinsic) {
                $(
                    ([$a, $b, $c], false) => euler_batch::<$a, $b, $c, false>(py, quat, scale),
                    ([$a, $b, $c], true) => euler_batch::<$a, $b, $c, true>(py, quat, scale),
                )*
                _ => Err(errors::input("seq: not an Euler sequence")),
            }
        };
    }
    arms!(
        (0, 1, 2),
        (0, 2, 1),
        (1, 0, 2),
        (1, 2, 0),
        (2, 0, 1),
        (2, 1, 0),
        (0, 1, 0),
        (0, 2, 0),
        (1, 0, 1),
        (1, 2, 1),
        (2, 0, 2),
        (2, 1, 2)
    )
}

fn euler_batch<'py, const A0: usize, const A1: usize, const A2: usize, const INTRINSIC: bool>(
    py: Python<'py>,
    quat: &Bound<'py, PyAny>,
    scale: f64,
) -> PyResult<(Out<'py>, usize)> {
    let arr = ro(quat)?;
    let s = slice(&arr, "quat", &[4])?;
    let shape = with_last(&shape_of(&arr), 1, &[3]);
    let locks = AtomicUsize::new(0);
    let out = run_chunks::<3, RotError, _>(
        py,
        &shape,
        s.len() / 4,
        "quat",
        #[inline(always)]
        |start, chunk| {
            let n = simd::count_chunk(
                Width::Avx512,
                s,
                start,
                chunk,
                #[inline(always)]
                move |q| euler_item::<A0, A1, A2, INTRINSIC>(q, scale),
            );
            locks.fetch_add(n, Ordering::Relaxed);
            Ok(())
        },
    )?;
    Ok((out, locks.into_inner()))
}

/// Euler angles of one (x, y, z, w) rotation (scaled) and whether it is at gimbal lock: quatdyn-rot's
/// `to_euler` (Bernardes & Viollet 2022, "Quaternion to Euler angles conversion: a direct, general and
/// computationally efficient method") step for step, with the sequence as constants and the branch-free atan2
/// (within 1 ulp of libm's), so results agree with the scalar path to a few ulp.
#[inline(always)]
fn euler_item<const A0: usize, const A1: usize, const A2: usize, const INTRINSIC: bool>(
    q: &[f64; 4],
    scale: f64,
) -> ([f64; 3], bool) {
    use quatdyn_rot::branchless::atan2;
    use std::f64::consts::{FRAC_PI_2, PI};
    let mut ax = [A0, A1, A2];
    if INTRINSIC {
        ax.reverse(); // intrinsic "ABC" = extrinsic "cba" with the angles reversed
    }
    let (i, j) = (ax[0], ax[1]);
    let proper = ax[0] == ax[2];
    let k = if proper { 3 - i - j } else { ax[2] };
    let sign = if (i + 1) % 3 == j { 1.0 } else { -1.0 }; // Levi-Civita sign of (i, j, k)
    let extrinsic = !INTRINSIC;
    let [x, y, z, w] = *q;
    let e = [x, y, z];
    let [a, b, c, d] = if proper {
        [w, e[i], e[j], e[k] * sign]
    } else {
        [w - e[j], e[i] + e[k] * sign, e[j] + w, e[k] * sign - e[i]]
    };
    let (first, third) = if extrinsic { (0, 2) } else { (2, 0) };
    let mut ang = [0.0; 3];
    ang[1] = 2.0 * atan2((c * c + d * d).sqrt(), (a * a + b * b).sqrt());
    let eps = 1e-7; // scipy's threshold for f64
    let zero = ang[1].abs() <= eps;
    let flat = (ang[1] - PI).abs() <= eps;
    let locked = zero | flat;
    let half_sum = atan2(b, a);
    let half_diff = atan2(d, c);
    ang[first] = half_sum - half_diff;
    ang[third] = half_sum + half_diff;
    let lock0 = if zero { 2.0 * half_sum } else { 2.0 * half_diff * if extrinsic { -1.0 } else { 1.0 } };
    ang[0] = if locked { lock0 } else { ang[0] };
    ang[2] = if locked { 0.0 } else { ang[2] };
    if !proper {
        ang[third] *= sign;
        ang[1] -= FRAC_PI_2;
    }
    for a in ang.iter_mut() {
        *a = if *a < -PI {
            *a + 2.0 * PI
        } else if *a > PI {
            *a - 2.0 * PI
        } else {
            *a
        };
    }
    (ang.map(|a| a * scale), locked)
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
    let mut axes = ro(axes)?;
    axes.hold()?; // read by every item, also with the GIL released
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
    let ops = Paired::new((p, q), ["p", "q"], ["rotations", "rotations"], [&[4], &[4]])?;
    let (sp, sq) = ops.slices()?;
    let (ip, iq) = (sp.as_chunks::<4>().0, sq.as_chunks::<4>().0);
    let shape = with_last(&ops.lead, 0, &[4]);
    run_chunks::<4, RotError, _>(py, &shape, ops.n, "q", |start, chunk| {
        let out = chunk.as_chunks_mut::<4>().0;
        let (a, b) = (items_of(ip, start, out.len()), items_of(iq, start, out.len()));
        if simd::compose_chunk(a, b, out) {
            return Ok(());
        }
        // a product outside the fast range: the same rule for the others, the rescaling norm for it
        fill(start, chunk, &|i| {
            let (p, q) = (&a[bi(a.len(), i - start)], &b[bi(b.len(), i - start)]);
            Ok(match simd::compose_item(p, q) {
                (r, true) => r,
                _ => {
                    let r = (uq4(*p) * uq4(*q)).quaternion();
                    xyzw(UnitQuaternion::new_unchecked(r / r.norm()))
                }
            })
        })
    })
}

/// The items start … start + len of an operand, or its one item (broadcast).
fn items_of<const K: usize>(s: &[[f64; K]], start: usize, len: usize) -> &[[f64; K]] {
    if s.len() == 1 {
        s
    } else {
        &s[start..start + len]
    }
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
    let rotate = move |[x, y, z, w]: [f64; 4], v: [f64; 3]| {
        *UnitQuaternion::new_unchecked(Quaternion::new(w, s * x, s * y, s * z)).rotate_vector(v)
    };
    simd::map2_vectorized::<4, 3, 3, _, _>(
        py,
        (quat, vectors),
        ["quat", "vectors"],
        ["rotations", "vectors"],
        [&[4], &[3]],
        &[3],
        Width::Avx512,
        #[inline(always)]
        move |&q, &v| (rotate(q, v), true),
        |q, v| Ok(rotate(q, v)),
    )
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
    let (mut keys, mut times, t) = (ro(keys)?, ro(times)?, ro(t)?);
    keys.hold()?; // read by every item, also with the GIL released
    times.hold()?;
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
    let m = guarded_items(py, n, "quat", || {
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
    let (mut a, mut b, mut weights) = (ro(a)?, ro(b)?, ro(weights)?);
    if a.len() / 3 >= DETACH_MIN {
        // read with the GIL released: every operand borrowed, also a small one
        a.hold()?;
        b.hold()?;
        weights.hold()?;
    }
    let (sa, sb, w) = (slice(&a, "a", &[3])?, slice(&b, "b", &[3])?, slice(&weights, "weights", &[])?);
    let (va, vb) = (sa.as_chunks::<3>().0, sb.as_chunks::<3>().0);
    let out = guarded_items(py, va.len(), "a", || UnitQuaternion::align_vectors(va, vb, Some(w)))?
        .map_err(|e| errors::input(format!("align_vectors: {e}")))?;
    // the SVD branch ends in a matrix, whose quaternion takes scipy's from_matrix sign
    let q =
        if w.iter().all(|x| x.is_finite()) && va.len() > 1 { xyzw_markley(out.rotation) } else { xyzw(out.rotation) };
    Ok((to_py(py, q.to_vec(), &[4])?, out.rssd))
}

/// Hamilton products of (w, x, y, z) quaternions, either operand may have one item.
#[pyfunction]
fn q_mul<'py>(py: Python<'py>, p: &Bound<'py, PyAny>, q: &Bound<'py, PyAny>) -> PyResult<Out<'py>> {
    map2::<4, 4, 4, RotError, _>(py, (p, q), ["p", "q"], ["quaternions", "quaternions"], &[4], |a, b| {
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
    map2::<4, 3, 3, RotError, _>(py, (q, vectors), ["q", "v"], ["quaternions", "vectors"], &[3], |a, v| {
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
