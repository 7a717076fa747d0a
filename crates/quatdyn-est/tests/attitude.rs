//! Attitude determination and the MEKF against oracles that do not share their code: the exact attitude for
//! noiseless vectors, Monte Carlo consistency against χ² bands (the covariance claims checked by sampling),
//! and Van Loan's matrix exponential (quatdyn-est's `van_loan`, nalgebra's expm) for the closed-form Φ and Q.

use nalgebra::{DMatrix, Matrix3, Vector3};
use quatdyn_est::attitude::mekf::{transition, GyroNoise, Mekf};
use quatdyn_est::attitude::wahba::{solve, Solver};
use quatdyn_est::consistency::average_bounds;
use quatdyn_est::models::van_loan;
use quatdyn_est::EstError;
use quatdyn_rot::{Quaternion, UnitQuaternion};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

const SOLVERS: [Solver; 5] = [Solver::Triad, Solver::Davenport, Solver::Quest, Solver::Foam, Solver::Svd];

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

fn random_unit(rng: &mut ChaCha8Rng) -> [f64; 3] {
    let v = Vector3::new(normal(rng), normal(rng), normal(rng)).normalize();
    [v[0], v[1], v[2]]
}

fn random_q(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(Quaternion::new(normal(rng), normal(rng), normal(rng), normal(rng))).unwrap()
}

/// A body measurement of `r` under the QUEST model: noise σ per axis perpendicular to the true direction.
fn measure(q_nb: &UnitQuaternion<f64>, r: &[f64; 3], sigma: f64, rng: &mut ChaCha8Rng) -> [f64; 3] {
    let b = Vector3::from(q_nb.transform_frame(*r).0);
    let n = Vector3::new(normal(rng), normal(rng), normal(rng)) * sigma;
    let m = (b + n - n.dot(&b) * b).normalize();
    [m[0], m[1], m[2]]
}

/// δθ_b = Log(q_est* ⊗ q_true), the conventions' error.
fn error_b(q_est: &UnitQuaternion<f64>, q_true: &UnitQuaternion<f64>) -> Vector3<f64> {
    Vector3::from(q_est.rotation_to(q_true).to_rotation_vector().0)
}

fn nees3(e: &Vector3<f64>, p: &[[f64; 3]; 3]) -> f64 {
    let p = Matrix3::from_fn(|i, j| p[i][j]);
    e.dot(&(p.try_inverse().unwrap() * e))
}

#[test]
fn noiseless_vectors_give_the_exact_attitude_for_every_solver_near_and_at_180_degrees() {
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    let mut qs: Vec<UnitQuaternion<f64>> = (0..300).map(|_| random_q(&mut rng)).collect();
    // half turns and near half turns, where QUEST needs its sequential rotation
    for axis in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 2.0, -3.0]] {
        for angle in [std::f64::consts::PI, std::f64::consts::PI - 1e-9, std::f64::consts::PI - 1e-4, 3.0] {
            qs.push(UnitQuaternion::from_axis_angle(axis, angle).unwrap());
        }
    }
    qs.push(UnitQuaternion::identity());
    for q in &qs {
        let n = 2 + rng.random_range(0..4);
        let reference: Vec<[f64; 3]> = (0..n).map(|_| random_unit(&mut rng)).collect();
        let body: Vec<[f64; 3]> = reference.iter().map(|r| q.transform_frame(*r).0).collect();
        let weights: Vec<f64> = (0..n).map(|i| 1e6 * (1.0 + i as f64)).collect();
        for solver in SOLVERS {
            if solver == Solver::Triad && n != 2 {
                continue;
            }
            let s = solve(solver, &body, &reference, &weights).unwrap();
            let err = s.q_nb.angle_to(q);
            assert!(err < 1e-12, "{solver:?}: {err:e} rad from the exact attitude {:?}", q.to_array());
            assert!(s.loss < 1e-16, "{solver:?}: loss {}", s.loss);
        }
    }
}

