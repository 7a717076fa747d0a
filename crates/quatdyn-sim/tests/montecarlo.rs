//! Monte Carlo support: parameters by key and their replacement, the CG-offset and attitude-error keys against
//! geometry worked by hand, failures reported per run, and a chunk equal to its runs one by one.

use quatdyn_sim::montecarlo::{decimate, run_chunk, run_values, ChunkSpec, ImpactFrame, Template, FIGURES};
use quatdyn_sim::scenario::Scenario;
use quatdyn_sim::table::Row;

const FAST: &str = r#"
[vehicle]
preset = "warhead"
[output]
interval = "0.05 s"
[integrator]
rtol = 1e-6
atol = 1e-6
"#;

fn template(text: &str) -> Template {
    Template::new(&Scenario::from_toml(text).unwrap()).unwrap()
}

#[test]
fn every_dimensional_key_is_listed_in_si_and_replaced_exactly() {
    let t = template(FAST);
    let p = t.parameters();
    let get = |k: &str| p.iter().find(|p| p.key == k).unwrap_or_else(|| panic!("no key {k}"));
    // the preset's documented values (docs/reentry.md), in SI
    assert_eq!(get("vehicle.component.warhead.mass").value, 120.0);
    assert_eq!(get("vehicle.component.warhead.mass").unit, "kg");
    assert_eq!(get("vehicle.shell.thickness_nose").value, 0.03);
    assert_eq!(get("entry.speed").unit, "m/s");
    assert_eq!(get("atmosphere.density_scale").unit, "");
    assert_eq!(get("attitude.spin_rate").value, 2.0 * core::f64::consts::TAU);
    assert!(p.iter().all(|p| p.value.is_finite()));
    // values are set as they are: awkward doubles arrive bit for bit
    for v in [0.1 + 0.2, -0.436_332_312_998_582_4, 1e-300, -1.234_567_890_123_456_7] {
        let s = t
            .with_values(&[("entry.flight_path_angle".into(), v), ("atmosphere.density_scale".into(), v.abs())])
            .unwrap();
        assert_eq!(s.entry.unwrap().flight_path_angle.0.to_bits(), v.to_bits());
        assert_eq!(s.atmosphere.density_scale.to_bits(), v.abs().to_bits());
    }
    let s = t.with_values(&[("vehicle.component.warhead.mass".into(), 100.0)]).unwrap();
    assert_eq!(s.vehicle.component.iter().find(|c| c.name == "warhead").unwrap().mass.0, 100.0);
    let e = t.with_values(&[("vehicle.component.warhed.mass".into(), 1.0)]).unwrap_err().to_string();
    assert_eq!(e, "vehicle.component.warhed.mass: is not a number of the resolved scenario");
    let e = t.with_values(&[("integrator.method".into(), 1.0)]).unwrap_err().to_string();
    assert_eq!(e, "integrator.method: is not a number of the resolved scenario");
}

#[test]
fn cg_offset_moves_the_cg_and_keeps_the_inertia_about_it() {
    let t = template(FAST);
    let nominal = Scenario::from_toml(FAST).unwrap().to_case(None).unwrap();
    let s = t.with_values(&[("vehicle.cg_offset.y".into(), 2e-3), ("vehicle.cg_offset.z".into(), -1e-3)]).unwrap();
    let moved = s.to_case(None).unwrap();
    let (c0, c1) = (nominal.vehicle.mass.cg_b(), moved.vehicle.mass.cg_b());
    assert_eq!(c1[0], c0[0]);
    assert!((c1[1] - c0[1] - 2e-3).abs() < 1e-18 && (c1[2] - c0[2] + 1e-3).abs() < 1e-18);
    assert_eq!(nominal.vehicle.mass.inertia_cg_b(), moved.vehicle.mass.inertia_cg_b());
    assert_eq!(nominal.vehicle.mass.mass(), moved.vehicle.mass.mass());
}

