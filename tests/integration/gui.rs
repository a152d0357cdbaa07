//! The workbench driven headlessly by widget label (egui_kittest), asserting on the
//! app's state.
#![cfg(feature = "gui")]

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use fogcal::app::notice::Level;
use fogcal::app::session::RunKind;
use fogcal::app::{Ask, PersistedState, RecentKind, Step, ThemeChoice, WorkbenchApp};
use fogcal::model_file::CalibrationModel;
use fogcal::report::Method;

/// A workbench at 1440×900 on the default state (the bundled sample session).
pub(crate) fn workbench() -> Harness<'static, WorkbenchApp> {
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
pub(crate) fn settle(h: &mut Harness<'static, WorkbenchApp>) {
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

/// The text of a reduction cell of the results table.
fn reduction_cell(pct: f64) -> String {
    if pct < 0.0 {
        format!("{:.1} % worse", -pct)
    } else {
        format!("{pct:.1} %")
    }
}

/// A sample modelling log whose first line had its commanded rate replaced by a word.
fn broken_log(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string("sample_data/modelling_turntable.csv").unwrap();
    let mut lines: Vec<String> = text.lines().take(100).map(str::to_owned).collect();
    lines[4] = lines[4].replacen(",0.000,", ",zero,", 1);
    let bad = dir.join("table_broken.csv");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    bad
}

/// The first `lines` lines of a sample log, written to `dir/name`.
fn head_of_sample(dir: &Path, sample: &str, name: &str, lines: usize) -> PathBuf {
    let text = std::fs::read_to_string(Path::new("sample_data").join(sample)).unwrap();
    let head: Vec<&str> = text.lines().take(lines).collect();
    let path = dir.join(name);
    std::fs::write(&path, head.join("\n") + "\n").unwrap();
    path
}

/// The workbench on the sample session, in its Export step, writing into `dir`.
fn export_step_into(dir: &Path) -> Harness<'static, WorkbenchApp> {
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Export").click();
    h.run();
    h.get_by_role_and_label(Role::TextInput, "folder")
        .set_text_value_accesskit(&dir.display().to_string());
    h.run();
    h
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
    // The network alone: with a trend under it, the trend carries this smooth gyro
    // and the neuron count hardly depends on the spread.
    let mut s = h.state().model_settings();
    s.trend = fogcal::report::TrendSetting::None;
    h.state_mut().set_model_settings(s, true);
    settle(&mut h);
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
        reduction_cell(rbf.reduction.rms_pct),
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
    let mut h = export_step_into(dir.path());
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
    let mut h = export_step_into(dir.path());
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

#[test]
fn the_export_step_writes_float_c_and_a_lookup_table_and_saves_their_settings() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = export_step_into(dir.path());
    h.get_by_label("precision").click();
    h.run();
    h.get_by_label("float (single-precision FPU)").click();
    h.run();
    for button in [
        "C source for firmware",
        "Lookup table for firmware",
        "Save session",
    ] {
        h.get_by_label_contains(button).click();
        h.run();
    }
    assert!(h.state().errors().is_empty(), "{:?}", h.state().errors());
    let c = std::fs::read_to_string(dir.path().join("fogcal_c/fogcal_model.c")).unwrap();
    assert!(
        c.contains("expf(") && !c.contains("double"),
        "a float-only source"
    );
    let header = std::fs::read_to_string(dir.path().join("fogcal_lut/fogcal_model.h")).unwrap();
    let cols = |key: &str| -> usize {
        let line = header.lines().find(|l| l.starts_with(key)).unwrap();
        line[key.len()..].trim().parse().unwrap()
    };
    let csv = std::fs::read_to_string(dir.path().join("fogcal_lut/fogcal_lut.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + cols("#define FOGCAL_LUT_COLS") * cols("#define FOGCAL_LUT_ROWS")
    );
    // The saved session (a job file) carries the firmware settings.
    let job = std::fs::read_to_string(dir.path().join("fogcal_job.toml")).unwrap();
    let job: toml::Value = toml::from_str(&job).unwrap();
    let firmware = &job["settings"]["firmware"];
    assert_eq!(firmware["precision"].as_str(), Some("f32"));
    assert_eq!(firmware["lut"]["max_error_dps"].as_float(), Some(0.005));
}

#[test]
fn an_error_notice_does_not_move_the_controls_of_the_side_panel() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Data").click();
    h.run();
    let button = "Load the bundled sample session";
    let before = h.get_by_label(button).rect();
    drop_files(&mut h, &[broken_log(dir.path())]);
    h.run();
    assert!(!h.state().errors().is_empty());
    // The error is on screen, headed "Error", and the button has not moved.
    h.get_by_label("Error");
    assert!(h.query_all_by_label_contains("table_broken.csv:5").count() >= 1);
    assert_eq!(h.get_by_label(button).rect(), before);
}

