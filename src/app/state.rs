//! The part of the workbench that survives a restart (eframe persistence): the step the
//! user was on, recent files (grouped by what they are: turntable log, thermostat log,
//! session), settings and theme. The window size is persisted by eframe itself.
//! Everything else (data, points, models, workers) is rebuilt at start.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::session::LogKind;
use super::session::file::SessionFile;
use super::theme::ThemeChoice;

/// The key under which the state is stored by eframe.
pub const STORAGE_KEY: &str = "fogcal-workbench";

/// How many recent files of each kind are kept.
pub const MAX_RECENT: usize = 12;

/// The workflow steps, left to right.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Step {
    /// Import turntable and thermostat logs.
    Data,
    /// Plateaus → calibration points; K0/u0.
    Points,
    /// Modelling / verification split.
    Split,
    /// RBF parameters, training and tuning.
    Model,
    /// The paper's figures and the before/after table.
    #[default]
    Results,
    /// Model, C source, report, plot and session files.
    Export,
}

impl Step {
    /// Every step, in workflow order.
    pub const ALL: [Self; 6] = [
        Self::Data,
        Self::Points,
        Self::Split,
        Self::Model,
        Self::Results,
        Self::Export,
    ];

    /// Name shown on the step's tab.
    pub fn label(self) -> &'static str {
        match self {
            Self::Data => "Data",
            Self::Points => "Points",
            Self::Split => "Split",
            Self::Model => "Model",
            Self::Results => "Results",
            Self::Export => "Export",
        }
    }

    /// Tooltip of the step's tab.
    pub fn hint(self) -> &'static str {
        match self {
            Self::Data => {
                "Import the turntable and thermostat logs of the modelling and verification runs"
            }
            Self::Points => {
                "Rate plateaus of the raw log, the calibration points and the factory K0/u0"
            }
            Self::Split => {
                "Which points train the model (modelling) and which test it (verification)"
            }
            Self::Model => "RBF spread, goal and neurons; retrains on every change; auto-tune",
            Self::Results => "The paper's figures and the before/after error table",
            Self::Export => "Model file, C source, report, plot image and session file",
        }
    }
}

/// Settings the user chooses once and expects to keep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// Light, dark or the desktop's choice.
    pub theme: ThemeChoice,
    /// Delay between the last parameter change and the retrain it triggers, ms.
    pub retrain_debounce_ms: u64,
    /// Show the frame-time readout in the status bar.
    pub show_frame_time: bool,
    /// Folder the Export step writes to.
    pub export_dir: String,
    /// Start of the exported files' names (`<base>_model.json`, …).
    pub export_base: String,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            theme: ThemeChoice::System,
            retrain_debounce_ms: 120,
            show_frame_time: true,
            export_dir: std::env::current_dir()
                .map(|d| d.display().to_string())
                .unwrap_or_else(|_| ".".into()),
            export_base: "fogcal".into(),
        }
    }
}

/// What a recent file is, which decides where it is offered again: a turntable log
/// in the turntable slots, a thermostat log in the thermostat slots, a session in the
/// Export step's "Open session".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum RecentKind {
    /// A turntable log.
    Turntable,
    /// A thermostat log.
    Thermostat,
    /// A saved session file.
    Session,
}

impl RecentKind {
    /// Every kind, in menu order.
    pub const ALL: [Self; 3] = [Self::Turntable, Self::Thermostat, Self::Session];

    /// 0, 1, 2 in [`ALL`](Self::ALL) order (array index).
    pub fn index(self) -> usize {
        match self {
            Self::Turntable => 0,
            Self::Thermostat => 1,
            Self::Session => 2,
        }
    }

    /// Heading of the kind's group in a menu.
    pub fn label(self) -> &'static str {
        match self {
            Self::Turntable => "Turntable logs",
            Self::Thermostat => "Thermostat logs",
            Self::Session => "Sessions",
        }
    }
}

impl From<LogKind> for RecentKind {
    fn from(log: LogKind) -> Self {
        match log {
            LogKind::Turntable => Self::Turntable,
            LogKind::Thermostat => Self::Thermostat,
        }
    }
}

/// A file opened recently and what it was opened as.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RecentFile {
    /// What it is.
    pub kind: RecentKind,
    /// Where it is.
    pub path: PathBuf,
}

/// Everything persisted between runs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PersistedState {
    /// The step shown when the workbench opens.
    pub step: Step,
    /// Files opened recently, newest first, at most [`MAX_RECENT`] of each kind. A
    /// file that failed to load is taken out again ([`forget`](Self::forget)).
    pub recent: Vec<RecentFile>,
    /// The session file saved or opened last, if any.
    pub last_session: Option<PathBuf>,
    /// User settings.
    pub settings: Settings,
    /// The session as it was when the workbench closed (reopened at start; the
    /// bundled sample session when there is none).
    pub session: Option<SessionFile>,
}

