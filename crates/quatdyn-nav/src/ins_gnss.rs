//! Loosely coupled INS/GNSS: a 15-state error-state Kalman filter with feedback, over a whole run, and its
//! Rauch–Tung–Striebel smoother.
//!
//! The error state (NED, true minus estimate) is δx = (δr_n in m, δv_n in m/s, ψ in rad, δb_g in rad/s,
//! δb_a in m/s²), with the attitude error ψ defined by C_nb,true = (I + [ψ×]) C_nb,est and the IMU reading the
//! true rate and force plus bias plus white noise. Its dynamics (Groves 2013, eqs. 14.63–14.71, local-level
//! form with the transport-rate couplings of order v/R dropped; the vertical gravity gradient kept):
//! - δṙ = δv;
//! - δv̇ = −[f_n×] ψ − C_nb δb_a − 2[ω_ie×] δv + (2g/R) δr_D e_D − C_nb w_a;
//! - ψ̇ = −[ω_in×] ψ − C_nb δb_g − C_nb w_g;
//! - δḃ = −δb/τ + w_b (a Gauss–Markov bias of 1σ σ_b: PSD 2σ_b²/τ; τ = ∞ a constant bias).
//!
//! F and the noise are held over a filter interval and discretized exactly (Van Loan's integral, by its series). A GNSS
//! fix of the antenna at lever arm l_b measures z = p_gnss − (p_ins + C_nb l_b) (H = [I, 0, −[(C_nb l_b)×], 0, 0])
//! and, when given, v_gnss − (v_ins + C_nb (ω_ib_b × l_b)). The update is Joseph's or U-D (Bierman), then the
//! estimate is fed back into the navigation state and the IMU bias estimates, and the error state reset.
//!
//! The smoother works on the fed-back filter: relative to each epoch's corrected state the prior at k+1 sits at
//! −u_(k+1) (the update's correction), so the RTS recursion becomes d_k = C_k (d_(k+1) + u_(k+1)), d_N = 0,
//! P_k^s = P_k⁺ + C_k (P_(k+1)^s − P_(k+1)⁻) C_kᵀ with C_k = P_k⁺ Φ_kᵀ (P_(k+1)⁻)⁻¹ (Rauch, Tung & Striebel 1965),
//! and d_k is fed into epoch k's state.

use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, Vector3};
use quatdyn_est::filter::{KalmanFilter, Method};
use quatdyn_rot::UnitQuaternion;

use crate::earth::{earth_rate_ned, frame_rates, transport_rate_ned, Wgs84};
use crate::increments::{Coning, Increment};
use crate::mechanization::{Ins, NavError, NavState};

const N: usize = 15;

/// The IMU's noise as the filter models it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuNoise {
    /// angle random walk, rad/√s
    pub arw: f64,
    /// velocity random walk, m/s/√s
    pub vrw: f64,
    /// gyro bias 1σ, rad/s, and its correlation time, s (∞: a constant)
    pub gyro_bias: f64,
    pub gyro_bias_tau: f64,
    /// accelerometer bias 1σ, m/s², and its correlation time, s
    pub accel_bias: f64,
    pub accel_bias_tau: f64,
}

/// One GNSS fix: time, geodetic position (rad, m) with its 1σ per NED axis (m), and optionally the NED velocity
/// with its 1σ (m/s). A latitude of NaN makes it a velocity measurement alone: with v_ned zero, a zero-velocity
/// update (ZUPT) of a body known to be at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GnssFix {
    pub t: f64,
    pub lat: f64,
    pub lon: f64,
    pub h: f64,
    pub sigma_pos: [f64; 3],
    pub v_ned: Option<[f64; 3]>,
    pub sigma_vel: [f64; 3],
}

/// How the filter runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    pub coning: Coning,
    pub method: Method,
    /// the GNSS antenna in body axes from the IMU, m
    pub lever_arm_b: [f64; 3],
    /// the covariance propagation interval, s (rounded to whole attitude updates)
    pub interval: f64,
    pub smooth: bool,
}

/// The filter at one epoch: the corrected navigation state, the bias estimates and the 1σ of the error state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Epoch {
    pub t: f64,
    pub state: NavState<f64>,
    pub gyro_bias: [f64; 3],
    pub accel_bias: [f64; 3],
    pub sigma: [f64; N],
}

