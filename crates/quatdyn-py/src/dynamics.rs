//! Kernels of `quatdyn.dynamics`: mass properties, the propagators and the torque-free closed forms.
//!
//! Quaternions are scalar-first (w, x, y, z) here, as in `quatdyn.Quaternion` and the Rust crates. A whole run is
//! one call; Python callbacks (torque, loads, events) are allowed and hold the GIL while the run lasts, otherwise
//! the GIL is released. Errors raised inside a callback are re-raised unchanged; nothing panics into Python.

use std::sync::Mutex;

use numpy::{PyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quatdyn_dyn::attitude::{
    attitude_of, initial_quaternion, AttitudeOde, DcmOde, EulerAngleOde, RigidBody, TorqueModel,
};
use quatdyn_dyn::mass::{principal_axes, MassProperties};
use quatdyn_dyn::ode::{solve, Event, Method, OdeSystem, Options, Solution};
use quatdyn_dyn::oracle::{AxisymmetricTorqueFree, JacobiTorqueFree};
use quatdyn_dyn::sixdof::{LoadModel, Loads, RigidState, SixDofOde};
use quatdyn_dyn::DynError;
use quatdyn_rot::vector::{self, Mat3, Vec3};
use quatdyn_rot::Quaternion;

use crate::errors;
use crate::ffi::{ro, slice, to_py, Out};

type Mp = (f64, [f64; 3], [[f64; 3]; 3]);

fn dyn_err(e: DynError) -> PyErr {
    errors::from_dyn(e)
}

fn need(params: &[f64], n: usize, kind: &str) -> PyResult<()> {
    if params.len() != n {
        return Err(errors::input(format!("primitive `{kind}` takes {n} parameters, got {}", params.len())));
    }
    Ok(())
}

/// Validated mass properties held in Rust (mass, CG and inertia about the CG in one body frame); the Python
/// `quatdyn.dynamics.MassProperties` wraps one. Pickles as (mass, cg_b, inertia_cg_b).
#[pyclass(name = "MassPropertiesCore", module = "quatdyn._quatdyn", frozen)]
#[derive(Clone)]
pub struct PyMass(pub MassProperties);

#[pymethods]
impl PyMass {
    #[new]
    fn py_new(mass: f64, cg_b: [f64; 3], inertia_cg_b: [[f64; 3]; 3]) -> PyResult<Self> {
        MassProperties::new(mass, cg_b, inertia_cg_b).map(PyMass).map_err(dyn_err)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Mp)> {
        let m = &slf.get().0;
        Ok((slf.get_type().into_any(), (m.mass(), *m.cg_b(), *m.inertia_cg_b())))
    }

    #[getter]
    fn mass(&self) -> f64 {
        self.0.mass()
    }

    #[getter]
    fn cg_b(&self) -> [f64; 3] {
        *self.0.cg_b()
    }

    #[getter]
    fn inertia_cg_b(&self) -> [[f64; 3]; 3] {
        *self.0.inertia_cg_b()
    }

    /// A closed-form primitive in its local frame (symmetry axis +z).
    #[staticmethod]
    fn primitive(kind: &str, params: Vec<f64>) -> PyResult<Self> {
        let p = &params;
        let r = match kind {
            "point_mass" => {
                need(p, 4, kind)?;
                MassProperties::point_mass(p[0], [p[1], p[2], p[3]])
            }
            "solid_sphere" => need(p, 2, kind).map(|_| MassProperties::solid_sphere(p[0], p[1]))?,
            "spherical_shell" => need(p, 2, kind).map(|_| MassProperties::spherical_shell(p[0], p[1]))?,
            "solid_cylinder" => need(p, 3, kind).map(|_| MassProperties::solid_cylinder(p[0], p[1], p[2]))?,
            "thin_disk" => need(p, 2, kind).map(|_| MassProperties::thin_disk(p[0], p[1]))?,
            "solid_cone" => need(p, 3, kind).map(|_| MassProperties::solid_cone(p[0], p[1], p[2]))?,
            "conical_shell" => need(p, 3, kind).map(|_| MassProperties::conical_shell(p[0], p[1], p[2]))?,
            "conical_frustum_shell" => {
                need(p, 4, kind).map(|_| MassProperties::conical_frustum_shell(p[0], p[1], p[2], p[3]))?
            }
            "conical_shell_patch" => {
                need(p, 6, kind).map(|_| MassProperties::conical_shell_patch(p[0], p[1], p[2], p[3], p[4], p[5]))?
            }
            "spherical_shell_zone" => {
                need(p, 4, kind).map(|_| MassProperties::spherical_shell_zone(p[0], p[1], p[2], p[3]))?
            }
            _ => return Err(errors::input(format!("unknown primitive `{kind}`"))),
        };
        r.map(PyMass).map_err(dyn_err)
    }

    /// Seed 001's inertia integral over mass elements (m_i, x_i).
    #[staticmethod]
    fn from_elements(masses: &Bound<'_, PyAny>, points: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (ma, pa) = (ro(masses)?, ro(points)?);
        let m = ma.as_slice().map_err(|_| errors::input("`masses` must be contiguous"))?;
        let p = slice(&pa, "points", &[3])?;
        if ma.ndim() != 1 || p.len() != 3 * m.len() {
            return Err(errors::input(format!(
                "`masses` must have shape (N,) and `points` (N, 3); got {} masses and {} points",
                m.len(),
                p.len() / 3
            )));
        }
        let el: Vec<(f64, [f64; 3])> = (0..m.len()).map(|i| (m[i], [p[3 * i], p[3 * i + 1], p[3 * i + 2]])).collect();
        MassProperties::from_mass_elements(&el).map(PyMass).map_err(dyn_err)
    }

    /// The parts combined (parallel-axis theorem).
    #[staticmethod]
    fn combine(parts: Vec<PyRef<'_, PyMass>>) -> PyResult<Self> {
        let parts: Vec<MassProperties> = parts.iter().map(|p| p.0).collect();
        MassProperties::sum(&parts).map(PyMass).map_err(dyn_err)
    }

    /// This part with `cutout` removed.
    fn subtract(&self, cutout: &PyMass) -> PyResult<Self> {
        self.0.subtract(&cutout.0).map(PyMass).map_err(dyn_err)
    }

    /// This part in frame a: `q_ab` (scalar-first) rotates its axes into a, `origin_a` is its origin in a.
    fn placed(&self, q_ab: [f64; 4], origin_a: [f64; 3]) -> PyResult<Self> {
        let q = initial_quaternion(q_ab).map_err(dyn_err)?;
        Ok(PyMass(self.0.placed(&q, origin_a)))
    }

    /// The inertia tensor about `point_b` (parallel-axis theorem).
    fn inertia_about(&self, point_b: [f64; 3]) -> [[f64; 3]; 3] {
        *self.0.inertia_about_b(&point_b)
    }
}

/// (moments ascending, q_bp scalar-first) of a symmetric tensor (validated first).
#[pyfunction]
pub fn mp_principal(inertia: [[f64; 3]; 3], rel_tol: f64) -> PyResult<([f64; 3], [f64; 4])> {
    let mp = MassProperties::new(1.0, [0.0; 3], inertia).map_err(dyn_err)?;
    let pa = principal_axes(&mp.inertia_cg_b(), rel_tol);
    Ok((pa.moments, pa.q_bp.to_array()))
}

/// A torque model chosen in Python: none, constant in body or reference axes, or a Python callable.
enum PyTorque {
    Constant { body: Vec3<f64>, reference: Vec3<f64> },
    Callable { f: Py<PyAny>, error: Option<PyErr> },
}

/// A Python return value as a 3-vector.
fn vec3_from(o: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec3<f64>> {
    let a = ro(o)?;
    let s = a.as_slice().map_err(|_| errors::input(format!("{what} must return a contiguous array")))?;
    if s.len() != 3 {
        return Err(errors::input(format!("{what} must return 3 numbers, got {}", s.len())));
    }
    Ok(quatdyn_rot::Vec3([s[0], s[1], s[2]]))
}

impl PyTorque {
    /// The exception a Python torque raised, if any (taken once).
    fn take_error(&mut self) -> Option<PyErr> {
        match self {
            PyTorque::Callable { error, .. } => error.take(),
            PyTorque::Constant { .. } => None,
        }
    }
}

impl TorqueModel for PyTorque {
    fn torque_b(&mut self, t: f64, q: &Quaternion<f64>, w: &[f64; 3]) -> Result<Vec3<f64>, DynError> {
        match self {
            PyTorque::Constant { body, reference } => {
                if reference.iter().all(|&x| x == 0.0) {
                    return Ok(*body);
                }
                Ok(*body + attitude_of(q).transform_frame(*reference))
            }
            PyTorque::Callable { f, error } => {
                let qa = [q.w, q.x, q.y, q.z];
                let r = Python::attach(|py| {
                    let out = f.bind(py).call1((t, PyArray1::from_slice(py, &qa), PyArray1::from_slice(py, w)))?;
                    vec3_from(&out, "torque(t, q, omega_b)")
                });
                r.map_err(|e| {
                    *error = Some(e);
                    DynError::Model("python torque raised".into())
                })
            }
        }
    }
}

/// Loads chosen in Python for the 6-DOF: constant terms, gravity, and an optional callable.
struct PyLoads {
    mu: Option<f64>,
    gravity_i: Vec3<f64>,
    force_b: Vec3<f64>,
    force_i: Vec3<f64>,
    torque_b: Vec3<f64>,
    callable: Option<Py<PyAny>>,
    error: Option<PyErr>,
}

impl LoadModel for PyLoads {
    fn loads(&mut self, t: f64, s: &RigidState, mass: f64) -> Result<Loads, DynError> {
        let att = s.attitude();
        let mut f = self.force_i + att.rotate_vector(self.force_b) + self.gravity_i * mass;
        if let Some(mu) = self.mu {
            let r = vector::norm(&s.r_i);
            if r == 0.0 {
                return Err(DynError::Model(format!("point-mass gravity at r = 0 (t = {t})")));
            }
            f += s.r_i * (-mu * mass / (r * r * r));
        }
        let mut tau = self.torque_b;
        if let Some(cb) = &self.callable {
            let y = s.to_array();
            let res: PyResult<(Vec3<f64>, Vec3<f64>)> = Python::attach(|py| {
                let out = cb.bind(py).call1((t, PyArray1::from_slice(py, &y)))?;
                let (fi, tb): (Bound<'_, PyAny>, Bound<'_, PyAny>) = out
                    .extract()
                    .map_err(|_| errors::input("loads(t, state) must return (force_i, torque_b), two 3-vectors"))?;
                Ok((vec3_from(&fi, "loads: force_i")?, vec3_from(&tb, "loads: torque_b")?))
            });
            match res {
                Ok((fi, tb)) => {
                    f += fi;
                    tau += tb;
                }
                Err(e) => {
                    self.error = Some(e);
                    return Err(DynError::Model("python loads raised".into()));
                }
            }
        }
        Ok(Loads { force_i: f, torque_b: tau })
    }
}

type RunOut<'py> = (Out<'py>, Out<'py>, Vec<(usize, f64, Out<'py>)>, Option<usize>, (usize, usize, usize));

