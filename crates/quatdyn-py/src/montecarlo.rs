//! Kernels of `quatdyn.montecarlo`: a scenario's parameters by key, their setters (resolved once, at load), the
//! nominal run's impact frame and a chunk of runs with replaced values in one call without the GIL (a Dask task).
//! Only plain Python values cross: the scenario as a `ScenarioCore` (it pickles as its text and is resolved once
//! per process), setter indices, flat value lists, so every task argument pickles.

use crate::reentry::PyScenario;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use quatdyn_sim::entry::COLUMNS;
use quatdyn_sim::montecarlo::{envelope_name, figures, run_chunk, ChunkSpec, ImpactFrame, Setter, Template, FIGURES};
use quatdyn_sim::sampling::run_uniforms;
use quatdyn_sim::summary::Summary;
use quatdyn_sim::units::{dim_of_si, parse_quantity};
use quatdyn_sim::SimError;

use crate::errors;
use crate::ffi::guarded;

fn err(e: SimError) -> PyErr {
    errors::from_sim(e)
}

/// (key, SI unit or "", nominal SI value) of every number in the resolved scenario, sorted by key.
#[pyfunction]
fn montecarlo_parameters(scenario: &Bound<'_, PyScenario>) -> Vec<(String, &'static str, f64)> {
    scenario.get().template.parameters().into_iter().map(|p| (p.key, p.unit, p.value)).collect()
}

/// The setter of each key (its index among the resolved scenario's numbers); raises ScenarioError naming an
/// unknown key.
#[pyfunction]
fn montecarlo_setters(scenario: &Bound<'_, PyScenario>, keys: Vec<String>) -> PyResult<Vec<usize>> {
    let s = scenario.get().template.setters(&keys).map_err(err)?;
    Ok(s.into_iter().map(|s| s.0).collect())
}

/// Setters from indices, each checked against the scenario's count of numbers.
fn setters(t: &Template, idx: &[usize]) -> PyResult<Vec<Setter>> {
    let n = t.parameters().len();
    match idx.iter().find(|&&i| i >= n) {
        Some(i) => Err(errors::input(format!("setter {i} is beyond the scenario's {n} numbers"))),
        None => Ok(idx.iter().map(|&i| Setter(i)).collect()),
    }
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
    let resolved = guarded(py, "the scenario writer", || sc.template.resolved().write())?.map_err(err)?;
    let (f, frame, stopped, rows, summary) = guarded(py, "the nominal run", || {
        let case = sc.template.resolved().to_case(None)?;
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

/// The resolved scenario (SI, every default) with `values` at `setters`, as TOML.
#[pyfunction]
fn montecarlo_scenario(
    py: Python<'_>,
    scenario: &Bound<'_, PyScenario>,
    setters: Vec<usize>,
    values: Vec<f64>,
) -> PyResult<String> {
    if setters.len() != values.len() {
        return Err(errors::input("setters and values differ in length"));
    }
    let t = &scenario.get().template;
    let set = self::setters(t, &setters)?;
    guarded(py, "the scenario writer", || t.scenario(&set, &values).write().map_err(err))?
}

/// Runs `start … stop − 1`'s `dim` unit uniforms each, (n, dim): numpy's
/// `default_rng(SeedSequence(seed, spawn_key=(0, i))).random(dim)` bit for bit, without a generator per run.
#[pyfunction]
fn montecarlo_uniforms<'py>(
    py: Python<'py>,
    seed: u64,
    start: u64,
    stop: u64,
    dim: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = usize::try_from(stop.saturating_sub(start)).map_err(|_| errors::input("too many runs"))?;
    let flat: Vec<f64> = py.detach(|| (start..stop).flat_map(|i| run_uniforms(seed, i, dim)).collect());
    let a = Array2::from_shape_vec((n, dim), flat).map_err(|_| errors::internal("internal error: uniforms"))?;
    Ok(a.into_pyarray(py))
}

type ChunkOut<'py> = (Bound<'py, PyArray2<f64>>, Vec<(bool, String)>, Vec<Option<Bound<'py, PyArray2<f64>>>>);

/// Runs `len(keep)` runs: run i takes `values[i*k:(i+1)*k]` for the k `keys`. Returns (figures (n, m), per run
/// (ok, stop reason or error message), per run its history (rows, len(COLUMNS)) decimated to `keep[i]` seconds
/// or None). A run's failure is recorded, never raised; a bad `keys`/`values` shape raises.
#[pyfunction]
#[pyo3(signature = (scenario, setters, values, frame, alpha_altitudes, keep))]
fn montecarlo_chunk<'py>(
    py: Python<'py>,
    scenario: &Bound<'_, PyScenario>,
    setters: Vec<usize>,
    values: Vec<f64>,
    frame: Option<[f64; 9]>,
    alpha_altitudes: Vec<f64>,
    keep: Vec<Option<f64>>,
) -> PyResult<ChunkOut<'py>> {
    let n = keep.len();
    if values.len() != n * setters.len() {
        return Err(errors::input(format!(
            "values has {} numbers; {} runs of {} setters need {}",
            values.len(),
            n,
            setters.len(),
            n * setters.len()
        )));
    }
    let t = &scenario.get().template;
    let set = self::setters(t, &setters)?;
    let spec = ChunkSpec {
        setters: &set,
        frame: frame.as_ref().map(ImpactFrame::from_array),
        alpha_altitudes: &alpha_altitudes,
    };
    let outs = guarded(py, "the Monte Carlo chunk", || run_chunk(t, &spec, &values, &keep))?;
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
    m.add_function(wrap_pyfunction!(montecarlo_setters, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo_uniforms, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo_figures, m)?)?;
    m.add_function(wrap_pyfunction!(parse_quantity_si, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo_nominal, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo_scenario, m)?)?;
    Ok(())
}