#[test]
fn rotation_error_about_a_transverse_axis_adds_to_the_angle_of_attack() {
    // from α_t = 0 a body turn by δ about y_b puts the nose δ off the velocity: α_t = |δ| (no matter the axis
    // in the y–z plane); a turn about x_b leaves α_t at 0
    let zero = format!("{FAST}\n[attitude]\ntotal_angle_of_attack = \"0 deg\"\n");
    let t = template(&zero);
    let first_alpha = |kv: &[(String, f64)]| {
        let case = t.with_values(kv).unwrap().to_case(None).unwrap();
        let y0 = case.initial_state().unwrap();
        let mut c = case.clone();
        c.stop.time = 1e-3;
        let traj = c.run().unwrap();
        let rows = c.table(&traj).unwrap();
        (y0, rows[0].alpha_total)
    };
    let d = 0.03_f64;
    let (_, a) = first_alpha(&[("attitude.rotation_error.y".into(), d)]);
    assert!((a - d.to_degrees()).abs() < 1e-9, "{a}");
    let (_, a) =
        first_alpha(&[("attitude.rotation_error.y".into(), d * 0.6), ("attitude.rotation_error.z".into(), d * 0.8)]);
    assert!((a - d.to_degrees()).abs() < 1e-9, "{a}");
    let (_, a) = first_alpha(&[("attitude.rotation_error.x".into(), 0.5)]);
    assert!(a.abs() < 1e-9, "{a}");
}

#[test]
fn chunk_equals_its_runs_alone_and_failures_are_recorded() {
    let t = template(FAST);
    let keys = vec!["entry.flight_path_angle".to_string(), "vehicle.shell.thickness_nose".to_string()];
    let alts = [30e3, 10e3];
    let nominal = Scenario::from_toml(FAST).unwrap().to_case(None).unwrap();
    let traj = nominal.run().unwrap();
    let frame = ImpactFrame::at_end(&nominal, &nominal.step_table(&traj).unwrap()).unwrap();
    let setters = t.setters(&keys).unwrap();
    let spec = ChunkSpec { setters: &setters, frame: Some(frame), alpha_altitudes: &alts };
    // the second run has a negative shell: the vehicle is invalid, the run fails with the reason
    let values = [-0.44, 0.03, -0.43, -0.001, -0.45, 0.031];
    let out = run_chunk(&t, &spec, &values, &[None, None, Some(0.5)]);
    assert_eq!(out.len(), 3);
    assert_eq!(out[0].figures.len(), FIGURES.len() + 2);
    let e = out[1].result.as_ref().unwrap_err();
    assert!(e.contains("shell") && e.contains("positive"), "{e}");
    assert!(out[1].figures.iter().all(|x| x.is_nan()));
    for (i, o) in out.iter().enumerate() {
        let alone = run_values(&t, &spec, &values[2 * i..2 * i + 2], o.history.as_ref().map(|_| 0.5));
        assert_eq!(alone.result, o.result);
        assert!(alone.figures.iter().zip(&o.figures).all(|(a, b)| a.to_bits() == b.to_bits()));
    }
    let h = out[2].history.as_ref().unwrap();
    assert!(h.windows(2).all(|w| w[1].t - w[0].t >= 0.5 - 1e-9 || w[1].t == h.last().unwrap().t));
    // the nominal's own impact is the footprint's origin; a steeper entry lands short (downrange < 0)
    let same = run_values(&t, &spec, &[entry_fpa(&nominal), 0.03], None);
    let i_down = FIGURES.iter().position(|f| f.0 == "downrange").unwrap();
    assert!(same.figures[i_down].abs() < 1e-6, "{}", same.figures[i_down]);
    assert!(out[2].figures[i_down] < -100.0, "{}", out[2].figures[i_down]);
}

#[test]
fn decimation_keeps_first_last_and_spacing() {
    let rows: Vec<Row> = (0..101).map(|i| Row { t: i as f64 * 0.01, ..Row::NAN }).collect();
    let d = decimate(&rows, 0.1);
    let t: Vec<f64> = d.iter().map(|r| r.t).collect();
    assert_eq!(t.len(), 11);
    assert_eq!(t[0], 0.0);
    assert_eq!(*t.last().unwrap(), 1.0);
    assert_eq!(decimate(&rows, 1e-12).len(), rows.len());
}

fn entry_fpa(case: &quatdyn_sim::entry::EntryCase) -> f64 {
    match case.start {
        quatdyn_sim::entry::Start::Entry { entry, .. } => entry.flight_path_angle,
        quatdyn_sim::entry::Start::Initial(_) => panic!("the study's nominal starts from [entry]"),
    }
}
