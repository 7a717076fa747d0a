//! Euler's equations of rotational motion for a rigid body, and fixed-step RK4 propagation of (q_nb, ω_b), in
//! `no_std` and generic over `f32`/`f64`: the dynamics flight software needs without quatdyn-dyn's integrators.
//!
//! Conventions (CONVENTIONS.md): J_b is the inertia about the CG in body axes (kg·m²), ω_b the body rate relative
//! to the inertial frame n in body axes (rad/s), τ_b the torque about the CG in body axes (N·m), q_nb maps body
//! vectors to n. Euler's equations (seed 001 "Equation for Numerical Solutions"; errata E-13):
//! ω̇_b = J⁻¹(τ_b − ω_b × J ω_b).

use crate::kinematics::qdot_stabilized_sq;
use crate::vector::{cross, det, mat_vec, Mat3, Vec3};
use crate::{Quaternion, Real, RotError};

/// The relative tolerance of [`is_physical`]: 1e-9 of tr(J) in f64, 64ε (7.6e-6) in f32.
#[must_use]
pub fn physical_tolerance<T: Real>() -> T {
    T::c(1e-9).max(T::c(64.0) * T::epsilon())
}

/// Whether a symmetric J (kg·m²) is a body's inertia as far as its principal moments go: each moment at most the
/// sum of the other two, I_a ≤ I_b + I_c, to [`physical_tolerance`] of tr(J). With λ the moments,
/// tr(J)/2·I − J has the eigenvalues (λ_b + λ_c − λ_a)/2, so the test is tr(J)/2·I − J ⪰ 0, made without an
/// eigen-decomposition by Sylvester's criterion for semi-definiteness: every principal minor of
/// A = tr(J)/2·I − J + tol·I is ≥ 0, to rounding (Horn & Johnson, *Matrix Analysis*, 2nd ed., Theorem 7.2.5).
/// Whether J itself is positive (semi-)definite is the caller's other check.
///
/// ```
/// use quatdyn_rot::eom::is_physical;
/// assert!(is_physical(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0]])); // a thin disc: 2 = 1 + 1
/// assert!(!is_physical(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 100.0]]));
/// ```
#[must_use]
pub fn is_physical<T: Real>(j: &[[T; 3]; 3]) -> bool {
    // scaled by the largest entry first, so neither the minors nor their rounding bounds overflow
    let big = j.iter().flatten().fold(T::zero(), |m, v| m.max(v.abs()));
    if big == T::zero() {
        return true; // a point mass about itself: 0 ≤ 0 + 0
    }
    if !big.is_finite() {
        return false;
    }
    let j: [[T; 3]; 3] = j.map(|row| row.map(|v| v / big));
    let s = (j[0][0] + j[1][1] + j[2][2]) * T::c(0.5);
    if s <= T::zero() {
        return false;
    }
    let shift = s * (T::one() + T::c(2.0) * physical_tolerance::<T>());
    let a: [[T; 3]; 3] = core::array::from_fn(|r| {
        core::array::from_fn(|c| if r == c { shift - j[r][c] } else { -(j[r][c] + j[c][r]) * T::c(0.5) })
    });
    // a principal minor of order k may fall below 0 by its rounding, 64ε·s^k: a rod's A has two eigenvalues of
    // order tol, whose product is below the rounding of the 2×2 minors
    let e = T::c(64.0) * T::epsilon();
    let minor = |p: usize, q: usize| a[p][p] * a[q][q] - a[p][q] * a[q][p];
    (0..3).all(|i| a[i][i] >= -e * s)
        && [(0, 1), (0, 2), (1, 2)].iter().all(|&(p, q)| minor(p, q) >= -e * s * s)
        && det(&a) >= -e * s * s * s
}

/// An inertia tensor with its inverse, and for principal axes (a diagonal tensor) the coefficients that make
/// Euler's equations six multiplications (Landau & Lifshitz, *Mechanics*, §36 eq. 36.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<T> {
    j_b: Mat3<T>,
    j_inv_b: Mat3<T>,
    /// 1/J_ii and (J_jj − J_kk)/J_ii, for a diagonal tensor.
    principal: Option<([T; 3], [T; 3])>,
}

