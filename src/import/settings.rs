//! The settings of the import stage for one run (a turntable log and its thermostat
//! log): column mappings, units, the temperature source, the time format, the clock
//! offset and what to do with bad rows. One type, [`ImportSettings`], with every
//! default in its `Default`; the CLI flags, the workbench's Data step and job files
//! all read and write it.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::header::Unit;
use super::unit_choice::{TempUnit, TimeUnit};

/// How to read the logs of one run. `Default` guesses every column, takes units from
/// the headers, picks the temperature source automatically, detects the time format,
/// applies no clock offset and refuses bad rows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImportSettings {
    /// Which columns of the turntable log hold which quantity.
    pub turntable: TurntableMapping,
    /// Which columns of the thermostat log hold which quantity.
    pub thermostat: ThermostatMapping,
    /// Unit of the gyro voltage column; `None` takes it from the header (`[mV]`,
    /// `_mV`), else V. When set it overrides the header.
    pub voltage_unit: Option<VoltageUnit>,
    /// Unit of both the commanded and the measured rate; `None` takes each from its
    /// header (`[rad/s]`, `_rad_s`, `rpm`), else deg/s. When set it overrides the headers.
    pub rate_unit: Option<RateUnit>,
    /// Unit of the turntable log's numeric time column; `None` takes it from the
    /// header (`[ms]`, `t_us`), else s. When set it overrides the header.
    pub time_unit: Option<TimeUnit>,
    /// Unit of the turntable log's gyro temperature column; `None` takes it from the
    /// header (`[°F]`, `_K`), else °C. When set it overrides the header.
    pub temp_unit: Option<TempUnit>,
    /// Unit of the thermostat log's numeric time column, as `time_unit`.
    pub thermo_time_unit: Option<TimeUnit>,
    /// Unit of the thermostat log's chamber temperature column, as `temp_unit`.
    pub thermo_temp_unit: Option<TempUnit>,
    /// Lines before the data in both logs (blank and `#` lines not counted), the
    /// first holding the column names; a later one made only of units applies them.
    /// `None`: one header line, plus a units row right under it when every cell of
    /// that row is a unit or empty.
    pub header_rows: Option<usize>,
    /// Which temperature the points get: the gyro's sensor or the chamber.
    pub temp_source: TempSource,
    /// How time stamps are written (both logs).
    pub time_format: TimeFormat,
    /// Seconds added to every thermostat time stamp, to put the thermostat log on the
    /// turntable log's clock, s.
    pub thermo_offset_s: f64,
    /// Skip rows with an empty, non-numeric or non-finite value in a used column
    /// (counted and listed in the summary) instead of refusing the log.
    pub skip_bad_rows: bool,
    /// With `skip_bad_rows`, the largest share of a log's rows that may be skipped,
    /// %; more is refused (a wrong delimiter or number format, not dropouts).
    pub max_bad_rows_pct: f64,
}

impl Default for ImportSettings {
    fn default() -> Self {
        Self {
            turntable: TurntableMapping::default(),
            thermostat: ThermostatMapping::default(),
            voltage_unit: None,
            rate_unit: None,
            time_unit: None,
            temp_unit: None,
            thermo_time_unit: None,
            thermo_temp_unit: None,
            header_rows: None,
            temp_source: TempSource::Auto,
            time_format: TimeFormat::Auto,
            thermo_offset_s: 0.0,
            skip_bad_rows: false,
            max_bad_rows_pct: 1.0,
        }
    }
}

/// Which columns of a turntable log to use; a role left `None` is guessed from the
/// header, among the columns not listed in `unused`.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TurntableMapping {
    /// Header of the time column (s or date-times).
    pub time: Option<String>,
    /// Header of the commanded-rate column (optional in the log).
    pub command: Option<String>,
    /// Header of the measured table rate column.
    pub rate: Option<String>,
    /// Header of the gyro output voltage column.
    pub voltage: Option<String>,
    /// Header of the gyro temperature column (optional when a thermostat log is given).
    pub temp: Option<String>,
    /// Headers of columns that are never guessed for any role.
    pub unused: Vec<String>,
}

