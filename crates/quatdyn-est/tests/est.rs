//! Estimation against independent oracles (tools/gen_est_reference.py: FilterPy 1.4.5, mpmath, scipy), published
//! test vectors (Stone Soup) and closed forms.

use nalgebra::{dmatrix, dvector, DMatrix, DVector};
use quatdyn_est::batch::{rts, run};
use quatdyn_est::consistency::{average_bounds, chi2_quantile, nees, normal_cdf, normal_quantile};
use quatdyn_est::filter::{ud_factor, KalmanFilter, Method};
use quatdyn_est::models::{constant_acceleration, constant_velocity, singer, stack_axes, van_loan};
use quatdyn_est::radar::{measurement, measurement_covariance, process_noise, state_from_cartesian, transition};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde_json::Value;

const METHODS: [Method; 4] = [Method::Conventional, Method::Joseph, Method::Ud, Method::Srif];

fn reference() -> Value {
    serde_json::from_str(include_str!("data/reference.json")).unwrap()
}

fn vecv(v: &Value) -> DVector<f64> {
    DVector::from_vec(v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
}

fn matv(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
        .collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / b.abs().max()
}

#[test]
fn stone_soup_update_vector() {
    // Stone Soup, stonesoup/updater/tests/test_kalman.py: x̄ = [−6.45, 0.7], P̄ = [[4.1123, .0013], [.0013, .0365]],
    // H = [1, 0], R = 0.04, z = −6.23 ⇒ K = [0.99036678467355, 3.1307949811e-4]
    let k = dvector![0.99036678467355, 3.1307949811e-4];
    let p_bar = dmatrix![4.1123, 0.0013; 0.0013, 0.0365];
    let want_x = dvector![-6.45, 0.7] + &k * 0.22;
    let want_p = &p_bar - &k * dmatrix![1.0, 0.0] * &p_bar;
    for m in METHODS {
        let mut kf = KalmanFilter::new(dvector![-6.45, 0.7], p_bar.clone(), m).unwrap();
        let info = kf.update(&dvector![-6.23], &dmatrix![1.0, 0.0], &dmatrix![0.04]).unwrap();
        let nis = info.nis;
        assert!((nis - 0.22f64.powi(2) / 4.1523).abs() < 1e-12, "{m:?}: nis {nis}");
        assert!((kf.x().unwrap() - &want_x).abs().max() < 1e-12, "{m:?}");
        assert!(rel(&kf.p().unwrap(), &want_p) < 1e-12, "{m:?}");
    }
}

#[test]
fn all_four_forms_agree_with_filterpy() {
    let r = reference();
    for case in r["filterpy_cases"].as_array().unwrap() {
        let (f, q, h, rr) = (matv(&case["F"]), matv(&case["Q"]), matv(&case["H"]), matv(&case["R"]));
        let zs: Vec<DVector<f64>> = case["z"].as_array().unwrap().iter().map(vecv).collect();
        for m in METHODS {
            let mut kf = KalmanFilter::new(vecv(&case["x0"]), matv(&case["P0"]), m).unwrap();
            let t = run(&mut kf, &zs, &f, &q, &h, &rr, false).unwrap();
            for k in 0..zs.len() {
                let x = vecv(&case["x"][k]);
                let p = matv(&case["P"][k]);
                assert!((&t.x[k] - &x).abs().max() < 1e-10 * (1.0 + x.abs().max()), "{m:?} step {k}");
                assert!(rel(&t.p[k], &p) < 1e-10, "{m:?} step {k}: {}", rel(&t.p[k], &p));
                let nis = case["nis"][k].as_f64().unwrap();
                assert!((t.nis[k] - nis).abs() < 1e-9 * (1.0 + nis), "{m:?} step {k}: nis {} vs {nis}", t.nis[k]);
            }
        }
    }
}

fn min_eig(p: &DMatrix<f64>) -> f64 {
    p.clone().symmetric_eigen().eigenvalues.min()
}

#[test]
fn dyer_mcreynolds_problem_separates_the_forms() {
    let r = reference();
    let c = &r["hard"]["dyer_mcreynolds"];
    let h = matv(&c["H"]);
    let rr = DMatrix::identity(2, 2) * c["R"].as_f64().unwrap();
    let want = matv(&c["P"]);
    let mut survivors = Vec::new();
    for m in METHODS {
        let mut kf = KalmanFilter::new(DVector::zeros(3), DMatrix::identity(3, 3), m).unwrap();
        let ok = kf.update(&vecv(&c["z"]), &h, &rr).is_ok();
        let p = kf.p().unwrap_or_else(|_| DMatrix::from_element(3, 3, f64::NAN));
        let err = rel(&p, &want);
        // the exact P has an eigenvalue ≈ δ²/2 = 5e-19: positive semi-definite to rounding is all one can ask
        let psd = min_eig(&p) > -1e-15;
        println!("{m:?}: relative error {err:.2e}, min eigenvalue {:.2e}", min_eig(&p));
        if ok && psd && err < 1e-6 {
            survivors.push(m);
        }
    }
    assert_eq!(survivors, vec![Method::Ud, Method::Srif]);
}

#[test]
fn huge_prior_two_state_case() {
    let r = reference();
    let c = &r["hard"]["two_state"];
    let eps = c["eps"].as_f64().unwrap();
    let h = dmatrix![1.0, eps; 1.0, 1.0];
    let want_p = matv(&c["P"]);
    let want_x = vecv(&c["x"]);
    let p0 = DMatrix::identity(2, 2) * c["P0"].as_f64().unwrap();
    let mut survivors = Vec::new();
    for m in METHODS {
        let mut kf = KalmanFilter::new(DVector::zeros(2), p0.clone(), m).unwrap();
        let ok = kf.update(&vecv(&c["z"]), &h, &DMatrix::identity(2, 2)).is_ok();
        let (p, x) = (kf.p().unwrap(), kf.x().unwrap());
        let err = rel(&p, &want_p).max((&x - &want_x).abs().max() / want_x.abs().max());
        println!("{m:?}: relative error {err:.2e}, min eigenvalue {:.2e}", min_eig(&p));
        if ok && min_eig(&p) > 0.0 && err < 1e-6 {
            survivors.push(m);
        }
    }
    assert!(survivors.contains(&Method::Ud) && survivors.contains(&Method::Srif), "{survivors:?}");
    assert!(!survivors.contains(&Method::Conventional), "{survivors:?}");
    // the SRIF can start from no information at all (infinite variance) and gets the same answer as 1/eps² → ∞
    let mut info = KalmanFilter::from_information(DMatrix::zeros(2, 2), DVector::zeros(2)).unwrap();
    assert!(info.x().is_err());
    info.update(&vecv(&c["z"]), &h, &DMatrix::identity(2, 2)).unwrap();
    assert!((info.x().unwrap() - &want_x).abs().max() < 1e-6);
}

#[test]
fn correlated_measurement_noise_is_whitened() {
    let p0 = dmatrix![2.0, 0.3, 0.1; 0.3, 1.0, -0.2; 0.1, -0.2, 0.5];
    let h = dmatrix![1.0, 0.0, 0.5; 0.0, 1.0, -1.0];
    let rr = dmatrix![0.2, 0.15; 0.15, 0.3];
    let z = dvector![0.4, -0.7];
    // information form of the answer: P = (P0⁻¹ + HᵀR⁻¹H)⁻¹
    let p = (p0.clone().try_inverse().unwrap() + h.transpose() * rr.clone().try_inverse().unwrap() * &h)
        .try_inverse()
        .unwrap();
    let x = &p * h.transpose() * rr.clone().try_inverse().unwrap() * &z;
    for m in METHODS {
        let mut kf = KalmanFilter::new(DVector::zeros(3), p0.clone(), m).unwrap();
        kf.update(&z, &h, &rr).unwrap();
        assert!(rel(&kf.p().unwrap(), &p) < 1e-13 && (kf.x().unwrap() - &x).abs().max() < 1e-13, "{m:?}");
    }
}

#[test]
fn ud_factorization_and_rts_smoother() {
    let p = dmatrix![4.0, 2.0, 0.6; 2.0, 2.0, 0.4; 0.6, 0.4, 1.0];
    let (u, d) = ud_factor(&p).unwrap();
    assert!(rel(&(&u * DMatrix::from_diagonal(&d) * u.transpose()), &p) < 1e-15);
    assert!((0..3).all(|i| u[(i, i)] == 1.0 && (0..i).all(|j| u[(i, j)] == 0.0)));
    // RTS on a random-walk-plus-noise model: the smoothed variance is below the filtered one and at the end equal
    let (phi, q) = constant_velocity(1.0, 0.1);
    let h = dmatrix![1.0, 0.0];
    let rr = dmatrix![1.0];
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let zs: Vec<DVector<f64>> = (0..40)
        .map(|k| {
            let n: f64 = StandardNormal.sample(&mut rng);
            dvector![k as f64 + n]
        })
        .collect();
    let mut kf = KalmanFilter::new(dvector![0.0, 1.0], DMatrix::identity(2, 2) * 10.0, Method::Joseph).unwrap();
    let t = run(&mut kf, &zs, &phi, &q, &h, &rr, true).unwrap();
    let (xs, ps) = rts(&t, &phi).unwrap();
    assert!((0..39).all(|k| ps[k][(0, 0)] < t.p[k][(0, 0)]));
    assert!((&xs[39] - &t.x[39]).abs().max() < 1e-15);
    // two-step check against the closed form: with one measurement after the prior, x₀ˢ = C (x₁⁺ − x₁⁻) + x₀⁺
    let mut kf = KalmanFilter::new(dvector![0.0, 1.0], DMatrix::identity(2, 2), Method::Conventional).unwrap();
    let t2 = run(&mut kf, &zs[..2], &phi, &q, &h, &rr, true).unwrap();
    let (xs2, _) = rts(&t2, &phi).unwrap();
    let c = &t2.p[0] * phi.transpose() * t2.p_prior[1].clone().try_inverse().unwrap();
    assert!((&xs2[0] - (&t2.x[0] + c * (&t2.x[1] - &t2.x_prior[1]))).abs().max() < 1e-12);
}

#[test]
fn motion_models_van_loan_and_singer() {
    let dt = 0.7;
    let a = dmatrix![0.0, 1.0; 0.0, 0.0];
    let g = dmatrix![0.0; 1.0];
    let (phi, q) = van_loan(&a, &g, &dmatrix![2.5], dt).unwrap();
    let (phi_c, q_c) = constant_velocity(dt, 2.5);
    assert!(rel(&phi, &phi_c) < 1e-14 && rel(&q, &q_c) < 1e-13);
    let a3 = dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; 0.0, 0.0, 0.0];
    let (phi, q) = van_loan(&a3, &dmatrix![0.0; 0.0; 1.0], &dmatrix![0.3], dt).unwrap();
    let (phi_c, q_c) = constant_acceleration(dt, 0.3);
    assert!(rel(&phi, &phi_c) < 1e-14 && rel(&q, &q_c) < 1e-13);
    let r = reference();
    for s in r["singer"].as_array().unwrap() {
        let (phi, q) =
            singer(s["dt"].as_f64().unwrap(), s["alpha"].as_f64().unwrap(), s["sigma"].as_f64().unwrap()).unwrap();
        assert!(rel(&phi, &matv(&s["phi"])) < 1e-12 && rel(&q, &matv(&s["Q"])) < 1e-10, "{s}");
    }
    // Singer → constant acceleration as α → 0 with 2ασ² fixed
    let (_, qs) = singer(dt, 1e-6, (0.3f64 / 2e-6).sqrt()).unwrap();
    assert!(rel(&qs, &q_c) < 1e-5);
    let st = stack_axes(&phi_c, 3);
    assert_eq!(st.shape(), (9, 9));
    assert_eq!(st[(0, 3)], dt);
    assert!(van_loan(&a, &g, &dmatrix![1.0], -1.0).is_err());
}

