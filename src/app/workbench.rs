//! [`WorkbenchApp`]: the persisted state, the runtime-only fields, the frame layout
//! (menu bar, workflow side panel, central plots, status bar) and the command loop.

use std::time::Instant;

use egui::{Key, KeyboardShortcut, Modifiers};

use super::command::Command;
use super::flow::data::DataState;
use super::flow::dialog::{DialogJob, Purpose};
use super::flow::export::{Artifact, ExportState};
use super::flow::model::ModelState;
use super::frame_time::FrameTimes;
use super::notice::Notices;
use super::notice::{Level, Notice};
use super::plots::figure::PlotRegistry;
use super::plots::figure::ShownPlot;
use super::session::{LogKind, RunKind, SourceSpec};
use super::state::{PersistedState, STORAGE_KEY, Step};
use super::theme;
use super::view::{Ask, ViewState};
use crate::fsio::Overwrite;

/// Ctrl+O: open (import) a log.
pub const OPEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
/// Ctrl+S: save the session.
pub const SAVE_SESSION: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
/// Ctrl+E: export the model file.
pub const EXPORT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::E);
/// Ctrl+Q: quit.
pub const QUIT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Q);

/// The calibration workbench: one persisted state struct plus runtime-only fields.
pub struct WorkbenchApp {
    /// What survives a restart.
    pub(super) state: PersistedState,
    /// Commands pushed during layout, applied after it.
    pub(super) commands: Vec<Command>,
    /// Errors, warnings and confirmations for the user.
    pub(super) notices: Notices,
    /// Frame-time statistics for the status bar.
    pub(super) frame_times: FrameTimes,
    /// The egui context, for workers to request a repaint when they have news.
    pub(crate) ctx: egui::Context,
    /// The Data step: chosen logs, previews, imports.
    pub(crate) data: DataState,
    /// The calibration job: settings and every stage's results (the library's
    /// session core; the workbench is a view over it).
    pub(crate) session: crate::session::Session,
    /// The job file's record fields (gyro, lab, acceptance, outputs), when a job was
    /// opened; kept when the session is saved again.
    pub(crate) record: Option<crate::session::JobFile>,
    /// The Model step: settings, training job, trained model.
    pub(crate) model: ModelState,
    /// Choices that only affect what is shown (which run, which temperature).
    pub(crate) view: ViewState,
    /// The plots on screen, for reset and PNG export.
    pub(crate) plots: PlotRegistry,
    /// The file dialog, while it is open.
    pub(crate) dialog: Option<DialogJob>,
    /// The Export step: pending confirmation, plot image size, files written.
    pub(crate) export: ExportState,
}

