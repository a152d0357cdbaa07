//! The Export step: output folder and name, the files to write, the session to save
//! or reopen, the plot images and their size; and the dialog that asks before a file
//! is replaced.

use egui::{RichText, Ui};

use crate::app::command::Command;
use crate::app::flow::dialog::Purpose;
use crate::app::flow::export::Artifact;
use crate::app::flow::plot_image::{EXPORTABLE_PLOTS, PLOT_PX_RANGE};
use crate::app::state::RecentKind;
use crate::app::theme::Palette;
use crate::app::widgets::path::{elided, path_label};
use crate::app::workbench::{EXPORT, SAVE_SESSION, WorkbenchApp};
use crate::model_file::export_c::Precision;
use crate::model_file::export_lut::LutTrend;

/// Width of the overwrite dialog, points.
const CONFIRM_WIDTH: f32 = 560.0;

impl WorkbenchApp {
    /// Side panel of the Export step.
    pub(crate) fn export_ui(&mut self, ui: &mut Ui) {
        ui.label(RichText::new("Where").strong());
        ui.horizontal(|ui| {
            let label = ui.label("folder");
            ui.add(
                egui::TextEdit::singleline(&mut self.state.settings.export_dir)
                    .desired_width(ui.available_width() - 80.0),
            )
            .labelled_by(label.id)
            .on_hover_text("Folder the files are written to");
            if ui
                .add_enabled(self.dialog.is_none(), egui::Button::new("Browse…"))
                .clicked()
            {
                self.push(Command::Browse(Purpose::ExportFolder));
            }
        });
        ui.horizontal(|ui| {
            ui.label("name");
            ui.text_edit_singleline(&mut self.state.settings.export_base)
                .on_hover_text(
                    "Start of every file name: <name>_model.json, <name>_session.json, …",
                );
        });
        ui.separator();
        ui.label(RichText::new("Model").strong());
        let has_model = self.model.trained.is_some();
        let sc = ui.ctx().format_shortcut(&EXPORT);
        let rows = [
            (
                Artifact::Model,
                format!("Model file ({sc})"),
                "The trained model as a fogcal model file (JSON): network, scaling, K0/u0, and the logs' SHA-256, split and statistics; `fogcal apply` and the workbench read it",
            ),
            (
                Artifact::Report,
                "Report (JSON)".to_owned(),
                "Max, min, RMS of the rate error before and after compensation for both sets, the reductions, and the three models compared",
            ),
            (
                Artifact::Html,
                "Calibration report (HTML, printable)".to_owned(),
                "One self-contained HTML file for the gyro's calibration record: identification, inputs with SHA-256, the before/after table, figures, model health and the verdict against the acceptance limits; print it from a browser",
            ),
            (
                Artifact::Residuals,
                "Residuals per point (CSV)".to_owned(),
                "Every point: set, T, ω, u, ω_c, Δω, ω_est and the residual ω − ω_est",
            ),
        ];
        for (artifact, label, hint) in rows {
            if ui
                .add_enabled(has_model, egui::Button::new(label))
                .on_hover_text(hint)
                .clicked()
            {
                self.push(Command::Export(artifact));
            }
        }
        if !has_model {
            ui.label(
                RichText::new("No model yet: train one in the Model step.")
                    .color(Palette::of(ui.ctx()).weak),
            );
        }
        ui.separator();
        self.firmware_ui(ui, has_model);
        ui.separator();
        ui.label(RichText::new("Calibration record").strong());
        let record = self.record.get_or_insert_with(Default::default);
        for (label, value) in [
            ("serial", &mut record.gyro.serial),
            ("gyro type", &mut record.gyro.kind),
            ("operator", &mut record.lab.operator),
            ("lab", &mut record.lab.lab),
        ] {
            ui.horizontal(|ui| {
                let l = ui.label(label);
                ui.text_edit_singleline(value).labelled_by(l.id);
            });
        }
        ui.separator();
        ui.label(RichText::new("Session").strong());
        let sc = ui.ctx().format_shortcut(&SAVE_SESSION);
        if ui
            .button(format!("Save session ({sc})"))
            .on_hover_text("The logs' paths with their SHA-256, the column mappings, the plateau, K0/u0, split and model settings: reopen it later to redo this calibration")
            .clicked()
        {
            self.push(Command::Export(Artifact::Session));
        }
        ui.horizontal(|ui| {
            if ui
                .add_enabled(self.dialog.is_none(), egui::Button::new("Open session…"))
                .on_hover_text("Choose a session file in the desktop's file dialog")
                .clicked()
            {
                self.push(Command::Browse(Purpose::OpenSession));
            }
            ui.menu_button("Recent sessions", |ui| {
                let recent: Vec<_> = self
                    .state
                    .recent(RecentKind::Session)
                    .map(std::path::Path::to_path_buf)
                    .collect();
                if recent.is_empty() {
                    ui.label("No recent sessions");
                }
                for p in recent {
                    let text = elided(ui, &p, 420.0);
                    if ui
                        .button(RichText::new(text).monospace())
                        .on_hover_text(p.display().to_string())
                        .clicked()
                    {
                        self.push(Command::OpenSession(p));
                    }
                }
            });
        });
        ui.horizontal(|ui| {
            let key = ui.make_persistent_id("session_path");
            let mut text = ui
                .data_mut(|d| d.get_temp::<String>(key))
                .unwrap_or_default();
            let label = ui.label("session file");
            let r = ui
                .add(
                    egui::TextEdit::singleline(&mut text)
                        .hint_text("path of a saved session")
                        .desired_width(ui.available_width() - 60.0),
                )
                .labelled_by(label.id);
            let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if (ui.button("Open").clicked() || enter) && !text.trim().is_empty() {
                self.push(Command::OpenSession(text.trim().into()));
            }
            ui.data_mut(|d| d.insert_temp(key, text));
        });
        ui.separator();
        self.plot_export_ui(ui);
    }

