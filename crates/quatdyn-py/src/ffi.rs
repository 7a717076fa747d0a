//! The FFI machinery every kernel shares: numpy arrays in (`ro`, `slice`) and out (`run`, `to_py`), the GIL
//! released for more than a few items, rayon above `PAR_MIN` items, per-item errors carrying their index, and
//! `catch_unwind` so that a panic arrives as `quatdyn.InternalError` instead of crossing into Python.

use numpy::ndarray::IxDyn;
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::IntoPyDict;
use quatdyn_rot::RotError;
use rayon::prelude::*;

use crate::errors;

/// Items from which a kernel splits into parallel chunks: four chunks of [`CHUNK`] for two threads. Measured
/// (bench/python_peers.py): below it waking the pool costs about what the second thread saves for the lightest
/// kernels (apply, compose); above it every kernel gains.
pub const PAR_MIN: usize = 4 * CHUNK;

/// A C-contiguous, aligned float64 input (from [`ro`]). rust-numpy's shared borrow — a registry update that
/// costs about 50 ns per array, a fifth of a single-item call — is taken only for arrays of [`DETACH_MIN`]
/// elements or more, the only ones a kernel reads with the GIL released. A smaller one is read while this
/// thread holds the GIL throughout, so no other thread can write to it meanwhile.
pub struct Arr<'py> {
    arr: Bound<'py, PyArrayDyn<f64>>,
    _borrow: Option<PyReadonlyArrayDyn<'py, f64>>,
}

impl<'py> std::ops::Deref for Arr<'py> {
    type Target = Bound<'py, PyArrayDyn<f64>>;
    fn deref(&self) -> &Self::Target {
        &self.arr
    }
}

impl Arr<'_> {
    /// Takes rust-numpy's shared borrow if not yet held, for a small array read by a kernel that releases the
    /// GIL (one paired with a large array).
    pub fn hold(&mut self) -> PyResult<()> {
        if self._borrow.is_none() {
            self._borrow =
                Some(self.arr.try_readonly().map_err(|e| errors::input(format!("array is not readable: {e}")))?);
        }
        Ok(())
    }

    /// The elements in memory order; an error for a non-contiguous array (which [`ro`] never returns).
    pub fn as_slice(&self) -> Result<&[f64], numpy::AsSliceError> {
        // SAFETY: either the shared borrow is held, or the array is small enough that no kernel releases the
        // GIL while reading it (see the type's docs); quatdyn never writes to an input
        unsafe { self.arr.as_slice() }
    }
}
pub type Out<'py> = Bound<'py, PyArrayDyn<f64>>;

/// A failed item: its index and why.
pub struct ItemError<E = RotError>(pub usize, pub E);

/// How a kernel's per-item error reads as a Python exception message.
pub trait ItemReason: Send {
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
            RotError::Overflow => {
                format!("`{what}` item {i} is finite, but its size overflows float64 (a norm beyond 1.8e308).")
            }
            other => format!("`{what}` item {i}: {other}"),
        }
    }
}