#[test]
fn chi_square_bounds_and_normal_quantile_match_scipy() {
    let r = reference();
    for c in r["chi2"].as_array().unwrap() {
        let (p, k, want) = (c["p"].as_f64().unwrap(), c["dof"].as_f64().unwrap(), c["q"].as_f64().unwrap());
        let got = chi2_quantile(p, k);
        assert!((got - want).abs() / want < 1e-3, "chi2({k}) at {p}: {got} vs {want}");
    }
    for p in [1e-10, 0.001, 0.025, 0.3, 0.5, 0.9, 0.975, 0.999999] {
        let x = normal_quantile(p);
        assert!((normal_cdf(x) - p).abs() < 1e-15, "{p}: {x}");
    }
    let (lo, hi) = average_bounds(6, 50, 0.95);
    assert!(lo < 6.0 && hi > 6.0 && (hi - lo) < 2.0);
    assert!(nees(&dvector![1.0, 2.0], &dmatrix![1.0, 0.0; 0.0, 4.0]).unwrap() == 2.0);
}

#[test]
fn radar_tracker_dynamics_are_exact_and_the_jacobian_matches() {
    let r0 = 50_000.0;
    let (r, v) = ([8_000.0, 5_000.0, 60_000.0], [-150.0, 40.0, -900.0]);
    let x0 = state_from_cartesian(&r, &v, r0);
    for dt in [0.1, 1.0, 10.0, 40.0] {
        let (x1, phi) = transition(&x0, dt).unwrap();
        let rt = [r[0] + v[0] * dt, r[1] + v[1] * dt, r[2] + v[2] * dt];
        let truth = state_from_cartesian(&rt, &v, r0);
        assert!((&x1 - &truth).abs().max() < 1e-13, "dt {dt}: {:e}", (&x1 - &truth).abs().max());
        // Jacobian against central differences
        for j in 0..6 {
            let hstep = 1e-6 * (1.0 + x0[j].abs()) * if j >= 3 { 1e-2 } else { 1.0 };
            let (mut xp, mut xm) = (x0.clone(), x0.clone());
            xp[j] += hstep;
            xm[j] -= hstep;
            let num = (transition(&xp, dt).unwrap().0 - transition(&xm, dt).unwrap().0) / (2.0 * hstep);
            for i in 0..6 {
                assert!(
                    (num[i] - phi[(i, j)]).abs() < 1e-6 * (1.0 + phi[(i, j)].abs()),
                    "dt {dt} Φ[{i},{j}]: {} vs {}",
                    num[i],
                    phi[(i, j)]
                );
            }
        }
    }
    let (y, h) = measurement(&x0);
    let range = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    assert!((y[0] - range / r0).abs() < 1e-15 && h[(0, 0)] == y[0] && h[(3, 3)] == 1.0);
    // Ṙ/R formed from measured R and Ṙ: the errors of R/R₀ and Ṙ/R are anti-correlated when Ṙ > 0
    let m = measurement_covariance(range, 300.0, 10.0, 1.0, 1e-3, r0);
    assert!(m[(0, 3)] < 0.0 && m[(0, 3)] == m[(3, 0)] && m.clone().cholesky().is_some());
    let q = process_noise(range, 1.0, 0.5);
    assert!(q.clone().cholesky().is_some() && (&q - q.transpose()).abs().max() == 0.0);
    assert!(transition(&DVector::from_vec(vec![0.0, 0.8, 0.7, 0.0, 0.0, 0.0]), 1.0).is_err());
}

