//! quatdyn's C ABI: the no_std rotation core, the attitude steps, Euler's equations and the fixed-capacity
//! Kalman updates, callable from C and C++ through `include/quatdyn.h` (docs/embedded.md).
//!
//! Every entry point is total. Pointers are checked for null, values for NaN/±∞, quaternions taken as attitudes
//! for zero norm, sizes against the capacity. The answer is a [`QdStatus`], and on anything but
//! [`QdStatus::Ok`] no output is written. Inputs are read before any output is written, so outputs may alias
//! inputs (in-place use). Buffers need no alignment. Nothing allocates, nothing keeps state between calls, and
//! the static library is built with `panic = "abort"`, so no unwind can reach C.
//!
//! Each `_d`/`_f` pair is one generic Rust function (`impls`) at `f64`/`f32`. The `_d` entry points are written
//! here; their `_f` twins (`single.rs`) are generated from them and checked like the header (`make c-header`).
//! The wrapped core functions are named in each doc comment, and the checks crate tests the pair bit for bit
//! against them.
//!
//! # Safety
//! Every pointer argument must be null or point to as many readable (inputs) or writable (outputs) elements as
//! its documentation gives; sequence strings must be NUL-terminated within four bytes or hold three letters.

#![cfg_attr(not(feature = "std"), no_std)]
#![allow(clippy::missing_safety_doc)] // the contract is the crate's # Safety section, the same for every function

use core::ffi::c_char;

mod impls;
mod single;
use impls::status;
pub use single::*;

/// The result of every call. `QD_STATUS_OK` is 0; any other value means nothing was written.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QdStatus {
    Ok = 0,
    /// A required pointer was null.
    NullPointer = 1,
    /// An input held NaN or ±infinity.
    NonFinite = 2,
    /// A quaternion taken as an attitude (or a vector that must be non-zero) had zero norm.
    ZeroNorm = 3,
    /// A rotation matrix is not orthogonal to 1e-6 (double) or 100 ε (float) in max |RᵀR − I|.
    NotOrthogonal = 4,
    /// A rotation matrix has det ≤ 0.
    Reflection = 5,
    /// An Euler sequence is not three of "xyz" (extrinsic) or "XYZ" (intrinsic), no axis repeated in a row.
    BadSequence = 6,
    /// A state or measurement size is 0 or above QD_KF_CAPACITY.
    BadDimension = 7,
    /// P, Q or R is not positive semi-definite, or a U-D weight d is negative.
    NotPositiveDefinite = 8,
    /// The innovation covariance HPHᵀ + R is singular.
    Singular = 9,
    /// The inertia tensor is not a body's: not symmetric positive definite, or its principal moments break the
    /// triangle inequality I_a ≤ I_b + I_c (tr(J)/2·I − J ⪰ 0 fails).
    BadInertia = 10,
    /// A parameter is out of range (a negative stabilization gain).
    BadParameter = 11,
    /// Finite inputs gave a non-finite result.
    Overflow = 12,
    /// Q or R is not symmetric (to 1e-9 (double) or 64ε (float) of its largest entry).
    NotSymmetric = 13,
    /// R is singular: the U-D update whitens by R's Cholesky factor and needs R positive definite (the Joseph
    /// update takes a singular R).
    NoiseSingular = 14,
}

/// The largest state (n) and measurement (m) sizes of the Kalman functions.
pub const QD_KF_CAPACITY: usize = 12;
const _: () = assert!(QD_KF_CAPACITY == quatdyn_est::fixed::CAPACITY);

/// An inertia tensor J_b about the CG in body axes (kg·m², row-major), its inverse and, when J_b is diagonal
/// (`principal` = 1), the coefficients 1/J_ii and (J_jj − J_kk)/J_ii that make Euler's equations six
/// multiplications. Fill it with `qd_inertia_init_d`, which checks J_b; the step functions trust it and do no
/// division.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QdInertiaD {
    pub j_b: [f64; 9],
    pub j_inv_b: [f64; 9],
    pub principal_inv: [f64; 3],
    pub principal_c: [f64; 3],
    pub principal: i32,
}

/// The single-precision `QdInertiaD`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QdInertiaF {
    pub j_b: [f32; 9],
    pub j_inv_b: [f32; 9],
    pub principal_inv: [f32; 3],
    pub principal_c: [f32; 3],
    pub principal: i32,
}

