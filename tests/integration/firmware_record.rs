//! Calibration records and the C evaluator: the Rust reader and float32 evaluator
//! against the model file, and `fogcal_eval.c` compiled for the host under
//! ASan/UBSan, for a Cortex-M4F and for ARM hard-float Linux run under qemu-arm,
//! against the record's `vectors.csv`.

use crate::model_support;

use std::path::Path;
use std::process::Command;

use fogcal::firmware::files::{EVALUATOR_FILES, RecordOptions, write_evaluator, write_record};
use fogcal::firmware::{
    OutOfRange, Record, RecordError, Status, build, crc32, eval, in_range_box, parse_vectors,
};
use fogcal::fsio::Overwrite;
use fogcal::model_file::{CalibrationModel, InputMode, Target};

/// `name` if it runs; when it is missing, `None` with a message, or a failure when CI
/// is set (CI installs it: scripts/install-system-deps.sh).
fn tool(name: &'static str, what: &str) -> Option<&'static str> {
    let found = Command::new(name).arg("--version").output();
    if found.is_ok_and(|o| o.status.success()) {
        return Some(name);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{name} is missing but CI is set: scripts/install-system-deps.sh installs it ({what})"
    );
    eprintln!("skipping {what}: no {name} on this machine");
    None
}

/// The records the tests use: a plain network (clamp), a network on a cubic trend
/// (extrapolate) and the same with the nan policy, and networks on the physical trend
/// (trend kind 2) for the error target (clamp; the trend subtracts the nominal rate)
/// and the rate target (nan; it does not).
fn models() -> Vec<(CalibrationModel, OutOfRange)> {
    let plain = model_support::trained(Target::Error, InputMode::Scaled);
    let trend = model_support::trained_with(Target::Error, InputMode::Scaled, Some(3));
    let physical_error = model_support::trained_physical(Target::Error, InputMode::Scaled, 2);
    let physical_rate = model_support::trained_physical(Target::Rate, InputMode::Scaled, 2);
    vec![
        (plain, OutOfRange::Clamp),
        (trend.clone(), OutOfRange::Extrapolate),
        (trend, OutOfRange::Nan),
        (physical_error, OutOfRange::Clamp),
        (physical_rate, OutOfRange::Nan),
    ]
}

fn run(cmd: &mut Command, what: &str) -> String {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{what} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn a_record_reads_back_as_written_and_agrees_with_its_model_file_within_its_bound() {
    for (model, policy) in models() {
        let built = build(&model, Some(policy)).unwrap();
        let bytes = built.record.to_bytes();
        assert_eq!(bytes.len(), built.record.len());
        let back = Record::parse(&bytes).unwrap();
        // Bytes, not structs: the unmeasured verification figures are NaN.
        assert_eq!(back.to_bytes(), bytes);
        assert_eq!(back.eval, built.record.eval);
        let bound = f64::from(back.identity.f32_bound_dps);
        assert!(bound > 0.0 && bound < 1e-2, "bound {bound}");
        // A grid offset from the bound's own grids, inside the in-range box.
        let [u0, u1, t0, t1] = in_range_box(&model);
        for i in 0..=37 {
            for j in 0..=23 {
                let u = (u0 + (u1 - u0) * f64::from(i) / 37.0) as f32;
                let t = (t0 + (t1 - t0) * f64::from(j) / 23.0) as f32;
                let (rate, status) = eval::<false>(&back.eval, u, t);
                if status != Status::Ok {
                    continue; // the f32 rounding of an edge can fall outside
                }
                let exact = model.rate_est_dps(f64::from(u), f64::from(t));
                assert!(
                    (f64::from(rate) - exact).abs() <= bound,
                    "at ({u}, {t}): record {rate}, model {exact}, bound {bound}"
                );
            }
        }
    }
}

#[test]
fn out_of_range_inputs_follow_the_policy_and_non_finite_inputs_are_invalid() {
    for (model, policy) in models() {
        let e = build(&model, Some(policy)).unwrap().record.eval;
        let [u0, u1, t0, t1] = e.range;
        let (u_mid, t_mid) = ((u0 + u1) / 2.0, (t0 + t1) / 2.0);
        let (rate, status) = eval::<false>(&e, u_mid, 273.0);
        match policy {
            OutOfRange::Clamp => {
                assert_eq!(status, Status::Clamped);
                assert_eq!(rate, eval::<false>(&e, u_mid, t1).0);
            }
            OutOfRange::Extrapolate => {
                assert_eq!(status, Status::OutOfRange);
                let exact = model.rate_est_dps(f64::from(u_mid), 273.0);
                assert!((f64::from(rate) - exact).abs() <= 1e-3 * exact.abs().max(1.0));
            }
            OutOfRange::Nan => {
                assert_eq!(status, Status::OutOfRange);
                assert!(rate.is_nan());
            }
        }
        for (u, t) in [(f32::NAN, t_mid), (u_mid, f32::NAN), (u_mid, f32::INFINITY)] {
            let (rate, status) = eval::<false>(&e, u, t);
            assert_eq!(status, Status::InvalidInput);
            assert!(rate.is_nan());
        }
        let _ = t0;
    }
}

/// `bytes` with `edit` applied and the CRC recomputed, so that a later check is hit.
fn edited(bytes: &[u8], edit: impl Fn(&mut Vec<u8>)) -> Vec<u8> {
    let mut b = bytes.to_vec();
    edit(&mut b);
    let n = b.len() - 4;
    let crc = crc32(&b[..n]);
    b[n..].copy_from_slice(&crc.to_le_bytes());
    b
}

#[test]
fn refuses_a_wrong_magic_version_length_crc_nan_coefficient_and_inverted_range() {
    let (model, policy) = models().remove(1);
    let bytes = build(&model, Some(policy)).unwrap().record.to_bytes();
    let err = |b: &[u8]| Record::parse(b).unwrap_err();
    let mut magic = bytes.clone();
    magic[0] = b'X';
    assert!(matches!(err(&magic), RecordError::BadMagic { .. }));
    let version = edited(&bytes, |b| b[4] = 2);
    assert_eq!(err(&version), RecordError::BadVersion { found: 2 });
    assert!(matches!(
        err(&bytes[..bytes.len() - 1]),
        RecordError::BadLength {
            field: "length",
            ..
        }
    ));
    let mut crc = bytes.clone();
    crc[100] ^= 0x10;
    assert!(matches!(err(&crc), RecordError::BadCrc { offset, .. } if offset == bytes.len() - 4));
    // The first trend coefficient, after the 16 bytes of trend scaling at 120.
    let nan = edited(&bytes, |b| {
        b[136..140].copy_from_slice(&f32::NAN.to_le_bytes())
    });
    let e = err(&nan);
    assert!(
        matches!(&e, RecordError::BadNumber { offset: 136, field, .. } if field == "trend coefficient #0"),
        "{e}"
    );
    assert!(e.to_string().contains("offset 136"), "{e}");
    let inverted = edited(&bytes, |b| {
        let (lo, hi) = (b[72..76].to_vec(), b[76..80].to_vec());
        b[72..76].copy_from_slice(&hi);
        b[76..80].copy_from_slice(&lo);
    });
    assert!(matches!(
        err(&inverted),
        RecordError::InvertedRange { offset: 72, .. }
    ));
}

#[test]
fn every_single_bit_flip_is_refused_by_the_reader() {
    // A plain network, and one on the physical trend (trend kind 2).
    for k in [0, 3] {
        let (model, policy) = models().remove(k);
        let bytes = build(&model, Some(policy)).unwrap().record.to_bytes();
        for bit in 0..8 * bytes.len() {
            let mut b = bytes.clone();
            b[bit / 8] ^= 1 << (bit % 8);
            assert!(
                Record::parse(&b).is_err(),
                "record {k}: bit {bit} flipped was accepted"
            );
        }
    }
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        /// Arbitrary bytes, and a valid record with bytes overwritten (CRC fixed up
        /// so that the checks after it run), never make the reader panic.
        #[test]
        fn the_reader_never_panics(
            junk in proptest::collection::vec(any::<u8>(), 0..600),
            edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..8),
        ) {
            let _ = Record::parse(&junk);
            let (model, policy) = models().remove(1);
            let bytes = build(&model, Some(policy)).unwrap().record.to_bytes();
            let b = edited(&bytes, |b| {
                for &(at, v) in &edits {
                    let n = b.len() - 4;
                    b[at % n] = v;
                }
            });
            let _ = Record::parse(&b);
        }
    }
}

