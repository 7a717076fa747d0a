//! The extended Kalman filter on any of the four forms: the mean goes through the model's f and h, the covariance
//! (or its factors) through the chosen form with the Jacobians F = ∂f/∂x and H = ∂h/∂x at the current estimate
//! (Gelb 1974, Table 6.1-1).

use nalgebra::{DMatrix, DVector};

use crate::error::EstError;
use crate::filter::KalmanFilter;

/// A nonlinear discrete model x⁻ = f(x), z = h(x) + v, with Jacobians.
pub trait NonlinearModel {
    /// (f(x), ∂f/∂x at x)
    fn transition(&mut self, x: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>), EstError>;
    /// (h(x), ∂h/∂x at x)
    fn measurement(&mut self, x: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>), EstError>;
}

/// EKF time update: covariance with F(x̂), mean x⁻ = f(x̂).
pub fn predict<M: NonlinearModel>(kf: &mut KalmanFilter, model: &mut M, q: &DMatrix<f64>) -> Result<(), EstError> {
    let x = kf.x()?;
    let (xm, f) = model.transition(&x)?;
    kf.predict(&f, q)?;
    kf.set_x(&xm)
}

/// EKF measurement update with innovation z − h(x⁻): the linear update of z̃ = z − h(x⁻) + H x⁻. Returns the NIS.
pub fn update<M: NonlinearModel>(
    kf: &mut KalmanFilter,
    model: &mut M,
    z: &DVector<f64>,
    r: &DMatrix<f64>,
) -> Result<f64, EstError> {
    let x = kf.x()?;
    let (hx, h) = model.measurement(&x)?;
    if hx.len() != z.len() {
        return Err(EstError::Shape(format!("h(x) has {} elements, z has {}", hx.len(), z.len())));
    }
    let zt = z - hx + &h * &x;
    Ok(kf.update(&zt, &h, r)?.nis)
}

/// Seed 001's radar tracker as a [`NonlinearModel`]: exact constant-velocity transition over `dt`, y = h(x).
pub struct RadarModel {
    pub dt: f64,
}

impl NonlinearModel for RadarModel {
    fn transition(&mut self, x: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>), EstError> {
        crate::radar::transition(x, self.dt)
    }

    fn measurement(&mut self, x: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>), EstError> {
        Ok(crate::radar::measurement(x))
    }
}
