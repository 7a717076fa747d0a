//! Mass properties of rigid bodies: mass, centre of gravity and inertia tensor about the CG, in body axes.
//!
//! Convention: all parts of one body are expressed in the same body frame b (SI: kg, m, kg·m²). The inertia
//! tensor is seed 001's M = ∫((xᵀx)I − xxᵀ)ρ dx ("The Moment of Inertia Matrix"), with x measured from the CG
//! (products of inertia enter with a minus sign). Moving a tensor from the CG to a point at offset d uses the
//! parallel-axis theorem J_O = J_cg + m(|d|²I − d dᵀ) (Goldstein, Classical Mechanics, 3rd ed., eq. 5.20).
//!
//! Primitives are built in their own local frame with the symmetry axis along +z; place them in the body with
//! [`MassProperties::placed`].

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use quatdyn_rot::vector::{self, cross, dot, identity3, mat_add, mat_scale, transpose, Mat3, Vec3};
use quatdyn_rot::UnitQuaternion;

use crate::error::{check_finite, DynError};

/// Relative tolerance for the symmetry check and positive semi-definiteness (the triangle inequality is the
/// core's `eom::is_physical`, to 1e-9 of the trace).
const REL_TOL: f64 = 1e-9;

/// Mass, CG and inertia about the CG of a rigid body, all in one body frame b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    mass: f64,
    cg_b: Vec3<f64>,
    inertia_cg_b: Mat3<f64>,
}

/// Principal moments (ascending) and the rotation q_bp from the principal frame p to the body frame b:
/// J_b = R(q_bp)·diag(moments)·R(q_bp)ᵀ, column k of R(q_bp) is principal axis k in body axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrincipalAxes {
    pub moments: [f64; 3],
    pub q_bp: UnitQuaternion<f64>,
}

/// |d|²I − d dᵀ: the inertia of a unit point mass at d about the origin (seed 001's integrand).
#[must_use]
pub fn point_inertia(d: &[f64; 3]) -> Mat3<f64> {
    let d2 = dot(d, d);
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            *e = if i == j { d2 } else { 0.0 } - d[i] * d[j];
        }
    }
    quatdyn_rot::Mat3(m)
}

/// Symmetric, positive semi-definite, triangle inequality. Returns the symmetrized tensor.
fn validate_inertia(j: &[[f64; 3]; 3]) -> Result<Mat3<f64>, DynError> {
    check_finite("inertia tensor", j.as_flattened())?;
    let scale = j.as_flattened().iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let asym =
        (0..3).flat_map(|i| (0..3).map(move |k| (i, k))).fold(0.0f64, |a, (i, k)| a.max((j[i][k] - j[k][i]).abs()));
    if asym > REL_TOL * scale.max(f64::MIN_POSITIVE) {
        return Err(DynError::NotSymmetric(asym / scale));
    }
    let sym = mat_scale(&mat_add(j, &transpose(j)), 0.5);
    let mut ev: Vec<f64> = SymmetricEigen::new(Matrix3::from(sym)).eigenvalues.iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    let tol = REL_TOL * scale;
    if ev[0] < -tol {
        return Err(DynError::NotPositiveDefinite(ev[0]));
    }
    // the core's rule (tr(J)/2·I − J ⪰ 0, by Sylvester), which the C ABI and the attitude step apply too
    if !quatdyn_rot::eom::is_physical(&sym) {
        return Err(DynError::TriangleInequality([ev[0], ev[1], ev[2]]));
    }
    Ok(sym)
}

impl MassProperties {
    /// Validated mass properties: mass > 0; the inertia about the CG symmetric (to 1e-9 relative; it is then
    /// symmetrized), positive semi-definite and satisfying the triangle inequality of its principal moments.
    pub fn new(mass: f64, cg_b: impl Into<Vec3<f64>>, inertia_cg_b: impl Into<Mat3<f64>>) -> Result<Self, DynError> {
        let inertia_cg_b: Mat3<f64> = inertia_cg_b.into();
        let cg_b: Vec3<f64> = cg_b.into();
        check_finite("mass", [mass])?;
        check_finite("centre of gravity", cg_b)?;
        if mass <= 0.0 {
            return Err(DynError::NonPositiveMass(mass));
        }
        let inertia_cg_b = validate_inertia(&inertia_cg_b)?;
        Ok(Self { mass, cg_b, inertia_cg_b })
    }

