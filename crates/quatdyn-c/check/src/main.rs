//! Writes `golden.h` for the C test (tests/c/test_quatdyn.c): inputs and the results of the Rust core functions
//! each C entry point wraps, called directly from Rust, as IEEE bit patterns so the C side can ask for bit
//! identity. Run by `make test-c` into the build directory: the golden values come from the same build of the
//! core as the static library, which is what a bit-for-bit comparison needs.
//!
//! Row layouts (one row per case, `G_<function>_<d|f>`) are documented beside each writer and read in the same
//! order by tests/c/checks.inc.

use std::fmt::Write as _;

use quatdyn_est::fixed::{self, Sq, CAPACITY};
use quatdyn_rot::eom::Inertia;
use quatdyn_rot::kinematics::rk4_step_stabilized;
use quatdyn_rot::{EulerSequence, Quaternion, Real, UnitQuaternion};

/// The 24 sequences, intrinsic then extrinsic, in the order the C test reads them.
const SEQUENCES: [&str; 24] = [
    "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ", "xyz", "xzy", "yxz", "yzx",
    "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz",
];

trait Bits: Real {
    const SUFFIX: &'static str;
    const C_BITS: &'static str;
    fn hex(self) -> String;
}
impl Bits for f64 {
    const SUFFIX: &'static str = "d";
    const C_BITS: &'static str = "uint64_t";
    fn hex(self) -> String {
        format!("0x{:016x}u", self.to_bits())
    }
}
impl Bits for f32 {
    const SUFFIX: &'static str = "f";
    const C_BITS: &'static str = "uint32_t";
    fn hex(self) -> String {
        format!("0x{:08x}u", self.to_bits())
    }
}

/// xorshift64*: reproducible inputs without a dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn sym(&mut self, a: f64) -> f64 {
        a * (2.0 * self.next() - 1.0)
    }
    fn quat<T: Real>(&mut self) -> [T; 4] {
        core::array::from_fn(|_| T::c(self.sym(1.0)))
    }
    fn vec<T: Real>(&mut self, a: f64) -> [T; 3] {
        core::array::from_fn(|_| T::c(self.sym(a)))
    }
}

struct Table<T> {
    name: &'static str,
    width: usize,
    rows: Vec<Vec<T>>,
}

impl<T: Bits> Table<T> {
    fn new(name: &'static str, width: usize) -> Self {
        Self { name, width, rows: Vec::new() }
    }
    fn row(&mut self, parts: &[&[T]]) {
        let r: Vec<T> = parts.iter().flat_map(|p| p.iter().copied()).collect();
        assert_eq!(r.len(), self.width, "{}: row width", self.name);
        self.rows.push(r);
    }
    fn emit(&self, out: &mut String) {
        let (s, bits) = (T::SUFFIX, T::C_BITS);
        let _ = writeln!(out, "#define G_{}_ROWS_{s} {}", self.name, self.rows.len());
        let _ = writeln!(out, "static const {bits} G_{}_{s}[{}][{}] = {{", self.name, self.rows.len(), self.width);
        for r in &self.rows {
            let cells: Vec<String> = r.iter().map(|v| v.hex()).collect();
            let _ = writeln!(out, "  {{{}}},", cells.join(", "));
        }
        let _ = writeln!(out, "}};");
    }
}

fn unit<T: Real>(q: [T; 4]) -> UnitQuaternion<T> {
    UnitQuaternion::new_normalize(Quaternion::from_array(q)).expect("golden inputs are non-zero")
}

fn flat<T: Real>(m: &[[T; 3]; 3]) -> [T; 9] {
    [m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]]
}

fn mat<T: Real>(m: &[T; 9]) -> [[T; 3]; 3] {
    [[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]]
}

fn flag<T: Real>(b: bool) -> T {
    if b {
        T::one()
    } else {
        T::zero()
    }
}

/// Attitudes worth pinning beside random ones: identity, half turns about each axis and an oblique one, and
/// a quaternion that is far from unit (the C functions normalize it first).
fn special_quats<T: Real>() -> Vec<[T; 4]> {
    let h = T::c(core::f64::consts::FRAC_1_SQRT_2);
    let (o, z) = (T::one(), T::zero());
    vec![
        [o, z, z, z],
        [z, o, z, z],
        [z, z, o, z],
        [z, z, z, o],
        [z, h, h, z],
        [h, z, z, h],
        [T::c(3.0), o, -o, T::c(0.5)],
    ]
}

