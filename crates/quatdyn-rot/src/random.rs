//! Uniformly distributed random rotations (feature `rand`).

use rand::{Rng, RngExt};

use crate::{Quaternion, Real, UnitQuaternion};

impl<T: Real> UnitQuaternion<T> {
    /// A rotation drawn uniformly (Haar measure on SO(3)) by Shoemake's subgroup algorithm
    /// (Shoemake 1992, "Uniform random rotations", Graphics Gems III, pp. 124–132).
    pub fn random<R: Rng + ?Sized>(rng: &mut R) -> Self {
        let u1 = T::c(rng.random::<f64>());
        let tau = T::c(core::f64::consts::TAU);
        let u2 = T::c(rng.random::<f64>()) * tau;
        let u3 = T::c(rng.random::<f64>()) * tau;
        let (a, b) = ((T::one() - u1).sqrt(), u1.sqrt());
        let q = Quaternion::new(b * u3.cos(), a * u2.sin(), a * u2.cos(), b * u3.sin());
        UnitQuaternion::new_unchecked(q).renormalized()
    }
}
