//! Three different models (the simulated default, `alt` and `rough` gyros) exported
//! with `--name gx|gy|gz`, linked into one program and each checked against its own
//! model file; `PREFIX_eval` returns the statuses of the records.

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use assert_cmd::cargo::cargo_bin_cmd;
use fogcal::model_file::{CalibrationModel, F32Model};

fn fogcal(dir: &Path, args: &[&str]) {
    cargo_bin_cmd!("fogcal")
        .current_dir(dir)
        .args(args)
        .assert()
        .success();
}

/// Simulate `gyro`, extract its points and fit its auto model into `dir/NAME.json`.
fn fit_gyro(dir: &Path, gyro: &str) -> CalibrationModel {
    let sim = format!("sim_{gyro}");
    fogcal(dir, &["simulate", "--gyro", gyro, "--out", &sim]);
    for run in ["modelling", "verification"] {
        fogcal(
            dir,
            &[
                "points",
                "--turntable",
                &format!("{sim}/{run}_turntable.csv"),
                "--out",
                &format!("{gyro}_{run}.csv"),
            ],
        );
    }
    fogcal(
        dir,
        &[
            "fit",
            "--modelling",
            &format!("{gyro}_modelling.csv"),
            "--verification",
            &format!("{gyro}_verification.csv"),
            "--spread",
            "auto",
            "--goal",
            "auto",
            "--out",
            &format!("{gyro}.json"),
        ],
    );
    CalibrationModel::load(&dir.join(format!("{gyro}.json"))).unwrap()
}

#[test]
fn three_models_link_into_one_program_and_each_agrees_with_its_model_file() {
    let found = Command::new("cc").arg("--version").output();
    if !found.is_ok_and(|o| o.status.success()) {
        assert!(
            std::env::var_os("CI").is_none(),
            "cc is missing but CI is set"
        );
        eprintln!("skipping the three-model link test: no C compiler `cc`");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let axes = [("default", "gx"), ("alt", "gy"), ("rough", "gz")];
    let models: Vec<CalibrationModel> = axes.iter().map(|(g, _)| fit_gyro(d, g)).collect();
    for (g, p) in axes {
        fogcal(
            d,
            &[
                "export",
                "--model",
                &format!("{g}.json"),
                "--format",
                "c",
                "--precision",
                "f32",
                "--name",
                p,
                "--out",
                "fw",
            ],
        );
    }
    let neurons: Vec<usize> = models.iter().map(|m| m.network().neurons).collect();
    assert!(neurons[0] != neurons[2], "the models differ: {neurons:?}");
    // Including all three headers in one file keeps each model's own constants.
    let mut driver = String::from("#include <stdio.h>\n#include <math.h>\n");
    for (_, p) in axes {
        writeln!(driver, "#include \"{p}_model.h\"").unwrap();
    }
    driver.push_str("int main(void)\n{\n    float r;\n    int s;\n");
    for ((_, p), n) in axes.iter().zip(&neurons) {
        writeln!(
            driver,
            "    if ({}_MODEL_NEURONS != {n}) return 1;",
            p.to_ascii_uppercase()
        )
        .unwrap();
    }
    let mut expected = Vec::new();
    for ((_, p), m) in axes.iter().zip(&models) {
        let [u, t] = &m.inputs().variables;
        let f = F32Model::new(m);
        for i in 0..=8 {
            for j in 0..=6 {
                let uv = (u.min + (u.max - u.min) * f64::from(i) / 8.0) as f32;
                let tc = (t.min + (t.max - t.min) * f64::from(j) / 6.0) as f32;
                writeln!(
                    driver,
                    "    printf(\"%.9g\\n\", (double){p}_rate_dps({uv:e}f, {tc:e}f));"
                )
                .unwrap();
                expected.push(f.rate_dps(uv, tc));
            }
        }
        let (um, tm) = (
            ((u.min + u.max) / 2.0) as f32,
            ((t.min + t.max) / 2.0) as f32,
        );
        writeln!(
            driver,
            "    s = (int){p}_eval({um:e}f, NAN, &r); printf(\"status %d %d\\n\", s, isnan(r) != 0);\n\
             \x20   s = (int){p}_eval({um:e}f, 273.0f, &r); printf(\"status %d %d\\n\", s, isnan(r) != 0);\n\
             \x20   s = (int){p}_eval({um:e}f, {tm:e}f, &r); printf(\"status %d %d\\n\", s, isnan(r) != 0);"
        )
        .unwrap();
    }
    driver.push_str("    return 0;\n}\n");
    let fw = d.join("fw");
    std::fs::write(fw.join("driver.c"), driver).unwrap();
    let out = Command::new("cc")
        .current_dir(&fw)
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-ffp-contract=off",
            "-O1",
        ])
        .args(["-fsanitize=address,undefined", "driver.c"])
        .args([
            "gx_model.c",
            "gy_model.c",
            "gz_model.c",
            "-lm",
            "-o",
            "driver",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(fw.join("driver")).output().unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = String::from_utf8(run.stdout).unwrap();
    let (rates, statuses): (Vec<&str>, Vec<&str>) =
        text.lines().partition(|l| !l.starts_with("status"));
    assert_eq!(rates.len(), expected.len());
    for (got, want) in rates.iter().zip(&expected) {
        let got: f32 = got.parse().unwrap();
        assert!(
            (got - want).abs() <= 1e-5 * want.abs().max(1.0),
            "{got} vs the model file's {want}"
        );
    }
    // NaN → FOGCAL_INVALID_INPUT and NaN; 273 °C → FOGCAL_CLAMPED (the default
    // policy); the centre → FOGCAL_OK.
    for axis in statuses.chunks(3) {
        assert_eq!(axis, ["status 3 1", "status 1 0", "status 0 0"]);
    }
}
