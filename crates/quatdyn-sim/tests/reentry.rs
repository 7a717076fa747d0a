//! The re-entry study against analytic laws: Allen & Eggers (NACA TR 1381), the linear pitch oscillator, the
//! Tobak–Allen amplitude law (NACA TN 4275, 1958; Allen, NACA TN 4048, 1957), and the qualitative behaviour of
//! the three cases of seed 001. Scenario parsing and its errors.

use core::f64::consts::{E, TAU};

use quatdyn_dyn::ode::{Method, Options};
use quatdyn_sim::aero::{Aerodynamics, CpMax, NewtonianAero, PitchDamping, SphereCone};
use quatdyn_sim::atmosphere::ussa76;
use quatdyn_sim::entry::{captive_attitude, FlightCondition, G0};
use quatdyn_sim::scenario::Scenario;
use quatdyn_sim::summary::{column_index, Summary};
use quatdyn_sim::table::N_COLUMNS;
use quatdyn_sim::vehicle::{Layer, VehicleSpec};
use quatdyn_sim::SimError;

fn col(name: &str) -> usize {
    column_index(name).unwrap()
}

/// The output table as plain rows indexed by [`col`] (the way a user of the Python table reads it).
fn run(text: &str, case: Option<&str>) -> (quatdyn_sim::entry::EntryCase, Vec<[f64; N_COLUMNS]>, Summary) {
    let sc = Scenario::from_toml(text).unwrap();
    let case = sc.to_case(case).unwrap();
    let traj = case.run().unwrap();
    let rows = case.table(&traj).unwrap().iter().map(|r| r.to_array()).collect();
    let s = Summary::new(&case, &traj, &case.step_table(&traj).unwrap());
    (case, rows, s)
}

/// Parabola through the three samples around the maximum of column k: (x at peak, peak value).
fn refined_peak(rows: &[[f64; N_COLUMNS]], k: usize, x: usize) -> (f64, f64) {
    let i = (1..rows.len() - 1).max_by(|&a, &b| rows[a][k].total_cmp(&rows[b][k])).unwrap();
    let (x0, x1, x2) = (rows[i - 1][x], rows[i][x], rows[i + 1][x]);
    let (y0, y1, y2) = (rows[i - 1][k], rows[i][k], rows[i + 1][k]);
    let d = (x0 - x1) * (x0 - x2) * (x1 - x2);
    let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
    let b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
    let c = y1 - a * x1 * x1 - b * x1;
    let xv = -b / (2.0 * a);
    (xv, c - b * b / (4.0 * a))
}

#[test]
fn allen_eggers_ballistic_entry() {
    // NACA TR 1381 (Allen & Eggers 1958): constant C_D, no lift, no gravity, ρ = ρ0 e^(−h/H), straight path at γ:
    // V = V_E exp[−ρ0 H e^(−h/H) / (2 β sin γ)], peak deceleration V_E² sin γ/(2 e H) at h* = H ln(ρ0 H/(β sin γ)).
    let text = include_str!("data/allen_eggers.toml");
    let (case, rows, _) = run(text, None);
    let (rho0, h_s, sg) = (1.225, 7200.0, 25f64.to_radians().sin());
    let beta = case.vehicle.mass.mass() / (0.05 * case.vehicle.geometry().unwrap().reference_area());
    let k = rho0 * h_s / (2.0 * beta * sg);
    let v_e = 7000.0 * (k * (-120e3 / h_s).exp()).exp();
    let (ih, iv) = (col("altitude"), col("speed"));
    let mut worst = 0.0f64;
    for r in &rows {
        let v = v_e * (-k * (-r[ih] / h_s).exp()).exp();
        worst = worst.max((r[iv] - v).abs() / v);
    }
    println!("Allen-Eggers: V(h) worst relative error {worst:.2e}");
    // measured 9.5e-14 (DOP853 at the scenario's rtol 1e-12 on the exact exponential atmosphere)
    assert!(worst < 1e-11, "V(h) relative error {worst:.2e} (measured 9.5e-14)");
    let (h_peak, n_peak) = refined_peak(&rows, col("axial_load"), ih);
    let a_peak = v_e * v_e * sg / (2.0 * E * h_s);
    let h_star = h_s * (rho0 * h_s / (beta * sg)).ln();
    println!(
        "Allen-Eggers: peak {:.6} vs {a_peak:.6} m/s² ({:.2e}), at {h_peak:.1} vs {h_star:.1} m ({:.2e})",
        n_peak * G0,
        (n_peak * G0 - a_peak).abs() / a_peak,
        (h_peak - h_star).abs() / h_star
    );
    // measured 2.1e-11 and 8.7e-7 (the altitude from a parabola through 2 ms samples: 2 mm at 2.1 km)
    let (e_peak, e_alt) = (((n_peak * G0) - a_peak).abs() / a_peak, (h_peak - h_star).abs() / h_star);
    assert!(e_peak < 1e-9, "peak {} vs {a_peak} m/s²: {e_peak:.2e} (measured 2.1e-11)", n_peak * G0);
    assert!(e_alt < 1e-5, "altitude {h_peak} vs {h_star} m: {e_alt:.2e} (measured 8.7e-7)");
}

