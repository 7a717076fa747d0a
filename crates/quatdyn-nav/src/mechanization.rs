//! The strapdown mechanization on WGS-84: one update from an IMU's increments (Savage 2007, ch. 7; Groves 2013,
//! §5.4), with the position held as the quaternion q_ew so that the poles and the date line are regular.
//!
//! Over an update of length Δt, with ζ = ω_iw Δt the navigation frame's turn (Earth rate plus transport rate,
//! at mid-update) and φ the body's (coning, [`crate::increments`]):
//! - attitude: q_wb(k) = exp(−ζ) ⊗ q_wb(k−1) ⊗ exp(φ) (Savage eq. 7.1.1-2 in quaternions);
//! - velocity: v(k) = v(k−1) + C_wb(k−1)·J_l(φ − C_bw ζ)·υ + sculling + [g − (2ω_ie + ω_ew) × v]·Δt, the
//!   specific-force increment rotation-compensated for the body's turn relative to w (exact when both turn at
//!   constant rates; Savage eqs. 7.2.2.2-19, -22 at second order), and gravity and Coriolis at mid-update
//!   (Groves eq. 5.54);
//! - position: q_ew(k) = q_ew(k−1) ⊗ exp(ω_ew Δt), h(k) = h(k−1) − ½(v_D(k−1) + v_D(k)) Δt (Groves eq. 5.56).
//!
//! Mid-update values come from a predictor–corrector pass: the update is made once with the start's rates, and
//! again with the mean of the start's and that prediction's.
//!
//! The vertical channel: free (its error grows as e^(t/√(R/2g)), about 10 min), held at a fixed height, or
//! damped by a barometer through the third-order loop of Widnall & Sinha (1980) with the poles at −1/τ.

use quatdyn_rot::lie::left_jacobian;
use quatdyn_rot::vector::Vec3;
use quatdyn_rot::{Real, UnitQuaternion};

use crate::earth::{coriolis, frame_rates, position_of, position_quaternion, Wgs84};
use crate::increments::{compensated_velocity, rotation_vector, sculling_correction, Coning, Increment};

/// Why a step was refused; the state is then unchanged.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NavError {
    /// An increment, the interval or the barometric height is NaN or infinite, or the interval is not positive.
    NonFinite,
    /// The number of samples is not the coning algorithm's.
    Samples,
    /// A latitude beyond ±90° or a zero attitude quaternion.
    BadState,
}

/// The navigation state: position quaternion q_ew, height above the ellipsoid h (m), velocity in w (m/s) and
/// attitude q_wb (v_w = q_wb ⊗ v_b ⊗ q_wb*). In NED mode w is NED.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavState<T> {
    pub q_ew: UnitQuaternion<T>,
    pub h: T,
    pub v_w: [T; 3],
    pub q_wb: UnitQuaternion<T>,
}

impl<T: Real> NavState<T> {
    /// A state at latitude and longitude (rad), height h (m), velocity in NED (m/s) and attitude q_nb, with the
    /// wander angle 0 (w = NED at the start).
    pub fn from_geodetic(lat: T, lon: T, h: T, v_ned: [T; 3], q_nb: UnitQuaternion<T>) -> Result<Self, NavError> {
        if lat.is_nan()
            || lat.abs() > T::FRAC_PI_2()
            || !lon.is_finite()
            || !h.is_finite()
            || !v_ned.iter().all(|v| v.is_finite())
        {
            return Err(NavError::BadState);
        }
        Ok(Self { q_ew: position_quaternion(lat, lon, T::zero()), h, v_w: v_ned, q_wb: q_nb })
    }

    /// (latitude, longitude, wander angle), rad.
    #[must_use]
    pub fn position(&self) -> (T, T, T) {
        let p = position_of(&self.q_ew);
        (p.lat, p.lon, p.wander)
    }

    /// Latitude, longitude, wander angle (rad), v_ned (m/s) and q_nb at once (one reading of q_ew).
    #[must_use]
    pub fn geodetic(&self) -> (T, T, T, [T; 3], UnitQuaternion<T>) {
        let (lat, lon, a) = self.position();
        let (s, c) = a.sin_cos();
        let v = &self.v_w;
        (lat, lon, a, [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]], UnitQuaternion::about_axis(2, a) * self.q_wb)
    }

    /// The velocity in NED, m/s.
    #[must_use]
    pub fn v_ned(&self) -> [T; 3] {
        let (_, _, a) = self.position();
        let (s, c) = a.sin_cos();
        let v = &self.v_w;
        [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]
    }

    /// The attitude relative to NED, q_nb = R_z(α) ⊗ q_wb.
    #[must_use]
    pub fn q_nb(&self) -> UnitQuaternion<T> {
        let (_, _, a) = self.position();
        UnitQuaternion::about_axis(2, a) * self.q_wb
    }
}