/// scipy's floor for rtol (100 ε): below it the error control asks for digits f64 does not have.
const RTOL_MIN: f64 = 100.0 * f64::EPSILON;

/// Asked by the solver every few thousand steps: a pending Ctrl-C stops the run (only the main thread sees it).
fn ctrl_c_pending() -> bool {
    Python::attach(|py| py.check_signals().is_err())
}

/// Propagation options, validated once: the one place a new option is added (plus its stub). Pickles.
///
/// Examples
/// --------
/// >>> import quatdyn.dynamics as dyn
/// >>> opts = dyn.PropagationOptions(method="rk4", dt=0.01, stabilization=1.0)
/// >>> opts.method, opts.dt
/// ('rk4', 0.01)
/// >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.0, 0.0], (0.0, 1.0), options=opts)
/// >>> len(res.t)
/// 101
#[pyclass(name = "PropagationOptions", module = "quatdyn._quatdyn", frozen)]
#[derive(Clone)]
pub struct PyOptions {
    opts: Options,
    method_name: String,
    stabilization: f64,
}

#[pymethods]
impl PyOptions {
    #[new]
    #[pyo3(signature = (*, method=None, rtol=1e-9, atol=1e-12, dt=None, max_step=f64::INFINITY,
        max_steps=None, stabilization=1.0, t_eval=None, max_output=None))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        method: Option<&Bound<'_, PyAny>>,
        rtol: f64,
        atol: f64,
        dt: Option<f64>,
        max_step: f64,
        max_steps: Option<&Bound<'_, PyAny>>,
        stabilization: f64,
        t_eval: Option<&Bound<'_, PyAny>>,
        max_output: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        const NAMES: &str = "'rk4', 'rkmk4', 'rk45', 'dop853'";
        let name: String = match method {
            None => Method::DEFAULT_NAME.into(),
            Some(m) => m.extract().map_err(|_| errors::input(format!("`method` must be one of {NAMES}, got {m}")))?,
        };
        let method = Method::parse(&name)
            .ok_or_else(|| errors::input(format!("unknown method '{name}'; use one of {NAMES} (`method`)")))?;
        if !method.is_adaptive() && dt.is_none() {
            return Err(errors::input(format!("method '{name}' is fixed-step: give `dt`")));
        }
        if let Some(h) = dt {
            if !(h.is_finite() && h > 0.0) {
                return Err(errors::input(format!("`dt` = {h} must be positive and finite")));
            }
        }
        if method.is_adaptive() && !(rtol.is_finite() && rtol >= RTOL_MIN) {
            return Err(errors::input(format!(
                "`rtol` = {rtol:e} is below what f64 can deliver (at least {RTOL_MIN:.1e})"
            )));
        }
        if !(atol.is_finite() && atol >= 0.0) {
            return Err(errors::input(format!("`atol` = {atol} must be finite and >= 0")));
        }
        if max_step.is_nan() || max_step <= 0.0 {
            return Err(errors::input(format!("`max_step` = {max_step} must be positive")));
        }
        if !(stabilization.is_finite() && stabilization >= 0.0) {
            return Err(errors::input("`stabilization` must be a finite gain >= 0 (1/s)"));
        }
        let count = |o: Option<&Bound<'_, PyAny>>, name: &str, default: usize| -> PyResult<usize> {
            let Some(o) = o else { return Ok(default) };
            let n: Option<i64> = if o.is_instance_of::<pyo3::types::PyBool>() { None } else { o.extract().ok() };
            match n {
                Some(n) if n >= 1 => Ok(n as usize),
                _ => Err(errors::input(format!("`{name}` must be an integer >= 1, got {o}"))),
            }
        };
        let t_eval = match t_eval {
            None => None,
            Some(o) => {
                let a = ro(o)?;
                if a.ndim() != 1 {
                    return Err(errors::input("`t_eval` must be 1-D"));
                }
                Some(a.as_slice().map_err(|_| errors::input("`t_eval` must be 1-D"))?.to_vec())
            }
        };
        let opts = Options {
            method,
            rtol,
            atol,
            dt,
            max_step,
            max_steps: count(max_steps, "max_steps", Options::default().max_steps)?,
            t_eval,
            max_output: count(max_output, "max_output", Options::default().max_output)?,
            record_steps: false,
            interrupt: Some(ctrl_c_pending),
        };
        Ok(PyOptions { opts, method_name: name.to_ascii_lowercase(), stabilization })
    }

    fn __getnewargs_ex__<'py>(&self, py: Python<'py>) -> PyResult<((), Bound<'py, PyDict>)> {
        let o = &self.opts;
        let kw = PyDict::new(py);
        kw.set_item("method", &self.method_name)?;
        kw.set_item("rtol", o.rtol)?;
        kw.set_item("atol", o.atol)?;
        kw.set_item("dt", o.dt)?;
        kw.set_item("max_step", o.max_step)?;
        kw.set_item("max_steps", o.max_steps)?;
        kw.set_item("stabilization", self.stabilization)?;
        kw.set_item("t_eval", o.t_eval.as_ref().map(|t| PyArray1::from_slice(py, t)))?;
        kw.set_item("max_output", o.max_output)?;
        Ok(((), kw))
    }

    fn __repr__(&self) -> String {
        let o = &self.opts;
        let step = match o.dt {
            Some(dt) => format!(", dt={dt}"),
            None => String::new(),
        };
        format!(
            "PropagationOptions(method='{}', rtol={:e}, atol={:e}{step}, max_steps={}, stabilization={})",
            self.method_name, o.rtol, o.atol, o.max_steps, self.stabilization
        )
    }

    /// The integrator: "rk4", "rkmk4" (fixed step `dt`), "rk45" or "dop853" (adaptive).
    #[getter]
    fn method(&self) -> &str {
        &self.method_name
    }
    /// Relative tolerance of the adaptive integrators (at least 100 ε).
    #[getter]
    fn rtol(&self) -> f64 {
        self.opts.rtol
    }
    /// Absolute tolerance of the adaptive integrators.
    #[getter]
    fn atol(&self) -> f64 {
        self.opts.atol
    }
    /// The fixed step (s) of "rk4" and "rkmk4"; None for the adaptive ones.
    #[getter]
    fn dt(&self) -> Option<f64> {
        self.opts.dt
    }
    /// The longest step an adaptive integrator may take (s).
    #[getter]
    fn max_step(&self) -> f64 {
        self.opts.max_step
    }
    /// The most steps a run may take before it stops with an IntegrationError.
    #[getter]
    fn max_steps(&self) -> usize {
        self.opts.max_steps
    }
    /// The most samples a run may keep before it stops with an IntegrationError.
    #[getter]
    fn max_output(&self) -> usize {
        self.opts.max_output
    }
    /// The gain k (1/s) of the norm-stabilizing term in q̇ = ½ q ⊗ (½k(1 − ‖q‖²), ω_b); 0 disables it.
    #[getter]
    fn stabilization(&self) -> f64 {
        self.stabilization
    }
}

