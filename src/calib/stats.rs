//! Error statistics as the paper reports them, and their reduction by compensation.
//!
//! The paper (sections 4.4 and 4.6) gives, for the angular-rate error before and after
//! compensation, the maximum, the minimum and what it calls the "mean square error" in
//! deg/s, which is the root mean square `sqrt(mean(e²))`; then the percentage by which
//! compensation reduced each. fogcal adds the mean and standard deviation.

use serde::{Deserialize, Serialize};

use super::nominal::Nominal;
use super::temperature::group_by_temperature;
use crate::points::CalibrationPoint;

/// Summary of a set of angular-rate errors e_i (deg/s), as in the paper's tables.
///
/// The serde field names are report keys (`max_dps`, `min_dps`, `rms_dps`, `mean_dps`,
/// `std_dps`, `count`) and part of fogcal's interface.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ErrorStats {
    /// Largest error, max e_i, deg/s (the paper's "maximum").
    pub max_dps: f64,
    /// Smallest (most negative) error, min e_i, deg/s (the paper's "minimum").
    pub min_dps: f64,
    /// Root mean square sqrt(Σ e_i² / N), deg/s (the paper's "mean square error").
    pub rms_dps: f64,
    /// Mean Σ e_i / N, deg/s.
    pub mean_dps: f64,
    /// Population standard deviation sqrt(Σ (e_i − mean)² / N), deg/s: divided by N,
    /// not N − 1, so that rms² = mean² + std² holds exactly (in exact arithmetic).
    pub std_dps: f64,
    /// Number of errors N.
    pub count: usize,
}

/// Why statistics could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StatsError {
    /// There are no errors to summarise.
    #[error("no errors to summarise (empty set of points)")]
    Empty,
    /// An error value is NaN or infinite.
    #[error("error #{index} is {value}: expected a finite number of deg/s")]
    NonFinite {
        /// Position in the input, from 0.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A reduction relative to an error of zero is undefined.
    #[error(
        "cannot compute the reduction of the {which} error: it was already 0 before compensation"
    )]
    ZeroBefore {
        /// `max`, `min` or `rms`.
        which: &'static str,
    },
    /// Errors and points do not pair up.
    #[error("{errors} errors for {points} points: expected one error per point")]
    LengthMismatch {
        /// Points given.
        points: usize,
        /// Errors given.
        errors: usize,
    },
}

/// The error statistics of one temperature group.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TemperatureStats {
    /// Mean temperature of the group, °C.
    pub temp_c: f64,
    /// Statistics of the group's errors.
    pub stats: ErrorStats,
}

/// Statistics of `errors_dps[i]` (the error at `points[i]`) per temperature group
/// ([`group_by_temperature`] within `group_tol_c`, °C), in ascending temperature.
pub fn stats_per_temperature(
    points: &[CalibrationPoint],
    errors_dps: &[f64],
    group_tol_c: f64,
) -> Result<Vec<TemperatureStats>, StatsError> {
    if points.len() != errors_dps.len() {
        return Err(StatsError::LengthMismatch {
            points: points.len(),
            errors: errors_dps.len(),
        });
    }
    group_by_temperature(points, group_tol_c)
        .into_iter()
        .map(|g| {
            let e: Vec<f64> = g.indices.iter().map(|&i| errors_dps[i]).collect();
            Ok(TemperatureStats {
                temp_c: g.temp_c,
                stats: ErrorStats::from_errors_dps(&e)?,
            })
        })
        .collect()
}

