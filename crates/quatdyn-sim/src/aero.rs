//! Hypersonic aerodynamics of a sphere-cone by modified Newtonian theory, with shadowing and rotation.
//!
//! Body axes b: origin at the nose tip, x_b forward along the symmetry axis (out of the nose), y_b and z_b
//! complete a right-handed set; the surface lies at x_b ≤ 0. Stations are distances aft of the nose (−x_b).
//!
//! Modified Newtonian theory (Lees 1955; Anderson, *Hypersonic and High-Temperature Gas Dynamics*, 2nd ed.,
//! §3.2–3.3): on a surface element with outward normal n moving at w relative to the air,
//! C_p = C_p,max·sin²δ with sin δ = (w·n)/V when w·n > 0, else 0 (the Newtonian shadow). w = v + ω × (p − c)
//! includes the body's rotation, which gives the Newtonian pitch damping. Force dF = −q∞ C_p n dA.
//!
//! The surface is integrated ring by ring: on a ring (station x, radius ρ, normal components n_x, n_ρ) the
//! normal velocity is w·n = A + C cos φ + D sin φ exactly, so the azimuth integrals of max(0, ·)² are closed
//! form with the exact shadow edge, and Gauss–Legendre nodes along the meridian (split where a ring turns
//! partly shadowed) do the rest. The flat base is part of the surface, so any attitude 0–180° is valid.

use core::f64::consts::PI;
use std::sync::OnceLock;

use quatdyn_dyn::oracle::gauss_legendre;
use quatdyn_rot::vector::{cross, norm, scale, sub, Vec3};

use crate::atmosphere::GAMMA_AIR;
use crate::coefficients::{CoefficientAero, Reference};
use crate::error::{bad, SimError};

/// The outer mold line: a cone of half-angle θ_c with a spherical nose of radius r_n (0 = sharp) tangent to it,
/// closed by a flat base of radius r_b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereCone {
    pub half_angle: f64,
    pub base_radius: f64,
    pub nose_radius: f64,
}

impl SphereCone {
    pub fn new(half_angle: f64, base_radius: f64, nose_radius: f64) -> Result<Self, SimError> {
        if !(half_angle.is_finite() && half_angle > 0.0 && half_angle < PI / 2.0) {
            return Err(bad("cone half-angle must be in (0, 90°)"));
        }
        if !(base_radius.is_finite() && base_radius > 0.0) {
            return Err(bad("base radius must be positive"));
        }
        if !(nose_radius.is_finite() && nose_radius >= 0.0 && nose_radius * half_angle.cos() < base_radius) {
            return Err(bad("nose radius must be >= 0 and its tangent circle smaller than the base"));
        }
        Ok(Self { half_angle, base_radius, nose_radius })
    }

    /// x_b and radius of the circle where the nose sphere meets the cone (the sphere's polar angle from +x_b
    /// there is 90° − θ_c).
    #[must_use]
    pub fn tangent_point(&self) -> (f64, f64) {
        let (s, c) = self.half_angle.sin_cos();
        (-self.nose_radius * (1.0 - s), self.nose_radius * c)
    }

    /// Slant length of the conical part from the tangent circle to the base rim.
    #[must_use]
    pub fn cone_slant_length(&self) -> f64 {
        (self.base_radius - self.tangent_point().1) / self.half_angle.sin()
    }

    /// Overall length (nose tip to base), m.
    #[must_use]
    pub fn length(&self) -> f64 {
        let (x_t, _) = self.tangent_point();
        -x_t + self.cone_slant_length() * self.half_angle.cos()
    }

    /// x_b of the base plane.
    #[must_use]
    pub fn x_base(&self) -> f64 {
        -self.length()
    }

    /// x_b of the virtual sharp apex (ahead of the nose when blunted).
    #[must_use]
    pub fn x_apex(&self) -> f64 {
        let (x_t, r_t) = self.tangent_point();
        x_t + r_t / self.half_angle.tan()
    }

    /// Slant distance from the virtual apex of the tangent circle and of the base rim.
    #[must_use]
    pub fn slant_range(&self) -> (f64, f64) {
        let s = self.half_angle.sin();
        (self.tangent_point().1 / s, self.base_radius / s)
    }