impl PyOptions {
    /// The options for one run over `t_span`: a fixed step longer than the span is one giant jump (‖q‖ = 6e17
    /// after dt = 100 over 10 s), refused.
    fn for_span(&self, (t0, t1): (f64, f64)) -> PyResult<&Options> {
        if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
            return Err(errors::input(format!("`t_span` = ({t0}, {t1}) must be finite with t_end > t_start")));
        }
        if let Some(dt) = self.opts.dt {
            if dt > t1 - t0 {
                return Err(errors::input(format!(
                    "`dt` = {dt} must be positive and no longer than the span {} s",
                    t1 - t0
                )));
            }
        }
        Ok(&self.opts)
    }
}

/// Runs the solver on system `sys`, turning Python callback errors back into the original exception.
#[allow(clippy::too_many_arguments)]
fn run<'py, const N: usize, S, G>(
    py: Python<'py>,
    mut sys: S,
    t_span: (f64, f64),
    y0: [f64; N],
    opts: &Options,
    events: Vec<(Py<PyAny>, i8, bool)>,
    callbacks: bool,
    take_error: G,
) -> PyResult<RunOut<'py>>
where
    S: OdeSystem<N> + Send,
    G: FnOnce(&mut S) -> Option<PyErr>,
{
    // the system names its quaternion slot; that quaternion must start unit
    if let Some(k) = sys.quaternion_slot() {
        unit_slot(&y0, k)?;
    }
    let ev_error: Mutex<Option<PyErr>> = Mutex::new(None);
    let guard = |sys: &mut S, evs: &mut [Event<'_, N>]| {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| solve(sys, t_span, y0, opts, evs)))
    };
    // Python callbacks keep the GIL for the whole run; without them the run releases it
    let result = if callbacks || !events.is_empty() {
        let mut evs: Vec<Event<'_, N>> = events
            .iter()
            .map(|(g, dir, term)| {
                let err = &ev_error;
                Event::new(
                    move |t, y: &[f64; N]| {
                        Python::attach(|py| -> PyResult<f64> {
                            g.bind(py).call1((t, PyArray1::from_slice(py, y)))?.extract::<f64>()
                        })
                        .map_err(|e| {
                            *err.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                            DynError::Model("python event raised".into())
                        })
                    },
                    *dir,
                    *term,
                )
            })
            .collect();
        guard(&mut sys, &mut evs)
    } else {
        py.detach(|| guard(&mut sys, &mut []))
    };
    let sol: Solution<N> = match result {
        Err(_) => return Err(errors::internal("internal error in the propagator (please report)")),
        Ok(Err(e)) => {
            if let Some(pe) = take_error(&mut sys) {
                return Err(pe);
            }
            if let Some(pe) = ev_error.lock().unwrap_or_else(|p| p.into_inner()).take() {
                return Err(pe);
            }
            return Err(dyn_err(e));
        }
        Ok(Ok(s)) => s,
    };
    let n = sol.t.len();
    let t = to_py(py, sol.t, &[n])?;
    let y = to_py(py, sol.y.into_iter().flatten().collect(), &[n, N])?;
    let mut events_out = Vec::with_capacity(sol.events.len());
    for e in sol.events {
        events_out.push((e.index, e.t, to_py(py, e.y.to_vec(), &[N])?));
    }
    Ok((t, y, events_out, sol.terminated_by, (sol.n_rhs, sol.n_steps, sol.n_rejected)))
}

