//! One MEKF cycle (gyro propagation + one unit-vector update) in Rust: quatdyn's fixed-size MEKF against the
//! same cycle written with quatdyn-est's general (dynamically sized) Joseph-form KalmanFilter, which does the
//! same linear algebra on heap matrices (Φ and Q from `transition`, H = [[b̂×], 0]).
//!
//! `make bench` runs it; the ratio printed at the end is read from criterion's estimates of this run.
//! Not a test: no assertion on time anywhere.

use std::hint::black_box;
use std::time::Duration;

use criterion::Criterion;
use nalgebra::{DMatrix, DVector, Vector3};
use quatdyn_est::attitude::mekf::{transition, GyroNoise, Mekf};
use quatdyn_est::attitude::skew;
use quatdyn_est::filter::{KalmanFilter, Method};
use quatdyn_rot::UnitQuaternion;

const CYCLES: usize = 10_000;
const DT: f64 = 0.01;

fn p0() -> [[f64; 6]; 6] {
    let mut p = [[0.0; 6]; 6];
    for (i, row) in p.iter_mut().enumerate() {
        row[i] = if i < 3 { 1e-2 } else { 1e-6 };
    }
    p
}

fn omega(k: usize) -> [f64; 3] {
    let t = k as f64 * DT;
    [0.01 * t.sin(), -0.02, 0.015 * t.cos()]
}

fn mekf_loop() -> [f64; 4] {
    let g = GyroNoise::new(1e-4, 1e-6).unwrap();
    let mut f = Mekf::new(UnitQuaternion::identity(), [0.0; 3], p0(), g).unwrap();
    let r = [0.0, 0.6, 0.8];
    for k in 0..CYCLES {
        f.propagate(omega(k), DT).unwrap();
        let b = f.q_nb().transform_frame(r).0;
        f.update_vector(b, r, 1e-3).unwrap();
    }
    f.q_nb().to_array()
}

fn general_loop() -> [f64; 4] {
    let g = GyroNoise::new(1e-4, 1e-6).unwrap();
    let p = p0();
    let mut kf = KalmanFilter::new(DVector::zeros(6), DMatrix::from_fn(6, 6, |i, j| p[i][j]), Method::Joseph).unwrap();
    let mut q = UnitQuaternion::<f64>::identity();
    let r = Vector3::new(0.0, 0.6, 0.8);
    let rm = DMatrix::<f64>::identity(3, 3) * 1e-6;
    for k in 0..CYCLES {
        let w = Vector3::from(omega(k));
        let (phi, qd) = transition(&w, DT, &g);
        kf.predict(&DMatrix::from_fn(6, 6, |i, j| phi[(i, j)]), &DMatrix::from_fn(6, 6, |i, j| qd[(i, j)])).unwrap();
        q = quatdyn_rot::kinematics::step_constant_rate(&q, &omega(k), DT);
        let b_hat = Vector3::from(q.transform_frame([r[0], r[1], r[2]]).0);
        let s = skew(&b_hat);
        let h = DMatrix::from_fn(3, 6, |i, j| if j < 3 { s[(i, j)] } else { 0.0 });
        kf.update(&DVector::zeros(3), &h, &rm).unwrap();
        let x = kf.x().unwrap();
        q = q * UnitQuaternion::exp_map(&[x[0], x[1], x[2]]);
        kf.set_x(&DVector::zeros(6)).unwrap();
    }
    q.to_array()
}

fn ns_per_cycle(id: &str) -> Option<f64> {
    let path = format!("target/criterion/mekf_cycle/{id}/new/estimates.json");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(&path);
    let text = std::fs::read_to_string(root).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    Some(v["mean"]["point_estimate"].as_f64()? / CYCLES as f64)
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    {
        let mut g = c.benchmark_group("mekf_cycle");
        g.sample_size(20).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
        g.bench_function("mekf", |b| b.iter(|| black_box(mekf_loop())));
        g.bench_function("general", |b| b.iter(|| black_box(general_loop())));
        g.finish();
    }
    c.final_summary();
    match (ns_per_cycle("mekf"), ns_per_cycle("general")) {
        (Some(m), Some(g)) => println!(
            "\nMEKF cycle (propagate + one vector update): {m:.0} ns; general KalmanFilter, same cycle: {g:.0} ns; \
             ratio {:.2}",
            g / m
        ),
        _ => println!("\nMEKF cycle: not measured in this run"),
    }
}
