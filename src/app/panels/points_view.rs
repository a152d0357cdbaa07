//! The Points step's central view: the raw log of a run with its plateaus shaded, and
//! the table of calibration points with their flags.

use egui::{RichText, Ui};

use crate::app::plots::raw_log::raw_log_ui;
use crate::app::session::RunKind;
use crate::app::theme::Palette;
use crate::app::widgets::table::{Cell, Column, table};
use crate::app::workbench::WorkbenchApp;
use crate::points::CalibrationPoint;

/// Columns of the points table.
const COLUMNS: [Column<'static>; 8] = [
    Column {
        header: "#",
        hint: "Point number in time order",
        width: 40.0,
    },
    Column {
        header: "T [°C]",
        hint: "Mean temperature over the plateau, °C",
        width: 70.0,
    },
    Column {
        header: "ω [deg/s]",
        hint: "Mean measured table rate (true input rate), deg/s",
        width: 90.0,
    },
    Column {
        header: "u [V]",
        hint: "Mean gyro output voltage, V",
        width: 90.0,
    },
    Column {
        header: "σu [mV]",
        hint: "Standard deviation of u over the plateau, mV",
        width: 70.0,
    },
    Column {
        header: "samples",
        hint: "Samples averaged",
        width: 70.0,
    },
    Column {
        header: "dwell [s]",
        hint: "Duration of the averaged part, s",
        width: 70.0,
    },
    Column {
        header: "flags",
        hint: "T unsettled: the temperature moved more than the tolerance during the plateau",
        width: 190.0,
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
            .points
            .run(run)
            .map(|rp| sweep_temperatures(&sweeps, &rp.points))
            .unwrap_or_default();
        ui.horizontal_wrapped(|ui| {
            ui.label("show").on_hover_text("The log has one sweep of the table per chamber temperature; show one, or the whole log");
            ui.selectable_value(&mut self.view.sweep, None, "whole log");
            for (i, t) in temps.iter().enumerate() {
                let label = t.map_or(format!("sweep {}", i + 1), |t| format!("{t:.0} °C"));
                ui.selectable_value(&mut self.view.sweep, Some(i), label);
            }
        });
        if (self.view.points_run, self.view.sweep) != before {
            self.plots
                .reset
                .extend(["raw_rate", "raw_u", "raw_t"].map(String::from));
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
        let points = self.points.run(run);
        let table_height = (ui.available_height() * 0.22).clamp(100.0, 260.0);
        let plot_height = ((ui.available_height() - table_height - 80.0) / 3.0 - 26.0).max(90.0);
        raw_log_ui(ui, &mut self.plots, imported, points, x_bounds, plot_height);
        let Some(rp) = points else {
            return;
        };
        ui.label(
            RichText::new(format!(
                "{} calibration points of the {} (shaded above: the averaged part of each plateau)",
                rp.points.len(),
                run.label().to_lowercase()
            ))
            .strong(),
        );
        table(
            ui,
            ("points", run),
            &COLUMNS,
            rp.points.len(),
            table_height,
            |i| point_row(i, &rp.points[i], palette),
        );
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
            text: format!("T unsettled ({:.2} °C span)", p.temp_span_c),
            colour: Some(palette.warning),
            hint: Some(
                "The chamber had not soaked: the temperature moved during the plateau".into(),
            ),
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
