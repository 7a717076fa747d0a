//! Small 3-vector and 3×3 matrix helpers on plain arrays (row-major matrices: `m[row][col]`).
//!
//! Seed 001, "Some Vector Identities We Will Need": the skew form S_v (v × w = S_v·w) and the projector
//! Sub_v = I − v·vᵀ/(vᵀ·v) onto the plane normal to v, with S_v² = −(vᵀv)·Sub_v.

use crate::{Real, RotError};

/// A 3-vector.
pub type Vec3<T> = [T; 3];
/// A 3×3 matrix, row-major.
pub type Mat3<T> = [[T; 3]; 3];

#[inline(always)]
pub fn dot<T: Real>(a: &Vec3<T>, b: &Vec3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub fn cross<T: Real>(a: &Vec3<T>, b: &Vec3<T>) -> Vec3<T> {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

#[inline(always)]
pub fn norm<T: Real>(a: &Vec3<T>) -> T {
    dot(a, a).sqrt()
}

#[inline(always)]
pub fn scale<T: Real>(a: &Vec3<T>, s: T) -> Vec3<T> {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline(always)]
pub fn add<T: Real>(a: &Vec3<T>, b: &Vec3<T>) -> Vec3<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
pub fn sub<T: Real>(a: &Vec3<T>, b: &Vec3<T>) -> Vec3<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn all_finite<T: Real>(a: &[T]) -> bool {
    a.iter().all(|v| v.is_finite())
}

/// Unit vector along `v`; error for zero or non-finite input.
pub fn normalize<T: Real>(v: &Vec3<T>) -> Result<Vec3<T>, RotError> {
    if !all_finite(v) {
        return Err(RotError::NonFinite);
    }
    let n = norm(v);
    if n == T::zero() {
        return Err(RotError::ZeroNorm);
    }
    Ok(scale(v, T::one() / n))
}

/// Skew-symmetric matrix S_v with S_v·w = v × w (seed 001).
///
/// ```
/// use quatdyn_rot::vector::{skew, mat_vec};
/// let s = skew(&[0.0, 0.0, 1.0]);
/// assert_eq!(mat_vec(&s, &[1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]); // ẑ × x̂ = ŷ
/// ```
pub fn skew<T: Real>(v: &Vec3<T>) -> Mat3<T> {
    let z = T::zero();
    [[z, -v[2], v[1]], [v[2], z, -v[0]], [-v[1], v[0], z]]
}

/// Projector onto the plane normal to `v`: Sub_v = I − v·vᵀ/(vᵀ·v) (seed 001). Error for a zero vector.
pub fn sub_projector<T: Real>(v: &Vec3<T>) -> Result<Mat3<T>, RotError> {
    let n2 = dot(v, v);
    if !n2.is_finite() {
        return Err(RotError::NonFinite);
    }
    if n2 == T::zero() {
        return Err(RotError::ZeroNorm);
    }
    let mut m = identity3();
    for (i, row) in m.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            *e = *e - v[i] * v[j] / n2;
        }
    }
    Ok(m)
}

#[must_use]
pub fn identity3<T: Real>() -> Mat3<T> {
    let (o, z) = (T::one(), T::zero());
    [[o, z, z], [z, o, z], [z, z, o]]
}

#[inline(always)]
pub fn mat_vec<T: Real>(m: &Mat3<T>, v: &Vec3<T>) -> Vec3<T> {
    [dot(&m[0], v), dot(&m[1], v), dot(&m[2], v)]
}

pub fn mat_mul<T: Real>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    let mut c = [[T::zero(); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    c
}

pub fn transpose<T: Real>(a: &Mat3<T>) -> Mat3<T> {
    [[a[0][0], a[1][0], a[2][0]], [a[0][1], a[1][1], a[2][1]], [a[0][2], a[1][2], a[2][2]]]
}

pub fn det<T: Real>(a: &Mat3<T>) -> T {
    dot(&a[0], &cross(&a[1], &a[2]))
}

pub fn mat_add<T: Real>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    let mut c = *a;
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = c[i][j] + b[i][j];
        }
    }
    c
}

pub fn mat_scale<T: Real>(a: &Mat3<T>, s: T) -> Mat3<T> {
    let mut c = *a;
    for row in c.iter_mut() {
        for e in row.iter_mut() {
            *e = *e * s;
        }
    }
    c
}

/// Largest absolute entry of A − B (a max-norm distance between matrices).
pub fn mat_max_abs_diff<T: Real>(a: &Mat3<T>, b: &Mat3<T>) -> T {
    let mut m = T::zero();
    for i in 0..3 {
        for j in 0..3 {
            m = m.max((a[i][j] - b[i][j]).abs());
        }
    }
    m
}

/// A unit vector perpendicular to `v` (v need not be unit; must be non-zero), chosen from the smallest component
/// so it is well conditioned.
pub fn any_perpendicular<T: Real>(v: &Vec3<T>) -> Vec3<T> {
    let a = [v[0].abs(), v[1].abs(), v[2].abs()];
    let e = if a[0] <= a[1] && a[0] <= a[2] {
        [T::one(), T::zero(), T::zero()]
    } else if a[1] <= a[2] {
        [T::zero(), T::one(), T::zero()]
    } else {
        [T::zero(), T::zero(), T::one()]
    };
    let p = cross(v, &e);
    scale(&p, T::one() / norm(&p))
}
