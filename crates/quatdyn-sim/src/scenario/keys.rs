//! The scenario key that sets each [`Field`] of the engine's configuration: the one place where the engine's
//! errors meet the file's names.

use crate::error::Field;

/// The dotted key of `field` in a scenario file.
#[must_use]
pub fn key_of(field: Field) -> String {
    let k = match field {
        Field::SphereRadius => "earth.radius",
        Field::EntryAltitude => "entry.altitude",
        Field::EntrySpeed => "entry.speed",
        Field::EntryFlightPathAngle => "entry.flight_path_angle",
        Field::EntryHeading => "entry.heading",
        Field::EntryLatitude => "entry.latitude",
        Field::EntryLongitude => "entry.longitude",
        Field::AngleOfAttack => "attitude.total_angle_of_attack",
        Field::AttackPlane => "attitude.plane",
        Field::AttitudeRoll => "attitude.roll",
        Field::SpinRate => "attitude.spin_rate",
        Field::PitchRate => "attitude.pitch_rate",
        Field::YawRate => "attitude.yaw_rate",
        Field::AttitudeRotationError => "attitude.rotation_error",
        Field::InitialLatitude => "initial.latitude",
        Field::InitialLongitude => "initial.longitude",
        Field::InitialAltitude => "initial.altitude",
        Field::InitialVelocity => "initial.velocity_ned",
        Field::InitialYaw => "initial.yaw",
        Field::InitialPitch => "initial.pitch",
        Field::InitialRoll => "initial.roll",
        Field::InitialBodyRates => "initial.body_rates",
        Field::InitialRotationError => "initial.rotation_error",
        Field::StopAltitude => "stop.altitude",
        Field::StopTime => "stop.time",
        Field::StopMach => "stop.mach",
        Field::IntegratorMethod => "integrator.method",
        Field::Rtol => "integrator.rtol",
        Field::Atol => "integrator.atol",
        Field::MaxStep => "integrator.max_step",
        Field::Step => "integrator.step",
        Field::OutputInterval => "output.interval",
        Field::SteadyWind => "atmosphere.wind_ned",
        Field::WindProfile => "atmosphere.wind_profile",
        Field::ReferenceArea => "vehicle.reference_area",
        Field::ReferenceSpan => "vehicle.reference_span",
        Field::ReferenceChord => "vehicle.reference_chord",
        Field::Atmosphere => "atmosphere",
        Field::Coefficient(name, axis) => {
            return match axis {
                Some(a) => format!("aerodynamics.{name}.{a}"),
                None => format!("aerodynamics.{name}"),
            }
        }
    };
    k.to_string()
}
