//! Job files and batch runs: `fogcal job new` writes what `fogcal run` runs, the same
//! job gives the same model from `fit` and from `run`, one failing job does not stop
//! a batch, and the command line's output streams may close early.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use assert_cmd::cargo::cargo_bin_cmd;
use fogcal::model_file::CalibrationModel;
use predicates::prelude::*;
use serde_json::Value;

use crate::common::SAMPLE;

/// The sample session's raw logs, as flags.
fn sample_logs() -> Vec<String> {
    let p = |n: &str| Path::new(SAMPLE).join(n).display().to_string();
    vec![
        "--modelling".into(),
        p("modelling_turntable.csv"),
        "--modelling-thermostat".into(),
        p("modelling_thermostat.csv"),
        "--verification".into(),
        p("verification_turntable.csv"),
        "--verification-thermostat".into(),
        p("verification_thermostat.csv"),
    ]
}

/// Settings that train quickly.
const QUICK: [&str; 4] = ["--spread", "0.5", "--goal", "1e-3"];

fn job_new(dir: &Path, name: &str, out_dir: &str) -> PathBuf {
    let job = dir.join(name);
    let out_dir = dir.join(out_dir);
    cargo_bin_cmd!("fogcal")
        .args(["job", "new"])
        .args(sample_logs())
        .args(QUICK)
        .args(["--serial", "SN 0042", "--operator", "A. Tester"])
        .arg("--out-dir")
        .arg(&out_dir)
        .arg("--out")
        .arg(&job)
        .assert()
        .success();
    job
}

/// The parts of a model file that make its numbers (not its provenance).
fn numbers(path: &Path) -> Value {
    let v: Value = serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap();
    serde_json::json!([v["network"], v["inputs"], v["nominal"], v["target"]])
}

#[test]
fn a_job_written_by_job_new_runs_and_gives_the_same_model_as_fit() {
    let dir = tempfile::tempdir().unwrap();
    let job = job_new(dir.path(), "sn42.toml", "out/sn42");
    let text = fs::read_to_string(&job).unwrap();
    assert!(text.contains("format = \"fogcal-job\""), "{text}");
    assert!(text.contains("serial = \"SN 0042\""), "{text}");
    cargo_bin_cmd!("fogcal")
        .arg("run")
        .arg(&job)
        .arg("--summary")
        .arg(dir.path().join("summary.csv"))
        .assert()
        .success()
        .stdout(predicate::str::contains("1 of 1 jobs ok"));
    let out = dir.path().join("out/sn42");
    for name in [
        "modelling_points.csv",
        "verification_points.csv",
        "model.json",
        "report.json",
        "residuals.csv",
        "fogcal_model.h",
        "fogcal_model.c",
        "report.html",
    ] {
        assert!(out.join(name).exists(), "{name} not written");
    }
    cargo_bin_cmd!("fogcal")
        .arg("fit")
        .args(sample_logs())
        .args(QUICK)
        .arg("--out")
        .arg(dir.path().join("fit_model.json"))
        .arg("--report")
        .arg(dir.path().join("fit_report.json"))
        .assert()
        .success();
    assert_eq!(
        numbers(&out.join("model.json")),
        numbers(&dir.path().join("fit_model.json"))
    );
    let strip = |p: PathBuf| {
        let mut v: Value = serde_json::from_str(&fs::read_to_string(p).unwrap()).unwrap();
        v["provenance"] = Value::Null;
        v
    };
    assert_eq!(
        strip(out.join("report.json")),
        strip(dir.path().join("fit_report.json")),
        "run and fit write the same report keys and figures"
    );
    let html = fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("SN 0042") && html.contains("A. Tester"),
        "the job's record is in the report"
    );
    let summary = fs::read_to_string(dir.path().join("summary.csv")).unwrap();
    let mut lines = summary.lines();
    assert_eq!(
        lines.next().unwrap(),
        "job,status,message,neurons,verification_rms_before_dps,verification_rms_after_dps,reduction_rms_pct,model_id"
    );
    let row = lines.next().unwrap();
    assert!(row.contains(",ok,"), "{row}");
    let model = CalibrationModel::load(&out.join("model.json")).unwrap();
    assert!(
        row.ends_with(&format!(",{}", fogcal::firmware::model_id_text(&model))),
        "the summary cites the saved model's id: {row}"
    );
    let roles: Vec<&str> = model
        .provenance()
        .input_files
        .iter()
        .map(|f| f.role.as_str())
        .collect();
    assert_eq!(
        roles,
        [
            "modelling",
            "modelling_thermostat",
            "verification",
            "verification_thermostat"
        ]
    );
}

#[test]
fn a_failing_job_does_not_stop_the_batch_and_the_run_exits_non_zero() {
    let dir = tempfile::tempdir().unwrap();
    let good = job_new(dir.path(), "good.toml", "out/good");
    let bad = dir.path().join("bad.toml");
    let text = fs::read_to_string(&good)
        .unwrap()
        .replace("modelling_turntable.csv", "no_such_log.csv")
        .replace("out/good", "out/bad");
    fs::write(&bad, text).unwrap();
    cargo_bin_cmd!("fogcal")
        .arg("run")
        .arg(&bad)
        .arg(&good)
        .arg("--summary")
        .arg(dir.path().join("summary.csv"))
        .args(["--jobs", "2"])
        .assert()
        .failure()
        .stderr(predicate::str::contains("no_such_log.csv"))
        .stderr(predicate::str::contains("1 of 2 jobs failed"));
    let summary = fs::read_to_string(dir.path().join("summary.csv")).unwrap();
    let rows: Vec<&str> = summary.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{summary}");
    assert!(rows[0].contains("bad.toml,failed,"), "{}", rows[0]);
    assert!(rows[1].contains("good.toml,ok,"), "{}", rows[1]);
    assert!(dir.path().join("out/good/model.json").exists());
}