#[test]
fn no_file_dialog_on_the_desktop_is_a_warning_not_a_confirmation() {
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Data").click();
    h.run();
    h.get_all_by_label("Browse…").next().unwrap().click();
    h.run();
    let deadline = Instant::now() + Duration::from_secs(30);
    while h.state().dialog_open() {
        assert!(Instant::now() < deadline, "the file dialog never returned");
        std::thread::sleep(Duration::from_millis(5));
        h.step();
    }
    h.run();
    let about_dialog: Vec<_> = h
        .state()
        .notices()
        .filter(|n| n.text.contains("No file dialog"))
        .map(|n| n.level)
        .collect();
    // Where a desktop has a dialog service, nothing is said; where it has none, a
    // warning says what to do instead.
    assert!(
        about_dialog.iter().all(|&l| l == Level::Warning),
        "{about_dialog:?}"
    );
    if !about_dialog.is_empty() {
        assert!(h.query_all_by_label("Warning").count() >= 1);
        assert_eq!(h.query_all_by_label("Done").count(), 0);
    }
}

#[test]
fn loading_the_sample_session_asks_first_and_keeps_the_data_when_declined() {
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
    h.get_by_label("Data").click();
    h.run();
    let named = |h: &Harness<'static, WorkbenchApp>| {
        h.query_all_by_label_contains("table_run2.csv").count()
    };
    let before = named(&h);
    h.get_by_label("Load the bundled sample session").click();
    h.run();
    assert_eq!(h.state().asking(), Some(Ask::LoadSample));
    assert!(
        named(&h) > before,
        "the question names the log it would replace"
    );
    h.get_by_label("Keep my data").click();
    settle(&mut h);
    assert_eq!(h.state().asking(), None);
    assert_eq!(h.state().imported_rows(RunKind::Modelling), Some(5000));
    h.get_by_label("Load the bundled sample session").click();
    h.run();
    h.get_by_label("Replace with the sample").click();
    settle(&mut h);
    assert!(
        h.state()
            .imported_rows(RunKind::Modelling)
            .is_some_and(|r| r > 30_000)
    );
    assert_eq!(h.state().sample_runs(), RunKind::ALL.to_vec());
}

#[test]
fn a_new_import_refits_the_raw_log_plots_to_its_time_span() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Points").click();
    h.run();
    let old = h.state().shown_plot("raw_rate").unwrap().x_range;
    // The first 5000 rows end before the sweep shown at start.
    let log = head_of_sample(
        dir.path(),
        "modelling_turntable.csv",
        "table_run2.csv",
        5001,
    );
    let text = std::fs::read_to_string(&log).unwrap();
    let time = |line: &str| line.split(',').next().unwrap().parse::<f64>().unwrap();
    let first = time(text.lines().nth(1).unwrap());
    let last = time(text.lines().last().unwrap());
    assert!(
        old.0 > last,
        "the view at start shows a later sweep: {old:?}"
    );
    drop_files(&mut h, &[log]);
    h.get_by_label("Points").click();
    h.run();
    let (lo, hi) = h.state().shown_plot("raw_rate").unwrap().x_range;
    assert!(
        lo <= first + 1.0 && hi >= last - 1.0,
        "{lo}..{hi} shows the new log"
    );
    assert!(
        hi - lo < 1.2 * (last - first),
        "{lo}..{hi} fits the new log"
    );
}