fn arr<const K: usize>(o: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; K]> {
    let a = ro(o)?;
    let s = a.as_slice().map_err(|_| errors::input(format!("`{name}` must be contiguous")))?;
    if s.len() != K {
        return Err(errors::input(format!("`{name}` must have {K} elements, got shape {:?}", a.shape())));
    }
    if s.iter().any(|x| !x.is_finite()) {
        return Err(errors::input(format!("`{name}` contains NaN or infinity")));
    }
    Ok(core::array::from_fn(|i| s[i]))
}

fn mat3(o: &Bound<'_, PyAny>, name: &str) -> PyResult<Mat3<f64>> {
    let a = ro(o)?;
    if a.shape() != [3, 3] {
        return Err(errors::input(format!("`{name}` must have shape (3, 3), got {:?}", a.shape())));
    }
    let s: [f64; 9] = arr(o, name)?;
    Ok(quatdyn_rot::Mat3([[s[0], s[1], s[2]], [s[3], s[4], s[5]], [s[6], s[7], s[8]]]))
}

/// The state's quaternion slot must be unit (the Python layer normalizes it): a zero or scaled quaternion would
/// integrate a meaningless attitude without complaint.
fn unit_slot(y: &[f64], at: usize) -> PyResult<()> {
    let n = y[at..at + 4].iter().map(|x| x * x).sum::<f64>().sqrt();
    if (n - 1.0).abs() > 1e-6 {
        return Err(errors::input(format!("`y0` holds a quaternion of norm {n} at {at}..{}: it must be unit", at + 4)));
    }
    Ok(())
}

