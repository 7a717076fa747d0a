//! Closed-form torque-free rigid-body motion, used as oracles for the integrators (and by users to check theirs).
//!
//! Conventions: body rates ω_b in principal axes; q_nb rotates body vectors into the inertial frame n.

use quatdyn_rot::vector::{self, dot, Vec3};
use quatdyn_rot::UnitQuaternion;

use crate::elliptic::{ellip_f, ellip_k, jacobi_sn_cn_dn};
use crate::error::{check_finite, DynError};

/// Torque-free axisymmetric body (symmetry axis = body z, I_x = I_y = I_t, I_z = I_a).
///
/// Body frame: ω_z = n is constant and the transverse rate turns about z at λ = (I_a − I_t)·n/I_t
/// (body-cone precession; Kaplan, *Modern Spacecraft Dynamics and Control*, 1976, §3.3; Landau & Lifshitz,
/// *Mechanics*, §36). Inertial frame: ω_b = h_b/I_t − λẑ, so q_nb(t) = Exp(ĥ_n·|h|t/I_t) ⊗ q_nb(0) ⊗ Exp(−λt·ẑ):
/// the symmetry axis sweeps the space cone about h_n at the inertial precession rate |h|/I_t with half-angle
/// θ, cos θ = I_a·n/|h|.
#[derive(Clone, Copy, Debug)]
pub struct AxisymmetricTorqueFree {
    pub i_t: f64,
    pub i_a: f64,
    omega0_b: Vec3<f64>,
    q0_nb: UnitQuaternion<f64>,
    h_n: Vec3<f64>,
}

impl AxisymmetricTorqueFree {
    pub fn new(
        i_t: f64,
        i_a: f64,
        omega0_b: impl Into<Vec3<f64>>,
        q0_nb: UnitQuaternion<f64>,
    ) -> Result<Self, DynError> {
        let omega0_b: Vec3<f64> = omega0_b.into();
        check_finite("moments", [i_t, i_a])?;
        check_finite("omega0_b", omega0_b)?;
        if !(i_t > 0.0 && i_a > 0.0 && i_a <= 2.0 * i_t) {
            return Err(DynError::BadParameter("need I_t > 0 and 0 < I_a <= 2 I_t (triangle inequality)"));
        }
        let h_b = [i_t * omega0_b[0], i_t * omega0_b[1], i_a * omega0_b[2]];
        Ok(Self { i_t, i_a, omega0_b, q0_nb, h_n: q0_nb.rotate_vector(h_b) })
    }

    /// Body-frame precession rate λ = (I_a − I_t)·n/I_t (rad/s), n = ω_z.
    #[must_use]
    pub fn body_precession_rate(&self) -> f64 {
        (self.i_a - self.i_t) * self.omega0_b[2] / self.i_t
    }

    /// Inertial precession (coning) rate |h|/I_t of the symmetry axis about h (rad/s).
    #[must_use]
    pub fn inertial_precession_rate(&self) -> f64 {
        vector::norm(&self.h_n) / self.i_t
    }

    /// Half-angle of the space cone (nutation angle) between the symmetry axis and h (rad).
    #[must_use]
    pub fn nutation_angle(&self) -> f64 {
        let h = vector::norm(&self.h_n);
        let axial = self.i_a * self.omega0_b[2];
        (h * h - axial * axial).max(0.0).sqrt().atan2(axial)
    }

    /// Angular momentum in the inertial frame (constant).
    #[must_use]
    pub fn momentum_n(&self) -> Vec3<f64> {
        self.h_n
    }

    #[must_use]
    pub fn omega_b(&self, t: f64) -> Vec3<f64> {
        let (s, c) = (self.body_precession_rate() * t).sin_cos();
        let w = self.omega0_b;
        quatdyn_rot::Vec3([c * w[0] - s * w[1], s * w[0] + c * w[1], w[2]])
    }

    #[must_use]
    pub fn q_nb(&self, t: f64) -> UnitQuaternion<f64> {
        let rate = self.inertial_precession_rate();
        let hn = vector::norm(&self.h_n);
        let space = if hn > 0.0 {
            UnitQuaternion::exp_map(&vector::scale(&self.h_n, rate * t / hn))
        } else {
            UnitQuaternion::identity()
        };
        let body = UnitQuaternion::exp_map(&[0.0, 0.0, -self.body_precession_rate() * t]);
        space * self.q0_nb * body
    }
}

