//! One property battery for every `LieGroup`, run on SO(3) and SE(3) (as Sophus's `tests.hpp` runs one set of
//! laws on each group). Equality of group elements is judged by their action on four points, not by their own
//! log, and the Jacobians and the adjoint against central finite differences and conjugation: the oracle of
//! each law is independent of the implementation of the operation it checks. proptest, fixed seed, 256 cases.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use quatdyn_rot::{LieGroup, RigidTransform, UnitQuaternion, Vec3};

fn runner() -> TestRunner {
    let cfg = Config { cases: 256, failure_persistence: None, ..Config::default() };
    TestRunner::new_with_rng(cfg, TestRng::from_seed(RngAlgorithm::ChaCha, &[32u8; 32]))
}

const POINTS: [[f64; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.3, -0.4, 1.5]];

/// The largest distance between the images of the four points under a and b, m (or unitless for SO(3)).
fn distance<G: LieGroup<f64, N>, const N: usize>(a: &G, b: &G) -> f64 {
    POINTS
        .iter()
        .map(|p| {
            let (u, v) = (a.act(&Vec3::from(*p)), b.act(&Vec3::from(*p)));
            (0..3).map(|k| (u[k] - v[k]).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

fn mat_vec<const N: usize>(m: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
    core::array::from_fn(|i| (0..N).map(|k| m[i][k] * v[k]).sum())
}

fn max_diff<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    (0..N).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max)
}

/// Every law of the battery for elements exp(a), exp(b), exp(c) and tangent d (|rotation part| < π − 0.1).
fn laws<G: LieGroup<f64, N>, const N: usize>(a: &[f64; N], b: &[f64; N], c: &[f64; N], d: &[f64; N]) {
    let (x, y, z) = (G::exp(a).unwrap(), G::exp(b).unwrap(), G::exp(c).unwrap());
    let id = G::identity();
    let tol = 1e-12;

    // the action is a group action: (x ∘ y)·p = x·(y·p), identity·p = p
    for p in POINTS {
        let p = Vec3::from(p);
        let (u, v) = (x.compose(&y).act(&p), x.act(&y.act(&p)));
        assert!(max_diff(&u.into(), &v.into()) < tol);
        assert!(max_diff(&id.act(&p).into(), &p.into()) == 0.0);
    }
    // associativity, identity, inverse
    assert!(distance(&x.compose(&y).compose(&z), &x.compose(&y.compose(&z))) < tol);
    assert!(distance(&x.compose(&id), &x) < tol && distance(&id.compose(&x), &x) < tol);
    assert!(distance(&x.compose(&x.inverse()), &id) < tol);
    assert!(distance(&x.inverse().inverse(), &x) < tol);
    // Exp and Log are inverse within the principal range
    assert!(max_diff(&x.log(), a) < 1e-10, "log(exp(a)) = {:?}, a = {a:?}", x.log());
    assert!(distance(&G::exp(&x.log()).unwrap(), &x) < tol);
    // Exp of a one-parameter subgroup: Exp(a)·Exp(a) = Exp(2a)
    assert!(distance(&x.compose(&x), &G::exp(&a.map(|v| 2.0 * v)).unwrap()) < 1e-11);
    // ⊕ and ⊖ are inverse: (x ⊕ d) ⊖ x = d, x ⊕ (y ⊖ x) = y
    assert!(max_diff(&x.boxplus(d).unwrap().boxminus(&x), d) < 1e-10);
    assert!(distance(&x.boxplus(&y.boxminus(&x)).unwrap(), &y) < 1e-11);
    // adjoint: x ∘ Exp(d) ∘ x⁻¹ = Exp(Ad_x·d), and Ad is a homomorphism: Ad_(x∘y) = Ad_x·Ad_y
    let conj = x.compose(&G::exp(d).unwrap()).compose(&x.inverse());
    assert!(distance(&conj, &G::exp(&mat_vec(&x.adjoint(), d)).unwrap()) < 1e-11);
    let (axy, ax, ay) = (x.compose(&y).adjoint(), x.adjoint(), y.adjoint());
    for j in 0..N {
        let e: [f64; N] = core::array::from_fn(|k| if k == j { 1.0 } else { 0.0 });
        assert!(max_diff(&mat_vec(&axy, &e), &mat_vec(&ax, &mat_vec(&ay, &e))) < 1e-11);
    }
    // Jacobians against central differences of Log(Exp(a)⁻¹ ∘ Exp(a + h e_j)) / h (right) and
    // Log(Exp(a + h e_j) ∘ Exp(a)⁻¹) / h (left); h = 1e-5 leaves ~1e-10 of truncation and rounding
    let (jr, jl) = (G::right_jacobian(a), G::left_jacobian(a));
    let h = 1e-5;
    for j in 0..N {
        let shifted = |s: f64| {
            let mut t = *a;
            t[j] += s;
            G::exp(&t).unwrap()
        };
        let (p, m) = (shifted(h), shifted(-h));
        let right: [f64; N] =
            core::array::from_fn(|k| (x.inverse().compose(&p).log()[k] - x.inverse().compose(&m).log()[k]) / (2.0 * h));
        let left: [f64; N] =
            core::array::from_fn(|k| (p.compose(&x.inverse()).log()[k] - m.compose(&x.inverse()).log()[k]) / (2.0 * h));
        let col = |m: &[[f64; N]; N]| -> [f64; N] { core::array::from_fn(|k| m[k][j]) };
        assert!(max_diff(&right, &col(&jr)) < 1e-8, "J_r column {j}: {right:?} vs {:?}", col(&jr));
        assert!(max_diff(&left, &col(&jl)) < 1e-8, "J_l column {j}: {left:?} vs {:?}", col(&jl));
        // J_l(a) = Ad_Exp(a)·J_r(a)
        assert!(max_diff(&col(&jl), &mat_vec(&x.adjoint(), &col(&jr))) < 1e-11);
    }
}

fn rotation_vector() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-1.8f64..1.8).prop_filter("|φ| < π − 0.1", |v| {
        (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() < core::f64::consts::PI - 0.1
    })
}

fn twist() -> impl Strategy<Value = [f64; 6]> {
    (rotation_vector(), prop::array::uniform3(-5.0f64..5.0)).prop_map(|(p, r)| [p[0], p[1], p[2], r[0], r[1], r[2]])
}

#[test]
fn so3_obeys_the_lie_group_laws() {
    runner()
        .run(&(rotation_vector(), rotation_vector(), rotation_vector(), rotation_vector()), |(a, b, c, d)| {
            laws::<UnitQuaternion<f64>, 3>(&a, &b, &c, &d);
            Ok(())
        })
        .unwrap();
}

#[test]
fn se3_obeys_the_lie_group_laws() {
    runner()
        .run(&(twist(), twist(), twist(), twist()), |(a, b, c, d)| {
            laws::<RigidTransform<f64>, 6>(&a, &b, &c, &d);
            Ok(())
        })
        .unwrap();
}

#[test]
fn the_laws_hold_at_the_identity_and_near_it() {
    // the small-angle branches of Exp, Log and the Jacobians
    for s in [0.0, 1e-9, 1e-5, 1e-3] {
        let a3 = [s, -0.5 * s, 0.25 * s];
        laws::<UnitQuaternion<f64>, 3>(&a3, &a3, &[0.0; 3], &a3);
        let a6 = [s, -0.5 * s, 0.25 * s, 1.0, -2.0, 0.5];
        laws::<RigidTransform<f64>, 6>(&a6, &a6, &[0.0; 6], &a6);
    }
}
