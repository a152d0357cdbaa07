//! `fogcal fit`, `tune`, `apply` and `export` run as the real binary on the bundled
//! sample session's points.

use crate::common;

use std::fs;
use std::path::Path;

use assert_cmd::cargo::cargo_bin_cmd;
use fogcal::model_file::CalibrationModel;
use fogcal::points::table::read_points_file;
use predicates::prelude::*;
use serde_json::Value;

use common::SAMPLE;

fn fit(dir: &Path, extra: &[&str]) -> assert_cmd::assert::Assert {
    let (m, v) = (
        common::sample_points_file(dir, "modelling"),
        common::sample_points_file(dir, "verification"),
    );
    common::training_command("fit", &m, &v)
        .args(["--spread", "0.4", "--goal", "1e-3"])
        .arg("--out")
        .arg(dir.join("model.json"))
        .arg("--report")
        .arg(dir.join("report.json"))
        .args(extra)
        .assert()
}

#[test]
fn fit_prints_the_papers_table_and_writes_a_report_with_every_key() {
    let dir = tempfile::tempdir().unwrap();
    fit(dir.path(), &["--compare"])
        .success()
        .stdout(predicate::str::contains("before compensation"))
        .stdout(predicate::str::contains("reduction"))
        .stdout(predicate::str::contains("RBF, rate target"))
        .stdout(predicate::str::contains("polynomial"));
    let r: Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("report.json")).unwrap()).unwrap();
    for key in ["target", "inputs", "spread", "goal", "neurons", "train_mse"] {
        assert!(!r["model"][key].is_null(), "model.{key}");
    }
    assert_eq!(r["model"]["target"], "error");
    assert_eq!(r["model"]["inputs"], "scaled");
    assert_eq!(r["model"]["spread"], 0.4);
    for key in ["k0_v_per_dps", "u0_v"] {
        assert!(r["nominal"][key].is_f64(), "nominal.{key}");
    }
    for set in ["modelling", "verification"] {
        for when in ["before", "after"] {
            for key in ["max_dps", "min_dps", "rms_dps", "mean_dps", "std_dps"] {
                assert!(r[set][when][key].is_f64(), "{set}.{when}.{key}");
            }
        }
    }
    for key in ["max", "min", "rms"] {
        assert!(r["reduction_pct"][key].is_f64(), "reduction_pct.{key}");
    }
    let methods: Vec<&str> = r["comparison"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["method"].as_str().unwrap())
        .collect();
    assert_eq!(methods, ["rbf_error", "rbf_rate", "polynomial"]);
    // The reductions are those of the verification statistics.
    let (b, a) = (&r["verification"]["before"], &r["verification"]["after"]);
    let rms = 100.0 * (1.0 - a["rms_dps"].as_f64().unwrap() / b["rms_dps"].as_f64().unwrap());
    assert!((r["reduction_pct"]["rms"].as_f64().unwrap() - rms).abs() < 1e-9);
    let model = CalibrationModel::load(&dir.path().join("model.json")).unwrap();
    assert_eq!(
        model.network().neurons as u64,
        r["model"]["neurons"].as_u64().unwrap()
    );
    let files = &model.provenance().input_files;
    assert_eq!(
        (files[0].role.as_str(), files[0].sha256.len()),
        ("modelling", 64)
    );
    assert_eq!(files[1].role, "verification");
    assert_eq!(
        model.provenance().statistics["verification"]["after"]["rms_dps"],
        r["verification"]["after"]["rms_dps"]
    );
}

#[test]
fn fit_refuses_to_overwrite_without_force_and_leaves_the_file_alone() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("model.json"), "precious").unwrap();
    fit(dir.path(), &[])
        .failure()
        .stderr(predicate::str::contains("--force"));
    assert_eq!(
        fs::read_to_string(dir.path().join("model.json")).unwrap(),
        "precious"
    );
    assert!(!dir.path().join("report.json").exists());
    fit(dir.path(), &["--force"]).success();
    assert!(CalibrationModel::load(&dir.path().join("model.json")).is_ok());
}

#[test]
fn fit_names_the_bad_flag_value() {
    let dir = tempfile::tempdir().unwrap();
    let (m, v) = (
        common::sample_points_file(dir.path(), "modelling"),
        common::sample_points_file(dir.path(), "verification"),
    );
    common::training_command("fit", &m, &v)
        .args(["--spread", "wide", "--goal", "1e-3", "--out"])
        .arg(dir.path().join("m.json"))
        .assert()
        .failure()
        .stderr(predicate::str::contains(
            "'wide': expected a number or 'auto'",
        ));
    common::training_command("fit", &m, &v)
        .args(["--spread", "-1", "--goal", "1e-3", "--out"])
        .arg(dir.path().join("m.json"))
        .assert()
        .failure()
        .stderr(predicate::str::contains("spread = -1"));
}