#[test]
fn the_auto_tune_chart_is_not_shown_for_data_it_did_not_see() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Model").click();
    h.run();
    assert!(h.state().tuning_is_current());
    assert!(h.state().shown_plot("tuning").is_some());
    h.get_by_label_contains("Chosen by cross-validation");
    // Spread and goal set by hand (as a slider does): a new import is not searched
    // again, and the search shown is still the one on the sample session's sets.
    let mut given = h.state().model_settings();
    let (spread, goal) = h.state().shown_spread_goal();
    given.spread = fogcal::report::Setting::Given(spread);
    given.goal = fogcal::report::Setting::Given(goal);
    let lambda = h
        .state()
        .trained()
        .unwrap()
        .outcome
        .report
        .model
        .regularization;
    given.regularization = fogcal::report::Setting::Given(lambda);
    h.state_mut().set_model_settings(given, true);
    settle(&mut h);
    assert!(
        h.state().tuning_is_current(),
        "the same sets, other settings"
    );
    let log = head_of_sample(
        dir.path(),
        "modelling_turntable.csv",
        "table_run2.csv",
        5001,
    );
    drop_files(&mut h, &[log]);
    h.get_by_label("Model").click();
    h.run();
    assert!(!h.state().tuning_is_current());
    assert!(h.state().shown_plot("tuning").is_none());
    assert_eq!(
        h.query_all_by_label_contains("Chosen by cross-validation")
            .count(),
        0
    );
    h.get_by_label_contains("the last search was on other data");
    // Searching again on the new sets shows the chart again.
    h.get_by_label("Auto-tune").click();
    settle(&mut h);
    assert!(h.state().tuning_is_current());
}

#[test]
fn the_model_step_shows_the_live_verification_rms_and_the_models_health() {
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Model").click();
    h.run();
    // The network alone, so that a change of spread and goal changes the result.
    let mut s = h.state().model_settings();
    s.trend = fogcal::report::TrendSetting::None;
    h.state_mut().set_model_settings(s, true);
    settle(&mut h);
    let shown = |h: &Harness<'static, WorkbenchApp>| {
        let t = h.state().trained().unwrap();
        let rms = t.table.verification.of(t.primary()).unwrap().stats.rms_dps;
        format!("verification RMS {rms:.4} deg/s")
    };
    let first = shown(&h);
    h.get_by_label(&first);
    h.get_by_label("Numerical health");
    let health = h
        .state()
        .trained()
        .unwrap()
        .outcome
        .report
        .model
        .health
        .unwrap();
    h.get_by_label(&format!("{:.3e}", health.condition));
    h.get_by_label(&format!("{:.3e} deg/s", health.f32_max_deviation_dps));
    h.get_by_label(if health.is_f32_safe() {
        "float32-safe"
    } else {
        "NOT float32-safe"
    });
    let mut s = h.state().model_settings();
    s.spread = fogcal::report::Setting::Given(h.state().shown_spread_goal().0 * 3.0);
    s.goal = fogcal::report::Setting::Given(1e-3);
    h.state_mut().set_model_settings(s, true);
    settle(&mut h);
    let second = shown(&h);
    assert_ne!(first, second);
    h.get_by_label(&second);
    assert_eq!(h.query_all_by_label(&first).count(), 0);
}

#[test]
fn quit_in_the_file_menu_closes_the_window() {
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("File").click();
    h.run();
    h.get_by_label_contains("Quit").click();
    h.step();
    let closes = h
        .output()
        .viewport_output
        .values()
        .flat_map(|v| &v.commands)
        .any(|c| matches!(c, egui::ViewportCommand::Close));
    assert!(closes);
}

