//! Parsing numbers from log cells without allocating, with a decimal point or a
//! decimal comma.
//!
//! Lab logs hold short decimals (`12.345678`, `-0,0421`). Those are parsed on a fast
//! path that is still correctly rounded: when the digits form an integer `m < 2^53` and
//! the decimal exponent `e` satisfies `|e| ≤ 22`, both `m` and `10^|e|` are exact `f64`
//! values, so the single IEEE multiplication or division `m·10^e` is the correctly
//! rounded result (Clinger's fast path, W. D. Clinger, "How to read floating point
//! numbers accurately", PLDI 1990). Everything else (more digits, large exponents,
//! `inf`, `NaN`) goes to the standard library's parser, which is correctly rounded too.

/// Why a cell is not a usable number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum NumberError {
    /// Not a number at all.
    Invalid,
    /// NaN or ±infinity.
    NotFinite,
}

/// Exact powers of ten representable as `f64`.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Whether a cell that failed to read with a decimal point is read again with a
/// decimal comma: in a comma-delimited file (`delimiter` `,`, `decimal_comma` false) a
/// cell holding a comma can only have been quoted (`"-30,024"`, as Excel writes in a
/// decimal-comma locale), and a quoted number with one comma is a decimal comma. Asked
/// only after a failed read, so plain rows pay nothing.
#[inline]
pub(crate) fn quoted_decimal_comma(cell: &[u8], delimiter: u8, decimal_comma: bool) -> bool {
    delimiter == b',' && !decimal_comma && cell.contains(&b',')
}

/// [`parse_number`], reading a quoted decimal comma in a comma-delimited file too
/// ([`quoted_decimal_comma`]).
#[inline]
pub(crate) fn parse_cell(
    cell: &[u8],
    delimiter: u8,
    decimal_comma: bool,
) -> Result<f64, NumberError> {
    match parse_number(cell, decimal_comma) {
        Err(NumberError::Invalid) if quoted_decimal_comma(cell, delimiter, decimal_comma) => {
            parse_number(cell, true)
        }
        other => other,
    }
}

/// Largest integer below which every integer is exact in an `f64`.
const MAX_EXACT: u64 = 1 << 53;

/// Parse `cell` (surrounding ASCII whitespace allowed) as a finite `f64`. With
/// `decimal_comma` the decimal separator is `,` (and `.` is rejected); otherwise `.`.
#[inline]
pub(crate) fn parse_number(cell: &[u8], decimal_comma: bool) -> Result<f64, NumberError> {
    let cell = cell.trim_ascii();
    let sep = if decimal_comma { b',' } else { b'.' };
    if let Some(x) = fast_path(cell, sep) {
        return Ok(x);
    }
    slow_path(cell, decimal_comma)
}

/// `[+-]digits[sep digits][(e|E)[+-]digits]` with few enough digits for an exact
/// result; `None` sends the cell to the slow path (which also finds the errors).
#[inline(always)]
fn fast_path(s: &[u8], sep: u8) -> Option<f64> {
    match scan_number(s, sep)? {
        (x, n) if n == s.len() => Some(x),
        _ => None,
    }
}

/// The number at the start of `s` and its length in bytes: the longest prefix of the
/// form `[+-]digits[sep digits][(e|E)[+-]digits]`, when it has few enough digits
/// for Clinger's fast path (else `None`). What follows the number is not looked at,
/// so a row can be read cell by cell without first being split at its delimiters.
/// The value is bit for bit the one [`parse_number`] gives for the same text.
#[inline(always)]
pub(crate) fn scan_number(s: &[u8], sep: u8) -> Option<(f64, usize)> {
    let mut i = 0;
    let negative = match s.first()? {
        b'-' => {
            i += 1;
            true
        }
        b'+' => {
            i += 1;
            false
        }
        _ => false,
    };
    // At most 19 digits (leading zeros included) fit a u64 without overflow; longer
    // cells take the slow path.
    let mut mantissa: u64 = 0;
    let int_start = i;
    while i < s.len() && s[i].is_ascii_digit() {
        mantissa = mantissa
            .wrapping_mul(10)
            .wrapping_add(u64::from(s[i] - b'0'));
        i += 1;
    }
    let mut digits = i - int_start;
    let mut frac_digits: i32 = 0;
    if i < s.len() && s[i] == sep {
        i += 1;
        let frac_start = i;
        while i < s.len() && s[i].is_ascii_digit() {
            mantissa = mantissa
                .wrapping_mul(10)
                .wrapping_add(u64::from(s[i] - b'0'));
            i += 1;
        }
        frac_digits = (i - frac_start) as i32;
        digits += i - frac_start;
    }
    if digits == 0 || digits > 19 {
        return None;
    }
    let mut exp10 = -frac_digits;
    if i < s.len() && (s[i] == b'e' || s[i] == b'E') {
        i += 1;
        let exp_negative = match s.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
        let start = i;
        let mut e: i32 = 0;
        while i < s.len() && s[i].is_ascii_digit() && e < 1000 {
            e = e * 10 + i32::from(s[i] - b'0');
            i += 1;
        }
        if i == start {
            return None;
        }
        exp10 += if exp_negative { -e } else { e };
    }
    if mantissa >= MAX_EXACT {
        return None;
    }
    let m = mantissa as f64;
    let x = match exp10 {
        0 => m,
        1..=22 => m * POW10[exp10 as usize],
        -22..=-1 => m / POW10[(-exp10) as usize],
        _ => return None,
    };
    Some((if negative { -x } else { x }, i))
}

