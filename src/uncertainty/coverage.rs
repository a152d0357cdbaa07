//! The coverage study: is U honest? A simulated gyro is calibrated (modelling and
//! verification runs of one seed, with the instrument errors the type-B rows
//! describe drawn from their specifications); its budget then judges a *fresh*
//! verification run of the same gyro with a new seed (new noise, new plateau offsets,
//! new instrument errors), which the budget never saw. A fresh point is covered when
//! its true error, the commanded rate minus ω̂, lies within ±U at its own (u, T, N).
//! For k ≈ 2 (p = 95 %) the covered fraction should be near 95 %, pooled and in every
//! rate band and set point; a budget too small or too large shows here.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::import::TurntableSample;
use crate::model_file::CalibrationModel;
use crate::points::{CalibrationPoint, PlateauOptions};
use crate::progress::CancelToken;
use crate::session::{ImportedRun, RunContent, RunKind, Session, Settings, detect};
use crate::sim::{ExperimentPlan, GyroModel, InstrumentErrors, SimError, SimulatedRun, simulate};

use super::UncertaintySettings;

/// Added to a calibration's seed to give its fresh run's seed.
pub const FRESH_SEED_OFFSET: u64 = 1_000_003;

/// Covered and total counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Fresh points whose true error lies within ±U.
    pub covered: u64,
    /// Fresh points judged.
    pub total: u64,
}

impl Tally {
    fn add(&mut self, covered: bool) {
        self.total += 1;
        self.covered += u64::from(covered);
    }

    /// The covered fraction (NaN for none).
    pub fn fraction(&self) -> f64 {
        self.covered as f64 / self.total as f64
    }
}

/// What the study found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Coverage {
    /// Every fresh point.
    pub pooled: Tally,
    /// Per rate band (of the budget's settings).
    pub by_band: BTreeMap<usize, Tally>,
    /// Per chamber set point, °C (rounded to an integer).
    pub by_setpoint: BTreeMap<i64, Tally>,
    /// Per gyro name.
    pub by_gyro: BTreeMap<String, Tally>,
    /// Fresh points with no U (outside the calibrated range or band).
    pub without_u: u64,
    /// Sum of U over the judged points, deg/s (for the mean).
    pub sum_u_dps: f64,
    /// Sum of |error| over the judged points, deg/s.
    pub sum_abs_error_dps: f64,
}

/// Why the study could not run.
#[derive(Debug, thiserror::Error)]
pub enum CoverageError {
    /// The simulation failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// Calibrating a simulated session failed.
    #[error("gyro '{gyro}', seed {seed}: {message}")]
    Calibration {
        /// The gyro.
        gyro: String,
        /// The seed.
        seed: u64,
        /// Why.
        message: String,
    },
}

/// The plateau points of a simulated run, read from the gyro's temperature sensor,
/// as the importer and plateau detector would make them from its logs.
pub fn run_points(run: &SimulatedRun) -> Vec<CalibrationPoint> {
    let samples: Vec<TurntableSample> = run
        .turntable_rows()
        .map(|r| TurntableSample {
            time_s: r.time_s,
            command_dps: Some(r.rate_cmd_dps),
            rate_dps: r.rate_dps,
            voltage_v: r.voltage_v,
            temp_c: r.temp_gyro_c,
        })
        .collect();
    // The default options are valid (`PlateauOptions::check` of its own defaults).
    match PlateauOptions::default().check() {
        Ok(params) => detect(&samples, params).points,
        Err(_) => Vec::new(),
    }
}

fn as_run(name: &str, points: Vec<CalibrationPoint>) -> Arc<ImportedRun> {
    Arc::new(ImportedRun {
        name: name.into(),
        content: RunContent::Points {
            points,
            temperature: None,
        },
        files: Vec::new(),
        warnings: Vec::new(),
    })
}

/// Calibrate `gyro` on the session of `seed` under `plan` with `settings` (through
/// the session core, as `fogcal run` does): the model with its budget.
pub fn calibrate(
    gyro: &GyroModel,
    plan: &ExperimentPlan,
    seed: u64,
    settings: &Settings,
) -> Result<CalibrationModel, CoverageError> {
    let sim = simulate(gyro, plan, seed)?;
    let mut session = Session::new(settings.clone());
    session.set_run(
        RunKind::Modelling,
        Some(as_run("modelling", run_points(&sim.modelling))),
    );
    session.set_run(
        RunKind::Verification,
        Some(as_run("verification", run_points(&sim.verification))),
    );
    let outcome = session
        .compute(&mut |_| {}, &CancelToken::new())
        .map_err(|message| CoverageError::Calibration {
            gyro: gyro.name.clone(),
            seed,
            message,
        })?;
    Ok(outcome.model.clone())
}

/// The budget settings stating exactly the specifications `instruments` draws from.
pub fn stated(instruments: &InstrumentErrors, base: &UncertaintySettings) -> UncertaintySettings {
    UncertaintySettings {
        reference_rate_relative: Some(instruments.reference_rate_relative),
        reference_rate_dps: Some(instruments.reference_rate_dps),
        temperature_c: Some(instruments.temperature_c),
        voltage_v: Some(instruments.voltage_v),
        ..base.clone()
    }
}

/// Run the study: for every gyro and seed, calibrate on `seed` and judge the fresh
/// verification run of `seed + FRESH_SEED_OFFSET`; `settings.uncertainty` should
/// state the specifications of `plan.instruments` ([`stated`]).
pub fn study(
    gyros: &[GyroModel],
    seeds: &[u64],
    plan: &ExperimentPlan,
    settings: &Settings,
) -> Result<Coverage, CoverageError> {
    let mut c = Coverage::default();
    let bands = &settings.uncertainty;
    for gyro in gyros {
        for &seed in seeds {
            let model = calibrate(gyro, plan, seed, settings)?;
            let fresh = simulate(gyro, plan, seed + FRESH_SEED_OFFSET)?;
            for p in run_points(&fresh.verification) {
                let Some(true_rate) = p.command_dps else {
                    continue;
                };
                let u = if model.is_extrapolation(p.voltage_v, p.temperature_c) {
                    None
                } else {
                    model.expanded_uncertainty_dps(p.voltage_v, p.temperature_c, p.samples)
                };
                let Some(u) = u else {
                    c.without_u += 1;
                    continue;
                };
                let err = true_rate - model.rate_est_dps(p.voltage_v, p.temperature_c);
                let covered = err.abs() <= u;
                let setpoint = plan
                    .setpoints_c
                    .iter()
                    .copied()
                    .min_by(|a, b| {
                        (a - p.temperature_c)
                            .abs()
                            .total_cmp(&(b - p.temperature_c).abs())
                    })
                    .unwrap_or(p.temperature_c);
                c.pooled.add(covered);
                c.by_band
                    .entry(bands.band_of(true_rate))
                    .or_default()
                    .add(covered);
                c.by_setpoint
                    .entry(setpoint.round() as i64)
                    .or_default()
                    .add(covered);
                c.by_gyro.entry(gyro.name.clone()).or_default().add(covered);
                c.sum_u_dps += u;
                c.sum_abs_error_dps += err.abs();
            }
        }
    }
    Ok(c)
}
