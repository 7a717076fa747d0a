//! Allocation-free batch filtering for small problems (n ≤ 12 states, m ≤ 8 measurements): the same four forms as
//! [`crate::filter`], on fixed-capacity stack arrays, for whole tracks with constant (Φ, Q, H, R).
//!
//! Why: with heap matrices a 6-state step spends a third of its time in malloc/free. The algorithms are those of
//! `filter.rs` (Gelb; Bierman's scalar update and Thornton's MWGS; Householder SRIF), and the tests check this
//! path against it to 1e-12. Constant-matrix work is hoisted out of the loop: the Cholesky whitening of R, the
//! U-D factors of Q and, for the SRIF, Φ⁻¹ and G with GGᵀ = Q.

// index loops mirror the published algorithms (Bierman, Thornton, Householder) line by line
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector};

use crate::error::EstError;
use crate::filter::{ud_factor, Method};

pub const MAX_N: usize = 12;
pub const MAX_M: usize = 8;
const ROWS: usize = 2 * MAX_N + MAX_M;
const COLS: usize = 2 * MAX_N + 1;

type Sq<const N: usize> = [[f64; N]; N];

/// Flat per-step outputs, row-major: x (N·n), P (N·n·n), innovation (N·m), NIS (N).
#[derive(Clone, Debug, Default)]
pub struct FlatTrack {
    pub x: Vec<f64>,
    pub p: Vec<f64>,
    pub innovation: Vec<f64>,
    pub nis: Vec<f64>,
}

fn sq<const N: usize>(m: &DMatrix<f64>) -> Sq<N> {
    let mut a = [[0.0; N]; N];
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            a[i][j] = m[(i, j)];
        }
    }
    a
}

/// c = a·b (a: r×k, b: k×c) on the leading blocks.
#[inline(always)]
fn mul<const N: usize>(a: &Sq<N>, b: &Sq<N>, r: usize, k: usize, c: usize) -> Sq<N> {
    let mut o = [[0.0; N]; N];
    for i in 0..r {
        for l in 0..k {
            let ail = a[i][l];
            if ail != 0.0 {
                for j in 0..c {
                    o[i][j] += ail * b[l][j];
                }
            }
        }
    }
    o
}

/// c = a·bᵀ (a: r×k, b: c×k).
#[inline(always)]
fn mul_t<const N: usize>(a: &Sq<N>, b: &Sq<N>, r: usize, k: usize, c: usize) -> Sq<N> {
    let mut o = [[0.0; N]; N];
    for i in 0..r {
        for j in 0..c {
            let mut s = 0.0;
            for l in 0..k {
                s += a[i][l] * b[j][l];
            }
            o[i][j] = s;
        }
    }
    o
}

/// c = a·bᵀ when the result is known to be symmetric (a·P·aᵀ forms): the upper triangle is computed and mirrored.
#[inline(always)]
fn mul_t_sym<const N: usize>(a: &Sq<N>, b: &Sq<N>, r: usize, k: usize) -> Sq<N> {
    let mut o = [[0.0; N]; N];
    for i in 0..r {
        for j in i..r {
            let mut s = 0.0;
            for l in 0..k {
                s += a[i][l] * b[j][l];
            }
            o[i][j] = s;
            o[j][i] = s;
        }
    }
    o
}

/// P = R⁻¹R⁻ᵀ for upper-triangular R⁻¹: Σ over l ≥ max(i, j) only.
#[inline(always)]
fn upper_gram<const N: usize>(u: &Sq<N>, n: usize) -> Sq<N> {
    let mut o = [[0.0; N]; N];
    for i in 0..n {
        for j in i..n {
            let mut s = 0.0;
            for l in j..n {
                s += u[i][l] * u[j][l];
            }
            o[i][j] = s;
            o[j][i] = s;
        }
    }
    o
}

