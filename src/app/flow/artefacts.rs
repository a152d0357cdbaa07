//! The files made from the current model: the model file (JSON, with provenance:
//! the logs' SHA-256, the split, the statistics), its C99 source, and the per-point
//! residuals (CSV).

use std::path::Path;

use crate::app::results::train::Trained;
use crate::app::session::RunKind;
use crate::app::session::spec::LogKind;
use crate::app::workbench::WorkbenchApp;
use crate::fsio::{Overwrite, write_atomic_with};
use crate::model_file::export_c::write_c;
use crate::model_file::{CalibrationModel, InputFile};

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

    /// The logs the model was made from, with their SHA-256.
    pub(crate) fn input_files(&self) -> Vec<InputFile> {
        let mut files = Vec::new();
        for run in RunKind::ALL {
            let Some(r) = self.data.run(run) else {
                continue;
            };
            let role = match run {
                RunKind::Modelling => "modelling",
                RunKind::Verification => "verification",
            };
            let logs = [
                (LogKind::Turntable, Some(r.turntable_sha256.clone())),
                (LogKind::Thermostat, r.thermostat_sha256.clone()),
            ];
            for (log, sha) in logs {
                if let (Some(source), Some(sha256)) = (r.spec.source(log), sha) {
                    let kind = match log {
                        LogKind::Turntable => "turntable",
                        LogKind::Thermostat => "thermostat",
                    };
                    files.push(InputFile {
                        role: format!("{role} {kind}"),
                        name: source.display(),
                        sha256,
                    });
                }
            }
        }
        files
    }

    /// Write the library's report (the keys of `fogcal fit --report`) as pretty JSON.
    pub(crate) fn write_report(&self, path: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        let mut bytes = serde_json::to_vec_pretty(&self.trained_or_err()?.outcome.report)?;
        bytes.push(b'\n');
        Ok(crate::fsio::write_atomic(path, &bytes, overwrite)?)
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

    /// Write every point of the split with its set, nominal rate, estimate and residual.
    pub(crate) fn write_residuals(&self, path: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        let t = self.trained_or_err()?;
        let mut rows = Vec::with_capacity(t.points.points.len());
        for p in &t.points.points {
            rows.push((
                p.set.as_str(),
                p.temp_c,
                p.rate_dps,
                p.voltage_v,
                p.omega_c_dps,
                p.delta_dps(),
                p.rate_est_dps,
                p.residual_dps(),
            ));
        }
        write_atomic_with(path, overwrite, |w| {
            let mut csv = csv::Writer::from_writer(w);
            csv.write_record([
                "set",
                "temperature_c",
                "rate_dps",
                "voltage_v",
                "omega_c_dps",
                "delta_omega_dps",
                "rate_est_dps",
                "residual_dps",
            ])?;
            let num = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
            for (set, t, w, u, wc, d, est, res) in &rows {
                csv.write_record([
                    set.to_string(),
                    t.to_string(),
                    w.to_string(),
                    u.to_string(),
                    wc.to_string(),
                    d.to_string(),
                    num(*est),
                    num(*res),
                ])?;
            }
            csv.flush()
        })?;
        Ok(())
    }
}
