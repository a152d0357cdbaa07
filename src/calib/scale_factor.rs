//! Scale-factor figures a gyro calibration report expects, after IEEE Std 952-1997
//! (IEEE Standard Specification Format Guide and Test Procedure for Single-Axis
//! Interferometric Fiber Optic Gyros), per temperature and across temperatures.
//!
//! Definitions used (IEEE 952 terms where they apply; fogcal's choices noted):
//! - **Scale factor** K: "the ratio of a change in output to a change in the input
//!   intended to be measured", evaluated as the slope of the straight line fitted by
//!   least squares to the input–output data, `u = b + K·ω`, V per deg/s.
//! - **Bias**: the fitted line's zero-rate output b, V, and as an input-equivalent
//!   rate b/K, deg/s.
//! - **Scale-factor nonlinearity**: "the systematic deviation from the straight line
//!   that best fits the input–output data", given as max |residual| over the
//!   full-scale output span `|K|·(ω_max − ω_min)` (the fitted line's output range over
//!   the rates tested), in ppm and %.
//! - **Scale-factor asymmetry**: the difference between the scale factors fitted on
//!   positive and on negative rates, relative to the scale factor over the whole
//!   range: `(K₊ − K₋)/K`, ppm. Zero-rate points belong to both halves.
//! - **Temperature sensitivity** of bias (V/°C, deg/s/°C) and of scale factor
//!   (ppm/°C): slopes of straight lines fitted by least squares to the per-temperature
//!   bias and scale factor against temperature; the scale-factor slope is relative to
//!   the mean scale factor over the temperatures.

use serde::{Deserialize, Serialize};

use super::line::{count_distinct, fit_line};
use super::nominal::selection_rate_dps;
use super::temperature::group_by_temperature;
use crate::points::CalibrationPoint;

/// Scale-factor figures at one temperature.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScaleFactorAtTemp {
    /// Mean temperature of the group, °C.
    pub temp_c: f64,
    /// Points in the group.
    pub count: usize,
    /// Least-squares scale factor K over all rates, V per deg/s.
    pub scale_factor_v_per_dps: f64,
    /// Bias b (zero-rate output of the fitted line), V.
    pub bias_v: f64,
    /// Bias as an input-equivalent rate b/K, deg/s.
    pub bias_dps: f64,
    /// Largest |residual| of the straight-line fit, V.
    pub max_residual_v: f64,
    /// Full-scale output span |K|·(ω_max − ω_min), V.
    pub span_v: f64,
    /// Nonlinearity max |residual| / span, ppm.
    pub nonlinearity_ppm: f64,
    /// Nonlinearity max |residual| / span, %.
    pub nonlinearity_pct: f64,
    /// Scale factor fitted on rates ≥ 0, V per deg/s (`None` with fewer than two
    /// distinct such rates).
    pub positive_scale_factor_v_per_dps: Option<f64>,
    /// Scale factor fitted on rates ≤ 0, V per deg/s.
    pub negative_scale_factor_v_per_dps: Option<f64>,
    /// Asymmetry (K₊ − K₋)/K, ppm, when both halves could be fitted.
    pub asymmetry_ppm: Option<f64>,
    /// Lowest rate tested, deg/s.
    pub rate_min_dps: f64,
    /// Highest rate tested, deg/s.
    pub rate_max_dps: f64,
}

/// Temperature sensitivities, fitted across the per-temperature figures.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TemperatureCoefficients {
    /// d(bias)/dT, V/°C.
    pub bias_v_per_c: f64,
    /// d(bias b/K)/dT, deg/s per °C.
    pub bias_dps_per_c: f64,
    /// dK/dT, V per deg/s per °C.
    pub scale_factor_v_per_dps_per_c: f64,
    /// dK/dT relative to the mean K over the temperatures, ppm/°C.
    pub scale_factor_ppm_per_c: f64,
}

/// Scale-factor figures of a set of points.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScaleFactorReport {
    /// Per temperature group, ascending.
    pub per_temperature: Vec<ScaleFactorAtTemp>,
    /// Mean temperatures of groups that could not be fitted (fewer than two distinct
    /// rates), °C.
    pub skipped_temps_c: Vec<f64>,
    /// Temperature sensitivities; `None` with fewer than two fitted temperatures.
    pub coefficients: Option<TemperatureCoefficients>,
}

/// Why no scale-factor figures could be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScaleFactorError {
    /// No temperature group has two distinct rates.
    #[error(
        "no scale factor can be fitted: none of the {groups} temperature group(s) of \
         {points} point(s) has two distinct rates"
    )]
    NothingToFit {
        /// Temperature groups found.
        groups: usize,
        /// Points given.
        points: usize,
    },
    /// A tolerance is negative or not finite.
    #[error("scale-factor setting {name} = {value}: expected a non-negative, finite tolerance")]
    BadTolerance {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The data give a zero or non-finite scale factor at some temperature.
    #[error(
        "the fitted scale factor at {temp_c:.2} °C is {value}: the output does not follow the rate"
    )]
    Degenerate {
        /// The group's temperature, °C.
        temp_c: f64,
        /// The fitted scale factor.
        value: f64,
    },
}

