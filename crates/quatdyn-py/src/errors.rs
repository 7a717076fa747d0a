//! quatdyn's Python exceptions (python/quatdyn/errors.py) raised from the kernels: `InputError` for a bad
//! argument, `ScenarioError` for a bad scenario, `IntegrationError` for a run that could not finish,
//! `InternalError` for a caught panic. The classes are Python ones, looked up once. A scenario error arrives with
//! its key path, span, value and reason as keyword arguments; an `InputError`'s constructor finds the argument
//! name and index in the message where the kernel does not pass them.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyModule};
use quatdyn_dyn::DynError;
use quatdyn_sim::scenario::ScenarioError;
use quatdyn_sim::SimError;

static MODULE: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

fn make(class: &str, msg: String, kwargs: &[(&str, Option<f64>)]) -> PyErr {
    make_with(class, msg, |kw| {
        for (k, v) in kwargs {
            if let Some(v) = v {
                kw.set_item(k, v)?;
            }
        }
        Ok(())
    })
}

fn make_with(class: &str, msg: String, kwargs: impl FnOnce(&Bound<'_, PyDict>) -> PyResult<()>) -> PyErr {
    Python::attach(|py| {
        let built = (|| -> PyResult<PyErr> {
            let m = MODULE.get_or_try_init(py, || py.import("quatdyn.errors").map(Bound::unbind))?.bind(py);
            let kw = PyDict::new(py);
            kwargs(&kw)?;
            Ok(PyErr::from_value(m.getattr(class)?.call((msg.clone(),), Some(&kw))?))
        })();
        // the errors module ships with the extension; should it fail to import, the message still arrives
        built.unwrap_or_else(|_| PyValueError::new_err(msg))
    })
}

/// A bad argument (the message names it in backticks; an array's first bad index as "index N"/"item N").
pub fn input(msg: impl Into<String>) -> PyErr {
    make("InputError", msg.into(), &[])
}

/// A bad scenario as a whole (no key to name).
pub fn scenario(msg: impl Into<String>) -> PyErr {
    make("ScenarioError", msg.into(), &[])
}

/// A scenario error with its fields: `key` (the dotted path), `line`, `column`, `end_line`, `end_column`
/// (1-based), `value` (as written) and `reason`.
pub fn scenario_error(e: &ScenarioError) -> PyErr {
    make_with("ScenarioError", e.to_string(), |kw| {
        if !e.path.is_empty() {
            kw.set_item("key", &e.path)?;
        }
        if let Some((a, b)) = e.span {
            kw.set_item("line", a.line)?;
            kw.set_item("column", a.column)?;
            kw.set_item("end_line", b.line)?;
            kw.set_item("end_column", b.column)?;
        }
        kw.set_item("value", e.value.as_deref())?;
        kw.set_item("reason", &e.reason)
    })
}

/// A caught panic or a broken internal invariant: a bug to report.
pub fn internal(msg: impl Into<String>) -> PyErr {
    make("InternalError", msg.into(), &[])
}

/// An integration that could not finish, with the time it reached when known.
pub fn integration(msg: impl Into<String>, t: Option<f64>, step: Option<usize>) -> PyErr {
    make("IntegrationError", msg.into(), &[("t", t), ("step", step.map(|s| s as f64))])
}

/// The class a dynamics error belongs to: integrator failures are `IntegrationError`, the rest bad input.
pub fn from_dyn(e: DynError) -> PyErr {
    let msg = e.to_string();
    match e {
        DynError::StepSizeTooSmall(t) | DynError::StateNotFinite(t) => integration(msg, Some(t), None),
        DynError::TooManySteps(n) => integration(msg, None, Some(n)),
        DynError::TooMuchOutput(_) => integration(msg, None, None),
        // Ctrl-C inside a long run: Python's own exception, as if the run had been Python code
        DynError::Interrupted(_) => pyo3::exceptions::PyKeyboardInterrupt::new_err(msg),
        DynError::Model(_) => integration(msg, None, None),
        _ => input(msg),
    }
}

/// Scenario and parameter errors of the simulation are `ScenarioError` (located in `text` when given);
/// integrator failures `IntegrationError`.
pub fn from_sim_in(e: SimError, text: Option<&str>) -> PyErr {
    match e {
        SimError::Dyn(d) => from_dyn(d),
        SimError::Altitude(_) => integration(e.to_string(), None, None),
        SimError::Scenario(s) => match text {
            Some(t) => scenario_error(&s.located(t)),
            None => scenario_error(&s),
        },
        SimError::Invalid { field, reason } => {
            let s = ScenarioError::at(quatdyn_sim::scenario::keys::key_of(field), reason);
            scenario_error(&match text {
                Some(t) => s.located(t),
                None => s,
            })
        }
        other => scenario(other.to_string()),
    }
}

/// [`from_sim_in`] without a text to locate the key in.
pub fn from_sim(e: SimError) -> PyErr {
    from_sim_in(e, None)
}
