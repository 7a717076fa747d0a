//! Quantities with explicit units for scenarios: "120 km", "7 km/s", "-25 deg", "2 rev/s". A value is parsed
//! to SI and its unit must have the expected dimension; a bare number is refused for a dimensional quantity.
//! Written back in SI ("120000 m"), angles in degrees.

use core::fmt;

use quatdyn_rot::display::G;

use serde::de::{self, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Physical dimensions a scenario uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    Length,
    Speed,
    Angle,
    AngularRate,
    Time,
    Mass,
    Density,
    Acceleration,
    Temperature,
    Inertia,
    Rate,
    Area,
    Force,
    GravitationalParameter,
}

impl Dim {
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Dim::Length => "a length",
            Dim::Speed => "a speed",
            Dim::Angle => "an angle",
            Dim::AngularRate => "an angular rate",
            Dim::Time => "a time",
            Dim::Mass => "a mass",
            Dim::Density => "a density",
            Dim::Acceleration => "an acceleration",
            Dim::Temperature => "a temperature",
            Dim::Inertia => "a moment of inertia",
            Dim::Rate => "a rate",
            Dim::Area => "an area",
            Dim::Force => "a force",
            Dim::GravitationalParameter => "a gravitational parameter",
        }
    }

    #[must_use]
    pub fn si(self) -> &'static str {
        match self {
            Dim::Length => "m",
            Dim::Speed => "m/s",
            Dim::Angle => "rad",
            Dim::AngularRate => "rad/s",
            Dim::Time => "s",
            Dim::Mass => "kg",
            Dim::Density => "kg/m^3",
            Dim::Acceleration => "m/s^2",
            Dim::Temperature => "K",
            Dim::Inertia => "kg*m^2",
            Dim::Rate => "1/s",
            Dim::Area => "m^2",
            Dim::Force => "N",
            Dim::GravitationalParameter => "m^3/s^2",
        }
    }
}

const DEG: f64 = core::f64::consts::PI / 180.0;
const TAU: f64 = core::f64::consts::TAU;
/// International foot, nautical mile, statute mile, pound (NIST SP 811, Appendix B).
const FT: f64 = 0.3048;
/// Pound-force = 1 lb × standard gravity, and the slug = 1 lbf·s²/ft (NIST SP 811, Appendix B.8).
const LB: f64 = 0.453_592_37;
const LBF: f64 = LB * 9.806_65;
const SLUG: f64 = LBF / FT;

/// (symbol, dimension, factor to SI).
const UNITS: &[(&str, Dim, f64)] = &[
    ("m", Dim::Length, 1.0),
    ("km", Dim::Length, 1e3),
    ("cm", Dim::Length, 1e-2),
    ("mm", Dim::Length, 1e-3),
    ("ft", Dim::Length, FT),
    ("in", Dim::Length, 0.0254),
    ("nmi", Dim::Length, 1852.0),
    ("mi", Dim::Length, 1609.344),
    ("m/s", Dim::Speed, 1.0),
    ("km/s", Dim::Speed, 1e3),
    ("km/h", Dim::Speed, 1.0 / 3.6),
    ("ft/s", Dim::Speed, FT),
    ("kn", Dim::Speed, 1852.0 / 3600.0),
    ("rad", Dim::Angle, 1.0),
    ("deg", Dim::Angle, DEG),
    ("°", Dim::Angle, DEG),
    ("rad/s", Dim::AngularRate, 1.0),
    ("deg/s", Dim::AngularRate, DEG),
    ("rev/s", Dim::AngularRate, TAU),
    ("rpm", Dim::AngularRate, TAU / 60.0),
    ("s", Dim::Time, 1.0),
    ("ms", Dim::Time, 1e-3),
    ("min", Dim::Time, 60.0),
    ("h", Dim::Time, 3600.0),
    ("kg", Dim::Mass, 1.0),
    ("g", Dim::Mass, 1e-3),
    ("lb", Dim::Mass, LB),
    ("slug", Dim::Mass, SLUG),
    ("kg/m^3", Dim::Density, 1.0),
    ("kg/m3", Dim::Density, 1.0),
    ("g/cm^3", Dim::Density, 1e3),
    ("g/cm3", Dim::Density, 1e3),
    ("lb/ft^3", Dim::Density, LB / (FT * FT * FT)),
    ("slug/ft^3", Dim::Density, SLUG / (FT * FT * FT)),
    ("m/s^2", Dim::Acceleration, 1.0),
    ("ft/s^2", Dim::Acceleration, FT),
    ("g0", Dim::Acceleration, 9.806_65),
    ("K", Dim::Temperature, 1.0),
    // degrees Rankine, absolute: T/°R = 1.8·T/K
    ("degR", Dim::Temperature, 1.0 / 1.8),
    ("°R", Dim::Temperature, 1.0 / 1.8),
    ("kg*m^2", Dim::Inertia, 1.0),
    ("kg m^2", Dim::Inertia, 1.0),
    ("slug*ft^2", Dim::Inertia, SLUG * FT * FT),
    ("lb*ft^2", Dim::Inertia, LB * FT * FT),
    ("1/s", Dim::Rate, 1.0),
    ("Hz", Dim::Rate, 1.0),
    ("m^2", Dim::Area, 1.0),
    ("cm^2", Dim::Area, 1e-4),
    ("ft^2", Dim::Area, FT * FT),
    ("in^2", Dim::Area, 0.0254 * 0.0254),
    ("N", Dim::Force, 1.0),
    ("kN", Dim::Force, 1e3),
    ("lbf", Dim::Force, LBF),
    ("m^3/s^2", Dim::GravitationalParameter, 1.0),
    ("km^3/s^2", Dim::GravitationalParameter, 1e9),
    ("ft^3/s^2", Dim::GravitationalParameter, FT * FT * FT),
];

