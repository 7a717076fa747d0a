//! Wahba's problem: the attitude R_bn minimizing L = ½ Σ wᵢ |bᵢ − R_bn rᵢ|² over unit vector pairs (body bᵢ,
//! reference rᵢ), returned as q_nb (conventions in [`crate::attitude`]), with the covariance of the body-axes
//! error δθ_b and the loss L. With wᵢ = 1/σᵢ², 2L is χ²-distributed with 2n − 3 degrees of freedom.
//!
//! Solvers (Markley & Crassidis 2014, *Fundamentals of Spacecraft Attitude Determination and Control*, §5.3–5.5):
//! - TRIAD (Black 1964), the more accurate vector as the primary; covariance of Shuster & Oh 1981 (derived
//!   from the perturbed triads, in the primary's frame).
//! - Davenport's q-method: the eigenvector of K's largest eigenvalue.
//! - QUEST (Shuster & Oh 1981): Newton on K's characteristic polynomial from λ₀ = Σaᵢ = 1, the quaternion from
//!   the adjoint of (λ + σ)I − S, and the method of sequential rotations when the rotation is near 180°.
//! - FOAM (Markley 1993): Newton on the polynomial in ‖B‖_F, det B, ‖adj B‖_F; the matrix in closed form.
//! - SVD (Markley 1988): R_bn = U diag(1, 1, det U·det V) Vᵀ with B = U Σ Vᵀ (quatdyn-rot's aligner).
//!
//! B = Σ aᵢ bᵢ rᵢᵀ with aᵢ = wᵢ/Σw (the attitude profile matrix; R_bn maximizes tr(R_bn Bᵀ)). Covariance for all
//! but TRIAD: the inverse Fisher information P = (Σ wᵢ (I − bᵢbᵢᵀ))⁻¹ (Shuster 1989, "Maximum likelihood
//! estimation of spacecraft attitude"). One vector, or vectors all parallel, leave the rotation about them free:
//! that is an error ([`EstError::Degenerate`]), never a silent answer.

use nalgebra::{Matrix3, Matrix4, SymmetricEigen, Vector3};
use quatdyn_rot::display::G;
use quatdyn_rot::{Quaternion, UnitQuaternion};

use crate::error::EstError;

/// Which solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solver {
    Triad,
    Davenport,
    Quest,
    Foam,
    Svd,
}

impl Solver {
    #[must_use]
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "triad" => Some(Solver::Triad),
            "davenport" | "q-method" | "qmethod" => Some(Solver::Davenport),
            "quest" => Some(Solver::Quest),
            "foam" => Some(Solver::Foam),
            "svd" => Some(Solver::Svd),
            _ => None,
        }
    }
}

/// A solution of Wahba's problem.
#[derive(Clone, Debug)]
pub struct Solution {
    /// Body → reference (v_n = q_nb ⊗ v_b ⊗ q_nb*).
    pub q_nb: UnitQuaternion<f64>,
    /// Covariance of δθ_b (rad²), row-major.
    pub covariance: [[f64; 3]; 3],
    /// L = ½ Σ wᵢ |bᵢ − R_bn rᵢ|² at the solution (dimensionless with wᵢ = 1/σᵢ²).
    pub loss: f64,
}

/// |v| must be 1 within this (f64 measurements normalized by the caller).
pub const UNIT_TOL: f64 = 1e-6;
/// Vectors whose Fisher information has λ_min/λ_max below this are parallel (sin θ below ≈ 1e-6 for a pair).
pub const PARALLEL_TOL: f64 = 1e-12;
/// QUEST keeps its unrotated solution when |q_w| ≥ this and |(x, γ)| > QUEST_NOISE; else sequential rotations.
const QUEST_ACCEPT: f64 = 0.5;
const QUEST_NOISE: f64 = 1e-3;

struct Problem {
    body: Vec<Vector3<f64>>,
    reference: Vec<Vector3<f64>>,
    weights: Vec<f64>,
    /// Σ aᵢ bᵢ rᵢᵀ, aᵢ = wᵢ/Σw.
    b: Matrix3<f64>,
    /// Σ wᵢ (I − bᵢbᵢᵀ).
    fisher: Matrix3<f64>,
}