fn tables<T: Bits>(out: &mut String) {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut quats = special_quats::<T>();
    quats.extend((0..40).map(|_| rng.quat::<T>()));

    // a[4] b[4] | a ⊗ b [4]
    let mut mul = Table::<T>::new("quat_mul", 12);
    // q[4] | q* [4], q/|q| [4]
    let mut conj = Table::<T>::new("quat_conj_normalize", 12);
    // q[4] v[3] | q⊗v⊗q* [3], q*⊗v⊗q [3]
    let mut rot = Table::<T>::new("quat_rotate", 13);
    // q[4] | R [9] | quaternion of R [4]
    let mut matrix = Table::<T>::new("quat_matrix", 17);
    // q[4] | rotvec [3] | quaternion of rotvec [4]
    let mut rotvec = Table::<T>::new("quat_rotvec", 11);
    // q[4] | ypr [3] gimbal [1] | quaternion of ypr [4]
    let mut ypr = Table::<T>::new("quat_ypr", 12);
    // q0[4] q1[4] t | slerp [4]
    let mut slerp = Table::<T>::new("quat_slerp", 13);
    for (i, q) in quats.iter().enumerate() {
        let b = quats[(i * 7 + 3) % quats.len()];
        mul.row(&[q, &b, &(Quaternion::from_array(*q) * Quaternion::from_array(b)).to_array()]);
        let u = unit(*q);
        conj.row(&[q, &Quaternion::from_array(*q).conj().to_array(), &u.to_array()]);
        let v = rng.vec::<T>(10.0);
        rot.row(&[q, &v, &u.rotate_vector(v).0, &u.transform_frame(v).0]);
        let m = u.to_matrix();
        matrix.row(&[q, &flat(&m.0), &UnitQuaternion::from_matrix(&m.0).expect("a rotation").to_array()]);
        let r = u.to_rotation_vector();
        rotvec.row(&[q, &r.0, &UnitQuaternion::from_rotation_vector(r).expect("finite").to_array()]);
        let e = u.to_yaw_pitch_roll();
        let back = UnitQuaternion::from_yaw_pitch_roll(e.angles[0], e.angles[1], e.angles[2]).expect("finite");
        ypr.row(&[q, &e.angles, &[flag(e.gimbal_lock)], &back.to_array()]);
        let t = T::c(rng.sym(1.5) + 0.5);
        slerp.row(&[q, &b, &[t], &u.slerp(&unit(b), t).to_array()]);
    }
    // pitch at ±90° exactly: gimbal lock
    for pitch in [90.0f64, -90.0] {
        let q = UnitQuaternion::from_yaw_pitch_roll(T::c(0.3), T::c(pitch.to_radians()), T::c(-0.2)).expect("finite");
        // the C function normalizes its input first, so the golden value does too
        let e = unit(q.to_array()).to_yaw_pitch_roll();
        let back = UnitQuaternion::from_yaw_pitch_roll(e.angles[0], e.angles[1], e.angles[2]).expect("finite");
        ypr.row(&[&q.to_array(), &e.angles, &[flag(e.gimbal_lock)], &back.to_array()]);
    }

    // sequence index, q[4] | angles [3] gimbal [1] | quaternion of the angles [4]
    let mut euler = Table::<T>::new("quat_euler", 13);
    for (k, s) in SEQUENCES.iter().enumerate() {
        let seq = EulerSequence::parse(s).expect("valid");
        let mut qs: Vec<[T; 4]> = (0..4).map(|_| rng.quat::<T>()).collect();
        // the middle angle at its singular value: 0 for proper sequences, π/2 for Tait–Bryan
        let middle = if seq.is_proper() { 0.0 } else { core::f64::consts::FRAC_PI_2 };
        qs.push(UnitQuaternion::from_euler(seq, [T::c(0.4), T::c(middle), T::c(0.1)]).expect("finite").to_array());
        for q in qs {
            let e = unit(q).to_euler(seq);
            let back = UnitQuaternion::from_euler(seq, e.angles).expect("finite");
            euler.row(&[&[T::c(k as f64)], &q, &e.angles, &[flag(e.gimbal_lock)], &back.to_array()]);
        }
    }

    // q[4] ω0[3] ω1[3] dt gain | exact (with ω0) [4], rk4 [4]
    let mut step = Table::<T>::new("attitude_step", 20);
    for i in 0..24 {
        let q = if i % 3 == 0 { unit(rng.quat::<T>()).to_array() } else { rng.quat::<T>() };
        let (w0, w1) = (rng.vec::<T>(3.0), rng.vec::<T>(3.0));
        let dt = T::c([0.01, 0.001, 0.1, -0.01][i % 4]);
        let gain = T::c([0.0, 1.0, 10.0][i % 3]);
        let exact =
            Quaternion::from_array(q) * UnitQuaternion::exp_map(&core::array::from_fn(|k| w0[k] * dt)).quaternion();
        let rk4 = rk4_step_stabilized(&Quaternion::from_array(q), &w0, &w1, dt, gain);
        step.row(&[&q, &w0, &w1, &[dt, gain], &exact.to_array(), &rk4.to_array()]);
    }

    // J[9] q[4] ω[3] τ[3] dt gain | J⁻¹ [9], Euler step ω [3], coupled step q [4] ω [3]
    let mut dynamics = Table::<T>::new("dynamics", 40);
    let bodies: [[f64; 9]; 3] = [
        [1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0],
        [10.0, 0.5, -0.2, 0.5, 8.0, 0.3, -0.2, 0.3, 5.0],
        [0.02, 0.0, 0.0, 0.0, 0.02, 0.0, 0.0, 0.0, 0.035],
    ];
    for (i, jb) in bodies.iter().cycle().take(12).enumerate() {
        let j: [T; 9] = jb.map(T::c);
        let body = Inertia::new(mat(&j)).expect("valid inertia");
        let (q, w, tau) = (unit(rng.quat::<T>()).to_array(), rng.vec::<T>(2.0), rng.vec::<T>(0.1));
        let (dt, gain) = (T::c([0.01, 0.001][i % 2]), T::c([0.0, 1.0][(i / 2) % 2]));
        let w_e = body.rk4_omega_step(&w, &tau, dt);
        let (qn, wn) = body.rk4_step(&Quaternion::from_array(q), &w, &tau, dt, gain);
        dynamics.row(&[&j, &q, &w, &tau, &[dt, gain], &flat(&body.j_inv_b().0), &w_e.0, &qn.to_array(), &wn.0]);
    }

    for t in [&mul, &conj, &rot, &matrix, &rotvec, &ypr, &slerp, &euler, &step, &dynamics] {
        t.emit(out);
    }
    kalman::<T>(&mut rng, out);
}

