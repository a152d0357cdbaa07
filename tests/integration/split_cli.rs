//! `fogcal split`, run as the real binary on small hand-made points files.

use std::fs;
use std::path::{Path, PathBuf};

use assert_cmd::cargo::cargo_bin_cmd;
use fogcal::points::SetRole;
use fogcal::points::table::read_points_file;
use predicates::str::contains;

/// A points file of `n` points cycling through −30, −20, …, 50 °C, rate = index.
fn points_file(dir: &Path, name: &str, n: usize) -> PathBuf {
    let mut s = String::from(
        "# made by a test\ntemperature_c,rate_dps,voltage_v,voltage_std_v,samples,t_start_s,t_end_s\n",
    );
    for i in 0..n {
        let t = -30.0 + 10.0 * (i % 9) as f64 + 0.3;
        s.push_str(&format!(
            "{t},{i},{},0.001,100,{},{}\n",
            0.008 * i as f64,
            10 * i,
            10 * i + 5
        ));
    }
    let path = dir.join(name);
    fs::write(&path, s).unwrap();
    path
}

fn split(dir: &Path, args: &[&str]) -> assert_cmd::assert::Assert {
    cargo_bin_cmd!("fogcal")
        .current_dir(dir)
        .arg("split")
        .args(args)
        .assert()
}

/// (modelling, verification) counts of a written points file.
fn counts(path: &Path) -> (usize, usize) {
    let p = read_points_file(path).unwrap();
    let m = p
        .iter()
        .filter(|q| q.set == Some(SetRole::Modelling))
        .count();
    let v = p
        .iter()
        .filter(|q| q.set == Some(SetRole::Verification))
        .count();
    assert_eq!(m + v, p.len(), "every point has a set");
    (m, v)
}

#[test]
fn separate_runs_mark_the_two_files_and_record_the_strategy() {
    let dir = tempfile::tempdir().unwrap();
    points_file(dir.path(), "m.csv", 135);
    points_file(dir.path(), "v.csv", 162);
    split(
        dir.path(),
        &[
            "--points",
            "m.csv",
            "--verification",
            "v.csv",
            "--strategy",
            "separate",
            "--out",
            "s.csv",
        ],
    )
    .success()
    .stdout(contains("135 modelling, 162 verification of 297 points"));
    let out = dir.path().join("s.csv");
    assert_eq!(counts(&out), (135, 162));
    let text = fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("# split: {\"kind\":\"separate_runs\"}"),
        "{text}"
    );
    assert!(text.contains("m.csv + v.csv"), "{text}");
    // The split file is itself a valid input for `separate`, keeping its sets.
    split(
        dir.path(),
        &[
            "--points",
            "s.csv",
            "--strategy",
            "separate",
            "--out",
            "again.csv",
        ],
    )
    .success();
    assert_eq!(counts(&dir.path().join("again.csv")), (135, 162));
}

#[test]
fn every_kth_and_hold_out_give_the_expected_counts() {
    let dir = tempfile::tempdir().unwrap();
    points_file(dir.path(), "p.csv", 135);
    split(
        dir.path(),
        &[
            "--points",
            "p.csv",
            "--strategy",
            "every-kth",
            "--k",
            "5",
            "--offset",
            "2",
            "--out",
            "k.csv",
        ],
    )
    .success();
    assert_eq!(counts(&dir.path().join("k.csv")), (108, 27));
    // 135 points over 9 temperatures: 15 at each; hold out −30 and 20 °C (±2 °C).
    split(
        dir.path(),
        &[
            "--points",
            "p.csv",
            "--strategy",
            "hold-out",
            "--hold-out-temps",
            "-30,20",
            "--out",
            "h.csv",
        ],
    )
    .success();
    assert_eq!(counts(&dir.path().join("h.csv")), (105, 30));
    let held = read_points_file(&dir.path().join("h.csv")).unwrap();
    for p in held.iter().filter(|p| p.set == Some(SetRole::Verification)) {
        assert!((p.temperature_c + 29.7).abs() < 1e-9 || (p.temperature_c - 20.3).abs() < 1e-9);
    }
}

