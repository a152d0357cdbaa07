//! What a run is made of, as the user chose it: the turntable and thermostat logs
//! (a file, or a log of the embedded sample session) and the import settings (the
//! library's [`ImportSettings`]: column mapping, units, temperature source, …). This is
//! what the session file records and what survives a restart.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::import::{ImportSettings, LogSource, Role, ThermostatMapping, TurntableMapping};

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

/// The mapping slot of a role in the settings (`None` for a role of the other log).
fn slot(settings: &mut ImportSettings, log: LogKind, role: Role) -> Option<&mut Option<String>> {
    let (t, th) = (&mut settings.turntable, &mut settings.thermostat);
    match (log, role) {
        (LogKind::Turntable, Role::Time) => Some(&mut t.time),
        (LogKind::Turntable, Role::Command) => Some(&mut t.command),
        (LogKind::Turntable, Role::Rate) => Some(&mut t.rate),
        (LogKind::Turntable, Role::Voltage) => Some(&mut t.voltage),
        (LogKind::Turntable, Role::Temp) => Some(&mut t.temp),
        (LogKind::Thermostat, Role::ThermoTime) => Some(&mut th.time),
        (LogKind::Thermostat, Role::ThermoTemp) => Some(&mut th.temp),
        _ => None,
    }
}

/// The roles of one log.
pub fn roles(log: LogKind) -> &'static [Role] {
    match log {
        LogKind::Turntable => &[
            Role::Time,
            Role::Command,
            Role::Rate,
            Role::Voltage,
            Role::Temp,
        ],
        LogKind::Thermostat => &[Role::ThermoTime, Role::ThermoTemp],
    }
}

/// One run: its logs and how to read them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RunSpec {
    /// The turntable log (required to import the run).
    pub turntable: Option<SourceSpec>,
    /// The thermostat log (optional when the turntable log has a temperature column).
    pub thermostat: Option<SourceSpec>,
    /// Column mappings, units, temperature source, time format, clock offset and bad
    /// rows: the import settings of this run.
    pub settings: ImportSettings,
}

impl RunSpec {
    /// The source of one of the logs.
    pub fn source(&self, log: LogKind) -> Option<&SourceSpec> {
        match log {
            LogKind::Turntable => self.turntable.as_ref(),
            LogKind::Thermostat => self.thermostat.as_ref(),
        }
    }

    /// Replace one of the logs; a new file gets its columns guessed afresh (units,
    /// temperature source and the other options stay).
    pub fn set_source(&mut self, log: LogKind, source: Option<SourceSpec>) {
        match log {
            LogKind::Turntable => {
                self.turntable = source;
                self.settings.turntable = TurntableMapping::default();
            }
            LogKind::Thermostat => {
                self.thermostat = source;
                self.settings.thermostat = ThermostatMapping::default();
            }
        }
    }

    /// The column chosen for `role` by the user (`None`: guessed).
    pub fn chosen(&self, log: LogKind, role: Role) -> Option<String> {
        let mut s = self.settings.clone();
        slot(&mut s, log, role).and_then(|c| c.clone())
    }

    /// The columns of one log marked unused.
    pub fn unused(&self, log: LogKind) -> &[String] {
        match log {
            LogKind::Turntable => &self.settings.turntable.unused,
            LogKind::Thermostat => &self.settings.thermostat.unused,
        }
    }

    /// Map `role` to the column `header` (`None`: guess), and unmap that header from
    /// any other role of the same log (and from the unused columns) so one column
    /// never serves two roles.
    pub fn set_role(&mut self, log: LogKind, role: Role, header: Option<String>) {
        if let Some(h) = &header {
            self.set_unused(log, h, false);
        }
        for &r in roles(log) {
            if let Some(slot) = slot(&mut self.settings, log, r)
                && header.is_some()
                && *slot == header
            {
                *slot = None;
            }
        }
        if let Some(slot) = slot(&mut self.settings, log, role) {
            *slot = header;
        }
    }

    /// Mark the column `header` unused (never guessed, and freed from any role), or
    /// usable again.
    pub fn set_unused(&mut self, log: LogKind, header: &str, unused: bool) {
        if unused {
            for &r in roles(log) {
                if let Some(slot) = slot(&mut self.settings, log, r)
                    && slot.as_deref() == Some(header)
                {
                    *slot = None;
                }
            }
        }
        let list = match log {
            LogKind::Turntable => &mut self.settings.turntable.unused,
            LogKind::Thermostat => &mut self.settings.thermostat.unused,
        };
        list.retain(|h| h != header);
        if unused {
            list.push(header.to_owned());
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
        assert_eq!(run.settings.turntable.command.as_deref(), Some("w"));
        assert_eq!(run.settings.turntable.rate, None);
    }

    #[test]
    fn marking_a_column_unused_frees_it_and_mapping_it_again_uses_it() {
        let mut run = RunSpec::default();
        run.set_role(LogKind::Turntable, Role::Voltage, Some("u".into()));
        run.set_unused(LogKind::Turntable, "u", true);
        assert_eq!(run.settings.turntable.voltage, None);
        assert_eq!(run.unused(LogKind::Turntable), ["u"]);
        run.set_role(LogKind::Turntable, Role::Voltage, Some("u".into()));
        assert!(run.unused(LogKind::Turntable).is_empty());
    }

    #[test]
    fn a_new_file_forgets_the_old_files_mapping_but_keeps_the_options() {
        let mut run = RunSpec::default();
        run.settings.skip_bad_rows = true;
        run.set_role(LogKind::Thermostat, Role::ThermoTemp, Some("T".into()));
        run.set_source(LogKind::Thermostat, Some(SourceSpec::File("b.csv".into())));
        assert_eq!(run.settings.thermostat, ThermostatMapping::default());
        assert!(run.settings.skip_bad_rows);
    }
}
