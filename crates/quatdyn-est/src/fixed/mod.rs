//! Fixed-capacity Kalman filtering in `no_std`, generic over `f32`/`f64`: the predict and update steps of the
//! Joseph and U-D forms on stack arrays of capacity `N` with the live size n ≤ N chosen at run time. No heap, no
//! global state; every function is pure (inputs by reference, a new state returned) so a refused step leaves
//! the caller's filter as it was. [`crate::fast`] runs whole tracks on these kernels; quatdyn's C ABI exposes them.
//!
//! Layout: matrices are `[[T; N]; N]`, row-major, only the leading n×n (or m×n) block is read or written.
//! U-D: P = U·diag(d)·Uᵀ with U unit upper triangular (Bierman 1977, *Factorization Methods for Discrete
//! Sequential Estimation*, Appendix V.A).

// index loops mirror the published algorithms (Bierman, Thornton) line by line
#![allow(clippy::needless_range_loop)]

use quatdyn_rot::Real;

mod dense;
pub use dense::{
    backward_t, cholesky, forward, mat_vec, mul, mul_into, mul_t, mul_t_into, mul_t_sym, mul_t_sym_into, zeros, Sq,
};

/// The capacity of quatdyn's C ABI: n ≤ 12 states, m ≤ 12 measurements.
pub const CAPACITY: usize = 12;

/// Why a fixed-capacity step was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FixedError {
    /// n or m is 0 or larger than the capacity.
    Dimension,
    /// An input holds NaN or ±∞.
    NonFinite,
    /// A covariance that must be positive semi-definite is not (P, Q or R), or a U-D weight d is negative.
    NotPositiveDefinite,
    /// Q or R is not symmetric (beyond [`symmetry_tolerance`] of its largest entry).
    NotSymmetric,
    /// R is singular: the U-D update whitens z by R's Cholesky factor, so it needs R positive definite (Joseph's
    /// form takes a singular R).
    NoiseSingular,
    /// The innovation covariance S = HPHᵀ + R is singular.
    Singular,
    /// Finite inputs gave a non-finite result (magnitudes near the type's range).
    Overflow,
}

/// A measurement update's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update<T, const N: usize> {
    pub x: [T; N],
    /// The updated covariance P⁺.
    pub p: Sq<T, N>,
    /// ν = z − H x⁻, in the measurement's units (leading m).
    pub innovation: [T; N],
    /// νᵀ S⁻¹ ν.
    pub nis: T,
}

/// A U-D time update's result: x⁻ and the factors of P⁻ = U·diag(d)·Uᵀ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UdPrediction<T, const N: usize> {
    pub x: [T; N],
    pub u: Sq<T, N>,
    pub d: [T; N],
}

/// A U-D measurement update's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UdUpdate<T, const N: usize> {
    pub x: [T; N],
    pub u: Sq<T, N>,
    pub d: [T; N],
    pub innovation: [T; N],
    pub nis: T,
}

fn finite<T: Real>(rows: &[&[T]]) -> Result<(), FixedError> {
    if rows.iter().all(|r| r.iter().all(|v| v.is_finite())) {
        Ok(())
    } else {
        Err(FixedError::NonFinite)
    }
}

fn finite_block<T: Real, const N: usize>(a: &Sq<T, N>, r: usize, c: usize) -> bool {
    a[..r].iter().all(|row| row[..c].iter().all(|v| v.is_finite()))
}

fn check_block<T: Real, const N: usize>(a: &Sq<T, N>, r: usize, c: usize) -> Result<(), FixedError> {
    if finite_block(a, r, c) {
        Ok(())
    } else {
        Err(FixedError::NonFinite)
    }
}

fn dims<const N: usize>(n: usize, m: usize) -> Result<(), FixedError> {
    if n == 0 || m == 0 || n > N || m > N {
        Err(FixedError::Dimension)
    } else {
        Ok(())
    }
}

