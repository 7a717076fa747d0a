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

/// The capacity of quatdyn's C ABI: n ≤ 12 states, m ≤ 12 measurements.
pub const CAPACITY: usize = 12;

pub type Sq<T, const N: usize> = [[T; N]; N];

/// Why a fixed-capacity step was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FixedError {
    /// n or m is 0 or larger than the capacity.
    Dimension,
    /// An input holds NaN or ±∞.
    NonFinite,
    /// A covariance that must be positive (semi-)definite is not: P, Q or R.
    NotPositiveDefinite,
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

fn zeros<T: Real, const N: usize>() -> Sq<T, N> {
    [[T::zero(); N]; N]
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

/// c = a·b (a: r×k, b: k×c) on the leading blocks.
#[inline(always)]
pub fn mul<T: Real, const N: usize>(a: &Sq<T, N>, b: &Sq<T, N>, r: usize, k: usize, c: usize) -> Sq<T, N> {
    let mut o = zeros();
    for i in 0..r {
        for l in 0..k {
            let ail = a[i][l];
            if ail != T::zero() {
                for j in 0..c {
                    o[i][j] = o[i][j] + ail * b[l][j];
                }
            }
        }
    }
    o
}

/// c = a·bᵀ (a: r×k, b: c×k).
#[inline(always)]
pub fn mul_t<T: Real, const N: usize>(a: &Sq<T, N>, b: &Sq<T, N>, r: usize, k: usize, c: usize) -> Sq<T, N> {
    let mut o = zeros();
    for i in 0..r {
        for j in 0..c {
            let mut s = T::zero();
            for l in 0..k {
                s = s + a[i][l] * b[j][l];
            }
            o[i][j] = s;
        }
    }
    o
}

/// c = a·bᵀ when the result is known to be symmetric (a·P·aᵀ forms): the upper triangle is computed and mirrored.
#[inline(always)]
pub fn mul_t_sym<T: Real, const N: usize>(a: &Sq<T, N>, b: &Sq<T, N>, r: usize, k: usize) -> Sq<T, N> {
    let mut o = zeros();
    for i in 0..r {
        for j in i..r {
            let mut s = T::zero();
            for l in 0..k {
                s = s + a[i][l] * b[j][l];
            }
            o[i][j] = s;
            o[j][i] = s;
        }
    }
    o
}

#[inline(always)]
pub fn mat_vec<T: Real, const N: usize>(a: &Sq<T, N>, x: &[T; N], r: usize, c: usize) -> [T; N] {
    let mut o = [T::zero(); N];
    for i in 0..r {
        let mut s = T::zero();
        for j in 0..c {
            s = s + a[i][j] * x[j];
        }
        o[i] = s;
    }
    o
}

/// In-place lower Cholesky of the leading m×m block; false if not positive definite.
#[inline(always)]
pub fn cholesky<T: Real, const N: usize>(a: &mut Sq<T, N>, m: usize) -> bool {
    for j in 0..m {
        let mut d = a[j][j];
        for k in 0..j {
            d = d - a[j][k] * a[j][k];
        }
        if d <= T::zero() || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..m {
            let mut s = a[i][j];
            for k in 0..j {
                s = s - a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
        for k in j + 1..m {
            a[j][k] = T::zero();
        }
    }
    true
}

/// Solves L y = b in place (L lower, leading m×m).
#[inline(always)]
pub fn forward<T: Real, const N: usize>(l: &Sq<T, N>, b: &mut [T], m: usize) {
    for i in 0..m {
        let mut s = b[i];
        for k in 0..i {
            s = s - l[i][k] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

/// Solves Lᵀ y = b in place.
#[inline(always)]
pub fn backward_t<T: Real, const N: usize>(l: &Sq<T, N>, b: &mut [T], m: usize) {
    for i in (0..m).rev() {
        let mut s = b[i];
        for k in i + 1..m {
            s = s - l[k][i] * b[k];
        }
        b[i] = s / l[i][i];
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

/// U D Uᵀ factorization of a symmetric positive semi-definite P (Bierman 1977, Appendix V.A); a zero pivot
/// leaves its column of U at the unit vector, and admits no coupling to it (|p_ij|² ≤ p_ii·p_jj).
pub fn ud_factor<T: Real, const N: usize>(p: &Sq<T, N>, n: usize) -> Result<(Sq<T, N>, [T; N]), FixedError> {
    dims::<N>(n, 1)?;
    check_block(p, n, n)?;
    let mut u = zeros();
    let mut d = [T::zero(); N];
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
    Ok((u, d))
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

/// Time update x⁻ = Φx, P⁻ = ΦPΦᵀ + (Q + Qᵀ)/2 (Gelb 1974, Table 4.2-1), P⁻ exactly symmetric.
pub fn predict<T: Real, const N: usize>(
    x: &[T; N],
    p: &Sq<T, N>,
    phi: &Sq<T, N>,
    q: &Sq<T, N>,
    n: usize,
) -> Result<([T; N], Sq<T, N>), FixedError> {
    dims::<N>(n, 1)?;
    finite(&[&x[..n]])?;
    for a in [p, phi, q] {
        check_block(a, n, n)?;
    }
    let xn = mat_vec(phi, x, n, n);
    let fp = mul(phi, p, n, n, n);
    let mut pn = mul_t_sym(&fp, phi, n, n);
    let half = T::c(0.5);
    for i in 0..n {
        for j in 0..n {
            pn[i][j] = pn[i][j] + half * (q[i][j] + q[j][i]);
        }
    }
    if !finite_block(&pn, n, n) || !xn[..n].iter().all(|v| v.is_finite()) {
        return Err(FixedError::Overflow);
    }
    Ok((xn, pn))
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
    dims::<N>(n, m)?;
    finite(&[&x[..n], &z[..m]])?;
    check_block(p, n, n)?;
    check_block(h, m, n)?;
    check_block(r, m, m)?;
    // the temporaries live in blocks so their stack slots are reused (the C ABI runs this on small stacks)
    {
        let mut lr = *r;
        if !cholesky(&mut lr, m) {
            return Err(FixedError::NotPositiveDefinite);
        }
    }
    let g = kalman_gain(x, p, z, h, r, n, m)?;
    let (kg, nu, nis) = (&g.k, g.innovation, g.nis);
    let mut xn = *x;
    for i in 0..n {
        for j in 0..m {
            xn[i] = xn[i] + kg[i][j] * nu[j];
        }
    }
    let mut pn = {
        // A = I − KH
        let mut a = mul(kg, h, n, m, n);
        for i in 0..n {
            for j in 0..n {
                a[i][j] = if i == j { T::one() } else { T::zero() } - a[i][j];
            }
        }
        let ap = mul(&a, p, n, n, n);
        mul_t_sym(&ap, &a, n, n)
    };
    {
        let kr = mul(kg, r, n, m, m);
        let krk = mul_t_sym(&kr, kg, n, m);
        for i in 0..n {
            for j in 0..n {
                pn[i][j] = pn[i][j] + krk[i][j];
            }
        }
    }
    if !finite_block(&pn, n, n) || !xn[..n].iter().all(|v| v.is_finite()) || !nis.is_finite() {
        return Err(FixedError::Overflow);
    }
    Ok(Update { x: xn, p: pn, innovation: nu, nis })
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
    let hx = mat_vec(h, x, m, n);
    let mut nu = [T::zero(); N];
    for i in 0..m {
        nu[i] = z[i] - hx[i];
    }
    let pht = mul_t(p, h, n, n, m);
    // S = HPHᵀ + R, factored in place
    let mut l = mul(h, &pht, m, n, m);
    for i in 0..m {
        for j in 0..m {
            l[i][j] = l[i][j] + r[i][j];
        }
    }
    if !cholesky(&mut l, m) {
        return Err(FixedError::Singular);
    }
    // each row kᵢ of K solves S kᵢᵀ = (PHᵀ)ᵢᵀ
    let mut k = zeros::<T, N>();
    for i in 0..n {
        let mut row = [T::zero(); N];
        row[..m].copy_from_slice(&pht[i][..m]);
        forward(&l, &mut row, m);
        backward_t(&l, &mut row, m);
        k[i][..m].copy_from_slice(&row[..m]);
    }
    let mut w = nu;
    forward(&l, &mut w, m);
    let nis = w[..m].iter().fold(T::zero(), |a, v| a + *v * *v);
    Ok(Gain { k, pht, innovation: nu, nis })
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
    dims::<N>(n, 1)?;
    finite(&[&x[..n], &d[..n]])?;
    check_block(u, n, n)?;
    check_block(phi, n, n)?;
    let (uq, dq) = ud_factor(q, n)?;
    if d[..n].iter().any(|v| *v < T::zero()) {
        return Err(FixedError::NotPositiveDefinite);
    }
    let xn = mat_vec(phi, x, n, n);
    let fu = mul(phi, u, n, n, n);
    let (mut un, mut dn) = (zeros(), [T::zero(); N]);
    thornton(&fu, d, &uq, &dq, n, &mut un, &mut dn);
    if !finite_block(&un, n, n) || !dn[..n].iter().chain(&xn[..n]).all(|v| v.is_finite()) {
        return Err(FixedError::Overflow);
    }
    Ok(UdPrediction { x: xn, u: un, d: dn })
}

/// R = L Lᵀ by Cholesky, then the whitened rows of L⁻¹H: the form [`bierman`] processes one scalar at a time.
pub fn whiten<T: Real, const N: usize>(
    h: &Sq<T, N>,
    r: &Sq<T, N>,
    n: usize,
    m: usize,
) -> Result<(Sq<T, N>, Sq<T, N>), FixedError> {
    let mut lr = *r;
    if !cholesky(&mut lr, m) {
        return Err(FixedError::NotPositiveDefinite);
    }
    let mut hw = *h;
    for c in 0..n {
        let mut col = [T::zero(); N];
        for i in 0..m {
            col[i] = h[i][c];
        }
        forward(&lr, &mut col, m);
        for i in 0..m {
            hw[i][c] = col[i];
        }
    }
    Ok((lr, hw))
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
    dims::<N>(n, m)?;
    finite(&[&x[..n], &d[..n], &z[..m]])?;
    check_block(u, n, n)?;
    check_block(h, m, n)?;
    check_block(r, m, m)?;
    if d[..n].iter().any(|v| *v < T::zero()) {
        return Err(FixedError::NotPositiveDefinite);
    }
    let (lr, hw) = whiten(h, r, n, m)?;
    let hx = mat_vec(h, x, m, n);
    let mut innovation = [T::zero(); N];
    for i in 0..m {
        innovation[i] = z[i] - hx[i];
    }
    let (mut xn, mut un, mut dn) = (*x, *u, *d);
    let nis = ud_update_whitened(&mut xn, &mut un, &mut dn, &z[..m], &lr, &hw, n, m);
    if !finite_block(&un, n, n) || !dn[..n].iter().chain(&xn[..n]).all(|v| v.is_finite()) || !nis.is_finite() {
        return Err(FixedError::Overflow);
    }
    Ok(UdUpdate { x: xn, u: un, d: dn, innovation, nis })
}
