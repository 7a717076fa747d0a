//! Kernels of `quatdyn.reentry`: a scenario parsed once (`ScenarioCore`), the run's table, summary and resolved
//! scenario out. Runs release the GIL; a progress callback re-takes it briefly (and lets Ctrl-C through). Errors
//! are `ScenarioError`s naming the scenario key; a caught panic is an `InternalError`.

use std::sync::Mutex;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};
use quatdyn_sim::aero::{CpMax, NewtonianAero, PitchDamping, SphereCone};
use quatdyn_sim::atmosphere::Atmosphere;
use quatdyn_sim::entry::COLUMNS;
use quatdyn_sim::montecarlo::Template;
use quatdyn_sim::scenario::error::position;
use quatdyn_sim::scenario::Scenario;
use quatdyn_sim::summary::{derivatives, Summary};
use quatdyn_sim::vehicle::{principal_axis_tilt, PRESETS};
use quatdyn_sim::SimError;

use crate::errors;
use crate::ffi::{guarded, map_items, ItemReason, Out};

impl ItemReason for SimError {
    fn message(self, what: &str, i: usize) -> String {
        format!("`{what}` item {i}: {self}")
    }
}

fn err(e: SimError) -> PyErr {
    errors::from_sim(e)
}

/// A panic as an `InternalError`, an error as the Python exception its kind maps to, located in `text`.
fn caught_in<T>(what: &str, text: &str, f: impl FnOnce() -> Result<T, SimError>) -> PyResult<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r.map_err(|e| errors::from_sim_in(e, Some(text))),
        Err(_) => Err(internal(what)),
    }
}

fn internal(what: &str) -> PyErr {
    errors::internal(format!("internal error in {what} (please report)"))
}

/// A TOML value as the Python value `tomllib` gives (datetimes as their text).
fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => x.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(toml_to_py(py, x)?)?;
            }
            l.into_any()
        }
        toml::Value::Table(t) => table_to_py(py, t)?.into_any(),
    })
}

fn table_to_py<'py>(py: Python<'py>, t: &toml::Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in t {
        d.set_item(k, toml_to_py(py, v)?)?;
    }
    Ok(d)
}

#[pyfunction]
fn reentry_presets() -> Vec<&'static str> {
    PRESETS.to_vec()
}

/// (name, unit, description) of the run table's columns.
#[pyfunction]
fn reentry_columns() -> Vec<(&'static str, &'static str, &'static str)> {
    COLUMNS.to_vec()
}

type RunOut<'py> = (Bound<'py, PyArray2<f64>>, Vec<(String, f64, &'static str)>, String, &'static str);

/// A scenario parsed and validated once, held in Rust; the Python `quatdyn.reentry.Scenario` wraps it. It
/// pickles as its TOML text (parsed again on unpickling), so it travels to Dask workers.
#[pyclass(name = "ScenarioCore", module = "quatdyn._quatdyn", frozen)]
pub struct PyScenario {
    text: String,
    pub inner: Scenario,
    /// Resolved once: what a Monte Carlo study lists, disperses and runs.
    pub template: Template,
}

#[pymethods]
impl PyScenario {
    /// Parses and validates `text`; raises `ScenarioError` naming the key.
    #[new]
    fn py_new(text: &str) -> PyResult<Self> {
        let (inner, template) = caught_in("the scenario parser", text, || {
            let s = Scenario::from_toml(text)?;
            let t = Template::new(&s)?;
            Ok((s, t))
        })?;
        Ok(PyScenario { text: text.to_owned(), inner, template })
    }