#[test]
fn noisy_errors_are_consistent_with_the_returned_covariance_and_the_loss_is_chi2() {
    // 1000 trials per solver: the average NEES of δθ_b inside the 99 % band of χ²(3·1000)/1000, and 2L inside
    // the band of χ²((2n − 3)·1000)/1000 (Shuster 1989: 2L is χ² with 2n − 3 degrees of freedom)
    let trials = 1000;
    for solver in SOLVERS {
        let mut rng = ChaCha8Rng::seed_from_u64(1900 + solver as u64);
        let n = if solver == Solver::Triad { 2 } else { 4 };
        let (mut nees, mut loss2) = (0.0, 0.0);
        for _ in 0..trials {
            let q = random_q(&mut rng);
            let sigmas: Vec<f64> = (0..n).map(|i| 1e-3 * (1.0 + 2.0 * i as f64)).collect();
            let reference: Vec<[f64; 3]> = (0..n).map(|_| random_unit(&mut rng)).collect();
            let body: Vec<[f64; 3]> = (0..n).map(|i| measure(&q, &reference[i], sigmas[i], &mut rng)).collect();
            let weights: Vec<f64> = sigmas.iter().map(|s| 1.0 / (s * s)).collect();
            let s = solve(solver, &body, &reference, &weights).unwrap();
            nees += nees3(&error_b(&s.q_nb, &q), &s.covariance) / trials as f64;
            loss2 += 2.0 * s.loss / trials as f64;
        }
        let (lo, hi) = average_bounds(3, trials, 0.99);
        assert!(lo < nees && nees < hi, "{solver:?}: average NEES {nees} outside [{lo}, {hi}]");
        // TRIAD does not minimize L, so only the optimal solvers' loss is χ²
        let (lo, hi) = average_bounds(2 * n - 3, trials, 0.99);
        assert!(
            solver == Solver::Triad || (lo < loss2 && loss2 < hi),
            "{solver:?}: average 2L {loss2} outside [{lo}, {hi}]"
        );
    }
}

#[test]
fn triad_takes_the_more_accurate_vector_as_primary() {
    // the primary is matched exactly: with noise only on the less accurate vector the answer must map the
    // accurate one exactly, whichever order they come in
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let q = random_q(&mut rng);
    let r = [random_unit(&mut rng), random_unit(&mut rng)];
    let accurate = q.transform_frame(r[0]).0;
    let noisy = measure(&q, &r[1], 1e-2, &mut rng);
    for (body, reference, w) in
        [([accurate, noisy], [r[0], r[1]], [1e8, 1e4]), ([noisy, accurate], [r[1], r[0]], [1e4, 1e8])]
    {
        let s = solve(Solver::Triad, &body, &reference, &w).unwrap();
        let mapped = s.q_nb.transform_frame(r[0]).0;
        let d = (Vector3::from(mapped) - Vector3::from(accurate)).norm();
        assert!(d < 1e-14, "primary off by {d:e}");
    }
}

#[test]
fn degenerate_and_bad_input_are_errors() {
    let x = [1.0, 0.0, 0.0];
    let y = [0.0, 1.0, 0.0];
    for solver in SOLVERS {
        assert!(matches!(solve(solver, &[x], &[x], &[1.0]), Err(EstError::Degenerate(_))), "{solver:?}: one pair");
        assert!(matches!(solve(solver, &[x, x], &[y, y], &[1.0, 1.0]), Err(EstError::Degenerate(_))), "parallel");
        assert!(matches!(
            solve(solver, &[x, [-1.0, 0.0, 0.0]], &[y, [0.0, -1.0, 0.0]], &[1.0, 1.0]),
            Err(EstError::Degenerate(_))
        ));
        assert!(matches!(solve(solver, &[x, y], &[x, y], &[1.0, 0.0]), Err(EstError::Value(_))), "zero weight");
        assert!(matches!(solve(solver, &[x, y], &[x, y], &[1.0, -1.0]), Err(EstError::Value(_))));
        assert!(matches!(solve(solver, &[x, y], &[x, y], &[1.0, f64::NAN]), Err(EstError::Value(_))));
        assert!(matches!(solve(solver, &[x, [0.0, f64::NAN, 0.0]], &[x, y], &[1.0, 1.0]), Err(EstError::Value(_))));
        assert!(
            matches!(solve(solver, &[x, [0.0, 2.0, 0.0]], &[x, y], &[1.0, 1.0]), Err(EstError::Value(_))),
            "non-unit"
        );
        assert!(matches!(solve(solver, &[x, [0.0, 0.0, 0.0]], &[x, y], &[1.0, 1.0]), Err(EstError::Value(_))), "zero");
        assert!(matches!(solve(solver, &[x, y], &[x], &[1.0, 1.0]), Err(EstError::Shape(_))), "counts");
        // value errors say what is wrong with the value, in %g, and not "shape mismatch"
        let msg = |r: Result<_, EstError>| r.map(|_| ()).unwrap_err().to_string();
        assert_eq!(
            msg(solve(solver, &[x, [0.0, 2.0, 0.0]], &[x, y], &[1.0, 1.0])),
            "body vector 1 has norm 2; unit vectors expected (normalize them)"
        );
        assert_eq!(
            msg(solve(solver, &[x, y], &[x, y], &[1.0, -2.5e-7])),
            "weight 1 is -2.5e-07; weights must be positive and finite (1/σ²)"
        );
        assert_eq!(msg(solve(solver, &[], &[], &[])), "no vector pairs: Wahba's problem needs at least two");
    }
    let z = [0.0, 0.0, 1.0];
    assert!(matches!(solve(Solver::Triad, &[x, y, z], &[x, y, z], &[1.0; 3]), Err(EstError::Shape(_))));
}