/// A strapdown navigator between steps (`quatdyn-nav`'s mechanization): the position quaternion q_ew, the height
/// h (m), the velocity v_w and attitude q_wb in the navigation frame w (NED, or wander azimuth with
/// `QD_INS_WANDER`), the last sample (for the previous-sample coning form), the held height and the settings.
/// Fill it with `qd_ins_init_d`; `qd_ins_step_d` advances it in place and `qd_ins_read_d` gives latitude,
/// longitude, height, v_ned and q_nb.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QdInsD {
    pub q_ew: [f64; 4],
    pub h: f64,
    pub v_w: [f64; 3],
    pub q_wb: [f64; 4],
    pub prev_delta_theta_b: [f64; 3],
    pub prev_delta_v_b: [f64; 3],
    pub held_h: f64,
    pub baro_accel: f64,
    pub has_prev: i32,
    /// IMU samples per update, 1–4, or 0 for the one-sample form with the previous sample
    pub samples: i32,
    pub flags: i32,
}

/// The single-precision `QdInsD`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QdInsF {
    pub q_ew: [f32; 4],
    pub h: f32,
    pub v_w: [f32; 3],
    pub q_wb: [f32; 4],
    pub prev_delta_theta_b: [f32; 3],
    pub prev_delta_v_b: [f32; 3],
    pub held_h: f32,
    pub baro_accel: f32,
    pub has_prev: i32,
    pub samples: i32,
    pub flags: i32,
}

/// `QdIns` flags: the matching sculling term.
pub const QD_INS_SCULLING: i32 = 1;
/// `QdIns` flags: the exact rotation compensation of Δv (J_l), not the second-order one.
pub const QD_INS_EXACT_ROTATION: i32 = 2;
/// `QdIns` flags: the wander-azimuth frame (regular at the poles), not NED.
pub const QD_INS_WANDER: i32 = 4;
/// `QdIns` flags: the vertical channel held at the initial height.
pub const QD_INS_HOLD_HEIGHT: i32 = 8;

const _: () = assert!(core::mem::offset_of!(QdInsD, has_prev) == 20 * 8);
const _: () = assert!(core::mem::offset_of!(QdInsF, has_prev) == 20 * 4);

// the step functions read the structs as 24 reals and an i32 (impls::inertia)
const _: () = assert!(core::mem::offset_of!(QdInertiaD, principal) == 24 * 8);
const _: () = assert!(core::mem::offset_of!(QdInertiaF, principal) == 24 * 4);

/// A static, NUL-terminated English description of a status value (any int; unknown values get "unknown
/// status").
#[no_mangle]
pub extern "C" fn qd_status_message(status: i32) -> *const c_char {
    let s: &'static core::ffi::CStr = match status {
        0 => c"ok",
        1 => c"a required pointer is null",
        2 => c"an input contains NaN or infinity",
        3 => c"zero-norm quaternion or vector",
        4 => c"matrix is not orthogonal",
        5 => c"matrix has non-positive determinant (a reflection), not a rotation",
        6 => c"Euler sequence must be 3 of 'xyz' (extrinsic) or 'XYZ' (intrinsic), no axis repeated consecutively",
        7 => c"size is 0 or larger than QD_KF_CAPACITY",
        8 => c"P, Q or R is not positive semi-definite, or a U-D weight d is negative",
        9 => c"innovation covariance is singular",
        10 => {
            c"inertia tensor must be symmetric positive definite with principal moments obeying the triangle inequality"
        }
        11 => c"parameter out of range",
        12 => c"finite inputs gave a result beyond the type's range",
        13 => c"Q or R is not symmetric",
        14 => c"R is singular: the U-D update needs R positive definite",
        _ => c"unknown status",
    };
    s.as_ptr()
}

/// The library's version, "MAJOR.MINOR.PATCH", static and NUL-terminated.
#[no_mangle]
pub extern "C" fn qd_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// out = a ⊗ b, the Hamilton product (seed 000). a, b, out: 4 each. Wraps `Quaternion * Quaternion`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_mul_d(a: *const f64, b: *const f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_mul(a, b, out) })
}

/// out = q* = (w, −x, −y, −z). Wraps `Quaternion::conj`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_conj_d(q: *const f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_conj(q, out) })
}

/// out = q/|q| (scaled first when |q|² would under- or overflow). QD_STATUS_ZERO_NORM for q = 0. Wraps `UnitQuaternion::new_normalize`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_normalize_d(q: *const f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_normalize(q, out) })
}

