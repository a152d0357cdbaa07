//! `fogcal points` recovers every plateau of a simulated session: the planned count,
//! the commanded rates exactly, the measured-rate means to 1e-3 deg/s and the mean
//! voltages within the noise a mean of n samples allows, against the simulator's truth.

use assert_cmd::cargo::cargo_bin_cmd;
use fogcal::import::{ImportSettings, LogSource};
use fogcal::points::{CalibrationPoint, ExtractInput, PlateauParams, extract_points};
use fogcal::progress::CancelToken;
use fogcal::sim::{
    ExperimentPlan, GyroModel, PlateauTruth, RunTruth, SessionTruth, simulate,
    write_thermostat_log, write_turntable_log,
};

/// Check `points` against the truth of `run`, one point per true plateau in time order.
fn assert_recovers(points: &[CalibrationPoint], run: &RunTruth, plan: &ExperimentPlan) {
    let planned = plan.setpoints_c.len()
        * if run.name == "modelling" {
            plan.modelling.rates_dps.len()
        } else {
            plan.verification.rates_dps.len()
        };
    assert_eq!(run.plateaus.len(), planned);
    assert_eq!(points.len(), planned, "{}: plateau count", run.name);
    for (p, t) in points.iter().zip(&run.plateaus) {
        let at = format!(
            "{} plateau {} deg/s at {} °C (t = {} s)",
            run.name, t.rate_cmd_dps, t.setpoint_c, t.t_start_s
        );
        assert_eq!(p.command_dps, Some(t.rate_cmd_dps), "{at}");
        assert!(
            p.t_start_s >= t.t_start_s && p.t_end_s < t.t_end_s,
            "{at}: {p:?}"
        );
        assert!(
            (p.rate_dps - t.rate_cmd_dps).abs() < 1e-3,
            "{at}: rate {}",
            p.rate_dps
        );
        assert_voltage(p, t, &at);
        // The sensor reads in 0.0625 °C steps with noise around the true gyro temperature.
        assert!(
            (p.temperature_c - t.temp_gyro_c).abs() < 0.1,
            "{at}: T {} vs {}",
            p.temperature_c,
            t.temp_gyro_c
        );
        assert!(p.temp_stable, "{at}: {p:?}");
    }
}

/// The mean voltage is within 5 standard errors of the truth's noise-free mean (which
/// includes the plateau's repeatability offset), and the spread is the white noise.
fn assert_voltage(p: &CalibrationPoint, t: &PlateauTruth, at: &str) {
    let sem = t.noise_sigma_v / (p.samples as f64).sqrt();
    assert!(
        (p.voltage_v - t.voltage_v).abs() <= 5.0 * sem,
        "{at}: u {} vs {} (5σ/√n = {})",
        p.voltage_v,
        t.voltage_v,
        5.0 * sem
    );
    // The sample deviation of n ≈ 140 normal draws is within ±25 % of σ far beyond 5σ.
    assert!(
        (p.voltage_std_v / t.noise_sigma_v - 1.0).abs() < 0.25,
        "{at}: std {}",
        p.voltage_std_v
    );
    // A point covers the hold minus the settle time.
    assert!(
        p.samples + 21 >= t.samples && p.samples < t.samples,
        "{at}: {} of {}",
        p.samples,
        t.samples
    );
}

#[test]
fn recovers_every_plateau_of_both_simulated_runs() {
    let (gyro, plan) = (GyroModel::default(), ExperimentPlan::paper());
    let session = simulate(&gyro, &plan, 7).unwrap();
    for (run, truth) in session.runs().into_iter().zip(&session.truth.runs) {
        let mut turntable = Vec::new();
        write_turntable_log(&mut turntable, run.turntable_rows()).unwrap();
        let mut thermostat = Vec::new();
        write_thermostat_log(&mut thermostat, run.thermostat_rows()).unwrap();
        let turntable = LogSource::bytes(truth.turntable_file.clone(), turntable);
        let thermostat = LogSource::bytes(truth.thermostat_file.clone(), thermostat);
        let x = extract_points(
            &ExtractInput {
                turntable: &turntable,
                thermostat: Some(&thermostat),
                settings: &ImportSettings::default(),
            },
            PlateauParams::default(),
            &mut |_| {},
            &CancelToken::new(),
        )
        .unwrap();
        assert_eq!(x.summary.import.rows, truth.turntable_rows);
        assert_eq!(x.summary.rejected_short, 0);
        assert_recovers(&x.points, truth, &plan);
    }
}

#[test]
fn fogcal_simulate_then_fogcal_points_recovers_the_modelling_run() {
    let dir = tempfile::tempdir().unwrap();
    cargo_bin_cmd!("fogcal")
        .args(["simulate", "--seed", "11", "--out"])
        .arg(dir.path())
        .assert()
        .success();
    let truth =
        SessionTruth::from_json(&std::fs::read_to_string(dir.path().join("truth.json")).unwrap())
            .unwrap();
    let run = truth.run("modelling").unwrap();
    let out = dir.path().join("points.csv");
    cargo_bin_cmd!("fogcal")
        .arg("points")
        .arg("--turntable")
        .arg(dir.path().join(&run.turntable_file))
        .arg("--thermostat")
        .arg(dir.path().join(&run.thermostat_file))
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let points = fogcal::points::table::read_points_file(&out).unwrap();
    assert_recovers(&points, run, &truth.plan);
}
