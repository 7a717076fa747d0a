//! Rotations estimated from data: the weighted mean of rotations, Wahba's problem (align vectors), and the
//! nearest rotation to an arbitrary matrix. The 4×4 symmetric eigenproblem by nalgebra; the 3×3 SVD by one-sided
//! Jacobi here (nalgebra's loses the small singular values' relative accuracy that Wahba's problem needs).

use nalgebra::{Matrix4, RealField, SymmetricEigen};
use num_traits::Float;

use core::borrow::Borrow;

use crate::vector::{self, cross, dot, Mat3};
use crate::{Quaternion, Real, RotError, UnitQuaternion};

/// The rotation nearest to B in the Frobenius norm, maximizing tr(Rᵀ·B): R = U·diag(1, 1, d)·Vᵀ with
/// d = det(U·Vᵀ) (Markley 1988, "Attitude determination using vector observations and the SVD", JAS 36(3)).
/// Also returns the singular values in descending order.
fn nearest_rotation_svd<T: Real + RealField>(b: &[[T; 3]; 3]) -> Option<(Mat3<T>, [T; 3])> {
    let (u, sv, v) = svd3(b)?;
    // R = U·diag(1, 1, d)·Vᵀ with d = det(U)·det(V), so det R = +1
    let d = det3(&u) * det3(&v);
    let r = Mat3(core::array::from_fn(|i| {
        core::array::from_fn(|j| u[i][0] * v[j][0] + u[i][1] * v[j][1] + d * u[i][2] * v[j][2])
    }));
    Some((r, sv))
}

fn det3<T: Real>(m: &[[T; 3]; 3]) -> T {
    vector::dot(&m[0], &vector::cross(&m[1], &m[2]))
}

/// (U, σ, V) of a 3×3 SVD.
type Svd3<T> = ([[T; 3]; 3], [T; 3], [[T; 3]; 3]);

/// B = U·diag(σ)·Vᵀ by one-sided Jacobi rotations on the columns of B (Hestenes 1958; Demmel & Veselić 1992,
/// "Jacobi's method is more accurate than QR", SIAM J. Matrix Anal. Appl. 13(4)): every singular value to high
/// relative accuracy, which Wahba's problem needs when the weights span many orders of magnitude (a pair
/// weighted 10¹⁰ beside pairs weighted 1). σ descending and ≥ 0; U and V orthogonal, returned with their
/// columns as the singular vectors (u = m[·][k]). The third left vector is u₁ × u₂ when σ₃ is negligible, so U
/// stays orthogonal for rank-deficient B.
fn svd3<T: Real>(b: &[[T; 3]; 3]) -> Option<Svd3<T>> {
    if !b.iter().all(|r| r.iter().all(|x| Float::is_finite(*x))) {
        return None;
    }
    // columns of A (= B, then B·V) and of V
    let mut a: [[T; 3]; 3] = core::array::from_fn(|k| [b[0][k], b[1][k], b[2][k]]);
    let mut v: [[T; 3]; 3] =
        core::array::from_fn(|k| core::array::from_fn(|i| if i == k { T::one() } else { T::zero() }));
    let eps = T::epsilon();
    for _sweep in 0..60 {
        let mut rotated = false;
        for (p, q) in [(0usize, 1usize), (0, 2), (1, 2)] {
            let alpha = vector::dot(&a[p], &a[p]);
            let beta = vector::dot(&a[q], &a[q]);
            let gamma = vector::dot(&a[p], &a[q]);
            if gamma == T::zero() || Float::abs(gamma) <= eps * Float::sqrt(alpha * beta) {
                continue;
            }
            rotated = true;
            let zeta = (beta - alpha) / (T::c(2.0) * gamma);
            let t = Float::signum(zeta) / (Float::abs(zeta) + Float::sqrt(T::one() + zeta * zeta));
            let c = T::one() / Float::sqrt(T::one() + t * t);
            let s = c * t;
            for m in [&mut a, &mut v] {
                let (cp, cq) = (m[p], m[q]);
                m[p] = core::array::from_fn(|i| c * cp[i] - s * cq[i]);
                m[q] = core::array::from_fn(|i| s * cp[i] + c * cq[i]);
            }
        }
        if !rotated {
            break;
        }
    }
    let norms = [vector::norm(&a[0]), vector::norm(&a[1]), vector::norm(&a[2])];
    let mut idx = [0usize, 1, 2];
    idx.sort_unstable_by(|&i, &j| norms[j].partial_cmp(&norms[i]).unwrap_or(core::cmp::Ordering::Equal));
    let sv = [norms[idx[0]], norms[idx[1]], norms[idx[2]]];
    if sv[0] == T::zero() {
        return None;
    }
    let unit = |k: usize| -> Option<[T; 3]> {
        let n = norms[idx[k]];
        (n > T::zero()).then(|| a[idx[k]].map(|x| x / n))
    };
    let u0 = unit(0)?;
    // a second direction even for rank 1: any unit vector orthogonal to the first
    let u1 = match unit(1) {
        Some(u) if sv[1] > eps * sv[0] => u,
        _ => *vector::normalize(&vector::any_perpendicular(&u0)).ok()?,
    };
    let u2c = *vector::cross(&u0, &u1);
    // the third column: from the data when σ₃ is resolved, else completing a right-handed frame; in both cases
    // oriented as B's own third column so that B = U diag(σ) Vᵀ holds
    let u2 = if sv[2] > T::c(1e3) * eps * sv[0] {
        let u = unit(2)?;
        if vector::dot(&u, &u2c) < T::zero() {
            u2c.map(|x| -x)
        } else {
            u2c
        }
    } else {
        let s3 = vector::dot(&u2c, &a[idx[2]]);
        if s3 < T::zero() {
            u2c.map(|x| -x)
        } else {
            u2c
        }
    };
    let u = [[u0[0], u1[0], u2[0]], [u0[1], u1[1], u2[1]], [u0[2], u1[2], u2[2]]];
    let vv = [
        [v[idx[0]][0], v[idx[1]][0], v[idx[2]][0]],
        [v[idx[0]][1], v[idx[1]][1], v[idx[2]][1]],
        [v[idx[0]][2], v[idx[1]][2], v[idx[2]][2]],
    ];
    Some((u, sv, vv))
}