/// A sharp 10° cone, uniform shell, no base, for closed-form Newtonian derivatives.
fn sharp_cone() -> (quatdyn_sim::vehicle::Vehicle, NewtonianAero) {
    let shape = SphereCone::new(10f64.to_radians(), 0.25, 0.0).unwrap();
    let layer = Layer { density: 1500.0, thickness: 0.01 };
    let spec = VehicleSpec {
        name: "sharp".into(),
        shape,
        shell_nose: layer,
        shell_base: layer,
        base: Some(Layer { density: 2700.0, thickness: 0.004 }),
        window: None,
        components: vec![quatdyn_sim::vehicle::Component {
            name: "ballast".into(),
            mass: 40.0,
            station: 0.5,
            shape: quatdyn_sim::vehicle::Shape::Cylinder { radius: 0.08, length: 0.3 },
        }],
    };
    let v = spec.build().unwrap();
    let aero = NewtonianAero::new(shape, CpMax::Fixed(2.0), PitchDamping::Coefficient(0.0), 0.0).unwrap();
    (v, aero)
}

#[test]
fn pitch_frequency_at_a_fixed_flight_condition() {
    // Linear theory: I_t α̈ = C_mα q S d α, so ω = √(−C_mα q S d / I_t). For the Newtonian sharp cone
    // (C_p,max = 2) C_Nα = 2 cos²θ_c and the centre of pressure is (2/3) L / cos²θ_c behind the apex, so about the
    // CG C_mα = −C_Nα (x_cp − x_cg)/d — all closed form, independent of the surface integration.
    let (v, aero) = sharp_cone();
    let th = 10f64.to_radians();
    let g = aero.geometry;
    let x_cg = -v.mass.cg_b()[0];
    let x_cp = 2.0 / 3.0 * g.length() / th.cos().powi(2);
    let cma = -2.0 * th.cos().powi(2) * (x_cp - x_cg) / g.reference_length();
    let air = ussa76(40e3).unwrap();
    let speed = 4000.0;
    let q = 0.5 * air.density * speed * speed;
    let i_t = v.mass.principal_axes().moments[1];
    let omega = (-cma * q * g.reference_area() * g.reference_length() / i_t).sqrt();
    let opts = Options { method: Method::Dop853, rtol: 1e-10, atol: 1e-12, ..Options::default() };
    let period = TAU / omega;
    let sol = captive_attitude(
        &v,
        &Aerodynamics::Newtonian(aero),
        FlightCondition { air, speed },
        1f64.to_radians(),
        [0.0; 3],
        10.0 * period,
        &opts,
    )
    .unwrap();
    // pitch rate q(t) = ω_y: its upward zero crossings are one period apart
    let mut ups = Vec::new();
    for w in sol.t.windows(2).zip(sol.y.windows(2)) {
        let (t, y) = w;
        if y[0][5] < 0.0 && y[1][5] >= 0.0 {
            ups.push(t[0] + (t[1] - t[0]) * (-y[0][5]) / (y[1][5] - y[0][5]));
        }
    }
    assert!(ups.len() >= 8, "{} crossings", ups.len());
    let measured = TAU * (ups.len() - 1) as f64 / (ups.last().unwrap() - ups[0]);
    println!("pitch frequency: simulated {measured:.6} rad/s vs linear theory {omega:.6} rad/s");
    // measured 7.3e-5: the 1° oscillation is not quite linear (the frequency falls with amplitude as ~α²); the
    // bound is twice that, below the 5e-4 a 0.1 % error in the restoring moment would add
    let e = (measured - omega).abs() / omega;
    assert!(e < 1.5e-4, "measured {measured} rad/s vs {omega} rad/s: {e:.2e} (measured 7.3e-5)");
}