/// The standard library's parser; a decimal comma, and a Fortran `D` exponent
/// (`1.8D+03`, as Fortran and some LabVIEW exports write doubles), are first mapped to
/// a point and an `e` in a stack buffer (no allocation for any cell a log plausibly
/// holds). Only cells off the fast path get here, so the mapping costs the plain
/// decimals of a log nothing.
fn slow_path(s: &[u8], decimal_comma: bool) -> Result<f64, NumberError> {
    let mut buf = [0u8; 64];
    let fortran = s.iter().any(|&b| b == b'd' || b == b'D');
    if decimal_comma && s.contains(&b'.') {
        return Err(NumberError::Invalid);
    }
    let text = if decimal_comma || fortran {
        let Some(buf) = buf.get_mut(..s.len()) else {
            return Err(NumberError::Invalid);
        };
        for (dst, &src) in buf.iter_mut().zip(s) {
            *dst = match src {
                b',' if decimal_comma => b'.',
                b'd' | b'D' => b'e',
                _ => src,
            };
        }
        &buf[..]
    } else {
        s
    };
    let text = std::str::from_utf8(text).map_err(|_| NumberError::Invalid)?;
    let x: f64 = text.parse().map_err(|_| NumberError::Invalid)?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(NumberError::NotFinite)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn parses_short_decimals_exactly_as_the_standard_library() {
        for s in [
            "0",
            "-0",
            "1",
            "+2.5",
            "12.345678",
            "-0.0421",
            "1e3",
            "2.5E-4",
            "300",
            "0.1",
            "123456789012345678",
            "1.",
            ".5",
            " 7.25 ",
        ] {
            let expected: f64 = s.trim().parse().unwrap();
            assert_eq!(parse_number(s.as_bytes(), false), Ok(expected), "{s}");
        }
    }

    #[test]
    fn reads_a_decimal_comma_and_rejects_a_point_in_that_dialect() {
        assert_eq!(parse_number(b"-0,0421", true), Ok(-0.0421));
        assert_eq!(parse_number(b"1,5e-3", true), Ok(1.5e-3));
        assert_eq!(parse_number(b"1.5", true), Err(NumberError::Invalid));
        assert_eq!(parse_number(b"1,5", false), Err(NumberError::Invalid));
    }

    #[test]
    fn reads_a_fortran_d_exponent_as_an_e_exponent() {
        for (d, e) in [
            ("1.8D+03", "1.8e+03"),
            ("-2.5d-4", "-2.5e-4"),
            ("7D0", "7e0"),
        ] {
            assert_eq!(
                parse_number(d.as_bytes(), false),
                Ok(e.parse().unwrap()),
                "{d}"
            );
        }
        assert_eq!(parse_number(b"1,8D+03", true), Ok(1800.0));
        assert_eq!(parse_number(b"1.8D", false), Err(NumberError::Invalid));
        assert_eq!(parse_number(b"D3", false), Err(NumberError::Invalid));
    }

    #[test]
    fn tells_non_numbers_from_non_finite_numbers() {
        for s in ["", "abc", "1.2.3", "--1", "1e", "0x10", "1 2"] {
            assert_eq!(
                parse_number(s.as_bytes(), false),
                Err(NumberError::Invalid),
                "{s}"
            );
        }
        for s in ["NaN", "nan", "inf", "-inf", "infinity", "1e400"] {
            assert_eq!(
                parse_number(s.as_bytes(), false),
                Err(NumberError::NotFinite),
                "{s}"
            );
        }
    }

    proptest! {
        #[test]
        fn agrees_with_the_standard_library_bit_for_bit(x in proptest::num::f64::NORMAL) {
            let s = format!("{x}");
            prop_assert_eq!(parse_number(s.as_bytes(), false), Ok(s.parse::<f64>().unwrap()));
            let s = format!("{x:e}");
            prop_assert_eq!(parse_number(s.as_bytes(), false), Ok(s.parse::<f64>().unwrap()));
        }

        #[test]
        fn agrees_on_fixed_point_decimals(
            negative: bool, int in 0u64..10_000_000, frac in 0u64..10_000_000_000_000, width in 0usize..13,
        ) {
            let frac = format!("{frac:0>13}");
            let s = format!("{}{int}.{}", if negative { "-" } else { "" }, &frac[..width]);
            let expected: f64 = s.parse().unwrap();
            prop_assert_eq!(parse_number(s.as_bytes(), false), Ok(expected));
            let comma = s.replace('.', ",");
            prop_assert_eq!(parse_number(comma.as_bytes(), true), Ok(expected));
        }
    }
}
