//! Saving and reopening the workbench's session as a job file, and restoring it at
//! start.

use std::path::Path;

use crate::app::session::RunKind;
use crate::app::session::file::{RecordedRun, SessionFile};
use crate::app::state::{RecentKind, Step};
use crate::app::workbench::WorkbenchApp;

impl WorkbenchApp {
    /// The session as it stands: sources with hashes, mappings, settings.
    pub(crate) fn session_file(&self) -> SessionFile {
        let run = |k: RunKind| {
            let spec = self.data.specs[k.index()].clone();
            let imported = self.data.run(k).filter(|r| r.spec == spec);
            RecordedRun {
                turntable_sha256: imported.map(|r| r.turntable_sha256.clone()),
                thermostat_sha256: imported.and_then(|r| r.thermostat_sha256.clone()),
                spec,
            }
        };
        SessionFile {
            runs: [run(RunKind::Modelling), run(RunKind::Verification)],
            settings: self.session.settings().clone(),
            record: self.record.clone(),
        }
    }

    /// Reopen a saved session (a job file): its logs are imported again.
    pub(crate) fn open_session(&mut self, path: &Path) {
        let s = match SessionFile::load(path) {
            Ok(s) => s,
            Err(e) => {
                self.notices.error(Step::Data, format!("{e:#}"));
                self.state.forget(path);
                return;
            }
        };
        self.apply_session(s);
        self.state.last_session = Some(path.to_path_buf());
        self.state.remember(RecentKind::Session, path);
        self.notices
            .info(Step::Data, format!("opened job {}", path.display()));
    }

    /// Open a job file given on the command line (`fogcal gui job.toml`).
    pub fn open_job(&mut self, path: &Path) {
        self.open_session(path);
        self.state.step = Step::Results;
    }

    /// Take over a session's logs and settings and import its runs.
    pub(crate) fn apply_session(&mut self, s: SessionFile) {
        self.record = s.record;
        self.session.set_settings(s.settings);
        for (k, run) in RunKind::ALL.into_iter().zip(s.runs) {
            self.data.expected_sha256[k.index()] =
                Some((run.turntable_sha256, run.thermostat_sha256));
            self.data.specs[k.index()] = run.spec;
            self.refresh_previews(k);
            self.start_import(k);
        }
    }
}
