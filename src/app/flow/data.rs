//! The Data step's state and work: which logs are chosen, their previews, the import
//! workers, and what dropped files become.

use std::collections::HashMap;
use std::path::PathBuf;

use crate::app::notice::Level;
use crate::app::session::import::preview_log;
use crate::app::session::{ImportedRun, LogKind, RunKind, RunSpec, SourceSpec, import_run, sample};
use crate::app::state::Step;
use crate::app::workbench::WorkbenchApp;
use crate::app::worker::{Poll, Worker};
use crate::import::{
    FilePreview, ImportSettings, ImportWarning, LogSource, Role, ThermostatMapping,
    TurntableMapping, preview,
};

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
    /// Why the last import of each run's chosen logs failed (the run then still uses
    /// its previous import, whose logs the path fields show).
    pub failed: [Option<String>; 2],
    /// The previews of the logs of each run's last successful import.
    pub in_use_previews: HashMap<Slot, FilePreview>,
    /// Column mappings the user chose, by log kind and exact header row: applied
    /// (and said so) to a newly chosen file with the same headers, never to another.
    pub remembered: HashMap<(LogKind, Vec<String>), RememberedMapping>,
    /// A remembered mapping applied to each run's chosen logs, said when the import ends.
    pub applied: [Option<String>; 2],
}

/// A column mapping remembered for files with one header row.
#[derive(Clone, Debug, PartialEq)]
pub enum RememberedMapping {
    /// A turntable log's.
    Turntable(TurntableMapping),
    /// A thermostat log's.
    Thermostat(ThermostatMapping),
}

impl RememberedMapping {
    /// The mapping of `log` in `settings`.
    fn of(settings: &ImportSettings, log: LogKind) -> Self {
        match log {
            LogKind::Turntable => Self::Turntable(settings.turntable.clone()),
            LogKind::Thermostat => Self::Thermostat(settings.thermostat.clone()),
        }
    }

    /// Put it into `settings`.
    fn apply(&self, settings: &mut ImportSettings) {
        match self {
            Self::Turntable(m) => settings.turntable = m.clone(),
            Self::Thermostat(m) => settings.thermostat = m.clone(),
        }
    }

    /// `voltage 'u_mV', unused 'ref'`: what it sets, for a notice.
    fn describe(&self) -> String {
        let (named, unused): (Vec<(&str, &Option<String>)>, &[String]) = match self {
            Self::Turntable(m) => (
                vec![
                    ("time", &m.time),
                    ("command", &m.command),
                    ("rate", &m.rate),
                    ("voltage", &m.voltage),
                    ("temperature", &m.temp),
                ],
                &m.unused,
            ),
            Self::Thermostat(m) => (
                vec![("time", &m.time), ("chamber temperature", &m.temp)],
                &m.unused,
            ),
        };
        let mut parts: Vec<String> = named
            .into_iter()
            .filter_map(|(role, h)| h.as_ref().map(|h| format!("{role} '{h}'")))
            .collect();
        parts.extend(unused.iter().map(|h| format!("'{h}' unused")));
        parts.join(", ")
    }

