//! Mass properties: closed forms against seed 001's inertia integral evaluated by midpoint quadrature over the
//! geometry (an independent route to the same integral), against other published closed forms, and laws.

use std::f64::consts::PI;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use quatdyn_dyn::mass::{principal_axes, MassProperties};
use quatdyn_dyn::DynError;
use quatdyn_rot::vector::{mat_mul, transpose, Mat3};
use quatdyn_rot::UnitQuaternion;

fn max_rel(a: &MassProperties, b: &MassProperties) -> f64 {
    let scale = b.inertia_cg_b().as_flattened().iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let dj = a
        .inertia_cg_b()
        .as_flattened()
        .iter()
        .zip(b.inertia_cg_b().as_flattened())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    let length = scale.sqrt() / b.mass().sqrt();
    let dc = (0..3).fold(0.0f64, |m, i| m.max((a.cg_b()[i] - b.cg_b()[i]).abs()));
    (dj / scale).max(dc / length).max((a.mass() - b.mass()).abs() / b.mass())
}

/// Midpoint quadrature of a conical-surface patch: n × n cells in (s, φ), mass σ·s·sin α·ds·dφ at each centre.
fn conical_patch_elements(
    sigma: f64,
    alpha: f64,
    s1: f64,
    s2: f64,
    p1: f64,
    p2: f64,
    n: usize,
) -> Vec<(f64, [f64; 3])> {
    let (ds, dp) = ((s2 - s1) / n as f64, (p2 - p1) / n as f64);
    let mut out = Vec::with_capacity(n * n);
    for i in 0..n {
        let s = s1 + (i as f64 + 0.5) * ds;
        for j in 0..n {
            let p = p1 + (j as f64 + 0.5) * dp;
            let x = [s * alpha.sin() * p.cos(), s * alpha.sin() * p.sin(), s * alpha.cos()];
            out.push((sigma * s * alpha.sin() * ds * dp, x));
        }
    }
    out
}

#[test]
fn conical_shell_patch_matches_quadrature_of_the_inertia_integral() {
    let (sigma, alpha) = (12.0, 10f64.to_radians());
    for (s1, s2, p1, p2) in
        [(0.0, 1.8, 0.0, 2.0 * PI), (0.4, 1.8, 0.0, 2.0 * PI), (0.9, 1.3, -0.35, 0.35), (0.2, 1.0, 1.0, 4.0)]
    {
        let closed = MassProperties::conical_shell_patch(sigma, alpha, s1, s2, p1, p2).unwrap();
        let quad =
            MassProperties::from_mass_elements(&conical_patch_elements(sigma, alpha, s1, s2, p1, p2, 600)).unwrap();
        let e = max_rel(&closed, &quad);
        assert!(e < 5e-6, "patch {s1} {s2} {p1} {p2}: relative difference {e:e}");
    }
}

#[test]
fn tapered_conical_patch_matches_quadrature_with_linear_density() {
    // seed 001's inertia integral by midpoint quadrature with σ(s) linear from σ1 at s1 to σ2 at s2
    let (alpha, s1, s2, p1, p2) = (8f64.to_radians(), 0.18, 1.8, -0.5, 0.7);
    let (sig1, sig2) = (43.5, 8.7);
    let closed = MassProperties::conical_shell_patch_tapered(sig1, sig2, alpha, s1, s2, p1, p2).unwrap();
    let mut elements = conical_patch_elements(1.0, alpha, s1, s2, p1, p2, 600);
    for (m, x) in elements.iter_mut() {
        let s = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        *m *= sig1 + (sig2 - sig1) * (s - s1) / (s2 - s1);
    }
    let quad = MassProperties::from_mass_elements(&elements).unwrap();
    let e = max_rel(&closed, &quad);
    assert!(e < 5e-6, "tapered patch: relative difference {e:e}");
    // equal end densities reduce to the uniform patch exactly
    let a = MassProperties::conical_shell_patch_tapered(9.0, 9.0, alpha, s1, s2, p1, p2).unwrap();
    let b = MassProperties::conical_shell_patch(9.0, alpha, s1, s2, p1, p2).unwrap();
    assert!(max_rel(&a, &b) < 1e-14);
    assert!(MassProperties::conical_shell_patch_tapered(9.0, -1.0, alpha, s1, s2, p1, p2).is_err());
}