/// Point rotation: out = q ⊗ v ⊗ q* (seed 000's L_Q), so v_a = rotate(q_ab, v_b). q (4, normalized on input), v and out (3). Wraps `UnitQuaternion::rotate_vector`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_rotate_d(q: *const f64, v: *const f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_rotate(q, v, out, false) })
}

/// Frame rotation: out = q* ⊗ v ⊗ q (seed 000's L_Q*), so v_b = transform(q_ab, v_a). Wraps `UnitQuaternion::transform_frame`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_transform_d(q: *const f64, v: *const f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_rotate(q, v, out, true) })
}

/// out (9, row-major) = R with R·v = q ⊗ v ⊗ q*; q normalized on input. Wraps `UnitQuaternion::to_matrix`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_to_matrix_d(q: *const f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_to_matrix(q, out) })
}

/// out = the quaternion of R (9, row-major), w ≥ 0; Day's pivot, so 180° is regular. Refuses a non-orthogonal R or a reflection. Wraps `UnitQuaternion::from_matrix`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_from_matrix_d(m: *const f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_from_matrix(m, out) })
}

/// out = the quaternion of Euler angles (rad) in `seq`: "ZYX" intrinsic (upper case), "xyz" extrinsic (lower case), any of the 12 axis orders each way, as scipy. Wraps `UnitQuaternion::from_euler`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_from_euler_d(seq: *const c_char, angles: *const f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_from_euler(seq, angles, out) })
}

/// angles (3, rad) of q in `seq`; *gimbal_lock (if not null) is 1 when the middle angle is within 1e-7 rad of its singular value (the third angle is then 0, as scipy). Wraps `UnitQuaternion::to_euler`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_to_euler_d(
    q: *const f64,
    seq: *const c_char,
    angles: *mut f64,
    gimbal_lock: *mut i32,
) -> QdStatus {
    status(unsafe { impls::quat_to_euler(q, seq, angles, gimbal_lock) })
}

/// out = q_nb of the aerospace 3-2-1 sequence (yaw ψ about z, pitch θ about y′, roll φ about x″; rad), seed 001's ZYX. Wraps `UnitQuaternion::from_yaw_pitch_roll`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_from_ypr_d(yaw: f64, pitch: f64, roll: f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_from_ypr(yaw, pitch, roll, out) })
}

/// ypr = (yaw, pitch, roll) (rad) of q_nb; *gimbal_lock (if not null) is 1 at pitch ±90°. Wraps `UnitQuaternion::to_yaw_pitch_roll`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_to_ypr_d(q: *const f64, ypr: *mut f64, gimbal_lock: *mut i32) -> QdStatus {
    status(unsafe { impls::quat_to_ypr(q, ypr, gimbal_lock) })
}

/// out = exp(r/2) for the rotation vector r = θ·axis (3, rad), for any finite r whose length is finite; QD_STATUS_OVERFLOW when |r| is beyond the type's range. Wraps `UnitQuaternion::from_rotation_vector`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_from_rotvec_d(r: *const f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_from_rotvec(r, out) })
}

/// out (3) = θ·axis with θ in [0, π]. Wraps `UnitQuaternion::to_rotation_vector`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_to_rotvec_d(q: *const f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_to_rotvec(q, out) })
}

/// out = slerp(q0, q1, t) on the short path; t outside [0, 1] extrapolates. Wraps `UnitQuaternion::slerp`.
#[no_mangle]
pub unsafe extern "C" fn qd_quat_slerp_d(q0: *const f64, q1: *const f64, t: f64, out: *mut f64) -> QdStatus {
    status(unsafe { impls::quat_slerp(q0, q1, t, out) })
}

/// The exact step at constant body rate: out = q_nb ⊗ exp(½ ω_b dt) (omega_b: 3, rad/s; dt: s). q is not normalized: the step keeps its norm to rounding. Wraps `kinematics::step_constant_rate`.
#[no_mangle]
pub unsafe extern "C" fn qd_attitude_exact_d(
    q_nb: *const f64,
    omega_b: *const f64,
    dt: f64,
    out: *mut f64,
) -> QdStatus {
    status(unsafe { impls::attitude_exact(q_nb, omega_b, dt, out) })
}

