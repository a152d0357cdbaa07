//! The Data step's state and work: which logs are chosen, their previews, the import
//! workers, and what dropped files become.

use std::collections::HashMap;
use std::path::PathBuf;

use crate::app::session::import::preview_log;
use crate::app::session::{ImportedRun, LogKind, RunKind, RunSpec, SourceSpec, import_run, sample};
use crate::app::state::Step;
use crate::app::workbench::WorkbenchApp;
use crate::app::worker::{Poll, Worker};
use crate::import::{FilePreview, LogSource, Role, preview};

/// A log slot: one of the four logs of a session.
pub type Slot = (RunKind, LogKind);

/// Everything the Data step holds.
#[derive(Default)]
pub struct DataState {
    /// The logs and mappings chosen for each run (may differ from what is imported
    /// while an import runs or after one failed).
    pub specs: [RunSpec; 2],
    /// The last successful import of each run.
    pub runs: [Option<ImportedRun>; 2],
    /// The import running for each run.
    pub imports: [Option<Worker<ImportedRun>>; 2],
    /// The first rows of each chosen log, or why they could not be read.
    pub previews: HashMap<Slot, Result<FilePreview, String>>,
    /// Text of the path fields.
    pub path_text: HashMap<Slot, String>,
    /// SHA-256 of each run's logs recorded in a reopened session (turntable,
    /// thermostat), checked when the run is imported.
    pub expected_sha256: [Option<(Option<String>, Option<String>)>; 2],
}

impl DataState {
    /// The imported run, if any.
    pub fn run(&self, run: RunKind) -> Option<&ImportedRun> {
        self.runs[run.index()].as_ref()
    }

    /// Whether an import is running.
    pub fn importing(&self) -> bool {
        self.imports.iter().any(Option::is_some)
    }
}

impl WorkbenchApp {
    /// Choose a log for a slot, preview it and import the run again.
    pub(crate) fn set_source(&mut self, slot: Slot, source: Option<SourceSpec>) {
        let (run, log) = slot;
        if let Some(SourceSpec::File(p)) = &source {
            self.state.remember(log.into(), p);
        }
        self.data.specs[run.index()].set_source(log, source);
        self.refresh_preview(slot);
        self.start_import(run);
    }

    /// Map a column to a role and import the run again.
    pub(crate) fn set_role(&mut self, slot: Slot, role: Role, header: Option<String>) {
        let (run, log) = slot;
        self.data.specs[run.index()].set_role(log, role, header);
        self.start_import(run);
    }

    /// Read the first rows of a slot's log for the mapping view.
    fn refresh_preview(&mut self, slot: Slot) {
        let spec = &self.data.specs[slot.0.index()];
        match preview_log(spec, slot.1) {
            Some(p) => {
                let text = spec
                    .source(slot.1)
                    .map(SourceSpec::display)
                    .unwrap_or_default();
                self.data.path_text.insert(slot, text);
                self.data
                    .previews
                    .insert(slot, p.map_err(|e| format!("{e:#}")));
            }
            None => {
                self.data.previews.remove(&slot);
                self.data.path_text.insert(slot, String::new());
            }
        }
    }

    /// Start importing a run from its chosen logs, cancelling an import in progress.
    pub(crate) fn start_import(&mut self, run: RunKind) {
        let spec = self.data.specs[run.index()].clone();
        if spec.turntable.is_none() {
            return;
        }
        let ctx = self.ctx.clone();
        let worker = Worker::spawn(
            format!("importing the {}", run.label().to_lowercase()),
            move || ctx.request_repaint(),
            move |reporter, cancel| import_run(spec, reporter, cancel),
        );
        self.data.imports[run.index()] = Some(worker);
    }

    /// Put the bundled sample session back.
    pub(crate) fn load_sample(&mut self) {
        self.data.specs = sample::runs();
        self.data.expected_sha256 = [None, None];
        // The sample session opens worked through with tuned settings.
        let mut settings = self.session.settings().clone();
        settings.model.spread = crate::report::Setting::Auto;
        settings.model.goal = crate::report::Setting::Auto;
        self.session.set_settings(settings);
        for run in RunKind::ALL {
            self.refresh_previews(run);
            self.start_import(run);
        }
    }

