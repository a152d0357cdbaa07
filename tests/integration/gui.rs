//! The workbench driven headlessly by widget label (egui_kittest), asserting on the
//! app's state.
#![cfg(feature = "gui")]

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use fogcal::app::session::RunKind;
use fogcal::app::{PersistedState, Step, ThemeChoice, WorkbenchApp};
use fogcal::model_file::CalibrationModel;
use fogcal::report::Method;

fn workbench() -> Harness<'static, WorkbenchApp> {
    Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .build_eframe(|cc| WorkbenchApp::with_state(&cc.egui_ctx, PersistedState::default()))
}

/// A workbench that renders (wgpu) for image snapshots, with the frame-time readout
/// (which varies from run to run) hidden.
fn rendering_workbench(theme: ThemeChoice) -> Harness<'static, WorkbenchApp> {
    let mut state = PersistedState::default();
    state.settings.show_frame_time = false;
    state.settings.theme = theme;
    let egui_theme = match theme {
        ThemeChoice::Light => egui::Theme::Light,
        _ => egui::Theme::Dark,
    };
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_theme(egui_theme)
        .with_render_cursor(false)
        .wgpu()
        .build_eframe(move |cc| WorkbenchApp::with_state(&cc.egui_ctx, state))
}

/// Run frames until no background job is left (imports, training), at most a minute.
fn settle(h: &mut Harness<'static, WorkbenchApp>) {
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        h.step();
        if !h.state().is_busy() {
            h.run();
            if !h.state().is_busy() {
                return;
            }
        }
        assert!(Instant::now() < deadline, "background work did not finish");
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

fn drop_files(h: &mut Harness<'static, WorkbenchApp>, paths: &[PathBuf]) {
    for p in paths {
        h.input_mut()
            .dropped_files
            .push(Arc::new(Dropped(p.clone())));
    }
    h.step();
    settle(h);
}

/// The first `lines` lines of a sample log, written to `dir/name`.
fn head_of_sample(dir: &Path, sample: &str, name: &str, lines: usize) -> PathBuf {
    let text = std::fs::read_to_string(Path::new("sample_data").join(sample)).unwrap();
    let head: Vec<&str> = text.lines().take(lines).collect();
    let path = dir.join(name);
    std::fs::write(&path, head.join("\n") + "\n").unwrap();
    path
}

#[test]
fn clicking_a_step_tab_shows_that_step() {
    let mut h = workbench();
    settle(&mut h);
    assert_eq!(h.state().step(), Step::Results);
    h.get_by_label("Data").click();
    h.run();
    assert_eq!(h.state().step(), Step::Data);
}

#[test]
fn every_step_lays_out_on_the_sample_session() {
    let mut h = workbench();
    settle(&mut h);
    for step in Step::ALL {
        h.get_by_label(step.label()).click();
        h.run();
        assert_eq!(h.state().step(), step);
    }
    h.get_by_label("Results").click();
    h.run();
    for page in [
        "Figs. 6–7: output at one temperature",
        "Figs. 8–9: rate error per temperature",
        "Figs. 10–11: fitting error, estimate",
        "Fig. 12: residual after compensation",
        "Map of the learned Δω over (u, T)",
        "Scale-factor figures",
    ] {
        h.get_by_label(page).click();
        h.run();
    }
}

#[test]
fn opens_with_both_runs_of_the_sample_session_imported() {
    let mut h = workbench();
    settle(&mut h);
    for run in RunKind::ALL {
        let rows = h.state().imported_rows(run);
        assert!(rows.is_some_and(|r| r > 30_000), "{run:?}: {rows:?}");
    }
    assert!(h.state().errors().is_empty(), "{:?}", h.state().errors());
}

#[test]
fn opens_with_the_sample_session_worked_through_and_shows_the_results_table() {
    let mut h = workbench();
    settle(&mut h);
    assert_eq!(h.state().step(), Step::Results);
    let t = h.state().trained().expect("a model is trained at start");
    assert!(
        !t.outcome.report.tuning.is_empty(),
        "the start settings come from the auto-tune search"
    );
    assert_eq!(t.settings, h.state().model_settings());
    let tuning = h.state().tuning().expect("the search is kept for its plot");
    assert_eq!(tuning.best_cell().spread, t.outcome.report.model.spread);
    assert_eq!(t.table.modelling.before.count, 135);
    assert_eq!(t.table.verification.before.count, 162);
    h.get_by_label("Verification set (162 points)");
    assert_eq!(h.get_all_by_label("RBF Δω").count(), 2, "one row per set");
    assert_eq!(h.get_all_by_label("polynomial").count(), 2);
}

#[test]
fn moving_the_spread_slider_retrains_and_changes_the_neurons_and_the_table() {
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Model").click();
    h.run();
    // A goal the noisy sample data can reach and a wide spread, so that the neuron
    // count depends on the spread (with the paper's goal 5e-6, or with a spread so
    // narrow that neurons barely overlap, every point becomes a neuron).
    h.get_by_role_and_label(Role::Slider, "goal")
        .set_value_accesskit(1e-3);
    settle(&mut h);
    h.get_by_role_and_label(Role::Slider, "spread")
        .set_value_accesskit(0.96);
    settle(&mut h);
    let before = h
        .state()
        .trained()
        .map(|t| {
            (
                t.network().neurons(),
                t.table
                    .verification
                    .of(Method::RbfError)
                    .unwrap()
                    .stats
                    .rms_dps,
            )
        })
        .unwrap();
    h.get_by_label("Model").click();
    h.run();
    let new_spread = h.state().shown_spread_goal().0 * 4.0;
    h.get_by_role_and_label(Role::Slider, "spread")
        .set_value_accesskit(new_spread);
    settle(&mut h);
    assert!((h.state().shown_spread_goal().0 - new_spread).abs() < 1e-9 * new_spread);
    let t = h.state().trained().unwrap();
    assert_eq!(
        t.settings.spread,
        h.state().model_settings().spread,
        "the shown model is the new one"
    );
    let rbf = t.table.verification.of(Method::RbfError).unwrap();
    let after = (t.network().neurons(), rbf.stats.rms_dps);
    let cells = [
        format!("{:.4}", rbf.stats.rms_dps),
        format!("{:.1}%", rbf.reduction.rms_pct),
    ];
    assert_ne!(after.0, before.0, "neurons {after:?} vs {before:?}");
    assert_ne!(after.1, before.1);
    h.get_by_label("Results").click();
    h.run();
    for cell in cells {
        assert!(
            h.query_all_by_label(&cell).count() >= 1,
            "the table shows {cell}"
        );
    }
}

#[test]
fn dropping_a_turntable_log_replaces_the_modelling_data() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    let log = head_of_sample(
        dir.path(),
        "modelling_turntable.csv",
        "table_run2.csv",
        5001,
    );
    drop_files(&mut h, &[log]);
    assert_eq!(h.state().imported_rows(RunKind::Modelling), Some(5000));
    assert!(
        h.state()
            .imported_rows(RunKind::Verification)
            .is_some_and(|r| r > 30_000)
    );
}

