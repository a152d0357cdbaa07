//! `fogcal export --format record|evaluator`, `fogcal record verify` and `fogcal apply`
//! with a record, run as the real binary in a temp dir.

use crate::common;

use std::fs;
use std::path::Path;

use assert_cmd::cargo::cargo_bin_cmd;
use fogcal::firmware::{Record, model_id_hex};
use predicates::str::contains;

fn fogcal(dir: &Path, args: &[&str]) -> assert_cmd::assert::Assert {
    cargo_bin_cmd!("fogcal")
        .current_dir(dir)
        .args(args)
        .assert()
}

/// The bundled sample session's auto model, `dir/model.json` (as the README fits it).
fn sample_model(dir: &Path) {
    let m = common::sample_points_file(dir, "modelling");
    let v = common::sample_points_file(dir, "verification");
    common::training_command("fit", &m, &v)
        .current_dir(dir)
        .args(["--spread", "auto", "--goal", "auto", "--out", "model.json"])
        .assert()
        .success();
}

#[test]
fn the_sample_models_record_is_at_most_512_bytes_and_verify_reads_its_identity() {
    let dir = tempfile::tempdir().unwrap();
    sample_model(dir.path());
    let out = fogcal(
        dir.path(),
        &[
            "export",
            "--model",
            "model.json",
            "--format",
            "record",
            "--out",
            "rec",
            "--hex-address",
            "0x08060000",
        ],
    )
    .success()
    .stdout(contains("float32 bound"));
    let printed = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let bytes = fs::read(dir.path().join("rec/calibration.bin")).unwrap();
    assert!(bytes.len() <= 512, "{} bytes", bytes.len());
    let id = model_id_hex(&Record::parse(&bytes).unwrap().model_id());
    assert!(printed.contains(&id), "{printed}");
    fogcal(dir.path(), &["record", "verify", "rec/calibration.bin"])
        .success()
        .stdout(contains("valid calibration record"))
        .stdout(contains(id.as_str()))
        .stdout(contains("out of range       clamp"))
        .stdout(contains("4 of 4 agree"));
    // The C array holds the same bytes; the HEX starts with the sector's upper address.
    let c = fs::read_to_string(dir.path().join("rec/calibration_record.c")).unwrap();
    assert!(c.contains(&format!("fogcal_calibration_record[{}]", bytes.len())));
    assert_eq!(c.matches("0x").count(), bytes.len());
    let hex = fs::read_to_string(dir.path().join("rec/calibration.hex")).unwrap();
    assert!(hex.starts_with(":020000040806"), "{hex}");
    assert!(hex.ends_with(":00000001FF\n"));
}

#[test]
fn verify_refuses_a_corrupted_dump_naming_the_offset() {
    let dir = tempfile::tempdir().unwrap();
    sample_model(dir.path());
    fogcal(
        dir.path(),
        &[
            "export",
            "--model",
            "model.json",
            "--format",
            "record",
            "--out",
            "rec",
        ],
    )
    .success();
    let mut bytes = fs::read(dir.path().join("rec/calibration.bin")).unwrap();
    bytes[130] ^= 0x04;
    fs::write(dir.path().join("dump.bin"), &bytes).unwrap();
    fogcal(dir.path(), &["record", "verify", "dump.bin"])
        .failure()
        .stderr(contains("dump.bin: not a valid calibration record"))
        .stderr(contains("CRC-32"));
    fs::write(dir.path().join("blank.bin"), [0xFFu8; 512]).unwrap();
    fogcal(dir.path(), &["record", "verify", "blank.bin"])
        .failure()
        .stderr(contains("magic"));
}

#[test]
fn apply_with_the_record_agrees_with_apply_with_the_model_file_within_the_bound() {
    let dir = tempfile::tempdir().unwrap();
    sample_model(dir.path());
    fogcal(
        dir.path(),
        &[
            "export",
            "--model",
            "model.json",
            "--format",
            "record",
            "--out",
            "rec",
            "--out-of-range",
            "extrapolate",
        ],
    )
    .success();
    let bound = Record::parse(&fs::read(dir.path().join("rec/calibration.bin")).unwrap())
        .unwrap()
        .identity
        .f32_bound_dps;
    for (model, out) in [("model.json", "a.csv"), ("rec/calibration.bin", "b.csv")] {
        fogcal(
            dir.path(),
            &[
                "apply",
                "--model",
                model,
                "--input",
                "verification.csv",
                "--out",
                out,
            ],
        )
        .success();
    }
    let rates = |name: &str| -> Vec<f64> {
        let text = fs::read_to_string(dir.path().join(name)).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let k = header.iter().position(|h| *h == "rate_est_dps").unwrap();
        lines
            .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
            .collect()
    };
    let (a, b) = (rates("a.csv"), rates("b.csv"));
    assert_eq!(a.len(), 162);
    // The verification plateaus lie within the in-range box, where the bound holds.
    for (x, y) in a.iter().zip(&b) {
        assert!(
            (x - y).abs() <= f64::from(bound),
            "{x} vs {y}, bound {bound}"
        );
    }
}