#[test]
fn tobak_allen_amplitude_law() {
    // Tobak & Allen (NACA TN 4275, 1958; Allen, NACA TN 4048, 1957): for a non-spinning body with slowly varying
    // coefficients, α̈ + c α̇ + ω² α = 0 with ω² = −C_mα q S d/I_t and c = q S (C_Nα − C_A)/(m V) −
    // q S d² C_mq /(2 I_t V); the WKB envelope is α_env ∝ ω^(−1/2) exp(−½∫c dt) ∝ (q|C_mα|)^(−1/4) × damping.
    let text = r#"
        [attitude]
        total_angle_of_attack = "3 deg"
        spin_rate = "0 rev/s"
        [output]
        interval = "0.001 s"
        [stop]
        altitude = "15 km"
    "#;
    let (case, rows, _) = run(text, Some("warhead"));
    let aero = match &case.aero {
        Aerodynamics::Newtonian(n) => n.clone(),
        _ => unreachable!(),
    };
    let m = &case.vehicle.mass;
    let cg = m.cg_b();
    let g = aero.geometry;
    let (s_ref, d) = (g.reference_area(), g.reference_length());
    let i_t = m.principal_axes().moments[1];
    let (ia, iq, iv, im, ih) =
        (col("alpha_total"), col("dynamic_pressure"), col("speed"), col("mach"), col("altitude"));
    // derivatives per unit C_p,max (all Newtonian coefficients scale with it)
    let (cna, cma) = aero.slopes(&cg, 20.0);
    let c0 = aero.static_coefficients(0.0, &cg, 20.0);
    let cmq = aero.newtonian_cmq(&cg, 20.0);
    let cp20 = aero.cp_max_at(20.0);
    // the law's prediction, integrated along the simulated trajectory
    let mut log_damp = vec![0.0; rows.len()];
    for i in 1..rows.len() {
        let c = |r: &[f64; N_COLUMNS]| {
            let k = aero.cp_max_at(r[im]) / cp20;
            let (q, v) = (r[iq], r[iv]);
            q * s_ref * k * (cna - c0.c_a) / (m.mass() * v) - q * s_ref * d * d * k * cmq / (2.0 * i_t * v)
        };
        let dt = rows[i][0] - rows[i - 1][0];
        log_damp[i] = log_damp[i - 1] - 0.25 * (c(&rows[i]) + c(&rows[i - 1])) * dt;
    }
    let omega = |r: &[f64; N_COLUMNS]| (-cma * aero.cp_max_at(r[im]) / cp20 * r[iq] * s_ref * d / i_t).sqrt();
    // local maxima of α_t between 70 and 25 km; normalize at the first
    let peaks: Vec<usize> = (1..rows.len() - 1)
        .filter(|&i| rows[i][ia] > rows[i - 1][ia] && rows[i][ia] >= rows[i + 1][ia])
        .filter(|&i| rows[i][ih] < 70e3 && rows[i][ih] > 25e3)
        .collect();
    // 126 peaks measured: one per pitch period, so a change of frequency or of the trajectory shows here
    assert!((120..=132).contains(&peaks.len()), "{} peaks (measured 126)", peaks.len());
    let i0 = peaks[0];
    let mut worst = 0.0f64;
    for &i in &peaks {
        let pred = rows[i0][ia] * (omega(&rows[i0]) / omega(&rows[i])).sqrt() * (log_damp[i] - log_damp[i0]).exp();
        worst = worst.max((rows[i][ia] - pred).abs() / pred);
    }
    println!("Tobak-Allen: {} peaks, worst relative envelope error {worst:.4}", peaks.len());
    // measured 1.62 %: the WKB law's own error (coefficients vary within a period), not integration noise,
    // so the margin is 1.5×
    assert!(worst < 0.025, "worst relative envelope error {worst:.4} (measured 0.0162)");
    // the envelope does shrink by more than the damping-free law alone between 70 and 25 km
    let last = *peaks.last().unwrap();
    assert!(rows[last][ia] < 0.5 * rows[i0][ia]);
}

