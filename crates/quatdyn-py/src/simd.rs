//! Across-item SIMD for the hot `Rotation` and `RigidTransform` kernels. Most are a loop over items whose body
//! has no branch and no early return (a failing item only clears a flag), compiled inside [`vectorized`] for
//! AVX2 or AVX-512 when the CPU has them, so the compiler computes 4 or 8 items per instruction; `compose` and
//! `normalize` transpose four quaternions into AVX2 registers by hand (module `avx2`), because the compiler packs
//! one item's components instead. The operations are the scalar formulas', in the same order and without fused
//! multiply-adds, so results do not depend on the instruction set. A chunk whose flag is cleared is recomputed by
//! the per-item scalar path, which reports the first failing item.

use pyo3::prelude::*;
use quatdyn_rot::RotError;

use crate::ffi::*;

/// Which vector width a kernel prefers: AVX-512 pays where the loop is arithmetic (atan2, the rotation of a
/// vector); where it is bound by division and square root it is slower than AVX2 here (bench/python_peers.py).
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Width {
    Avx2,
    Avx512,
}

/// The widest instruction set in use: the CPU's (std's cached check), capped by the environment variable
/// `QUATDYN_SIMD` = `avx2` or `none` when set (read once), so that every path can be tested on one machine.
#[cfg(target_arch = "x86_64")]
fn level() -> u8 {
    static LEVEL: std::sync::OnceLock<u8> = std::sync::OnceLock::new();
    *LEVEL.get_or_init(|| {
        let cpu = if std::arch::is_x86_feature_detected!("avx512f") {
            2
        } else if std::arch::is_x86_feature_detected!("avx2") {
            1
        } else {
            0
        };
        let cap = match std::env::var("QUATDYN_SIMD").as_deref() {
            Ok("none") => 0,
            Ok("avx2") => 1,
            _ => 2,
        };
        cpu.min(cap)
    })
}

#[cfg(target_arch = "x86_64")]
fn has_avx512() -> bool {
    level() >= 2
}

#[cfg(target_arch = "x86_64")]
fn has_avx2() -> bool {
    level() >= 1
}

/// Runs `f` compiled for the widest instruction set in use ([`level`]) up to `width`; elsewhere
/// as built (SSE2 on x86-64). `f` must be `#[inline(always)]` down to its arithmetic, so that it is generated
/// inside the target-feature function.
#[inline(always)]
pub fn vectorized<R>(width: Width, f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx512f")]
        fn with_avx512<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        #[target_feature(enable = "avx2")]
        fn with_avx2<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        if width == Width::Avx512 && has_avx512() {
            // SAFETY: the CPU has been found to support AVX-512F
            return unsafe { with_avx512(f) };
        }
        if has_avx2() {
            // SAFETY: the CPU has been found to support AVX2
            return unsafe { with_avx2(f) };
        }
    }
    let _ = width;
    f()
}

/// `ffi::map2` through a vectorized loop: `f` gives an item's result and whether it is valid, `g` is the scalar
/// path for a chunk with an invalid item (it reports the first one's error); `tails` are the operands' item
/// shapes (KA and KB numbers).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn map2_vectorized<'py, const KA: usize, const KB: usize, const O: usize, F, G>(
    py: Python<'py>,
    (a, b): (&Bound<'py, PyAny>, &Bound<'py, PyAny>),
    names: [&str; 2],
    items: [&str; 2],
    tails: [&[usize]; 2],
    out_tail: &[usize],
    width: Width,
    f: F,
    g: G,
) -> PyResult<Out<'py>>
where
    F: Fn(&[f64; KA], &[f64; KB]) -> ([f64; O], bool) + Copy + Sync + Send,
    G: Fn([f64; KA], [f64; KB]) -> Result<[f64; O], RotError> + Sync + Send,
{
    let p = Paired::new((a, b), names, items, tails)?;
    let (sa, sb) = p.slices()?;
    let (n, shape) = (p.n, with_last(&p.lead, 0, out_tail));
    run_chunks::<O, RotError, _>(
        py,
        &shape,
        n,
        names[1],
        #[inline(always)]
        |start, chunk| map2_chunk(width, sa, sb, start, chunk, f, &g),
    )
}

