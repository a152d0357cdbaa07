//! The single-precision C export and the lookup-table export, compiled with the system
//! C compiler as float-only code, against the Rust model on a grid.

use crate::model_support;

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use fogcal::fsio::Overwrite;
use fogcal::model_file::export_c::{Precision, SOURCE_NAME, c_source_with, write_c_with};
use fogcal::model_file::export_lut::{
    CSV_NAME, Lut, LutError, LutParams, LutTrend, lut, write_lut,
};
use fogcal::model_file::{CalibrationModel, F32Model, InputMode, Target};

fn c_compiler() -> Option<&'static str> {
    model_support::c_compiler("the firmware export check")
}

/// A grid over the modelling range widened by 10 % on each side, as floats.
fn grid(model: &CalibrationModel) -> Vec<(f32, f32)> {
    model_support::widened_grid(model, 40, 12)
        .into_iter()
        .map(|(u, t)| (u as f32, t as f32))
        .collect()
}

/// A float-only driver printing Δω̂, ω̂ and the range flag at each grid point.
fn driver(points: &[(f32, f32)]) -> String {
    let mut s = String::from(
        "#include <stdio.h>\n#include \"fogcal_model.h\"\n\nstatic const float grid[][2] = {\n",
    );
    for (u, t) in points {
        writeln!(s, "    {{{u:e}f, {t:e}f}},").unwrap();
    }
    // printf promotes floats to double by the C rules; the cast says so explicitly.
    s.push_str(
        "};\n\nint main(void)\n{\n    size_t i;\n\
         \x20   for (i = 0; i < sizeof grid / sizeof grid[0]; ++i) {\n\
         \x20       const float u = grid[i][0], t = grid[i][1];\n\
         \x20       printf(\"%.9g %.9g %d\\n\", (double)fogcal_delta_omega_dps(u, t),\n\
         \x20              (double)fogcal_rate_dps(u, t), fogcal_in_range(u, t));\n    }\n\
         \x20   return 0;\n}\n",
    );
    s
}

/// Compile the files in `dir` with `driver.c`, float-only warnings as errors, and run.
fn compile_and_run(cc: &str, points: &[(f32, f32)], dir: &Path) -> Vec<(f64, f64, bool)> {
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
            "-Wdouble-promotion",
            "-Wfloat-conversion",
            "-ffp-contract=off",
            SOURCE_NAME,
            "-c",
            "-o",
            "model.o",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "the exported float C does not compile cleanly:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = Command::new(cc)
        .current_dir(dir)
        .args(["-std=c99", "-O2", "driver.c", "model.o", "-o"])
        .arg(&exe)
        .arg("-lm")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().unwrap();
    assert!(run.status.success());
    String::from_utf8(run.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let f: Vec<&str> = l.split(' ').collect();
            (f[0].parse().unwrap(), f[1].parse().unwrap(), f[2] == "1")
        })
        .collect()
}

#[test]
fn the_float_export_uses_no_double_and_matches_the_single_precision_model() {
    let Some(cc) = c_compiler() else { return };
    for (target, mode, trend) in [
        (Target::Error, InputMode::Scaled, None),
        (Target::Rate, InputMode::Scaled, None),
        (Target::Error, InputMode::Scaled, Some(4)),
        (Target::Rate, InputMode::Raw, Some(3)),
    ] {
        let model = model_support::trained_with(target, mode, trend);
        assert_eq!(model.trend().map(|p| p.degree()), trend);
        let code = c_source_with(&model, Precision::F32);
        assert!(!code.source.contains("double") && !code.header.contains("double"));
        assert!(code.source.contains("expf("));
        let health = model.health().unwrap();
        assert!(
            code.header
                .contains(&format!("{:.3e} deg/s", health.f32_max_deviation_dps)),
            "the header states the measured deviation"
        );
        let dir = tempfile::tempdir().unwrap();
        write_c_with(&model, dir.path(), Precision::F32, Overwrite::Refuse).unwrap();
        let points = grid(&model);
        let got = compile_and_run(cc, &points, dir.path());
        let single = F32Model::new(&model);
        for ((delta, rate, in_range), &(u, t)) in got.iter().zip(&points) {
            // The same float operations in the same order; only expf may differ by an ulp
            // per neuron between libms.
            let want = f64::from(single.rate_dps(u, t));
            let tol = 1e-5 * want.abs().max(1.0);
            assert!(
                (rate - want).abs() <= tol,
                "rate at {u}, {t}: C {rate}, Rust f32 {want}"
            );
            let exact = model.rate_est_dps(f64::from(u), f64::from(t));
            if !model.is_extrapolation(f64::from(u), f64::from(t)) {
                assert!(
                    (rate - exact).abs() <= health.f32_max_deviation_dps.max(1e-4) * 4.0 + tol,
                    "float vs double at {u}, {t}: {rate} vs {exact}"
                );
                let _ = delta;
            }
            assert_eq!(
                *in_range,
                !model.is_extrapolation(f64::from(u), f64::from(t))
            );
        }
    }
}

