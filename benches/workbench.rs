//! The workbench at the paper's data size (the bundled sample session: 135 modelling
//! and 162 verification points, two 33,000-row logs), driven headlessly:
//! - `frame/<step>`: CPU time of one frame — layout of the whole window and
//!   tessellation of its shapes (what the GPU then draws is not included);
//! - `frame/Model while auto-tuning`: the same while the spread/goal search runs on
//!   the worker (the other core);
//! - `retrain_after_release`: from a spread change with "retrain now" (a slider's
//!   release) to the frame that shows the new model, training on the worker included.
//!
//! `cargo bench --bench workbench -- --warm-up-time 1 --measurement-time 3`

// Benchmark code: a failed setup step should stop the run with its message.
#![allow(clippy::expect_used)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use fogcal::app::{PersistedState, Step, WorkbenchApp};
use fogcal::report::Setting;

/// A headless window: an egui context, the app, and a clock for input time.
struct Window {
    ctx: egui::Context,
    app: WorkbenchApp,
    start: Instant,
}

impl Window {
    fn new() -> Self {
        let ctx = egui::Context::default();
        let mut state = PersistedState::default();
        state.settings.theme = fogcal::app::ThemeChoice::Dark;
        let app = WorkbenchApp::with_state(&ctx, state);
        let mut w = Self {
            ctx,
            app,
            start: Instant::now(),
        };
        w.settle();
        w
    }

    /// One frame at 1440×900 points: layout, then tessellation.
    fn frame(&mut self) -> usize {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(1440.0, 900.0),
            )),
            time: Some(self.start.elapsed().as_secs_f64()),
            ..Default::default()
        };
        let app = &mut self.app;
        let out = self.ctx.run_ui(input, |ui| app.frame_ui(ui));
        let meshes = self.ctx.tessellate(out.shapes, out.pixels_per_point);
        meshes.len()
    }

    /// Run frames until no background work is left.
    fn settle(&mut self) {
        let deadline = Instant::now() + Duration::from_secs(120);
        self.frame();
        while self.app.is_busy() {
            assert!(Instant::now() < deadline, "background work did not finish");
            std::thread::sleep(Duration::from_micros(200));
            self.frame();
        }
        self.frame();
    }
}

fn frames(c: &mut Criterion) {
    let mut w = Window::new();
    for step in [Step::Results, Step::Points, Step::Model, Step::Data] {
        w.app.show_step(step);
        w.frame();
        w.frame();
        c.bench_function(&format!("frame/{}", step.label()), |b| {
            b.iter(|| black_box(w.frame()))
        });
    }
}

fn frames_while_tuning(c: &mut Criterion) {
    let mut w = Window::new();
    w.app.show_step(Step::Model);
    w.frame();
    c.bench_function("frame/Model while auto-tuning", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                if !w.app.is_busy() {
                    w.app.start_auto_tune();
                    w.frame();
                }
                let t = Instant::now();
                black_box(w.frame());
                total += t.elapsed();
            }
            total
        })
    });
    w.settle();
}

fn retrain(c: &mut Criterion) {
    let mut w = Window::new();
    w.app.show_step(Step::Results);
    let (spread, goal) = w.app.shown_spread_goal();
    let base = fogcal::session::ModelSettings {
        spread: Setting::Given(spread),
        goal: Setting::Given(goal),
        ..w.app.model_settings()
    };
    let mut flip = false;
    c.bench_function("retrain_after_release", |b| {
        b.iter(|| {
            flip = !flip;
            let mut s = base;
            s.spread = Setting::Given(if flip { spread * 2.0 } else { spread });
            w.app.set_model_settings(s, true);
            w.frame();
            while w.app.trained().is_none_or(|t| t.settings != s) {
                std::thread::sleep(Duration::from_micros(100));
                w.frame();
            }
            black_box(w.app.neurons())
        })
    });
}

criterion_group!(benches, frames, frames_while_tuning, retrain);
criterion_main!(benches);