fn van_loan_blocks(omega: &Vector3<f64>, dt: f64, g: &GyroNoise) -> (DMatrix<f64>, DMatrix<f64>) {
    // F = [[−[ω×], −I], [0, 0]], G = [[−I, 0], [0, I]], Q_c = diag(σ_v² I, σ_u² I)
    let mut f = DMatrix::<f64>::zeros(6, 6);
    let w = Matrix3::new(0.0, -omega[2], omega[1], omega[2], 0.0, -omega[0], -omega[1], omega[0], 0.0);
    for i in 0..3 {
        for j in 0..3 {
            f[(i, j)] = -w[(i, j)];
        }
        f[(i, i + 3)] = -1.0;
    }
    let mut gm = DMatrix::<f64>::identity(6, 6);
    for i in 0..3 {
        gm[(i, i)] = -1.0;
    }
    let mut qc = DMatrix::<f64>::zeros(6, 6);
    for i in 0..3 {
        qc[(i, i)] = g.sigma_v * g.sigma_v;
        qc[(i + 3, i + 3)] = g.sigma_u * g.sigma_u;
    }
    van_loan(&f, &gm, &qc, dt).unwrap()
}

#[test]
fn closed_form_transition_and_process_noise_match_van_loan() {
    let g = GyroNoise::new(3e-4, 2e-6).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut cases =
        vec![(Vector3::zeros(), 0.1), (Vector3::new(1e-9, 0.0, 0.0), 1.0), (Vector3::new(0.0, 0.0, 0.3), 0.1)];
    for _ in 0..40 {
        let scale = [1e-4, 1e-2, 0.1, 1.0, 5.0][rng.random_range(0..5)];
        let w = Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng)) * scale;
        cases.push((w, [0.01, 0.1, 1.0][rng.random_range(0..3)]));
    }
    for (w, dt) in cases {
        let (phi, q) = transition(&w, dt, &g);
        let (phi_v, q_v) = van_loan_blocks(&w, dt, &g);
        for i in 0..6 {
            for j in 0..6 {
                assert!((phi[(i, j)] - phi_v[(i, j)]).abs() < 1e-12 * dt.max(1.0), "Φ[{i}{j}] ω={w:?} dt={dt}");
                let scale = q_v[(i, i)].abs().max(q_v[(j, j)].abs());
                assert!(
                    (q[(i, j)] - q_v[(i, j)]).abs() <= 1e-9 * scale,
                    "Q[{i}{j}] {} vs {} ω={w:?} dt={dt}",
                    q[(i, j)],
                    q_v[(i, j)]
                );
            }
        }
    }
}

fn p0(sig_att: f64, sig_bias: f64) -> [[f64; 6]; 6] {
    let mut p = [[0.0; 6]; 6];
    for i in 0..3 {
        p[i][i] = sig_att * sig_att;
        p[i + 3][i + 3] = sig_bias * sig_bias;
    }
    p
}

