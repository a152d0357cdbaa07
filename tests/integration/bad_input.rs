//! Every malformed input makes `fogcal points` fail with a message naming the file,
//! the line and the column (or header) and what was expected; nothing is written and
//! the input is left as it was.

use assert_cmd::cargo::cargo_bin_cmd;
use predicates::str::contains;

const HEADER: &str = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]\n";

/// A valid log of 300 rows at 20 Hz (one plateau at 10 deg/s, with a little noise
/// on the measured rate and the voltage, as a real log has), then `tail`.
fn log_with(tail: &str) -> Vec<u8> {
    let mut s = String::from(HEADER);
    for i in 0..300 {
        s.push_str(&format!(
            "{},10,{},{},20\n",
            f64::from(i) / 20.0,
            10.0 + 0.001 * f64::from(i % 5),
            0.1 + 1e-5 * f64::from(i % 7)
        ));
    }
    s.push_str(tail);
    s.into_bytes()
}

/// Run `fogcal points` on `turntable` (plus `extra` arguments) and check it fails with
/// every piece of `expected` on stderr, writes no output and leaves the input intact.
fn fails(name: &str, turntable: &[u8], extra: &[&str], expected: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join(name);
    std::fs::write(&input, turntable).unwrap();
    let out = dir.path().join("points.csv");
    let mut assert = cargo_bin_cmd!("fogcal")
        .current_dir(dir.path())
        .args(["points", "--turntable", name, "--out", "points.csv"])
        .args(extra)
        .assert()
        .failure()
        .stderr(contains("fogcal: error: "));
    for piece in expected {
        assert = assert.stderr(contains(*piece));
    }
    assert!(!out.exists(), "{name}: an output file was written");
    assert_eq!(
        std::fs::read(&input).unwrap(),
        turntable,
        "{name}: input changed"
    );
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(left.len(), 1, "{name}: stray files {left:?}");
}

#[test]
fn an_empty_file() {
    fails(
        "empty.csv",
        b"",
        &[],
        &["empty.csv: empty file; expected a header line"],
    );
}

#[test]
fn a_file_with_only_a_header() {
    fails(
        "head.csv",
        HEADER.as_bytes(),
        &[],
        &["head.csv:1: header only; expected data rows"],
    );
}

#[test]
fn a_non_numeric_cell() {
    fails(
        "text.csv",
        &log_with("15,10,10,ten,20\n"),
        &[],
        &["text.csv:302, column 'u [V]': expected a number, found 'ten'"],
    );
}

#[test]
fn a_short_row_and_a_long_row() {
    fails(
        "short.csv",
        &log_with("15,10,10,0.1\n"),
        &[],
        &["short.csv:302: expected 5 fields as in the header (line 1), found 4"],
    );
    fails(
        "long.csv",
        &log_with("15,10,10,0.1,20,7\n"),
        &[],
        &["long.csv:302: expected 5 fields as in the header (line 1), found 6"],
    );
}

#[test]
fn nan_and_infinity() {
    fails(
        "nan.csv",
        &log_with("15,10,NaN,0.1,20\n"),
        &[],
        &["nan.csv:302, column 'rate [deg/s]': expected a finite number, found 'NaN'"],
    );
    fails(
        "inf.csv",
        &log_with("15,10,10,0.1,-inf\n"),
        &[],
        &["inf.csv:302, column 'T_gyro [°C]': expected a finite number, found '-inf'"],
    );
}

#[test]
fn time_going_backwards() {
    fails(
        "back.csv",
        &log_with("14.9,10,10,0.1,20\n"),
        &[],
        &["back.csv:302, column 'time [s]': time goes backwards: 14.9 s after 14.95 s on line 301"],
    );
}

#[test]
fn a_duplicate_column() {
    let text = "time,rate,u,rate,T\n0,1,2,3,4\n";
    fails(
        "dup.csv",
        text.as_bytes(),
        &[],
        &["dup.csv:1: duplicate column 'rate' (columns 2 and 4); expected unique names"],
    );
}

