//! Dense kernels on the leading blocks of fixed-capacity, row-major `[[T; N]; N]` matrices ([`Sq`]): products
//! (with a transposed factor, or symmetric results), matrix–vector, the lower Cholesky factor and its two
//! triangular solves. The filters of [`super`] are written on these.

// index loops mirror the textbook algorithms line by line
#![allow(clippy::needless_range_loop)]

use quatdyn_rot::Real;

/// A fixed-capacity N×N matrix, row-major; a kernel reads or writes only its leading block.
pub type Sq<T, const N: usize> = [[T; N]; N];

/// The zero matrix of capacity N.
#[must_use]
pub fn zeros<T: Real, const N: usize>() -> Sq<T, N> {
    [[T::zero(); N]; N]
}

/// o = a·b (a: r×k, b: k×c) on the leading blocks, written into `o` (its r×c block is overwritten).
#[inline(always)]
pub fn mul_into<T: Real, const N: usize>(a: &Sq<T, N>, b: &Sq<T, N>, r: usize, k: usize, c: usize, o: &mut Sq<T, N>) {
    for row in o.iter_mut().take(r) {
        row[..c].fill(T::zero());
    }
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
}

/// c = a·b (a: r×k, b: k×c) on the leading blocks.
#[inline(always)]
pub fn mul<T: Real, const N: usize>(a: &Sq<T, N>, b: &Sq<T, N>, r: usize, k: usize, c: usize) -> Sq<T, N> {
    let mut o = zeros();
    mul_into(a, b, r, k, c, &mut o);
    o
}

/// o = a·bᵀ (a: r×k, b: c×k), written into o's r×c block.
#[inline(always)]
pub fn mul_t_into<T: Real, const N: usize>(a: &Sq<T, N>, b: &Sq<T, N>, r: usize, k: usize, c: usize, o: &mut Sq<T, N>) {
    for i in 0..r {
        for j in 0..c {
            let mut s = T::zero();
            for l in 0..k {
                s = s + a[i][l] * b[j][l];
            }
            o[i][j] = s;
        }
    }
}

/// c = a·bᵀ (a: r×k, b: c×k).
#[inline(always)]
pub fn mul_t<T: Real, const N: usize>(a: &Sq<T, N>, b: &Sq<T, N>, r: usize, k: usize, c: usize) -> Sq<T, N> {
    let mut o = zeros();
    mul_t_into(a, b, r, k, c, &mut o);
    o
}

/// o (+)= a·bᵀ when the result is known to be symmetric (a·P·aᵀ forms): the upper triangle is computed and
/// mirrored. With `add`, the product is added to o's r×r block instead of replacing it.
#[inline(always)]
pub fn mul_t_sym_into<T: Real, const N: usize>(
    a: &Sq<T, N>,
    b: &Sq<T, N>,
    r: usize,
    k: usize,
    add: bool,
    o: &mut Sq<T, N>,
) {
    for i in 0..r {
        for j in i..r {
            let mut s = T::zero();
            for l in 0..k {
                s = s + a[i][l] * b[j][l];
            }
            let v = if add { o[i][j] + s } else { s };
            o[i][j] = v;
            o[j][i] = v;
        }
    }
}

/// c = a·bᵀ when the result is known to be symmetric.
#[inline(always)]
pub fn mul_t_sym<T: Real, const N: usize>(a: &Sq<T, N>, b: &Sq<T, N>, r: usize, k: usize) -> Sq<T, N> {
    let mut o = zeros();
    mul_t_sym_into(a, b, r, k, false, &mut o);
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
