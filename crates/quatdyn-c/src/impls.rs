//! The generic bodies behind the exported functions: read every input (null pointers refused), call the core,
//! check the result is finite, then write. Nothing is written unless the whole call succeeds.

use core::ffi::c_char;
use core::ptr;

use quatdyn_est::fixed::{self, zeros, FixedError, Sq, CAPACITY};
use quatdyn_nav::{Coning, Increment, Ins, NavError, NavState, Vertical};
use quatdyn_rot::eom::Inertia;
use quatdyn_rot::kinematics::{rk4_step_stabilized, step_constant_rate};
use quatdyn_rot::{EulerSequence, Quaternion, Real, RotError, UnitQuaternion};

use crate::QdStatus;

pub type R<T = ()> = Result<T, QdStatus>;

impl From<RotError> for QdStatus {
    fn from(e: RotError) -> Self {
        match e {
            RotError::NonFinite => QdStatus::NonFinite,
            RotError::ZeroNorm => QdStatus::ZeroNorm,
            RotError::NotOrthogonal => QdStatus::NotOrthogonal,
            RotError::Reflection => QdStatus::Reflection,
            RotError::BadSequence => QdStatus::BadSequence,
            RotError::BadInertia => QdStatus::BadInertia,
            RotError::Overflow => QdStatus::Overflow,
            _ => QdStatus::BadParameter,
        }
    }
}

impl From<FixedError> for QdStatus {
    fn from(e: FixedError) -> Self {
        match e {
            FixedError::Dimension => QdStatus::BadDimension,
            FixedError::NonFinite => QdStatus::NonFinite,
            FixedError::NotPositiveDefinite => QdStatus::NotPositiveDefinite,
            FixedError::Singular => QdStatus::Singular,
            FixedError::Overflow => QdStatus::Overflow,
            FixedError::NotSymmetric => QdStatus::NotSymmetric,
            FixedError::NoiseSingular => QdStatus::NoiseSingular,
        }
    }
}

pub fn status(r: R) -> QdStatus {
    match r {
        Ok(()) => QdStatus::Ok,
        Err(e) => e,
    }
}

unsafe fn rd<T: Copy, const K: usize>(p: *const T) -> R<[T; K]> {
    if p.is_null() {
        return Err(QdStatus::NullPointer);
    }
    // read_unaligned: a C caller's buffer need not be aligned for T (a packed telemetry frame, say)
    Ok(core::array::from_fn(|i| unsafe { ptr::read_unaligned(p.add(i)) }))
}

fn out<T>(p: *mut T) -> R<*mut T> {
    if p.is_null() {
        Err(QdStatus::NullPointer)
    } else {
        Ok(p)
    }
}

unsafe fn wr<T: Copy>(p: *mut T, v: &[T]) {
    for (i, x) in v.iter().enumerate() {
        unsafe { ptr::write_unaligned(p.add(i), *x) };
    }
}

fn finite<T: Real>(vals: &[T]) -> R {
    if vals.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(QdStatus::NonFinite)
    }
}

/// A non-finite result is the input's fault (NonFinite) or, from finite inputs, an overflow.
fn result_ok<T: Real>(result: &[T], inputs: &[&[T]]) -> R {
    if result.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(classify(inputs))
    }
}

fn classify<T: Real>(inputs: &[&[T]]) -> QdStatus {
    if inputs.iter().all(|x| x.iter().all(|v| v.is_finite())) {
        QdStatus::Overflow
    } else {
        QdStatus::NonFinite
    }
}

fn unit<T: Real>(q: [T; 4]) -> R<UnitQuaternion<T>> {
    Ok(UnitQuaternion::new_normalize(Quaternion::from_array(q))?)
}

fn mat<T: Real>(m: [T; 9]) -> [[T; 3]; 3] {
    [[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]]
}

fn flat<T: Real>(m: &[[T; 3]; 3]) -> [T; 9] {
    [m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]]
}