#[test]
fn apply_copies_every_point_and_adds_the_compensated_rate() {
    let dir = tempfile::tempdir().unwrap();
    fit(dir.path(), &[]).success();
    let out = dir.path().join("applied.csv");
    cargo_bin_cmd!("fogcal")
        .arg("apply")
        .arg("--model")
        .arg(dir.path().join("model.json"))
        .arg("--input")
        .arg(dir.path().join("verification.csv"))
        .arg("--out")
        .arg(&out)
        .assert()
        .success()
        .stderr(predicate::str::contains("outside the modelling range"));
    let input = read_points_file(&dir.path().join("verification.csv")).unwrap();
    let model = CalibrationModel::load(&dir.path().join("model.json")).unwrap();
    let mut rdr = csv::Reader::from_path(&out).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(str::to_owned).collect();
    assert_eq!(
        header[header.len() - 5..],
        [
            "omega_c_dps",
            "delta_omega_est_dps",
            "rate_est_dps",
            "residual_dps",
            "expanded_uncertainty_dps"
        ]
    );
    let rows: Vec<csv::StringRecord> = rdr.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), input.len());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    for (row, p) in rows.iter().zip(&input) {
        let cell = |name: &str| row[col(name)].parse::<f64>().unwrap();
        assert_eq!(cell("rate_dps"), p.rate_dps, "input cells are copied");
        let rate_est = model.rate_est_dps(p.voltage_v, p.temperature_c);
        assert_eq!(cell("rate_est_dps"), rate_est);
        assert_eq!(
            cell("delta_omega_est_dps"),
            model.delta_omega_est_dps(p.voltage_v, p.temperature_c)
        );
        assert_eq!(cell("omega_c_dps"), model.omega_c_dps(p.voltage_v));
        assert_eq!(cell("residual_dps"), p.rate_dps - rate_est);
        let u_cell = &row[col("expanded_uncertainty_dps")];
        if model.is_extrapolation(p.voltage_v, p.temperature_c) {
            assert_eq!(u_cell, "", "no U outside the calibrated range");
        } else {
            let expected = model
                .expanded_uncertainty_dps(p.voltage_v, p.temperature_c, p.samples)
                .unwrap();
            assert_eq!(u_cell.parse::<f64>().unwrap(), expected);
            assert!(expected > 0.0);
        }
    }
}

#[test]
fn apply_compensates_a_raw_turntable_log_row_for_row() {
    let dir = tempfile::tempdir().unwrap();
    fit(dir.path(), &[]).success();
    let out = dir.path().join("log.csv");
    cargo_bin_cmd!("fogcal")
        .arg("apply")
        .arg("--model")
        .arg(dir.path().join("model.json"))
        .arg("--input")
        .arg(Path::new(SAMPLE).join("modelling_turntable.csv"))
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let text = fs::read_to_string(&out).unwrap();
    let log = fs::read_to_string(Path::new(SAMPLE).join("modelling_turntable.csv")).unwrap();
    assert_eq!(
        text.lines().count(),
        log.lines().count(),
        "one output row per log row"
    );
    assert!(text.starts_with("time_s,command_dps,rate_dps,voltage_v,temp_c,omega_c_dps"));
}

#[test]
fn tune_prints_the_grid_and_its_choice() {
    let dir = tempfile::tempdir().unwrap();
    let (m, v) = (
        common::sample_points_file(dir.path(), "modelling"),
        common::sample_points_file(dir.path(), "verification"),
    );
    let json = dir.path().join("tune.json");
    common::training_command("tune", &m, &v)
        .args(["--spreads", "0.2,0.5,1", "--goals", "1e-2,1e-4", "--json"])
        .arg(&json)
        .assert()
        .success()
        .stdout(predicate::str::contains("<- best"))
        .stdout(predicate::str::contains("best: spread"));
    let t: Value = serde_json::from_str(&fs::read_to_string(json).unwrap()).unwrap();
    // Three spreads by two goals, at every regularisation the search tried.
    let lambdas = t["regularizations"].as_array().unwrap().len();
    assert_eq!(t["cells"].as_array().unwrap().len(), 6 * lambdas);
    assert_eq!(t["folds"], 5);
}

