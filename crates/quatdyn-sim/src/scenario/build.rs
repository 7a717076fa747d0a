//! From the schema to the engine: the vehicle (a preset, geometry or mass properties), the models chosen by their
//! enums, the start and the integrator, as one [`EntryCase`]. The checks here are the ones about the file —
//! which tables go together, what a model needs; the case's own `validate` then checks every value's range and
//! [`keys`](super::keys) names the key of the field it blames.

use quatdyn_dyn::mass::MassProperties;
use quatdyn_dyn::ode::Method;
use quatdyn_frames::eci::OMEGA_EARTH_WGS84;
use quatdyn_frames::gravity::ZonalGravity;
use quatdyn_rot::display::G;
use quatdyn_rot::Vec3;

use super::error::ScenarioError;
use super::schema::*;
use crate::aero::{Aerodynamics, CpMax, NewtonianAero, PitchDamping, SphereCone};
use crate::atmosphere::Atmosphere;
use crate::coefficients::{Coefficient, CoefficientAero, Reference};
use crate::entry::{Earth, EntryCase, EntryState, InitialAttitude, InitialState, Integrator, Start, Stop, Wind};
use crate::error::SimError;
use crate::units::Quantity;
use crate::vehicle::{preset, Component, Layer, Shape, Vehicle, VehicleSpec, Window};

/// An error about the key at `path`.
pub(crate) fn at(path: impl Into<String>, reason: impl Into<String>) -> SimError {
    ScenarioError::at(path, reason).into()
}

/// A model's own complaint (its message in its words) about the key at `path`.
fn blame(path: &str) -> impl Fn(SimError) -> SimError + '_ {
    move |e| match e {
        SimError::BadParameter(m) => at(path, m),
        SimError::Invalid { field, reason } => at(super::keys::key_of(field), reason),
        other => other,
    }
}

impl Scenario {
    /// Whether the vehicle is `model = "rigid"`.
    #[must_use]
    pub fn is_rigid(&self) -> bool {
        self.vehicle.model == Some(VehicleModel::Rigid)
    }

    /// The vehicle's name (the preset `case` when given).
    pub fn vehicle_name(&self, case: Option<&str>) -> Result<String, SimError> {
        if case.is_none() && self.is_rigid() {
            return Ok(self.vehicle.name.clone().unwrap_or_else(|| "rigid".into()));
        }
        Ok(self.vehicle_spec(case)?.name)
    }

    /// The start altitude (m): `[initial]`'s or `[entry]`'s.
    #[must_use]
    pub fn start_altitude(&self) -> f64 {
        match (&self.initial, &self.entry) {
            (Some(i), _) => i.altitude.0,
            (None, Some(e)) => e.altitude.0,
            (None, None) => EntrySection::default().altitude.0,
        }
    }