    /// Reference area S = π r_b² and length d = 2 r_b (the base diameter).
    #[must_use]
    pub fn reference_area(&self) -> f64 {
        PI * self.base_radius * self.base_radius
    }

    #[must_use]
    pub fn reference_length(&self) -> f64 {
        2.0 * self.base_radius
    }

    /// Total wetted area including the base (m²).
    #[must_use]
    pub fn surface_area(&self) -> f64 {
        let (s1, s2) = self.slant_range();
        let cap = 2.0 * PI * self.nose_radius.powi(2) * (1.0 - self.half_angle.sin());
        cap + PI * self.half_angle.sin() * (s2 * s2 - s1 * s1) + self.reference_area()
    }
}

/// C_p,max of modified Newtonian theory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CpMax {
    /// A fixed value (2 is Newton's; 1.839 is the γ = 1.4 limit for M → ∞).
    Fixed(f64),
    /// The stagnation-pressure coefficient at the flight Mach number (see [`cp_max_stagnation`]).
    Stagnation,
}

/// Pressure coefficient at the stagnation point, (p₀′ − p∞)/q∞. Supersonic: behind a normal shock, the
/// Rayleigh pitot formula (NACA Report 1135, eq. 100; Anderson §3.3); subsonic: the isentropic stagnation
/// pressure (NACA 1135 eq. 44), which meets the supersonic branch at M = 1. Tends to 1.839 for γ = 1.4, M → ∞.
#[must_use]
pub fn cp_max_stagnation(mach: f64, gamma: f64) -> f64 {
    let m2 = mach * mach;
    if m2 < 1e-12 {
        return 1.0;
    }
    let e = gamma / (gamma - 1.0);
    let ratio = if mach >= 1.0 {
        ((gamma + 1.0).powi(2) * m2 / (4.0 * gamma * m2 - 2.0 * (gamma - 1.0))).powf(e)
            * ((1.0 - gamma + 2.0 * gamma * m2) / (gamma + 1.0))
    } else {
        (1.0 + 0.5 * (gamma - 1.0) * m2).powf(e)
    };
    2.0 * (ratio - 1.0) / (gamma * m2)
}

/// Pitch damping model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PitchDamping {
    /// From the rotation term ω × r in the Newtonian surface integral (C_mα̇ = 0 in Newtonian theory).
    Newtonian,
    /// A user C_mq + C_mα̇ (per radian of q·d/(2V)); the surface integral then ignores the rotation.
    Coefficient(f64),
}

/// Aerodynamic force and moment in body axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AeroLoads {
    /// Force (N), body axes.
    pub force_b: Vec3<f64>,
    /// Moment about the CG (N·m), body axes.
    pub moment_b: Vec3<f64>,
    /// C_p,max used (1 for a constant-drag model).
    pub cp_max: f64,
}

/// Static coefficients at one total angle of attack (α in the x_b–z_b plane, v̂_b = (cos α, 0, sin α)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticCoefficients {
    /// Axial force coefficient, positive aft: C_A = −F_x/(q S).
    pub c_a: f64,
    /// Normal force coefficient: C_N = −F_z/(q S).
    pub c_n: f64,
    /// Pitching moment about the given point, nose-up positive: C_m = M_y/(q S d).
    pub c_m: f64,
}

/// The aerodynamic model of a vehicle.
#[derive(Clone, Debug, PartialEq)]
pub enum Aerodynamics {
    Newtonian(NewtonianAero),
    /// Drag only, D = q S C_D along −v, no lift, no moment (Allen–Eggers' point-mass assumptions).
    ConstantDrag {
        drag_coefficient: f64,
        reference_area: f64,
    },
    /// Tabulated or constant coefficients about the CG (see [`crate::coefficients`]).
    Coefficients {
        coefficients: Box<CoefficientAero>,
        reference: Reference,
    },
}