    /// The firmware settings: the C source's precision and the lookup table's bound,
    /// node limit and where the trend goes (the job file's `[settings.firmware]`).
    fn firmware_ui(&mut self, ui: &mut Ui, has_model: bool) {
        ui.label(RichText::new("Firmware").strong());
        let current = self.session.settings().firmware.clone();
        let mut f = current.clone();
        ui.horizontal(|ui| {
            if ui
                .add_enabled(has_model, egui::Button::new("C source for firmware"))
                .on_hover_text("fogcal_model.h and fogcal_model.c (C99, no allocation, libm only) in <name>_c: ω_est from (u, T); in double bit for bit as fogcal computes it, in float for a single-precision FPU")
                .clicked()
            {
                self.push(Command::Export(Artifact::CSource));
            }
            let label = |p: Precision| match p {
                Precision::F64 => "double (bit for bit)",
                Precision::F32 => "float (single-precision FPU)",
            };
            egui::ComboBox::from_label("precision")
                .selected_text(label(f.precision))
                .show_ui(ui, |ui| {
                    for p in [Precision::F64, Precision::F32] {
                        ui.selectable_value(&mut f.precision, p, label(p));
                    }
                })
                .response
                .on_hover_text("float: for processors whose FPU has single precision only (Cortex-M4F); the Model step's health line gives the float deviation");
        });
        if ui
            .add_enabled(has_model, egui::Button::new("Lookup table for firmware"))
            .on_hover_text("fogcal_model.h, fogcal_model.c (C99 float, the same functions) and fogcal_lut.csv in <name>_lut: a bilinear table of Δω̂ over (u, T) within the error below, row-major for CMSIS-DSP's arm_bilinear_interp_f32; nothing is written when it needs more nodes than allowed")
            .clicked()
        {
            self.push(Command::Export(Artifact::Lut));
        }
        ui.horizontal(|ui| {
            let l = ui.label("table error");
            ui.add(
                egui::DragValue::new(&mut f.lut.max_error_dps)
                    .range(1e-6..=10.0)
                    .speed(1e-4)
                    .max_decimals(6)
                    .suffix(" deg/s"),
            )
            .labelled_by(l.id)
            .on_hover_text(
                "Largest interpolation error of the lookup table over the modelling range, deg/s",
            );
            let l = ui.label("most nodes");
            ui.add(egui::DragValue::new(&mut f.lut.max_nodes).range(4..=1 << 22))
                .labelled_by(l.id)
                .on_hover_text("Most table nodes (columns × rows), 4 bytes each");
        });
        let mut in_code = f.lut.trend == LutTrend::Code;
        let has_trend = self
            .model
            .trained
            .as_ref()
            .is_some_and(|t| t.network().trend().is_some());
        if ui
            .add_enabled(has_trend || in_code, egui::Checkbox::new(&mut in_code, "trend in the code"))
            .on_hover_text("Evaluate the model's polynomial trend in float in fogcal_model.c and tabulate only the rest: far fewer nodes where the output saturates")
            .on_disabled_hover_text("The model has no polynomial trend")
            .changed()
        {
            f.lut.trend = if in_code { LutTrend::Code } else { LutTrend::Table };
        }
        if f != current {
            self.push(Command::SetFirmware(f));
        }
    }

