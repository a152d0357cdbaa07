//! The question asked before the logs in use are replaced by the bundled sample
//! session: which logs would go, how to keep them, and a default answer that keeps
//! them (Escape, or "Keep my data").

use egui::{RichText, Ui};

use crate::app::command::Command;
use crate::app::session::{LogKind, RunKind, SourceSpec};
use crate::app::view::Ask;
use crate::app::widgets::path::path_label;
use crate::app::workbench::WorkbenchApp;

/// Width of the dialog, points.
const WIDTH: f32 = 520.0;

impl WorkbenchApp {
    /// The dialog of a pending question, if one is asked.
    pub(crate) fn ask_ui(&mut self, ctx: &egui::Context) {
        let Some(ask) = self.view.ask else {
            return;
        };
        let mut answer: Option<bool> = None;
        egui::Modal::new(egui::Id::unique("ask_replace")).show(ctx, |ui| {
            ui.set_width(WIDTH);
            match ask {
                Ask::LoadSample => self.load_sample_question_ui(ui),
            }
            ui.add_space(6.0);
            ui.horizontal(|ui| {
                if ui.button("Replace with the sample").clicked() {
                    answer = Some(true);
                }
                if ui.button("Keep my data").clicked()
                    || ui.input(|i| i.key_pressed(egui::Key::Escape))
                {
                    answer = Some(false);
                }
            });
        });
        match answer {
            Some(true) => {
                self.view.ask = None;
                self.push(Command::LoadSample);
            }
            Some(false) => self.view.ask = None,
            None => {}
        }
    }

    /// What loading the sample session would replace.
    fn load_sample_question_ui(&self, ui: &mut Ui) {
        ui.heading("Replace the logs in use by the sample session?");
        let files: Vec<_> = RunKind::ALL
            .into_iter()
            .flat_map(|run| [(run, LogKind::Turntable), (run, LogKind::Thermostat)])
            .filter_map(
                |(run, log)| match self.data.specs[run.index()].source(log) {
                    Some(SourceSpec::File(p)) => Some((run, log, p)),
                    Some(SourceSpec::Sample(_)) | None => None,
                },
            )
            .collect();
        if files.is_empty() {
            ui.label(
                "The logs in use are the sample session's already. Loading it again resets \
                 their column mappings and retunes the model.",
            );
            return;
        }
        ui.label(
            "The bundled sample session is simulated data. Loading it replaces the logs \
             of both runs and their column mappings, and retunes the model. These logs \
             would no longer be used:",
        );
        for (run, log, p) in files {
            ui.label(RichText::new(format!("{} — {}", run.label(), log.label())).strong());
            path_label(ui, p);
        }
        ui.label("To come back to them later, save the session first (Export step, Save session).");
    }
}
