//! The numbers of a resolved scenario by key — `entry.flight_path_angle`, `vehicle.shell.thickness_nose`, a
//! component by name (`vehicle.component.warhead.mass`) — and setting them in place: what a Monte Carlo
//! dispersion disperses. Each section lists its numeric fields once (`numbers!`); a key resolves once to a
//! [`Setter`], the number's place in that walk, and a run sets its values on a copy of the parsed scenario —
//! no text, no re-parse. Values are SI (angles in rad).
//!
//! ```
//! use quatdyn_sim::scenario::Scenario;
//! let mut s = Scenario::default().resolved(None).unwrap();
//! let p = s.parameters();
//! let gamma = p.iter().find(|p| p.key == "entry.flight_path_angle").unwrap();
//! assert!((gamma.value - (-25f64).to_radians()).abs() < 1e-15 && gamma.unit == "rad");
//! let set = s.setters(&["entry.flight_path_angle".to_string()]).unwrap();
//! s.apply(&set, &[-0.5]);
//! assert_eq!(s.entry.unwrap().flight_path_angle.0, -0.5);
//! ```

use std::collections::HashMap;

use super::build::at;
use super::schema::*;
use crate::error::SimError;
use crate::units::*;

/// One number of a resolved scenario: its dotted key, SI unit ("" when dimensionless) and value in SI.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub key: String,
    pub unit: &'static str,
    pub value: f64,
}

/// A number's place among a resolved scenario's numbers, resolved once from its key
/// ([`Scenario::setters`]); it sets that number in any copy of the same resolved scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Setter(pub usize);

/// A walk over the numbers of a section, each with its dotted key.
pub struct Walk<'a> {
    key: String,
    visit: &'a mut dyn FnMut(&str, &'static str, &mut f64),
}

impl Walk<'_> {
    /// Visits `item` under the key segment `name`.
    pub fn enter<T: Numbers + ?Sized>(&mut self, name: &str, item: &mut T) {
        let n = self.key.len();
        if n > 0 {
            self.key.push('.');
        }
        self.key.push_str(name);
        item.walk(self);
        self.key.truncate(n);
    }

    /// A number at the current key.
    pub fn number(&mut self, unit: &'static str, value: &mut f64) {
        (self.visit)(&self.key, unit, value);
    }
}