/// Monte Carlo consistency of the seed's tracker: 60 seeded runs of a constant-velocity target, 40 s at 1 Hz,
/// raw measurement noise σ_R = 15 m, σ_Ṙ = 0.5 m/s, σ_u = 5e-4; the averaged NEES at the end must fall in the
/// 95% χ² band.
#[test]
fn radar_tracker_is_consistent_over_monte_carlo_runs() {
    let runs = 60;
    let r0 = 50_000.0;
    let (sr, srd, su) = (15.0, 0.5, 5e-4);
    let dt = 1.0;
    for method in [Method::Joseph, Method::Ud, Method::Srif] {
        let mut total = 0.0;
        for seed in 0..runs {
            let mut rng = ChaCha8Rng::seed_from_u64(1000 + seed);
            let mut g = || -> f64 { StandardNormal.sample(&mut rng) };
            let mut r = [6_000.0 + 500.0 * g(), 4_000.0 + 500.0 * g(), 55_000.0 + 1000.0 * g()];
            let v = [-120.0 + 10.0 * g(), 30.0 + 10.0 * g(), -800.0 + 20.0 * g()];
            let truth0 = state_from_cartesian(&r, &v, r0);
            let sd = [sr / 55_000.0, su, su, 2.0 * srd / 55_000.0, 5e-4 / 55.0, 5e-4 / 55.0];
            let p0 = DMatrix::from_diagonal(&DVector::from_fn(6, |i, _| sd[i] * sd[i]));
            let x0 = DVector::from_fn(6, |i, _| truth0[i] + sd[i] * g());
            let mut kf = KalmanFilter::new(x0, p0, method).unwrap();
            let mut truth = truth0;
            for _ in 0..40 {
                r = [r[0] + v[0] * dt, r[1] + v[1] * dt, r[2] + v[2] * dt];
                truth = state_from_cartesian(&r, &v, r0);
                let x = kf.x().unwrap();
                let (xm, phi) = transition(&x, dt).unwrap();
                let range_est = r0 * xm[0].exp();
                kf.predict(&phi, &process_noise(range_est, dt, 1e-6)).unwrap();
                kf.set_x(&xm).unwrap();
                let range = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
                let rdot = (r[0] * v[0] + r[1] * v[1] + r[2] * v[2]) / range;
                let (rm, rdm) = (range + sr * g(), rdot + srd * g());
                let y = DVector::from_vec(vec![rm / r0, r[0] / range + su * g(), r[1] / range + su * g(), rdm / rm]);
                let (hx, h) = measurement(&xm);
                let zt = &y - &hx + &h * &xm;
                kf.update(&zt, &h, &measurement_covariance(rm, rdm, sr, srd, su, r0)).unwrap();
            }
            let err = kf.x().unwrap() - &truth;
            total += nees(&err, &kf.p().unwrap()).unwrap();
        }
        let avg = total / runs as f64;
        let (lo, hi) = average_bounds(6, runs as usize, 0.95);
        println!("{method:?}: averaged NEES {avg:.3} (95% band {lo:.3}–{hi:.3})");
        assert!(avg > lo && avg < hi, "{method:?}: NEES {avg} outside [{lo}, {hi}]");
    }
}