#[test]
fn a_missing_column() {
    let text = "time [s],rate_cmd [deg/s],rate [deg/s],T_gyro [°C]\n0,1,2,3\n";
    fails(
        "nou.csv",
        text.as_bytes(),
        &[],
        &[
            "nou.csv:1: no column for the gyro output voltage; the columns are 'time [s]', \
         'rate_cmd [deg/s]', 'rate [deg/s]', 'T_gyro [°C]'; name it with --voltage-col",
        ],
    );
}

#[test]
fn binary_garbage() {
    let mut bytes = b"\x7fELF\x02\x01\x01\x00\x00\x00\x00".to_vec();
    bytes.extend((0..5000u32).map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8));
    fails(
        "fogcal.bin",
        &bytes,
        &[],
        &["fogcal.bin:1: not a text CSV file"],
    );
}

#[test]
fn an_unterminated_quote() {
    fails(
        "quote.csv",
        &log_with("15,10,\"10,0.1,20\n15.05,10,10,0.1,20\n"),
        &[],
        &["quote.csv:302: unterminated quote; expected a closing '\"' on the same line"],
    );
}

#[test]
fn a_mapping_that_names_a_column_not_in_the_file() {
    fails(
        "map.csv",
        &log_with(""),
        &["--voltage-col", "Uout"],
        &[
            "map.csv:1: no column named 'Uout' (given for the gyro output voltage with --voltage-col)",
            "the columns are 'time [s]', 'rate_cmd [deg/s]', 'rate [deg/s]', 'u [V]', 'T_gyro [°C]'",
        ],
    );
}

#[test]
fn no_temperature_at_all() {
    let text = "time,cmd,rate,u\n0,1,1,0.1\n";
    fails(
        "notemp.csv",
        text.as_bytes(),
        &[],
        &["notemp.csv:1: no temperature", "--temp-col", "--thermostat"],
    );
}

#[test]
fn a_thermostat_log_that_does_not_cover_the_turntable_log() {
    let dir = tempfile::tempdir().unwrap();
    let th = dir.path().join("chamber.csv");
    std::fs::write(
        &th,
        (2..=10).fold(
            String::from("time [s],setpoint [°C],T_chamber [°C]\n"),
            |s, t| s + &format!("{t},20,20\n"),
        ),
    )
    .unwrap();
    let text = "time,cmd,rate,u\n0,1,1,0.1\n5,1,1,0.1\n14.95,1,1,0.1\n";
    fails(
        "short_th.csv",
        text.as_bytes(),
        &["--thermostat", th.to_str().unwrap()],
        &[
            "covers 2…10 s but turntable log short_th.csv spans 0…14.95 s",
            "(first sample outside at short_th.csv:2, column 'time')",
        ],
    );
}

#[test]
fn a_log_without_any_plateau() {
    fails(
        "ramp.csv",
        &log_with(""),
        &["--min-dwell-s", "100"],
        &["ramp.csv: no rate plateaus found in 300 rows (1 too short)"],
    );
}

#[test]
fn an_existing_output_is_not_replaced_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("ok.csv");
    std::fs::write(&input, log_with("")).unwrap();
    let out = dir.path().join("points.csv");
    std::fs::write(&out, "precious").unwrap();
    let run = |force: bool| {
        let mut cmd = cargo_bin_cmd!("fogcal");
        cmd.args(["points", "--turntable"])
            .arg(&input)
            .arg("--out")
            .arg(&out);
        if force {
            cmd.arg("--force");
        }
        cmd.assert()
    };
    run(false)
        .failure()
        .stderr(contains("file exists; not overwriting it (use --force"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious");
    run(true).success();
    let points = fogcal::points::table::read_points_file(&out).unwrap();
    assert_eq!(points.len(), 1);
    assert_eq!(points[0].samples, 300 - 20);
}