    /// Seed 001's inertia integral for discrete mass elements (mᵢ, xᵢ): m = Σmᵢ, CG = Σmᵢxᵢ/m and
    /// M = Σ((xᵢᵀxᵢ)I − xᵢxᵢᵀ)mᵢ with xᵢ measured from the CG. Use it with quadrature or Monte Carlo samples
    /// (mᵢ = ρ(xᵢ)·ΔVᵢ) of any density to check a closed form. Negative element masses are allowed (cut-outs)
    /// as long as the total is a valid body.
    pub fn from_mass_elements(elements: &[(f64, [f64; 3])]) -> Result<Self, DynError> {
        let mut m = 0.0;
        let mut first = [0.0; 3];
        for (mi, x) in elements {
            check_finite("mass element", [*mi, x[0], x[1], x[2]])?;
            m += mi;
            first = *vector::add(&first, &vector::scale(x, *mi));
        }
        if m <= 0.0 {
            return Err(DynError::NonPositiveMass(m));
        }
        let cg = vector::scale(&first, 1.0 / m);
        let mut j = [[0.0; 3]; 3];
        for (mi, x) in elements {
            j = *mat_add(&j, &mat_scale(&point_inertia(&vector::sub(x, &cg)), *mi));
        }
        Self::new(m, cg, j)
    }

    #[must_use]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Centre of gravity in body axes (m).
    #[must_use]
    pub fn cg_b(&self) -> Vec3<f64> {
        self.cg_b
    }

    /// Inertia tensor about the CG in body axes (kg·m²).
    #[must_use]
    pub fn inertia_cg_b(&self) -> Mat3<f64> {
        self.inertia_cg_b
    }

    /// Inertia about an arbitrary point `p_b` of the body frame (parallel-axis theorem).
    #[must_use]
    pub fn inertia_about_b(&self, p_b: &[f64; 3]) -> Mat3<f64> {
        let d = vector::sub(&self.cg_b, p_b);
        mat_add(&self.inertia_cg_b, &mat_scale(&point_inertia(&d), self.mass))
    }

    /// The same body expressed in another frame a, where q_ab rotates b-vectors into a (v_a = q_ab v_b q_ab*)
    /// and `origin_a` is the position of b's origin in a: CG_a = R·CG_b + origin_a, J_a = R·J_b·Rᵀ.
    /// Primitives are placed in a body this way.
    #[must_use]
    pub fn placed(&self, q_ab: &UnitQuaternion<f64>, origin_a: impl Into<Vec3<f64>>) -> Self {
        let origin_a: Vec3<f64> = origin_a.into();
        let r = q_ab.to_matrix();
        // R·J·Rᵀ is symmetric in exact arithmetic only (1e-17 apart in f64): symmetrized so that the result is
        // the fixed point `new` keeps (a pickled copy is then bit-identical)
        let j = r * self.inertia_cg_b * r.transpose();
        Self {
            mass: self.mass,
            cg_b: q_ab.rotate_vector(self.cg_b) + origin_a,
            inertia_cg_b: (j + j.transpose()) * 0.5,
        }
    }

    /// Shifted by `offset` (same axes).
    #[must_use]
    pub fn translated(&self, offset: impl Into<Vec3<f64>>) -> Self {
        let offset: Vec3<f64> = offset.into();
        Self { cg_b: vector::add(&self.cg_b, &offset), ..*self }
    }

    /// Sum over parts with the parallel-axis theorem: m = Σmᵢ, c = Σmᵢcᵢ/m, J = Σ(Jᵢ + mᵢ(|dᵢ|²I − dᵢdᵢᵀ)),
    /// dᵢ = cᵢ − c.
    #[must_use]
    pub fn combine(&self, other: &Self) -> Self {
        let m = self.mass + other.mass;
        let c = vector::scale(
            &vector::add(&vector::scale(&self.cg_b, self.mass), &vector::scale(&other.cg_b, other.mass)),
            1.0 / m,
        );
        Self { mass: m, cg_b: c, inertia_cg_b: mat_add(&self.inertia_about_b(&c), &other.inertia_about_b(&c)) }
    }