/// How the vertical channel is mechanized.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Vertical<T> {
    /// Integrated like the horizontal channels (unstable).
    Free,
    /// Height held at its initial value and the vertical velocity at zero.
    Held,
    /// Damped by a barometric height given at each step, poles at −1/τ (s).
    Baro { tau: T },
}

/// A strapdown navigator: the state, its settings and what a step carries to the next.
#[derive(Clone, Copy, Debug)]
pub struct Ins<T> {
    pub state: NavState<T>,
    pub coning: Coning,
    /// Sculling correction on (the matching N-sample term).
    pub sculling: bool,
    /// Rotation compensation of Δv exact (J_l) rather than second order.
    pub exact_rotation: bool,
    /// Wander azimuth (regular at the poles) rather than NED.
    pub wander_azimuth: bool,
    pub vertical: Vertical<T>,
    pub earth: Wgs84<T>,
    /// the height [`Vertical::Held`] holds, m
    pub held_h: T,
    /// the barometer loop's acceleration estimate, m/s² (down)
    pub baro_accel: T,
    /// the last sample of the previous update (for [`Coning::PreviousSample`])
    pub prev: Option<Increment<T>>,
}

impl<T: Real> Ins<T> {
    /// A navigator from `state` with N-sample coning and sculling, exact rotation compensation, NED, free vertical.
    #[must_use]
    pub fn new(state: NavState<T>, coning: Coning) -> Self {
        Self {
            state,
            coning,
            sculling: true,
            exact_rotation: true,
            wander_azimuth: false,
            vertical: Vertical::Free,
            earth: Wgs84::new(),
            held_h: state.h,
            baro_accel: T::zero(),
            prev: None,
        }
    }

    /// The same navigator (settings, carried sample) at another state.
    #[must_use]
    pub fn with_state(&self, state: NavState<T>) -> Self {
        Self { state, ..*self }
    }

