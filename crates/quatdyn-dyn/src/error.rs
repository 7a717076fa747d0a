//! Errors of the dynamics crate. Every fallible function returns one; nothing panics on bad input.

use core::fmt;

/// Why a mass-property, dynamics or integration request was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum DynError {
    /// An input contained NaN or ±∞ (names the input).
    NonFinite(&'static str),
    /// A mass that must be positive is zero or negative (a cut-out larger than its parent, or a bad input).
    NonPositiveMass(f64),
    /// A length, density or other size parameter is out of its range (names it).
    BadParameter(&'static str),
    /// The inertia tensor is not symmetric: largest |J − Jᵀ| relative to the largest entry.
    NotSymmetric(f64),
    /// The inertia tensor has a negative principal moment (value given).
    NotPositiveDefinite(f64),
    /// The principal moments break the triangle inequality I_a ≤ I_b + I_c (the three moments given).
    TriangleInequality([f64; 3]),
    /// The inertia tensor is singular (a zero principal moment) where Euler's equations need its inverse.
    SingularInertia,
    /// A unit quaternion was expected; its norm differs from 1 by more than 1e-6 or is zero.
    NotUnitQuaternion(f64),
    /// Integrator options are inconsistent (explains which).
    BadOptions(&'static str),
    /// The adaptive step size fell below the floating-point resolution of t at this time.
    StepSizeTooSmall(f64),
    /// More steps than `max_steps` were needed.
    TooManySteps(usize),
    /// The run would store more than `max_output` samples.
    TooMuchOutput(usize),
    /// The caller asked the run to stop (Ctrl-C) at this time.
    Interrupted(f64),
    /// The state became NaN or infinite at this time (a model returned NaN, or the solution blew up).
    StateNotFinite(f64),
    /// A model (torque, force, event) reported an error at this time.
    Model(String),
}

impl fmt::Display for DynError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DynError::NonFinite(what) => write!(f, "{what} contains NaN or infinity"),
            DynError::NonPositiveMass(m) => write!(f, "mass must be positive, got {m}"),
            DynError::BadParameter(what) => write!(f, "bad parameter: {what}"),
            DynError::NotSymmetric(r) => write!(f, "inertia tensor is not symmetric (relative asymmetry {r:.3e})"),
            DynError::NotPositiveDefinite(l) => {
                write!(f, "inertia tensor is not positive semi-definite (principal moment {l:.6e})")
            }
            DynError::TriangleInequality(m) => write!(
                f,
                "principal moments {:.6e}, {:.6e}, {:.6e} violate the triangle inequality I_a <= I_b + I_c",
                m[0], m[1], m[2]
            ),
            DynError::SingularInertia => f.write_str("inertia tensor is singular; Euler's equations need its inverse"),
            DynError::NotUnitQuaternion(n) => write!(f, "expected a unit quaternion, its norm is {n}"),
            DynError::BadOptions(why) => write!(f, "bad integrator options: {why}"),
            DynError::StepSizeTooSmall(t) => write!(f, "step size fell below the resolution of t at t = {t}"),
            DynError::TooManySteps(n) => write!(f, "more than max_steps = {n} steps needed"),
            DynError::TooMuchOutput(n) => {
                write!(f, "more than {n} output samples; give t_eval or loosen the tolerances")
            }
            DynError::Interrupted(t) => write!(f, "interrupted at t = {t}"),
            DynError::StateNotFinite(t) => write!(f, "state became NaN or infinite at t = {t}"),
            DynError::Model(msg) => write!(f, "model error: {msg}"),
        }
    }
}

impl std::error::Error for DynError {}

pub(crate) fn check_finite(what: &'static str, v: impl AsRef<[f64]>) -> Result<(), DynError> {
    let v = v.as_ref();
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(DynError::NonFinite(what))
    }
}
