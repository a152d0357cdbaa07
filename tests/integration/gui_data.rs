//! The workbench's Data step driven headlessly (egui_kittest): import options, a
//! mapping remembered per header row, and what a failed import leaves on screen.
#![cfg(feature = "gui")]

use std::path::{Path, PathBuf};

use egui_kittest::kittest::Queryable;
use fogcal::app::Step;
use fogcal::app::session::{LogKind, RunKind};

use crate::gui::{settle, workbench};
use fogcal::import::Role;

/// The first `rows` data rows of the sample modelling log with its header renamed by
/// `header` and the voltage of data row `nan_row` (if any) replaced by NaN.
fn log(dir: &Path, name: &str, header: &str, rows: usize, nan_row: Option<usize>) -> PathBuf {
    let text = std::fs::read_to_string("sample_data/modelling_turntable.csv").unwrap();
    let mut lines: Vec<String> = text.lines().take(rows + 1).map(str::to_owned).collect();
    lines[0] = header.to_owned();
    if let Some(i) = nan_row {
        let mut cells: Vec<&str> = lines[i + 1].split(',').collect();
        cells[3] = "NaN";
        lines[i + 1] = cells.join(",");
    }
    let p = dir.join(name);
    std::fs::write(&p, lines.join("\n") + "\n").unwrap();
    p
}

const HEADER: &str = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]";

#[test]
fn ticking_skip_bad_rows_imports_a_log_with_a_dropout() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    let bad = log(dir.path(), "dropout.csv", HEADER, 3000, Some(1000));
    h.state_mut()
        .choose_file(RunKind::Modelling, LogKind::Turntable, bad.clone());
    settle(&mut h);
    assert!(
        h.state().errors().iter().any(
            |e| e.contains("dropout.csv:1002, column 'u [V]'") && e.contains("--skip-bad-rows")
        ),
        "{:?}",
        h.state().errors()
    );
    h.get_by_label("Data").click();
    h.run();
    assert_eq!(h.state().step(), Step::Data);
    h.get_all_by_label("Import options").next().unwrap().click();
    h.run();
    h.get_all_by_label("Skip bad rows").next().unwrap().click();
    h.step();
    settle(&mut h);
    assert!(
        h.state()
            .run_spec(RunKind::Modelling)
            .settings
            .skip_bad_rows
    );
    let s = h.state().import_summary(RunKind::Modelling).unwrap();
    assert_eq!(s.file, bad);
    assert_eq!((s.rows, s.skipped_rows), (2999, 1));
    assert_eq!(s.skipped_lines, [1002]);
}

#[test]
fn a_mapping_is_remembered_for_the_same_headers_only_and_said_so() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    let two_u = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],u_mon [V]";
    let first = log(dir.path(), "first.csv", two_u, 2000, None);
    h.state_mut()
        .choose_file(RunKind::Modelling, LogKind::Turntable, first);
    settle(&mut h);
    h.state_mut().map_column(
        RunKind::Modelling,
        LogKind::Turntable,
        Role::Voltage,
        Some("u [V]".into()),
    );
    settle(&mut h);
    // Another file with the same headers gets the mapping, and a notice says so.
    let second = log(dir.path(), "second.csv", two_u, 2000, None);
    h.state_mut()
        .choose_file(RunKind::Modelling, LogKind::Turntable, second);
    settle(&mut h);
    let spec = h.state().run_spec(RunKind::Modelling);
    assert_eq!(spec.settings.turntable.voltage.as_deref(), Some("u [V]"));
    assert!(
        h.state()
            .data_notices()
            .iter()
            .any(|n| n.contains("applied the column mapping remembered")
                && n.contains("voltage 'u [V]'")),
        "{:?}",
        h.state().data_notices()
    );
    // A file with other headers is guessed afresh.
    let other = log(dir.path(), "other.csv", HEADER, 2000, None);
    h.state_mut()
        .choose_file(RunKind::Modelling, LogKind::Turntable, other);
    settle(&mut h);
    assert_eq!(
        h.state()
            .run_spec(RunKind::Modelling)
            .settings
            .turntable
            .voltage,
        None
    );
}

#[test]
fn after_a_failed_import_the_path_field_and_preview_show_the_file_in_use() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = workbench();
    settle(&mut h);
    let in_use = h
        .state()
        .imported_spec(RunKind::Modelling)
        .and_then(|s| s.turntable.clone())
        .unwrap();
    let bad = log(dir.path(), "broken.csv", HEADER, 500, Some(10));
    h.state_mut()
        .choose_file(RunKind::Modelling, LogKind::Turntable, bad);
    settle(&mut h);
    assert!(!h.state().errors().is_empty());
    assert_eq!(
        h.state().path_field(RunKind::Modelling, LogKind::Turntable),
        in_use.display()
    );
    assert_eq!(
        h.state()
            .previewed_file(RunKind::Modelling, LogKind::Turntable),
        Some(PathBuf::from("sample_data/modelling_turntable.csv"))
    );
}

#[test]
fn a_path_longer_than_its_field_is_shown_whole_below_it() {
    let dir = tempfile::tempdir().unwrap();
    let deep = dir
        .path()
        .join("calibration-lab/2026/gyro-SN-0042/thermal-chamber-run-03/turntable-logs");
    std::fs::create_dir_all(&deep).unwrap();
    let good = log(
        &deep,
        "modelling_turntable_long_name.csv",
        HEADER,
        3000,
        None,
    );
    let mut h = workbench();
    settle(&mut h);
    h.state_mut()
        .choose_file(RunKind::Modelling, LogKind::Turntable, good.clone());
    settle(&mut h);
    h.get_by_label("Data").click();
    h.run();
    let whole = good.display().to_string();
    assert_eq!(
        h.state().path_field(RunKind::Modelling, LogKind::Turntable),
        whole
    );
    // The field shows the path's start; a label below it holds the whole path.
    assert!(
        h.query_by_label(&whole).is_some(),
        "no label shows {whole} in full"
    );
}