#[test]
fn allocation_free_batch_path_matches_the_general_filter() {
    let r = reference();
    for case in r["filterpy_cases"].as_array().unwrap() {
        let (f, q, h, rr) = (matv(&case["F"]), matv(&case["Q"]), matv(&case["H"]), matv(&case["R"]));
        let mut zs: Vec<DVector<f64>> = case["z"].as_array().unwrap().iter().map(vecv).collect();
        zs[5] = DVector::from_element(h.nrows(), f64::NAN); // a missed detection
        let flat: Vec<f64> = zs.iter().flat_map(|z| z.iter().copied()).collect();
        let (x0, p0) = (vecv(&case["x0"]), matv(&case["P0"]));
        let n = x0.len();
        for m in METHODS {
            let mut kf = KalmanFilter::new(x0.clone(), p0.clone(), m).unwrap();
            let t = run(&mut kf, &zs, &f, &q, &h, &rr, false).unwrap();
            let fast = quatdyn_est::fast::run(&x0, &p0, m, &f, &q, &h, &rr, &flat).unwrap().unwrap();
            for k in 0..zs.len() {
                for i in 0..n {
                    assert!(
                        (fast.x[k * n + i] - t.x[k][i]).abs() < 1e-12 * (1.0 + t.x[k][i].abs()),
                        "{m:?} x step {k}"
                    );
                    for j in 0..n {
                        let a = fast.p[(k * n + i) * n + j];
                        assert!((a - t.p[k][(i, j)]).abs() < 1e-12 * t.p[k].abs().max(), "{m:?} P step {k}");
                    }
                }
                if k == 5 {
                    assert!(fast.nis[k].is_nan());
                } else {
                    assert!((fast.nis[k] - t.nis[k]).abs() < 1e-10 * (1.0 + t.nis[k]), "{m:?} nis step {k}");
                }
            }
        }
    }
    // larger than the fixed capacity: the caller falls back to the general path
    let big = DMatrix::<f64>::identity(13, 13);
    assert!(quatdyn_est::fast::run(
        &DVector::zeros(13),
        &big,
        Method::Joseph,
        &big,
        &big,
        &DMatrix::identity(1, 13),
        &dmatrix![1.0],
        &[0.0]
    )
    .unwrap()
    .is_none());
}

