//! Choices that only change what is shown, not any result: which run the raw-log plot
//! shows, which temperature the per-temperature figures show.

use super::session::RunKind;

/// View-only selections of the workbench.
#[derive(Clone, Debug)]
pub struct ViewState {
    /// The run shown in the Points step's raw-log plot.
    pub points_run: RunKind,
}

impl Default for ViewState {
    fn default() -> Self {
        Self {
            points_run: RunKind::Modelling,
        }
    }
}
