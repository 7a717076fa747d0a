//! The multiplicative extended Kalman filter (Lefferts, Markley & Shuster 1982, "Kalman filtering for spacecraft
//! attitude estimation"; Markley & Crassidis 2014, §6.2): the global attitude q_nb is a unit quaternion, the
//! filter's state is the error (δθ_b, δβ_b) — 6 components, body axes, conventions in [`crate::attitude`].
//!
//! Gyro model (Farrenkopf 1978): ω̃_b = ω_b + β_b + η_v, β̇_b = η_u, with η_v, η_u white of spectral densities
//! σ_v² (rad²/s, angle random walk) and σ_u² (rad²/s³, rate random walk). With ω̂ = ω̃ − β̂ held over a step,
//! the error obeys δθ̇ = −[ω̂×]δθ − δβ − η_v, δβ̇ = η_u (Markley & Crassidis eq. 6.60), whose exact discrete
//! transition and process noise [`transition`] gives in closed form. The quaternion is propagated by the exact
//! constant-rate step q ← q ⊗ Exp(ω̂ Δt).
//!
//! With gyro calibration ([`CalibratedMekf`], 15 error states) the gyro reads ω̃ = (I + M)ω + β + η_v with M
//! the scale factors (diagonal) and misalignments (off-diagonal), constant and estimated: ω̂ = (I + M̂)⁻¹(ω̃ − β̂)
//! and, to first order in M̂, δθ̇ = −[ω̂×]δθ − δβ − δM ω̂ − η_v (Markley & Crassidis §6.2.4's model): δM enters
//! as δβ does, through Ω(ω̂) with δM ω̂ = Ω δm (δm = M's entries row by row), so Φ_θm = Φ_θβ·Ω exactly over a step
//! at constant ω̂, and M adds no process noise.
//!
//! Updates use the Joseph form P⁺ = (I − KH)P(I − KH)ᵀ + KRKᵀ on fixed-size matrices, or (with
//! [`MekfN::with_ud`]) the U-D factorization P = U D Uᵀ of quatdyn-est's [`KalmanFilter`] — Bierman's scalar
//! updates and Thornton's time update (Bierman 1977) — then move the error into the global state
//! (q ← q ⊗ Exp(δθ̂), β ← β + δβ̂, M ← M + δM̂) and zero it. A unit-vector measurement b̃ = R_bn r + v (v ⊥ b, σ per axis)
//! has H = [[b̂×], 0] with b̂ = R_bn,est r; a quaternion measurement q̃_nb = q_nb ⊗ Exp(v) has ν = Log(q̂* ⊗ q̃)
//! and H = [I, 0].

use nalgebra::{Matrix3, Matrix6, SMatrix, SVector, Vector3};
use quatdyn_rot::display::G;
use quatdyn_rot::{Mat3, UnitQuaternion};

use nalgebra::{DMatrix, DVector};

use super::skew;
use super::wahba::UNIT_TOL;
use crate::error::EstError;
use crate::filter::{KalmanFilter, Method};

/// Gyro noise densities: `sigma_v` (rad/√s, angle random walk), `sigma_u` (rad/s^(3/2), rate random walk).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GyroNoise {
    pub sigma_v: f64,
    pub sigma_u: f64,
}

impl GyroNoise {
    /// Errors unless both densities are finite and ≥ 0.
    pub fn new(sigma_v: f64, sigma_u: f64) -> Result<Self, EstError> {
        if !(sigma_v.is_finite() && sigma_v >= 0.0) {
            return Err(EstError::BadParameter("sigma_v must be finite and ≥ 0 (rad/√s)"));
        }
        if !(sigma_u.is_finite() && sigma_u >= 0.0) {
            return Err(EstError::BadParameter("sigma_u must be finite and ≥ 0 (rad/s^1.5)"));
        }
        Ok(GyroNoise { sigma_v, sigma_u })
    }
}

