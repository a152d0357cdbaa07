//! The same session written the way different labs write CSV gives the same points.

use crate::common;

use assert_cmd::cargo::cargo_bin_cmd;
use common::{Style, session, thermostat_text, turntable_text, write};
use fogcal::points::table::read_points_file;

/// The mapping flags for the German headers of [`Style::European`].
const EUROPEAN_FLAGS: [&str; 8] = [
    "--time-col",
    "Zeit",
    "--command-col",
    "Soll",
    "--rate-col",
    "Ist",
    "--voltage-col",
    "Ausgang",
];

fn points(
    dir: &std::path::Path,
    out: &str,
    args: &[&str],
) -> Vec<fogcal::points::CalibrationPoint> {
    let out = dir.join(out);
    cargo_bin_cmd!("fogcal")
        .arg("points")
        .args(args)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    read_points_file(&out).unwrap()
}

#[test]
fn semicolons_decimal_commas_crlf_bom_comments_and_mapped_names_give_identical_points() {
    let dir = tempfile::tempdir().unwrap();
    let rows = session(20.0, 6.0);
    let plain = write(
        dir.path(),
        "plain.csv",
        &turntable_text(&rows, Style::Plain, true),
    );
    let euro = write(
        dir.path(),
        "euro.csv",
        &turntable_text(&rows, Style::European, true),
    );
    let a = points(
        dir.path(),
        "a.csv",
        &["--turntable", plain.to_str().unwrap()],
    );
    let mut args = vec![
        "--turntable",
        euro.to_str().unwrap(),
        "--temp-col",
        "Kreisel",
    ];
    args.extend(EUROPEAN_FLAGS);
    let b = points(dir.path(), "b.csv", &args);
    assert_eq!(a.len(), common::TEMPS_C.len() * common::RATES_DPS.len());
    assert_eq!(a, b);
}

#[test]
fn the_thermostat_join_is_the_same_in_both_dialects() {
    let dir = tempfile::tempdir().unwrap();
    let rows = session(20.0, 6.0);
    let tt_plain = write(
        dir.path(),
        "tt.csv",
        &turntable_text(&rows, Style::Plain, false),
    );
    let th_plain = write(dir.path(), "th.csv", &thermostat_text(&rows, Style::Plain));
    let tt_euro = write(
        dir.path(),
        "tt_eu.csv",
        &turntable_text(&rows, Style::European, false),
    );
    let th_euro = write(
        dir.path(),
        "th_eu.csv",
        &thermostat_text(&rows, Style::European),
    );
    let a = points(
        dir.path(),
        "a.csv",
        &[
            "--turntable",
            tt_plain.to_str().unwrap(),
            "--thermostat",
            th_plain.to_str().unwrap(),
        ],
    );
    let mut args = vec![
        "--turntable",
        tt_euro.to_str().unwrap(),
        "--thermostat",
        th_euro.to_str().unwrap(),
        "--thermo-time-col",
        "Zeit",
        "--thermo-temp-col",
        "Kammer",
    ];
    args.extend(EUROPEAN_FLAGS);
    let b = points(dir.path(), "b.csv", &args);
    assert_eq!(a.len(), common::TEMPS_C.len() * common::RATES_DPS.len());
    assert_eq!(a, b);
    // Temperatures come from the chamber (set point ± 0.05 °C), not the gyro sensor.
    for p in &a {
        let nearest = common::TEMPS_C
            .iter()
            .map(|t| (p.temperature_c - t).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(nearest <= 0.05 + 1e-9, "{p:?}");
    }
}

#[test]
fn units_in_headers_are_converted() {
    let dir = tempfile::tempdir().unwrap();
    let rows = session(20.0, 6.0);
    let plain = write(
        dir.path(),
        "plain.csv",
        &turntable_text(&rows, Style::Plain, true),
    );
    // The same log with time in ms, rate in rad/s, voltage in mV and temperature in K.
    let mut text = String::from("t [ms],cmd [rad/s],omega [rad/s],Uout [mV],T [K]\n");
    let rad = std::f64::consts::PI / 180.0;
    for r in &rows {
        text.push_str(&format!(
            "{},{},{},{},{}\n",
            r.time_s * 1e3,
            r.command_dps * rad,
            r.rate_dps * rad,
            r.voltage_v * 1e3,
            r.temp_c + 273.15
        ));
    }
    let si = write(dir.path(), "si.csv", &text);
    let a = points(
        dir.path(),
        "a.csv",
        &["--turntable", plain.to_str().unwrap()],
    );
    let b = points(dir.path(), "b.csv", &["--turntable", si.to_str().unwrap()]);
    assert_eq!(a.len(), b.len());
    for (p, q) in a.iter().zip(&b) {
        // Unrounded values in b, six decimals in a: agreement to the rounding.
        assert!((p.rate_dps - q.rate_dps).abs() < 1e-5, "{p:?} {q:?}");
        assert!((p.voltage_v - q.voltage_v).abs() < 1e-6, "{p:?} {q:?}");
        assert!(
            (p.temperature_c - q.temperature_c).abs() < 1e-5,
            "{p:?} {q:?}"
        );
        assert!((p.command_dps.unwrap() - q.command_dps.unwrap()).abs() < 1e-9);
    }
}
