//! The one small-vector vocabulary: [`Vec3`] and [`Mat3`] (row-major, `m[row][col]`), newtypes over plain arrays
//! with the arithmetic as operators; the free functions take the arrays, so either form can be passed.
//!
//! Seed 001, "Some Vector Identities We Will Need": the skew form S_v (v × w = S_v·w) and the projector
//! Sub_v = I − v·vᵀ/(vᵀ·v) onto the plane normal to v, with S_v² = −(vᵀv)·Sub_v.

use crate::{Real, RotError};

/// A 3-vector: its components in a `[T; 3]`, with the arithmetic as operators (`a + b`, `a - b`, `-a`, `a * s`,
/// `a / s`, `+=`, `-=`) and `dot`, `cross`, `norm`. It derefs to its array (`v[0]`, `v.iter()`), converts from
/// and into `[T; 3]` and compares equal to one; functions that take a vector accept either.
///
/// ```
/// use quatdyn_rot::Vec3;
/// let (a, b) = (Vec3::new(1.0, 2.0, 3.0), Vec3::from([0.5, 0.0, -1.0]));
/// assert_eq!(a + b * 2.0, [2.0, 2.0, 1.0]);
/// assert_eq!(a.cross(&b), [-2.0, 2.5, -1.0]);
/// assert_eq!(a.dot(&b), -2.5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(transparent)]
pub struct Vec3<T>(pub [T; 3]);

impl<T> Vec3<T> {
    #[inline(always)]
    pub const fn new(x: T, y: T, z: T) -> Self {
        Vec3([x, y, z])
    }
}

impl<T: Real> Vec3<T> {
    #[inline(always)]
    #[must_use]
    pub fn zero() -> Self {
        Vec3([T::zero(); 3])
    }

    #[inline(always)]
    #[must_use]
    pub fn dot(&self, o: &[T; 3]) -> T {
        dot(self, o)
    }

    #[inline(always)]
    #[must_use]
    pub fn cross(&self, o: &[T; 3]) -> Self {
        cross(self, o)
    }

    #[inline(always)]
    #[must_use]
    pub fn norm(&self) -> T {
        norm(self)
    }
}

impl<T> core::ops::Deref for Vec3<T> {
    type Target = [T; 3];
    #[inline(always)]
    fn deref(&self) -> &[T; 3] {
        &self.0
    }
}

impl<T> core::ops::DerefMut for Vec3<T> {
    #[inline(always)]
    fn deref_mut(&mut self) -> &mut [T; 3] {
        &mut self.0
    }
}

impl<T> From<[T; 3]> for Vec3<T> {
    #[inline(always)]
    fn from(a: [T; 3]) -> Self {
        Vec3(a)
    }
}

impl<T> From<Vec3<T>> for [T; 3] {
    #[inline(always)]
    fn from(v: Vec3<T>) -> Self {
        v.0
    }
}

impl<T> IntoIterator for Vec3<T> {
    type Item = T;
    type IntoIter = core::array::IntoIter<T, 3>;
    #[inline(always)]
    fn into_iter(self) -> Self::IntoIter {
        self.0.into_iter()
    }
}

impl<T> core::borrow::Borrow<[T; 3]> for Vec3<T> {
    #[inline(always)]
    fn borrow(&self) -> &[T; 3] {
        &self.0
    }
}

impl<T> AsRef<[T]> for Vec3<T> {
    #[inline(always)]
    fn as_ref(&self) -> &[T] {
        &self.0
    }
}

impl<T: PartialEq> PartialEq<[T; 3]> for Vec3<T> {
    #[inline(always)]
    fn eq(&self, o: &[T; 3]) -> bool {
        self.0 == *o
    }
}

impl<T: Real> core::ops::Add for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        add(&self, &o)
    }
}

impl<T: Real> core::ops::Sub for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        sub(&self, &o)
    }
}

impl<T: Real> core::ops::Neg for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Vec3([-self.0[0], -self.0[1], -self.0[2]])
    }
}

impl<T: Real> core::ops::Mul<T> for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: T) -> Self {
        scale(&self, s)
    }
}

impl<T: Real> core::ops::Div<T> for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn div(self, s: T) -> Self {
        Vec3([self.0[0] / s, self.0[1] / s, self.0[2] / s])
    }
}

impl<T: Real> core::ops::AddAssign for Vec3<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<T: Real> core::ops::SubAssign for Vec3<T> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
/// A 3×3 matrix, row-major (`m[row][col]`), with the products as operators (`a * b`, `m * v` for a [`Vec3`]),
/// `a + b`, `a - b`, `m * s` and `transpose()`. It derefs to its rows and converts from and into
/// `[[T; 3]; 3]`; functions that take a matrix accept either.
///
/// ```
/// use quatdyn_rot::{Mat3, Vec3};
/// let r = Mat3::from([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]); // 90° about z
/// assert_eq!(r * Vec3::new(1.0, 0.0, 0.0), [0.0, 1.0, 0.0]);
/// assert_eq!(r * r.transpose(), Mat3::identity());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(transparent)]
pub struct Mat3<T>(pub [[T; 3]; 3]);

impl<T: Real> Mat3<T> {
    #[inline(always)]
    #[must_use]
    pub fn identity() -> Self {
        identity3()
    }

    #[inline(always)]
    #[must_use]
    pub fn transpose(&self) -> Self {
        transpose(self)
    }
}

