//! The Bingham distribution on unit quaternions (Bingham 1974; Kunze & Schaeben 2004, cited by seed 001):
//! p(q) = exp(qᵀ M Z Mᵀ q) / F(Z), Z = diag(z₁, z₂, z₃, z₄). q and −q have the same density; adding t to every zᵢ
//! multiplies F by eᵗ, so the convention here is z₄ = max zᵢ = 0, the mode the column of M that goes with it.
//!
//! The normalizing constant by a one-dimensional integral (exact, not an approximation): in the coordinates
//! q = (cos φ cos α, cos φ sin α, sin φ cos β, sin φ sin β) of S³ (dS = sin φ cos φ dφ dα dβ) the α and β integrals
//! are Bessel functions (∫₀^{2π} e^{a cos 2α} dα = 2π I₀(a)), and with u = sin²φ
//!
//! ```text
//! F(Z) = 2π² ∫₀¹ e^{m₁ + m₂} I₀(a₁) I₀(a₂) du,   m₁ = (1−u)(z₁+z₂)/2, a₁ = (1−u)(z₁−z₂)/2,
//!                                              m₂ = u(z₃+z₄)/2,     a₂ = u(z₃−z₄)/2,
//! ```
//!
//! with the moments ∂F/∂zᵢ = F·E\[qᵢ²\] from the same integrand (cos²α → (I₀ + I₁)/2, sin²α → (I₀ − I₁)/2).
//! With the z sorted ascending the integrand is e^{(1−u)z₂} times bounded Bessel factors (scaled, I·e^{−|x|}),
//! concentrated at u = 1 on a width 1/|z₂|; the substitution 1 − u = w² makes it smooth there even when z₁ ≪ z₂,
//! and adaptive Gauss–Kronrod (7–15) integrates it to 1e-14 relative.

use crate::error::EstError;

/// e^{−|x|}·I₀(x) and e^{−|x|}·I₁(x): the power series below |x| = 30 (A&S 9.6.10, positive terms), Hankel's
/// asymptotic expansion above (A&S 9.7.1, terms decreasing to ~e^{−2|x|} before they grow).
#[must_use]
pub fn bessel_i01e(x: f64) -> (f64, f64) {
    let ax = x.abs();
    let (i0, i1) = if ax <= 30.0 {
        let y = 0.25 * ax * ax;
        let (mut t0, mut t1) = (1.0, 0.5 * ax);
        let (mut s0, mut s1) = (t0, t1);
        for k in 1..200 {
            let k = k as f64;
            t0 *= y / (k * k);
            t1 *= y / (k * (k + 1.0));
            s0 += t0;
            s1 += t1;
            if t0 < 1e-17 * s0 && t1 < 1e-17 * s1 {
                break;
            }
        }
        let e = (-ax).exp();
        (s0 * e, s1 * e)
    } else {
        // I_ν(x) e^{−x} ≈ (2πx)^{−1/2} Σ (−1)ᵏ (μ − 1)(μ − 9)…(μ − (2k−1)²) / (k! (8x)ᵏ), μ = 4ν²
        let series = |mu: f64| {
            let (mut t, mut s) = (1.0_f64, 1.0_f64);
            for k in 1..60 {
                let kf = k as f64;
                let next = -t * (mu - (2.0 * kf - 1.0).powi(2)) / (kf * 8.0 * ax);
                if next.abs() > t.abs() {
                    break;
                }
                t = next;
                s += t;
                if t.abs() < 1e-17 * s.abs() {
                    break;
                }
            }
            s / (2.0 * core::f64::consts::PI * ax).sqrt()
        };
        (series(0.0), series(4.0))
    };
    (i0, if x < 0.0 { -i1 } else { i1 })
}

