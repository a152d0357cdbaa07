//! `fogcal export`, run as the real binary on model files in a temp dir.

use crate::model_support;

use std::fs;
use std::path::Path;

use assert_cmd::cargo::cargo_bin_cmd;
use fogcal::model_file::export_c::{HEADER_NAME, SOURCE_NAME};
use fogcal::model_file::{InputMode, Target};
use predicates::str::contains;

fn export(dir: &Path, args: &[&str]) -> assert_cmd::assert::Assert {
    cargo_bin_cmd!("fogcal")
        .current_dir(dir)
        .arg("export")
        .args(args)
        .assert()
}

#[test]
fn writes_the_header_and_source_into_a_new_directory() {
    let dir = tempfile::tempdir().unwrap();
    let model = model_support::trained(Target::Error, InputMode::Scaled);
    model_support::save(&model, dir.path(), "model.json");
    export(
        dir.path(),
        &["--model", "model.json", "--format", "c", "--out", "fw/gyro"],
    )
    .success()
    .stdout(contains("error target"));
    let header = fs::read_to_string(dir.path().join("fw/gyro").join(HEADER_NAME)).unwrap();
    let source = fs::read_to_string(dir.path().join("fw/gyro").join(SOURCE_NAME)).unwrap();
    let neurons = format!("#define FOGCAL_MODEL_NEURONS {}", model.network().neurons);
    assert!(header.contains(&neurons), "{header}");
    assert!(header.contains("double fogcal_rate_dps(double u_v, double t_c);"));
    assert!(source.contains("double fogcal_delta_omega_dps(double u_v, double t_c)"));
    assert!(!source.contains("malloc"), "no allocation");
}

#[test]
fn does_not_replace_an_existing_export_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let model = model_support::trained(Target::Rate, InputMode::Scaled);
    model_support::save(&model, dir.path(), "model.json");
    fs::write(dir.path().join(HEADER_NAME), "/* keep */").unwrap();
    export(dir.path(), &["--model", "model.json", "--out", "."])
        .failure()
        .stderr(contains(HEADER_NAME))
        .stderr(contains("--force"));
    assert_eq!(
        fs::read_to_string(dir.path().join(HEADER_NAME)).unwrap(),
        "/* keep */"
    );
    assert!(
        !dir.path().join(SOURCE_NAME).exists(),
        "neither file is written"
    );
    export(
        dir.path(),
        &["--model", "model.json", "--out", ".", "--force"],
    )
    .success();
    assert!(dir.path().join(SOURCE_NAME).exists());
}

#[test]
fn a_broken_model_file_is_a_clear_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let model = model_support::trained(Target::Error, InputMode::Scaled);
    let path = model_support::save(&model, dir.path(), "model.json");
    let text = fs::read_to_string(&path).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["network"]["weights"][3] = serde_json::Value::Null;
    fs::write(&path, serde_json::to_string(&v).unwrap()).unwrap();
    export(dir.path(), &["--model", "model.json", "--out", "out"])
        .failure()
        .stderr(contains("model.json"))
        .stderr(contains("network.weights[3]"));
    assert!(!dir.path().join("out").exists());
}
