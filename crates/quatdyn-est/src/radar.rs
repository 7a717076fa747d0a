//! Seed 001's radar tracker: state x = [ln(R/R₀), u_L, u_U, Ṙ/R, u̇_L, u̇_U] in the radar face frame, measurement
//! y = [R/R₀, u_L, u_U, Ṙ/R], so that the filter's numbers are unitless and of one magnitude.
//!
//! Exact range-free constant-velocity dynamics (derived here; the seed leaves Φ open). With the unit line of sight
//! u = (u_L, u_U, w), w = √(1 − u_L² − u_U²), and ẇ = −(u_L u̇_L + u_U u̇_U)/w, the target velocity in units of
//! the current range is q = (Ṙ/R)·u + u̇ (because v = Ṙu + Ru̇). A constant velocity then gives, in units of R(0),
//! p(t) = u(0) + q·t, and
//! ln R(t)/R₀ = ln R(0)/R₀ + ln|p|, u(t) = p/|p|, Ṙ/R(t) = (p·q)/|p|², u̇(t) = q/|p| − (Ṙ/R)(t)·u(t).
//! No R₀ or absolute range enters: the map is exact for any range. Its Jacobian is derived by the chain rule in
//! [`transition`] and checked against finite differences and against Cartesian truth in the tests.
//!
//! The measurement Jacobian is the slide's H: first row [R/R₀, 0, …] (∂e^ρ/∂ρ = R/R₀), then the identity rows.
//! When Ṙ/R is formed from measured R and Ṙ its error is correlated with that of R/R₀:
//! cov(R/R₀, Ṙ/R) = −(Ṙ/(R₀R²))σ_R² ([`measurement_covariance`]). After each update the guard
//! u_L² + u_U² ≤ 1 − 1e-12 is enforced by radial projection.

use nalgebra::{DMatrix, DVector};

use crate::error::EstError;

/// Exact constant-velocity propagation over dt and its Jacobian ∂x(dt)/∂x(0).
pub fn transition(x: &DVector<f64>, dt: f64) -> Result<(DVector<f64>, DMatrix<f64>), EstError> {
    if x.len() != 6 {
        return Err(EstError::Shape("the radar-tracker state has 6 elements".into()));
    }
    let (rho, a, b, s, ad, bd) = (x[0], x[1], x[2], x[3], x[4], x[5]);
    let w2 = 1.0 - a * a - b * b;
    if w2.is_nan() || w2 <= 0.0 {
        return Err(EstError::BadParameter("direction cosines need u_L² + u_U² < 1"));
    }
    let w = w2.sqrt();
    let wd = -(a * ad + b * bd) / w;
    // d(u)/dx and d(u̇)/dx, 3×6 each (x = ρ, a, b, s, ȧ, ḃ)
    let mut du = DMatrix::<f64>::zeros(3, 6);
    du[(0, 1)] = 1.0;
    du[(1, 2)] = 1.0;
    du[(2, 1)] = -a / w;
    du[(2, 2)] = -b / w;
    let mut dud = DMatrix::<f64>::zeros(3, 6);
    dud[(0, 4)] = 1.0;
    dud[(1, 5)] = 1.0;
    let k = a * ad + b * bd;
    dud[(2, 1)] = -ad / w - k * a / (w * w2);
    dud[(2, 2)] = -bd / w - k * b / (w * w2);
    dud[(2, 4)] = -a / w;
    dud[(2, 5)] = -b / w;
    let u = DVector::from_vec(vec![a, b, w]);
    let ud = DVector::from_vec(vec![ad, bd, wd]);
    let q = &u * s + &ud;
    let mut dq = &du * s + &dud;
    for i in 0..3 {
        dq[(i, 3)] += u[i];
    }
    let p = &u + &q * dt;
    let dp = &du + &dq * dt;
    let n = p.norm();
    if !n.is_finite() || n <= 0.0 {
        return Err(EstError::BadParameter("the target passes through the antenna during this step"));
    }
    let dn = p.transpose() * &dp / n; // 1×6
    let pq = p.dot(&q);
    let s_new = pq / (n * n);
    let dpq = q.transpose() * &dp + p.transpose() * &dq; // 1×6
    let ds = &dpq / (n * n) - &dn * (2.0 * pq / (n * n * n));
    let un = &p / n;
    let dun = &dp / n - &p * &dn / (n * n); // 3×6
    let qn = &q / n;
    let dqn = &dq / n - &q * &dn / (n * n);
    let udn = &qn - &un * s_new;
    let dudn = &dqn - &un * &ds - &dun * s_new;
    let x_new = DVector::from_vec(vec![rho + n.ln(), un[0], un[1], s_new, udn[0], udn[1]]);
    let mut phi = DMatrix::<f64>::zeros(6, 6);
    phi[(0, 0)] = 1.0;
    for j in 0..6 {
        phi[(0, j)] += dn[(0, j)] / n;
        phi[(1, j)] = dun[(0, j)];
        phi[(2, j)] = dun[(1, j)];
        phi[(3, j)] = ds[(0, j)];
        phi[(4, j)] = dudn[(0, j)];
        phi[(5, j)] = dudn[(1, j)];
    }
    Ok((x_new, phi))
}