/// Bierman's scalar update (Bierman 1977, §V.3) of P = UDUᵀ by one whitened measurement row h (unit variance);
/// returns the gain and α = h P hᵀ + 1.
pub fn bierman<T: Real, const N: usize>(u: &mut Sq<T, N>, d: &mut [T; N], h: &[T; N], n: usize) -> ([T; N], T) {
    let mut f = [T::zero(); N];
    for j in 0..n {
        let mut s = T::zero();
        for i in 0..=j {
            s = s + u[i][j] * h[i];
        }
        f[j] = s;
    }
    let mut v = [T::zero(); N];
    for i in 0..n {
        v[i] = d[i] * f[i];
    }
    let mut b = [T::zero(); N];
    let mut alpha = T::one() + v[0] * f[0];
    d[0] = d[0] / alpha;
    b[0] = v[0];
    for j in 1..n {
        let beta = alpha;
        alpha = alpha + v[j] * f[j];
        let lambda = -f[j] / beta;
        d[j] = d[j] * (beta / alpha);
        b[j] = v[j];
        for i in 0..j {
            let uij = u[i][j];
            u[i][j] = uij + b[i] * lambda;
            b[i] = b[i] + v[j] * uij;
        }
    }
    for bi in b.iter_mut().take(n) {
        *bi = *bi / alpha;
    }
    (b, alpha)
}

/// Thornton's modified weighted Gram–Schmidt time update (Bierman 1977, §VI.2): W = [ΦU, U_q], weights (D, D_q).
pub fn thornton<T: Real, const N: usize>(
    fu: &Sq<T, N>,
    d: &[T; N],
    uq: &Sq<T, N>,
    dq: &[T; N],
    n: usize,
    u: &mut Sq<T, N>,
    dn: &mut [T; N],
) {
    let mut w = [[T::zero(); 2 * CAPACITY]; CAPACITY];
    for i in 0..n {
        w[i][..n].copy_from_slice(&fu[i][..n]);
        w[i][n..2 * n].copy_from_slice(&uq[i][..n]);
    }
    let mut dt = [T::zero(); 2 * CAPACITY];
    dt[..n].copy_from_slice(&d[..n]);
    dt[n..2 * n].copy_from_slice(&dq[..n]);
    *u = zeros();
    for k in (0..n).rev() {
        u[k][k] = T::one();
        let mut c = [T::zero(); 2 * CAPACITY];
        let mut dk = T::zero();
        for j in 0..2 * n {
            c[j] = dt[j] * w[k][j];
            dk = dk + w[k][j] * c[j];
        }
        dn[k] = dk;
        if dk <= T::zero() {
            continue;
        }
        for i in 0..k {
            let mut s = T::zero();
            for j in 0..2 * n {
                s = s + w[i][j] * c[j];
            }
            let uik = s / dk;
            u[i][k] = uik;
            for j in 0..2 * n {
                w[i][j] = w[i][j] - uik * w[k][j];
            }
        }
    }
}

/// The relative asymmetry |a_ij − a_ji| / max|a| that a noise covariance may carry from rounding: 1e-9 in f64,
/// 64ε (7.6e-6) in f32.
#[must_use]
pub fn symmetry_tolerance<T: Real>() -> T {
    T::c(1e-9).max(T::c(64.0) * T::epsilon())
}

/// A noise covariance (Q or R, leading n×n) as the filters take it: finite, symmetric to
/// [`symmetry_tolerance`], and positive semi-definite ([`ud_factor`] of its symmetric part succeeds).
pub fn check_covariance<T: Real, const N: usize>(a: &Sq<T, N>, n: usize) -> Result<(), FixedError> {
    dims::<N>(n, 1)?;
    check_block(a, n, n)?;
    let scale = a[..n].iter().flat_map(|r| r[..n].iter()).fold(T::zero(), |m, v| m.max(v.abs()));
    let tol = symmetry_tolerance::<T>() * scale;
    let mut sym = *a;
    for i in 0..n {
        for j in i + 1..n {
            if (a[i][j] - a[j][i]).abs() > tol {
                return Err(FixedError::NotSymmetric);
            }
            let v = (a[i][j] + a[j][i]) * T::c(0.5);
            (sym[i][j], sym[j][i]) = (v, v);
        }
    }
    let (mut u, mut d) = (zeros(), [T::zero(); N]);
    ud_factor_into(&sym, n, &mut u, &mut d)
}

