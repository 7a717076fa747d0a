//! `quatdyn._quatdyn`: the native kernels behind the Python package. The only crate that knows pyo3.
//!
//! Every kernel reads its inputs through `ro`, which passes C-contiguous, aligned float64 arrays through and has
//! numpy copy anything else (misaligned buffers from unpickling included); releases the GIL for more than a few
//! items; and maps item by item. Batches of ≥ 1e5 items are split over threads with rayon, and each item is
//! computed by the same code either way, so results do not depend on the thread count.
//! Rotation kernels use scipy's scalar-last (x, y, z, w) order; `q_*` kernels for `Quaternion` use (w, x, y, z).
//! Bad input becomes a `quatdyn.InputError` (a ValueError) naming the argument and the first offending index;
//! nothing panics across (a caught panic is a `quatdyn.InternalError`). The array machinery is in [`ffi`], the
//! kernels by domain in the other modules; stateful objects (a parsed scenario, mass properties, propagation
//! options) are `#[pyclass]` types that pickle, so they travel to Dask workers.

use pyo3::prelude::*;

mod attitude;
mod dynamics;
mod errors;
mod ffi;
mod frames;
mod montecarlo;
mod nav;
mod reentry;
mod rigid;
mod rotation;
mod simd;
mod tracking;

/// Panics inside the boundary on purpose: the test that a caught panic arrives as `quatdyn.InternalError`.
#[pyfunction]
fn _internal_panic_probe(py: Python<'_>) -> PyResult<()> {
    ffi::guarded(py, "the panic probe", || -> () { panic!("the panic probe panics by design") })
}

/// Number of worker threads rayon uses for large batches.
#[pyfunction]
fn num_threads() -> usize {
    rayon::current_num_threads()
}

/// The floor of a single call (bench/python_peers.py): one call into the extension that returns a fresh float64
/// array of shape (k,) (j = 0) or (k, j) of zeros, and does nothing else.
#[pyfunction]
fn bench_floor(py: Python<'_>, k: usize, j: usize) -> Bound<'_, numpy::PyArrayDyn<f64>> {
    let shape: &[usize] = if j == 0 { &[k] } else { &[k, j] };
    numpy::PyArrayDyn::<f64>::zeros(py, numpy::ndarray::IxDyn(shape), false)
}

#[pymodule]
fn _quatdyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("PARALLEL_MIN_ITEMS", ffi::PAR_MIN)?;
    m.add_function(wrap_pyfunction!(_internal_panic_probe, m)?)?;
    dynamics::register(m)?;
    frames::register(m)?;
    tracking::register(m)?;
    attitude::register(m)?;
    reentry::register(m)?;
    montecarlo::register(m)?;
    nav::register(m)?;
    rotation::register(m)?;
    rigid::register(m)?;
    m.add_function(wrap_pyfunction!(num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(bench_floor, m)?)?;
    Ok(())
}