/// Coefficients of the closed forms in x = |ω|Δt, by their Taylor series below x = 0.05 (where the quotients
/// lose digits): s1 = sin x/|ω|, c1 = (1 − cos x)/|ω|², c2 = (x − sin x)/|ω|³, c3 = (x²/2 − 1 + cos x)/|ω|⁴,
/// c4 = (Δt³/3 − 2c2)/|ω|².
fn coefficients(w: f64, dt: f64) -> [f64; 5] {
    let x = w * dt;
    if x < 0.05 {
        let x2 = x * x;
        let (dt2, dt3) = (dt * dt, dt * dt * dt);
        [
            dt * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0))),
            dt2 * (0.5 - x2 / 24.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0))),
            dt3 * (1.0 / 6.0 - x2 / 120.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0))),
            dt2 * dt2 * (1.0 / 24.0 - x2 / 720.0 * (1.0 - x2 / 56.0 * (1.0 - x2 / 90.0))),
            dt3 * dt2 * (1.0 / 60.0 - x2 / 2520.0 * (1.0 - x2 / 72.0 * (1.0 - x2 / 110.0))),
        ]
    } else {
        let (s, c) = x.sin_cos();
        let w2 = w * w;
        let c2 = (x - s) / (w2 * w);
        [s / w, (1.0 - c) / w2, c2, (0.5 * x * x - 1.0 + c) / (w2 * w2), (dt * dt * dt / 3.0 - 2.0 * c2) / w2]
    }
}

/// The exact discrete transition Φ and process noise Q of the error state over `dt` at the constant estimated
/// rate ω̂_b. With W = [ω̂×] (Markley & Crassidis eqs. 6.83–6.84 for Φ; Q = ∫₀^Δt Φ(s) G Q_c Gᵀ Φ(s)ᵀ ds
/// integrated here in closed form, W³ = −|ω|²W):
///
/// ```text
/// Φ₁₁ = I − s1 W + c1 W²,  Φ₁₂ = −(Δt I − c1 W + c2 W²),  Φ₂₂ = I
/// Q₁₁ = (σ_v²Δt + σ_u²Δt³/3) I + σ_u² c4 W²,   Q₁₂ = −σ_u² (Δt²/2 I − c2 W + c3 W²),   Q₂₂ = σ_u²Δt I
/// ```
///
/// At ω̂ = 0 these are Farrenkopf's Q₁₁ = σ_v²Δt + σ_u²Δt³/3, Q₁₂ = −σ_u²Δt²/2.
#[must_use]
pub fn transition(omega_b: &Vector3<f64>, dt: f64, gyro: &GyroNoise) -> (Matrix6<f64>, Matrix6<f64>) {
    let w = skew(omega_b);
    let w2 = w * w;
    let i3 = Matrix3::identity();
    let [s1, c1, c2, c3, c4] = coefficients(omega_b.norm(), dt);
    let mut phi = Matrix6::identity();
    phi.fixed_view_mut::<3, 3>(0, 0).copy_from(&(i3 - s1 * w + c1 * w2));
    phi.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-(dt * i3 - c1 * w + c2 * w2)));
    let (sv2, su2) = (gyro.sigma_v * gyro.sigma_v, gyro.sigma_u * gyro.sigma_u);
    let q11 = (sv2 * dt + su2 * dt * dt * dt / 3.0) * i3 + su2 * c4 * w2;
    let q12 = -su2 * (0.5 * dt * dt * i3 - c2 * w + c3 * w2);
    let mut q = Matrix6::zeros();
    q.fixed_view_mut::<3, 3>(0, 0).copy_from(&q11);
    q.fixed_view_mut::<3, 3>(0, 3).copy_from(&q12);
    q.fixed_view_mut::<3, 3>(3, 0).copy_from(&q12.transpose());
    q.fixed_view_mut::<3, 3>(3, 3).copy_from(&(su2 * dt * i3));
    (phi, q)
}

/// What one measurement update did.
#[derive(Clone, Copy, Debug)]
pub struct Update {
    /// ν = measured − predicted (unit vector: body axes; quaternion: Log(q̂* ⊗ q̃), rad).
    pub residual: [f64; 3],
    /// νᵀS⁻¹ν.
    pub nis: f64,
    /// Its χ² degrees of freedom: 2 for a unit vector (the component along b̂ is second order), 3 for a quaternion.
    pub dof: usize,
}

