//! The lines before the data: Excel's `sep=;` line, the names, and a units row.
//!
//! Excel writes `sep=;` as the first line of a CSV it means to read back; that line
//! sets the delimiter and is not the header. LabVIEW and many data loggers write the
//! units in a second row under the names (`time,rate_cmd,rate,u,T_gyro` then
//! `s,rad/s,rad/s,V,degC`). Such a row is recognised when every non-empty cell is a
//! unit of [`Unit::parse`]'s grammar; with an explicit number of header rows a row with
//! at least one such unit is a units row, and its other non-empty cells are kept as
//! unit texts (so a used column with an unknown unit is refused by its role, never
//! read in the base unit).

use crate::location::Location;

use super::error::{BadCell, ImportError};
use super::header::{Header, Unit};

/// The delimiter an Excel `sep=X` line declares (`sep=;`, `"sep=,"`, `SEP=\t`), or
/// `None` when `line` is not one.
pub(crate) fn sep_line(line: &[u8]) -> Option<u8> {
    let line = line.strip_suffix(b"\r").unwrap_or(line).trim_ascii_start();
    let line = line
        .strip_prefix(b"\"")
        .and_then(|l| l.strip_suffix(b"\""))
        .unwrap_or(line);
    match line {
        [s, e, p, b'=', d] if [s, e, p].map(u8::to_ascii_lowercase) == *b"sep" => Some(*d),
        _ => None,
    }
}

/// Whether a cell of a units row is empty (or a dash for a dimensionless column).
fn blank(cell: &str) -> bool {
    matches!(cell.trim(), "" | "-" | "1")
}

/// The cells of `row` as a units row for `headers`, or `None` when it is not one: the
/// same number of cells, and every non-empty cell a unit (`lenient`: at least one).
pub(crate) fn units_row(row: &[String], headers: usize, lenient: bool) -> Option<Vec<String>> {
    if row.len() != headers {
        return None;
    }
    let known = row.iter().filter(|c| Unit::parse(c).is_some()).count();
    let filled = row.iter().filter(|c| !blank(c)).count();
    let units = known > 0 && (lenient || known == filled);
    units.then(|| row.iter().map(|c| c.trim().to_owned()).collect())
}

/// Give each header the unit of its cell in a units row at `at`. A header that names
/// a unit already keeps it when the row agrees; a different unit in the row is an
/// error, since one of the two is wrong and the import cannot tell which.
pub(crate) fn apply_units(
    headers: &mut [Header],
    units: &[String],
    at: &Location,
) -> Result<(), ImportError> {
    for (h, cell) in headers.iter_mut().zip(units) {
        if blank(cell) {
            continue;
        }
        let unit = Unit::parse(cell);
        match (&h.unit_text, h.unit) {
            (None, _) => {
                h.unit_text = Some(cell.clone());
                h.unit = unit;
            }
            (Some(_), Some(own)) if unit == Some(own) => {}
            (Some(own), _) => {
                return Err(ImportError::UnitsRowConflict {
                    at: Location {
                        column: Some(h.raw.clone()),
                        ..at.clone()
                    },
                    header_unit: own.clone(),
                    row_unit: cell.clone(),
                });
            }
        }
    }
    Ok(())
}

/// Whether `cells`, the first row after the lines before the data, is another header
/// row: every non-empty cell a unit or a digit-free word (a name), not a dropout
/// marker such as `NaN`. Numbers and date-times always hold a digit.
pub(crate) fn header_like_row(cells: &[String]) -> bool {
    let dropout = |t: &str| {
        [
            "nan",
            "inf",
            "-inf",
            "+inf",
            "infinity",
            "-infinity",
            "null",
        ]
        .iter()
        .any(|d| t.eq_ignore_ascii_case(d))
    };
    let filled: Vec<&str> = cells
        .iter()
        .map(|c| c.trim())
        .filter(|c| !c.is_empty())
        .collect();
    !filled.is_empty()
        && filled.iter().all(|t| {
            Unit::parse(t).is_some() || (!dropout(t) && !t.bytes().any(|b| b.is_ascii_digit()))
        })
}