/// h(x) = [R/R₀, u_L, u_U, Ṙ/R] and the slide's H.
#[must_use]
pub fn measurement(x: &DVector<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let e = x[0].exp();
    let y = DVector::from_vec(vec![e, x[1], x[2], x[3]]);
    let mut h = DMatrix::<f64>::zeros(4, 6);
    h[(0, 0)] = e;
    h[(1, 1)] = 1.0;
    h[(2, 2)] = 1.0;
    h[(3, 3)] = 1.0;
    (y, h)
}

/// Covariance of y = [R/R₀, u_L, u_U, Ṙ/R] from raw errors σ_R (m), σ_Ṙ (m/s), σ_u (direction cosine), with
/// Ṙ/R computed from the measured R and Ṙ (first-order propagation).
#[must_use]
pub fn measurement_covariance(
    range: f64,
    range_rate: f64,
    sigma_r: f64,
    sigma_rdot: f64,
    sigma_u: f64,
    r0: f64,
) -> DMatrix<f64> {
    let mut m = DMatrix::<f64>::zeros(4, 4);
    m[(0, 0)] = (sigma_r / r0).powi(2);
    m[(1, 1)] = sigma_u * sigma_u;
    m[(2, 2)] = sigma_u * sigma_u;
    m[(3, 3)] = (sigma_rdot / range).powi(2) + (range_rate * sigma_r / (range * range)).powi(2);
    let c = -(range_rate / (r0 * range * range)) * sigma_r * sigma_r;
    m[(0, 3)] = c;
    m[(3, 0)] = c;
    m
}

/// Process noise for white acceleration of PSD q (m²/s³) mapped to the tracker state at range R: a component
/// along the line of sight drives Ṙ/R, across it u̇, both scaled by 1/R; discretized like the constant-velocity
/// model (an approximation valid while R changes little over dt).
#[must_use]
pub fn process_noise(range: f64, dt: f64, q: f64) -> DMatrix<f64> {
    let qs = q / (range * range);
    let (a, b, c) = (dt.powi(3) / 3.0, dt * dt / 2.0, dt);
    let mut m = DMatrix::<f64>::zeros(6, 6);
    for (i, j) in [(0, 3), (1, 4), (2, 5)] {
        m[(i, i)] = a * qs;
        m[(i, j)] = b * qs;
        m[(j, i)] = b * qs;
        m[(j, j)] = c * qs;
    }
    m
}

/// Enforces u_L² + u_U² ≤ 1 − 1e-12 by scaling (u_L, u_U) radially.
pub fn guard(x: &mut DVector<f64>) -> bool {
    let r2 = x[1] * x[1] + x[2] * x[2];
    let lim = 1.0 - 1e-12;
    if r2 > lim {
        let k = (lim / r2).sqrt();
        x[1] *= k;
        x[2] *= k;
        true
    } else {
        false
    }
}

/// Tracker state from a Cartesian target state in the radar face frame (m, m/s) and the reference range R₀.
#[must_use]
pub fn state_from_cartesian(r: &[f64; 3], v: &[f64; 3], r0: f64) -> DVector<f64> {
    let rn = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    let u = [r[0] / rn, r[1] / rn, r[2] / rn];
    let rdot = (r[0] * v[0] + r[1] * v[1] + r[2] * v[2]) / rn;
    DVector::from_vec(vec![(rn / r0).ln(), u[0], u[1], rdot / rn, (v[0] - u[0] * rdot) / rn, (v[1] - u[1] * rdot) / rn])
}
