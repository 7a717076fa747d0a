//! Elementary functions written without branches, so that a loop calling them over many items vectorizes
//! (every `if` below is a select on values that are all computed). [`atan2`] is within 2 ulp of libm's (1 ulp
//! measured, `tests/branchless.rs`) and is what `Rotation.as_euler` uses for its batches.

use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

const SIGN: u64 = 1 << 63;

/// a where c holds, else b, as bit masks: a plain `if` may be compiled as a branch, which stops a loop from
/// vectorizing.
#[inline(always)]
fn sel(c: bool, a: f64, b: f64) -> f64 {
    let m = (c as u64).wrapping_neg();
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

#[inline(always)]
fn abs(x: f64) -> f64 {
    f64::from_bits(x.to_bits() & !SIGN)
}

/// |x| with the sign bit of s (IEEE copysign; −0 and NaN signs included).
#[inline(always)]
fn copysign(x: f64, s: f64) -> f64 {
    f64::from_bits((x.to_bits() & !SIGN) | (s.to_bits() & SIGN))
}

/// R(v) with atan(u) = u + u·v·R(v), v = u², |u| ≤ 1.001·7/16: Chebyshev interpolant of degree 12 in v,
/// truncation below 0.04·2⁻⁵³ relative (tools/fit_atan_poly.py computed it, in 60-digit arithmetic).
const ATAN_R: [f64; 13] = [
    -0.3333333333333333,
    0.1999999999999997,
    -0.1428571428570583,
    0.11111111110136515,
    -0.0909090903239523,
    0.07692305595351259,
    -0.0666661824309051,
    0.05881599577202264,
    -0.052550703097115424,
    0.04701513191898762,
    -0.040362609337732246,
    0.029143852068959718,
    -0.012490982798249922,
];

/// The constant C of θ = C ± atan(u) for the reduction heads h = 0, atan(½), π/4 (columns) folded into the
/// four cases h, π/2 − h, π − h, π/2 + h (rows): a rounded head and the remainder, so their sum keeps the bits
/// the head lost (tools/fit_atan_poly.py).
const C_HI: [[f64; 3]; 4] = [
    [0.0, 0.4636476090008061, FRAC_PI_4],
    [FRAC_PI_2, 1.1071487177940904, FRAC_PI_4],
    [PI, 2.677945044588987, 3.0 * FRAC_PI_4],
    [FRAC_PI_2, 2.0344439357957027, 3.0 * FRAC_PI_4],
];
const C_LO: [[f64; 3]; 4] = [
    [0.0, 2.2698777452961687e-17, 3.061616997868383e-17],
    [6.123233995736766e-17, 9.40447137356638e-17, 3.061616997868383e-17],
    [1.2246467991473532e-16, 1.5527705369303147e-16, 9.184850993605148e-17],
    [6.123233995736766e-17, 2.841996617907152e-17, 9.184850993605148e-17],
];

/// atan2(y, x) without a branch: within 2 ulp of libm's over the whole range (1 ulp measured against glibc's,
/// which is correctly rounded, in `tests/branchless.rs`), with IEEE's special values (±0, ±∞, NaN) as libm
/// gives them.
///
/// The reduction is fdlibm's (Sun, s_atan.c, after Cody & Waite) on t = lo/hi, the smaller of |x|, |y| over
/// the larger: atan t = atan(t) for t < 7/16, atan(½) + atan(u) with u = (2t − 1)/(2 + t) = (2lo − hi)/(2hi + lo)
/// below 11/16, π/4 + atan(u) with u = (lo − hi)/(lo + hi) above, |u| ≤ 7/16; the octant and quadrant give
/// θ = C ± atan(u), the constant added in two parts.
///
/// ```
/// use quatdyn_rot::branchless::atan2;
/// use core::f64::consts::{FRAC_PI_4, PI};
/// assert_eq!(atan2(1.0, 1.0), FRAC_PI_4);
/// assert_eq!(atan2(1.0, -1.0), 3.0 * FRAC_PI_4);
/// assert_eq!(atan2(-0.0, -1.0), -PI);
/// assert_eq!(atan2(0.0, 0.0), 0.0);
/// ```
#[inline(always)]
#[must_use]
pub fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (abs(x), abs(y));
    let steep = ax < ay;
    let (lo, hi) = (sel(steep, ax, ay), sel(steep, ay, ax));
    // t = lo/hi picks the piece; u is formed from lo and hi directly, one division: 2lo − hi and lo − hi are
    // exact there (Sterbenz). Both are first scaled by a power of two (exact) so that neither the piece bounds
    // underflow for subnormal hi nor 2hi + lo overflows near the top.
    let k = sel(hi < 1e-300, f64::from_bits(0x6570_0000_0000_0000), sel(hi < 1e300, 1.0, 0.25)); // 2^600
    let (lo, hi) = (lo * k, hi * k);
    // 0/0 at the origin: the first piece with u = 0 gives libm's ±0 and ±π there
    let origin = (lo == 0.0) & (hi == 0.0);
    let small = (lo < hi * (7.0 / 16.0)) | origin;
    let half = lo < hi * (11.0 / 16.0);
    let num = sel(small, lo, sel(half, 2.0 * lo - hi, lo - hi));
    let den = sel(small, hi, sel(half, 2.0 * hi + lo, lo + hi));
    let u = sel(origin, 0.0, num / den);
    let v = u * u;
    let mut r = ATAN_R[ATAN_R.len() - 1];
    for &c in ATAN_R[..ATAN_R.len() - 1].iter().rev() {
        r = r * v + c;
    }
    let p = u + u * (v * r);
    // first quadrant: h + p, or π/2 − h − p when steep; x < 0: π − h − p, or π/2 + h + p
    let neg_x = x.to_bits() & SIGN != 0;
    let sp = sel(steep ^ neg_x, -p, p);
    let col = |row: &[f64; 3]| sel(small, row[0], sel(half, row[1], row[2]));
    let pick = |c: &[[f64; 3]; 4]| sel(neg_x, sel(steep, col(&c[3]), col(&c[2])), sel(steep, col(&c[1]), col(&c[0])));
    let theta = pick(&C_HI) + (pick(&C_LO) + sp);
    // ∞/∞: π/4 or 3π/4
    let both_inf = (ax == f64::INFINITY) & (ay == f64::INFINITY);
    copysign(sel(both_inf, sel(neg_x, C_HI[2][2], C_HI[0][2]), theta), y)
}