/// At most three axis letters and the NUL; nothing past a NUL is read.
unsafe fn sequence(p: *const c_char) -> R<EulerSequence> {
    if p.is_null() {
        return Err(QdStatus::NullPointer);
    }
    let mut b = [0u8; 3];
    for (i, slot) in b.iter_mut().enumerate() {
        let c = unsafe { ptr::read(p.add(i)) } as u8;
        if c == 0 {
            return Err(QdStatus::BadSequence);
        }
        *slot = c;
    }
    if unsafe { ptr::read(p.add(3)) } != 0 {
        return Err(QdStatus::BadSequence);
    }
    let s = core::str::from_utf8(&b).map_err(|_| QdStatus::BadSequence)?;
    Ok(EulerSequence::parse(s)?)
}

pub unsafe fn quat_mul<T: Real>(a: *const T, b: *const T, o: *mut T) -> R {
    let (a, b, o) = unsafe { (rd::<T, 4>(a)?, rd::<T, 4>(b)?, out(o)?) };
    finite(&a)?;
    finite(&b)?;
    let r = (Quaternion::from_array(a) * Quaternion::from_array(b)).to_array();
    result_ok(&r, &[&a, &b])?;
    unsafe { wr(o, &r) };
    Ok(())
}

pub unsafe fn quat_conj<T: Real>(q: *const T, o: *mut T) -> R {
    let (q, o) = unsafe { (rd::<T, 4>(q)?, out(o)?) };
    finite(&q)?;
    unsafe { wr(o, &Quaternion::from_array(q).conj().to_array()) };
    Ok(())
}

pub unsafe fn quat_normalize<T: Real>(q: *const T, o: *mut T) -> R {
    let (q, o) = unsafe { (rd::<T, 4>(q)?, out(o)?) };
    let u = unit(q)?;
    unsafe { wr(o, &u.to_array()) };
    Ok(())
}

pub unsafe fn quat_rotate<T: Real>(q: *const T, v: *const T, o: *mut T, frame: bool) -> R {
    let (q, v, o) = unsafe { (rd::<T, 4>(q)?, rd::<T, 3>(v)?, out(o)?) };
    finite(&v)?;
    let u = unit(q)?;
    let r = if frame { u.transform_frame(v) } else { u.rotate_vector(v) };
    result_ok(&r.0, &[&v])?;
    unsafe { wr(o, &r.0) };
    Ok(())
}

pub unsafe fn quat_to_matrix<T: Real>(q: *const T, o: *mut T) -> R {
    let (q, o) = unsafe { (rd::<T, 4>(q)?, out(o)?) };
    let m = unit(q)?.to_matrix();
    unsafe { wr(o, &flat(&m.0)) };
    Ok(())
}

pub unsafe fn quat_from_matrix<T: Real>(m: *const T, o: *mut T) -> R {
    let (m, o) = unsafe { (rd::<T, 9>(m)?, out(o)?) };
    let q = UnitQuaternion::from_matrix(&mat(m))?;
    unsafe { wr(o, &q.to_array()) };
    Ok(())
}

pub unsafe fn quat_from_euler<T: Real>(seq: *const c_char, angles: *const T, o: *mut T) -> R {
    let (seq, a, o) = unsafe { (sequence(seq)?, rd::<T, 3>(angles)?, out(o)?) };
    let q = UnitQuaternion::from_euler(seq, a)?;
    unsafe { wr(o, &q.to_array()) };
    Ok(())
}

pub unsafe fn quat_to_euler<T: Real>(q: *const T, seq: *const c_char, angles: *mut T, gimbal_lock: *mut i32) -> R {
    let (q, seq, a) = unsafe { (rd::<T, 4>(q)?, sequence(seq)?, out(angles)?) };
    let e = unit(q)?.to_euler(seq);
    unsafe {
        wr(a, &e.angles);
        if !gimbal_lock.is_null() {
            ptr::write_unaligned(gimbal_lock, i32::from(e.gimbal_lock));
        }
    }
    Ok(())
}

pub unsafe fn quat_from_ypr<T: Real>(yaw: T, pitch: T, roll: T, o: *mut T) -> R {
    let o = out(o)?;
    let q = UnitQuaternion::from_yaw_pitch_roll(yaw, pitch, roll)?;
    unsafe { wr(o, &q.to_array()) };
    Ok(())
}

