//! The fuzz harnesses on stable, in `cargo test`: every committed corpus and regression input (fuzz/seeds,
//! fuzz/regressions), then a seeded random smoke run of each harness. `make fuzz` runs them under libFuzzer.

use std::path::Path;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn replay(target: &str, harness: fn(&[u8])) -> usize {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let mut n = 0;
    for dir in ["seeds", "regressions"] {
        let Ok(entries) = std::fs::read_dir(root.join(dir).join(target)) else { continue };
        for e in entries.flatten() {
            harness(&std::fs::read(e.path()).unwrap());
            n += 1;
        }
    }
    n
}

/// Random inputs: bytes, and for text targets mutations of the corpus (byte flips, cuts, insertions).
fn smoke(target: &str, harness: fn(&[u8]), runs: usize, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds").join(target);
    let seeds: Vec<Vec<u8>> = std::fs::read_dir(root)
        .map(|d| d.flatten().map(|e| std::fs::read(e.path()).unwrap()).collect())
        .unwrap_or_default();
    for _ in 0..runs {
        let mut input: Vec<u8> = if !seeds.is_empty() && rng.random_bool(0.7) {
            seeds[rng.random_range(0..seeds.len())].clone()
        } else {
            (0..rng.random_range(0..96)).map(|_| rng.random()).collect()
        };
        for _ in 0..rng.random_range(0..4) {
            if input.is_empty() {
                break;
            }
            let i = rng.random_range(0..input.len());
            match rng.random_range(0..3) {
                0 => input[i] ^= 1 << rng.random_range(0..8),
                1 => input.truncate(i),
                _ => input.insert(i, rng.random()),
            }
        }
        harness(&input);
    }
}

#[test]
fn scenario_corpus_and_smoke() {
    assert!(replay("scenario", quatdyn_fuzz::scenario) >= 3);
    smoke("scenario", quatdyn_fuzz::scenario, 300, 1);
}

#[test]
fn conversions_corpus_and_smoke() {
    replay("conversions", quatdyn_fuzz::conversions);
    smoke("conversions", quatdyn_fuzz::conversions, 20_000, 2);
}

#[test]
fn filters_corpus_and_smoke() {
    replay("filters", quatdyn_fuzz::filters);
    smoke("filters", quatdyn_fuzz::filters, 20_000, 3);
}