    /// The `[montecarlo]` and `[dispersion]` tables as dicts (empty when absent), read with the scenario.
    fn study_tables<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        let empty = toml::Table::new();
        Ok((
            table_to_py(py, self.inner.montecarlo.as_ref().unwrap_or(&empty))?,
            table_to_py(py, self.inner.dispersion.as_ref().unwrap_or(&empty))?,
        ))
    }

    /// (line, column, end line, end column), 1-based, of the value at dotted `path` in the text (the innermost
    /// key of it there), or None.
    fn locate(&self, path: &str) -> Option<(usize, usize, usize, usize)> {
        let r = quatdyn_sim::scenario::error::span_of_path(&self.text, path)?;
        let (a, b) = (position(&self.text, r.start), position(&self.text, r.end));
        Some((a.line, a.column, b.line, b.column))
    }

    /// The TOML text it was parsed from.
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        Ok((slf.get_type().into_any(), (slf.get().text.clone(),)))
    }

    /// The scenario with every default written out and the vehicle (or preset `case`) expanded, in SI.
    #[pyo3(signature = (case=None))]
    fn resolved(&self, case: Option<&str>) -> PyResult<String> {
        caught_in("the scenario writer", &self.text, || self.inner.to_toml(case))
    }

    /// Facts of a scenario the front end needs: vehicle name, entry and stop altitudes (m), output formats.
    #[pyo3(signature = (case=None))]
    fn info<'py>(&self, py: Python<'py>, case: Option<&str>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.inner;
        let name = caught_in("the scenario", &self.text, || s.vehicle_name(case))?;
        let d = PyDict::new(py);
        d.set_item("name", name)?;
        d.set_item("entry_altitude", s.start_altitude())?;
        d.set_item("stop_time", s.stop.time.0)?;
        d.set_item("title", s.title.clone())?;
        d.set_item("rigid", case.is_none() && s.is_rigid())?;
        d.set_item("stop_altitude", s.stop.altitude.0)?;
        d.set_item("formats", s.output.formats.iter().map(|f| f.as_str()).collect::<Vec<_>>())?;
        Ok(d)
    }

    /// Mass properties, geometry and hypersonic derivatives of the scenario's vehicle (or of preset `case`).
    #[pyo3(signature = (case=None, mach=20.0))]
    fn vehicle<'py>(&self, py: Python<'py>, case: Option<&str>, mach: f64) -> PyResult<Bound<'py, PyDict>> {
        let c = caught_in("the vehicle builder", &self.text, || self.inner.to_case(case))?;
        let v = &c.vehicle;
        let m = &v.mass;
        let pa = m.principal_axes();
        let d = PyDict::new(py);
        d.set_item("name", &v.name)?;
        d.set_item("mass", m.mass())?;
        d.set_item("cg_b", m.cg_b().to_vec())?;
        d.set_item("inertia_cg_b", m.inertia_cg_b().iter().map(|r| r.to_vec()).collect::<Vec<_>>())?;
        d.set_item("principal_moments", pa.moments.to_vec())?;
        d.set_item("q_bp", pa.q_bp.to_array().to_vec())?;
        d.set_item("principal_axis_tilt", principal_axis_tilt(m))?;
        // a rigid vehicle has no geometry: NaN, as the Python dataclass documents
        let g = v.geometry();
        let geo = |f: fn(&quatdyn_sim::aero::SphereCone) -> f64| g.map_or(f64::NAN, f);
        d.set_item("half_angle", geo(|g| g.half_angle))?;
        d.set_item("base_radius", geo(|g| g.base_radius))?;
        d.set_item("nose_radius", geo(|g| g.nose_radius))?;
        d.set_item("length", geo(|g| g.length()))?;
        let (s_ref, l_ref) = c.reference();
        d.set_item("reference_area", s_ref)?;
        d.set_item("reference_length", l_ref)?;
        let parts = PyList::empty(py);
        for (name, p) in &v.parts {
            parts.append((name, p.mass(), p.cg_b().to_vec()))?;
        }
        d.set_item("parts", parts)?;
        if !(mach.is_finite() && mach > 0.0) {
            return Err(errors::input("mach must be positive"));
        }
        if let quatdyn_sim::aero::Aerodynamics::Newtonian(n) = &c.aero {
            let dv = derivatives(n, &m.cg_b(), m.mass(), mach);
            let dd = PyDict::new(py);
            dd.set_item("mach", dv.mach)?;
            dd.set_item("c_a0", dv.c_a0)?;
            dd.set_item("c_n_alpha", dv.c_n_alpha)?;
            dd.set_item("c_m_alpha", dv.c_m_alpha)?;
            dd.set_item("c_mq", dv.c_mq)?;
            dd.set_item("static_margin", dv.static_margin)?;
            dd.set_item("ballistic_coefficient", dv.ballistic_coefficient)?;
            dd.set_item("trim_angle", dv.trim_angle)?;
            d.set_item("derivatives", dd)?;
        }
        Ok(d)
    }

    /// Runs one entry: (table (n, len(columns)), summary rows (key, value, unit), resolved scenario, stop reason).
    /// `progress(t, altitude)` is called about every 0.5 % of the descent; returning False cancels the run.
    #[pyo3(signature = (case=None, progress=None))]
    fn run<'py>(&self, py: Python<'py>, case: Option<&str>, progress: Option<Py<PyAny>>) -> PyResult<RunOut<'py>> {
        let s = &self.inner;
        let c = caught_in("the scenario", &self.text, || s.to_case(case))?;
        let resolved = caught_in("the scenario writer", &self.text, || s.to_toml(case))?;
        let py_error: Mutex<Option<PyErr>> = Mutex::new(None);
        let result = guarded(py, "the re-entry run", || {
            let mut report = |t: f64, h: f64| -> bool {
                Python::attach(|py| {
                    let r = py.check_signals().and_then(|_| match &progress {
                        // None or any non-bool continues; an explicit False cancels
                        Some(f) => {
                            f.bind(py).call1((t, h)).map(|v| v.cast::<PyBool>().map(|b| b.is_true()).unwrap_or(true))
                        }
                        None => Ok(true),
                    });
                    match r {
                        Ok(go) => go,
                        Err(e) => {
                            *py_error.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                            false
                        }
                    }
                })
            };
            let traj = c.run_with_progress(&mut report)?;
            let rows = c.table(&traj)?;
            let summary = Summary::new(&c, &traj, &c.step_table(&traj)?);
            Ok::<_, SimError>((rows, summary, traj.stopped_by.as_str()))
        });
        // an exception raised by the progress callback is the real cause of a cancelled run
        if let Some(e) = py_error.lock().unwrap_or_else(|p| p.into_inner()).take() {
            return Err(e);
        }
        let (rows, summary, stopped) = result?.map_err(err)?;
        let n = rows.len();
        let flat: Vec<f64> = rows.iter().flat_map(|r| r.to_array()).collect();
        let arr = Array2::from_shape_vec((n, COLUMNS.len()), flat).map_err(|_| internal("the run table"))?;
        Ok((arr.into_pyarray(py), summary.items(), resolved, stopped))
    }
}