#[test]
fn mekf_converges_on_a_tumbling_body_and_estimates_the_bias() {
    // truth: constant body rate, gyro bias 0.1 °/s per axis; star tracker at 1 Hz (10 arcsec), gyro at 10 Hz
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let g = GyroNoise::new(1e-5, 1e-8).unwrap();
    let (dt, st_sigma): (f64, f64) = (0.1, 10.0 / 206_264.8);
    let bias = Vector3::new(1.0, -1.0, 0.5) * 0.1_f64.to_radians();
    let omega = [0.01, -0.02, 0.015];
    let mut q_true = random_q(&mut rng);
    let mut f =
        Mekf::new(q_true * UnitQuaternion::exp_map(&[0.05, -0.03, 0.04]), [0.0; 3], p0(0.1, 0.2_f64.to_radians()), g)
            .unwrap();
    let cov = [[st_sigma * st_sigma, 0.0, 0.0], [0.0, st_sigma * st_sigma, 0.0], [0.0, 0.0, st_sigma * st_sigma]];
    for k in 0..6000 {
        if k % 10 == 0 {
            let v = [normal(&mut rng) * st_sigma, normal(&mut rng) * st_sigma, normal(&mut rng) * st_sigma];
            f.update_quaternion(q_true * UnitQuaternion::exp_map(&v), cov).unwrap();
        }
        let meas =
            [omega[0] + bias[0] + normal(&mut rng) * g.sigma_v / dt.sqrt(), omega[1] + bias[1], omega[2] + bias[2]];
        f.propagate(meas, dt).unwrap();
        q_true = quatdyn_rot::kinematics::step_constant_rate(&q_true, &omega, dt);
    }
    let err = error_b(&f.q_nb(), &q_true).norm();
    assert!(err < 5.0 * st_sigma, "attitude error {err:e} rad");
    let b = Vector3::from(f.bias_b());
    assert!((b - bias).norm() < 1e-5, "bias {b:?} vs {bias:?}");
}