pub unsafe fn quat_to_ypr<T: Real>(q: *const T, ypr: *mut T, gimbal_lock: *mut i32) -> R {
    let (q, a) = unsafe { (rd::<T, 4>(q)?, out(ypr)?) };
    let e = unit(q)?.to_yaw_pitch_roll();
    unsafe {
        wr(a, &e.angles);
        if !gimbal_lock.is_null() {
            ptr::write_unaligned(gimbal_lock, i32::from(e.gimbal_lock));
        }
    }
    Ok(())
}

pub unsafe fn quat_from_rotvec<T: Real>(r: *const T, o: *mut T) -> R {
    let (r, o) = unsafe { (rd::<T, 3>(r)?, out(o)?) };
    let q = UnitQuaternion::from_rotation_vector(r)?;
    unsafe { wr(o, &q.to_array()) };
    Ok(())
}

pub unsafe fn quat_to_rotvec<T: Real>(q: *const T, o: *mut T) -> R {
    let (q, o) = unsafe { (rd::<T, 4>(q)?, out(o)?) };
    let r = unit(q)?.to_rotation_vector();
    unsafe { wr(o, &r.0) };
    Ok(())
}

pub unsafe fn quat_slerp<T: Real>(q0: *const T, q1: *const T, t: T, o: *mut T) -> R {
    let (q0, q1, o) = unsafe { (rd::<T, 4>(q0)?, rd::<T, 4>(q1)?, out(o)?) };
    finite(&[t])?;
    let r = unit(q0)?.slerp(&unit(q1)?, t).to_array();
    result_ok(&r, &[&[t]])?;
    unsafe { wr(o, &r) };
    Ok(())
}

pub unsafe fn attitude_exact<T: Real>(q: *const T, w: *const T, dt: T, o: *mut T) -> R {
    let (qv, wv, o) = unsafe { (rd::<T, 4>(q)?, rd::<T, 3>(w)?, out(o)?) };
    // q ⊗ exp(½ω dt) on q as given (not normalized): the exact step keeps its norm to rounding
    let r = step_constant_rate(&UnitQuaternion::new_unchecked(Quaternion::from_array(qv)), &wv, dt).to_array();
    if !r.iter().all(|v| v.is_finite()) {
        // classified from the buffers, unchanged so far: keeping the inputs live for this rare path would cost
        // the step a spill on its critical path
        return Err(unsafe { classify(&[&rd::<T, 4>(q)?, &rd::<T, 3>(w)?, &[dt]]) });
    }
    unsafe { wr(o, &r) };
    Ok(())
}

/// A NaN gain is bad input; a negative one drives ‖q‖ away from 1: seed 001's sign slip (docs/seed-errata.md,
/// E-10).
fn check_gain<T: Real>(gain: T) -> R {
    if gain.is_nan() {
        Err(QdStatus::NonFinite)
    } else if gain < T::zero() {
        Err(QdStatus::BadParameter)
    } else {
        Ok(())
    }
}

pub unsafe fn attitude_rk4<T: Real>(q: *const T, w0: *const T, w1: *const T, dt: T, gain: T, o: *mut T) -> R {
    let (q, w0, o) = unsafe { (rd::<T, 4>(q)?, rd::<T, 3>(w0)?, out(o)?) };
    let w1 = if w1.is_null() { w0 } else { unsafe { rd::<T, 3>(w1)? } };
    check_gain(gain)?;
    let r = rk4_step_stabilized(&Quaternion::from_array(q), &w0, &w1, dt, gain).to_array();
    // every input enters every output component: one check of the result covers NaN anywhere
    result_ok(&r, &[&q, &w0, &w1, &[dt, gain]])?;
    unsafe { wr(o, &r) };
    Ok(())
}

