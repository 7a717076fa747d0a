//! Inertial ↔ Earth-fixed: the launch-epoch inertial frame for simulations, and GCRS ↔ ITRS with IAU 2006
//! precession and IAU 2000B nutation (equinox-based, IERS Conventions 2010 §5.4 and §5.5), polar motion optional.
//!
//! Matrices here are frame rotations as in the IERS/SOFA literature: v_itrs = C·v_gcrs, and the elementary
//! R₁, R₂, R₃(θ) rotate the *frame* by +θ (vector components by −θ). They are returned as the core's
//! `UnitQuaternion` q_itrs_gcrs, which maps GCRS vectors to ITRS vectors (v_itrs = q ⊗ v_gcrs ⊗ q*).
//!
//! Accuracy (tests, against pyerfa 2.0): the pieces match erfa's pfw06, obl06, nut00b to 1e-15 rad; the full
//! matrix matches erfa's IAU 2006/2000A c2t06a (no polar motion) to < 1 mas over 2000–2030; the equation of
//! equinoxes keeps the two largest complementary terms (2640.96 and 63.52 μas), the rest sum to < 40 μas.

use quatdyn_rot::vector::{mat_mul, mat_vec, transpose, Mat3, Vec3};
use quatdyn_rot::UnitQuaternion;

use crate::nut2000b::TERMS;
use crate::time::{gmst, Epoch, ARCSEC};

/// Nominal mean angular velocity of the Earth (WGS-84), rad/s: the launch-frame rate.
pub const OMEGA_EARTH_WGS84: f64 = 7.292_115e-5;
/// d(ERA)/dt in rad per second of UT1 (IERS Conventions 2010, eq. 5.15): 2π·1.00273781191135448/86400.
pub const OMEGA_EARTH_ERA: f64 = core::f64::consts::TAU * 1.002_737_811_911_354_5 / 86_400.0;

fn rx(a: f64) -> Mat3<f64> {
    let (s, c) = a.sin_cos();
    quatdyn_rot::Mat3([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])
}