    /// Whether it sets nothing (everything guessed).
    fn is_empty(&self) -> bool {
        match self {
            Self::Turntable(m) => *m == TurntableMapping::default(),
            Self::Thermostat(m) => *m == ThermostatMapping::default(),
        }
    }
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
        self.apply_remembered(slot);
        self.start_import(run);
    }

    /// Map a column to a role and import the run again.
    pub(crate) fn set_role(&mut self, slot: Slot, role: Role, header: Option<String>) {
        let (run, log) = slot;
        self.data.specs[run.index()].set_role(log, role, header);
        self.remember(slot);
        self.start_import(run);
    }

    /// New import settings for a run (from the Data step's controls): import again.
    pub(crate) fn set_import(&mut self, run: RunKind, settings: ImportSettings) {
        let spec = &mut self.data.specs[run.index()];
        if spec.settings == settings {
            return;
        }
        let unused_changed = spec.settings.turntable.unused != settings.turntable.unused
            || spec.settings.thermostat.unused != settings.thermostat.unused;
        spec.settings = settings;
        for log in [LogKind::Turntable, LogKind::Thermostat] {
            self.remember((run, log));
            if unused_changed {
                self.refresh_preview((run, log));
            }
        }
        self.start_import(run);
    }

    /// The header row of a slot's previewed log.
    fn headers(&self, slot: Slot) -> Option<Vec<String>> {
        match self.data.previews.get(&slot) {
            Some(Ok(p)) => Some(p.headers.iter().map(|h| h.raw.clone()).collect()),
            _ => None,
        }
    }

    /// Remember the slot's mapping for files with its header row.
    fn remember(&mut self, slot: Slot) {
        let Some(headers) = self.headers(slot) else {
            return;
        };
        let mapping = RememberedMapping::of(&self.data.specs[slot.0.index()].settings, slot.1);
        self.data.remembered.insert((slot.1, headers), mapping);
    }

    /// Apply the mapping remembered for the slot's header row, if any, and say so.
    fn apply_remembered(&mut self, slot: Slot) {
        let Some(headers) = self.headers(slot) else {
            return;
        };
        let Some(mapping) = self.data.remembered.get(&(slot.1, headers)).cloned() else {
            return;
        };
        if mapping.is_empty() {
            return;
        }
        mapping.apply(&mut self.data.specs[slot.0.index()].settings);
        self.refresh_preview(slot);
        self.data.applied[slot.0.index()] = Some(format!(
            "{} — {}: applied the column mapping remembered for files with these headers: {}",
            slot.0.label(),
            slot.1.label(),
            mapping.describe()
        ));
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
            let kind = match preview(&LogSource::file(path.clone()), 1, &[]) {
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
                    self.data.failed[run.index()] = None;
                    self.notices.clear_step(Step::Data);
                    if let Some(text) = self.data.applied[run.index()].take() {
                        self.notices.push(Level::Info, Step::Data, text);
                    }
                    for log in [LogKind::Turntable, LogKind::Thermostat] {
                        match self.data.previews.get(&(run, log)) {
                            Some(Ok(p)) => {
                                self.data.in_use_previews.insert((run, log), p.clone());
                            }
                            _ => {
                                self.data.in_use_previews.remove(&(run, log));
                            }
                        }
                    }
                    let warnings = imported
                        .thermostat
                        .iter()
                        .flat_map(|t| t.warnings.iter())
                        .chain(&imported.summary.warnings)
                        // The run's status line says which temperature is used.
                        .filter(|w| !matches!(w, ImportWarning::BothTemperatures { .. }))
                        .map(ToString::to_string)
                        .collect::<Vec<_>>();
                    for w in warnings {
                        self.notices.push(
                            Level::Warning,
                            Step::Data,
                            format!("{}: {w}", run.label()),
                        );
                    }
                    self.check_hashes(run, &imported);
                    self.data.runs[run.index()] = Some(imported);
                    self.view.envelopes.clear();
                    self.session_run_changed(run);
                }
                Poll::Failed(e) => {
                    self.data.imports[run.index()] = None;
                    let kept = self.data.runs[run.index()].as_ref().map(|r| r.spec.clone());
                    let still = match &kept {
                        Some(spec) => {
                            // The path fields show the logs still in use.
                            for log in [LogKind::Turntable, LogKind::Thermostat] {
                                let text = spec
                                    .source(log)
                                    .map(SourceSpec::display)
                                    .unwrap_or_default();
                                self.data.path_text.insert((run, log), text);
                            }
                            let name = spec
                                .turntable
                                .as_ref()
                                .map(SourceSpec::display)
                                .unwrap_or_default();
                            format!("\nStill using the previous import ({name}).")
                        }
                        None => String::new(),
                    };
                    self.data.failed[run.index()] = Some(e.clone());
                    if let Some(text) = self.data.applied[run.index()].take() {
                        self.notices.push(Level::Info, Step::Data, text);
                    }
                    self.notices
                        .error(Step::Data, format!("{}: {e}{still}", run.label()));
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

/// What the Data step shows, for tests and scripts driving the workbench.
impl WorkbenchApp {
    /// The logs and import settings chosen for a run.
    pub fn run_spec(&self, run: RunKind) -> &RunSpec {
        &self.data.specs[run.index()]
    }

    /// The logs and settings of the run's last successful import.
    pub fn imported_spec(&self, run: RunKind) -> Option<&RunSpec> {
        self.data.run(run).map(|r| &r.spec)
    }

    /// What the last successful import read.
    pub fn import_summary(&self, run: RunKind) -> Option<&crate::import::ImportSummary> {
        self.data.run(run).map(|r| &r.summary)
    }

    /// The text of a log's path field.
    pub fn path_field(&self, run: RunKind, log: LogKind) -> String {
        self.data
            .path_text
            .get(&(run, log))
            .cloned()
            .unwrap_or_default()
    }

    /// The file whose preview the mapping view shows as in use for a log.
    pub fn previewed_file(&self, run: RunKind, log: LogKind) -> Option<PathBuf> {
        let slot = (run, log);
        if self.data.failed[run.index()].is_some()
            && let Some(p) = self.data.in_use_previews.get(&slot)
        {
            return Some(p.file.clone());
        }
        match self.data.previews.get(&slot) {
            Some(Ok(p)) => Some(p.file.clone()),
            _ => None,
        }
    }

    /// The text of every notice of the Data step, oldest first.
    pub fn data_notices(&self) -> Vec<String> {
        self.notices
            .for_step(Step::Data)
            .map(|(_, n)| n.text.clone())
            .collect()
    }

    /// Map a column of a log to a role (`None`: guess) and import the run again, as
    /// the mapping view's menu does.
    pub fn map_column(&mut self, run: RunKind, log: LogKind, role: Role, header: Option<String>) {
        self.set_role((run, log), role, header);
    }

    /// Use a file for a log and import the run again, as the path field does.
    pub fn choose_file(&mut self, run: RunKind, log: LogKind, path: PathBuf) {
        self.set_source((run, log), Some(SourceSpec::File(path)));
    }
}