impl<T: Real> Inertia<T> {
    /// From J_b (kg·m²): finite, symmetric to 8ε of its largest entry, positive definite (Sylvester's leading
    /// minors) and physical ([`is_physical`]: the triangle inequality of the principal moments). The inverse is the
    /// adjugate over the determinant. [`RotError::BadInertia`] for a tensor that is not a body's,
    /// [`RotError::Overflow`] when the inverse or the principal-axis coefficients overflow.
    ///
    /// ```
    /// use quatdyn_rot::{eom::Inertia, RotError};
    /// // spin about the intermediate axis of diag(1, 2, 3): ω̇_y = (J_z − J_x)/J_y · ω_z ω_x = 1 · 0.1 · 1
    /// let body = Inertia::new([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]]).unwrap();
    /// let wd = body.omega_dot(&[1.0, 0.0, 0.1], &[0.0; 3]);
    /// assert!((wd[1] - 0.1_f64).abs() < 1e-15);
    /// // no body has diag(1, 1, 3): 3 > 1 + 1
    /// let e = Inertia::new([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]]);
    /// assert_eq!(e, Err(RotError::BadInertia));
    /// ```
    pub fn new(j_b: [[T; 3]; 3]) -> Result<Self, RotError> {
        if !j_b.iter().flatten().all(|v| v.is_finite()) {
            return Err(RotError::NonFinite);
        }
        // the checks and the adjugate on J/max|J|, so neither a large nor a tiny tensor under- or overflows in
        // its minors; only the inverse and the coefficients, which are the result, can overflow
        let scale = j_b.iter().flatten().fold(T::zero(), |m, v| m.max(v.abs()));
        if scale == T::zero() {
            return Err(RotError::BadInertia);
        }
        let jn = j_b.map(|row| row.map(|v| v / scale));
        let tol = T::c(8.0) * T::epsilon();
        let asym = [(0, 1), (0, 2), (1, 2)].iter().any(|&(i, k)| (jn[i][k] - jn[k][i]).abs() > tol);
        let minor2 = jn[0][0] * jn[1][1] - jn[0][1] * jn[1][0];
        let d = det(&jn);
        if asym || jn[0][0] <= T::zero() || minor2 <= T::zero() || d <= T::zero() || !is_physical(&jn) {
            return Err(RotError::BadInertia);
        }
        let c = |a: usize, b: usize, e: usize, f: usize| jn[a][b] * jn[e][f] - jn[a][f] * jn[e][b];
        // J⁻¹ = adj(J/s) / (det(J/s)·s), the adjugate being the transposed cofactors
        let adj = [
            [c(1, 1, 2, 2), c(0, 2, 2, 1), c(0, 1, 1, 2)],
            [c(1, 2, 2, 0), c(0, 0, 2, 2), c(0, 2, 1, 0)],
            [c(1, 0, 2, 1), c(0, 1, 2, 0), c(0, 0, 1, 1)],
        ];
        let inv = adj.map(|row| row.map(|v| v / d / scale));
        let body = Self::from_parts(j_b, inv);
        let coefficients = body.principal.is_none_or(|(a, b)| a.iter().chain(&b).all(|v| v.is_finite()));
        if !inv.iter().flatten().all(|v| v.is_finite()) || !coefficients {
            return Err(RotError::Overflow);
        }
        Ok(body)
    }

    /// From J_b and an inverse the caller computed (and checked) itself; derives the principal-axis form.
    #[must_use]
    pub fn from_parts(j_b: [[T; 3]; 3], j_inv_b: [[T; 3]; 3]) -> Self {
        let z = T::zero();
        let diagonal =
            j_b[0][1] == z && j_b[0][2] == z && j_b[1][2] == z && j_b[1][0] == z && j_b[2][0] == z && j_b[2][1] == z;
        let principal = diagonal.then(|| {
            let d = [j_b[0][0], j_b[1][1], j_b[2][2]];
            let one = T::one();
            ([one / d[0], one / d[1], one / d[2]], [(d[1] - d[2]) / d[0], (d[2] - d[0]) / d[1], (d[0] - d[1]) / d[2]])
        });
        Self { j_b: Mat3(j_b), j_inv_b: Mat3(j_inv_b), principal }
    }

    /// The parts [`Inertia::new`] derived, stored by a caller (the C ABI's `QdInertia`) and handed back: no check
    /// and no arithmetic, so a step costs no divisions.
    #[must_use]
    pub fn from_stored(j_b: [[T; 3]; 3], j_inv_b: [[T; 3]; 3], principal: Option<([T; 3], [T; 3])>) -> Self {
        Self { j_b: Mat3(j_b), j_inv_b: Mat3(j_inv_b), principal }
    }