#[test]
fn the_three_cases_of_seed_001() {
    // the empty cone entering with no α stays at α = 0 when nothing turns its path (flat, no gravity) ...
    let (ia, ih) = (col("alpha_total"), col("altitude"));
    let flat =
        "[attitude]\ntotal_angle_of_attack = \"0 deg\"\n[earth]\nmodel = \"flat\"\nrotating = false\ng = \"0 m/s^2\"";
    let (_, rows, _) = run(flat, Some("empty"));
    let max_flat = rows.iter().map(|r| r[ia]).fold(0.0, f64::max);
    // (the residue is the integrator's: atol = 1e-8 rad/s on the transverse rates at peak q)
    assert!(max_flat < 1e-3, "empty cone on a straight path: α up to {max_flat}°");
    // ... and on the round, rotating Earth only the turn of the path above the sensible atmosphere (the local
    // vertical turns 0.5° in the first 60 km of range) tilts the spin-stabilized body, which then weathervanes
    let (_, rows, empty) = run("[attitude]\ntotal_angle_of_attack = \"0 deg\"", Some("empty"));
    let max_all = rows.iter().map(|r| r[ia]).fold(0.0, f64::max);
    let max_low = rows.iter().filter(|r| r[ih] < 30e3).map(|r| r[ia]).fold(0.0, f64::max);
    assert!(max_all < 0.7 && max_low < 0.02, "empty cone α up to {max_all}°, {max_low}° below 30 km");
    let de = empty.derivatives.unwrap();
    assert!(de.trim_angle.abs() < 1e-9 && empty.cg_offset < 1e-12);
    // the window shifts the CG off the axis and tilts the principal axes: a trim angle and coning
    let (_, _, window) = run("", Some("window"));
    let dw = window.derivatives.unwrap();
    assert!(window.cg_offset > 1e-3 && window.principal_axis_tilt > 1e-3);
    assert!(dw.trim_angle > 2e-4, "trim {}", dw.trim_angle);
    // entering with no α, the spinning window case cones about the velocity at a nearly constant α_t equal to its
    // static trim once the transients have died out (20–10 km); the empty cone has nothing to trim it
    let (_, rows_w0, _) = run("[attitude]\ntotal_angle_of_attack = \"0 deg\"", Some("window"));
    let band = |rows: &[[f64; N_COLUMNS]]| {
        rows.iter()
            .filter(|r| r[ih] < 20e3 && r[ih] > 10e3)
            .fold((f64::INFINITY, 0.0f64), |(l, h), r| (l.min(r[ia]), h.max(r[ia])))
    };
    let (lo, hi) = band(&rows_w0);
    let trim = dw.trim_angle.to_degrees();
    assert!(lo > 0.8 * hi && (hi - trim).abs() < 0.2 * trim, "coning at {lo}°..{hi}°, trim {trim}°");
    let (_, rows_e0, _) = run("[attitude]\ntotal_angle_of_attack = \"0 deg\"", Some("empty"));
    assert!(band(&rows_e0).1 < 0.01 * trim);
    // the warhead moves the CG forward: larger static margin, higher pitch frequency than the window case
    let (case_h, _, warhead) = run("", Some("warhead"));
    let dh = warhead.derivatives.unwrap();
    assert!(warhead.cg_station < window.cg_station - 0.05);
    assert!(dh.static_margin > dw.static_margin + 0.1);
    let case_w = Scenario::from_toml("").unwrap().to_case(Some("window")).unwrap();
    let freq = |case: &quatdyn_sim::entry::EntryCase, d: &quatdyn_sim::summary::Derivatives| {
        let g = *case.vehicle.geometry().unwrap();
        (-d.c_m_alpha * g.reference_area() * g.reference_length() / case.vehicle.mass.principal_axes().moments[1])
            .sqrt()
    };
    assert!(freq(&case_h, &dh) > 1.05 * freq(&case_w, &dw));
    // ballistic coefficient of the warhead case in the issue's range (5–30 t/m²)
    assert!(dh.ballistic_coefficient > 5e3 && dh.ballistic_coefficient < 30e3);
    assert_eq!(warhead.stopped_by, "altitude");
    assert!(warhead.final_altitude.abs() < 1e-3);
}

