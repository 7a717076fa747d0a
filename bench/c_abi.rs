//! The C-callable attitude steps against the Rust functions they wrap, per step, f32 and f64: RK4 with the
//! stabilizing term (`qd_attitude_rk4_*` vs `kinematics::rk4_step_stabilized`) and the exact constant-rate step
//! (`qd_attitude_exact_*` vs q ⊗ exp(½ω dt)). Each sample chains 1000 steps (q fed back, as a flight loop does).
//! Both sides are called through an opaque function pointer, so neither is inlined into the loop: a C caller
//! cannot inline across the library boundary either. The difference is then the wrapper (pointer reads, null
//! and result checks).
//!
//! `make bench` runs it (crates/quatdyn-c); the ratios printed at the end are criterion's means of this run.
//! Not a test: no assertion on time anywhere.

use std::hint::black_box;
use std::time::Duration;

use criterion::Criterion;
use quatdyn_c::{qd_attitude_exact_d, qd_attitude_exact_f, qd_attitude_rk4_d, qd_attitude_rk4_f, QdStatus};
use quatdyn_rot::kinematics::rk4_step_stabilized;
use quatdyn_rot::{Quaternion, Real, UnitQuaternion};

const STEPS: usize = 1000;

type RustRk4<T> = fn(&Quaternion<T>, &[T; 3], &[T; 3], T, T) -> Quaternion<T>;
type CRk4<T> = unsafe extern "C" fn(*const T, *const T, *const T, T, T, *mut T) -> QdStatus;
type CExact<T> = unsafe extern "C" fn(*const T, *const T, T, *mut T) -> QdStatus;

/// 30 rpm about body z with a slow transverse rate (rad/s), as examples/c/attitude.c.
fn omega_b<T: Real>() -> [T; 3] {
    [T::c(0.05), T::c(-0.02), T::PI()]
}

type Pair<'a> = (&'a str, &'a dyn Fn() -> f64, &'a dyn Fn() -> f64);

fn exact_rust<T: Real>(q: &Quaternion<T>, w: &[T; 3], dt: T) -> Quaternion<T> {
    *q * UnitQuaternion::exp_map(&w.map(|v| v * dt)).quaternion()
}

fn rust_rk4<T: Real>(f: RustRk4<T>) -> [T; 4] {
    let w = black_box(omega_b::<T>());
    let (dt, k) = black_box((T::c(0.01), T::one()));
    let mut q = Quaternion::one();
    for _ in 0..STEPS {
        q = f(&q, &w, &w, dt, k);
    }
    q.to_array()
}

fn c_rk4<T: Real>(f: CRk4<T>) -> [T; 4] {
    let w = black_box(omega_b::<T>());
    let (dt, k) = black_box((T::c(0.01), T::one()));
    let mut q = [T::one(), T::zero(), T::zero(), T::zero()];
    let p = q.as_mut_ptr();
    for _ in 0..STEPS {
        // in place, as a flight loop calls it; SAFETY: p and w point to live arrays of 4 and 3 elements
        if unsafe { f(p, w.as_ptr(), std::ptr::null(), dt, k, p) } != QdStatus::Ok {
            break;
        }
    }
    q
}

fn rust_exact<T: Real>(f: fn(&Quaternion<T>, &[T; 3], T) -> Quaternion<T>) -> [T; 4] {
    let w = black_box(omega_b::<T>());
    let dt = black_box(T::c(0.01));
    let mut q = Quaternion::one();
    for _ in 0..STEPS {
        q = f(&q, &w, dt);
    }
    q.to_array()
}

fn c_exact<T: Real>(f: CExact<T>) -> [T; 4] {
    let w = black_box(omega_b::<T>());
    let dt = black_box(T::c(0.01));
    let mut q = [T::one(), T::zero(), T::zero(), T::zero()];
    let p = q.as_mut_ptr();
    for _ in 0..STEPS {
        // SAFETY: as above
        if unsafe { f(p, w.as_ptr(), dt, p) } != QdStatus::Ok {
            break;
        }
    }
    q
}