/// The answer of [`UnitQuaternion::align_vectors`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alignment<T> {
    /// C minimizing Σ wᵢ·|aᵢ − C·bᵢ|².
    pub rotation: UnitQuaternion<T>,
    /// √(Σ wᵢ·|aᵢ − C·bᵢ|²) over the finite weights.
    pub rssd: T,
    /// False when the data leave a rotation about some axis free (all vectors parallel): C is then the
    /// shortest-arc answer.
    pub unique: bool,
}

impl<T: Real + RealField> UnitQuaternion<T> {
    /// Projects a nearly orthogonal matrix onto SO(3) (nearest in the Frobenius norm) and returns its quaternion.
    /// Errors: non-finite entries; det ≤ 0 ([`RotError::Reflection`]).
    pub fn from_matrix_nearest(m: &[[T; 3]; 3]) -> Result<Self, RotError> {
        if !m.iter().all(|r| r.iter().all(|v| Float::is_finite(*v))) {
            return Err(RotError::NonFinite);
        }
        if vector::det(m) <= T::zero() {
            return Err(RotError::Reflection);
        }
        let (r, _) = nearest_rotation_svd(m).ok_or(RotError::Degenerate)?;
        Ok(Self::from_matrix_unchecked(&r))
    }

    /// Weighted mean rotation: the unit eigenvector of M = Σ wᵢ·qᵢ·qᵢᵀ with the largest eigenvalue
    /// (Markley, Cheng, Crassidis & Oshman 2007, "Averaging Quaternions", JGCD 30(4), eq. 13). Insensitive to the
    /// signs of the qᵢ. `weights` = None means equal weights. Errors: no rotations, lengths differ, a negative or
    /// non-finite weight, all weights zero.
    pub fn mean(rotations: &[Self], weights: Option<&[T]>) -> Result<Self, RotError> {
        if weights.is_some_and(|w| w.len() != rotations.len()) {
            return Err(RotError::Degenerate);
        }
        Self::mean_of(rotations.iter().enumerate().map(|(i, q)| (*q, weights.map_or(T::one(), |w| w[i]))))
    }

    /// As [`mean`](Self::mean) over (rotation, weight) pairs from any iterator (no allocation).
    pub fn mean_of(items: impl IntoIterator<Item = (Self, T)>) -> Result<Self, RotError> {
        let mut m = [[T::zero(); 4]; 4];
        let mut total = T::zero();
        let mut n = 0usize;
        for (q, w) in items {
            if !Float::is_finite(w) {
                return Err(RotError::NonFinite);
            }
            if w < T::zero() {
                return Err(RotError::Degenerate);
            }
            let a = q.to_array();
            for (r, row) in m.iter_mut().enumerate() {
                for (c, e) in row.iter_mut().enumerate() {
                    *e += w * a[r] * a[c];
                }
            }
            total += w;
            n += 1;
        }
        if n == 0 || total <= T::zero() {
            return Err(RotError::Degenerate);
        }
        Self::mean_from_moment(&m)
    }

