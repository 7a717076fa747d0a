//! ODE integrators on fixed-size states `[f64; N]`: RK4, RKMK4 (geometric, keeps a quaternion slot unit by
//! construction), Dormand–Prince 5(4) and DOP853 with error control, dense output and event location.
//!
//! Forward in time only (t1 > t0). Step-size control and the starting step follow Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, 2nd ed., §II.4 (eq. 4.11–4.13 and "starting step size" algorithm).

#[rustfmt::skip]
pub mod tableau;

use quatdyn_rot::lie::right_jacobian_inv;
use quatdyn_rot::vector::mat_vec;
use quatdyn_rot::{Quaternion, UnitQuaternion};

use crate::error::DynError;
use tableau::*;

/// dy/dt = f(t, y). A model error (e.g. a failed Python callback) is returned, not panicked.
pub trait OdeSystem<const N: usize> {
    fn rhs(&mut self, t: f64, y: &[f64; N]) -> Result<[f64; N], DynError>;

    /// Index of the first of four state slots holding a unit quaternion whose kinematics is q̇ = ½ q ⊗ ω_b
    /// (any stabilizing term is allowed). The geometric method needs it; the others ignore it.
    fn quaternion_slot(&self) -> Option<usize> {
        None
    }
}

/// The integration method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Classical fixed-step Runge–Kutta of order 4 (needs `dt`).
    Rk4,
    /// Runge–Kutta–Munthe-Kaas of order 4 on SO(3) × ℝⁿ (needs `dt`): the quaternion advances as
    /// q ⊗ Exp(θ) with θ̇ = J_r⁻¹(θ)·ω_b, so ‖q‖ = 1 up to rounding (Munthe-Kaas 1999, BIT 39; Iserles et al. 2000,
    /// Acta Numerica §5). Other components take the classical RK4 stages.
    Rkmk4,
    /// Dormand–Prince 5(4), adaptive, 4th-order dense output (scipy's "RK45").
    Dopri5,
    /// Dormand–Prince 8(5,3), adaptive, 7th-order dense output (scipy's "DOP853").
    Dop853,
}

impl Method {
    /// The default method's name ([`Options::default`]).
    pub const DEFAULT_NAME: &'static str = "dop853";

    #[must_use]
    pub fn parse(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "rk4" => Some(Method::Rk4),
            "rkmk4" => Some(Method::Rkmk4),
            "rk45" | "dopri5" => Some(Method::Dopri5),
            "dop853" => Some(Method::Dop853),
            _ => None,
        }
    }

    #[must_use]
    pub fn is_adaptive(self) -> bool {
        matches!(self, Method::Dopri5 | Method::Dop853)
    }
}

/// Integration options. `dt` is the step of the fixed-step methods and the first step of the adaptive ones.
#[derive(Clone, Debug)]
pub struct Options {
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
    pub dt: Option<f64>,
    pub max_step: f64,
    pub max_steps: usize,
    /// Output times (sorted, inside the span); `None` outputs every step.
    pub t_eval: Option<Vec<f64>>,
    /// Most output samples kept: a run that would store more stops with [`DynError::TooMuchOutput`] instead of
    /// exhausting memory (rtol 1e-20 asked for 5.3 GB of steps).
    pub max_output: usize,
    /// Also keep every accepted step in [`Solution::step_t`]/[`Solution::step_y`] (figures of merit that must
    /// not depend on the output interval).
    pub record_steps: bool,
    /// Asked every [`INTERRUPT_EVERY`] steps whether to stop (a front end's Ctrl-C); `true` ends the run with
    /// [`DynError::Interrupted`].
    pub interrupt: Option<fn() -> bool>,
}

/// Steps between two calls of [`Options::interrupt`].
pub const INTERRUPT_EVERY: usize = 4096;

impl Default for Options {
    fn default() -> Self {
        Self {
            method: Method::Dop853,
            rtol: 1e-9,
            atol: 1e-12,
            dt: None,
            max_step: f64::INFINITY,
            max_steps: 50_000_000,
            t_eval: None,
            max_output: 20_000_000,
            record_steps: false,
            interrupt: None,
        }
    }
}