    /// The plot images: their size, and one button per figure that has data.
    fn plot_export_ui(&mut self, ui: &mut Ui) {
        ui.label(RichText::new("Plots").strong());
        ui.horizontal(|ui| {
            ui.label("PNG");
            let [w, h] = &mut self.export.plot_px;
            for (name, v) in [("width", w), ("height", h)] {
                let label = ui.label(name);
                ui.add(egui::DragValue::new(v).range(PLOT_PX_RANGE).suffix(" px"))
                    .labelled_by(label.id)
                    .on_hover_text(format!("{name} of the PNG image, pixels"));
            }
        });
        ui.label(
            RichText::new(
                "Each plot is written as PNG (drawn off-screen at this size) and SVG, as <name>_<plot>.png and .svg; the PNG/SVG button above every plot does the same.",
            )
            .color(Palette::of(ui.ctx()).weak),
        );
        ui.horizontal_wrapped(|ui| {
            for (id, label) in EXPORTABLE_PLOTS {
                let enabled = self.plot_chart_available(id);
                if ui
                    .add_enabled(enabled, egui::Button::new(label))
                    .on_hover_text(format!("Write {id} as PNG and SVG"))
                    .on_disabled_hover_text("Nothing to draw yet")
                    .clicked()
                {
                    self.push(Command::Export(Artifact::Plot(id.to_owned())));
                }
            }
        });
    }

    /// Central view of the Export step: what each file holds and what was written.
    pub(crate) fn export_view_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        ui.heading("Files written");
        if self.export.written.is_empty() {
            ui.label(RichText::new("Nothing written yet in this session.").color(palette.weak));
        }
        for p in &self.export.written {
            path_label(ui, p);
        }
    }

    /// The dialog asking before existing files are replaced.
    pub(crate) fn confirm_ui(&mut self, ctx: &egui::Context) {
        let Some(c) = &self.export.confirm else {
            return;
        };
        let mut answer = None;
        egui::Modal::new(egui::Id::unique("confirm_overwrite")).show(ctx, |ui| {
            ui.set_width(CONFIRM_WIDTH);
            ui.heading("Replace existing files?");
            // Each path on one line, shortened in the middle if need be (the file
            // name kept whole), never broken inside a name.
            for p in &c.existing {
                path_label(ui, p);
            }
            ui.label("These files exist already. Replace them?");
            ui.horizontal(|ui| {
                if ui.button("Replace").clicked() {
                    answer = Some(Command::ConfirmOverwrite);
                }
                if ui.button("Keep the existing files").clicked()
                    || ui.input(|i| i.key_pressed(egui::Key::Escape))
                {
                    answer = Some(Command::CancelOverwrite);
                }
            });
        });
        if let Some(a) = answer {
            self.push(a);
        }
    }
}
