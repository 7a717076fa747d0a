//! Rotation-core throughput against nalgebra 0.35 and glam 0.34 (f64), over arrays of 1e6 rotations.
//!
//! `make bench` runs it. Criterion measures every (operation, library) pair; at the end the mean ns/item of each
//! is read back from criterion's own estimates and printed as quatdyn / fastest-peer ratios.
//! Not a test: no assertion on time anywhere.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput};
use glam::{DMat3, DQuat, DVec3, EulerRot};
use nalgebra::{Rotation3, UnitQuaternion as NaQuat, Vector3};
use quatdyn_rot::{EulerSequence, UnitQuaternion};
use rand::{RngExt, SeedableRng};

const N: usize = 1_000_000;
const OPS: [&str; 8] =
    ["compose", "rotate_vector", "to_matrix", "from_matrix", "to_euler_ZYX", "from_euler_ZYX", "slerp", "inverse"];

struct Data {
    a: Vec<UnitQuaternion<f64>>,
    b: Vec<UnitQuaternion<f64>>,
    v: Vec<[f64; 3]>,
    m: Vec<[[f64; 3]; 3]>,
    e: Vec<[f64; 3]>,
    na_a: Vec<NaQuat<f64>>,
    na_b: Vec<NaQuat<f64>>,
    na_v: Vec<Vector3<f64>>,
    na_m: Vec<Rotation3<f64>>,
    gl_a: Vec<DQuat>,
    gl_b: Vec<DQuat>,
    gl_v: Vec<DVec3>,
    gl_m: Vec<DMat3>,
}

fn data() -> Data {
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let mut rq = || {
        UnitQuaternion::from_wxyz(
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
        )
        .unwrap()
    };
    let a: Vec<_> = (0..N).map(|_| rq()).collect();
    let b: Vec<_> = (0..N).map(|_| rq()).collect();
    let v: Vec<[f64; 3]> = b.iter().map(|q| q.to_rotation_vector().0).collect();
    let m: Vec<_> = a.iter().map(|q| q.to_matrix().0).collect();
    let seq = EulerSequence::parse("ZYX").unwrap();
    let e: Vec<_> = a.iter().map(|q| q.to_euler(seq).angles).collect();
    let na = |q: &UnitQuaternion<f64>| {
        let [w, x, y, z] = q.to_array();
        NaQuat::new_unchecked(nalgebra::Quaternion::new(w, x, y, z))
    };
    let gl = |q: &UnitQuaternion<f64>| {
        let [w, x, y, z] = q.to_array();
        DQuat::from_xyzw(x, y, z, w)
    };
    Data {
        na_a: a.iter().map(na).collect(),
        na_b: b.iter().map(na).collect(),
        na_v: v.iter().map(|v| Vector3::new(v[0], v[1], v[2])).collect(),
        na_m: a.iter().map(|q| na(q).to_rotation_matrix()).collect(),
        gl_a: a.iter().map(gl).collect(),
        gl_b: b.iter().map(gl).collect(),
        gl_v: v.iter().map(|v| DVec3::new(v[0], v[1], v[2])).collect(),
        gl_m: a.iter().map(|q| DMat3::from_quat(gl(q))).collect(),
        a,
        b,
        v,
        m,
        e,
    }
}

macro_rules! map_into {
    ($out:expr, $iter:expr) => {{
        for (o, x) in $out.iter_mut().zip($iter) {
            *o = x.into();
        }
        black_box(&$out);
    }};
}