/// U D Uᵀ factorization of a symmetric positive semi-definite P (Bierman 1977, Appendix V.A); a zero pivot
/// leaves its column of U at the unit vector, and admits no coupling to it (|p_ij|² ≤ p_ii·p_jj).
pub fn ud_factor<T: Real, const N: usize>(p: &Sq<T, N>, n: usize) -> Result<(Sq<T, N>, [T; N]), FixedError> {
    let (mut u, mut d) = (zeros(), [T::zero(); N]);
    ud_factor_into(p, n, &mut u, &mut d)?;
    Ok((u, d))
}

/// [`ud_factor`] written into `u` and `d` (no 12×12 matrix returned by value).
pub fn ud_factor_into<T: Real, const N: usize>(
    p: &Sq<T, N>,
    n: usize,
    u: &mut Sq<T, N>,
    d: &mut [T; N],
) -> Result<(), FixedError> {
    dims::<N>(n, 1)?;
    check_block(p, n, n)?;
    *u = zeros();
    *d = [T::zero(); N];
    let scale = p[..n].iter().flat_map(|r| r[..n].iter()).fold(T::min_positive_value(), |a, v| a.max(v.abs()));
    let (neg_tol, coupling_tol) =
        (T::c(1e-12).max(T::c(100.0) * T::epsilon()), T::c(1e-9).max(T::c(1e4) * T::epsilon()));
    for j in (0..n).rev() {
        u[j][j] = T::one();
        let mut dj = p[j][j];
        for k in j + 1..n {
            dj = dj - d[k] * u[j][k] * u[j][k];
        }
        if dj < -neg_tol * scale {
            return Err(FixedError::NotPositiveDefinite);
        }
        d[j] = dj.max(T::zero());
        for i in 0..j {
            let mut s = p[i][j];
            for k in j + 1..n {
                s = s - d[k] * u[i][k] * u[j][k];
            }
            if d[j] == T::zero() && s.abs() > coupling_tol * scale {
                return Err(FixedError::NotPositiveDefinite);
            }
            u[i][j] = if d[j] > T::zero() { s / d[j] } else { T::zero() };
        }
    }
    Ok(())
}

/// P = U·diag(d)·Uᵀ.
#[must_use]
pub fn ud_covariance<T: Real, const N: usize>(u: &Sq<T, N>, d: &[T; N], n: usize) -> Sq<T, N> {
    let mut ud = zeros();
    for i in 0..n {
        for j in 0..n {
            ud[i][j] = u[i][j] * d[j];
        }
    }
    mul_t_sym(&ud, u, n, n)
}

/// Time update x⁻ = Φx, P⁻ = ΦPΦᵀ + (Q + Qᵀ)/2 (Gelb 1974, Table 4.2-1), P⁻ exactly symmetric. Q is the
/// caller's to check (once, with [`check_covariance`], for a constant Q).
pub fn predict<T: Real, const N: usize>(
    x: &[T; N],
    p: &Sq<T, N>,
    phi: &Sq<T, N>,
    q: &Sq<T, N>,
    n: usize,
) -> Result<([T; N], Sq<T, N>), FixedError> {
    let (mut xn, mut pn) = (*x, *p);
    predict_in_place(&mut xn, &mut pn, phi, q, n)?;
    Ok((xn, pn))
}

/// [`predict`] on x and P in place, with one temporary matrix (the C ABI runs this on small stacks). On an
/// error x and P are unchanged, except after [`FixedError::Overflow`], where they hold the overflowed step.
pub fn predict_in_place<T: Real, const N: usize>(
    x: &mut [T; N],
    p: &mut Sq<T, N>,
    phi: &Sq<T, N>,
    q: &Sq<T, N>,
    n: usize,
) -> Result<(), FixedError> {
    dims::<N>(n, 1)?;
    finite(&[&x[..n]])?;
    for a in [&*p, phi, q] {
        check_block(a, n, n)?;
    }
    *x = mat_vec(phi, x, n, n);
    let mut fp = zeros();
    mul_into(phi, p, n, n, n, &mut fp);
    mul_t_sym_into(&fp, phi, n, n, false, p);
    let half = T::c(0.5);
    for i in 0..n {
        for j in 0..n {
            p[i][j] = p[i][j] + half * (q[i][j] + q[j][i]);
        }
    }
    if !finite_block(p, n, n) || !x[..n].iter().all(|v| v.is_finite()) {
        return Err(FixedError::Overflow);
    }
    Ok(())
}

