//! The coverage study of the uncertainty budget (see `fogcal::uncertainty::coverage`):
//! `cargo run --release --example coverage [SEEDS]` (default 20 seeds per gyro).
//!
//! Three simulated gyros (default, alt, rough), each calibrated on SEEDS sessions with
//! instrument errors drawn from the stated specifications, each budget judged on a
//! fresh session of the same gyro. Prints the covered fraction of ±U pooled, per
//! gyro, per rate band and per set point.

use fogcal::session::Settings;
use fogcal::sim::{ExperimentPlan, GyroModel, InstrumentErrors};
use fogcal::uncertainty::coverage::{Tally, stated, study};

/// The specifications of the study's instruments.
const INSTRUMENTS: InstrumentErrors = InstrumentErrors {
    reference_rate_relative: 1e-4,
    reference_rate_dps: 0.005,
    temperature_c: 0.3,
    voltage_v: 50e-6,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: u64 = match std::env::args().nth(1) {
        Some(a) => a.parse()?,
        None => 20,
    };
    let mut plan = ExperimentPlan::paper();
    plan.instruments = INSTRUMENTS;
    let mut settings = Settings::default();
    settings.uncertainty = stated(&INSTRUMENTS, &settings.uncertainty);
    let gyros = [
        GyroModel::default(),
        GyroModel::alternate(),
        GyroModel::rough(),
    ];
    let seeds: Vec<u64> = (1..=n).collect();
    let c = study(&gyros, &seeds, &plan, &settings)?;
    let row = |name: &str, t: &Tally| {
        println!(
            "| {name} | {} | {} | {:.1} % |",
            t.total,
            t.covered,
            100.0 * t.fraction()
        );
    };
    println!(
        "{} seeds × {} gyros; fresh points without U: {}",
        n,
        gyros.len(),
        c.without_u
    );
    println!(
        "mean U {:.4} deg/s, mean |error| {:.4} deg/s\n",
        c.sum_u_dps / c.pooled.total as f64,
        c.sum_abs_error_dps / c.pooled.total as f64
    );
    println!("| group | points | within ±U | coverage |\n|---|---:|---:|---:|");
    row("pooled", &c.pooled);
    for (g, t) in &c.by_gyro {
        row(&format!("gyro {g}"), t);
    }
    for (b, t) in &c.by_band {
        row(&settings.uncertainty.band_label(*b), t);
    }
    for (s, t) in &c.by_setpoint {
        row(&format!("{s} °C"), t);
    }
    Ok(())
}