#[test]
fn a_job_run_again_refuses_to_overwrite_its_outputs_before_training() {
    let dir = tempfile::tempdir().unwrap();
    let job = job_new(dir.path(), "j.toml", "out");
    cargo_bin_cmd!("fogcal")
        .arg("run")
        .arg(&job)
        .assert()
        .success();
    let before = fs::read(dir.path().join("out/model.json")).unwrap();
    cargo_bin_cmd!("fogcal")
        .arg("run")
        .arg(&job)
        .assert()
        .failure()
        .stderr(predicate::str::contains("file exists").and(predicate::str::contains("--force")));
    assert_eq!(fs::read(dir.path().join("out/model.json")).unwrap(), before);
}

#[test]
fn a_closed_stdout_ends_the_command_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let m = crate::common::sample_points_file(dir.path(), "modelling");
    let bin = assert_cmd::cargo::cargo_bin!("fogcal");
    let mut child = Command::new(bin)
        .arg("nominal")
        .arg("--points")
        .arg(&m)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Close the reading end at once, as `| head -0` would.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
}

#[test]
fn an_error_states_its_cause_once() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.csv");
    let out = cargo_bin_cmd!("fogcal")
        .arg("fit")
        .arg("--modelling")
        .arg(&missing)
        .arg("--verification")
        .arg(&missing)
        .arg("--out")
        .arg(dir.path().join("m.json"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("missing.csv: cannot read"), "{stderr}");
    let cause = "No such file or directory";
    assert_eq!(stderr.matches(cause).count(), 1, "{stderr}");
}

/// The workbench opens the same job and trains the same model as `fogcal run`.
#[cfg(feature = "gui")]
#[test]
fn the_workbench_trains_the_same_model_from_a_job_as_run_and_fit() {
    use std::time::{Duration, Instant};

    use fogcal::app::{PersistedState, WorkbenchApp};

    let dir = tempfile::tempdir().unwrap();
    let job = job_new(dir.path(), "j.toml", "out");
    cargo_bin_cmd!("fogcal")
        .arg("run")
        .arg(&job)
        .assert()
        .success();
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .build_eframe(|cc| WorkbenchApp::with_state(&cc.egui_ctx, PersistedState::default()));
    h.state_mut().open_job(&job);
    let deadline = Instant::now() + Duration::from_secs(120);
    while h.state().is_busy() || h.state().trained().is_none() {
        assert!(Instant::now() < deadline, "the job did not finish training");
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(h.state().errors().is_empty(), "{:?}", h.state().errors());
    let path = dir.path().join("workbench_model.json");
    h.state()
        .calibration_model()
        .unwrap()
        .save(&path, fogcal::fsio::Overwrite::Refuse)
        .unwrap();
    assert_eq!(numbers(&path), numbers(&dir.path().join("out/model.json")));
}

#[test]
fn a_job_writes_the_firmware_exports_its_settings_ask_for_and_nothing_when_the_table_cannot_be_made()
 {
    let dir = tempfile::tempdir().unwrap();
    let job = job_new(dir.path(), "fw.toml", "out");
    let mut file: toml::Table = toml::from_str(&fs::read_to_string(&job).unwrap()).unwrap();
    file["outputs"]["lut"] = toml::Value::Boolean(true);
    let firmware: toml::Table = toml::from_str(
        "precision = \"f32\"\n[lut]\nmax_error_dps = 0.01\nmax_nodes = 16384\ntrend = \"code\"\n",
    )
    .unwrap();
    file["settings"]["firmware"] = toml::Value::Table(firmware);
    fs::write(&job, toml::to_string(&file).unwrap()).unwrap();
    cargo_bin_cmd!("fogcal")
        .arg("run")
        .arg(&job)
        .assert()
        .success();
    let out = dir.path().join("out");
    let c = fs::read_to_string(out.join("fogcal_model.c")).unwrap();
    assert!(
        c.contains("expf(") && !c.contains("double"),
        "the float C source"
    );
    let table = fs::read_to_string(out.join("lut/fogcal_model.c")).unwrap();
    assert!(table.contains("fogcal_trend(") && table.contains("fogcal_lut["));
    assert!(out.join("lut/fogcal_lut.csv").exists());
    // A bound no table of four nodes meets fails the job before it writes anything.
    let strict = dir.path().join("strict.toml");
    file["outputs"]["dir"] = toml::Value::String("strict_out".into());
    file["settings"]["firmware"]["lut"]["max_nodes"] = toml::Value::Integer(4);
    file["settings"]["firmware"]["lut"]["max_error_dps"] = toml::Value::Float(1e-6);
    fs::write(&strict, toml::to_string(&file).unwrap()).unwrap();
    cargo_bin_cmd!("fogcal")
        .arg("run")
        .arg(&strict)
        .assert()
        .failure()
        .stderr(predicate::str::contains("[settings.firmware.lut]"))
        .stderr(predicate::str::contains("needs more than 4 nodes"));
    assert!(!dir.path().join("strict_out/model.json").exists());
    // Settings that can make no table at all are refused as such.
    file["settings"]["firmware"]["lut"]["max_error_dps"] = toml::Value::Float(-0.005);
    fs::write(&strict, toml::to_string(&file).unwrap()).unwrap();
    cargo_bin_cmd!("fogcal")
        .arg("run")
        .arg(&strict)
        .assert()
        .failure()
        .stderr(predicate::str::contains(
            "[settings.firmware.lut]): --max-error-dps -0.005: expected a positive number",
        ));
    assert!(!dir.path().join("strict_out").exists());
}
