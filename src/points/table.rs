//! The points CSV file: what `fogcal points` writes and `fogcal fit` reads.
//!
//! Columns, in this order: `temperature_c, rate_dps, voltage_v, voltage_std_v, samples,
//! t_start_s, t_end_s, command_dps, temp_span_c, temp_stable, set`. Only the first three
//! are required when reading, so a table made elsewhere (a spreadsheet with
//! `temperature_c, rate_dps, voltage_v`) fits the same model; the rest may be absent or
//! empty: an unknown `voltage_std_v`, `t_start_s` or `t_end_s` reads as NaN (written
//! back as an empty cell), an unknown `samples` as 0, `temp_span_c` as 0 and
//! `temp_stable` as true. Lines starting with `#` are comments (the writer records
//! provenance there, including the temperature source as `# temp_source: gyro` and
//! `# temp_column: T_gyro [°C]`, which [`read_points_meta`] reads back).

use std::io::{self, Read, Write};
use std::path::Path;

use crate::location::Location;

use super::{CalibrationPoint, SetRole};

/// Column names of the points file, in the order they are written.
pub const COLUMNS: [&str; 11] = [
    "temperature_c",
    "rate_dps",
    "voltage_v",
    "voltage_std_v",
    "samples",
    "t_start_s",
    "t_end_s",
    "command_dps",
    "temp_span_c",
    "temp_stable",
    "set",
];

/// How many leading columns of [`COLUMNS`] a points file must have.
const REQUIRED: usize = 3;

/// The comment prefix that records the temperature source (`gyro` or `chamber`).
pub const TEMP_SOURCE_KEY: &str = "temp_source: ";

/// The comment prefix that records the temperature column's header.
pub const TEMP_COLUMN_KEY: &str = "temp_column: ";

/// What a points file's comments record about where its temperatures came from.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PointsMeta {
    /// `gyro` or `chamber`, when recorded.
    pub temp_source: Option<crate::import::TempSource>,
    /// The temperature column's header, when recorded.
    pub temp_column: Option<String>,
}

/// The temperature source and column recorded in a points file's comment lines
/// (written by `fogcal points`); empty for a table made elsewhere.
pub fn read_points_meta(path: &Path) -> io::Result<PointsMeta> {
    let mut head = Vec::with_capacity(1 << 16);
    std::fs::File::open(path)?
        .take(1 << 16)
        .read_to_end(&mut head)?;
    let text = String::from_utf8_lossy(&head);
    let mut meta = PointsMeta::default();
    for line in text.lines() {
        let Some(comment) = line.trim_start().strip_prefix('#') else {
            if !line.trim().is_empty() {
                break;
            }
            continue;
        };
        let comment = comment.trim();
        if let Some(v) = comment.strip_prefix(TEMP_SOURCE_KEY) {
            meta.temp_source = v.parse().ok();
        } else if let Some(v) = comment.strip_prefix(TEMP_COLUMN_KEY) {
            meta.temp_column = Some(v.to_owned());
        }
    }
    Ok(meta)
}

/// Why a points file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum PointsFileError {
    /// The file could not be opened or read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: Location,
        /// The underlying error.
        source: io::Error,
    },
    /// The file has no header line.
    #[error("{0}: empty file; expected a header line with {cols}", cols = COLUMNS[..REQUIRED].join(", "))]
    Empty(Location),
    /// A required column is not in the header.
    #[error("{at}: missing column '{column}'; a points file needs {cols}", cols = COLUMNS[..REQUIRED].join(", "))]
    MissingColumn {
        /// The header line.
        at: Location,
        /// The column that is missing.
        column: &'static str,
    },
    /// A column name appears twice in the header.
    #[error("{at}: duplicate column '{column}'")]
    DuplicateColumn {
        /// The header line.
        at: Location,
        /// The repeated name.
        column: String,
    },
    /// A row has a different number of fields than the header.
    #[error("{at}: expected {expected} fields as in the header, found {found}")]
    FieldCount {
        /// The row.
        at: Location,
        /// Fields in the header.
        expected: usize,
        /// Fields in this row.
        found: usize,
    },
    /// A cell does not hold what its column requires.
    #[error("{at}: expected {expected}, found '{found}'")]
    BadValue {
        /// The cell.
        at: Location,
        /// What the column needs ("a finite number", "a whole number", …).
        expected: &'static str,
        /// The cell's text.
        found: String,
    },
    /// The CSV itself is malformed (for example an unterminated quote, or not text).
    #[error("{at}: malformed CSV: {message}")]
    Malformed {
        /// Where the parser stopped.
        at: Location,
        /// The parser's description.
        message: String,
    },
    /// The file has a header but no points.
    #[error("{0}: no points; the file has a header but no data rows")]
    NoRows(Location),
}