impl Aerodynamics {
    /// Loads for the CG moving at `v_b` (m/s, relative to the air, body axes) with body rate `omega_b` (rad/s),
    /// CG at `cg_b`, in air of density `rho` and speed of sound `a`.
    #[must_use]
    pub fn loads(&self, v_b: &[f64; 3], omega_b: &[f64; 3], cg_b: &[f64; 3], rho: f64, a: f64) -> AeroLoads {
        let v = norm(v_b);
        if v == 0.0 || rho == 0.0 {
            return AeroLoads { cp_max: 0.0, ..AeroLoads::default() };
        }
        let q = 0.5 * rho * v * v;
        match self {
            Aerodynamics::ConstantDrag { drag_coefficient, reference_area } => AeroLoads {
                force_b: scale(v_b, -q * reference_area * drag_coefficient / v),
                moment_b: quatdyn_rot::Vec3([0.0; 3]),
                cp_max: 1.0,
            },
            Aerodynamics::Newtonian(n) => n.loads(v_b, omega_b, cg_b, q, v / a),
            Aerodynamics::Coefficients { coefficients, reference } => {
                let (force_b, moment_b) = coefficients.loads(reference, v_b, omega_b, rho, a);
                AeroLoads { force_b, moment_b, cp_max: f64::NAN }
            }
        }
    }
}

/// Modified Newtonian aerodynamics of a [`SphereCone`].
#[derive(Clone, Debug, PartialEq)]
pub struct NewtonianAero {
    pub geometry: SphereCone,
    pub cp_max: CpMax,
    pub pitch_damping: PitchDamping,
    /// Roll damping C_lp (per radian of p·d/(2V)); Newtonian theory gives none for a body of revolution.
    pub roll_damping: f64,
}

const NG: usize = 8;

/// Running sums of the ring integrals: Σ force and Σ moment about the body origin (without q∞ C_p,max).
struct Acc {
    f: Vec3<f64>,
    m: Vec3<f64>,
}

/// Gauss–Legendre nodes and weights on [−1, 1] for the 3- and 8-point rules, computed once.
fn rule(n: usize) -> &'static ([f64; NG], [f64; NG]) {
    static R8: OnceLock<([f64; NG], [f64; NG])> = OnceLock::new();
    static R3: OnceLock<([f64; NG], [f64; NG])> = OnceLock::new();
    let pad = |(x, w): ([f64; 3], [f64; 3])| {
        let mut a = ([0.0; NG], [0.0; NG]);
        a.0[..3].copy_from_slice(&x);
        a.1[..3].copy_from_slice(&w);
        a
    };
    if n == 3 {
        R3.get_or_init(|| pad(gauss_legendre::<3>()))
    } else {
        R8.get_or_init(gauss_legendre::<NG>)
    }
}

/// N-point Gauss–Legendre (N = 3 or 8) over [lo, hi], calling f(node, weight).
#[inline(always)]
fn gauss<const N: usize>(lo: f64, hi: f64, f: &mut dyn FnMut(f64, f64)) {
    let (x, w) = rule(N);
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    for i in 0..N {
        f(mid + half * x[i], half * w[i]);
    }
}

/// ∫ max(0, a + b cos ψ)² dψ and ∫ max(0, a + b cos ψ)² cos ψ dψ over one turn, b ≥ 0.
#[inline(always)]
fn ring_integrals(a: f64, b: f64) -> (f64, f64) {
    if a >= b {
        return (2.0 * PI * (a * a + 0.5 * b * b), 2.0 * PI * a * b);
    }
    if a <= -b {
        return (0.0, 0.0);
    }
    // partly shadowed: wetted for |ψ| < ψ*, cos ψ* = −a/b
    let c = -a / b;
    let psi = c.acos();
    let s = (1.0 - c * c).max(0.0).sqrt();
    let half = 0.5 * psi + 0.5 * s * c;
    let i0 = 2.0 * (a * a * psi + 2.0 * a * b * s + b * b * half);
    let i1 = 2.0 * (a * a * s + 2.0 * a * b * half + b * b * (s - s * s * s / 3.0));
    (i0, i1)
}

