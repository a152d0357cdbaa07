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
use crate::model_file::{CalibrationModel, InputFile, Provenance};

impl WorkbenchApp {
    /// The current model, or an error saying why there is none.
    fn trained_or_err(&self) -> anyhow::Result<&Trained> {
        self.model
            .trained
            .as_ref()
            .ok_or_else(|| anyhow::anyhow!("no model is trained yet (see Split and Model)"))
    }

    /// The model file of the current model.
    pub fn calibration_model(&self) -> anyhow::Result<CalibrationModel> {
        let t = self.trained_or_err()?;
        let mut provenance = Provenance::of_fit(self.input_files(), t.model.training());
        provenance.split = self.points.sets().map(|s| s.split.strategy.clone());
        provenance.max_neurons = t.settings.max_neurons;
        provenance.statistics = serde_json::json!({
            "modelling": { "before": t.table.modelling.before, "after": t.table.modelling.of(t.primary()).map(|a| a.stats) },
            "verification": { "before": t.table.verification.before, "after": t.table.verification.of(t.primary()).map(|a| a.stats) },
            "reduction_pct": t.table.verification.of(t.primary()).map(|a| a.reduction),
        });
        Ok(CalibrationModel::from_fit(
            t.settings.target,
            &t.model,
            t.nominal,
            provenance,
        )?)
    }

    /// The logs the model was made from, with their SHA-256.
    fn input_files(&self) -> Vec<InputFile> {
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

    /// The report of the current model: the keys of `fogcal fit --report` (model,
    /// nominal, both sets before and after, verification reductions) and the
    /// comparison of the three models on the same split.
    pub fn report_json(&self) -> anyhow::Result<serde_json::Value> {
        let t = self.trained_or_err()?;
        let tr = t.model.training();
        let set = |f: &crate::app::results::table::SetFigures| {
            serde_json::json!({
                "points": f.before.count,
                "before": f.before,
                "after": f.of(t.primary()).map(|a| a.stats),
            })
        };
        let comparison: Vec<serde_json::Value> = t
            .table
            .verification
            .after
            .iter()
            .map(|a| {
                serde_json::json!({
                    "method": a.kind.label(),
                    "modelling_after": t.table.modelling.of(a.kind).map(|m| m.stats),
                    "verification_after": a.stats,
                    "reduction_pct": a.reduction,
                })
            })
            .collect();
        Ok(serde_json::json!({
            "model": {
                "target": t.settings.target,
                "inputs": t.settings.inputs,
                "spread": t.settings.spread,
                "goal": t.settings.goal,
                "neurons": t.model.neurons(),
                "train_mse": tr.train_mse,
                "max_neurons": tr.max_neurons,
                "stop": tr.stop,
            },
            "nominal": t.nominal,
            "modelling": set(&t.table.modelling),
            "verification": set(&t.table.verification),
            "reduction_pct": t.table.verification.of(t.primary()).map(|a| a.reduction),
            "comparison": comparison,
            "polynomial_degree": t.poly.degree(),
            "split": self.points.sets().map(|s| s.split.strategy.to_string()),
            "input_files": self.input_files(),
            "fogcal_version": env!("CARGO_PKG_VERSION"),
        }))
    }

    /// Write the report as pretty JSON.
    pub(crate) fn write_report(&self, path: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        let mut bytes = serde_json::to_vec_pretty(&self.report_json()?)?;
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
