//! Errors of the frames crate; nothing panics on bad input.

use core::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum FrameError {
    /// An input contained NaN or ±∞ (names it).
    NonFinite(&'static str),
    /// A value is outside its domain (explains which).
    OutOfRange(&'static str),
    /// A calendar date that does not exist, or one before 1972 without a user-given TAI − UTC.
    BadDate(String),
    /// Orbital elements are singular here (circular or equatorial) and the quantity asked for is undefined.
    Singular(&'static str),
    /// Kepler's equation did not converge (should not happen for 0 ≤ e < 1 or e > 1).
    NoConvergence,
}

impl fmt::Display for FrameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FrameError::NonFinite(w) => write!(f, "{w} contains NaN or infinity"),
            FrameError::OutOfRange(w) => write!(f, "{w}"),
            FrameError::BadDate(w) => write!(f, "bad date: {w}"),
            FrameError::Singular(w) => write!(f, "singular orbital elements: {w}"),
            FrameError::NoConvergence => f.write_str("Kepler's equation did not converge"),
        }
    }
}

impl std::error::Error for FrameError {}

pub(crate) fn finite(what: &'static str, v: impl AsRef<[f64]>) -> Result<(), FrameError> {
    let v = v.as_ref();
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(FrameError::NonFinite(what))
    }
}
