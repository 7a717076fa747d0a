//! gnss-ins-sim's issue 43 case: 100 m/s north, then a 180° level turn in 10 s (3.2 g), 60 s in all, from perfect
//! sensors at 100 Hz with 2-sample updates. Its own generator leaves 4.7 m and 0.314 m/s of error; from exact
//! increments the mechanization must stay within 0.01 m and 1e-4 m/s. The truth is the generator's; its track is
//! checked below against the turn's geometry (a semicircle of radius V/ψ̇).

use quatdyn_nav::trajectory::{generate, Generated, Segment, Start};
use quatdyn_nav::{Coning, Ins, Wgs84};

fn case() -> Generated {
    let start =
        Start { lat: 32f64.to_radians(), lon: 120f64.to_radians(), h: 0.0, speed: 100.0, heading: 0.0, pitch: 0.0 };
    let segs = [Segment::straight(20.0), Segment::turn(10.0, core::f64::consts::PI), Segment::straight(30.0)];
    generate(&start, &segs, 100.0).unwrap()
}

fn errors(g: &Generated, coning: Coning, exact: bool, sculling: bool) -> (f64, f64) {
    let mut ins = Ins::new(g.truth[0], coning);
    ins.exact_rotation = exact;
    ins.sculling = sculling;
    let n = coning.samples();
    let (mut dp, mut dv) = (0.0f64, 0.0f64);
    let e = Wgs84::<f64>::new();
    for (k, chunk) in g.increments.chunks_exact(n).enumerate() {
        ins.step(chunk, 0.01 * n as f64, None).unwrap();
        let truth = &g.truth[(k + 1) * n];
        let (la, lo, _) = ins.state.position();
        let (lt, lot, _) = truth.position();
        let (rn, re) = e.radii(lt);
        let horiz = ((la - lt) * rn).hypot((lo - lot) * re * lt.cos());
        dp = dp.max(horiz.hypot(ins.state.h - truth.h));
        let (v, vt) = (ins.state.v_ned(), truth.v_ned());
        dv = dv.max(((v[0] - vt[0]).powi(2) + (v[1] - vt[1]).powi(2) + (v[2] - vt[2]).powi(2)).sqrt());
    }
    (dp, dv)
}

#[test]
fn the_turn_from_perfect_sensors_errs_by_millimetres() {
    let g = case();
    let (dp, dv) = errors(&g, Coning::Samples(2), true, true);
    println!("2-sample, exact rotation compensation: {dp:.3e} m, {dv:.3e} m/s");
    assert!(dp < 0.01 && dv < 1e-4, "{dp} m, {dv} m/s");
    let (dp2, dv2) = errors(&g, Coning::Samples(2), false, true);
    println!("2-sample, second-order rotation compensation: {dp2:.3e} m, {dv2:.3e} m/s");
    assert!(dp2 > dp && dv2 > dv);
}

#[test]
fn the_generator_is_consistent_with_its_truth() {
    // 2000 m north, a semicircle 2V/ψ̇ = 636.6 m wide to the east, then 3000 m south: the end is 1000 m south
    // and 636.6 m east of the start, heading south at 100 m/s in the wander frame
    let g = case();
    let (start, end) = (&g.truth[0], g.truth.last().unwrap());
    assert!((end.v_w[0] + 100.0).abs() < 1e-9 && end.v_w[1].abs() < 1e-9, "{:?}", end.v_w);
    assert_eq!(g.increments.len(), 6000);
    let e = Wgs84::<f64>::new();
    let ((la0, lo0, _), (la1, lo1, _)) = (start.position(), end.position());
    let (rn, re) = e.radii(la0);
    let (north, east) = ((la1 - la0) * rn, (lo1 - lo0) * re * la0.cos());
    let width = 2.0 * 100.0 / (core::f64::consts::PI / 10.0);
    assert!((north + 1000.0).abs() < 0.5 && (east - width).abs() < 0.5, "{north} m north, {east} m east");
}
