//! A whole track in one call, and the Rauch–Tung–Striebel smoother.
//!
//! Each step predicts with (Φ, Q) and then updates with zₖ (a row of NaNs skips the update: a missed detection),
//! as FilterPy's `batch_filter` does. RTS (Rauch, Tung & Striebel 1965; Bar-Shalom et al. 2001 §8.6):
//! Cₖ = Pₖ⁺Φᵀ(Pₖ₊₁⁻)⁻¹, x̂ₖˢ = xₖ⁺ + Cₖ(x̂ₖ₊₁ˢ − xₖ₊₁⁻), Pₖˢ = Pₖ⁺ + Cₖ(Pₖ₊₁ˢ − Pₖ₊₁⁻)Cₖᵀ.

use nalgebra::{DMatrix, DVector};

use crate::error::EstError;
use crate::filter::KalmanFilter;

/// Per-step output of [`run`].
#[derive(Clone, Debug, Default)]
pub struct Track {
    pub x: Vec<DVector<f64>>,
    pub p: Vec<DMatrix<f64>>,
    pub x_prior: Vec<DVector<f64>>,
    pub p_prior: Vec<DMatrix<f64>>,
    pub innovation: Vec<DVector<f64>>,
    pub nis: Vec<f64>,
}

/// Runs predict/update over the rows of `zs` with constant (Φ, Q, H, R).
pub fn run(
    kf: &mut KalmanFilter,
    zs: &[DVector<f64>],
    phi: &DMatrix<f64>,
    q: &DMatrix<f64>,
    h: &DMatrix<f64>,
    r: &DMatrix<f64>,
    keep_priors: bool,
) -> Result<Track, EstError> {
    let mut t = Track::default();
    let m = h.nrows();
    let n = kf.dim();
    // the constant matrices are checked once; the loop then skips the checks
    crate::filter::check_transition(n, phi, q)?;
    crate::filter::check_measurement(n, h, r)?;
    for z in zs {
        kf.predict_unchecked(phi, q)?;
        if keep_priors {
            t.x_prior.push(kf.x()?);
            t.p_prior.push(kf.p()?);
        }
        if z.len() != m {
            return Err(EstError::Shape(format!("each measurement must have {m} elements")));
        }
        if z.iter().all(|v| v.is_nan()) {
            t.innovation.push(DVector::from_element(m, f64::NAN));
            t.nis.push(f64::NAN);
        } else {
            if z.iter().any(|v| !v.is_finite()) {
                return Err(EstError::NonFinite("z (a partly-NaN measurement row)"));
            }
            let info = kf.update_unchecked(z, h, r)?;
            t.innovation.push(info.innovation.clone());
            t.nis.push(info.nis);
        }
        t.x.push(kf.x()?);
        t.p.push(kf.p()?);
    }
    Ok(t)
}

/// Smoothed states and covariances.
pub type Smoothed = (Vec<DVector<f64>>, Vec<DMatrix<f64>>);

/// RTS smoothing of a track made with `keep_priors`, same constant Φ.
pub fn rts(track: &Track, phi: &DMatrix<f64>) -> Result<Smoothed, EstError> {
    let n = track.x.len();
    if track.x_prior.len() != n {
        return Err(EstError::BadParameter("RTS needs the priors: run with keep_priors"));
    }
    let mut xs = track.x.clone();
    let mut ps = track.p.clone();
    for k in (0..n.saturating_sub(1)).rev() {
        let pp = &track.p_prior[k + 1];
        let chol = pp.clone().cholesky().ok_or(EstError::NotPositiveDefinite("predicted covariance"))?;
        // C = P⁺Φᵀ(P⁻)⁻¹ = (P⁻⁻¹ Φ P⁺)ᵀ
        let c = chol.solve(&(phi * &track.p[k])).transpose();
        xs[k] = &track.x[k] + &c * (&xs[k + 1] - &track.x_prior[k + 1]);
        let pk = &track.p[k] + &c * (&ps[k + 1] - pp) * c.transpose();
        ps[k] = 0.5 * (&pk + pk.transpose());
    }
    Ok((xs, ps))
}
