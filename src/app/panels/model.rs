//! The Model step: spread and goal (logarithmic sliders with typed entry), neuron
//! limit, raw/scaled inputs, target; every change retrains on the worker. Live
//! neurons, MSE and the verification RMS of the model shown, its numerical health,
//! and the MSE-against-neurons curve.

use egui::{Response, RichText, Slider, Ui};
use egui_plot::{Line, PlotPoints};

use crate::app::command::Command;
use crate::app::plots::figure::{Figure, KeyEntry, Mark, Scale};
use crate::app::results::train::Trained;
use crate::app::session::settings::{
    ModelSettings, PAPER_GOAL, PAPER_SPREAD, TARGETS, target_label,
};
use crate::app::theme::Palette;
use crate::app::widgets::hint::hint_beside;
use crate::app::workbench::WorkbenchApp;
use crate::model_file::Target;
use crate::rbf::InputMode;
use crate::report::{POLY_MAX_DEGREE, Setting, TrendSetting};

/// What a control change asks for: nothing, a debounced retrain (dragging) or an
/// immediate one (released, typed, clicked).
fn urgency(r: &Response) -> Option<bool> {
    if r.drag_stopped() {
        Some(true)
    } else if r.changed() {
        Some(!r.dragged())
    } else {
        None
    }
}

