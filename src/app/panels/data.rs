//! The Data step's controls: for each run, the turntable and thermostat logs (path
//! field, Browse…, recent files), the import's progress and cancel, and what was read.

use std::path::Path;

use egui::{RichText, Ui};

use crate::app::command::Command;
use crate::app::flow::data::Slot;
use crate::app::flow::dialog::Purpose;
use crate::app::session::{LogKind, RunKind, SourceSpec};
use crate::app::theme::Palette;
use crate::app::workbench::WorkbenchApp;
use crate::import::TempSource;

impl WorkbenchApp {
    /// Side panel of the Data step.
    pub(crate) fn data_ui(&mut self, ui: &mut Ui) {
        ui.label(
            "Choose the logs of each run: Browse…, drop files on the window, or type a \
             path and press Enter. Columns are guessed; check them in the mapping view.",
        );
        if ui
            .button("Load the bundled sample session")
            .on_hover_text("The simulated session of the paper's experiment (sample_data/)")
            .clicked()
        {
            self.ask_load_sample();
        }
        for run in RunKind::ALL {
            ui.add_space(6.0);
            egui::Frame::group(ui.style()).show(ui, |ui| {
                ui.set_width(ui.available_width());
                ui.label(RichText::new(run.label()).strong());
                for log in [LogKind::Turntable, LogKind::Thermostat] {
                    self.slot_ui(ui, (run, log));
                }
                self.import_status_ui(ui, run);
            });
        }
    }

    /// One log: path field, Browse…, recent files, clear.
    fn slot_ui(&mut self, ui: &mut Ui, slot: Slot) {
        let (run, log) = slot;
        let hint = match log {
            LogKind::Turntable => "time, commanded rate, measured rate, gyro voltage u (and T)",
            LogKind::Thermostat => "time and chamber temperature, same clock as the turntable",
        };
        ui.horizontal(|ui| {
            ui.label(log.label()).on_hover_text(hint);
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                let has = self.data.specs[run.index()].source(log).is_some();
                if log == LogKind::Thermostat
                    && has
                    && ui
                        .small_button("×")
                        .on_hover_text(
                            "Use no thermostat log (the turntable log's own temperature)",
                        )
                        .clicked()
                {
                    self.push(Command::SetSource(slot, None));
                }
                ui.menu_button("Recent", |ui| {
                    let recent: Vec<_> = self
                        .state
                        .recent(log.into())
                        .map(Path::to_path_buf)
                        .collect();
                    if recent.is_empty() {
                        ui.label("No recent files");
                    }
                    for p in recent {
                        if ui.button(p.display().to_string()).clicked() {
                            self.push(Command::SetSource(slot, Some(SourceSpec::File(p))));
                        }
                    }
                });
                if ui
                    .add_enabled(self.dialog.is_none(), egui::Button::new("Browse…"))
                    .on_hover_text(
                        "Open the desktop's file dialog (Ctrl+O for the modelling turntable log)",
                    )
                    .clicked()
                {
                    self.push(Command::Browse(Purpose::Log(slot)));
                }
            });
        });
        let text = self.data.path_text.entry(slot).or_default();
        let edit = egui::TextEdit::singleline(text)
            .hint_text("path to a CSV log, then Enter")
            .desired_width(f32::INFINITY);
        let response = ui.add(edit).on_hover_text(hint);
        if response.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
            let t = text.trim().to_owned();
            let current = self.data.specs[run.index()]
                .source(log)
                .map(SourceSpec::display);
            // Enter on the name of the log already chosen changes nothing.
            if current.as_deref() != Some(t.as_str()) {
                let source = (!t.is_empty()).then(|| SourceSpec::File(t.into()));
                self.push(Command::SetSource(slot, source));
            }
        }
    }

    /// Import progress and cancel, or what the last import read.
    fn import_status_ui(&mut self, ui: &mut Ui, run: RunKind) {
        let palette = Palette::of(ui.ctx());
        if let Some(w) = &self.data.imports[run.index()] {
            let status = w.status();
            ui.horizontal(|ui| {
                let fraction = status.progress.and_then(|p| p.fraction()).unwrap_or(0.0);
                ui.add(
                    egui::ProgressBar::new(fraction as f32)
                        .desired_width(ui.available_width() - 80.0)
                        .show_percentage()
                        .animate(true),
                );
                if ui
                    .button("Cancel")
                    .on_hover_text("Stop this import; the previous data stays")
                    .clicked()
                {
                    self.push(Command::CancelWork);
                }
            });
            ui.label(RichText::new(status.message).color(palette.weak));
            return;
        }
        let Some(imported) = self.data.run(run) else {
            ui.label(RichText::new("Not imported").color(palette.weak));
            return;
        };
        let s = &imported.summary;
        let temp = match &s.temperature {
            TempSource::Column(c) => format!("T from column '{c}'"),
            TempSource::Thermostat { column, .. } => format!("T from the thermostat's '{column}'"),
        };
        ui.label(
            RichText::new(format!(
                "{} rows, {:.0}…{:.0} s, {}",
                s.rows, s.span.start_s, s.span.end_s, temp
            ))
            .color(palette.ok),
        )
        .on_hover_text(format!(
            "{}\n{}\nSHA-256 {}",
            s.file.display(),
            s.dialect,
            imported.turntable_sha256
        ));
    }
}
