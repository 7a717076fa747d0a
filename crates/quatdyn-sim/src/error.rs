//! Errors of the simulation crate; nothing panics on bad input. The engine names what is wrong and, for a
//! value of a run's configuration, which [`Field`]; it knows no scenario keys — the scenario layer
//! (`scenario::keys`) names the key of its file that holds each field.

use core::fmt;

use quatdyn_dyn::DynError;
use quatdyn_frames::error::FrameError;

/// A 1-based line and column (in characters) of a scenario text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Position {
    pub line: usize,
    pub column: usize,
}

/// Why a scenario was refused, and where: as pydantic-core's line errors, the key path, the span in the text, the
/// value as written and the reason, each a field, so that no reader has to take a message apart
/// (`scenario::error` locates it in the text).
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    /// The dotted key path ("vehicle.mass", "aerodynamics.C_m.alpha"); empty for the file as a whole.
    pub path: String,
    /// What is wrong, without the path ("must be positive, got -1 kg").
    pub reason: String,
    /// The offending value as the file writes it, when there is one.
    pub value: Option<String>,
    /// Where the value (or, missing, the key's table) stands: start and end.
    pub span: Option<(Position, Position)>,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let at = self.span.map(|(p, _)| format!(" (line {}, column {})", p.line, p.column)).unwrap_or_default();
        if self.path.is_empty() {
            write!(f, "{}{at}", self.reason)
        } else {
            write!(f, "{}: {}{at}", self.path, self.reason)
        }
    }
}

impl std::error::Error for ScenarioError {}

/// Why a scenario, vehicle or run was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// A scenario file could not be read as one: its key path, span and offending value are fields.
    Scenario(Box<ScenarioError>),
    /// A value of a run's configuration cannot be flown.
    Invalid { field: Field, reason: String },
    /// A vehicle or model parameter is out of range (the message says which, in the model's own words).
    BadParameter(String),
    /// The atmosphere was asked for an altitude outside its range.
    Altitude(f64),
    /// From the dynamics crate (mass properties, integrator).
    Dyn(DynError),
    /// From the frames crate (geodesy, gravity).
    Frame(FrameError),
}

/// A value of a run's configuration ([`crate::entry::EntryCase`] and its parts), for errors about it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    SphereRadius,
    EntryAltitude,
    EntrySpeed,
    EntryFlightPathAngle,
    EntryHeading,
    EntryLatitude,
    EntryLongitude,
    AngleOfAttack,
    AttackPlane,
    AttitudeRoll,
    SpinRate,
    PitchRate,
    YawRate,
    AttitudeRotationError,
    InitialLatitude,
    InitialLongitude,
    InitialAltitude,
    InitialVelocity,
    InitialYaw,
    InitialPitch,
    InitialRoll,
    InitialBodyRates,
    InitialRotationError,
    StopAltitude,
    StopTime,
    StopMach,
    IntegratorMethod,
    Rtol,
    Atol,
    MaxStep,
    Step,
    OutputInterval,
    SteadyWind,
    WindProfile,
    ReferenceArea,
    ReferenceSpan,
    ReferenceChord,
    /// An aerodynamic coefficient by its name ("C_D"), and the table axis when the error is about one.
    Coefficient(&'static str, Option<&'static str>),
    Atmosphere,
}

impl Field {
    /// The field in words, for errors read without a scenario file.
    #[must_use]
    pub fn describe(self) -> String {
        let s = match self {
            Field::SphereRadius => "the sphere's radius",
            Field::EntryAltitude => "the entry altitude",
            Field::EntrySpeed => "the entry speed",
            Field::EntryFlightPathAngle => "the entry flight-path angle",
            Field::EntryHeading => "the entry heading",
            Field::EntryLatitude => "the entry latitude",
            Field::EntryLongitude => "the entry longitude",
            Field::AngleOfAttack => "the total angle of attack",
            Field::AttackPlane => "the angle-of-attack plane",
            Field::AttitudeRoll => "the roll angle",
            Field::SpinRate => "the spin rate",
            Field::PitchRate => "the pitch rate",
            Field::YawRate => "the yaw rate",
            Field::AttitudeRotationError | Field::InitialRotationError => "the attitude's rotation error",
            Field::InitialLatitude => "the initial latitude",
            Field::InitialLongitude => "the initial longitude",
            Field::InitialAltitude => "the initial altitude",
            Field::InitialVelocity => "the initial velocity",
            Field::InitialYaw => "the initial yaw",
            Field::InitialPitch => "the initial pitch",
            Field::InitialRoll => "the initial roll",
            Field::InitialBodyRates => "the initial body rates",
            Field::StopAltitude => "the stop altitude",
            Field::StopTime => "the time limit",
            Field::StopMach => "the stop Mach number",
            Field::IntegratorMethod => "the integration method",
            Field::Rtol => "the integrator's relative tolerance",
            Field::Atol => "the integrator's absolute tolerance",
            Field::MaxStep => "the largest step",
            Field::Step => "the fixed step",
            Field::OutputInterval => "the output interval",
            Field::SteadyWind => "the steady wind",
            Field::WindProfile => "the wind profile",
            Field::ReferenceArea => "the reference area",
            Field::ReferenceSpan => "the reference span",
            Field::ReferenceChord => "the reference chord",
            Field::Atmosphere => "the atmosphere's parameters",
            Field::Coefficient(name, axis) => {
                return match axis {
                    Some(a) => format!("{name} (its {a} axis)"),
                    None => name.to_string(),
                }
            }
        };
        s.to_string()
    }
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Scenario(e) => write!(f, "{e}"),
            SimError::Invalid { field, reason } => write!(f, "{}: {reason}", field.describe()),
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

impl From<ScenarioError> for SimError {
    fn from(e: ScenarioError) -> Self {
        SimError::Scenario(Box::new(e))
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

/// A value of `field` that cannot be flown, and why.
pub(crate) fn invalid(field: Field, reason: impl Into<String>) -> SimError {
    SimError::Invalid { field, reason: reason.into() }
}
