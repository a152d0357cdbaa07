//! `fogcal nominal`, run as the real binary on the bundled sample session and on small
//! hand-made points files.

use crate::common;

use std::fs;
use std::path::{Path, PathBuf};

use assert_cmd::cargo::cargo_bin_cmd;
use fogcal::calib::Nominal;
use fogcal::points::table::read_points_file;
use fogcal::sim::SessionTruth;
use predicates::prelude::*;
use predicates::str::contains;

use common::SAMPLE;

fn truth() -> SessionTruth {
    SessionTruth::from_json(&fs::read_to_string(Path::new(SAMPLE).join("truth.json")).unwrap())
        .unwrap()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn delta_omega_under_the_factory_calibration_is_in_the_papers_range() {
    let dir = tempfile::tempdir().unwrap();
    let points_file = common::sample_points_file(dir.path(), "modelling");
    let truth = truth();
    let f = &truth.factory;
    let out = dir.path().join("nominal.json");
    cargo_bin_cmd!("fogcal")
        .arg("nominal")
        .arg("--points")
        .arg(&points_file)
        .args([
            "--k0",
            &f.k0_v_per_dps.to_string(),
            "--u0",
            &f.u0_v.to_string(),
        ])
        .arg("--json")
        .arg(&out)
        .assert()
        .success()
        .stdout(contains("Nominal calibration (given)"))
        .stdout(contains("temperature coefficients"));
    // The paper's modelling data: max 19.46, min −19.53 deg/s (section 4.4).
    let overall = &json(&out)["delta_omega"]["overall"];
    let (max, min) = (
        overall["max_dps"].as_f64().unwrap(),
        overall["min_dps"].as_f64().unwrap(),
    );
    assert!((18.5..=20.5).contains(&max), "max Δω {max}");
    assert!((-20.5..=-18.5).contains(&min), "min Δω {min}");
    assert_eq!(overall["count"], 135);

    // Point by point against the simulator's own Δω of the noise-free plateau mean:
    // the measured mean carries 1 mV/√160 ≈ 0.08 mV of noise, ≈ 0.01 deg/s after
    // dividing by K0, so 0.05 deg/s is five standard deviations.
    let nominal = Nominal::new(f.k0_v_per_dps, f.u0_v).unwrap();
    let points = read_points_file(&points_file).unwrap();
    let plateaus = &truth.run("modelling").unwrap().plateaus;
    assert_eq!(points.len(), plateaus.len());
    for (p, t) in points.iter().zip(plateaus) {
        assert_eq!(p.command_dps, Some(t.rate_cmd_dps));
        let dw = nominal.delta_omega_dps(p);
        assert!(
            (dw - t.rate_error_dps).abs() < 0.05,
            "{dw} vs {}",
            t.rate_error_dps
        );
        if t.rate_cmd_dps.abs() == 300.0 {
            assert!(
                (17.5..=20.5).contains(&dw.abs()),
                "Δω {dw} at {}",
                t.rate_cmd_dps
            );
            assert_eq!(dw.signum(), t.rate_cmd_dps.signum(), "the sine compresses");
        }
    }
}

#[test]
fn fits_k0_and_u0_on_the_sample_session_close_to_the_data_sheet() {
    let dir = tempfile::tempdir().unwrap();
    let points_file = common::sample_points_file(dir.path(), "modelling");
    let out = dir.path().join("nominal.json");
    cargo_bin_cmd!("fogcal")
        .arg("nominal")
        .arg("--points")
        .arg(&points_file)
        .arg("--json")
        .arg(&out)
        .assert()
        .success()
        .stdout(contains("least squares on 3 points"));
    let j = json(&out);
    let f = truth().factory;
    // The data sheet was made at exactly 20 °C without noise; the fit is at the gyro's
    // own ≈ 21.5 °C (self-heating) on three noisy plateaus: K0 within 0.5 %, u0 within
    // the bias drift over those degrees (0.12 mV/°C) plus noise, 1 mV.
    let k0 = j["nominal"]["k0_v_per_dps"].as_f64().unwrap();
    let u0 = j["nominal"]["u0_v"].as_f64().unwrap();
    assert!(
        (k0 / f.k0_v_per_dps - 1.0).abs() < 5e-3,
        "K0 {k0} vs {}",
        f.k0_v_per_dps
    );
    assert!((u0 - f.u0_v).abs() < 1e-3, "u0 {u0} vs {}", f.u0_v);
    let fitted = &j["nominal_source"]["fitted"];
    assert_eq!(fitted["used"].as_array().unwrap().len(), 3);
    assert_eq!(
        j["scale_factor"]["per_temperature"]
            .as_array()
            .unwrap()
            .len(),
        9
    );
}

/// A points file with `rows` of (temperature, rate, voltage).
fn points_file(dir: &Path, name: &str, rows: &[(f64, f64, f64)]) -> PathBuf {
    let mut s =
        String::from("temperature_c,rate_dps,voltage_v,voltage_std_v,samples,t_start_s,t_end_s\n");
    for (i, (t, w, u)) in rows.iter().enumerate() {
        s.push_str(&format!(
            "{t},{w},{u},0.001,100,{},{}\n",
            10 * i,
            10 * i + 5
        ));
    }
    let path = dir.join(name);
    fs::write(&path, s).unwrap();
    path
}

fn nominal(dir: &Path, args: &[&str]) -> assert_cmd::assert::Assert {
    cargo_bin_cmd!("fogcal")
        .current_dir(dir)
        .arg("nominal")
        .args(args)
        .assert()
}

#[test]
fn refuses_to_overwrite_the_json_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let rows = [(20.0, -10.0, -0.07), (20.0, 0.0, 0.01), (20.0, 10.0, 0.09)];
    points_file(dir.path(), "p.csv", &rows);
    fs::write(dir.path().join("n.json"), "precious").unwrap();
    nominal(dir.path(), &["--points", "p.csv", "--json", "n.json"])
        .failure()
        .stderr(contains(
            "n.json: file exists; not overwriting it (use --force",
        ));
    assert_eq!(
        fs::read_to_string(dir.path().join("n.json")).unwrap(),
        "precious"
    );
    nominal(
        dir.path(),
        &["--points", "p.csv", "--json", "n.json", "--force"],
    )
    .success();
    // u = 0.01 + 0.008·ω exactly.
    let k0 = json(&dir.path().join("n.json"))["nominal"]["k0_v_per_dps"]
        .as_f64()
        .unwrap();
    assert!((k0 - 0.008).abs() < 1e-15, "{k0}");
}