/// Compute the scale-factor figures of `points`, grouping temperatures within
/// `group_tol_c` (°C) and counting rates closer than `rate_tol_dps` (deg/s, on the
/// commanded rate when known) as one rate. The fits use the measured rates.
pub fn scale_factor_report(
    points: &[CalibrationPoint],
    group_tol_c: f64,
    rate_tol_dps: f64,
) -> Result<ScaleFactorReport, ScaleFactorError> {
    for (name, value) in [("group_tol_c", group_tol_c), ("rate_tol_dps", rate_tol_dps)] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(ScaleFactorError::BadTolerance { name, value });
        }
    }
    let groups = group_by_temperature(points, group_tol_c);
    let mut per_temperature = Vec::new();
    let mut skipped_temps_c = Vec::new();
    for g in &groups {
        let pts: Vec<&CalibrationPoint> = g.points(points).collect();
        match at_temperature(g.temp_c, &pts, rate_tol_dps)? {
            Some(s) => per_temperature.push(s),
            None => skipped_temps_c.push(g.temp_c),
        }
    }
    if per_temperature.is_empty() {
        return Err(ScaleFactorError::NothingToFit {
            groups: groups.len(),
            points: points.len(),
        });
    }
    let coefficients = (per_temperature.len() >= 2).then(|| coefficients(&per_temperature));
    Ok(ScaleFactorReport {
        per_temperature,
        skipped_temps_c,
        coefficients,
    })
}

/// The figures of one group, or `None` when it has fewer than two distinct rates.
fn at_temperature(
    temp_c: f64,
    pts: &[&CalibrationPoint],
    rate_tol_dps: f64,
) -> Result<Option<ScaleFactorAtTemp>, ScaleFactorError> {
    let distinct = |sel: &dyn Fn(f64) -> bool| {
        count_distinct(
            pts.iter()
                .map(|p| selection_rate_dps(p))
                .filter(|&w| sel(w)),
            rate_tol_dps,
        )
    };
    if distinct(&|_| true) < 2 {
        return Ok(None);
    }
    let all = fit_line(pts.iter().map(|p| (p.rate_dps, p.voltage_v)));
    let k = all.slope;
    if !(k.is_finite() && k != 0.0) {
        return Err(ScaleFactorError::Degenerate { temp_c, value: k });
    }
    let half = |positive: bool| {
        let in_half = move |w: f64| {
            if positive {
                w >= -rate_tol_dps
            } else {
                w <= rate_tol_dps
            }
        };
        (distinct(&in_half) >= 2).then(|| {
            fit_line(
                pts.iter()
                    .filter(|p| in_half(selection_rate_dps(p)))
                    .map(|p| (p.rate_dps, p.voltage_v)),
            )
            .slope
        })
    };
    let (k_pos, k_neg) = (half(true), half(false));
    let rate_min_dps = pts.iter().map(|p| p.rate_dps).fold(f64::INFINITY, f64::min);
    let rate_max_dps = pts
        .iter()
        .map(|p| p.rate_dps)
        .fold(f64::NEG_INFINITY, f64::max);
    let span_v = k.abs() * (rate_max_dps - rate_min_dps);
    let nonlinearity = all.max_abs_residual / span_v;
    Ok(Some(ScaleFactorAtTemp {
        temp_c,
        count: pts.len(),
        scale_factor_v_per_dps: k,
        bias_v: all.intercept,
        bias_dps: all.intercept / k,
        max_residual_v: all.max_abs_residual,
        span_v,
        nonlinearity_ppm: 1e6 * nonlinearity,
        nonlinearity_pct: 100.0 * nonlinearity,
        positive_scale_factor_v_per_dps: k_pos,
        negative_scale_factor_v_per_dps: k_neg,
        asymmetry_ppm: k_pos.zip(k_neg).map(|(p, n)| 1e6 * (p - n) / k),
        rate_min_dps,
        rate_max_dps,
    }))
}