fn unit(v: &[f64; 3], what: &'static str, i: usize) -> Result<Vector3<f64>, EstError> {
    let v = Vector3::from(*v);
    if !v.iter().all(|x| x.is_finite()) {
        return Err(EstError::Value(format!("{what} vector {i} contains NaN or infinity")));
    }
    let n = v.norm();
    if (n - 1.0).abs() > UNIT_TOL {
        return Err(EstError::Value(format!(
            "{what} vector {i} has norm {}; unit vectors expected (normalize them)",
            G(n)
        )));
    }
    Ok(v)
}

impl Problem {
    fn new(body: &[[f64; 3]], reference: &[[f64; 3]], weights: &[f64]) -> Result<Self, EstError> {
        let n = body.len();
        if reference.len() != n || weights.len() != n {
            return Err(EstError::Shape(format!(
                "{n} body vectors, {} reference vectors and {} weights: the counts must match",
                reference.len(),
                weights.len()
            )));
        }
        if n < 2 {
            return Err(EstError::Degenerate(if n == 0 {
                "no vector pairs: Wahba's problem needs at least two"
            } else {
                "one vector pair leaves the rotation about it undetermined: give at least two"
            }));
        }
        let mut p = Problem {
            body: Vec::with_capacity(n),
            reference: Vec::with_capacity(n),
            weights: weights.to_vec(),
            b: Matrix3::zeros(),
            fisher: Matrix3::zeros(),
        };
        let total: f64 = weights.iter().sum();
        for i in 0..n {
            let w = weights[i];
            if !(w.is_finite() && w > 0.0) {
                return Err(EstError::Value(format!(
                    "weight {i} is {}; weights must be positive and finite (1/σ²)",
                    G(w)
                )));
            }
            let (b, r) = (unit(&body[i], "body", i)?, unit(&reference[i], "reference", i)?);
            p.b += (w / total) * b * r.transpose();
            p.fisher += w * (Matrix3::identity() - b * b.transpose());
            p.body.push(b);
            p.reference.push(r);
        }
        if !total.is_finite() {
            return Err(EstError::Overflow("the sum of the weights"));
        }
        let eig = SymmetricEigen::new(p.fisher).eigenvalues;
        if eig.min() <= PARALLEL_TOL * eig.max() {
            return Err(EstError::Degenerate("the vectors are parallel: the rotation about them is undetermined"));
        }
        Ok(p)
    }

    /// The inverse Fisher information (Shuster 1989).
    fn covariance(&self) -> Matrix3<f64> {
        let p = self.fisher.try_inverse().unwrap_or_else(|| Matrix3::from_element(f64::NAN));
        0.5 * (p + p.transpose())
    }

    fn loss(&self, r_bn: &Matrix3<f64>) -> f64 {
        let mut l = 0.0;
        for i in 0..self.body.len() {
            l += 0.5 * self.weights[i] * (self.body[i] - r_bn * self.reference[i]).norm_squared();
        }
        l
    }

    /// z = Σ aᵢ bᵢ × rᵢ from B's antisymmetric part.
    fn z(&self) -> Vector3<f64> {
        let b = &self.b;
        Vector3::new(b[(1, 2)] - b[(2, 1)], b[(2, 0)] - b[(0, 2)], b[(0, 1)] - b[(1, 0)])
    }

    /// Davenport's K = [[S − σI, z], [zᵀ, σ]] in the (x, y, z, w) order (Markley & Crassidis eq. 5.17).
    fn k_matrix(&self) -> Matrix4<f64> {
        let s = self.b + self.b.transpose();
        let sigma = self.b.trace();
        let z = self.z();
        let mut k = Matrix4::zeros();
        k.fixed_view_mut::<3, 3>(0, 0).copy_from(&(s - sigma * Matrix3::identity()));
        k.fixed_view_mut::<3, 1>(0, 3).copy_from(&z);
        k.fixed_view_mut::<1, 3>(3, 0).copy_from(&z.transpose());
        k[(3, 3)] = sigma;
        k
    }
}

fn mat(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    [[m[(0, 0)], m[(0, 1)], m[(0, 2)]], [m[(1, 0)], m[(1, 1)], m[(1, 2)]], [m[(2, 0)], m[(2, 1)], m[(2, 2)]]]
}

