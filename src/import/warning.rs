//! What an import did that the user should know about, without failing.

use std::fmt;
use std::path::PathBuf;

use super::role::Role;
use crate::location::Location;

/// A notice from an import, shown on stderr by the CLI and in the workbench.
#[derive(Clone, Debug, PartialEq)]
pub enum ImportWarning {
    /// The file does not end with a line end: its last line was cut short (a logger
    /// killed mid-write) and was dropped.
    IncompleteLastLine {
        /// The log.
        file: PathBuf,
        /// The dropped line.
        line: u64,
    },
    /// Both a gyro temperature column and a thermostat log exist; `--temp-source auto`
    /// used the gyro's.
    BothTemperatures {
        /// The turntable log's temperature column.
        gyro_column: String,
        /// The thermostat log.
        thermostat: PathBuf,
        /// Its chamber temperature column.
        chamber_column: String,
    },
    /// A declared unit (`--voltage-unit`, `--rate-unit`) differs from the one in the
    /// column's header; the declared one was used.
    UnitOverridden {
        /// The column.
        column: String,
        /// The header's unit.
        header_unit: String,
        /// The unit used.
        used: String,
        /// The flag that declared it.
        flag: &'static str,
    },
    /// Logging stopped for longer than a few sample intervals while the commanded
    /// rate stayed the same: a plateau with a hole. Plateau detection keeps one point
    /// for that step (the longer side of the gap, if it still meets the dwell).
    TimeGap {
        /// The log.
        file: PathBuf,
        /// The last line before the gap.
        line_before: u64,
        /// The first line after it.
        line_after: u64,
        /// The gap, s.
        gap_s: f64,
        /// The typical step between time stamps before it, s.
        interval_s: f64,
        /// The commanded rate on both sides, deg/s.
        command_dps: f64,
    },
    /// A turntable-log column looks like a temperature (by its unit or name) but no
    /// role took it: it may be the gyro's own sensor under a name fogcal does not know.
    UnusedTemperatureColumn {
        /// The log.
        file: PathBuf,
        /// The column's header.
        column: String,
        /// What the session's temperature is instead: the gyro column used, or the
        /// thermostat log and its chamber column.
        used: UsedTemperature,
    },
    /// On settled plateaus the gyro's temperature sensor and the chamber differ by
    /// more than `limit_k`: a sensor in another unit or place than assumed, or a
    /// chamber log of another run.
    GyroChamberApart {
        /// The turntable log and its gyro temperature column.
        gyro: Location,
        /// The thermostat log.
        thermostat: PathBuf,
        /// The worst plateau's start and end, s.
        span_s: (f64, f64),
        /// The gyro sensor's mean on it, °C.
        gyro_c: f64,
        /// The chamber's temperature at its middle, °C.
        chamber_c: f64,
        /// Settled plateaus further apart than the limit.
        count: usize,
        /// The limit, K.
        limit_k: f64,
    },
    /// Rows with a bad value were skipped (`--skip-bad-rows`).
    SkippedRows {
        /// The log.
        file: PathBuf,
        /// Rows skipped.
        count: u64,
        /// The first skipped lines.
        lines: Vec<u64>,
    },
}

/// The temperature an import used, as named in a warning.
#[derive(Clone, Debug, PartialEq)]
pub enum UsedTemperature {
    /// The turntable log's gyro temperature column (its header).
    Gyro(String),
    /// A thermostat log and its chamber temperature column.
    Chamber(PathBuf, String),
}

impl fmt::Display for UsedTemperature {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Gyro(column) => write!(f, "the gyro temperature is read from '{column}'"),
            Self::Chamber(file, column) => write!(
                f,
                "the chamber temperature of {} ('{column}') is used instead",
                file.display()
            ),
        }
    }
}

impl fmt::Display for ImportWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::IncompleteLastLine { file, line } => write!(
                f,
                "{}:{line}: the last line has no line end (the file was cut short); it was dropped",
                file.display()
            ),
            Self::BothTemperatures {
                gyro_column,
                thermostat,
                chamber_column,
            } => write!(
                f,
                "temperature from the turntable log's gyro column '{gyro_column}' \
                 (--temp-source auto); the thermostat log {}'s '{chamber_column}' is not used \
                 (--temp-source chamber uses it)",
                thermostat.display()
            ),
            Self::UnitOverridden {
                column,
                header_unit,
                used,
                flag,
            } => write!(
                f,
                "column '{column}' says {header_unit} in its header, but {flag} {used} was used"
            ),
            Self::TimeGap {
                file,
                line_before,
                line_after,
                gap_s,
                interval_s,
                command_dps,
            } => write!(
                f,
                "{}: logging stops for {gap_s} s between lines {line_before} and {line_after} \
                 (samples every {interval_s} s) while the commanded rate stays {command_dps} deg/s; \
                 that step gives one point, from the longer side of the gap if it still lasts \
                 the dwell",
                file.display()
            ),
            Self::UnusedTemperatureColumn { file, column, used } => write!(
                f,
                "{}: column '{column}' looks like a temperature but is not used; {used} \
                 ({} '{column}' reads it as {})",
                file.display(),
                Role::Temp.flag(),
                Role::Temp
            ),
            Self::GyroChamberApart {
                gyro,
                thermostat,
                span_s,
                gyro_c,
                chamber_c,
                count,
                limit_k,
            } => write!(
                f,
                "{gyro}: the gyro temperature differs from the chamber's ({}) by more than \
                 {limit_k} K on {count} settled plateaus, most on {:.1}–{:.1} s \
                 ({gyro_c:.2} °C against {chamber_c:.2} °C); check the column's unit \
                 (--temp-unit) and that both logs are of the same run",
                thermostat.display(),
                span_s.0,
                span_s.1
            ),
            Self::SkippedRows { file, count, lines } => {
                let list: Vec<String> = lines.iter().map(u64::to_string).collect();
                let more = if *count > lines.len() as u64 {
                    ", …"
                } else {
                    ""
                };
                write!(
                    f,
                    "{}: skipped {count} rows with a bad value (--skip-bad-rows): lines {}{more}",
                    file.display(),
                    list.join(", ")
                )
            }
        }
    }
}
