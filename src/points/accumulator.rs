//! Running statistics of one plateau, in one pass and constant memory.
//!
//! Means and variances use Welford's update (B. P. Welford, Technometrics 4(3), 1962):
//! `mean_n = mean_{n−1} + (x − mean_{n−1})/n`, `M2_n = M2_{n−1} + (x − mean_{n−1})(x − mean_n)`,
//! sample variance `M2/(n − 1)`. Unlike sums of squares it loses no digits when the
//! mean (about 1 V) is large against the spread (about 1 mV).

use crate::import::TurntableSample;

use super::CalibrationPoint;

/// Welford's running mean and variance of one quantity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Welford {
    n: u64,
    mean: f64,
    m2: f64,
}

impl Welford {
    /// Add one value.
    #[inline]
    pub(crate) fn add(&mut self, x: f64) {
        self.n += 1;
        let delta = x - self.mean;
        self.mean += delta / self.n as f64;
        self.m2 += delta * (x - self.mean);
    }

    /// Values added.
    pub(crate) fn count(&self) -> u64 {
        self.n
    }

    /// Mean of the values added (0 when none).
    pub(crate) fn mean(&self) -> f64 {
        self.mean
    }

    /// Sample standard deviation `sqrt(M2/(n − 1))` (0 for fewer than two values).
    pub(crate) fn sample_std(&self) -> f64 {
        if self.n < 2 {
            0.0
        } else {
            (self.m2 / (self.n - 1) as f64).sqrt()
        }
    }
}

/// The statistics of the averaged samples of one plateau.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct PlateauStats {
    rate: Welford,
    voltage: Welford,
    temp: Welford,
    temp_min_c: f64,
    temp_max_c: f64,
    t_first_s: f64,
    t_last_s: f64,
}

impl PlateauStats {
    /// Add one sample.
    #[inline]
    pub(crate) fn add(&mut self, s: &TurntableSample) {
        if self.rate.count() == 0 {
            self.t_first_s = s.time_s;
            self.temp_min_c = s.temp_c;
            self.temp_max_c = s.temp_c;
        }
        self.t_last_s = s.time_s;
        self.temp_min_c = self.temp_min_c.min(s.temp_c);
        self.temp_max_c = self.temp_max_c.max(s.temp_c);
        self.rate.add(s.rate_dps);
        self.voltage.add(s.voltage_v);
        self.temp.add(s.temp_c);
    }

    /// Samples added.
    pub(crate) fn count(&self) -> u64 {
        self.rate.count()
    }

    /// Time from the first to the last sample added, s.
    pub(crate) fn dwell_s(&self) -> f64 {
        self.t_last_s - self.t_first_s
    }

    /// The calibration point of these samples; `temp_tol_c` decides `temp_stable`.
    pub(crate) fn point(&self, command_dps: Option<f64>, temp_tol_c: f64) -> CalibrationPoint {
        let temp_span_c = self.temp_max_c - self.temp_min_c;
        CalibrationPoint {
            temperature_c: self.temp.mean(),
            rate_dps: self.rate.mean(),
            voltage_v: self.voltage.mean(),
            voltage_std_v: self.voltage.sample_std(),
            samples: self.count(),
            t_start_s: self.t_first_s,
            t_end_s: self.t_last_s,
            command_dps,
            temp_span_c,
            temp_stable: temp_span_c <= temp_tol_c,
            set: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_matches_the_two_pass_mean_and_sample_deviation() {
        // A large mean with a tiny spread, where naive sums of squares lose digits.
        let xs: Vec<f64> = (0..10_000)
            .map(|i| 1.234_567 + 1e-3 * ((i * 7919 % 1000) as f64 / 1000.0 - 0.5))
            .collect();
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let mut w = Welford::default();
        xs.iter().for_each(|&x| w.add(x));
        assert!((w.mean() - mean).abs() < 1e-12, "{} vs {mean}", w.mean());
        assert!((w.sample_std() - var.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn records_the_temperature_span_and_flags_an_unsettled_chamber() {
        let mut stats = PlateauStats::default();
        for (i, temp_c) in [20.0, 20.3, 20.9, 20.6].into_iter().enumerate() {
            stats.add(&TurntableSample {
                time_s: 10.0 + i as f64,
                command_dps: Some(100.0),
                rate_dps: 100.0,
                voltage_v: 0.5,
                temp_c,
            });
        }
        let p = stats.point(Some(100.0), 0.5);
        assert!((p.temp_span_c - 0.9).abs() < 1e-12);
        assert!(!p.temp_stable);
        assert!((p.temperature_c - 20.45).abs() < 1e-12);
        assert_eq!((p.samples, p.t_start_s, p.t_end_s), (4, 10.0, 13.0));
        assert!(stats.point(None, 1.0).temp_stable);
    }
}
