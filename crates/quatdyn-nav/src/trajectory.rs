//! The inverse of the mechanization: the exact IMU increments of a trajectory made of segments, as in
//! gnss-ins-sim's motion files (hold, straight, accelerate, turn, climb). It is the navigator's oracle: fed its
//! increments, the mechanization's error is its own.
//!
//! Each segment holds the speed's rate V̇, the yaw rate ψ̇ and the pitch rate θ̇ constant. The body flies along its
//! x axis: v_w = V (cos θ cos ψ, cos θ sin ψ, −sin θ), q_wb = yaw ψ, pitch θ, roll 0, in the wander-azimuth frame w
//! (NED at the start, and wherever the track has not crossed meridians). Then, in w (Groves eqs. 5.53 and 2.56):
//! f_w = v̇_w + (2ω_ie + ω_ew) × v_w − g_w, ω_ib_b = ω_wb_b + C_bw (ω_ie + ω_ew), ω_wb_b = (−ψ̇ sin θ, θ̇, ψ̇ cos θ),
//! and the increments Δθ = ∫ω_ib_b dt, Δv = ∫f_b dt are integrated, with the position (q_ew, h), by RK4 at
//! eight substeps per sample, each substep inside one segment (Simpson's rule for the increments: exact to
//! rounding for these smooth integrands).

use quatdyn_rot::vector::cross;
use quatdyn_rot::{Quaternion, UnitQuaternion};

use crate::earth::{frame_rates, position_quaternion, Wgs84};
use crate::increments::Increment;
use crate::mechanization::{NavError, NavState};

/// One piece of a trajectory: `duration` s at constant rates of speed (m/s²), yaw and pitch (rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub duration: f64,
    pub accel: f64,
    pub yaw_rate: f64,
    pub pitch_rate: f64,
}

impl Segment {
    /// At rest or cruising: nothing changes.
    #[must_use]
    pub fn straight(duration: f64) -> Self {
        Self { duration, accel: 0.0, yaw_rate: 0.0, pitch_rate: 0.0 }
    }

    /// A level turn through `angle` rad.
    #[must_use]
    pub fn turn(duration: f64, angle: f64) -> Self {
        Self { duration, accel: 0.0, yaw_rate: angle / duration, pitch_rate: 0.0 }
    }
}

/// Where and how a trajectory starts: latitude, longitude (rad), height (m), speed (m/s), heading and pitch (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Start {
    pub lat: f64,
    pub lon: f64,
    pub h: f64,
    pub speed: f64,
    pub heading: f64,
    pub pitch: f64,
}

/// The increments of each sample, and the true state at each sample time (the start first).
#[derive(Clone, Debug)]
pub struct Generated {
    pub t: Vec<f64>,
    pub increments: Vec<Increment<f64>>,
    pub truth: Vec<NavState<f64>>,
}

#[derive(Clone, Copy)]
struct Motion {
    speed: f64,
    yaw: f64,
    pitch: f64,
    seg: Segment,
}

impl Motion {
    fn at(&self, dt: f64) -> (f64, f64, f64) {
        (self.speed + self.seg.accel * dt, self.yaw + self.seg.yaw_rate * dt, self.pitch + self.seg.pitch_rate * dt)
    }
}

/// y = (q_ew, h, Θ, V): position quaternion, height, and the running integrals of ω_ib_b and f_b.
type Y = [f64; 11];

fn rates(e: &Wgs84<f64>, m: &Motion, dt: f64, y: &Y) -> Y {
    let (v, psi, th) = m.at(dt);
    let s = &m.seg;
    let (sp, cp) = psi.sin_cos();
    let (st, ct) = th.sin_cos();
    let v_w = [v * ct * cp, v * ct * sp, -v * st];
    let dv_w = [
        s.accel * ct * cp + v * (-st * s.pitch_rate * cp - ct * sp * s.yaw_rate),
        s.accel * ct * sp + v * (-st * s.pitch_rate * sp + ct * cp * s.yaw_rate),
        -s.accel * st - v * ct * s.pitch_rate,
    ];
    let q_ew = UnitQuaternion::new_normalize(Quaternion::new(y[0], y[1], y[2], y[3])).unwrap_or_default();
    let h = y[4];
    let (w_ie, w_ew, lat) = frame_rates(e, &q_ew, h, &v_w, false);
    let g = e.gravity(lat, h);
    let cor = cross(&[2.0 * w_ie[0] + w_ew[0], 2.0 * w_ie[1] + w_ew[1], 2.0 * w_ie[2] + w_ew[2]], &v_w);
    let f_w = [dv_w[0] + cor[0], dv_w[1] + cor[1], dv_w[2] + cor[2] - g];
    let q_wb = UnitQuaternion::from_yaw_pitch_roll(psi, th, 0.0).unwrap_or_default();
    let f_b = q_wb.transform_frame(f_w);
    let w_iw_b = q_wb.transform_frame([w_ie[0] + w_ew[0], w_ie[1] + w_ew[1], w_ie[2] + w_ew[2]]);
    let w_wb_b = [-s.yaw_rate * st, s.pitch_rate, s.yaw_rate * ct];
    // q̇ = ½ q ⊗ (0, ω_ew)
    let qd = Quaternion::new(y[0], y[1], y[2], y[3]) * Quaternion::new(0.0, w_ew[0], w_ew[1], w_ew[2]);
    [
        0.5 * qd.w,
        0.5 * qd.x,
        0.5 * qd.y,
        0.5 * qd.z,
        -v_w[2],
        w_wb_b[0] + w_iw_b[0],
        w_wb_b[1] + w_iw_b[1],
        w_wb_b[2] + w_iw_b[2],
        f_b[0],
        f_b[1],
        f_b[2],
    ]
}