    /// For a diagonal tensor, 1/J_ii and (J_jj − J_kk)/J_ii (i, j, k cyclic).
    #[must_use]
    pub fn principal(&self) -> Option<([T; 3], [T; 3])> {
        self.principal
    }

    #[must_use]
    pub fn j_b(&self) -> Mat3<T> {
        self.j_b
    }

    #[must_use]
    pub fn j_inv_b(&self) -> Mat3<T> {
        self.j_inv_b
    }

    /// ω̇_b = J⁻¹(τ_b − ω_b × J ω_b) (Euler's equations, rad/s²).
    #[inline(always)]
    #[must_use]
    pub fn omega_dot(&self, omega_b: &[T; 3], torque_b: &[T; 3]) -> Vec3<T> {
        if let Some((inv, c)) = &self.principal {
            let [p, q, r] = *omega_b;
            return Vec3([
                c[0] * q * r + inv[0] * torque_b[0],
                c[1] * r * p + inv[1] * torque_b[1],
                c[2] * p * q + inv[2] * torque_b[2],
            ]);
        }
        let h = mat_vec(&self.j_b, omega_b);
        let g = cross(omega_b, &h);
        mat_vec(&self.j_inv_b, &[torque_b[0] - g[0], torque_b[1] - g[1], torque_b[2] - g[2]])
    }

    /// One classical RK4 step of Euler's equations alone, τ_b held constant over `dt` (s).
    #[must_use]
    pub fn rk4_omega_step(&self, omega_b: &[T; 3], torque_b: &[T; 3], dt: T) -> Vec3<T> {
        let half = dt * T::c(0.5);
        let at = |k: &Vec3<T>, h: T| core::array::from_fn(|i| omega_b[i] + k[i] * h);
        let k1 = self.omega_dot(omega_b, torque_b);
        let k2 = self.omega_dot(&at(&k1, half), torque_b);
        let k3 = self.omega_dot(&at(&k2, half), torque_b);
        let k4 = self.omega_dot(&at(&k3, dt), torque_b);
        let s = dt / T::c(6.0);
        Vec3(core::array::from_fn(|i| omega_b[i] + (k1[i] + (k2[i] + k3[i]) * T::c(2.0) + k4[i]) * s))
    }

    /// One classical RK4 step of the coupled attitude state: q̇ = ½ q ⊗ (½k(1 − ‖q‖²), ω_b)
    /// ([`qdot_stabilized_sq`], gain k in 1/s, 0 disables it) and Euler's equations, τ_b held constant.
    ///
    /// ```
    /// use quatdyn_rot::{eom::Inertia, Quaternion};
    /// // a steady spin about a principal axis stays a steady spin: ω unchanged, q turns by ω·dt
    /// let body = Inertia::new([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]]).unwrap();
    /// let (q, w) = body.rk4_step(&Quaternion::one(), &[0.0, 0.0, 2.0], &[0.0; 3], 0.01, 0.0);
    /// assert_eq!(w.0, [0.0, 0.0, 2.0]);
    /// assert!((q.z - 0.01f64.sin()).abs() < 1e-12); // RK4's local error (ω dt/2)⁵/120 = 8e-13
    /// ```
    #[must_use]
    pub fn rk4_step(
        &self,
        q_nb: &Quaternion<T>,
        omega_b: &[T; 3],
        torque_b: &[T; 3],
        dt: T,
        gain: T,
    ) -> (Quaternion<T>, Vec3<T>) {
        let half = dt * T::c(0.5);
        let f = |q: &Quaternion<T>, w: &[T; 3]| (qdot_stabilized_sq(q, w, gain), self.omega_dot(w, torque_b));
        let at = |(dq, dw): &(Quaternion<T>, Vec3<T>), h: T| {
            (*q_nb + *dq * h, core::array::from_fn::<T, 3, _>(|i| omega_b[i] + dw[i] * h))
        };
        let k1 = f(q_nb, omega_b);
        let s2 = at(&k1, half);
        let k2 = f(&s2.0, &s2.1);
        let s3 = at(&k2, half);
        let k3 = f(&s3.0, &s3.1);
        let s4 = at(&k3, dt);
        let k4 = f(&s4.0, &s4.1);
        let s = dt / T::c(6.0);
        let two = T::c(2.0);
        let q = *q_nb + (k1.0 + (k2.0 + k3.0) * two + k4.0) * s;
        let w = Vec3(core::array::from_fn(|i| omega_b[i] + (k1.1[i] + (k2.1[i] + k3.1[i]) * two + k4.1[i]) * s));
        (q, w)
    }
}
