//! The desktop calibration workbench (egui), behind the default `gui` feature.
//!
//! It holds no calibration logic: every number it shows comes from the library
//! (import, points, calib, rbf). Work that can take longer than a frame runs on a
//! background [`worker`] thread; panels push commands (the `command` module), which are
//! applied after layout.

mod command;
mod flow;
mod frame_time;
pub mod notice;
mod panels;
pub mod plots;
pub mod results;
pub mod session;
mod state;
pub mod theme;
mod view;
pub mod widgets;
mod workbench;
pub mod worker;

pub use state::{PersistedState, RecentKind, Settings, Step};
pub use theme::ThemeChoice;
pub use view::Ask;
pub use workbench::WorkbenchApp;

/// Open the workbench window (blocks until it is closed).
pub fn run(job: Option<std::path::PathBuf>) -> anyhow::Result<()> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("fogcal workbench")
            .with_app_id("fogcal")
            .with_inner_size([1440.0, 900.0])
            .with_min_inner_size([960.0, 600.0]),
        ..Default::default()
    };
    eframe::run_native(
        "fogcal",
        options,
        Box::new(move |cc| {
            let mut app = WorkbenchApp::new(cc);
            if let Some(path) = &job {
                app.open_job(path);
            }
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow::anyhow!("cannot open the workbench window: {e}"))
}
