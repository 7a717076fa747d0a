//! Any rigid vehicle: coefficient aerodynamics, the `[initial]` start, winds, round and flat Earths, checked
//! against closed-form solutions of the same equations (each named at its test), and the scenario errors.
//! The NESC check cases themselves are compared in python/tests/test_nesc.py.

use quatdyn_sim::coefficients::{air_data, Coefficient, CoefficientAero, Reference};
use quatdyn_sim::scenario::Scenario;
use quatdyn_sim::table::Row;

fn rows(text: &str) -> Vec<Row> {
    let case = Scenario::from_toml(text).unwrap().to_case(None).unwrap();
    let traj = case.run().unwrap();
    case.table(&traj).unwrap()
}

/// The key path and reason of the error `text` is refused with.
fn error(text: &str) -> (String, String) {
    match Scenario::from_toml(text) {
        Err(quatdyn_sim::SimError::Scenario(e)) => (e.path, e.reason),
        other => panic!("expected a scenario error, got {other:?} for\n{text}"),
    }
}

/// `text` is refused at `path` with a reason that contains `why`.
fn refused(text: &str, path: &str, why: &str) {
    let (p, r) = error(text);
    assert!(p == path && r.contains(why), "expected {path}: …{why}…, got {p}: {r}");
}

/// A rigid body of `mass` in a uniform atmosphere (ρ = 1.2 kg/m³, exponential with a 10¹² m scale height) over
/// a flat Earth without gravity: the air loads alone act.
fn still_air(vehicle_extra: &str, aero: &str, initial: &str, time: f64) -> String {
    format!(
        r#"
[vehicle]
model = "rigid"
mass = "2 kg"
inertia = {{ xx = "0.02 kg*m^2", yy = "0.05 kg*m^2", zz = "0.06 kg*m^2" }}
reference_area = "0.01 m^2"
reference_span = "0.2 m"
reference_chord = "0.1 m"
{vehicle_extra}
[aerodynamics]
model = "coefficients"
{aero}
[initial]
altitude = "1000 m"
{initial}
[earth]
model = "flat"
rotating = false
g = "0 m/s^2"
[atmosphere]
model = "exponential"
rho0 = "1.2 kg/m^3"
scale_height = "1e12 m"
temperature = "288.15 K"
[integrator]
rtol = 1e-12
atol = 1e-12
max_step = "0.01 s"
[stop]
time = "{time} s"
altitude = "-1e9 m"
[output]
interval = "0.05 s"
"#
    )
}

#[test]
fn wind_axes_forces_have_the_textbook_signs() {
    // Stevens & Lewis eq. 2.3-6: at α, β the drag is along −v, lift ⟂ v in the x–z plane "up" (−z for α = 0)
    let r = Reference { area: 2.0, span: 1.0, chord: 1.0 };
    let (alpha, v, rho) = (0.1f64, 50.0, 1.0);
    let v_b = [v * alpha.cos(), 0.0, v * alpha.sin()];
    let qs = 0.5 * rho * v * v * r.area;
    let lift = CoefficientAero { c_lift: Coefficient::Constant(0.5), ..Default::default() };
    let (f, m) = lift.loads(&r, &v_b, &[0.0; 3], rho, 340.0);
    assert!((f[0] - qs * 0.5 * alpha.sin()).abs() < 1e-9 && f[1].abs() < 1e-12);
    assert!((f[2] + qs * 0.5 * alpha.cos()).abs() < 1e-9);
    assert_eq!(m.0, [0.0; 3]);
    let drag = CoefficientAero { c_d: Coefficient::Constant(0.3), ..Default::default() };
    let (f, _) = drag.loads(&r, &v_b, &[0.0; 3], rho, 340.0);
    let along = (f[0] * v_b[0] + f[2] * v_b[2]) / v;
    assert!((along + qs * 0.3).abs() < 1e-9 && (f[0] * v_b[2] - f[2] * v_b[0]).abs() < 1e-9);
    // side force along +y_w: with β > 0 the wind comes from the right, y_w tilts back toward −x_b
    let (vv, alpha, beta) = air_data(&[40.0, 30.0, 0.0]);
    assert!((vv - 50.0).abs() < 1e-12 && alpha == 0.0 && (beta - 0.6f64.asin()).abs() < 1e-15);
    let side = CoefficientAero { c_y: Coefficient::Constant(1.0), ..Default::default() };
    let (f, _) = side.loads(&r, &[40.0, 30.0, 0.0], &[0.0; 3], rho, 340.0);
    assert!((f[0] + qs * 0.6).abs() < 1e-9 && (f[1] - qs * 0.8).abs() < 1e-9);
    // zero airspeed: zero loads, also for the damping terms (dimensional form, no 1/V)
    let damp = CoefficientAero { c_lp: Coefficient::Constant(-1.0), ..Default::default() };
    let (f, m) = damp.loads(&r, &[0.0; 3], &[1.0, 2.0, 3.0], rho, 340.0);
    assert_eq!((f.0, m.0), ([0.0; 3], [0.0; 3]));
}