/// Write `points` as CSV to `w`, with `comments` as leading `# ` lines.
pub fn write_points(
    w: &mut dyn Write,
    points: &[CalibrationPoint],
    comments: &[String],
) -> io::Result<()> {
    for c in comments {
        for line in c.lines() {
            writeln!(w, "# {line}")?;
        }
    }
    let mut csv = csv::Writer::from_writer(&mut *w);
    csv.write_record(COLUMNS)?;
    csv.flush()?;
    drop(csv);
    for rows in formatted_rows(points)? {
        w.write_all(&rows)?;
    }
    Ok(())
}

/// Points below which [`formatted_rows`] uses one thread.
const POINTS_PER_THREAD: usize = 4096;

/// The CSV rows of `points`, in order, formatted in parts on up to all cores when
/// there are many (the shortest round-trip text of an `f64` is slow to find).
///
/// `fogcal points` writes once the log is read, when the other cores are idle: on 2
/// cores this takes writing the 40,248 points of the 10 M-row benchmark log
/// (`benches/import.rs`) from about 36 ms to 20-27 ms.
fn formatted_rows(points: &[CalibrationPoint]) -> io::Result<Vec<Vec<u8>>> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(points.len() / POINTS_PER_THREAD)
        .max(1);
    if threads == 1 {
        return Ok(vec![rows(points)?]);
    }
    std::thread::scope(|s| {
        let parts: Vec<_> = points
            .chunks(points.len().div_ceil(threads))
            .map(|part| s.spawn(move || rows(part)))
            .collect();
        parts
            .into_iter()
            .map(|part| {
                part.join()
                    .map_err(|_| io::Error::other("formatting the points failed"))?
            })
            .collect()
    })
}

/// The CSV rows of `points`, without a header. Numbers are written with `Display`,
/// the shortest text that reads back to the same `f64`; an unknown value (NaN, or
/// `None`) is an empty cell.
fn rows(points: &[CalibrationPoint]) -> io::Result<Vec<u8>> {
    let mut csv = csv::Writer::from_writer(Vec::new());
    // One cell buffer for all instead of a `String` per cell: writing the 40,248
    // points of the 10 M-row benchmark log on one core takes about 36 ms, not 47.
    let mut cell = String::new();
    let mut field = |csv: &mut csv::Writer<Vec<u8>>, value: &dyn std::fmt::Display| {
        cell.clear();
        std::fmt::Write::write_fmt(&mut cell, format_args!("{value}")).map_err(io::Error::other)?;
        csv.write_field(&cell).map_err(io::Error::from)
    };
    let known = |x: f64| (!x.is_nan()).then_some(x);
    for p in points {
        field(&mut csv, &p.temperature_c)?;
        field(&mut csv, &p.rate_dps)?;
        field(&mut csv, &p.voltage_v)?;
        field(&mut csv, &Cell(known(p.voltage_std_v)))?;
        field(&mut csv, &p.samples)?;
        field(&mut csv, &Cell(known(p.t_start_s)))?;
        field(&mut csv, &Cell(known(p.t_end_s)))?;
        field(&mut csv, &Cell(p.command_dps))?;
        field(&mut csv, &p.temp_span_c)?;
        field(&mut csv, &p.temp_stable)?;
        field(&mut csv, &Cell(p.set.map(|s| s.as_str())))?;
        csv.write_record(None::<&[u8]>)?;
    }
    csv.into_inner().map_err(|e| e.into_error())
}

/// A value or an empty cell.
struct Cell<T>(Option<T>);

impl<T: std::fmt::Display> std::fmt::Display for Cell<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            Some(x) => x.fmt(f),
            None => Ok(()),
        }
    }
}

