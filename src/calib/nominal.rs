//! The factory's linear calibration (K0, u0), the nominal rate ω_c and the angular-rate
//! error Δω it leaves.
//!
//! The open-loop gyro's output is `u = u0 + kd·sin(kg·ω)` (paper Eq. 1). The factory
//! linearises it around zero rate: `ω_c = (u − u0)/K0` with `K0 = kd·kg` (Eq. 2),
//! calibrated "on the basis of ±10 deg/s" (Fizoptika, paper section 2.2). The error left
//! is `Δω = ω − ω_c` (Eq. 3), about ±20 deg/s at ±300 deg/s; it is what fogcal models.

use serde::{Deserialize, Serialize};

use super::line::{count_distinct, fit_line};
use super::temperature::{DEFAULT_GROUP_TOL_C, group_by_temperature, nearest_group};
use crate::points::CalibrationPoint;

/// Smallest usable |K0|, V/(deg/s). Real open-loop gyros have K0 of order 1e-3 to
/// 1e-2 V/(deg/s); anything this small would turn microvolts of noise into kilo-deg/s.
pub const MIN_ABS_K0_V_PER_DPS: f64 = 1e-12;

/// Default rate tolerance, deg/s: slack on a rate-range boundary, and the spacing below
/// which two plateau rates count as one rate (a plateau measured at 10.02 deg/s is a
/// 10 deg/s point). Matches `fogcal points`' default tolerance on the table rate.
pub const DEFAULT_RATE_TOL_DPS: f64 = 0.5;

/// The nominal (factory) calibration of paper Eq. 2: scale factor K0 and zero-rate
/// output u0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Nominal {
    /// Nominal scale factor K0 = kd·kg, V per deg/s.
    pub k0_v_per_dps: f64,
    /// Zero-rate output (bias) voltage u0, V.
    pub u0_v: f64,
}

/// [`Nominal::polarity_note`] for a bare K0 in V/(deg/s), for reports that carry K0
/// without the [`Nominal`] it came from.
pub fn falling_output_note(k0_v_per_dps: f64) -> Option<&'static str> {
    (k0_v_per_dps < 0.0).then_some(
        "K0 < 0: the output voltage falls as the rate rises (positive rate gives a lower voltage)",
    )
}

/// Why a nominal calibration could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NominalError {
    /// A given or fitted value is NaN or infinite.
    #[error("{field} = {value}: expected a finite number")]
    NonFinite {
        /// The quantity (`k0_v_per_dps` or `u0_v`).
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// K0 is zero or too small to divide by.
    #[error(
        "K0 = {k0_v_per_dps:e} V/(deg/s) is zero or nearly so (|K0| must exceed \
         {MIN_ABS_K0_V_PER_DPS:e}); ω_c = (u − u0)/K0 is undefined"
    )]
    ZeroScaleFactor {
        /// The offending scale factor, V/(deg/s).
        k0_v_per_dps: f64,
    },
    /// There are no points to fit on.
    #[error("no calibration points to fit K0, u0 on")]
    NoPoints,
    /// The temperature group nearest the reference has fewer than two distinct rates
    /// within the fitting range, so no line can be fitted.
    #[error(
        "cannot fit K0, u0 at {temp_c:.2} °C (the temperature nearest {reference_temp_c} °C): \
         {distinct} distinct rate(s) within ±{max_rate_dps} deg/s among {used} point(s); \
         at least 2 are needed (or give --k0 and --u0)"
    )]
    TooFewRates {
        /// The requested reference temperature, °C.
        reference_temp_c: f64,
        /// Mean temperature of the group used, °C.
        temp_c: f64,
        /// The fitting range, deg/s.
        max_rate_dps: f64,
        /// Points of the group within the range.
        used: usize,
        /// Distinct rates among them.
        distinct: usize,
    },
    /// A fitting setting is out of range.
    #[error("nominal fit setting {name} = {value}: expected {expected}")]
    BadSetting {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}

