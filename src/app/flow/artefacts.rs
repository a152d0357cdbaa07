//! The files made from the current model, through the library's writers (the same
//! formats as `fogcal fit` and `fogcal run`): the model file, its C99 source, the JSON
//! report and the per-point residual table.

use std::path::Path;

use crate::app::results::train::Trained;
use crate::app::session::RunKind;
use crate::app::session::spec::LogKind;
use crate::app::workbench::WorkbenchApp;
use crate::fsio::Overwrite;
use crate::model_file::export_c::write_c;
use crate::model_file::{CalibrationModel, InputFile};
use crate::points::SetRole;
use crate::session::artefacts::{write_report_html, write_report_json, write_residuals};
use crate::session::{FileKind, input_role};

impl WorkbenchApp {
    /// The current model, or an error saying why there is none.
    fn trained_or_err(&self) -> anyhow::Result<&Trained> {
        self.model
            .trained
            .as_ref()
            .ok_or_else(|| anyhow::anyhow!("no model is trained yet (see Split and Model)"))
    }

    /// The model file of the current model (with its provenance: the logs' SHA-256,
    /// the split, the statistics).
    pub fn calibration_model(&self) -> anyhow::Result<CalibrationModel> {
        Ok(self.trained_or_err()?.outcome.model.clone())
    }

    /// The logs a run was imported from, with their roles and SHA-256.
    pub(crate) fn input_files_of(&self, run: RunKind) -> Vec<InputFile> {
        let Some(r) = self.data.run(run) else {
            return Vec::new();
        };
        let logs = [
            (
                LogKind::Turntable,
                FileKind::Turntable,
                Some(r.turntable_sha256.clone()),
            ),
            (
                LogKind::Thermostat,
                FileKind::Thermostat,
                r.thermostat_sha256.clone(),
            ),
        ];
        logs.into_iter()
            .filter_map(|(log, kind, sha)| {
                let (source, sha256) = (r.spec.source(log)?, sha?);
                Some(InputFile {
                    role: input_role(run, kind),
                    name: source.display(),
                    sha256,
                })
            })
            .collect()
    }

    /// Write the library's report (the keys of `fogcal fit --report`) as pretty JSON.
    pub(crate) fn write_report(&self, path: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        Ok(write_report_json(
            path,
            &self.trained_or_err()?.outcome.report,
            overwrite,
        )?)
    }

    /// Write the printable calibration report, with the gyro, operator, lab and
    /// acceptance limits of the session's job record.
    pub(crate) fn write_html(&self, path: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        let t = self.trained_or_err()?;
        let meta = self.record.clone().unwrap_or_default().report_meta();
        let of = |role: SetRole| -> Vec<_> {
            t.pool
                .iter()
                .filter(|p| p.set == Some(role))
                .cloned()
                .collect()
        };
        let (m, v) = (of(SetRole::Modelling), of(SetRole::Verification));
        Ok(write_report_html(
            path, &meta, &t.outcome, &m, &v, overwrite,
        )?)
    }

    /// Write the model file.
    pub(crate) fn write_model(&self, path: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        Ok(self.calibration_model()?.save(path, overwrite)?)
    }

    /// Write `fogcal_model.h` and `fogcal_model.c` into `dir`.
    pub(crate) fn write_c_source(&self, dir: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        write_c(&self.calibration_model()?, dir, overwrite)?;
        Ok(())
    }

    /// Write every point of the split with the model's estimates: the table of
    /// `fogcal apply` on a points file.
    pub(crate) fn write_residuals(&self, path: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        let t = self.trained_or_err()?;
        Ok(write_residuals(path, &t.outcome.model, &t.pool, overwrite)?)
    }
}