#[test]
fn a_bad_file_shows_where_it_is_wrong_and_keeps_the_previous_data() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    let before = h.state().imported_rows(RunKind::Modelling);
    let text = std::fs::read_to_string("sample_data/modelling_turntable.csv").unwrap();
    let mut lines: Vec<String> = text.lines().take(100).map(str::to_owned).collect();
    lines[4] = lines[4].replacen(",0.000,", ",zero,", 1);
    let bad = dir.path().join("table_broken.csv");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    drop_files(&mut h, &[bad]);
    let errors = h.state().errors();
    assert!(
        errors
            .iter()
            .any(|e| e.contains("table_broken.csv:5") && e.contains("zero")),
        "{errors:?}"
    );
    assert_eq!(h.state().imported_rows(RunKind::Modelling), before);
}

#[test]
fn snapshot_of_the_results_step_on_the_sample_session() {
    let mut h = rendering_workbench(ThemeChoice::Dark);
    settle(&mut h);
    h.snapshot("results_dark");
}

#[test]
fn snapshot_of_the_points_step_in_the_light_theme() {
    let mut h = rendering_workbench(ThemeChoice::Light);
    settle(&mut h);
    h.get_by_label("Points").click();
    h.run();
    h.snapshot("points_light");
}

#[test]
fn holding_out_a_temperature_no_point_has_says_so_in_the_split_step() {
    let mut h = workbench();
    settle(&mut h);
    let trained_before = h.state().neurons();
    h.get_by_label("Split").click();
    h.run();
    h.get_by_label("Hold out temperatures").click();
    settle(&mut h);
    h.get_by_role_and_label(Role::TextInput, "temperatures [°C]")
        .set_text_value_accesskit("99");
    settle(&mut h);
    let shown = h.query_all_by_label_contains("no point within").count();
    assert!(shown >= 1, "the split error is shown in the Split step");
    assert!(
        h.state().neurons().is_some(),
        "the last model is kept: {trained_before:?}"
    );
}