fn benches(c: &mut Criterion, d: &Data) {
    let seq = EulerSequence::parse("ZYX").unwrap();
    let mut q_out = vec![UnitQuaternion::<f64>::identity(); N];
    let mut v_out = vec![[0.0f64; 3]; N];
    let mut m_out = vec![[[0.0f64; 3]; 3]; N];
    let mut na_q = vec![NaQuat::<f64>::identity(); N];
    let mut na_v = vec![Vector3::<f64>::zeros(); N];
    let mut na_m = vec![Rotation3::<f64>::identity(); N];
    let mut na_e = vec![(0.0f64, 0.0f64, 0.0f64); N];
    let mut gl_q = vec![DQuat::IDENTITY; N];
    let mut gl_v = vec![DVec3::ZERO; N];
    let mut gl_m = vec![DMat3::IDENTITY; N];
    let mut gl_e = vec![(0.0f64, 0.0f64, 0.0f64); N];

    for op in OPS {
        let mut g = c.benchmark_group(op);
        g.throughput(Throughput::Elements(N as u64));
        g.sample_size(15).warm_up_time(Duration::from_millis(700)).measurement_time(Duration::from_secs(2));
        match op {
            "compose" => {
                g.bench_function("quatdyn", |bn| {
                    bn.iter(|| map_into!(q_out, d.a.iter().zip(&d.b).map(|(a, b)| *a * *b)))
                });
                g.bench_function("nalgebra", |bn| {
                    bn.iter(|| map_into!(na_q, d.na_a.iter().zip(&d.na_b).map(|(a, b)| a * b)))
                });
                g.bench_function("glam", |bn| {
                    bn.iter(|| map_into!(gl_q, d.gl_a.iter().zip(&d.gl_b).map(|(a, b)| *a * *b)))
                });
            }
            "rotate_vector" => {
                g.bench_function("quatdyn", |bn| {
                    bn.iter(|| map_into!(v_out, d.a.iter().zip(&d.v).map(|(a, v)| a.rotate_vector(*v))))
                });
                g.bench_function("nalgebra", |bn| {
                    bn.iter(|| map_into!(na_v, d.na_a.iter().zip(&d.na_v).map(|(a, v)| a * v)))
                });
                g.bench_function("glam", |bn| {
                    bn.iter(|| map_into!(gl_v, d.gl_a.iter().zip(&d.gl_v).map(|(a, v)| *a * *v)))
                });
            }
            "to_matrix" => {
                g.bench_function("quatdyn", |bn| bn.iter(|| map_into!(m_out, d.a.iter().map(|a| a.to_matrix()))));
                g.bench_function("nalgebra", |bn| {
                    bn.iter(|| map_into!(na_m, d.na_a.iter().map(|a| a.to_rotation_matrix())))
                });
                g.bench_function("glam", |bn| bn.iter(|| map_into!(gl_m, d.gl_a.iter().map(|a| DMat3::from_quat(*a)))));
            }
            "from_matrix" => {
                g.bench_function("quatdyn", |bn| {
                    bn.iter(|| map_into!(q_out, d.m.iter().map(UnitQuaternion::from_matrix_unchecked)))
                });
                g.bench_function("nalgebra", |bn| {
                    bn.iter(|| map_into!(na_q, d.na_m.iter().map(NaQuat::from_rotation_matrix)))
                });
                g.bench_function("glam", |bn| bn.iter(|| map_into!(gl_q, d.gl_m.iter().map(|m| DQuat::from_mat3(m)))));
                g.bench_function(BenchmarkId::new("quatdyn", "checked"), |bn| {
                    bn.iter(|| map_into!(q_out, d.m.iter().map(|m| UnitQuaternion::from_matrix(m).unwrap())))
                });
            }
            "to_euler_ZYX" => {
                g.bench_function("quatdyn", |bn| {
                    bn.iter(|| map_into!(v_out, d.a.iter().map(|a| a.to_euler(seq).angles)))
                });
                g.bench_function("nalgebra", |bn| bn.iter(|| map_into!(na_e, d.na_a.iter().map(|a| a.euler_angles()))));
                g.bench_function("glam", |bn| {
                    bn.iter(|| map_into!(gl_e, d.gl_a.iter().map(|a| a.to_euler(EulerRot::ZYX))))
                });
            }
            "from_euler_ZYX" => {
                g.bench_function("quatdyn", |bn| {
                    bn.iter(|| map_into!(q_out, d.e.iter().map(|e| UnitQuaternion::from_euler(seq, *e).unwrap())))
                });
                g.bench_function("nalgebra", |bn| {
                    bn.iter(|| map_into!(na_q, d.e.iter().map(|e| NaQuat::from_euler_angles(e[2], e[1], e[0]))))
                });
                g.bench_function("glam", |bn| {
                    bn.iter(|| map_into!(gl_q, d.e.iter().map(|e| DQuat::from_euler(EulerRot::ZYX, e[0], e[1], e[2]))))
                });
            }
            "slerp" => {
                g.bench_function("quatdyn", |bn| {
                    bn.iter(|| map_into!(q_out, d.a.iter().zip(&d.b).map(|(a, b)| a.slerp(b, 0.3))))
                });
                g.bench_function("nalgebra", |bn| {
                    bn.iter(|| map_into!(na_q, d.na_a.iter().zip(&d.na_b).map(|(a, b)| a.slerp(b, 0.3))))
                });
                g.bench_function("glam", |bn| {
                    bn.iter(|| map_into!(gl_q, d.gl_a.iter().zip(&d.gl_b).map(|(a, b)| a.slerp(*b, 0.3))))
                });
            }
            "inverse" => {
                g.bench_function("quatdyn", |bn| bn.iter(|| map_into!(q_out, d.a.iter().map(|a| a.inverse()))));
                g.bench_function("nalgebra", |bn| bn.iter(|| map_into!(na_q, d.na_a.iter().map(|a| a.inverse()))));
                g.bench_function("glam", |bn| bn.iter(|| map_into!(gl_q, d.gl_a.iter().map(|a| a.inverse()))));
            }
            _ => unreachable!(),
        }
        g.finish();
    }
}

/// Mean ns per item from criterion's estimates file for group/function.
fn ns_per_item(group: &str, func: &str) -> Option<f64> {
    let dir = std::env::var("CARGO_TARGET_DIR")
        .unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/../../target").into());
    let path = format!("{dir}/criterion/{group}/{func}/new/estimates.json");
    let text = std::fs::read_to_string(path).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    Some(v["mean"]["point_estimate"].as_f64()? / N as f64)
}

fn main() {
    let d = data();
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c, &d);
    c.final_summary();
    println!("\nns/item over {N} f64 rotations (criterion means); ratio = quatdyn / fastest peer (goal ≤ 1.20)");
    println!("{:<16} {:>9} {:>9} {:>9} {:>7}", "operation", "quatdyn", "nalgebra", "glam", "ratio");
    for op in OPS {
        let (q, n, g) = (ns_per_item(op, "quatdyn"), ns_per_item(op, "nalgebra"), ns_per_item(op, "glam"));
        match (q, n, g) {
            (Some(q), Some(n), Some(g)) => {
                println!("{op:<16} {q:>9.2} {n:>9.2} {g:>9.2} {:>7.2}", q / n.min(g));
            }
            _ => println!("{op:<16} (not measured in this run)"),
        }
    }
    if let Some(ch) = ns_per_item("from_matrix", "quatdyn/checked") {
        println!("from_matrix with the orthogonality and det checks: {ch:.2} ns/item");
    }
}
