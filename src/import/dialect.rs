//! Guessing how a lab log is written: field delimiter and decimal separator.
//!
//! The guess looks at the header and the first data rows (blank and `#` comment lines
//! skipped). The delimiter is the candidate among `,` `;` tab that splits the header and
//! every sampled row into the same number of fields (quotes respected), preferring
//! `;` and tab over `,` because a `,` in a `;`-delimited file is a decimal comma.
//! An Excel `sep=X` first line sets the delimiter outright.
//! Decimal comma: the delimiter is not `,` and sampled cells look like `12,5` while
//! none look like `12.5`.

use std::fmt;

use super::header_rows::sep_line;
use super::records::BOM;

/// How a log file is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dialect {
    /// Field delimiter: `b','`, `b';'` or `b'\t'`.
    pub delimiter: u8,
    /// Whether numbers use a decimal comma (`12,5`) instead of a point.
    pub decimal_comma: bool,
}

impl Default for Dialect {
    /// Comma-separated with a decimal point.
    fn default() -> Self {
        Self {
            delimiter: b',',
            decimal_comma: false,
        }
    }
}

impl fmt::Display for Dialect {
    /// `comma-separated, decimal point`, `semicolon-separated, decimal comma`, ….
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let delim = match self.delimiter {
            b',' => "comma",
            b';' => "semicolon",
            b'\t' => "tab",
            _ => "other",
        };
        let sep = if self.decimal_comma { "comma" } else { "point" };
        write!(f, "{delim}-separated, decimal {sep}")
    }
}

/// Delimiters tried, in order of preference when several fit.
const CANDIDATES: [u8; 3] = [b'\t', b';', b','];

/// Rows after the header looked at.
const SAMPLE_ROWS: usize = 50;

/// Guess the dialect from the first bytes of a file (`head` may end mid-line; a partial
/// last line is ignored unless it is all there is).
pub fn sniff(head: &[u8]) -> Dialect {
    let head = head.strip_prefix(BOM).unwrap_or(head);
    let complete = match head.iter().rposition(|&b| b == b'\n') {
        Some(end) => &head[..end],
        None => head,
    };
    let lines: Vec<&[u8]> = complete
        .split(|&b| b == b'\n')
        .map(|l| l.strip_suffix(b"\r").unwrap_or(l))
        .filter(|l| !matches!(l.trim_ascii_start().first(), None | Some(b'#')))
        .take(SAMPLE_ROWS + 1)
        .collect();
    // Excel's `sep=X` first line declares the delimiter; the header follows it.
    let declared = lines.first().and_then(|l| sep_line(l));
    let lines = &lines[usize::from(declared.is_some())..];
    let Some(header) = lines.first() else {
        return Dialect::default();
    };
    let rows = &lines[1..];
    let consistent = |d: u8| {
        let n = count_outside_quotes(header, d);
        n > 0 && rows.iter().all(|r| count_outside_quotes(r, d) == n)
    };
    let delimiter = declared
        .or_else(|| CANDIDATES.into_iter().find(|&d| consistent(d)))
        .or_else(|| {
            // No candidate is consistent (ragged rows): take the one that splits the
            // header most, so the row-length error names the real delimiter.
            CANDIDATES
                .into_iter()
                .map(|d| (count_outside_quotes(header, d), d))
                .filter(|&(n, _)| n > 0)
                .max_by_key(|&(n, _)| n)
                .map(|(_, d)| d)
        })
        .unwrap_or(b',');
    let decimal_comma = delimiter != b',' && uses_decimal_comma(rows, delimiter);
    Dialect {
        delimiter,
        decimal_comma,
    }
}

/// Occurrences of `d` in `line` outside double quotes.
fn count_outside_quotes(line: &[u8], d: u8) -> usize {
    let mut quoted = false;
    let mut n = 0;
    for &b in line {
        if b == b'"' {
            quoted = !quoted;
        } else if b == d && !quoted {
            n += 1;
        }
    }
    n
}

/// Whether cells look like `12,5` and none like `12.5`.
fn uses_decimal_comma(rows: &[&[u8]], delimiter: u8) -> bool {
    let (mut comma, mut point) = (false, false);
    for row in rows {
        for cell in row.split(|&b| b == delimiter) {
            let cell = cell.trim_ascii();
            let cell = cell.strip_prefix(b"-").unwrap_or(cell);
            let digits_around = |sep: u8| {
                cell.iter().position(|&b| b == sep).is_some_and(|i| {
                    i > 0
                        && cell[..i].iter().all(u8::is_ascii_digit)
                        && cell.get(i + 1).is_some_and(u8::is_ascii_digit)
                })
            };
            comma |= digits_around(b',');
            point |= digits_around(b'.');
        }
    }
    comma && !point
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dialect(delimiter: u8, decimal_comma: bool) -> Dialect {
        Dialect {
            delimiter,
            decimal_comma,
        }
    }

    #[test]
    fn recognises_a_plain_comma_separated_log() {
        let text = b"time [s],rate [deg/s],u [V]\n0.00,10.0,0.0123\n0.01,10.0,0.0124\n";
        assert_eq!(sniff(text), dialect(b',', false));
    }

    #[test]
    fn recognises_semicolons_with_decimal_commas_behind_a_bom_and_comments() {
        let text = "\u{feff}# Prüfstand 3\r\nZeit (s);Drehrate (°/s);U (V)\r\n0,00;10;0,0123\r\n0,01;10;0,0124\r\n";
        assert_eq!(sniff(text.as_bytes()), dialect(b';', true));
    }

    #[test]
    fn recognises_tabs_and_keeps_a_decimal_point() {
        let text = b"t\tomega\tUout\n0.5\t-300\t1.25\n";
        assert_eq!(sniff(text), dialect(b'\t', false));
    }

    #[test]
    fn a_comma_inside_quotes_in_the_header_does_not_fool_it() {
        let text = b"\"Temp (gyro, internal)\";rate;u\n20,5;10;0,1\n";
        assert_eq!(sniff(text), dialect(b';', true));
    }

    #[test]
    fn an_excel_sep_line_sets_the_delimiter_and_is_not_the_header() {
        let text = b"sep=;\r\ntime;rate;u\r\n0,5;10;0,1\r\n";
        assert_eq!(sniff(text), dialect(b';', true));
        let text = b"sep=,\ntime;rate,u\n0.5;1,0.1\n";
        assert_eq!(sniff(text), dialect(b',', false));
    }

    #[test]
    fn semicolons_with_integers_only_keep_the_decimal_point() {
        let text = b"a;b\n1;2\n3;4\n";
        assert_eq!(sniff(text), dialect(b';', false));
    }
}
