//! `fogcal simulate --out DIR [--seed N] [--gyro default|alt|rough] [--rate-hz F]
//! [--ref-rate-rel R] [--ref-rate-dps A] [--temp-error-c T] [--voltage-error-v V] [--force]`.

use std::path::PathBuf;

use anyhow::Context;
use fogcal::fsio::Overwrite;
use fogcal::sim::{self, ExperimentPlan, GyroModel, InstrumentErrors};

/// Which simulated gyro to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum GyroPreset {
    /// kg = 2.104e-3 rad per deg/s: Δω ≈ ±19.5 deg/s at ±300 deg/s, as in the paper.
    Default,
    /// kg = 1.8e-3 rad per deg/s, stronger temperature coefficients, twice the noise.
    #[value(alias = "alternate")]
    Alt,
    /// The default gyro with rough electronics: soft output saturation at 3 V and a
    /// 2 mV bias step at 15 °C.
    Rough,
}

/// Arguments of `fogcal simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Directory to write the session into (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Seed of the noise generator; the same seed gives the same files.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// The simulated gyro.
    #[arg(long, value_enum, default_value_t = GyroPreset::Default)]
    pub gyro: GyroPreset,
    /// Turntable log sample rate, Hz.
    #[arg(long, value_name = "HZ", default_value_t = 20.0)]
    pub rate_hz: f64,
    /// Rate table reference error, relative part: drawn once per session, uniformly
    /// within ± this fraction of the rate.
    #[arg(long, value_name = "FRACTION", default_value_t = 0.0)]
    pub ref_rate_rel: f64,
    /// Rate table reference error, absolute part: drawn uniformly within ± deg/s.
    #[arg(long, value_name = "DPS", default_value_t = 0.0)]
    pub ref_rate_dps: f64,
    /// Temperature sensor error (gyro and chamber): drawn uniformly within ± °C.
    #[arg(long, value_name = "C", default_value_t = 0.0)]
    pub temp_error_c: f64,
    /// Voltage measurement error: drawn uniformly within ± V.
    #[arg(long, value_name = "V", default_value_t = 0.0)]
    pub voltage_error_v: f64,
    /// Replace existing files in DIR.
    #[arg(long)]
    pub force: bool,
}

/// Simulate the paper's session and write it; print what was written.
pub fn run(args: SimulateArgs) -> anyhow::Result<()> {
    let gyro = match args.gyro {
        GyroPreset::Default => GyroModel::default(),
        GyroPreset::Alt => GyroModel::alternate(),
        GyroPreset::Rough => GyroModel::rough(),
    };
    let mut plan = ExperimentPlan::paper().with_sample_rate_hz(args.rate_hz);
    plan.instruments = InstrumentErrors {
        reference_rate_relative: args.ref_rate_rel,
        reference_rate_dps: args.ref_rate_dps,
        temperature_c: args.temp_error_c,
        voltage_v: args.voltage_error_v,
    };
    let session = sim::simulate(&gyro, &plan, args.seed)?;
    let paths = session
        .write_dir(&args.out, Overwrite::from_force(args.force))
        .with_context(|| format!("simulate --out {}", args.out.display()))?;
    let f = &session.truth.factory;
    println!(
        "simulated gyro '{}' (seed {}): data sheet K0 = {:.6} mV/(deg/s), u0 = {:.6} mV",
        gyro.name,
        args.seed,
        f.k0_v_per_dps * 1e3,
        f.u0_v * 1e3
    );
    for run in &session.truth.runs {
        let (lo, hi) = run
            .plateaus
            .iter()
            .map(|p| p.rate_error_dps)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), e| {
                (lo.min(e), hi.max(e))
            });
        println!(
            "{}: {} plateaus at {} set points, {} turntable rows, {} thermostat rows; \
             true Δω of the data sheet calibration {:.2} … {:.2} deg/s",
            run.name,
            run.plateaus.len(),
            run.setpoints.len(),
            run.turntable_rows,
            run.thermostat_rows,
            lo,
            hi
        );
    }
    for p in paths {
        println!("wrote {}", p.display());
    }
    Ok(())
}
