//! The exported C model, compiled with the system C compiler, computes what the Rust
//! model does.

use crate::model_support;

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use fogcal::fsio::Overwrite;
use fogcal::model_file::export_c::{HEADER_NAME, SOURCE_NAME, write_c};
use fogcal::model_file::{CalibrationModel, InputMode, Target};

/// Agreement asked of C and Rust; with the same libm and no contraction they agree
/// exactly, but another libm's `exp` may differ in the last bit.
const REL_TOL: f64 = 1e-12;

fn c_compiler() -> Option<&'static str> {
    model_support::c_compiler("the C export check")
}

/// A grid over the modelling range of u and T widened by 10% on each side, so that
/// some points extrapolate.
fn grid(model: &CalibrationModel) -> Vec<(f64, f64)> {
    model_support::widened_grid(model, 14, 10)
}

/// A C program printing ω_c, Δω̂, ω̂ and the range check at each grid point.
fn driver(points: &[(f64, f64)]) -> String {
    let mut s = String::from(
        "#include <stdio.h>\n#include \"fogcal_model.h\"\n\nstatic const double grid[][2] = {\n",
    );
    for (u, t) in points {
        writeln!(s, "    {{{u:e}, {t:e}}},").unwrap();
    }
    s.push_str(
        "};\n\nint main(void)\n{\n    size_t i;\n\
         \x20   for (i = 0; i < sizeof grid / sizeof grid[0]; ++i) {\n\
         \x20       const double u = grid[i][0], t = grid[i][1];\n\
         \x20       printf(\"%.17g %.17g %.17g %d\\n\", fogcal_omega_c_dps(u),\n\
         \x20              fogcal_delta_omega_dps(u, t), fogcal_rate_dps(u, t),\n\
         \x20              fogcal_in_range(u, t));\n    }\n    return 0;\n}\n",
    );
    s
}

/// Export `model`, compile it with a driver and return the driver's output lines.
fn run_in_c(cc: &str, model: &CalibrationModel, points: &[(f64, f64)], dir: &Path) -> String {
    write_c(model, dir, Overwrite::Refuse).unwrap();
    std::fs::write(dir.join("driver.c"), driver(points)).unwrap();
    let exe = dir.join("driver");
    let out = Command::new(cc)
        .current_dir(dir)
        .args([
            "-std=c99",
            "-O2",
            "-Wall",
            "-Wextra",
            "-pedantic",
            "-Werror",
            "-ffp-contract=off",
            "driver.c",
            SOURCE_NAME,
            "-o",
        ])
        .arg(&exe)
        .arg("-lm")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "the exported C does not compile:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().unwrap();
    assert!(run.status.success());
    String::from_utf8(run.stdout).unwrap()
}

fn assert_close(c: f64, rust: f64, what: &str, u: f64, t: f64) {
    let scale = rust.abs().max(f64::MIN_POSITIVE);
    assert!(
        (c - rust).abs() <= REL_TOL * scale,
        "{what} at u = {u} V, T = {t} °C: C gives {c:e}, Rust {rust:e}"
    );
}

#[test]
fn the_exported_c_model_predicts_what_the_rust_model_does_inside_and_outside_the_range() {
    let Some(cc) = c_compiler() else { return };
    let cases = [
        (Target::Error, InputMode::Scaled, None),
        (Target::Rate, InputMode::Scaled, None),
        (Target::Error, InputMode::Raw, None),
        (Target::Error, InputMode::Scaled, Some(4)),
        (Target::Rate, InputMode::Raw, Some(3)),
    ];
    for (target, mode, trend) in cases {
        let model = model_support::trained_with(target, mode, trend);
        assert_eq!(model.trend().map(|p| p.degree()), trend);
        check_in_c(cc, &model);
    }
}

#[test]
fn the_exported_c_physical_trend_predicts_what_the_rust_model_does_and_flags_off_curve_readings() {
    let Some(cc) = c_compiler() else { return };
    for (target, degree) in [(Target::Error, 2), (Target::Rate, 1)] {
        let model = model_support::trained_physical(target, InputMode::Scaled, degree);
        assert_eq!(model.trend().map(|p| p.family()), Some("physical"));
        check_in_c(cc, &model);
    }
}

/// Compile `model` with a driver over a grid across its range edge and compare every
/// figure and the range flag with the Rust model.
fn check_in_c(cc: &str, model: &fogcal::model_file::CalibrationModel) {
    let target = model.target();
    let mode = model.inputs().mode;
    {
        let dir = tempfile::tempdir().unwrap();
        let points = grid(model);
        let output = run_in_c(cc, model, &points, dir.path());
        let lines: Vec<&str> = output.lines().collect();
        assert_eq!(lines.len(), points.len());
        let (mut outside, mut bit_equal) = (0, 0);
        for (line, &(u, t)) in lines.iter().zip(&points) {
            let f: Vec<&str> = line.split(' ').collect();
            let num = |i: usize| f[i].parse::<f64>().unwrap();
            assert_close(num(0), model.omega_c_dps(u), "omega_c", u, t);
            assert_close(num(1), model.delta_omega_est_dps(u, t), "delta_omega", u, t);
            assert_close(num(2), model.rate_est_dps(u, t), "rate", u, t);
            assert_eq!(
                f[3] == "1",
                !model.is_extrapolation(u, t),
                "range at {u}, {t}"
            );
            outside += usize::from(f[3] == "0");
            bit_equal += usize::from(num(2).to_bits() == model.rate_est_dps(u, t).to_bits());
        }
        assert!(
            outside > 0 && outside < points.len(),
            "the grid spans the range edge"
        );
        eprintln!(
            "{} target, {} inputs, {} neurons: {bit_equal} of {} rates bit-identical in C",
            target.as_str(),
            mode.as_str(),
            model.network().neurons,
            points.len()
        );
    }
}

#[test]
fn export_refuses_to_replace_either_file_and_writes_neither() {
    let model = model_support::trained(Target::Error, InputMode::Scaled);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(SOURCE_NAME), "/* firmware's own */").unwrap();
    let err = write_c(&model, dir.path(), Overwrite::Refuse).unwrap_err();
    assert!(err.to_string().contains(SOURCE_NAME), "{err}");
    assert!(!dir.path().join(HEADER_NAME).exists(), "no half export");
    assert_eq!(
        std::fs::read_to_string(dir.path().join(SOURCE_NAME)).unwrap(),
        "/* firmware's own */"
    );
    write_c(&model, dir.path(), Overwrite::Allow).unwrap();
    assert!(dir.path().join(HEADER_NAME).exists());
}

#[test]
fn a_model_on_a_physical_trend_loads_back_and_predicts_bit_for_bit_and_stays_float32_safe() {
    let model = model_support::trained_physical(Target::Error, InputMode::Scaled, 2);
    assert!(model.health().is_some_and(|h| h.is_f32_safe()));
    let dir = tempfile::tempdir().unwrap();
    let path = model_support::save(&model, dir.path(), "physical.json");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\"kind\": \"physical\""), "{text}");
    let back = CalibrationModel::load(&path).unwrap();
    for (u, t) in grid(&model) {
        assert_eq!(
            back.rate_est_dps(u, t).to_bits(),
            model.rate_est_dps(u, t).to_bits()
        );
        assert_eq!(back.is_extrapolation(u, t), model.is_extrapolation(u, t));
    }
}