impl NewtonianAero {
    pub fn new(
        geometry: SphereCone,
        cp_max: CpMax,
        pitch_damping: PitchDamping,
        roll_damping: f64,
    ) -> Result<Self, SimError> {
        if let CpMax::Fixed(c) = cp_max {
            if !(c.is_finite() && c > 0.0) {
                return Err(bad("cp_max must be positive"));
            }
        }
        if let PitchDamping::Coefficient(c) = pitch_damping {
            if !c.is_finite() {
                return Err(bad("pitch damping coefficient must be finite"));
            }
        }
        if !roll_damping.is_finite() {
            return Err(bad("roll damping coefficient must be finite"));
        }
        Ok(Self { geometry, cp_max, pitch_damping, roll_damping })
    }

    #[must_use]
    pub fn cp_max_at(&self, mach: f64) -> f64 {
        match self.cp_max {
            CpMax::Fixed(c) => c,
            CpMax::Stagnation => cp_max_stagnation(mach, GAMMA_AIR),
        }
    }

    /// Dimensional loads: CG velocity `v_b` relative to the air (m/s), body rate (rad/s), CG `cg_b`, dynamic
    /// pressure `q` (Pa) and Mach number.
    #[must_use]
    pub fn loads(&self, v_b: &[f64; 3], omega_b: &[f64; 3], cg_b: &[f64; 3], q: f64, mach: f64) -> AeroLoads {
        let v = norm(v_b);
        let v_hat = scale(v_b, 1.0 / v);
        let g = &self.geometry;
        let (s_ref, d) = (g.reference_area(), g.reference_length());
        let newtonian_rate = matches!(self.pitch_damping, PitchDamping::Newtonian);
        let w_hat = if newtonian_rate { scale(omega_b, 1.0 / v) } else { quatdyn_rot::Vec3([0.0; 3]) };
        let (f, m) = self.surface(&v_hat, &w_hat, cg_b);
        let cp = self.cp_max_at(mach);
        let k = q * cp;
        let mut moment_b = scale(&m, k);
        let rate = q * s_ref * d * d / (2.0 * v);
        if let PitchDamping::Coefficient(cmq) = self.pitch_damping {
            moment_b[1] += rate * cmq * omega_b[1];
            moment_b[2] += rate * cmq * omega_b[2];
        }
        moment_b[0] += rate * self.roll_damping * omega_b[0];
        AeroLoads { force_b: scale(&f, k), moment_b, cp_max: cp }
    }

