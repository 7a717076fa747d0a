//! The IMU's increments over one attitude update turned into the update's rotation vector φ and its velocity
//! increment in the body axes at the update's start.
//!
//! A gyro triad integrates ω_ib_b into Δθ_i = ∫ ω_ib_b dt and an accelerometer triad f_b into Δv_i = ∫ f_b dt
//! over each sample i = 1…N of an update [t_(k−1), t_k], in the body axes of the moment (the axes turn during
//! the update). With α = ΣΔθ_i and υ = ΣΔv_i:
//! - coning: φ = α + δφ, δφ = Σ_(i<j) k_ij Δθ_i × Δθ_j (Savage 2007, eq. 7.1.1.1.1-12; Ignagni 1990, the
//!   coefficients k_ij of [`coefficients`]), and the previous-sample form δφ = (1/12) Δθ_prev × Δθ (Savage
//!   eq. 7.1.1.1.1-28);
//! - sculling, the same coefficients by Ignagni's duality (1998): δυ = Σ_(i<j) k_ij (Δθ_i × Δv_j + Δv_i × Δθ_j);
//! - rotation compensation, υ turned back to the start axes: second order ½ φ × υ (Savage eq. 7.2.2.2-22), or
//!   exact for a rate constant over the update, Δv_(b,k−1) = J_l(φ)·υ, the left Jacobian of SO(3)
//!   (∫₀¹ exp(sφ×) ds, Solà et al. 2018 eq. 145).
//!
//! ```
//! use quatdyn_nav::increments::{coning_correction, Coning};
//! // a constant rate about one axis has no coning: the correction vanishes
//! let d = [[0.0, 0.0, 0.01f64]; 2];
//! assert_eq!(coning_correction(Coning::Samples(2), &d, None), [0.0; 3]);
//! ```

use quatdyn_rot::lie::left_jacobian;
use quatdyn_rot::vector::{cross, Vec3};
use quatdyn_rot::Real;

/// One IMU sample: the integrated rate and specific force over its interval, body axes (rad, m/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Increment<T> {
    pub delta_theta_b: [T; 3],
    pub delta_v_b: [T; 3],
}

/// How many samples make one attitude update, and the coning/sculling terms between them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coning {
    /// N = 1–4 samples per update with the N-sample algorithm (N = 1: no coning term).
    Samples(usize),
    /// One sample per update, corrected with the previous update's sample.
    PreviousSample,
}

impl Coning {
    /// Samples per update.
    #[must_use]
    pub fn samples(&self) -> usize {
        match self {
            Coning::Samples(n) => *n,
            Coning::PreviousSample => 1,
        }
    }
}

/// k_ij of the N-sample algorithm for i < j (0-based), Ignagni (1990), the optimized algorithms whose drift
/// under classical coning is a²Ω(Ωh)^(2N)/c: N = 2: k = 2/3 (c = 960); N = 3: k₁₂ = k₂₃ = 27/40, k₁₃ = 9/20
/// (c = 204120); N = 4: k₁₂ = k₂₃ = k₃₄ = 214/315, k₁₃ = k₂₄ = 46/105, k₁₄ = 54/105 (c = 82575360). Under classical
/// coning only the sums over equal separations matter; they are the unique ones cancelling the error through
/// (Ωh)^(2N−1) (derived in docs/navigation.md). Miller's (1983) 3-sample 57/80, 33/80 cancels it only through
/// (Ωh)³ and drifts as (Ωh)⁴. N = 1: none.
#[must_use]
pub fn coefficients<T: Real>(n: usize) -> [[T; 4]; 4] {
    let mut k = [[T::zero(); 4]; 4];
    let c = |v: f64| T::c(v);
    match n {
        2 => k[0][1] = c(2.0 / 3.0),
        3 => {
            k[0][1] = c(27.0 / 40.0);
            k[1][2] = c(27.0 / 40.0);
            k[0][2] = c(9.0 / 20.0);
        }
        4 => {
            for (i, j) in [(0, 1), (1, 2), (2, 3)] {
                k[i][j] = c(214.0 / 315.0);
            }
            k[0][2] = c(46.0 / 105.0);
            k[1][3] = c(46.0 / 105.0);
            k[0][3] = c(54.0 / 105.0);
        }
        _ => {}
    }
    k
}

fn pairwise<T: Real>(coning: Coning, a: &[[T; 3]], b: &[[T; 3]], prev: Option<(&[T; 3], &[T; 3])>) -> [T; 3] {
    let mut s = [T::zero(); 3];
    let mut add = |u: [T; 3], w: T| {
        for i in 0..3 {
            s[i] = s[i] + w * u[i];
        }
    };
    match coning {
        Coning::PreviousSample => {
            if let Some((pa, pb)) = prev {
                let w = T::one() / T::c(12.0);
                add(cross(pa, &b[0]).0, w);
                if !core::ptr::eq(a, b) {
                    add(cross(pb, &a[0]).0, w);
                }
            }
        }
        Coning::Samples(n) => {
            let k = coefficients::<T>(n);
            for i in 0..n {
                for j in i + 1..n {
                    add(cross(&a[i], &b[j]).0, k[i][j]);
                    if !core::ptr::eq(a, b) {
                        add(cross(&a[j], &b[i]).0, -k[i][j]);
                    }
                }
            }
        }
    }
    s
}

/// δφ, the coning term of an update from its samples' Δθ (and the previous update's last Δθ for
/// [`Coning::PreviousSample`]).
#[must_use]
pub fn coning_correction<T: Real>(coning: Coning, dtheta: &[[T; 3]], prev: Option<&[T; 3]>) -> [T; 3] {
    pairwise(coning, dtheta, dtheta, prev.map(|p| (p, p)))
}

/// δυ, the sculling term: Σ k_ij (Δθ_i × Δv_j + Δv_i × Δθ_j), the coning coefficients (Ignagni 1998).
#[must_use]
pub fn sculling_correction<T: Real>(
    coning: Coning,
    dtheta: &[[T; 3]],
    dv: &[[T; 3]],
    prev: Option<(&[T; 3], &[T; 3])>,
) -> [T; 3] {
    // Δθ_i × Δv_j − Δθ_j × Δv_i = Δθ_i × Δv_j + Δv_i × Δθ_j
    pairwise(coning, dtheta, dv, prev)
}

/// An update's rotation vector φ = ΣΔθ + δφ (the body's turn from b(k−1) to b(k)).
#[must_use]
pub fn rotation_vector<T: Real>(coning: Coning, dtheta: &[[T; 3]], prev: Option<&[T; 3]>) -> [T; 3] {
    let d = coning_correction(coning, dtheta, prev);
    let mut phi = d;
    for s in dtheta {
        for i in 0..3 {
            phi[i] = phi[i] + s[i];
        }
    }
    phi
}

/// The velocity increment in the axes at the update's start: υ rotation-compensated (exactly, J_l(φ)·υ, or to
/// second order, υ + ½ φ × υ) plus the sculling term `scul`.
#[must_use]
pub fn compensated_velocity<T: Real>(phi: &[T; 3], upsilon: &[T; 3], scul: &[T; 3], exact: bool) -> [T; 3] {
    let rot: Vec3<T> = if exact {
        left_jacobian(phi) * Vec3::from(*upsilon)
    } else {
        Vec3::from(*upsilon) + cross(phi, upsilon) * T::c(0.5)
    };
    [rot[0] + scul[0], rot[1] + scul[1], rot[2] + scul[2]]
}