/// A whole run: the epochs, and (time, NIS, measurement dimension) of each GNSS update.
#[derive(Clone, Debug, Default)]
pub struct Output {
    pub epochs: Vec<Epoch>,
    pub nis: Vec<(f64, f64, usize)>,
}

/// Why a run was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum InsGnssError {
    /// The mechanization refused the IMU sample.
    Imu(usize, NavError),
    /// A GNSS fix is NaN, has σ ≤ 0, or lies outside the IMU's time span.
    Gnss(usize, &'static str),
    /// The filter failed (a covariance not positive definite, a singular innovation).
    Filter(String),
    /// A setting is out of range.
    Setting(&'static str),
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v[2], v[1], v[2], 0.0, -v[0], -v[1], v[0], 0.0)
}

fn c_nb(s: &NavState<f64>) -> Matrix3<f64> {
    Matrix3::from(s.q_nb().to_matrix())
}

/// F and G of the module docs at the state `s` with mean specific force f_n.
fn model(e: &Wgs84<f64>, s: &NavState<f64>, f_n: &Vector3<f64>, noise: &ImuNoise) -> (DMatrix<f64>, DMatrix<f64>) {
    let (lat, _, _) = s.position();
    let c = c_nb(s);
    let w_ie = Vector3::from(earth_rate_ned(e, lat));
    let w_in = w_ie + Vector3::from(transport_rate_ned(e, lat, s.h, &s.v_ned()));
    let (rn, re) = e.radii(lat);
    let g = e.gravity(lat, s.h);
    let mut f = DMatrix::<f64>::zeros(N, N);
    let mut put = |r: usize, col: usize, m: &Matrix3<f64>| f.view_mut((r, col), (3, 3)).copy_from(m);
    put(0, 3, &Matrix3::identity());
    put(3, 3, &(-2.0 * skew(&w_ie)));
    put(3, 6, &(-skew(f_n)));
    put(3, 12, &(-c));
    put(6, 6, &(-skew(&w_in)));
    put(6, 9, &(-c));
    f[(5, 2)] = 2.0 * g / (rn * re).sqrt();
    for (k, tau) in [(9, noise.gyro_bias_tau), (12, noise.accel_bias_tau)] {
        if tau.is_finite() {
            for i in 0..3 {
                f[(k + i, k + i)] = -1.0 / tau;
            }
        }
    }
    let mut g_m = DMatrix::<f64>::zeros(N, 12);
    g_m.view_mut((3, 3), (3, 3)).copy_from(&(-c));
    g_m.view_mut((6, 0), (3, 3)).copy_from(&(-c));
    g_m.view_mut((9, 6), (3, 3)).copy_from(&Matrix3::identity());
    g_m.view_mut((12, 9), (3, 3)).copy_from(&Matrix3::identity());
    (f, g_m)
}

/// (Φ, Q) of ẋ = F x + G w, E[w wᵀ] = Q_c δ, over Δt: Φ = exp(FΔt) and Van Loan's (1978) integral
/// Q = ∫₀^Δt e^(Fτ) W e^(Fᵀτ) dτ, W = G Q_c Gᵀ, both by their series summed to rounding —
/// Φ = Σ (FΔt)ᵏ/k!, Q = Σ_(k≥1) Δtᵏ/k! Cₖ with C₁ = W, Cₖ₊₁ = F Cₖ + Cₖ Fᵀ (the upper-right block of Van Loan's
/// exp([[F, W], [0, −Fᵀ]]Δt) times Φᵀ, term by term). ‖FΔt‖ is ~1e-2 over a filter interval, so a dozen terms
/// reach ε; the loop stops when a term no longer changes the sums. Fixed-size: an epoch allocates nothing here.
fn van_loan(f: &DMatrix<f64>, w: &SMatrix<f64, N, N>, dt: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    // F has ~40 non-zeros of 225: products with it go entry by entry; Cₖ is symmetric, so Cₖ Fᵀ = (F Cₖ)ᵀ
    let mut nz = [(0usize, 0usize, 0.0f64); N * N];
    let mut m = 0;
    for j in 0..N {
        for i in 0..N {
            if f[(i, j)] != 0.0 {
                nz[m] = (i, j, f[(i, j)]);
                m += 1;
            }
        }
    }
    let nz = &nz[..m];
    let times_f = |a: &SMatrix<f64, N, N>| {
        let mut out = SMatrix::<f64, N, N>::zeros();
        for &(i, j, v) in nz {
            for col in 0..N {
                out[(i, col)] += v * a[(j, col)];
            }
        }
        out
    };
    let w = *w;
    let (mut phi, mut q) = (SMatrix::<f64, N, N>::identity(), w * dt);
    let (mut term_phi, mut c) = (SMatrix::<f64, N, N>::identity(), w);
    let mut coeff = dt; // Δtᵏ/k!
    for k in 1..40 {
        term_phi = times_f(&term_phi) * (dt / k as f64);
        let fc = times_f(&c);
        c = fc + fc.transpose();
        coeff *= dt / (k + 1) as f64;
        let dq = c * coeff;
        phi += term_phi;
        q += dq;
        if term_phi.amax() <= f64::EPSILON * phi.amax() && dq.amax() <= f64::EPSILON * q.amax() {
            break;
        }
    }
    let q = (q + q.transpose()) * 0.5;
    (DMatrix::from_iterator(N, N, phi.iter().copied()), DMatrix::from_iterator(N, N, q.iter().copied()))
}