    /// Sum of several parts (see [`combine`](Self::combine)); errors on an empty list.
    pub fn sum(parts: &[Self]) -> Result<Self, DynError> {
        let (first, rest) = parts.split_first().ok_or(DynError::BadParameter("no parts to combine"))?;
        Ok(rest.iter().fold(*first, |acc, p| acc.combine(p)))
    }

    /// Removes a cut-out (negative mass): the result is validated, so a hole heavier than its parent, or one that
    /// leaves a non-physical tensor, is an error.
    pub fn subtract(&self, cutout: &Self) -> Result<Self, DynError> {
        let m = self.mass - cutout.mass;
        if m <= 0.0 {
            return Err(DynError::NonPositiveMass(m));
        }
        let c = vector::scale(
            &vector::sub(&vector::scale(&self.cg_b, self.mass), &vector::scale(&cutout.cg_b, cutout.mass)),
            1.0 / m,
        );
        let j = mat_add(&self.inertia_about_b(&c), &mat_scale(&cutout.inertia_about_b(&c), -1.0));
        Self::new(m, c, j)
    }

    /// Principal moments and axes with the default degeneracy tolerance (1e-9 of the largest moment).
    #[must_use]
    pub fn principal_axes(&self) -> PrincipalAxes {
        principal_axes(&self.inertia_cg_b, 1e-9)
    }
}

/// Principal moments (ascending) and axes of a symmetric tensor, as a right-handed rotation q_bp.
///
/// Deterministic in every case: moments within `rel_tol`·max of each other are a degenerate pair (or triple).
/// - distinct: each axis's largest-magnitude component is made positive for axes 1 and 2; axis 3 = axis 1 × axis 2;
/// - axisymmetric pair: the distinct axis as above; the first axis of the pair is the body basis vector least
///   aligned with the distinct axis, projected into the pair's plane; the last completes a right-handed set;
/// - all equal (sphere-like): q_bp = identity.
#[must_use]
pub fn principal_axes(j: &[[f64; 3]; 3], rel_tol: f64) -> PrincipalAxes {
    let eig = SymmetricEigen::new(Matrix3::from(Mat3(*j)));
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let moments = idx.map(|i| eig.eigenvalues[i]);
    let col = |i: usize| -> Vec3<f64> {
        let v: Vector3<f64> = eig.eigenvectors.column(i).into();
        let v = [v[0], v[1], v[2]];
        let k = (0..3).max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()).then(b.cmp(&a))).unwrap_or(0);
        if v[k] < 0.0 {
            vector::scale(&v, -1.0)
        } else {
            quatdyn_rot::Vec3(v)
        }
    };
    let tol = rel_tol * moments[2].abs().max(f64::MIN_POSITIVE);
    let eq01 = (moments[1] - moments[0]).abs() <= tol;
    let eq12 = (moments[2] - moments[1]).abs() <= tol;
    let axes: [Vec3<f64>; 3] = match (eq01, eq12) {
        (true, true) => identity3().map(Vec3),
        (false, false) => {
            let a1 = col(idx[0]);
            let a2 = col(idx[1]);
            [a1, a2, cross(&a1, &a2)]
        }
        (true, false) => {
            let d = col(idx[2]);
            let p = pair_axis(&d);
            [p, cross(&d, &p), d]
        }
        (false, true) => {
            let d = col(idx[0]);
            let p = pair_axis(&d);
            [d, p, cross(&d, &p)]
        }
    };
    let moments = if eq01 && eq12 {
        let mean = (moments[0] + moments[1] + moments[2]) / 3.0;
        [mean; 3]
    } else {
        moments
    };
    // columns of R_bp are the principal axes in body axes
    let r_bp = transpose(&axes.map(|a| a.0));
    PrincipalAxes { moments, q_bp: UnitQuaternion::from_matrix_unchecked(&r_bp).canonical() }
}

