//! The files made from the current model, through the library's writers (the same
//! formats as `fogcal fit` and `fogcal run`): the model file, its C99 source, the JSON
//! report and the per-point residual table.

use std::path::Path;

use crate::app::results::train::Trained;
use crate::app::session::RunKind;
use crate::app::session::spec::LogKind;
use crate::app::state::Step;
use crate::app::workbench::WorkbenchApp;
use crate::fsio::Overwrite;
use crate::model_file::export_c::{Precision, write_c_with};
use crate::model_file::export_lut::{lut, write_lut};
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

    /// Write `fogcal_model.h` and `fogcal_model.c` into `dir`, in the precision of the
    /// firmware settings; for `float`, say how far it is from `double`.
    pub(crate) fn write_c_source(
        &mut self,
        dir: &Path,
        overwrite: Overwrite,
    ) -> anyhow::Result<()> {
        let model = self.calibration_model()?;
        let precision = self.session.settings().firmware.precision;
        write_c_with(&model, dir, precision, overwrite)?;
        if precision == Precision::F32 {
            let health = model.health_or_measure();
            self.notices.info(
                Step::Export,
                format!(
                    "float C source: largest deviation from double over the modelling range {:.3e} deg/s",
                    health.f32_max_deviation_dps
                ),
            );
            if let Some(w) = health.warning() {
                self.notices.warning(Step::Export, w);
            }
        }
        Ok(())
    }

    /// Write the lookup table of the firmware settings into `dir`
    /// (`fogcal_model.h`, `fogcal_model.c`, `fogcal_lut.csv`); nothing when the bound
    /// cannot be met within the node limit.
    pub(crate) fn write_lut(&mut self, dir: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        let model = self.calibration_model()?;
        let table = lut(&model, self.session.settings().firmware.lut)?;
        write_lut(&model, &table, dir, overwrite)?;
        self.notices.info(
            Step::Export,
            format!(
                "lookup table {} × {} = {} nodes{}, largest interpolation error {:.3e} deg/s",
                table.cols,
                table.rows,
                table.cols * table.rows,
                if table.trend.is_some() {
                    " (the trend in the code)"
                } else {
                    ""
                },
                table.achieved_error_dps
            ),
        );
        Ok(())
    }

    /// Write every point of the split with the model's estimates: the table of
    /// `fogcal apply` on a points file.
    pub(crate) fn write_residuals(&self, path: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        let t = self.trained_or_err()?;
        Ok(write_residuals(path, &t.outcome.model, &t.pool, overwrite)?)
    }
}
