//! A physically grounded simulator of the paper's rate-table-in-thermal-chamber
//! experiment (Zhang et al., Sensors 2015, sections 2 and 4.2).
//!
//! A [`GyroModel`] (paper Eq. 1 with temperature-dependent u0, kd, kg) sits on a rate
//! table inside a thermal chamber. An [`ExperimentPlan`] steps the chamber through its
//! set points; after each soak the table sweeps the run's rates. [`simulate`] lays out
//! a modelling run and a separately acquired verification run and works out their
//! truth; the logs' rows are generated lazily ([`SimulatedRun::turntable_rows`],
//! [`SimulatedRun::thermostat_rows`]) and [`Session::write_dir`] streams them to CSV.
//!
//! The same gyro, plan and seed always give the same bytes.

mod gyro;
mod instruments;
mod plan;
mod run;
mod thermal;
mod truth;
mod write;

use std::io;
use std::path::PathBuf;

pub use gyro::{
    BiasDrift, BiasStep, FACTORY_RANGE_DPS, FactoryCalibration, GyroModel, GyroThermal,
    REFERENCE_TEMP_C, RelativeDrift, SoftSaturation,
};
pub use instruments::{DrawnErrors, InstrumentErrors};
pub use plan::{ChamberModel, ExperimentPlan, RunPlan, sweep_order};
pub use run::{SimulatedRun, ThermostatRow, ThermostatRows, TurntableRow, TurntableRows};
pub use truth::{
    PlateauTruth, RunTruth, SessionTruth, SetpointTruth, TRUTH_FORMAT, log_file_names,
};
pub use write::{
    THERMOSTAT_HEADER, TRUTH_FILE, TURNTABLE_HEADER, write_thermostat_log, write_turntable_log,
};

use crate::fsio::WriteError;

/// Why a session could not be simulated or written.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A field of the experiment plan is out of range.
    #[error("experiment plan: {field} = {value}: expected {expected}")]
    Plan {
        /// The offending field, e.g. `sample_rate_hz` or `modelling.rates_dps[3]`.
        field: String,
        /// Its value.
        value: String,
        /// What it must be.
        expected: &'static str,
    },
    /// Parameters of the gyro model are out of range.
    #[error("gyro model '{name}': {}", problems.join("; "))]
    Gyro {
        /// The model's name.
        name: String,
        /// One message per offending field.
        problems: Vec<String>,
    },
    /// The output directory could not be created.
    #[error("{}: cannot create directory: {source}", path.display())]
    CreateDir {
        /// The directory.
        path: PathBuf,
        /// The underlying error.
        source: io::Error,
    },
    /// The truth could not be serialised (a non-finite number in it).
    #[error("cannot write truth.json: {0}")]
    Truth(serde_json::Error),
    /// A file could not be written, or exists and may not be replaced.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// A simulated calibration session: the truth and the two runs' logs.
#[derive(Clone, Debug)]
pub struct Session {
    /// Everything `truth.json` holds.
    pub truth: SessionTruth,
    /// The run whose plateaus train the model.
    pub modelling: SimulatedRun,
    /// The separately acquired run that tests it.
    pub verification: SimulatedRun,
}

impl Session {
    /// Modelling run, then verification run.
    pub fn runs(&self) -> [&SimulatedRun; 2] {
        [&self.modelling, &self.verification]
    }
}

/// Simulate `plan` with `gyro`; `seed` fixes every random draw (chamber control
/// offsets, plateau repeatability offsets, output, encoder and sensor noise), and each
/// run draws from its own streams, so the two runs are independent acquisitions.
pub fn simulate(gyro: &GyroModel, plan: &ExperimentPlan, seed: u64) -> Result<Session, SimError> {
    plan.check()?;
    let problems = gyro.problems();
    if !problems.is_empty() {
        return Err(SimError::Gyro {
            name: gyro.name.clone(),
            problems,
        });
    }
    let factory = gyro.factory_calibration();
    let modelling = SimulatedRun::new(gyro, plan, &plan.modelling, 0, seed);
    let verification = SimulatedRun::new(gyro, plan, &plan.verification, 1, seed);
    let mut runs = vec![
        truth::run_truth(&modelling, &factory),
        truth::run_truth(&verification, &factory),
    ];
    truth::add_oracle(&modelling, &mut runs[0]);
    truth::add_oracle(&verification, &mut runs[1]);
    Ok(Session {
        truth: SessionTruth {
            format: TRUTH_FORMAT.to_owned(),
            seed,
            gyro: gyro.clone(),
            factory,
            plan: plan.clone(),
            runs,
            instrument_errors: (!plan.instruments.is_none()).then(|| plan.instruments.draw(seed)),
        },
        modelling,
        verification,
    })
}

/// Exactly `n_rows` turntable rows for benchmarks: the plan's modelling run repeated
/// (each repetition with the next seed, and later on the clock by the run's length) until
/// `n_rows` rows have been produced. Time keeps increasing, with the soak gaps of a
/// real log.
pub fn benchmark_turntable_rows(
    gyro: &GyroModel,
    plan: &ExperimentPlan,
    seed: u64,
    n_rows: u64,
) -> Result<impl Iterator<Item = TurntableRow> + use<>, SimError> {
    let first = simulate(gyro, plan, seed)?;
    let spec = &first.modelling.spec;
    let span_s = spec.thermostat_time_s(spec.thermostat_rows) - spec.thermostat_time_s(0);
    let (gyro, plan) = (gyro.clone(), plan.clone());
    let rows = (0u64..).flat_map(move |cycle| {
        let run = SimulatedRun::new(&gyro, &plan, &plan.modelling, 0, seed.wrapping_add(cycle));
        let shift_s = cycle as f64 * span_s;
        run.turntable_rows().map(move |mut r| {
            r.time_s += shift_s;
            r
        })
    });
    Ok(rows.take(usize::try_from(n_rows).unwrap_or(usize::MAX)))
}