/// Raw turntable and thermostat logs given to `fit` make the same model as the points
/// `fogcal points` extracts from them.
#[test]
fn fit_on_raw_logs_trains_the_same_network_as_on_their_points() {
    let dir = tempfile::tempdir().unwrap();
    fit(dir.path(), &[]).success();
    let raw_dir = dir.path().join("raw");
    fs::create_dir(&raw_dir).unwrap();
    let log = |run: &str, kind: &str| Path::new(SAMPLE).join(format!("{run}_{kind}.csv"));
    common::training_command(
        "fit",
        &log("modelling", "turntable"),
        &log("verification", "turntable"),
    )
    .arg("--modelling-thermostat")
    .arg(log("modelling", "thermostat"))
    .arg("--verification-thermostat")
    .arg(log("verification", "thermostat"))
    .args(["--spread", "0.4", "--goal", "1e-3"])
    .arg("--out")
    .arg(raw_dir.join("model.json"))
    .arg("--report")
    .arg(raw_dir.join("report.json"))
    .assert()
    .success()
    .stderr(predicate::str::contains(
        "135 calibration points extracted from the raw log",
    ))
    .stderr(predicate::str::contains(
        "162 calibration points extracted from the raw log",
    ));
    let json =
        |p: &Path| -> Value { serde_json::from_str(&fs::read_to_string(p).unwrap()).unwrap() };
    let (via_points, via_logs) = (
        json(&dir.path().join("model.json")),
        json(&raw_dir.join("model.json")),
    );
    assert_eq!(via_points["network"], via_logs["network"]);
    assert_eq!(via_points["nominal"], via_logs["nominal"]);
    let (rp, rl) = (
        json(&dir.path().join("report.json")),
        json(&raw_dir.join("report.json")),
    );
    for key in ["model", "modelling", "verification", "reduction_pct"] {
        assert_eq!(rp[key], rl[key], "report.{key}");
    }
    // The provenance names the four logs, each with its digest.
    let files = via_logs["provenance"]["input_files"].as_array().unwrap();
    assert_eq!(files.len(), 4);
    assert!(
        files
            .iter()
            .all(|f| f["sha256"].as_str().unwrap().len() == 64)
    );
}

#[test]
fn fit_trains_only_the_requested_model_unless_asked_to_compare() {
    let dir = tempfile::tempdir().unwrap();
    fit(dir.path(), &[])
        .success()
        .stderr(predicate::str::contains("training (error target)"))
        .stderr(predicate::str::contains("rate target").not())
        .stderr(predicate::str::contains("polynomial").not())
        .stdout(predicate::str::contains("Comparison").not());
    let r: Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("report.json")).unwrap()).unwrap();
    assert_eq!(r["comparison"], serde_json::json!([]));
}

#[test]
fn a_thermostat_log_with_a_points_file_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let stale = dir.path().join("model.json");
    fit(
        dir.path(),
        &[
            "--modelling-thermostat",
            &format!("{SAMPLE}/modelling_thermostat.csv"),
        ],
    )
    .failure()
    .stderr(predicate::str::contains(
        "a points table already has its temperatures",
    ));
    assert!(!stale.exists());
}

#[test]
fn a_model_fitted_from_points_files_keeps_the_temperature_their_comments_record() {
    let dir = tempfile::tempdir().unwrap();
    fit(dir.path(), &[]).success();
    // What the points file says, read independently of the session's import.
    let points = fs::read_to_string(dir.path().join("modelling.csv")).unwrap();
    let comment = |key: &str| {
        points
            .lines()
            .find_map(|l| l.strip_prefix(&format!("# {key}: ")))
            .unwrap_or_else(|| panic!("no '# {key}' line"))
            .to_owned()
    };
    let model: Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("model.json")).unwrap()).unwrap();
    let t = &model["provenance"]["temperature"];
    assert_eq!(t["source"], comment("temp_source").as_str());
    assert_eq!(t["column"], comment("temp_column").as_str());
}

#[test]
fn fit_prints_the_expanded_uncertainty_and_the_statement_of_conformity_without_compare() {
    let dir = tempfile::tempdir().unwrap();
    let out = fit(
        dir.path(),
        &["--accept-max-dps", "0.5", "--decision-rule", "guarded"],
    )
    .success()
    .get_output()
    .stdout
    .clone();
    let out = String::from_utf8(out).unwrap();
    let r: Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("report.json")).unwrap()).unwrap();
    let u = r["uncertainty"]["expanded_dps"].as_f64().unwrap();
    let k = r["uncertainty"]["coverage_factor"].as_f64().unwrap();
    assert!(
        out.contains(&format!(
            "Expanded uncertainty U = {u:.4} deg/s (k = {k:.3}"
        )),
        "{out}"
    );
    let verdict = r["conformity"]["verdict"].as_str().unwrap().to_uppercase();
    assert!(
        out.contains(&format!("Statement of conformity: {verdict} (")),
        "{out}"
    );
}
