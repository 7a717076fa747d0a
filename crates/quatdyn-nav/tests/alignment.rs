//! Gyrocompassing: at rest, an east gyro bias ε_E turns the heading by ε_E/(Ω cos φ) to first order
//! (Titterton & Weston 2004, eq. 10.15; Groves 2013, eq. 5.101), exactly atan of it: within 1 % of the first order
//! for biases of 0.01–1 °/h at 10–70° where that ratio is below 0.15, and the alignment exact without a bias.

use quatdyn_nav::alignment::coarse_align;
use quatdyn_nav::Wgs84;
use quatdyn_rot::UnitQuaternion;

fn yaw(q: &UnitQuaternion<f64>) -> f64 {
    q.to_yaw_pitch_roll().angles[0]
}

#[test]
fn the_heading_error_of_gyrocompassing_is_the_east_bias_over_the_horizontal_earth_rate() {
    let e = Wgs84::<f64>::new();
    let truth = UnitQuaternion::from_yaw_pitch_roll(0.52, 0.035, -0.017).unwrap();
    for lat_deg in [10.0f64, 45.0, 70.0] {
        let lat = lat_deg.to_radians();
        let g = e.gravity(lat, 0.0);
        let f_b = truth.transform_frame([0.0, 0.0, -g]);
        let w_n = [e.omega * lat.cos(), 0.0, -e.omega * lat.sin()];
        let exact = coarse_align(&f_b.0, &truth.transform_frame(w_n).0).unwrap();
        assert!(exact.angle_to(&truth) < 1e-12, "{lat_deg}°: {}", exact.angle_to(&truth));
        for bias_deg_h in [0.01f64, 0.1, 1.0] {
            let eps = (bias_deg_h / 3600.0).to_radians();
            let w_b = truth.transform_frame([w_n[0], w_n[1] + eps, w_n[2]]);
            let q = coarse_align(&f_b.0, &w_b.0).unwrap();
            let err = yaw(&truth) - yaw(&q); // true minus estimate, as every error here
            let want = eps / (e.omega * lat.cos());
            // exactly atan(ε_E/(Ω cos φ)) (the horizontal rate turned by the bias); the first order within 1 %
            // while that ratio stays below 0.15 (1 °/h at 70°N is 0.19: atan's 1.2 % below it)
            assert!((err - want.atan()).abs() < 1e-9 * want, "{lat_deg}°, {bias_deg_h} °/h: {err} against atan");
            if want < 0.15 {
                assert!((err / want - 1.0).abs() < 0.01, "{lat_deg}°, {bias_deg_h} °/h: {err} rad against {want}");
            }
        }
    }
}

#[test]
fn at_a_pole_gyrocompassing_has_no_east_and_says_so() {
    let g = 9.83;
    let omega = 7.292115e-5;
    assert!(coarse_align(&[0.0, 0.0, -g], &[0.0, 0.0, -omega]).is_err());
}