/// Fills `chunk` (items from `start`, O numbers each) from the items of `a` (K numbers each, the whole input)
/// with `f`, a kernel that cannot fail but flags items (gimbal lock): returns how many it flagged. `f` is taken
/// by value (a `Copy` closure whose captures are copies): captured through a reference, its values could alias
/// the output as far as the compiler can tell, and the loop would reload them each item instead of vectorizing.
#[inline(always)]
pub fn count_chunk<const K: usize, const O: usize, F>(
    width: Width,
    a: &[f64],
    start: usize,
    chunk: &mut [f64],
    f: F,
) -> usize
where
    F: Fn(&[f64; K]) -> ([f64; O], bool) + Copy,
{
    let (out, _) = chunk.as_chunks_mut::<O>();
    let (inp, _) = a[start * K..(start + out.len()) * K].as_chunks::<K>();
    vectorized(
        width,
        #[inline(always)]
        move || {
            let mut flagged = 0;
            for (o, q) in out.iter_mut().zip(inp) {
                let (r, flag) = f(q);
                *o = r;
                flagged += flag as usize;
            }
            flagged
        },
    )
}

/// The paired form of [`count_chunk`] for a kernel whose items may fail: item i of `a` (KA numbers) with item i
/// of `b` (KB numbers), where a side holding one item pairs it with all (a separate loop each, so the loop body
/// has no branch). `f` gives an item's result and whether it is valid; if one is not, the chunk is recomputed
/// by `g` item by item, which gives the first failing item's error.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn map2_chunk<const KA: usize, const KB: usize, const O: usize, F, G>(
    width: Width,
    a: &[f64],
    b: &[f64],
    start: usize,
    chunk: &mut [f64],
    f: F,
    g: G,
) -> Result<(), ItemError>
where
    F: Fn(&[f64; KA], &[f64; KB]) -> ([f64; O], bool) + Copy,
    G: Fn([f64; KA], [f64; KB]) -> Result<[f64; O], RotError>,
{
    let (out, _) = chunk.as_chunks_mut::<O>();
    let n = out.len();
    if n == 0 {
        return Ok(()); // no items: a broadcast side's one item has nothing to pair with
    }
    let items = |s: &'_ [f64], k: usize| -> (usize, usize) {
        if s.len() == k {
            (0, k)
        } else {
            (start * k, (start + n) * k)
        }
    };
    let (ra, rb) = (items(a, KA), items(b, KB));
    let (ia, _) = a[ra.0..ra.1].as_chunks::<KA>();
    let (ib, _) = b[rb.0..rb.1].as_chunks::<KB>();
    let ok = vectorized(
        width,
        #[inline(always)]
        move || {
            let mut ok = true;
            if ia.len() == n && ib.len() == n {
                for ((o, p), q) in out.iter_mut().zip(ia).zip(ib) {
                    let (r, good) = f(p, q);
                    *o = r;
                    ok &= good;
                }
            } else if ia.len() == n {
                let q = &ib[0];
                for (o, p) in out.iter_mut().zip(ia) {
                    let (r, good) = f(p, q);
                    *o = r;
                    ok &= good;
                }
            } else {
                let p = &ia[0];
                for (o, q) in out.iter_mut().zip(ib) {
                    let (r, good) = f(p, q);
                    *o = r;
                    ok &= good;
                }
            }
            ok
        },
    );
    if ok {
        return Ok(());
    }
    fallback(start, chunk, &|i| {
        let (p, q) = (ia[if ia.len() == n { i - start } else { 0 }], ib[if ib.len() == n { i - start } else { 0 }]);
        g(p, q).map_err(|e| ItemError(i, e))
    })
}

/// The per-item scalar pass over a chunk that the vector loop flagged (rare: zero, tiny, huge or non-finite
/// items), kept out of line so it does not bloat the loop.
#[cold]
#[inline(never)]
fn fallback<const O: usize, G>(start: usize, chunk: &mut [f64], g: &G) -> Result<(), ItemError>
where
    G: Fn(usize) -> Result<[f64; O], ItemError>,
{
    fill(start, chunk, g)
}