/// Measurement update in Joseph's form (Bucy & Joseph 1968; Gelb 1974, eq. 4.2-22): K = PHᵀS⁻¹ with
/// S = HPHᵀ + R by Cholesky, x⁺ = x + Kν, P⁺ = (I − KH)P(I − KH)ᵀ + KRKᵀ, symmetric and ⪰ 0 for any gain.
#[allow(clippy::too_many_arguments)]
pub fn joseph_update<T: Real, const N: usize>(
    x: &[T; N],
    p: &Sq<T, N>,
    z: &[T; N],
    h: &Sq<T, N>,
    r: &Sq<T, N>,
    n: usize,
    m: usize,
) -> Result<Update<T, N>, FixedError> {
    let (mut xn, mut pn) = (*x, *p);
    let (innovation, nis) = joseph_update_in_place(&mut xn, &mut pn, z, h, r, n, m)?;
    Ok(Update { x: xn, p: pn, innovation, nis })
}

/// [`joseph_update`] on x and P in place; returns the innovation and the NIS. On an error x and P are unchanged,
/// except after [`FixedError::Overflow`], where they hold the overflowed step.
#[allow(clippy::too_many_arguments)]
pub fn joseph_update_in_place<T: Real, const N: usize>(
    x: &mut [T; N],
    p: &mut Sq<T, N>,
    z: &[T; N],
    h: &Sq<T, N>,
    r: &Sq<T, N>,
    n: usize,
    m: usize,
) -> Result<([T; N], T), FixedError> {
    dims::<N>(n, m)?;
    finite(&[&x[..n], &z[..m]])?;
    check_block(p, n, n)?;
    check_block(h, m, n)?;
    check_block(r, m, m)?;
    // R ⪰ 0 and symmetric; a singular R (a noise-free measurement) is fine while S = HPHᵀ + R is not
    check_covariance(r, m)?;
    let mut work = zeros();
    let mut g = Gain { k: zeros(), pht: zeros(), innovation: [T::zero(); N], nis: T::zero() };
    kalman_gain_into(x, p, z, h, r, n, m, &mut g)?;
    let (kg, nu, nis) = (&g.k, g.innovation, g.nis);
    for i in 0..n {
        for j in 0..m {
            x[i] = x[i] + kg[i][j] * nu[j];
        }
    }
    mul_into(kg, h, n, m, n, &mut work);
    for i in 0..n {
        for j in 0..n {
            work[i][j] = if i == j { T::one() } else { T::zero() } - work[i][j];
        }
    }
    let mut ap = zeros();
    mul_into(&work, p, n, n, n, &mut ap);
    mul_t_sym_into(&ap, &work, n, n, false, p);
    // + (KR)Kᵀ, KR in the AP buffer
    mul_into(kg, r, n, m, m, &mut ap);
    mul_t_sym_into(&ap, kg, n, m, true, p);
    if !finite_block(p, n, n) || !x[..n].iter().all(|v| v.is_finite()) || !nis.is_finite() {
        return Err(FixedError::Overflow);
    }
    Ok((nu, nis))
}

/// The gain of a measurement update: K = PHᵀS⁻¹ (n×m), S = HPHᵀ + R factored by Cholesky.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gain<T, const N: usize> {
    pub k: Sq<T, N>,
    /// PHᵀ (n×m), for the covariance update P − K(PHᵀ)ᵀ.
    pub pht: Sq<T, N>,
    pub innovation: [T; N],
    pub nis: T,
}

/// K = PHᵀS⁻¹ with S = HPHᵀ + R by Cholesky (Gelb 1974, Table 4.2-1), the innovation ν = z − Hx and νᵀS⁻¹ν. No
/// input checks: the caller has made them.
pub fn kalman_gain<T: Real, const N: usize>(
    x: &[T; N],
    p: &Sq<T, N>,
    z: &[T],
    h: &Sq<T, N>,
    r: &Sq<T, N>,
    n: usize,
    m: usize,
) -> Result<Gain<T, N>, FixedError> {
    let mut g = Gain { k: zeros(), pht: zeros(), innovation: [T::zero(); N], nis: T::zero() };
    kalman_gain_into(x, p, z, h, r, n, m, &mut g)?;
    Ok(g)
}