#[test]
fn the_results_table_labels_each_reduction_and_marks_a_worsening() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    // Two temperatures of the modelling run: the model extrapolates over the
    // verification run's seven others and makes some figures worse.
    let log = head_of_sample(
        dir.path(),
        "modelling_turntable.csv",
        "table_run2.csv",
        5001,
    );
    drop_files(&mut h, &[log]);
    h.get_by_label("Results").click();
    h.run();
    let t = h.state().trained().unwrap();
    let mut worse = 0;
    let mut cells = Vec::new();
    for set in [&t.table.modelling, &t.table.verification] {
        for a in &set.after {
            for pct in [
                a.reduction.max_pct,
                a.reduction.min_pct,
                a.reduction.rms_pct,
            ] {
                worse += usize::from(pct < 0.0);
                cells.push(reduction_cell(pct));
            }
        }
    }
    assert!(worse > 0, "this model makes some figure worse");
    let rows = t.table.modelling.after.len() + t.table.verification.after.len();
    assert_eq!(h.query_all_by_label("  reduction").count(), rows);
    for c in &cells {
        assert!(h.query_all_by_label(c).count() >= 1, "{c} is shown");
    }
    assert!(
        h.query_all_by_label_contains("% worse").count() >= 1,
        "a worsening is marked"
    );
}

#[test]
fn recent_files_are_grouped_by_role_without_the_file_that_failed() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    let good = head_of_sample(
        dir.path(),
        "modelling_turntable.csv",
        "table_run2.csv",
        5001,
    );
    let chamber = head_of_sample(dir.path(), "modelling_thermostat.csv", "chamber.csv", 3001);
    drop_files(&mut h, &[good.clone(), chamber.clone()]);
    drop_files(&mut h, &[broken_log(dir.path())]);
    assert!(!h.state().errors().is_empty());
    let recent = |kind| -> Vec<PathBuf> {
        h.state()
            .persisted()
            .recent(kind)
            .map(Path::to_path_buf)
            .collect()
    };
    assert_eq!(recent(RecentKind::Turntable), [good]);
    assert_eq!(recent(RecentKind::Thermostat), [chamber]);
    assert!(recent(RecentKind::Session).is_empty());
}

#[test]
fn the_keys_of_fig_12_and_of_the_auto_tune_chart_lie_outside_their_data() {
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Fig. 12: residual after compensation")
        .click();
    h.run();
    let fig = h.state().shown_plot("fig12").unwrap().clone();
    let t = h.state().trained().unwrap();
    let temps: Vec<String> = t
        .points
        .temps_c
        .iter()
        .map(|t| format!("{t:.1} °C"))
        .collect();
    let outside = |h: &Harness<'static, WorkbenchApp>,
                   label: &str,
                   fig: &fogcal::app::plots::figure::ShownPlot| {
        let in_figure: Vec<egui::Rect> = h
            .get_all_by_label(label)
            .map(|n| n.rect())
            .filter(|r| fig.rect.contains_rect(*r))
            .collect();
        assert!(!in_figure.is_empty(), "{label} is in the key of {}", fig.id);
        for r in in_figure {
            assert!(
                !r.intersects(fig.plot_rect),
                "{label} at {r:?} is over the data of {}",
                fig.id
            );
        }
    };
    for label in &temps {
        outside(&h, label, &fig);
    }
    h.get_by_label("Model").click();
    h.run();
    let fig = h.state().shown_plot("tuning").unwrap().clone();
    let goals: Vec<String> = h
        .state()
        .tuning()
        .unwrap()
        .goals
        .iter()
        .map(|g| format!("verification, goal {g:.1e}"))
        .collect();
    for label in &goals {
        outside(&h, label, &fig);
    }
}