#[test]
fn full_conical_patch_equals_the_published_conical_shell() {
    // Meriam & Kraige Table D/4: conical shell, I_zz = m r²/2, I_xx(CG) = m r²/4 + m h²/18, CG at 2h/3
    let (r, h) = (0.25f64, 1.6f64);
    let l = (r * r + h * h).sqrt();
    let alpha = (r / h).atan();
    let sigma = 7.5;
    let patch = MassProperties::conical_shell_patch(sigma, alpha, 0.0, l, 0.0, 2.0 * PI).unwrap();
    let mass = sigma * PI * r * l; // lateral area π r l
    let shell = MassProperties::conical_shell(mass, r, h).unwrap();
    assert!(max_rel(&patch, &shell) < 1e-13, "{:e}", max_rel(&patch, &shell));
    // frustum = big cone minus small cone (same apex, same σ)
    let frustum = MassProperties::conical_frustum_shell(3.0, alpha, 0.5, l).unwrap();
    let big = MassProperties::conical_shell_patch(1.0, alpha, 0.0, l, 0.0, 2.0 * PI).unwrap();
    let small = MassProperties::conical_shell_patch(1.0, alpha, 0.0, 0.5, 0.0, 2.0 * PI).unwrap();
    let diff = big.subtract(&small).unwrap();
    let scaled =
        MassProperties::new(3.0, diff.cg_b(), diff.inertia_cg_b().map(|r| r.map(|x| x * 3.0 / diff.mass()))).unwrap();
    assert!(max_rel(&frustum, &scaled) < 1e-12);
}

#[test]
fn solids_match_quadrature() {
    // solid cone (apex at origin, base at z = h) by cylindrical midpoint quadrature
    let (m, r, h) = (40.0, 0.3, 1.5);
    let rho = m / (PI * r * r * h / 3.0);
    let n = 160;
    let mut el = Vec::new();
    for i in 0..n {
        let z = (i as f64 + 0.5) * h / n as f64;
        let rz = r * z / h;
        for j in 0..n {
            let rr = (j as f64 + 0.5) * rz / n as f64;
            for k in 0..64 {
                let p = (k as f64 + 0.5) * 2.0 * PI / 64.0;
                let dv = rr * (rz / n as f64) * (h / n as f64) * (2.0 * PI / 64.0);
                el.push((rho * dv, [rr * p.cos(), rr * p.sin(), z]));
            }
        }
    }
    let quad = MassProperties::from_mass_elements(&el).unwrap();
    let closed = MassProperties::solid_cone(quad.mass(), r, h).unwrap();
    assert!(max_rel(&closed, &quad) < 1e-4, "{:e}", max_rel(&closed, &quad));
    assert!((quad.mass() - m).abs() / m < 1e-4);

    // spherical zone (θ ∈ [0.2, 1.1]) by (θ, φ) quadrature with dA = r² sin θ dθ dφ
    let (sigma, rad, t1, t2) = (5.0, 0.7, 0.2, 1.1);
    let mut el = Vec::new();
    let n = 500;
    for i in 0..n {
        let th = t1 + (i as f64 + 0.5) * (t2 - t1) / n as f64;
        for j in 0..n {
            let p = (j as f64 + 0.5) * 2.0 * PI / n as f64;
            let da = rad * rad * th.sin() * (t2 - t1) / n as f64 * 2.0 * PI / n as f64;
            el.push((sigma * da, [rad * th.sin() * p.cos(), rad * th.sin() * p.sin(), rad * th.cos()]));
        }
    }
    let quad = MassProperties::from_mass_elements(&el).unwrap();
    let closed = MassProperties::spherical_shell_zone(sigma, rad, t1, t2).unwrap();
    assert!(max_rel(&closed, &quad) < 1e-5, "{:e}", max_rel(&closed, &quad));
    // whole zone = the thin spherical shell, I = 2/3 m r² (Meriam & Kraige Table D/4)
    let whole = MassProperties::spherical_shell_zone(sigma, rad, 0.0, PI).unwrap();
    let shell = MassProperties::spherical_shell(whole.mass(), rad).unwrap();
    assert!(max_rel(&whole, &shell) < 1e-13);
}