fn ry(a: f64) -> Mat3<f64> {
    let (s, c) = a.sin_cos();
    quatdyn_rot::Mat3([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
}

fn rz(a: f64) -> Mat3<f64> {
    let (s, c) = a.sin_cos();
    quatdyn_rot::Mat3([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
}

/// IAU 2006 Fukushima–Williams precession angles (γ̄, φ̄, ψ̄) and mean obliquity ε_A, rad, at TT centuries t
/// (Hilton et al. 2006, Celest. Mech. 94, 351; IERS Conventions 2010 eqs. 5.39–5.40 and 5.12).
#[must_use]
pub fn precession_fw2006(t: f64) -> [f64; 4] {
    let gamb = -0.052_928
        + (10.556_378 + (0.493_204_4 + (-0.000_312_38 + (-0.000_002_788 + 0.000_000_026_0 * t) * t) * t) * t) * t;
    let phib = 84_381.412_819
        + (-46.811_016 + (0.051_126_8 + (0.000_532_89 + (-0.000_000_440 - 0.000_000_017_6 * t) * t) * t) * t) * t;
    let psib = -0.041_775
        + (5_038.481_484 + (1.558_417_5 + (-0.000_185_22 + (-0.000_026_452 - 0.000_000_014_8 * t) * t) * t) * t) * t;
    [gamb * ARCSEC, phib * ARCSEC, psib * ARCSEC, mean_obliquity_2006(t)]
}

/// Mean obliquity of the ecliptic, IAU 2006 (IERS Conventions 2010 eq. 5.40), rad.
#[must_use]
pub fn mean_obliquity_2006(t: f64) -> f64 {
    (84_381.406
        + (-46.836_769 + (-0.000_183_1 + (0.002_003_40 + (-0.000_000_576 - 0.000_000_043_4 * t) * t) * t) * t) * t)
        * ARCSEC
}

/// Nutation (Δψ, Δε), IAU 2000B, rad, at TT centuries t (McCarthy & Luzum 2003): the 77 luni-solar terms with
/// the linear Delaunay arguments of that model, plus the fixed offsets −0.135 mas and +0.388 mas that stand for
/// the planetary terms.
#[must_use]
pub fn nutation_2000b(t: f64) -> (f64, f64) {
    let turn = 1_296_000.0;
    let fa = [
        (485_868.249_036 + 1_717_915_923.217_8 * t) % turn,
        (1_287_104.793_05 + 129_596_581.048_1 * t) % turn,
        (335_779.526_232 + 1_739_527_262.847_8 * t) % turn,
        (1_072_260.703_69 + 1_602_961_601.209_0 * t) % turn,
        (450_160.398_036 - 6_962_890.543_1 * t) % turn,
    ]
    .map(|a| a * ARCSEC);
    let (mut dp, mut de) = (0.0, 0.0);
    for (m, c) in TERMS.iter().rev() {
        let arg: f64 = (0..5).map(|k| f64::from(m[k]) * fa[k]).sum();
        let (s, co) = arg.sin_cos();
        dp += (c[0] + c[1] * t) * s + c[2] * co;
        de += (c[3] + c[4] * t) * co + c[5] * s;
    }
    let u = 1e-7 * ARCSEC;
    (dp * u - 0.135e-3 * ARCSEC, de * u + 0.388e-3 * ARCSEC)
}

/// Bias-precession-nutation matrix, GCRS → true equator and equinox of date:
/// R₁(−ε_A − Δε)·R₃(−ψ̄ − Δψ)·R₁(φ̄)·R₃(γ̄) (IERS Conventions 2010 eq. 5.41).
#[must_use]
pub fn bias_precession_nutation(t: f64) -> Mat3<f64> {
    let [g, p, s, e] = precession_fw2006(t);
    let (dpsi, deps) = nutation_2000b(t);
    mat_mul(&mat_mul(&rx(-(e + deps)), &rz(-(s + dpsi))), &mat_mul(&rx(p), &rz(g)))
}

/// Greenwich apparent sidereal time consistent with IAU 2006/2000B: GMST + Δψ cos ε_A + the two largest
/// complementary terms of the equation of the equinoxes (IERS Conventions 2010 eq. 5.30, Table 5.2e), rad.
#[must_use]
pub fn gast(e: &Epoch) -> f64 {
    let t = e.tt_centuries();
    let (dpsi, _) = nutation_2000b(t);
    let om = ((450_160.398_036 - 6_962_890.543_1 * t) % 1_296_000.0) * ARCSEC;
    let ee = dpsi * mean_obliquity_2006(t).cos() + (2_640.96e-6 * om.sin() + 63.52e-6 * (2.0 * om).sin()) * ARCSEC;
    (gmst(e) + ee).rem_euclid(core::f64::consts::TAU)
}

/// Polar-motion matrix W = R₁(−y_p)·R₂(−x_p)·R₃(s′) with s′ = −47 μas·t (IERS Conventions 2010 eqs. 5.3, 5.13).
#[must_use]
pub fn polar_motion(xp: f64, yp: f64, t: f64) -> Mat3<f64> {
    let sp = -47e-6 * ARCSEC * t;
    mat_mul(&mat_mul(&rx(-yp), &ry(-xp)), &rz(sp))
}

/// C with v_itrs = C·v_gcrs: W·R₃(GAST)·NPB (equinox-based form of IERS Conventions 2010 eq. 5.1).
/// `polar` = (x_p, y_p) in rad from IERS Bulletin A, or None for none.
#[must_use]
pub fn gcrs_to_itrs_matrix(e: &Epoch, polar: Option<(f64, f64)>) -> Mat3<f64> {
    let t = e.tt_centuries();
    let c = mat_mul(&rz(gast(e)), &bias_precession_nutation(t));
    match polar {
        Some((xp, yp)) => mat_mul(&polar_motion(xp, yp, t), &c),
        None => c,
    }
}

/// The same as a quaternion q_itrs_gcrs (GCRS vectors → ITRS vectors).
#[must_use]
pub fn q_itrs_gcrs(e: &Epoch, polar: Option<(f64, f64)>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_matrix_unchecked(&gcrs_to_itrs_matrix(e, polar)).renormalized()
}

/// Position and velocity GCRS → ITRS: r_t = C r, v_t = C v − ω × r_t with ω = (0, 0, dERA/dt)
/// (the precession–nutation and polar-motion rates, < 1e-7 of ω, are neglected).
#[must_use]
pub fn gcrs_to_itrs_state(c: &[[f64; 3]; 3], r: &[f64; 3], v: &[f64; 3]) -> (Vec3<f64>, Vec3<f64>) {
    let rt = mat_vec(c, r);
    let vt = mat_vec(c, v);
    (rt, quatdyn_rot::Vec3([vt[0] + OMEGA_EARTH_ERA * rt[1], vt[1] - OMEGA_EARTH_ERA * rt[0], vt[2]]))
}

/// Inverse of [`gcrs_to_itrs_state`]: r = Cᵀ r_t, v = Cᵀ (v_t + ω × r_t).
#[must_use]
pub fn itrs_to_gcrs_state(c: &[[f64; 3]; 3], rt: &[f64; 3], vt: &[f64; 3]) -> (Vec3<f64>, Vec3<f64>) {
    let ct = transpose(c);
    let vi = [vt[0] - OMEGA_EARTH_ERA * rt[1], vt[1] + OMEGA_EARTH_ERA * rt[0], vt[2]];
    (mat_vec(&ct, rt), mat_vec(&ct, &vi))
}

/// The launch-epoch inertial frame L: the ECEF frame frozen at t0, about which the Earth turns at
/// ω_E = 7.292115e-5 rad/s. At time t after t0: r_ecef = R₃(ω_E t)·r_L, v_ecef = R₃(ω_E t)·v_L − ω × r_ecef.
#[must_use]
pub fn launch_to_ecef_state(t: f64, r_l: &[f64; 3], v_l: &[f64; 3]) -> (Vec3<f64>, Vec3<f64>) {
    let c = rz(OMEGA_EARTH_WGS84 * t);
    let re = mat_vec(&c, r_l);
    let ve = mat_vec(&c, v_l);
    (re, quatdyn_rot::Vec3([ve[0] + OMEGA_EARTH_WGS84 * re[1], ve[1] - OMEGA_EARTH_WGS84 * re[0], ve[2]]))
}

/// Inverse of [`launch_to_ecef_state`].
#[must_use]
pub fn ecef_to_launch_state(t: f64, r_e: &[f64; 3], v_e: &[f64; 3]) -> (Vec3<f64>, Vec3<f64>) {
    let ct = transpose(&rz(OMEGA_EARTH_WGS84 * t));
    let vi = [v_e[0] - OMEGA_EARTH_WGS84 * r_e[1], v_e[1] + OMEGA_EARTH_WGS84 * r_e[0], v_e[2]];
    (mat_vec(&ct, r_e), mat_vec(&ct, &vi))
}

/// q_ecef_launch at time t after the launch epoch (launch-frame vectors → ECEF vectors).
#[must_use]
pub fn q_ecef_launch(t: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::about_axis(2, -OMEGA_EARTH_WGS84 * t)
}