    /// The sphere-cone's spec: this scenario's, or the preset `case`'s when given (which replaces the vehicle).
    pub fn vehicle_spec(&self, case: Option<&str>) -> Result<VehicleSpec, SimError> {
        if let Some(c) = case {
            return preset(c).map_err(blame(""));
        }
        let v = &self.vehicle;
        let mut spec = match (&v.preset, &v.geometry, &v.shell) {
            (Some(p), _, _) => preset(p.as_str())?,
            (None, Some(_), Some(_)) => preset("empty")?,
            // nothing about the vehicle: the study's warhead; a name, base, window or component alone describe a
            // vehicle of their own, which needs its geometry
            (None, None, None)
                if v.name.is_none() && v.base.is_none() && v.window.is_none() && v.component.is_empty() =>
            {
                preset("warhead")?
            }
            (None, None, _) => {
                return Err(at("vehicle.geometry", "is missing: without a preset a vehicle needs its geometry"))
            }
            (None, _, None) => {
                return Err(at("vehicle.shell", "is missing: without a preset a vehicle needs its heat shield"))
            }
        };
        if v.preset.is_none() && v.geometry.is_some() {
            spec.window = None;
            spec.components.clear();
            spec.base = None;
        }
        if let Some(n) = &v.name {
            spec.name = n.clone();
        } else if v.preset.is_none() && v.geometry.is_some() {
            spec.name = "custom".into();
        }
        if let Some(g) = &v.geometry {
            spec.shape =
                SphereCone::new(g.half_angle.0, g.base_radius.0, g.nose_radius.0).map_err(blame("vehicle.geometry"))?;
        }
        if let Some(s) = &v.shell {
            let (tn, tb) = match (s.thickness, s.thickness_nose, s.thickness_base) {
                (Some(t), None, None) => (t.0, t.0),
                (None, Some(n), Some(b)) => (n.0, b.0),
                _ => {
                    return Err(at(
                        "vehicle.shell",
                        "give either `thickness` or both `thickness_nose` and `thickness_base`",
                    ))
                }
            };
            spec.shell_nose = Layer { density: s.density.0, thickness: tn };
            spec.shell_base = Layer { density: s.density.0, thickness: tb };
        }
        if let Some(b) = &v.base {
            spec.base = Some(Layer { density: b.density.0, thickness: b.thickness.0 });
        }
        if let Some(w) = &v.window {
            spec.window = Some(Window {
                slant: (w.slant_start.0, w.slant_end.0),
                azimuth: (w.azimuth_start.0, w.azimuth_end.0),
                layer: Layer { density: w.density.0, thickness: w.thickness.0 },
                boresight_b: w.boresight,
                fuze_range: w.fuze_range.map(|r| r.0),
            });
        }
        if !v.component.is_empty() {
            spec.components = v.component.iter().map(component).collect::<Result<_, _>>()?;
        }
        Ok(spec)
    }

    /// The rigid vehicle of `model = "rigid"`, with its reference lengths when given.
    fn rigid_vehicle(&self) -> Result<(Vehicle, Option<Reference>), SimError> {
        let v = &self.vehicle;
        let geometric = [
            ("preset", v.preset.is_some()),
            ("geometry", v.geometry.is_some()),
            ("shell", v.shell.is_some()),
            ("base", v.base.is_some()),
            ("window", v.window.is_some()),
            ("component", !v.component.is_empty()),
        ];
        if let Some((k, _)) = geometric.iter().find(|(_, given)| *given) {
            return Err(at(
                format!("vehicle.{k}"),
                "a rigid vehicle (model = \"rigid\") has no geometry; give mass, cg and inertia",
            ));
        }
        let mass = v.mass.ok_or_else(|| at("vehicle.mass", "is missing: model = \"rigid\" needs it"))?.0;
        let inertia = v.inertia.ok_or_else(|| {
            at("vehicle.inertia", "is missing: model = \"rigid\" needs it (xx, yy, zz; products xy, yz, xz)")
        })?;
        if !(mass.is_finite() && mass > 0.0) {
            return Err(at("vehicle.mass", format!("must be positive, got {} kg", G(mass))));
        }
        let mut cg = v.cg.map_or([0.0; 3], |c| [c[0].0, c[1].0, c[2].0]);
        // a CG offset shifts the given CG in the body y–z plane, as it shifts a sphere-cone's
        if let Some(o) = v.cg_offset {
            let d = finite_offset(o)?;
            cg = [cg[0], cg[1] + d[1], cg[2] + d[2]];
        }
        let mp = MassProperties::new(mass, cg, inertia.tensor())
            .map_err(|e| at("vehicle.inertia", format!("is not a valid inertia tensor: {e}")))?;
        let name = v.name.clone().unwrap_or_else(|| "rigid".into());
        let vehicle = Vehicle::rigid(&name, mp).map_err(blame("vehicle.inertia"))?;
        let reference = match (v.reference_area, v.reference_span, v.reference_chord) {
            (None, None, None) => None,
            (Some(a), b, c) => {
                // one length given stands for both (a body of revolution has b = c = d)
                let (b, c) = match (b, c) {
                    (Some(b), Some(c)) => (b.0, c.0),
                    (Some(x), None) | (None, Some(x)) => (x.0, x.0),
                    (None, None) => {
                        let d = (4.0 * a.0 / core::f64::consts::PI).sqrt();
                        (d, d)
                    }
                };
                let r = Reference { area: a.0, span: b, chord: c };
                r.validate().map_err(blame("vehicle"))?;
                Some(r)
            }
            (None, _, _) => {
                let k = if v.reference_span.is_some() { "reference_span" } else { "reference_chord" };
                return Err(at(format!("vehicle.{k}"), "needs `reference_area`"));
            }
        };
        Ok((vehicle, reference))
    }

