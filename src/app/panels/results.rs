//! The Results step: the paper's figures (one or two at a time, chosen in the side
//! panel) and, beside them, the before/after table and the scale-factor figures.

use egui::{RichText, Ui};

use crate::app::plots::figure::Scale;
use crate::app::plots::{map, paper};
use crate::app::theme::Palette;
use crate::app::view::ResultsFigure;
use crate::app::workbench::WorkbenchApp;
use crate::points::SetRole;

impl WorkbenchApp {
    /// Side panel of the Results step: which figure, which temperature.
    pub(crate) fn results_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        ui.label(RichText::new("Figure").strong());
        for f in ResultsFigure::ALL {
            ui.radio_value(&mut self.view.figure, f, f.label())
                .on_hover_text(f.hint());
        }
        if matches!(
            self.view.figure,
            ResultsFigure::Error | ResultsFigure::Fit | ResultsFigure::Residual
        ) {
            let mut symlog = self.view.rate_scale == Scale::SymLog;
            ui.checkbox(&mut symlog, "symmetric-log rate axis")
                .on_hover_text("Spread the small rates apart: about linear within ±10 deg/s, logarithmic beyond (asinh). Off: a linear axis as in the paper.");
            self.view.rate_scale = if symlog { Scale::SymLog } else { Scale::Linear };
        }
        if let Some(t) = &self.model.trained {
            if self.view.figure == ResultsFigure::Output {
                ui.separator();
                let temps = &t.points.temps_c;
                self.view.group = self.view.group.min(temps.len().saturating_sub(1));
                egui::ComboBox::new("fig67_temp", "temperature of Figs. 6–7")
                    .selected_text(format!(
                        "{:.1} °C",
                        temps.get(self.view.group).copied().unwrap_or(f64::NAN)
                    ))
                    .show_ui(ui, |ui| {
                        for (g, t) in temps.iter().enumerate() {
                            ui.selectable_value(&mut self.view.group, g, format!("{t:.1} °C"));
                        }
                    });
            }
            ui.separator();
            let s = &t.settings;
            ui.label(
                RichText::new(format!(
                    "Model: {} neurons{}, spread {}, goal {:.1e} (deg/s)², {} inputs, target {}",
                    t.network().neurons(),
                    t.network()
                        .trend()
                        .map(|p| format!(" on a degree-{} {} trend", p.degree(), p.family()))
                        .unwrap_or_default(),
                    crate::app::plots::figure::short(t.outcome.report.model.spread),
                    t.outcome.report.model.goal,
                    s.inputs.as_str(),
                    crate::app::session::settings::target_label(s.target)
                ))
                .color(palette.weak),
            );
            if let Some(degree) = t.poly_degree() {
                ui.label(
                    RichText::new(format!("Polynomial baseline: degree {degree}"))
                        .color(palette.weak),
                );
            }
        }
        if let Some(e) = &self.model.error {
            ui.label(
                RichText::new(format!(
                    "The last training failed; these results are from the previous model.\n{e}"
                ))
                .color(palette.error),
            );
        }
        if let Some(t) = &self.model.trained {
            ui.separator();
            super::results_table::results_table_ui(ui, t, palette);
        }
        if let Some(Err(e)) = self.session.split_result() {
            ui.label(
                RichText::new(format!(
                    "The sets cannot be made: {e}\nThe results shown are from the last good sets."
                ))
                .color(palette.error),
            );
        }
    }

    /// Central view of the Results step.
    pub(crate) fn results_view_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        let Some(t) = &self.model.trained else {
            let text = if self.model.busy() {
                "Training…"
            } else {
                "No trained model yet (see Split and Model)."
            };
            ui.label(RichText::new(text).color(palette.weak).size(16.0));
            return;
        };
        let full = ui.available_height() - 30.0;
        let half = full / 2.0 - 28.0;
        let r = &t.points;
        let size = (half, self.view.rate_scale);
        match self.view.figure {
            ResultsFigure::Output => {
                paper::output_at_temperature(ui, &mut self.plots, r, self.view.group, half)
            }
            ResultsFigure::Error => {
                paper::error_per_temperature(ui, &mut self.plots, r, SetRole::Modelling, size);
                paper::error_per_temperature(ui, &mut self.plots, r, SetRole::Verification, size);
            }
            ResultsFigure::Fit => {
                paper::fitting_error(ui, &mut self.plots, r, size);
                paper::estimated_vs_actual(ui, &mut self.plots, r, half);
            }
            ResultsFigure::Residual => {
                paper::residual_after(ui, &mut self.plots, r, size);
                paper::error_per_temperature(ui, &mut self.plots, r, SetRole::Verification, size);
            }
            ResultsFigure::Map => {
                if let Some(tex) = &self.model.map_texture {
                    map::delta_map_ui(ui, &mut self.plots, &t.map, tex, r, full - 60.0);
                }
            }
            ResultsFigure::ScaleFactor => {
                super::results_table::scale_factor_ui(
                    ui,
                    &mut self.plots,
                    self.session.scale_factor(),
                    half,
                );
            }
        }
    }
}
