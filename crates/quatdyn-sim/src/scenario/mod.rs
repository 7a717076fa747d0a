//! TOML scenarios, one job per module: [`schema`] reads the file into typed sections (units into SI, every model
//! choice an enum); [`build`] checks what the types cannot say — which tables go together — while it builds the
//! engine's [`EntryCase`](crate::entry::EntryCase), whose own `validate` checks every value's range by [`Field`](crate::error::Field),
//! named back as its key by [`keys`]; [`resolve`] fills in the defaults and expands the vehicle; [`write`](mod@write) writes
//! the resolved scenario back to TOML; [`params`] lists its numbers by key and sets them (Monte Carlo).
//!
//! Every error is a [`ScenarioError`]: key path, reason, offending value and line/column span as fields.
//! Omitted sections take the defaults documented in docs/reentry.md (the study's standard entry).
//!
//! ```
//! use quatdyn_sim::scenario::Scenario;
//! use quatdyn_sim::SimError;
//! let s = Scenario::from_toml("[entry]\naltitude = \"100 km\"").unwrap();
//! assert_eq!(s.start_altitude(), 100e3);
//! let Err(SimError::Scenario(e)) = Scenario::from_toml("[entry]\nspeed = \"-1 m/s\"") else { panic!() };
//! assert_eq!((e.path.as_str(), e.reason.as_str()), ("entry.speed", "must be positive"));
//! assert_eq!((e.value.as_deref(), e.span.unwrap().0.line), (Some("\"-1 m/s\""), 2));
//! ```

pub mod build;
mod choice;
mod coefficient;
pub mod error;
pub mod keys;
pub mod params;
pub mod resolve;
pub mod schema;
pub mod write;

pub use error::{Position, ScenarioError};
pub use schema::*;

use crate::error::SimError;

impl Scenario {
    /// Parses and validates a scenario: the engine's configuration is built once, so every error surfaces here,
    /// located in `text`.
    pub fn from_toml(text: &str) -> Result<Self, SimError> {
        let s = Self::parse(text)?;
        s.to_case(None).map_err(|e| located(e, text))?;
        Ok(s)
    }

    /// Reads `text` into the schema without the checks of [`Self::to_case`] (units, types, unknown keys only).
    pub fn parse(text: &str) -> Result<Self, SimError> {
        toml::from_str(text).map_err(|e| SimError::from(parse_error(text, &e)))
    }
}

/// `e` with the span and value of its key path in `text` (a scenario error found after parsing).
#[must_use]
pub fn located(e: SimError, text: &str) -> SimError {
    match e {
        SimError::Scenario(b) => SimError::Scenario(Box::new(b.located(text))),
        other => other,
    }
}

/// The TOML reader's error as a [`ScenarioError`]: the reader's span, the key path holding it, and for a missing
/// key the key itself.
fn parse_error(text: &str, e: &toml::de::Error) -> ScenarioError {
    let reason = e.message().trim_end().to_string();
    let Some(span) = e.span() else { return ScenarioError::at("", reason) };
    let mut path = error::path_at(text, span.start);
    // serde names a missing key in its message; the span is its table's
    if let Some(k) = reason.strip_prefix("missing field `").and_then(|r| r.split('`').next()) {
        path = if path.is_empty() { k.to_string() } else { format!("{path}.{k}") };
    }
    let value = text
        .get(span.clone())
        .map(str::trim)
        .filter(|v| !v.is_empty() && !v.contains('\n') && !reason.starts_with("missing field"))
        .map(str::to_string);
    let span = Some((error::position(text, span.start), error::position(text, span.end)));
    ScenarioError { path, reason, value, span }
}
