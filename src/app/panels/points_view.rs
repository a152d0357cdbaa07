//! The Points step's central view: the raw log of a run with its plateaus shaded, and
//! the table of calibration points with their flags. The plots are fitted to the data
//! again whenever the run is imported anew.

use egui::{RichText, Ui};

use crate::app::plots::raw_log::raw_log_ui;
use crate::app::session::RunKind;
use crate::app::theme::Palette;
use crate::app::view::DataStamp;
use crate::app::widgets::table::{Cell, Column, table};
use crate::app::workbench::WorkbenchApp;
use crate::points::CalibrationPoint;

/// The raw-log plots, which pan and zoom together.
const RAW_PLOTS: [&str; 3] = ["raw_rate", "raw_u", "raw_t"];

/// Width of the flags column: "T unsettled" in the monospace font, with a margin.
const FLAGS_WIDTH: f32 = 100.0;

/// Columns of the points table.
const COLUMNS: [Column<'static>; 8] = [
    Column {
        header: "#",
        hint: "Point number in time order",
        width: 32.0,
    },
    Column {
        header: "T [°C]",
        hint: "Mean temperature over the plateau, °C",
        width: 54.0,
    },
    Column {
        header: "ω [deg/s]",
        hint: "Mean measured table rate (true input rate), deg/s",
        width: 70.0,
    },
    Column {
        header: "u [V]",
        hint: "Mean gyro output voltage, V",
        width: 72.0,
    },
    Column {
        header: "σu [mV]",
        hint: "Standard deviation of u over the plateau, mV",
        width: 52.0,
    },
    Column {
        header: "n",
        hint: "Samples averaged",
        width: 36.0,
    },
    Column {
        header: "dwell [s]",
        hint: "Duration of the averaged part, s",
        width: 56.0,
    },
    Column {
        header: "flags",
        hint: "T unsettled: the temperature moved more than the tolerance during the plateau",
        width: FLAGS_WIDTH,
    },
];

impl WorkbenchApp {
    /// Central view of the Points step.
    pub(crate) fn points_view_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        let before = (self.view.points_run, self.view.sweep);
        ui.horizontal(|ui| {
            ui.heading("Raw log and plateaus");
            for run in RunKind::ALL {
                ui.selectable_value(&mut self.view.points_run, run, run.label());
            }
        });
        let run = self.view.points_run;
        let sweeps = self
            .data
            .run(run)
            .map(|r| r.sweeps.clone())
            .unwrap_or_default();
        let temps = self
            .session
            .points(run)
            .map(|rp| sweep_temperatures(&sweeps, &rp.points))
            .unwrap_or_default();
        let name = |i: Option<usize>| match i {
            None => "whole log".to_owned(),
            Some(i) => match temps.get(i).copied().flatten() {
                Some(t) => format!("sweep {} at {t:.0} °C", i + 1),
                None => format!("sweep {}", i + 1),
            },
        };
        if self.view.sweep.is_some_and(|i| i >= temps.len()) {
            self.view.sweep = None;
        }
        ui.horizontal(|ui| {
            let label = ui.label("show").on_hover_text(
                "The log has one sweep of the table per chamber temperature; show one, or the whole log",
            );
            egui::ComboBox::from_id_salt("sweep")
                .selected_text(name(self.view.sweep))
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut self.view.sweep, None, name(None));
                    for i in 0..temps.len() {
                        ui.selectable_value(&mut self.view.sweep, Some(i), name(Some(i)));
                    }
                })
                .response
                .labelled_by(label.id);
            let last = temps.len().saturating_sub(1);
            if ui.button("‹").on_hover_text("Previous sweep").clicked() {
                self.view.sweep = Some(self.view.sweep.map_or(last, |i| i.saturating_sub(1)));
            }
            if ui.button("›").on_hover_text("Next sweep").clicked() {
                self.view.sweep = Some(self.view.sweep.map_or(0, |i| (i + 1).min(last)));
            }
        });
        // A new import of the run (another file, or another mapping) has another time
        // span: the old view would show nothing of it.
        let stamp = self.data.run(run).map(DataStamp::of);
        let new_data = self.view.raw_log_data[run.index()] != stamp;
        self.view.raw_log_data[run.index()] = stamp;
        if (self.view.points_run, self.view.sweep) != before || new_data {
            self.plots.reset.extend(RAW_PLOTS.map(String::from));
            ui.ctx().request_repaint();
        }
        let x_bounds = match self.view.sweep.and_then(|i| sweeps.get(i)) {
            Some(&(a, b)) => Some((a - 0.02 * (b - a), b + 0.02 * (b - a))),
            None => sweeps.first().zip(sweeps.last()).map(|(a, b)| (a.0, b.1)),
        };
        let Some(imported) = self.data.run(run) else {
            ui.label(
                RichText::new(format!(
                    "The {} is not imported (see Data).",
                    run.label().to_lowercase()
                ))
                .color(palette.weak),
            );
            return;
        };
        let points = self.session.points(run);
        let table_width: f32 = COLUMNS.iter().map(|c| c.width + 8.0).sum();
        let plot_width = (ui.available_width() - table_width - 16.0).max(300.0);
        let height = ui.available_height();
        let plot_height = (height / 3.0 - 48.0).max(90.0);
        ui.horizontal_top(|ui| {
            ui.vertical(|ui| {
                ui.set_width(plot_width);
                raw_log_ui(
                    ui,
                    &mut self.plots,
                    imported,
                    points,
                    x_bounds,
                    plot_height,
                    &mut self.view.envelopes,
                );
            });
            ui.separator();
            let Some(rp) = points else {
                return;
            };
            ui.vertical(|ui| {
                ui.label(
                    RichText::new(format!(
                        "{} calibration points of the {}",
                        rp.points.len(),
                        run.label().to_lowercase()
                    ))
                    .strong(),
                )
                .on_hover_text("One per plateau: the averages over its shaded part");
                table(
                    ui,
                    ("points", run),
                    &COLUMNS,
                    rp.points.len(),
                    height - 60.0,
                    |i| point_row(i, &rp.points[i], palette),
                );
            });
        });
    }
}

