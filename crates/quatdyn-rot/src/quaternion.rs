//! Quaternion algebra (seed 000; seed 001 "What Are Quaternions, Exactly?").
//!
//! Convention: Hamilton product (i² = j² = k² = ijk = −1, ij = k), storage and constructor order (w, x, y, z),
//! scalar first. A quaternion here is any element of ℍ; rotations live in [`crate::UnitQuaternion`].

use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use crate::vector::{cross, dot, Vec3};
use crate::{Real, RotError};

/// A quaternion w + x·i + y·j + z·k, stored scalar first.
///
/// ```
/// use quatdyn_rot::Quaternion;
/// // Seed 000's worked example: (3 + i − 2j + k)(2 − i + 2j + 3k) = 8 − 9i − 2j + 11k
/// let q = Quaternion::new(3.0, 1.0, -2.0, 1.0);
/// let s = Quaternion::new(2.0, -1.0, 2.0, 3.0);
/// assert_eq!(q * s, Quaternion::new(8.0, -9.0, -2.0, 11.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct Quaternion<T> {
    pub w: T,
    pub x: T,
    pub y: T,
    pub z: T,
}

/// sin(x)/x, with its Taylor series where the quotient is 0/0 (seed 001 exp form, q = exp(φ/2·u)).
#[inline(always)]
pub(crate) fn sinc<T: Real>(x: T) -> T {
    if x.abs() < T::epsilon().sqrt().sqrt() {
        // 1 − x²/6 + x⁴/120: error below x⁶/5040 < ε here
        let x2 = x * x;
        T::one() - x2 / T::c(6.0) + x2 * x2 / T::c(120.0)
    } else {
        x.sin() / x
    }
}

/// atan2(s, c)/s for s ≥ 0: the angle per unit sine, finite as s → 0 when c > 0.
#[inline(always)]
pub(crate) fn atan2_over<T: Real>(s: T, c: T) -> T {
    if s > T::zero() {
        s.atan2(c) / s
    } else {
        // s = 0 and c > 0: the limit 1/c (c ≤ 0 is the caller's 180° branch)
        T::one() / c
    }
}

/// Whether a sum of four squares is far enough from under- and overflow that its square root is accurate
/// (every square then keeps full precision): [MIN_POSITIVE/ε, MAX·ε], about 1e-292 … 4e292 in f64.
#[inline(always)]
fn in_square_range<T: Real>(n2: T) -> bool {
    n2 >= T::min_positive_value() / T::epsilon() && n2 <= T::max_value() * T::epsilon()
}

impl<T: Real> Quaternion<T> {
    /// From components in (w, x, y, z) order.
    #[inline(always)]
    pub const fn new(w: T, x: T, y: T, z: T) -> Self {
        Quaternion { w, x, y, z }
    }

    /// From a scalar part and a vector part: ⟨q₀, q⟩ (seed 000).
    #[inline(always)]
    pub fn from_parts(scalar: T, vector: impl Into<Vec3<T>>) -> Self {
        let vector: Vec3<T> = vector.into();
        Quaternion::new(scalar, vector[0], vector[1], vector[2])
    }

    /// A pure quaternion ⟨0, v⟩: the seeds' embedding of a 3-vector.
    #[inline(always)]
    pub fn pure(v: impl Into<Vec3<T>>) -> Self {
        let v: Vec3<T> = v.into();
        Self::from_parts(T::zero(), v)
    }

    /// From `[w, x, y, z]`.
    #[inline(always)]
    pub fn from_array(a: [T; 4]) -> Self {
        Quaternion::new(a[0], a[1], a[2], a[3])
    }

    /// As `[w, x, y, z]`.
    #[inline(always)]
    pub fn to_array(self) -> [T; 4] {
        [self.w, self.x, self.y, self.z]
    }

    #[must_use]
    pub fn zero() -> Self {
        Quaternion::new(T::zero(), T::zero(), T::zero(), T::zero())
    }

    #[must_use]
    pub fn one() -> Self {
        Quaternion::new(T::one(), T::zero(), T::zero(), T::zero())
    }

    #[inline(always)]
    pub fn scalar(&self) -> T {
        self.w
    }

    #[inline(always)]
    pub fn vector(&self) -> Vec3<T> {
        Vec3([self.x, self.y, self.z])
    }

    /// Zero scalar part (seed 000: pure quaternions are the vectors of ℝ³).
    pub fn is_pure(&self) -> bool {
        self.w == T::zero()
    }

    pub fn is_finite(&self) -> bool {
        self.w.is_finite() && self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }

    /// Conjugate Q* = q₀ − q (seed 000).
    #[inline(always)]
    pub fn conj(self) -> Self {
        Quaternion::new(self.w, -self.x, -self.y, -self.z)
    }

    /// The seeds' N(Q) = Q·Q* = q₀² + q₁² + q₂² + q₃² (seed 000). This is the *squared* length; see [`Self::norm`].
    #[inline(always)]
    pub fn norm_squared(&self) -> T {
        self.dot(self)
    }

