//! The raw turntable log over time — measured rate, gyro output u and temperature —
//! with the detected plateaus shaded (the part averaged into each point). Long logs are
//! drawn as a min/max envelope of what is visible.

use egui::Ui;
use egui_plot::{Line, PlotPoints, PlotUi, Span};

use super::decimate::{EnvelopeCache, envelope};
use super::figure::{Figure, PlotRegistry};
use crate::app::session::ImportedRun;
use crate::app::theme::Palette;
use crate::import::TurntableSample;
use crate::session::RunPoints;

/// One trace: plot id, title, y label with unit, the sample's value, colour.
type Trace = (
    &'static str,
    &'static str,
    &'static str,
    SampleValue,
    egui::Color32,
);

/// Which value of a sample a trace shows.
type SampleValue = fn(&TurntableSample) -> f64;

/// Draw the three stacked, x-linked plots of a run's log.
pub fn raw_log_ui(
    ui: &mut Ui,
    registry: &mut PlotRegistry,
    run: &ImportedRun,
    points: Option<&RunPoints>,
    x_bounds: Option<(f64, f64)>,
    height: f32,
    cache: &mut EnvelopeCache,
) {
    let palette = Palette::of(ui.ctx());
    let times = &run.times_s;
    let traces: [Trace; 3] = [
        (
            "raw_rate",
            "Measured table rate",
            "ω [deg/s]",
            |s| s.rate_dps,
            palette.rate_trace,
        ),
        (
            "raw_u",
            "Gyro output",
            "u [V]",
            |s| s.voltage_v,
            palette.voltage_trace,
        ),
        (
            "raw_t",
            "Temperature",
            "T [°C]",
            |s| s.temp_c,
            palette.model,
        ),
    ];
    for (id, title, y, value, colour) in traces {
        Figure {
            id,
            title,
            x: "time [s]",
            y,
            height,
            link_x: Some("raw_log"),
            x_bounds,
            ..Figure::default()
        }
        .show(ui, registry, |plot_ui| {
            shade_plateaus(plot_ui, points, palette);
            let (lo, hi, pixels) = visible_range(plot_ui, times);
            let key = (
                times.as_ptr() as usize,
                times.len(),
                id,
                lo.to_bits(),
                hi.to_bits(),
                pixels,
            );
            let segments = cache.get(key, || {
                envelope(times, |i| value(&run.samples[i]), lo, hi, pixels)
            });
            for segment in segments {
                plot_ui.line(
                    Line::new(title, PlotPoints::from(segment.clone()))
                        .color(colour)
                        .width(1.2),
                );
            }
        });
    }
}

/// The plot's current x range (the whole log before the plot has one) and its width
/// in pixels: one envelope bucket per pixel.
fn visible_range(plot_ui: &PlotUi<'_>, times: &[f64]) -> (f64, f64, usize) {
    let (t0, t1) = (
        times.first().copied().unwrap_or(0.0),
        times.last().copied().unwrap_or(1.0),
    );
    let b = plot_ui.plot_bounds();
    let (mut lo, mut hi) = (b.min()[0], b.max()[0]);
    if !(lo.is_finite() && hi.is_finite()) || hi <= t0 || lo >= t1 || hi - lo <= 0.0 {
        (lo, hi) = (t0, t1);
    }
    let pixels = plot_ui.response().rect.width().max(100.0) as usize;
    (lo, hi, pixels)
}

/// Shade the averaged part of every plateau.
fn shade_plateaus(plot_ui: &mut PlotUi<'_>, points: Option<&RunPoints>, palette: Palette) {
    let Some(rp) = points else {
        return;
    };
    for p in &rp.points {
        let fill = if p.temp_stable {
            palette.plateau
        } else {
            palette.warning.gamma_multiply(0.3)
        };
        plot_ui.add(
            Span::new("", p.t_start_s..=p.t_end_s)
                .fill(fill)
                .border_width(0.0),
        );
    }
}
