//! The experiment plan: chamber set points, rate sweeps, soak and dwell times, the
//! table's motion and the acquisition rates (paper section 4.2).

use serde::{Deserialize, Serialize};

use super::SimError;
use super::instruments::InstrumentErrors;

/// The thermal chamber (thermostat) the rate table sits in.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChamberModel {
    /// Time constant of the chamber air following a set-point step, s (first-order lag).
    pub time_constant_s: f64,
    /// Air temperature when a run starts, °C (the lab's ambient).
    pub ambient_c: f64,
    /// The controller's static error: each run and set point settles at
    /// `set point + offset` with the offset drawn uniformly in ±this, °C.
    pub control_offset_max_c: f64,
    /// Standard deviation of the chamber sensor's noise, °C.
    pub sensor_noise_c: f64,
}

/// One acquisition run: a sweep of rates at every set point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunPlan {
    /// `modelling` or `verification`; also the prefix of the run's file names.
    pub name: String,
    /// The commanded rates in the order the table runs them at each set point, deg/s.
    pub rates_dps: Vec<f64>,
    /// Lab-clock time at which the run's first set point is applied, s since midnight
    /// of its acquisition day. Both of a run's logs use this clock.
    pub clock_start_s: f64,
    /// Which day of the campaign the run was acquired on (1-based; metadata only).
    pub day: u32,
}

/// The whole calibration campaign: a modelling run and a separately acquired
/// verification run over the same set points.
///
/// At each set point the chamber soaks for [`soak_s`](Self::soak_s) (the first one
/// for [`initial_soak_s`](Self::initial_soak_s), from ambient) while the turntable
/// idles and does not log; then the table runs the run's rates in order, ramping
/// between them at [`accel_dps2`](Self::accel_dps2) and holding each for
/// [`dwell_s`](Self::dwell_s). The thermostat logs throughout.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExperimentPlan {
    /// Chamber set points in the order they are run, °C.
    pub setpoints_c: Vec<f64>,
    /// The run whose plateaus train the model.
    pub modelling: RunPlan,
    /// The separately acquired run that tests it.
    pub verification: RunPlan,
    /// Soak before the first sweep (the chamber starts at ambient), s.
    pub initial_soak_s: f64,
    /// Soak after each later set-point step, s.
    pub soak_s: f64,
    /// Hold time at each commanded rate once the table has reached it, s.
    pub dwell_s: f64,
    /// Table acceleration while ramping between rates, deg/s².
    pub accel_dps2: f64,
    /// Standard deviation of the table's measured-rate noise (encoder), deg/s.
    pub encoder_noise_dps: f64,
    /// Turntable log sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Thermostat log sample period, s.
    pub thermostat_period_s: f64,
    /// How long the thermostat keeps logging after the last sweep ends, s.
    pub thermostat_tail_s: f64,
    /// The thermal chamber.
    pub chamber: ChamberModel,
    /// The instruments' own errors (none by default; then not written to truth.json).
    #[serde(default, skip_serializing_if = "InstrumentErrors::is_none")]
    pub instruments: InstrumentErrors,
}

/// The order a rate table runs a set of rate magnitudes: 0 first when present, then
/// each magnitude ascending, positive before negative (0, +10, −10, +60, −60, …).
pub fn sweep_order(magnitudes_dps: &[f64]) -> Vec<f64> {
    let mut mags: Vec<f64> = magnitudes_dps.iter().map(|m| m.abs()).collect();
    mags.sort_by(f64::total_cmp);
    mags.dedup();
    let mut out = Vec::with_capacity(2 * mags.len());
    for m in mags {
        if m == 0.0 {
            out.push(0.0);
        } else {
            out.push(m);
            out.push(-m);
        }
    }
    out
}

impl Default for ExperimentPlan {
    /// [`ExperimentPlan::paper`].
    fn default() -> Self {
        Self::paper()
    }
}

impl ExperimentPlan {
    /// The paper's section 4.2 plan: set points −30…50 °C in 10 °C steps; modelling
    /// rates 0, ±10, ±60, ±100, ±150, ±200, ±250, ±300 deg/s (15); verification rates
    /// ±1, ±5, ±8, ±15, ±20, ±40, ±120, ±180, ±280 deg/s (18), acquired on another day.
    /// Soak 40 min (60 min for the first set point), dwell 8 s, acceleration 60 deg/s²
    /// (+300 → −300 deg/s takes 10 s), encoder noise 0.003 deg/s, turntable log at
    /// 20 Hz, thermostat log at 1 Hz; chamber time constant 5 min.
    pub fn paper() -> Self {
        Self {
            setpoints_c: (0..9).map(|i| -30.0 + 10.0 * f64::from(i)).collect(),
            modelling: RunPlan {
                name: "modelling".to_owned(),
                rates_dps: sweep_order(&[0.0, 10.0, 60.0, 100.0, 150.0, 200.0, 250.0, 300.0]),
                // 08:30:00 on day 1.
                clock_start_s: 8.5 * 3600.0,
                day: 1,
            },
            verification: RunPlan {
                name: "verification".to_owned(),
                rates_dps: sweep_order(&[1.0, 5.0, 8.0, 15.0, 20.0, 40.0, 120.0, 180.0, 280.0]),
                // 09:12:40 on day 3.
                clock_start_s: 9.0 * 3600.0 + 12.0 * 60.0 + 40.0,
                day: 3,
            },
            initial_soak_s: 3600.0,
            soak_s: 2400.0,
            dwell_s: 8.0,
            accel_dps2: 60.0,
            encoder_noise_dps: 0.003,
            sample_rate_hz: 20.0,
            thermostat_period_s: 1.0,
            thermostat_tail_s: 60.0,
            chamber: ChamberModel {
                time_constant_s: 300.0,
                ambient_c: 22.0,
                control_offset_max_c: 0.3,
                sensor_noise_c: 0.03,
            },
            instruments: InstrumentErrors::default(),
        }
    }