/// Torque-free asymmetric body: ω(t) by Jacobi elliptic functions (Landau & Lifshitz, *Mechanics*, §37,
/// eqs. 37.10–37.11).
///
/// With the axes relabelled so that I₁, I₂, I₃ has I₂ the intermediate moment and the "dn" axis 3 the one whose
/// rate never changes sign (the largest moment when M² > 2EI₂, the smallest otherwise):
/// ω₁ = a₁ cn τ, ω₂ = s₂ a₂ sn τ, ω₃ = s₃ a₃ dn τ, τ = r·t + τ₀,
/// a₁² = (2EI₃ − M²)/(I₁(I₃ − I₁)), a₂² = (2EI₃ − M²)/(I₂(I₃ − I₂)), a₃² = (M² − 2EI₁)/(I₃(I₃ − I₁)),
/// r² = (I₃ − I₂)(M² − 2EI₁)/(I₁I₂I₃), k² = (I₂ − I₁)(2EI₃ − M²)/((I₃ − I₂)(M² − 2EI₁)).
/// The relabelling is a proper signed permutation, so Euler's equations keep their form; s₃ = sign ω₃(0) and
/// s₂ = s₃·sign(I₃ − I₂) follow from substituting into them (sign slips in the text are the usual trap here).
/// ω is periodic with period 4K(k)/r; the intermediate-axis component changes sign twice per period
/// (the Dzhanibekov flip).
///
/// The attitude follows Landau & Lifshitz eqs. 37.13–37.16: with the reference z axis along h, the classical
/// z-x-z Euler angles of the (relabelled) body are θ = acos(I₃ω₃/M), ψ = atan2(I₁ω₁, I₂ω₂) and
/// φ̇ = M(I₁ω₁² + I₂ω₂²)/(I₁²ω₁² + I₂²ω₂²). φ is integrated by composite Gauss–Legendre quadrature of that
/// analytic rate (64 panels × 8 nodes per period, the period's increment reused), where van Zon & Schofield
/// (2007, J. Comput. Phys. 225) evaluate the same integral through the elliptic integral of the third kind.
#[derive(Clone, Copy, Debug)]
pub struct JacobiTorqueFree {
    /// rows: canonical axis i = Σⱼ p[i][j]·user axis j
    p: [[f64; 3]; 3],
    amp: [f64; 3],
    s2: f64,
    s3: f64,
    rate: f64,
    m: f64,
    tau0: f64,
    steady: Option<Vec3<f64>>,
    /// canonical moments (I₁, I₂, I₃) of the relabelled axes
    ic: [f64; 3],
    q0_nb: UnitQuaternion<f64>,
    /// rotation from the h-aligned frame to n, and from user body axes to canonical axes
    q_nh: UnitQuaternion<f64>,
    q_cu: UnitQuaternion<f64>,
    /// φ increment over one period of ω
    phi_per_period: f64,
    pub energy: f64,
    pub momentum_sq: f64,
}

