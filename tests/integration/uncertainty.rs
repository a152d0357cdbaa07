//! The uncertainty budget judged on fresh simulated sessions it never saw (the small
//! version of `examples/coverage.rs`), and its interfaces in report.json.

use fogcal::session::Settings;
use fogcal::sim::{ExperimentPlan, GyroModel, InstrumentErrors};
use fogcal::uncertainty::coverage::{Coverage, stated, study};

const INSTRUMENTS: InstrumentErrors = InstrumentErrors {
    reference_rate_relative: 1e-4,
    reference_rate_dps: 0.005,
    temperature_c: 0.3,
    voltage_v: 50e-6,
};

fn run(state_specs: bool, seeds: u64) -> Coverage {
    let mut plan = ExperimentPlan::paper();
    plan.instruments = INSTRUMENTS;
    let mut settings = Settings::default();
    if state_specs {
        settings.uncertainty = stated(&INSTRUMENTS, &settings.uncertainty);
    }
    let gyros = [
        GyroModel::default(),
        GyroModel::alternate(),
        GyroModel::rough(),
    ];
    let seeds: Vec<u64> = (1..=seeds).collect();
    study(&gyros, &seeds, &plan, &settings).unwrap()
}

#[test]
fn expanded_uncertainty_covers_about_95_percent_of_fresh_errors_pooled_and_in_every_band_and_set_point()
 {
    let c = run(true, 6);
    let pooled = c.pooled.fraction();
    assert!(c.pooled.total > 2000, "{:?}", c.pooled);
    assert!((0.93..=0.98).contains(&pooled), "pooled coverage {pooled}");
    for (band, t) in &c.by_band {
        assert!(t.fraction() >= 0.90, "band {band}: {t:?}");
    }
    for (setpoint, t) in &c.by_setpoint {
        assert!(t.fraction() >= 0.90, "{setpoint} °C: {t:?}");
    }
}

#[test]
fn leaving_the_instrument_specifications_unstated_loses_coverage_of_the_errors_they_cause() {
    let with = run(true, 3);
    let without = run(false, 3);
    assert_eq!(with.pooled.total, without.pooled.total);
    assert!(
        without.pooled.covered < with.pooled.covered,
        "stated {:?}, not stated {:?}",
        with.pooled,
        without.pooled
    );
    // The table's relative error grows with the rate: the fast band loses most.
    let fast = |c: &Coverage| c.by_band[&2].fraction();
    assert!(
        fast(&without) < fast(&with) - 0.02,
        "{} vs {}",
        fast(&without),
        fast(&with)
    );
}