/// log F(Z) and E\[qᵢ²\] (i = 1…4, in the order given) for any real zᵢ.
pub fn log_normalizer(z: [f64; 4]) -> Result<(f64, [f64; 4]), EstError> {
    if !z.iter().all(|v| v.is_finite()) {
        return Err(EstError::NonFinite("the Bingham parameters z"));
    }
    let mut order = [0usize, 1, 2, 3];
    order.sort_by(|&i, &j| z[i].total_cmp(&z[j]));
    let top = z[order[3]];
    let s: [f64; 4] = core::array::from_fn(|k| z[order[k]] - top); // ascending, s[3] = 0
                                                                   // integrand in w (1 − u = w², du = 2w dw), every factor scaled: e^{m₁+a₁...} → e^{(1−u)s₂ + u s₄} with s₄ = 0
    let f = |w: f64| -> [f64; 5] {
        let v = w * w;
        let u = 1.0 - v;
        let (a1, a2) = (0.5 * v * (s[0] - s[1]), 0.5 * u * (s[2] - s[3]));
        let (i0a, i1a) = bessel_i01e(a1);
        let (i0b, i1b) = bessel_i01e(a2);
        let g = 2.0 * w * (v * s[1]).exp();
        let base = g * i0a * i0b;
        [
            base,
            g * v * 0.5 * (i0a + i1a) * i0b,
            g * v * 0.5 * (i0a - i1a) * i0b,
            g * u * i0a * 0.5 * (i0b + i1b),
            g * u * i0a * 0.5 * (i0b - i1b),
        ]
    };
    // beyond w² = 50/|s₂| the factor e^{w² s₂} is below e^{−50} of its peak
    let w_max = if s[1] < -50.0 { (50.0 / -s[1]).sqrt() } else { 1.0 };
    let integral = adaptive_gk(&f, 0.0, w_max, 1e-15, 48)?;
    let total = integral[0];
    if !(total.is_finite() && total > 0.0) {
        return Err(EstError::Overflow("the Bingham normalizing constant"));
    }
    let mut moments = [0.0; 4];
    for k in 0..4 {
        moments[order[k]] = integral[k + 1] / total;
    }
    let log_f = (2.0 * core::f64::consts::PI * core::f64::consts::PI).ln() + top + total.ln();
    Ok((log_f, moments))
}

const GK_X: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const GK_WK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
const GK_WG: [f64; 4] =
    [0.129_484_966_168_869_7, 0.279_705_391_489_276_7, 0.381_830_050_505_118_9, 0.417_959_183_673_469_4];

/// ∫ₐᵇ f by adaptive Gauss–Kronrod 7–15 (nodes and weights: Kronrod 1965, as tabulated by Piessens et al. 1983,
/// QUADPACK; K15 exact to degree 22, tested), bisecting a piece while |K15 − G7| of the first component exceeds
/// `rel` of the whole interval's estimate.
pub fn adaptive_gk<const N: usize>(
    f: &impl Fn(f64) -> [f64; N],
    a: f64,
    b: f64,
    rel: f64,
    depth: u32,
) -> Result<[f64; N], EstError> {
    let rule = |a: f64, b: f64| {
        let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
        let mut k = [0.0; N];
        let mut g = [0.0; N];
        for i in 0..8 {
            let pts: &[f64] = if GK_X[i] == 0.0 { &[0.0] } else { &[-1.0, 1.0] };
            for &sgn in pts {
                let y = f(c + sgn * h * GK_X[i]);
                for n in 0..N {
                    k[n] += GK_WK[i] * y[n];
                    if i % 2 == 1 {
                        g[n] += GK_WG[i / 2] * y[n];
                    }
                }
            }
        }
        for n in 0..N {
            k[n] *= h;
            g[n] *= h;
        }
        (k, (k[0] - g[0]).abs())
    };
    let mut stack = vec![(a, b, depth)];
    let mut total = [0.0; N];
    let (whole, _) = rule(a, b);
    let scale = whole[0].abs();
    while let Some((a, b, d)) = stack.pop() {
        let (k, err) = rule(a, b);
        if err <= rel * scale || d == 0 {
            for n in 0..N {
                total[n] += k[n];
            }
        } else {
            let m = 0.5 * (a + b);
            stack.push((a, m, d - 1));
            stack.push((m, b, d - 1));
        }
    }
    if total.iter().all(|v| v.is_finite()) {
        Ok(total)
    } else {
        Err(EstError::Overflow("the Bingham integral"))
    }
}