/// R_bn of q_nb: (R_nb)ᵀ.
fn r_bn(q_nb: &UnitQuaternion<f64>) -> Matrix3<f64> {
    Matrix3::from(q_nb.to_matrix().transpose())
}

/// q_nb from Shuster's quaternion (vector x, scalar w) of A = R_bn: with the Hamilton product the components are
/// the same, since R_bn = (w² − |x|²)I + 2xxᵀ − 2w[x×] is both (Markley & Crassidis eq. 2.125).
fn q_nb_of(x: &Vector3<f64>, w: f64) -> Result<UnitQuaternion<f64>, EstError> {
    UnitQuaternion::new_normalize(Quaternion::new(w, x[0], x[1], x[2]))
        .map(UnitQuaternion::canonical)
        .map_err(|_| EstError::Degenerate("the solver found no rotation (eigenvalues coincide)"))
}

fn q_nb_from_r_bn(a: &Matrix3<f64>) -> Result<UnitQuaternion<f64>, EstError> {
    let r_nb =
        [[a[(0, 0)], a[(1, 0)], a[(2, 0)]], [a[(0, 1)], a[(1, 1)], a[(2, 1)]], [a[(0, 2)], a[(1, 2)], a[(2, 2)]]];
    UnitQuaternion::from_matrix_nearest(&r_nb)
        .map(UnitQuaternion::canonical)
        .map_err(|_| EstError::Degenerate("the solver's matrix is not a rotation"))
}

/// Solves Wahba's problem with `solver`. `weights` are 1/σᵢ² (rad⁻²). Errors: mismatched counts, non-unit or
/// non-finite vectors, weights ≤ 0 or non-finite, fewer than two pairs, parallel vectors; TRIAD takes exactly
/// two pairs.
///
/// ```
/// use quatdyn_est::attitude::wahba::{solve, Solver};
/// // 90° about z: body x is reference y (v_n = q_nb ⊗ v_b ⊗ q_nb*, so r = R_nb·b)
/// let body = [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
/// let reference = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
/// let s = solve(Solver::Quest, &body, &reference, &[1e6, 1e6]).unwrap();
/// let [w, x, y, z] = s.q_nb.to_array();
/// let h = 0.5_f64.sqrt();
/// assert!((w - h).abs() < 1e-12 && x.abs() < 1e-12 && y.abs() < 1e-12 && (z - h).abs() < 1e-12);
/// ```
pub fn solve(solver: Solver, body: &[[f64; 3]], reference: &[[f64; 3]], weights: &[f64]) -> Result<Solution, EstError> {
    let p = Problem::new(body, reference, weights)?;
    let (q_nb, cov) = match solver {
        Solver::Triad => triad(&p)?,
        Solver::Davenport => (davenport(&p)?, p.covariance()),
        Solver::Quest => (quest(&p)?, p.covariance()),
        Solver::Foam => (foam(&p)?, p.covariance()),
        Solver::Svd => (svd(&p)?, p.covariance()),
    };
    let loss = p.loss(&r_bn(&q_nb));
    Ok(Solution { q_nb, covariance: mat(&cov), loss })
}