    fn no_rigid_only_keys(&self) -> Result<(), SimError> {
        let v = &self.vehicle;
        let rigid_only = [
            ("mass", v.mass.is_some()),
            ("cg", v.cg.is_some()),
            ("inertia", v.inertia.is_some()),
            ("reference_area", v.reference_area.is_some()),
            ("reference_span", v.reference_span.is_some()),
            ("reference_chord", v.reference_chord.is_some()),
        ];
        match rigid_only.iter().find(|(_, given)| *given) {
            Some((k, _)) => Err(at(
                format!("vehicle.{k}"),
                "belongs to model = \"rigid\"; a sphere-cone's mass properties come from its geometry",
            )),
            None => Ok(()),
        }
    }

    /// The runnable case (vehicle built, models chosen), validated; `case` replaces the vehicle with a preset.
    pub fn to_case(&self, case: Option<&str>) -> Result<EntryCase, SimError> {
        let (vehicle, spec, reference) = if case.is_none() && self.is_rigid() {
            let (v, r) = self.rigid_vehicle()?;
            (v, None, r)
        } else {
            if case.is_none() {
                self.no_rigid_only_keys()?;
            }
            let spec = self.vehicle_spec(case)?;
            let mut vehicle = spec.build().map_err(|e| at("vehicle", format!("'{}': {e}", spec.name)))?;
            if let Some(o) = self.vehicle.cg_offset {
                vehicle.mass = vehicle.mass.translated(finite_offset(o)?);
            }
            // a sphere-cone's reference: base area and diameter for span and chord alike
            let d = spec.shape.reference_length();
            let r = Reference { area: spec.shape.reference_area(), span: d, chord: d };
            (vehicle, Some(spec), Some(r))
        };
        let aero = self.aerodynamics(spec.as_ref(), reference)?;
        let (atmosphere, wind) = self.atmosphere.build()?;
        let earth = self.earth.build()?;
        let start = self.start()?;
        let st = &self.stop;
        let stop = Stop { altitude: st.altitude.0, time: st.time.0, mach: st.mach };
        let ig = &self.integrator;
        let method = match ig.method {
            IntegratorMethod::Dop853 => Method::Dop853,
            IntegratorMethod::Rk45 => Method::Dopri5,
            IntegratorMethod::Rk4 => Method::Rk4,
            IntegratorMethod::Rkmk4 => Method::Rkmk4,
        };
        let integrator = Integrator {
            method,
            rtol: ig.rtol,
            atol: ig.atol,
            max_step: ig.max_step.0,
            dt: ig.step.map(|s| s.0),
            stabilization: ig.stabilization.0,
        };
        let o = &self.output;
        let output_dt = if o.every_step { None } else { Some(o.interval.0) };
        let case = EntryCase { vehicle, aero, atmosphere, earth, wind, start, stop, integrator, output_dt };
        case.validate().map_err(blame(""))?;
        if let Aerodynamics::Coefficients { coefficients, .. } = &case.aero {
            coefficients.validate().map_err(blame("aerodynamics"))?;
        }
        Ok(case)
    }