impl PersistedState {
    /// Put `path` at the top of the recent files as a `kind` (once: a file opened as
    /// another kind before is moved to this one), keeping at most [`MAX_RECENT`] of
    /// each kind. Call it when a file is chosen; [`forget`](Self::forget) it when it
    /// then fails to load.
    pub fn remember(&mut self, kind: RecentKind, path: &Path) {
        self.recent.retain(|r| r.path != path);
        self.recent.insert(
            0,
            RecentFile {
                kind,
                path: path.to_path_buf(),
            },
        );
        let mut kept = [0usize; 3];
        self.recent.retain(|r| {
            let n = &mut kept[r.kind.index()];
            *n += 1;
            *n <= MAX_RECENT
        });
    }

    /// Take `path` out of the recent files (it failed to load).
    pub fn forget(&mut self, path: &Path) {
        self.recent.retain(|r| r.path != path);
    }

    /// The recent files of one kind, newest first.
    pub fn recent(&self, kind: RecentKind) -> impl Iterator<Item = &Path> {
        self.recent
            .iter()
            .filter(move |r| r.kind == kind)
            .map(|r| r.path.as_path())
    }

    /// The file opened last, of any kind (where a file dialog starts).
    pub fn newest_recent(&self) -> Option<&Path> {
        self.recent.first().map(|r| r.path.as_path())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paths(s: &PersistedState, kind: RecentKind) -> Vec<PathBuf> {
        s.recent(kind).map(Path::to_path_buf).collect()
    }

    #[test]
    fn a_reopened_file_moves_to_the_top_without_duplicates() {
        let mut s = PersistedState::default();
        for name in ["a.csv", "b.csv", "a.csv"] {
            s.remember(RecentKind::Turntable, Path::new(name));
        }
        assert_eq!(
            paths(&s, RecentKind::Turntable),
            vec![PathBuf::from("a.csv"), PathBuf::from("b.csv")]
        );
    }

    #[test]
    fn recent_files_are_grouped_by_kind() {
        let mut s = PersistedState::default();
        s.remember(RecentKind::Turntable, Path::new("table.csv"));
        s.remember(RecentKind::Thermostat, Path::new("chamber.csv"));
        s.remember(RecentKind::Session, Path::new("run.json"));
        assert_eq!(
            paths(&s, RecentKind::Turntable),
            [PathBuf::from("table.csv")]
        );
        assert_eq!(
            paths(&s, RecentKind::Thermostat),
            [PathBuf::from("chamber.csv")]
        );
        assert_eq!(paths(&s, RecentKind::Session), [PathBuf::from("run.json")]);
        assert_eq!(s.newest_recent(), Some(Path::new("run.json")));
        // Opened as the other kind: it moves there, it is not listed twice.
        s.remember(RecentKind::Thermostat, Path::new("table.csv"));
        assert!(paths(&s, RecentKind::Turntable).is_empty());
        assert_eq!(paths(&s, RecentKind::Thermostat).len(), 2);
    }

    #[test]
    fn a_forgotten_file_leaves_the_recent_list() {
        let mut s = PersistedState::default();
        s.remember(RecentKind::Turntable, Path::new("good.csv"));
        s.remember(RecentKind::Turntable, Path::new("bad.csv"));
        s.forget(Path::new("bad.csv"));
        assert_eq!(
            paths(&s, RecentKind::Turntable),
            [PathBuf::from("good.csv")]
        );
    }

    #[test]
    fn the_recent_list_is_bounded_per_kind() {
        let mut s = PersistedState::default();
        s.remember(RecentKind::Session, Path::new("kept.json"));
        for i in 0..(MAX_RECENT + 5) {
            s.remember(RecentKind::Turntable, Path::new(&format!("{i}.csv")));
        }
        let table = paths(&s, RecentKind::Turntable);
        assert_eq!(table.len(), MAX_RECENT);
        assert_eq!(table[0], PathBuf::from(format!("{}.csv", MAX_RECENT + 4)));
        assert_eq!(paths(&s, RecentKind::Session), [PathBuf::from("kept.json")]);
    }

    #[test]
    fn state_from_an_older_version_missing_fields_still_loads() {
        let s: PersistedState =
            serde_json::from_str(r#"{"step":"Model","recent_files":["old.csv"]}"#).unwrap();
        assert_eq!(s.step, Step::Model);
        assert!(s.recent.is_empty(), "ungrouped recent files are dropped");
        assert_eq!(s.settings, Settings::default());
    }
}
