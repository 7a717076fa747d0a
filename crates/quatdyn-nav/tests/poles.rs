//! No singular place: a great circle straight over the North Pole and a circle across the date line, from the
//! generator's exact increments at 100 Hz with 2-sample updates; errors measured in ECEF (point and q_eb), where
//! neither place is special, and held to the same bounds as anywhere else (the turn case: 0.01 m, 1e-4 m/s).

use quatdyn_nav::trajectory::{generate, Segment, Start};
use quatdyn_nav::{Coning, Ins, NavState, Wgs84};

fn ecef(e: &Wgs84<f64>, s: &NavState<f64>) -> [f64; 3] {
    let (lat, lon, _) = s.position();
    let (_, re) = e.radii(lat);
    let h = s.h;
    [(re + h) * lat.cos() * lon.cos(), (re + h) * lat.cos() * lon.sin(), (re * (1.0 - e.e2) + h) * lat.sin()]
}

fn run(start: Start, segs: &[Segment], wander: bool) -> (f64, f64, f64) {
    let g = generate(&start, segs, 100.0).unwrap();
    let e = Wgs84::<f64>::new();
    let mut ins = Ins::new(g.truth[0], Coning::Samples(2));
    ins.wander_azimuth = wander;
    let (mut dp, mut dv, mut da) = (0.0f64, 0.0f64, 0.0f64);
    for (k, pair) in g.increments.chunks_exact(2).enumerate() {
        ins.step(pair, 0.02, None).unwrap();
        let t = &g.truth[2 * (k + 1)];
        let (p, q) = (ecef(&e, &ins.state), ecef(&e, t));
        dp = dp.max(((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt());
        // velocity and attitude in ECEF axes
        let (v, w) = (ins.state.q_ew.rotate_vector(ins.state.v_w), t.q_ew.rotate_vector(t.v_w));
        dv = dv.max((v - w).norm());
        da = da.max((ins.state.q_ew * ins.state.q_wb).angle_to(&(t.q_ew * t.q_wb)));
    }
    (dp, dv, da.to_degrees())
}

#[test]
fn a_great_circle_over_the_north_pole() {
    // from 89.95°N heading north at 200 m/s for 100 s: over the pole at about 28 s
    let start = Start {
        lat: 89.95f64.to_radians(),
        lon: 30f64.to_radians(),
        h: 1000.0,
        speed: 200.0,
        heading: 0.0,
        pitch: 0.0,
    };
    let (dp, dv, da) = run(start, &[Segment::straight(100.0)], true);
    println!("over the pole: {dp:.2e} m, {dv:.2e} m/s, {da:.2e}°");
    assert!(dp < 0.01 && dv < 1e-4 && da < 1e-6, "{dp} m, {dv} m/s, {da}°");
}

#[test]
fn a_circle_across_the_date_line() {
    // 40°N, 0.005° west of the date line, heading east at 100 m/s and turning 360° in 60 s (radius 955 m)
    let start = Start {
        lat: 40f64.to_radians(),
        lon: 179.995f64.to_radians(),
        h: 500.0,
        speed: 100.0,
        heading: core::f64::consts::FRAC_PI_2,
        pitch: 0.0,
    };
    for wander in [false, true] {
        let (dp, dv, da) = run(start, &[Segment::turn(60.0, core::f64::consts::TAU)], wander);
        println!("across the date line (wander {wander}): {dp:.2e} m, {dv:.2e} m/s, {da:.2e}°");
        assert!(dp < 0.01 && dv < 1e-4 && da < 1e-6, "{dp} m, {dv} m/s, {da}°");
    }
}
