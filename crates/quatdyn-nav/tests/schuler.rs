//! The Schuler oscillation: at rest on the equator, facing north, with a 100 µg bias b on the north
//! accelerometer and the vertical channel held, the north position error is (bR/g)(1 − cos ω_s t) with
//! ω_s = √(g/R), R the meridian radius (Titterton & Weston 2004, §12.3.2; Groves §14.2.4): the first peak comes
//! at the half-period π√(R/g), 2528 s, and is 2bR/g high, 1.27 km. At the equator the Earth rate does not couple
//! the north channel to the east one (Ω sin φ = 0), so the closed form is the whole answer.

use quatdyn_nav::earth::earth_rate_ned;
use quatdyn_nav::{Coning, Increment, Ins, NavState, Vertical, Wgs84};
use quatdyn_rot::UnitQuaternion;

#[test]
fn a_north_accelerometer_bias_rings_at_the_schuler_period() {
    let e = Wgs84::<f64>::new();
    let (lat, lon, h, dt) = (0.0, 10f64.to_radians(), 0.0, 0.1);
    let q_nb = UnitQuaternion::identity();
    let g = e.gravity(lat, h);
    let b = 100e-6 * 9.806_65;
    let w_b = earth_rate_ned(&e, lat);
    let inc = Increment { delta_theta_b: [w_b[0] * dt, w_b[1] * dt, w_b[2] * dt], delta_v_b: [b * dt, 0.0, -g * dt] };
    let mut ins = Ins::new(NavState::from_geodetic(lat, lon, h, [0.0; 3], q_nb).unwrap(), Coning::Samples(1));
    ins.vertical = Vertical::Held;
    let (rn, _) = e.radii(lat);
    let mut north = vec![0.0];
    for _ in 0..30_000 {
        ins.step(&[inc], dt, None).unwrap();
        north.push(ins.state.position().0 * rn);
    }
    let k = (1..north.len() - 1).max_by(|&i, &j| north[i].total_cmp(&north[j])).unwrap();
    // the parabola through the three samples around the largest
    let (y0, y1, y2) = (north[k - 1], north[k], north[k + 1]);
    let off = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2);
    let (t_peak, peak) = ((k as f64 + off) * dt, y1 - 0.25 * (y0 - y2) * off);
    let (half, height) = (core::f64::consts::PI * (rn / g).sqrt(), 2.0 * b * rn / g);
    println!("peak {peak:.2} m at {t_peak:.1} s; closed form {height:.2} m at {half:.1} s");
    assert!((t_peak / half - 1.0).abs() < 2e-3, "half-period {t_peak} s against {half} s");
    assert!((peak / height - 1.0).abs() < 1e-2, "peak {peak} m against {height} m");
}