/// The body basis vector least aligned with unit `d` (lowest index on ties), projected ⟂ d and normalized.
fn pair_axis(d: &[f64; 3]) -> Vec3<f64> {
    let k = (0..3).min_by(|&a, &b| d[a].abs().total_cmp(&d[b].abs()).then(a.cmp(&b))).unwrap_or(0);
    let mut e = [0.0; 3];
    e[k] = 1.0;
    let p = vector::sub(&e, &vector::scale(d, d[k]));
    vector::scale(&p, 1.0 / vector::norm(&p))
}

fn positive(what: &'static str, x: f64) -> Result<(), DynError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(DynError::BadParameter(what))
    }
}

fn diag(a: f64, b: f64, c: f64) -> Mat3<f64> {
    quatdyn_rot::Mat3([[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]])
}

fn axisymmetric(mass: f64, z_cg: f64, transverse: f64, axial: f64) -> Result<MassProperties, DynError> {
    MassProperties::new(mass, [0.0, 0.0, z_cg], diag(transverse, transverse, axial))
}

/// Closed-form primitives. Sources: Meriam & Kraige, *Engineering Mechanics: Dynamics*, 7th ed., Table D/4
/// ("Properties of homogeneous solids"), unless stated. Local frame: symmetry axis +z.
impl MassProperties {
    /// A point mass at `position` (zero inertia about its own CG).
    pub fn point_mass(mass: f64, position: impl Into<Vec3<f64>>) -> Result<Self, DynError> {
        let position: Vec3<f64> = position.into();
        Self::new(mass, position, [[0.0; 3]; 3])
    }

    /// A point mass that also carries its own inertia about its CG (e.g. a warhead modelled as a lump).
    pub fn lumped(
        mass: f64,
        position: impl Into<Vec3<f64>>,
        inertia_cg: impl Into<Mat3<f64>>,
    ) -> Result<Self, DynError> {
        let inertia_cg: Mat3<f64> = inertia_cg.into();
        let position: Vec3<f64> = position.into();
        Self::new(mass, position, inertia_cg)
    }

    /// Solid sphere of radius r centred at the origin: I = (2/5)·m·r².
    pub fn solid_sphere(mass: f64, radius: f64) -> Result<Self, DynError> {
        positive("radius must be positive", radius)?;
        let i = 0.4 * mass * radius * radius;
        Self::new(mass, [0.0; 3], diag(i, i, i))
    }

    /// Thin spherical shell of radius r centred at the origin: I = (2/3)·m·r².
    pub fn spherical_shell(mass: f64, radius: f64) -> Result<Self, DynError> {
        positive("radius must be positive", radius)?;
        let i = 2.0 / 3.0 * mass * radius * radius;
        Self::new(mass, [0.0; 3], diag(i, i, i))
    }

    /// Solid cylinder of radius r and length h centred at the origin: I_zz = m r²/2, I_xx = m(3r² + h²)/12.
    pub fn solid_cylinder(mass: f64, radius: f64, length: f64) -> Result<Self, DynError> {
        positive("radius must be positive", radius)?;
        positive("length must be positive", length)?;
        let r2 = radius * radius;
        axisymmetric(mass, 0.0, mass * (3.0 * r2 + length * length) / 12.0, 0.5 * mass * r2)
    }

    /// Thin circular disk of radius r in the xy-plane at the origin: I_zz = m r²/2, I_xx = m r²/4.
    pub fn thin_disk(mass: f64, radius: f64) -> Result<Self, DynError> {
        positive("radius must be positive", radius)?;
        let r2 = radius * radius;
        axisymmetric(mass, 0.0, 0.25 * mass * r2, 0.5 * mass * r2)
    }

    /// Solid right circular cone, apex at the origin, base (radius r) at z = h: CG at z = 3h/4,
    /// I_zz = (3/10) m r², I_xx about the CG = (3/20) m r² + (3/80) m h².
    pub fn solid_cone(mass: f64, base_radius: f64, height: f64) -> Result<Self, DynError> {
        positive("base radius must be positive", base_radius)?;
        positive("height must be positive", height)?;
        let (r2, h2) = (base_radius * base_radius, height * height);
        axisymmetric(mass, 0.75 * height, mass * (0.15 * r2 + 0.0375 * h2), 0.3 * mass * r2)
    }