/// One RK4 step of q̇ = ½ q ⊗ (½k(1 − |q|²), ω_b) (seed 001's stabilizing term, sign corrected): ω_b linear from omega_b_start to omega_b_end over dt (omega_b_end null: constant), gain k ≥ 0 in 1/s (0: plain kinematics). Wraps `kinematics::rk4_step_stabilized`.
#[no_mangle]
pub unsafe extern "C" fn qd_attitude_rk4_d(
    q_nb: *const f64,
    omega_b_start: *const f64,
    omega_b_end: *const f64,
    dt: f64,
    gain: f64,
    out: *mut f64,
) -> QdStatus {
    status(unsafe { impls::attitude_rk4(q_nb, omega_b_start, omega_b_end, dt, gain, out) })
}

/// Checks J_b (9, row-major, kg·m²: finite, symmetric, positive definite, principal moments obeying the triangle inequality, `eom::is_physical`) and fills *out with it, its inverse and the principal-axis coefficients; QD_STATUS_OVERFLOW when those overflow. Wraps `eom::Inertia::new`.
#[no_mangle]
pub unsafe extern "C" fn qd_inertia_init_d(j_b: *const f64, out: *mut QdInertiaD) -> QdStatus {
    status(unsafe { impls::inertia_init(j_b, out.cast()) })
}

/// One RK4 step of Euler's equations ω̇_b = J⁻¹(τ_b − ω_b × J ω_b), τ_b (3, N·m) constant over dt: omega_out (3). Wraps `eom::Inertia::rk4_omega_step`.
#[no_mangle]
pub unsafe extern "C" fn qd_euler_step_d(
    body: *const QdInertiaD,
    omega_b: *const f64,
    torque_b: *const f64,
    dt: f64,
    omega_out: *mut f64,
) -> QdStatus {
    status(unsafe { impls::euler_step(body.cast(), omega_b, torque_b, dt, omega_out) })
}

/// One RK4 step of the coupled (q_nb, ω_b): the stabilized kinematics of qd_attitude_rk4 with gain k ≥ 0 and Euler's equations, τ_b constant. Wraps `eom::Inertia::rk4_step`.
#[no_mangle]
pub unsafe extern "C" fn qd_rigid_step_d(
    body: *const QdInertiaD,
    q_nb: *const f64,
    omega_b: *const f64,
    torque_b: *const f64,
    dt: f64,
    gain: f64,
    q_out: *mut f64,
    omega_out: *mut f64,
) -> QdStatus {
    status(unsafe { impls::rigid_step(body.cast(), q_nb, omega_b, torque_b, dt, gain, q_out, omega_out) })
}

/// Kalman time update in place: x ← Φx (n), P ← ΦPΦᵀ + (Q + Qᵀ)/2 (n×n, row-major); Q must be symmetric (the
/// symmetrization only removes rounding) and ⪰ 0. Wraps `fixed::predict`.
#[no_mangle]
pub unsafe extern "C" fn qd_kf_predict_d(
    n: usize,
    x: *mut f64,
    p: *mut f64,
    phi: *const f64,
    q: *const f64,
) -> QdStatus {
    status(unsafe { impls::kf_predict(n, x, p, phi, q) })
}

/// Kalman measurement update in Joseph's form, in place on x (n) and P (n×n): z (m), H (m×n), R (m×m, symmetric ⪰ 0; a singular R is taken while HPHᵀ + R is not). innovation (m) and nis (1) are written when not null. Wraps `fixed::joseph_update`.
#[no_mangle]
pub unsafe extern "C" fn qd_kf_update_joseph_d(
    n: usize,
    m: usize,
    x: *mut f64,
    p: *mut f64,
    z: *const f64,
    h: *const f64,
    r: *const f64,
    innovation: *mut f64,
    nis: *mut f64,
) -> QdStatus {
    status(unsafe { impls::kf_update_joseph(n, m, x, p, z, h, r, innovation, nis) })
}

/// P (n×n, symmetric ⪰ 0) = U·diag(d)·Uᵀ with U unit upper triangular (n×n) and d (n). Wraps `fixed::ud_factor`.
#[no_mangle]
pub unsafe extern "C" fn qd_ud_factor_d(n: usize, p: *const f64, u: *mut f64, d: *mut f64) -> QdStatus {
    status(unsafe { impls::ud_factor(n, p, u, d) })
}

/// P = U·diag(d)·Uᵀ (n×n). Wraps `fixed::ud_covariance`.
#[no_mangle]
pub unsafe extern "C" fn qd_ud_covariance_d(n: usize, u: *const f64, d: *const f64, p: *mut f64) -> QdStatus {
    status(unsafe { impls::ud_covariance(n, u, d, p) })
}

