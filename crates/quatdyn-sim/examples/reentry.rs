//! Seed 001's study from Rust: the three preset cases with the default scenario, summary and timing.
use std::time::Instant;

use quatdyn_sim::scenario::Scenario;
use quatdyn_sim::summary::Summary;
use quatdyn_sim::vehicle::PRESETS;

fn main() {
    let sc = Scenario::from_toml("").expect("default scenario");
    for name in PRESETS {
        let case = sc.to_case(Some(name)).unwrap();
        let t0 = Instant::now();
        let traj = case.run().unwrap();
        let dt = t0.elapsed();
        let rows = case.table(&traj).unwrap();
        let s = Summary::new(&case, &traj, &case.step_table(&traj).unwrap());
        println!(
            "{name}: {:.1} ms, {} steps ({} rejected), {} samples",
            dt.as_secs_f64() * 1e3,
            traj.n_steps,
            traj.n_rejected,
            rows.len()
        );
        for (k, v, u) in s.items() {
            println!("    {k:<32} {v:>14.6} {u}");
        }
    }
}
