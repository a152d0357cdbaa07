//! Why a lab log could not be imported: one variant per broken rule, each naming the
//! file, the line and the column (or header) and what was expected.

use std::fmt;
use std::io;
use std::path::PathBuf;

use crate::location::Location;

pub use super::role::Role;

/// A time span `[start, end]` of a log, s, displayed as `start…end s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    /// First time stamp, s.
    pub start_s: f64,
    /// Last time stamp, s.
    pub end_s: f64,
}

impl fmt::Display for Span {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}…{} s", self.start_s, self.end_s)
    }
}

/// Why a turntable or thermostat log could not be imported.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The file could not be opened or read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: Location,
        /// The underlying error.
        source: io::Error,
    },
    /// The file has no lines other than blank lines and `#` comments.
    #[error("{0}: empty file; expected a header line naming the columns, then data rows")]
    Empty(Location),
    /// The file has a header line but no data rows.
    #[error("{0}: header only; expected data rows after the header line")]
    HeaderOnly(Location),
    /// The file is not text (NUL bytes, invalid UTF-8 or control characters).
    #[error("{at}: not a text CSV file ({what}); is this a binary file?")]
    Binary {
        /// The first offending line.
        at: Location,
        /// What was found.
        what: &'static str,
    },
    /// The file is UTF-16 text (Excel's "Unicode text"), which fogcal does not read.
    #[error(
        "{file}: {encoding} text (Excel's \"Unicode text\"), not a binary file; expected \
         UTF-8, Latin-1 or Windows-1252 text: save it as \"CSV UTF-8\" or convert it, e.g. \
         `iconv -f UTF-16 -t UTF-8`"
    )]
    Utf16 {
        /// The log.
        file: Location,
        /// `UTF-16LE` or `UTF-16BE`.
        encoding: &'static str,
    },
    /// A line is implausibly long for a log (no line breaks in a large block of data).
    #[error("{at}: line longer than {limit} bytes; expected a CSV log with one sample per line")]
    LineTooLong {
        /// The line.
        at: Location,
        /// The limit, bytes.
        limit: usize,
    },
    /// A quoted field is not closed on the line where it opens.
    #[error("{at}: unterminated quote; expected a closing '\"' on the same line")]
    UnterminatedQuote {
        /// The line where the quote opens.
        at: Location,
    },
    /// A data row has a different number of fields than the header.
    #[error(
        "{at}: expected {expected} fields as in the header (line {header_line}), found {found}"
    )]
    FieldCount {
        /// The row.
        at: Location,
        /// Fields in the header.
        expected: usize,
        /// Fields in this row.
        found: usize,
        /// The header's line number.
        header_line: u64,
    },
    /// A cell that must hold a number does not.
    #[error("{at}: expected {expected}, found '{found}'")]
    NotANumber {
        /// The cell.
        at: Location,
        /// What the cell should hold ("a number", "a number with a decimal comma").
        expected: &'static str,
        /// The cell's text.
        found: String,
    },
    /// A number is NaN or infinite.
    #[error("{at}: expected a finite number, found '{found}'")]
    NotFinite {
        /// The cell.
        at: Location,
        /// The cell's text.
        found: String,
    },
    /// A time stamp is earlier than the one before it.
    #[error(
        "{at}: time goes backwards: {found_s} s after {previous_s} s on line {previous_line}; \
         expected time stamps that never decrease"
    )]
    TimeBackwards {
        /// The cell.
        at: Location,
        /// This row's time, s.
        found_s: f64,
        /// The previous row's time, s.
        previous_s: f64,
        /// The previous row's line.
        previous_line: u64,
    },
    /// Two header cells have the same name.
    #[error(
        "{at}: duplicate column '{column}' (columns {first} and {second}); expected unique names"
    )]
    DuplicateColumn {
        /// The header line.
        at: Location,
        /// The repeated name.
        column: String,
        /// 1-based position of the first occurrence.
        first: usize,
        /// 1-based position of the second occurrence.
        second: usize,
    },
    /// No column could be found for a required role.
    #[error(
        "{at}: no column for {role}; the columns are {available}{note}; name it with {flag}",
        flag = role.flag()
    )]
    MissingColumn {
        /// The header line.
        at: Location,
        /// The role without a column.
        role: Role,
        /// The header names, quoted and comma-separated.
        available: String,
        /// Why a column that looks like the role was not taken (e.g. it never
        /// changes), with a leading space and parentheses; may be empty.
        note: String,
    },
    /// An explicit mapping names a column that is not in the header.
    #[error(
        "{at}: no column named '{requested}' (given for {role} with {flag}); the columns are {available}",
        flag = role.flag()
    )]
    NoSuchColumn {
        /// The header line.
        at: Location,
        /// The role being mapped.
        role: Role,
        /// The name given.
        requested: String,
        /// The header names, quoted and comma-separated.
        available: String,
    },
    /// Several columns look equally like one role.
    #[error(
        "{at}: columns {candidates} all look like {role}; name the right one with {flag}",
        flag = role.flag()
    )]
    AmbiguousColumn {
        /// The header line.
        at: Location,
        /// The role.
        role: Role,
        /// The candidate names, quoted and comma-separated.
        candidates: String,
    },
    /// One column was mapped to two roles.
    #[error(
        "{at}: column '{column}' is mapped to both {first} and {second}; expected one column per role"
    )]
    ColumnUsedTwice {
        /// The header line.
        at: Location,
        /// The column.
        column: String,
        /// The first role.
        first: Role,
        /// The second role.
        second: Role,
    },
    /// A mapped column's header carries a unit fogcal cannot convert for its role.
    #[error("{at}: unit '{unit}' cannot be used for {role}; expected one of {accepted}")]
    UnknownUnit {
        /// The header cell.
        at: Location,
        /// The unit text from the header.
        unit: String,
        /// The role the column is mapped to.
        role: Role,
        /// The units accepted for the role.
        accepted: &'static str,
    },
    /// There is no temperature: no temperature column in the turntable log and no
    /// thermostat log.
    #[error(
        "{0}: no temperature: the turntable log has no temperature column and no thermostat \
         log was given; expected a gyro temperature column (--temp-col) or a thermostat log (--thermostat)"
    )]
    NoTemperature(Location),
    /// `--temp-source gyro` was asked for but the turntable log has no gyro
    /// temperature column.
    #[error(
        "{at}: --temp-source gyro, but the turntable log has no gyro temperature column \
         (the columns are {available}); name it with --temp-col, or use --temp-source chamber \
         with a thermostat log (--thermostat)"
    )]
    NoGyroTemperature {
        /// The turntable log's header line.
        at: Location,
        /// The header names, quoted and comma-separated.
        available: String,
    },
    /// `--temp-source chamber` was asked for but no thermostat log was given.
    #[error(
        "{0}: --temp-source chamber, but no thermostat log was given; give it with \
         --thermostat, or use --temp-source gyro for the turntable log's own temperature column"
    )]
    NoChamberTemperature(Location),
    /// One or more rows hold an empty, non-numeric or non-finite value in a used
    /// column (up to the first [`MAX_LISTED`] are listed).
    #[error("{}", bad_rows_message(.file, .cells, *.more))]
    BadRows {
        /// The log.
        file: Location,
        /// The first bad cells, one per row, in file order.
        cells: Vec<BadCell>,
        /// Whether there are more bad rows after those listed.
        more: bool,
    },
    /// A gyro voltage too large to be one: most likely a column in mV read as V.
    #[error(
        "{at}: gyro voltage {found_v} V is beyond ±{limit} V; expected a gyro output in V \
         (if the column is in mV, set --voltage-unit mV or write the unit in the header, \
         e.g. 'u [mV]' or 'gyro_mV')",
        limit = MAX_VOLTAGE_V
    )]
    ImplausibleVoltage {
        /// The cell.
        at: Location,
        /// The value after unit conversion, V.
        found_v: f64,
    },
    /// The measured and commanded rates differ by a constant factor: one of them is in
    /// another unit.
    #[error("{0}")]
    RateMismatch(Box<RateMismatch>),
    /// One log has time stamps in seconds and the other date-times.
    #[error(
        "turntable log {} has {turntable_kind} as time stamps but thermostat log {} has \
         {thermostat_kind}; expected both logs of a run to use the same kind of time stamps: \
         export both with date-times or both in seconds (and shift the thermostat log with \
         --thermo-offset-s if its clock differs)",
        turntable.display(), thermostat.display()
    )]
    MixedTimeKinds {
        /// The turntable log.
        turntable: PathBuf,
        /// What its time stamps are.
        turntable_kind: TimeKind,
        /// The thermostat log.
        thermostat: PathBuf,
        /// What its time stamps are.
        thermostat_kind: TimeKind,
    },
    /// The thermostat log does not cover the turntable log's time span.
    #[error("{0}")]
    ThermostatSpan(Box<SpanMismatch>),
    /// A column's header names one unit and the units row under it another.
    #[error(
        "{at}: the header says '{header_unit}' but the units row says '{row_unit}'; \
         expected one unit per column: correct the header or the units row, or declare \
         the unit with the column's unit option"
    )]
    UnitsRowConflict {
        /// The units row's cell.
        at: Location,
        /// The unit written in the header.
        header_unit: String,
        /// The unit written in the units row.
        row_unit: String,
    },
    /// The first row after the header holds names or units, not data: a second header
    /// row that skipping bad rows must never drop.
    #[error(
        "{at}: '{found}' looks like a second header row (names or units), not data; \
         expected numbers from the line after the header (line {header_line}); if N lines \
         come before the data give --header-rows N (a units row among them is applied)"
    )]
    HeaderLikeRow {
        /// The cell.
        at: Location,
        /// What it holds.
        found: String,
        /// The header's line number.
        header_line: u64,
    },
    /// Skipping bad rows would drop more of the log than dropouts explain.
    #[error(
        "{file}: {skipped} of {rows} rows ({pct:.2} %) have a bad value, more than the \
         {max_pct} % that --skip-bad-rows may skip; the first: {first}; check the \
         delimiter, decimal separator and number format, or raise --max-bad-rows-pct"
    )]
    TooManyBadRows {
        /// The log.
        file: Location,
        /// Rows skipped.
        skipped: u64,
        /// Rows in the log, good and bad.
        rows: u64,
        /// `100·skipped/rows`, %.
        pct: f64,
        /// The limit, %.
        max_pct: f64,
        /// The first bad cell.
        first: Box<BadCell>,
    },
    /// An import setting is out of its range.
    #[error("import setting {field} = {value}: expected {expected}")]
    InvalidSetting {
        /// The setting's field name in [`ImportSettings`](super::ImportSettings).
        field: &'static str,
        /// Its value.
        value: String,
        /// Its allowed range.
        expected: &'static str,
    },
    /// The work was cancelled through its [`CancelToken`](crate::progress::CancelToken).
    #[error("{0}: import cancelled")]
    Cancelled(Location),
}

