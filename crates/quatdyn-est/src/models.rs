//! Motion models with exact discretization, per axis and stacked for d axes.
//!
//! Continuous model ẋ = A x + G w with white noise of spectral density Q_c. Van Loan (1978, IEEE TAC 23, 395):
//! exp([[−A, G Q_c Gᵀ], [0, Aᵀ]]·T) = [[·, M₁₂], [0, M₂₂]] gives Φ = M₂₂ᵀ and Q = Φ·M₁₂.
//! Closed forms (Bar-Shalom, Li & Kirubarajan 2001, *Estimation with Applications to Tracking and Navigation*,
//! §6.2.2 and §6.2.3): constant velocity Q = q[[T³/3, T²/2], [T²/2, T]]; constant acceleration
//! Q = q[[T⁵/20, T⁴/8, T³/6], [T⁴/8, T³/3, T²/2], [T³/6, T²/2, T]]. Singer (1970, IEEE TAES 6, 473): acceleration
//! a Gauss–Markov process ȧ = −αa + w, Q by Van Loan (its closed form cancels catastrophically for small αT).

use nalgebra::DMatrix;

use crate::error::EstError;

/// (Φ, Q) by Van Loan's method.
pub fn van_loan(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    qc: &DMatrix<f64>,
    dt: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>), EstError> {
    let n = a.nrows();
    if a.ncols() != n || g.nrows() != n || qc.nrows() != g.ncols() || qc.ncols() != g.ncols() {
        return Err(EstError::Shape("A must be n×n, G n×p and Q_c p×p".into()));
    }
    if !dt.is_finite() || dt <= 0.0 {
        return Err(EstError::BadParameter("dt must be positive"));
    }
    let mut m = DMatrix::<f64>::zeros(2 * n, 2 * n);
    m.view_mut((0, 0), (n, n)).copy_from(&(-a * dt));
    m.view_mut((0, n), (n, n)).copy_from(&(g * qc * g.transpose() * dt));
    m.view_mut((n, n), (n, n)).copy_from(&(a.transpose() * dt));
    let e = m.exp();
    let phi = e.view((n, n), (n, n)).transpose();
    let q = &phi * e.view((0, n), (n, n));
    Ok((phi.clone(), 0.5 * (&q + q.transpose())))
}

/// Constant velocity, one axis, state (position, velocity), white acceleration of PSD q (m²/s³).
#[must_use]
pub fn constant_velocity(dt: f64, q: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let phi = DMatrix::from_row_slice(2, 2, &[1.0, dt, 0.0, 1.0]);
    let qm = DMatrix::from_row_slice(2, 2, &[dt.powi(3) / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt]) * q;
    (phi, qm)
}

/// Constant acceleration, one axis, state (position, velocity, acceleration), white jerk of PSD q (m²/s⁵).
#[must_use]
pub fn constant_acceleration(dt: f64, q: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let t = dt;
    let phi = DMatrix::from_row_slice(3, 3, &[1.0, t, t * t / 2.0, 0.0, 1.0, t, 0.0, 0.0, 1.0]);
    let qm = DMatrix::from_row_slice(
        3,
        3,
        &[
            t.powi(5) / 20.0,
            t.powi(4) / 8.0,
            t.powi(3) / 6.0,
            t.powi(4) / 8.0,
            t.powi(3) / 3.0,
            t * t / 2.0,
            t.powi(3) / 6.0,
            t * t / 2.0,
            t,
        ],
    ) * q;
    (phi, qm)
}

/// Singer model, one axis: time constant 1/α (s), acceleration standard deviation σ_m (m/s²):
/// Q_c = 2ασ_m² so that the steady-state acceleration variance is σ_m².
pub fn singer(dt: f64, alpha: f64, sigma_m: f64) -> Result<(DMatrix<f64>, DMatrix<f64>), EstError> {
    if !(alpha > 0.0 && sigma_m >= 0.0 && alpha.is_finite() && sigma_m.is_finite()) {
        return Err(EstError::BadParameter("Singer model needs alpha > 0 and sigma_m >= 0"));
    }
    let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -alpha]);
    let g = DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]);
    let qc = DMatrix::from_element(1, 1, 2.0 * alpha * sigma_m * sigma_m);
    van_loan(&a, &g, &qc, dt)
}

/// A one-axis model for d axes, states ordered by derivative: [p₁..p_d, v₁..v_d, …] (Φ ⊗ I_d, Q ⊗ I_d).
#[must_use]
pub fn stack_axes(m: &DMatrix<f64>, d: usize) -> DMatrix<f64> {
    m.kronecker(&DMatrix::<f64>::identity(d, d))
}