/// g(t, y) of an event.
pub type EventFn<'a, const N: usize> = dyn FnMut(f64, &[f64; N]) -> Result<f64, DynError> + 'a;

/// An event function g(t, y); a zero crossing in `direction` (+1 rising, −1 falling, 0 either) is located
/// to ~1e-12 relative in t on the dense output; a terminal event ends the run there.
pub struct Event<'a, const N: usize> {
    pub g: Box<EventFn<'a, N>>,
    pub direction: i8,
    pub terminal: bool,
}

impl<'a, const N: usize> Event<'a, N> {
    pub fn new(g: impl FnMut(f64, &[f64; N]) -> Result<f64, DynError> + 'a, direction: i8, terminal: bool) -> Self {
        Self { g: Box::new(g), direction, terminal }
    }
}

/// One located event.
#[derive(Clone, Debug, PartialEq)]
pub struct EventHit<const N: usize> {
    pub index: usize,
    pub t: f64,
    pub y: [f64; N],
}

/// Result of [`solve`]: the output samples, located events and work counters.
#[derive(Clone, Debug)]
pub struct Solution<const N: usize> {
    pub t: Vec<f64>,
    pub y: Vec<[f64; N]>,
    pub events: Vec<EventHit<N>>,
    /// Index of the terminal event that stopped the run, if any.
    pub terminated_by: Option<usize>,
    pub n_rhs: usize,
    pub n_steps: usize,
    pub n_rejected: usize,
    /// With [`Options::record_steps`]: the start and the end of every accepted step (the last one cut at a
    /// terminal event), whatever `t_eval` asked for; empty otherwise.
    pub step_t: Vec<f64>,
    pub step_y: Vec<[f64; N]>,
}

#[inline(always)]
fn axpy<const N: usize>(y: &[f64; N], h: f64, k: &[f64; N]) -> [f64; N] {
    core::array::from_fn(|i| y[i] + h * k[i])
}

/// One classical RK4 step (Kutta 1901; Hairer–Nørsett–Wanner Table II.1.2).
#[inline(always)]
pub fn rk4_step<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    h: f64,
) -> Result<[f64; N], DynError> {
    let k1 = f0;
    let k2 = sys.rhs(t + 0.5 * h, &axpy(y, 0.5 * h, k1))?;
    let k3 = sys.rhs(t + 0.5 * h, &axpy(y, 0.5 * h, &k2))?;
    let k4 = sys.rhs(t + h, &axpy(y, h, &k3))?;
    let h6 = h / 6.0;
    Ok(core::array::from_fn(|i| y[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])))
}

#[inline(always)]
fn quat_at<const N: usize>(y: &[f64; N], s: usize) -> Quaternion<f64> {
    Quaternion::new(y[s], y[s + 1], y[s + 2], y[s + 3])
}

/// ω_b = 2·vec(q* ⊗ q̇) at a unit q (seed 001 "Getting to a Cross-Product").
#[inline(always)]
fn body_rate<const N: usize>(y: &[f64; N], f: &[f64; N], s: usize) -> [f64; 3] {
    let p = quat_at(y, s).conj() * quat_at(f, s);
    [2.0 * p.x, 2.0 * p.y, 2.0 * p.z]
}

#[inline(always)]
fn with_quat<const N: usize>(mut y: [f64; N], s: usize, q: &UnitQuaternion<f64>) -> [f64; N] {
    let a = q.to_array();
    y[s..s + 4].copy_from_slice(&a);
    y
}