    /// Force (m²) and moment about `c` (m³) per unit q∞·C_p,max for the unit velocity `v` and the rate `w`
    /// (rad/m, i.e. ω/V): the surface integrals −∫ (ŵ·n)₊² n dA and −∫ (p − c) × (ŵ·n)₊² n dA.
    ///
    /// Each part (nose, cone, base) is split where its rings change between fully wetted, partly shadowed and
    /// fully shadowed; those boundaries are exact (see below). Shadowed segments are skipped, fully wetted
    /// cone and base segments have polynomial integrands of degree ≤ 3 in the meridian parameter and take a
    /// 3-point rule (exact), the rest the 8-point rule.
    #[must_use]
    pub fn surface(&self, v: &[f64; 3], w: &[f64; 3], c: &[f64; 3]) -> (Vec3<f64>, Vec3<f64>) {
        let g = &self.geometry;
        let mut acc = Acc { f: quatdyn_rot::Vec3([0.0; 3]), m: quatdyn_rot::Vec3([0.0; 3]) };
        // ring coefficients: w·n = a + C cos φ + D sin φ, with k = x n_ρ − ρ n_x the lever of p × n
        let wc_x = w[1] * c[2] - w[2] * c[1];
        let coeffs = |x: f64, rho: f64, nx: f64, nr: f64| {
            let k = x * nr - rho * nx;
            let a = nx * (v[0] - wc_x);
            let cc = nr * v[1] + k * w[2] - nr * (-w[0] * c[2] + w[2] * c[0]);
            let dd = nr * v[2] - k * w[1] - nr * (w[0] * c[1] - w[1] * c[0]);
            (k, a, cc, dd)
        };
        let mut ring = |x: f64, rho: f64, nx: f64, nr: f64, weight: f64| {
            let (k, a, cc, dd) = coeffs(x, rho, nx, nr);
            let b = cc.hypot(dd);
            let (i0, i1) = ring_integrals(a, b);
            if i0 == 0.0 {
                return;
            }
            let (c0, s0) = if b > 0.0 { (cc / b, dd / b) } else { (1.0, 0.0) };
            acc.f[0] -= weight * nx * i0;
            acc.f[1] -= weight * nr * c0 * i1;
            acc.f[2] -= weight * nr * s0 * i1;
            acc.m[1] += weight * k * s0 * i1;
            acc.m[2] -= weight * k * c0 * i1;
        };
        // the regime of a ring: 1 fully wetted, 0 partly shadowed, −1 fully shadowed
        let regime = |x: f64, rho: f64, nx: f64, nr: f64| {
            let (_, a, cc, dd) = coeffs(x, rho, nx, nr);
            let b = cc.hypot(dd);
            if a >= b {
                1
            } else if a <= -b {
                -1
            } else {
                0
            }
        };
        let (sa, ca) = g.half_angle.sin_cos();
        // nose cap, polar angle η ∈ [0, 90° − θ_c]: x = r_n(cos η − 1), ρ = r_n sin η, n = (cos η, sin η), so
        // a = cos η·a′ and (C, D) = sin η·(C′, D′): the regime changes at tan η = |a′|/|(C′, D′)|, exactly
        let rn = g.nose_radius;
        if rn > 0.0 {
            let eta_t = PI / 2.0 - g.half_angle;
            let a1 = v[0] - wc_x;
            let c1 = v[1] - rn * w[2] + w[0] * c[2] - w[2] * c[0];
            let d1 = v[2] + rn * w[1] - w[0] * c[1] + w[1] * c[0];
            let split = a1.abs().atan2(c1.hypot(d1)).clamp(0.0, eta_t);
            for (lo, hi) in [(0.0, split), (split, eta_t)] {
                let eta_mid = 0.5 * (lo + hi);
                let (se, ce) = eta_mid.sin_cos();
                if hi <= lo || regime(rn * (ce - 1.0), rn * se, ce, se) < 0 {
                    continue;
                }
                gauss::<NG>(lo, hi, &mut |eta, wq| {
                    let (se, ce) = eta.sin_cos();
                    ring(rn * (ce - 1.0), rn * se, ce, se, rn * rn * se * wq);
                });
            }
        }
        // cone, slant u from the tangent circle: a is constant and (C, D) linear in u, so the regime changes
        // where (C0 + C1 u)² + (D0 + D1 u)² = a², a quadratic
        let (x_t, r_t) = g.tangent_point();
        let ell = g.cone_slant_length();
        let cone_at = |u: f64| (x_t - u * ca, r_t + u * sa);
        let mut splits = [0.0, ell, ell, ell];
        let mut n = 1;
        {
            let (_, a, c0, d0) = {
                let (x, rho) = cone_at(0.0);
                coeffs(x, rho, sa, ca)
            };
            let (_, _, cu, du) = {
                let (x, rho) = cone_at(1.0);
                coeffs(x, rho, sa, ca)
            };
            let (c1, d1) = (cu - c0, du - d0);
            let qa = c1 * c1 + d1 * d1;
            let qb = 2.0 * (c0 * c1 + d0 * d1);
            let qc = c0 * c0 + d0 * d0 - a * a;
            if qa > 0.0 {
                let disc = qb * qb - 4.0 * qa * qc;
                if disc > 0.0 {
                    let sq = disc.sqrt();
                    for root in [(-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)] {
                        if root > 0.0 && root < ell {
                            splits[n] = root;
                            n += 1;
                        }
                    }
                }
            }
            splits[..=n].sort_by(|p, q| p.total_cmp(q));
        }
        let mut cone = |u: f64, wq: f64| {
            let (x, rho) = cone_at(u);
            ring(x, rho, sa, ca, rho * wq);
        };
        for i in 0..n {
            let (lo, hi) = (splits[i], splits[i + 1]);
            let (x, rho) = cone_at(0.5 * (lo + hi));
            match regime(x, rho, sa, ca) {
                1 => gauss::<3>(lo, hi, &mut cone),
                0 => gauss::<NG>(lo, hi, &mut cone),
                _ => {}
            }
        }
        // flat base, n = −x̂: a = −(v_x − ω·(c × x̂)) is constant and B = ρ·|ω_⊥|, so the regime changes at
        // ρ = |a|/|ω_⊥|
        let (xb, rb) = (g.x_base(), g.base_radius);
        let w_perp = w[1].hypot(w[2]);
        let a_base = -(v[0] - wc_x);
        let split = if w_perp > 0.0 { (a_base.abs() / w_perp).clamp(0.0, rb) } else { rb };
        let mut base = |r: f64, wq: f64| ring(xb, r, -1.0, 0.0, r * wq);
        for (lo, hi) in [(0.0, split), (split, rb)] {
            if hi <= lo {
                continue;
            }
            match regime(xb, 0.5 * (lo + hi), -1.0, 0.0) {
                1 => gauss::<3>(lo, hi, &mut base),
                0 => gauss::<NG>(lo, hi, &mut base),
                _ => {}
            }
        }
        // moment about c = Σ p × dF − c × F
        let m = sub(&acc.m, &cross(c, &acc.f));
        (acc.f, m)
    }

