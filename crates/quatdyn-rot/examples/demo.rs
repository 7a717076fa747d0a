//! `make demo` (until the re-entry study lands): a worked table from the seeds, computed by the rotation core.

use quatdyn_rot::{seed, EulerSequence, Quaternion, UnitQuaternion};

fn deg(r: f64) -> f64 {
    r.to_degrees()
}

fn main() {
    println!("quatdyn rotation core — worked examples (Hamilton product, (w, x, y, z), radians inside)\n");

    let q = Quaternion::new(3.0, 1.0, -2.0, 1.0);
    let s = Quaternion::new(2.0, -1.0, 2.0, 3.0);
    let p = q * s;
    println!("1. Seed 000 product example");
    println!("   Q = 3 + i − 2j + k,  S = 2 − i + 2j + 3k");
    println!("   Q⊗S = {} {:+}i {:+}j {:+}k   (seed: 8 − 9i − 2j + 11k)", p.w, p.x, p.y, p.z);
    let sq = s * q;
    println!("   S⊗Q = {} {:+}i {:+}j {:+}k   (differs: QS − SQ = 2 q×s)", sq.w, sq.x, sq.y, sq.z);
    println!(
        "   N(Q) = {}, |Q| = {:.6}, Q⊗Q⁻¹ = {:?}\n",
        q.norm_squared(),
        q.norm(),
        (q * q.inverse().unwrap()).to_array()
    );

    println!("2. Aerospace sequence round trip (q_nb = q_z(ψ) ⊗ q_y(θ) ⊗ q_x(φ), intrinsic ZYX)");
    println!(
        "   {:>8} {:>8} {:>8} | {:>9} {:>9} {:>9} {:>9} | {:>8} {:>8} {:>8} | lock",
        "ψ°", "θ°", "φ°", "w", "x", "y", "z", "ψ°", "θ°", "φ°"
    );
    for (y, p, r) in
        [(30.0, 10.0, -5.0), (-120.0, 45.0, 170.0), (75.0, 89.9999, 20.0), (75.0, 90.0, 20.0), (0.0, -90.0, 0.0)]
    {
        let q =
            UnitQuaternion::from_yaw_pitch_roll(f64::to_radians(y), f64::to_radians(p), f64::to_radians(r)).unwrap();
        let e = q.to_yaw_pitch_roll();
        let [w, x, yy, z] = q.to_array();
        println!(
            "   {y:8.3} {p:8.4} {r:8.3} | {w:9.6} {x:9.6} {yy:9.6} {z:9.6} | {:8.3} {:8.4} {:8.3} | {}",
            deg(e.angles[0]),
            deg(e.angles[1]),
            deg(e.angles[2]),
            if e.gimbal_lock { "yes" } else { "no" }
        );
    }
    println!("   (at θ = ±90° yaw and roll are not separable: the flag is set and roll reported as 0)\n");

    println!("3. The seed's explicit Euler slide is intrinsic XYZ (q_roll ⊗ q_pitch ⊗ q_yaw), not ZYX");
    let (phi, gamma, psi) = (0.3, -0.7, 1.9);
    let slide = UnitQuaternion::new_normalize(seed::quaternion_from_euler_slide(phi, gamma, psi)).unwrap();
    let xyz = UnitQuaternion::from_euler(EulerSequence::parse("XYZ").unwrap(), [phi, gamma, psi]).unwrap();
    let zyx = UnitQuaternion::from_yaw_pitch_roll(psi, gamma, phi).unwrap();
    println!(
        "   angle(slide, XYZ) = {:.1e} rad, angle(slide, ZYX) = {:.4} rad\n",
        slide.angle_to(&xyz),
        slide.angle_to(&zyx)
    );

    println!("4. Half turn from a matrix (the seed's tan(φ/2) route divides by sin φ = 0 here)");
    let m = [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
    let q = UnitQuaternion::from_matrix(&m).unwrap();
    let (axis, angle) = q.to_axis_angle();
    println!("   R = diag(−1, 1, −1) → q = {:?}, axis {:?}, angle {:.6}°", q.to_array(), axis, deg(angle));
    println!("   seed slide (corrected) → {:?}\n", seed::quaternion_from_matrix_slide(&m).map(|q| q.to_array()));

    println!("5. Slerp from identity to 170° about z at constant rate");
    let q0 = UnitQuaternion::identity();
    let q1 = UnitQuaternion::from_axis_angle([0.0, 0.0, 1.0], f64::to_radians(170.0)).unwrap();
    for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
        println!("   t = {t:4.2}: angle {:8.3}°", deg(q0.slerp(&q1, t).angle()));
    }
}
