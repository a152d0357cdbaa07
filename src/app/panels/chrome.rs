//! The frame around the steps: menu bar, step tabs (with a badge while the data in use
//! is the simulated sample), the notices as toasts, and the status bar with the
//! background job's progress and the frame-time readout.

use egui::{RichText, Ui};

use crate::app::command::Command;
use crate::app::flow::dialog::Purpose;
use crate::app::flow::export::Artifact;
use crate::app::notice::Level;
use crate::app::session::{LogKind, RunKind};
use crate::app::state::Step;
use crate::app::theme::{Palette, ThemeChoice};
use crate::app::workbench::{EXPORT, OPEN, QUIT, SAVE_SESSION, WorkbenchApp};

/// Width of a toast, points.
const TOAST_WIDTH: f32 = 440.0;
/// At most this many toasts are stacked (the newest); older ones stay listed in the
/// step until dismissed.
const MAX_TOASTS: usize = 4;

impl WorkbenchApp {
    /// The menu bar: File (open, save session, export, quit) and View (theme).
    pub(crate) fn menu_ui(&mut self, ui: &mut Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                let sc = |s| ui.ctx().format_shortcut(&s);
                let open = egui::Button::new("Open log…").shortcut_text(sc(OPEN));
                let save = egui::Button::new("Save session…").shortcut_text(sc(SAVE_SESSION));
                let export = egui::Button::new("Export model").shortcut_text(sc(EXPORT));
                let quit = egui::Button::new("Quit").shortcut_text(sc(QUIT));
                if ui.add(open).clicked() {
                    self.push(Command::Show(Step::Data));
                    self.push(Command::Browse(Purpose::Log((
                        RunKind::Modelling,
                        LogKind::Turntable,
                    ))));
                }
                if ui.add(save).clicked() {
                    self.push(Command::Export(Artifact::Session));
                }
                if ui.add(export).clicked() {
                    self.push(Command::Show(Step::Export));
                    self.push(Command::Export(Artifact::Model));
                }
                ui.separator();
                if ui
                    .add(quit)
                    .on_hover_text("Close the workbench (the session is kept for next time)")
                    .clicked()
                {
                    // A viewport command is applied after the frame, like a Command.
                    ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
                }
            });
            ui.menu_button("View", |ui| {
                for choice in ThemeChoice::ALL {
                    let selected = self.state.settings.theme == choice;
                    if ui.radio(selected, choice.label()).clicked() {
                        self.push(Command::SetTheme(choice));
                    }
                }
                ui.separator();
                ui.checkbox(
                    &mut self.state.settings.show_frame_time,
                    "Frame-time readout",
                )
                .on_hover_text("CPU time per frame in the status bar");
            });
            ui.separator();
            ui.label(RichText::new("fogcal — open-loop FOG calibration").strong());
        });
    }

    /// The workflow tabs, left to right: Data → Points → Split → Model → Results → Export.
    pub(crate) fn steps_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        ui.horizontal(|ui| {
            for (i, step) in Step::ALL.into_iter().enumerate() {
                if i > 0 {
                    ui.label(RichText::new("›").color(palette.weak));
                }
                let mut text = RichText::new(step.label()).size(15.0);
                if self.notices.has_error(step) {
                    text = text.color(palette.error);
                }
                let tab = ui.selectable_label(self.state.step == step, text);
                if tab.on_hover_text(step.hint()).clicked() {
                    self.push(Command::Show(step));
                }
            }
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                self.sample_badge_ui(ui, palette);
            });
        });
    }

    /// "Simulated sample data" while a run in use comes from the bundled sample session.
    fn sample_badge_ui(&mut self, ui: &mut Ui, palette: Palette) {
        let runs = self.sample_runs();
        let text = match runs.as_slice() {
            [] => return,
            [_, _] => "Simulated sample data".to_owned(),
            [run] => format!("{}: simulated sample data", run.label()),
            _ => return,
        };
        let badge = egui::Button::new(RichText::new(text).color(palette.warning))
            .stroke((1.0, palette.warning))
            .frame(true);
        if ui
            .add(badge)
            .on_hover_text(
                "The logs in use are fogcal's simulation of the paper's experiment \
                 (sample_data/), not a measurement. Import your own logs in the Data step.",
            )
            .clicked()
        {
            self.push(Command::Show(Step::Data));
        }
    }

    /// The notices of the shown step as toasts over the bottom right of the window,
    /// newest at the bottom, each with a dismiss button. They float above the panels,
    /// so a new one never moves a control.
    pub(crate) fn toasts_ui(&mut self, ctx: &egui::Context) {
        let step = self.state.step;
        if let Some(next_s) = self.notices.age(step, ctx.input(|i| i.time)) {
            ctx.request_repaint_after(std::time::Duration::from_secs_f64(next_s.max(0.0)));
        }
        let shown: Vec<_> = self.notices.for_step(step).collect();
        if shown.is_empty() {
            return;
        }
        let palette = Palette::of(ctx);
        let skip = shown.len().saturating_sub(MAX_TOASTS);
        let mut dismiss = None;
        egui::Area::new(egui::Id::unique("toasts"))
            .order(egui::Order::Foreground)
            .anchor(egui::Align2::RIGHT_BOTTOM, [-12.0, -40.0])
            .show(ctx, |ui| {
                ui.set_max_width(TOAST_WIDTH);
                for &(i, n) in shown.iter().skip(skip) {
                    let colour = match n.level {
                        Level::Error => palette.error,
                        Level::Warning => palette.warning,
                        Level::Info => palette.ok,
                    };
                    egui::Frame::popup(ui.style())
                        .stroke((1.5, colour))
                        .show(ui, |ui| {
                            ui.set_width(TOAST_WIDTH);
                            ui.horizontal(|ui| {
                                ui.label(RichText::new(n.level.heading()).color(colour).strong());
                                ui.with_layout(
                                    egui::Layout::right_to_left(egui::Align::Center),
                                    |ui| {
                                        if ui.small_button("×").on_hover_text("Dismiss").clicked()
                                        {
                                            dismiss = Some(i);
                                        }
                                    },
                                );
                            });
                            ui.label(&n.text);
                        });
                    ui.add_space(4.0);
                }
            });
        if let Some(i) = dismiss {
            self.push(Command::Dismiss(i));
        }
    }

    /// The status bar: running job with progress and cancel, the latest message, and
    /// the frame time.
    pub(crate) fn status_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        ui.horizontal(|ui| {
            if self.state.settings.show_frame_time {
                let s = self.frame_times.summary();
                ui.label(
                    RichText::new(format!(
                        "frame {:.1} ms CPU (max {:.1}), {:.0} fps",
                        s.cpu_mean_ms,
                        s.cpu_max_ms,
                        if s.interval_median_ms > 0.0 {
                            1000.0 / s.interval_median_ms
                        } else {
                            0.0
                        }
                    ))
                    .monospace()
                    .color(palette.weak),
                )
                .on_hover_text(format!(
                    "CPU time per frame over the last {} frames (layout, tessellation, \
                     rendering; vsync excluded). Layout alone: {:.2} ms. Median time \
                     between frames while repainting: {:.1} ms.",
                    s.frames, s.layout_mean_ms, s.interval_median_ms
                ));
                ui.separator();
            }
            self.jobs_ui(ui);
            if let Some(n) = self.notices.latest() {
                let colour = match n.level {
                    Level::Error => palette.error,
                    Level::Warning => palette.warning,
                    Level::Info => palette.weak,
                };
                let first_line = n.text.lines().next().unwrap_or_default();
                ui.add(egui::Label::new(RichText::new(first_line).color(colour)).truncate())
                    .on_hover_text(&n.text);
            }
        });
    }

    /// Progress of the background jobs in the status bar.
    fn jobs_ui(&mut self, ui: &mut Ui) {
        if !self.is_busy() {
            return;
        }
        let jobs = self
            .data
            .imports
            .iter()
            .flatten()
            .map(|w| (w.label().to_owned(), w.status()))
            .chain(
                self.model
                    .job
                    .as_ref()
                    .map(|j| (j.worker.label().to_owned(), j.worker.status())),
            );
        for (label, status) in jobs {
            let fraction = status.progress.and_then(|p| p.fraction()).unwrap_or(0.0) as f32;
            ui.add(
                egui::ProgressBar::new(fraction)
                    .desired_width(230.0)
                    .text(label),
            )
            .on_hover_text(status.message);
        }
        if ui
            .button("Cancel")
            .on_hover_text("Stop the running job")
            .clicked()
        {
            self.push(Command::CancelWork);
        }
        ui.separator();
    }
}