/// n² inside the range where squaring neither under- nor overflowed: the condition of the scalar norm's fast
/// branch (`Quaternion::norm`), as a value. It also fails for a non-finite component (n² is then ∞ or NaN).
#[inline(always)]
#[allow(clippy::manual_range_contains)] // `&`, not `contains`'s `&&`: no branch in the loop
pub fn unit_range(n2: f64) -> bool {
    (n2 >= f64::MIN_POSITIVE / f64::EPSILON) & (n2 <= f64::MAX * f64::EPSILON)
}

/// |n² − 1| up to which [`inv_norm`] takes the Newton step instead of the square root.
const NEAR_ONE: f64 = 1.0 / (1u64 << 30) as f64;

/// 1/|q| from n² = |q|². Within 2⁻³⁰ of 1 (a quaternion already unit to rounding, as a product of two unit
/// quaternions is) it is 1 − e/2 with e = n² − 1, the first Newton step from 1: 0.5·n² is exact and 1.5 − 0.5·n²
/// exact by Sterbenz's lemma, and the truncation 3e²/8 < 4e-19 is below rounding, so this is as accurate as
/// 1/√n² (which rounds twice) without a square root or a division. Else 1/√n².
#[inline(always)]
pub fn inv_norm(n2: f64) -> f64 {
    if (n2 - 1.0).abs() <= NEAR_ONE {
        1.5 - 0.5 * n2
    } else {
        1.0 / n2.sqrt()
    }
}

/// q/|q| for an (x, y, z, w) item whose n² is in the fast range (`Quaternion::normalize`'s fast branch, with
/// [`inv_norm`]), and whether it was.
#[inline(always)]
pub fn normalize_item(q: &[f64; 4]) -> ([f64; 4], bool) {
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let r = inv_norm(n2);
    (q.map(|x| x * r), unit_range(n2))
}

/// [`normalize_item`] over a chunk, four items at a time with AVX2 (a block whose four n² are all near 1 skips
/// the square root); false when an item needs the scalar path (zero, tiny, huge or non-finite).
pub fn normalize_chunk(q: &[[f64; 4]], out: &mut [[f64; 4]]) -> bool {
    #[cfg(target_arch = "x86_64")]
    if has_avx512() {
        // SAFETY: the CPU has been found to support AVX-512F
        return unsafe { avx512::normalize(q, out) };
    }
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU has been found to support AVX2
        return unsafe { avx2::normalize(q, out) };
    }
    let mut ok = true;
    for (o, q) in out.iter_mut().zip(q) {
        let (r, good) = normalize_item(q);
        *o = r;
        ok &= good;
    }
    ok
}

/// The Hamilton product p ⊗ q of (x, y, z, w) items, renormalized, with `Quaternion::mul`'s grouping (so
/// exact inputs give exact products), and whether |p ⊗ q|² is in the fast range.
#[inline(always)]
pub fn compose_item(p: &[f64; 4], q: &[f64; 4]) -> ([f64; 4], bool) {
    let [px, py, pz, pw] = *p;
    let [qx, qy, qz, qw] = *q;
    let w = pw * qw - (px * qx + py * qy + pz * qz);
    let x = (pw * qx + px * qw) + (py * qz - pz * qy);
    let y = (pw * qy + py * qw) + (pz * qx - px * qz);
    let z = (pw * qz + pz * qw) + (px * qy - py * qx);
    let n2 = w * w + x * x + y * y + z * z;
    let r = inv_norm(n2);
    ([x * r, y * r, z * r, w * r], unit_range(n2))
}