fn v3(o: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Vec3<f64>> {
    o.map(|o| arr::<3>(o, name)).transpose().map(|v| Vec3(v.unwrap_or([0.0; 3])))
}

fn torque_model(
    torque_b: Option<&Bound<'_, PyAny>>,
    torque_ref: Option<&Bound<'_, PyAny>>,
    torque_fn: Option<Py<PyAny>>,
) -> PyResult<PyTorque> {
    Ok(match torque_fn {
        Some(f) => PyTorque::Callable { f, error: None },
        None => PyTorque::Constant { body: v3(torque_b, "torque_b")?, reference: v3(torque_ref, "torque_ref")? },
    })
}

/// One kernel per attitude system, all with the same arguments: the inertia, the state, the span, the options and
/// the torque (constant in body or reference axes, or a Python callable), events. `$build(body, torque, options)`
/// makes the system; `run` checks its quaternion slot. Returns (t, y, events, terminated_by, (n_rhs, n_steps,
/// n_rejected)).
macro_rules! attitude_kernel {
    ($(#[$doc:meta])* $name:ident, $n:literal, $build:expr) => {
        $(#[$doc])*
        #[pyfunction]
        #[pyo3(signature = (inertia, y0, t_span, options, *, torque_b=None, torque_ref=None, torque_fn=None,
            events=Vec::new()))]
        #[allow(clippy::too_many_arguments)]
        pub fn $name<'py>(
            py: Python<'py>,
            inertia: &Bound<'py, PyAny>,
            y0: &Bound<'py, PyAny>,
            t_span: (f64, f64),
            options: &PyOptions,
            torque_b: Option<&Bound<'py, PyAny>>,
            torque_ref: Option<&Bound<'py, PyAny>>,
            torque_fn: Option<Py<PyAny>>,
            events: Vec<(Py<PyAny>, i8, bool)>,
        ) -> PyResult<RunOut<'py>> {
            let body = RigidBody::new(mat3(inertia, "inertia")?).map_err(dyn_err)?;
            let opts = options.for_span(t_span)?;
            let cb = torque_fn.is_some();
            let torque = torque_model(torque_b, torque_ref, torque_fn)?;
            let y: [f64; $n] = arr(y0, "y0")?;
            let build = $build;
            let sys = build(body, torque, options);
            run(py, sys, t_span, y, opts, events, cb, |s| s.torque.take_error())
        }
    };
}