fn rk4(e: &Wgs84<f64>, m: &Motion, t0: f64, h: f64, y: &Y) -> Y {
    let add = |a: &Y, k: &Y, s: f64| -> Y { core::array::from_fn(|i| a[i] + s * k[i]) };
    let k1 = rates(e, m, t0, y);
    let k2 = rates(e, m, t0 + 0.5 * h, &add(y, &k1, 0.5 * h));
    let k3 = rates(e, m, t0 + 0.5 * h, &add(y, &k2, 0.5 * h));
    let k4 = rates(e, m, t0 + h, &add(y, &k3, h));
    core::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The increments at `rate_hz` of the trajectory from `start` through `segments`, and the truth at each sample.
/// Errors: a non-finite or negative figure, a latitude beyond ±90°, or no sample.
pub fn generate(start: &Start, segments: &[Segment], rate_hz: f64) -> Result<Generated, NavError> {
    let figures = [start.lat, start.lon, start.h, start.speed, start.heading, start.pitch, rate_hz];
    if !figures.iter().all(|v| v.is_finite()) || rate_hz <= 0.0 {
        return Err(NavError::NonFinite);
    }
    if start.lat.abs() > core::f64::consts::FRAC_PI_2 {
        return Err(NavError::BadState);
    }
    if segments.iter().any(|s| {
        !s.duration.is_finite()
            || s.duration < 0.0
            || ![s.accel, s.yaw_rate, s.pitch_rate].iter().all(|v| v.is_finite())
    }) {
        return Err(NavError::NonFinite);
    }
    let e = Wgs84::<f64>::new();
    let total: f64 = segments.iter().map(|s| s.duration).sum();
    let dt = 1.0 / rate_hz;
    let n = (total * rate_hz + 1e-9).floor() as usize;
    if n == 0 {
        return Err(NavError::Samples);
    }
    // segment start times and the motion at each
    let mut motions = Vec::with_capacity(segments.len());
    let (mut t0, mut m) =
        (0.0, Motion { speed: start.speed, yaw: start.heading, pitch: start.pitch, seg: Segment::straight(0.0) });
    for s in segments {
        m.seg = *s;
        motions.push((t0, m));
        let (v, y, p) = m.at(s.duration);
        m = Motion { speed: v, yaw: y, pitch: p, seg: *s };
        t0 += s.duration;
    }
    let q0 = position_quaternion(start.lat, start.lon, 0.0).quaternion();
    let mut y: Y = [q0.w, q0.x, q0.y, q0.z, start.h, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let state_at = |t: f64, y: &Y| -> NavState<f64> {
        let (ts, m) = motions.iter().rev().find(|(ts, _)| *ts <= t + 1e-12).copied().unwrap_or(motions[0]);
        let (v, psi, th) = m.at(t - ts);
        let (sp, cp) = psi.sin_cos();
        let (st, ct) = th.sin_cos();
        NavState {
            q_ew: UnitQuaternion::new_normalize(Quaternion::new(y[0], y[1], y[2], y[3])).unwrap_or_default(),
            h: y[4],
            v_w: [v * ct * cp, v * ct * sp, -v * st],
            q_wb: UnitQuaternion::from_yaw_pitch_roll(psi, th, 0.0).unwrap_or_default(),
        }
    };
    let mut out = Generated { t: vec![0.0], increments: Vec::with_capacity(n), truth: vec![state_at(0.0, &y)] };
    out.truth.reserve(n);
    for k in 0..n {
        let (a, b) = (k as f64 * dt, (k + 1) as f64 * dt);
        // the sample's pieces, split at segment boundaries
        let mut cuts = vec![a];
        cuts.extend(motions.iter().map(|(ts, _)| *ts).filter(|ts| *ts > a + 1e-12 && *ts < b - 1e-12));
        cuts.push(b);
        let before = y;
        for w in cuts.windows(2) {
            let (ts, m) = motions.iter().rev().find(|(ts, _)| *ts <= w[0] + 1e-12).copied().unwrap_or(motions[0]);
            let sub = (w[1] - w[0]) / 8.0;
            for i in 0..8 {
                y = rk4(&e, &m, w[0] - ts + i as f64 * sub, sub, &y);
            }
            let norm = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3]).sqrt();
            y[..4].iter_mut().for_each(|c| *c /= norm);
        }
        out.increments.push(Increment {
            delta_theta_b: [y[5] - before[5], y[6] - before[6], y[7] - before[7]],
            delta_v_b: [y[8] - before[8], y[9] - before[9], y[10] - before[10]],
        });
        // restart the running integrals so that they stay small (their differences are the increments)
        y[5..].iter_mut().for_each(|c| *c = 0.0);
        out.t.push(b);
        out.truth.push(state_at(b, &y));
    }
    Ok(out)
}
