//! The workbench driven headlessly by widget label (egui_kittest), asserting on the
//! app's state.
#![cfg(feature = "gui")]
// Test code: a failed unwrap is a failed test (helpers outside #[test] fns too).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use fogcal::app::session::RunKind;
use fogcal::app::{PersistedState, Step, WorkbenchApp};

fn workbench() -> Harness<'static, WorkbenchApp> {
    Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .build_eframe(|cc| WorkbenchApp::with_state(&cc.egui_ctx, PersistedState::default()))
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