/// [`compose_item`] over a chunk (`p`, `q` hold the chunk's items or one item each); the compiler does not
/// vectorize this loop by itself (it packs the components of one item instead), so with AVX2 four items are
/// transposed into registers by hand. Returns false when an item needs the scalar path.
pub fn compose_chunk(p: &[[f64; 4]], q: &[[f64; 4]], out: &mut [[f64; 4]]) -> bool {
    #[cfg(target_arch = "x86_64")]
    if has_avx512() {
        // SAFETY: the CPU has been found to support AVX-512F
        return unsafe { avx512::compose(p, q, out) };
    }
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU has been found to support AVX2
        return unsafe { avx2::compose(p, q, out) };
    }
    compose_scalar(p, q, out, 0)
}

/// Items from `from` on, one at a time.
#[inline(always)]
fn compose_scalar(p: &[[f64; 4]], q: &[[f64; 4]], out: &mut [[f64; 4]], from: usize) -> bool {
    let mut ok = true;
    let (one_p, one_q) = (p.len() == 1, q.len() == 1);
    for (i, o) in out.iter_mut().enumerate().skip(from) {
        let (r, good) = compose_item(&p[if one_p { 0 } else { i }], &q[if one_q { 0 } else { i }]);
        *o = r;
        ok &= good;
    }
    ok
}

/// `UnitQuaternion::to_matrix` of an (x, y, z, w) item, row-major.
#[inline(always)]
pub fn matrix_item(q: &[f64; 4]) -> [f64; 9] {
    let [x, y, z, w] = *q;
    let (ww, xx, yy, zz) = (w * w, x * x, y * y, z * z);
    let (xy, xz, yz) = (x * y, x * z, y * z);
    let (wx, wy, wz) = (w * x, w * y, w * z);
    [
        ww + xx - yy - zz,
        2.0 * (xy - wz),
        2.0 * (xz + wy),
        2.0 * (xy + wz),
        ww - xx + yy - zz,
        2.0 * (yz - wx),
        2.0 * (xz - wy),
        2.0 * (yz + wx),
        ww - xx - yy + zz,
    ]
}

/// [`matrix_item`] over a chunk. It is bound by writing 72 bytes per item, not by arithmetic: four items
/// transposed in AVX2 registers measured the same, so the compiler's own loop stays.
pub fn matrix_chunk(q: &[[f64; 4]], out: &mut [[f64; 9]]) {
    for (o, q) in out.iter_mut().zip(q) {
        *o = matrix_item(q);
    }
}

/// The quaternion (x, y, z, w) of a rotation matrix (9, row-major) with scipy's sign, by the scalar path's
/// formulas in its order — `UnitQuaternion::from_matrix_tol` at 1e-12 (Day's pivot, here chosen by selects, not
/// branches), `renormalized`, `markley_sign` — and whether the item is one that path takes as it is: finite,
/// det > 0, MᵀM within 1e-12 of I, |q|² in the fast range. Any other (a matrix to project by SVD, or an error) is
/// the scalar path's.
#[inline(always)]
pub fn from_matrix_item(v: &[f64; 9]) -> ([f64; 4], bool) {
    let [m00, m01, m02, m10, m11, m12, m20, m21, m22] = *v;
    let finite = v.iter().fold(true, |a, x| a & x.is_finite());
    // det = m₀ · (m₁ × m₂), as vector::det
    let det = m00 * (m11 * m22 - m12 * m21) + m01 * (m12 * m20 - m10 * m22) + m02 * (m10 * m21 - m11 * m20);
    // (MᵀM)ᵢⱼ = Σₖ mₖᵢ mₖⱼ (vector::mat_mul of the transpose); symmetric, so six entries
    let g = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (c0, c1, c2) = ([m00, m10, m20], [m01, m11, m21], [m02, m12, m22]);
    let off = (g(c0, c0) - 1.0)
        .abs()
        .max((g(c1, c1) - 1.0).abs())
        .max((g(c2, c2) - 1.0).abs())
        .max(g(c0, c1).abs())
        .max(g(c0, c2).abs())
        .max(g(c1, c2).abs());
    // Day's four candidates (w, x, y, z), each with its 4·(component)² pivot
    let tx = 1.0 + m00 - m11 - m22;
    let ty = 1.0 - m00 + m11 - m22;
    let tz = 1.0 - m00 - m11 + m22;
    let tw = 1.0 + m00 + m11 + m22;
    let qx = [m21 - m12, tx, m01 + m10, m02 + m20];
    let qy = [m02 - m20, m01 + m10, ty, m12 + m21];
    let qz = [m10 - m01, m02 + m20, m12 + m21, tz];
    let qw = [tw, m21 - m12, m02 - m20, m10 - m01];
    let pick = |a: [f64; 4], b: [f64; 4], c: bool| core::array::from_fn::<f64, 4, _>(|i| if c { a[i] } else { b[i] });
    let (low_z, x_over_y, z_over_w) = (m22 < 0.0, m00 > m11, m00 < -m11);
    let q = pick(pick(qx, qy, x_over_y), pick(qz, qw, z_over_w), low_z);
    let t = if low_z {
        if x_over_y {
            tx
        } else {
            ty
        }
    } else if z_over_w {
        tz
    } else {
        tw
    };
    let k = (0.5 / t.sqrt()).copysign(q[0]);
    let q = q.map(|c| c * k);
    // renormalized: q · (1/|q|), |q|² as Quaternion::dot sums it (w first)
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let r = 1.0 / n2.sqrt();
    let [w, x, y, z] = q.map(|c| c * r);
    // scipy's sign: the component of largest magnitude positive, ties to the first of x, y, z, w
    let mut big = x;
    for c in [y, z, w] {
        big = if c.abs() > big.abs() { c } else { big };
    }
    let s = if big < 0.0 { -1.0 } else { 1.0 };
    ([x * s, y * s, z * s, w * s], finite & (det > 0.0) & (off <= 1e-12) & unit_range(n2))
}