impl ErrorStats {
    /// Summarise `errors_dps` (deg/s): max, min, RMS, mean and population standard
    /// deviation. Empty input or a non-finite value is an error.
    pub fn from_errors_dps(errors_dps: &[f64]) -> Result<Self, StatsError> {
        if errors_dps.is_empty() {
            return Err(StatsError::Empty);
        }
        if let Some((index, &value)) = errors_dps.iter().enumerate().find(|(_, e)| !e.is_finite()) {
            return Err(StatsError::NonFinite { index, value });
        }
        let n = errors_dps.len() as f64;
        let mean = errors_dps.iter().sum::<f64>() / n;
        let rms = (errors_dps.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
        // Two-pass variance: no cancellation when the mean dwarfs the spread.
        let var = errors_dps.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / n;
        Ok(Self {
            max_dps: errors_dps.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            min_dps: errors_dps.iter().copied().fold(f64::INFINITY, f64::min),
            rms_dps: rms,
            mean_dps: mean,
            std_dps: var.sqrt(),
            count: errors_dps.len(),
        })
    }

    /// Statistics of the nominal calibration's error Δω = ω − ω_c (paper Eq. 3) over
    /// `points`: the "before compensation" figures.
    pub fn of_delta_omega(
        nominal: &Nominal,
        points: &[CalibrationPoint],
    ) -> Result<Self, StatsError> {
        Self::from_errors_dps(&nominal.delta_omegas_dps(points))
    }
}

/// Percentage reduction of the error by compensation, as the paper's section 4.6
/// states it: `100·(|before| − |after|)/|before|` for the maximum, the minimum and the
/// RMS. Positive means compensation made the error smaller.
///
/// Serialised with the keys `max`, `min`, `rms` (the report's `reduction_pct.{max,
/// min, rms}`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reduction {
    /// Reduction of |maximum error|, %.
    #[serde(rename = "max")]
    pub max_pct: f64,
    /// Reduction of |minimum error|, %.
    #[serde(rename = "min")]
    pub min_pct: f64,
    /// Reduction of the RMS error, %.
    #[serde(rename = "rms")]
    pub rms_pct: f64,
}

impl Reduction {
    /// The reduction from `before` to `after` compensation. A figure that was already
    /// zero before is an error (the percentage is undefined).
    pub fn between(before: &ErrorStats, after: &ErrorStats) -> Result<Self, StatsError> {
        Ok(Self {
            max_pct: reduction_pct("max", before.max_dps, after.max_dps)?,
            min_pct: reduction_pct("min", before.min_dps, after.min_dps)?,
            rms_pct: reduction_pct("rms", before.rms_dps, after.rms_dps)?,
        })
    }
}