/// Write each record and the evaluator into `dir/k/`; the directories.
fn write_all(dir: &Path) -> Vec<std::path::PathBuf> {
    write_evaluator(&dir.join("eval"), Overwrite::Refuse).unwrap();
    models()
        .into_iter()
        .enumerate()
        .map(|(k, (model, policy))| {
            let d = dir.join(format!("rec{k}"));
            let options = RecordOptions {
                out_of_range: Some(policy),
                hex_address: 0,
            };
            write_record(&model, &d, options, Overwrite::Refuse).unwrap();
            d
        })
        .collect()
}

/// Check a driver's output against the record's vectors.
fn check_output(out: &str, rec_dir: &Path, what: &str) {
    let record = Record::parse(&std::fs::read(rec_dir.join("calibration.bin")).unwrap()).unwrap();
    let bound = record.identity.f32_bound_dps;
    let bits = 8 * record.len();
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("open 0"), "{what}");
    assert_eq!(lines.next(), Some("self_test 0"), "{what}");
    assert_eq!(
        lines.next(),
        Some(format!("flips {bits} of {bits} refused").as_str()),
        "{what}"
    );
    let text = std::fs::read_to_string(rec_dir.join("vectors.csv")).unwrap();
    let vectors = parse_vectors(&text).unwrap();
    let got: Vec<&str> = lines.collect();
    assert_eq!(got.len(), vectors.len(), "{what}");
    for ((u, t, rate, status), line) in vectors.iter().zip(got) {
        let (r, s) = line.split_once(' ').unwrap();
        let r: f32 = if r.eq_ignore_ascii_case("nan") || r.eq_ignore_ascii_case("-nan") {
            f32::NAN
        } else {
            r.parse().unwrap()
        };
        assert_eq!(s, status.code().to_string(), "{what}: status at ({u}, {t})");
        if rate.is_nan() {
            assert!(r.is_nan(), "{what}: ({u}, {t}) gave {r}, expected NaN");
        } else {
            assert!(
                (r - rate).abs() <= bound,
                "{what}: ({u}, {t}) gave {r}, expected {rate} within {bound}"
            );
        }
    }
}

