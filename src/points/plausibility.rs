//! Whether the gyro's temperature sensor and the chamber agree, where a session has
//! both: a gyro column read in the wrong unit (°F as °C) or a chamber log in the wrong
//! unit would otherwise give plausible-looking but wrong temperatures.
//!
//! For every point whose temperature was stable over its plateau, the gyro sensor's
//! mean T_g is compared with the chamber's temperature T_c at the plateau's middle
//! (linear interpolation of the thermostat log). A least-squares line T_g = a·T_c + b
//! over those points shows a unit mix-up ([`MISREAD_UNITS`]): °F read as °C has
//! a = 1.8, b = 32 (gyro in °F) or a = 1/1.8, b = −32/1.8 (chamber in °F); kelvin read
//! as °C has a = 1, b = 273.15 (gyro in K) or b = −273.15 (chamber in K). A sensor that otherwise differs
//! from the chamber by more than [`MAX_GYRO_CHAMBER_K`] on a settled plateau is
//! reported with that plateau.

use crate::import::{ImportWarning, ThermostatLog};
use crate::location::Location;

use super::CalibrationPoint;

/// Largest difference between the gyro sensor and the chamber on a settled plateau
/// that passes without a warning, K. A running gyro sits a few kelvin above its
/// chamber from self-heating (about 1.2 K in the simulator's default model).
pub const MAX_GYRO_CHAMBER_K: f64 = 5.0;

/// Smallest span of chamber temperatures over which the slope a is trusted, K.
const MIN_SPAN_K: f64 = 10.0;

/// Which log reads °F as °C, with the flag that declares it. The flag names are kept
/// here only, so that they can become a typed remedy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FahrenheitLog {
    /// The turntable log's gyro temperature column (`--temp-unit F`).
    Gyro,
    /// The thermostat log's chamber column (`--thermo-temp-unit F`).
    Chamber,
}

impl FahrenheitLog {
    /// The flag that declares the unit of this log's temperature.
    pub fn flag(self) -> &'static str {
        match self {
            Self::Gyro => "--temp-unit",
            Self::Chamber => "--thermo-temp-unit",
        }
    }
}

/// A temperature unit that read as °C gives a linear relation to °C:
/// `value = slope·T[°C] + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MisreadUnit {
    /// The unit's value of `--temp-unit`/`--thermo-temp-unit` (`F`, `K`).
    pub flag_value: &'static str,
    /// Its name in messages.
    pub name: &'static str,
    /// a in value = a·T + b.
    pub slope: f64,
    /// b in value = a·T + b.
    pub offset: f64,
}

/// The units recognised when read as °C, with the tolerances of the fitted line: the
/// slope within 5 % and the offset within 5 K of the exact relation.
pub const MISREAD_UNITS: [MisreadUnit; 2] = [
    MisreadUnit {
        flag_value: "F",
        name: "°F",
        slope: 1.8,
        offset: 32.0,
    },
    MisreadUnit {
        flag_value: "K",
        name: "kelvin",
        slope: 1.0,
        offset: 273.15,
    },
];

/// Which of [`MISREAD_UNITS`] relates `y = slope·x + offset`, with the gyro (y) or
/// the chamber (x) in that unit.
fn misread(slope: f64, offset: f64) -> Option<(&'static MisreadUnit, FahrenheitLog)> {
    let near = |a: f64, b: f64, u: &MisreadUnit| {
        (a / u.slope - 1.0).abs() <= 0.05 && (b - u.offset).abs() <= 5.0
    };
    MISREAD_UNITS.iter().find_map(|u| {
        if near(slope, offset, u) {
            Some((u, FahrenheitLog::Gyro))
        } else if slope > 0.0 && near(1.0 / slope, -offset / slope, u) {
            // x = y/a − b/a: the chamber in the unit.
            Some((u, FahrenheitLog::Chamber))
        } else {
            None
        }
    })
}

/// A gyro column and a chamber column whose values are related as °F and °C.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{at}: the gyro temperature is {slope:.3} × the chamber temperature {offset:+.2} \
     over {points} settled plateaus, as {} read as °C in {}; expected the two within \
     a few kelvin (declare the unit with {} {})",
    unit.name,
    match log { FahrenheitLog::Gyro => "the gyro column", FahrenheitLog::Chamber => "the chamber log" },
    log.flag(),
    unit.flag_value
)]
pub struct FahrenheitAsCelsius {
    /// The column read in the wrong unit.
    pub at: Location,
    /// Which log.
    pub log: FahrenheitLog,
    /// The unit its values are in.
    pub unit: &'static MisreadUnit,
    /// a in T_g = a·T_c + b.
    pub slope: f64,
    /// b in T_g = a·T_c + b, °C.
    pub offset: f64,
    /// Points compared.
    pub points: usize,
}

/// Compare the gyro temperature of `points` (read from `gyro`, a turntable-log
/// column) with the chamber temperature of `thermostat`: an error for a °F/°C
/// mix-up, a warning for a settled plateau further apart than
/// [`MAX_GYRO_CHAMBER_K`], else nothing.
pub fn check_gyro_against_chamber(
    points: &[CalibrationPoint],
    gyro: &Location,
    thermostat: &ThermostatLog,
) -> Result<Option<ImportWarning>, FahrenheitAsCelsius> {
    let pairs: Vec<(f64, f64, &CalibrationPoint)> = points
        .iter()
        .filter(|p| p.temp_stable)
        .filter_map(|p| {
            let c = thermostat.temp_at(0.5 * (p.t_start_s + p.t_end_s))?;
            (c.is_finite() && p.temperature_c.is_finite()).then_some((c, p.temperature_c, p))
        })
        .collect();
    if let Some((slope, offset)) = line(&pairs)
        && let Some((unit, log)) = misread(slope, offset)
    {
        let at = match log {
            FahrenheitLog::Gyro => gyro.clone(),
            FahrenheitLog::Chamber => Location {
                column: Some(thermostat.temp_column.clone()),
                ..Location::file(&thermostat.file)
            },
        };
        return Err(FahrenheitAsCelsius {
            at,
            log,
            unit,
            slope,
            offset,
            points: pairs.len(),
        });
    }
    let far: Vec<&(f64, f64, &CalibrationPoint)> = pairs
        .iter()
        .filter(|(c, g, _)| (g - c).abs() > MAX_GYRO_CHAMBER_K)
        .collect();
    let worst = far
        .iter()
        .max_by(|x, y| (x.1 - x.0).abs().total_cmp(&(y.1 - y.0).abs()));
    Ok(
        worst.map(|&&(chamber_c, gyro_c, p)| ImportWarning::GyroChamberApart {
            gyro: gyro.clone(),
            thermostat: thermostat.file.clone(),
            span_s: (p.t_start_s, p.t_end_s),
            gyro_c,
            chamber_c,
            count: far.len(),
            limit_k: MAX_GYRO_CHAMBER_K,
        }),
    )
}

/// Least-squares line y = a·x + b through `(x, y, _)`, when the x span at least
/// [`MIN_SPAN_K`].
fn line(pairs: &[(f64, f64, &CalibrationPoint)]) -> Option<(f64, f64)> {
    let n = pairs.len() as f64;
    let (lo, hi) = pairs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.0), hi.max(p.0))
        });
    if pairs.len() < 3 || hi - lo < MIN_SPAN_K {
        return None;
    }
    let mx = pairs.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pairs.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pairs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pairs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let a = sxy / sxx;
    Some((a, my - a * mx))
}