/// `100·(|before| − |after|)/|before|`, %; `which` names the figure in the error.
fn reduction_pct(which: &'static str, before: f64, after: f64) -> Result<f64, StatsError> {
    if before == 0.0 {
        return Err(StatsError::ZeroBefore { which });
    }
    Ok(100.0 * (before.abs() - after.abs()) / before.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use proptest::prelude::*;

    #[test]
    fn summarises_errors_as_computed_by_hand() {
        // e = (3, −1, 2, −4): max 3, min −4, mean 0, Σe² = 30 → RMS sqrt(7.5);
        // population variance = 30/4 − 0² = 7.5.
        let s = ErrorStats::from_errors_dps(&[3.0, -1.0, 2.0, -4.0]).unwrap();
        assert_eq!((s.max_dps, s.min_dps, s.count), (3.0, -4.0, 4));
        assert_abs_diff_eq!(s.mean_dps, 0.0, epsilon = 1e-15);
        assert_abs_diff_eq!(s.rms_dps, 7.5f64.sqrt(), epsilon = 1e-15);
        assert_abs_diff_eq!(s.std_dps, 7.5f64.sqrt(), epsilon = 1e-15);
        // e = (1, 2, 3, 4, 10): mean 4, Σ(e−4)² = 9+4+1+0+36 = 50 → std sqrt(10) with N.
        let s = ErrorStats::from_errors_dps(&[1.0, 2.0, 3.0, 4.0, 10.0]).unwrap();
        assert_abs_diff_eq!(s.mean_dps, 4.0, epsilon = 1e-15);
        assert_abs_diff_eq!(s.std_dps, 10f64.sqrt(), epsilon = 1e-15);
        assert_abs_diff_eq!(s.rms_dps, (130.0f64 / 5.0).sqrt(), epsilon = 1e-14);
    }

    #[test]
    fn rejects_no_errors_and_non_finite_errors() {
        assert_eq!(ErrorStats::from_errors_dps(&[]), Err(StatsError::Empty));
        let err = ErrorStats::from_errors_dps(&[1.0, f64::NAN]).unwrap_err();
        assert!(
            matches!(err, StatsError::NonFinite { index: 1, .. }),
            "{err}"
        );
    }

    fn stats(max: f64, min: f64, rms: f64) -> ErrorStats {
        ErrorStats {
            max_dps: max,
            min_dps: min,
            rms_dps: rms,
            mean_dps: 0.0,
            std_dps: rms,
            count: 1,
        }
    }

    #[test]
    fn recomputes_the_papers_percentage_reductions_from_its_own_figures() {
        // Section 4.4 (verification data before) and 4.6 (after): 19.47, −19.56, 6.73
        // → 0.59, −0.57, 0.23; the paper states 97.0%, 97.1% and 96.5%. From its
        // rounded figures the RMS reduction is 96.58%: the paper's 96.5% was computed
        // from unrounded values (or truncated), so 0.1 percentage point is allowed.
        let r = Reduction::between(&stats(19.47, -19.56, 6.73), &stats(0.59, -0.57, 0.23)).unwrap();
        assert_abs_diff_eq!(r.max_pct, 97.0, epsilon = 0.1);
        assert_abs_diff_eq!(r.min_pct, 97.1, epsilon = 0.1);
        assert_abs_diff_eq!(r.rms_pct, 96.5, epsilon = 0.1);
        // And by hand: (19.47 − 0.59)/19.47 = 18.88/19.47.
        assert_abs_diff_eq!(r.max_pct, 100.0 * 18.88 / 19.47, epsilon = 1e-9);
    }

    #[test]
    fn a_reduction_from_zero_is_an_error_and_a_growth_is_negative() {
        let err = Reduction::between(&stats(1.0, 0.0, 1.0), &stats(0.5, -0.5, 0.5)).unwrap_err();
        assert_eq!(err, StatsError::ZeroBefore { which: "min" });
        let r = Reduction::between(&stats(1.0, -1.0, 1.0), &stats(2.0, -0.5, 1.0)).unwrap();
        assert_abs_diff_eq!(r.max_pct, -100.0, epsilon = 1e-12);
        assert_abs_diff_eq!(r.min_pct, 50.0, epsilon = 1e-12);
        assert_abs_diff_eq!(r.rms_pct, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn serialises_with_the_report_keys() {
        let v = serde_json::to_value(stats(1.0, -1.0, 0.5)).unwrap();
        for key in [
            "max_dps", "min_dps", "rms_dps", "mean_dps", "std_dps", "count",
        ] {
            assert!(v.get(key).is_some(), "missing {key} in {v}");
        }
        let r = Reduction {
            max_pct: 1.0,
            min_pct: 2.0,
            rms_pct: 3.0,
        };
        assert_eq!(
            serde_json::to_value(r).unwrap(),
            serde_json::json!({"max": 1.0, "min": 2.0, "rms": 3.0})
        );
    }

    #[test]
    fn splits_statistics_by_temperature_group() {
        use crate::calib::temperature::tests::pt;
        let points = [pt(20.0, 0.0, 0.0), pt(40.0, 0.0, 0.0), pt(20.2, 0.0, 0.0)];
        let per = stats_per_temperature(&points, &[1.0, 5.0, -3.0], 2.0).unwrap();
        assert_eq!(per.len(), 2);
        assert_abs_diff_eq!(per[0].temp_c, 20.1, epsilon = 1e-12);
        assert_eq!((per[0].stats.max_dps, per[0].stats.min_dps), (1.0, -3.0));
        assert_abs_diff_eq!(per[0].stats.rms_dps, 5f64.sqrt(), epsilon = 1e-15);
        assert_eq!(per[1].stats.count, 1);
        let err = stats_per_temperature(&points, &[1.0], 2.0).unwrap_err();
        assert_eq!(
            err,
            StatsError::LengthMismatch {
                points: 3,
                errors: 1
            }
        );
    }

    proptest! {
        #[test]
        fn rms_squared_is_mean_squared_plus_population_variance(
            e in proptest::collection::vec(-50.0f64..50.0, 1..40)
        ) {
            let s = ErrorStats::from_errors_dps(&e).unwrap();
            let lhs = s.rms_dps.powi(2);
            let rhs = s.mean_dps.powi(2) + s.std_dps.powi(2);
            prop_assert!((lhs - rhs).abs() <= 1e-9 * (1.0 + lhs), "{lhs} vs {rhs}");
            prop_assert!(s.min_dps <= s.mean_dps + 1e-12 && s.mean_dps <= s.max_dps + 1e-12);
            prop_assert!(s.rms_dps <= s.max_dps.abs().max(s.min_dps.abs()) + 1e-12);
        }
    }
}
