//! The unit uniforms of a Monte Carlo run, bit for bit those of numpy's
//! `default_rng(SeedSequence(seed, spawn_key=(0, i))).random(d)`, without a generator object per run: numpy's
//! `SeedSequence` entropy pool (O'Neill's seed_seq hashing, numpy/random/bit_generator.pyx), its state words
//! seeding PCG64 (XSL-RR 128/64, O'Neill 2014, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
//! Algorithms for Random Number Generation", §6.3), and numpy's double from the top 53 bits.
//!
//! ```
//! use quatdyn_sim::sampling::run_uniforms;
//! // numpy: np.random.default_rng(np.random.SeedSequence(0, spawn_key=(0, 0))).random(2)
//! let u = run_uniforms(0, 0, 2);
//! assert!(u.iter().all(|u| (0.0..1.0).contains(u)));
//! ```

const INIT_A: u32 = 0x43b0_d7e5;
const MULT_A: u32 = 0x931e_8875;
const INIT_B: u32 = 0x8b51_f9dd;
const MULT_B: u32 = 0x58f3_8ded;
const MIX_MULT_L: u32 = 0xca01_f9dd;
const MIX_MULT_R: u32 = 0x4973_f715;
const XSHIFT: u32 = 16;
const POOL: usize = 4;
/// PCG's default 128-bit multiplier (O'Neill 2014, pcg_variants.h `PCG_DEFAULT_MULTIPLIER_128`).
const PCG_MULT: u128 = 0x2360_ed05_1fc6_5da4_4385_df64_9fcc_f645;

/// An integer's 32-bit words, least significant first (numpy's `_coerce_to_uint32_array`; 0 is one word).
fn words(mut x: u64, out: &mut Vec<u32>) {
    loop {
        out.push(x as u32);
        x >>= 32;
        if x == 0 {
            break;
        }
    }
}

/// numpy's `SeedSequence(entropy, spawn_key)` entropy pool.
fn pool(entropy: u64, spawn_key: &[u64]) -> [u32; POOL] {
    let mut run = Vec::with_capacity(8);
    words(entropy, &mut run);
    let mut spawn = Vec::with_capacity(4);
    for &k in spawn_key {
        words(k, &mut spawn);
    }
    // the run entropy is padded to the pool size when a spawn key follows it
    if !spawn.is_empty() && run.len() < POOL {
        run.resize(POOL, 0);
    }
    run.extend_from_slice(&spawn);
    let mut hash_const = INIT_A;
    let mut hashmix = |v: u32| {
        let mut v = v ^ hash_const;
        hash_const = hash_const.wrapping_mul(MULT_A);
        v = v.wrapping_mul(hash_const);
        v ^ (v >> XSHIFT)
    };
    let mix = |x: u32, y: u32| {
        let r = MIX_MULT_L.wrapping_mul(x).wrapping_sub(MIX_MULT_R.wrapping_mul(y));
        r ^ (r >> XSHIFT)
    };
    let mut p = [0u32; POOL];
    for (i, slot) in p.iter_mut().enumerate() {
        *slot = hashmix(run.get(i).copied().unwrap_or(0));
    }
    for src in 0..POOL {
        for dst in 0..POOL {
            if src != dst {
                p[dst] = mix(p[dst], hashmix(p[src]));
            }
        }
    }
    for &e in &run[POOL.min(run.len())..] {
        for slot in p.iter_mut() {
            *slot = mix(*slot, hashmix(e));
        }
    }
    p
}

/// numpy's `SeedSequence.generate_state(4, np.uint64)`.
fn state_u64(p: &[u32; POOL]) -> [u64; 4] {
    let mut hash_const = INIT_B;
    let mut w = [0u32; 8];
    for (i, slot) in w.iter_mut().enumerate() {
        let mut v = p[i % POOL] ^ hash_const;
        hash_const = hash_const.wrapping_mul(MULT_B);
        v = v.wrapping_mul(hash_const);
        *slot = v ^ (v >> XSHIFT);
    }
    core::array::from_fn(|k| u64::from(w[2 * k]) | (u64::from(w[2 * k + 1]) << 32))
}

/// PCG64 (XSL-RR 128/64) as numpy seeds it from a `SeedSequence`.
struct Pcg64 {
    state: u128,
    inc: u128,
}

impl Pcg64 {
    fn seeded(s: [u64; 4]) -> Self {
        // pcg64_set_seed: state = (s0 << 64) | s1, sequence = (s2 << 64) | s3; pcg_setseq_128_srandom_r
        let (init_state, init_seq) =
            ((u128::from(s[0]) << 64) | u128::from(s[1]), (u128::from(s[2]) << 64) | u128::from(s[3]));
        let mut g = Pcg64 { state: 0, inc: (init_seq << 1) | 1 };
        g.step();
        g.state = g.state.wrapping_add(init_state);
        g.step();
        g
    }

    fn step(&mut self) {
        self.state = self.state.wrapping_mul(PCG_MULT).wrapping_add(self.inc);
    }

    fn next_u64(&mut self) -> u64 {
        self.step();
        let s = self.state;
        ((s >> 64) as u64 ^ s as u64).rotate_right((s >> 122) as u32)
    }

    /// numpy's `random()`: the top 53 bits over 2^53.
    fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }
}

/// Run `run`'s `dim` unit uniforms of a study seeded `seed`: numpy's
/// `default_rng(SeedSequence(seed, spawn_key=(0, run))).random(dim)`.
#[must_use]
pub fn run_uniforms(seed: u64, run: u64, dim: usize) -> Vec<f64> {
    let mut g = Pcg64::seeded(state_u64(&pool(seed, &[0, run])));
    (0..dim).map(|_| g.next_f64()).collect()
}
