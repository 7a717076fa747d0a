//! The signs of ω_ie, ω_en and the Coriolis term, against an inertial computation: a path given in geodetic
//! coordinates is put into ECEF and then ECI by quatdyn-frames (an independent geodesy), its inertial
//! acceleration taken by finite differences, and brought into NED. The mechanization's velocity equation
//! (Groves eq. 5.53, with gravity split off) says a_n = v̇_n + (2ω_ie + ω_en) × v_n + C_ne ω_ie × (ω_ie × r_e).
//! NaveGo's issues 12, 87, 91 and 134 were sign or epoch bugs of exactly these terms.

use quatdyn_frames::earth::{geodetic_to_ecef, q_ecef_ned};
use quatdyn_nav::earth::{coriolis, earth_rate_ned, transport_rate_ned};
use quatdyn_nav::Wgs84;
use quatdyn_rot::UnitQuaternion;

const OMEGA: f64 = 7.292_115e-5;

/// The path: geodetic coordinates linear in time, (lat, lon, h)(t).
fn geodetic(t: f64, p: &[f64; 6]) -> (f64, f64, f64) {
    (p[0] + p[1] * t, p[2] + p[3] * t, p[4] + p[5] * t)
}

fn r_e(t: f64, p: &[f64; 6]) -> [f64; 3] {
    let (la, lo, h) = geodetic(t, p);
    geodetic_to_ecef(la, lo, h).unwrap().0
}

fn r_i(t: f64, p: &[f64; 6]) -> [f64; 3] {
    UnitQuaternion::about_axis(2, OMEGA * t).rotate_vector(r_e(t, p)).0
}

/// Fourth-order central differences of f at t with step d: (first, second) derivative.
fn diff(f: impl Fn(f64) -> [f64; 3], t: f64, d: f64) -> ([f64; 3], [f64; 3]) {
    let (a, b, c, e, g) = (f(t - 2.0 * d), f(t - d), f(t), f(t + d), f(t + 2.0 * d));
    let first = core::array::from_fn(|k| (a[k] - 8.0 * b[k] + 8.0 * e[k] - g[k]) / (12.0 * d));
    let second = core::array::from_fn(|k| (-a[k] + 16.0 * b[k] - 30.0 * c[k] + 16.0 * e[k] - g[k]) / (12.0 * d * d));
    (first, second)
}

fn v_n(t: f64, p: &[f64; 6]) -> [f64; 3] {
    let (la, lo, _) = geodetic(t, p);
    let (v_e, _) = diff(|s| r_e(s, p), t, 0.25);
    q_ecef_ned(la, lo).transform_frame(v_e).0
}

#[test]
fn the_velocity_equation_holds_in_inertial_space() {
    let e = Wgs84::<f64>::new();
    // ~300 m/s north-east climbing at 10 m/s, at four latitudes of both hemispheres
    for lat in [-60f64, -5.0, 35.0, 75.0] {
        let p = [lat.to_radians(), 3.0e-5, 2.1, 4.0e-5, 1000.0, 10.0];
        let t = 5.0;
        let (la, lo, h) = geodetic(t, &p);
        let v = v_n(t, &p);
        let (vdot, _) = diff(|s| v_n(s, &p), t, 0.25);
        let (_, a_i) = diff(|s| r_i(s, &p), t, 0.25);
        let a_e = UnitQuaternion::about_axis(2, -OMEGA * t).rotate_vector(a_i);
        let a_n = q_ecef_ned(la, lo).transform_frame(a_e).0;
        let r = r_e(t, &p);
        let centripetal_e = [-OMEGA * OMEGA * r[0], -OMEGA * OMEGA * r[1], 0.0];
        let centripetal = q_ecef_ned(la, lo).transform_frame(centripetal_e).0;
        let cor = coriolis(&earth_rate_ned(&e, la), &transport_rate_ned(&e, la, h, &v), &v);
        for k in 0..3 {
            let model = vdot[k] + cor[k] + centripetal[k];
            assert!((a_n[k] - model).abs() < 2e-6, "lat {lat}, axis {k}: inertial {} against {model}", a_n[k]);
        }
        // the Coriolis and transport terms are tens of mm/s² here: a sign flip would be seen by 4 orders
        assert!(cor.iter().map(|c| c.abs()).fold(0.0, f64::max) > 1e-2);
    }
}
