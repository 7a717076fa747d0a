//! The resolved scenario: every default written in, the gravity in effect named, and a sphere-cone's vehicle
//! expanded from its preset to its geometry. It runs as the scenario does, it is what [`write`](super::write)
//! puts in a run's files, and its numbers are what a Monte Carlo study disperses ([`params`](super::params)).

use super::schema::*;
use crate::error::SimError;
use crate::units::{Angle, Density, Inertia, Length, Mass};
use crate::vehicle::Shape;

impl Scenario {
    /// This scenario resolved, with the vehicle of preset `case` when given.
    pub fn resolved(&self, case: Option<&str>) -> Result<Scenario, SimError> {
        let mut s = self.clone();
        if s.earth.model == EarthModel::Flat {
            // the flat Earth's gravity is its g, 0 for "none"
            if s.earth.gravity.take() == Some(GravityModel::None) {
                s.earth.g = crate::units::Acceleration(0.0);
            }
        } else {
            s.earth.gravity.get_or_insert(GravityModel::J2);
        }
        if s.initial.is_none() {
            s.entry.get_or_insert_with(EntrySection::default);
            s.attitude.get_or_insert_with(AttitudeSection::default);
        }
        if case.is_none() && self.is_rigid() {
            let v = &mut s.vehicle;
            v.name.get_or_insert_with(|| "rigid".into());
            v.cg.get_or_insert([Length(0.0); 3]);
            // written out, so that a Monte Carlo study can disperse it as for a sphere-cone
            v.cg_offset.get_or_insert_with(CgOffsetSection::default);
            return Ok(s);
        }
        let spec = self.vehicle_spec(case)?;
        s.vehicle = VehicleSection {
            name: Some(spec.name.clone()),
            geometry: Some(GeometrySection {
                half_angle: Angle(spec.shape.half_angle),
                base_radius: Length(spec.shape.base_radius),
                nose_radius: Length(spec.shape.nose_radius),
            }),
            shell: Some(ShellSection {
                density: Density(spec.shell_nose.density),
                thickness: None,
                thickness_nose: Some(Length(spec.shell_nose.thickness)),
                thickness_base: Some(Length(spec.shell_base.thickness)),
            }),
            base: spec.base.map(|b| LayerSection { density: Density(b.density), thickness: Length(b.thickness) }),
            window: spec.window.map(|w| WindowSection {
                slant_start: Length(w.slant.0),
                slant_end: Length(w.slant.1),
                azimuth_start: Angle(w.azimuth.0),
                azimuth_end: Angle(w.azimuth.1),
                density: Density(w.layer.density),
                thickness: Length(w.layer.thickness),
                boresight: w.boresight_b,
                fuze_range: w.fuze_range.map(Length),
            }),
            component: spec.components.iter().map(component_section).collect(),
            cg_offset: Some(self.vehicle.cg_offset.unwrap_or_default()),
            ..VehicleSection::default()
        };
        Ok(s)
    }
}

fn component_section(c: &crate::vehicle::Component) -> ComponentSection {
    let mut cs = ComponentSection {
        name: c.name.clone(),
        shape: ComponentShape::Cylinder,
        mass: Mass(c.mass),
        station: Length(c.station),
        radius: None,
        base_radius: None,
        length: None,
        axial_inertia: None,
        transverse_inertia: None,
    };
    match c.shape {
        Shape::Cylinder { radius, length } => {
            cs.radius = Some(Length(radius));
            cs.length = Some(Length(length));
        }
        Shape::Cone { base_radius, length } => {
            cs.shape = ComponentShape::Cone;
            cs.base_radius = Some(Length(base_radius));
            cs.length = Some(Length(length));
        }
        Shape::Lumped { axial, transverse } => {
            cs.shape = ComponentShape::Lumped;
            cs.axial_inertia = Some(Inertia(axial));
            cs.transverse_inertia = Some(Inertia(transverse));
        }
    }
    cs
}