impl WorkbenchApp {
    /// Side panel of the Model step.
    pub(crate) fn model_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        let current: ModelSettings = self.model_settings();
        let mut s = current;
        let (mut spread, mut goal) = self.shown_spread_goal();
        let (spread0, goal0) = (spread, goal);
        let mut change: Option<bool> = None;
        let mut note = |c: Option<bool>| {
            if let Some(now) = c {
                change = Some(change.unwrap_or(false) || now);
            }
        };
        ui.label(RichText::new("RBF network (MATLAB newrb)").strong());
        let spread_unit = match s.inputs {
            InputMode::Raw => "mixed V/°C units",
            InputMode::Scaled => "fractions of the half-range of u and T",
        };
        let r = ui.add(
            Slider::new(&mut spread, 0.01..=100.0)
                .logarithmic(true)
                .text("spread")
                // A formatter only changes what is shown; `max_decimals` would round
                // the tuned value itself.
                .custom_formatter(|v, _| crate::app::plots::figure::short(v)),
        );
        let r = hint_beside(
            r,
            format!(
                "Distance at which a neuron's output falls to 0.5, in network input units ({spread_unit}). Type a value in the box."
            ),
        );
        note(urgency(&r));
        let r = ui.add(
            Slider::new(&mut goal, 1e-10..=10.0)
                .logarithmic(true)
                .text("goal")
                .suffix(" (deg/s)²")
                .custom_formatter(|v, _| format!("{v:.2e}")),
        );
        let r = hint_beside(
            r,
            "Training stops when the mean squared error on the modelling set falls below this, (deg/s)²",
        );
        note(urgency(&r));
        if spread != spread0 || goal != goal0 {
            // Moving either slider fixes both at the values shown.
            s.spread = Setting::Given(spread);
            s.goal = Setting::Given(goal);
        }
        let n_model = self
            .session
            .sets()
            .map_or(1, |s| s.split.modelling.len().max(1));
        ui.horizontal(|ui| {
            let mut limited = s.max_neurons.is_some();
            let r = ui.checkbox(&mut limited, "limit neurons");
            let r = hint_beside(
                r,
                "Cap the number of neurons (MATLAB's MN); off: up to one per modelling point",
            );
            if r.changed() {
                s.max_neurons = limited.then_some(n_model.min(50));
                note(Some(true));
            }
            if let Some(n) = s.max_neurons.as_mut() {
                *n = (*n).clamp(1, n_model);
                let r = ui.add(Slider::new(n, 1..=n_model).text("max"));
                let r = hint_beside(r, "The most neurons the network may have");
                note(urgency(&r));
            }
        });
        ui.horizontal(|ui| {
            ui.label("inputs");
            for (mode, label, hint) in [
                (
                    InputMode::Scaled,
                    "scaled",
                    "u and T each mapped to [−1, 1] by the modelling set's range",
                ),
                (
                    InputMode::Raw,
                    "raw",
                    "u in volts and T in °C as they are, like MATLAB (T dominates distances)",
                ),
            ] {
                if ui
                    .radio(s.inputs == mode, label)
                    .on_hover_text(hint)
                    .clicked()
                    && s.inputs != mode
                {
                    s.inputs = mode;
                    note(Some(true));
                }
            }
        });
        ui.horizontal(|ui| {
            ui.label("target");
            for t in TARGETS {
                let hint = match t {
                    Target::Error => {
                        "Learn Δω = f(u, T) and compensate ω_est = ω_c + Δω_est (the paper)"
                    }
                    Target::Rate => "Learn ω = f(u, T) directly",
                };
                if ui
                    .radio(s.target == t, target_label(t))
                    .on_hover_text(hint)
                    .clicked()
                    && s.target != t
                {
                    s.target = t;
                    note(Some(true));
                }
            }
        });
        ui.horizontal(|ui| {
            let label = |t: TrendSetting| match t {
                TrendSetting::Auto => "auto (cross-validated family and degree)".to_owned(),
                TrendSetting::None => "none (the paper)".to_owned(),
                TrendSetting::Degree(d) => format!("degree {d}"),
                TrendSetting::Physical(d) => format!("physical, degree {d} in T"),
            };
            let choices = [TrendSetting::Auto, TrendSetting::None]
                .into_iter()
                .chain((0..=POLY_MAX_DEGREE).map(TrendSetting::Degree))
                .chain((0..=crate::trend::MAX_PHYSICAL_DEGREE).map(TrendSetting::Physical));
            egui::ComboBox::from_label("trend")
                .selected_text(label(s.trend))
                .show_ui(ui, |ui| {
                    for t in choices {
                        if ui.selectable_label(s.trend == t, label(t)).clicked() && s.trend != t {
                            s.trend = t;
                            note(Some(true));
                        }
                    }
                })
                .response
                .on_hover_text("A polynomial in (u, T), or the inverse of the sensor equation u = u0 + kd·sin(kg·ω) with u0, kd, kg polynomials in T, under the network: the neurons model what it leaves, with small weights that single precision can add up");
        });
        ui.horizontal(|ui| {
            let tuning = self.model.job.as_ref().is_some_and(|j| j.tune);
            if ui
                .add_enabled(!tuning, egui::Button::new("Auto-tune"))
                .on_hover_text("Search spread and goal by 5-fold cross-validation on the modelling set (the verification set stays an honest test), then apply the best")
                .clicked()
            {
                self.push(Command::AutoTune);
            }
            if ui
                .button("Paper's settings")
                .on_hover_text(format!("Spread {PAPER_SPREAD}, goal {PAPER_GOAL:e} (paper section 4.4). The paper does not say how it scaled its inputs, so they need not transfer."))
                .clicked()
            {
                s.spread = Setting::Given(PAPER_SPREAD);
                s.goal = Setting::Given(PAPER_GOAL);
                s.regularization = Setting::Given(0.0);
                s.trend = TrendSetting::None;
                note(Some(true));
            }
        });
        match change {
            Some(immediate) if s != current => self.push(Command::SetModel(s, immediate)),
            // Released after dragging: start the debounced retrain now.
            Some(true) if self.model.due_at.is_some() => self.push(Command::SetModel(s, true)),
            _ => {}
        }
        ui.separator();
        self.training_status_ui(ui, palette);
    }

    /// Neurons, MSE, timing of the current model, or the running job's progress.
    fn training_status_ui(&mut self, ui: &mut Ui, palette: Palette) {
        if let Some(job) = &self.model.job {
            let st = job.worker.status();
            ui.add(egui::ProgressBar::new(st.progress.and_then(|p| p.fraction()).unwrap_or(0.0) as f32).text(st.message));
        }
        match &self.model.trained {
            Some(t) => {
                verification_rms_ui(ui, t, palette);
                let tr = t.network().training();
                let trend = match t.network().trend() {
                    Some(p) => format!(" on a degree-{} {} trend", p.degree(), p.family()),
                    None => String::new(),
                };
                ui.label(
                    RichText::new(format!(
                        "{} neurons{trend}, training MSE {:.3e} (deg/s)²",
                        t.network().neurons(),
                        tr.train_mse
                    ))
                    .color(palette.ok),
                );
                let stop = tr.stop.describe();
                ui.label(format!("stopped: {stop}; job {:.0} ms", t.elapsed_ms))
                    .on_hover_text("Wall time of the training job: both targets' networks, the polynomial baseline, the table and the Δω map");
                if let Some(ms) = self.model.latency_ms {
                    ui.label(
                        RichText::new(format!("change to results shown: {ms:.0} ms"))
                            .color(palette.weak),
                    )
                    .on_hover_text(
                        "From the last settings change (or slider release) to the new results, ms",
                    );
                }
            }
            None if self.model.job.is_none() => {
                ui.label(
                    RichText::new("No model yet: the sets are not ready (see Split)")
                        .color(palette.weak),
                );
            }
            None => {}
        }
        if let Some(t) = &self.model.trained {
            ui.separator();
            model_health_ui(ui, t, palette);
        }
    }

    /// Central view of the Model step: MSE against neurons (live while training).
    pub(crate) fn model_view_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        let live = self.model.job.as_ref().map(|j| j.worker.status().series);
        let history: Vec<[f64; 2]> = match (&live, &self.model.trained) {
            (Some(series), _) if !series.is_empty() => series.clone(),
            (_, Some(t)) => t
                .network()
                .training()
                .mse_history
                .iter()
                .enumerate()
                .map(|(k, &m)| [k as f64, m])
                .collect(),
            _ => Vec::new(),
        };
        let goal = self.shown_spread_goal().1;
        let log: Vec<[f64; 2]> = history
            .iter()
            .filter(|p| p[1] > 0.0)
            .map(|p| [p[0], p[1].log10()])
            .collect();
        let height = (ui.available_height() * 0.5 - 50.0).max(160.0);
        Figure {
            id: "mse_neurons",
            title: "Training MSE against neurons",
            x: "neurons",
            y: "MSE [(deg/s)²]",
            height,
            key: vec![
                KeyEntry::new("training MSE", palette.model, Mark::Line),
                KeyEntry::new("goal", palette.warning, Mark::Line),
            ],
            y_scale: Scale::Log10,
            ..Figure::default()
        }
        .show(ui, &mut self.plots, |p| {
            p.line(
                Line::new("training MSE", PlotPoints::from(log))
                    .color(palette.model)
                    .width(2.0),
            );
            if goal > 0.0 {
                p.add(egui_plot::HLine::new("goal", goal.log10()).color(palette.warning));
            }
        });
        ui.add_space(6.0);
        self.tuning_view_ui(ui, height);
    }
}

