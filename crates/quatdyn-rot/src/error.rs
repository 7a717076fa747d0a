//! Errors of the rotation core. Every fallible constructor returns one; nothing panics on bad input.

use core::fmt;

/// Why a quaternion or rotation operation was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RotError {
    /// An input contained NaN or ±∞.
    NonFinite,
    /// A quaternion or vector that must be non-zero (inverse, normalize, axis) had zero norm.
    ZeroNorm,
    /// A matrix is not orthogonal within the tolerance asked for.
    NotOrthogonal,
    /// A matrix has determinant ≤ 0: it is a reflection (or singular), not a rotation.
    Reflection,
    /// An Euler sequence string is not three axes from `xyz` (all lower-case: extrinsic) or `XYZ` (upper: intrinsic)
    /// with consecutive axes different.
    BadSequence,
    /// Davenport axes are not unit vectors with the first ⟂ second and second ⟂ third.
    BadAxes,
    /// A representation is singular at this rotation (e.g. Gibbs vector at 180°).
    Singular,
    /// A 4×4 matrix is not a rigid transform: its last row is not [0, 0, 0, 1].
    NotRigid,
    /// A dual quaternion (or quaternion) that must be unit is not, within the tolerance asked for.
    NotUnit,
    /// An inertia tensor is not physical: not symmetric positive definite, or its principal moments break the
    /// triangle inequality I_a ≤ I_b + I_c.
    BadInertia,
    /// Finite inputs give a result that is not representable (|r| of a rotation vector, an inertia's inverse or
    /// coefficients beyond the type's range).
    Overflow,
    /// The input is too degenerate to define an answer (e.g. no vectors, all weights zero, lengths differ).
    Degenerate,
}

impl fmt::Display for RotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            RotError::NonFinite => "input contains NaN or infinity",
            RotError::ZeroNorm => "zero-norm quaternion or vector",
            RotError::NotOrthogonal => "matrix is not orthogonal",
            RotError::Reflection => "matrix has non-positive determinant (reflection), not a rotation",
            RotError::BadSequence => {
                "Euler sequence must be 3 of 'xyz' (extrinsic) or 'XYZ' (intrinsic), no axis repeated consecutively"
            }
            RotError::BadAxes => "Davenport axes must be unit vectors with axis 1 ⟂ axis 2 and axis 2 ⟂ axis 3",
            RotError::Singular => "representation is singular at this rotation",
            RotError::NotRigid => "the last row of a rigid transform matrix must be [0, 0, 0, 1]",
            RotError::NotUnit => "not a unit dual quaternion (|real| = 1 and real ⟂ dual)",
            RotError::BadInertia => {
                "inertia tensor must be symmetric positive definite with principal moments obeying the triangle \
                 inequality I_a <= I_b + I_c"
            }
            RotError::Overflow => "finite inputs overflow the result",
            RotError::Degenerate => "input is degenerate",
        })
    }
}

impl core::error::Error for RotError {}