/// The filter with N error states: global attitude, bias and (N = 15) the gyro's scale factors and
/// misalignments M; the error covariance over (δθ_b, δβ_b[, δm]).
#[derive(Clone, Debug)]
pub struct MekfN<const N: usize> {
    q_nb: UnitQuaternion<f64>,
    bias_b: Vector3<f64>,
    m: Matrix3<f64>,
    p: SMatrix<f64, N, N>,
    gyro: GyroNoise,
    /// The U-D form, when chosen: it holds the covariance, and `p` is its U D Uᵀ after each step.
    ud: Option<Box<KalmanFilter>>,
}

/// Attitude and gyro bias: 6 error states.
pub type Mekf = MekfN<6>;
/// Attitude, gyro bias, scale factors and misalignments: 15 error states.
pub type CalibratedMekf = MekfN<15>;

fn finite3(v: &[f64; 3], what: &'static str) -> Result<Vector3<f64>, EstError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(Vector3::from(*v))
    } else {
        Err(EstError::NonFinite(what))
    }
}

fn unit3(v: &[f64; 3], what: &'static str) -> Result<Vector3<f64>, EstError> {
    let v = finite3(v, what)?;
    let n = v.norm();
    if (n - 1.0).abs() > UNIT_TOL {
        return Err(EstError::Value(format!("{what} has norm {}; a unit vector is expected (normalize it)", G(n))));
    }
    Ok(v)
}

fn symmetric_pd<const N: usize>(p: &SMatrix<f64, N, N>, what: &'static str) -> Result<SMatrix<f64, N, N>, EstError> {
    if !p.iter().all(|x| x.is_finite()) {
        return Err(EstError::NonFinite(what));
    }
    let s = 0.5 * (p + p.transpose());
    if (s - p).abs().max() > 1e-9 * p.abs().max() {
        return Err(EstError::Value(format!("{what} is not symmetric")));
    }
    s.cholesky().ok_or(EstError::NotPositiveDefinite(what))?;
    Ok(s)
}

impl<const N: usize> MekfN<N> {
    /// From the initial attitude, bias (rad/s, body axes) and N×N error covariance (δθ_b in rad², δβ in
    /// (rad/s)², δm dimensionless), symmetric positive definite; M starts at 0 ([`MekfN::with_calibration`]
    /// sets it). N is 6 or 15.
    pub fn new(
        q0_nb: UnitQuaternion<f64>,
        bias0_b: [f64; 3],
        p0: [[f64; N]; N],
        gyro: GyroNoise,
    ) -> Result<Self, EstError> {
        if N != 6 && N != 15 {
            return Err(EstError::BadParameter("the MEKF has 6 error states, or 15 with gyro calibration"));
        }
        let bias_b = finite3(&bias0_b, "bias0_b")?;
        let p = symmetric_pd(&SMatrix::<f64, N, N>::from_fn(|i, j| p0[i][j]), "p0")?;
        if !q0_nb.to_array().iter().all(|x| x.is_finite()) {
            return Err(EstError::NonFinite("q0_nb"));
        }
        Ok(MekfN { q_nb: q0_nb, bias_b, m: Matrix3::zeros(), p, gyro, ud: None })
    }

    /// Carries the covariance as U D Uᵀ (quatdyn-est's U-D filter) instead of the Joseph form: the same
    /// estimates to rounding, with the numerical safety of the factored form.
    pub fn with_ud(mut self) -> Result<Self, EstError> {
        let x0 = DVector::zeros(N);
        let p0 = DMatrix::from_fn(N, N, |i, j| self.p[(i, j)]);
        self.ud = Some(Box::new(KalmanFilter::new(x0, p0, Method::Ud)?));
        Ok(self)
    }

    /// Whether the covariance is carried in U-D form.
    #[must_use]
    pub fn is_ud(&self) -> bool {
        self.ud.is_some()
    }

    fn p_from_ud(&mut self) -> Result<(), EstError> {
        if let Some(kf) = &self.ud {
            let p = kf.p()?;
            self.p = SMatrix::<f64, N, N>::from_fn(|i, j| p[(i, j)]);
        }
        Ok(())
    }

