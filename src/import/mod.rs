//! Reading turntable and thermostat logs as they come off lab equipment.
//!
//! Lab files are not uniform, so an import first guesses how the file is written
//! ([`Dialect`]: `,` `;` or tab delimited, decimal point or comma; a UTF-8 BOM, CRLF
//! line ends and `#` comment lines are handled) and which column is which (by header
//! name and unit, e.g. `rate_cmd [deg/s]`, `Time (s)`, `Uout [mV]`, `T_gyro [°C]`;
//! overridable with [`TurntableMapping`] / [`ThermostatMapping`]). Units in headers
//! (`[mV]`, `(rad/s)`) or name suffixes (`_mV`, `_rad_s`, `_dps`, `_degC`) are
//! converted to s, deg/s, V and °C. Time stamps are seconds or date-times (ISO 8601
//! or a pattern). [`ImportSettings`] holds every choice of the import stage.
//!
//! Turntable logs are streamed ([`stream_turntable`]): memory does not grow with the
//! number of rows. Thermostat logs are small and read whole ([`read_thermostat`]).
//! Every malformed input is an [`ImportError`] naming file, line and column.

mod chunks;
mod dialect;
mod error;
mod header;
mod header_rows;
mod number;
mod plain_row;
mod probe;
mod records;
mod role;
mod roles;
mod settings;
mod source;
mod thermostat;
mod time;
mod turntable;
mod turntable_stream;
mod unit_choice;
mod warning;

pub use dialect::{Dialect, sniff};
pub use error::{
    BadCell, ImportError, MAX_LISTED, MAX_VOLTAGE_V, RateMismatch, Role, Span, SpanMismatch,
    TimeKind,
};
pub use header::{Conversion, Header, Unit, UnitKind};
pub use settings::{
    ImportSettings, RateUnit, TempSource, ThermostatMapping, TimeFormat, TurntableMapping,
    VoltageUnit,
};
pub use source::LogSource;
pub use thermostat::{ThermostatLog, read_thermostat, read_thermostat_from};
pub use turntable::{ImportSummary, TempUsed, TurntableColumns, TurntableSample, stream_turntable};
pub use unit_choice::{TempUnit, TimeUnit};
pub use warning::{ImportWarning, UsedTemperature};

use roles::ColumnFacts;
use source::OpenLog;

/// The roles of a turntable log, in the order they are guessed.
const TURNTABLE_ROLES: [Role; 5] = [
    Role::Command,
    Role::Time,
    Role::Voltage,
    Role::Temp,
    Role::Rate,
];

/// The roles of a thermostat log, in the order they are guessed.
const THERMOSTAT_ROLES: [Role; 2] = [Role::ThermoTime, Role::ThermoTemp];

/// The start of a log, for a column-mapping view: dialect, headers, the first rows as
/// text and the role guessed for each column.
#[derive(Clone, Debug, PartialEq)]
pub struct FilePreview {
    /// The file, as named in messages.
    pub file: std::path::PathBuf,
    /// How the file is written.
    pub dialect: Dialect,
    /// 1-based line of the header.
    pub header_line: u64,
    /// The header cells.
    pub headers: Vec<Header>,
    /// The first data rows: line number and cells as text.
    pub rows: Vec<(u64, Vec<String>)>,
    /// The role each column would get if the file were read as a turntable log.
    pub turntable_roles: Vec<Option<Role>>,
    /// The role each column would get if the file were read as a thermostat log.
    pub thermostat_roles: Vec<Option<Role>>,
    /// Whether each column held the same value in every sampled row (never guessed
    /// as a time, rate or voltage).
    pub constant: Vec<bool>,
}

/// Read the header and up to `max_rows` data rows of `source`, and guess column roles
/// (columns listed in `unused` are left out of the guess, as an import would).
/// Rows are shown as they are (not checked); a header-only file previews with no rows.
pub fn preview(
    source: &LogSource,
    max_rows: usize,
    unused: &[String],
) -> Result<FilePreview, ImportError> {
    let mut log = OpenLog::open(source, None)?;
    let constant = probe::constant_columns(
        source,
        log.dialect.delimiter,
        log.data_line,
        log.headers.len(),
    );
    let facts = ColumnFacts::new(&log.headers, unused, constant);
    let mut rows = Vec::new();
    while rows.len() < max_rows && log.records.next_record()? {
        let r = &log.records;
        let cells = (0..r.len())
            .map(|i| String::from_utf8_lossy(r.field(i)).into_owned())
            .collect();
        rows.push((r.line_no(), cells));
    }
    Ok(FilePreview {
        turntable_roles: roles::guess(&log.headers, &TURNTABLE_ROLES, &facts),
        thermostat_roles: roles::guess(&log.headers, &THERMOSTAT_ROLES, &facts),
        constant: facts.constant.clone(),
        file: log.name,
        dialect: log.dialect,
        header_line: log.header_line,
        headers: log.headers,
        rows,
    })
}

#[cfg(test)]
mod tests;