/// W = G Q_c Gᵀ of [`model`]: the white noises are isotropic, so C_nb drops out of C_nb (σ²I) C_nbᵀ and W is the
/// constant diagonal (0, VRW², ARW², the bias drives).
fn noise_density(noise: &ImuNoise) -> SMatrix<f64, N, N> {
    let q = psd(noise);
    let mut w = SMatrix::<f64, N, N>::zeros();
    for i in 0..3 {
        w[(3 + i, 3 + i)] = q[(3 + i, 3 + i)];
        w[(6 + i, 6 + i)] = q[(i, i)];
        w[(9 + i, 9 + i)] = q[(6 + i, 6 + i)];
        w[(12 + i, 12 + i)] = q[(9 + i, 9 + i)];
    }
    w
}

fn psd(noise: &ImuNoise) -> DMatrix<f64> {
    let gm = |s: f64, tau: f64| if tau.is_finite() { 2.0 * s * s / tau } else { 0.0 };
    let d = [
        noise.arw.powi(2),
        noise.vrw.powi(2),
        gm(noise.gyro_bias, noise.gyro_bias_tau),
        gm(noise.accel_bias, noise.accel_bias_tau),
    ];
    DMatrix::from_diagonal(&DVector::from_iterator(12, (0..12).map(|i| d[i / 3])))
}

/// Feeds the error estimate dx into the state and the bias estimates (the filter's reset is the caller's).
fn feed_back(e: &Wgs84<f64>, ins: &mut Ins<f64>, bg: &mut [f64; 3], ba: &mut [f64; 3], dx: &DVector<f64>) {
    let s = &mut ins.state;
    let dr = [dx[0], dx[1], dx[2]];
    // the position correction is a small turn of the navigation frame: the transport rate's formula with δr for v
    let (_, rho, _) = frame_rates(e, &s.q_ew, s.h, &dr_w(s, &dr), !ins.wander_azimuth);
    s.q_ew = (s.q_ew * UnitQuaternion::exp_map(&rho)).renormalized();
    s.h -= dr[2];
    let dv_w = dr_w(s, &[dx[3], dx[4], dx[5]]);
    for (v, d) in s.v_w.iter_mut().zip(dv_w) {
        *v += d;
    }
    // C_true = (I + [ψ×]) C_est: q_nb ← exp(ψ) ⊗ q_nb, and q_wb in w axes likewise
    let psi_w = dr_w(s, &[dx[6], dx[7], dx[8]]);
    s.q_wb = (UnitQuaternion::exp_map(&psi_w) * s.q_wb).renormalized();
    for i in 0..3 {
        bg[i] += dx[9 + i];
        ba[i] += dx[12 + i];
    }
}

/// A NED vector in the navigation frame's axes (w = NED turned by the wander angle α).
fn dr_w(s: &NavState<f64>, v_n: &[f64; 3]) -> [f64; 3] {
    let (_, _, a) = s.position();
    let (sa, ca) = a.sin_cos();
    [ca * v_n[0] + sa * v_n[1], -sa * v_n[0] + ca * v_n[1], v_n[2]]
}