attitude_kernel!(
    /// Euler's equations with q̇ = ½ q ⊗ (s, ω_b) (state [q_nb scalar-first, ω_b]), s the options' gain.
    propagate_attitude,
    7,
    |body, torque, o: &PyOptions| AttitudeOde { body, torque, stabilization: o.stabilization }
);

attitude_kernel!(
    /// Euler's equations with the direction-cosine matrix Ȧ = A·S_ω (state [A row-major (9), ω_b]).
    propagate_dcm,
    12,
    |body, torque, _: &PyOptions| DcmOde { body, torque }
);

attitude_kernel!(
    /// Euler's equations with 3-2-1 Euler-angle rates (state [yaw, pitch, roll, ω_b]).
    propagate_euler_angles,
    6,
    |body, torque, _: &PyOptions| EulerAngleOde { body, torque }
);

/// The 6-DOF of a constant-mass rigid body in an inertial frame (state [r_i, v_i, q_ib, ω_b]); loads add up.
#[pyfunction]
#[pyo3(signature = (mass, inertia, y0, t_span, options, *, mu=None, gravity_i=None, force_b=None, force_i=None,
    torque_b=None, loads_fn=None, events=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub fn propagate_sixdof<'py>(
    py: Python<'py>,
    mass: f64,
    inertia: &Bound<'py, PyAny>,
    y0: &Bound<'py, PyAny>,
    t_span: (f64, f64),
    options: &PyOptions,
    mu: Option<f64>,
    gravity_i: Option<&Bound<'py, PyAny>>,
    force_b: Option<&Bound<'py, PyAny>>,
    force_i: Option<&Bound<'py, PyAny>>,
    torque_b: Option<&Bound<'py, PyAny>>,
    loads_fn: Option<Py<PyAny>>,
    events: Vec<(Py<PyAny>, i8, bool)>,
) -> PyResult<RunOut<'py>> {
    let body = RigidBody::new(mat3(inertia, "inertia")?).map_err(dyn_err)?;
    let opts = options.for_span(t_span)?;
    let y: [f64; 13] = arr(y0, "y0")?;
    let loads = PyLoads {
        mu,
        gravity_i: v3(gravity_i, "gravity_i")?,
        force_b: v3(force_b, "force_b")?,
        force_i: v3(force_i, "force_i")?,
        torque_b: v3(torque_b, "torque_b")?,
        callable: loads_fn,
        error: None,
    };
    let cb = loads.callable.is_some();
    let sys = SixDofOde::new(mass, body, loads, options.stabilization).map_err(dyn_err)?;
    run(py, sys, t_span, y, opts, events, cb, |s| s.loads.error.take())
}