/// Which columns of a thermostat log to use; `None` guesses from the header (the
/// set-point column is recognised and ignored), among the columns not in `unused`.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ThermostatMapping {
    /// Header of the time column.
    pub time: Option<String>,
    /// Header of the measured chamber temperature column, °C.
    pub temp: Option<String>,
    /// Headers of columns that are never guessed for any role.
    pub unused: Vec<String>,
}

/// Which temperature the calibration points use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TempSource {
    /// The turntable log's gyro temperature column if it has one, else the thermostat
    /// log's chamber temperature.
    #[default]
    Auto,
    /// The turntable log's gyro temperature column; an error without one.
    Gyro,
    /// The thermostat log's chamber temperature, interpolated in time; an error
    /// without a thermostat log.
    Chamber,
}

impl TempSource {
    /// `auto`, `gyro` or `chamber`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::Gyro => "gyro",
            Self::Chamber => "chamber",
        }
    }
}

impl fmt::Display for TempSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for TempSource {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "auto" => Ok(Self::Auto),
            "gyro" => Ok(Self::Gyro),
            "chamber" => Ok(Self::Chamber),
            _ => Err(format!("'{s}': expected auto, gyro or chamber")),
        }
    }
}

/// Unit of the gyro voltage column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum VoltageUnit {
    /// Volts.
    #[serde(rename = "V")]
    V,
    /// Millivolts.
    #[serde(rename = "mV")]
    MilliV,
}

impl VoltageUnit {
    /// Both units, as offered to the user.
    pub const ALL: [Self; 2] = [Self::V, Self::MilliV];

    /// `V` or `mV`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::V => "V",
            Self::MilliV => "mV",
        }
    }

    /// The header unit this is.
    pub fn unit(self) -> Unit {
        match self {
            Self::V => Unit::Volts,
            Self::MilliV => Unit::Millivolts,
        }
    }
}

impl fmt::Display for VoltageUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for VoltageUnit {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "V" | "v" => Ok(Self::V),
            "mV" | "mv" => Ok(Self::MilliV),
            _ => Err(format!("'{s}': expected V or mV")),
        }
    }
}

/// Unit of the commanded and measured rate columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum RateUnit {
    /// Degrees per second.
    #[serde(rename = "deg/s")]
    DegPerS,
    /// Radians per second.
    #[serde(rename = "rad/s")]
    RadPerS,
    /// Revolutions per minute (6 deg/s).
    #[serde(rename = "rpm")]
    Rpm,
}

impl RateUnit {
    /// The three units, as offered to the user.
    pub const ALL: [Self; 3] = [Self::DegPerS, Self::RadPerS, Self::Rpm];

    /// `deg/s`, `rad/s` or `rpm`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::DegPerS => "deg/s",
            Self::RadPerS => "rad/s",
            Self::Rpm => "rpm",
        }
    }

    /// The header unit this is.
    pub fn unit(self) -> Unit {
        match self {
            Self::DegPerS => Unit::DegPerS,
            Self::RadPerS => Unit::RadPerS,
            Self::Rpm => Unit::Rpm,
        }
    }
}

impl fmt::Display for RateUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for RateUnit {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "deg/s" | "dps" => Ok(Self::DegPerS),
            "rad/s" => Ok(Self::RadPerS),
            "rpm" => Ok(Self::Rpm),
            _ => Err(format!("'{s}': expected deg/s, rad/s or rpm")),
        }
    }
}

/// How time stamps are written. Written as a string in settings files: `auto`,
/// `seconds`, `iso8601`, or a strftime-style pattern such as `%d.%m.%Y %H:%M:%S%.f`
/// (jiff's `strtime` syntax).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum TimeFormat {
    /// Numbers (seconds, or the header's time unit) if the first time stamp is a
    /// number, else ISO 8601 date-times.
    #[default]
    Auto,
    /// Numbers: seconds, or the unit in the header (`ms`, `min`, `h`).
    Seconds,
    /// ISO 8601 date-times: `2026-03-05T08:00:00.000`, with `T` or a space, a
    /// fraction after `.` or `,`, and `Z`, a numeric offset or no zone (read as UTC).
    Iso8601,
    /// Date-times in this strftime-style pattern (no zone in the text: read as UTC).
    Pattern(String),
}