    /// Thin conical shell without base, apex at the origin, base rim (radius r) at z = h: CG at z = 2h/3,
    /// I_zz = m r²/2, I_xx about the CG = m r²/4 + m h²/18 (Meriam & Kraige Table D/4, "conical shell").
    pub fn conical_shell(mass: f64, base_radius: f64, height: f64) -> Result<Self, DynError> {
        positive("base radius must be positive", base_radius)?;
        positive("height must be positive", height)?;
        let (r2, h2) = (base_radius * base_radius, height * height);
        axisymmetric(mass, 2.0 * height / 3.0, mass * (0.25 * r2 + h2 / 18.0), 0.5 * mass * r2)
    }

    /// Thin conical frustum shell: the conical surface of half-angle α between slant distances s1 < s2 from
    /// the (virtual) apex at the origin, axis +z. Mass-specified form of [`conical_shell_patch`](Self::conical_shell_patch)
    /// over the full azimuth.
    pub fn conical_frustum_shell(mass: f64, half_angle: f64, s1: f64, s2: f64) -> Result<Self, DynError> {
        positive("mass must be positive", mass)?;
        let unit = Self::conical_shell_patch(1.0, half_angle, s1, s2, 0.0, 2.0 * core::f64::consts::PI)?;
        let sigma = mass / unit.mass;
        Self::conical_shell_patch(sigma, half_angle, s1, s2, 0.0, 2.0 * core::f64::consts::PI)
    }

    /// A patch of a thin conical shell with areal density σ (kg/m²): half-angle α, slant distance s ∈ [s1, s2]
    /// from the apex (origin), azimuth φ ∈ [φ1, φ2] measured from +x towards +y about the +z axis.
    ///
    /// Direct integration over p(s, φ) = s(sin α cos φ, sin α sin φ, cos α), dA = s sin α ds dφ:
    /// m = σ sin α Δφ (s2² − s1²)/2; first moments σ sin α (s2³ − s1³)/3 · (sin α ΔS, sin α ΔC, cos α Δφ)
    /// with ΔS = sin φ2 − sin φ1, ΔC = cos φ1 − cos φ2; second moments σ sin α (s2⁴ − s1⁴)/4 times
    /// sin²α ∫cos²φ, sin²α ∫sin²φ, sin²α ∫sin φ cos φ, sin α cos α ΔS, sin α cos α ΔC, cos²α Δφ.
    /// This is the radar-fuze window of the re-entry study; over the full azimuth it is the frustum shell.
    pub fn conical_shell_patch(
        areal_density: f64,
        half_angle: f64,
        s1: f64,
        s2: f64,
        phi1: f64,
        phi2: f64,
    ) -> Result<Self, DynError> {
        Self::conical_shell_patch_tapered(areal_density, areal_density, half_angle, s1, s2, phi1, phi2)
    }