fn times(t: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let a = ro(t)?;
    let s = a.as_slice().map_err(|_| errors::input("`t` must be contiguous"))?.to_vec();
    if s.iter().any(|x| !x.is_finite()) {
        return Err(errors::input("`t` contains NaN or infinity"));
    }
    Ok(s)
}

/// Axisymmetric torque-free closed form: (q_nb (N, 4) scalar-first, ω_b (N, 3), body precession rate λ,
/// inertial precession rate, nutation angle).
#[pyfunction]
pub fn torque_free_axisymmetric<'py>(
    py: Python<'py>,
    i_t: f64,
    i_a: f64,
    omega0_b: [f64; 3],
    q0_nb: [f64; 4],
    t: &Bound<'py, PyAny>,
) -> PyResult<(Out<'py>, Out<'py>, f64, f64, f64)> {
    let q0 = initial_quaternion(q0_nb).map_err(dyn_err)?;
    let o = AxisymmetricTorqueFree::new(i_t, i_a, omega0_b, q0).map_err(dyn_err)?;
    let ts = times(t)?;
    let mut q = Vec::with_capacity(4 * ts.len());
    let mut w = Vec::with_capacity(3 * ts.len());
    for &ti in &ts {
        q.extend_from_slice(&o.q_nb(ti).to_array());
        w.extend_from_slice(&*o.omega_b(ti));
    }
    Ok((
        to_py(py, q, &[ts.len(), 4])?,
        to_py(py, w, &[ts.len(), 3])?,
        o.body_precession_rate(),
        o.inertial_precession_rate(),
        o.nutation_angle(),
    ))
}