    /// The mean rotation from an accumulated second-moment matrix M = Σ wᵢ·qᵢ·qᵢᵀ on (w, x, y, z): its unit
    /// eigenvector with the largest eigenvalue (Markley et al. 2007, eq. 13), canonical sign. For callers that
    /// accumulate M themselves (in parallel, or streaming). Errors: non-finite or zero M.
    pub fn mean_from_moment(m: &[[T; 4]; 4]) -> Result<Self, RotError> {
        if !m.iter().all(|r| r.iter().all(|v| Float::is_finite(*v))) {
            return Err(RotError::NonFinite);
        }
        let mm = Matrix4::from_fn(|r, c| m[r][c]);
        let eig = SymmetricEigen::new(mm);
        let mut best = 0;
        for i in 1..4 {
            if eig.eigenvalues[i] > eig.eigenvalues[best] {
                best = i;
            }
        }
        if eig.eigenvalues[best] <= T::zero() {
            return Err(RotError::Degenerate);
        }
        let v = eig.eigenvectors.column(best);
        Ok(Self::new_normalize(Quaternion::new(v[0], v[1], v[2], v[3]))?.canonical())
    }

    /// Wahba's problem: the rotation C minimizing Σ wᵢ·|aᵢ − C·bᵢ|² (a = C·b, scipy's convention), by SVD of
    /// B = Σ wᵢ·aᵢ·bᵢᵀ (Markley 1988). `weights` = None means 1 each; at most one weight may be +∞: that pair
    /// is then matched exactly and the others fix the rotation about it. One pair (or all parallel) gives the
    /// shortest-arc rotation with `unique` = false.
    pub fn align_vectors<A: Borrow<[T; 3]>, B: Borrow<[T; 3]>>(
        a_vecs: &[A],
        b_vecs: &[B],
        weights: Option<&[T]>,
    ) -> Result<Alignment<T>, RotError> {
        let (a, b) = (|i: usize| *a_vecs[i].borrow(), |i: usize| *b_vecs[i].borrow());
        let n = a_vecs.len();
        if n == 0 || b_vecs.len() != n || weights.is_some_and(|w| w.len() != n) {
            return Err(RotError::Degenerate);
        }
        let wt = |i: usize| weights.map_or(T::one(), |w| w[i]);
        let mut primary = None;
        for i in 0..n {
            let w = wt(i);
            if Float::is_nan(w) || w < T::zero() {
                return Err(RotError::Degenerate);
            }
            if !vector::all_finite(a(i)) || !vector::all_finite(b(i)) {
                return Err(RotError::NonFinite);
            }
            if Float::is_infinite(w) {
                if primary.is_some() {
                    return Err(RotError::Degenerate);
                }
                primary = Some(i);
            }
        }
        let rotation;
        let unique;
        if let Some(p) = primary {
            // align the primary exactly, then the best rotation about it for the rest
            let r1 = Self::from_two_vectors(b(p), a(p))?;
            let u = vector::normalize(&a(p))?;
            let (mut sn, mut cs) = (T::zero(), T::zero());
            for i in (0..n).filter(|&i| i != p) {
                let bi = r1.rotate_vector(b(i));
                let w = wt(i);
                sn += w * dot(&a(i), &cross(&u, &bi));
                cs += w * (dot(&a(i), &bi) - dot(&a(i), &u) * dot(&u, &bi));
            }
            unique = Float::hypot(sn, cs) > T::epsilon();
            let theta = if unique { Float::atan2(sn, cs) } else { T::zero() };
            rotation = Self::from_axis_angle(u, theta)? * r1;
        } else {
            let mut bm = [[T::zero(); 3]; 3];
            for i in 0..n {
                let (w, ai, bi) = (wt(i), a(i), b(i));
                for (row, ar) in bm.iter_mut().zip(ai) {
                    for (m, bc) in row.iter_mut().zip(bi) {
                        *m += w * ar * bc;
                    }
                }
            }
            if bm.iter().all(|r| r.iter().all(|x| *x == T::zero())) {
                // B = 0 (zero vectors or zero weights): every rotation does equally well; the identity, as scipy
                unique = false;
                rotation = Self::identity();
            } else {
                let (r, s) = nearest_rotation_svd(&bm).ok_or(RotError::Degenerate)?;
                if s[0] <= T::zero() {
                    return Err(RotError::Degenerate);
                }
                // rank 1: every pair is parallel, the rotation about that direction is free
                unique = s[1] > T::c(1e3) * T::epsilon() * s[0];
                rotation = if unique {
                    Self::from_matrix_unchecked(&r)
                } else {
                    let k = (0..n).max_by(|&i, &j| {
                        let (ni, nj) = (
                            wt(i) * vector::norm(&a(i)) * vector::norm(&b(i)),
                            wt(j) * vector::norm(&a(j)) * vector::norm(&b(j)),
                        );
                        ni.partial_cmp(&nj).unwrap_or(core::cmp::Ordering::Equal)
                    });
                    let k = k.ok_or(RotError::Degenerate)?;
                    Self::from_two_vectors(b(k), a(k))?
                };
            }
        }
        let mut ss = T::zero();
        for i in 0..n {
            let w = wt(i);
            if Float::is_finite(w) {
                let d = vector::sub(&a(i), &rotation.rotate_vector(b(i)));
                ss += w * dot(&d, &d);
            }
        }
        Ok(Alignment { rotation, rssd: Float::sqrt(ss), unique })
    }
}