/// USSA76 at geometric altitudes (m), scaled: (..., 4) = [density, pressure, temperature, speed of sound].
#[pyfunction]
#[pyo3(signature = (altitude, density_scale=1.0))]
fn ussa76_state<'py>(py: Python<'py>, altitude: &Bound<'py, PyAny>, density_scale: f64) -> PyResult<Out<'py>> {
    let atm = Atmosphere::Ussa76 { density_scale };
    atm.validate().map_err(err)?;
    map_items(py, altitude, "altitude", &[], &[4], move |[h]: [f64; 1]| {
        let s = atm.at(h)?;
        Ok::<_, SimError>([s.density, s.pressure, s.temperature, s.speed_of_sound])
    })
}

/// Newtonian static coefficients (..., 3) = [C_A, C_N, C_m about `cg`] of a sphere-cone at total angles of
/// attack (rad); `cp_max` None = the stagnation value at `mach`.
#[pyfunction]
#[pyo3(signature = (half_angle, base_radius, nose_radius, alpha, cg, mach=20.0, cp_max=None))]
#[allow(clippy::too_many_arguments)]
fn newtonian_static<'py>(
    py: Python<'py>,
    half_angle: f64,
    base_radius: f64,
    nose_radius: f64,
    alpha: &Bound<'py, PyAny>,
    cg: [f64; 3],
    mach: f64,
    cp_max: Option<f64>,
) -> PyResult<Out<'py>> {
    let g = SphereCone::new(half_angle, base_radius, nose_radius).map_err(err)?;
    let cp = match cp_max {
        Some(c) => CpMax::Fixed(c),
        None => CpMax::Stagnation,
    };
    let aero = NewtonianAero::new(g, cp, PitchDamping::Newtonian, 0.0).map_err(err)?;
    if cg.iter().any(|x| !x.is_finite()) || !(mach.is_finite() && mach > 0.0) {
        return Err(errors::input("cg must be finite and mach positive"));
    }
    map_items(py, alpha, "alpha", &[], &[3], move |[a]: [f64; 1]| {
        if !a.is_finite() {
            return Err(SimError::BadParameter("angle of attack is NaN or infinite".into()));
        }
        let s = aero.static_coefficients(a, &cg, mach);
        Ok([s.c_a, s.c_n, s.c_m])
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(reentry_presets, m)?)?;
    m.add_function(wrap_pyfunction!(reentry_columns, m)?)?;
    m.add_class::<PyScenario>()?;
    m.add_function(wrap_pyfunction!(ussa76_state, m)?)?;
    m.add_function(wrap_pyfunction!(newtonian_static, m)?)?;
    Ok(())
}
