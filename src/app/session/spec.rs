//! What a run is made of, as the user chose it: the turntable and thermostat logs
//! (a file, or a log of the embedded sample session) and the column mapping. This is
//! what the session file records and what survives a restart.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::import::{LogSource, Role, ThermostatMapping, TurntableMapping};

use super::sample;

pub use crate::session::RunKind;

/// Which log of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LogKind {
    /// Time, commanded rate, measured rate, gyro voltage (and maybe temperature).
    Turntable,
    /// Time and chamber temperature, about 1 Hz.
    Thermostat,
}

impl LogKind {
    /// "Turntable log" / "Thermostat log".
    pub fn label(self) -> &'static str {
        match self {
            Self::Turntable => "Turntable log",
            Self::Thermostat => "Thermostat log",
        }
    }
}

/// Where a log comes from.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SourceSpec {
    /// A file on disk.
    File(PathBuf),
    /// A log of the embedded sample session, by its name (e.g. `modelling_turntable.csv`).
    Sample(String),
}

impl SourceSpec {
    /// The source the library reads; a sample name that is not embedded is an error.
    pub fn open(&self) -> anyhow::Result<LogSource> {
        match self {
            Self::File(p) => Ok(LogSource::file(p.clone())),
            Self::Sample(name) => sample::source(name),
        }
    }

    /// The name shown in the UI and in messages.
    pub fn display(&self) -> String {
        match self {
            Self::File(p) => p.display().to_string(),
            Self::Sample(name) => format!("{} (bundled sample)", sample::display_name(name)),
        }
    }
}

/// A turntable-log column mapping (the serialisable form of [`TurntableMapping`]):
/// each role names a header, or `None` to let fogcal guess.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct TurntableColumns {
    /// Time, s.
    pub time: Option<String>,
    /// Commanded table rate, deg/s.
    pub command: Option<String>,
    /// Measured table rate, deg/s.
    pub rate: Option<String>,
    /// Gyro output voltage, V.
    pub voltage: Option<String>,
    /// Gyro temperature, °C.
    pub temp: Option<String>,
}

/// A thermostat-log column mapping (the serialisable form of [`ThermostatMapping`]).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct ThermostatColumns {
    /// Time, s.
    pub time: Option<String>,
    /// Chamber temperature, °C.
    pub temp: Option<String>,
}

impl TurntableColumns {
    /// The library's mapping.
    pub fn mapping(&self) -> TurntableMapping {
        TurntableMapping {
            time: self.time.clone(),
            command: self.command.clone(),
            rate: self.rate.clone(),
            voltage: self.voltage.clone(),
            temp: self.temp.clone(),
        }
    }

    /// The slot of a role (`None` for a thermostat role).
    pub fn slot(&mut self, role: Role) -> Option<&mut Option<String>> {
        match role {
            Role::Time => Some(&mut self.time),
            Role::Command => Some(&mut self.command),
            Role::Rate => Some(&mut self.rate),
            Role::Voltage => Some(&mut self.voltage),
            Role::Temp => Some(&mut self.temp),
            Role::ThermoTime | Role::ThermoTemp => None,
        }
    }
}

impl ThermostatColumns {
    /// The library's mapping.
    pub fn mapping(&self) -> ThermostatMapping {
        ThermostatMapping {
            time: self.time.clone(),
            temp: self.temp.clone(),
        }
    }

    /// The slot of a role (`None` for a turntable role).
    pub fn slot(&mut self, role: Role) -> Option<&mut Option<String>> {
        match role {
            Role::ThermoTime => Some(&mut self.time),
            Role::ThermoTemp => Some(&mut self.temp),
            _ => None,
        }
    }
}

/// One run: its logs and their column mappings.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct RunSpec {
    /// The turntable log (required to import the run).
    pub turntable: Option<SourceSpec>,
    /// The thermostat log (optional when the turntable log has a temperature column).
    pub thermostat: Option<SourceSpec>,
    /// Column mapping of the turntable log.
    pub turntable_columns: TurntableColumns,
    /// Column mapping of the thermostat log.
    pub thermostat_columns: ThermostatColumns,
}

impl RunSpec {
    /// How the library reads this run's logs.
    pub fn import_settings(&self) -> crate::import::ImportSettings {
        crate::import::ImportSettings {
            turntable: self.turntable_columns.mapping(),
            thermostat: self.thermostat_columns.mapping(),
        }
    }

    /// Take the column mapping of `settings`.
    pub fn set_import_settings(&mut self, settings: &crate::import::ImportSettings) {
        let (t, h) = (&settings.turntable, &settings.thermostat);
        self.turntable_columns = TurntableColumns {
            time: t.time.clone(),
            command: t.command.clone(),
            rate: t.rate.clone(),
            voltage: t.voltage.clone(),
            temp: t.temp.clone(),
        };
        self.thermostat_columns = ThermostatColumns {
            time: h.time.clone(),
            temp: h.temp.clone(),
        };
    }

    /// The source of one of the logs.
    pub fn source(&self, log: LogKind) -> Option<&SourceSpec> {
        match log {
            LogKind::Turntable => self.turntable.as_ref(),
            LogKind::Thermostat => self.thermostat.as_ref(),
        }
    }

    /// Replace one of the logs; a new file gets its columns guessed afresh.
    pub fn set_source(&mut self, log: LogKind, source: Option<SourceSpec>) {
        match log {
            LogKind::Turntable => {
                self.turntable = source;
                self.turntable_columns = TurntableColumns::default();
            }
            LogKind::Thermostat => {
                self.thermostat = source;
                self.thermostat_columns = ThermostatColumns::default();
            }
        }
    }

    /// Map `role` to the column `header` (`None`: guess), and unmap that header from
    /// any other role of the same log so one column never serves two roles.
    pub fn set_role(&mut self, log: LogKind, role: Role, header: Option<String>) {
        match log {
            LogKind::Turntable => {
                let c = &mut self.turntable_columns;
                for r in [
                    Role::Time,
                    Role::Command,
                    Role::Rate,
                    Role::Voltage,
                    Role::Temp,
                ] {
                    if let Some(slot) = c.slot(r)
                        && header.is_some()
                        && *slot == header
                    {
                        *slot = None;
                    }
                }
                if let Some(slot) = c.slot(role) {
                    *slot = header;
                }
            }
            LogKind::Thermostat => {
                let c = &mut self.thermostat_columns;
                for r in [Role::ThermoTime, Role::ThermoTemp] {
                    if let Some(slot) = c.slot(r)
                        && header.is_some()
                        && *slot == header
                    {
                        *slot = None;
                    }
                }
                if let Some(slot) = c.slot(role) {
                    *slot = header;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mapping_a_column_to_a_role_frees_it_from_its_old_role() {
        let mut run = RunSpec::default();
        run.set_role(LogKind::Turntable, Role::Rate, Some("w".into()));
        run.set_role(LogKind::Turntable, Role::Command, Some("w".into()));
        assert_eq!(run.turntable_columns.command.as_deref(), Some("w"));
        assert_eq!(run.turntable_columns.rate, None);
    }

    #[test]
    fn a_new_file_forgets_the_old_files_mapping() {
        let mut run = RunSpec::default();
        run.set_role(LogKind::Thermostat, Role::ThermoTemp, Some("T".into()));
        run.set_source(LogKind::Thermostat, Some(SourceSpec::File("b.csv".into())));
        assert_eq!(run.thermostat_columns, ThermostatColumns::default());
    }
}