#[test]
fn the_evaluator_export_needs_no_model_and_refuses_record_flags_elsewhere() {
    let dir = tempfile::tempdir().unwrap();
    fogcal(
        dir.path(),
        &["export", "--format", "evaluator", "--out", "ev"],
    )
    .success();
    for f in ["fogcal_status.h", "fogcal_eval.h", "fogcal_eval.c"] {
        assert!(dir.path().join("ev").join(f).exists(), "{f}");
    }
    fogcal(
        dir.path(),
        &[
            "export",
            "--model",
            "m.json",
            "--format",
            "c",
            "--out",
            "x",
            "--hex-address",
            "0",
        ],
    )
    .failure()
    .stderr(contains("--hex-address belongs to --format record"));
}

#[test]
fn fit_and_job_files_carry_the_serial_and_the_policy_into_the_record() {
    let dir = tempfile::tempdir().unwrap();
    let m = common::sample_points_file(dir.path(), "modelling");
    let v = common::sample_points_file(dir.path(), "verification");
    common::training_command("fit", &m, &v)
        .current_dir(dir.path())
        .args([
            "--serial",
            "SN-0042",
            "--out-of-range",
            "nan",
            "--out",
            "model.json",
        ])
        .assert()
        .success();
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("model.json")).unwrap()).unwrap();
    assert_eq!(json["out_of_range"], "nan");
    assert_eq!(json["provenance"]["serial"], "SN-0042");
    fogcal(
        dir.path(),
        &[
            "export",
            "--model",
            "model.json",
            "--format",
            "record",
            "--out",
            "rec",
        ],
    )
    .success()
    .stdout(contains("serial \"SN-0042\", out-of-range nan"));
    // `export --out-of-range` overrides the model file's policy.
    fogcal(
        dir.path(),
        &[
            "export",
            "--model",
            "model.json",
            "--format",
            "record",
            "--out",
            "rec2",
            "--out-of-range",
            "clamp",
        ],
    )
    .success();
    fogcal(dir.path(), &["record", "verify", "rec2/calibration.bin"])
        .success()
        .stdout(contains("SN-0042"))
        .stdout(contains("out of range       clamp"));

    // A job: `job new --out-of-range`, then `[outputs] record` and `evaluator`.
    fogcal(
        dir.path(),
        &[
            "job",
            "new",
            "--modelling",
            "modelling.csv",
            "--verification",
            "verification.csv",
            "--out-dir",
            "out",
            "--serial",
            "SN-7",
            "--out-of-range",
            "extrapolate",
            "--out",
            "job.toml",
        ],
    )
    .success();
    let job = fs::read_to_string(dir.path().join("job.toml")).unwrap();
    assert!(job.contains("out_of_range = \"extrapolate\""), "{job}");
    let job = job
        .replace("record = false", "record = true")
        .replace("evaluator = false", "evaluator = true")
        .replace(
            "out_of_range = \"extrapolate\"",
            "out_of_range = \"extrapolate\"\nc_prefix = \"gx\"",
        );
    fs::write(dir.path().join("job.toml"), job).unwrap();
    fogcal(dir.path(), &["run", "job.toml"]).success();
    for f in [
        "record/calibration.bin",
        "record/vectors.csv",
        "evaluator/fogcal_eval.c",
        "gx_model.h",
        "gx_model.c",
        "fogcal_status.h",
    ] {
        assert!(dir.path().join("out").join(f).exists(), "{f}");
    }
    fogcal(
        dir.path(),
        &["record", "verify", "out/record/calibration.bin"],
    )
    .success()
    .stdout(contains("SN-7"))
    .stdout(contains("out of range       extrapolate"));
}