    /// The initial scale factors and misalignments M (row-major; ω̃ = (I + M)ω + β + η_v). Only for N = 15.
    pub fn with_calibration(mut self, m0: [[f64; 3]; 3]) -> Result<Self, EstError> {
        if N != 15 {
            return Err(EstError::BadParameter("scale factors and misalignments need the 15-state filter"));
        }
        let m = Matrix3::from(Mat3(m0));
        if !m.iter().all(|x| x.is_finite()) || (Matrix3::identity() + m).try_inverse().is_none() {
            return Err(EstError::BadParameter("the gyro's I + M must be finite and invertible"));
        }
        self.m = m;
        Ok(self)
    }

    /// Scale factors (diagonal) and misalignments (off-diagonal), row-major; zero for the 6-state filter.
    #[must_use]
    pub fn scale_misalignment(&self) -> [[f64; 3]; 3] {
        core::array::from_fn(|i| core::array::from_fn(|j| self.m[(i, j)]))
    }

    #[must_use]
    pub fn q_nb(&self) -> UnitQuaternion<f64> {
        self.q_nb
    }

    #[must_use]
    pub fn bias_b(&self) -> [f64; 3] {
        [self.bias_b[0], self.bias_b[1], self.bias_b[2]]
    }

    /// The error covariance, row-major (δθ_b, δβ_b[, δm]).
    #[must_use]
    pub fn covariance(&self) -> [[f64; N]; N] {
        core::array::from_fn(|i| core::array::from_fn(|j| self.p[(i, j)]))
    }

    #[must_use]
    pub fn gyro(&self) -> GyroNoise {
        self.gyro
    }