/// The C struct `QdInertia{D,F}` as 24 reals (J_b, J_b⁻¹, 1/J_ii, (J_jj − J_kk)/J_ii) and the i32 `principal`
/// flag after them (lib.rs asserts the offsets).
pub unsafe fn inertia_init<T: Real>(j: *const T, o: *mut T) -> R {
    let (j, o) = unsafe { (rd::<T, 9>(j)?, out(o)?) };
    let body = Inertia::new(mat(j))?;
    let (inv, c) = body.principal().unwrap_or(([T::zero(); 3], [T::zero(); 3]));
    unsafe {
        wr(o, &flat(&body.j_b().0));
        wr(o.add(9), &flat(&body.j_inv_b().0));
        wr(o.add(18), &inv);
        wr(o.add(21), &c);
        ptr::write_unaligned(o.add(24).cast::<i32>(), i32::from(body.principal().is_some()));
    }
    Ok(())
}

unsafe fn inertia<T: Real>(p: *const T) -> R<([T; 18], Inertia<T>)> {
    let raw = unsafe { rd::<T, 24>(p)? };
    let principal = unsafe { ptr::read_unaligned(p.add(24).cast::<i32>()) } != 0;
    let part = |k: usize| -> [T; 9] { core::array::from_fn(|i| raw[9 * k + i]) };
    let three = |k: usize| -> [T; 3] { core::array::from_fn(|i| raw[18 + 3 * k + i]) };
    let body = Inertia::from_stored(mat(part(0)), mat(part(1)), principal.then(|| (three(0), three(1))));
    Ok((core::array::from_fn(|i| raw[i]), body))
}

