//! `fogcal apply` on hand-made points files and turntable logs of a simulated gyro:
//! estimates bit for bit, extrapolation warnings, and what it refuses to do.

use crate::model_support;

use std::fs;
use std::path::Path;

use assert_cmd::cargo::cargo_bin_cmd;
use fogcal::model_file::{CalibrationModel, InputMode, Target};
use predicates::prelude::PredicateBooleanExt;
use predicates::str::contains;

fn apply(dir: &Path, args: &[&str]) -> assert_cmd::assert::Assert {
    cargo_bin_cmd!("fogcal")
        .current_dir(dir)
        .arg("apply")
        .args(args)
        .assert()
}

/// A model file of the simulated gyro in `dir`, and the model.
fn model_in(dir: &Path) -> CalibrationModel {
    let model = model_support::trained(Target::Error, InputMode::Scaled);
    model_support::save(&model, dir, "model.json");
    model
}

/// A points file: 7 points at rates between the training rates (−125, −75, … 175
/// deg/s) at 0 °C, and one at 45 °C, outside the modelling range.
fn points_text() -> String {
    let mut s = String::from(
        "# made by a test\ntemperature_c,rate_dps,voltage_v,voltage_std_v,samples,t_start_s,t_end_s,set\n",
    );
    let mut row = |w: f64, t: f64, k: usize| {
        let u = model_support::voltage_v(w, t);
        s.push_str(&format!(
            "{t},{w},{u},0.001,100,{},{},verification\n",
            10 * k,
            10 * k + 5
        ));
    };
    for (k, i) in (-3..=3).enumerate() {
        row(25.0 + 50.0 * f64::from(i), 0.0, k);
    }
    row(100.0, 45.0, 7);
    s
}

const POINTS_ARGS: [&str; 6] = [
    "--model",
    "model.json",
    "--input",
    "points.csv",
    "--out",
    "out.csv",
];

#[test]
fn compensates_points_between_the_training_rates_and_warns_about_the_hot_one() {
    let dir = tempfile::tempdir().unwrap();
    let model = model_in(dir.path());
    fs::write(dir.path().join("points.csv"), points_text()).unwrap();
    apply(dir.path(), &POINTS_ARGS)
        .success()
        .stderr(contains("1 of 8 rows lie outside the modelling range"));

    let mut csv = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(dir.path().join("out.csv"))
        .unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(str::to_owned).collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 8);
    for r in &rows {
        let num = |name: &str| r[col(name)].parse::<f64>().unwrap();
        let (w, u, t) = (num("rate_dps"), num("voltage_v"), num("temperature_c"));
        let e = model.estimate(u, t);
        assert_eq!(num("rate_est_dps").to_bits(), e.rate_est_dps.to_bits());
        assert_eq!(num("residual_dps"), w - e.rate_est_dps);
        assert_eq!(&r[col("set")], "verification");
        if t == 0.0 {
            // Inside the range, compensation leaves far less than the nominal error
            // (up to 17 deg/s at ±300 deg/s for this gyro).
            let nominal_err = (w - num("omega_c_dps")).abs();
            let residual = num("residual_dps").abs();
            assert!(
                residual < 0.1 * nominal_err.max(1.0),
                "rate {w}: residual {residual}"
            );
        }
    }
}

/// A turntable log of the simulated gyro: 100 Hz, rate steps of 40 deg/s from −280 to
/// 280 held 0.5 s each at 15 °C, then one second at 45 °C.
fn log_text() -> String {
    let mut s = String::from("time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]\n");
    let mut t = 0.0;
    let mut rows = |w: f64, temp: f64, n: usize| {
        for _ in 0..n {
            let u = model_support::voltage_v(w, temp);
            s.push_str(&format!("{t:.2},{w},{w},{u},{temp}\n"));
            t += 0.01;
        }
    };
    for step in -7..=7 {
        rows(40.0 * f64::from(step), 15.0, 50);
    }
    rows(100.0, 45.0, 100);
    s
}

#[test]
fn compensates_every_row_of_a_turntable_log_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let model = model_in(dir.path());
    fs::write(dir.path().join("log.csv"), log_text()).unwrap();
    apply(
        dir.path(),
        &[
            "--model",
            "model.json",
            "--input",
            "log.csv",
            "--out",
            "applied.csv",
        ],
    )
    .success()
    .stderr(contains("100 of 850 rows lie outside"));
    let mut csv = csv::Reader::from_path(dir.path().join("applied.csv")).unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(str::to_owned).collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 850);
    for r in &rows {
        let num = |name: &str| r[col(name)].parse::<f64>().unwrap();
        let (w, u) = (num("rate_dps"), num("voltage_v"));
        let t = num(&header[4]);
        let e = model.estimate(u, t);
        assert_eq!(num("omega_c_dps").to_bits(), e.omega_c_dps.to_bits());
        assert_eq!(
            num("delta_omega_est_dps").to_bits(),
            e.delta_omega_est_dps.to_bits()
        );
        assert_eq!(num("rate_est_dps").to_bits(), e.rate_est_dps.to_bits());
        assert_eq!(num("residual_dps"), w - e.rate_est_dps);
    }
}

