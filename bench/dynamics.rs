//! Attitude-propagation throughput: torque-free 7-state RK4, 100 s at dt = 1e-3 s (1e5 steps), quatdyn's
//! integrator against a hand-written `[f64; 7]` RK4 of the same equations in this file.
//!
//! `make bench` runs it; the ratio printed at the end is read from criterion's estimates of this run.
//! Not a test: no assertion on time anywhere.

use std::hint::black_box;
use std::time::Duration;

use criterion::Criterion;
use quatdyn_dyn::attitude::{AttitudeOde, NoTorque, RigidBody};
use quatdyn_dyn::ode::{rk4_step, solve, Method, OdeSystem, Options};

const STEPS: usize = 100_000;
const DT: f64 = 1e-3;
const J: [f64; 3] = [5.0, 2.5, 3.2];
const Y0: [f64; 7] = [1.0, 0.0, 0.0, 0.0, 0.7, -0.3, -0.9];

/// The peer: q̇ = ½ q ⊗ (0, ω), ω̇ from Euler's equations for a diagonal inertia, written out by hand.
#[inline(always)]
fn hand_rhs(y: &[f64; 7]) -> [f64; 7] {
    let [w, x, yq, z, p, q, r] = *y;
    [
        0.5 * (-x * p - yq * q - z * r),
        0.5 * (w * p + yq * r - z * q),
        0.5 * (w * q - x * r + z * p),
        0.5 * (w * r + x * q - yq * p),
        (J[1] - J[2]) / J[0] * q * r,
        (J[2] - J[0]) / J[1] * r * p,
        (J[0] - J[1]) / J[2] * p * q,
    ]
}

/// The same with the stabilizing scalar s = ½k(1 − ‖q‖²) in q̇ = ½ q ⊗ (s, ω), k = 1.
#[inline(always)]
fn hand_rhs_stab(y: &[f64; 7]) -> [f64; 7] {
    let [w, x, yq, z, p, q, r] = *y;
    let s = 0.5 * (1.0 - (w * w + x * x + yq * yq + z * z));
    [
        0.5 * (w * s - x * p - yq * q - z * r),
        0.5 * (x * s + w * p + yq * r - z * q),
        0.5 * (yq * s + w * q - x * r + z * p),
        0.5 * (z * s + w * r + x * q - yq * p),
        (J[1] - J[2]) / J[0] * q * r,
        (J[2] - J[0]) / J[1] * r * p,
        (J[0] - J[1]) / J[2] * p * q,
    ]
}

fn hand_rk4(y: [f64; 7]) -> [f64; 7] {
    hand_rk4_with(y, hand_rhs)
}

fn hand_rk4_stab(y: [f64; 7]) -> [f64; 7] {
    hand_rk4_with(y, hand_rhs_stab)
}

#[inline(always)]
fn hand_rk4_with(mut y: [f64; 7], rhs: impl Fn(&[f64; 7]) -> [f64; 7]) -> [f64; 7] {
    for _ in 0..STEPS {
        let k1 = rhs(&y);
        let k2 = rhs(&std::array::from_fn(|i| y[i] + 0.5 * DT * k1[i]));
        let k3 = rhs(&std::array::from_fn(|i| y[i] + 0.5 * DT * k2[i]));
        let k4 = rhs(&std::array::from_fn(|i| y[i] + DT * k3[i]));
        y = std::array::from_fn(|i| y[i] + DT / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
    }
    y
}

struct HandSys;
impl OdeSystem<7> for HandSys {
    #[inline(always)]
    fn rhs(&mut self, _: f64, y: &[f64; 7]) -> Result<[f64; 7], quatdyn_dyn::DynError> {
        Ok(hand_rhs(y))
    }
}

fn handsys_loop() -> [f64; 7] {
    let mut sys = HandSys;
    let mut y = Y0;
    for i in 0..STEPS {
        let f = sys.rhs(i as f64 * DT, &y).unwrap();
        y = rk4_step(&mut sys, i as f64 * DT, &y, &f, DT).unwrap();
    }
    y
}

fn ode(stabilization: f64) -> AttitudeOde<NoTorque> {
    let body = RigidBody::new([[J[0], 0.0, 0.0], [0.0, J[1], 0.0], [0.0, 0.0, J[2]]]).unwrap();
    AttitudeOde { body, torque: NoTorque, stabilization }
}

fn quatdyn_loop(stabilization: f64) -> [f64; 7] {
    let mut sys = ode(stabilization);
    let mut y = Y0;
    for i in 0..STEPS {
        let f = sys.rhs(i as f64 * DT, &y).unwrap();
        y = rk4_step(&mut sys, i as f64 * DT, &y, &f, DT).unwrap();
    }
    y
}

fn quatdyn_solve(method: Method) -> usize {
    let mut sys = ode(1.0);
    let o = Options { method, dt: Some(DT), ..Options::default() };
    solve(&mut sys, (0.0, STEPS as f64 * DT), Y0, &o, &mut []).unwrap().y.len()
}

fn ns_per_step(id: &str) -> Option<f64> {
    let path = format!("target/criterion/rk4_100s/{id}/new/estimates.json");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(&path);
    let text = std::fs::read_to_string(root).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    Some(v["mean"]["point_estimate"].as_f64()? / STEPS as f64)
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    {
        let mut g = c.benchmark_group("rk4_100s");
        g.sample_size(20).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
        g.bench_function("hand", |b| b.iter(|| hand_rk4(black_box(Y0))));
        g.bench_function("hand_stab", |b| b.iter(|| hand_rk4_stab(black_box(Y0))));
        g.bench_function("handsys", |b| b.iter(handsys_loop));
        g.bench_function("quatdyn_step_k0", |b| b.iter(|| quatdyn_loop(black_box(0.0))));
        g.bench_function("quatdyn_step_k1", |b| b.iter(|| quatdyn_loop(black_box(1.0))));
        g.bench_function("quatdyn_solve_rk4", |b| b.iter(|| quatdyn_solve(black_box(Method::Rk4))));
        g.bench_function("quatdyn_solve_rkmk4", |b| b.iter(|| quatdyn_solve(black_box(Method::Rkmk4))));
        g.finish();
    }
    c.final_summary();
    println!("\nns/step, torque-free 7-state RK4, 1e5 steps (criterion means); ratio = quatdyn / hand-written peer");
    println!("computing the same equations (goal ≤ 1.20)");
    for (id, peer, what) in [
        ("handsys", "hand", "rk4_step loop on the hand-written rhs"),
        ("quatdyn_step_k0", "hand", "rk4_step loop, no stabilization"),
        ("quatdyn_step_k1", "hand_stab", "rk4_step loop, stabilization k = 1"),
        ("quatdyn_solve_rk4", "hand_stab", "solve(Rk4), k = 1, all 1e5 states stored"),
        ("quatdyn_solve_rkmk4", "hand", "solve(Rkmk4), geometric, states stored"),
    ] {
        match (ns_per_step(id), ns_per_step(peer)) {
            (Some(q), Some(h)) => println!("{what:<44} {q:>8.2} ns  {peer:<9} {h:>6.2} ns  ratio {:>5.2}", q / h),
            _ => println!("{what:<44} (not measured in this run)"),
        }
    }
}
