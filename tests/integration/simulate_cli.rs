//! `fogcal simulate`, run as the real binary.

use std::fs;
use std::path::Path;

use assert_cmd::Command;
use predicates::str::contains;

const FILES: [&str; 5] = [
    "modelling_turntable.csv",
    "modelling_thermostat.csv",
    "verification_turntable.csv",
    "verification_thermostat.csv",
    "truth.json",
];

/// `fogcal simulate --out OUT EXTRA…`, ready to run.
fn simulate(out: &Path, extra: &[&str]) -> Command {
    let mut cmd = assert_cmd::cargo::cargo_bin_cmd!("fogcal");
    cmd.arg("simulate").arg("--out").arg(out).args(extra);
    cmd
}

#[test]
fn writes_both_runs_logs_with_headers_and_the_truth() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("session");
    simulate(&out, &["--seed", "4"])
        .assert()
        .success()
        .stdout(contains("modelling: 135 plateaus"))
        .stdout(contains("verification: 162 plateaus"));
    for f in FILES {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let tt = fs::read_to_string(out.join("modelling_turntable.csv")).unwrap();
    assert_eq!(
        tt.lines().next(),
        Some("time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]")
    );
    let th = fs::read_to_string(out.join("verification_thermostat.csv")).unwrap();
    assert_eq!(
        th.lines().next(),
        Some("time [s],setpoint [°C],T_chamber [°C]")
    );
    let truth = fs::read_to_string(out.join("truth.json")).unwrap();
    let truth = fogcal::sim::SessionTruth::from_json(&truth).unwrap();
    assert_eq!(truth.seed, 4);
    assert_eq!(tt.lines().count() as u64, truth.runs[0].turntable_rows + 1);
}

#[test]
fn refuses_to_overwrite_an_existing_session_without_force_and_leaves_it_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    simulate(out, &["--seed", "1"]).assert().success();
    let before: Vec<Vec<u8>> = FILES
        .iter()
        .map(|f| fs::read(out.join(f)).unwrap())
        .collect();
    simulate(out, &["--seed", "2"])
        .assert()
        .failure()
        .stderr(contains("file exists"))
        .stderr(contains("--force"));
    let after: Vec<Vec<u8>> = FILES
        .iter()
        .map(|f| fs::read(out.join(f)).unwrap())
        .collect();
    assert!(before == after, "an existing file changed");
    simulate(out, &["--seed", "2", "--force"])
        .assert()
        .success();
    let truth = fs::read_to_string(out.join("truth.json")).unwrap();
    assert!(truth.contains("\"seed\": 2"));
}

#[test]
fn writes_nothing_when_only_the_last_file_is_in_the_way() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    fs::write(out.join("truth.json"), b"precious").unwrap();
    simulate(out, &[])
        .assert()
        .failure()
        .stderr(contains("truth.json: file exists"));
    assert_eq!(fs::read(out.join("truth.json")).unwrap(), b"precious");
    assert_eq!(fs::read_dir(out).unwrap().count(), 1, "a log was written");
}

#[test]
fn rejects_a_zero_sample_rate_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    simulate(&out, &["--rate-hz", "0"])
        .assert()
        .failure()
        .stderr(contains("sample_rate_hz = 0"));
    assert!(!out.exists());
}

#[test]
fn the_alternate_gyro_and_sample_rate_are_selectable() {
    let dir = tempfile::tempdir().unwrap();
    simulate(dir.path(), &["--gyro", "alt", "--rate-hz", "50"])
        .assert()
        .success();
    let truth = fs::read_to_string(dir.path().join("truth.json")).unwrap();
    let truth = fogcal::sim::SessionTruth::from_json(&truth).unwrap();
    assert_eq!(truth.gyro.name, "alternate");
    assert_eq!(truth.plan.sample_rate_hz, 50.0);
    // 8 s holds at 50 Hz.
    assert!(
        truth.runs[0]
            .plateaus
            .iter()
            .all(|p| (399..=401).contains(&p.samples))
    );
}

#[test]
fn regenerating_the_sample_session_reproduces_the_committed_files_byte_for_byte() {
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("sample_data");
    let dir = tempfile::tempdir().unwrap();
    simulate(dir.path(), &["--seed", "2015"]).assert().success();
    for f in FILES {
        let want = fs::read(committed.join(f)).unwrap();
        let got = fs::read(dir.path().join(f)).unwrap();
        assert!(
            want == got,
            "sample_data/{f} differs from `fogcal simulate --out sample_data --seed 2015`; \
             regenerate it with that command (with --force) and commit it"
        );
    }
}
