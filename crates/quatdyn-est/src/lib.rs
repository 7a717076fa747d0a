//! quatdyn-est: Kalman filtering in four numerical forms, the EKF on the same forms, the RTS smoother, motion
//! models with exact discretization, consistency statistics, seed 001's radar tracker, and attitude
//! determination and estimation (Wahba's problem with covariance, the multiplicative EKF).
//!
//! ```
//! use nalgebra::{dmatrix, dvector};
//! use quatdyn_est::filter::{KalmanFilter, Method};
//! // Stone Soup's Kalman-update test vector: K = [0.99036678467355, 3.1307949811e-4]
//! let mut kf = KalmanFilter::new(dvector![-6.45, 0.7], dmatrix![4.1123, 0.0013; 0.0013, 0.0365], Method::Srif).unwrap();
//! kf.update(&dvector![-6.23], &dmatrix![1.0, 0.0], &dmatrix![0.04]).unwrap();
//! let x = kf.x().unwrap();
//! assert!((x[0] - (-6.45 + 0.99036678467355 * 0.22)).abs() < 1e-12);
//! ```

#![warn(clippy::must_use_candidate)]

pub mod attitude;
pub mod batch;
pub mod consistency;
pub mod ekf;
pub mod error;
pub mod fast;
pub mod filter;
pub mod models;
pub mod radar;

pub use error::EstError;
pub use filter::{KalmanFilter, Method};