/// TRIAD with the larger weight's pair as the primary. Covariance (Shuster & Oh 1981), in the body triad
/// e₁ = b₁, e₃ = b₁ × b₂ / s, e₂ = e₃ × e₁ with c = b₁·b₂, s = |b₁ × b₂|: the primary's noise tilts the frame
/// about e₂ and e₃ (σ₁²), and the rotation about e₁ is (δb₂·e₃ − c·δb₁·e₃)/s, so
/// P = σ₁² I + ((σ₂² + c²σ₁²)/s² − σ₁²) e₁e₁ᵀ + (c σ₁²/s)(e₁e₂ᵀ + e₂e₁ᵀ).
fn triad(p: &Problem) -> Result<(UnitQuaternion<f64>, Matrix3<f64>), EstError> {
    if p.body.len() != 2 {
        return Err(EstError::Shape(format!(
            "TRIAD takes exactly two vector pairs, got {}; use quest, davenport, foam or svd for more",
            p.body.len()
        )));
    }
    let (i1, i2) = if p.weights[0] >= p.weights[1] { (0, 1) } else { (1, 0) };
    let triad_of = |a: &Vector3<f64>, b: &Vector3<f64>| {
        let t2 = a.cross(b).normalize();
        Matrix3::from_columns(&[*a, t2, a.cross(&t2)])
    };
    let (b1, b2) = (p.body[i1], p.body[i2]);
    let mb = triad_of(&b1, &b2);
    let mr = triad_of(&p.reference[i1], &p.reference[i2]);
    let a = mb * mr.transpose();
    let (s1, s2) = (1.0 / p.weights[i1], 1.0 / p.weights[i2]);
    let (c, s) = (b1.dot(&b2), b1.cross(&b2).norm());
    let e1 = b1;
    let e2 = (b2 - c * b1) / s;
    let cov = s1 * Matrix3::identity()
        + ((s2 + c * c * s1) / (s * s) - s1) * e1 * e1.transpose()
        + (c * s1 / s) * (e1 * e2.transpose() + e2 * e1.transpose());
    Ok((q_nb_from_r_bn(&a)?, cov))
}

fn davenport(p: &Problem) -> Result<UnitQuaternion<f64>, EstError> {
    let eig = SymmetricEigen::new(p.k_matrix());
    let best = eig.eigenvalues.imax();
    let v = eig.eigenvectors.column(best);
    q_nb_of(&Vector3::new(v[0], v[1], v[2]), v[3])
}

/// The largest root of a quartic by Newton's method from λ₀ = Σaᵢ = 1 (it lies within the loss of 1, so the
/// start is above or close to it); `f` returns (value, derivative).
fn newton_from_one(f: impl Fn(f64) -> (f64, f64)) -> f64 {
    let mut lambda = 1.0_f64;
    for _ in 0..50 {
        let (v, dv) = f(lambda);
        if dv == 0.0 {
            break;
        }
        let step = v / dv;
        lambda -= step;
        if step.abs() <= 1e-15 * lambda.abs().max(1.0) {
            break;
        }
    }
    lambda
}

/// QUEST's unrotated solution (x, γ) for one profile matrix B (Shuster & Oh 1981, eqs. 66–72).
fn quest_core(b: &Matrix3<f64>) -> (Vector3<f64>, f64) {
    let s = b + b.transpose();
    let sigma = b.trace();
    let z = Vector3::new(b[(1, 2)] - b[(2, 1)], b[(2, 0)] - b[(0, 2)], b[(0, 1)] - b[(1, 0)]);
    // κ = tr adj(S), computed from the 2×2 minors so a singular S is fine
    let kappa = s[(1, 1)] * s[(2, 2)] - s[(1, 2)] * s[(2, 1)] + s[(0, 0)] * s[(2, 2)] - s[(0, 2)] * s[(2, 0)]
        + s[(0, 0)] * s[(1, 1)]
        - s[(0, 1)] * s[(1, 0)];
    let delta = s.determinant();
    let a = sigma * sigma - kappa;
    let bb = sigma * sigma + z.dot(&z);
    let c = delta + z.dot(&(s * z));
    let d = z.dot(&(s * s * z));
    // Newton on λ⁴ − (a + b)λ² − cλ + (ab + cσ − d) = 0 from λ₀ = Σaᵢ = 1
    let lambda = newton_from_one(|l| {
        let f = ((l * l - (a + bb)) * l - c) * l + (a * bb + c * sigma - d);
        (f, (4.0 * l * l - 2.0 * (a + bb)) * l - c)
    });
    let alpha = lambda * lambda - sigma * sigma + kappa;
    let beta = lambda - sigma;
    let gamma = (lambda + sigma) * alpha - delta;
    let x = (alpha * Matrix3::identity() + beta * s + s * s) * z;
    (x, gamma)
}