#[test]
fn scenario_errors_name_the_key() {
    // (text, key path, part of the reason, line of the span, the value as written)
    let comp = "[[vehicle.component]]\nname = \"w\"\nshape = \"cylinder\"\nmass = \"10 kg\"\nstation = \"0.9 m\"\nradius = \"0.1 m\"\nlength = \"0.1 m\"";
    let window = "[vehicle]\npreset = \"window\"\n[vehicle.window]\nslant_start = \"0.01 m\"\nslant_end = \"0.3 m\"\nazimuth_start = \"0 deg\"\nazimuth_end = \"30 deg\"\ndensity = \"2000 kg/m^3\"\nthickness = \"1 cm\"";
    type Case<'a> = (&'a str, &'a str, &'a str, Option<usize>, Option<&'a str>);
    let cases: &[Case<'_>] = &[
        ("[entry]\naltitude = \"7 km/s\"", "entry.altitude", "is a speed, expected a length", Some(2), Some("\"7 km/s\"")),
        ("[entry]\naltitud = \"120 km\"", "entry.altitud", "unknown field `altitud`", Some(2), Some("altitud")),
        ("[entry]\nspeed = 7000", "entry.speed", "needs a unit", Some(2), Some("7000")),
        ("[entry]\nspeed = \"7 furlongs\"", "entry.speed", "unknown unit 'furlongs'", Some(2), None),
        // without a preset a vehicle section needs geometry and shell (docs/reentry.md)
        (comp, "vehicle.geometry", "is missing: without a preset", Some(1), None),
        (
            "[vehicle]\npreset = \"warhead\"\n[[vehicle.component]]\nname = \"w\"\nshape = \"cylinder\"\nmass = \"10 kg\"",
            "vehicle.component.w.station",
            "missing field `station`",
            Some(3),
            None,
        ),
        (
            "[vehicle]\npreset = \"warhead\"\n[[vehicle.component]]\nname = \"w\"\nshape = \"cylinder\"\nmass = \"10 kg\"\nstation = \"0.5 m\"",
            "vehicle.component.w.radius",
            "shape \"cylinder\" needs it",
            Some(3),
            None,
        ),
        ("[vehicle]\npreset = \"full\"", "vehicle.preset", "is not one of empty, window, warhead", Some(2), Some("\"full\"")),
        ("[earth]\nmodel = \"flat\"", "earth.rotating", "rotating = false", Some(1), None),
        (window, "vehicle", "window slant range", Some(1), None),
        ("[integrator]\nmethod = \"rk4\"", "integrator.method", "needs a step", Some(2), Some("\"rk4\"")),
        ("[integrator]\nmax_step = \"1e-9 s\"", "integrator.max_step", "needs more than", Some(2), Some("\"1e-9 s\"")),
        ("[stop]\ntime = \"-1 s\"", "stop.time", "must be positive", Some(2), Some("\"-1 s\"")),
    ];
    for &(text, path, why, line, value) in cases {
        let e = match Scenario::from_toml(text) {
            Err(SimError::Scenario(e)) => e,
            other => panic!("expected a scenario error for {text:?}, got {other:?}"),
        };
        assert!(e.path == path && e.reason.contains(why), "{text:?}: {} / {}", e.path, e.reason);
        assert_eq!(e.span.map(|s| s.0.line), line, "{text:?}: {e:?}");
        if value.is_some() {
            assert_eq!(e.value.as_deref(), value, "{text:?}");
        }
    }
}

