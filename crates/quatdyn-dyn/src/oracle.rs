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
    pub fn new(i_t: f64, i_a: f64, omega0_b: Vec3<f64>, q0_nb: UnitQuaternion<f64>) -> Result<Self, DynError> {
        check_finite("moments", &[i_t, i_a])?;
        check_finite("omega0_b", &omega0_b)?;
        if !(i_t > 0.0 && i_a > 0.0 && i_a <= 2.0 * i_t) {
            return Err(DynError::BadParameter("need I_t > 0 and 0 < I_a <= 2 I_t (triangle inequality)"));
        }
        let h_b = [i_t * omega0_b[0], i_t * omega0_b[1], i_a * omega0_b[2]];
        Ok(Self { i_t, i_a, omega0_b, q0_nb, h_n: q0_nb.rotate_vector(h_b) })
    }

    /// Body-frame precession rate λ = (I_a − I_t)·n/I_t (rad/s), n = ω_z.
    pub fn body_precession_rate(&self) -> f64 {
        (self.i_a - self.i_t) * self.omega0_b[2] / self.i_t
    }

    /// Inertial precession (coning) rate |h|/I_t of the symmetry axis about h (rad/s).
    pub fn inertial_precession_rate(&self) -> f64 {
        vector::norm(&self.h_n) / self.i_t
    }

    /// Half-angle of the space cone (nutation angle) between the symmetry axis and h (rad).
    pub fn nutation_angle(&self) -> f64 {
        let h = vector::norm(&self.h_n);
        let axial = self.i_a * self.omega0_b[2];
        (h * h - axial * axial).max(0.0).sqrt().atan2(axial)
    }

    /// Angular momentum in the inertial frame (constant).
    pub fn momentum_n(&self) -> Vec3<f64> {
        self.h_n
    }

    pub fn omega_b(&self, t: f64) -> Vec3<f64> {
        let (s, c) = (self.body_precession_rate() * t).sin_cos();
        let w = self.omega0_b;
        [c * w[0] - s * w[1], s * w[0] + c * w[1], w[2]]
    }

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
    pub energy: f64,
    pub momentum_sq: f64,
}

impl JacobiTorqueFree {
    /// `moments` are the principal moments along body x, y, z (distinct, in any order); `omega0_b` the initial
    /// body rates in those axes.
    pub fn new(moments: [f64; 3], omega0_b: Vec3<f64>) -> Result<Self, DynError> {
        check_finite("moments", &moments)?;
        check_finite("omega0_b", &omega0_b)?;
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
        Ok(Self { p, amp: [a1, a2, a3], s2, s3, rate, m, tau0, ..base })
    }

    /// Body rates at time t (principal axes, the user's axis order).
    pub fn omega_b(&self, t: f64) -> Vec3<f64> {
        if let Some(w) = self.steady {
            return w;
        }
        let (sn, cn, dn) = jacobi_sn_cn_dn(self.rate * t + self.tau0, self.m);
        let wc = [self.amp[0] * cn, self.s2 * self.amp[1] * sn, self.s3 * self.amp[2] * dn];
        // user = Pᵀ·canonical
        core::array::from_fn(|j| (0..3).map(|i| self.p[i][j] * wc[i]).sum())
    }

    /// Elliptic parameter m = k².
    pub fn parameter(&self) -> f64 {
        self.m
    }

    /// Period of ω(t), 4K(k)/r (s); +∞ for a steady spin or on the separatrix.
    pub fn period(&self) -> f64 {
        if self.steady.is_some() || self.rate == 0.0 {
            return f64::INFINITY;
        }
        4.0 * ellip_k(self.m) / self.rate
    }
}

/// Kinetic energy ½ωᵀJω and inertial angular momentum h_n = R(q_nb)·J·ω_b of a body state.
pub fn energy_and_momentum(
    inertia_b: &quatdyn_rot::vector::Mat3<f64>,
    q_nb: &UnitQuaternion<f64>,
    omega_b: &Vec3<f64>,
) -> (f64, Vec3<f64>) {
    let h_b = quatdyn_rot::vector::mat_vec(inertia_b, omega_b);
    (0.5 * dot(omega_b, &h_b), q_nb.rotate_vector(h_b))
}