/// [`from_matrix_item`] over a chunk, compiled for AVX2/AVX-512 when the CPU has them; false when an item needs
/// the scalar path.
pub fn from_matrix_chunk(m: &[[f64; 9]], out: &mut [[f64; 4]]) -> bool {
    vectorized(
        Width::Avx512,
        #[inline(always)]
        move || {
            let mut ok = true;
            for (o, m) in out.iter_mut().zip(m) {
                let (q, good) = from_matrix_item(m);
                *o = q;
                ok &= good;
            }
            ok
        },
    )
}

/// p ⊗ q and |p ⊗ q|² on registers of any width, with [`compose_item`]'s operations in its order (no fused
/// multiply-add): `[x, y, z, w, n²]`.
#[cfg(target_arch = "x86_64")]
macro_rules! hamilton {
    ($mul:ident, $add:ident, $sub:ident, [$px:ident, $py:ident, $pz:ident, $pw:ident], [$qx:ident, $qy:ident, $qz:ident, $qw:ident]) => {{
        let (mul, add, sub) = ($mul, $add, $sub);
        let w = sub(mul($pw, $qw), add(add(mul($px, $qx), mul($py, $qy)), mul($pz, $qz)));
        let x = add(add(mul($pw, $qx), mul($px, $qw)), sub(mul($py, $qz), mul($pz, $qy)));
        let y = add(add(mul($pw, $qy), mul($py, $qw)), sub(mul($pz, $qx), mul($px, $qz)));
        let z = add(add(mul($pw, $qz), mul($pz, $qw)), sub(mul($px, $qy), mul($py, $qx)));
        [x, y, z, w, add(add(add(mul(w, w), mul(x, x)), mul(y, y)), mul(z, z))]
    }};
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::*;

    /// Rows ↔ columns of a 4×4 block (four items of four numbers ↔ four components of four items).
    #[inline(always)]
    fn transpose([r0, r1, r2, r3]: [__m256d; 4]) -> [__m256d; 4] {
        // SAFETY: register shuffles only; the caller is compiled with AVX2
        unsafe {
            let t0 = _mm256_unpacklo_pd(r0, r1);
            let t1 = _mm256_unpackhi_pd(r0, r1);
            let t2 = _mm256_unpacklo_pd(r2, r3);
            let t3 = _mm256_unpackhi_pd(r2, r3);
            [
                _mm256_permute2f128_pd(t0, t2, 0x20),
                _mm256_permute2f128_pd(t1, t3, 0x20),
                _mm256_permute2f128_pd(t0, t2, 0x31),
                _mm256_permute2f128_pd(t1, t3, 0x31),
            ]
        }
    }

    /// Items i … i + 3 of `s` as component registers (x, y, z, w), or one item broadcast.
    #[inline(always)]
    fn load(s: &[[f64; 4]], i: usize) -> [__m256d; 4] {
        // SAFETY: the four rows are in bounds (checked by the slice index)
        unsafe {
            if s.len() == 1 {
                let c = &s[0];
                return [_mm256_set1_pd(c[0]), _mm256_set1_pd(c[1]), _mm256_set1_pd(c[2]), _mm256_set1_pd(c[3])];
            }
            let b = &s[i..i + 4];
            transpose([
                _mm256_loadu_pd(b[0].as_ptr()),
                _mm256_loadu_pd(b[1].as_ptr()),
                _mm256_loadu_pd(b[2].as_ptr()),
                _mm256_loadu_pd(b[3].as_ptr()),
            ])
        }
    }

    /// [`super::inv_norm`] per lane; the square root only when a lane is not near 1.
    #[inline(always)]
    fn inv_norm(n2: __m256d) -> __m256d {
        // SAFETY: register arithmetic only; the caller is compiled with AVX2
        unsafe {
            let sign = _mm256_set1_pd(-0.0);
            let e = _mm256_andnot_pd(sign, _mm256_sub_pd(n2, _mm256_set1_pd(1.0)));
            let near = _mm256_cmp_pd::<_CMP_LE_OQ>(e, _mm256_set1_pd(super::NEAR_ONE));
            let newton = _mm256_sub_pd(_mm256_set1_pd(1.5), _mm256_mul_pd(_mm256_set1_pd(0.5), n2));
            if _mm256_movemask_pd(near) == 0xF {
                return newton;
            }
            let root = _mm256_div_pd(_mm256_set1_pd(1.0), _mm256_sqrt_pd(n2));
            _mm256_blendv_pd(root, newton, near)
        }
    }

    /// Lanes where n² is outside [min/ε, max·ε] (NaN included), as a mask.
    #[inline(always)]
    fn out_of_range(n2: __m256d) -> __m256d {
        // SAFETY: register arithmetic only; the caller is compiled with AVX2
        unsafe {
            let (lo, hi) = (_mm256_set1_pd(f64::MIN_POSITIVE / f64::EPSILON), _mm256_set1_pd(f64::MAX * f64::EPSILON));
            _mm256_or_pd(_mm256_cmp_pd::<_CMP_NLE_UQ>(lo, n2), _mm256_cmp_pd::<_CMP_NLE_UQ>(n2, hi))
        }
    }

    fn store(out: &mut [[f64; 4]], rows: [__m256d; 4]) {
        for (row, v) in out.iter_mut().zip(rows) {
            // SAFETY: row is 4 f64 in bounds
            unsafe { _mm256_storeu_pd(row.as_mut_ptr(), v) };
        }
    }

    #[target_feature(enable = "avx2")]
    pub fn normalize(q: &[[f64; 4]], out: &mut [[f64; 4]]) -> bool {
        let blocks = out.len() / 4;
        let mut bad = _mm256_setzero_pd();
        for b in 0..blocks {
            let [a, c, d, e] = load(q, 4 * b);
            let mul = _mm256_mul_pd;
            // normalize_item's operations in its order
            let n2 = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(mul(a, a), mul(c, c)), mul(d, d)), mul(e, e));
            let r = inv_norm(n2);
            bad = _mm256_or_pd(bad, out_of_range(n2));
            store(&mut out[4 * b..4 * b + 4], transpose([mul(a, r), mul(c, r), mul(d, r), mul(e, r)]));
        }
        let mut ok = _mm256_movemask_pd(bad) == 0;
        for (o, q) in out.iter_mut().zip(q).skip(4 * blocks) {
            let (r, good) = super::normalize_item(q);
            *o = r;
            ok &= good;
        }
        ok
    }

    #[target_feature(enable = "avx2")]
    pub fn compose(p: &[[f64; 4]], q: &[[f64; 4]], out: &mut [[f64; 4]]) -> bool {
        let n = out.len();
        let blocks = n / 4;
        let mut bad = _mm256_setzero_pd();
        for b in 0..blocks {
            let [px, py, pz, pw] = load(p, 4 * b);
            let [qx, qy, qz, qw] = load(q, 4 * b);
            let [x, y, z, w, n2] =
                hamilton!(_mm256_mul_pd, _mm256_add_pd, _mm256_sub_pd, [px, py, pz, pw], [qx, qy, qz, qw]);
            let r = inv_norm(n2);
            bad = _mm256_or_pd(bad, out_of_range(n2));
            store(
                &mut out[4 * b..4 * b + 4],
                transpose([_mm256_mul_pd(x, r), _mm256_mul_pd(y, r), _mm256_mul_pd(z, r), _mm256_mul_pd(w, r)]),
            );
        }
        let ok = _mm256_movemask_pd(bad) == 0;
        super::compose_scalar(p, q, out, 4 * blocks) & ok
    }
}

