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
    for (_, p) in axes {
        let up = p.to_ascii_uppercase();
        let h = std::fs::read_to_string(d.join("fw").join(format!("{p}_model.h"))).unwrap();
        for macro_name in ["TEMPERATURE_SOURCE", "SERIAL", "MODEL_NEURONS", "MODEL_H"] {
            assert!(
                h.contains(&format!("#define {up}_{macro_name}")),
                "{p}: {macro_name}"
            );
        }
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

/// The record, the float C (`--name gc`) and the lookup table (`--name gl`) of one
/// model give the same status on every input of `vectors.csv` (inside, on the edges,
/// beyond, NaN) and, where they give a rate, agree within their stated bounds.
#[test]
fn every_format_gives_the_same_status_and_agreeing_rates_on_the_vectors() {
    use fogcal::firmware::files::{RecordOptions, write_evaluator, write_record};
    use fogcal::firmware::prefix::{c_named, lut_named, write_named};
    use fogcal::firmware::{OutOfRange, parse_vectors};
    use fogcal::fsio::Overwrite;
    use fogcal::model_file::export_c::Precision;
    use fogcal::model_file::export_lut::{LutParams, lut};
    use fogcal::model_file::{InputMode, Target};

    let found = Command::new("cc").arg("--version").output();
    if !found.is_ok_and(|o| o.status.success()) {
        assert!(
            std::env::var_os("CI").is_none(),
            "cc is missing but CI is set"
        );
        eprintln!("skipping the cross-format check: no C compiler `cc`");
        return;
    }
    let model = crate::model_support::trained_with(Target::Error, InputMode::Scaled, Some(3));
    for policy in [OutOfRange::Clamp, OutOfRange::Nan] {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        write_evaluator(d, Overwrite::Refuse).unwrap();
        let options = RecordOptions {
            out_of_range: Some(policy),
            hex_address: 0,
        };
        let (built, _) = write_record(&model, d, options, Overwrite::Refuse).unwrap();
        let (h, c) = c_named(&model, Precision::F32, "gc", policy);
        let table = lut(&model, LutParams::new(0.005)).unwrap();
        let (lh, lc, _) = lut_named(&model, &table, "gl", policy);
        let files = [
            ("gc_model.h".to_owned(), h),
            ("gc_model.c".to_owned(), c),
            ("gl_model.h".to_owned(), lh),
            ("gl_model.c".to_owned(), lc),
        ];
        write_named(d, &files, Overwrite::Allow).unwrap();
        let text = std::fs::read_to_string(d.join("vectors.csv")).unwrap();
        let vectors = parse_vectors(&text).unwrap();
        let mut driver = String::from(
            "#include <stdio.h>\n#include <math.h>\n#include \"fogcal_eval.h\"\n\
             #include \"gc_model.h\"\n#include \"gl_model.h\"\n\
             extern const unsigned char fogcal_calibration_record[];\n\
             extern const size_t fogcal_calibration_record_len;\n\
             int main(void)\n{\n    fogcal_record rec;\n    float a, b, c;\n\
             \x20   if (fogcal_record_open(fogcal_calibration_record, fogcal_calibration_record_len, &rec) != FOGCAL_OK) return 1;\n",
        );
        let spell = |x: f32| {
            if x.is_nan() {
                "NAN".to_owned()
            } else if x.is_infinite() {
                if x > 0.0 { "INFINITY" } else { "-INFINITY" }.to_owned()
            } else {
                format!("{x:e}f")
            }
        };
        for (u, t, _, _) in &vectors {
            writeln!(
                driver,
                "    {{ int s1 = (int)fogcal_eval(&rec, {u}, {t}, &a), s2 = (int)gc_eval({u}, {t}, &b), \
                 s3 = (int)gl_eval({u}, {t}, &c);\n\
                 \x20     printf(\"%d %d %d %.9g %.9g %.9g\\n\", s1, s2, s3, (double)a, (double)b, (double)c); }}",
                u = spell(*u),
                t = spell(*t)
            )
            .unwrap();
        }
        driver.push_str("    return 0;\n}\n");
        std::fs::write(d.join("driver.c"), driver).unwrap();
        let out = Command::new("cc")
            .current_dir(d)
            .args([
                "-std=c99",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-ffp-contract=off",
                "-O1",
            ])
            .args(["driver.c", "fogcal_eval.c", "calibration_record.c"])
            .args(["gc_model.c", "gl_model.c", "-lm", "-o", "driver"])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let run = Command::new(d.join("driver")).output().unwrap();
        assert!(run.status.success());
        let text = String::from_utf8(run.stdout).unwrap();
        let bound = f64::from(built.record.identity.f32_bound_dps);
        let lut_bound = table.achieved_error_dps + bound;
        let [uv, tv] = &model.inputs().variables;
        let in_table = |u: f32, t: f32| {
            (uv.min as f32..=uv.max as f32).contains(&u)
                && (tv.min as f32..=tv.max as f32).contains(&t)
        };
        let outside = match policy {
            OutOfRange::Clamp => "1",
            _ => "2",
        };
        for (line, (u, t, _, status)) in text.lines().zip(&vectors) {
            let f: Vec<&str> = line.split(' ').collect();
            let code = status.code().to_string();
            assert_eq!(
                &f[..2],
                [code.as_str(); 2],
                "{policy:?} at ({u}, {t}): {line}"
            );
            // In the 2 % margin beyond the table the lookup table applies the policy.
            let margin = *status == fogcal::firmware::Status::Ok && !in_table(*u, *t);
            let lut_code = if margin { outside } else { code.as_str() };
            assert_eq!(f[2], lut_code, "{policy:?} lut at ({u}, {t}): {line}");
            let rate = |k: usize| -> f64 { f[k].parse().unwrap_or(f64::NAN) };
            let (a, b, c) = (rate(3), rate(4), rate(5));
            if a.is_nan() {
                assert!(b.is_nan(), "{policy:?} at ({u}, {t}): {line}");
            } else {
                assert!(
                    (a - b).abs() <= 2.0 * bound,
                    "record vs c at ({u}, {t}): {line}"
                );
            }
            if !margin && f[2] == "0" {
                assert!(
                    (a - c).abs() <= lut_bound,
                    "record vs lut at ({u}, {t}): {line}"
                );
            }
            if f[2] == "3" || (f[2] == "2" && policy == OutOfRange::Nan) {
                assert!(c.is_nan(), "{policy:?} lut at ({u}, {t}): {line}");
            }
        }
    }
}