/// One RKMK4 step (see [`Method::Rkmk4`]); quaternion slot `s`, q ⊗ Exp(θ) with θ from the RK4 combination
/// of J_r⁻¹(θᵢ)·ωᵢ.
#[inline]
pub fn rkmk4_step<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    s: usize,
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    h: f64,
) -> Result<[f64; N], DynError> {
    let q0 = UnitQuaternion::new_unchecked(quat_at(y, s));
    let stage = |theta: &[f64; 3]| q0 * UnitQuaternion::exp_map(theta);
    let k1 = body_rate(y, f0, s);
    let th2 = k1.map(|w| 0.5 * h * w);
    let y2 = with_quat(axpy(y, 0.5 * h, f0), s, &stage(&th2));
    let f2 = sys.rhs(t + 0.5 * h, &y2)?;
    let k2 = mat_vec(&right_jacobian_inv(&th2), &body_rate(&y2, &f2, s));
    let th3 = k2.map(|w| 0.5 * h * w);
    let y3 = with_quat(axpy(y, 0.5 * h, &f2), s, &stage(&th3));
    let f3 = sys.rhs(t + 0.5 * h, &y3)?;
    let k3 = mat_vec(&right_jacobian_inv(&th3), &body_rate(&y3, &f3, s));
    let th4 = k3.map(|w| h * w);
    let y4 = with_quat(axpy(y, h, &f3), s, &stage(&th4));
    let f4 = sys.rhs(t + h, &y4)?;
    let k4 = mat_vec(&right_jacobian_inv(&th4), &body_rate(&y4, &f4, s));
    let h6 = h / 6.0;
    let theta: [f64; 3] = core::array::from_fn(|i| h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
    let ynew: [f64; N] = core::array::from_fn(|i| y[i] + h6 * (f0[i] + 2.0 * (f2[i] + f3[i]) + f4[i]));
    Ok(with_quat(ynew, s, &stage(&theta)))
}

/// One step of size h from (t, y), without error control: the order-4 solution for RK4/RKMK4, the order-5 and
/// order-8 solutions for DOPRI5 and DOP853. For convergence studies and hand-written loops.
pub fn single_step<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    method: Method,
    t: f64,
    y: &[f64; N],
    h: f64,
) -> Result<[f64; N], DynError> {
    let f0 = sys.rhs(t, y)?;
    let o = Options::default();
    let mut n = 0;
    match (method, sys.quaternion_slot()) {
        (Method::Rk4, _) => rk4_step(sys, t, y, &f0, h),
        (Method::Rkmk4, Some(s)) => rkmk4_step(sys, s, t, y, &f0, h),
        (Method::Rkmk4, None) => Err(DynError::BadOptions("rkmk4 needs a system with a quaternion state")),
        (Method::Dopri5, _) => Ok(dopri5_step(sys, t, y, &f0, h, &o, &mut n, false)?.y1),
        (Method::Dop853, _) => Ok(dop853_step(sys, t, y, &f0, h, &o, &mut n, false)?.y1),
    }
}

/// Continuous extension over one step [t0, t0 + h].
enum Dense<const N: usize> {
    /// Cubic Hermite from the end values and slopes (fixed-step methods; 3rd order).
    Hermite { y0: [f64; N], f0: [f64; N], y1: [f64; N], f1: [f64; N] },
    /// DOPRI5: y0 + Σⱼ θ^(j+1)·cⱼ.
    Poly4 { y0: [f64; N], c: [[f64; N]; 4] },
    /// DOP853: y0 + θ(F0 + (1−θ)(F1 + θ(F2 + (1−θ)(F3 + θ(F4 + (1−θ)(F5 + θF6)))))).
    Dop853 { y0: [f64; N], f: [[f64; N]; 7] },
}

impl<const N: usize> Dense<N> {
    fn eval(&self, theta: f64, h: f64) -> [f64; N] {
        match self {
            Dense::Hermite { y0, f0, y1, f1 } => {
                let (t2, t3) = (theta * theta, theta * theta * theta);
                let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
                let h10 = t3 - 2.0 * t2 + theta;
                let h01 = -2.0 * t3 + 3.0 * t2;
                let h11 = t3 - t2;
                core::array::from_fn(|i| h00 * y0[i] + h * h10 * f0[i] + h01 * y1[i] + h * h11 * f1[i])
            }
            Dense::Poly4 { y0, c } => core::array::from_fn(|i| {
                y0[i] + theta * (c[0][i] + theta * (c[1][i] + theta * (c[2][i] + theta * c[3][i])))
            }),
            Dense::Dop853 { y0, f } => {
                let u = 1.0 - theta;
                core::array::from_fn(|i| {
                    let mut acc = f[6][i] * theta;
                    acc = (acc + f[5][i]) * u;
                    acc = (acc + f[4][i]) * theta;
                    acc = (acc + f[3][i]) * u;
                    acc = (acc + f[2][i]) * theta;
                    acc = (acc + f[1][i]) * u;
                    acc = (acc + f[0][i]) * theta;
                    y0[i] + acc
                })
            }
        }
    }
}