/// Eight items at a time: the transposes are two-source permutes (one per item each way, where AVX2 needs two),
/// which is what bounds `compose` and `normalize` in AVX2.
/// Eight items at a time: the transposes are two-source permutes (one per item each way, where AVX2 needs two),
/// which is what bounds `compose` and `normalize` in AVX2. Every helper carries the target feature: one without
/// it could not inline the intrinsics, which would stay calls (and a closure would lose it too).
#[cfg(target_arch = "x86_64")]
mod avx512 {
    use std::arch::x86_64::*;

    /// Lane indices of the two-source permute that takes (x, y) and (z, w) of four items out of two registers
    /// of two items each, and puts them back.
    const XY: [i64; 8] = [0, 4, 8, 12, 1, 5, 9, 13];
    const ZW: [i64; 8] = [2, 6, 10, 14, 3, 7, 11, 15];
    const LOW: [i64; 8] = [0, 1, 2, 3, 8, 9, 10, 11];
    const HIGH: [i64; 8] = [4, 5, 6, 7, 12, 13, 14, 15];

    #[inline]
    #[target_feature(enable = "avx512f")]
    fn idx(i: &[i64; 8]) -> __m512i {
        // SAFETY: reads 8 i64
        unsafe { _mm512_loadu_si512(i.as_ptr().cast()) }
    }

