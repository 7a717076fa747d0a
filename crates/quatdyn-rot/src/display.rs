//! Numbers in messages: [`G`] prints a float as C's `%g` does (six significant digits, the exponent form below
//! 1e-4 and from 1e6), so an error names 1e-200 or -1.92243e+307 instead of hundreds of digits.

use core::fmt::{self, Write};

/// A float shown as C's `printf("%g")`: six significant digits, trailing zeros dropped, `1e-05` below 1e-4 and
/// `1.5e+06` from 1e6 (C99 §7.19.6.1, the `g` conversion).
///
/// ```
/// use quatdyn_rot::display::G;
/// assert_eq!(format!("{}", G(1e-200)), "1e-200");
/// assert_eq!(format!("{}", G(-1.9224253081500668e307)), "-1.92243e+307");
/// assert_eq!(format!("{}", G(0.000123456789)), "0.000123457");
/// assert_eq!(format!("{}", G(2.5)), "2.5");
/// assert_eq!(format!("{}", G(123456.0)), "123456");
/// assert_eq!(format!("{}", G(1234567.0)), "1.23457e+06");
/// assert_eq!(format!("{}", G(f64::NAN)), "nan");
/// ```
#[derive(Clone, Copy, Debug)]
pub struct G(pub f64);

/// A small stack buffer for the mantissa-exponent text of one float.
struct Buf {
    bytes: [u8; 40],
    len: usize,
}

impl Write for Buf {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.len + s.len();
        if end > self.bytes.len() {
            return Err(fmt::Error);
        }
        self.bytes[self.len..end].copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

impl fmt::Display for G {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_nan() {
            return f.write_str("nan");
        }
        if x.is_infinite() {
            return f.write_str(if x > 0.0 { "inf" } else { "-inf" });
        }
        if x == 0.0 {
            return f.write_str(if x.is_sign_negative() { "-0" } else { "0" });
        }
        // rounded to six significant digits first: the exponent is the rounded value's (9.999995 → 1e+01)
        let mut b = Buf { bytes: [0; 40], len: 0 };
        write!(b, "{x:.5e}")?;
        let text = core::str::from_utf8(&b.bytes[..b.len]).map_err(|_| fmt::Error)?;
        let (mantissa, exp) = text.split_once('e').ok_or(fmt::Error)?;
        let exp: i32 = exp.parse().map_err(|_| fmt::Error)?;
        // "2.50000" → "2.5", "3.00000" → "3"; text without a point keeps its zeros
        let trimmed = |s: &str| -> usize {
            if !s.contains('.') {
                return s.len();
            }
            let t = s.trim_end_matches('0');
            t.len() - usize::from(t.ends_with('.'))
        };
        if (-4..6).contains(&exp) {
            let digits = usize::try_from(5 - exp).unwrap_or(0);
            let mut fixed = Buf { bytes: [0; 40], len: 0 };
            write!(fixed, "{x:.digits$}")?;
            let s = core::str::from_utf8(&fixed.bytes[..fixed.len]).map_err(|_| fmt::Error)?;
            f.write_str(&s[..trimmed(s)])
        } else {
            write!(f, "{}e{}{:02}", &mantissa[..trimmed(mantissa)], if exp < 0 { '-' } else { '+' }, exp.abs())
        }
    }
}
