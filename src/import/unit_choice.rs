//! The time and temperature units a user can declare for a column (`--time-unit`,
//! `--temp-unit`, `--thermo-time-unit`, `--thermo-temp-unit`), overriding the header.
//! A °F chamber and a °C gyro sensor need different units, so each log has its own.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::header::Unit;

/// Unit of a numeric time column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum TimeUnit {
    /// Seconds.
    #[serde(rename = "s")]
    S,
    /// Milliseconds.
    #[serde(rename = "ms")]
    Ms,
    /// Microseconds.
    #[serde(rename = "us")]
    Us,
    /// Minutes.
    #[serde(rename = "min")]
    Min,
    /// Hours.
    #[serde(rename = "h")]
    H,
}

impl TimeUnit {
    /// Every unit, as offered to the user.
    pub const ALL: [Self; 5] = [Self::S, Self::Ms, Self::Us, Self::Min, Self::H];

    /// `s`, `ms`, `us`, `min` or `h`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::S => "s",
            Self::Ms => "ms",
            Self::Us => "us",
            Self::Min => "min",
            Self::H => "h",
        }
    }

    /// The header unit this is.
    pub fn unit(self) -> Unit {
        match self {
            Self::S => Unit::Seconds,
            Self::Ms => Unit::Milliseconds,
            Self::Us => Unit::Microseconds,
            Self::Min => Unit::Minutes,
            Self::H => Unit::Hours,
        }
    }
}

impl fmt::Display for TimeUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for TimeUnit {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|u| Unit::parse(s) == Some(u.unit()))
            .ok_or_else(|| format!("'{s}': expected s, ms, us, min or h"))
    }
}

/// Unit of a temperature column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum TempUnit {
    /// Degrees Celsius.
    #[serde(rename = "C")]
    C,
    /// Kelvin.
    #[serde(rename = "K")]
    K,
    /// Degrees Fahrenheit.
    #[serde(rename = "F")]
    F,
}

impl TempUnit {
    /// Every unit, as offered to the user.
    pub const ALL: [Self; 3] = [Self::C, Self::K, Self::F];

    /// `C`, `K` or `F`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::C => "C",
            Self::K => "K",
            Self::F => "F",
        }
    }

    /// The header unit this is.
    pub fn unit(self) -> Unit {
        match self {
            Self::C => Unit::Celsius,
            Self::K => Unit::Kelvin,
            Self::F => Unit::Fahrenheit,
        }
    }
}

impl fmt::Display for TempUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for TempUnit {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|u| Unit::parse(s) == Some(u.unit()))
            .ok_or_else(|| format!("'{s}': expected C, K or F (°C, degC, degF, °F also)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flag_values_take_the_header_spellings() {
        assert_eq!("µs".parse(), Ok(TimeUnit::Us));
        assert_eq!("us".parse(), Ok(TimeUnit::Us));
        assert_eq!("min".parse(), Ok(TimeUnit::Min));
        assert_eq!("degF".parse(), Ok(TempUnit::F));
        assert_eq!("°C".parse(), Ok(TempUnit::C));
        assert_eq!("K".parse(), Ok(TempUnit::K));
        assert!("V".parse::<TimeUnit>().is_err());
        assert!("deg/s".parse::<TempUnit>().is_err());
    }

    #[test]
    fn settings_write_the_short_names() {
        assert_eq!(serde_json::to_string(&TimeUnit::Us).unwrap(), r#""us""#);
        assert_eq!(serde_json::to_string(&TempUnit::F).unwrap(), r#""F""#);
    }
}