    /// [`conical_shell_patch`](Self::conical_shell_patch) with an areal density that varies linearly along the
    /// slant, σ(s) = σ1 + (σ2 − σ1)(s − s1)/(s2 − s1) — a heat shield thicker at the nose than at the base.
    /// The slant moments become μ_k = ∫ σ(s) s^k ds (k = 1, 2, 3) in place of σ(s2^(k+1) − s1^(k+1))/(k+1).
    pub fn conical_shell_patch_tapered(
        sigma1: f64,
        sigma2: f64,
        half_angle: f64,
        s1: f64,
        s2: f64,
        phi1: f64,
        phi2: f64,
    ) -> Result<Self, DynError> {
        check_finite("conical patch parameters", [sigma1, sigma2, half_angle, s1, s2, phi1, phi2])?;
        positive("areal density must be positive", sigma1)?;
        positive("areal density must be positive", sigma2)?;
        if !(half_angle > 0.0 && half_angle < core::f64::consts::FRAC_PI_2) {
            return Err(DynError::BadParameter("cone half-angle must be in (0, 90°)"));
        }
        if !(s1 >= 0.0 && s2 > s1) {
            return Err(DynError::BadParameter("slant range must satisfy 0 <= s1 < s2"));
        }
        let dphi = phi2 - phi1;
        if !(dphi > 0.0 && dphi <= 2.0 * core::f64::consts::PI * (1.0 + 1e-12)) {
            return Err(DynError::BadParameter("azimuth span must satisfy 0 < phi2 - phi1 <= 2π"));
        }
        let (sa, ca) = half_angle.sin_cos();
        // σ(s) = a + b·s
        let b = (sigma2 - sigma1) / (s2 - s1);
        let a = sigma1 - b * s1;
        let mu = |k: i32| {
            a * (s2.powi(k + 1) - s1.powi(k + 1)) / (k + 1) as f64
                + b * (s2.powi(k + 2) - s1.powi(k + 2)) / (k + 2) as f64
        };
        let mass = sa * dphi * mu(1);
        let m3 = sa * mu(2);
        let m4 = sa * mu(3);
        let ds = phi2.sin() - phi1.sin();
        let dc = phi1.cos() - phi2.cos();
        let d2 = ((2.0 * phi2).sin() - (2.0 * phi1).sin()) / 4.0;
        let cc = dphi / 2.0 + d2;
        let ss = dphi / 2.0 - d2;
        let sc = (phi2.sin().powi(2) - phi1.sin().powi(2)) / 2.0;
        let first = [m3 * sa * ds, m3 * sa * dc, m3 * ca * dphi];
        let cg = vector::scale(&first, 1.0 / mass);
        let s_origin = [
            [m4 * sa * sa * cc, m4 * sa * sa * sc, m4 * sa * ca * ds],
            [m4 * sa * sa * sc, m4 * sa * sa * ss, m4 * sa * ca * dc],
            [m4 * sa * ca * ds, m4 * sa * ca * dc, m4 * ca * ca * dphi],
        ];
        // J_O = tr(S)·I − S; then back to the CG: J_cg = J_O − m(|c|²I − ccᵀ)
        let tr = s_origin[0][0] + s_origin[1][1] + s_origin[2][2];
        let j_o = mat_add(&mat_scale(&identity3(), tr), &mat_scale(&s_origin, -1.0));
        let j_cg = mat_add(&j_o, &mat_scale(&point_inertia(&cg), -mass));
        Self::new(mass, cg, j_cg)
    }

    /// A zone of a thin spherical shell with areal density σ: radius r centred at the origin, polar angle
    /// θ ∈ [θ1, θ2] from +z (θ1 = 0 is a cap around +z). By Archimedes' hat-box theorem the zone's area is
    /// 2πr²(cos θ1 − cos θ2) and its mass spreads uniformly along z; the second moments follow from
    /// ∫z² dA = 2πr⁴(c1³ − c2³)/3 and ∫x² dA = ∫y² dA = ½(r²·A − ∫z² dA). Used for sphere-cone nose caps.
    pub fn spherical_shell_zone(areal_density: f64, radius: f64, theta1: f64, theta2: f64) -> Result<Self, DynError> {
        check_finite("spherical zone parameters", [areal_density, radius, theta1, theta2])?;
        positive("areal density must be positive", areal_density)?;
        positive("radius must be positive", radius)?;
        if !(theta1 >= 0.0 && theta2 > theta1 && theta2 <= core::f64::consts::PI) {
            return Err(DynError::BadParameter("polar angles must satisfy 0 <= theta1 < theta2 <= π"));
        }
        let (c1, c2) = (theta1.cos(), theta2.cos());
        let tau = 2.0 * core::f64::consts::PI;
        let r2 = radius * radius;
        let mass = areal_density * tau * r2 * (c1 - c2);
        let z_cg = radius * (c1 + c2) / 2.0;
        let zz = areal_density * tau * r2 * r2 * (c1.powi(3) - c2.powi(3)) / 3.0;
        let xx = 0.5 * (r2 * mass - zz);
        let j_o = diag(xx + zz, xx + zz, 2.0 * xx);
        let j_cg = mat_add(&j_o, &mat_scale(&point_inertia(&[0.0, 0.0, z_cg]), -mass));
        Self::new(mass, [0.0, 0.0, z_cg], j_cg)
    }
}