/// A flat record per case: n, m, x[n], P[n²], Φ[n²], Q[n²], z[m], H[m·n], R[m²], then the results:
/// predict x[n] P[n²]; Joseph update of the prediction x[n] P[n²] ν[m] nis; U-D factors of the prediction
/// U[n²] d[n]; U-D predict from the factors of P: x[n] U[n²] d[n]; U-D update of that x[n] U[n²] d[n] ν[m] nis;
/// its covariance P[n²].
fn kalman<T: Bits>(rng: &mut Rng, out: &mut String) {
    let mut flat_rows: Vec<T> = Vec::new();
    let mut cases = 0;
    for &(n, m) in &[(1usize, 1usize), (2, 1), (4, 2), (6, 3), (9, 6), (12, 6), (3, 5), (12, 12)] {
        let sq = |rng: &mut Rng, a: f64| -> Sq<T, CAPACITY> {
            let mut s = [[T::zero(); CAPACITY]; CAPACITY];
            for row in s.iter_mut().take(n.max(m)) {
                for v in row.iter_mut().take(n.max(m)) {
                    *v = T::c(rng.sym(a));
                }
            }
            s
        };
        let spd = |rng: &mut Rng, k: usize, a: f64| -> Sq<T, CAPACITY> {
            // A Aᵀ + k·I scaled: symmetric positive definite
            let g = sq(rng, 1.0);
            let mut s = fixed::mul_t(&g, &g, k, k, k);
            for (i, row) in s.iter_mut().enumerate().take(k) {
                row[i] = row[i] + T::c(0.5);
                for v in row.iter_mut().take(k) {
                    *v = *v * T::c(a);
                }
            }
            s
        };
        let mut x = [T::zero(); CAPACITY];
        for v in x.iter_mut().take(n) {
            *v = T::c(rng.sym(5.0));
        }
        let p = spd(rng, n, 2.0);
        let mut phi = sq(rng, 0.2);
        for (i, row) in phi.iter_mut().enumerate().take(n) {
            row[i] = row[i] + T::one();
        }
        let q = spd(rng, n, 0.01);
        let mut z = [T::zero(); CAPACITY];
        for v in z.iter_mut().take(m) {
            *v = T::c(rng.sym(5.0));
        }
        let h = sq(rng, 1.0);
        let r = spd(rng, m, 0.1);

        let (xp, pp) = fixed::predict(&x, &p, &phi, &q, n).expect("golden predict");
        let up = fixed::joseph_update(&xp, &pp, &z, &h, &r, n, m).expect("golden Joseph update");
        let (uf, df) = fixed::ud_factor(&pp, n).expect("golden U-D factor");
        let (u0, d0) = fixed::ud_factor(&p, n).expect("golden U-D factor of P");
        let pr = fixed::ud_predict(&x, &u0, &d0, &phi, &q, n).expect("golden U-D predict");
        let (xu, uu, du) = (pr.x, pr.u, pr.d);
        let uu_up = fixed::ud_update(&xu, &uu, &du, &z, &h, &r, n, m).expect("golden U-D update");
        let pc = fixed::ud_covariance(&uu_up.u, &uu_up.d, n);

        let block = |a: &Sq<T, CAPACITY>, rows: usize, cols: usize| -> Vec<T> {
            a.iter().take(rows).flat_map(|row| row[..cols].iter().copied()).collect()
        };
        let mut rec: Vec<T> = vec![T::c(n as f64), T::c(m as f64)];
        rec.extend(&x[..n]);
        for (a, rr, cc) in [(&p, n, n), (&phi, n, n), (&q, n, n)] {
            rec.extend(block(a, rr, cc));
        }
        rec.extend(&z[..m]);
        rec.extend(block(&h, m, n));
        rec.extend(block(&r, m, m));
        rec.extend(&xp[..n]);
        rec.extend(block(&pp, n, n));
        rec.extend(&up.x[..n]);
        rec.extend(block(&up.p, n, n));
        rec.extend(&up.innovation[..m]);
        rec.push(up.nis);
        rec.extend(block(&uf, n, n));
        rec.extend(&df[..n]);
        rec.extend(&xu[..n]);
        rec.extend(block(&uu, n, n));
        rec.extend(&du[..n]);
        rec.extend(&uu_up.x[..n]);
        rec.extend(block(&uu_up.u, n, n));
        rec.extend(&uu_up.d[..n]);
        rec.extend(&uu_up.innovation[..m]);
        rec.push(uu_up.nis);
        rec.extend(block(&pc, n, n));
        flat_rows.extend(rec);
        cases += 1;
    }
    let (s, bits) = (T::SUFFIX, T::C_BITS);
    let _ = writeln!(out, "#define G_kf_CASES_{s} {cases}");
    let _ = writeln!(out, "static const {bits} G_kf_{s}[{}] = {{", flat_rows.len());
    for chunk in flat_rows.chunks(8) {
        let cells: Vec<String> = chunk.iter().map(|v| v.hex()).collect();
        let _ = writeln!(out, "  {},", cells.join(", "));
    }
    let _ = writeln!(out, "}};");
}

fn main() {
    let path = std::env::args().nth(1).unwrap_or_else(|| "golden.h".into());
    let mut out =
        String::from("/* Generated by quatdyn-c-check (crates/quatdyn-c/check/src/main.rs); do not edit. */\n");
    out.push_str("#include <stdint.h>\n");
    let seqs: Vec<String> = SEQUENCES.iter().map(|s| format!("\"{s}\"")).collect();
    let _ = writeln!(out, "static const char *const G_SEQUENCES[24] = {{{}}};", seqs.join(", "));
    tables::<f64>(&mut out);
    tables::<f32>(&mut out);
    // written whole, then renamed: an interrupted run leaves no half-written header
    let tmp = format!("{path}.tmp");
    if let Err(e) = std::fs::write(&tmp, out).and_then(|()| std::fs::rename(&tmp, &path)) {
        eprintln!("quatdyn-c-check: cannot write {path}: {e}");
        std::process::exit(1);
    }
}