/// What holds numbers of a scenario: a section lists its numeric fields, a leaf visits itself.
pub trait Numbers {
    fn walk(&mut self, w: &mut Walk<'_>);
}

macro_rules! leaves {
    ($($ty:ty),*) => {$(
        impl Numbers for $ty {
            fn walk(&mut self, w: &mut Walk<'_>) {
                w.number(<$ty as Quantity>::DIM.si(), self.si_mut());
            }
        }
    )*};
}
leaves!(Length, Speed, Angle, AngularRate, Time, Mass, Density, Acceleration, Temperature, Inertia, Rate, Area);
leaves!(Force, GravitationalParameter);

impl Numbers for f64 {
    fn walk(&mut self, w: &mut Walk<'_>) {
        w.number("", self);
    }
}

impl<T: Numbers> Numbers for Option<T> {
    fn walk(&mut self, w: &mut Walk<'_>) {
        if let Some(t) = self {
            t.walk(w);
        }
    }
}

/// Components by name (`vehicle.component.warhead.mass`).
impl Numbers for Vec<ComponentSection> {
    fn walk(&mut self, w: &mut Walk<'_>) {
        for c in self.iter_mut() {
            let name = core::mem::take(&mut c.name);
            w.enter(&name, c);
            c.name = name;
        }
    }
}

/// A constant coefficient is a number; a table's entries are not dispersed one by one.
impl Numbers for CoefficientValue {
    fn walk(&mut self, w: &mut Walk<'_>) {
        if let CoefficientValue::Constant(c) = self {
            w.number("", c);
        }
    }
}

impl Numbers for CpMaxSetting {
    fn walk(&mut self, w: &mut Walk<'_>) {
        if let CpMaxSetting::Fixed(c) = self {
            w.number("", c);
        }
    }
}

impl Numbers for PitchDampingSetting {
    fn walk(&mut self, w: &mut Walk<'_>) {
        if let PitchDampingSetting::Coefficient(c) = self {
            w.number("", c);
        }
    }
}

/// Each section's numeric fields by their key (the serde name); vectors given as arrays are not listed.
macro_rules! numbers {
    ($($ty:ty { $($field:ident $(= $name:literal)?),* $(,)? })*) => {$(
        impl Numbers for $ty {
            fn walk(&mut self, w: &mut Walk<'_>) {
                $( w.enter(numbers!(@name $field $($name)?), &mut self.$field); )*
            }
        }
    )*};
    (@name $field:ident) => { stringify!($field) };
    (@name $field:ident $name:literal) => { $name };
}

numbers! {
    Scenario { vehicle, entry, attitude, initial, atmosphere, earth, aerodynamics, integrator, stop, output }
    VehicleSection {
        geometry, shell, base, window, component, cg_offset, mass, inertia, reference_area, reference_span,
        reference_chord,
    }
    InertiaSection { xx, yy, zz, xy, yz, xz }
    InitialSection { latitude, longitude, altitude, yaw, pitch, roll, rotation_error }
    CgOffsetSection { y, z }
    RotationErrorSection { x, y, z }
    GeometrySection { half_angle, base_radius, nose_radius }
    ShellSection { density, thickness, thickness_nose, thickness_base }
    LayerSection { density, thickness }
    WindowSection { slant_start, slant_end, azimuth_start, azimuth_end, density, thickness, fuze_range }
    ComponentSection { mass, station, radius, base_radius, length, axial_inertia, transverse_inertia }
    EntrySection { altitude, speed, flight_path_angle, heading, latitude, longitude }
    AttitudeSection { total_angle_of_attack, plane, roll, spin_rate, pitch_rate, yaw_rate, rotation_error }
    AtmosphereSection { density_scale, rho0, scale_height, temperature }
    EarthSection { g, radius, mu, j2 }
    AeroSection {
        cp_max, pitch_damping, roll_damping, drag_coefficient, c_d = "C_D", c_y = "C_Y", c_lift = "C_L",
        c_roll = "C_l", c_m = "C_m", c_n = "C_n", c_lift_alpha = "C_L_alpha", c_y_beta = "C_Y_beta",
        c_m_alpha = "C_m_alpha", c_n_beta = "C_n_beta", c_lp = "C_lp", c_mq = "C_mq", c_nr = "C_nr",
    }
    IntegratorSection { rtol, atol, max_step, step, stabilization }
    StopSection { altitude, time, mach }
    OutputSection { interval }
}

impl Scenario {
    /// Calls `visit(key, unit, value)` for every number, in the one order [`Setter`]s count in.
    pub fn each_number(&mut self, mut visit: impl FnMut(&str, &'static str, &mut f64)) {
        let mut w = Walk { key: String::new(), visit: &mut visit };
        Numbers::walk(self, &mut w);
    }

    /// Every number, sorted by key (resolve the scenario first for those its defaults and vehicle hold).
    #[must_use]
    pub fn parameters(&self) -> Vec<Parameter> {
        let mut out = Vec::new();
        self.clone().each_number(|key, unit, v| out.push(Parameter { key: key.to_string(), unit, value: *v }));
        out.sort_by(|a, b| a.key.cmp(&b.key));
        out
    }

    /// The setter of each key, in order; an unknown key is an error that names it.
    pub fn setters(&self, keys: &[String]) -> Result<Vec<Setter>, SimError> {
        let mut index = HashMap::new();
        let mut n = 0;
        self.clone().each_number(|key, _, _| {
            index.entry(key.to_string()).or_insert(n);
            n += 1;
        });
        keys.iter()
            .map(|k| {
                index
                    .get(k)
                    .map(|&i| Setter(i))
                    .ok_or_else(|| at(k.as_str(), "is not a number of the resolved scenario"))
            })
            .collect()
    }

    /// Sets `values[i]` at `setters[i]` (setters from this scenario or an identical copy).
    pub fn apply(&mut self, setters: &[Setter], values: &[f64]) {
        let mut order: Vec<(usize, f64)> = setters.iter().map(|s| s.0).zip(values.iter().copied()).collect();
        order.sort_by_key(|p| p.0);
        let (mut next, mut n) = (0, 0);
        self.each_number(|_, _, v| {
            while next < order.len() && order[next].0 == n {
                *v = order[next].1;
                next += 1;
            }
            n += 1;
        });
    }
}