/// RMS norm of e/(atol + rtol·max(|y0|, |y1|)) (Hairer–Nørsett–Wanner eq. II.4.11).
#[inline]
fn err_norm<const N: usize>(e: &[f64; N], y0: &[f64; N], y1: &[f64; N], rtol: f64, atol: f64) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let sc = atol + rtol * y0[i].abs().max(y1[i].abs());
        s += (e[i] / sc).powi(2);
    }
    (s / N as f64).sqrt()
}

fn rms_scaled<const N: usize>(v: &[f64; N], y: &[f64; N], rtol: f64, atol: f64) -> f64 {
    err_norm(v, y, y, rtol, atol)
}

/// Starting step (Hairer–Nørsett–Wanner §II.4, "Starting Step Size", steps a–f).
fn initial_step<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    order: f64,
    o: &Options,
    span: f64,
) -> Result<f64, DynError> {
    let d0 = rms_scaled(y0, y0, o.rtol, o.atol);
    let d1 = rms_scaled(f0, y0, o.rtol, o.atol);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    let h0 = h0.min(span).min(o.max_step);
    let y1 = axpy(y0, h0, f0);
    let f1 = sys.rhs(t0 + h0, &y1)?;
    let df: [f64; N] = core::array::from_fn(|i| f1[i] - f0[i]);
    let d2 = rms_scaled(&df, y0, o.rtol, o.atol) / h0;
    let h1 =
        if d1 <= 1e-15 && d2 <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(1.0 / (order + 1.0)) };
    Ok((100.0 * h0).min(h1).min(span).min(o.max_step))
}

struct Step<const N: usize> {
    y1: [f64; N],
    f1: [f64; N],
    err: f64,
    dense: Option<Dense<N>>,
}

/// One DOPRI5 attempt; the dense-output coefficients are formed only when `dense` (events or `t_eval`) asks.
#[allow(clippy::too_many_arguments)]
fn dopri5_step<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    h: f64,
    o: &Options,
    n_rhs: &mut usize,
    dense: bool,
) -> Result<Step<N>, DynError> {
    let mut k = [[0.0; N]; 7];
    k[0] = *f0;
    for s in 1..6 {
        let ys: [f64; N] = core::array::from_fn(|i| y[i] + h * (0..s).map(|j| DP5_A[s][j] * k[j][i]).sum::<f64>());
        k[s] = sys.rhs(t + DP5_C[s] * h, &ys)?;
    }
    let y1: [f64; N] = core::array::from_fn(|i| y[i] + h * (0..6).map(|j| DP5_B[j] * k[j][i]).sum::<f64>());
    k[6] = sys.rhs(t + h, &y1)?;
    *n_rhs += 6;
    let e: [f64; N] = core::array::from_fn(|i| h * (0..7).map(|j| DP5_E[j] * k[j][i]).sum::<f64>());
    let err = err_norm(&e, y, &y1, o.rtol, o.atol);
    let dense = dense.then(|| {
        let c: [[f64; N]; 4] =
            core::array::from_fn(|p| core::array::from_fn(|i| h * (0..7).map(|j| DP5_P[j][p] * k[j][i]).sum::<f64>()));
        Dense::Poly4 { y0: *y, c }
    });
    Ok(Step { y1, f1: k[6], err, dense })
}

