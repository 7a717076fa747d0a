//! Kernels of `quatdyn.montecarlo`: a scenario's parameters by key, the nominal run's impact frame and a chunk of
//! runs with replaced values in one call without the GIL (a Dask task). Only plain Python values cross: the
//! scenario as a `ScenarioCore` (it pickles as its text), keys, flat value lists, so every task argument pickles.

use crate::reentry::PyScenario;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use quatdyn_sim::entry::COLUMNS;
use quatdyn_sim::montecarlo::{envelope_name, figures, run_chunk, ChunkSpec, ImpactFrame, Template, FIGURES};
use quatdyn_sim::units::{dim_of_si, parse_quantity};
use quatdyn_sim::summary::Summary;
use quatdyn_sim::SimError;

use crate::errors;
use crate::ffi::guarded;

fn err(e: SimError) -> PyErr {
    errors::from_sim(e)
}

fn template(scenario: &PyScenario) -> Result<Template, SimError> {
    Template::new(&scenario.inner)
}

/// (key, SI unit or "", nominal SI value) of every number in the resolved scenario.
#[pyfunction]
fn montecarlo_parameters(
    py: Python<'_>,
    scenario: &Bound<'_, PyScenario>,
) -> PyResult<Vec<(String, &'static str, f64)>> {
    let sc = scenario.get();
    let t = guarded(py, "the scenario parameters", || template(sc))?.map_err(err)?;
    Ok(t.parameters().into_iter().map(|p| (p.key, p.unit, p.value)).collect())
}

/// (name, unit, description) of the figures of merit, the α_t envelopes at `alpha_altitudes` (m) last.
#[pyfunction]
fn montecarlo_figures(alpha_altitudes: Vec<f64>) -> Vec<(String, &'static str, String)> {
    let mut v: Vec<(String, &'static str, String)> =
        FIGURES.iter().map(|(n, u, d)| (n.to_string(), *u, d.to_string())).collect();
    for h in alpha_altitudes {
        v.push((envelope_name(h), "deg", format!("largest total angle of attack within 1 km of {} km", h / 1e3)));
    }
    v
}

/// "<number> <unit>" in SI for the dimension whose SI unit is `si_unit`; raises ValueError saying why not.
#[pyfunction]
fn parse_quantity_si(text: &str, si_unit: &str) -> PyResult<f64> {
    let dim = dim_of_si(si_unit).ok_or_else(|| errors::input(format!("no dimension has SI unit {si_unit:?}")))?;
    parse_quantity(text, dim).map_err(errors::input)
}

/// The nominal run, flown once for both its uses: (its figures with downrange/crossrange zero, its impact frame
/// (9 floats), stop reason) and, as `ScenarioCore.run` gives them, its time history (rows × COLUMNS), summary
/// items and resolved scenario (what `nominal.parquet` holds).
#[pyfunction]
fn montecarlo_nominal<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyScenario>,
    alpha_altitudes: Vec<f64>,
) -> PyResult<NominalOut<'py>> {
    let sc = scenario.get();
    let resolved = guarded(py, "the scenario writer", || sc.inner.to_toml(None))?.map_err(err)?;
    let (f, frame, stopped, rows, summary) = guarded(py, "the nominal run", || {
        let case = sc.inner.to_case(None)?;
        let traj = case.run()?;
        let steps = case.step_table(&traj)?;
        let frame = ImpactFrame::at_end(&case, &steps)?;
        let f = figures(&case, &traj, &steps, Some(&frame), &alpha_altitudes);
        let rows = case.table(&traj)?;
        let summary = Summary::new(&case, &traj, &steps);
        Ok::<_, SimError>((f, frame.to_array(), traj.stopped_by.as_str(), rows, summary))
    })?
    .map_err(err)?;
    let n = rows.len();
    let flat: Vec<f64> = rows.iter().flat_map(|r| r.to_array()).collect();
    let arr = Array2::from_shape_vec((n, COLUMNS.len()), flat).map_err(|_| errors::internal("the nominal table"))?;
    Ok((f, frame, stopped, arr.into_pyarray(py), summary.items(), resolved))
}