    #[inline]
    #[target_feature(enable = "avx512f")]
    fn perm(a: __m512d, i: &[i64; 8], b: __m512d) -> __m512d {
        _mm512_permutex2var_pd(a, idx(i), b)
    }

    /// Items i … i + 7 of `s` as component registers (x, y, z, w), or one item broadcast.
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn load(s: &[[f64; 4]], i: usize) -> [__m512d; 4] {
        // SAFETY: the eight rows are in bounds (checked by the slice index)
        unsafe {
            if s.len() == 1 {
                let c = &s[0];
                return [_mm512_set1_pd(c[0]), _mm512_set1_pd(c[1]), _mm512_set1_pd(c[2]), _mm512_set1_pd(c[3])];
            }
            let b = &s[i..i + 8];
            let r = [
                _mm512_loadu_pd(b[0].as_ptr()),
                _mm512_loadu_pd(b[2].as_ptr()),
                _mm512_loadu_pd(b[4].as_ptr()),
                _mm512_loadu_pd(b[6].as_ptr()),
            ];
            let (t0, t1) = (perm(r[0], &XY, r[1]), perm(r[0], &ZW, r[1]));
            let (t2, t3) = (perm(r[2], &XY, r[3]), perm(r[2], &ZW, r[3]));
            [perm(t0, &LOW, t2), perm(t0, &HIGH, t2), perm(t1, &LOW, t3), perm(t1, &HIGH, t3)]
        }
    }

