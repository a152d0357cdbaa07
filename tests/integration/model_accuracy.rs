//! Accuracy and deployability of the auto-tuned model on the simulated gyros: `rough`
//! (soft saturation of the output amplifier, a bias step with temperature), and
//! `default` and `alt`, which follow Eq. 1; from raw logs through `fogcal fit --spread
//! auto --goal auto`, as a user runs it.
//!
//! The references are computed independently of the model: the oracle floor (the
//! exact inverse of the true curve at the measured voltages, from `truth.json`), the
//! cross-validated polynomial (`--compare`) and the network without a trend
//! (`--trend none`), trained by the same command.

use std::path::Path;

use serde_json::Value;

fn fogcal() -> assert_cmd::Command {
    assert_cmd::cargo::cargo_bin_cmd!("fogcal")
}

/// `fogcal fit` on the session in `dir` with `extra` flags; the report as JSON.
fn fit(dir: &Path, name: &str, extra: &[&str]) -> Value {
    let report = dir.join(format!("{name}_report.json"));
    fogcal()
        .arg("fit")
        .arg("--modelling")
        .arg(dir.join("modelling_turntable.csv"))
        .arg("--modelling-thermostat")
        .arg(dir.join("modelling_thermostat.csv"))
        .arg("--verification")
        .arg(dir.join("verification_turntable.csv"))
        .arg("--verification-thermostat")
        .arg(dir.join("verification_thermostat.csv"))
        .args(["--spread", "auto", "--goal", "auto"])
        .args(extra)
        .arg("--out")
        .arg(dir.join(format!("{name}.json")))
        .arg("--report")
        .arg(&report)
        .assert()
        .success();
    serde_json::from_str(&std::fs::read_to_string(report).unwrap()).unwrap()
}

/// The verification run's oracle floor from `truth.json` in `dir`, deg/s.
fn floor_of(dir: &Path) -> f64 {
    let truth: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("truth.json")).unwrap()).unwrap();
    truth["runs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == "verification")
        .unwrap()["oracle_rms_dps"]
        .as_f64()
        .unwrap()
}

#[test]
fn on_the_gyros_that_follow_eq_1_auto_takes_the_physical_trend_and_beats_the_polynomial() {
    for gyro in ["default", "alt"] {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        fogcal()
            .args(["simulate", "--gyro", gyro, "--out"])
            .arg(d)
            .assert()
            .success();
        let floor = floor_of(d);
        let auto = fit(d, "auto", &["--compare"]);
        let rms = verification_rms(&auto);
        assert_eq!(auto["model"]["trend_family"], "physical", "{gyro}");
        let poly = auto["comparison"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["method"] == "polynomial")
            .unwrap()["verification_after"]["rms_dps"]
            .as_f64()
            .unwrap();
        let f32_dev = auto["model"]["health"]["f32_max_deviation_dps"]
            .as_f64()
            .unwrap();
        eprintln!(
            "{gyro}: auto {rms:.5} ({:.3} × floor {floor:.5}), polynomial {poly:.5}, float32 \
             deviation {f32_dev:.2e}",
            rms / floor
        );
        assert!(f32_dev <= 1e-3, "{gyro}: not float32-safe: {f32_dev}");
        assert!(rms < poly, "{gyro}: auto {rms} vs polynomial {poly}");
        // Measured 1.038 (default) and 1.045 (alt) times the floor.
        assert!(rms <= 1.05 * floor, "{gyro}: auto {rms} vs floor {floor}");
    }
}

fn verification_rms(report: &Value) -> f64 {
    report["verification"]["after"]["rms_dps"].as_f64().unwrap()
}

#[test]
fn on_the_rough_gyro_the_auto_model_beats_the_polynomial_and_the_bare_network_in_float32() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    fogcal()
        .args(["simulate", "--gyro", "rough", "--out"])
        .arg(d)
        .assert()
        .success();
    let truth: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("truth.json")).unwrap()).unwrap();
    let floor = truth["runs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == "verification")
        .unwrap()["oracle_rms_dps"]
        .as_f64()
        .unwrap();

    let auto = fit(d, "auto", &["--compare"]);
    let rms = verification_rms(&auto);
    let health = &auto["model"]["health"];
    let f32_dev = health["f32_max_deviation_dps"].as_f64().unwrap();
    assert!(f32_dev <= 1e-3, "not float32-safe: {f32_dev}");
    let poly = auto["comparison"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["method"] == "polynomial")
        .unwrap()["verification_after"]["rms_dps"]
        .as_f64()
        .unwrap();
    let bare = fit(d, "bare", &["--trend", "none"]);
    let bare_rms = verification_rms(&bare);
    eprintln!(
        "rough gyro, verification RMS: auto {rms:.4}, polynomial {poly:.4}, network without \
         trend {bare_rms:.4}, floor {floor:.4} deg/s; float32 deviation {f32_dev:.2e}"
    );
    assert!(rms <= poly, "auto {rms} vs polynomial {poly}");
    assert!(rms < bare_rms, "auto {rms} vs the bare network {bare_rms}");
    // The bias step between set points cannot be located from plateaus at the set
    // points alone; measured 2.3 times the floor.
    assert!(rms <= 3.0 * floor, "auto {rms} vs floor {floor}");
    assert!(
        rms >= floor * 0.9,
        "below the noise floor: {rms} vs {floor}"
    );
}