    fn aerodynamics(&self, spec: Option<&VehicleSpec>, reference: Option<Reference>) -> Result<Aerodynamics, SimError> {
        let a = &self.aerodynamics;
        let model = a.model.as_str();
        if a.model != AeroModel::Coefficients && a.has_coefficients() {
            return Err(at(
                "aerodynamics.model",
                format!("coefficients such as C_D belong to model = \"coefficients\", not \"{model}\""),
            ));
        }
        let need_reference = || {
            reference.ok_or_else(|| {
                at(
                    "vehicle.reference_area",
                    format!(
                        "is missing: aerodynamics.model = \"{model}\" needs the vehicle's reference_area (and \
                         reference_span, reference_chord)"
                    ),
                )
            })
        };
        Ok(match a.model {
            AeroModel::Newtonian => {
                let Some(spec) = spec else {
                    return Err(at(
                        "aerodynamics.model",
                        "\"newtonian\" needs a sphere-cone; a rigid vehicle takes \"coefficients\", \
                         \"constant-drag\" or \"none\"",
                    ));
                };
                let cp = match a.cp_max {
                    CpMaxSetting::Fixed(x) => CpMax::Fixed(x),
                    CpMaxSetting::Stagnation => CpMax::Stagnation,
                };
                let pd = match a.pitch_damping {
                    PitchDampingSetting::Coefficient(x) => PitchDamping::Coefficient(x),
                    PitchDampingSetting::Newtonian => PitchDamping::Newtonian,
                };
                let path = match (cp, pd) {
                    (CpMax::Fixed(_), _) => "aerodynamics.cp_max",
                    (_, PitchDamping::Coefficient(_)) => "aerodynamics.pitch_damping",
                    _ => "aerodynamics",
                };
                Aerodynamics::Newtonian(NewtonianAero::new(spec.shape, cp, pd, a.roll_damping).map_err(blame(path))?)
            }
            AeroModel::ConstantDrag => {
                let cd = a.drag_coefficient.ok_or_else(|| {
                    at("aerodynamics.drag_coefficient", "is missing: model = \"constant-drag\" needs it")
                })?;
                if !(cd.is_finite() && cd > 0.0) {
                    return Err(at("aerodynamics.drag_coefficient", format!("must be positive, got {}", G(cd))));
                }
                Aerodynamics::ConstantDrag { drag_coefficient: cd, reference_area: need_reference()?.area }
            }
            AeroModel::Coefficients => {
                Aerodynamics::Coefficients { coefficients: Box::new(a.to_aero()?), reference: need_reference()? }
            }
            // no aerodynamics: an all-zero coefficient set, so every load and column stays defined
            AeroModel::None => Aerodynamics::Coefficients {
                coefficients: Box::default(),
                reference: reference.unwrap_or(Reference { area: 1.0, span: 1.0, chord: 1.0 }),
            },
        })
    }

    fn start(&self) -> Result<Start, SimError> {
        Ok(match (&self.initial, &self.entry, &self.attitude) {
            (Some(_), Some(_), _) => return Err(at("entry", "[initial] replaces [entry]: give one or the other")),
            (Some(_), _, Some(_)) => {
                return Err(at("attitude", "[initial] replaces [attitude]: give one or the other"));
            }
            (Some(i), None, None) => Start::Initial(InitialState {
                latitude: i.latitude.0,
                longitude: i.longitude.0,
                altitude: i.altitude.0,
                velocity_ned: si3(&i.velocity_ned),
                yaw: i.yaw.0,
                pitch: i.pitch.0,
                roll: i.roll.0,
                body_rates: si3(&i.body_rates),
                rates_relative_to_earth: i.body_rates_relative_to == RatesFrame::Earth,
                rotation_error_b: i.rotation_error.vector(),
            }),
            (None, en, t) => {
                let en = en.clone().unwrap_or_default();
                let t = t.clone().unwrap_or_default();
                Start::Entry {
                    entry: EntryState {
                        altitude: en.altitude.0,
                        speed: en.speed.0,
                        flight_path_angle: en.flight_path_angle.0,
                        heading: en.heading.0,
                        latitude: en.latitude.0,
                        longitude: en.longitude.0,
                    },
                    attitude: InitialAttitude {
                        alpha_total: t.total_angle_of_attack.0,
                        alpha_plane: t.plane.0,
                        roll: t.roll.0,
                        rotation_error_b: t.rotation_error.vector(),
                        omega_b: Vec3([t.spin_rate.0, t.pitch_rate.0, t.yaw_rate.0]),
                    },
                }
            }
        })
    }
}