/// One DOP853 attempt; the three extra stages of the dense output are spent only when `dense` asks.
#[allow(clippy::too_many_arguments)]
fn dop853_step<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    h: f64,
    o: &Options,
    n_rhs: &mut usize,
    dense: bool,
) -> Result<Step<N>, DynError> {
    let mut k = [[0.0; N]; 16];
    k[0] = *f0;
    let stage = |k: &[[f64; N]; 16], s: usize| -> [f64; N] {
        core::array::from_fn(|i| y[i] + h * (0..s).map(|j| DOP853_A[s][j] * k[j][i]).sum::<f64>())
    };
    for s in 1..12 {
        let ys = stage(&k, s);
        k[s] = sys.rhs(t + DOP853_C[s] * h, &ys)?;
    }
    let y1: [f64; N] = core::array::from_fn(|i| y[i] + h * (0..12).map(|j| DOP853_B[j] * k[j][i]).sum::<f64>());
    k[12] = sys.rhs(t + h, &y1)?;
    *n_rhs += 12;
    // Hairer's combined 5th/3rd-order estimator (dop853.f): err = |h|·‖e5‖² / √(N(‖e5‖² + 0.01‖e3‖²)).
    let (mut s5, mut s3) = (0.0, 0.0);
    for i in 0..N {
        let sc = o.atol + o.rtol * y[i].abs().max(y1[i].abs());
        let e5: f64 = (0..13).map(|j| DOP853_E5[j] * k[j][i]).sum();
        let e3: f64 = (0..13).map(|j| DOP853_E3[j] * k[j][i]).sum();
        s5 += (e5 / sc).powi(2);
        s3 += (e3 / sc).powi(2);
    }
    let err = if s5 == 0.0 && s3 == 0.0 { 0.0 } else { h.abs() * s5 / ((s5 + 0.01 * s3) * N as f64).sqrt() };
    // the three extra stages of the 7th-order dense output are spent on accepted steps that need it
    let want_dense = dense;
    let mut dense = None;
    if want_dense && err <= 1.0 {
        for s in 13..16 {
            let ys = stage(&k, s);
            k[s] = sys.rhs(t + DOP853_C[s] * h, &ys)?;
        }
        *n_rhs += 3;
        let mut f = [[0.0; N]; 7];
        for i in 0..N {
            let dy = y1[i] - y[i];
            f[0][i] = dy;
            f[1][i] = h * k[0][i] - dy;
            f[2][i] = 2.0 * dy - h * (k[12][i] + k[0][i]);
            for r in 0..4 {
                f[3 + r][i] = h * (0..16).map(|j| DOP853_D[r][j] * k[j][i]).sum::<f64>();
            }
        }
        dense = Some(Dense::Dop853 { y0: *y, f });
    }
    Ok(Step { y1, f1: k[12], err, dense })
}