fn sigma_of(p: &DMatrix<f64>) -> [f64; N] {
    core::array::from_fn(|i| p[(i, i)].max(0.0).sqrt())
}

/// NED position offset (m) of (lat, lon, h) from the state's point.
fn ned_offset(e: &Wgs84<f64>, s: &NavState<f64>, lat: f64, lon: f64, h: f64) -> Vector3<f64> {
    let (la, lo, _) = s.position();
    let (rn, re) = e.radii(la);
    let dlon = (lon - lo + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU) - core::f64::consts::PI;
    Vector3::new((lat - la) * (rn + s.h), dlon * (re + s.h) * la.cos(), -(h - s.h))
}

struct Step {
    phi: DMatrix<f64>,
    p_prior: DMatrix<f64>,
    p_post: DMatrix<f64>,
    correction: DVector<f64>,
}

/// The INS/GNSS run from `initial` with the error-state 1σ `sigma0` over the IMU samples (times `t`, N + 1)
/// and the GNSS fixes (in time order).
#[allow(clippy::too_many_arguments)]
pub fn run(
    initial: NavState<f64>,
    sigma0: &[f64; N],
    t: &[f64],
    imu: &[Increment<f64>],
    gnss: &[GnssFix],
    noise: &ImuNoise,
    settings: &Settings,
) -> Result<Output, InsGnssError> {
    let e = Wgs84::<f64>::new();
    if t.len() != imu.len() + 1 || imu.is_empty() {
        return Err(InsGnssError::Setting("t needs one more time than the IMU has samples"));
    }
    if settings.interval.is_nan() || settings.interval <= 0.0 || !sigma0.iter().all(|s| s.is_finite() && *s >= 0.0) {
        return Err(InsGnssError::Setting("the filter interval must be positive and σ₀ finite, ≥ 0"));
    }
    let figures = [noise.arw, noise.vrw, noise.gyro_bias, noise.accel_bias];
    if !figures.iter().all(|v| v.is_finite() && *v >= 0.0)
        || noise.gyro_bias_tau.is_nan()
        || noise.gyro_bias_tau <= 0.0
        || noise.accel_bias_tau.is_nan()
        || noise.accel_bias_tau <= 0.0
    {
        return Err(InsGnssError::Setting("IMU noise figures must be finite and ≥ 0, correlation times > 0"));
    }
    for (i, g) in gnss.iter().enumerate() {
        let velocity_only = g.lat.is_nan() && g.v_ned.is_some();
        let vals = [g.t, g.lat, g.lon, g.h];
        let pos_ok = velocity_only
            || (vals.iter().all(|v| v.is_finite()) && g.sigma_pos.iter().all(|s| *s > 0.0 && s.is_finite()));
        if !g.t.is_finite() || !pos_ok || g.v_ned.is_some_and(|v| !v.iter().all(|x| x.is_finite())) {
            return Err(InsGnssError::Gnss(i, "NaN, or a σ that is not positive"));
        }
        if g.v_ned.is_some() && !g.sigma_vel.iter().all(|s| *s > 0.0 && s.is_finite()) {
            return Err(InsGnssError::Gnss(i, "a velocity σ that is not positive"));
        }
        if g.t < t[0] || g.t > t[t.len() - 1] {
            return Err(InsGnssError::Gnss(i, "outside the IMU's time span"));
        }
        if i > 0 && g.t <= gnss[i - 1].t {
            return Err(InsGnssError::Gnss(i, "not after the previous fix"));
        }
    }
    let p0 = DMatrix::from_diagonal(&DVector::from_iterator(N, sigma0.iter().map(|s| s * s)));
    let mut kf =
        KalmanFilter::new(DVector::zeros(N), p0, settings.method).map_err(|e| InsGnssError::Filter(e.to_string()))?;
    let w_noise = noise_density(noise);
    let mut ins = Ins::new(initial, settings.coning);
    let (mut bg, mut ba) = ([0.0; 3], [0.0; 3]);
    let per = settings.coning.samples();
    let mut out = Output::default();
    let mut steps: Vec<Step> = Vec::new();
    let record = |ins: &Ins<f64>, bg: &[f64; 3], ba: &[f64; 3], p: &DMatrix<f64>, t: f64| Epoch {
        t,
        state: ins.state,
        gyro_bias: *bg,
        accel_bias: *ba,
        sigma: sigma_of(p),
    };
    out.epochs.push(record(&ins, &bg, &ba, &kf.p().map_err(|e| InsGnssError::Filter(e.to_string()))?, t[0]));
    let (mut acc_t, mut acc_n, mut acc_f) = (0.0, 0usize, Vector3::zeros());
    let mut next_fix = 0usize;
    let updates = imu.len() / per;
    let mut buf = [Increment::default(); 4];
    for k in 0..updates {
        let (t0, t1) = (t[k * per], t[(k + 1) * per]);
        for (i, b) in buf.iter_mut().take(per).enumerate() {
            let j = k * per + i;
            let dts = t[j + 1] - t[j];
            let s = &imu[j];
            *b = Increment {
                delta_theta_b: core::array::from_fn(|c| s.delta_theta_b[c] - bg[c] * dts),
                delta_v_b: core::array::from_fn(|c| s.delta_v_b[c] - ba[c] * dts),
            };
        }
        let dv_b: Vector3<f64> = buf[..per].iter().fold(Vector3::zeros(), |a, s| a + Vector3::from(s.delta_v_b));
        let dth_b: Vector3<f64> = buf[..per].iter().fold(Vector3::zeros(), |a, s| a + Vector3::from(s.delta_theta_b));
        acc_f += c_nb(&ins.state) * dv_b;
        ins.step(&buf[..per], t1 - t0, None).map_err(|e| InsGnssError::Imu(k * per, e))?;
        acc_t += t1 - t0;
        acc_n += 1;
        let w_b = dth_b / (t1 - t0);
        let fix_due = next_fix < gnss.len() && gnss[next_fix].t <= t1 + 0.5 * (t1 - t0);
        let last = k + 1 == updates;
        let per_epoch = ((settings.interval / (t1 - t0)).round() as usize).max(1);
        if acc_n < per_epoch && !fix_due && !last {
            continue;
        }
        // predict over the accumulated interval with F at the mean specific force
        let f_n = acc_f / acc_t;
        let (f, _) = model(&e, &ins.state, &f_n, noise);
        let (phi, q) = van_loan(&f, &w_noise, acc_t);
        if !phi.iter().chain(q.iter()).all(|v| v.is_finite()) {
            return Err(InsGnssError::Filter(format!("a non-finite transition at t = {t1} s")));
        }
        // Q is symmetric and ⪰ 0 by construction (Van Loan), so the input checks of predict are skipped
        kf.predict_unchecked(&phi, &q).map_err(|e| InsGnssError::Filter(e.to_string()))?;
        let p_prior = if settings.smooth {
            kf.p().map_err(|e| InsGnssError::Filter(e.to_string()))?
        } else {
            DMatrix::zeros(0, 0)
        };
        let mut correction = DVector::zeros(N);
        while next_fix < gnss.len() && gnss[next_fix].t <= t1 + 0.5 * (t1 - t0) {
            let fix = gnss[next_fix];
            let s = ins.state;
            let c = c_nb(&s);
            let l = Vector3::from(settings.lever_arm_b);
            let v = Vector3::from(s.v_ned());
            // the state at the fix's time, to first order: back along the velocity by t1 − t_fix
            let lag = t1 - fix.t;
            // a fix without a position (lat NaN) is a velocity measurement alone: a ZUPT when v_ned is zero
            let has_pos = !fix.lat.is_nan();
            let p_rows = if has_pos { 3 } else { 0 };
            let rows = p_rows + if fix.v_ned.is_some() { 3 } else { 0 };
            let mut h = DMatrix::<f64>::zeros(rows, N);
            let mut z = DVector::<f64>::zeros(rows);
            let mut r = DMatrix::<f64>::zeros(rows, rows);
            if has_pos {
                let z_pos = ned_offset(&e, &s, fix.lat, fix.lon, fix.h) - c * l + v * lag;
                h.view_mut((0, 0), (3, 3)).copy_from(&Matrix3::identity());
                h.view_mut((0, 6), (3, 3)).copy_from(&(-skew(&(c * l))));
                z.rows_mut(0, 3).copy_from(&z_pos);
                for i in 0..3 {
                    r[(i, i)] = fix.sigma_pos[i].powi(2);
                }
            }
            if let Some(vg) = fix.v_ned {
                let v_arm = c * w_b.cross(&l);
                h.view_mut((p_rows, 3), (3, 3)).copy_from(&Matrix3::identity());
                h.view_mut((p_rows, 6), (3, 3)).copy_from(&(-skew(&v_arm)));
                z.rows_mut(p_rows, 3).copy_from(&(Vector3::from(vg) - v - v_arm));
                for i in 0..3 {
                    r[(p_rows + i, p_rows + i)] = fix.sigma_vel[i].powi(2);
                }
            }
            let info = kf.update(&z, &h, &r).map_err(|e| InsGnssError::Filter(e.to_string()))?;
            out.nis.push((fix.t, info.nis, rows));
            let dx = kf.x().map_err(|e| InsGnssError::Filter(e.to_string()))?;
            feed_back(&e, &mut ins, &mut bg, &mut ba, &dx);
            correction += &dx;
            kf.set_x(&DVector::zeros(N)).map_err(|e| InsGnssError::Filter(e.to_string()))?;
            next_fix += 1;
        }
        let p_post = kf.p().map_err(|e| InsGnssError::Filter(e.to_string()))?;
        out.epochs.push(record(&ins, &bg, &ba, &p_post, t1));
        if settings.smooth {
            steps.push(Step { phi, p_prior, p_post: p_post.clone(), correction });
        }
        acc_t = 0.0;
        acc_n = 0;
        acc_f = Vector3::zeros();
    }
    if settings.smooth {
        smooth(&e, &mut out, &steps, &ins)?;
    }
    Ok(out)
}

