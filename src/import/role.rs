//! The roles a column of a lab log can play, with their names in messages and flags.

use std::fmt;

/// What a column of a lab log means to fogcal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    /// Turntable log: the time stamp, s.
    Time,
    /// Turntable log: the commanded table rate, deg/s.
    Command,
    /// Turntable log: the measured table rate (the true input rate ω), deg/s.
    Rate,
    /// Turntable log: the gyro output voltage u, V.
    Voltage,
    /// Turntable log: the gyro's internal temperature sensor, °C.
    Temp,
    /// Thermostat log: the time stamp, s (same clock as the turntable log).
    ThermoTime,
    /// Thermostat log: the measured chamber temperature, °C (not the set point).
    ThermoTemp,
}

impl Role {
    /// What the role is, in words, for messages ("the measured table rate").
    pub fn describe(self) -> &'static str {
        match self {
            Self::Time | Self::ThermoTime => "the time",
            Self::Command => "the commanded table rate",
            Self::Rate => "the measured table rate",
            Self::Voltage => "the gyro output voltage",
            Self::Temp => "the gyro temperature",
            Self::ThermoTemp => "the chamber temperature",
        }
    }

    /// The command-line flag that maps this role to a named column.
    pub fn flag(self) -> &'static str {
        match self {
            Self::Time => "--time-col",
            Self::Command => "--command-col",
            Self::Rate => "--rate-col",
            Self::Voltage => "--voltage-col",
            Self::Temp => "--temp-col",
            Self::ThermoTime => "--thermo-time-col",
            Self::ThermoTemp => "--thermo-temp-col",
        }
    }

    /// Short name of the role, as shown in a column-mapping view.
    pub fn label(self) -> &'static str {
        match self {
            Self::Time | Self::ThermoTime => "time",
            Self::Command => "command",
            Self::Rate => "rate",
            Self::Voltage => "voltage",
            Self::Temp => "temperature",
            Self::ThermoTemp => "chamber temperature",
        }
    }
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.describe())
    }
}