    /// The same plan with the turntable log sampled at `hz` (checked by
    /// [`check`](Self::check)).
    pub fn with_sample_rate_hz(mut self, hz: f64) -> Self {
        self.sample_rate_hz = hz;
        self
    }

    /// The two runs, modelling first.
    pub fn runs(&self) -> [&RunPlan; 2] {
        [&self.modelling, &self.verification]
    }

    /// Check every field once; the simulator relies on the result.
    pub fn check(&self) -> Result<(), SimError> {
        let bad = |field: &str, value: f64, expected: &'static str| SimError::Plan {
            field: field.to_owned(),
            value: value.to_string(),
            expected,
        };
        let positive = [
            ("soak_s", self.soak_s),
            ("initial_soak_s", self.initial_soak_s),
            ("dwell_s", self.dwell_s),
            ("accel_dps2", self.accel_dps2),
            ("sample_rate_hz", self.sample_rate_hz),
            ("thermostat_period_s", self.thermostat_period_s),
            ("chamber.time_constant_s", self.chamber.time_constant_s),
        ];
        for (field, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(field, v, "a finite positive number"));
            }
        }
        let non_negative = [
            ("encoder_noise_dps", self.encoder_noise_dps),
            ("thermostat_tail_s", self.thermostat_tail_s),
            (
                "chamber.control_offset_max_c",
                self.chamber.control_offset_max_c,
            ),
            ("chamber.sensor_noise_c", self.chamber.sensor_noise_c),
        ];
        for (field, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(field, v, "a finite number ≥ 0"));
            }
        }
        if let Some((field, v)) = self.instruments.invalid_field() {
            return Err(bad(field, v, "a finite half-width ≥ 0"));
        }
        if !self.chamber.ambient_c.is_finite() {
            return Err(bad(
                "chamber.ambient_c",
                self.chamber.ambient_c,
                "a finite number",
            ));
        }
        if self.sample_rate_hz > 10_000.0 {
            return Err(bad(
                "sample_rate_hz",
                self.sample_rate_hz,
                "at most 10000 Hz",
            ));
        }
        if self.setpoints_c.is_empty() {
            return Err(SimError::Plan {
                field: "setpoints_c".to_owned(),
                value: "[]".to_owned(),
                expected: "at least one set point",
            });
        }
        for (i, &t) in self.setpoints_c.iter().enumerate() {
            if !(-100.0..=150.0).contains(&t) {
                return Err(bad(
                    &format!("setpoints_c[{i}]"),
                    t,
                    "a temperature in −100…150 °C",
                ));
            }
        }
        for run in self.runs() {
            if run.rates_dps.is_empty() {
                return Err(SimError::Plan {
                    field: format!("{}.rates_dps", run.name),
                    value: "[]".to_owned(),
                    expected: "at least one rate",
                });
            }
            for (i, &w) in run.rates_dps.iter().enumerate() {
                if !(w.is_finite() && w.abs() <= 1000.0) {
                    let field = format!("{}.rates_dps[{i}]", run.name);
                    return Err(bad(&field, w, "a rate within ±1000 deg/s"));
                }
            }
            if !(run.clock_start_s.is_finite() && run.clock_start_s >= 0.0) {
                let field = format!("{}.clock_start_s", run.name);
                return Err(bad(&field, run.clock_start_s, "a finite time ≥ 0"));
            }
        }
        if self.modelling.name == self.verification.name || self.modelling.name.is_empty() {
            return Err(SimError::Plan {
                field: "verification.name".to_owned(),
                value: self.verification.name.clone(),
                expected: "a non-empty name different from the modelling run's",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweep_order_starts_at_zero_and_alternates_signs_by_growing_magnitude() {
        assert_eq!(
            sweep_order(&[60.0, 0.0, 10.0]),
            vec![0.0, 10.0, -10.0, 60.0, -60.0]
        );
        assert_eq!(sweep_order(&[5.0, 1.0]), vec![1.0, -1.0, 5.0, -5.0]);
    }

    #[test]
    fn the_paper_plan_has_nine_set_points_fifteen_and_eighteen_rates() {
        let p = ExperimentPlan::paper();
        assert_eq!(p.setpoints_c.len(), 9);
        assert_eq!(p.setpoints_c.first(), Some(&-30.0));
        assert_eq!(p.setpoints_c.last(), Some(&50.0));
        assert_eq!(p.modelling.rates_dps.len(), 15);
        assert_eq!(p.verification.rates_dps.len(), 18);
        assert!(p.check().is_ok());
    }

    #[test]
    fn rejects_a_zero_sample_rate_naming_the_field() {
        let err = ExperimentPlan::paper()
            .with_sample_rate_hz(0.0)
            .check()
            .unwrap_err();
        assert!(err.to_string().contains("sample_rate_hz"), "{err}");
    }
}
