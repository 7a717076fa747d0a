//! The model choices of a scenario: an enum each, read from its name (any case, with aliases) and written back
//! by it, and the settings that are a number or a keyword.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A model choice read from a string (in any case; a variant may have aliases), written back by its name; an
/// unknown one names the choices.
macro_rules! choice {
    ($(#[$doc:meta])* $name:ident { $($variant:ident = $text:literal $(| $alias:literal)*),+ $(,)? }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $name {
            $($variant),+
        }

        impl $name {
            /// The name the file writes.
            #[must_use]
            pub fn as_str(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }
        }

        impl Serialize for $name {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.as_str())
            }
        }

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                use serde::de::Error;
                let s = String::deserialize(d)?;
                match s.to_ascii_lowercase().as_str() {
                    $($text $(| $alias)* => Ok($name::$variant),)+
                    _ => Err(D::Error::custom(format!(
                        "\"{s}\" is not one of {}",
                        [$($text),+].join(", ")
                    ))),
                }
            }
        }
    };
}

choice!(
    /// `vehicle.model`.
    VehicleModel { SphereCone = "sphere-cone", Rigid = "rigid" }
);
choice!(
    /// `vehicle.preset`: the re-entry study's three vehicles.
    Preset { Empty = "empty", Window = "window", Warhead = "warhead" }
);
choice!(
    /// `vehicle.component.shape`.
    ComponentShape { Cylinder = "cylinder", Cone = "cone", Lumped = "lumped" }
);
choice!(
    /// `initial.body_rates_relative_to`.
    RatesFrame { Inertial = "inertial", Earth = "earth" }
);
choice!(
    /// `atmosphere.model`.
    AtmosphereModel { Ussa76 = "ussa76", Exponential = "exponential" }
);
choice!(
    /// `earth.model`.
    EarthModel { Wgs84 = "wgs84", Sphere = "sphere", Flat = "flat" }
);
choice!(
    /// `earth.gravity`.
    GravityModel { J2 = "j2", J4 = "j4", Point = "point", None = "none" }
);
choice!(
    /// `aerodynamics.model`.
    AeroModel { Newtonian = "newtonian", ConstantDrag = "constant-drag", Coefficients = "coefficients", None = "none" }
);
choice!(
    /// `integrator.method`.
    IntegratorMethod { Dop853 = "dop853", Rk45 = "rk45" | "dopri5", Rk4 = "rk4", Rkmk4 = "rkmk4" }
);
choice!(
    /// `output.formats` entries.
    OutputFormat { Parquet = "parquet", Csv = "csv" }
);

/// `aerodynamics.cp_max`: "stagnation" (at the flight Mach number) or a number (2 = Newton).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CpMaxSetting {
    Stagnation,
    Fixed(f64),
}

/// `aerodynamics.pitch_damping`: "newtonian" (the rotation term of the surface integral) or C_mq + C_mα̇ per
/// radian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PitchDampingSetting {
    Newtonian,
    Coefficient(f64),
}

/// A number, or the one keyword that stands for the model's own value.
fn number_or<'de, D: Deserializer<'de>>(d: D, keyword: &'static str) -> Result<Option<f64>, D::Error> {
    use serde::de::Error;
    match toml::Value::deserialize(d)? {
        toml::Value::Float(x) => Ok(Some(x)),
        toml::Value::Integer(i) => Ok(Some(i as f64)),
        toml::Value::String(s) if s == keyword => Ok(None),
        other => Err(D::Error::custom(format!("expected \"{keyword}\" or a number, got {other}"))),
    }
}

impl<'de> Deserialize<'de> for CpMaxSetting {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(number_or(d, "stagnation")?.map_or(CpMaxSetting::Stagnation, CpMaxSetting::Fixed))
    }
}

impl Serialize for CpMaxSetting {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            CpMaxSetting::Stagnation => s.serialize_str("stagnation"),
            CpMaxSetting::Fixed(x) => s.serialize_f64(*x),
        }
    }
}

impl<'de> Deserialize<'de> for PitchDampingSetting {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(number_or(d, "newtonian")?.map_or(PitchDampingSetting::Newtonian, PitchDampingSetting::Coefficient))
    }
}

impl Serialize for PitchDampingSetting {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            PitchDampingSetting::Newtonian => s.serialize_str("newtonian"),
            PitchDampingSetting::Coefficient(x) => s.serialize_f64(*x),
        }
    }
}
