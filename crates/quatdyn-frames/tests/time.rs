//! The span of dates an epoch accepts (issue 16, defect 2).

#[test]
fn epochs_are_accepted_for_the_years_1000_to_2999_only() {
    use quatdyn_frames::time::{Epoch, TimeOffsets, MJD_FIRST, MJD_LAST};
    // MJD of 1000-01-01 and 2999-12-31 (proleptic Gregorian): days from 1858-11-17 by the calendar
    assert_eq!((MJD_FIRST, MJD_LAST), (-313_698, 416_786));
    let given = TimeOffsets { ut1_minus_utc: Some(0.0), tai_minus_utc: Some(0.0) };
    assert!(Epoch::from_utc_mjd(MJD_FIRST, 0.0, given).is_ok() && Epoch::from_utc_mjd(MJD_LAST, 0.0, given).is_ok());
    for mjd in [MJD_FIRST - 1, MJD_LAST + 1] {
        let e = Epoch::from_utc_mjd(mjd, 0.0, given).unwrap_err().to_string();
        assert!(e.contains("outside the years 1000 to 2999"), "{e}");
    }
}