impl<T> core::ops::Deref for Mat3<T> {
    type Target = [[T; 3]; 3];
    #[inline(always)]
    fn deref(&self) -> &[[T; 3]; 3] {
        &self.0
    }
}

impl<T> core::ops::DerefMut for Mat3<T> {
    #[inline(always)]
    fn deref_mut(&mut self) -> &mut [[T; 3]; 3] {
        &mut self.0
    }
}

impl<T> From<[[T; 3]; 3]> for Mat3<T> {
    #[inline(always)]
    fn from(a: [[T; 3]; 3]) -> Self {
        Mat3(a)
    }
}

impl<T> From<Mat3<T>> for [[T; 3]; 3] {
    #[inline(always)]
    fn from(m: Mat3<T>) -> Self {
        m.0
    }
}

impl<T> core::borrow::Borrow<[[T; 3]; 3]> for Mat3<T> {
    #[inline(always)]
    fn borrow(&self) -> &[[T; 3]; 3] {
        &self.0
    }
}

impl<T: PartialEq> PartialEq<[[T; 3]; 3]> for Mat3<T> {
    #[inline(always)]
    fn eq(&self, o: &[[T; 3]; 3]) -> bool {
        self.0 == *o
    }
}

impl<T: Real> core::ops::Mul for Mat3<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        mat_mul(&self, &o)
    }
}

impl<T: Real> core::ops::Mul<Vec3<T>> for Mat3<T> {
    type Output = Vec3<T>;
    #[inline(always)]
    fn mul(self, v: Vec3<T>) -> Vec3<T> {
        mat_vec(&self, &v)
    }
}

impl<T: Real> core::ops::Mul<T> for Mat3<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: T) -> Self {
        mat_scale(&self, s)
    }
}

impl<T: Real> core::ops::Add for Mat3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        mat_add(&self, &o)
    }
}

impl<T: Real> core::ops::Sub for Mat3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        mat_add(&self, &mat_scale(&o, -T::one()))
    }
}

#[inline(always)]
pub fn dot<T: Real>(a: &[T; 3], b: &[T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub fn cross<T: Real>(a: &[T; 3], b: &[T; 3]) -> Vec3<T> {
    Vec3([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])
}

#[inline(always)]
pub fn norm<T: Real>(a: &[T; 3]) -> T {
    dot(a, a).sqrt()
}

#[inline(always)]
pub fn scale<T: Real>(a: &[T; 3], s: T) -> Vec3<T> {
    Vec3([a[0] * s, a[1] * s, a[2] * s])
}

#[inline(always)]
pub fn add<T: Real>(a: &[T; 3], b: &[T; 3]) -> Vec3<T> {
    Vec3([a[0] + b[0], a[1] + b[1], a[2] + b[2]])
}

#[inline(always)]
pub fn sub<T: Real>(a: &[T; 3], b: &[T; 3]) -> Vec3<T> {
    Vec3([a[0] - b[0], a[1] - b[1], a[2] - b[2]])
}

pub(crate) fn all_finite<T: Real>(a: impl AsRef<[T]>) -> bool {
    a.as_ref().iter().all(|v| v.is_finite())
}

/// Unit vector along `v`; error for zero or non-finite input.
pub fn normalize<T: Real>(v: &[T; 3]) -> Result<Vec3<T>, RotError> {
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
pub fn skew<T: Real>(v: &[T; 3]) -> Mat3<T> {
    let z = T::zero();
    Mat3([[z, -v[2], v[1]], [v[2], z, -v[0]], [-v[1], v[0], z]])
}

/// Projector onto the plane normal to `v`: Sub_v = I − v·vᵀ/(vᵀ·v) (seed 001). Error for a zero vector.
pub fn sub_projector<T: Real>(v: &[T; 3]) -> Result<Mat3<T>, RotError> {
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
    Mat3([[o, z, z], [z, o, z], [z, z, o]])
}

#[inline(always)]
pub fn mat_vec<T: Real>(m: &[[T; 3]; 3], v: &[T; 3]) -> Vec3<T> {
    Vec3([dot(&m[0], v), dot(&m[1], v), dot(&m[2], v)])
}

pub fn mat_mul<T: Real>(a: &[[T; 3]; 3], b: &[[T; 3]; 3]) -> Mat3<T> {
    let mut c = [[T::zero(); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    Mat3(c)
}

pub fn transpose<T: Real>(a: &[[T; 3]; 3]) -> Mat3<T> {
    Mat3([[a[0][0], a[1][0], a[2][0]], [a[0][1], a[1][1], a[2][1]], [a[0][2], a[1][2], a[2][2]]])
}

pub fn det<T: Real>(a: &[[T; 3]; 3]) -> T {
    dot(&a[0], &cross(&a[1], &a[2]))
}

pub fn mat_add<T: Real>(a: &[[T; 3]; 3], b: &[[T; 3]; 3]) -> Mat3<T> {
    let mut c = *a;
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = c[i][j] + b[i][j];
        }
    }
    Mat3(c)
}

pub fn mat_scale<T: Real>(a: &[[T; 3]; 3], s: T) -> Mat3<T> {
    let mut c = *a;
    for row in c.iter_mut() {
        for e in row.iter_mut() {
            *e = *e * s;
        }
    }
    Mat3(c)
}

/// Largest absolute entry of A − B (a max-norm distance between matrices).
pub fn mat_max_abs_diff<T: Real>(a: &[[T; 3]; 3], b: &[[T; 3]; 3]) -> T {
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
pub fn any_perpendicular<T: Real>(v: &[T; 3]) -> Vec3<T> {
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
