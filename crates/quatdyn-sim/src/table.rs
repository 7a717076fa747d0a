//! The run table of an entry: one named `f64` field per output column. The struct and the column list
//! ([`COLUMNS`]: name, unit, meaning) come from one macro invocation, so a column's name, its unit and the value
//! stored under it cannot drift apart by position. The quaternion is scalar-first Hamilton q_ib (body → inertial);
//! the Euler angles are the aerospace yaw-pitch-roll (intrinsic z-y'-x'') of body relative to local NED.

macro_rules! run_table {
    ($($name:ident: $unit:literal, $desc:literal;)+) => {
        /// One sample of a run, one field per column of [`COLUMNS`] (same names, same order).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Row {
            $(#[doc = concat!($desc, " (", $unit, ")")] pub $name: f64,)+
        }

        /// (name, unit, description) of the run table's columns, in [`Row`]'s field order.
        pub const COLUMNS: &[(&str, &str, &str)] = &[$((stringify!($name), $unit, $desc),)+];

        impl Row {
            /// Every column NaN (a run without samples).
            pub const NAN: Row = Row { $($name: f64::NAN,)+ };

            /// The values in [`COLUMNS`] order (a row of the Python table).
            #[must_use]
            pub fn to_array(&self) -> [f64; N_COLUMNS] {
                [$(self.$name,)+]
            }

            /// The value of column `name`, if there is one.
            #[must_use]
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    $(stringify!($name) => Some(self.$name),)+
                    _ => None,
                }
            }
        }
    };
}

/// Number of columns of the run table.
pub const N_COLUMNS: usize = COLUMNS.len();

/// Index of a column of the run table ([`COLUMNS`]) by name.
#[must_use]
pub fn column_index(name: &str) -> Option<usize> {
    COLUMNS.iter().position(|c| c.0 == name)
}

run_table! {
    t: "s", "time since entry";
    altitude: "m", "geodetic height of the CG above WGS-84 (flat Earth: height above the plane)";
    latitude: "deg", "geodetic latitude of the CG (flat Earth: of the entry point)";
    longitude: "deg", "longitude of the CG (flat Earth: of the entry point)";
    speed: "m/s", "CG speed relative to the atmosphere";
    speed_inertial: "m/s", "CG speed in the inertial frame i";
    flight_path_angle: "deg", "air-relative flight-path angle above the local horizontal";
    heading: "deg", "air-relative heading from north toward east";
    mach: "1", "Mach number";
    dynamic_pressure: "Pa", "q = rho V^2 / 2";
    density: "kg/m^3", "air density";
    alpha_total: "deg", "total angle of attack between x_b and the air-relative velocity";
    alpha_plane: "deg", "wind-plane angle about x_b from +z_b toward +y_b";
    p: "rad/s", "body rate about x_b (spin) relative to i";
    q: "rad/s", "body rate about y_b relative to i";
    r: "rad/s", "body rate about z_b relative to i";
    axial_load: "g", "aerodynamic force along -x_b over m g0 (deceleration positive)";
    normal_load: "g", "aerodynamic force normal to x_b over m g0";
    c_a: "1", "axial force coefficient, -F_x/(q S); NaN where q = 0 (above the atmosphere: no force to scale)";
    c_n: "1", "normal force coefficient, |F_yz|/(q S); NaN where q = 0";
    cp_max: "1", "Newtonian C_p,max used";
    x_i: "m", "CG position in i";
    y_i: "m", "CG position in i";
    z_i: "m", "CG position in i";
    vx_i: "m/s", "CG velocity in i";
    vy_i: "m/s", "CG velocity in i";
    vz_i: "m/s", "CG velocity in i";
    qw_ib: "1", "attitude q_ib, scalar part (body -> i, Hamilton)";
    qx_ib: "1", "attitude q_ib, x";
    qy_ib: "1", "attitude q_ib, y";
    qz_ib: "1", "attitude q_ib, z";
    yaw: "deg", "yaw of body relative to local NED (aerospace z-y'-x'')";
    pitch: "deg", "pitch of body relative to local NED";
    roll: "deg", "roll of body relative to local NED";
    x_ecef: "m", "CG position, Earth-fixed (flat Earth: = i)";
    y_ecef: "m", "CG position, Earth-fixed";
    z_ecef: "m", "CG position, Earth-fixed";
    qnorm_error: "1", "|q| - 1 of the integrated quaternion";
    energy_specific: "J/kg", "V_i^2/2 + g0 h (approximate specific energy)";
    pitch_frequency: "Hz", "non-spinning pitch natural frequency sqrt(-C_m_alpha q S d / I_t) / 2 pi";
    v_north: "m/s", "CG velocity relative to the Earth, local north";
    v_east: "m/s", "CG velocity relative to the Earth, local east";
    v_down: "m/s", "CG velocity relative to the Earth, local down";
    wind_north: "m/s", "wind (air velocity relative to the Earth) at the CG, local north";
    wind_east: "m/s", "wind at the CG, local east";
    wind_down: "m/s", "wind at the CG, local down";
    alpha: "deg", "angle of attack atan2(w, u) of the air-relative velocity in body axes";
    beta: "deg", "sideslip asin(v / V) of the air-relative velocity in body axes";
    force_x: "N", "aerodynamic force along x_b";
    force_y: "N", "aerodynamic force along y_b";
    force_z: "N", "aerodynamic force along z_b";
    moment_x: "N*m", "aerodynamic moment about the CG, about x_b (rolling)";
    moment_y: "N*m", "aerodynamic moment about the CG, about y_b (pitching)";
    moment_z: "N*m", "aerodynamic moment about the CG, about z_b (yawing)";
    speed_of_sound: "m/s", "speed of sound of the air at the CG";
    pressure: "Pa", "static pressure of the air at the CG";
    temperature: "K", "kinetic temperature of the air at the CG";
    fuze_range: "m", "slant range along the radar fuze's boresight to the ground (NaN: no window, or it misses)";
    fuze_look: "deg", "angle of the fuze boresight from the local down (geodetic vertical) at the CG";
    fuze_incidence: "deg", "angle between the reversed boresight and the ground's normal where it hits";
    fuze_latitude: "deg", "geodetic latitude of the boresight's ground point (flat Earth: NaN)";
    fuze_longitude: "deg", "longitude of the boresight's ground point (flat Earth: NaN)";
    fuze_east: "m", "the ground point east of the point below the CG (local ENU there; flat Earth: in i)";
    fuze_north: "m", "the ground point north of the point below the CG";
}
