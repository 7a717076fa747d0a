//! A navigator at rest for an hour from exact increments: ω_ib_b = C_bn ω_ie_n and f_b = −C_bn g_n are constant,
//! so the increments are exact, and any drift is the mechanization's own. Thresholds are pyins's
//! (its test_strapdown's stationary case): horizontal < 1e-3 m, vertical < 1e-2 m, horizontal velocity
//! < 1e-6 m/s, attitude < 1e-8°.

use quatdyn_nav::earth::earth_rate_ned;
use quatdyn_nav::{Coning, Increment, Ins, NavState, Vertical, Wgs84};
use quatdyn_rot::UnitQuaternion;

fn run(lat_deg: f64, coning: Coning, wander: bool, vertical: Vertical<f64>) -> (f64, f64, f64, f64) {
    let e = Wgs84::<f64>::new();
    let (lat, lon, h) = (lat_deg.to_radians(), 37.6f64.to_radians(), 150.0);
    let q_nb = UnitQuaternion::from_yaw_pitch_roll(30f64.to_radians(), 5f64.to_radians(), -3f64.to_radians()).unwrap();
    let dt = 0.1;
    let w_b = q_nb.transform_frame(earth_rate_ned(&e, lat));
    let f_b = q_nb.transform_frame([0.0, 0.0, -e.gravity(lat, h)]);
    let inc = Increment { delta_theta_b: (w_b * dt).0, delta_v_b: (f_b * dt).0 };
    let start = NavState::from_geodetic(lat, lon, h, [0.0; 3], q_nb).unwrap();
    let mut ins = Ins::new(start, coning);
    ins.wander_azimuth = wander;
    ins.vertical = vertical;
    let n = coning.samples();
    let samples = vec![inc; n];
    for _ in 0..(36_000 / n) {
        ins.step(&samples, dt * n as f64, None).unwrap();
    }
    let s = ins.state;
    // compared in ECEF, where a pole is a place like any other: the point, and the body's attitude q_eb
    let (la, lo, _) = s.position();
    let (p0, p1) = (ecef(&e, lat, lon, h), ecef(&e, la, lo, h));
    let up = [lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin()];
    let d = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
    let along = d[0] * up[0] + d[1] * up[1] + d[2] * up[2];
    let horizontal = (d.iter().map(|x| x * x).sum::<f64>() - along * along).max(0.0).sqrt();
    let v = s.v_w; // horizontal speed is the same in w and NED
    let q_eb0 = start.q_ew * start.q_wb;
    let attitude = (s.q_ew * s.q_wb).angle_to(&q_eb0).to_degrees();
    ((s.h - h).abs(), horizontal, v[0].hypot(v[1]), attitude)
}

/// ECEF of geodetic coordinates (Groves eq. 2.112), an independent spelling of the position quaternion's point.
fn ecef(e: &Wgs84<f64>, lat: f64, lon: f64, h: f64) -> [f64; 3] {
    let (_, re) = e.radii(lat);
    [(re + h) * lat.cos() * lon.cos(), (re + h) * lat.cos() * lon.sin(), (re * (1.0 - e.e2) + h) * lat.sin()]
}

#[test]
fn an_hour_at_rest_at_55_north_stays_put() {
    for (coning, wander) in [(Coning::Samples(1), false), (Coning::Samples(2), false), (Coning::Samples(4), true)] {
        let (dh, dp, dv, da) = run(55.0, coning, wander, Vertical::Free);
        assert!(
            dp < 1e-3 && dh < 1e-2 && dv < 1e-6 && da < 1e-8,
            "{coning:?}: {dp:e} m, {dh:e} m, {dv:e} m/s, {da:e}°"
        );
    }
}

#[test]
fn at_rest_on_the_pole_and_on_the_equator() {
    for lat in [90.0, -90.0, 0.0, 89.999] {
        let (dh, dp, dv, da) = run(lat, Coning::Samples(2), true, Vertical::Held);
        assert!(dp < 1e-3 && dh < 1e-2 && dv < 1e-6 && da < 1e-8, "{lat}: {dp:e} m, {dh:e} m, {dv:e} m/s, {da:e}°");
    }
}