struct LinearModel(DMatrix<f64>, DMatrix<f64>);

impl quatdyn_est::ekf::NonlinearModel for LinearModel {
    fn transition(&mut self, x: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>), quatdyn_est::EstError> {
        Ok((&self.0 * x, self.0.clone()))
    }
    fn measurement(&mut self, x: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>), quatdyn_est::EstError> {
        Ok((&self.1 * x, self.1.clone()))
    }
}

#[test]
fn ekf_on_a_linear_model_is_the_kalman_filter_and_drives_the_radar_model() {
    let (f, q) = constant_velocity(0.5, 0.2);
    let h = dmatrix![1.0, 0.0];
    let rr = dmatrix![0.3];
    for m in METHODS {
        let mut kf = KalmanFilter::new(dvector![1.0, -0.5], DMatrix::identity(2, 2) * 2.0, m).unwrap();
        let mut ekf = KalmanFilter::new(dvector![1.0, -0.5], DMatrix::identity(2, 2) * 2.0, m).unwrap();
        let mut model = LinearModel(f.clone(), h.clone());
        for k in 0..20 {
            let z = dvector![0.1 * k as f64];
            kf.predict(&f, &q).unwrap();
            kf.update(&z, &h, &rr).unwrap();
            quatdyn_est::ekf::predict(&mut ekf, &mut model, &q).unwrap();
            quatdyn_est::ekf::update(&mut ekf, &mut model, &z, &rr).unwrap();
        }
        assert!((kf.x().unwrap() - ekf.x().unwrap()).abs().max() < 1e-12, "{m:?}");
        assert!(rel(&kf.p().unwrap(), &ekf.p().unwrap()) < 1e-12, "{m:?}");
    }
    // the radar model: one noiseless step from the truth stays on the truth
    let r0 = 50_000.0;
    let (r, v) = ([8_000.0, 5_000.0, 60_000.0], [-150.0, 40.0, -900.0]);
    let x0 = state_from_cartesian(&r, &v, r0);
    let mut kf = KalmanFilter::new(x0.clone(), DMatrix::identity(6, 6) * 1e-8, Method::Srif).unwrap();
    let mut model = quatdyn_est::ekf::RadarModel { dt: 2.0 };
    quatdyn_est::ekf::predict(&mut kf, &mut model, &process_noise(60_000.0, 2.0, 1e-6)).unwrap();
    let rt = [r[0] + 2.0 * v[0], r[1] + 2.0 * v[1], r[2] + 2.0 * v[2]];
    let truth = state_from_cartesian(&rt, &v, r0);
    let (y, _) = measurement(&truth);
    let nis = quatdyn_est::ekf::update(
        &mut kf,
        &mut model,
        &y,
        &measurement_covariance(60_000.0, -800.0, 15.0, 0.5, 5e-4, r0),
    )
    .unwrap();
    assert!(nis < 1e-12 && (kf.x().unwrap() - &truth).abs().max() < 1e-12);
}