fn component(c: &ComponentSection) -> Result<Component, SimError> {
    let key = format!("vehicle.component.{}", c.name);
    let shape = c.shape.as_str();
    let need = |o: Option<f64>, what: &str| {
        o.ok_or_else(|| at(format!("{key}.{what}"), format!("is missing: shape \"{shape}\" needs it")))
    };
    let shape = match c.shape {
        ComponentShape::Cylinder => Shape::Cylinder {
            radius: need(c.radius.map(|l| l.0), "radius")?,
            length: need(c.length.map(|l| l.0), "length")?,
        },
        ComponentShape::Cone => Shape::Cone {
            base_radius: need(c.base_radius.map(|l| l.0), "base_radius")?,
            length: need(c.length.map(|l| l.0), "length")?,
        },
        ComponentShape::Lumped => Shape::Lumped {
            axial: need(c.axial_inertia.map(|x| x.0), "axial_inertia")?,
            transverse: need(c.transverse_inertia.map(|x| x.0), "transverse_inertia")?,
        },
    };
    Ok(Component { name: c.name.clone(), mass: c.mass.0, station: c.station.0, shape })
}

fn finite_offset(o: CgOffsetSection) -> Result<[f64; 3], SimError> {
    for (k, v) in [("y", o.y.0), ("z", o.z.0)] {
        if !v.is_finite() {
            return Err(at(format!("vehicle.cg_offset.{k}"), "must be finite"));
        }
    }
    Ok([0.0, o.y.0, o.z.0])
}

fn si3<Q: Quantity>(v: &[Q; 3]) -> Vec3<f64> {
    Vec3([v[0].si(), v[1].si(), v[2].si()])
}

impl RotationErrorSection {
    fn vector(&self) -> Vec3<f64> {
        Vec3([self.x.0, self.y.0, self.z.0])
    }
}

impl AtmosphereSection {
    fn build(&self) -> Result<(Atmosphere, Wind), SimError> {
        let atmosphere = match self.model {
            AtmosphereModel::Ussa76 => Atmosphere::Ussa76 { density_scale: self.density_scale },
            AtmosphereModel::Exponential => Atmosphere::Exponential {
                rho0: self.rho0.0,
                scale_height: self.scale_height.0,
                temperature: self.temperature.0,
                density_scale: self.density_scale,
            },
        };
        let wind = match (&self.wind_ned, &self.wind_profile) {
            (None, None) => Wind::Calm,
            (Some(w), None) => Wind::Steady(si3(w)),
            (None, Some(p)) => {
                let n = p.altitude.len();
                if [p.north.len(), p.east.len(), p.down.len()] != [n; 3] {
                    return Err(at(
                        "atmosphere.wind_profile",
                        format!(
                            "{n} altitudes but {} north, {} east and {} down values",
                            p.north.len(),
                            p.east.len(),
                            p.down.len()
                        ),
                    ));
                }
                Wind::Profile {
                    altitude: p.altitude.iter().map(|h| h.0).collect(),
                    ned: (0..n).map(|k| Vec3([p.north[k].0, p.east[k].0, p.down[k].0])).collect(),
                }
            }
            (Some(_), Some(_)) => {
                return Err(at(
                    "atmosphere.wind_profile",
                    "give either wind_ned or [atmosphere.wind_profile], not both",
                ))
            }
        };
        Ok((atmosphere, wind))
    }
}