/// [`kalman_gain`] written into `g` (no 12×12 matrix is returned by value).
#[allow(clippy::too_many_arguments)]
pub fn kalman_gain_into<T: Real, const N: usize>(
    x: &[T; N],
    p: &Sq<T, N>,
    z: &[T],
    h: &Sq<T, N>,
    r: &Sq<T, N>,
    n: usize,
    m: usize,
    g: &mut Gain<T, N>,
) -> Result<(), FixedError> {
    let hx = mat_vec(h, x, m, n);
    for i in 0..m {
        g.innovation[i] = z[i] - hx[i];
    }
    mul_t_into(p, h, n, n, m, &mut g.pht);
    // S = HPHᵀ + R, factored in place
    let mut l = zeros();
    mul_into(h, &g.pht, m, n, m, &mut l);
    for i in 0..m {
        for j in 0..m {
            l[i][j] = l[i][j] + r[i][j];
        }
    }
    if !cholesky(&mut l, m) {
        return Err(FixedError::Singular);
    }
    // each row kᵢ of K solves S kᵢᵀ = (PHᵀ)ᵢᵀ
    for i in 0..n {
        let mut row = [T::zero(); N];
        row[..m].copy_from_slice(&g.pht[i][..m]);
        forward(&l, &mut row, m);
        backward_t(&l, &mut row, m);
        g.k[i][..m].copy_from_slice(&row[..m]);
    }
    let mut w = g.innovation;
    forward(&l, &mut w, m);
    g.nis = w[..m].iter().fold(T::zero(), |a, v| a + *v * *v);
    Ok(())
}

/// U-D time update: x⁻ = Φx and Thornton's MWGS on [ΦU, U_q] with Q = U_q D_q U_qᵀ factored here.
pub fn ud_predict<T: Real, const N: usize>(
    x: &[T; N],
    u: &Sq<T, N>,
    d: &[T; N],
    phi: &Sq<T, N>,
    q: &Sq<T, N>,
    n: usize,
) -> Result<UdPrediction<T, N>, FixedError> {
    let (mut xn, mut un, mut dn) = (*x, *u, *d);
    ud_predict_in_place(&mut xn, &mut un, &mut dn, phi, q, n)?;
    Ok(UdPrediction { x: xn, u: un, d: dn })
}

/// [`ud_predict`] on x, U and d in place. On an error they are unchanged, except after
/// [`FixedError::Overflow`], where they hold the overflowed step.
pub fn ud_predict_in_place<T: Real, const N: usize>(
    x: &mut [T; N],
    u: &mut Sq<T, N>,
    d: &mut [T; N],
    phi: &Sq<T, N>,
    q: &Sq<T, N>,
    n: usize,
) -> Result<(), FixedError> {
    dims::<N>(n, 1)?;
    finite(&[&x[..n], &d[..n]])?;
    check_block(u, n, n)?;
    check_block(phi, n, n)?;
    check_covariance(q, n)?;
    let (mut uq, mut dq) = (zeros(), [T::zero(); N]);
    ud_factor_into(q, n, &mut uq, &mut dq)?;
    if d[..n].iter().any(|v| *v < T::zero()) {
        return Err(FixedError::NotPositiveDefinite);
    }
    *x = mat_vec(phi, x, n, n);
    let mut fu = zeros();
    mul_into(phi, u, n, n, n, &mut fu);
    let d_prior = *d;
    thornton(&fu, &d_prior, &uq, &dq, n, u, d);
    if !finite_block(u, n, n) || !d[..n].iter().chain(&x[..n]).all(|v| v.is_finite()) {
        return Err(FixedError::Overflow);
    }
    Ok(())
}

/// R = L Lᵀ by Cholesky, then the whitened rows of L⁻¹H: the form [`bierman`] processes one scalar at a time.
pub fn whiten<T: Real, const N: usize>(
    h: &Sq<T, N>,
    r: &Sq<T, N>,
    n: usize,
    m: usize,
) -> Result<(Sq<T, N>, Sq<T, N>), FixedError> {
    let (mut lr, mut hw) = (zeros(), zeros());
    whiten_into(h, r, n, m, &mut lr, &mut hw)?;
    Ok((lr, hw))
}

