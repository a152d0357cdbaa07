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
use crate::import::{ImportSettings, RateUnit, TempSource, TempUsed, TimeFormat, VoltageUnit};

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
                self.import_options_ui(ui, run);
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
        // A path longer than the field is shown whole below it, wrapped (the field
        // itself shows its start only).
        let shown_width = ui.fonts_mut(|f| {
            f.layout_no_wrap(
                text.clone(),
                egui::TextStyle::Body.resolve(ui.style()),
                egui::Color32::WHITE,
            )
            .size()
            .x
        });
        if !response.has_focus() && shown_width > response.rect.width() - 8.0 {
            ui.add(
                egui::Label::new(
                    RichText::new(text.as_str())
                        .small()
                        .color(Palette::of(ui.ctx()).weak),
                )
                .wrap(),
            );
        }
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

    /// How the run's logs are read: units, temperature source, time format, clock
    /// offset, bad rows. A change imports the run again.
    fn import_options_ui(&mut self, ui: &mut Ui, run: RunKind) {
        let before = self.data.specs[run.index()].settings.clone();
        let mut s = before.clone();
        egui::CollapsingHeader::new("Import options")
            .id_salt(("import options", run))
            .default_open(false)
            .show(ui, |ui| {
                egui::Grid::new(("import options grid", run))
                    .num_columns(1)
                    .show(ui, |ui| options_grid(ui, run, &mut s));
            });
        if s != before {
            self.push(Command::SetImport(run, Box::new(s)));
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
        if let Some(e) = &self.data.failed[run.index()] {
            let first = e.lines().next().unwrap_or_default();
            ui.label(RichText::new(format!("Not imported: {first}")).color(palette.error))
                .on_hover_text(e.as_str());
            ui.label(RichText::new("Still using:").color(palette.weak));
        }
        let s = &imported.summary;
        let temp = match &s.temperature {
            TempUsed::Gyro { column } if imported.thermostat.is_some() => format!(
                "T from the gyro's '{column}' (thermostat log not used: choose \
                 'chamber' under Import options)"
            ),
            TempUsed::Gyro { column } => format!("T from the gyro's '{column}'"),
            TempUsed::Chamber { column, .. } => format!("T from the thermostat's '{column}'"),
        };
        let skipped = if s.skipped_rows > 0 {
            format!(", {} bad rows skipped", s.skipped_rows)
        } else {
            String::new()
        };
        ui.label(
            RichText::new(format!(
                "{} rows, {:.0}…{:.0} s, {}{skipped}",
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

/// The rows of the import options grid, editing `s`.
fn options_grid(ui: &mut Ui, run: RunKind, s: &mut ImportSettings) {
    egui::ComboBox::new(("temp source", run), "Temperature")
        .selected_text(temp_source_label(s.temp_source))
        .show_ui(ui, |ui| {
            for t in [TempSource::Auto, TempSource::Gyro, TempSource::Chamber] {
                ui.selectable_value(&mut s.temp_source, t, temp_source_label(t))
                    .on_hover_text(temp_source_hint(t));
            }
        });
    ui.end_row();
    egui::ComboBox::new(("voltage unit", run), "Voltage unit")
        .selected_text(
            s.voltage_unit
                .map_or("from the header", VoltageUnit::as_str),
        )
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut s.voltage_unit, None, "from the header");
            for u in VoltageUnit::ALL {
                ui.selectable_value(&mut s.voltage_unit, Some(u), u.as_str());
            }
        });
    ui.end_row();
    egui::ComboBox::new(("rate unit", run), "Rate unit")
        .selected_text(s.rate_unit.map_or("from the headers", RateUnit::as_str))
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut s.rate_unit, None, "from the headers");
            for u in RateUnit::ALL {
                ui.selectable_value(&mut s.rate_unit, Some(u), u.as_str());
            }
        });
    ui.end_row();
    egui::ComboBox::new(("time format", run), "Time stamps")
        .selected_text(s.time_format.as_str().to_owned())
        .show_ui(ui, |ui| {
            for f in [TimeFormat::Auto, TimeFormat::Seconds, TimeFormat::Iso8601] {
                let label = f.as_str().to_owned();
                ui.selectable_value(&mut s.time_format, f, label);
            }
        });
    ui.end_row();
    ui.horizontal(|ui| {
        let label = ui.label("Thermostat clock offset");
        ui.add(
            egui::DragValue::new(&mut s.thermo_offset_s)
                .speed(0.1)
                .suffix(" s"),
        )
        .labelled_by(label.id)
        .on_hover_text(
            "Seconds added to every thermostat time stamp, to put it on the turntable log's clock",
        );
    });
    ui.end_row();
    ui.checkbox(&mut s.skip_bad_rows, "Skip bad rows")
        .on_hover_text(
            "Skip rows with an empty, non-numeric or non-finite value in a used column (a \
         sensor dropout) instead of refusing the log; the summary counts them",
        );
    ui.end_row();
}

/// A temperature source, for the menu.
fn temp_source_label(t: TempSource) -> &'static str {
    match t {
        TempSource::Auto => "auto",
        TempSource::Gyro => "gyro sensor",
        TempSource::Chamber => "chamber (thermostat log)",
    }
}

/// What a temperature source does.
fn temp_source_hint(t: TempSource) -> &'static str {
    match t {
        TempSource::Auto => {
            "The turntable log's gyro temperature column if it has one, else the thermostat log"
        }
        TempSource::Gyro => "The turntable log's gyro temperature column; an error without one",
        TempSource::Chamber => {
            "The thermostat log's chamber temperature, interpolated in time; an error without one"
        }
    }
}
