//! One full entry (120 km to impact) of the study's warhead case with the default scenario: wall time per
//! entry, with every integrator step kept and with the 2 ms output grid. The step counts are printed once.
//! And a Monte Carlo run's set-up — its sampled value set on a copy of the resolved scenario and the case built —
//! against the text round trip it replaced (the value written into the resolved TOML, the text parsed and the
//! case built twice, as `with_values` did before the scenario was typed), for a 1-dispersion study of a
//! 0.5 ms flight; both measured here, printed as a ratio.
//! `cargo bench -p quatdyn-sim --bench reentry`

use std::hint::black_box;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};
use quatdyn_sim::montecarlo::Template;
use quatdyn_sim::scenario::Scenario;

/// A 1 kg ball dropped from 3500 m through a still exponential atmosphere over a flat Earth: about 0.5 ms of
/// integration.
const HALF_MS: &str = r#"
[vehicle]
model = "rigid"
name = "ball"
mass = "1 kg"
inertia = { xx = "0.01 kg*m^2", yy = "0.01 kg*m^2", zz = "0.01 kg*m^2" }
reference_area = "0.01 m^2"
[aerodynamics]
model = "coefficients"
C_D = 0.5
[initial]
altitude = "3500 m"
velocity_ned = ["5 m/s", "0 m/s", "0 m/s"]
[earth]
model = "flat"
rotating = false
[atmosphere]
model = "exponential"
[integrator]
rtol = 1e-10
atol = 1e-10
[output]
interval = "1 s"
"#;

/// The best of 7 rounds of `n` calls, in µs per call.
fn best_us(n: usize, mut f: impl FnMut()) -> f64 {
    (0..7)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..n {
                f();
            }
            t0.elapsed().as_secs_f64() / n as f64 * 1e6
        })
        .fold(f64::INFINITY, f64::min)
}

fn setup(c: &mut Criterion) {
    let t = Template::new(&Scenario::from_toml(HALF_MS).unwrap()).unwrap();
    let key = "aerodynamics.C_D".to_string();
    let set = t.setters(std::slice::from_ref(&key)).unwrap();
    let typed = || black_box(t.case(&set, &[black_box(0.51)]).unwrap());
    let table: toml::Table = t.resolved().write().unwrap().parse().unwrap();
    let round_trip = || {
        let mut tt = table.clone();
        tt["aerodynamics"]["C_D"] = toml::Value::Float(black_box(0.51));
        let s = Scenario::from_toml(&toml::to_string(&tt).unwrap()).unwrap();
        black_box(s.to_case(None).unwrap())
    };
    let mut case = t.case(&set, &[0.51]).unwrap();
    case.output_dt = None;
    let flight = best_us(200, || {
        black_box(case.run().unwrap());
    });
    let (a, b) = (best_us(2000, || drop(typed())), best_us(2000, || drop(round_trip())));
    println!(
        "Monte Carlo set-up of one run (1 dispersion): typed {a:.2} µs, text round trip {b:.2} µs ({:.1}× faster); \
         the flight {flight:.0} µs, so the set-up is {:.2} % of it (was {:.1} %)",
        b / a,
        100.0 * a / flight,
        100.0 * b / flight
    );
    let mut g = c.benchmark_group("montecarlo_setup");
    g.bench_function("typed", |bch| bch.iter(typed));
    g.bench_function("text_round_trip", |bch| bch.iter(round_trip));
    g.finish();
}

fn entry(c: &mut Criterion) {
    let sc = Scenario::from_toml("").unwrap();
    let mut steps_only = sc.to_case(Some("warhead")).unwrap();
    steps_only.output_dt = None;
    let gridded = sc.to_case(Some("warhead")).unwrap();
    let t = steps_only.run().unwrap();
    println!(
        "warhead entry: {} steps ({} rejected), {} right-hand sides, {:.2} s of flight, stopped by {}",
        t.n_steps,
        t.n_rejected,
        t.n_rhs,
        t.t.last().unwrap(),
        t.stopped_by.as_str()
    );
    let mut g = c.benchmark_group("reentry");
    g.sample_size(20);
    g.bench_function("warhead_entry_every_step", |b| b.iter(|| steps_only.run().unwrap()));
    g.bench_function("warhead_entry_2ms_output", |b| b.iter(|| gridded.run().unwrap()));
    g.bench_function("warhead_entry_2ms_output_and_table", |b| {
        b.iter(|| {
            let t = gridded.run().unwrap();
            gridded.table(&t).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, setup, entry);
criterion_main!(benches);