impl TimeFormat {
    /// `auto`, `seconds`, `iso8601` or the pattern.
    pub fn as_str(&self) -> &str {
        match self {
            Self::Auto => "auto",
            Self::Seconds => "seconds",
            Self::Iso8601 => "iso8601",
            Self::Pattern(p) => p,
        }
    }
}

impl fmt::Display for TimeFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for TimeFormat {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "auto" => Ok(Self::Auto),
            "seconds" | "s" => Ok(Self::Seconds),
            "iso8601" | "iso" | "iso-8601" => Ok(Self::Iso8601),
            _ if s.contains('%') => Ok(Self::Pattern(s.to_owned())),
            _ => Err(format!(
                "'{s}': expected auto, seconds, iso8601 or a pattern such as '%d.%m.%Y %H:%M:%S'"
            )),
        }
    }
}

impl TryFrom<String> for TimeFormat {
    type Error = String;

    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<TimeFormat> for String {
    fn from(f: TimeFormat) -> Self {
        f.as_str().to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_round_trip_through_json_with_every_option_set() {
        let s = ImportSettings {
            turntable: TurntableMapping {
                voltage: Some("gyro_mV".into()),
                unused: vec!["battery_voltage".into()],
                ..TurntableMapping::default()
            },
            thermostat: ThermostatMapping {
                temp: Some("chamber_c".into()),
                ..ThermostatMapping::default()
            },
            voltage_unit: Some(VoltageUnit::MilliV),
            rate_unit: Some(RateUnit::RadPerS),
            time_unit: Some(TimeUnit::Us),
            temp_unit: Some(TempUnit::C),
            thermo_time_unit: Some(TimeUnit::Min),
            thermo_temp_unit: Some(TempUnit::F),
            header_rows: Some(3),
            temp_source: TempSource::Chamber,
            time_format: TimeFormat::Pattern("%d.%m.%Y %H:%M:%S".into()),
            thermo_offset_s: -2.5,
            skip_bad_rows: true,
            max_bad_rows_pct: 5.0,
        };
        let text = serde_json::to_string(&s).unwrap();
        assert!(text.contains(r#""temp_source":"chamber""#), "{text}");
        assert!(text.contains(r#""voltage_unit":"mV""#), "{text}");
        assert!(text.contains(r#""rate_unit":"rad/s""#), "{text}");
        assert_eq!(serde_json::from_str::<ImportSettings>(&text).unwrap(), s);
    }

    #[test]
    fn missing_fields_take_the_defaults_and_unknown_fields_are_refused() {
        let s: ImportSettings = serde_json::from_str(r#"{"skip_bad_rows":true}"#).unwrap();
        assert_eq!(
            s,
            ImportSettings {
                skip_bad_rows: true,
                ..ImportSettings::default()
            }
        );
        assert!(serde_json::from_str::<ImportSettings>(r#"{"skip_bad_row":true}"#).is_err());
        assert!(serde_json::from_str::<ImportSettings>(r#"{"time_format":"week"}"#).is_err());
    }

    #[test]
    fn parses_the_flag_spellings() {
        assert_eq!("mV".parse(), Ok(VoltageUnit::MilliV));
        assert_eq!("rpm".parse(), Ok(RateUnit::Rpm));
        assert_eq!("gyro".parse(), Ok(TempSource::Gyro));
        assert_eq!("iso8601".parse(), Ok(TimeFormat::Iso8601));
        assert_eq!("%H:%M".parse(), Ok(TimeFormat::Pattern("%H:%M".to_owned())));
        assert!("kV".parse::<VoltageUnit>().is_err());
    }
}