/// Locates a root of g on [ta, tb] (ga, gb of opposite signs) by the Illinois variant of regula falsi
/// (Dowell & Jarratt 1971), to |Δt| ≤ 4ε·max(|t|, |h|).
#[allow(clippy::too_many_arguments)]
fn locate<const N: usize>(
    g: &mut EventFn<'_, N>,
    dense: &Dense<N>,
    t0: f64,
    h: f64,
    mut ta: f64,
    mut ga: f64,
    mut tb: f64,
    mut gb: f64,
) -> Result<f64, DynError> {
    let tol = 4.0 * f64::EPSILON * t0.abs().max(h.abs()).max(tb.abs());
    let mut side = 0i8;
    for _ in 0..200 {
        if (tb - ta).abs() <= tol {
            break;
        }
        let tc = (ta * gb - tb * ga) / (gb - ga);
        let tc = if tc.is_finite() && tc > ta.min(tb) && tc < ta.max(tb) { tc } else { 0.5 * (ta + tb) };
        let gc = g(tc, &dense.eval((tc - t0) / h, h))?;
        if gc == 0.0 {
            return Ok(tc);
        }
        if (gc > 0.0) == (gb > 0.0) {
            tb = tc;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            ta = tc;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    Ok(if ga.abs() < gb.abs() { ta } else { tb })
}

fn crosses(g0: f64, g1: f64, direction: i8) -> bool {
    let up = g0 < 0.0 && g1 >= 0.0;
    let down = g0 > 0.0 && g1 <= 0.0;
    match direction {
        d if d > 0 => up,
        d if d < 0 => down,
        _ => up || down,
    }
}

/// Integrates dy/dt = f(t, y) from t_span.0 to t_span.1 (see the module docs and [`Options`]).
pub fn solve<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t_span: (f64, f64),
    y0: [f64; N],
    o: &Options,
    events: &mut [Event<'_, N>],
) -> Result<Solution<N>, DynError> {
    let (t0, t_end) = t_span;
    if !(t0.is_finite() && t_end.is_finite() && t_end > t0) {
        return Err(DynError::BadOptions("t_span must be finite with t_end > t_start"));
    }
    if y0.iter().any(|v| !v.is_finite()) {
        return Err(DynError::NonFinite("initial state"));
    }
    if !(o.rtol > 0.0 && o.atol >= 0.0 && o.rtol.is_finite() && o.atol.is_finite()) {
        return Err(DynError::BadOptions("rtol must be > 0 and atol >= 0"));
    }
    if o.max_step.is_nan() || o.max_step <= 0.0 {
        return Err(DynError::BadOptions("max_step must be positive"));
    }
    let quat = sys.quaternion_slot();
    if o.method == Method::Rkmk4 && quat.is_none() {
        return Err(DynError::BadOptions("rkmk4 needs a system with a quaternion state"));
    }
    let fixed = !o.method.is_adaptive();
    let mut h = match (fixed, o.dt) {
        (true, None) => return Err(DynError::BadOptions("rk4 and rkmk4 need a step dt")),
        (_, Some(dt)) if !(dt.is_finite() && dt > 0.0) => return Err(DynError::BadOptions("dt must be positive")),
        (_, Some(dt)) => dt,
        (false, None) => 0.0,
    };
    if let Some(te) = &o.t_eval {
        if te.iter().any(|t| !t.is_finite() || *t < t0 || *t > t_end) || te.windows(2).any(|w| w[1] < w[0]) {
            return Err(DynError::BadOptions("t_eval must be sorted and inside t_span"));
        }
    }
    let mut sol = Solution {
        t: Vec::new(),
        y: Vec::new(),
        events: Vec::new(),
        terminated_by: None,
        n_rhs: 0,
        n_steps: 0,
        n_rejected: 0,
        step_t: Vec::new(),
        step_y: Vec::new(),
    };
    if o.record_steps {
        sol.step_t.push(t0);
        sol.step_y.push(y0);
    }
    let mut next_eval = 0usize;
    match &o.t_eval {
        None => {
            sol.t.push(t0);
            sol.y.push(y0);
        }
        Some(te) => {
            while next_eval < te.len() && te[next_eval] == t0 {
                sol.t.push(t0);
                sol.y.push(y0);
                next_eval += 1;
            }
        }
    }
    let mut g_prev = Vec::with_capacity(events.len());
    for ev in events.iter_mut() {
        g_prev.push((ev.g)(t0, &y0)?);
    }

    let mut t = t0;
    let mut y = y0;
    let mut f = sys.rhs(t, &y)?;
    sol.n_rhs += 1;
    let (order, safety, fac_min, fac_max) = match o.method {
        Method::Dop853 => (7.0, 0.9, 0.333, 6.0),
        _ => (4.0, 0.9, 0.2, 10.0),
    };
    if !fixed && h == 0.0 {
        h = initial_step(sys, t, &y, &f, order, o, t_end - t0)?;
        sol.n_rhs += 1;
    }
    let mut rejected_last = false;
    let need_dense = !events.is_empty() || o.t_eval.is_some();
    let n_fixed = if fixed { ((t_end - t0) / h - 1e-9).ceil().max(1.0) as usize } else { 0 };

    loop {
        if sol.n_steps >= o.max_steps {
            return Err(DynError::TooManySteps(o.max_steps));
        }
        if sol.t.len() + sol.step_t.len() > o.max_output {
            return Err(DynError::TooMuchOutput(o.max_output));
        }
        if let Some(stop) = o.interrupt {
            if sol.n_steps % INTERRUPT_EVERY == INTERRUPT_EVERY - 1 && stop() {
                return Err(DynError::Interrupted(t));
            }
        }
        // fixed steps land exactly on t0 + k·dt, the last one shortened to end at t_end
        let (h_try, t_new_exact) = if fixed {
            let k = sol.n_steps + 1;
            let tn = if k >= n_fixed { t_end } else { t0 + k as f64 * h };
            (tn - t, tn)
        } else {
            let ht = h.min(o.max_step).min(t_end - t);
            let tn = if t_end - t - ht <= 4.0 * f64::EPSILON * t_end.abs() { t_end } else { t + ht };
            (tn - t, tn)
        };
        if !fixed && h_try <= 4.0 * f64::EPSILON * t.abs().max(1e-300) {
            return Err(DynError::StepSizeTooSmall(t));
        }
        let step = match o.method {
            Method::Rk4 | Method::Rkmk4 => {
                let y1 = match (o.method, quat) {
                    (Method::Rkmk4, Some(s)) => rkmk4_step(sys, s, t, &y, &f, h_try)?,
                    _ => rk4_step(sys, t, &y, &f, h_try)?,
                };
                let f1 = sys.rhs(t_new_exact, &y1)?;
                sol.n_rhs += 4;
                Step { y1, f1, err: 0.0, dense: None }
            }
            Method::Dopri5 => dopri5_step(sys, t, &y, &f, h_try, o, &mut sol.n_rhs, need_dense)?,
            Method::Dop853 => dop853_step(sys, t, &y, &f, h_try, o, &mut sol.n_rhs, need_dense)?,
        };
        if !step.err.is_finite() || step.y1.iter().any(|v| !v.is_finite()) {
            if fixed || !step.err.is_finite() && h_try < 1e-12 * (t_end - t0) {
                return Err(DynError::StateNotFinite(t + h_try));
            }
            h = 0.25 * h_try;
            sol.n_rejected += 1;
            rejected_last = true;
            continue;
        }
        if !fixed {
            let fac = if step.err == 0.0 { fac_max } else { safety * step.err.powf(-1.0 / (order + 1.0)) };
            if step.err > 1.0 {
                h = h_try * fac.clamp(fac_min, 1.0);
                sol.n_rejected += 1;
                rejected_last = true;
                continue;
            }
            let fmax = if rejected_last { 1.0 } else { fac_max };
            h = h_try * fac.clamp(fac_min, fmax);
            rejected_last = false;
        }
        sol.n_steps += 1;
        let t_new = t_new_exact;
        // without events and t_eval every output is a step end, and no interpolant is built
        let dense = need_dense.then(|| step.dense.unwrap_or(Dense::Hermite { y0: y, f0: f, y1: step.y1, f1: step.f1 }));
        let at = |tq: f64| match &dense {
            Some(d) if tq != t_new => d.eval((tq - t) / h_try, h_try),
            _ => step.y1,
        };

        // events in this step, earliest first
        let mut stop: Option<(f64, usize)> = None;
        let mut hits: Vec<(f64, usize)> = Vec::new();
        for (idx, ev) in events.iter_mut().enumerate() {
            let g1 = (ev.g)(t_new, &step.y1)?;
            if crosses(g_prev[idx], g1, ev.direction) {
                let te = match &dense {
                    Some(d) if g1 != 0.0 => locate(ev.g.as_mut(), d, t, h_try, t, g_prev[idx], t_new, g1)?,
                    _ => t_new,
                };
                hits.push((te, idx));
                if ev.terminal && stop.is_none_or(|(ts, _)| te < ts) {
                    stop = Some((te, idx));
                }
            }
            g_prev[idx] = g1;
        }
        hits.sort_by(|a, b| a.0.total_cmp(&b.0));
        let t_stop = stop.map(|(ts, _)| ts).unwrap_or(t_new);
        for (te, idx) in hits.into_iter().filter(|(te, _)| *te <= t_stop) {
            sol.events.push(EventHit { index: idx, t: te, y: at(te) });
        }

        if o.record_steps {
            let (ts, ys) = match stop {
                Some((ts, _)) => (ts, at(ts)),
                None => (t_new, step.y1),
            };
            sol.step_t.push(ts);
            sol.step_y.push(ys);
        }
        match &o.t_eval {
            None => {
                if let Some((ts, _)) = stop {
                    sol.t.push(ts);
                    sol.y.push(at(ts));
                } else {
                    sol.t.push(t_new);
                    sol.y.push(step.y1);
                }
            }
            Some(te) => {
                while next_eval < te.len() && te[next_eval] <= t_stop {
                    let tq = te[next_eval];
                    sol.t.push(tq);
                    sol.y.push(at(tq));
                    next_eval += 1;
                }
            }
        }
        if let Some((_, idx)) = stop {
            sol.terminated_by = Some(idx);
            break;
        }
        t = t_new;
        y = step.y1;
        f = step.f1;
        if t >= t_end {
            break;
        }
    }
    Ok(sol)
}