/// Check the `max_bad_rows_pct` setting: a share in 0…100 %.
pub(crate) fn check_bad_rows_pct(pct: f64) -> Result<(), ImportError> {
    if (0.0..=100.0).contains(&pct) {
        Ok(())
    } else {
        Err(ImportError::InvalidSetting {
            field: "max_bad_rows_pct",
            value: pct.to_string(),
            expected: "a share of the rows between 0 and 100 %",
        })
    }
}

/// Refuse a log of which more than `max_pct` % of the rows (`good` kept, `skipped`
/// skipped) were skipped; `first` is the first bad cell, shown as an example.
pub(crate) fn check_skipped_share(
    file: &std::path::Path,
    good: u64,
    skipped: u64,
    max_pct: f64,
    first: Option<&BadCell>,
) -> Result<(), ImportError> {
    let rows = good + skipped;
    let pct = if rows == 0 {
        0.0
    } else {
        100.0 * skipped as f64 / rows as f64
    };
    match first {
        Some(first) if skipped > 0 && pct > max_pct => Err(ImportError::TooManyBadRows {
            file: Location::file(file),
            skipped,
            rows,
            pct,
            max_pct,
            first: Box::new(first.clone()),
        }),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(text: &str) -> Vec<String> {
        text.split(',').map(str::to_owned).collect()
    }

    #[test]
    fn reads_the_delimiter_of_an_excel_sep_line() {
        assert_eq!(sep_line(b"sep=;"), Some(b';'));
        assert_eq!(sep_line(b"\"sep=,\"\r"), Some(b','));
        assert_eq!(sep_line(b"SEP=\t"), Some(b'\t'));
        assert_eq!(sep_line(b"sep"), None);
        assert_eq!(sep_line(b"time;rate"), None);
    }

    #[test]
    fn a_row_of_units_is_a_units_row_and_a_row_of_numbers_is_not() {
        assert!(units_row(&cells("s,rad/s,rad/s,V,degC"), 5, false).is_some());
        assert!(units_row(&cells("s,,deg/s,-,°F"), 5, false).is_some());
        assert!(units_row(&cells("0.0,1.5,1.5,0.1,20"), 5, false).is_none());
        assert!(units_row(&cells("s,rad/min"), 2, false).is_none());
        assert!(units_row(&cells("s,rad/min"), 2, true).is_some());
        assert!(units_row(&cells("s,V"), 3, true).is_none());
    }

    #[test]
    fn a_units_row_gives_its_units_and_refuses_to_contradict_a_header() {
        let at = Location::line(std::path::Path::new("log.csv"), 2);
        let mut headers: Vec<Header> = ["time", "rate", "T [°C]"]
            .into_iter()
            .map(Header::parse)
            .collect();
        apply_units(&mut headers, &cells("ms,rad/s,degC"), &at).unwrap();
        assert_eq!(headers[0].unit, Some(Unit::Milliseconds));
        assert_eq!(headers[1].unit, Some(Unit::RadPerS));
        assert_eq!(headers[2].unit, Some(Unit::Celsius));
        let e = apply_units(&mut headers, &cells("ms,rad/s,degF"), &at).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("log.csv:2") && text.contains("T [°C]"),
            "{text}"
        );
        assert!(text.contains("°C") && text.contains("degF"), "{text}");
    }

    #[test]
    fn a_row_of_names_or_units_is_a_header_row_and_data_or_dropouts_are_not() {
        assert!(header_like_row(&cells("s,rad/min,rad/s,V,degC")));
        assert!(header_like_row(&cells("Zeit,Drehrate,,Spannung")));
        assert!(!header_like_row(&cells("0.0,1.5,x,0.1")));
        assert!(!header_like_row(&cells("2026-03-05T08:00:00,Ein,Aus")));
        assert!(!header_like_row(&cells("NaN,NaN,NaN")));
        assert!(!header_like_row(&cells(",,")));
    }
}
