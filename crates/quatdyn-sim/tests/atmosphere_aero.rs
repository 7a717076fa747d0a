//! Atmosphere and aerodynamics against independent data: NASA-TM-X-74335 Table I and the ussa1976 package,
//! a brute-force midpoint quadrature of the Newtonian surface integral (tools/gen_sim_reference.py), the sharp
//! cone's closed-form Newtonian coefficients and NACA Report 1135's normal-shock table.

use core::f64::consts::PI;
use quatdyn_sim::aero::{cp_max_stagnation, CpMax, NewtonianAero, PitchDamping, SphereCone};

use quatdyn_sim::atmosphere::{ussa76, Atmosphere};
use serde_json::Value;

fn reference() -> Value {
    serde_json::from_str(include_str!("data/reference.json")).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn ussa76_below_86_km_matches_ussa1976() {
    let r = reference();
    let mut worst = [0.0f64; 4];
    for row in r["lower"].as_array().unwrap() {
        let z = row["z"].as_f64().unwrap();
        let s = ussa76(z).unwrap();
        worst[0] = worst[0].max(rel(s.pressure, row["p"].as_f64().unwrap()));
        worst[1] = worst[1].max(rel(s.density, row["rho"].as_f64().unwrap()));
        worst[2] = worst[2].max(rel(s.speed_of_sound, row["cs"].as_f64().unwrap()));
        // ussa1976 reports the molecular-scale temperature below 86 km; ours is kinetic (T_M·M/M0, Table 8),
        // which differs by at most 4.2e-4 at 86 km
        worst[3] = worst[3].max(rel(s.temperature, row["t"].as_f64().unwrap()));
    }
    // ussa1976 differs from the standard's own numbers by up to 1.1e-5 (its constants); Table I is checked below
    assert!(worst[0] < 2e-5 && worst[1] < 2e-5 && worst[2] < 2e-6, "{worst:?}");
    // NASA-TM-X-74335 Table I (geometric altitude; 5 significant digits, so 1e-4)
    for (z, p, rho) in [
        (11e3, 2.2700e4, 3.6480e-1),
        (20e3, 5.5293e3, 8.8910e-2),
        (30e3, 1.1970e3, 1.8410e-2),
        (50e3, 7.9779e1, 1.0269e-3),
        (80e3, 1.0524, 1.8458e-5),
    ] {
        let s = ussa76(z).unwrap();
        assert!(rel(s.pressure, p) < 1e-4 && rel(s.density, rho) < 1e-4, "Table I at {z} m: {s:?}");
    }
    assert!(worst[3] < 4.3e-4, "{worst:?}");
    // the standard's sea level (Table I): 101325 Pa, 1.2250 kg/m³, 288.15 K, 340.294 m/s
    let s0 = ussa76(0.0).unwrap();
    assert!(rel(s0.density, 1.2250) < 1e-4 && (s0.speed_of_sound - 340.294).abs() < 1e-3);
    // 86 km kinetic temperature 186.8673 K (Table I) where the upper profile takes over
    assert!((ussa76(85_999.999).unwrap().temperature - 186.8673).abs() < 2e-3);
    assert!(ussa76(-5_001.0).is_err());
}

#[test]
fn ussa76_above_86_km_is_table_i() {
    let r = reference();
    for row in r["table_i"].as_array().unwrap() {
        let z = row["z"].as_f64().unwrap();
        let s = ussa76(z).unwrap();
        assert!(rel(s.pressure, row["p"].as_f64().unwrap()) < 1e-9, "p at {z}");
        assert!(rel(s.density, row["rho"].as_f64().unwrap()) < 1e-9, "rho at {z}");
    }
    // the temperature is the defining profile, exactly as in ussa1976
    for row in r["upper_ussa1976"].as_array().unwrap() {
        let z = row["z"].as_f64().unwrap();
        assert!(rel(ussa76(z).unwrap().temperature, row["t"].as_f64().unwrap()) < 1e-6, "T at {z}");
    }
    assert_eq!(ussa76(1.2e6).unwrap().density, 0.0);
    // continuity at the 86 km seam (below: layer equations; above: table)
    let (a, b) = (ussa76(85_999.9).unwrap(), ussa76(86_000.1).unwrap());
    assert!(rel(a.density, b.density) < 1e-4 && rel(a.pressure, b.pressure) < 1e-4);
}

/// Between the printed altitudes, against the standard's own equations integrated independently of the shipped
/// table (tools/gen_ussa76_reference.py: the diffusion equations for N2, O, O2, Ar, He and the hydrogen flux
/// solution, scipy DOP853).
#[test]
fn ussa76_between_table_i_altitudes_follows_the_standards_equations() {
    let r: Value = serde_json::from_str(include_str!("data/ussa76_equations.json")).unwrap();
    // the independent evaluation reproduces Table I: 5.0e-5 in p (printed to 5 digits), 2.9e-4 in ρ (4 digits,
    // half a unit in the last is 4.4e-4), the order of the standard's own numerical integration
    let mut oracle = [0.0f64; 2];
    for row in r["table_i"].as_array().unwrap() {
        let f = |k: &str| row[k].as_f64().unwrap();
        oracle[0] = oracle[0].max(rel(f("p"), f("table_i_p")));
        oracle[1] = oracle[1].max(rel(f("rho"), f("table_i_rho")));
    }
    assert!(oracle[0] < 1e-4 && oracle[1] < 5e-4, "equations vs Table I: {oracle:?}");
    let mut worst = [0.0f64; 3];
    let mut at = 0.0;
    for row in r["between"].as_array().unwrap() {
        let f = |k: &str| row[k].as_f64().unwrap();
        let s = ussa76(f("z")).unwrap();
        worst[0] = worst[0].max(rel(s.pressure, f("p")));
        if rel(s.density, f("rho")) > worst[1] {
            worst[1] = rel(s.density, f("rho"));
            at = f("z");
        }
        worst[2] = worst[2].max(rel(s.temperature, f("t")));
    }
    println!(
        "USSA76 86-1000 km between Table I altitudes vs the standard's equations ({} points): p {:.2e}, \
         rho {:.2e} (worst at {:.0} km), T {:.1e}",
        r["between"].as_array().unwrap().len(),
        worst[0],
        worst[1],
        at / 1e3,
        worst[2]
    );
    // measured 1.44e-3 (p) and 1.65e-3 (ρ, at 357 km, where the printed altitudes are 100 km apart)
    assert!(worst[0] < 2e-3 && worst[1] < 2e-3, "{worst:?}");
    assert!(worst[2] < 1e-12, "{worst:?}");
}

#[test]
fn exponential_atmosphere_and_scale() {
    let atm = Atmosphere::Exponential { rho0: 1.225, scale_height: 7200.0, temperature: 288.15, density_scale: 2.0 };
    let s = atm.at(7200.0).unwrap();
    assert!(rel(s.density, 2.0 * 1.225 / core::f64::consts::E) < 1e-15);
    let u = Atmosphere::Ussa76 { density_scale: 0.5 }.at(50e3).unwrap();
    assert!(rel(u.density, 0.5 * ussa76(50e3).unwrap().density) < 1e-15);
    assert!(Atmosphere::Ussa76 { density_scale: -1.0 }.validate().is_err());
}

#[test]
fn newtonian_matches_brute_force_surface_quadrature() {
    let r = reference();
    let mut worst_f = 0.0f64;
    let mut worst_m = 0.0f64;
    for c in r["newtonian"].as_array().unwrap() {
        let f = |k: &str| c[k].as_f64().unwrap();
        let v3 = |k: &str| -> [f64; 3] {
            let a = c[k].as_array().unwrap();
            [a[0].as_f64().unwrap(), a[1].as_f64().unwrap(), a[2].as_f64().unwrap()]
        };
        let g = SphereCone::new(f("half_angle"), f("base_radius"), f("nose_radius")).unwrap();
        let aero = NewtonianAero::new(g, CpMax::Fixed(2.0), PitchDamping::Newtonian, 0.0).unwrap();
        let (fc, mc) = aero.coefficients(&v3("v_hat"), &v3("omega_hat"), &v3("ref"), 2.0);
        let (fr, mr) = (v3("force_coeff"), v3("moment_coeff"));
        for k in 0..3 {
            worst_f = worst_f.max((fc[k] - fr[k]).abs());
            worst_m = worst_m.max((mc[k] - mr[k]).abs());
        }
    }
    // the midpoint reference is good to ~1e-6 (O(h²), also at the shadow edge); our rings are closed form in
    // azimuth with exact regime splits along the meridian
    println!("Newtonian vs brute-force quadrature: force {worst_f:.2e}, moment {worst_m:.2e}");
    assert!(worst_f < 2e-6 && worst_m < 2e-6, "force {worst_f:.2e}, moment {worst_m:.2e}");
}

#[test]
fn sharp_cone_newtonian_closed_form() {
    // Newtonian sharp cone, C_p,max = 2, α ≤ θ_c (no shadow): integrating C_p = 2(sin θ_c cos α + cos θ_c sin α cos φ)²
    // over the cone by hand gives the classical C_N = cos²θ_c sin 2α, C_A = 2 sin²θ_c + sin²α (1 − 3 sin²θ_c)
    // (cf. Anderson, Hypersonic and High-Temperature Gas Dynamics, ch. 3); so C_Nα = 2 cos²θ_c, C_A0 = 2 sin²θ_c.
    for deg in [5.0f64, 8.0, 10.0, 15.0] {
        let th = deg.to_radians();
        let g = SphereCone::new(th, 0.25, 0.0).unwrap();
        let aero = NewtonianAero::new(g, CpMax::Fixed(2.0), PitchDamping::Newtonian, 0.0).unwrap();
        let c = [g.x_base() * 0.6, 0.0, 0.0];
        let (cna, _) = aero.slopes(&c, 20.0);
        assert!((cna - 2.0 * th.cos().powi(2)).abs() < 1e-7, "C_Nα at {deg}°: {cna}");
        let c0 = aero.static_coefficients(0.0, &c, 20.0);
        assert!((c0.c_a - 2.0 * th.sin().powi(2)).abs() < 1e-12);
        for frac in [0.3, 0.7, 1.0] {
            let a = frac * th;
            let s = aero.static_coefficients(a, &c, 20.0);
            assert!((s.c_n - th.cos().powi(2) * (2.0 * a).sin()).abs() < 1e-12, "C_N at α = {a}");
            let ca = 2.0 * th.sin().powi(2) + a.sin().powi(2) * (1.0 - 3.0 * th.sin().powi(2));
            assert!((s.c_a - ca).abs() < 1e-12, "C_A at α = {a}");
        }
        // Newtonian centre of pressure of a sharp cone: 2/3 of the length from the apex (area centroid)
        let apex = [0.0, 0.0, 0.0];
        let s = aero.static_coefficients(0.5 * th, &apex, 20.0);
        let x_cp = -s.c_m * g.reference_length() / s.c_n;
        // each pressure force acts along the surface normal, which meets the axis s/cos θ_c behind the apex; with
        // the normal force ∝ s ds along the slant that puts the centre of pressure at (2/3)·L/cos²θ_c
        let ell = g.length();
        let expect = 2.0 / 3.0 * ell * (1.0 + th.tan().powi(2));
        assert!(rel(x_cp, expect) < 1e-3, "x_cp {x_cp} vs {expect}");
    }
}

/// C_N and C_m about the nose tip of a Newtonian sphere-cone (C_p,max = 2) at α ≤ θ_c, where nothing is shadowed,
/// in closed form and independently of the surface integration. Every pressure force lies along its surface
/// normal, so a cone ring's force passes through the axis point s/cos θ_c behind the cone's virtual apex (s its
/// slant distance) and the spherical cap's through the sphere's centre; the normal force per projected area is
/// cos²θ_c sin 2α on the cone (the sharp-cone result) and the cap's total is (π/2) r_n² cos⁴θ_c sin 2α (from
/// ∫(d̂·n̂)² n̂ dΩ over the cap, half-angle 90° − θ_c). So, with r_t = r_n cos θ_c the tangency radius,
/// C_N = sin 2α cos²θ_c (1 − r_t²/(2 r_b²)), and the moment is that of the frustum's force at its centroid
/// (2/3)(s_b³ − s_t³)/((s_b² − s_t²) cos θ_c) behind the apex, r_n/sin θ_c − r_n ahead of the tip, plus the cap's
/// at r_n behind the tip.
fn sphere_cone_closed_form(th: f64, rb: f64, rn: f64, alpha: f64) -> (f64, f64) {
    let rt = rn * th.cos();
    let s2a = (2.0 * alpha).sin();
    let n_frustum = PI * (rb * rb - rt * rt) * th.cos().powi(2) * s2a;
    let n_cap = PI / 2.0 * rn * rn * th.cos().powi(4) * s2a;
    let (st, sb) = (rt / th.sin(), rb / th.sin());
    let x_frustum = 2.0 / 3.0 * (sb.powi(3) - st.powi(3)) / ((sb * sb - st * st) * th.cos()) - (rn / th.sin() - rn);
    let area = PI * rb * rb;
    let c_n = (n_frustum + n_cap) / area;
    let c_m = -(n_frustum * x_frustum + n_cap * rn) / (area * 2.0 * rb);
    (c_n, c_m)
}

#[test]
fn sphere_cone_loads_match_the_closed_form_newtonian_integral() {
    // through `loads`, the dimensional force and moment the 6-DOF integrates: q∞ S C_N and q∞ S d C_m (d the base
    // diameter), so a scaling slip in the moment (a 0.1 % one was once invisible) fails here at 1e-12
    let (q, mach) = (12_345.0, 20.0);
    for (deg, rb, rn) in [(8.0f64, 0.3, 0.05), (10.0, 0.25, 0.02), (15.0, 0.4, 0.12), (10.0, 0.25, 0.0)] {
        let th = deg.to_radians();
        let g = SphereCone::new(th, rb, rn).unwrap();
        let aero = NewtonianAero::new(g, CpMax::Fixed(2.0), PitchDamping::Coefficient(0.0), 0.0).unwrap();
        assert!((g.reference_length() - 2.0 * rb).abs() < 1e-15 && (g.reference_area() - PI * rb * rb).abs() < 1e-15);
        for frac in [0.1, 0.4, 0.75, 1.0] {
            let alpha = frac * th;
            let (c_n, c_m) = sphere_cone_closed_form(th, rb, rn, alpha);
            let speed = 3000.0;
            let v_b = [speed * alpha.cos(), 0.0, speed * alpha.sin()];
            let l = aero.loads(&v_b, &[0.0; 3], &[0.0; 3], q, mach);
            let (s, d) = (PI * rb * rb, 2.0 * rb);
            let (n, m) = (-l.force_b[2] / (q * s), l.moment_b[1] / (q * s * d));
            assert!((n - c_n).abs() < 1e-12 * c_n.abs().max(1e-3), "C_N at {deg}°, α {alpha}: {n} vs {c_n}");
            assert!((m - c_m).abs() < 1e-12 * c_m.abs().max(1e-3), "C_m at {deg}°, α {alpha}: {m} vs {c_m}");
        }
    }
}

#[test]
fn stagnation_pressure_coefficient() {
    // NACA Report 1135, normal-shock table (γ = 1.4): p0₂/p₁ = 5.640 (M 2), 32.65 (M 5), 129.2 (M 10)
    for (m, ratio) in [(2.0f64, 5.640), (5.0, 32.65), (10.0, 129.2)] {
        let expect = 2.0 * (ratio - 1.0) / (1.4 * m * m);
        assert!(rel(cp_max_stagnation(m, 1.4), expect) < 1e-3, "M {m}");
    }
    // M → ∞: 1.839 for γ = 1.4 (Anderson §3.3); M = 1 from both branches; incompressible limit 1
    assert!((cp_max_stagnation(1e6, 1.4) - 1.8394).abs() < 2e-4);
    assert!(rel(cp_max_stagnation(1.0 - 1e-12, 1.4), cp_max_stagnation(1.0, 1.4)) < 1e-9);
    assert!((cp_max_stagnation(1e-3, 1.4) - 1.0).abs() < 1e-6);
}

#[test]
fn base_faces_the_flow_backwards_and_shadow_is_exact() {
    // flying base-first (α = 180°) only the flat base is wetted: C_A = −C_p,max (per base area)
    let g = SphereCone::new(10f64.to_radians(), 0.3, 0.05).unwrap();
    let aero = NewtonianAero::new(g, CpMax::Fixed(2.0), PitchDamping::Newtonian, 0.0).unwrap();
    let s = aero.static_coefficients(core::f64::consts::PI, &[0.0; 3], 20.0);
    assert!((s.c_a + 2.0).abs() < 1e-12 && s.c_n.abs() < 1e-12);
    // broadside (α = 90°) the windward half of every ring is wetted, symmetric fore-aft forces cancel in C_A
    let b = aero.static_coefficients(core::f64::consts::FRAC_PI_2, &[0.0; 3], 20.0);
    assert!(b.c_n > 0.0);
}

fn runner(seed: u8) -> proptest::test_runner::TestRunner {
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    TestRunner::new_with_rng(
        Config { cases: 200, failure_persistence: None, ..Config::default() },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

fn rx(phi: f64, v: &[f64; 3]) -> [f64; 3] {
    let (s, c) = phi.sin_cos();
    [v[0], c * v[1] - s * v[2], s * v[1] + c * v[2]]
}

#[test]
fn newtonian_loads_obey_axisymmetry_and_moment_transfer() {
    use proptest::prelude::*;
    let g = SphereCone::new(9f64.to_radians(), 0.3, 0.04).unwrap();
    let aero = NewtonianAero::new(g, CpMax::Fixed(2.0), PitchDamping::Newtonian, 0.0).unwrap();
    let strat = (
        0.0f64..PI,
        -PI..PI,
        -PI..PI,
        prop::array::uniform3(-0.5f64..0.5),
        -1.5f64..-0.2,
        prop::array::uniform3(-0.05f64..0.05),
    );
    runner(11)
        .run(&strat, |(alpha, plane, phi, w, x_c, dc)| {
            let v = [alpha.cos(), alpha.sin() * plane.sin(), alpha.sin() * plane.cos()];
            let c = [x_c, 0.0, 0.0];
            // a body of revolution: turning the flow and the rates about x_b turns the loads (CG on the axis)
            let (f, m) = aero.coefficients(&v, &w, &c, 2.0);
            let (fr, mr) = aero.coefficients(&rx(phi, &v), &rx(phi, &w), &c, 2.0);
            let (f_rot, m_rot) = (rx(phi, &f), rx(phi, &m));
            for k in 0..3 {
                prop_assert!((fr[k] - f_rot[k]).abs() < 1e-10 && (mr[k] - m_rot[k]).abs() < 1e-10);
            }
            // with no rotation the moment about c2 is the moment about c1 minus (c2 − c1) × F
            let c2 = [x_c + dc[0], dc[1], dc[2]];
            let (f1, m1) = aero.coefficients(&v, &[0.0; 3], &c, 2.0);
            let (_, m2) = aero.coefficients(&v, &[0.0; 3], &c2, 2.0);
            let d = g.reference_length();
            let r = [dc[0] / d, dc[1] / d, dc[2] / d];
            let t = [r[1] * f1[2] - r[2] * f1[1], r[2] * f1[0] - r[0] * f1[2], r[0] * f1[1] - r[1] * f1[0]];
            for k in 0..3 {
                prop_assert!((m2[k] - (m1[k] - t[k])).abs() < 1e-10);
            }
            // no roll moment about the axis from the pressure of a body of revolution
            prop_assert!(m[0].abs() < 1e-12);
            Ok(())
        })
        .unwrap();
}

#[test]
fn quantities_parse_scale_and_round_trip() {
    use proptest::prelude::*;
    use quatdyn_sim::units::{parse_quantity, Dim};
    let strat = (-1e6f64..1e6, 0usize..5);
    runner(12)
        .run(&strat, |(x, k)| {
            let (unit, dim, f) = [
                ("km", Dim::Length, 1e3),
                ("ft", Dim::Length, 0.3048),
                ("deg", Dim::Angle, PI / 180.0),
                ("rev/s", Dim::AngularRate, 2.0 * PI),
                ("g/cm^3", Dim::Density, 1e3),
            ][k];
            let v = parse_quantity(&format!("{x} {unit}"), dim).unwrap();
            prop_assert!((v - x * f).abs() <= 1e-15 * (x * f).abs());
            prop_assert_eq!(parse_quantity(&format!("{x}{unit}"), dim).unwrap(), v);
            Ok(())
        })
        .unwrap();
}
