//! `fogcal points` on the command line: the new flags in `--help`, the notices on
//! stderr, the temperature source recorded in the file; and a points table with only
//! `temperature_c, rate_dps, voltage_v` fitting the same model as the full file.

use assert_cmd::cargo::cargo_bin_cmd;
use predicates::str::contains;

use crate::common;

#[test]
fn help_documents_every_import_flag() {
    let mut a = cargo_bin_cmd!("fogcal")
        .args(["points", "--help"])
        .assert()
        .success();
    for flag in [
        "--time-format",
        "--thermo-offset-s",
        "--temp-source <auto|gyro|chamber>",
        "--voltage-unit <V|mV>",
        "--rate-unit <deg/s|rad/s|rpm>",
        "--skip-bad-rows",
        "--unused-col",
    ] {
        a = a.stdout(contains(flag));
    }
}

#[test]
fn auto_says_which_temperature_it_used_and_the_file_records_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::sample_points_file(dir.path(), "modelling");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("# temp_source: gyro\n"), "{text}");
    assert!(text.contains("# temp_column: T_gyro [°C]\n"), "{text}");
    let meta = fogcal::points::table::read_points_meta(&out).unwrap();
    assert_eq!(meta.temp_source, Some(fogcal::import::TempSource::Gyro));
    let chamber = dir.path().join("chamber.csv");
    cargo_bin_cmd!("fogcal")
        .arg("points")
        .arg("--turntable")
        .arg(format!("{}/modelling_turntable.csv", common::SAMPLE))
        .arg("--thermostat")
        .arg(format!("{}/modelling_thermostat.csv", common::SAMPLE))
        .args(["--temp-source", "chamber", "--out"])
        .arg(&chamber)
        .assert()
        .success();
    let text = std::fs::read_to_string(&chamber).unwrap();
    assert!(text.contains("# temp_source: chamber\n"), "{text}");
    assert!(text.contains("# temp_column: T_chamber [°C]\n"), "{text}");
    cargo_bin_cmd!("fogcal")
        .arg("points")
        .arg("--turntable")
        .arg(format!("{}/modelling_turntable.csv", common::SAMPLE))
        .arg("--thermostat")
        .arg(format!("{}/modelling_thermostat.csv", common::SAMPLE))
        .arg("--out")
        .arg(dir.path().join("auto.csv"))
        .assert()
        .success()
        .stderr(contains(
            "fogcal: warning: temperature from the turntable log's gyro column 'T_gyro [°C]' \
             (--temp-source auto)",
        ));
}

#[test]
fn skipped_rows_and_a_dropped_last_line_are_reported_on_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let text =
        std::fs::read_to_string(format!("{}/modelling_turntable.csv", common::SAMPLE)).unwrap();
    let mut lines: Vec<String> = text.lines().take(4001).map(str::to_owned).collect();
    for i in [100, 2000] {
        let mut c: Vec<&str> = lines[i].split(',').collect();
        c[3] = "";
        lines[i] = c.join(",");
    }
    let cut = lines.join("\n") + "\n34400.000,0.0";
    std::fs::write(dir.path().join("t.csv"), cut).unwrap();
    cargo_bin_cmd!("fogcal")
        .current_dir(dir.path())
        .args(["points", "--turntable", "t.csv", "--skip-bad-rows", "--out", "p.csv"])
        .assert()
        .success()
        .stderr(contains(
            "fogcal: warning: t.csv:4002: the last line has no line end (the file was cut short); it was dropped",
        ))
        .stderr(contains(
            "fogcal: warning: t.csv: skipped 2 rows with a bad value (--skip-bad-rows): lines 101, 2001",
        ));
    let points = std::fs::read_to_string(dir.path().join("p.csv")).unwrap();
    assert!(
        points.contains("# skipped rows: 2 (lines 101, 2001)"),
        "{points}"
    );
}

/// The `network`, `nominal` and `inputs` of a model file (what predicts).
fn predicting_parts(path: &std::path::Path) -> serde_json::Value {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    serde_json::json!({
        "network": v["network"],
        "nominal": v["nominal"],
        "inputs": v["inputs"],
    })
}

/// A copy of a points file with only `temperature_c, rate_dps, voltage_v`.
fn minimal(path: &std::path::Path, out: &std::path::Path) -> std::path::PathBuf {
    let points = fogcal::points::table::read_points_file(path).unwrap();
    let mut text = String::from("temperature_c,rate_dps,voltage_v\n");
    for p in points {
        text.push_str(&format!(
            "{},{},{}\n",
            p.temperature_c, p.rate_dps, p.voltage_v
        ));
    }
    std::fs::write(out, text).unwrap();
    out.to_path_buf()
}

#[test]
fn a_minimal_points_table_fits_the_same_model_as_the_full_file() {
    let dir = tempfile::tempdir().unwrap();
    let (m, v) = (
        common::sample_points_file(dir.path(), "modelling"),
        common::sample_points_file(dir.path(), "verification"),
    );
    let (m_min, v_min) = (
        minimal(&m, &dir.path().join("m_min.csv")),
        minimal(&v, &dir.path().join("v_min.csv")),
    );
    let fit = |m: &std::path::Path, v: &std::path::Path, out: &str| {
        let out = dir.path().join(out);
        common::training_command("fit", m, v)
            .args(["--spread", "0.4", "--goal", "1e-3", "--out"])
            .arg(&out)
            .assert()
            .success();
        out
    };
    let full = fit(&m, &v, "full.json");
    let small = fit(&m_min, &v_min, "small.json");
    let (a, b) = (predicting_parts(&full), predicting_parts(&small));
    assert!(!a["network"].is_null(), "{a}");
    assert_eq!(a, b);
}