#[test]
fn fig_12_spreads_the_verification_rates_near_zero_apart() {
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Fig. 12: residual after compensation")
        .click();
    h.run();
    let fig = h.state().shown_plot("fig12").unwrap().clone();
    let mut rates: Vec<f64> = h
        .state()
        .trained()
        .unwrap()
        .points
        .points
        .iter()
        .filter(|p| p.set == fogcal::points::SetRole::Verification)
        .map(|p| p.rate_dps.round())
        .collect();
    rates.sort_by(f64::total_cmp);
    rates.dedup();
    assert!(rates.contains(&1.0) && rates.contains(&5.0) && rates.contains(&280.0));
    let px_per_unit = fig.plot_rect.width() as f64 / (fig.x_range.1 - fig.x_range.0);
    let gaps: Vec<f64> = rates
        .windows(2)
        .map(|w| (fig.x_scale.to_plot(w[1]) - fig.x_scale.to_plot(w[0])) * px_per_unit)
        .collect();
    let closest = gaps.iter().copied().fold(f64::INFINITY, f64::min);
    // On a linear ±300 deg/s axis, 1 and 5 deg/s are a few pixels apart.
    assert!(
        closest >= 15.0,
        "neighbouring rates {closest:.1} px apart: {gaps:?}"
    );
}

#[test]
fn a_slider_tooltip_does_not_cover_the_limit_neurons_checkbox() {
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Model").click();
    h.run();
    h.ctx.all_styles_mut(|s| s.interaction.tooltip_delay = 0.0);
    let hint = "Training stops when the mean squared error on the modelling set falls below this, (deg/s)²";
    h.get_by_role_and_label(Role::Slider, "goal").hover();
    h.run();
    let tooltip = h.get_by_label(hint).rect();
    let checkbox = h.get_by_label("limit neurons").rect();
    assert!(
        !tooltip.intersects(checkbox),
        "{tooltip:?} covers {checkbox:?}"
    );
}

#[test]
fn the_overwrite_dialog_keeps_each_path_on_one_line() {
    let root = tempfile::tempdir().unwrap();
    let dir = root
        .path()
        .join("a rather long folder name for the lab")
        .join("gyro_SN1234_calibration_run_2026-03-05");
    std::fs::create_dir_all(&dir).unwrap();
    let mut h = workbench();
    settle(&mut h);
    h.get_by_label("Export").click();
    h.run();
    h.get_by_role_and_label(Role::TextInput, "folder")
        .set_text_value_accesskit(&dir.display().to_string());
    h.run();
    for _ in 0..2 {
        h.get_by_label_contains("Save session").click();
        h.run();
    }
    let heading = h.get_by_label("Replace existing files?").rect();
    let line = h
        .get_by_label("These files exist already. Replace them?")
        .rect();
    let path = h
        .get_all_by_label_contains("fogcal_job.toml")
        .find(|n| n.rect().top() > heading.top() && n.rect().bottom() <= line.top() + 1.0)
        .expect("the dialog names the file between its heading and its question");
    assert!(
        path.rect().height() <= line.height() + 1.0,
        "one line: {:?}",
        path.rect()
    );
    let text = path
        .accesskit_node()
        .label()
        .or_else(|| path.value())
        .unwrap_or_default();
    assert!(text.ends_with("/fogcal_job.toml"), "{text}");
    let full = dir.join("fogcal_job.toml").display().to_string();
    assert!(text == full || text.contains('…'), "{text} for {full}");
    h.get_by_label("Keep the existing files").click();
    h.run();
}

#[test]
fn the_sample_data_is_labelled_as_simulated_until_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    assert_eq!(h.state().sample_runs(), RunKind::ALL.to_vec());
    h.get_by_label_contains("Simulated sample data");
    let log = head_of_sample(
        dir.path(),
        "modelling_turntable.csv",
        "table_run2.csv",
        5001,
    );
    drop_files(&mut h, &[log]);
    assert_eq!(h.state().sample_runs(), [RunKind::Verification]);
    h.get_by_label_contains("Verification run: simulated sample data");
}
