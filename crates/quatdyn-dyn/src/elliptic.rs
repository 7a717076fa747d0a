//! Jacobi elliptic functions and elliptic integrals of the first kind, parameter m = k² ∈ [0, 1].
//!
//! sn, cn, dn by the arithmetic–geometric mean and descending Landen transformation (Abramowitz & Stegun 16.4.3);
//! K(m) = π / (2·AGM(1, √(1 − m))) (A&S 17.6.1); F(φ|m) = sin φ·R_F(cos²φ, 1 − m sin²φ, 1) with Carlson's
//! duplication algorithm for R_F (Carlson 1995, Numer. Algorithms 10, 13–26, Algorithm 1), extended to any φ by
//! F(φ + jπ|m) = F(φ|m) + 2jK(m).

use core::f64::consts::{FRAC_PI_2, PI};

/// (sn u, cn u, dn u) for parameter m ∈ [0, 1].
#[must_use]
pub fn jacobi_sn_cn_dn(u: f64, m: f64) -> (f64, f64, f64) {
    if m < 1e-300 {
        let (s, c) = u.sin_cos();
        return (s, c, 1.0);
    }
    if m >= 1.0 {
        // m = 1 branch: sn = tanh, cn = dn = sech (A&S 16.15)
        let sech = 1.0 / u.cosh();
        return (u.tanh(), sech, sech);
    }
    let mut a = [0.0f64; 16];
    let mut c = [0.0f64; 16];
    a[0] = 1.0;
    let mut b = (1.0 - m).sqrt();
    c[0] = m.sqrt();
    let mut n = 0;
    while n < 15 && c[n].abs() > f64::EPSILON * a[n] {
        a[n + 1] = 0.5 * (a[n] + b);
        c[n + 1] = 0.5 * (a[n] - b);
        b = (a[n] * b).sqrt();
        n += 1;
    }
    let mut phi = (1u64 << n) as f64 * a[n] * u;
    let mut phi_next = phi;
    for j in (1..=n).rev() {
        phi_next = phi;
        phi = 0.5 * (phi + (c[j] / a[j] * phi.sin()).asin());
    }
    let (s, co) = phi.sin_cos();
    // A&S 16.4.3: dn = cos φ0 / cos(φ1 − φ0); cancellation-free alternative √(1 − m sn²)
    let dn = if n > 0 { co / (phi_next - phi).cos() } else { (1.0 - m * s * s).sqrt() };
    (s, co, dn)
}

/// The arithmetic–geometric mean of a, b > 0.
fn agm(mut a: f64, mut b: f64) -> f64 {
    for _ in 0..64 {
        if (a - b).abs() <= 2.0 * f64::EPSILON * a {
            break;
        }
        let an = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = an;
    }
    0.5 * (a + b)
}

/// Complete elliptic integral of the first kind K(m); +∞ at m = 1.
#[must_use]
pub fn ellip_k(m: f64) -> f64 {
    if m >= 1.0 {
        return f64::INFINITY;
    }
    PI / (2.0 * agm(1.0, (1.0 - m).sqrt()))
}

/// Carlson's symmetric integral R_F(x, y, z), x, y, z ≥ 0, at most one zero.
#[must_use]
pub fn carlson_rf(mut x: f64, mut y: f64, mut z: f64) -> f64 {
    for _ in 0..100 {
        let a = (x + y + z) / 3.0;
        let dx = 1.0 - x / a;
        let dy = 1.0 - y / a;
        let dz = 1.0 - z / a;
        if dx.abs().max(dy.abs()).max(dz.abs()) < 1e-4 {
            // Carlson (1995) eq. 2.2, series to 5th order: error < 1e-4^6 / 4
            let e2 = dx * dy - dz * dz;
            let e3 = dx * dy * dz;
            return (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0) / a.sqrt();
        }
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lam = sx * sy + sx * sz + sy * sz;
        x = 0.25 * (x + lam);
        y = 0.25 * (y + lam);
        z = 0.25 * (z + lam);
    }
    1.0 / ((x + y + z) / 3.0).sqrt()
}

/// Incomplete elliptic integral of the first kind F(φ|m), any real φ, m ∈ [0, 1].
#[must_use]
pub fn ellip_f(phi: f64, m: f64) -> f64 {
    let j = (phi / PI).round();
    let r = phi - j * PI; // r ∈ [−π/2, π/2]
    let s = r.sin();
    let c = r.cos();
    let base = if r.abs() == FRAC_PI_2 && m >= 1.0 {
        f64::INFINITY.copysign(r)
    } else {
        s * carlson_rf(c * c, 1.0 - m * s * s, 1.0)
    };
    if j == 0.0 {
        base
    } else {
        base + 2.0 * j * ellip_k(m)
    }
}
