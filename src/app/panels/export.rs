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
                Artifact::CSource,
                "C source for firmware".to_owned(),
                "fogcal_model.h and fogcal_model.c (C99, double, no allocation, libm only): ω_est from (u, T), bit for bit as fogcal computes it",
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
