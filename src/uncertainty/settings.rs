//! The lab's inputs to the uncertainty budget: the type-B specifications, the
//! averaging the certificate states, the coverage probability and the rate bands.

use serde::{Deserialize, Serialize};

/// Which reading the stated uncertainty applies to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Averaging {
    /// A plateau mean of N samples (N from
    /// [`UncertaintySettings::averaging_samples`], else the verification points'
    /// median sample count): the reading a rate table calibration reports.
    #[default]
    Plateau,
    /// One sample at the logged rate: what firmware reads at its sample rate.
    Single,
}

impl Averaging {
    /// `plateau` or `single`, as in job files and reports.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Plateau => "plateau",
            Self::Single => "single",
        }
    }
}

/// The uncertainty stage's settings (`[settings.uncertainty]` in a job file).
///
/// Each type-B input is the half-width `a` of the specification's ± limit, taken as
/// a rectangular distribution with standard uncertainty `a/√3` (JCGM 100:2008 §4.3.7).
/// An unset input is "not stated": its budget row is listed without a value and the
/// certificate says so; no default is assumed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct UncertaintySettings {
    /// The rate table's reference rate error, relative part: ± this fraction of the
    /// rate (e.g. 1e-4 for ±0.01 %).
    pub reference_rate_relative: Option<f64>,
    /// The rate table's reference rate error, absolute part, ± deg/s.
    pub reference_rate_dps: Option<f64>,
    /// The temperature sensor's error, ± °C (the sensor the model reads: the gyro's
    /// own or the chamber's, as the model file's `provenance.temperature` says).
    pub temperature_c: Option<f64>,
    /// The voltage measurement's error, ± V.
    pub voltage_v: Option<f64>,
    /// The averaging the certificate's U applies to.
    pub averaging: Averaging,
    /// N for [`Averaging::Plateau`]; unset: the verification points' median count.
    pub averaging_samples: Option<u64>,
    /// Coverage probability of U (default 0.95).
    pub coverage_probability: f64,
    /// Rate band edges, deg/s of |ω|, increasing (default 30 and 150: bands
    /// [0, 30), [30, 150) and [150, ∞)). The verification scatter is taken per band
    /// and per temperature set point.
    pub rate_bands_dps: Vec<f64>,
}

/// The default coverage probability, about 95 % (JCGM 100:2008 §6.2.2).
pub const DEFAULT_COVERAGE_PROBABILITY: f64 = 0.95;

impl Default for UncertaintySettings {
    fn default() -> Self {
        Self {
            reference_rate_relative: None,
            reference_rate_dps: None,
            temperature_c: None,
            voltage_v: None,
            averaging: Averaging::Plateau,
            averaging_samples: None,
            coverage_probability: DEFAULT_COVERAGE_PROBABILITY,
            rate_bands_dps: vec![30.0, 150.0],
        }
    }
}

/// A setting of the uncertainty stage that is out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("uncertainty setting {field} = {value}: expected {expected}")]
pub struct SettingError {
    /// The setting's key in `[settings.uncertainty]`.
    pub field: &'static str,
    /// Its value.
    pub value: String,
    /// What it must be.
    pub expected: &'static str,
}

impl UncertaintySettings {
    /// Check every field once: limits finite and ≥ 0, N ≥ 1, p in (0, 1), band edges
    /// positive, finite and increasing.
    pub fn check(&self) -> Result<(), SettingError> {
        let limits = [
            ("reference_rate_relative", self.reference_rate_relative),
            ("reference_rate_dps", self.reference_rate_dps),
            ("temperature_c", self.temperature_c),
            ("voltage_v", self.voltage_v),
        ];
        for (field, v) in limits {
            if let Some(v) = v
                && !(v.is_finite() && v >= 0.0)
            {
                return Err(SettingError {
                    field,
                    value: v.to_string(),
                    expected: "a finite half-width ≥ 0",
                });
            }
        }
        if self.averaging_samples == Some(0) {
            return Err(SettingError {
                field: "averaging_samples",
                value: "0".into(),
                expected: "at least 1 sample",
            });
        }
        let p = self.coverage_probability;
        if !(p > 0.0 && p < 1.0) {
            return Err(SettingError {
                field: "coverage_probability",
                value: p.to_string(),
                expected: "a probability between 0 and 1, e.g. 0.95",
            });
        }
        let edges = &self.rate_bands_dps;
        let increasing = edges.windows(2).all(|w| w[0] < w[1]);
        if !increasing || edges.iter().any(|e| !(e.is_finite() && *e > 0.0)) {
            return Err(SettingError {
                field: "rate_bands_dps",
                value: format!("{edges:?}"),
                expected: "positive, finite, increasing band edges in deg/s",
            });
        }
        Ok(())
    }

    /// The band of a rate: the number of edges at or below |rate|.
    pub fn band_of(&self, rate_dps: f64) -> usize {
        self.rate_bands_dps
            .iter()
            .take_while(|&&e| rate_dps.abs() >= e)
            .count()
    }

    /// A band's range as text: `|ω| < 30 deg/s`, `30 ≤ |ω| < 150 deg/s`, `|ω| ≥ 150 deg/s`.
    pub fn band_label(&self, band: usize) -> String {
        let e = &self.rate_bands_dps;
        match (band.checked_sub(1).and_then(|i| e.get(i)), e.get(band)) {
            (None, Some(hi)) => format!("|ω| < {hi} deg/s"),
            (Some(lo), Some(hi)) => format!("{lo} ≤ |ω| < {hi} deg/s"),
            (Some(lo), None) => format!("|ω| ≥ {lo} deg/s"),
            (None, None) => "all rates".to_owned(),
        }
    }
}
