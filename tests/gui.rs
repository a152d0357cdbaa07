//! The workbench driven headlessly by widget label (egui_kittest), asserting on the
//! app's state.
#![cfg(feature = "gui")]

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use fogcal::app::{PersistedState, Step, WorkbenchApp};

fn workbench() -> Harness<'static, WorkbenchApp> {
    Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .build_eframe(|cc| WorkbenchApp::with_state(&cc.egui_ctx, PersistedState::default()))
}

#[test]
fn clicking_a_step_tab_shows_that_step() {
    let mut h = workbench();
    h.run();
    assert_eq!(h.state().step(), Step::Results);
    h.get_by_label("Data").click();
    h.run();
    assert_eq!(h.state().step(), Step::Data);
}