#[test]
fn every_form_refuses_a_negative_process_noise() {
    // a negative Q would drive the conventional and Joseph covariances negative; U-D and SRIF cannot factor it
    use quatdyn_est::EstError;
    let f = nalgebra::DMatrix::<f64>::identity(2, 2);
    for method in [Method::Conventional, Method::Joseph, Method::Ud, Method::Srif] {
        let mut kf = KalmanFilter::new(nalgebra::DVector::zeros(2), nalgebra::DMatrix::identity(2, 2), method).unwrap();
        let e = kf.predict(&f, &(-nalgebra::DMatrix::<f64>::identity(2, 2))).unwrap_err();
        assert!(matches!(e, EstError::NotPositiveDefinite(w) if w.starts_with('Q')), "{method:?}: {e}");
        // a positive semi-definite Q (a zero row) is still fine
        let q = nalgebra::DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1e-3]);
        kf.predict(&f, &q).unwrap();
    }
}

#[test]
fn an_indefinite_process_noise_with_a_zero_diagonal_is_refused() {
    // found by the filters fuzz target: Q = [[10, 10], [10, 0]] (eigenvalues 5 ± 11.2) passed the U-D check as
    // diag(10, 0) and the Joseph form then returned P[0,0] = −1e6
    use quatdyn_est::EstError;
    let q = nalgebra::DMatrix::from_row_slice(2, 2, &[10.0, 10.0, 10.0, 0.0]);
    let f = nalgebra::DMatrix::<f64>::identity(2, 2);
    for method in [Method::Conventional, Method::Joseph, Method::Ud, Method::Srif] {
        let mut kf = KalmanFilter::new(nalgebra::DVector::zeros(2), nalgebra::DMatrix::identity(2, 2), method).unwrap();
        assert!(matches!(kf.predict(&f, &q), Err(EstError::NotPositiveDefinite(_))), "{method:?}");
        assert_eq!(kf.p().unwrap(), nalgebra::DMatrix::identity(2, 2), "{method:?} changed on refusal");
    }
}

#[test]
fn a_step_that_overflows_is_refused_and_leaves_the_filter_as_it_was() {
    // found by fuzzing: a 1e147 state with 1e129 H and a 1e219 Q gave x = NaN from an accepted update
    use quatdyn_est::EstError;
    let mut kf = KalmanFilter::new(
        nalgebra::DVector::from_element(1, 2.8e147),
        nalgebra::DMatrix::identity(1, 1),
        Method::Conventional,
    )
    .unwrap();
    kf.predict(&nalgebra::DMatrix::identity(1, 1), &nalgebra::DMatrix::from_element(1, 1, 8.7e219)).unwrap();
    let (x, p) = (kf.x().unwrap(), kf.p().unwrap());
    let h = nalgebra::DMatrix::from_row_slice(2, 1, &[1e-300, 3.4e129]);
    let e = kf.update(&nalgebra::DVector::zeros(2), &h, &nalgebra::DMatrix::identity(2, 2)).unwrap_err();
    assert!(matches!(e, EstError::Overflow(_) | EstError::Singular(_)), "{e}");
    assert_eq!((kf.x().unwrap(), kf.p().unwrap()), (x, p));
}
