//! Coning algorithms under classical coning against Ignagni's closed-form drift (Ignagni 1990, "Optimal
//! strapdown attitude integration algorithms", JGCD 13(2), Table 2): a body whose attitude is
//! q(t) = (cos(a/2), 0, sin(a/2) cos Ωt, sin(a/2) sin Ωt) turns at ω_b = (−Ω(1 − cos a), −Ω sin a sin Ωt,
//! Ω sin a cos Ωt), whose exact increments are integrated here in closed form. The N-sample algorithm over an
//! update h drifts about the cone axis at a²Ω(Ωh)⁴/960 (N = 2), a²Ω(Ωh)⁶/204120 (N = 3) and a²Ω(Ωh)⁸/82575360
//! (N = 4, the series of docs/navigation.md; too small here to separate from the a⁴ terms, so only ordered).

use quatdyn_nav::increments::{coning_correction, rotation_vector, Coning};
use quatdyn_rot::{Quaternion, UnitQuaternion};

const A: f64 = 0.005; // half-cone angle, rad: small, so that the a⁴ terms beyond Ignagni's a² stay below 0.1 %
const OMEGA: f64 = 4.0 * core::f64::consts::PI; // coning frequency, rad/s

fn truth(t: f64) -> UnitQuaternion<f64> {
    let (c, s) = ((A / 2.0).cos(), (A / 2.0).sin());
    UnitQuaternion::new_normalize(Quaternion::new(c, 0.0, s * (OMEGA * t).cos(), s * (OMEGA * t).sin())).unwrap()
}

fn increment(t1: f64, t2: f64) -> [f64; 3] {
    let sa = A.sin();
    [
        -OMEGA * (1.0 - A.cos()) * (t2 - t1),
        sa * ((OMEGA * t2).cos() - (OMEGA * t1).cos()),
        sa * ((OMEGA * t2).sin() - (OMEGA * t1).sin()),
    ]
}

/// The drift rate (rad/s) of the `n`-sample algorithm with `m` updates per coning cycle, over 200 cycles.
fn drift(n: usize, m: usize) -> f64 {
    let h = core::f64::consts::TAU / OMEGA / m as f64;
    let cycles = 200;
    let mut q = truth(0.0);
    let mut k = 0usize;
    for _ in 0..cycles * m {
        let d: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let t1 = k as f64 * h + i as f64 * h / n as f64;
                increment(t1, t1 + h / n as f64)
            })
            .collect();
        q = (q * UnitQuaternion::exp_map(&rotation_vector(Coning::Samples(n), &d, None))).renormalized();
        k += 1;
    }
    let t = k as f64 * h;
    truth(t).angle_to(&q) / t
}

fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = (xs.iter().map(|x| x.ln()).collect(), ys.iter().map(|y| y.ln()).collect());
    let (mx, my) = (lx.iter().sum::<f64>() / lx.len() as f64, ly.iter().sum::<f64>() / ly.len() as f64);
    let num: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    num / lx.iter().map(|x| (x - mx) * (x - mx)).sum::<f64>()
}

fn check(n: usize, ms: &[usize], ignagni: impl Fn(f64) -> f64, expected_slope: f64) {
    let mut hs = vec![];
    let mut ds = vec![];
    for &m in ms {
        let h = core::f64::consts::TAU / OMEGA / m as f64;
        let (d, want) = (drift(n, m), ignagni(OMEGA * h));
        println!("N = {n}, Ωh = {:.3}: drift {d:.4e} rad/s, Ignagni {want:.4e}, ratio {:.4}", OMEGA * h, d / want);
        assert!((d / want - 1.0).abs() < 0.05, "N = {n}, Ωh = {}: {d:e} against {want:e}", OMEGA * h);
        hs.push(h);
        ds.push(d);
    }
    let s = slope(&hs, &ds);
    println!("N = {n}: slope {s:.3}");
    assert!((s - expected_slope).abs() < 0.1, "N = {n}: slope {s}");
}

#[test]
fn two_sample_drift_is_ignagnis_with_slope_four() {
    check(2, &[32, 24, 16], |x| A * A * OMEGA * x.powi(4) / 960.0, 4.0);
}

#[test]
fn three_sample_drift_is_ignagnis_with_slope_six() {
    check(3, &[14, 10, 8], |x| A * A * OMEGA * x.powi(6) / 204_120.0, 6.0);
}

#[test]
fn four_samples_drift_far_less_than_three() {
    // its a²Ω(Ωh)⁸/82575360 is ~1e-12 rad/s here, where the a⁴ terms and rounding are of its size: only the order
    // of the improvement is asserted
    assert!(drift(4, 8) < drift(3, 8) / 100.0);
}

#[test]
fn millers_three_sample_coefficients_drift_as_the_fourth_power() {
    // Miller (1983): δφ = (33/80) Δθ₁ × Δθ₃ + (57/80) Δθ₂ × (Δθ₃ − Δθ₁); it meets the u³ condition of
    // docs/navigation.md only, so its drift falls as (Ωh)⁴ like the 2-sample algorithm's, not as (Ωh)⁶
    let miller = |m: usize| {
        let h = core::f64::consts::TAU / OMEGA / m as f64;
        let mut q = truth(0.0);
        for k in 0..200 * m {
            let d: Vec<[f64; 3]> = (0..3)
                .map(|i| increment(k as f64 * h + i as f64 * h / 3.0, k as f64 * h + (i + 1) as f64 * h / 3.0))
                .collect();
            let c13 = quatdyn_rot::vector::cross(&d[0], &d[2]);
            let d31 = [d[2][0] - d[0][0], d[2][1] - d[0][1], d[2][2] - d[0][2]];
            let c2 = quatdyn_rot::vector::cross(&d[1], &d31);
            let phi: [f64; 3] =
                core::array::from_fn(|i| d[0][i] + d[1][i] + d[2][i] + 33.0 / 80.0 * c13[i] + 57.0 / 80.0 * c2[i]);
            q = (q * UnitQuaternion::exp_map(&phi)).renormalized();
        }
        let t = (200 * m) as f64 * h;
        truth(t).angle_to(&q) / t
    };
    let (m1, m2) = (miller(14), miller(10));
    let s = (m2 / m1).ln() / (14.0f64 / 10.0).ln();
    println!("Miller: slope {s:.3}, {:.0}× Ignagni's 3-sample at Ωh = 0.449", m1 / drift(3, 14));
    assert!((s - 4.0).abs() < 0.1 && m1 > 50.0 * drift(3, 14));
}

#[test]
fn the_truth_is_the_integral_of_the_rate() {
    // q(t+δ) = q(t) ⊗ exp(Δθ) for a short δ: the closed forms above describe one motion
    let (t, d) = (0.3, 1e-6);
    let q = truth(t) * UnitQuaternion::exp_map(&increment(t, t + d));
    assert!(q.angle_to(&truth(t + d)) < 1e-12);
}

#[test]
fn one_sample_has_no_coning_term_and_the_previous_sample_form_has_a_twelfth() {
    let (a, b): ([f64; 3], [f64; 3]) = ([0.01, 0.0, 0.0], [0.0, 0.02, 0.0]);
    assert_eq!(coning_correction(Coning::Samples(1), &[a], None), [0.0; 3]);
    let c = coning_correction(Coning::PreviousSample, &[b], Some(&a));
    assert!((c[2] - 0.01 * 0.02 / 12.0).abs() < 1e-20);
}
