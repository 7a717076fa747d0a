//! The one place where the core's matrices meet nalgebra's. The no_std core speaks [`Vec3`] and [`Mat3`]
//! (row-major, `m[row][col]`; a `Mat3` converts from and derefs to the `[[T; 3]; 3]` that C and numpy hand in);
//! the crates above it compute in nalgebra. Each conversion is a `From` in both directions, so a boundary is
//! one `.into()`; nothing else in the workspace copies a matrix element by element.
//!
//! ```
//! use nalgebra::{Matrix3, Vector3};
//! use quatdyn_rot::{Mat3, Vec3};
//! let m = Mat3::from([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]]);
//! let n: Matrix3<f64> = m.into();
//! assert_eq!(n[(0, 2)], 3.0); // row 0, column 2: the same element
//! assert_eq!(Mat3::from(n.transpose()), m.transpose());
//! assert_eq!(Vector3::from(Vec3::new(1.0, 2.0, 3.0)), Vector3::new(1.0, 2.0, 3.0));
//! ```

use crate::{Mat3, Vec3};
use nalgebra::{Matrix3, Scalar, Vector3};

impl<T: Scalar + Copy> From<Mat3<T>> for Matrix3<T> {
    #[inline]
    fn from(m: Mat3<T>) -> Self {
        Matrix3::from_fn(|i, j| m.0[i][j])
    }
}

impl<T: Scalar + Copy> From<Matrix3<T>> for Mat3<T> {
    #[inline]
    fn from(m: Matrix3<T>) -> Self {
        Mat3(core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)])))
    }
}

impl<T: Scalar + Copy> From<Vec3<T>> for Vector3<T> {
    #[inline]
    fn from(v: Vec3<T>) -> Self {
        Vector3::new(v.0[0], v.0[1], v.0[2])
    }
}

impl<T: Scalar + Copy> From<Vector3<T>> for Vec3<T> {
    #[inline]
    fn from(v: Vector3<T>) -> Self {
        Vec3([v[0], v[1], v[2]])
    }
}
