//! Time scales, explicitly: UTC, TAI, TT and UT1 as two-part Julian dates.
//!
//! TAI − UTC comes from the built-in leap-second table (IERS Bulletin C, 1972-01-01 to the 37 s step of
//! 2017-01-01; no step has been announced since) or from the user; TT = TAI + 32.184 s exactly (IAU 1991);
//! UT1 = UTC + ΔUT1 with ΔUT1 given by the user (IERS Bulletin A) or taken as 0 and flagged: |ΔUT1| < 0.9 s, which
//! at the Earth's rotation rate is up to 13.5″ of Earth rotation angle. Nothing is downloaded at run time.

use crate::error::{finite, FrameError};

pub const MJD_ZERO: f64 = 2_400_000.5;
/// The first and last MJD an epoch may have: 1000-01-01 and 2999-12-31, proleptic Gregorian (J2000 ± 1000 years; the IAU 2006 P03
/// precession is a polynomial in time, Capitaine, Wallace & Chapront 2003, A&A 412, for use within that span).
pub const MJD_FIRST: i64 = -313_698;
pub const MJD_LAST: i64 = 416_786;
pub const J2000: f64 = 2_451_545.0;
pub const DAYS_PER_CENTURY: f64 = 36_525.0;
pub const TT_MINUS_TAI: f64 = 32.184;

/// (year, month, TAI − UTC in s) from that month's first day (IERS Bulletin C).
const LEAP_SECONDS: [(i32, u32, f64); 28] = [
    (1972, 1, 10.0),
    (1972, 7, 11.0),
    (1973, 1, 12.0),
    (1974, 1, 13.0),
    (1975, 1, 14.0),
    (1976, 1, 15.0),
    (1977, 1, 16.0),
    (1978, 1, 17.0),
    (1979, 1, 18.0),
    (1980, 1, 19.0),
    (1981, 7, 20.0),
    (1982, 7, 21.0),
    (1983, 7, 22.0),
    (1985, 7, 23.0),
    (1988, 1, 24.0),
    (1990, 1, 25.0),
    (1991, 1, 26.0),
    (1992, 7, 27.0),
    (1993, 7, 28.0),
    (1994, 7, 29.0),
    (1996, 1, 30.0),
    (1997, 7, 31.0),
    (1999, 1, 32.0),
    (2006, 1, 33.0),
    (2009, 1, 34.0),
    (2012, 7, 35.0),
    (2015, 7, 36.0),
    (2017, 1, 37.0),
];

/// Modified Julian Date (0h) of a Gregorian calendar date (Fliegel & Van Flandern 1968, as in SOFA's iauCal2jd).
pub fn calendar_to_mjd(year: i32, month: u32, day: u32) -> Result<i64, FrameError> {
    const MONTH_DAYS: [u32; 12] = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    if !(-4799..=1_000_000).contains(&year) || !(1..=12).contains(&month) {
        return Err(FrameError::BadDate(format!("{year:04}-{month:02}-{day:02}")));
    }
    let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    let max_day = MONTH_DAYS[month as usize - 1] + u32::from(month == 2 && leap);
    if day == 0 || day > max_day {
        return Err(FrameError::BadDate(format!("{year:04}-{month:02}-{day:02}")));
    }
    let (y, m, d) = (year as i64, month as i64, day as i64);
    let my = (m - 14) / 12;
    let iypmy = y + my;
    Ok((1461 * (iypmy + 4800)) / 4 + (367 * (m - 2 - 12 * my)) / 12 - (3 * ((iypmy + 4900) / 100)) / 4 + d - 2_432_076)
}

/// TAI − UTC (s) on a UTC date from the built-in table; an error before 1972 (give it explicitly there).
pub fn tai_minus_utc(year: i32, month: u32) -> Result<f64, FrameError> {
    tai_minus_utc_mjd(calendar_to_mjd(year, month, 1)?)
        .map_err(|_| FrameError::BadDate(format!("{year:04}-{month:02}: before 1972 give TAI - UTC explicitly")))
}

/// TAI − UTC (s) on the UTC day with this Modified Julian Date, from the built-in table.
pub fn tai_minus_utc_mjd(mjd: i64) -> Result<f64, FrameError> {
    LEAP_SECONDS
        .iter()
        .rev()
        .find(|(y, m, _)| calendar_to_mjd(*y, *m, 1).is_ok_and(|start| start <= mjd))
        .map(|e| e.2)
        .ok_or_else(|| FrameError::BadDate(format!("MJD {mjd}: before 1972 give TAI - UTC explicitly")))
}

/// Offsets a user may give; `None` means "use the default" (leap-second table; ΔUT1 = 0, flagged).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TimeOffsets {
    /// UT1 − UTC (s), from IERS Bulletin A.
    pub ut1_minus_utc: Option<f64>,
    /// TAI − UTC (s).
    pub tai_minus_utc: Option<f64>,
}

