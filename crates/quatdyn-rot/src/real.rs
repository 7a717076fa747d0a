//! The scalar type: `f32` or `f64`, with math from `libm` through `num-traits` so the crate stays `no_std`.

use core::fmt::{Debug, Display};
use num_traits::{Float, FloatConst};

/// A real scalar the rotation core is generic over (`f32`, `f64`).
pub trait Real: Float + FloatConst + Debug + Display + Default + Send + Sync + 'static {
    /// Converts an `f64` literal (exact for the constants used in this crate).
    fn c(v: f64) -> Self;
    /// Widens to `f64` (for reporting and tolerance arithmetic).
    fn to_f64_lossy(self) -> f64;
    /// A tolerance for "numerically zero" in angle tests: about sqrt(ε), 1.5e-8 for f64, 3.5e-4 for f32.
    #[must_use]
    fn sqrt_eps() -> Self {
        Float::sqrt(Self::epsilon())
    }
}

impl Real for f64 {
    #[inline(always)]
    fn c(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn to_f64_lossy(self) -> f64 {
        self
    }
}

impl Real for f32 {
    #[inline(always)]
    fn c(v: f64) -> Self {
        v as f32
    }
    #[inline(always)]
    fn to_f64_lossy(self) -> f64 {
        self as f64
    }
}
