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

#[test]
fn the_reports_budget_adds_up_by_the_gum_rules() {
    use fogcal::uncertainty::coverage_factor;
    let u = crate::report_html::fitted()
        .outcome
        .report
        .uncertainty
        .clone()
        .unwrap();
    let stated: Vec<_> = u
        .budget
        .iter()
        .filter_map(|r| r.contribution_dps.map(|c| (c, r)))
        .collect();
    let uc = stated.iter().map(|(c, _)| c * c).sum::<f64>().sqrt();
    assert!((uc - u.combined_dps).abs() < 1e-12 * uc);
    for (c, r) in &stated {
        let x = r.standard_uncertainty_dps.unwrap();
        assert!(
            (c - x * r.sensitivity).abs() <= 1e-12 * c.max(1e-300),
            "{}",
            r.component
        );
    }
    // Welch–Satterthwaite by hand over the rows with finite dof.
    let denom: f64 = stated
        .iter()
        .filter_map(|(c, r)| r.dof.map(|nu| c.powi(4) / nu))
        .sum();
    let nu = uc.powi(4) / denom;
    assert!((nu - u.effective_dof.unwrap()).abs() < 1e-9 * nu);
    let k = coverage_factor(0.95, Some(nu));
    assert_eq!(u.coverage_factor, k);
    assert!((u.expanded_dps - k * uc).abs() < 1e-12);
    // The sample report states no type-B input: every such row says so.
    assert_eq!(u.not_stated.len(), 4);
    let unstated = u
        .budget
        .iter()
        .filter(|r| r.contribution_dps.is_none())
        .count();
    assert_eq!(
        unstated, 6,
        "two rows each for temperature and voltage, two for the table"
    );
}