    /// Dimensionless force coefficients (body axes, per q S) and moment coefficients about `c` (per q S d) for
    /// unit velocity `v_hat` and rate ω̂ = ω/V (rad/m), at C_p,max `cp`.
    #[must_use]
    pub fn coefficients(&self, v_hat: &[f64; 3], w_hat: &[f64; 3], c: &[f64; 3], cp: f64) -> (Vec3<f64>, Vec3<f64>) {
        let (f, m) = self.surface(v_hat, w_hat, c);
        let s_ref = self.geometry.reference_area();
        (scale(&f, cp / s_ref), scale(&m, cp / (s_ref * self.geometry.reference_length())))
    }

    /// C_A, C_N, C_m (about `c`) at total angle of attack α (rad) in the x–z plane, no rotation.
    #[must_use]
    pub fn static_coefficients(&self, alpha: f64, c: &[f64; 3], mach: f64) -> StaticCoefficients {
        let (sa, ca) = alpha.sin_cos();
        let (f, m) = self.coefficients(&[ca, 0.0, sa], &[0.0; 3], c, self.cp_max_at(mach));
        StaticCoefficients { c_a: -f[0], c_n: -f[2], c_m: m[1] }
    }

    /// Slopes at α = 0 (per radian): (C_Nα, C_mα about `c`), by a central difference of ±1e-4 rad.
    #[must_use]
    pub fn slopes(&self, c: &[f64; 3], mach: f64) -> (f64, f64) {
        let h = 1e-4;
        let p = self.static_coefficients(h, c, mach);
        let m = self.static_coefficients(-h, c, mach);
        ((p.c_n - m.c_n) / (2.0 * h), (p.c_m - m.c_m) / (2.0 * h))
    }

    /// C_mq of the Newtonian rotation term about `c` (per radian of q d/(2V)), at α = 0.
    #[must_use]
    pub fn newtonian_cmq(&self, c: &[f64; 3], mach: f64) -> f64 {
        let d = self.geometry.reference_length();
        let qhat = 1e-4; // q d/(2V)
        let w = 2.0 * qhat / d;
        let cp = self.cp_max_at(mach);
        let (_, mp) = self.coefficients(&[1.0, 0.0, 0.0], &[0.0, w, 0.0], c, cp);
        let (_, mm) = self.coefficients(&[1.0, 0.0, 0.0], &[0.0, -w, 0.0], c, cp);
        (mp[1] - mm[1]) / (2.0 * qhat)
    }
}

/// (α_t, φ_α) of the air-relative CG velocity in body axes: the total angle of attack between x_b and v_b,
/// and the wind-plane angle about x_b from +z_b toward +y_b, so v̂_b = (cos α_t, sin α_t sin φ_α, sin α_t cos φ_α).
#[must_use]
pub fn total_angle_of_attack(v_b: &[f64; 3]) -> (f64, f64) {
    let vp = v_b[1].hypot(v_b[2]);
    (vp.atan2(v_b[0]), v_b[1].atan2(v_b[2]))
}