/// Bad rows listed in a [`ImportError::BadRows`] error (and skipped lines listed in a
/// summary).
pub const MAX_LISTED: usize = 10;

/// Largest gyro output voltage magnitude accepted, V.
pub const MAX_VOLTAGE_V: f64 = 50.0;

/// What the time stamps of a log are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TimeKind {
    /// Numbers in seconds (or the header's unit).
    Seconds,
    /// Date-times, converted to seconds since 1970-01-01 00:00:00 UTC (a date-time
    /// without a zone is read as UTC).
    DateTime,
}

impl fmt::Display for TimeKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Seconds => "numbers (seconds)",
            Self::DateTime => "date-times",
        })
    }
}

/// A cell that should hold a number (or a time stamp) but does not.
#[derive(Clone, Debug, PartialEq)]
pub struct BadCell {
    /// The cell.
    pub at: Location,
    /// What it should hold ("a number", "a finite number", "an ISO 8601 date-time", …).
    pub expected: &'static str,
    /// The cell's text.
    pub found: String,
}

impl fmt::Display for BadCell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: expected {}, found '{}'",
            self.at, self.expected, self.found
        )
    }
}

/// The message of [`ImportError::BadRows`].
fn bad_rows_message(file: &Location, cells: &[BadCell], more: bool) -> String {
    const HINT: &str = "--skip-bad-rows skips rows with an empty, non-numeric or non-finite value";
    match cells {
        [one] if !more => format!("{one}; {HINT}"),
        _ => {
            let lines: Vec<String> = cells
                .iter()
                .filter_map(|c| c.at.line.map(|l| l.to_string()))
                .collect();
            let mut s = format!(
                "{file}: {}{} rows with a bad value (lines {}{}); {HINT}",
                cells.len(),
                if more { " or more" } else { "" },
                lines.join(", "),
                if more { ", …" } else { "" }
            );
            for c in cells {
                s.push_str(&format!("\n  {c}"));
            }
            s
        }
    }
}

