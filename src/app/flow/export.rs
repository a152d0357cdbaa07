//! Writing files: the session (to reopen), a plot as PNG and SVG (see
//! [`plot_image`](super::plot_image)), and the model artefacts. Every write is atomic and never replaces a file
//! without the user confirming it in a dialog.

use std::path::{Path, PathBuf};

use super::plot_image::{DEFAULT_PLOT_PX, plot_paths};
use crate::app::state::Step;
use crate::app::workbench::WorkbenchApp;
use crate::fsio::Overwrite;

/// One file (or file pair) the Export step writes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Artifact {
    /// The model file (JSON) of the current model.
    Model,
    /// The model as C99 source (header and source in a folder), in the precision of
    /// the firmware settings.
    CSource,
    /// The model as a bilinear lookup table in C99 float (header, source and CSV in a
    /// folder), by the firmware settings.
    Lut,
    /// Every point with its nominal rate, estimate and residual (CSV).
    Residuals,
    /// The before/after figures and the comparison (JSON).
    Report,
    /// The printable calibration report (one self-contained HTML file).
    Html,
    /// The session as a job file (TOML; `fogcal run` runs it).
    Session,
    /// A plot, by its figure id: PNG and SVG.
    Plot(String),
}

impl Artifact {
    /// The files it writes, in `dir` with the `base` name.
    pub fn paths(&self, dir: &Path, base: &str) -> Vec<PathBuf> {
        match self {
            Self::Model => vec![dir.join(format!("{base}_model.json"))],
            Self::CSource => {
                let c = dir.join(format!("{base}_c"));
                vec![
                    c.join(crate::model_file::export_c::HEADER_NAME),
                    c.join(crate::model_file::export_c::SOURCE_NAME),
                ]
            }
            Self::Lut => {
                use crate::model_file::{export_c, export_lut};
                let c = dir.join(format!("{base}_lut"));
                [
                    export_c::HEADER_NAME,
                    export_c::SOURCE_NAME,
                    export_lut::CSV_NAME,
                ]
                .map(|n| c.join(n))
                .to_vec()
            }
            Self::Residuals => vec![dir.join(format!("{base}_residuals.csv"))],
            Self::Report => vec![dir.join(format!("{base}_report.json"))],
            Self::Html => vec![dir.join(format!("{base}_report.html"))],
            Self::Session => vec![dir.join(format!("{base}_job.toml"))],
            Self::Plot(id) => plot_paths(dir, base, id),
        }
    }
}

/// A write waiting for the user to confirm replacing existing files.
#[derive(Clone, Debug, PartialEq)]
pub struct Confirm {
    /// What to write.
    pub artifact: Artifact,
    /// The files that exist already.
    pub existing: Vec<PathBuf>,
}

/// State of the Export step.
pub struct ExportState {
    /// A write waiting for confirmation.
    pub confirm: Option<Confirm>,
    /// Size of a plot's PNG, px (width, height); its SVG has the same layout.
    pub plot_px: [u32; 2],
    /// Files written, newest last (shown in the Export step).
    pub written: Vec<PathBuf>,
}

impl Default for ExportState {
    fn default() -> Self {
        Self {
            confirm: None,
            plot_px: DEFAULT_PLOT_PX,
            written: Vec::new(),
        }
    }
}

impl WorkbenchApp {
    /// The output folder and base name from the settings.
    fn out(&self) -> (PathBuf, String) {
        (
            PathBuf::from(&self.state.settings.export_dir),
            self.state.settings.export_base.clone(),
        )
    }

    /// Write an artefact, asking first when a file would be replaced.
    pub(crate) fn export(&mut self, artifact: Artifact, overwrite: Overwrite) {
        let (dir, base) = self.out();
        let paths = artifact.paths(&dir, &base);
        let existing: Vec<PathBuf> = paths.iter().filter(|p| p.exists()).cloned().collect();
        if overwrite == Overwrite::Refuse && !existing.is_empty() {
            self.export.confirm = Some(Confirm { artifact, existing });
            return;
        }
        let result = match &artifact {
            Artifact::Model => self.write_model(&paths[0], overwrite),
            Artifact::CSource => self.write_c_source(&dir.join(format!("{base}_c")), overwrite),
            Artifact::Lut => self.write_lut(&dir.join(format!("{base}_lut")), overwrite),
            Artifact::Residuals => self.write_residuals(&paths[0], overwrite),
            Artifact::Report => self.write_report(&paths[0], overwrite),
            Artifact::Html => self.write_html(&paths[0], overwrite),
            Artifact::Session => self.session_file().save(&paths[0], overwrite),
            Artifact::Plot(id) => self.write_plot(id, &paths, overwrite),
        };
        match result {
            Ok(()) => self.wrote(paths),
            Err(e) => self.notices.error(Step::Export, format!("{e:#}")),
        }
    }

    pub(crate) fn wrote(&mut self, paths: Vec<PathBuf>) {
        for p in &paths {
            self.notices
                .info(Step::Export, format!("wrote {}", p.display()));
        }
        self.export.written.extend(paths);
    }
}