#[test]
fn the_lookup_table_stays_within_its_bound_in_c_and_clamps_outside_the_range() {
    let Some(cc) = c_compiler() else { return };
    let model = model_support::trained(Target::Error, InputMode::Scaled);
    let e = 0.005;
    let table = lut(&model, LutParams::new(e)).unwrap();
    assert!(table.trend.is_none());
    check_in_c(cc, &model, &table, e);
}

#[test]
fn with_the_trend_in_the_code_the_table_is_smaller_and_the_c_code_adds_them() {
    let model = model_support::trained_with(Target::Error, InputMode::Scaled, Some(3));
    let e = 0.002;
    let wide = |trend| LutParams {
        max_error_dps: e,
        max_nodes: 1 << 20,
        trend,
    };
    let whole = lut(&model, wide(LutTrend::Table)).unwrap();
    let split = lut(&model, wide(LutTrend::Code)).unwrap();
    let nodes = |l: &Lut| l.cols * l.rows;
    // The trend carries the curvature of Δω̂; what it leaves needs fewer nodes.
    assert!(
        nodes(&split) < nodes(&whole),
        "trend in code {} nodes, in table {}",
        nodes(&split),
        nodes(&whole)
    );
    assert_eq!(split.trend.as_ref().map(|p| p.degree()), Some(3));
    // A limit the table of Δω̂ cannot meet names the split table that fits.
    let limited = LutParams {
        max_nodes: nodes(&split),
        ..wide(LutTrend::Table)
    };
    match lut(&model, limited) {
        Err(
            e @ LutError::TooManyNodes {
                with_code: Some((c, r, _)),
                ..
            },
        ) => {
            assert!(c * r <= nodes(&split));
            assert!(e.to_string().contains("--lut-trend code"), "{e}");
        }
        other => panic!("expected a refusal naming --lut-trend code, got {other:?}"),
    }
    // Without a trend there is nothing to put in the code.
    let bare = model_support::trained(Target::Error, InputMode::Scaled);
    assert!(matches!(
        lut(&bare, wide(LutTrend::Code)),
        Err(LutError::NoTrend)
    ));
    let Some(cc) = c_compiler() else { return };
    check_in_c(cc, &model, &split, e);
    let dir = tempfile::tempdir().unwrap();
    write_lut(&model, &split, dir.path(), Overwrite::Refuse).unwrap();
    let csv = std::fs::read_to_string(dir.path().join(CSV_NAME)).unwrap();
    assert!(csv.starts_with("row,col,voltage_v,temperature_c,trend_dps,table_dps\n"));
}

/// Write `table` for `model`, compile it float-only and check it on a grid widened
/// beyond the modelling range: within `e` of the model at the clamped inputs, equal
/// to [`Lut::delta_omega`], the rate its sum with ω_c, and the range flag the model's.
fn check_in_c(cc: &str, model: &CalibrationModel, table: &Lut, e: f64) {
    assert!(table.achieved_error_dps <= e);
    assert!(table.cols >= 2 && table.rows >= 2);
    let dir = tempfile::tempdir().unwrap();
    write_lut(model, table, dir.path(), Overwrite::Refuse).unwrap();
    let csv = std::fs::read_to_string(dir.path().join(CSV_NAME)).unwrap();
    assert_eq!(csv.lines().count(), 1 + table.cols * table.rows);
    let header = std::fs::read_to_string(dir.path().join("fogcal_model.h")).unwrap();
    assert!(header.contains(&format!("#define FOGCAL_LUT_COLS {}", table.cols)));
    let points = grid(model);
    let got = compile_and_run(cc, &points, dir.path());
    let [uv, tv] = &model.inputs().variables;
    for ((delta, rate, in_range), &(u, t)) in got.iter().zip(&points) {
        let (uf, tf) = (f64::from(u), f64::from(t));
        assert_eq!(
            *in_range,
            !model.is_extrapolation(uf, tf),
            "range at {u}, {t}"
        );
        // Outside the range the table answers for the nearest point of the range.
        let (uc, tc) = (uf.clamp(uv.min, uv.max), tf.clamp(tv.min, tv.max));
        let want = model.delta_omega_est_dps(uc, tc);
        assert!(
            (delta - want).abs() <= e + 1e-5,
            "Δω at {u}, {t}: table {delta}, model {want}"
        );
        assert!((delta - f64::from(table.delta_omega(u, t))).abs() <= 1e-5 * want.abs().max(1.0));
        let omega_c = model.omega_c_dps(uf);
        assert!((rate - (omega_c + delta)).abs() <= 1e-4 * omega_c.abs().max(1.0));
    }
}

#[test]
fn a_bound_that_needs_more_nodes_than_allowed_writes_nothing() {
    let model = model_support::trained(Target::Error, InputMode::Scaled);
    let err = lut(
        &model,
        LutParams {
            max_nodes: 64,
            ..LutParams::new(1e-7)
        },
    )
    .unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("needs more than 64 nodes"), "{msg}");
    assert!(msg.contains("--max-nodes"), "{msg}");
}