/// Temperature sensitivities across at least two fitted temperatures.
fn coefficients(per: &[ScaleFactorAtTemp]) -> TemperatureCoefficients {
    let slope =
        |f: fn(&ScaleFactorAtTemp) -> f64| fit_line(per.iter().map(|s| (s.temp_c, f(s)))).slope;
    let mean_k = per.iter().map(|s| s.scale_factor_v_per_dps).sum::<f64>() / per.len() as f64;
    let dk_dt = slope(|s| s.scale_factor_v_per_dps);
    TemperatureCoefficients {
        bias_v_per_c: slope(|s| s.bias_v),
        bias_dps_per_c: slope(|s| s.bias_dps),
        scale_factor_v_per_dps_per_c: dk_dt,
        scale_factor_ppm_per_c: 1e6 * dk_dt / mean_k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calib::temperature::tests::pt;
    use approx::assert_relative_eq;

    const RATES: [f64; 7] = [-300.0, -150.0, -10.0, 0.0, 10.0, 150.0, 300.0];

    #[test]
    fn recovers_bias_scale_factor_and_their_temperature_coefficients_from_linear_data() {
        // K(T) = Kr·(1 + α·(T − 20)), b(T) = b0 + β·T at −10, 20, 50 °C (mean T = 20,
        // so the mean K is Kr and the relative slope is exactly α).
        let (kr, alpha, b0, beta) = (0.004, 150e-6, 0.012, 3e-4);
        let mut points = Vec::new();
        for t in [-10.0, 20.0, 50.0] {
            for w in RATES {
                points.push(pt(
                    t,
                    w,
                    b0 + beta * t + kr * (1.0 + alpha * (t - 20.0)) * w,
                ));
            }
        }
        let r = scale_factor_report(&points, 2.0, 0.5).unwrap();
        assert_eq!(r.per_temperature.len(), 3);
        let at20 = &r.per_temperature[1];
        assert_relative_eq!(at20.scale_factor_v_per_dps, kr, max_relative = 1e-12);
        assert_relative_eq!(at20.bias_v, b0 + beta * 20.0, max_relative = 1e-10);
        assert_relative_eq!(at20.bias_dps, (b0 + beta * 20.0) / kr, max_relative = 1e-10);
        assert!(at20.nonlinearity_ppm < 1e-6, "{}", at20.nonlinearity_ppm);
        assert!(at20.asymmetry_ppm.unwrap().abs() < 1e-6);
        let c = r.coefficients.unwrap();
        assert_relative_eq!(c.bias_v_per_c, beta, max_relative = 1e-9);
        assert_relative_eq!(c.scale_factor_ppm_per_c, alpha * 1e6, max_relative = 1e-9);
        assert_relative_eq!(
            c.scale_factor_v_per_dps_per_c,
            kr * alpha,
            max_relative = 1e-9
        );
    }

    #[test]
    fn nonlinearity_is_the_largest_residual_of_a_cubic_over_the_span() {
        // u = K·ω + c·ω³. On rates symmetric about 0 the fitted slope is
        // K + c·Σω⁴/Σω² and the residual at ω is c·(ω³ − ω·Σω⁴/Σω²).
        let (k, c) = (0.004, -2e-10);
        let points: Vec<_> = RATES
            .iter()
            .map(|&w| pt(20.0, w, k * w + c * w.powi(3)))
            .collect();
        let s4: f64 = RATES.iter().map(|w| w.powi(4)).sum();
        let s2: f64 = RATES.iter().map(|w| w.powi(2)).sum();
        let slope = k + c * s4 / s2;
        let max_res = RATES
            .iter()
            .map(|&w| (c * (w.powi(3) - w * s4 / s2)).abs())
            .fold(0.0, f64::max);
        let expect_ppm = 1e6 * max_res / (slope.abs() * 600.0);
        let r = scale_factor_report(&points, 2.0, 0.5).unwrap();
        let s = &r.per_temperature[0];
        assert_relative_eq!(s.scale_factor_v_per_dps, slope, max_relative = 1e-12);
        assert_relative_eq!(s.nonlinearity_ppm, expect_ppm, max_relative = 1e-9);
        assert_relative_eq!(s.nonlinearity_pct, expect_ppm / 1e4, max_relative = 1e-9);
        assert!(
            r.coefficients.is_none(),
            "one temperature has no coefficients"
        );
    }

    #[test]
    fn asymmetry_compares_the_positive_and_negative_half_scale_factors() {
        // u = K₊·ω for ω > 0, K₋·ω for ω < 0. On symmetric rates the overall slope is
        // (K₊ + K₋)/2, so the asymmetry is 2·(K₊ − K₋)/(K₊ + K₋).
        let (kp, kn) = (0.00401, 0.00399);
        let points: Vec<_> = RATES
            .iter()
            .map(|&w| pt(20.0, w, if w > 0.0 { kp * w } else { kn * w }))
            .collect();
        let s = &scale_factor_report(&points, 2.0, 0.5)
            .unwrap()
            .per_temperature[0];
        assert_relative_eq!(
            s.positive_scale_factor_v_per_dps.unwrap(),
            kp,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            s.negative_scale_factor_v_per_dps.unwrap(),
            kn,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            s.asymmetry_ppm.unwrap(),
            2e6 * (kp - kn) / (kp + kn),
            max_relative = 1e-9
        );
    }

    #[test]
    fn skips_a_temperature_with_one_rate_and_fails_when_nothing_fits() {
        let mut points: Vec<_> = RATES.iter().map(|&w| pt(20.0, w, 0.004 * w)).collect();
        points.push(pt(40.0, 10.0, 0.04));
        let r = scale_factor_report(&points, 2.0, 0.5).unwrap();
        assert_eq!(r.per_temperature.len(), 1);
        assert_eq!(r.skipped_temps_c, vec![40.0]);
        let err = scale_factor_report(&points[7..], 2.0, 0.5).unwrap_err();
        assert_eq!(
            err,
            ScaleFactorError::NothingToFit {
                groups: 1,
                points: 1
            }
        );
        let err = scale_factor_report(&points, -1.0, 0.5).unwrap_err();
        assert!(err.to_string().contains("group_tol_c"), "{err}");
    }
}