fn units_of(dim: Dim) -> String {
    UNITS.iter().filter(|u| u.1 == dim).map(|u| u.0).collect::<Vec<_>>().join(", ")
}

/// Parses `"<number> <unit>"` (the space is optional) into SI for `dim`.
pub fn parse_quantity(text: &str, dim: Dim) -> Result<f64, String> {
    let s = text.trim();
    // the number ends at the first character that cannot belong to it (no unit here starts with e or E)
    let split = s.find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c))).unwrap_or(s.len());
    let (num, unit) = (s[..split].trim(), s[split..].trim());
    let value: f64 = num.parse().map_err(|_| {
        format!("'{text}' is not a number with a unit (expected {} such as \"{}\")", dim.name(), example(dim))
    })?;
    if !value.is_finite() {
        return Err(format!("'{text}' is not finite"));
    }
    if unit.is_empty() {
        return Err(format!("'{text}' needs a unit: expected {} in {}", dim.name(), units_of(dim)));
    }
    match UNITS.iter().find(|u| u.0 == unit) {
        Some(&(_, d, f)) if d == dim => Ok(value * f),
        Some(&(_, d, _)) => Err(format!("'{text}' is {}, expected {} ({})", d.name(), dim.name(), units_of(dim))),
        None => Err(format!("unknown unit '{unit}' in '{text}': expected {} in {}", dim.name(), units_of(dim))),
    }
}

/// The SI value and dimension of `"<number> <unit>"` for any known unit (None when it is not a quantity).
#[must_use]
pub fn parse_any(text: &str) -> Option<(f64, Dim)> {
    let s = text.trim();
    let split = s.find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c)))?;
    let unit = s[split..].trim();
    let &(_, dim, _) = UNITS.iter().find(|u| u.0 == unit)?;
    parse_quantity(s, dim).ok().map(|v| (v, dim))
}

/// The dimension whose SI unit is `si` ("m", "rad", "kg*m^2", …).
#[must_use]
pub fn dim_of_si(si: &str) -> Option<Dim> {
    Dim::ALL.iter().copied().find(|d| d.si() == si)
}

impl Dim {
    /// Every dimension a scenario quantity can have.
    pub const ALL: [Dim; 14] = [
        Dim::Length,
        Dim::Speed,
        Dim::Angle,
        Dim::AngularRate,
        Dim::Time,
        Dim::Mass,
        Dim::Density,
        Dim::Acceleration,
        Dim::Temperature,
        Dim::Inertia,
        Dim::Rate,
        Dim::Area,
        Dim::Force,
        Dim::GravitationalParameter,
    ];
}