#[test]
fn scenario_round_trip_and_units() {
    let sc = Scenario::from_toml("[entry]\naltitude = \"394000 ft\"\nspeed = \"22966 ft/s\"\nlatitude = \"0.5 rad\"")
        .unwrap();
    assert!((sc.entry.as_ref().unwrap().altitude.0 - 120_091.2).abs() < 1e-6);
    assert!((sc.entry.as_ref().unwrap().speed.0 - 7000.0).abs() < 0.05);
    let out = sc.to_toml(Some("warhead")).unwrap();
    let back = Scenario::from_toml(&out).unwrap();
    assert_eq!(back.entry.as_ref().unwrap().altitude, sc.entry.as_ref().unwrap().altitude);
    let a = back.to_case(None).unwrap().vehicle.mass;
    let b = sc.to_case(Some("warhead")).unwrap().vehicle.mass;
    assert!((a.mass() - b.mass()).abs() < 1e-12 && (a.cg_b()[0] - b.cg_b()[0]).abs() < 1e-12);
    assert!(out.contains("half_angle") && out.contains(" m\""));
}

#[test]
fn figures_of_merit_do_not_depend_on_the_output_interval() {
    // issue 16 (11): at a 1 s output interval the α envelope at 30 km read 1.09° against 1.38° at 2 ms, and the
    // peak load 52.32 against 52.57 g — the summary now comes from the integrator's own steps
    // the fuze range too: an event on the dense output, whatever the output interval
    let window =
        "[vehicle]\npreset = \"warhead\"\n[vehicle.window]\nslant_start = \"1.05 m\"\nslant_end = \"1.35 m\"\n\
                  azimuth_start = \"-30 deg\"\nazimuth_end = \"30 deg\"\ndensity = \"1900 kg/m^3\"\n\
                  thickness = \"20 mm\"\nfuze_range = \"3 km\"\n";
    let base = format!("{window}[integrator]\nrtol = 1e-7\natol = 1e-7\n[output]\ninterval = ");
    let (_, _, fine) = run(&format!("{base}\"2 ms\"\n"), None);
    let (_, rows, coarse) = run(&format!("{base}\"1 s\"\n"), None);
    assert!(rows.len() < 200, "{} output rows", rows.len());
    let bits = |s: &Summary| s.items().into_iter().map(|(k, v, u)| (k, v.to_bits(), u)).collect::<Vec<_>>();
    assert_eq!(bits(&fine), bits(&coarse));
    assert!(coarse.fuze_altitude > 0.0 && coarse.fuze_altitude < 3000.0, "{}", coarse.fuze_altitude);
    assert!(coarse.peak_axial_load_g > 40.0 && coarse.alpha_envelope[1].1 > 0.0);
}