    /// Preview both logs of a run.
    pub(crate) fn refresh_previews(&mut self, run: RunKind) {
        for log in [LogKind::Turntable, LogKind::Thermostat] {
            self.refresh_preview((run, log));
        }
    }

    /// Warn when a reopened session's log no longer has the bytes it was saved with.
    fn check_hashes(&mut self, run: RunKind, imported: &ImportedRun) {
        let Some((turntable, thermostat)) = self.data.expected_sha256[run.index()].take() else {
            return;
        };
        let pairs = [
            (
                turntable,
                Some(imported.turntable_sha256.clone()),
                LogKind::Turntable,
            ),
            (
                thermostat,
                imported.thermostat_sha256.clone(),
                LogKind::Thermostat,
            ),
        ];
        for (expected, actual, log) in pairs {
            if let (Some(e), Some(a)) = (expected, actual)
                && e != a
            {
                let name = imported
                    .spec
                    .source(log)
                    .map(SourceSpec::display)
                    .unwrap_or_default();
                self.notices.push(
                    crate::app::notice::Level::Warning,
                    Step::Data,
                    format!("{name}: the file changed since the session was saved (SHA-256 {a}, recorded {e})"),
                );
            }
        }
    }

    /// Files dropped on the window: each is previewed and goes to the slot its columns
    /// and name suggest (a turntable log has rate and voltage columns; "verif" in the
    /// name means the verification run). The runs they touch are imported again.
    pub(crate) fn drop_files(&mut self, paths: Vec<PathBuf>) {
        let mut turntables = 0;
        let mut touched = Vec::new();
        for path in paths {
            let kind = match preview(&LogSource::file(path.clone()), 1) {
                Ok(p) if p.turntable_roles.contains(&Some(Role::Voltage)) => LogKind::Turntable,
                Ok(p) if p.thermostat_roles.contains(&Some(Role::ThermoTemp)) => {
                    LogKind::Thermostat
                }
                Ok(_) => {
                    self.notices.error(
                        Step::Data,
                        format!(
                            "{}: neither a turntable log (time, rate, voltage columns) nor a \
                             thermostat log (time, temperature); open it in a slot to map \
                             its columns by hand",
                            path.display()
                        ),
                    );
                    continue;
                }
                Err(e) => {
                    self.notices.error(Step::Data, e.to_string());
                    continue;
                }
            };
            let name = path.file_name().map(|n| n.to_string_lossy().to_lowercase());
            let named_verification = name
                .as_deref()
                .is_some_and(|n| ["verif", "valid", "test"].iter().any(|w| n.contains(w)));
            let run = if named_verification || (kind == LogKind::Turntable && turntables > 0) {
                RunKind::Verification
            } else {
                RunKind::Modelling
            };
            if kind == LogKind::Turntable {
                turntables += 1;
            }
            self.state.remember(kind.into(), &path);
            self.data.specs[run.index()].set_source(kind, Some(SourceSpec::File(path)));
            self.refresh_preview((run, kind));
            if !touched.contains(&run) {
                touched.push(run);
            }
        }
        for run in touched {
            self.start_import(run);
        }
    }

    /// Collect finished imports.
    pub(crate) fn poll_data(&mut self) {
        for run in RunKind::ALL {
            let Some(worker) = self.data.imports[run.index()].as_mut() else {
                continue;
            };
            match worker.poll() {
                Poll::Running => {}
                Poll::Done(imported) => {
                    self.data.imports[run.index()] = None;
                    self.notices.clear_step(Step::Data);
                    self.check_hashes(run, &imported);
                    self.data.runs[run.index()] = Some(imported);
                    self.view.envelopes.clear();
                    self.session_run_changed(run);
                }
                Poll::Failed(e) => {
                    self.data.imports[run.index()] = None;
                    self.notices.error(
                        Step::Data,
                        format!(
                            "{}: {e}\nThe previously imported data is kept.",
                            run.label()
                        ),
                    );
                }
            }
        }
    }

    /// Cancel the running imports.
    pub(crate) fn cancel_imports(&mut self) {
        for w in self.data.imports.iter().flatten() {
            w.cancel();
        }
    }
}