impl EarthSection {
    fn build(&self) -> Result<Earth, SimError> {
        // `radius` is read by the sphere only; a file that switches `model` keeps it
        if self.model == EarthModel::Flat {
            if self.rotating {
                return Err(at("earth.rotating", "the flat Earth does not rotate; set rotating = false"));
            }
            if !(self.g.0.is_finite() && self.g.0 >= 0.0) {
                return Err(at("earth.g", format!("must be >= 0, got {} m/s^2", G(self.g.0))));
            }
            if self.mu.is_some() || self.j2.is_some() {
                let k = if self.mu.is_some() { "earth.mu" } else { "earth.j2" };
                return Err(at(k, "belongs to a round Earth; the flat Earth uses `g`"));
            }
            return match self.gravity {
                None => Ok(Earth::Flat { g: self.g.0 }),
                Some(GravityModel::None) => Ok(Earth::Flat { g: 0.0 }),
                Some(other) => Err(at(
                    "earth.gravity",
                    format!(
                        "\"{}\" belongs to a round Earth; the flat Earth has a uniform `g` (or gravity = \"none\" \
                         for none)",
                        other.as_str()
                    ),
                )),
            };
        }
        let radius = match (self.model, self.radius) {
            (EarthModel::Sphere, Some(r)) if r.0.is_finite() && r.0 > 0.0 => Some(r.0),
            (EarthModel::Sphere, Some(r)) => {
                return Err(at("earth.radius", format!("must be positive, got {} m", G(r.0))))
            }
            (EarthModel::Sphere, None) => return Err(at("earth.radius", "is missing: model = \"sphere\" needs it")),
            _ => None,
        };
        let mut gravity = match self.gravity.unwrap_or(GravityModel::J2) {
            GravityModel::J2 => Some(ZonalGravity::j2()),
            GravityModel::J4 => Some(ZonalGravity::j4()),
            GravityModel::Point => Some(ZonalGravity::point_mass()),
            GravityModel::None => None,
        };
        if let Some(g) = gravity.as_mut() {
            if let Some(mu) = self.mu {
                if !(mu.0.is_finite() && mu.0 > 0.0) {
                    return Err(at("earth.mu", format!("must be positive, got {} m^3/s^2", G(mu.0))));
                }
                g.mu = mu.0;
            }
            if let Some(j2) = self.j2 {
                if !j2.is_finite() {
                    return Err(at("earth.j2", "must be finite"));
                }
                g.j[0] = j2;
            }
            // the sphere's harmonics are referred to its own radius
            if let Some(r) = radius {
                g.radius = r;
            }
        } else if self.mu.is_some() || self.j2.is_some() {
            let k = if self.mu.is_some() { "earth.mu" } else { "earth.j2" };
            return Err(at(k, "needs a gravity model (gravity = \"none\")"));
        }
        let rotation_rate = if self.rotating { OMEGA_EARTH_WGS84 } else { 0.0 };
        Ok(match radius {
            Some(radius) => Earth::Sphere { radius, gravity, rotation_rate },
            None => Earth::Ellipsoid { gravity, rotation_rate },
        })
    }
}

impl AeroSection {
    fn to_aero(&self) -> Result<CoefficientAero, SimError> {
        let c = |v: &Option<CoefficientValue>, name: &'static str| {
            v.as_ref().map_or(Ok(Coefficient::Constant(0.0)), |v| v.to_coefficient(name))
        };
        Ok(CoefficientAero {
            c_d: c(&self.c_d, "C_D")?,
            c_y: c(&self.c_y, "C_Y")?,
            c_lift: c(&self.c_lift, "C_L")?,
            c_roll: c(&self.c_roll, "C_l")?,
            c_m: c(&self.c_m, "C_m")?,
            c_n: c(&self.c_n, "C_n")?,
            c_lift_alpha: c(&self.c_lift_alpha, "C_L_alpha")?,
            c_y_beta: c(&self.c_y_beta, "C_Y_beta")?,
            c_m_alpha: c(&self.c_m_alpha, "C_m_alpha")?,
            c_n_beta: c(&self.c_n_beta, "C_n_beta")?,
            c_lp: c(&self.c_lp, "C_lp")?,
            c_mq: c(&self.c_mq, "C_mq")?,
            c_nr: c(&self.c_nr, "C_nr")?,
        })
    }
}

impl CoefficientValue {
    fn to_coefficient(&self, name: &'static str) -> Result<Coefficient, SimError> {
        let c = match self {
            CoefficientValue::Constant(c) => Coefficient::Constant(*c),
            CoefficientValue::Table(t) => match (&t.alpha, &t.values) {
                (None, TableValues::One(v)) => Coefficient::Mach { mach: t.mach.clone(), values: v.clone() },
                (Some(a), TableValues::Two(v)) => Coefficient::MachAlpha {
                    mach: t.mach.clone(),
                    alpha: a.iter().map(|a| a.0).collect(),
                    values: v.clone(),
                },
                (None, TableValues::Two(_)) => {
                    return Err(at(format!("aerodynamics.{name}.values"), "rows of values need an `alpha` axis"));
                }
                (Some(_), TableValues::One(_)) => {
                    return Err(at(
                        format!("aerodynamics.{name}.values"),
                        "with an `alpha` axis, values are one row per Mach number",
                    ));
                }
            },
        };
        c.validate(name).map_err(blame(""))?;
        Ok(c)
    }
}
