//! The Points step's controls: plateau detection (settle time, minimum dwell, rate and
//! temperature tolerances, gap), re-segmenting as a slider moves; K0/u0 from the data
//! sheet or fitted; and what was found.

use egui::{RichText, Slider, Ui};

use crate::app::command::Command;
use crate::app::session::RunKind;
use crate::app::theme::Palette;
use crate::app::widgets::hint::HintBeside;
use crate::app::workbench::WorkbenchApp;
use crate::session::NominalInUse;
use crate::session::NominalSettings;

impl WorkbenchApp {
    /// Side panel of the Points step.
    pub(crate) fn points_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        ui.label(RichText::new("Plateau detection").strong());
        let mut s = self.session.settings().plateau;
        ui.add(
            Slider::new(&mut s.settle_s, 0.0..=30.0)
                .text("settle time")
                .suffix(" s"),
        )
        .hint_beside("Dropped at the start of each plateau while the table and the gyro settle, s");
        ui.add(
            Slider::new(&mut s.min_dwell_s, 0.0..=60.0)
                .text("minimum dwell")
                .suffix(" s"),
        )
        .hint_beside("Shortest averaged part (after the settle time) that makes a point, s");
        ui.add(
            Slider::new(&mut s.rate_tol_dps, 0.01..=5.0)
                .logarithmic(true)
                .text("rate tolerance")
                .suffix(" deg/s"),
        )
        .hint_beside("How far the measured table rate may be from the commanded rate and still count as on the plateau, deg/s");
        ui.add(Slider::new(&mut s.temp_tol_c, 0.0..=5.0).text("T stable within").suffix(" °C"))
            .hint_beside("A plateau whose temperature spans more than this (max − min) is flagged 'T unsettled', °C");
        ui.add(
            Slider::new(&mut s.max_gap_s, 0.05..=60.0)
                .logarithmic(true)
                .text("max gap")
                .suffix(" s"),
        )
        .hint_beside("A pause between samples longer than this ends a plateau (the table idles while the chamber soaks), s");
        if s != self.session.settings().plateau {
            self.push(Command::SetPlateau(s));
        }
        for run in RunKind::ALL {
            match self.session.points_result(run) {
                None => {}
                Some(Ok(rp)) => {
                    let unsettled = rp.points.iter().filter(|p| !p.temp_stable).count();
                    let text = format!(
                        "{}: {} points, {} plateaus too short, {} with T unsettled",
                        run.label(),
                        rp.points.len(),
                        rp.rejected_short,
                        unsettled
                    );
                    let colour = if unsettled > 0 {
                        palette.warning
                    } else {
                        palette.ok
                    };
                    ui.label(RichText::new(text).color(colour));
                }
                Some(Err(e)) => {
                    ui.label(RichText::new(format!("{}: {e}", run.label())).color(palette.error));
                }
            }
        }
        ui.separator();
        self.nominal_ui(ui);
    }

    /// K0/u0: fitted (paper's convention) or the data sheet's values.
    fn nominal_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        ui.label(RichText::new("Nominal calibration ω_c = (u − u0)/K0").strong())
            .on_hover_text("The factory's linear calibration (paper Eq. 2); Δω = ω − ω_c is what the model learns");
        let current = self.session.nominal();
        let choice = self.session.settings().nominal;
        let fitted = matches!(choice, NominalSettings::Fitted);
        ui.horizontal(|ui| {
            if ui
                .radio(fitted, "Fitted at ±10 deg/s, 20 °C")
                .on_hover_text("Least squares on the modelling run's points within ±10 deg/s at the temperature nearest 20 °C")
                .clicked()
                && !fitted
            {
                self.push(Command::SetNominal(NominalSettings::Fitted));
            }
            if ui
                .radio(!fitted, "Data sheet")
                .on_hover_text("Type the K0 and u0 of the gyro's data sheet")
                .clicked()
                && fitted
            {
                let n = current.unwrap_or(crate::calib::Nominal {
                    k0_v_per_dps: 1e-3,
                    u0_v: 0.0,
                });
                self.push(Command::SetNominal(NominalSettings::DataSheet {
                    k0_v_per_dps: n.k0_v_per_dps,
                    u0_v: n.u0_v,
                }));
            }
        });
        if let NominalSettings::DataSheet {
            mut k0_v_per_dps,
            mut u0_v,
        } = choice
        {
            let mut k0_mv = k0_v_per_dps * 1e3;
            let mut u0_mv = u0_v * 1e3;
            ui.horizontal(|ui| {
                ui.label("K0");
                ui.add(
                    egui::DragValue::new(&mut k0_mv)
                        .speed(1e-4)
                        .custom_formatter(|v, _| format!("{v:.6}"))
                        .suffix(" mV/(deg/s)"),
                )
                .on_hover_text("Nominal scale factor K0 = kd·kg, millivolts per deg/s");
                ui.label("u0");
                ui.add(
                    egui::DragValue::new(&mut u0_mv)
                        .speed(1e-2)
                        .custom_formatter(|v, _| format!("{v:.4}"))
                        .suffix(" mV"),
                )
                .on_hover_text("Zero-rate output voltage u0, millivolts");
            });
            if k0_mv != k0_v_per_dps * 1e3 || u0_mv != u0_v * 1e3 {
                k0_v_per_dps = k0_mv * 1e-3;
                u0_v = u0_mv * 1e-3;
                self.push(Command::SetNominal(NominalSettings::DataSheet {
                    k0_v_per_dps,
                    u0_v,
                }));
            }
        }
        match self.session.nominal_result() {
            Some(Ok(n)) => {
                let k = n.nominal();
                let mut text = format!(
                    "K0 = {:.5} mV/(deg/s), u0 = {:.4} mV",
                    k.k0_v_per_dps * 1e3,
                    k.u0_v * 1e3
                );
                if let NominalInUse::Fitted(f) = n {
                    text += &format!(
                        "\nfitted on {} points at {:.1} °C, RMS residual {:.3} mV",
                        f.used.len(),
                        f.temp_c,
                        f.residual_rms_v * 1e3
                    );
                }
                ui.label(RichText::new(text).color(palette.ok));
            }
            Some(Err(e)) => {
                ui.label(RichText::new(e).color(palette.error));
            }
            None => {
                ui.label(RichText::new("Import the modelling run first").color(palette.weak));
            }
        }
    }
}