    #[inline]
    #[target_feature(enable = "avx512f")]
    fn store(out: &mut [[f64; 4]], [x, y, z, w]: [__m512d; 4]) {
        let (t0, t2) = (perm(x, &LOW, y), perm(x, &HIGH, y));
        let (t1, t3) = (perm(z, &LOW, w), perm(z, &HIGH, w));
        let rows = [perm(t0, &XY, t1), perm(t0, &ZW, t1), perm(t2, &XY, t3), perm(t2, &ZW, t3)];
        for (k, v) in rows.into_iter().enumerate() {
            // SAFETY: rows 2k and 2k + 1 are 8 contiguous f64 in bounds
            unsafe { _mm512_storeu_pd(out[2 * k..2 * k + 2].as_mut_ptr().cast(), v) };
        }
    }

    /// `super::inv_norm` per lane; the square root only when a lane is not near 1.
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn inv_norm(n2: __m512d) -> __m512d {
        let e = _mm512_abs_pd(_mm512_sub_pd(n2, _mm512_set1_pd(1.0)));
        let near = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(e, _mm512_set1_pd(super::NEAR_ONE));
        let newton = _mm512_sub_pd(_mm512_set1_pd(1.5), _mm512_mul_pd(_mm512_set1_pd(0.5), n2));
        if near == 0xFF {
            return newton;
        }
        let root = _mm512_div_pd(_mm512_set1_pd(1.0), _mm512_sqrt_pd(n2));
        _mm512_mask_blend_pd(near, root, newton)
    }

    /// Lanes where n² is outside [min/ε, max·ε] (NaN included).
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn out_of_range(n2: __m512d) -> __mmask8 {
        let (lo, hi) = (_mm512_set1_pd(f64::MIN_POSITIVE / f64::EPSILON), _mm512_set1_pd(f64::MAX * f64::EPSILON));
        _mm512_cmp_pd_mask::<_CMP_NLE_UQ>(lo, n2) | _mm512_cmp_pd_mask::<_CMP_NLE_UQ>(n2, hi)
    }

    #[target_feature(enable = "avx512f")]
    pub fn normalize(q: &[[f64; 4]], out: &mut [[f64; 4]]) -> bool {
        let blocks = out.len() / 8;
        let mut bad: __mmask8 = 0;
        for b in 0..blocks {
            let [a, c, d, e] = load(q, 8 * b);
            let mul = _mm512_mul_pd;
            // normalize_item's operations in its order
            let n2 = _mm512_add_pd(_mm512_add_pd(_mm512_add_pd(mul(a, a), mul(c, c)), mul(d, d)), mul(e, e));
            let r = inv_norm(n2);
            bad |= out_of_range(n2);
            store(&mut out[8 * b..8 * b + 8], [mul(a, r), mul(c, r), mul(d, r), mul(e, r)]);
        }
        let mut ok = bad == 0;
        for (o, q) in out.iter_mut().zip(q).skip(8 * blocks) {
            let (r, good) = super::normalize_item(q);
            *o = r;
            ok &= good;
        }
        ok
    }

    #[target_feature(enable = "avx512f")]
    pub fn compose(p: &[[f64; 4]], q: &[[f64; 4]], out: &mut [[f64; 4]]) -> bool {
        let blocks = out.len() / 8;
        let mut bad: __mmask8 = 0;
        for b in 0..blocks {
            let [px, py, pz, pw] = load(p, 8 * b);
            let [qx, qy, qz, qw] = load(q, 8 * b);
            let [x, y, z, w, n2] =
                hamilton!(_mm512_mul_pd, _mm512_add_pd, _mm512_sub_pd, [px, py, pz, pw], [qx, qy, qz, qw]);
            let r = inv_norm(n2);
            bad |= out_of_range(n2);
            store(
                &mut out[8 * b..8 * b + 8],
                [_mm512_mul_pd(x, r), _mm512_mul_pd(y, r), _mm512_mul_pd(z, r), _mm512_mul_pd(w, r)],
            );
        }
        super::compose_scalar(p, q, out, 8 * blocks) & (bad == 0)
    }
}