fn ns_per_step(id: &str) -> Option<f64> {
    let path = format!("target/criterion/attitude_step/{id}/new/estimates.json");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(&path);
    let text = std::fs::read_to_string(root).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    Some(v["median"]["point_estimate"].as_f64()? / STEPS as f64)
}

/// The fastest of 200 alternating runs of each side (ns per step): on a shared machine the minimum is the
/// estimate least disturbed by other load, and alternating exposes both sides to the same disturbances.
fn interleaved_min(rust: &dyn Fn() -> f64, c: &dyn Fn() -> f64) -> (f64, f64) {
    let time = |f: &dyn Fn() -> f64| {
        let t = std::time::Instant::now();
        black_box(f());
        t.elapsed().as_nanos() as f64 / STEPS as f64
    };
    let (mut r, mut k) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..200 {
        r = r.min(time(rust));
        k = k.min(time(c));
    }
    (r, k)
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    {
        let mut g = c.benchmark_group("attitude_step");
        g.sample_size(30).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
        g.bench_function("rk4_f64_rust", |b| b.iter(|| rust_rk4::<f64>(black_box(rk4_step_stabilized))));
        g.bench_function("rk4_f64_c", |b| b.iter(|| c_rk4::<f64>(black_box(qd_attitude_rk4_d))));
        g.bench_function("rk4_f32_rust", |b| b.iter(|| rust_rk4::<f32>(black_box(rk4_step_stabilized))));
        g.bench_function("rk4_f32_c", |b| b.iter(|| c_rk4::<f32>(black_box(qd_attitude_rk4_f))));
        g.bench_function("exact_f64_rust", |b| b.iter(|| rust_exact::<f64>(black_box(exact_rust))));
        g.bench_function("exact_f64_c", |b| b.iter(|| c_exact::<f64>(black_box(qd_attitude_exact_d))));
        g.bench_function("exact_f32_rust", |b| b.iter(|| rust_exact::<f32>(black_box(exact_rust))));
        g.bench_function("exact_f32_c", |b| b.iter(|| c_exact::<f32>(black_box(qd_attitude_exact_f))));
        g.finish();
    }
    c.final_summary();
    println!(
        "\nper step (ns)   criterion median: Rust   C ABI  C/Rust | fastest of 200 alternating: Rust   C ABI  C/Rust"
    );
    let pairs: [Pair; 4] = [
        ("rk4_f64", &|| rust_rk4::<f64>(black_box(rk4_step_stabilized))[0], &|| {
            c_rk4::<f64>(black_box(qd_attitude_rk4_d))[0]
        }),
        ("rk4_f32", &|| f64::from(rust_rk4::<f32>(black_box(rk4_step_stabilized))[0]), &|| {
            f64::from(c_rk4::<f32>(black_box(qd_attitude_rk4_f))[0])
        }),
        ("exact_f64", &|| rust_exact::<f64>(black_box(exact_rust))[0], &|| {
            c_exact::<f64>(black_box(qd_attitude_exact_d))[0]
        }),
        ("exact_f32", &|| f64::from(rust_exact::<f32>(black_box(exact_rust))[0]), &|| {
            f64::from(c_exact::<f32>(black_box(qd_attitude_exact_f))[0])
        }),
    ];
    for (step, rust, c) in pairs {
        let (mr, mc) = interleaved_min(rust, c);
        match (ns_per_step(&format!("{step}_rust")), ns_per_step(&format!("{step}_c"))) {
            (Some(r), Some(k)) => {
                println!("{step:<10} {r:>24.2} {k:>7.2} {:>7.3} | {mr:>33.2} {mc:>7.2} {:>7.3}", k / r, mc / mr)
            }
            _ => println!("{step:<10} {:>41} | {mr:>33.2} {mc:>7.2} {:>7.3}", "not measured", mc / mr),
        }
    }
}
