//! One full entry (120 km to impact) of the study's warhead case with the default scenario: wall time per
//! entry, with every integrator step kept and with the 2 ms output grid. The step counts are printed once.
//! `cargo bench -p quatdyn-sim --bench reentry`

use criterion::{criterion_group, criterion_main, Criterion};
use quatdyn_sim::scenario::Scenario;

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

criterion_group!(benches, entry);
criterion_main!(benches);