const DRIVER: &str = include_str!("firmware_c/record_driver.c");
const PROBE: &str = include_str!("firmware_c/size_probe.c");

const STRICT: [&str; 7] = [
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-pedantic",
    "-Werror",
    "-Wdouble-promotion",
    "-Wfloat-conversion",
];

#[test]
fn the_c_evaluator_reproduces_the_vectors_on_the_host_under_asan_and_ubsan() {
    let Some(cc) = tool("cc", "the host build of the C evaluator") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let recs = write_all(dir.path());
    let ev = dir.path().join("eval");
    std::fs::write(ev.join("driver.c"), DRIVER).unwrap();
    run(
        Command::new(cc)
            .current_dir(&ev)
            .args(STRICT)
            .args([
                "-O1",
                "-g",
                "-fsanitize=address,undefined",
                "-fno-sanitize-recover=all",
            ])
            .args([
                "-ffp-contract=off",
                EVALUATOR_FILES[2],
                "driver.c",
                "-lm",
                "-o",
                "driver",
            ]),
        "compiling the evaluator with sanitizers",
    );
    for (k, rec) in recs.iter().enumerate() {
        let out = run(
            Command::new(ev.join("driver"))
                .arg(rec.join("calibration.bin"))
                .arg(rec.join("vectors.csv")),
            "the host driver",
        );
        check_output(&out, rec, &format!("host, record {k}"));
    }
}

#[test]
fn the_evaluator_builds_for_a_cortex_m4f_without_software_double_in_under_3_kb() {
    let Some(gcc) = tool("arm-none-eabi-gcc", "the Cortex-M4F build of the evaluator") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let ev = dir.path().join("eval");
    write_evaluator(&ev, Overwrite::Refuse).unwrap();
    std::fs::write(ev.join("probe.c"), PROBE).unwrap();
    let m4f = [
        "-mcpu=cortex-m4",
        "-mthumb",
        "-mfpu=fpv4-sp-d16",
        "-mfloat-abi=hard",
        "-Os",
        "-ffunction-sections",
        "-fdata-sections",
        "-c",
    ];
    for src in [EVALUATOR_FILES[2], "probe.c"] {
        run(
            Command::new(gcc)
                .current_dir(&ev)
                .args(STRICT)
                .args(m4f)
                .arg(src),
            &format!("arm-none-eabi-gcc {src}"),
        );
    }
    let nm = run(
        Command::new("arm-none-eabi-nm")
            .current_dir(&ev)
            .arg("fogcal_eval.o"),
        "arm-none-eabi-nm",
    );
    assert!(
        !nm.contains("__aeabi_d"),
        "software double in the evaluator:\n{nm}"
    );
    let size = run(
        Command::new("arm-none-eabi-size")
            .current_dir(&ev)
            .arg("fogcal_eval.o"),
        "arm-none-eabi-size",
    );
    let text: u64 = size
        .lines()
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    eprintln!("fogcal_eval.o for a Cortex-M4F (-Os): {text} bytes of code\n{size}");
    assert!(text <= 3072, "{text} bytes of code, target 3 kB:\n{size}");
}

#[test]
fn the_vectors_run_on_arm_hard_float_arithmetic_under_qemu() {
    let Some(gcc) = tool(
        "arm-linux-gnueabihf-gcc",
        "the ARM hard-float run of the vectors",
    ) else {
        return;
    };
    let Some(qemu) = tool("qemu-arm", "the ARM hard-float run of the vectors") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let recs = write_all(dir.path());
    let ev = dir.path().join("eval");
    std::fs::write(ev.join("driver.c"), DRIVER).unwrap();
    run(
        Command::new(gcc)
            .current_dir(&ev)
            .args(STRICT)
            .args(["-O2", "-static", "-mfpu=vfpv4", "-mfloat-abi=hard"])
            .args([EVALUATOR_FILES[2], "driver.c", "-lm", "-o", "driver-arm"]),
        "arm-linux-gnueabihf-gcc",
    );
    for (k, rec) in recs.iter().enumerate() {
        let out = run(
            Command::new(qemu)
                .arg(ev.join("driver-arm"))
                .arg(rec.join("calibration.bin"))
                .arg(rec.join("vectors.csv")),
            "qemu-arm driver",
        );
        check_output(&out, rec, &format!("qemu-arm, record {k}"));
    }
}
