//! Writing files: the session (to reopen), a plot as PNG (a crop of the window's own
//! frame), and the model artefacts. Every write is atomic and never replaces a file
//! without the user confirming it in a dialog.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, channel};

use egui::{ColorImage, Rect};

use crate::app::state::Step;
use crate::app::workbench::WorkbenchApp;
use crate::fsio::{Overwrite, write_atomic};

/// One file (or file pair) the Export step writes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Artifact {
    /// The model file (JSON) of the current model.
    Model,
    /// The model as C99 source (header and source in a folder).
    CSource,
    /// Every point with its nominal rate, estimate and residual (CSV).
    Residuals,
    /// The before/after figures and the comparison (JSON).
    Report,
    /// The session as a job file (TOML; `fogcal run` runs it).
    Session,
    /// A plot, by its figure id and title.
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
            Self::Residuals => vec![dir.join(format!("{base}_residuals.csv"))],
            Self::Report => vec![dir.join(format!("{base}_report.json"))],
            Self::Session => vec![dir.join(format!("{base}_job.toml"))],
            Self::Plot(id) => vec![dir.join(format!("{base}_{id}.png"))],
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

/// A screenshot on its way from the renderer, to be cropped to a plot.
pub struct PendingShot {
    /// The plot's rectangle, points.
    pub rect: Rect,
    /// Where the PNG goes.
    pub path: PathBuf,
    /// Whether replacing an existing file was confirmed.
    pub overwrite: Overwrite,
    /// The frame, once rendered.
    pub rx: Receiver<Arc<ColorImage>>,
}

/// State of the Export step.
#[derive(Default)]
pub struct ExportState {
    /// A write waiting for confirmation.
    pub confirm: Option<Confirm>,
    /// A plot screenshot in flight.
    pub shot: Option<PendingShot>,
    /// Files written, newest last (shown in the Export step).
    pub written: Vec<PathBuf>,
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
            Artifact::Residuals => self.write_residuals(&paths[0], overwrite),
            Artifact::Report => self.write_report(&paths[0], overwrite),
            Artifact::Session => self.session_file().save(&paths[0], overwrite),
            Artifact::Plot(id) => self.request_plot_png(id, paths[0].clone(), overwrite),
        };
        match result {
            Ok(()) if matches!(artifact, Artifact::Plot(_)) => {}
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

    /// Ask the renderer for the next frame and crop it to the plot `id`.
    fn request_plot_png(
        &mut self,
        id: &str,
        path: PathBuf,
        overwrite: Overwrite,
    ) -> anyhow::Result<()> {
        let rect = self.plots.rect_of(id).ok_or_else(|| {
            anyhow::anyhow!("the plot '{id}' is not on screen; show it, then export it")
        })?;
        let (tx, rx) = channel();
        self.ctx.request_screenshot(move |image| {
            // The app may have gone away before the frame arrived; nothing to do then.
            let _ = tx.send(image);
        });
        self.ctx.request_repaint();
        self.export.shot = Some(PendingShot {
            rect,
            path,
            overwrite,
            rx,
        });
        Ok(())
    }

    /// Write a screenshot that arrived.
    pub(crate) fn poll_export(&mut self) {
        let Some(shot) = &self.export.shot else {
            return;
        };
        let Ok(image) = shot.rx.try_recv() else {
            return;
        };
        let ppp = self.ctx.pixels_per_point();
        let crop = image.region(&shot.rect, Some(ppp));
        let (path, overwrite) = (shot.path.clone(), shot.overwrite);
        self.export.shot = None;
        match encode_png(&crop).and_then(|bytes| Ok(write_atomic(&path, &bytes, overwrite)?)) {
            Ok(()) => self.wrote(vec![path]),
            Err(e) => self
                .notices
                .error(Step::Export, format!("{}: {e:#}", path.display())),
        }
    }
}

/// PNG bytes of an RGBA image.
pub fn encode_png(image: &ColorImage) -> anyhow::Result<Vec<u8>> {
    let [w, h] = image.size;
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w as u32, h as u32);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header()?;
    let rgba: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    writer.write_image_data(&rgba)?;
    writer.finish()?;
    Ok(out)
}
