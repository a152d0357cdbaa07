//! The workbench's side of the library's session core: imported runs and changed
//! settings go into the [`Session`](crate::session::Session), which recomputes exactly
//! the stages downstream of the change (points, nominal, split: synchronous, about a
//! millisecond at the paper's size); a stale model stage schedules a retrain.

use std::sync::Arc;

use crate::app::session::RunKind;
use crate::session::{ImportedRun, RunContent, Settings, Stage};

impl WorkbenchApp {
    /// Hand a run's imported samples (or its removal) to the session, then refresh.
    pub(crate) fn session_run_changed(&mut self, run: RunKind) {
        let data = self.data.run(run).map(|r| {
            Arc::new(ImportedRun {
                name: r.summary.file.clone(),
                content: RunContent::Samples {
                    samples: r.samples.clone(),
                    summary: Box::new(r.summary.clone()),
                },
                files: self.input_files_of(run),
                warnings: r.summary.warnings.clone(),
            })
        });
        self.session.set_run(run, data);
        self.session_changed(true);
    }

    /// New settings for any stage: the session invalidates from the first stage whose
    /// settings differ.
    pub(crate) fn set_settings(&mut self, settings: Settings, debounce: bool) {
        self.session.set_settings(settings);
        self.session_changed(debounce);
    }

    /// Recompute the session's cheap stages; retrain when the model stage went stale.
    pub(crate) fn session_changed(&mut self, debounce: bool) {
        self.session.refresh();
        if self.session.is_stale(Stage::Model) {
            self.schedule_training(debounce);
        }
    }
}

use crate::app::workbench::WorkbenchApp;