impl Nominal {
    /// A given calibration (the data sheet's K0 and u0), checked: both finite and
    /// |K0| > [`MIN_ABS_K0_V_PER_DPS`].
    pub fn new(k0_v_per_dps: f64, u0_v: f64) -> Result<Self, NominalError> {
        for (field, value) in [("k0_v_per_dps", k0_v_per_dps), ("u0_v", u0_v)] {
            if !value.is_finite() {
                return Err(NominalError::NonFinite { field, value });
            }
        }
        if k0_v_per_dps.abs() <= MIN_ABS_K0_V_PER_DPS {
            return Err(NominalError::ZeroScaleFactor { k0_v_per_dps });
        }
        Ok(Self { k0_v_per_dps, u0_v })
    }

    /// One line for a summary when K0 < 0: the output voltage falls as the rate rises.
    /// That is a valid calibration (a gyro mounted or wired the other way round; Eq. 2
    /// holds with either sign), but a reader comparing with a data sheet should see it.
    /// `None` for K0 > 0.
    pub fn polarity_note(&self) -> Option<&'static str> {
        falling_output_note(self.k0_v_per_dps)
    }

    /// Nominal rate ω_c = (u − u0)/K0 in deg/s, for an output voltage u in V
    /// (paper Eq. 2).
    pub fn omega_c_dps(&self, voltage_v: f64) -> f64 {
        (voltage_v - self.u0_v) / self.k0_v_per_dps
    }

    /// Angular-rate error Δω = ω − ω_c in deg/s at a calibration point, with ω the
    /// point's true (measured table) rate and ω_c from its mean voltage (paper Eq. 3).
    pub fn delta_omega_dps(&self, point: &CalibrationPoint) -> f64 {
        point.rate_dps - self.omega_c_dps(point.voltage_v)
    }

    /// Δω of every point, in order, deg/s.
    pub fn delta_omegas_dps(&self, points: &[CalibrationPoint]) -> Vec<f64> {
        points.iter().map(|p| self.delta_omega_dps(p)).collect()
    }
}

/// Settings of the least-squares nominal calibration, a builder checked once by
/// [`check`](Self::check). Defaults follow the paper: ±10 deg/s at 20 °C.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NominalFitParams {
    reference_temp_c: f64,
    max_rate_dps: f64,
    rate_tol_dps: f64,
    group_tol_c: f64,
}

impl Default for NominalFitParams {
    fn default() -> Self {
        Self::new()
    }
}

impl NominalFitParams {
    /// The paper's convention: points with |rate| ≤ 10 deg/s (± [`DEFAULT_RATE_TOL_DPS`]) at the
    /// temperature nearest 20 °C, temperatures grouped within
    /// [`DEFAULT_GROUP_TOL_C`].
    pub fn new() -> Self {
        Self {
            reference_temp_c: 20.0,
            max_rate_dps: 10.0,
            rate_tol_dps: DEFAULT_RATE_TOL_DPS,
            group_tol_c: DEFAULT_GROUP_TOL_C,
        }
    }

    /// Reference temperature, °C (default 20): the group nearest it is used.
    pub fn reference_temp_c(mut self, t: f64) -> Self {
        self.reference_temp_c = t;
        self
    }

    /// Fitting range, deg/s (default 10): points with |rate| ≤ this are used.
    pub fn max_rate_dps(mut self, w: f64) -> Self {
        self.max_rate_dps = w;
        self
    }

    /// Slack on the range boundary and the spacing below which two rates count as the
    /// same, deg/s (default [`DEFAULT_RATE_TOL_DPS`]): a plateau measured at 10.02 deg/s is a 10 deg/s point.
    pub fn rate_tol_dps(mut self, w: f64) -> Self {
        self.rate_tol_dps = w;
        self
    }