#[test]
fn composition_matches_published_forms() {
    // thick spherical shell: I = (2/5) m (R⁵ − r⁵)/(R³ − r³) (Meriam & Kraige Table D/4), as sphere minus sphere
    let (rho, big, small) = (2700.0, 0.5, 0.4);
    let vol = |r: f64| 4.0 / 3.0 * PI * r.powi(3);
    let outer = MassProperties::solid_sphere(rho * vol(big), big).unwrap();
    let inner = MassProperties::solid_sphere(rho * vol(small), small).unwrap();
    let shell = outer.subtract(&inner).unwrap();
    let m = shell.mass();
    let expect = 0.4 * m * (big.powi(5) - small.powi(5)) / (big.powi(3) - small.powi(3));
    assert!((shell.inertia_cg_b()[0][0] - expect).abs() / expect < 1e-13);

    // dumbbell: two point masses m at ±d on x: I = diag(0, 2md², 2md²) about the midpoint
    let a = MassProperties::point_mass(3.0, [0.7, 0.0, 0.0]).unwrap();
    let b = MassProperties::point_mass(3.0, [-0.7, 0.0, 0.0]).unwrap();
    let d = a.combine(&b);
    let j = d.inertia_cg_b();
    assert_eq!(d.cg_b(), [0.0; 3]);
    assert!(j[0][0].abs() < 1e-15 && (j[1][1] - 2.0 * 3.0 * 0.49).abs() < 1e-14 && (j[2][2] - 2.94).abs() < 1e-14);

    // a solid cylinder is the sum of its slices (thin disks stacked along z), to O(1/n²) in the length term
    let (mass, r, len, n) = (10.0, 0.2, 1.2, 400);
    let slices: Vec<_> = (0..n)
        .map(|i| {
            let z = -len / 2.0 + (i as f64 + 0.5) * len / n as f64;
            MassProperties::thin_disk(mass / n as f64, r).unwrap().translated([0.0, 0.0, z])
        })
        .collect();
    let stack = MassProperties::sum(&slices).unwrap();
    let cyl = MassProperties::solid_cylinder(mass, r, len).unwrap();
    assert!(max_rel(&stack, &cyl) < 1e-5, "{:e}", max_rel(&stack, &cyl));
}

#[test]
fn window_patch_moves_the_cg_off_axis_and_tilts_the_principal_axes() {
    let alpha = 10f64.to_radians();
    let shell = MassProperties::conical_shell_patch(10.0, alpha, 0.0, 1.8, 0.0, 2.0 * PI).unwrap();
    let window = MassProperties::conical_shell_patch(25.0, alpha, 1.0, 1.4, -0.4, 0.4).unwrap();
    let under = MassProperties::conical_shell_patch(10.0, alpha, 1.0, 1.4, -0.4, 0.4).unwrap();
    let body = shell.subtract(&under).unwrap().combine(&window);
    assert!(body.cg_b()[0] > 1e-4 && body.cg_b()[1].abs() < 1e-15);
    let j = body.inertia_cg_b();
    assert!(j[0][2].abs() > 1e-4 && j[0][1].abs() < 1e-14);
    let pa = body.principal_axes();
    // the axial (smallest) principal axis tilts in the x–z plane
    let axis = pa.q_bp.rotate_vector([1.0, 0.0, 0.0]);
    assert!(axis[2].abs() > 0.99 && axis[0].abs() > 1e-5 && axis[1].abs() < 1e-12, "{axis:?}");
}

#[test]
fn principal_axes_reconstruct_the_tensor_and_are_deterministic_when_degenerate() {
    let mut runner = TestRunner::new_with_rng(
        Config { cases: 200, failure_persistence: None, ..Config::default() },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    );
    let strat = (0.1f64..5.0, 0.1f64..5.0, 0.1f64..5.0, prop::array::uniform4(-1.0f64..1.0), 0usize..4);
    runner
        .run(&strat, |(a, b, c, q, degenerate)| {
            let mut m = [a, b, c];
            // sorted, triangle-feasible moments; optionally make a pair or all equal
            m.sort_by(f64::total_cmp);
            m[2] = m[2].min(m[0] + m[1]);
            match degenerate {
                1 => m[1] = m[0],
                2 => m[2] = m[1],
                3 => m = [m[1]; 3],
                _ => {}
            }
            let Ok(r) = UnitQuaternion::from_wxyz(q[0], q[1], q[2], q[3]) else { return Ok(()) };
            let rm = r.to_matrix();
            let d: Mat3<f64> = quatdyn_rot::Mat3([[m[0], 0.0, 0.0], [0.0, m[1], 0.0], [0.0, 0.0, m[2]]]);
            let j = mat_mul(&mat_mul(&rm, &d), &transpose(&rm));
            let pa = principal_axes(&j, 1e-9);
            for k in 0..3 {
                prop_assert!((pa.moments[k] - m[k]).abs() < 1e-12 * m[2]);
            }
            let p = pa.q_bp.to_matrix();
            let dd: Mat3<f64> =
                quatdyn_rot::Mat3([[pa.moments[0], 0.0, 0.0], [0.0, pa.moments[1], 0.0], [0.0, 0.0, pa.moments[2]]]);
            let back = mat_mul(&mat_mul(&p, &dd), &transpose(&p));
            for i in 0..3 {
                for k in 0..3 {
                    prop_assert!((back[i][k] - j[i][k]).abs() < 1e-12 * m[2]);
                }
            }
            // deterministic: the same answer for the same tensor after a round trip through placement
            let again = principal_axes(&back, 1e-9);
            prop_assert!(again.q_bp.angle_to(&pa.q_bp) < 1e-6);
            Ok(())
        })
        .unwrap();
    // axisymmetric about z: principal frame = body frame
    let pa = principal_axes(&[[2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 1.0]], 1e-9);
    assert_eq!(pa.moments, [1.0, 2.0, 2.0]);
    let z_axis = pa.q_bp.rotate_vector([1.0, 0.0, 0.0]);
    assert!((z_axis[2] - 1.0).abs() < 1e-15, "{z_axis:?}");
}