/// An item's error blamed on a named argument rather than on the kernel's default one (the dual quaternions of
/// a point transform, not the points).
pub struct Blame<E = RotError>(pub &'static str, pub E);

impl<E: ItemReason> ItemReason for Blame<E> {
    fn message(self, _: &str, i: usize) -> String {
        self.1.message(self.0, i)
    }
}

pub fn slice<'a>(a: &'a Arr<'_>, name: &str, tail: &[usize]) -> PyResult<&'a [f64]> {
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

pub fn numpy_fn<'py>(py: Python<'py>, cell: &'static PyOnceLock<Py<PyAny>>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    Ok(cell.get_or_try_init(py, || py.import("numpy")?.getattr(name).map(Bound::unbind))?.bind(py).clone())
}

/// `obj` as a C-contiguous, aligned float64 array: the object itself when it already is one (no copy), else
/// numpy's conversion — other dtypes, lists, Fortran order, strided views and misaligned buffers (arrays
/// unpickled on Dask workers, where rust-numpy's as_array would panic) are copied, so kernels read a plain
/// aligned slice.
pub fn ro<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    let py = obj.py();
    let arr: Bound<'py, PyArrayDyn<f64>> = match obj.cast::<PyArrayDyn<f64>>() {
        Ok(a) if a.is_c_contiguous() && a.is_aligned() => a.clone(),
        Ok(_) => {
            let kw = [("dtype", "float64"), ("order", "C")].into_py_dict(py)?;
            kw.set_item("copy", true)?;
            numpy_fn(py, &NP_ARRAY, "array")?.call((obj,), Some(&kw))?.cast_into()?
        }
        Err(_) => numpy_fn(py, &NP_ASCONTIGUOUS, "ascontiguousarray")?
            .call1((obj, "float64"))
            .map_err(|e| not_numbers(py, e))?
            .cast_into()?,
    };
    let borrow = if arr.len() >= DETACH_MIN {
        Some(arr.try_readonly().map_err(|e| errors::input(format!("array is not readable: {e}")))?)
    } else {
        None
    };
    Ok(Arr { arr, _borrow: borrow })
}

/// numpy's ValueError for what it cannot read as numbers (a string, a ragged list) as an `InputError` (still a
/// ValueError, as scipy's); a TypeError (None) stays one.
fn not_numbers(py: Python<'_>, e: PyErr) -> PyErr {
    if e.is_instance_of::<pyo3::exceptions::PyValueError>(py) {
        errors::input(format!("not an array of real numbers: {}", e.value(py)))
    } else {
        e
    }
}

/// Fills a new numpy array of `shape` (n·O elements) with `f(i)` for i in 0..n, without the GIL, in parallel for
/// large n. The output is numpy's allocation (with its huge-page hint), not a Rust Vec: for outputs above
/// glibc's 32 MiB mmap threshold, page faults on fresh 4 KiB pages otherwise cost more than the arithmetic.
/// A failing item is reported by the lowest index that failed, also when the batch ran in parallel.
#[inline(always)]
pub fn run<'py, const O: usize, E, F>(
    py: Python<'py>,
    shape: &[usize],
    n: usize,
    what: &str,
    f: F,
) -> PyResult<Out<'py>>
where
    E: ItemReason,
    F: Fn(usize) -> Result<[f64; O], ItemError<E>> + Sync + Send,
{
    run_chunks::<O, E, _>(
        py,
        shape,
        n,
        what,
        #[inline(always)]
        |start, chunk| fill(start, chunk, &f),
    )
}