    /// Length |Q| = √N(Q).
    #[inline(always)]
    pub fn norm(&self) -> T {
        let n2 = self.norm_squared();
        if in_square_range(n2) {
            return n2.sqrt();
        }
        // the squares under- or overflowed (|q| below ~1e-146 or above ~1e146 in f64): scale first, hypot-style
        let m = self.max_abs();
        if m == T::zero() || !m.is_finite() {
            return if m.is_nan() { T::nan() } else { m };
        }
        self.div_each(m).norm_squared().sqrt() * m
    }

    /// Each component divided by `k` (not multiplied by 1/k, which is infinite for a subnormal k).
    #[inline(always)]
    fn div_each(&self, k: T) -> Self {
        Quaternion::new(self.w / k, self.x / k, self.y / k, self.z / k)
    }

    /// The largest |component|.
    #[inline(always)]
    fn max_abs(&self) -> T {
        self.w.abs().max(self.x.abs()).max(self.y.abs()).max(self.z.abs())
    }

    /// Euclidean dot product of the 4-vectors.
    #[inline(always)]
    pub fn dot(&self, o: &Self) -> T {
        self.w * o.w + self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Inverse Q⁻¹ = Q*/N(Q) (seed 000). Error for the zero quaternion or non-finite input.
    pub fn inverse(self) -> Result<Self, RotError> {
        if !self.is_finite() {
            return Err(RotError::NonFinite);
        }
        let n2 = self.norm_squared();
        if in_square_range(n2) {
            return Ok(self.conj() / n2);
        }
        // q⁻¹ = q*/|q|² with q = m·s: s*/(|s|²·m), so that |q|² neither underflows to 0 (a ZeroNorm for 1e-200)
        // nor overflows (0 for 1e200)
        let m = self.max_abs();
        if m == T::zero() {
            return Err(RotError::ZeroNorm);
        }
        let s = self.div_each(m);
        let inv = s.conj().div_each(s.norm_squared()).div_each(m);
        // |q| below ~1/f64::MAX: the inverse is not representable
        if !inv.is_finite() {
            return Err(RotError::NonFinite);
        }
        Ok(inv)
    }

    /// Q/|Q|. Error for zero or non-finite input.
    pub fn normalize(self) -> Result<Self, RotError> {
        if !self.is_finite() {
            return Err(RotError::NonFinite);
        }
        let n2 = self.norm_squared();
        if in_square_range(n2) {
            return Ok(self / n2.sqrt());
        }
        // tiny or huge components: divide by the largest first so the squares neither underflow nor overflow
        let m = self.max_abs();
        if m == T::zero() {
            return Err(RotError::ZeroNorm);
        }
        let s = self.div_each(m);
        Ok(s.div_each(s.norm_squared().sqrt()))
    }

    /// Right division q·p⁻¹.
    pub fn div_right(self, p: Self) -> Result<Self, RotError> {
        Ok(self * p.inverse()?)
    }

    /// Left division p⁻¹·q.
    pub fn div_left(self, p: Self) -> Result<Self, RotError> {
        Ok(p.inverse()? * self)
    }

    /// Component-wise |a − b| ≤ tol.
    pub fn approx_eq(&self, o: &Self, tol: T) -> bool {
        (self.w - o.w).abs() <= tol
            && (self.x - o.x).abs() <= tol
            && (self.y - o.y).abs() <= tol
            && (self.z - o.z).abs() <= tol
    }

    /// 4×4 matrix L(q) with q ⊗ p = L(q)·p, on (w, x, y, z) columns (seed 001, "What Are Quaternions, Exactly?").
    pub fn left_matrix(&self) -> [[T; 4]; 4] {
        let Quaternion { w, x, y, z } = *self;
        [[w, -x, -y, -z], [x, w, -z, y], [y, z, w, -x], [z, -y, x, w]]
    }

    /// 4×4 matrix R(p) with q ⊗ p = R(p)·q.
    pub fn right_matrix(&self) -> [[T; 4]; 4] {
        let Quaternion { w, x, y, z } = *self;
        [[w, -x, -y, -z], [x, w, z, -y], [y, -z, w, x], [z, y, -x, w]]
    }

    /// exp(q) = e^w (cos|v| + v̂ sin|v|); seed 001 "Summary of Quaternion Rotation": q = exp(φ/2·u).
    pub fn exp(self) -> Self {
        let v = self.vector();
        let theta = dot(&v, &v).sqrt();
        let ew = self.w.exp();
        let s = ew * sinc(theta);
        Quaternion::new(ew * theta.cos(), v[0] * s, v[1] * s, v[2] * s)
    }

    /// Principal logarithm: ln|q| + v̂·atan2(|v|, w). Error for zero or non-finite input.
    ///
    /// 180° branch: a negative real q has no unique log; the axis i is returned (ln|q| + π·i).
    pub fn log(self) -> Result<Self, RotError> {
        if !self.is_finite() {
            return Err(RotError::NonFinite);
        }
        let n = self.norm();
        if n == T::zero() {
            return Err(RotError::ZeroNorm);
        }
        let v = self.vector();
        let s = dot(&v, &v).sqrt();
        if s == T::zero() && self.w < T::zero() {
            return Ok(Quaternion::new(n.ln(), T::PI(), T::zero(), T::zero()));
        }
        let k = atan2_over(s, self.w);
        Ok(Quaternion::new(n.ln(), v[0] * k, v[1] * k, v[2] * k))
    }

    /// qᵗ = exp(t·log q) for real t. The zero quaternion gives 0 for t > 0 and an error otherwise.
    pub fn powf(self, t: T) -> Result<Self, RotError> {
        if self.norm_squared() == T::zero() && t > T::zero() {
            return Ok(Self::zero());
        }
        Ok((self.log()? * t).exp())
    }

    /// Principal square root (the root with non-negative scalar part). Closed form, no exp/log.
    ///
    /// 180° branch: a negative real q returns √|q|·i.
    pub fn sqrt(self) -> Result<Self, RotError> {
        if !self.is_finite() {
            return Err(RotError::NonFinite);
        }
        let r = self.norm();
        let v = self.vector();
        let s = dot(&v, &v).sqrt();
        let half = T::c(0.5);
        if self.w >= T::zero() {
            let a = ((r + self.w) * half).sqrt();
            if a == T::zero() {
                return Ok(Self::zero());
            }
            let k = half / a;
            Ok(Quaternion::new(a, v[0] * k, v[1] * k, v[2] * k))
        } else {
            // w < 0: r + w cancels, so take the vector length b = √((r − w)/2) first and the scalar s/(2b)
            let b = ((r - self.w) * half).sqrt();
            if s == T::zero() {
                return Ok(Quaternion::new(T::zero(), b, T::zero(), T::zero()));
            }
            let k = b / s;
            Ok(Quaternion::new(s * half / b, v[0] * k, v[1] * k, v[2] * k))
        }
    }

    /// The complex number a + b·i matching this quaternion in the field of quaternions coaxial with the unit
    /// vector `axis` (seed 001: "Coaxial quaternions form a field that is isometric to complex numbers"):
    /// returns (w, v·axis). Meaningful when [`Self::is_coaxial`] holds.
    pub fn to_complex(&self, axis: &[T; 3]) -> (T, T) {
        (self.w, dot(&self.vector(), axis))
    }

    /// a + b·axis: the quaternion matching the complex number a + b·i on the unit `axis`.
    pub fn from_complex(re: T, im: T, axis: &[T; 3]) -> Self {
        Quaternion::new(re, im * axis[0], im * axis[1], im * axis[2])
    }

    /// Whether the vector part is parallel to `axis` (|v × axis| ≤ tol·|v|); a real quaternion is coaxial with all.
    pub fn is_coaxial(&self, axis: &[T; 3], tol: T) -> bool {
        let v = self.vector();
        let c = cross(&v, axis);
        dot(&c, &c).sqrt() <= tol * dot(&v, &v).sqrt().max(T::min_positive_value())
    }
}

impl<T: Real> Add for Quaternion<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Quaternion::new(self.w + o.w, self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<T: Real> Sub for Quaternion<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Quaternion::new(self.w - o.w, self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<T: Real> Neg for Quaternion<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Quaternion::new(-self.w, -self.x, -self.y, -self.z)
    }
}

/// Hamilton product ⟨q₀s₀ − q·s, q₀s + s₀q + q×s⟩ (seed 000, boxed formula).
impl<T: Real> Mul for Quaternion<T> {
    type Output = Self;
    #[inline(always)]
    /// (q_w s_w − q_v·s_v, q_w s_v + s_w q_v + q_v × s_v), grouped as the scalar–vector and the cross terms
    /// so that q* ⊗ q cancels exactly (its vector part is exactly zero, as scipy's).
    fn mul(self, s: Self) -> Self {
        let q = self;
        Quaternion::new(
            q.w * s.w - (q.x * s.x + q.y * s.y + q.z * s.z),
            (q.w * s.x + q.x * s.w) + (q.y * s.z - q.z * s.y),
            (q.w * s.y + q.y * s.w) + (q.z * s.x - q.x * s.z),
            (q.w * s.z + q.z * s.w) + (q.x * s.y - q.y * s.x),
        )
    }
}

impl<T: Real> Mul<T> for Quaternion<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, k: T) -> Self {
        Quaternion::new(self.w * k, self.x * k, self.y * k, self.z * k)
    }
}

impl<T: Real> Div<T> for Quaternion<T> {
    type Output = Self;
    #[inline(always)]
    fn div(self, k: T) -> Self {
        let r = T::one() / k;
        self * r
    }
}

impl<T: Real> AddAssign for Quaternion<T> {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<T: Real> SubAssign for Quaternion<T> {
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl<T: Real> MulAssign for Quaternion<T> {
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl<T: Real> MulAssign<T> for Quaternion<T> {
    fn mul_assign(&mut self, k: T) {
        *self = *self * k;
    }
}

macro_rules! scalar_lhs {
    ($t:ty) => {
        impl Mul<Quaternion<$t>> for $t {
            type Output = Quaternion<$t>;
            #[inline(always)]
            fn mul(self, q: Quaternion<$t>) -> Quaternion<$t> {
                q * self
            }
        }
    };
}
scalar_lhs!(f32);
scalar_lhs!(f64);