/// Asymmetric torque-free closed form (Jacobi ω, Landau–Lifshitz attitude): (ω_b (N, 3), q_nb (N, 4)
/// scalar-first from `q0_nb`, period 4K/r, parameter m = k²).
#[pyfunction]
#[pyo3(signature = (moments, omega0_b, t, q0_nb=[1.0, 0.0, 0.0, 0.0]))]
pub fn torque_free_jacobi<'py>(
    py: Python<'py>,
    moments: [f64; 3],
    omega0_b: [f64; 3],
    t: &Bound<'py, PyAny>,
    q0_nb: [f64; 4],
) -> PyResult<(Out<'py>, Out<'py>, f64, f64)> {
    let q0 = initial_quaternion(q0_nb).map_err(dyn_err)?;
    let o = JacobiTorqueFree::new(moments, omega0_b).map_err(dyn_err)?.with_attitude(q0);
    let ts = times(t)?;
    let w: Vec<f64> = ts.iter().flat_map(|&ti| o.omega_b(ti)).collect();
    let q: Vec<f64> = ts.iter().flat_map(|&ti| o.q_nb(ti).to_array()).collect();
    Ok((to_py(py, w, &[ts.len(), 3])?, to_py(py, q, &[ts.len(), 4])?, o.period(), o.parameter()))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMass>()?;
    m.add_class::<PyOptions>()?;
    m.add_function(wrap_pyfunction!(mp_principal, m)?)?;
    m.add_function(wrap_pyfunction!(propagate_attitude, m)?)?;
    m.add_function(wrap_pyfunction!(propagate_dcm, m)?)?;
    m.add_function(wrap_pyfunction!(propagate_euler_angles, m)?)?;
    m.add_function(wrap_pyfunction!(propagate_sixdof, m)?)?;
    m.add_function(wrap_pyfunction!(torque_free_axisymmetric, m)?)?;
    m.add_function(wrap_pyfunction!(torque_free_jacobi, m)?)?;
    Ok(())
}