#[test]
fn a_saved_session_reopens_with_its_settings() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Export").click();
    h.run();
    h.get_by_role_and_label(Role::TextInput, "folder")
        .set_text_value_accesskit(&dir.path().display().to_string());
    h.run();
    h.get_by_label_contains("Save session").click();
    h.run();
    let file = dir.path().join("fogcal_job.toml");
    assert!(file.exists(), "{:?}", h.state().errors());
    let saved = h.state().model_settings();
    let mut other = saved;
    other.spread = fogcal::report::Setting::Given(h.state().shown_spread_goal().0 * 3.0);
    h.state_mut().set_model_settings(other, true);
    settle(&mut h);
    assert_eq!(h.state().model_settings().spread, other.spread);
    h.get_by_role_and_label(Role::TextInput, "session file")
        .set_text_value_accesskit(&file.display().to_string());
    h.run();
    h.get_by_label("Open").click();
    settle(&mut h);
    assert_eq!(h.state().model_settings(), saved);
    assert!(h.state().errors().is_empty(), "{:?}", h.state().errors());
    // Saving again asks before replacing the file.
    h.get_by_label("Export").click();
    h.run();
    h.get_by_label_contains("Save session").click();
    h.run();
    h.get_by_label("Keep the existing files").click();
    h.run();
    assert!(file.exists());
}

#[test]
fn an_exported_model_loads_and_predicts_what_the_workbench_shows() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Export").click();
    h.run();
    h.get_by_role_and_label(Role::TextInput, "folder")
        .set_text_value_accesskit(&dir.path().display().to_string());
    h.run();
    for button in [
        "Model file",
        "C source for firmware",
        "Report (JSON)",
        "Residuals per point (CSV)",
    ] {
        h.get_by_label_contains(button).click();
        h.run();
    }
    assert!(h.state().errors().is_empty(), "{:?}", h.state().errors());
    let model = CalibrationModel::load(&dir.path().join("fogcal_model.json")).unwrap();
    let shown = &h.state().trained().unwrap().points.points;
    assert_eq!(shown.len(), 135 + 162);
    for p in shown {
        let est = model.rate_est_dps(p.voltage_v, p.temp_c);
        assert_eq!(
            Some(est),
            p.rate_est_dps,
            "the file predicts what the app shows, bit for bit"
        );
    }
    assert_eq!(model.network().neurons, h.state().neurons().unwrap());
    for f in [
        "fogcal_c/fogcal_model.h",
        "fogcal_c/fogcal_model.c",
        "fogcal_report.json",
    ] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(dir.path().join("fogcal_residuals.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 135 + 162);
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("fogcal_report.json")).unwrap())
            .unwrap();
    let rms = report["verification"]["after"]["rms_dps"].as_f64().unwrap();
    let residuals: Vec<f64> = shown
        .iter()
        .filter(|p| p.set == fogcal::points::SetRole::Verification)
        .map(|p| p.rate_dps - model.rate_est_dps(p.voltage_v, p.temp_c))
        .collect();
    let expected = (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len() as f64).sqrt();
    assert!(
        (rms - expected).abs() <= 1e-12 * expected,
        "{rms} vs {expected}"
    );
}