/// The verification RMS of the model shown, with the RMS before compensation and the
/// reduction, large enough to follow while a slider moves (the figure the Results step's
/// table gives for the chosen model).
fn verification_rms_ui(ui: &mut Ui, t: &Trained, palette: Palette) {
    let v = &t.table.verification;
    let Some(after) = v.of(t.primary()) else {
        return;
    };
    let pct = after.reduction.rms_pct;
    let (text, colour) = super::results_table::reduction_text(pct, palette);
    let mut rms = RichText::new(format!("verification RMS {:.4} deg/s", after.stats.rms_dps))
        .size(17.0)
        .strong();
    if pct < 0.0 {
        rms = rms.color(palette.error);
    }
    ui.label(rms).on_hover_text(
        "RMS of ω − ω_est over the verification set (the points the model never saw), deg/s",
    );
    let what = if pct < 0.0 { "" } else { "reduction " };
    ui.label(
        RichText::new(format!(
            "before compensation {:.4} deg/s; {what}{text}",
            v.before.rms_dps
        ))
        .color(colour),
    );
}

/// The model's numerical health, as the library measures it for the model file: how
/// large its weights are, how much its sum cancels (condition), and how far float32
/// evaluation (Cortex-M4F firmware) strays from double precision over the modelling
/// range, with the float32 verdict.
fn model_health_ui(ui: &mut Ui, t: &Trained, palette: Palette) {
    egui::CollapsingHeader::new(RichText::new("Numerical health").strong())
        .default_open(true)
        .show(ui, |ui| {
            let Some(h) = &t.outcome.report.model.health else {
                ui.label(
                    RichText::new("Not measured for this model.").color(palette.weak),
                );
                return;
            };
            egui::Grid::new("model_health")
                .num_columns(2)
                .spacing([12.0, 2.0])
                .show(ui, |ui| {
                    for (name, value, hint) in [
                        (
                            "sum |w|",
                            format!("{:.3e} deg/s", h.weight_abs_sum),
                            "Sum of the output weights' magnitudes, deg/s",
                        ),
                        (
                            "max |w|",
                            format!("{:.3e} deg/s", h.weight_abs_max),
                            "Largest output weight, deg/s",
                        ),
                        (
                            "condition",
                            format!("{:.3e}", h.condition),
                            "How much the neurons' contributions exceed the correction they add up to (1: nothing cancels); rounding is amplified about this much",
                        ),
                        (
                            "float32 deviation",
                            format!("{:.3e} deg/s", h.f32_max_deviation_dps),
                            "Largest |ω_est in float32 − ω_est in double| over the modelling range, deg/s (as the firmware computes it)",
                        ),
                    ] {
                        ui.label(name).on_hover_text(hint);
                        ui.label(RichText::new(value).monospace());
                        ui.end_row();
                    }
                });
            let (text, colour) = if h.is_f32_safe() {
                ("float32-safe", palette.ok)
            } else {
                ("NOT float32-safe", palette.error)
            };
            ui.label(RichText::new(text).color(colour).strong());
        });
}