/// [`whiten`] written into `lr` and `hw`.
pub fn whiten_into<T: Real, const N: usize>(
    h: &Sq<T, N>,
    r: &Sq<T, N>,
    n: usize,
    m: usize,
    lr: &mut Sq<T, N>,
    hw: &mut Sq<T, N>,
) -> Result<(), FixedError> {
    check_covariance(r, m)?;
    *lr = *r;
    if !cholesky(lr, m) {
        return Err(FixedError::NoiseSingular);
    }
    *hw = *h;
    for c in 0..n {
        let mut col = [T::zero(); N];
        for i in 0..m {
            col[i] = h[i][c];
        }
        forward(lr, &mut col, m);
        for i in 0..m {
            hw[i][c] = col[i];
        }
    }
    Ok(())
}

/// U-D measurement update with R already whitened ([`whiten`]): L⁻¹z processed as m scalar Bierman updates.
/// Returns the NIS; x, U and d are updated in place.
#[allow(clippy::too_many_arguments)]
pub fn ud_update_whitened<T: Real, const N: usize>(
    x: &mut [T; N],
    u: &mut Sq<T, N>,
    d: &mut [T; N],
    z: &[T],
    lr: &Sq<T, N>,
    hw: &Sq<T, N>,
    n: usize,
    m: usize,
) -> T {
    let mut zw = [T::zero(); N];
    zw[..m].copy_from_slice(&z[..m]);
    forward(lr, &mut zw, m);
    let mut nis = T::zero();
    for i in 0..m {
        let mut hx = T::zero();
        for c in 0..n {
            hx = hx + hw[i][c] * x[c];
        }
        let nui = zw[i] - hx;
        let (kg, alpha) = bierman(u, d, &hw[i], n);
        for c in 0..n {
            x[c] = x[c] + kg[c] * nui;
        }
        nis = nis + nui * nui / alpha;
    }
    nis
}

/// U-D measurement update (Bierman 1977, §V.3): R whitened by its Cholesky factor, then one scalar update per
/// measurement. Equal to the Joseph form's x⁺ and UDUᵀ = P⁺ to rounding.
#[allow(clippy::too_many_arguments)]
pub fn ud_update<T: Real, const N: usize>(
    x: &[T; N],
    u: &Sq<T, N>,
    d: &[T; N],
    z: &[T; N],
    h: &Sq<T, N>,
    r: &Sq<T, N>,
    n: usize,
    m: usize,
) -> Result<UdUpdate<T, N>, FixedError> {
    let (mut xn, mut un, mut dn) = (*x, *u, *d);
    let (innovation, nis) = ud_update_in_place(&mut xn, &mut un, &mut dn, z, h, r, n, m)?;
    Ok(UdUpdate { x: xn, u: un, d: dn, innovation, nis })
}

/// [`ud_update`] on x, U and d in place; returns the innovation and the NIS. On an error they are unchanged,
/// except after [`FixedError::Overflow`], where they hold the overflowed step.
#[allow(clippy::too_many_arguments)]
pub fn ud_update_in_place<T: Real, const N: usize>(
    x: &mut [T; N],
    u: &mut Sq<T, N>,
    d: &mut [T; N],
    z: &[T; N],
    h: &Sq<T, N>,
    r: &Sq<T, N>,
    n: usize,
    m: usize,
) -> Result<([T; N], T), FixedError> {
    dims::<N>(n, m)?;
    finite(&[&x[..n], &d[..n], &z[..m]])?;
    check_block(u, n, n)?;
    check_block(h, m, n)?;
    check_block(r, m, m)?;
    if d[..n].iter().any(|v| *v < T::zero()) {
        return Err(FixedError::NotPositiveDefinite);
    }
    let (mut lr, mut hw) = (zeros(), zeros());
    whiten_into(h, r, n, m, &mut lr, &mut hw)?;
    let hx = mat_vec(h, x, m, n);
    let mut innovation = [T::zero(); N];
    for i in 0..m {
        innovation[i] = z[i] - hx[i];
    }
    let nis = ud_update_whitened(x, u, d, &z[..m], &lr, &hw, n, m);
    if !finite_block(u, n, n) || !d[..n].iter().chain(&x[..n]).all(|v| v.is_finite()) || !nis.is_finite() {
        return Err(FixedError::Overflow);
    }
    Ok((innovation, nis))
}