/// In-place lower Cholesky of the leading m×m block; false if not positive definite.
#[inline(always)]
fn cholesky<const N: usize>(a: &mut Sq<N>, m: usize) -> bool {
    for j in 0..m {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..m {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
        for k in j + 1..m {
            a[j][k] = 0.0;
        }
    }
    true
}

/// Solves L y = b in place (L lower, leading m×m).
#[inline(always)]
fn forward<const N: usize>(l: &Sq<N>, b: &mut [f64], m: usize) {
    for i in 0..m {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

/// Solves Lᵀ y = b in place.
#[inline(always)]
fn backward_t<const N: usize>(l: &Sq<N>, b: &mut [f64], m: usize) {
    for i in (0..m).rev() {
        let mut s = b[i];
        for k in i + 1..m {
            s -= l[k][i] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

/// One Householder reflection zeroing column j below its diagonal: the active rows are j and `lower` (all other
/// rows are zero in column j), applied to columns j + 1..cols. Row-wise sweeps keep the memory access contiguous.
#[inline(always)]
fn reflect(a: &mut [[f64; COLS]; ROWS], j: usize, lower: core::ops::Range<usize>, cols: usize) {
    let mut norm2 = a[j][j] * a[j][j];
    for row in &a[lower.clone()] {
        norm2 += row[j] * row[j];
    }
    if norm2 == 0.0 {
        return;
    }
    let norm = norm2.sqrt();
    let ajj = a[j][j];
    let alpha = if ajj > 0.0 { -norm } else { norm };
    let v0 = ajj - alpha;
    // v = (v0, a[lower][j]); vᵀv = v0² + Σ_lower a_ij²
    let vtv = v0 * v0 + (norm2 - ajj * ajj);
    a[j][j] = alpha;
    if vtv == 0.0 {
        return;
    }
    // w = vᵀA over the columns j+1..cols, then A −= (2/vᵀv)·v·w
    let mut w = [0.0; COLS];
    for (wc, x) in w[j + 1..cols].iter_mut().zip(&a[j][j + 1..cols]) {
        *wc = v0 * x;
    }
    for row in &a[lower.clone()] {
        let vi = row[j];
        for (wc, x) in w[j + 1..cols].iter_mut().zip(&row[j + 1..cols]) {
            *wc += vi * x;
        }
    }
    let k = 2.0 / vtv;
    for (x, wc) in a[j][j + 1..cols].iter_mut().zip(&w[j + 1..cols]) {
        *x -= k * wc * v0;
    }
    for row in &mut a[lower] {
        let vi = k * row[j];
        for (x, wc) in row[j + 1..cols].iter_mut().zip(&w[j + 1..cols]) {
            *x -= vi * wc;
        }
        row[j] = 0.0;
    }
}

/// Householder triangularization in place of the leading rows×cols block (cols ≤ rows + 1); afterwards the
/// upper triangle holds R of A = QR (signs as produced), the rest is zero.
fn householder(a: &mut [[f64; COLS]; ROWS], rows: usize, cols: usize) {
    for j in 0..cols.min(rows) {
        reflect(a, j, j + 1..rows, cols);
    }
}

/// The SRIF time-update triangularization of [[I_p, 0, 0], [−R̃Φ⁻¹G, R̃Φ⁻¹, z̃]] ((p + n) × (p + n + 1)): the same
/// reflections as [`householder`], but for the first p columns only row j of the identity block and the n lower
/// rows are non-zero (earlier reflections never touch the other identity rows), so each works on n + 1 rows.
fn householder_time_update(a: &mut [[f64; COLS]; ROWS], p: usize, n: usize) {
    let cols = p + n + 1;
    for j in 0..p {
        reflect(a, j, p..p + n, cols);
    }
    for j in p..p + n {
        reflect(a, j, j + 1..p + n, cols);
    }
}

/// Solves R x = b for upper-triangular R (leading n×n).
#[inline(always)]
fn upper_solve<const N: usize>(r: &Sq<N>, b: &[f64; N], n: usize) -> Result<[f64; N], EstError> {
    let mut x = [0.0; N];
    for i in (0..n).rev() {
        if r[i][i] == 0.0 || !r[i][i].is_finite() {
            return Err(EstError::Unobservable);
        }
        let mut s = b[i];
        for k in i + 1..n {
            s -= r[i][k] * x[k];
        }
        x[i] = s / r[i][i];
    }
    Ok(x)
}

/// R⁻¹ of an upper-triangular leading n×n block (back substitution on the identity).
fn upper_inverse<const N: usize>(r: &Sq<N>, n: usize) -> Result<Sq<N>, EstError> {
    let mut inv = [[0.0; N]; N];
    for i in 0..n {
        if r[i][i] == 0.0 || !r[i][i].is_finite() {
            return Err(EstError::Unobservable);
        }
    }
    for c in 0..n {
        for i in (0..=c).rev() {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for k in i + 1..=c {
                s -= r[i][k] * inv[k][c];
            }
            inv[i][c] = s / r[i][i];
        }
    }
    Ok(inv)
}

/// Runs a whole track (predict then update per row of `zs`, NaN rows skip the update) allocation-free.
/// Returns None when the problem is larger than [`MAX_N`] × [`MAX_M`] (use [`crate::batch::run`]).
#[allow(clippy::too_many_arguments)]
pub fn run(
    x0: &DVector<f64>,
    p0: &DMatrix<f64>,
    method: Method,
    phi: &DMatrix<f64>,
    q: &DMatrix<f64>,
    h: &DMatrix<f64>,
    r: &DMatrix<f64>,
    zs: &[f64],
) -> Result<Option<FlatTrack>, EstError> {
    let (n, m) = (x0.len(), h.nrows());
    // monomorphized per state dimension so the inner loops have constant bounds; measurement vectors share the
    // n-sized buffers (m ≤ n), larger m falls back to the general path
    if n == 0 || m == 0 || n > MAX_N || m > MAX_M || m > n {
        return Ok(None);
    }
    macro_rules! dispatch {
        ($($k:literal)*) => {
            match n {
                $($k => run_n::<$k>(x0, p0, method, phi, q, h, r, zs),)*
                _ => Ok(None),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12)
}

#[allow(clippy::too_many_arguments)]
fn run_n<const N: usize>(
    x0: &DVector<f64>,
    p0: &DMatrix<f64>,
    method: Method,
    phi: &DMatrix<f64>,
    q: &DMatrix<f64>,
    h: &DMatrix<f64>,
    r: &DMatrix<f64>,
    zs: &[f64],
) -> Result<Option<FlatTrack>, EstError> {
    let n = N;
    let m = h.nrows();
    // the initial state is checked as the general filter checks it, the constant matrices once
    crate::filter::KalmanFilter::new(x0.clone(), p0.clone(), method)?;
    crate::filter::check_transition(n, phi, q)?;
    crate::filter::check_measurement(n, h, r)?;
    if !zs.len().is_multiple_of(m) {
        return Err(EstError::Shape(format!("each measurement must have {m} elements")));
    }
    let steps = zs.len() / m;
    let mut out = FlatTrack {
        x: Vec::with_capacity(steps * n),
        p: Vec::with_capacity(steps * n * n),
        innovation: Vec::with_capacity(steps * m),
        nis: Vec::with_capacity(steps),
    };
    let (f, qm, hm, rm) = (sq::<N>(phi), sq::<N>(q), sq::<N>(h), sq::<N>(r));
    let mut lr = rm;
    if !cholesky(&mut lr, m) {
        return Err(EstError::NotPositiveDefinite("R"));
    }
    // whitened H: L⁻¹H, column by column
    let mut hw = hm;
    for c in 0..n {
        let mut col = [0.0; N];
        for i in 0..m {
            col[i] = hm[i][c];
        }
        forward(&lr, &mut col, m);
        for i in 0..m {
            hw[i][c] = col[i];
        }
    }
    let mut x = [0.0; N];
    x[..n].copy_from_slice(x0.as_slice());
    let push_p = |out: &mut FlatTrack, p: &Sq<N>| {
        for row in p.iter().take(n) {
            out.p.extend_from_slice(&row[..n]);
        }
    };
    match method {
        Method::Conventional | Method::Joseph => {
            let mut p = sq::<N>(p0);
            for k in 0..steps {
                let z = &zs[k * m..(k + 1) * m];
                x = mat_vec(&f, &x, n, n);
                let fp = mul(&f, &p, n, n, n);
                p = mul_t_sym(&fp, &f, n, n);
                for i in 0..n {
                    for j in 0..n {
                        p[i][j] += 0.5 * (qm[i][j] + qm[j][i]);
                    }
                }
                if z.iter().all(|v| v.is_nan()) {
                    out.innovation.extend(std::iter::repeat_n(f64::NAN, m));
                    out.nis.push(f64::NAN);
                } else {
                    finite_z(z)?;
                    let hx = mat_vec(&hm, &x, m, n);
                    let mut nu = [0.0; N];
                    for i in 0..m {
                        nu[i] = z[i] - hx[i];
                    }
                    let pht = mul_t(&p, &hm, n, n, m); // n×m
                    let mut s = mul(&hm, &pht, m, n, m);
                    for i in 0..m {
                        for j in 0..m {
                            s[i][j] += rm[i][j];
                        }
                    }
                    let mut l = s;
                    if !cholesky(&mut l, m) {
                        return Err(EstError::Singular("innovation covariance S"));
                    }
                    // K = PHᵀS⁻¹: each row kᵢ solves S kᵢᵀ = (PHᵀ)ᵢᵀ
                    let mut kg = [[0.0; N]; N];
                    for i in 0..n {
                        let mut row = [0.0; N];
                        row[..m].copy_from_slice(&pht[i][..m]);
                        forward(&l, &mut row, m);
                        backward_t(&l, &mut row, m);
                        kg[i][..m].copy_from_slice(&row[..m]);
                    }
                    let mut w = nu;
                    forward(&l, &mut w, m);
                    let nis: f64 = w[..m].iter().map(|v| v * v).sum();
                    for i in 0..n {
                        for j in 0..m {
                            x[i] += kg[i][j] * nu[j];
                        }
                    }
                    if method == Method::Joseph {
                        let mut a = [[0.0; N]; N];
                        let kh = mul(&kg, &hm, n, m, n);
                        for i in 0..n {
                            for j in 0..n {
                                a[i][j] = if i == j { 1.0 } else { 0.0 } - kh[i][j];
                            }
                        }
                        let ap = mul(&a, &p, n, n, n);
                        let mut pn = mul_t_sym(&ap, &a, n, n);
                        let kr = mul(&kg, &rm, n, m, m);
                        let krk = mul_t_sym(&kr, &kg, n, m);
                        for i in 0..n {
                            for j in 0..n {
                                pn[i][j] += krk[i][j];
                            }
                        }
                        p = pn;
                    } else {
                        // P − K (PHᵀ)ᵀ
                        let kp = mul_t(&kg, &pht, n, m, n);
                        for i in 0..n {
                            for j in 0..n {
                                p[i][j] -= kp[i][j];
                            }
                        }
                    }
                    out.innovation.extend_from_slice(&nu[..m]);
                    out.nis.push(nis);
                }
                out.x.extend_from_slice(&x[..n]);
                push_p(&mut out, &p);
            }
        }
        Method::Ud => {
            let (u0, d0) = ud_factor(p0)?;
            let (uq, dq) = ud_factor(q)?;
            let (mut u, uqs) = (sq::<N>(&u0), sq::<N>(&uq));
            let mut d = [0.0; N];
            d[..n].copy_from_slice(d0.as_slice());
            let mut dqs = [0.0; N];
            dqs[..n].copy_from_slice(dq.as_slice());
            for k in 0..steps {
                let z = &zs[k * m..(k + 1) * m];
                x = mat_vec(&f, &x, n, n);
                let fu = mul(&f, &u, n, n, n);
                let d_prior = d;
                thornton(&fu, &d_prior, &uqs, &dqs, n, &mut u, &mut d);
                if z.iter().all(|v| v.is_nan()) {
                    out.innovation.extend(std::iter::repeat_n(f64::NAN, m));
                    out.nis.push(f64::NAN);
                } else {
                    finite_z(z)?;
                    let hx = mat_vec(&hm, &x, m, n);
                    for i in 0..m {
                        out.innovation.push(z[i] - hx[i]);
                    }
                    let mut zw = [0.0; N];
                    zw[..m].copy_from_slice(z);
                    forward(&lr, &mut zw, m);
                    let mut nis = 0.0;
                    for i in 0..m {
                        let nui = zw[i] - (0..n).map(|c| hw[i][c] * x[c]).sum::<f64>();
                        let (kg, alpha) = bierman(&mut u, &mut d, &hw[i], n);
                        for c in 0..n {
                            x[c] += kg[c] * nui;
                        }
                        nis += nui * nui / alpha;
                    }
                    out.nis.push(nis);
                }
                out.x.extend_from_slice(&x[..n]);
                let mut ud = [[0.0; N]; N];
                for i in 0..n {
                    for j in 0..n {
                        ud[i][j] = u[i][j] * d[j];
                    }
                }
                let p = mul_t_sym(&ud, &u, n, n);
                push_p(&mut out, &p);
            }
        }
        Method::Srif => {
            let phi_inv = phi.clone().try_inverse().ok_or(EstError::Singular("F (the SRIF time update needs Φ⁻¹)"))?;
            let fi = sq::<N>(&phi_inv);
            let (uq, dq) = ud_factor(q)?;
            let cols: Vec<usize> = (0..n).filter(|&j| dq[j] > 0.0).collect();
            let pcols = cols.len();
            let mut g = [[0.0; N]; N];
            for (kk, &j) in cols.iter().enumerate() {
                for i in 0..n {
                    g[i][kk] = uq[(i, j)] * dq[j].sqrt();
                }
            }
            // Φ⁻¹G is constant: then R̃Φ⁻¹G = R̃·(Φ⁻¹G) costs a triangular product per step
            let fig = mul(&fi, &g, n, n, pcols);
            // initial R̃ = triangularized L⁻¹ (P0 = LLᵀ), z̃ = R̃x0
            let mut l0 = sq::<N>(p0);
            if !cholesky(&mut l0, n) {
                return Err(EstError::NotPositiveDefinite("P0"));
            }
            let mut a = [[0.0; COLS]; ROWS];
            for c in 0..n {
                let mut col = [0.0; N];
                col[c] = 1.0;
                forward(&l0, &mut col, n);
                for i in 0..n {
                    a[i][c] = col[i];
                }
            }
            householder(&mut a, n, n);
            let mut rt = [[0.0; N]; N];
            for i in 0..n {
                for j in i..n {
                    rt[i][j] = a[i][j];
                }
            }
            let mut zt = mat_vec(&rt, &x, n, n);
            let mut buf = [[0.0; COLS]; ROWS];
            for k in 0..steps {
                let z = &zs[k * m..(k + 1) * m];
                // time update: triangularize [[I_p, 0, 0], [−R̃Φ⁻¹G, R̃Φ⁻¹, z̃]]
                let rfi = mul(&rt, &fi, n, n, n);
                let rfg = mul(&rt, &fig, n, n, pcols);
                for row in buf.iter_mut().take(pcols + n) {
                    row[..pcols + n + 1].fill(0.0);
                }
                let a = &mut buf;
                for i in 0..pcols {
                    a[i][i] = 1.0;
                }
                for i in 0..n {
                    for j in 0..pcols {
                        a[pcols + i][j] = -rfg[i][j];
                    }
                    for j in 0..n {
                        a[pcols + i][pcols + j] = rfi[i][j];
                    }
                    a[pcols + i][pcols + n] = zt[i];
                }
                householder_time_update(a, pcols, n);
                for i in 0..n {
                    for j in 0..n {
                        rt[i][j] = if j >= i { a[pcols + i][pcols + j] } else { 0.0 };
                    }
                    zt[i] = a[pcols + i][pcols + n];
                }
                if z.iter().all(|v| v.is_nan()) {
                    out.innovation.extend(std::iter::repeat_n(f64::NAN, m));
                    out.nis.push(f64::NAN);
                } else {
                    finite_z(z)?;
                    let xm = upper_solve(&rt, &zt, n)?;
                    let hx = mat_vec(&hm, &xm, m, n);
                    for i in 0..m {
                        out.innovation.push(z[i] - hx[i]);
                    }
                    let mut zw = [0.0; N];
                    zw[..m].copy_from_slice(z);
                    forward(&lr, &mut zw, m);
                    let a = &mut buf;
                    for i in 0..n {
                        a[i][..n].copy_from_slice(&rt[i][..n]);
                        a[i][n] = zt[i];
                    }
                    for i in 0..m {
                        a[n + i][..n].copy_from_slice(&hw[i][..n]);
                        a[n + i][n] = zw[i];
                    }
                    householder(a, n + m, n + 1);
                    for i in 0..n {
                        for j in 0..n {
                            rt[i][j] = if j >= i { a[i][j] } else { 0.0 };
                        }
                        zt[i] = a[i][n];
                    }
                    out.nis.push(a[n][n] * a[n][n]);
                }
                let rinv = upper_inverse(&rt, n)?;
                let xs = mat_vec(&rinv, &zt, n, n);
                out.x.extend_from_slice(&xs[..n]);
                let p = upper_gram(&rinv, n);
                push_p(&mut out, &p);
            }
        }
    }
    Ok(Some(out))
}

#[inline(always)]
fn mat_vec<const N: usize>(a: &Sq<N>, x: &[f64; N], r: usize, c: usize) -> [f64; N] {
    let mut o = [0.0; N];
    for i in 0..r {
        let mut s = 0.0;
        for j in 0..c {
            s += a[i][j] * x[j];
        }
        o[i] = s;
    }
    o
}

fn finite_z(z: &[f64]) -> Result<(), EstError> {
    if z.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(EstError::NonFinite("z (a partly-NaN measurement row)"))
    }
}

/// Bierman's scalar update (as in `filter.rs`) on arrays; returns the gain and α.
fn bierman<const N: usize>(u: &mut Sq<N>, d: &mut [f64; N], h: &[f64; N], n: usize) -> ([f64; N], f64) {
    let mut f = [0.0; N];
    for j in 0..n {
        let mut s = 0.0;
        for i in 0..=j {
            s += u[i][j] * h[i];
        }
        f[j] = s;
    }
    let mut v = [0.0; N];
    for i in 0..n {
        v[i] = d[i] * f[i];
    }
    let mut b = [0.0; N];
    let mut alpha = 1.0 + v[0] * f[0];
    d[0] /= alpha;
    b[0] = v[0];
    for j in 1..n {
        let beta = alpha;
        alpha += v[j] * f[j];
        let lambda = -f[j] / beta;
        d[j] *= beta / alpha;
        b[j] = v[j];
        for i in 0..j {
            let uij = u[i][j];
            u[i][j] = uij + b[i] * lambda;
            b[i] += v[j] * uij;
        }
    }
    for bi in b.iter_mut().take(n) {
        *bi /= alpha;
    }
    (b, alpha)
}

/// Thornton's MWGS time update (as in `filter.rs`) on arrays: W = [ΦU, U_q], weights (D, D_q).
fn thornton<const N: usize>(
    fu: &Sq<N>,
    d: &[f64; N],
    uq: &Sq<N>,
    dq: &[f64; N],
    n: usize,
    u: &mut Sq<N>,
    dn: &mut [f64; N],
) {
    let mut w = [[0.0; 2 * MAX_N]; MAX_N];
    for i in 0..n {
        w[i][..n].copy_from_slice(&fu[i][..n]);
        w[i][n..2 * n].copy_from_slice(&uq[i][..n]);
    }
    let mut dt = [0.0; 2 * MAX_N];
    dt[..n].copy_from_slice(&d[..n]);
    dt[n..2 * n].copy_from_slice(&dq[..n]);
    *u = [[0.0; N]; N];
    for k in (0..n).rev() {
        u[k][k] = 1.0;
        let mut c = [0.0; 2 * MAX_N];
        let mut dk = 0.0;
        for j in 0..2 * n {
            c[j] = dt[j] * w[k][j];
            dk += w[k][j] * c[j];
        }
        dn[k] = dk;
        if dk <= 0.0 {
            continue;
        }
        for i in 0..k {
            let mut s = 0.0;
            for j in 0..2 * n {
                s += w[i][j] * c[j];
            }
            let uik = s / dk;
            u[i][k] = uik;
            for j in 0..2 * n {
                w[i][j] -= uik * w[k][j];
            }
        }
    }
}
