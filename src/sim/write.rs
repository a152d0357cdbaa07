//! Writing a simulated session: the CSV logs and `truth.json`, through
//! [`crate::fsio`] so that nothing is half-written or silently replaced.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::fsio::{self, Overwrite};

use super::run::{ThermostatRow, TurntableRow};
use super::{Session, SimError};

/// Header of a turntable log: time, commanded rate, measured rate, gyro output
/// voltage, gyro temperature sensor, with units.
pub const TURNTABLE_HEADER: &str = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]";

/// Header of a thermostat log: time, set point, chamber air temperature, with units.
pub const THERMOSTAT_HEADER: &str = "time [s],setpoint [°C],T_chamber [°C]";

/// Name of the truth file in a session directory.
pub const TRUTH_FILE: &str = "truth.json";

/// Write a turntable log (header, then one line per row) and return the row count.
///
/// Digits: time to 1 ms, rates to 1 mdeg/s (command) and 0.1 mdeg/s (measured),
/// u to 1 µV, temperature to 0.1 m°C (the sensor's 0.0625 °C steps exactly).
pub fn write_turntable_log(
    w: &mut dyn Write,
    rows: impl IntoIterator<Item = TurntableRow>,
) -> io::Result<u64> {
    writeln!(w, "{TURNTABLE_HEADER}")?;
    let mut n = 0;
    for r in rows {
        writeln!(
            w,
            "{:.3},{:.3},{:.4},{:.6},{:.4}",
            r.time_s,
            r.rate_cmd_dps,
            r.rate_dps,
            r.voltage_v,
            // `+ 0.0` turns a −0.0 into 0.0 so a reading never prints as "-0.0000".
            r.temp_gyro_c + 0.0
        )?;
        n += 1;
    }
    Ok(n)
}

/// Write a thermostat log (header, then one line per row) and return the row count.
/// Digits: time to 1 ms, set point to 0.1 °C, chamber temperature to 1 m°C.
pub fn write_thermostat_log(
    w: &mut dyn Write,
    rows: impl IntoIterator<Item = ThermostatRow>,
) -> io::Result<u64> {
    writeln!(w, "{THERMOSTAT_HEADER}")?;
    let mut n = 0;
    for r in rows {
        writeln!(
            w,
            "{:.3},{:.1},{:.3}",
            r.time_s,
            r.setpoint_c + 0.0,
            r.temp_chamber_c + 0.0
        )?;
        n += 1;
    }
    Ok(n)
}

impl Session {
    /// The file names [`write_dir`](Self::write_dir) writes, in order.
    pub fn file_names(&self) -> Vec<String> {
        let mut names = Vec::new();
        for run in &self.truth.runs {
            names.push(run.turntable_file.clone());
            names.push(run.thermostat_file.clone());
        }
        names.push(TRUTH_FILE.to_owned());
        names
    }

    /// Write both runs' logs and `truth.json` into `dir` (created if missing) and
    /// return the paths written.
    ///
    /// With [`Overwrite::Refuse`], if any of the files already exists nothing at all is
    /// written and the existing files are left untouched.
    pub fn write_dir(&self, dir: &Path, overwrite: Overwrite) -> Result<Vec<PathBuf>, SimError> {
        std::fs::create_dir_all(dir).map_err(|source| SimError::CreateDir {
            path: dir.to_path_buf(),
            source,
        })?;
        let paths: Vec<PathBuf> = self.file_names().iter().map(|n| dir.join(n)).collect();
        for p in &paths {
            fsio::ensure_writable(p, overwrite)?;
        }
        for (run, truth) in self.runs().into_iter().zip(&self.truth.runs) {
            fsio::write_atomic_with(&dir.join(&truth.turntable_file), overwrite, |w| {
                write_turntable_log(w, run.turntable_rows()).map(drop)
            })?;
            fsio::write_atomic_with(&dir.join(&truth.thermostat_file), overwrite, |w| {
                write_thermostat_log(w, run.thermostat_rows()).map(drop)
            })?;
        }
        let mut json = serde_json::to_string_pretty(&self.truth).map_err(SimError::Truth)?;
        json.push('\n');
        fsio::write_atomic(&dir.join(TRUTH_FILE), json.as_bytes(), overwrite)?;
        Ok(paths)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turntable_line_has_five_fields_with_the_stated_digits() {
        let row = TurntableRow {
            time_s: 30600.05,
            rate_cmd_dps: -300.0,
            rate_dps: -299.99871,
            voltage_v: -2.3456789,
            temp_gyro_c: -0.0,
        };
        let mut out = Vec::new();
        assert_eq!(write_turntable_log(&mut out, [row]).unwrap(), 1);
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], TURNTABLE_HEADER);
        assert_eq!(lines[1], "30600.050,-300.000,-299.9987,-2.345679,0.0000");
    }

    #[test]
    fn a_thermostat_line_has_three_fields() {
        let row = ThermostatRow {
            time_s: 12.0,
            setpoint_c: -30.0,
            temp_chamber_c: -29.87654,
        };
        let mut out = Vec::new();
        write_thermostat_log(&mut out, [row]).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(text, format!("{THERMOSTAT_HEADER}\n12.000,-30.0,-29.877\n"));
    }
}
