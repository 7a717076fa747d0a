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
#![cfg_attr(not(feature = "std"), no_std)]

// without `std` only the allocation-free `fixed` kernels are built (quatdyn's C ABI uses them)
pub mod fixed;

#[cfg(feature = "std")]
pub mod attitude;
#[cfg(feature = "std")]
pub mod batch;
#[cfg(feature = "std")]
pub mod consistency;
#[cfg(feature = "std")]
pub mod ekf;
#[cfg(feature = "std")]
pub mod error;
#[cfg(feature = "std")]
pub mod fast;
#[cfg(feature = "std")]
pub mod filter;
#[cfg(feature = "std")]
pub mod models;
#[cfg(feature = "std")]
pub mod radar;

#[cfg(feature = "std")]
pub use error::EstError;
#[cfg(feature = "std")]
pub use filter::{KalmanFilter, Method};