#[test]
fn mekf_refuses_bad_input_and_keeps_its_state() {
    let g = GyroNoise::new(1e-5, 1e-8).unwrap();
    assert!(GyroNoise::new(-1.0, 0.0).is_err() && GyroNoise::new(0.0, f64::NAN).is_err());
    let mut bad = p0(0.1, 0.01);
    bad[0][0] = -1.0;
    assert!(matches!(Mekf::new(UnitQuaternion::identity(), [0.0; 3], bad, g), Err(EstError::NotPositiveDefinite(_))));
    let mut asym = p0(0.1, 0.01);
    asym[0][1] = 1e-3;
    assert!(Mekf::new(UnitQuaternion::identity(), [0.0; 3], asym, g).is_err());
    let mut f = Mekf::new(UnitQuaternion::identity(), [0.0; 3], p0(0.1, 0.01), g).unwrap();
    let before = f.covariance();
    assert!(f.propagate([0.0; 3], 0.0).is_err());
    assert!(f.propagate([0.0; 3], -1.0).is_err());
    assert!(f.propagate([f64::NAN, 0.0, 0.0], 0.1).is_err());
    assert!(f.update_vector([1.0, 0.0, 0.0], [2.0, 0.0, 0.0], 1e-3).is_err());
    assert!(f.update_vector([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 1e-3).is_err());
    assert!(f.update_vector([1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0).is_err());
    assert!(f.update_vector([1.0, 0.0, 0.0], [1.0, 0.0, 0.0], -1.0).is_err());
    assert!(f
        .update_quaternion(UnitQuaternion::identity(), [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
        .is_err());
    assert_eq!(f.covariance(), before);
    assert_eq!(f.q_nb().to_array(), [1.0, 0.0, 0.0, 0.0]);
}

#[test]
#[allow(clippy::excessive_precision)] // the reference digits as mpmath printed them
fn scaled_bessel_functions_match_mpmath_to_2e_15() {
    use quatdyn_est::attitude::bingham::bessel_i01e;
    // e^{−|x|}·I₀(x), e^{−|x|}·I₁(x) in 40-digit mpmath (besseli), on both sides of the series/asymptotic switch
    let table = [
        (0.0, 1.0, 0.0),
        (0.001, 0.99900074958351556, 0.00049950031235422134),
        (1.0, 0.46575960759364044, 0.20791041534970845),
        (10.0, 0.12783333716342861, 0.12126268138445552),
        (29.9, 0.073269219046001906, 0.072033374911868786),
        (30.1, 0.073023294131060944, 0.071799854351014335),
        (50.0, 0.056561626647454193, 0.0559931238928954),
        (700.0, 0.015081295651531358, 0.015070519444716847),
        (1e5, 0.0012615678379767768, 0.0012615615301218171),
        (-3.0, 0.2430003541618254, -0.19682671329730085),
    ];
    for (x, i0, i1) in table {
        let (a, b) = bessel_i01e(x);
        assert!((a - i0).abs() <= 2e-15 * i0.abs(), "i0e({x}) = {a} vs {i0}");
        assert!((b - i1).abs() <= 2e-15 * i1.abs(), "i1e({x}) = {b} vs {i1}");
    }
}

#[test]
fn gauss_kronrod_is_exact_to_degree_22_and_the_uniform_bingham_constant_is_the_area_of_s3() {
    use quatdyn_est::attitude::bingham::{adaptive_gk, log_normalizer};
    for d in 0..=22 {
        let r = adaptive_gk(&|x: f64| [x.powi(d)], -1.0, 1.0, 1e-15, 0).unwrap()[0];
        let exact = if d % 2 == 0 { 2.0 / (d as f64 + 1.0) } else { 0.0 };
        assert!((r - exact).abs() < 1e-15, "degree {d}: {r} vs {exact}");
    }
    let (lf, m) = log_normalizer([0.0; 4]).unwrap();
    assert!((lf - (2.0 * std::f64::consts::PI.powi(2)).ln()).abs() < 1e-15);
    assert!(m.iter().all(|v| (v - 0.25).abs() < 1e-15));
    // shifting every z by t multiplies F by eᵗ and leaves the moments
    let (a, ma) = log_normalizer([-3.0, -1.0, -7.0, 0.0]).unwrap();
    let (b, mb) = log_normalizer([2.0, 4.0, -2.0, 5.0]).unwrap();
    assert!((b - a - 5.0).abs() < 1e-13);
    assert!(ma.iter().zip(mb).all(|(x, y)| (x - y).abs() < 1e-14));
    assert!(log_normalizer([f64::NAN, 0.0, 0.0, 0.0]).is_err());
}

#[test]
fn calibrated_mekf_recovers_scale_factors_and_misalignments_within_its_sigma() {
    use quatdyn_est::attitude::mekf::CalibratedMekf;
    // truth: a rate that sweeps every body axis, held over each step (the filter's own step model), gyro
    // ω̃ = (I + M)ω + β + η_v; star tracker at 1 Hz
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let g = GyroNoise::new(1e-6, 1e-9).unwrap();
    let dt: f64 = 0.1;
    let st_sigma = 5.0 / 206_264.8;
    let m_true = Matrix3::new(1e-3, 4e-4, -3e-4, -2e-4, -8e-4, 5e-4, 3e-4, -1e-4, 6e-4);
    let bias = Vector3::new(2e-5, -1e-5, 3e-5);
    let mut p0 = [[0.0; 15]; 15];
    for (i, row) in p0.iter_mut().enumerate() {
        row[i] = match i {
            0..=2 => 1e-6,
            3..=5 => 1e-8,
            _ => 4e-6,
        };
    }
    let mut q_true = random_q(&mut rng);
    let mut f = CalibratedMekf::new(q_true, [0.0; 3], p0, g).unwrap();
    let cov = [[st_sigma * st_sigma, 0.0, 0.0], [0.0, st_sigma * st_sigma, 0.0], [0.0, 0.0, st_sigma * st_sigma]];
    for k in 0..36_000 {
        let t = k as f64 * dt;
        if k % 10 == 0 {
            let v = [normal(&mut rng) * st_sigma, normal(&mut rng) * st_sigma, normal(&mut rng) * st_sigma];
            f.update_quaternion(q_true * UnitQuaternion::exp_map(&v), cov).unwrap();
        }
        let w = Vector3::new(0.05 * (0.011 * t).sin(), 0.04 * (0.007 * t).cos(), 0.03 * (0.005 * t + 1.0).sin());
        let noise = Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng)) * (g.sigma_v / dt.sqrt());
        let meas = (Matrix3::identity() + m_true) * w + bias + noise;
        f.propagate([meas[0], meas[1], meas[2]], dt).unwrap();
        q_true = quatdyn_rot::kinematics::step_constant_rate(&q_true, &[w[0], w[1], w[2]], dt);
    }
    let m = f.scale_misalignment();
    let p = f.covariance();
    for i in 0..3 {
        for j in 0..3 {
            let s = p[6 + 3 * i + j][6 + 3 * i + j].sqrt();
            assert!(s < 2e-3 / 10.0, "σ of M[{i}][{j}] only fell to {s:e}");
            assert!(
                (m[i][j] - m_true[(i, j)]).abs() < 4.0 * s,
                "M[{i}][{j}] = {:e} vs {:e} (σ {s:e})",
                m[i][j],
                m_true[(i, j)]
            );
        }
    }
    assert!(CalibratedMekf::new(UnitQuaternion::identity(), [0.0; 3], p0, g)
        .unwrap()
        .with_calibration([[f64::NAN, 0.0, 0.0], [0.0; 3], [0.0; 3]])
        .is_err());
    assert!(Mekf::new(UnitQuaternion::identity(), [0.0; 3], p0_6(), g)
        .unwrap()
        .with_calibration([[0.0; 3]; 3])
        .is_err());
}

fn p0_6() -> [[f64; 6]; 6] {
    p0(0.1, 0.01)
}

#[test]
fn ud_form_gives_the_joseph_estimates_to_rounding() {
    // the same measurements through both covariance forms: algebraically identical, so any difference is rounding
    use quatdyn_est::attitude::mekf::CalibratedMekf;
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let g = GyroNoise::new(1e-5, 1e-8).unwrap();
    let q0 = random_q(&mut rng);
    let mut p15 = [[0.0; 15]; 15];
    for (i, row) in p15.iter_mut().enumerate() {
        row[i] = if i < 3 {
            1e-4
        } else if i < 6 {
            1e-8
        } else {
            1e-6
        };
    }
    let mut joseph6 = Mekf::new(q0, [0.0; 3], p0(0.01, 1e-4), g).unwrap();
    let mut ud6 = joseph6.clone().with_ud().unwrap();
    let mut joseph15 = CalibratedMekf::new(q0, [0.0; 3], p15, g).unwrap();
    let mut ud15 = joseph15.clone().with_ud().unwrap();
    assert!(ud6.is_ud() && !joseph6.is_ud());
    let r = [random_unit(&mut rng), random_unit(&mut rng)];
    let sig = 1e-3;
    let cov = [[4e-8, 1e-8, 0.0], [1e-8, 3e-8, 0.0], [0.0, 0.0, 9e-8]];
    for k in 0..2000 {
        let w = [0.02 * (k as f64 * 0.01).sin(), -0.01, 0.03];
        let b = measure(&q0, &r[k % 2], sig, &mut rng);
        let qm = q0 * UnitQuaternion::exp_map(&[normal(&mut rng) * 2e-4, normal(&mut rng) * 2e-4, 0.0]);
        let (a, c) = (joseph6.update_vector(b, r[k % 2], sig).unwrap(), ud6.update_vector(b, r[k % 2], sig).unwrap());
        assert!((a.nis - c.nis).abs() <= 1e-9 * a.nis.max(1.0), "NIS {} vs {}", a.nis, c.nis);
        joseph15.update_vector(b, r[k % 2], sig).unwrap();
        ud15.update_vector(b, r[k % 2], sig).unwrap();
        if k % 10 == 0 {
            joseph6.update_quaternion(qm, cov).unwrap();
            ud6.update_quaternion(qm, cov).unwrap();
            joseph15.update_quaternion(qm, cov).unwrap();
            ud15.update_quaternion(qm, cov).unwrap();
        }
        for f in [&mut joseph6, &mut ud6] {
            f.propagate(w, 0.1).unwrap();
        }
        for f in [&mut joseph15, &mut ud15] {
            f.propagate(w, 0.1).unwrap();
        }
    }
    assert!(joseph6.q_nb().angle_to(&ud6.q_nb()) < 1e-12);
    assert!(joseph15.q_nb().angle_to(&ud15.q_nb()) < 1e-12);
    let close =
        |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-9 * y.abs().max(1e-300) + 1e-24);
    assert!(close(joseph6.covariance().as_flattened(), ud6.covariance().as_flattened()));
    assert!(close(joseph15.covariance().as_flattened(), ud15.covariance().as_flattened()));
    assert!(close(&joseph6.bias_b(), &ud6.bias_b()));
}
