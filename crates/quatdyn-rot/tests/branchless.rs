//! The branch-free (vectorizable) atan2 against libm's (the platform's `f64::atan2`, glibc's correctly rounded one here), in ulp
//! over the whole range of both arguments (promised: 2; measured and held here: 1), and its special values
//! against IEEE 754's table as libm returns them.

use quatdyn_rot::branchless::atan2;

/// SplitMix64 (Steele, Lea & Flood 2014): a seeded stream, so every run checks the same inputs.
struct Mix(u64);

impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Distance in representable doubles (both finite, same sign or across zero).
fn ulps(a: f64, b: f64) -> u64 {
    let key = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 {
            i64::MIN - i
        } else {
            i
        }
    };
    key(a).abs_diff(key(b))
}

fn worst(pairs: impl Iterator<Item = (f64, f64)>) -> (u64, f64, f64) {
    let mut w = (0, 0.0, 0.0);
    for (y, x) in pairs {
        let d = ulps(atan2(y, x), y.atan2(x));
        if d > w.0 {
            w = (d, y, x);
        }
    }
    w
}

#[test]
fn within_two_ulp_at_every_angle() {
    // angles uniform on the circle, radii from 1e-300 to 1e300
    let mut g = Mix(1);
    let (d, y, x) = worst((0..2_000_000).map(|_| {
        let t = (2.0 * g.unit() - 1.0) * std::f64::consts::PI;
        let r = 10f64.powf(600.0 * g.unit() - 300.0);
        (r * t.sin(), r * t.cos())
    }));
    assert!(d <= 1, "{d} ulp at atan2({y:e}, {x:e})");
}

#[test]
fn within_two_ulp_over_all_finite_doubles() {
    // random bit patterns: every exponent (subnormals included) and both signs, so also ratios far from 1
    let mut g = Mix(2);
    let finite = |g: &mut Mix| loop {
        let x = f64::from_bits(g.next());
        if x.is_finite() {
            return x;
        }
    };
    let (d, y, x) = worst((0..2_000_000).map(|_| (finite(&mut g), finite(&mut g))));
    assert!(d <= 1, "{d} ulp at atan2({y:e}, {x:e})");
}

#[test]
fn within_two_ulp_near_the_piece_boundaries_and_axes() {
    // ratios next to 7/16, 11/16, 1 and their inverses, where the reduction switches, and close to the axes;
    // magnitudes across the rescaling thresholds 1e-300 and 1e300
    let mut g = Mix(3);
    let ratios = [7.0 / 16.0, 11.0 / 16.0, 1.0, 16.0 / 11.0, 16.0 / 7.0, 1e-8, 1e8, 1e-300, 1e300];
    let (d, y, x) = worst((0..1_000_000).map(|i| {
        let k = ratios[i % ratios.len()] * (1.0 + (2.0 * g.unit() - 1.0) * 1e-6);
        let x = 10f64.powf(
            if i % 3 == 0 { 300.0 + 8.0 * g.unit() } else { 200.0 * g.unit() - 100.0 }
                * if i % 2 == 0 { 1.0 } else { -1.0 },
        );
        let sy = if g.next() & 1 == 0 { 1.0 } else { -1.0 };
        let sx = if g.next() & 1 == 0 { 1.0 } else { -1.0 };
        (sy * k * x, sx * x)
    }));
    assert!(d <= 1, "{d} ulp at atan2({y:e}, {x:e})");
}

#[test]
fn special_values_as_libm() {
    let v = [0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, f64::MAX, -f64::MAX, f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
    let mut pairs = Vec::new();
    for &y in &v {
        for &x in &v {
            pairs.push((y, x));
        }
    }
    for (y, x) in pairs {
        let (got, want) = (atan2(y, x), y.atan2(x));
        if want.is_nan() {
            assert!(got.is_nan(), "atan2({y:e}, {x:e}) = {got:e}, want NaN");
        } else {
            assert_eq!(got.to_bits(), want.to_bits(), "atan2({y:e}, {x:e}) = {got:e}, want {want:e}");
        }
    }
}