/// Whether the file at `path` starts (after blank and `#` comment lines) with a points
/// file header: one naming `command_dps`, `rate_dps` and `voltage_v`. Lab logs are
/// anything else.
pub fn is_points_file(path: &Path) -> std::io::Result<bool> {
    let mut head = Vec::with_capacity(1 << 16);
    std::fs::File::open(path)?
        .take(1 << 16)
        .read_to_end(&mut head)?;
    let text = String::from_utf8_lossy(&head);
    let first = text
        .lines()
        .find(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .unwrap_or_default();
    let cells: Vec<&str> = first.split(',').map(str::trim).collect();
    Ok(COLUMNS[..3].iter().all(|c| cells.contains(c)))
}

/// Read a points file from disk.
pub fn read_points_file(path: &Path) -> Result<Vec<CalibrationPoint>, PointsFileError> {
    let file = std::fs::File::open(path).map_err(|source| PointsFileError::Io {
        file: Location::file(path),
        source,
    })?;
    read_points(file, path)
}

/// Read points from `r`; `path` names the source in error messages.
pub fn read_points(
    mut r: impl Read,
    path: &Path,
) -> Result<Vec<CalibrationPoint>, PointsFileError> {
    let mut bytes = Vec::new();
    r.read_to_end(&mut bytes)
        .map_err(|source| PointsFileError::Io {
            file: Location::file(path),
            source,
        })?;
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count() as u64;
        PointsFileError::Malformed {
            at: Location::line(path, line),
            message: "not UTF-8 text (is this a binary file?)".into(),
        }
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // Keep line numbers as the user's editor shows them: comments are blanked, not removed.
    let cleaned: String = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with('#') {
                ""
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(cleaned.as_bytes());

    let mut header: Option<(u64, Vec<String>)> = None;
    let mut index = [None; COLUMNS.len()];
    let mut points = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| malformed(path, &e))?;
        let line = rec.position().map_or(0, |p| p.line());
        if rec.iter().all(|f| f.is_empty()) {
            continue;
        }
        let Some((_, names)) = &header else {
            let names: Vec<String> = rec.iter().map(str::to_owned).collect();
            for (i, n) in names.iter().enumerate() {
                if names[..i].contains(n) {
                    return Err(PointsFileError::DuplicateColumn {
                        at: Location::line(path, line),
                        column: n.clone(),
                    });
                }
            }
            for (k, col) in COLUMNS.iter().enumerate() {
                index[k] = names.iter().position(|n| n == col);
                if k < REQUIRED && index[k].is_none() {
                    return Err(PointsFileError::MissingColumn {
                        at: Location::line(path, line),
                        column: col,
                    });
                }
            }
            header = Some((line, names));
            continue;
        };
        if rec.len() != names.len() {
            return Err(PointsFileError::FieldCount {
                at: Location::line(path, line),
                expected: names.len(),
                found: rec.len(),
            });
        }
        let cell = |k: usize| index[k].map(|i| rec.get(i).unwrap_or(""));
        let num = |k: usize| -> Result<f64, PointsFileError> {
            let s = cell(k).unwrap_or("");
            s.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad(path, line, COLUMNS[k], "a finite number", s))
        };
        let opt_num = |k: usize| -> Result<Option<f64>, PointsFileError> {
            match cell(k) {
                None | Some("") => Ok(None),
                Some(_) => num(k).map(Some),
            }
        };
        let samples = match cell(4) {
            None | Some("") => 0,
            Some(s) => s
                .parse::<u64>()
                .map_err(|_| bad(path, line, COLUMNS[4], "a whole number of samples", s))?,
        };
        let unknown = |k: usize| opt_num(k).map(|x| x.unwrap_or(f64::NAN));
        let temp_stable = match cell(9) {
            None | Some("") => true,
            Some(s) => match s.to_ascii_lowercase().as_str() {
                "true" | "1" | "yes" => true,
                "false" | "0" | "no" => false,
                _ => return Err(bad(path, line, COLUMNS[9], "true or false", s)),
            },
        };
        let set = match cell(10) {
            None | Some("") => None,
            Some(s) => Some(
                SetRole::parse(s)
                    .ok_or_else(|| bad(path, line, COLUMNS[10], "modelling or verification", s))?,
            ),
        };
        points.push(CalibrationPoint {
            temperature_c: num(0)?,
            rate_dps: num(1)?,
            voltage_v: num(2)?,
            voltage_std_v: unknown(3)?,
            samples,
            t_start_s: unknown(5)?,
            t_end_s: unknown(6)?,
            command_dps: opt_num(7)?,
            temp_span_c: opt_num(8)?.unwrap_or(0.0),
            temp_stable,
            set,
        });
    }
    match header {
        None => Err(PointsFileError::Empty(Location::file(path))),
        Some(_) if points.is_empty() => Err(PointsFileError::NoRows(Location::file(path))),
        Some(_) => Ok(points),
    }
}

fn bad(
    path: &Path,
    line: u64,
    column: &str,
    expected: &'static str,
    found: &str,
) -> PointsFileError {
    PointsFileError::BadValue {
        at: Location::cell(path, line, column),
        expected,
        found: found.to_owned(),
    }
}

