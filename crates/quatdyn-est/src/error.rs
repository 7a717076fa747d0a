//! Errors of the estimation crate; nothing panics on bad input.

use core::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum EstError {
    /// Matrix or vector dimensions do not fit together (explains which).
    Shape(String),
    /// An input's value is outside its domain (explains which: a vector that is not unit, a weight ≤ 0, an
    /// asymmetric covariance); numbers in `%g` form.
    Value(String),
    /// An input contained NaN or ±∞ (names it).
    NonFinite(&'static str),
    /// A covariance that must be positive definite is not (names it).
    NotPositiveDefinite(&'static str),
    /// A matrix that must be invertible is singular (names it).
    Singular(&'static str),
    /// The state is not defined yet: the information matrix is singular (SRIF with unknown initial components).
    Unobservable,
    /// A parameter is out of range (explains which).
    BadParameter(&'static str),
    /// The data do not determine the answer (explains why: parallel vectors, a single vector).
    Degenerate(&'static str),
    /// A step's result overflowed f64 (names the step). A filter's step that overflows leaves the filter as it
    /// was.
    Overflow(&'static str),
}

impl fmt::Display for EstError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EstError::Shape(w) => write!(f, "shape mismatch: {w}"),
            EstError::Value(w) => f.write_str(w),
            EstError::NonFinite(w) => write!(f, "{w} contains NaN or infinity"),
            EstError::NotPositiveDefinite(w) => write!(f, "{w} is not positive definite"),
            EstError::Singular(w) => write!(f, "{w} is singular"),
            EstError::Unobservable => {
                f.write_str("the information matrix is singular: some state components are not determined yet")
            }
            EstError::BadParameter(w) | EstError::Degenerate(w) => write!(f, "{w}"),
            EstError::Overflow(w) => write!(f, "{w} overflowed f64 (inputs of extreme magnitude)"),
        }
    }
}

impl std::error::Error for EstError {}
