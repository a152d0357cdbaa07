//! What buttons ask for. Panels push commands while they lay out; the workbench applies
//! them after the frame's layout, so drawing never changes the data it is drawing.

use std::path::PathBuf;

use super::flow::data::Slot;
use super::flow::dialog::Purpose;
use super::flow::export::Artifact;
use super::session::{RunKind, SourceSpec};
use super::state::Step;
use super::theme::ThemeChoice;
use crate::import::{ImportSettings, Role};
use crate::points::PlateauOptions;
use crate::session::{FirmwareSettings, ModelSettings, NominalSettings, SplitSettings};

/// A request from the UI, applied after layout by the workbench.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Show another workflow step.
    Show(Step),
    /// Switch the colour theme.
    SetTheme(ThemeChoice),
    /// Stop the running background job(s).
    CancelWork,
    /// Remove a notice (index as listed by the notices).
    Dismiss(usize),
    /// Use this log (or none) for a slot, and import the run again.
    SetSource(Slot, Option<SourceSpec>),
    /// Open the file dialog.
    Browse(Purpose),
    /// Map a role of a slot's log to a column header (`None`: guess).
    SetRole(Slot, Role, Option<String>),
    /// New import settings for a run (units, temperature source, clock offset, bad
    /// rows, unused columns): import it again.
    SetImport(RunKind, Box<ImportSettings>),
    /// Files dropped on the window.
    DropFiles(Vec<PathBuf>),
    /// Reload the bundled sample session.
    LoadSample,
    /// New plateau-detection settings: re-segment both runs.
    SetPlateau(PlateauOptions),
    /// New source of K0/u0.
    SetNominal(NominalSettings),
    /// New split settings.
    SetSplit(SplitSettings),
    /// Reopen a saved session file.
    OpenSession(PathBuf),
    /// Write an artefact (asking before replacing a file).
    Export(Artifact),
    /// The user confirmed replacing the files of the pending export.
    ConfirmOverwrite,
    /// The user declined replacing them.
    CancelOverwrite,
    /// Search spread and goal by cross-validation and apply the best.
    AutoTune,
    /// New RBF settings; `true`: retrain now (released, typed), `false`: debounced.
    SetModel(ModelSettings, bool),
    /// New firmware export settings (nothing is retrained).
    SetFirmware(FirmwareSettings),
}