fn malformed(path: &Path, e: &csv::Error) -> PointsFileError {
    let line = e.position().map_or(0, |p| p.line());
    PointsFileError::Malformed {
        at: if line > 0 {
            Location::line(path, line)
        } else {
            Location::file(path)
        },
        message: e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn point(t: f64, w: f64, u: f64) -> CalibrationPoint {
        CalibrationPoint {
            temperature_c: t,
            rate_dps: w,
            voltage_v: u,
            voltage_std_v: 1e-3,
            samples: 160,
            t_start_s: 10.0,
            t_end_s: 18.0,
            command_dps: Some(w.round()),
            temp_span_c: 0.02,
            temp_stable: true,
            set: Some(SetRole::Modelling),
        }
    }

    fn roundtrip(points: &[CalibrationPoint]) -> Vec<CalibrationPoint> {
        let mut buf = Vec::new();
        write_points(&mut buf, points, &["made by a test".into()]).unwrap();
        read_points(buf.as_slice(), Path::new("mem.csv")).unwrap()
    }

    proptest! {
        #[test]
        fn points_survive_a_write_read_round_trip_bit_for_bit(
            t in -40.0f64..60.0, w in -400.0f64..400.0, u in -5.0f64..5.0,
            cmd in proptest::option::of(-400.0f64..400.0), stable: bool,
        ) {
            let mut p = point(t, w, u);
            p.command_dps = cmd;
            p.temp_stable = stable;
            p.set = if stable { None } else { Some(SetRole::Verification) };
            prop_assert_eq!(roundtrip(std::slice::from_ref(&p)), vec![p]);
        }
    }

    #[test]
    fn many_points_formatted_in_parts_come_out_in_order() {
        let points: Vec<_> = (0..3 * POINTS_PER_THREAD)
            .map(|i| point(i as f64 / 7.0, i as f64, -(i as f64) / 3.0))
            .collect();
        let mut buf = Vec::new();
        write_points(&mut buf, &points, &[]).unwrap();
        let mut one_part = format!("{}\n", COLUMNS.join(",")).into_bytes();
        one_part.extend(rows(&points).unwrap());
        assert_eq!(buf, one_part);
        assert_eq!(roundtrip(&points), points);
    }

    #[test]
    fn reports_the_line_and_column_of_a_non_numeric_cell() {
        let text = "# comment\ntemperature_c,rate_dps,voltage_v,voltage_std_v,samples,t_start_s,t_end_s\n\
                    20,10,0.08,0.001,100,0,5\n20,ten,0.08,0.001,100,6,11\n";
        let err = read_points(text.as_bytes(), Path::new("p.csv")).unwrap_err();
        assert_eq!(
            err.to_string(),
            "p.csv:4, column 'rate_dps': expected a finite number, found 'ten'"
        );
    }

    #[test]
    fn rejects_nan_and_a_missing_column() {
        let text = "temperature_c,rate_dps,voltage_v,voltage_std_v,samples,t_start_s,t_end_s\n\
                    20,NaN,0.08,0.001,100,0,5\n";
        let err = read_points(text.as_bytes(), Path::new("p.csv")).unwrap_err();
        assert!(
            err.to_string().contains("p.csv:2, column 'rate_dps'"),
            "{err}"
        );
        let text = "temperature_c,voltage_v,samples\n1,3,4\n";
        let err = read_points(text.as_bytes(), Path::new("p.csv")).unwrap_err();
        assert_eq!(
            err.to_string(),
            "p.csv:1: missing column 'rate_dps'; a points file needs temperature_c, rate_dps, voltage_v"
        );
    }

    #[test]
    fn reads_a_table_with_only_temperature_rate_and_voltage() {
        let text = "temperature_c,rate_dps,voltage_v\n20,10,0.08\n-10,-100,-0.7\n";
        let got = read_points(text.as_bytes(), Path::new("p.csv")).unwrap();
        assert_eq!(got.len(), 2);
        let p = &got[1];
        assert_eq!(
            (p.temperature_c, p.rate_dps, p.voltage_v),
            (-10.0, -100.0, -0.7)
        );
        assert!(p.voltage_std_v.is_nan() && p.t_start_s.is_nan() && p.t_end_s.is_nan());
        assert_eq!(
            (p.samples, p.command_dps, p.temp_stable, p.set),
            (0, None, true, None)
        );
        // Unknown values are written back as empty cells and read back the same.
        let mut buf = Vec::new();
        write_points(&mut buf, &got, &[]).unwrap();
        let again = read_points(buf.as_slice(), Path::new("q.csv")).unwrap();
        assert_eq!(again.len(), 2);
        assert!(again[1].voltage_std_v.is_nan());
        assert_eq!(again[1].rate_dps, -100.0);
    }

    #[test]
    fn rejects_a_header_only_file_and_an_empty_file() {
        let head = COLUMNS.join(",");
        let err = read_points(head.as_bytes(), Path::new("p.csv")).unwrap_err();
        assert!(matches!(err, PointsFileError::NoRows(_)), "{err}");
        let err = read_points(&b""[..], Path::new("p.csv")).unwrap_err();
        assert!(matches!(err, PointsFileError::Empty(_)), "{err}");
    }
}