impl WorkbenchApp {
    /// Create the workbench, restoring the persisted state from eframe's storage.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let state = cc
            .storage
            .and_then(|s| eframe::get_value::<PersistedState>(s, STORAGE_KEY))
            .unwrap_or_default();
        Self::with_state(&cc.egui_ctx, state)
    }

    /// Create the workbench with a given state (tests start from the default one).
    pub fn with_state(ctx: &egui::Context, state: PersistedState) -> Self {
        theme::install(ctx);
        state.settings.theme.apply(ctx);
        let mut app = Self {
            state,
            commands: Vec::new(),
            notices: Notices::default(),
            frame_times: FrameTimes::default(),
            ctx: ctx.clone(),
            data: DataState::default(),
            session: crate::session::Session::new(crate::session::Settings::default()),
            record: None,
            model: ModelState::default(),
            view: ViewState::default(),
            plots: PlotRegistry::default(),
            dialog: None,
            export: ExportState::default(),
        };
        match app.state.session.take() {
            Some(session) => app.apply_session(session),
            None => app.load_sample(),
        }
        app
    }

    /// The step currently shown.
    pub fn step(&self) -> Step {
        self.state.step
    }

    /// Whether any background job (import, training, tuning) is running.
    pub fn is_busy(&self) -> bool {
        self.data.importing() || self.model.busy()
    }

    /// Data rows of a run's last successful import.
    pub fn imported_rows(&self, run: RunKind) -> Option<u64> {
        self.data.run(run).map(|r| r.summary.rows)
    }

    /// Neurons of the trained model, if one is trained.
    pub fn neurons(&self) -> Option<usize> {
        self.model.trained.as_ref().map(|t| t.network().neurons())
    }

    /// Change the RBF settings as the Model step's controls do; `immediate` as on a
    /// slider's release (retrain now), else debounced as while dragging.
    pub fn set_model_settings(
        &mut self,
        settings: crate::app::session::settings::ModelSettings,
        immediate: bool,
    ) {
        self.push(Command::SetModel(settings, immediate));
    }

    /// The last spread/goal search (what the Model step plots), if one ran.
    pub fn tuning(&self) -> Option<&crate::rbf::tune::TuneResult> {
        self.model.tuning.as_ref()
    }

    /// Start the spread/goal search, as the Auto-tune button does.
    pub fn start_auto_tune(&mut self) {
        self.push(Command::AutoTune);
    }

    /// Show a workflow step, as its tab does.
    pub fn show_step(&mut self, step: Step) {
        self.push(Command::Show(step));
    }

    /// The trained model and what was computed from it, if one is trained.
    pub fn trained(&self) -> Option<&crate::app::results::train::Trained> {
        self.model.trained.as_ref()
    }

    /// The text of every error notice currently shown, oldest first.
    pub fn errors(&self) -> Vec<String> {
        Step::ALL
            .iter()
            .flat_map(|&s| self.notices.for_step(s))
            .filter(|(_, n)| n.level == Level::Error)
            .map(|(_, n)| n.text.clone())
            .collect()
    }

    /// What survives a restart (recent files, settings).
    pub fn persisted(&self) -> &PersistedState {
        &self.state
    }

    /// Whether the file dialog is open (or being asked for).
    pub fn dialog_open(&self) -> bool {
        self.dialog.is_some()
    }

    /// Every notice (error, warning, confirmation), oldest first.
    pub fn notices(&self) -> impl Iterator<Item = &Notice> {
        self.notices.iter()
    }

    /// The runs whose data in use is the bundled, simulated sample session.
    pub fn sample_runs(&self) -> Vec<RunKind> {
        RunKind::ALL
            .into_iter()
            .filter(|&k| {
                self.data
                    .run(k)
                    .is_some_and(|r| matches!(r.spec.turntable, Some(SourceSpec::Sample(_))))
            })
            .collect()
    }

    /// A plot drawn in the last frame, by id (its rectangles and visible x range).
    pub fn shown_plot(&self, id: &str) -> Option<&ShownPlot> {
        self.plots.shown(id)
    }

    /// Whether the last spread/goal search ran on the sets the current model was
    /// trained on (the Model step shows it only then).
    pub fn tuning_is_current(&self) -> bool {
        self.model.tuning.is_some()
            && self.view.tuned_generation.is_some()
            && self.view.tuned_generation == self.model.trained.as_ref().map(|t| t.sets_generation)
    }

    /// The question waiting for an answer, if one is asked.
    pub fn asking(&self) -> Option<Ask> {
        self.view.ask
    }

    /// Ask before replacing the logs in use by the bundled sample session (what the
    /// Data step's button does); the sample is loaded once the user confirms.
    pub fn ask_load_sample(&mut self) {
        self.view.ask = Some(Ask::LoadSample);
    }

    /// Queue a command for after this frame's layout.
    pub(super) fn push(&mut self, command: Command) {
        self.commands.push(command);
    }

    /// Apply one command.
    fn apply(&mut self, ctx: &egui::Context, command: Command) {
        match command {
            Command::Show(step) => self.state.step = step,
            Command::SetTheme(choice) => {
                self.state.settings.theme = choice;
                choice.apply(ctx);
            }
            Command::CancelWork => {
                self.cancel_imports();
                if let Some(job) = &self.model.job {
                    job.worker.cancel();
                }
            }
            Command::Dismiss(i) => self.notices.dismiss(i),
            Command::SetSource(slot, source) => self.set_source(slot, source),
            Command::Browse(purpose) => self.browse(purpose),
            Command::OpenSession(path) => self.open_session(&path),
            Command::Export(artifact) => self.export(artifact, Overwrite::Refuse),
            Command::ConfirmOverwrite => {
                if let Some(c) = self.export.confirm.take() {
                    self.export(c.artifact, Overwrite::Allow);
                }
            }
            Command::CancelOverwrite => self.export.confirm = None,
            Command::SetRole(slot, role, header) => self.set_role(slot, role, header),
            Command::SetImport(run, settings) => self.set_import(run, *settings),
            Command::DropFiles(paths) => self.drop_files(paths),
            Command::LoadSample => self.load_sample(),
            Command::SetPlateau(p) => {
                let mut s = self.session.settings().clone();
                s.plateau = p;
                self.set_settings(s, true);
            }
            Command::SetNominal(n) => {
                let mut s = self.session.settings().clone();
                s.nominal = n;
                self.set_settings(s, true);
            }
            Command::SetSplit(split) => {
                let mut s = self.session.settings().clone();
                s.split = split;
                self.set_settings(s, true);
            }
            Command::SetModel(s, immediate) => self.set_model(s, immediate),
            Command::SetFirmware(firmware) => {
                let mut s = self.session.settings().clone();
                s.firmware = firmware;
                self.set_settings(s, false);
            }
            Command::AutoTune => self.auto_tune(),
        }
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        let (open, save, export, quit) = ctx.input_mut(|i| {
            (
                i.consume_shortcut(&OPEN),
                i.consume_shortcut(&SAVE_SESSION),
                i.consume_shortcut(&EXPORT),
                i.consume_shortcut(&QUIT),
            )
        });
        if quit {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        if open {
            self.push(Command::Show(Step::Data));
            self.push(Command::Browse(Purpose::Log((
                RunKind::Modelling,
                LogKind::Turntable,
            ))));
        }
        if save {
            self.push(Command::Export(Artifact::Session));
        }
        let dropped: Vec<_> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if !dropped.is_empty() {
            self.push(Command::Show(Step::Data));
            self.push(Command::DropFiles(dropped));
        }
        if export {
            self.push(Command::Show(Step::Export));
            self.push(Command::Export(Artifact::Model));
        }
    }

    /// Lay out one frame and apply the commands it produced (what eframe calls each
    /// frame; benchmarks and tests drive it directly).
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.plots.begin_frame();
        let importing = self.data.imports.each_ref().map(Option::is_some);
        self.poll_data();
        self.forget_failed_imports(importing);
        self.poll_dialog();
        self.poll_model();
        self.note_tuning();
        self.shortcuts(&ctx);
        egui::Panel::top("menu").show(ui, |ui| self.menu_ui(ui));
        egui::Panel::top("steps").show(ui, |ui| self.steps_ui(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
        egui::Panel::left("workflow")
            .default_size(theme::SIDE_PANEL_WIDTH)
            .min_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .auto_shrink([false, false])
                    .show(ui, |ui| self.step_controls_ui(ui));
            });
        egui::CentralPanel::default_margins().show(ui, |ui| self.step_view_ui(ui));
        self.confirm_ui(&ctx);
        self.ask_ui(&ctx);
        self.toasts_ui(&ctx);
        for id in self.plots.take_png_requests() {
            self.push(Command::Export(Artifact::Plot(id)));
        }
        for command in std::mem::take(&mut self.commands) {
            self.apply(&ctx, command);
        }
    }

    /// The active step's controls, in the side panel.
    fn step_controls_ui(&mut self, ui: &mut egui::Ui) {
        match self.state.step {
            Step::Data => self.data_ui(ui),
            Step::Points => self.points_ui(ui),
            Step::Split => self.split_ui(ui),
            Step::Model => self.model_ui(ui),
            Step::Results => self.results_ui(ui),
            Step::Export => self.export_ui(ui),
        }
    }

    /// Take the files of a run's failed (or cancelled) import out of the recent files:
    /// an import that ended without becoming the run's data did not load. `importing`
    /// says which runs were importing before this frame's poll.
    fn forget_failed_imports(&mut self, importing: [bool; 2]) {
        for run in RunKind::ALL {
            if !importing[run.index()] || self.data.imports[run.index()].is_some() {
                continue;
            }
            let chosen = &self.data.specs[run.index()];
            let loaded = self.data.run(run).map(|r| &r.spec);
            if loaded == Some(chosen) {
                continue;
            }
            let mut failed = Vec::new();
            for log in [LogKind::Turntable, LogKind::Thermostat] {
                if let Some(SourceSpec::File(p)) = chosen.source(log)
                    && loaded.and_then(|l| l.source(log)) != chosen.source(log)
                {
                    failed.push(p.clone());
                }
            }
            for p in failed {
                self.state.forget(&p);
            }
        }
    }

    /// Remember which sets the last spread/goal search ran on: a trained model with a
    /// search in its report is the one the search chose.
    fn note_tuning(&mut self) {
        if let Some(t) = &self.model.trained
            && !t.outcome.report.tuning.is_empty()
        {
            self.view.tuned_generation = Some(t.sets_generation);
        }
    }

    /// The active step's plots and tables, in the central panel.
    fn step_view_ui(&mut self, ui: &mut egui::Ui) {
        match self.state.step {
            Step::Data => self.mapping_ui(ui),
            Step::Points => self.points_view_ui(ui),
            Step::Split => self.split_view_ui(ui),
            Step::Model => self.model_view_ui(ui),
            Step::Results => self.results_view_ui(ui),
            Step::Export => self.export_view_ui(ui),
        }
    }
}

impl eframe::App for WorkbenchApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let started = Instant::now();
        self.frame_ui(ui);
        self.frame_times
            .record(frame.info().cpu_usage, started.elapsed());
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.state.session = Some(self.session_file());
        eframe::set_value(storage, STORAGE_KEY, &self.state);
    }
}
