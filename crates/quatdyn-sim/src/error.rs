//! Errors of the simulation crate. Scenario errors name the offending key; nothing panics on bad input.

use core::fmt;

use quatdyn_dyn::DynError;
use quatdyn_frames::error::FrameError;

/// Why a scenario, vehicle or run was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// The scenario text is not valid TOML, has a missing/unknown key, or a value with a bad unit (the message
    /// names the key and, when known, the line).
    Scenario(String),
    /// A vehicle or model parameter is out of range (the message names it).
    BadParameter(String),
    /// The atmosphere was asked for an altitude outside its range.
    Altitude(f64),
    /// From the dynamics crate (mass properties, integrator).
    Dyn(DynError),
    /// From the frames crate (geodesy, gravity).
    Frame(FrameError),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Scenario(m) => write!(f, "scenario: {m}"),
            SimError::BadParameter(m) => write!(f, "bad parameter: {m}"),
            SimError::Altitude(h) => {
                write!(f, "altitude {h:.1} m is below the atmosphere model's lower limit (-5 km)")
            }
            SimError::Dyn(e) => write!(f, "{e}"),
            SimError::Frame(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for SimError {}

impl From<DynError> for SimError {
    fn from(e: DynError) -> Self {
        SimError::Dyn(e)
    }
}

impl From<FrameError> for SimError {
    fn from(e: FrameError) -> Self {
        SimError::Frame(e)
    }
}

impl From<SimError> for DynError {
    fn from(e: SimError) -> Self {
        match e {
            SimError::Dyn(d) => d,
            other => DynError::Model(other.to_string()),
        }
    }
}

pub(crate) fn bad(msg: impl Into<String>) -> SimError {
    SimError::BadParameter(msg.into())
}
