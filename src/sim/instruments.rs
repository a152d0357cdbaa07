//! The lab instruments' own errors: the rate table's reference rate error (a relative
//! and an absolute part), the temperature sensor's error and the voltage
//! measurement's error. Each is drawn once per session, uniformly within its stated
//! ± half-width (the rectangular distribution the uncertainty budget assumes for a
//! specification, JCGM 100:2008 §4.3.7), and is the same in both runs: the modelling
//! and verification runs use the same table and sensors.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The random stream of a seed the instrument errors are drawn from (the runs use
/// streams 0 to 5).
const INSTRUMENT_STREAM: u64 = 1000;

/// The instruments' specifications: ± half-widths, 0 for a perfect instrument.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InstrumentErrors {
    /// The table's reference rate error, relative part: ± this fraction of the rate.
    pub reference_rate_relative: f64,
    /// The table's reference rate error, absolute part, ± deg/s.
    pub reference_rate_dps: f64,
    /// The temperature sensors' error (the gyro's and the chamber's alike), ± °C.
    pub temperature_c: f64,
    /// The voltage measurement's error, ± V.
    pub voltage_v: f64,
}

/// One session's drawn instrument errors; the logs record
/// `rate = ω·(1 + rate_relative) + rate_dps + noise`, `T + temperature_c + noise` and
/// `u + voltage_v + noise`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DrawnErrors {
    /// Relative error of the logged table rate.
    pub rate_relative: f64,
    /// Offset of the logged table rate, deg/s.
    pub rate_dps: f64,
    /// Offset of every logged temperature, °C.
    pub temperature_c: f64,
    /// Offset of the logged gyro voltage, V.
    pub voltage_v: f64,
}

impl InstrumentErrors {
    /// Whether every instrument is perfect (the plan's default).
    pub fn is_none(&self) -> bool {
        *self == Self::default()
    }

    /// The field that is not a finite half-width ≥ 0, if any.
    pub fn invalid_field(&self) -> Option<(&'static str, f64)> {
        [
            (
                "instruments.reference_rate_relative",
                self.reference_rate_relative,
            ),
            ("instruments.reference_rate_dps", self.reference_rate_dps),
            ("instruments.temperature_c", self.temperature_c),
            ("instruments.voltage_v", self.voltage_v),
        ]
        .into_iter()
        .find(|(_, v)| !(v.is_finite() && *v >= 0.0))
    }

    /// The errors of the session of `seed`: each uniform in ± its half-width.
    pub fn draw(&self, seed: u64) -> DrawnErrors {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(INSTRUMENT_STREAM);
        let mut uniform = |a: f64| {
            let x: f64 = rng.random();
            a * (2.0 * x - 1.0)
        };
        DrawnErrors {
            rate_relative: uniform(self.reference_rate_relative),
            rate_dps: uniform(self.reference_rate_dps),
            temperature_c: uniform(self.temperature_c),
            voltage_v: uniform(self.voltage_v),
        }
    }
}