#[test]
fn constant_drag_decelerates_as_the_closed_form() {
    // m v̇ = −½ρSC_D v² ⇒ v(t) = v0 / (1 + k v0 t), k = ρSC_D/(2m)
    let text = still_air("", "C_D = 0.8", r#"velocity_ned = ["100 m/s", "0 m/s", "0 m/s"]"#, 2.0);
    let k = 1.2 * 0.01 * 0.8 / (2.0 * 2.0);
    for r in rows(&text) {
        let v = 100.0 / (1.0 + k * 100.0 * r.t);
        assert!((r.v_north - v).abs() < 1e-7, "t = {}: {} vs {v}", r.t, r.v_north);
        assert!((r.force_x + 0.5 * 1.2 * v * v * 0.01 * 0.8).abs() < 1e-6);
    }
}

#[test]
fn roll_damping_decays_exponentially_at_constant_speed() {
    // I_xx ṗ = ¼ρVSb²C_lp p at constant V (no drag) ⇒ p = p0 exp(ρVSb²C_lp t / (4 I_xx))
    let text = still_air(
        "",
        "C_lp = -0.5",
        r#"velocity_ned = ["80 m/s", "0 m/s", "0 m/s"]
body_rates = ["3 rad/s", "0 rad/s", "0 rad/s"]"#,
        2.0,
    );
    let rate = 1.2 * 80.0 * 0.01 * 0.2 * 0.2 * -0.5 / (4.0 * 0.02);
    for r in rows(&text) {
        let p = 3.0 * (rate * r.t).exp();
        assert!((r.p - p).abs() < 1e-9 * 3.0, "t = {}: {} vs {p}", r.t, r.p);
        assert!((r.v_north - 80.0).abs() < 1e-9);
    }
}

#[test]
fn pitch_stiffness_gives_the_linear_oscillator_frequency() {
    // I_yy θ̈ = q̄Sc C_m_α α, small α, constant speed ⇒ ω = √(−C_m_α q̄ S c / I_yy); C_mq = 0 so no damping
    let text = still_air(
        "",
        "C_m_alpha = -0.4",
        r#"velocity_ned = ["100 m/s", "0 m/s", "0 m/s"]
pitch = "0.5 deg""#,
        3.0,
    );
    let q = 0.5 * 1.2 * 100.0f64.powi(2);
    let omega = (0.4 * q * 0.01 * 0.1 / 0.05f64).sqrt();
    let rs = rows(&text);
    // the body pitches about its CG while the velocity stays north: α = pitch
    let crossings: Vec<f64> = rs
        .windows(2)
        .filter(|w| w[0].alpha > 0.0 && w[1].alpha <= 0.0)
        .map(|w| w[0].t + (w[1].t - w[0].t) * w[0].alpha / (w[0].alpha - w[1].alpha))
        .collect();
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    assert!(
        (period - core::f64::consts::TAU / omega).abs() < 2e-3 * period,
        "{period} vs {}",
        core::f64::consts::TAU / omega
    );
    let amplitude = rs.iter().map(|r| r.alpha.abs()).fold(0.0, f64::max);
    assert!((amplitude - 0.5).abs() < 1e-3, "{amplitude}");
}

#[test]
fn a_steady_wind_carries_the_body_as_the_closed_form() {
    // u = v − w obeys u̇ = −k|u|u: from rest in a wind w east, v_east = w − w/(1 + k w t)
    let text = still_air("", "C_D = 0.8", "", 3.0)
        .replace("[atmosphere]\n", "[atmosphere]\nwind_ned = [\"0 m/s\", \"30 m/s\", \"0 m/s\"]\n");
    let k = 1.2 * 0.01 * 0.8 / (2.0 * 2.0);
    for r in rows(&text) {
        let v = 30.0 - 30.0 / (1.0 + k * 30.0 * r.t);
        assert!((r.v_east - v).abs() < 1e-8, "t = {}: {} vs {v}", r.t, r.v_east);
        assert!((r.wind_east - 30.0).abs() < 1e-12 && (r.speed - (30.0 - v)).abs() < 1e-8);
    }
}

#[test]
fn a_wind_profile_is_linear_in_altitude_and_clamped() {
    let text = still_air("", "", r#"velocity_ned = ["0 m/s", "0 m/s", "10 m/s"]"#, 40.0).replace(
        "[integrator]",
        "[atmosphere.wind_profile]\naltitude = [\"700 m\", \"900 m\"]\nnorth = [\"4 m/s\", \"-6 m/s\"]\n\
         east = [\"0 m/s\", \"0 m/s\"]\ndown = [\"0 m/s\", \"1 m/s\"]\n[integrator]",
    );
    for r in rows(&text) {
        let h = r.altitude;
        let w = 4.0 + (-10.0) * ((h - 700.0) / 200.0).clamp(0.0, 1.0);
        assert!((r.wind_north - w).abs() < 1e-9, "h = {h}: {} vs {w}", r.wind_north);
    }
}

#[test]
fn initial_rates_relative_to_the_earth_add_its_rotation() {
    // NESC case 9: yaw 90° at the equator, zero rates relative to the Earth ⇒ inertial q = −ω_E (body y south)
    let text = r#"
[vehicle]
model = "rigid"
mass = "1 slug"
inertia = { xx = "3.6 slug*ft^2", yy = "3.6 slug*ft^2", zz = "3.6 slug*ft^2" }
[aerodynamics]
model = "none"
[initial]
altitude = "0 ft"
velocity_ned = ["0 ft/s", "1000 ft/s", "-1000 ft/s"]
yaw = "90 deg"
body_rates_relative_to = "earth"
[stop]
time = "1 s"
"#;
    let r = rows(text);
    let omega_e = quatdyn_frames::eci::OMEGA_EARTH_WGS84;
    assert!(
        r[0].p.abs() < 1e-18 && (r[0].q + omega_e).abs() < 1e-18 && r[0].r.abs() < 1e-18,
        "{} {} {}",
        r[0].p,
        r[0].q,
        r[0].r
    );
    assert!(
        (r[0].yaw - 90.0).abs() < 1e-12 && (r[0].v_east - 304.8).abs() < 1e-9 && (r[0].v_down + 304.8).abs() < 1e-9
    );
    // starting on the ground with stop.altitude = 0, the run flies (up) instead of stopping at once
    assert!(r.last().unwrap().t == 1.0 && r.last().unwrap().altitude > 250.0);
}

#[test]
fn units_of_the_check_cases() {
    use quatdyn_sim::units::{parse_quantity, Dim};
    // NIST SP 811 Appendix B.8: 1 slug = 14.593 90 kg, 1 lbf = 4.448 222 N, 1 slug·ft² = 1.355 818 kg·m²
    assert!((parse_quantity("1 slug", Dim::Mass).unwrap() - 14.593_903).abs() < 1e-6);
    assert!((parse_quantity("1 lbf", Dim::Force).unwrap() - 4.448_222).abs() < 1e-6);
    assert!((parse_quantity("1 slug*ft^2", Dim::Inertia).unwrap() - 1.355_818).abs() < 1e-6);
    assert!((parse_quantity("1 ft^2", Dim::Area).unwrap() - 0.092_903_04).abs() < 1e-12);
    // the report's μ, 1.4076443110e16 ft³/s², is 3.986 004 8e14 m³/s²
    assert!(
        (parse_quantity("1.4076443110e16 ft^3/s^2", Dim::GravitationalParameter).unwrap() - 3.986_004_8e14).abs() < 1e6
    );
    assert!((parse_quantity("518.67 degR", Dim::Temperature).unwrap() - 288.15).abs() < 1e-12);
    assert!((parse_quantity("8.91300230208e-4 slug/ft^3", Dim::Density).unwrap() - 0.459_348).abs() < 1e-5);
}

#[test]
fn products_of_inertia_enter_the_tensor_negated() {
    let text = still_air("", "", "", 0.1).replace(
        r#"inertia = { xx = "0.02 kg*m^2", yy = "0.05 kg*m^2", zz = "0.06 kg*m^2" }"#,
        r#"inertia = { xx = "0.02 kg*m^2", yy = "0.05 kg*m^2", zz = "0.06 kg*m^2", xz = "0.004 kg*m^2" }"#,
    );
    let c = Scenario::from_toml(&text).unwrap().to_case(None).unwrap();
    let j = c.vehicle.mass.inertia_cg_b();
    assert_eq!((j[0][2], j[2][0], j[0][1]), (-0.004, -0.004, 0.0));
}

#[test]
fn sphere_cone_presets_take_tabulated_coefficients() {
    let text = r#"
[vehicle]
preset = "empty"
[aerodynamics]
model = "coefficients"
C_D = { mach = [0.5, 2.0, 20.0], values = [0.4, 1.0, 0.6] }
C_m_alpha = { mach = [0.5, 20.0], alpha = ["0 deg", "20 deg"], values = [[-0.1, -0.2], [-0.15, -0.25]] }
[stop]
time = "200 s"
"#;
    let rs = rows(text);
    let last = rs.last().unwrap();
    assert!(last.altitude < 119e3 && last.t > 0.0 && rs.iter().all(|r| r.cp_max.is_nan()));
}

#[test]
fn bad_vehicles_are_named_with_their_key() {
    let base = still_air("", "C_D = 0.1", "", 1.0);
    let not_pd = base.replace(r#"xx = "0.02 kg*m^2""#, r#"xx = "-0.02 kg*m^2""#);
    refused(&not_pd, "vehicle.inertia", "is not a valid inertia tensor");
    let triangle = base.replace(r#"zz = "0.06 kg*m^2""#, r#"zz = "0.09 kg*m^2""#);
    refused(&triangle, "vehicle.inertia", "triangle inequality");
    let area = base.replace(r#"reference_area = "0.01 m^2""#, r#"reference_area = "-0.01 m^2""#);
    refused(&area, "vehicle.reference_area", "must be positive, got -0.01 m^2");
    let span = base.replace(r#"reference_span = "0.2 m""#, r#"reference_span = "0 m""#);
    refused(&span, "vehicle.reference_span", "must be positive");
    let no_mass = base.replace("mass = \"2 kg\"\n", "");
    refused(&no_mass, "vehicle.mass", "is missing");
    let geometry = base.replace("model = \"rigid\"\n", "model = \"rigid\"\npreset = \"empty\"\n");
    refused(&geometry, "vehicle.preset", "a rigid vehicle");
    let newtonian = base.replace("model = \"coefficients\"\nC_D = 0.1", "model = \"newtonian\"");
    refused(&newtonian, "aerodynamics.model", "needs a sphere-cone");
    let model = base.replace("model = \"rigid\"", "model = \"brick\"");
    refused(&model, "vehicle.model", "\"brick\" is not one of sphere-cone, rigid");
}

#[test]
fn bad_tables_and_winds_are_named_with_their_key() {
    let with = |aero: &str| still_air("", aero, "", 1.0);
    let unsorted = with("C_D = { mach = [0.5, 0.4], values = [1.0, 2.0] }");
    refused(&unsorted, "aerodynamics.C_D.mach", "must be strictly increasing: entry 1 (0.4) follows 0.5");
    let mismatched = with("C_D = { mach = [0.5, 0.9, 1.2], values = [1.0, 2.0] }");
    refused(&mismatched, "aerodynamics.C_D", "2 values for 3 Mach numbers");
    let rows2 = with(r#"C_m = { mach = [0.5, 0.9], alpha = ["0 deg", "5 deg"], values = [[1.0, 2.0], [1.0]] }"#);
    refused(&rows2, "aerodynamics.C_m", "row 1 of values has 1 entries for 2 angles");
    let no_alpha = with("C_m = { mach = [0.5, 0.9], values = [[1.0, 2.0], [1.0, 3.0]] }");
    refused(&no_alpha, "aerodynamics.C_m.values", "need an `alpha` axis");
    let bare_alpha = with("C_m = { mach = [0.5], alpha = [0.0, 5.0], values = [[1.0, 2.0]] }");
    refused(&bare_alpha, "aerodynamics.C_m", "needs a unit");
    let wrong_model = still_air("", "", "", 1.0).replace("model = \"coefficients\"\n", "model = \"none\"\nC_D = 0.2\n");
    refused(&wrong_model, "aerodynamics.model", "belong to model = \"coefficients\"");
    let repeated = still_air("", "", "", 1.0).replace(
        "[integrator]",
        "[atmosphere.wind_profile]\naltitude = [\"0 m\", \"500 m\", \"500 m\"]\nnorth = [\"0 m/s\", \"1 m/s\", \"2 m/s\"]\n\
         east = [\"0 m/s\", \"0 m/s\", \"0 m/s\"]\ndown = [\"0 m/s\", \"0 m/s\", \"0 m/s\"]\n[integrator]",
    );
    refused(
        &repeated,
        "atmosphere.wind_profile",
        "altitudes must be strictly increasing: entry 2 (500 m) follows 500 m",
    );
    let short = repeated.replace("north = [\"0 m/s\", \"1 m/s\", \"2 m/s\"]", "north = [\"0 m/s\"]");
    refused(&short, "atmosphere.wind_profile", "3 altitudes but 1 north");
    let both = still_air("", "", "", 1.0).replace("[initial]", "[entry]\naltitude = \"100 km\"\n[initial]");
    refused(&both, "entry", "[initial] replaces [entry]");
    let sphere =
        still_air("", "", "", 1.0).replace("model = \"flat\"", "model = \"sphere\"").replace("rotating = false\n", "");
    refused(&sphere, "earth.radius", "is missing");
}

#[test]
fn resolved_rigid_scenarios_read_back_to_the_same_run() {
    let text = still_air(
        "",
        "C_D = { mach = [0.1, 0.5], values = [0.5, 0.7] }\nC_lp = -0.2",
        r#"velocity_ned = ["50 m/s", "0 m/s", "0 m/s"]"#,
        1.0,
    );
    let sc = Scenario::from_toml(&text).unwrap();
    let back = Scenario::from_toml(&sc.to_toml(None).unwrap()).unwrap();
    let (a, b) = (rows(&text), rows(&back.to_toml(None).unwrap()));
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(&b).all(|(x, y)| x
        .to_array()
        .iter()
        .zip(y.to_array())
        .all(|(u, v)| u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan()))));
}
