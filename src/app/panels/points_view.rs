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
        ui.horizontal(|ui| {
            ui.heading("Raw log and plateaus");
            for run in RunKind::ALL {
                ui.selectable_value(&mut self.view.points_run, run, run.label());
            }
        });
        let run = self.view.points_run;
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
        let table_height = (ui.available_height() * 0.3).clamp(120.0, 320.0);
        let plot_height = ((ui.available_height() - table_height - 150.0) / 3.0 - 24.0).max(90.0);
        raw_log_ui(ui, &mut self.plots, imported, points, plot_height);
        let Some(rp) = points else {
            return;
        };
        ui.label(RichText::new(format!("{} calibration points", rp.points.len())).strong());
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