/// [`run`] for a kernel that fills a chunk at a time: `fill_chunk(first item, its slice of the output)`.
#[inline(always)]
pub fn run_chunks<'py, const O: usize, E, F>(
    py: Python<'py>,
    shape: &[usize],
    n: usize,
    what: &str,
    fill_chunk: F,
) -> PyResult<Out<'py>>
where
    E: ItemReason,
    F: Fn(usize, &mut [f64]) -> Result<(), ItemError<E>> + Sync + Send,
{
    // SAFETY: uninitialized f64 is read by no one: `fill_chunk` writes every element before the array is
    // returned, and on an error or panic the array is dropped unseen (zeroing first cost a memset per call)
    let arr = unsafe { PyArrayDyn::<f64>::new(py, IxDyn(shape), false) };
    {
        // SAFETY: the array was just created here and is not yet visible to Python or any other thread
        let out = unsafe { arr.as_slice_mut() }.map_err(|_| errors::internal("internal: output not contiguous"))?;
        if out.len() != n * O {
            return Err(errors::internal(format!("internal: output shape {shape:?} for {n} items")));
        }
        // a bug must surface as a ValueError, not as pyo3's PanicException (a BaseException that kills Dask tasks)
        let mut work = || {
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                if n >= PAR_MIN {
                    // every chunk reports its first failure; chunks are in index order
                    let per_chunk: Vec<Result<(), ItemError<E>>> =
                        out.par_chunks_mut(O * CHUNK).enumerate().map(|(c, ch)| fill_chunk(c * CHUNK, ch)).collect();
                    per_chunk.into_iter().find(Result::is_err).unwrap_or(Ok(()))
                } else {
                    fill_chunk(0, out)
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
pub const DETACH_MIN: usize = 256;

/// Items per parallel task (a multiple of the SIMD block).
pub const CHUNK: usize = 8192;

/// The per-item loop, inlined into each kernel so the item function inlines into it (a call per item costs
/// more than the quaternion arithmetic).
#[inline(always)]
pub fn fill<const O: usize, E, F>(start: usize, chunk: &mut [f64], f: &F) -> Result<(), ItemError<E>>
where
    F: Fn(usize) -> Result<[f64; O], ItemError<E>>,
{
    for (k, o) in chunk.chunks_exact_mut(O).enumerate() {
        o.copy_from_slice(&f(start + k)?);
    }
    Ok(())
}

/// [`guarded`] for a kernel reading arrays from [`ro`]: the GIL is released only for `items` ≥ [`DETACH_MIN`]
/// (smaller inputs are not borrowed, and the release would cost more than the work).
pub fn guarded_items<T: Send, F: FnOnce() -> T + Send>(py: Python<'_>, items: usize, what: &str, f: F) -> PyResult<T> {
    if items >= DETACH_MIN {
        return guarded(py, what, f);
    }
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
        .map_err(|_| errors::internal(format!("internal error in the kernel for `{what}` (please report)")))
}

/// Runs `f` without the GIL; a panic becomes an `InternalError` instead of crossing into Python.
pub fn guarded<T: Send, F: FnOnce() -> T + Send>(py: Python<'_>, what: &str, f: F) -> PyResult<T> {
    py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)))
        .map_err(|_| errors::internal(format!("internal error in the kernel for `{what}` (please report)")))
}

pub fn to_py<'py>(py: Python<'py>, v: Vec<f64>, shape: &[usize]) -> PyResult<Out<'py>> {
    PyArray1::from_vec(py, v).reshape(shape)
}

#[inline(always)]
pub fn rd<const K: usize>(s: &[f64], i: usize) -> [f64; K] {
    let mut o = [0.0; K];
    o.copy_from_slice(&s[i * K..i * K + K]);
    o
}

/// Index into an operand that is either one item (broadcast) or n items.
#[inline(always)]
pub fn bi(len: usize, i: usize) -> usize {
    if len == 1 {
        0
    } else {
        i
    }
}

/// The item count of a kernel pairing n_a with n_b items (equal counts, or one side a single item).
pub fn paired(na: usize, nb: usize, what_a: &str, what_b: &str) -> PyResult<usize> {
    match (na, nb) {
        _ if na == nb => Ok(na),
        (1, _) => Ok(nb),
        (_, 1) => Ok(na),
        _ => Err(errors::input(format!("Cannot broadcast {na} {what_a} to {nb} {what_b}."))),
    }
}

/// Leading shape of a kernel result pairing the items of shape `a` (last axis included) with those of `b`, n pairs
/// as [`paired`] counted them: numpy's broadcast of the two leading shapes, accepted only where it has n items
/// (one to one, or one side a single item: what the kernels compute); anything else is an InputError, for the caller to broadcast itself.
pub fn broadcast_lead(a: &[usize], b: &[usize], n: usize) -> PyResult<Vec<usize>> {
    let (la, lb) = (&a[..a.len() - 1], &b[..b.len() - 1]);
    let len = la.len().max(lb.len());
    let dim = |s: &[usize], k: usize| if k + s.len() < len { 1 } else { s[k + s.len() - len] };
    let mut lead = Vec::with_capacity(len);
    for k in 0..len {
        let (x, y) = (dim(la, k), dim(lb, k));
        lead.push(match (x, y) {
            _ if x == y => x,
            (1, _) => y,
            (_, 1) => x,
            _ => return Err(errors::input(format!("Cannot broadcast shapes {la:?} and {lb:?}."))),
        });
    }
    if lead.iter().product::<usize>() != n {
        return Err(errors::input(format!("Shapes {la:?} and {lb:?} do not pair items one to one.")));
    }
    Ok(lead)
}

