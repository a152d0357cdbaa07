//! Time stamps as numbers (seconds, or the header's unit) or as date-times.
//!
//! Date-times are parsed with jiff: ISO 8601 as RFC 3339 / RFC 9557 write it
//! (`2026-03-05T08:00:00.000`, a space instead of `T`, a fraction after `.` or `,`,
//! `Z`, a numeric offset or no zone), or a strftime-style pattern given with
//! `--time-format`. They become seconds since 1970-01-01 00:00:00 UTC; a date-time
//! without a zone is read as UTC, so two logs written on the same wall clock stay
//! aligned.

use jiff::fmt::temporal::Pieces;
use jiff::tz::Offset;

use super::error::TimeKind;
use super::header::Conversion;
use super::number::{NumberError, parse_number};
use super::settings::TimeFormat;

/// How the cells of a time column are read.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum TimeParser {
    /// Numbers, converted by the column's unit.
    Seconds,
    /// ISO 8601 date-times.
    Iso,
    /// Date-times in a strftime-style pattern.
    Pattern(String),
}

/// Why a time cell could not be read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TimeError {
    /// Not a number (or NaN/infinite) in a numeric time column.
    Number(NumberError),
    /// Not a date-time in the expected format.
    DateTime,
}

impl TimeParser {
    /// The parser for `format`; `Auto` looks at `cells` (the first time cells of the
    /// log) and takes the first that reads as a number or as an ISO 8601 date-time.
    pub(crate) fn new<'a>(
        format: &TimeFormat,
        cells: impl IntoIterator<Item = &'a [u8]>,
        decimal_comma: bool,
    ) -> Self {
        match format {
            TimeFormat::Seconds => Self::Seconds,
            TimeFormat::Iso8601 => Self::Iso,
            TimeFormat::Pattern(p) => Self::Pattern(p.clone()),
            TimeFormat::Auto => {
                for cell in cells {
                    if parse_number(cell, decimal_comma).is_ok() {
                        return Self::Seconds;
                    }
                    if parse_iso(cell).is_some() {
                        return Self::Iso;
                    }
                }
                Self::Seconds
            }
        }
    }

    /// Numbers or date-times.
    pub(crate) fn kind(&self) -> TimeKind {
        match self {
            Self::Seconds => TimeKind::Seconds,
            Self::Iso | Self::Pattern(_) => TimeKind::DateTime,
        }
    }

    /// What a cell must hold, for messages.
    pub(crate) fn expected(&self, decimal_comma: bool) -> &'static str {
        match self {
            Self::Seconds if decimal_comma => "a time in seconds with a decimal comma",
            Self::Seconds => "a time in seconds",
            Self::Iso => "an ISO 8601 date-time such as 2026-03-05T08:00:00.000",
            Self::Pattern(_) => "a date-time in the --time-format pattern",
        }
    }

    /// The time of `cell`, s.
    #[inline]
    pub(crate) fn parse(
        &self,
        cell: &[u8],
        decimal_comma: bool,
        conversion: Conversion,
    ) -> Result<f64, TimeError> {
        match self {
            Self::Seconds => parse_number(cell, decimal_comma)
                .map(|x| conversion.apply(x))
                .map_err(TimeError::Number),
            Self::Iso => parse_iso(cell).ok_or(TimeError::DateTime),
            Self::Pattern(p) => parse_pattern(p, cell).ok_or(TimeError::DateTime),
        }
    }
}

/// Seconds since the Unix epoch of an ISO 8601 date-time (no zone: UTC).
pub(crate) fn parse_iso(cell: &[u8]) -> Option<f64> {
    let cell = cell.trim_ascii();
    // A bare number is not a date-time (jiff would not take it either, but this
    // keeps the common numeric case cheap when probing).
    if cell.len() < 16 || !cell[..4].iter().all(u8::is_ascii_digit) || cell[4] != b'-' {
        return None;
    }
    let pieces = Pieces::parse(cell).ok()?;
    let time = pieces.time()?;
    let offset = pieces
        .offset()
        .map_or(Offset::UTC, |o| o.to_numeric_offset());
    let ts = offset.to_timestamp(pieces.date().to_datetime(time)).ok()?;
    Some(seconds(ts))
}

/// Seconds since the Unix epoch of `cell` read with a strftime-style `pattern`.
fn parse_pattern(pattern: &str, cell: &[u8]) -> Option<f64> {
    let tm = jiff::fmt::strtime::parse(pattern, cell.trim_ascii()).ok()?;
    let ts = match tm.offset() {
        Some(_) => tm.to_timestamp().ok()?,
        None => Offset::UTC.to_timestamp(tm.to_datetime().ok()?).ok()?,
    };
    Some(seconds(ts))
}

fn seconds(ts: jiff::Timestamp) -> f64 {
    ts.as_second() as f64 + f64::from(ts.subsec_nanosecond()) * 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 2026-03-05T08:00:00Z, seconds since the epoch (20517 days · 86400 + 8 h).
    const MORNING: f64 = 20_517.0 * 86_400.0 + 8.0 * 3600.0;

    #[test]
    fn reads_iso_8601_with_t_or_space_point_or_comma_and_any_zone() {
        let cases = [
            ("2026-03-05T08:00:00.000", 0.0),
            ("2026-03-05 08:00:00,123", 0.123),
            ("2026-03-05T08:00:00.5Z", 0.5),
            ("2026-03-05T09:00:01+01:00", 1.0),
            ("2026-03-05T03:00:02-05:00", 2.0),
            ("  2026-03-05T08:00:00  ", 0.0),
        ];
        for (text, extra) in cases {
            let t = parse_iso(text.as_bytes()).unwrap_or_else(|| panic!("{text}"));
            assert!((t - (MORNING + extra)).abs() < 1e-6, "{text}: {t}");
        }
        assert_eq!(parse_iso(b"34200.05"), None);
        assert_eq!(parse_iso(b"2026-03-05"), None);
        assert_eq!(parse_iso(b"2026-13-05T08:00:00"), None);
    }

    #[test]
    fn a_forced_pattern_reads_a_local_format() {
        let p = TimeParser::Pattern("%d.%m.%Y %H:%M:%S".into());
        let t = p
            .parse(b"05.03.2026 08:00:07", false, Conversion::IDENTITY)
            .unwrap();
        assert_eq!(t, MORNING + 7.0);
        assert_eq!(
            p.parse(b"2026-03-05", false, Conversion::IDENTITY),
            Err(TimeError::DateTime)
        );
    }

    #[test]
    fn auto_detects_numbers_and_date_times_from_the_first_readable_cell() {
        let auto = TimeFormat::Auto;
        let cells: [&[u8]; 2] = [b"", b"2026-03-05T08:00:00"];
        assert_eq!(TimeParser::new(&auto, cells, false), TimeParser::Iso);
        let cells: [&[u8]; 2] = [b"x", b"12,5"];
        assert_eq!(TimeParser::new(&auto, cells, true), TimeParser::Seconds);
    }
}
