//! A plot as image files: the figure the workbench shows, rebuilt from its data by the
//! library's figure code (the same code that draws the printable report), written as
//! SVG and as a PNG rendered off-screen at the size chosen in the Export step. Both
//! files are written at once; nothing is taken from the screen.

use std::path::{Path, PathBuf};

use crate::app::results::points::ResultPoints;
use crate::app::results::train::MAP_CELLS;
use crate::app::workbench::WorkbenchApp;
use crate::figure::{Chart, Evaluated, EvaluatedPoint, paper, raster, svg};
use crate::fsio::{Overwrite, write_atomic};
use crate::points::SetRole;

/// Default PNG size, px.
pub const DEFAULT_PLOT_PX: [u32; 2] = [1600, 900];
/// Smallest and largest PNG side, px.
pub const PLOT_PX_RANGE: std::ops::RangeInclusive<u32> = 200..=8000;

/// The figures the Export step offers, by id, with their button labels.
pub const EXPORTABLE_PLOTS: [(&str, &str); 10] = [
    ("fig8", "Fig. 8"),
    ("fig9", "Fig. 9"),
    ("fig10", "Fig. 10"),
    ("fig11", "Fig. 11"),
    ("fig12", "Fig. 12"),
    ("delta_map", "Δω map"),
    ("tuning", "CV curve"),
    ("mse_neurons", "training curve"),
    ("sf_k", "scale factor"),
    ("sf_bias", "bias"),
];

/// The two files of a plot: `<base>_<id>.png` and `<base>_<id>.svg`.
pub fn plot_paths(dir: &Path, base: &str, id: &str) -> Vec<PathBuf> {
    vec![
        dir.join(format!("{base}_{id}.png")),
        dir.join(format!("{base}_{id}.svg")),
    ]
}

/// The result points as the library's figures take them.
pub fn evaluated(r: &ResultPoints) -> Evaluated {
    Evaluated {
        points: r
            .points
            .iter()
            .map(|p| EvaluatedPoint {
                set: p.set,
                group: p.group,
                temp_c: p.temp_c,
                rate_dps: p.rate_dps,
                voltage_v: p.voltage_v,
                omega_c_dps: p.omega_c_dps,
                rate_est_dps: p.rate_est_dps,
            })
            .collect(),
        temps_c: r.temps_c.clone(),
    }
}

/// The TrueType fonts egui draws with, proportional family first: the PNG's text is
/// drawn from these.
fn fonts() -> Vec<Vec<u8>> {
    let defs = egui::FontDefinitions::default();
    let mut names: Vec<String> = defs
        .families
        .get(&egui::FontFamily::Proportional)
        .cloned()
        .unwrap_or_default();
    names.extend(
        defs.font_data
            .keys()
            .filter(|k| !names.contains(k))
            .cloned()
            .collect::<Vec<_>>(),
    );
    names
        .iter()
        .filter_map(|n| defs.font_data.get(n))
        .map(|d| (*d.font).as_ref().to_vec())
        .collect()
}

impl WorkbenchApp {
    /// The chart of the plot `id` from the data it shows now, if it has a file export.
    pub(crate) fn plot_chart(&self, id: &str) -> Option<Chart> {
        let trained = self.model.trained.as_ref();
        let ev = || trained.map(|t| evaluated(&t.points));
        match id {
            "fig6" | "fig7" => {
                ev().map(|e| paper::output_at_temperature(&e, self.view.group, id == "fig7"))
            }
            "fig8" => ev().map(|e| paper::error_per_temperature(&e, SetRole::Modelling)),
            "fig9" => ev().map(|e| paper::error_per_temperature(&e, SetRole::Verification)),
            "fig10" => ev().map(|e| paper::fitting_error(&e)),
            "fig11" => ev().map(|e| paper::estimated_vs_actual(&e)),
            "fig12" => ev().map(|e| paper::residual_after(&e)),
            "delta_map" => trained.map(|t| {
                let model = &t.outcome.model;
                paper::delta_map(
                    &evaluated(&t.points),
                    MAP_CELLS[0],
                    MAP_CELLS[1],
                    |u, temp| model.delta_omega_est_dps(u, temp),
                )
            }),
            "mse_neurons" => trained.map(|t| paper::training_curve(t.network().training())),
            "tuning" => self
                .model
                .tuning
                .as_ref()
                .map(|r| paper::cv_curve(r, "deg/s")),
            "sf_k" | "sf_bias" => match self.session.scale_factor() {
                Some(Ok(r)) => Some(paper::scale_factor_vs_temperature(r, id == "sf_bias")),
                _ => None,
            },
            "split_rate_temp" => self.session.sets().map(|s| paper::sets(&s.points, None)),
            "split_delta" => {
                let n = self.session.nominal()?;
                self.session.sets().map(|s| paper::sets(&s.points, Some(n)))
            }
            _ => None,
        }
    }

    /// Whether the plot `id` has data to draw (cheaper than building it).
    pub(crate) fn plot_chart_available(&self, id: &str) -> bool {
        let trained = self.model.trained.is_some();
        match id {
            "fig6" | "fig7" | "fig8" | "fig9" | "fig10" | "fig11" | "fig12" | "delta_map"
            | "mse_neurons" => trained,
            "tuning" => self.model.tuning.is_some(),
            "sf_k" | "sf_bias" => matches!(self.session.scale_factor(), Some(Ok(_))),
            "split_rate_temp" => self.session.sets().is_some(),
            "split_delta" => self.session.sets().is_some() && self.session.nominal().is_some(),
            _ => false,
        }
    }

    /// Write the plot `id` as PNG (at the chosen size) and SVG, to `paths` as
    /// [`plot_paths`] names them.
    pub(crate) fn write_plot(
        &self,
        id: &str,
        paths: &[PathBuf],
        overwrite: Overwrite,
    ) -> anyhow::Result<()> {
        let chart = self.plot_chart(id).ok_or_else(|| {
            anyhow::anyhow!("the plot '{id}' has no image export, or nothing to draw yet")
        })?;
        let [w, h] = self.export.plot_px;
        for (name, v) in [("width", w), ("height", h)] {
            if !PLOT_PX_RANGE.contains(&v) {
                anyhow::bail!(
                    "image {name} {v} px: expected {} to {} px",
                    PLOT_PX_RANGE.start(),
                    PLOT_PX_RANGE.end()
                );
            }
        }
        let fonts = fonts();
        let refs: Vec<&[u8]> = fonts.iter().map(Vec::as_slice).collect();
        let png = raster::png(&chart, w, h, &refs)?;
        let svg = svg::document(&chart, f64::from(w), f64::from(h));
        let [png_path, svg_path] = paths else {
            anyhow::bail!("a plot is written to two files, PNG and SVG");
        };
        write_atomic(png_path, &png, overwrite)?;
        write_atomic(svg_path, svg.as_bytes(), overwrite)?;
        Ok(())
    }
}
