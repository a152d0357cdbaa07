//! The part of the workbench that survives a restart (eframe persistence): the step the
//! user was on, recent files, settings and theme. The window size is persisted by
//! eframe itself. Everything else (data, points, models, workers) is rebuilt at start.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::session::file::SessionFile;
use super::theme::ThemeChoice;

/// The key under which the state is stored by eframe.
pub const STORAGE_KEY: &str = "fogcal-workbench";

/// How many recent files the Data step lists.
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

/// Everything persisted between runs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PersistedState {
    /// The step shown when the workbench opens.
    pub step: Step,
    /// Files opened recently, newest first.
    pub recent_files: Vec<PathBuf>,
    /// The session file saved or opened last, if any.
    pub last_session: Option<PathBuf>,
    /// User settings.
    pub settings: Settings,
    /// The session as it was when the workbench closed (reopened at start; the
    /// bundled sample session when there is none).
    pub session: Option<SessionFile>,
}

impl PersistedState {
    /// Put `path` at the top of the recent files (once), keeping at most `MAX_RECENT`.
    pub fn remember(&mut self, path: &Path) {
        self.recent_files.retain(|p| p != path);
        self.recent_files.insert(0, path.to_path_buf());
        self.recent_files.truncate(MAX_RECENT);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reopened_file_moves_to_the_top_without_duplicates() {
        let mut s = PersistedState::default();
        for name in ["a.csv", "b.csv", "a.csv"] {
            s.remember(Path::new(name));
        }
        assert_eq!(
            s.recent_files,
            vec![PathBuf::from("a.csv"), PathBuf::from("b.csv")]
        );
    }

    #[test]
    fn the_recent_list_is_bounded() {
        let mut s = PersistedState::default();
        for i in 0..(MAX_RECENT + 5) {
            s.remember(Path::new(&format!("{i}.csv")));
        }
        assert_eq!(s.recent_files.len(), MAX_RECENT);
        assert_eq!(
            s.recent_files[0],
            PathBuf::from(format!("{}.csv", MAX_RECENT + 4))
        );
    }

    #[test]
    fn state_from_an_older_version_missing_fields_still_loads() {
        let s: PersistedState = serde_json::from_str(r#"{"step":"Model"}"#).unwrap();
        assert_eq!(s.step, Step::Model);
        assert_eq!(s.settings, Settings::default());
    }
}
