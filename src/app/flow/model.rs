//! Retraining: every change of the sets or of the model settings schedules a training
//! job on a worker. While a slider is dragged the start is debounced; on release it
//! starts at once. A new job replaces (and so cancels) a running one, whose result is
//! never looked at. A failed job leaves the last good model in place.

use std::time::Instant;

use egui::TextureHandle;

use crate::app::results::train::{TrainInput, Trained, train};
use crate::app::session::settings::ModelSettings;
use crate::app::state::Step;
use crate::app::workbench::WorkbenchApp;
use crate::app::worker::{Poll, Worker};
use crate::report::Sources;

/// A training job and when its cause happened (for the latency readout).
pub struct TrainJob {
    /// The worker.
    pub worker: Worker<Trained>,
    /// When the change that caused it was made.
    pub requested: Instant,
    /// The generation of the sets it trains on.
    pub generation: u64,
    /// Whether it searches spread and goal (auto-tune).
    pub tune: bool,
}

/// Settings, the running job and the last trained model.
#[derive(Default)]
pub struct ModelState {
    /// The RBF settings.
    pub settings: ModelSettings,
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
    /// The next job searches spread and goal (asked for, or at start on the sample
    /// session); cleared when a search succeeds or the user sets them by hand.
    pub tune_next: bool,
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
    /// The sets changed: retrain (debounced, as the change may come from a dragged slider).
    pub(crate) fn on_sets_changed(&mut self) {
        self.schedule_training(true);
    }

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
            Poll::Done(mut trained) => {
                let (requested, generation, tuned) = (job.requested, job.generation, job.tune);
                trained.sets_generation = generation;
                self.model.job = None;
                if tuned {
                    self.model.tune_next = false;
                    self.model.settings = trained.settings;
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

    /// Start training on the current sets (replacing a running job).
    fn start_training(&mut self) {
        let requested = self.model.requested.take().unwrap_or_else(Instant::now);
        let (Some(sets), Some(nominal)) = (self.points.sets(), self.points.nominal()) else {
            self.model.job = None;
            return;
        };
        let tune = self.model.tune_next;
        let input = TrainInput {
            pool: sets.points.clone(),
            modelling: sets.split.modelling.clone(),
            verification: sets.split.verification.clone(),
            nominal,
            settings: self.model.settings,
            tune,
            sources: Sources {
                input_files: self.input_files(),
                split: Some(sets.split.strategy.clone()),
            },
        };
        let ctx = self.ctx.clone();
        let worker = Worker::spawn(
            if tune { "auto-tune" } else { "training" },
            move || ctx.request_repaint(),
            move |r, c| train(input, r, c),
        );
        self.model.job = Some(TrainJob {
            worker,
            requested,
            generation: self.points.generation,
            tune,
        });
    }

    /// Search spread and goal now (the Auto-tune button).
    pub(crate) fn auto_tune(&mut self) {
        self.model.tune_next = true;
        self.schedule_training(false);
    }

    /// New model settings; `immediate` on slider release or typed entry.
    pub(crate) fn set_model(&mut self, settings: ModelSettings, immediate: bool) {
        self.model.settings = settings;
        self.model.tune_next = false;
        self.schedule_training(!immediate);
    }
}