/// Measured and commanded rates that differ by a constant factor.
#[derive(Debug, thiserror::Error)]
#[error(
    "{file}: the measured rate '{rate_column}' is {ratio:.4} times the commanded rate \
     '{command_column}' on average{hint}; expected them to agree on the plateaus. Write \
     each column's unit in its header (e.g. 'rate [rad/s]', 'rate_rad_s', 'rate [rpm]'), \
     or set --rate-unit deg/s|rad/s|rpm for both"
)]
pub struct RateMismatch {
    /// The turntable log.
    pub file: Location,
    /// The measured-rate column.
    pub rate_column: String,
    /// The commanded-rate column.
    pub command_column: String,
    /// Least-squares factor `Σ ω·ω_cmd / Σ ω_cmd²` over the ends of the command steps.
    pub ratio: f64,
    /// What the factor suggests (with a leading `; `), or empty.
    pub hint: String,
}

/// A thermostat log that does not cover the turntable log's time span.
#[derive(Debug, thiserror::Error)]
#[error(
    "thermostat log {} covers {thermostat_span} but turntable log {} spans {turntable_span} \
     (first sample outside at {first_outside}); expected the thermostat log to cover the whole turntable log",
    thermostat.display(), turntable.display()
)]
pub struct SpanMismatch {
    /// The thermostat log.
    pub thermostat: PathBuf,
    /// Its time span.
    pub thermostat_span: Span,
    /// The turntable log.
    pub turntable: PathBuf,
    /// Its time span.
    pub turntable_span: Span,
    /// The first turntable row outside the thermostat span.
    pub first_outside: Location,
}