/// The RTS pass of the module docs over the recorded steps; epoch k + 1 is the state after step k.
fn smooth(e: &Wgs84<f64>, out: &mut Output, steps: &[Step], ins: &Ins<f64>) -> Result<(), InsGnssError> {
    let m = steps.len();
    let mut d = DVector::<f64>::zeros(N);
    let mut ps = steps[m - 1].p_post.clone();
    for k in (0..m.saturating_sub(1)).rev() {
        // epoch k + 1 (after step k) from epoch k + 2 (after step k + 1)
        let next = &steps[k + 1];
        let cur = &steps[k];
        let chol = next
            .p_prior
            .clone()
            .cholesky()
            .ok_or_else(|| InsGnssError::Filter("the predicted covariance is not positive definite".into()))?;
        let gain = chol.solve(&(&next.phi * &cur.p_post)).transpose();
        d = &gain * (&d + &next.correction);
        let pk = &cur.p_post + &gain * (&ps - &next.p_prior) * gain.transpose();
        ps = 0.5 * (&pk + pk.transpose());
        let ep = &mut out.epochs[k + 1];
        let mut tmp = ins.with_state(ep.state);
        let (mut bg, mut ba) = (ep.gyro_bias, ep.accel_bias);
        feed_back(e, &mut tmp, &mut bg, &mut ba, &d);
        ep.state = tmp.state;
        ep.gyro_bias = bg;
        ep.accel_bias = ba;
        ep.sigma = sigma_of(&ps);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_discretization_is_van_loans_matrix_exponential() {
        // against quatdyn-est's van_loan (nalgebra's exp of the 2n×2n block matrix), on the filter's own model
        let e = Wgs84::<f64>::new();
        let q = UnitQuaternion::from_yaw_pitch_roll(0.4, 0.1, -0.2).unwrap();
        let s = NavState::from_geodetic(0.7, 0.1, 500.0, [80.0, -30.0, 2.0], q).unwrap();
        let noise = ImuNoise {
            arw: 3e-4,
            vrw: 2e-3,
            gyro_bias: 1e-5,
            gyro_bias_tau: 600.0,
            accel_bias: 1e-3,
            accel_bias_tau: 300.0,
        };
        let (f, g) = model(&e, &s, &Vector3::new(1.5, -0.7, -9.8), &noise);
        for dt in [0.01, 0.1, 1.0] {
            let (phi, qd) = van_loan(&f, &noise_density(&noise), dt);
            let (phi2, q2) = quatdyn_est::models::van_loan(&f, &g, &psd(&noise), dt).unwrap();
            assert!((&phi - &phi2).amax() < 1e-13 * phi2.amax(), "Φ at {dt} s");
            assert!((&qd - &q2).amax() < 1e-11 * q2.amax(), "Q at {dt} s: {}", (&qd - &q2).amax() / q2.amax());
        }
    }
}
