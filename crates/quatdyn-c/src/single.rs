//! Generated from the `_d` entry points of lib.rs by check/tests/twins.rs; do not edit. Regenerate with
//! `make c-header`. Each `_f` function is its `_d` twin at f32: the same generic `impls` function.

#![allow(clippy::missing_safety_doc, clippy::too_many_arguments)]

use crate::impls::{self, status};
use crate::{QdInertiaF, QdInsF, QdStatus};
use core::ffi::c_char;

/// qd_quat_mul_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_mul_f(a: *const f32, b: *const f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_mul(a, b, out) })
}

/// qd_quat_conj_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_conj_f(q: *const f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_conj(q, out) })
}

/// qd_quat_normalize_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_normalize_f(q: *const f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_normalize(q, out) })
}

/// qd_quat_rotate_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_rotate_f(q: *const f32, v: *const f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_rotate(q, v, out, false) })
}

/// qd_quat_transform_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_transform_f(q: *const f32, v: *const f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_rotate(q, v, out, true) })
}

/// qd_quat_to_matrix_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_to_matrix_f(q: *const f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_to_matrix(q, out) })
}

/// qd_quat_from_matrix_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_from_matrix_f(m: *const f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_from_matrix(m, out) })
}

/// qd_quat_from_euler_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_from_euler_f(seq: *const c_char, angles: *const f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_from_euler(seq, angles, out) })
}

/// qd_quat_to_euler_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_to_euler_f(
    q: *const f32,
    seq: *const c_char,
    angles: *mut f32,
    gimbal_lock: *mut i32,
) -> QdStatus {
    status(unsafe { impls::quat_to_euler(q, seq, angles, gimbal_lock) })
}

/// qd_quat_from_ypr_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_from_ypr_f(yaw: f32, pitch: f32, roll: f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_from_ypr(yaw, pitch, roll, out) })
}

/// qd_quat_to_ypr_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_to_ypr_f(q: *const f32, ypr: *mut f32, gimbal_lock: *mut i32) -> QdStatus {
    status(unsafe { impls::quat_to_ypr(q, ypr, gimbal_lock) })
}

/// qd_quat_from_rotvec_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_from_rotvec_f(r: *const f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_from_rotvec(r, out) })
}

/// qd_quat_to_rotvec_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_to_rotvec_f(q: *const f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_to_rotvec(q, out) })
}

/// qd_quat_slerp_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_slerp_f(q0: *const f32, q1: *const f32, t: f32, out: *mut f32) -> QdStatus {
    status(unsafe { impls::quat_slerp(q0, q1, t, out) })
}

/// qd_attitude_exact_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_attitude_exact_f(
    q_nb: *const f32,
    omega_b: *const f32,
    dt: f32,
    out: *mut f32,
) -> QdStatus {
    status(unsafe { impls::attitude_exact(q_nb, omega_b, dt, out) })
}

/// qd_attitude_rk4_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_attitude_rk4_f(
    q_nb: *const f32,
    omega_b_start: *const f32,
    omega_b_end: *const f32,
    dt: f32,
    gain: f32,
    out: *mut f32,
) -> QdStatus {
    status(unsafe { impls::attitude_rk4(q_nb, omega_b_start, omega_b_end, dt, gain, out) })
}

/// qd_inertia_init_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_inertia_init_f(j_b: *const f32, out: *mut QdInertiaF) -> QdStatus {
    status(unsafe { impls::inertia_init(j_b, out.cast()) })
}

/// qd_euler_step_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_euler_step_f(
    body: *const QdInertiaF,
    omega_b: *const f32,
    torque_b: *const f32,
    dt: f32,
    omega_out: *mut f32,
) -> QdStatus {
    status(unsafe { impls::euler_step(body.cast(), omega_b, torque_b, dt, omega_out) })
}

/// qd_rigid_step_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_rigid_step_f(
    body: *const QdInertiaF,
    q_nb: *const f32,
    omega_b: *const f32,
    torque_b: *const f32,
    dt: f32,
    gain: f32,
    q_out: *mut f32,
    omega_out: *mut f32,
) -> QdStatus {
    status(unsafe { impls::rigid_step(body.cast(), q_nb, omega_b, torque_b, dt, gain, q_out, omega_out) })
}

/// qd_kf_predict_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_kf_predict_f(
    n: usize,
    x: *mut f32,
    p: *mut f32,
    phi: *const f32,
    q: *const f32,
) -> QdStatus {
    status(unsafe { impls::kf_predict(n, x, p, phi, q) })
}

/// qd_kf_update_joseph_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_kf_update_joseph_f(
    n: usize,
    m: usize,
    x: *mut f32,
    p: *mut f32,
    z: *const f32,
    h: *const f32,
    r: *const f32,
    innovation: *mut f32,
    nis: *mut f32,
) -> QdStatus {
    status(unsafe { impls::kf_update_joseph(n, m, x, p, z, h, r, innovation, nis) })
}

/// qd_ud_factor_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_ud_factor_f(n: usize, p: *const f32, u: *mut f32, d: *mut f32) -> QdStatus {
    status(unsafe { impls::ud_factor(n, p, u, d) })
}

/// qd_ud_covariance_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_ud_covariance_f(n: usize, u: *const f32, d: *const f32, p: *mut f32) -> QdStatus {
    status(unsafe { impls::ud_covariance(n, u, d, p) })
}

/// qd_kf_predict_ud_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_kf_predict_ud_f(
    n: usize,
    x: *mut f32,
    u: *mut f32,
    d: *mut f32,
    phi: *const f32,
    q: *const f32,
) -> QdStatus {
    status(unsafe { impls::kf_predict_ud(n, x, u, d, phi, q) })
}

/// qd_kf_update_ud_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_kf_update_ud_f(
    n: usize,
    m: usize,
    x: *mut f32,
    u: *mut f32,
    d: *mut f32,
    z: *const f32,
    h: *const f32,
    r: *const f32,
    innovation: *mut f32,
    nis: *mut f32,
) -> QdStatus {
    status(unsafe { impls::kf_update_ud(n, m, x, u, d, z, h, r, innovation, nis) })
}

/// qd_ins_init_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_ins_init_f(
    lat: f32,
    lon: f32,
    h: f32,
    v_ned: *const f32,
    q_nb: *const f32,
    samples: i32,
    flags: i32,
    out: *mut QdInsF,
) -> QdStatus {
    status(unsafe { impls::ins_init(lat, lon, h, v_ned, q_nb, samples, flags, out.cast()) })
}

/// qd_ins_step_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_ins_step_f(
    ins: *mut QdInsF,
    delta_theta_b: *const f32,
    delta_v_b: *const f32,
    dt: f32,
) -> QdStatus {
    status(unsafe { impls::ins_step(ins.cast(), delta_theta_b, delta_v_b, dt) })
}

/// qd_ins_read_d in single precision.
#[no_mangle]
pub unsafe extern "C" fn qd_ins_read_f(ins: *const QdInsF, lla: *mut f32, v_ned: *mut f32, q_nb: *mut f32) -> QdStatus {
    status(unsafe { impls::ins_read(ins.cast(), lla, v_ned, q_nb) })
}
