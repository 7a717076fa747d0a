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
use crate::fixed::{self, cholesky, forward, mat_vec, mul, mul_t, thornton};

pub const MAX_N: usize = fixed::CAPACITY;
pub const MAX_M: usize = 8;
const ROWS: usize = 2 * MAX_N + MAX_M;
const COLS: usize = 2 * MAX_N + 1;

type Sq<const N: usize> = fixed::Sq<f64, N>;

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
    let (lr, hw) = fixed::whiten(&hm, &rm, n, m).map_err(|_| EstError::NotPositiveDefinite("R"))?;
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
                fixed::predict_in_place(&mut x, &mut p, &f, &qm, n)
                    .map_err(|_| EstError::Overflow("the time update"))?;
                if z.iter().all(|v| v.is_nan()) {
                    out.innovation.extend(std::iter::repeat_n(f64::NAN, m));
                    out.nis.push(f64::NAN);
                } else {
                    finite_z(z)?;
                    let mut zf = [0.0; N];
                    zf[..m].copy_from_slice(z);
                    let (nu, nis) = if method == Method::Joseph {
                        fixed::joseph_update_in_place(&mut x, &mut p, &zf, &hm, &rm, n, m).map_err(update_error)?
                    } else {
                        let g = fixed::kalman_gain(&x, &p, z, &hm, &rm, n, m).map_err(update_error)?;
                        for i in 0..n {
                            for j in 0..m {
                                x[i] += g.k[i][j] * g.innovation[j];
                            }
                        }
                        // P − K (PHᵀ)ᵀ
                        let kp = mul_t(&g.k, &g.pht, n, m, n);
                        for i in 0..n {
                            for j in 0..n {
                                p[i][j] -= kp[i][j];
                            }
                        }
                        (g.innovation, g.nis)
                    };
                    out.innovation.extend_from_slice(&nu[..m]);
                    out.nis.push(nis);
                }
                out.x.extend_from_slice(&x[..n]);
                push_p(&mut out, &p);
            }
        }
        Method::Ud => {
            let (u0, d0) = ud_factor(p0)?;
            let (uqs, dqs) = fixed::ud_factor(&qm, n).map_err(|_| EstError::NotPositiveDefinite("Q"))?;
            let mut u = sq::<N>(&u0);
            let mut d = [0.0; N];
            d[..n].copy_from_slice(d0.as_slice());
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
                    out.nis.push(fixed::ud_update_whitened(&mut x, &mut u, &mut d, z, &lr, &hw, n, m));
                }
                out.x.extend_from_slice(&x[..n]);
                push_p(&mut out, &fixed::ud_covariance(&u, &d, n));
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

fn update_error(e: fixed::FixedError) -> EstError {
    match e {
        fixed::FixedError::Singular => EstError::Singular("innovation covariance S"),
        fixed::FixedError::Overflow => EstError::Overflow("the measurement update"),
        fixed::FixedError::NotPositiveDefinite => EstError::NotPositiveDefinite("R"),
        fixed::FixedError::NotSymmetric => EstError::BadParameter("R is not symmetric"),
        fixed::FixedError::NoiseSingular => EstError::Singular("R (the U-D form whitens by its Cholesky factor)"),
        _ => EstError::NonFinite("the measurement update's inputs"),
    }
}

fn finite_z(z: &[f64]) -> Result<(), EstError> {
    if z.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(EstError::NonFinite("z (a partly-NaN measurement row)"))
    }
}