    /// One update from `samples` (as many as the coning algorithm takes) spanning `dt` seconds, with the
    /// barometric height for [`Vertical::Baro`]. On error nothing changes.
    pub fn step(&mut self, samples: &[Increment<T>], dt: T, baro_h: Option<T>) -> Result<(), NavError> {
        let n = self.coning.samples();
        if samples.len() != n || n == 0 || n > 4 {
            return Err(NavError::Samples);
        }
        let finite = |v: &[T; 3]| v.iter().all(|x| x.is_finite());
        if dt.is_nan()
            || dt <= T::zero()
            || !dt.is_finite()
            || !samples.iter().all(|s| finite(&s.delta_theta_b) && finite(&s.delta_v_b))
        {
            return Err(NavError::NonFinite);
        }
        if baro_h.is_some_and(|h| !h.is_finite()) {
            return Err(NavError::NonFinite);
        }
        let mut dth = [[T::zero(); 3]; 4];
        let mut dv = [[T::zero(); 3]; 4];
        let mut upsilon = [T::zero(); 3];
        for (i, s) in samples.iter().enumerate() {
            dth[i] = s.delta_theta_b;
            dv[i] = s.delta_v_b;
            for (u, d) in upsilon.iter_mut().zip(&s.delta_v_b) {
                *u = *u + *d;
            }
        }
        let prev = self.prev.as_ref().map(|p| (&p.delta_theta_b, &p.delta_v_b));
        let phi = rotation_vector(self.coning, &dth[..n], prev.map(|p| p.0));
        let scul =
            if self.sculling { sculling_correction(self.coning, &dth[..n], &dv[..n], prev) } else { [T::zero(); 3] };

        let s0 = self.state;
        let ned = !self.wander_azimuth;
        let r0 = frame_rates(&self.earth, &s0.q_ew, s0.h, &s0.v_w, ned);
        let predicted = self.propagate(&s0, &phi, &upsilon, &scul, dt, r0, r0);
        let r1 = frame_rates(&self.earth, &predicted.q_ew, predicted.h, &predicted.v_w, ned);
        let mut next = self.propagate(&s0, &phi, &upsilon, &scul, dt, r0, r1);
        self.vertical_channel(&s0, &mut next, dt, baro_h);
        if !next.v_w.iter().all(|v| v.is_finite()) || !next.h.is_finite() {
            return Err(NavError::NonFinite);
        }
        self.state = next;
        self.prev = samples.last().copied();
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn propagate(
        &self,
        s0: &NavState<T>,
        phi: &[T; 3],
        upsilon: &[T; 3],
        scul: &[T; 3],
        dt: T,
        r0: ([T; 3], [T; 3], T),
        r1: ([T; 3], [T; 3], T),
    ) -> NavState<T> {
        let half = T::c(0.5);
        let mid = |a: &[T; 3], b: &[T; 3]| [half * (a[0] + b[0]), half * (a[1] + b[1]), half * (a[2] + b[2])];
        let (w_ie, w_ew) = (mid(&r0.0, &r1.0), mid(&r0.1, &r1.1));
        let zeta = [(w_ie[0] + w_ew[0]) * dt, (w_ie[1] + w_ew[1]) * dt, (w_ie[2] + w_ew[2]) * dt];

        // attitude
        let q_wb = (UnitQuaternion::exp_map(&[-zeta[0], -zeta[1], -zeta[2]]) * s0.q_wb * UnitQuaternion::exp_map(phi))
            .renormalized();

        // the specific-force increment in w: the body's turn relative to w compensates υ
        let zeta_b = s0.q_wb.transform_frame(zeta);
        let rel = [phi[0] - zeta_b[0], phi[1] - zeta_b[1], phi[2] - zeta_b[2]];
        let dv_b = if self.exact_rotation {
            let j = left_jacobian(&rel) * Vec3::from(*upsilon);
            [j[0] + scul[0], j[1] + scul[1], j[2] + scul[2]]
        } else {
            compensated_velocity(&rel, upsilon, scul, false)
        };
        let dv_sf = s0.q_wb.rotate_vector(dv_b);

        // gravity and Coriolis at mid-update: the latitude and height as the mean of the start's and the
        // prediction's
        let g = self.earth.gravity(r0.2, s0.h);
        let v_guess = [s0.v_w[0] + dv_sf[0], s0.v_w[1] + dv_sf[1], s0.v_w[2] + dv_sf[2] + g * dt];
        let v_mid = mid(&s0.v_w, &v_guess);
        let cor = coriolis(&w_ie, &w_ew, &v_mid);
        let h_mid = s0.h - v_mid[2] * dt * half;
        let g_mid = self.earth.gravity(half * (r0.2 + r1.2), h_mid);
        let v_w = [
            s0.v_w[0] + dv_sf[0] - cor[0] * dt,
            s0.v_w[1] + dv_sf[1] - cor[1] * dt,
            s0.v_w[2] + dv_sf[2] + (g_mid - cor[2]) * dt,
        ];

        // position
        let q_ew = (s0.q_ew * UnitQuaternion::exp_map(&[w_ew[0] * dt, w_ew[1] * dt, w_ew[2] * dt])).renormalized();
        let h = s0.h - half * (s0.v_w[2] + v_w[2]) * dt;
        NavState { q_ew, h, v_w, q_wb }
    }

    fn vertical_channel(&mut self, s0: &NavState<T>, next: &mut NavState<T>, dt: T, baro_h: Option<T>) {
        match self.vertical {
            Vertical::Free => {}
            Vertical::Held => {
                next.h = self.held_h;
                next.v_w[2] = T::zero();
            }
            Vertical::Baro { tau } => {
                if let Some(hb) = baro_h {
                    // third-order loop, characteristic (s + 1/τ)³; the 2g/R term of the free channel is cancelled
                    let (lat, _, _) = s0.position();
                    let (rn, re) = self.earth.radii(lat);
                    let r = (rn * re).sqrt();
                    let g = self.earth.gravity(lat, s0.h);
                    let three = T::c(3.0);
                    let k1 = three / tau;
                    let k2 = three / (tau * tau) + T::c(2.0) * g / r;
                    let k3 = T::one() / (tau * tau * tau);
                    let e = next.h - hb;
                    next.h = next.h - k1 * e * dt;
                    // e > 0: too high, so push the down velocity up (more downward)
                    self.baro_accel = self.baro_accel - k3 * e * dt;
                    next.v_w[2] = next.v_w[2] + (k2 * e - self.baro_accel) * dt;
                }
            }
        }
    }
}