#[test]
fn a_seeded_random_split_is_the_same_every_time() {
    let dir = tempfile::tempdir().unwrap();
    points_file(dir.path(), "p.csv", 100);
    for out in ["a.csv", "b.csv"] {
        split(
            dir.path(),
            &[
                "--points",
                "p.csv",
                "--strategy",
                "random",
                "--fraction",
                "0.2",
                "--seed",
                "7",
                "--out",
                out,
            ],
        )
        .success();
    }
    let a = fs::read(dir.path().join("a.csv")).unwrap();
    assert_eq!(a, fs::read(dir.path().join("b.csv")).unwrap());
    assert_eq!(counts(&dir.path().join("a.csv")), (80, 20));
    split(
        dir.path(),
        &[
            "--points",
            "p.csv",
            "--strategy",
            "random",
            "--fraction",
            "0.2",
            "--seed",
            "8",
            "--out",
            "c.csv",
        ],
    )
    .success();
    assert_ne!(a, fs::read(dir.path().join("c.csv")).unwrap());
}

/// `fogcal split ARGS` fails with `message`, writes nothing and leaves p.csv as it was.
fn refuses(args: &[&str], message: &str) {
    let dir = tempfile::tempdir().unwrap();
    let input = points_file(dir.path(), "p.csv", 20);
    let before = fs::read(&input).unwrap();
    split(
        dir.path(),
        &[&["--points", "p.csv", "--out", "s.csv"], args].concat(),
    )
    .failure()
    .stderr(contains(message));
    assert!(
        !dir.path().join("s.csv").exists(),
        "{args:?}: wrote an output"
    );
    assert_eq!(fs::read(&input).unwrap(), before, "{args:?}: input changed");
}

#[test]
fn flags_of_another_strategy_and_missing_flags_are_clear_errors() {
    refuses(
        &["--strategy", "random", "--k", "3", "--fraction", "0.2"],
        "--k is only used with --strategy every-kth",
    );
    refuses(
        &["--strategy", "every-kth"],
        "--strategy every-kth needs --k N",
    );
    refuses(
        &["--strategy", "random"],
        "--strategy random needs --fraction F",
    );
    refuses(
        &["--strategy", "hold-out"],
        "--strategy hold-out needs --hold-out-temps",
    );
    refuses(
        &["--strategy", "every-kth", "--k", "4", "--seed", "1"],
        "--seed is only used with --strategy random",
    );
    refuses(
        &[
            "--strategy",
            "random",
            "--fraction",
            "0.2",
            "--verification",
            "p.csv",
        ],
        "--verification is only used with --strategy separate",
    );
    refuses(
        &["--strategy", "separate"],
        "point #0 (data row 1) has no set",
    );
    refuses(
        &["--strategy", "every-kth", "--k", "1"],
        "k = 1: expected at least 2",
    );
    refuses(
        &["--strategy", "random", "--fraction", "0.01"],
        "leaves the verification set empty (20 modelling, 0 verification points of 20)",
    );
    refuses(
        &["--strategy", "hold-out", "--hold-out-temps", "25"],
        "no point within 2 °C of 25 °C",
    );
    refuses(&["--strategy", "sideways"], "invalid value 'sideways'");
}

#[test]
fn never_overwrites_without_force_and_never_writes_over_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let input = points_file(dir.path(), "p.csv", 20);
    let before = fs::read(&input).unwrap();
    fs::write(dir.path().join("s.csv"), "precious").unwrap();
    let args = [
        "--points",
        "p.csv",
        "--strategy",
        "every-kth",
        "--k",
        "4",
        "--out",
        "s.csv",
    ];
    split(dir.path(), &args).failure().stderr(contains(
        "s.csv: file exists; not overwriting it (use --force",
    ));
    assert_eq!(
        fs::read_to_string(dir.path().join("s.csv")).unwrap(),
        "precious"
    );
    split(dir.path(), &[&args[..], &["--force"]].concat()).success();
    assert_eq!(counts(&dir.path().join("s.csv")), (15, 5));
    split(
        dir.path(),
        &[
            "--points",
            "p.csv",
            "--strategy",
            "every-kth",
            "--k",
            "4",
            "--out",
            "./p.csv",
            "--force",
        ],
    )
    .failure()
    .stderr(contains(
        "is an input file; fogcal never changes its inputs",
    ));
    assert_eq!(fs::read(&input).unwrap(), before);
}