/// An instant, held as TT and UT1 two-part Julian dates (jd1 + jd2, jd1 a whole or half day).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Epoch {
    pub tt: (f64, f64),
    pub ut1: (f64, f64),
    /// True when ΔUT1 was not given and 0 was used.
    pub ut1_assumed: bool,
}

impl Epoch {
    /// From a UTC calendar date and time of day (seconds may reach 60.999 on a leap-second day).
    pub fn from_utc(
        year: i32,
        month: u32,
        day: u32,
        hour: u32,
        minute: u32,
        second: f64,
        offsets: TimeOffsets,
    ) -> Result<Self, FrameError> {
        finite("seconds", [second])?;
        if hour > 23 || minute > 59 || !(0.0..61.0).contains(&second) {
            return Err(FrameError::BadDate(format!("time of day {hour:02}:{minute:02}:{second}")));
        }
        let mjd = calendar_to_mjd(year, month, day)?;
        Self::from_utc_mjd(mjd, f64::from(hour * 3600 + minute * 60) + second, offsets)
    }

    /// From a UTC day (Modified Julian Date) and the UTC seconds into it (up to 86 400.999 on a leap-second day).
    pub fn from_utc_mjd(mjd: i64, utc_sec: f64, offsets: TimeOffsets) -> Result<Self, FrameError> {
        finite("seconds", [utc_sec])?;
        if !(MJD_FIRST..=MJD_LAST).contains(&mjd) {
            return Err(FrameError::BadDate(format!(
                "MJD {mjd} is outside the years 1000 to 2999 (J2000 ± 1000 years), where the IAU 2006/2000A \
                 precession-nutation polynomials are meant to be used"
            )));
        }
        if !(0.0..86_401.0).contains(&utc_sec) {
            return Err(FrameError::BadDate(format!("{utc_sec} s is not a time of day")));
        }
        let dat = match offsets.tai_minus_utc {
            Some(v) => v,
            None => tai_minus_utc_mjd(mjd)?,
        };
        let (dut1, assumed) = match offsets.ut1_minus_utc {
            Some(v) if v.is_finite() && v.abs() < 1.0 => (v, false),
            Some(_) => return Err(FrameError::OutOfRange("UT1 - UTC must be finite and below 1 s in magnitude")),
            None => (0.0, true),
        };
        let jd1 = MJD_ZERO + mjd as f64;
        Ok(Self {
            tt: (jd1, (utc_sec + dat + TT_MINUS_TAI) / 86_400.0),
            ut1: (jd1, (utc_sec + dut1) / 86_400.0),
            ut1_assumed: assumed,
        })
    }

    /// From a TT two-part Julian date and UT1 − TT in seconds (≈ −69.2 s in 2025).
    pub fn from_tt(jd1: f64, jd2: f64, ut1_minus_tt: f64) -> Result<Self, FrameError> {
        finite("Julian date", [jd1, jd2, ut1_minus_tt])?;
        Ok(Self { tt: (jd1, jd2), ut1: (jd1, jd2 + ut1_minus_tt / 86_400.0), ut1_assumed: false })
    }

    /// Julian centuries of TT since J2000.0.
    #[must_use]
    pub fn tt_centuries(&self) -> f64 {
        ((self.tt.0 - J2000) + self.tt.1) / DAYS_PER_CENTURY
    }

    /// This epoch shifted by `seconds` (same ΔUT1 and TT − UTC).
    #[must_use]
    pub fn plus_seconds(&self, seconds: f64) -> Self {
        let d = seconds / 86_400.0;
        Self { tt: (self.tt.0, self.tt.1 + d), ut1: (self.ut1.0, self.ut1.1 + d), ..*self }
    }
}

/// Earth rotation angle θ(UT1) (IERS Conventions 2010, eq. 5.15), rad in [0, 2π).
#[must_use]
pub fn earth_rotation_angle(e: &Epoch) -> f64 {
    let (d1, d2) = e.ut1;
    let t = (d1 - J2000) + d2;
    let f = d1.rem_euclid(1.0) + d2.rem_euclid(1.0);
    (core::f64::consts::TAU * (f + 0.779_057_273_264_0 + 0.002_737_811_911_354_48 * t))
        .rem_euclid(core::f64::consts::TAU)
}

/// Greenwich mean sidereal time, IAU 2006 (IERS Conventions 2010, eq. 5.32; Capitaine et al. 2003), rad.
#[must_use]
pub fn gmst(e: &Epoch) -> f64 {
    let t = e.tt_centuries();
    let poly = 0.014_506
        + (4_612.156_534 + (1.391_581_7 + (-0.000_000_44 + (-0.000_029_956 - 0.000_000_036_8 * t) * t) * t) * t) * t;
    (earth_rotation_angle(e) + poly * ARCSEC).rem_euclid(core::f64::consts::TAU)
}

pub const ARCSEC: f64 = core::f64::consts::PI / 648_000.0;