#[test]
fn bad_inputs_are_named_errors() {
    assert_eq!(MassProperties::point_mass(-1.0, [0.0; 3]), Err(DynError::NonPositiveMass(-1.0)));
    assert!(matches!(
        MassProperties::new(1.0, [0.0; 3], [[1.0, 0.2, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
        Err(DynError::NotSymmetric(_))
    ));
    assert!(matches!(
        MassProperties::new(1.0, [0.0; 3], [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]),
        Err(DynError::NotPositiveDefinite(_))
    ));
    assert!(matches!(
        MassProperties::new(1.0, [0.0; 3], [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]]),
        Err(DynError::TriangleInequality(_))
    ));
    assert!(matches!(MassProperties::new(f64::NAN, [0.0; 3], [[0.0; 3]; 3]), Err(DynError::NonFinite(_))));
    let small = MassProperties::solid_sphere(1.0, 0.1).unwrap();
    let big = MassProperties::solid_sphere(2.0, 0.2).unwrap();
    assert!(matches!(small.subtract(&big), Err(DynError::NonPositiveMass(_))));
    assert!(MassProperties::conical_shell_patch(1.0, 1.7, 0.0, 1.0, 0.0, 1.0).is_err());
    assert!(MassProperties::conical_shell_patch(1.0, 0.2, 1.0, 0.5, 0.0, 1.0).is_err());
    assert!(MassProperties::solid_cylinder(1.0, 0.0, 1.0).is_err());
}

#[test]
fn placement_rotates_and_moves() {
    // 90° about z maps a cone lying along local z ... placed with its axis along body x
    let cone = MassProperties::solid_cone(5.0, 0.2, 1.0).unwrap();
    let q = UnitQuaternion::about_axis(1, std::f64::consts::FRAC_PI_2); // +z → +x
    let placed = cone.placed(&q, [0.1, 0.0, 0.0]);
    assert!((placed.cg_b()[0] - 0.85).abs() < 1e-15 && placed.cg_b()[2].abs() < 1e-15);
    let (j0, j1) = (cone.inertia_cg_b(), placed.inertia_cg_b());
    assert!((j1[0][0] - j0[2][2]).abs() < 1e-15 && (j1[2][2] - j0[0][0]).abs() < 1e-15);
    let about_apex = placed.inertia_about_b(&[0.1, 0.0, 0.0]);
    // about the apex, transverse: (3/5) m (r²/4 + h²) (Meriam & Kraige Table D/4)
    assert!((about_apex[1][1] - 0.6 * 5.0 * (0.01 + 1.0)).abs() < 1e-13);
}

#[test]
fn a_placed_part_stays_exactly_symmetric() {
    // R·J·Rᵀ for a general rotation left J[1][2] and J[2][1] 2.8e-17 apart; new() symmetrizes, so a part
    // rebuilt from its own numbers (a pickled copy) differed from the original
    let body = MassProperties::solid_cylinder(10.0, 0.3, 1.2).unwrap();
    let q = UnitQuaternion::from_rotation_vector([0.1, 0.2, 0.3]).unwrap();
    let placed = body.placed(&q, [0.4, 0.0, -0.1]);
    let j = placed.inertia_cg_b();
    for (i, k) in [(0, 1), (0, 2), (1, 2)] {
        assert_eq!(j[i][k].to_bits(), j[k][i].to_bits());
    }
    let again = MassProperties::new(placed.mass(), placed.cg_b(), j).unwrap();
    assert_eq!(again.inertia_cg_b(), j);
}