    /// Propagates over `dt` (s) with the gyro sample `omega_meas_b` (rad/s) held constant.
    pub fn propagate(&mut self, omega_meas_b: [f64; 3], dt: f64) -> Result<(), EstError> {
        let w = finite3(&omega_meas_b, "omega_meas_b")?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(EstError::BadParameter("dt must be positive and finite (s)"));
        }
        let omega = if N == 15 {
            (Matrix3::identity() + self.m).try_inverse().ok_or(EstError::Singular("the gyro's I + M"))?
                * (w - self.bias_b)
        } else {
            w - self.bias_b
        };
        let (phi6, q6) = transition(&omega, dt, &self.gyro);
        let mut phi = SMatrix::<f64, N, N>::identity();
        let mut q = SMatrix::<f64, N, N>::zeros();
        phi.fixed_view_mut::<6, 6>(0, 0).copy_from(&phi6);
        q.fixed_view_mut::<6, 6>(0, 0).copy_from(&q6);
        if N == 15 {
            // Ω(ω̂): δM ω̂ = Ω δm with δm = M's entries row by row
            let mut big_omega = SMatrix::<f64, 3, 9>::zeros();
            for i in 0..3 {
                big_omega.fixed_view_mut::<1, 3>(i, 3 * i).copy_from(&omega.transpose());
            }
            let phi_tm = phi6.fixed_view::<3, 3>(0, 3) * big_omega;
            phi.view_mut((0, 6), (3, 9)).copy_from(&phi_tm);
        }
        if let Some(kf) = &mut self.ud {
            let d = |m: &SMatrix<f64, N, N>| DMatrix::from_fn(N, N, |i, j| m[(i, j)]);
            kf.predict(&d(&phi), &d(&q))?;
            self.p_from_ud()?;
        } else {
            let p = phi * self.p * phi.transpose() + q;
            if !p.iter().all(|x| x.is_finite()) {
                return Err(EstError::Overflow("the propagated covariance"));
            }
            self.p = 0.5 * (p + p.transpose());
        }
        self.q_nb = quatdyn_rot::kinematics::step_constant_rate(&self.q_nb, &[omega[0], omega[1], omega[2]], dt);
        Ok(())
    }

    /// Update with a unit vector measured in body axes, `body`, of the known reference direction `reference`
    /// (frame n), noise σ (rad, per axis perpendicular to it).
    pub fn update_vector(&mut self, body: [f64; 3], reference: [f64; 3], sigma: f64) -> Result<Update, EstError> {
        let b = unit3(&body, "the measured body vector")?;
        let r = unit3(&reference, "the reference vector")?;
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(EstError::BadParameter("sigma must be positive and finite (rad)"));
        }
        let b_hat = Vector3::from(self.q_nb.transform_frame([r[0], r[1], r[2]]).0);
        let mut h = SMatrix::<f64, 3, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, 0).copy_from(&skew(&b_hat));
        self.joseph(b - b_hat, &h, &(sigma * sigma * Matrix3::identity()), 2)
    }

    /// Update with a measured attitude q̃_nb = q_nb ⊗ Exp(v), v ~ N(0, `cov`) in body axes (rad²).
    pub fn update_quaternion(
        &mut self,
        q_meas_nb: UnitQuaternion<f64>,
        cov: [[f64; 3]; 3],
    ) -> Result<Update, EstError> {
        if !q_meas_nb.to_array().iter().all(|x| x.is_finite()) {
            return Err(EstError::NonFinite("the measured quaternion"));
        }
        let r = Matrix3::from(Mat3(cov));
        if !r.iter().all(|x| x.is_finite()) {
            return Err(EstError::NonFinite("the quaternion measurement covariance"));
        }
        if (r - r.transpose()).abs().max() > 1e-9 * r.abs().max() {
            return Err(EstError::Value("the quaternion measurement covariance is not symmetric".into()));
        }
        r.cholesky().ok_or(EstError::NotPositiveDefinite("the quaternion measurement covariance"))?;
        let nu = Vector3::from(self.q_nb.rotation_to(&q_meas_nb).to_rotation_vector().0);
        let mut h = SMatrix::<f64, 3, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
        self.joseph(nu, &h, &r, 3)
    }

    fn joseph(
        &mut self,
        nu: Vector3<f64>,
        h: &SMatrix<f64, 3, N>,
        r: &Matrix3<f64>,
        dof: usize,
    ) -> Result<Update, EstError> {
        if let Some(kf) = &mut self.ud {
            let hd = DMatrix::from_fn(3, N, |i, j| h[(i, j)]);
            let rd = DMatrix::from_fn(3, 3, |i, j| r[(i, j)]);
            let nis = kf.update(&DVector::from_column_slice(nu.as_slice()), &hd, &rd)?.nis;
            let x = kf.x()?;
            kf.set_x(&DVector::zeros(N))?;
            let dx = SVector::<f64, N>::from_fn(|i, _| x[i]);
            self.p_from_ud()?;
            self.reset(&dx);
            return Ok(Update { residual: [nu[0], nu[1], nu[2]], nis, dof });
        }
        let ph = self.p * h.transpose();
        let s = h * ph + r;
        let chol = s.cholesky().ok_or(EstError::NotPositiveDefinite("the innovation covariance"))?;
        let k: SMatrix<f64, N, 3> = chol.solve(&ph.transpose()).transpose();
        let nis = nu.dot(&chol.solve(&nu));
        let ikh = SMatrix::<f64, N, N>::identity() - k * h;
        let p = ikh * self.p * ikh.transpose() + k * r * k.transpose();
        let dx: SVector<f64, N> = k * nu;
        if !(p.iter().all(|x| x.is_finite()) && dx.iter().all(|x| x.is_finite())) {
            return Err(EstError::Overflow("the update"));
        }
        self.p = 0.5 * (p + p.transpose());
        self.reset(&dx);
        Ok(Update { residual: [nu[0], nu[1], nu[2]], nis, dof })
    }

    /// The estimated error into the global state.
    fn reset(&mut self, dx: &SVector<f64, N>) {
        self.q_nb = self.q_nb * UnitQuaternion::exp_map(&[dx[0], dx[1], dx[2]]);
        self.bias_b += Vector3::new(dx[3], dx[4], dx[5]);
        if N == 15 {
            self.m += Matrix3::from_fn(|i, j| dx[6 + 3 * i + j]);
        }
    }
}