type NominalOut<'py> =
    (Vec<f64>, [f64; 9], &'static str, Bound<'py, PyArray2<f64>>, Vec<(String, f64, &'static str)>, String);

/// The resolved scenario (SI, every default) with `values` replacing the values of `keys`.
#[pyfunction]
fn montecarlo_scenario(
    py: Python<'_>,
    scenario: &Bound<'_, PyScenario>,
    keys: Vec<String>,
    values: Vec<f64>,
) -> PyResult<String> {
    if keys.len() != values.len() {
        return Err(errors::input("keys and values differ in length"));
    }
    let sc = scenario.get();
    guarded(py, "the scenario writer", || {
        let t = template(sc).map_err(err)?;
        let kv: Vec<(String, f64)> = keys.into_iter().zip(values).collect();
        t.with_values(&kv).and_then(|s| s.to_toml(None)).map_err(err)
    })?
}

type ChunkOut<'py> = (Bound<'py, PyArray2<f64>>, Vec<(bool, String)>, Vec<Option<Bound<'py, PyArray2<f64>>>>);

/// Runs `len(keep)` runs: run i takes `values[i*k:(i+1)*k]` for the k `keys`. Returns (figures (n, m), per run
/// (ok, stop reason or error message), per run its history (rows, len(COLUMNS)) decimated to `keep[i]` seconds
/// or None). A run's failure is recorded, never raised; a bad `keys`/`values` shape raises.
#[pyfunction]
#[pyo3(signature = (scenario, keys, values, frame, alpha_altitudes, keep))]
fn montecarlo_chunk<'py>(
    py: Python<'py>,
    scenario: &Bound<'_, PyScenario>,
    keys: Vec<String>,
    values: Vec<f64>,
    frame: Option<[f64; 9]>,
    alpha_altitudes: Vec<f64>,
    keep: Vec<Option<f64>>,
) -> PyResult<ChunkOut<'py>> {
    let n = keep.len();
    if values.len() != n * keys.len() {
        return Err(errors::input(format!(
            "values has {} numbers; {} runs of {} keys need {}",
            values.len(),
            n,
            keys.len(),
            n * keys.len()
        )));
    }
    let t = template(scenario.get()).map_err(err)?;
    let spec = ChunkSpec {
        keys: &keys,
        frame: frame.as_ref().map(ImpactFrame::from_array),
        alpha_altitudes: &alpha_altitudes,
    };
    let outs = guarded(py, "the Monte Carlo chunk", || run_chunk(&t, &spec, &values, &keep))?;
    let m = FIGURES.len() + alpha_altitudes.len();
    let flat: Vec<f64> = outs.iter().flat_map(|o| o.figures.iter().copied()).collect();
    let fig = Array2::from_shape_vec((n, m), flat).map_err(|_| errors::internal("internal error: figure table"))?;
    let mut status = Vec::with_capacity(n);
    let mut hist = Vec::with_capacity(n);
    for o in outs {
        status.push(match o.result {
            Ok(stop) => (true, stop.to_string()),
            Err(msg) => (false, msg),
        });
        hist.push(match o.history {
            Some(rows) => {
                let k = rows.len();
                let a = Array2::from_shape_vec((k, COLUMNS.len()), rows.iter().flat_map(|r| r.to_array()).collect())
                    .map_err(|_| errors::internal("internal error: history table"))?;
                Some(a.into_pyarray(py))
            }
            None => None,
        });
    }
    Ok((fig.into_pyarray(py), status, hist))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(montecarlo_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo_figures, m)?)?;
    m.add_function(wrap_pyfunction!(parse_quantity_si, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo_nominal, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo_scenario, m)?)?;
    Ok(())
}