    /// Temperature grouping tolerance, °C (default [`DEFAULT_GROUP_TOL_C`]).
    pub fn group_tol_c(mut self, t: f64) -> Self {
        self.group_tol_c = t;
        self
    }

    /// Check the settings: the reference temperature finite, the range positive and
    /// finite, the tolerances non-negative and finite.
    pub fn check(self) -> Result<ValidNominalFitParams, NominalError> {
        let bad = |name, value, expected| NominalError::BadSetting {
            name,
            value,
            expected,
        };
        if !self.reference_temp_c.is_finite() {
            return Err(bad(
                "reference_temp_c",
                self.reference_temp_c,
                "a finite temperature",
            ));
        }
        if !(self.max_rate_dps.is_finite() && self.max_rate_dps > 0.0) {
            return Err(bad("max_rate_dps", self.max_rate_dps, "a positive rate"));
        }
        for (name, value) in [
            ("rate_tol_dps", self.rate_tol_dps),
            ("group_tol_c", self.group_tol_c),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(bad(name, value, "a non-negative, finite tolerance"));
            }
        }
        Ok(ValidNominalFitParams(self))
    }

    /// [`check`](Self::check) then [`ValidNominalFitParams::fit`].
    pub fn fit(self, points: &[CalibrationPoint]) -> Result<NominalFit, NominalError> {
        self.check()?.fit(points)
    }
}

/// Checked [`NominalFitParams`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValidNominalFitParams(NominalFitParams);

/// A fitted nominal calibration and what it was fitted on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NominalFit {
    /// The fitted K0 and u0.
    pub nominal: Nominal,
    /// Mean temperature of the group fitted on, °C.
    pub temp_c: f64,
    /// Indices of the points used, ascending.
    pub used: Vec<usize>,
    /// RMS residual of the straight-line fit, V.
    pub residual_rms_v: f64,
}

impl ValidNominalFitParams {
    /// The settings.
    pub fn params(&self) -> &NominalFitParams {
        &self.0
    }

    /// Fit `u = u0 + K0·ω` by least squares on the points of the temperature group
    /// nearest the reference whose rate is within the range. The rate that selects a
    /// point is its commanded rate when the file has one, else its measured rate; the
    /// rate fitted is always the measured (true) rate. Needs at least two rates that
    /// differ by more than the rate tolerance.
    pub fn fit(&self, points: &[CalibrationPoint]) -> Result<NominalFit, NominalError> {
        let p = &self.0;
        let groups = group_by_temperature(points, p.group_tol_c);
        let group = nearest_group(&groups, p.reference_temp_c).ok_or(NominalError::NoPoints)?;
        let limit = p.max_rate_dps + p.rate_tol_dps;
        let used: Vec<usize> = group
            .indices
            .iter()
            .copied()
            .filter(|&i| selection_rate_dps(&points[i]).abs() <= limit)
            .collect();
        let distinct = count_distinct(
            used.iter().map(|&i| selection_rate_dps(&points[i])),
            p.rate_tol_dps,
        );
        if distinct < 2 {
            return Err(NominalError::TooFewRates {
                reference_temp_c: p.reference_temp_c,
                temp_c: group.temp_c,
                max_rate_dps: p.max_rate_dps,
                used: used.len(),
                distinct,
            });
        }
        let line = fit_line(
            used.iter()
                .map(|&i| (points[i].rate_dps, points[i].voltage_v)),
        );
        let nominal = Nominal::new(line.slope, line.intercept)?;
        Ok(NominalFit {
            nominal,
            temp_c: group.temp_c,
            used,
            residual_rms_v: line.rms_residual,
        })
    }
}

/// The rate that decides whether a point is in a rate range: the commanded rate when
/// known (exact by construction), else the measured rate, deg/s.
pub fn selection_rate_dps(point: &CalibrationPoint) -> f64 {
    point.command_dps.unwrap_or(point.rate_dps)
}

#[cfg(test)]
mod tests;