fn quest(p: &Problem) -> Result<UnitQuaternion<f64>, EstError> {
    let ratio = |x: &Vector3<f64>, g: f64| {
        let n = (x.norm_squared() + g * g).sqrt();
        (n, if n > 0.0 { (g / n).abs() } else { -1.0 })
    };
    let (x, gamma) = quest_core(&p.b);
    let (n, r) = ratio(&x, gamma);
    // accepted when |q_w| ≥ 0.5 (angle ≤ 120°) and (x, γ) is not rounding noise: with Σaᵢ = 1 its norm is O(1)
    // unless the rotation is near 180°, where x and γ both vanish (z ⊥ the axis)
    if r >= QUEST_ACCEPT && n > QUEST_NOISE {
        return q_nb_of(&x, gamma);
    }
    // Sequential rotation (Shuster & Oh 1981, §IV): turn the reference frame by 180° about axis k, r' = R_k r, so
    // q'_nb = q_k ⊗ q_nb, whose scalar part is q_nb's k-th component; q_nb = q_k* ⊗ q'_nb. Of the three (and the
    // unrotated one) the solution with the largest |q'_w| is the best conditioned; one has |q'_w| ≥ 1/2.
    let mut best = (3usize, x, gamma, r);
    for k in 0..3 {
        let mut flip = -Matrix3::identity();
        flip[(k, k)] = 1.0;
        let (x2, g2) = quest_core(&(p.b * flip));
        let (_, r2) = ratio(&x2, g2);
        if r2 > best.3 {
            best = (k, x2, g2, r2);
        }
    }
    let (k, x2, g2, _) = best;
    let q2 = q_nb_of(&x2, g2)?;
    if k == 3 {
        return Ok(q2);
    }
    let mut e = [0.0; 3];
    e[k] = 1.0;
    let q_k = UnitQuaternion::from_wxyz(0.0, e[0], e[1], e[2]).map_err(|_| EstError::Degenerate("axis"))?;
    Ok((q_k.inverse() * q2).canonical())
}

fn foam(p: &Problem) -> Result<UnitQuaternion<f64>, EstError> {
    let b = &p.b;
    let det = b.determinant();
    let adj_t = cofactor(b); // adj(Bᵀ) = cofactor matrix of B
    let nb2 = b.norm_squared();
    let nadj2 = adj_t.norm_squared();
    // Newton on (λ² − ‖B‖²)² − 8λ det B − 4‖adj B‖² = 0 from λ₀ = 1 (Markley 1993, eq. 23)
    let lambda = newton_from_one(|l| {
        let u = l * l - nb2;
        (u * u - 8.0 * l * det - 4.0 * nadj2, 4.0 * l * u - 8.0 * det)
    });
    let kappa = 0.5 * (lambda * lambda - nb2);
    let zeta = kappa * lambda - det;
    if zeta == 0.0 || !zeta.is_finite() {
        return Err(EstError::Degenerate("FOAM: ζ = κλ − det B vanishes"));
    }
    let a = ((kappa + nb2) * b + lambda * adj_t - b * b.transpose() * b) / zeta;
    q_nb_from_r_bn(&a)
}

/// The cofactor matrix C with Cᵢⱼ = (−1)^(i+j) Mᵢⱼ, so C = adj(B)ᵀ = adj(Bᵀ).
fn cofactor(b: &Matrix3<f64>) -> Matrix3<f64> {
    let (c0, c1, c2) = (b.column(0).into_owned(), b.column(1).into_owned(), b.column(2).into_owned());
    // rows of adj(B) are the cross products of B's columns; C is their transpose
    let adj = Matrix3::from_rows(&[c1.cross(&c2).transpose(), c2.cross(&c0).transpose(), c0.cross(&c1).transpose()]);
    adj.transpose()
}

fn svd(p: &Problem) -> Result<UnitQuaternion<f64>, EstError> {
    let reference: Vec<[f64; 3]> = p.reference.iter().map(|v| [v[0], v[1], v[2]]).collect();
    let body: Vec<[f64; 3]> = p.body.iter().map(|v| [v[0], v[1], v[2]]).collect();
    // quatdyn-rot's aligner: C minimizing Σ wᵢ |aᵢ − C bᵢ|² with a = reference, b = body is R_nb
    let al = UnitQuaternion::align_vectors(&reference, &body, Some(&p.weights))
        .map_err(|_| EstError::Degenerate("the SVD solution failed"))?;
    Ok(al.rotation.canonical())
}