/// A scatter eigenvalue at or below this (rounding of E[q qᵀ] in f64) has no finite maximum-likelihood z.
const ZERO_SCATTER: f64 = 1e-15;

/// The maximum-likelihood z (sorted as the eigenvalues `s` of the scatter matrix E[q qᵀ], with z = 0 for the
/// largest) solving E_z\[qᵢ²\] = sᵢ (Bingham 1974), by Newton in log(−zᵢ) from the concentrated limit zᵢ ≈ −1/(2sᵢ),
/// the Jacobian by central differences of the exact moments. `s` must be non-negative and sum to 1; an eigenvalue ≤ 1e-15 (zero scatter) is [`EstError::Degenerate`].
pub fn fit_z(s: [f64; 4]) -> Result<[f64; 4], EstError> {
    if !s.iter().all(|v| v.is_finite() && *v >= 0.0) || (s.iter().sum::<f64>() - 1.0).abs() > 1e-9 {
        return Err(EstError::BadParameter("scatter eigenvalues must be non-negative and sum to 1"));
    }
    let mut order = [0usize, 1, 2, 3];
    order.sort_by(|&i, &j| s[i].total_cmp(&s[j]));
    let top = order[3];
    let free: [usize; 3] = [order[0], order[1], order[2]];
    // z ≈ −1/(2s) in the concentrated limit: a scatter at rounding level has no finite concentration
    if s[free[0]] <= ZERO_SCATTER {
        return Err(EstError::Degenerate(
            "the samples have (near) zero scatter about some axis (all alike, or on a great circle): the Bingham \
             concentration is unbounded",
        ));
    }
    let mut eta = [0.0; 3];
    for k in 0..3 {
        eta[k] = (1.0 / (2.0 * s[free[k]])).max(1e-6).ln();
    }
    let moments = |eta: &[f64; 3]| -> Result<[f64; 3], EstError> {
        let mut z = [0.0; 4];
        for k in 0..3 {
            z[free[k]] = -eta[k].exp();
        }
        z[top] = 0.0;
        let (_, m) = log_normalizer(z)?;
        Ok([m[free[0]], m[free[1]], m[free[2]]])
    };
    for _ in 0..100 {
        let m = moments(&eta)?;
        let r: [f64; 3] = core::array::from_fn(|k| m[k] - s[free[k]]);
        if r.iter().all(|v| v.abs() <= 1e-12 * s[free[0]].max(1e-300) + 1e-15) {
            break;
        }
        let mut jac = nalgebra::Matrix3::<f64>::zeros();
        for j in 0..3 {
            let h = 1e-5;
            let (mut ep, mut em) = (eta, eta);
            ep[j] += h;
            em[j] -= h;
            let (mp, mm) = (moments(&ep)?, moments(&em)?);
            for i in 0..3 {
                jac[(i, j)] = (mp[i] - mm[i]) / (2.0 * h);
            }
        }
        let step = jac
            .lu()
            .solve(&nalgebra::Vector3::from(quatdyn_rot::Vec3(r)))
            .ok_or(EstError::Degenerate("the Bingham fit's Jacobian is singular (a near-uniform sample?)"))?;
        let mut damp = 1.0;
        for k in 0..3 {
            damp = f64::min(damp, 2.0 / step[k].abs().max(1e-300));
        }
        for k in 0..3 {
            eta[k] -= damp.min(1.0) * step[k];
            eta[k] = eta[k].clamp(-30.0, 40.0);
        }
    }
    let mut z = [0.0; 4];
    for k in 0..3 {
        z[free[k]] = -eta[k].exp();
    }
    Ok(z)
}
