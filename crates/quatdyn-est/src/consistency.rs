//! Filter consistency: NEES, NIS and χ² confidence bounds for Monte Carlo averages.
//!
//! For N runs of an n-dimensional quantity the averaged NEES or NIS times N is χ²(N·n) when the filter is
//! consistent (Bar-Shalom, Li & Kirubarajan 2001, §5.4.2). Quantiles by the Wilson–Hilferty cube-root
//! approximation (Wilson & Hilferty 1931; relative error < 1e-3 for 30 degrees of freedom, smaller above) with the
//! normal quantile of Acklam's rational approximation refined by one Halley step (full double precision).

use nalgebra::{DMatrix, DVector};

use crate::error::EstError;

/// eᵀ P⁻¹ e for an estimation error e with covariance P (by Cholesky).
pub fn nees(err: &DVector<f64>, p: &DMatrix<f64>) -> Result<f64, EstError> {
    let c = p.clone().cholesky().ok_or(EstError::NotPositiveDefinite("P"))?;
    Ok(err.dot(&c.solve(err)))
}

/// erfc(x) = 2·Φ(−x√2).
fn erfc(x: f64) -> f64 {
    2.0 * normal_cdf(-x * core::f64::consts::SQRT_2)
}

/// Standard normal CDF (Marsaglia 2004, J. Stat. Softw. 11(4): Taylor series of Φ, accurate to 1e-15).
#[must_use]
pub fn normal_cdf(x: f64) -> f64 {
    if x < -38.0 {
        return 0.0;
    }
    if x > 38.0 {
        return 1.0;
    }
    let (mut s, mut t, mut b) = (x, 0.0, x);
    let q = x * x;
    let mut i = 1.0;
    while s != t {
        t = s;
        i += 2.0;
        b *= q / i;
        s = t + b;
    }
    0.5 + s * (-0.5 * q - 0.918_938_533_204_672_8).exp()
}

/// Standard normal quantile (Acklam's algorithm plus a Halley refinement).
#[must_use]
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.383_577_518_672_69e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] =
        [-5.447609879822406e1, 1.615858368580409e2, -1.556989798598866e2, 6.680131188771972e1, -1.328068155288572e1];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [7.784695709041462e-3, 3.224671290700398e-1, 2.445134137142996, 3.754408661907416];
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let plow = 0.02425;
    let x = if p < plow {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - plow {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    // one Halley step on Φ(x) − p
    let e = 0.5 * erfc(-x / core::f64::consts::SQRT_2) - p;
    let u = e * (2.0 * core::f64::consts::PI).sqrt() * (x * x / 2.0).exp();
    x - u / (1.0 + x * u / 2.0)
}

/// Quantile of χ²(k) by Wilson–Hilferty: k(1 − 2/(9k) + z√(2/(9k)))³.
#[must_use]
pub fn chi2_quantile(p: f64, dof: f64) -> f64 {
    let z = normal_quantile(p);
    let c = 2.0 / (9.0 * dof);
    dof * (1.0 - c + z * c.sqrt()).powi(3).max(0.0)
}

/// Two-sided bounds for an average over `runs` of a χ²(`dim`) statistic at `confidence` (e.g. 0.95).
#[must_use]
pub fn average_bounds(dim: usize, runs: usize, confidence: f64) -> (f64, f64) {
    let k = (dim * runs) as f64;
    let a = 0.5 * (1.0 - confidence);
    (chi2_quantile(a, k) / runs as f64, chi2_quantile(1.0 - a, k) / runs as f64)
}
