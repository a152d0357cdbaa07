//! Retraining: whenever the session's model stage goes stale (the sets or the model
//! settings changed) a training job starts on a worker. While a slider is dragged the
//! start is debounced; on release it starts at once. A new job replaces (and so
//! cancels) a running one; a result the session has moved past is not taken. A failed
//! job leaves the last good model on screen.

use std::time::Instant;

use egui::TextureHandle;

use crate::app::results::train::{Trained, train};
use crate::app::state::Step;
use crate::app::workbench::WorkbenchApp;
use crate::app::worker::{Poll, Worker};
use crate::report::Setting;
use crate::session::{ModelJob, ModelSettings};

/// A training job and when its cause happened (for the latency readout).
pub struct TrainJob {
    /// The worker: the job it ran and the model trained.
    pub worker: Worker<(ModelJob, Trained)>,
    /// When the change that caused it was made.
    pub requested: Instant,
    /// Whether it searches spread or goal (auto-tune).
    pub tune: bool,
}

/// The running job and the last trained model.
#[derive(Default)]
pub struct ModelState {
    /// Start a job once the input clock passes this time, s (debounce).
    pub due_at: Option<f64>,
    /// When the pending change was made.
    pub requested: Option<Instant>,
    /// The running job.
    pub job: Option<TrainJob>,
    /// The last model trained successfully.
    pub trained: Option<Trained>,
    /// The Δω map of the trained model, as a texture.
    pub map_texture: Option<TextureHandle>,
    /// From the change to the model being shown, ms, for the last job.
    pub latency_ms: Option<f64>,
    /// Why the last job failed, when it did (the shown model is then older).
    pub error: Option<String>,
    /// The last search, for the verification-RMS-against-spread plot.
    pub tuning: Option<crate::rbf::tune::TuneResult>,
}

impl ModelState {
    /// Whether a job is running or about to start.
    pub fn busy(&self) -> bool {
        self.job.is_some() || self.due_at.is_some()
    }
}

impl WorkbenchApp {
    /// Ask for a retrain; `debounce` waits for the settings to rest a moment.
    pub(crate) fn schedule_training(&mut self, debounce: bool) {
        self.model.requested = Some(Instant::now());
        if !debounce {
            // Start now rather than on the next frame: a frame less between a
            // slider's release and the new results.
            self.model.due_at = None;
            self.start_training();
            return;
        }
        let now = self.ctx.input(|i| i.time);
        let delay = self.state.settings.retrain_debounce_ms as f64 / 1e3;
        self.model.due_at = Some(now + delay);
        self.ctx
            .request_repaint_after(std::time::Duration::from_secs_f64(delay));
    }

    /// Start a due job; collect a finished one.
    pub(crate) fn poll_model(&mut self) {
        let now = self.ctx.input(|i| i.time);
        if self.model.due_at.is_some_and(|t| now >= t) {
            self.model.due_at = None;
            self.start_training();
        } else if let Some(t) = self.model.due_at {
            self.ctx
                .request_repaint_after(std::time::Duration::from_secs_f64((t - now).max(0.0)));
        }
        let Some(job) = self.model.job.as_mut() else {
            return;
        };
        match job.worker.poll() {
            Poll::Running => {}
            Poll::Done((model_job, mut trained)) => {
                let (requested, tuned) = (job.requested, job.tune);
                self.model.job = None;
                trained.sets_generation = model_job.generation;
                if !self
                    .session
                    .accept_model(&model_job, Ok(trained.outcome.clone()))
                {
                    return;
                }
                if tuned {
                    let primary = trained.settings.target;
                    self.model.tuning = trained
                        .outcome
                        .report
                        .tuning
                        .iter()
                        .find(|r| r.target == primary)
                        .map(|r| r.result.clone());
                }
                self.model.map_texture =
                    Some(crate::app::plots::map::texture(&self.ctx, &trained.map));
                self.model.trained = Some(trained);
                self.model.error = None;
                self.model.latency_ms = Some(requested.elapsed().as_secs_f64() * 1e3);
                self.notices.clear_step(Step::Model);
            }
            Poll::Failed(e) => {
                self.model.job = None;
                self.notices.error(
                    Step::Model,
                    format!("training failed: {e}\nThe results shown are from the previous model."),
                );
                self.model.error = Some(e);
            }
        }
    }

    /// Start training on the session's current sets (replacing a running job).
    fn start_training(&mut self) {
        let requested = self.model.requested.take().unwrap_or_else(Instant::now);
        let (Ok(job), Some(sets)) = (self.session.model_job(), self.session.sets()) else {
            self.model.job = None;
            return;
        };
        let pool = sets.points.clone();
        let tune = matches!(job.settings.spread, Setting::Auto)
            || matches!(job.settings.goal, Setting::Auto);
        let ctx = self.ctx.clone();
        let worker = Worker::spawn(
            if tune { "auto-tune" } else { "training" },
            move || ctx.request_repaint(),
            move |r, c| train(job, pool, r, c),
        );
        self.model.job = Some(TrainJob {
            worker,
            requested,
            tune,
        });
    }

    /// The model settings in use.
    pub fn model_settings(&self) -> ModelSettings {
        self.session.settings().model
    }

    /// Search spread and goal now (the Auto-tune button): both become `auto`.
    pub(crate) fn auto_tune(&mut self) {
        let model = ModelSettings {
            spread: Setting::Auto,
            goal: Setting::Auto,
            ..self.model_settings()
        };
        let mut settings = self.session.settings().clone();
        settings.model = model;
        self.session.set_settings(settings);
        // A search with the same settings as the last (already auto) still runs.
        self.schedule_training(false);
    }

    /// New model settings; `immediate` on slider release or typed entry.
    pub(crate) fn set_model(&mut self, model: ModelSettings, immediate: bool) {
        let mut settings = self.session.settings().clone();
        settings.model = model;
        self.set_settings(settings, !immediate);
    }

    /// The spread and goal on screen: the settings' values, or where one is `auto`, the
    /// value the last training chose.
    pub fn shown_spread_goal(&self) -> (f64, f64) {
        let s = self.model_settings();
        let trained = self
            .model
            .trained
            .as_ref()
            .map(|t| (t.outcome.report.model.spread, t.outcome.report.model.goal));
        let pick = |setting: Setting, chosen: Option<f64>, paper: f64| match setting {
            Setting::Given(x) => x,
            Setting::Auto => chosen.unwrap_or(paper),
        };
        (
            pick(s.spread, trained.map(|t| t.0), crate::report::PAPER_SPREAD),
            pick(s.goal, trained.map(|t| t.1), crate::report::PAPER_GOAL),
        )
    }
}
