//! What an import did that the user should know about, without failing.

use std::fmt;
use std::path::PathBuf;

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