/// U-D time update in place: x ← Φx and Thornton's MWGS on (U, d) with Q (n×n, ⪰ 0) factored inside. Wraps `fixed::ud_predict`.
#[no_mangle]
pub unsafe extern "C" fn qd_kf_predict_ud_d(
    n: usize,
    x: *mut f64,
    u: *mut f64,
    d: *mut f64,
    phi: *const f64,
    q: *const f64,
) -> QdStatus {
    status(unsafe { impls::kf_predict_ud(n, x, u, d, phi, q) })
}

/// U-D measurement update in place on x, U, d (Bierman's scalar updates after whitening R by its Cholesky factor); arguments as qd_kf_update_joseph, but R must be positive definite (QD_STATUS_NOISE_SINGULAR otherwise). Wraps `fixed::ud_update`.
#[no_mangle]
pub unsafe extern "C" fn qd_kf_update_ud_d(
    n: usize,
    m: usize,
    x: *mut f64,
    u: *mut f64,
    d: *mut f64,
    z: *const f64,
    h: *const f64,
    r: *const f64,
    innovation: *mut f64,
    nis: *mut f64,
) -> QdStatus {
    status(unsafe { impls::kf_update_ud(n, m, x, u, d, z, h, r, innovation, nis) })
}

#[cfg(all(not(feature = "std"), not(target_os = "none")))]
extern "C" {
    fn abort() -> !;
}

/// The hosted targets' precompiled `core` was built for unwinding and names this personality routine in its
/// unwind tables; with panic = "abort" nothing ever calls it. Bare-metal targets build `core` without it.
#[cfg(all(not(feature = "std"), not(target_os = "none")))]
#[no_mangle]
pub extern "C" fn rust_eh_personality() {}

// Every entry point is total, so this is unreachable by design; were it reached, it stops the program rather
// than unwind into C: abort() where there is a C library, a halt loop on bare metal.
#[cfg(not(feature = "std"))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    #[cfg(not(target_os = "none"))]
    unsafe {
        abort()
    }
    #[cfg(target_os = "none")]
    loop {
        core::hint::spin_loop();
    }
}

/// A strapdown navigator at latitude and longitude (rad), height h (m), v_ned (3, m/s) and attitude q_nb (4,
/// normalized here), with `samples` IMU samples per update (1–4; 0: one sample with the previous one) and
/// `flags` (QD_INS_*): out. QD_STATUS_BAD_PARAMETER for |lat| > π/2, samples or flags out of range. Wraps
/// `quatdyn_nav::Ins::new`.
#[allow(clippy::too_many_arguments)]
#[no_mangle]
pub unsafe extern "C" fn qd_ins_init_d(
    lat: f64,
    lon: f64,
    h: f64,
    v_ned: *const f64,
    q_nb: *const f64,
    samples: i32,
    flags: i32,
    out: *mut QdInsD,
) -> QdStatus {
    status(unsafe { impls::ins_init(lat, lon, h, v_ned, q_nb, samples, flags, out.cast()) })
}

/// One mechanization update in place: `samples` IMU samples of Δθ_b (3 each, rad) and Δv_b (3 each, m/s) over
/// dt seconds (Ignagni's coning and sculling, WGS-84 gravity, Earth and transport rates). On any error the
/// navigator is unchanged. Wraps `quatdyn_nav::Ins::step`.
#[no_mangle]
pub unsafe extern "C" fn qd_ins_step_d(
    ins: *mut QdInsD,
    delta_theta_b: *const f64,
    delta_v_b: *const f64,
    dt: f64,
) -> QdStatus {
    status(unsafe { impls::ins_step(ins.cast(), delta_theta_b, delta_v_b, dt) })
}

/// The navigator's latitude, longitude (rad) and height (m) into lla (3), its NED velocity into v_ned (3, m/s)
/// and its attitude q_nb into q_nb (4). Wraps `quatdyn_nav::NavState::{position, v_ned, q_nb}`.
#[no_mangle]
pub unsafe extern "C" fn qd_ins_read_d(ins: *const QdInsD, lla: *mut f64, v_ned: *mut f64, q_nb: *mut f64) -> QdStatus {
    status(unsafe { impls::ins_read(ins.cast(), lla, v_ned, q_nb) })
}