fn example(dim: Dim) -> &'static str {
    match dim {
        Dim::Length => "120 km",
        Dim::Speed => "7 km/s",
        Dim::Angle => "-25 deg",
        Dim::AngularRate => "2 rev/s",
        Dim::Time => "0.5 s",
        Dim::Mass => "120 kg",
        Dim::Density => "1450 kg/m^3",
        Dim::Acceleration => "9.80665 m/s^2",
        Dim::Temperature => "288.15 K",
        Dim::Inertia => "2.5 kg*m^2",
        Dim::Rate => "1 1/s",
        Dim::Area => "0.2 m^2",
        Dim::Force => "10 N",
        Dim::GravitationalParameter => "3.986004418e14 m^3/s^2",
    }
}

/// How a value is written back so that it reads back bit for bit: SI, except angles in degrees when a decimal
/// in degrees reads back to the same radians ("-30 deg", not "-29.999999999999996 deg"), else in radians.
fn written(dim: Dim, v: f64) -> String {
    match dim {
        Dim::Angle => degrees(v).map_or_else(|| format!("{v} rad"), |d| format!("{d} deg")),
        _ => format!("{} {}", v, dim.si()),
    }
}

/// The shortest decimal degrees d with d·π/180 == `rad` exactly (as [`parse_quantity`] reads it).
fn degrees(rad: f64) -> Option<String> {
    let d = rad.to_degrees();
    (0..=17).map(|decimals| format!("{d:.decimals$}")).find(|s| s.parse::<f64>().map(|x| x * DEG) == Ok(rad))
}

struct QVisitor(Dim);

impl Visitor<'_> for QVisitor {
    type Value = f64;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{} with a unit, e.g. \"{}\"", self.0.name(), example(self.0))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
        parse_quantity(v, self.0).map_err(E::custom)
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
        Err(E::custom(format!("{v} needs a unit: write it as a string, e.g. \"{v} {}\"", self.0.si())))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
        let v = G(v);
        Err(E::custom(format!("{v} needs a unit: write it as a string, e.g. \"{v} {}\"", self.0.si())))
    }
}

macro_rules! quantity {
    ($name:ident, $dim:expr) => {
        #[doc = concat!("A scenario quantity of dimension ", stringify!($dim), ", stored in SI.")]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $name(pub f64);

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                d.deserialize_any(QVisitor($dim)).map($name)
            }
        }

        impl Serialize for $name {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(&written($dim, self.0))
            }
        }

        impl Quantity for $name {
            const DIM: Dim = $dim;

            fn si(&self) -> f64 {
                self.0
            }

            fn si_mut(&mut self) -> &mut f64 {
                &mut self.0
            }
        }
    };
}

/// A scenario quantity: its dimension, and its SI value to read or set (what a Monte Carlo dispersion sets).
pub trait Quantity {
    const DIM: Dim;
    fn si(&self) -> f64;
    fn si_mut(&mut self) -> &mut f64;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_are_written_short_and_read_back_exactly() {
        for deg in [-30.0, -25.0, 10.0, 0.1, 89.999, 1e-7, 123.456_789] {
            let rad = parse_quantity(&format!("{deg} deg"), Dim::Angle).unwrap();
            let w = written(Dim::Angle, rad);
            assert_eq!(w, format!("{deg} deg"));
            assert_eq!(parse_quantity(&w, Dim::Angle).unwrap().to_bits(), rad.to_bits());
        }
        // an angle no decimal in degrees reads back to exactly is written in radians
        let w = written(Dim::Angle, 0.1_f64.next_up());
        assert_eq!(parse_quantity(&w, Dim::Angle).unwrap().to_bits(), 0.1_f64.next_up().to_bits(), "{w}");
        // a radian value no short decimal of degrees reaches still reads back exactly
        let rad = 0.123_456_789_012_345_67_f64;
        assert_eq!(parse_quantity(&written(Dim::Angle, rad), Dim::Angle).unwrap().to_bits(), rad.to_bits());
    }
}

quantity!(Length, Dim::Length);
quantity!(Speed, Dim::Speed);
quantity!(Angle, Dim::Angle);
quantity!(AngularRate, Dim::AngularRate);
quantity!(Time, Dim::Time);
quantity!(Mass, Dim::Mass);
quantity!(Density, Dim::Density);
quantity!(Acceleration, Dim::Acceleration);
quantity!(Temperature, Dim::Temperature);
quantity!(Inertia, Dim::Inertia);
quantity!(Rate, Dim::Rate);
quantity!(Area, Dim::Area);
quantity!(Force, Dim::Force);
quantity!(GravitationalParameter, Dim::GravitationalParameter);