pub unsafe fn euler_step<T: Real>(body: *const T, w: *const T, tau: *const T, dt: T, o: *mut T) -> R {
    let ((raw, body), w, tau, o) = unsafe { (inertia(body)?, rd::<T, 3>(w)?, rd::<T, 3>(tau)?, out(o)?) };
    let r = body.rk4_omega_step(&w, &tau, dt);
    result_ok(&r.0, &[&raw, &w, &tau, &[dt]])?;
    unsafe { wr(o, &r.0) };
    Ok(())
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn rigid_step<T: Real>(
    body: *const T,
    q: *const T,
    w: *const T,
    tau: *const T,
    dt: T,
    gain: T,
    q_out: *mut T,
    w_out: *mut T,
) -> R {
    let ((raw, body), q, w, tau) = unsafe { (inertia(body)?, rd::<T, 4>(q)?, rd::<T, 3>(w)?, rd::<T, 3>(tau)?) };
    let (q_out, w_out) = (out(q_out)?, out(w_out)?);
    check_gain(gain)?;
    let (qn, wn) = body.rk4_step(&Quaternion::from_array(q), &w, &tau, dt, gain);
    let (qn, wn) = (qn.to_array(), wn.0);
    result_ok(&qn, &[&raw, &q, &w, &tau, &[dt, gain]])?;
    result_ok(&wn, &[&raw, &q, &w, &tau, &[dt, gain]])?;
    unsafe {
        wr(q_out, &qn);
        wr(w_out, &wn);
    }
    Ok(())
}

fn dims(n: usize, m: usize) -> R {
    if n == 0 || m == 0 || n > CAPACITY || m > CAPACITY {
        Err(QdStatus::BadDimension)
    } else {
        Ok(())
    }
}

/// A row-major rows×cols C matrix into the leading block of a fixed-capacity one. Written into `a` rather than
/// returned: a 12×12 matrix returned through a Result is copied, and the Kalman functions run on small stacks.
unsafe fn rd_mat<T: Real>(p: *const T, rows: usize, cols: usize, a: &mut Sq<T, CAPACITY>) -> R {
    if p.is_null() {
        return Err(QdStatus::NullPointer);
    }
    for (i, row) in a.iter_mut().enumerate().take(rows) {
        for (j, v) in row.iter_mut().enumerate().take(cols) {
            *v = unsafe { ptr::read_unaligned(p.add(i * cols + j)) };
        }
    }
    Ok(())
}

unsafe fn rd_vec<T: Real>(p: *const T, n: usize) -> R<[T; CAPACITY]> {
    if p.is_null() {
        return Err(QdStatus::NullPointer);
    }
    let mut a = [T::zero(); CAPACITY];
    for (i, v) in a.iter_mut().enumerate().take(n) {
        *v = unsafe { ptr::read_unaligned(p.add(i)) };
    }
    Ok(a)
}

unsafe fn wr_mat<T: Real>(p: *mut T, a: &Sq<T, CAPACITY>, n: usize) {
    for (i, row) in a.iter().enumerate().take(n) {
        unsafe { wr(p.add(i * n), &row[..n]) };
    }
}

pub unsafe fn kf_predict<T: Real>(n: usize, x: *mut T, p: *mut T, phi: *const T, q: *const T) -> R {
    dims(n, 1)?;
    // in place on local copies: the caller's buffers change only on success
    let mut xv = unsafe { rd_vec(x.cast_const(), n)? };
    let (mut pm, mut f, mut qm) = (zeros(), zeros(), zeros());
    unsafe {
        rd_mat(p.cast_const(), n, n, &mut pm)?;
        rd_mat(phi, n, n, &mut f)?;
        rd_mat(q, n, n, &mut qm)?;
    }
    // Q symmetric and ⪰ 0, as the U-D prediction (which factors it) and quatdyn-est's filters require;
    // fixed::predict leaves that check to callers that make it once for a constant Q
    fixed::check_covariance(&qm, n)?;
    fixed::predict_in_place(&mut xv, &mut pm, &f, &qm, n)?;
    unsafe {
        wr(x, &xv[..n]);
        wr_mat(p, &pm, n);
    }
    Ok(())
}

/// The optional outputs of an update: written only when the pointer is not null.
unsafe fn report<T: Real>(innovation: *mut T, nis: *mut T, nu: &[T], s: T) {
    unsafe {
        if !innovation.is_null() {
            wr(innovation, nu);
        }
        if !nis.is_null() {
            ptr::write_unaligned(nis, s);
        }
    }
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn kf_update_joseph<T: Real>(
    n: usize,
    m: usize,
    x: *mut T,
    p: *mut T,
    z: *const T,
    h: *const T,
    r: *const T,
    innovation: *mut T,
    nis: *mut T,
) -> R {
    dims(n, m)?;
    let (mut xv, zv) = unsafe { (rd_vec(x.cast_const(), n)?, rd_vec(z, m)?) };
    let (mut pm, mut hm, mut rm) = (zeros(), zeros(), zeros());
    unsafe {
        rd_mat(p.cast_const(), n, n, &mut pm)?;
        rd_mat(h, m, n, &mut hm)?;
        rd_mat(r, m, m, &mut rm)?;
    }
    let (nu, s) = fixed::joseph_update_in_place(&mut xv, &mut pm, &zv, &hm, &rm, n, m)?;
    unsafe {
        wr(x, &xv[..n]);
        wr_mat(p, &pm, n);
        report(innovation, nis, &nu[..m], s);
    }
    Ok(())
}

pub unsafe fn ud_factor<T: Real>(n: usize, p: *const T, u: *mut T, d: *mut T) -> R {
    dims(n, 1)?;
    let mut pm = zeros();
    unsafe { rd_mat(p, n, n, &mut pm)? };
    let (u, d) = (out(u)?, out(d)?);
    let (mut uf, mut df) = (zeros(), [T::zero(); CAPACITY]);
    fixed::ud_factor_into(&pm, n, &mut uf, &mut df)?;
    unsafe {
        wr_mat(u, &uf, n);
        wr(d, &df[..n]);
    }
    Ok(())
}

pub unsafe fn ud_covariance<T: Real>(n: usize, u: *const T, d: *const T, p: *mut T) -> R {
    dims(n, 1)?;
    let mut um = zeros();
    unsafe { rd_mat(u, n, n, &mut um)? };
    let (dv, p) = unsafe { (rd_vec(d, n)?, out(p)?) };
    finite(&dv[..n])?;
    if !um[..n].iter().all(|r| r[..n].iter().all(|v| v.is_finite())) {
        return Err(QdStatus::NonFinite);
    }
    let pm = fixed::ud_covariance(&um, &dv, n);
    if !pm[..n].iter().all(|r| r[..n].iter().all(|v| v.is_finite())) {
        return Err(QdStatus::Overflow);
    }
    unsafe { wr_mat(p, &pm, n) };
    Ok(())
}

pub unsafe fn kf_predict_ud<T: Real>(n: usize, x: *mut T, u: *mut T, d: *mut T, phi: *const T, q: *const T) -> R {
    dims(n, 1)?;
    let (mut xv, mut dv) = unsafe { (rd_vec(x.cast_const(), n)?, rd_vec(d.cast_const(), n)?) };
    let (mut um, mut f, mut qm) = (zeros(), zeros(), zeros());
    unsafe {
        rd_mat(u.cast_const(), n, n, &mut um)?;
        rd_mat(phi, n, n, &mut f)?;
        rd_mat(q, n, n, &mut qm)?;
    }
    fixed::ud_predict_in_place(&mut xv, &mut um, &mut dv, &f, &qm, n)?;
    unsafe {
        wr(x, &xv[..n]);
        wr_mat(u, &um, n);
        wr(d, &dv[..n]);
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn kf_update_ud<T: Real>(
    n: usize,
    m: usize,
    x: *mut T,
    u: *mut T,
    d: *mut T,
    z: *const T,
    h: *const T,
    r: *const T,
    innovation: *mut T,
    nis: *mut T,
) -> R {
    dims(n, m)?;
    let (mut xv, mut dv, zv) = unsafe { (rd_vec(x.cast_const(), n)?, rd_vec(d.cast_const(), n)?, rd_vec(z, m)?) };
    let (mut um, mut hm, mut rm) = (zeros(), zeros(), zeros());
    unsafe {
        rd_mat(u.cast_const(), n, n, &mut um)?;
        rd_mat(h, m, n, &mut hm)?;
        rd_mat(r, m, m, &mut rm)?;
    }
    let (nu, s) = fixed::ud_update_in_place(&mut xv, &mut um, &mut dv, &zv, &hm, &rm, n, m)?;
    unsafe {
        wr(x, &xv[..n]);
        wr_mat(u, &um, n);
        wr(d, &dv[..n]);
        report(innovation, nis, &nu[..m], s);
    }
    Ok(())
}

/// The C struct `QdIns{D,F}` as 20 reals (q_ew, h, v_w, q_wb, the previous sample's Δθ and Δv, the held height,
/// the barometer loop's estimate) and three i32 after them: has_prev, samples, flags (lib.rs asserts the offsets).
const INS_REALS: usize = 20;

unsafe fn ins_read_raw<T: Real>(p: *const T) -> R<Ins<T>> {
    let raw = unsafe { rd::<T, INS_REALS>(p)? };
    let ints = unsafe { p.add(INS_REALS).cast::<i32>() };
    let (has_prev, samples, flags) =
        unsafe { (ptr::read_unaligned(ints), ptr::read_unaligned(ints.add(1)), ptr::read_unaligned(ints.add(2))) };
    finite(&raw)?;
    let coning = match samples {
        0 => Coning::PreviousSample,
        1..=4 => Coning::Samples(samples as usize),
        _ => return Err(QdStatus::BadParameter),
    };
    let q_ew = UnitQuaternion::new_normalize(Quaternion::new(raw[0], raw[1], raw[2], raw[3]))?;
    let q_wb = UnitQuaternion::new_normalize(Quaternion::new(raw[8], raw[9], raw[10], raw[11]))?;
    let state = NavState { q_ew, h: raw[4], v_w: [raw[5], raw[6], raw[7]], q_wb };
    let mut ins = Ins::new(state, coning);
    ins.sculling = flags & 1 != 0;
    ins.exact_rotation = flags & 2 != 0;
    ins.wander_azimuth = flags & 4 != 0;
    ins.vertical = if flags & 8 != 0 { Vertical::Held } else { Vertical::Free };
    ins.held_h = raw[18];
    ins.baro_accel = raw[19];
    ins.prev = (has_prev != 0)
        .then(|| Increment { delta_theta_b: [raw[12], raw[13], raw[14]], delta_v_b: [raw[15], raw[16], raw[17]] });
    Ok(ins)
}

unsafe fn ins_write_raw<T: Real>(o: *mut T, ins: &Ins<T>, flags: i32) {
    let s = &ins.state;
    let (qe, qb) = (s.q_ew.to_array(), s.q_wb.to_array());
    let p = ins.prev.unwrap_or_default();
    let raw: [T; INS_REALS] = [
        qe[0],
        qe[1],
        qe[2],
        qe[3],
        s.h,
        s.v_w[0],
        s.v_w[1],
        s.v_w[2],
        qb[0],
        qb[1],
        qb[2],
        qb[3],
        p.delta_theta_b[0],
        p.delta_theta_b[1],
        p.delta_theta_b[2],
        p.delta_v_b[0],
        p.delta_v_b[1],
        p.delta_v_b[2],
        ins.held_h,
        ins.baro_accel,
    ];
    let samples = match ins.coning {
        Coning::PreviousSample => 0,
        Coning::Samples(n) => n as i32,
    };
    unsafe {
        wr(o, &raw);
        let ints = o.add(INS_REALS).cast::<i32>();
        ptr::write_unaligned(ints, i32::from(ins.prev.is_some()));
        ptr::write_unaligned(ints.add(1), samples);
        ptr::write_unaligned(ints.add(2), flags);
    }
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn ins_init<T: Real>(
    lat: T,
    lon: T,
    h: T,
    v: *const T,
    q: *const T,
    samples: i32,
    flags: i32,
    o: *mut T,
) -> R {
    let (v, q, o) = unsafe { (rd::<T, 3>(v)?, rd::<T, 4>(q)?, out(o)?) };
    finite(&[lat, lon, h])?;
    finite(&v)?;
    let q_nb = UnitQuaternion::new_normalize(Quaternion::from_array(q))?;
    if !(0..=4).contains(&samples) || flags & !15 != 0 {
        return Err(QdStatus::BadParameter);
    }
    let state = NavState::from_geodetic(lat, lon, h, v, q_nb).map_err(|_| QdStatus::BadParameter)?;
    let coning = if samples == 0 { Coning::PreviousSample } else { Coning::Samples(samples as usize) };
    let ins = Ins::new(state, coning);
    unsafe { ins_write_raw(o, &ins, flags) };
    Ok(())
}

pub unsafe fn ins_step<T: Real>(p: *mut T, dtheta: *const T, dv: *const T, dt: T) -> R {
    let p = out(p)?;
    let mut ins = unsafe { ins_read_raw(p)? };
    let flags = unsafe { ptr::read_unaligned(p.add(INS_REALS).cast::<i32>().add(2)) };
    let n = ins.coning.samples();
    if dtheta.is_null() || dv.is_null() {
        return Err(QdStatus::NullPointer);
    }
    let mut buf = [Increment::default(); 4];
    for (i, b) in buf.iter_mut().take(n).enumerate() {
        let (a, c) = unsafe { (rd::<T, 3>(dtheta.add(3 * i))?, rd::<T, 3>(dv.add(3 * i))?) };
        *b = Increment { delta_theta_b: a, delta_v_b: c };
    }
    ins.step(&buf[..n], dt, None).map_err(|e| match e {
        NavError::NonFinite => QdStatus::NonFinite,
        _ => QdStatus::BadParameter,
    })?;
    let s = &ins.state;
    finite(&[s.h, s.v_w[0], s.v_w[1], s.v_w[2]])?;
    unsafe { ins_write_raw(p, &ins, flags) };
    Ok(())
}

pub unsafe fn ins_read<T: Real>(p: *const T, lla: *mut T, v: *mut T, q: *mut T) -> R {
    let ins = unsafe { ins_read_raw(p)? };
    let (lla, v, q) = (out(lla)?, out(v)?, out(q)?);
    let (lat, lon, _) = ins.state.position();
    unsafe {
        wr(lla, &[lat, lon, ins.state.h]);
        wr(v, &ins.state.v_ned());
        wr(q, &ins.state.q_nb().to_array());
    }
    Ok(())
}