#[test]
fn bad_flag_combinations_and_bad_values_give_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let rows = [(20.0, -10.0, -0.07), (20.0, 0.0, 0.01), (20.0, 10.0, 0.09)];
    points_file(dir.path(), "p.csv", &rows);
    nominal(dir.path(), &["--points", "p.csv", "--k0", "0.008"])
        .failure()
        .stderr(contains("--u0"));
    nominal(dir.path(), &["--points", "p.csv", "--force"])
        .failure()
        .stderr(contains("--json"));
    nominal(
        dir.path(),
        &["--points", "p.csv", "--k0", "0", "--u0", "0.01"],
    )
    .failure()
    .stderr(contains(
        "--k0/--u0: K0 = 0e0 V/(deg/s) is zero or nearly so",
    ));
    nominal(dir.path(), &["--points", "missing.csv"])
        .failure()
        .stderr(contains("missing.csv: cannot read"));
}

#[test]
fn a_session_without_two_small_rates_near_20_c_asks_for_the_data_sheet_values() {
    let dir = tempfile::tempdir().unwrap();
    let rows = [(20.0, 0.0, 0.01), (20.0, 300.0, 2.4), (40.0, 10.0, 0.09)];
    points_file(dir.path(), "p.csv", &rows);
    nominal(dir.path(), &["--points", "p.csv"])
        .failure()
        .stderr(contains("p.csv: nominal calibration"))
        .stderr(contains("1 distinct rate(s) within ±10 deg/s"))
        .stderr(contains("give --k0 and --u0"));
}

#[test]
fn a_voltage_falling_with_positive_rate_is_said_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    // u = 0.01 − 0.005·ω exactly: K0 = −5e-3 V/(deg/s).
    let falling = [(20.0, -10.0, 0.06), (20.0, 0.0, 0.01), (20.0, 10.0, -0.04)];
    points_file(dir.path(), "falling.csv", &falling);
    let out = nominal(dir.path(), &["--points", "falling.csv"]).success();
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(stdout.contains("K0 = -5.000000e-3 V/(deg/s)"), "{stdout}");
    let said: Vec<&str> = stdout
        .lines()
        .filter(|l| l.contains("K0 < 0: the output voltage falls as the rate rises"))
        .collect();
    assert_eq!(said.len(), 1, "{stdout}");
    // A rising one says nothing of the kind.
    let rising = [(20.0, -10.0, -0.07), (20.0, 0.0, 0.01), (20.0, 10.0, 0.09)];
    points_file(dir.path(), "rising.csv", &rising);
    nominal(dir.path(), &["--points", "rising.csv"])
        .success()
        .stdout(contains("K0 < 0").not());
}