pub fn shape_of(a: &Arr<'_>) -> Vec<usize> {
    a.shape().to_vec()
}

pub fn with_last(shape: &[usize], drop: usize, add: &[usize]) -> Vec<usize> {
    let mut s = shape[..shape.len() - drop].to_vec();
    s.extend_from_slice(add);
    s
}

/// The shape of every single-input kernel: each item of `obj` (trailing dims `tail`, K numbers) maps to O numbers
/// with trailing dims `out_tail`; an item's error carries its index.
#[inline(always)]
pub fn map1<'py, const K: usize, const O: usize, F>(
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
pub fn map_items<'py, const K: usize, const O: usize, E, F>(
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

/// The two operands of a paired kernel, checked: item shapes `tails` (the last axes), n items on each side or one
/// on a side, both borrowed when the kernel will release the GIL (n ≥ [`DETACH_MIN`]), and the result's leading
/// shape (numpy's broadcast for those cases).
pub struct Paired<'py> {
    pub a: Arr<'py>,
    pub b: Arr<'py>,
    pub n: usize,
    pub lead: Vec<usize>,
}

impl<'py> Paired<'py> {
    pub fn new(
        (a, b): (&Bound<'py, PyAny>, &Bound<'py, PyAny>),
        names: [&str; 2],
        items: [&str; 2],
        tails: [&[usize]; 2],
    ) -> PyResult<Self> {
        let (mut a, mut b) = (ro(a)?, ro(b)?);
        let (ka, kb) = (tails[0].iter().product::<usize>(), tails[1].iter().product::<usize>());
        let (na, nb) = (slice(&a, names[0], tails[0])?.len() / ka, slice(&b, names[1], tails[1])?.len() / kb);
        let n = paired(na, nb, items[0], items[1])?;
        if n >= DETACH_MIN {
            a.hold()?;
            b.hold()?;
        }
        let lead_of = |x: &Arr<'_>, t: &[usize]| with_last(&shape_of(x), t.len(), &[1]);
        let lead = broadcast_lead(&lead_of(&a, tails[0]), &lead_of(&b, tails[1]), n)?;
        Ok(Paired { a, b, n, lead })
    }

    /// Both operands' numbers (contiguous, as [`ro`] made them).
    pub fn slices(&self) -> PyResult<(&[f64], &[f64])> {
        let err = |_| errors::internal("internal: operand not contiguous");
        Ok((self.a.as_slice().map_err(err)?, self.b.as_slice().map_err(err)?))
    }
}

/// The shape of every paired kernel: item i of `a` (KA numbers) with item i of `b` (KB numbers), where either
/// operand may hold a single item that pairs with all; the result has numpy's broadcast leading shape.
#[inline(always)]
pub fn map2<'py, const KA: usize, const KB: usize, const O: usize, E, F>(
    py: Python<'py>,
    (a, b): (&Bound<'py, PyAny>, &Bound<'py, PyAny>),
    names: [&str; 2],
    items: [&str; 2],
    out_tail: &[usize],
    f: F,
) -> PyResult<Out<'py>>
where
    E: ItemReason,
    F: Fn([f64; KA], [f64; KB]) -> Result<[f64; O], E> + Sync + Send,
{
    let p = Paired::new((a, b), names, items, [&[KA], &[KB]])?;
    let (sa, sb) = p.slices()?;
    let (na, nb, n) = (sa.len() / KA, sb.len() / KB, p.n);
    let shape = with_last(&p.lead, 0, out_tail);
    run::<O, E, _>(
        py,
        &shape,
        n,
        names[1],
        #[inline(always)]
        |i| f(rd::<KA>(sa, bi(na, i)), rd::<KB>(sb, bi(nb, i))).map_err(|e| ItemError(i, e)),
    )
}