/// The mean temperature of the points in each sweep, °C (`None` for a sweep with none).
fn sweep_temperatures(sweeps: &[(f64, f64)], points: &[CalibrationPoint]) -> Vec<Option<f64>> {
    sweeps
        .iter()
        .map(|&(a, b)| {
            let t: Vec<f64> = points
                .iter()
                .filter(|p| p.t_start_s >= a && p.t_end_s <= b)
                .map(|p| p.temperature_c)
                .collect();
            (!t.is_empty()).then(|| t.iter().sum::<f64>() / t.len() as f64)
        })
        .collect()
}

/// The cells of one point.
fn point_row(i: usize, p: &CalibrationPoint, palette: Palette) -> Vec<Cell> {
    let flag = if p.temp_stable {
        Cell::default()
    } else {
        Cell {
            text: "T unsettled".into(),
            colour: Some(palette.warning),
            hint: Some(format!(
                "The chamber had not soaked: the temperature moved {:.2} °C during the plateau",
                p.temp_span_c
            )),
        }
    };
    vec![
        format!("{}", i + 1).into(),
        format!("{:.2}", p.temperature_c).into(),
        format!("{:.3}", p.rate_dps).into(),
        format!("{:.6}", p.voltage_v).into(),
        format!("{:.3}", p.voltage_std_v * 1e3).into(),
        format!("{}", p.samples).into(),
        format!("{:.1}", p.dwell_s()).into(),
        flag,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flags_column_holds_its_flag_in_the_table_font() {
        let ctx = egui::Context::default();
        crate::app::theme::install(&ctx);
        let mut width = 0.0;
        let mut out = ctx.run_ui(egui::RawInput::default(), |ui| {
            let font = egui::TextStyle::Monospace.resolve(ui.style());
            width = ui
                .painter()
                .layout_no_wrap("T unsettled".into(), font, egui::Color32::WHITE)
                .size()
                .x;
        });
        out.textures_delta.clear();
        assert!(width > 0.0);
        assert!(width <= FLAGS_WIDTH, "'T unsettled' is {width} points wide");
    }
}