#[test]
fn does_not_replace_an_existing_output_without_force() {
    let dir = tempfile::tempdir().unwrap();
    model_in(dir.path());
    fs::write(dir.path().join("points.csv"), points_text()).unwrap();
    fs::write(dir.path().join("out.csv"), "precious").unwrap();
    apply(dir.path(), &POINTS_ARGS)
        .failure()
        .stderr(contains("--force"));
    assert_eq!(
        fs::read_to_string(dir.path().join("out.csv")).unwrap(),
        "precious"
    );
    apply(dir.path(), &[&POINTS_ARGS[..], &["--force"]].concat()).success();
    assert!(
        fs::read_to_string(dir.path().join("out.csv"))
            .unwrap()
            .contains("rate_est_dps")
    );
}

#[test]
fn a_broken_model_file_is_a_clear_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("points.csv"), points_text()).unwrap();
    fs::write(
        dir.path().join("model.json"),
        r#"{"format": "fogcal-model", "schema_version": 7}"#,
    )
    .unwrap();
    apply(dir.path(), &POINTS_ARGS)
        .failure()
        .stderr(contains("model.json").and(contains("schema_version = 7")));
    fs::write(dir.path().join("model.json"), "{\"format\": \"fogcal-mo").unwrap();
    apply(dir.path(), &POINTS_ARGS)
        .failure()
        .stderr(contains("truncated"));
    assert!(!dir.path().join("out.csv").exists());
}

#[test]
fn a_bad_cell_names_its_line_and_column_and_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    model_in(dir.path());
    let text = points_text().replacen("0,-125,", "0,-125,x", 1);
    fs::write(dir.path().join("points.csv"), text).unwrap();
    apply(dir.path(), &POINTS_ARGS)
        .failure()
        .stderr(contains("points.csv:3, column 'voltage_v'"));
    assert_eq!(
        fs::read_dir(dir.path()).unwrap().count(),
        2,
        "no output, no temporary"
    );
}

/// The model of [`model_in`], recorded as learned on the gyro sensor column
/// `T_gyro [°C]` (as `fit` records it from raw logs).
fn gyro_model_in(dir: &Path) {
    model_in(dir);
    let path = dir.join("model.json");
    let mut json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
    json["provenance"]["temperature"] =
        serde_json::json!({"source": "gyro", "column": "T_gyro [°C]"});
    fs::write(&path, serde_json::to_string_pretty(&json).unwrap()).unwrap();
}

#[test]
fn a_gyro_model_reads_a_log_whose_sensor_column_has_another_name() {
    let dir = tempfile::tempdir().unwrap();
    gyro_model_in(dir.path());
    fs::write(dir.path().join("log.csv"), log_text()).unwrap();
    let renamed = log_text().replacen("T_gyro [°C]", "gyro_temp_c", 1);
    fs::write(dir.path().join("renamed.csv"), renamed).unwrap();
    for (input, out) in [("log.csv", "a.csv"), ("renamed.csv", "b.csv")] {
        let args = ["--model", "model.json", "--input", input, "--out", out];
        apply(dir.path(), &args).success();
    }
    let body = |name: &str| {
        let text = fs::read_to_string(dir.path().join(name)).unwrap();
        text.lines().skip(1).collect::<Vec<_>>().join("\n")
    };
    assert_eq!(body("a.csv"), body("b.csv"));
    assert_eq!(body("a.csv").lines().count(), 850);
}

#[test]
fn a_gyro_model_on_a_log_without_a_sensor_column_names_the_fix_not_a_flag_never_given() {
    let dir = tempfile::tempdir().unwrap();
    gyro_model_in(dir.path());
    let text = log_text().replacen("T_gyro [°C]", "note", 1);
    fs::write(dir.path().join("log.csv"), text).unwrap();
    apply(
        dir.path(),
        &[
            "--model",
            "model.json",
            "--input",
            "log.csv",
            "--out",
            "o.csv",
        ],
    )
    .failure()
    .stderr(
        contains(
            "log.csv:1: the model learned on the gyro temperature ('T_gyro [°C]'), but no \
             column of this log is the gyro temperature",
        )
        .and(contains("name it with --temp-col"))
        .and(contains("given").not())
        .and(contains("--temp-source").not()),
    );
    assert!(!dir.path().join("o.csv").exists());
}