/// Gauss–Legendre nodes and weights on [−1, 1] by Newton's iteration on P_n (Abramowitz & Stegun 25.4.29).
#[must_use]
pub fn gauss_legendre<const N: usize>() -> ([f64; N], [f64; N]) {
    let mut x = [0.0; N];
    let mut w = [0.0; N];
    for i in 0..N {
        let mut z = (core::f64::consts::PI * (i as f64 + 0.75) / (N as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=N {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = N as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

impl JacobiTorqueFree {
    /// `moments` are the principal moments along body x, y, z (distinct, in any order); `omega0_b` the initial
    /// body rates in those axes.
    pub fn new(moments: [f64; 3], omega0_b: impl Into<Vec3<f64>>) -> Result<Self, DynError> {
        let omega0_b: Vec3<f64> = omega0_b.into();
        check_finite("moments", moments)?;
        check_finite("omega0_b", omega0_b)?;
        if moments.iter().any(|&i| i <= 0.0) {
            return Err(DynError::BadParameter("principal moments must be positive"));
        }
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| moments[a].total_cmp(&moments[b]));
        let [lo, mid, hi] = order;
        let rel = 1e-12 * moments[hi];
        if moments[mid] - moments[lo] <= rel || moments[hi] - moments[mid] <= rel {
            return Err(DynError::BadParameter(
                "moments must be distinct; use AxisymmetricTorqueFree for a symmetric body",
            ));
        }
        let energy = 0.5 * (0..3).map(|i| moments[i] * omega0_b[i] * omega0_b[i]).sum::<f64>();
        let momentum_sq = (0..3).map(|i| (moments[i] * omega0_b[i]).powi(2)).sum::<f64>();
        let base = Self {
            p: [[0.0; 3]; 3],
            amp: [0.0; 3],
            s2: 1.0,
            s3: 1.0,
            rate: 0.0,
            m: 0.0,
            tau0: 0.0,
            steady: None,
            ic: [0.0; 3],
            q0_nb: UnitQuaternion::identity(),
            q_nh: UnitQuaternion::identity(),
            q_cu: UnitQuaternion::identity(),
            phi_per_period: 0.0,
            energy,
            momentum_sq,
        };
        // steady spin about a principal axis (two rates zero): constant ω
        let nonzero = omega0_b.iter().filter(|w| w.abs() > 0.0).count();
        if nonzero <= 1 {
            return Ok(Self { steady: Some(omega0_b), ..base });
        }
        let two_e_mid = 2.0 * energy * moments[mid];
        let (c1, c3) = if momentum_sq >= two_e_mid { (lo, hi) } else { (hi, lo) };
        let mut p = [[0.0; 3]; 3];
        p[0][c1] = 1.0;
        p[1][mid] = 1.0;
        p[2][c3] = 1.0;
        let det = vector::det(&p);
        if det < 0.0 {
            p[1][mid] = -1.0;
        }
        let w: Vec3<f64> = quatdyn_rot::vector::mat_vec(&p, &omega0_b);
        let (i1, i2, i3) = (moments[c1], moments[mid], moments[c3]);
        let (e2, m2) = (2.0 * energy, momentum_sq);
        let a1 = ((e2 * i3 - m2) / (i1 * (i3 - i1))).max(0.0).sqrt();
        let a2 = ((e2 * i3 - m2) / (i2 * (i3 - i2))).max(0.0).sqrt();
        let a3 = ((m2 - e2 * i1) / (i3 * (i3 - i1))).max(0.0).sqrt();
        let rate = ((i3 - i2) * (m2 - e2 * i1) / (i1 * i2 * i3)).max(0.0).sqrt();
        let m = ((i2 - i1) * (e2 * i3 - m2) / ((i3 - i2) * (m2 - e2 * i1))).clamp(0.0, 1.0);
        let s3 = if w[2] < 0.0 { -1.0 } else { 1.0 };
        let s2 = s3 * (i3 - i2).signum();
        if a1 == 0.0 || a2 == 0.0 {
            return Ok(Self { steady: Some(omega0_b), ..base });
        }
        let phi0 = (w[1] / (s2 * a2)).atan2(w[0] / a1);
        let tau0 = ellip_f(phi0, m);
        let q_cu = UnitQuaternion::from_matrix_unchecked(&p);
        let mut out = Self { p, amp: [a1, a2, a3], s2, s3, rate, m, tau0, ic: [i1, i2, i3], q_cu, ..base };
        if out.period().is_finite() {
            out.phi_per_period = out.phi_integral(0.0, out.period());
        }
        Ok(out.with_attitude(UnitQuaternion::identity()))
    }

    /// The same motion starting from attitude `q0_nb` at t = 0 (the default is the identity).
    #[must_use]
    pub fn with_attitude(mut self, q0_nb: UnitQuaternion<f64>) -> Self {
        self.q0_nb = q0_nb;
        if self.steady.is_none() {
            let q_hc0 = self.q_hc(0.0, 0.0);
            self.q_nh = q0_nb * self.q_cu.inverse() * q_hc0.inverse();
        }
        self
    }

    fn omega_c(&self, t: f64) -> Vec3<f64> {
        let (sn, cn, dn) = jacobi_sn_cn_dn(self.rate * t + self.tau0, self.m);
        quatdyn_rot::Vec3([self.amp[0] * cn, self.s2 * self.amp[1] * sn, self.s3 * self.amp[2] * dn])
    }

    /// Landau & Lifshitz eq. 37.16: φ̇ = M(I₁ω₁² + I₂ω₂²)/(I₁²ω₁² + I₂²ω₂²).
    fn phi_dot(&self, t: f64) -> f64 {
        let w = self.omega_c(t);
        let [i1, i2, _] = self.ic;
        self.momentum_sq.sqrt() * (i1 * w[0] * w[0] + i2 * w[1] * w[1]) / ((i1 * w[0]).powi(2) + (i2 * w[1]).powi(2))
    }

    fn phi_integral(&self, a: f64, b: f64) -> f64 {
        let (x, wt) = gauss_legendre::<8>();
        let period = self.period();
        // on the separatrix (infinite period) panels follow the time scale 1/r of the elliptic argument
        let scale = if period.is_finite() { period } else { 4.0 / self.rate };
        let panels = ((b - a).abs() / scale * 64.0).ceil().max(1.0) as usize;
        let h = (b - a) / panels as f64;
        let mut sum = 0.0;
        for k in 0..panels {
            let mid = a + (k as f64 + 0.5) * h;
            for (xi, wi) in x.iter().zip(&wt) {
                sum += wi * self.phi_dot(mid + 0.5 * h * xi);
            }
        }
        0.5 * h * sum
    }

    /// q_hc: canonical body axes → h-aligned frame, intrinsic z-x-z (φ, θ, ψ) (Landau & Lifshitz eq. 37.13).
    fn q_hc(&self, t: f64, phi: f64) -> UnitQuaternion<f64> {
        let w = self.omega_c(t);
        let h = [self.ic[0] * w[0], self.ic[1] * w[1], self.ic[2] * w[2]];
        let theta = (h[0] * h[0] + h[1] * h[1]).sqrt().atan2(h[2]);
        let psi = h[0].atan2(h[1]);
        UnitQuaternion::from_orbit_angles(phi, theta, psi).unwrap_or(UnitQuaternion::identity())
    }

    /// Attitude q_nb(t) (body → inertial) for the initial attitude given by [`with_attitude`](Self::with_attitude).
    #[must_use]
    pub fn q_nb(&self, t: f64) -> UnitQuaternion<f64> {
        if let Some(w) = self.steady {
            return self.q0_nb * UnitQuaternion::exp_map(&vector::scale(&w, t));
        }
        let period = self.period();
        let phi = if period.is_finite() {
            let n = (t / period).floor();
            n * self.phi_per_period + self.phi_integral(0.0, t - n * period)
        } else {
            self.phi_integral(0.0, t)
        };
        self.q_nh * self.q_hc(t, phi) * self.q_cu
    }

    /// Body rates at time t (principal axes, the user's axis order).
    #[must_use]
    pub fn omega_b(&self, t: f64) -> Vec3<f64> {
        if let Some(w) = self.steady {
            return w;
        }
        let wc = self.omega_c(t);
        // user = Pᵀ·canonical
        quatdyn_rot::Vec3(core::array::from_fn(|j| (0..3).map(|i| self.p[i][j] * wc[i]).sum()))
    }

    /// Elliptic parameter m = k².
    #[must_use]
    pub fn parameter(&self) -> f64 {
        self.m
    }

    /// Period of ω(t), 4K(k)/r (s); +∞ for a steady spin or on the separatrix.
    #[must_use]
    pub fn period(&self) -> f64 {
        if self.steady.is_some() || self.rate == 0.0 {
            return f64::INFINITY;
        }
        4.0 * ellip_k(self.m) / self.rate
    }
}

/// Kinetic energy ½ωᵀJω and inertial angular momentum h_n = R(q_nb)·J·ω_b of a body state.
#[must_use]
pub fn energy_and_momentum(
    inertia_b: &[[f64; 3]; 3],
    q_nb: &UnitQuaternion<f64>,
    omega_b: &[f64; 3],
) -> (f64, Vec3<f64>) {
    let h_b = quatdyn_rot::vector::mat_vec(inertia_b, omega_b);
    (0.5 * dot(omega_b, &h_b), q_nb.rotate_vector(h_b))
}
