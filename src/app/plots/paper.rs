//! The paper's figures (Zhang et al., Sensors 2015, Figs. 6–12), drawn from the
//! [`ResultPoints`] of the current model: one curve per chamber temperature, coloured
//! on the cold→hot ramp, with units on every axis and the key beside the plot. The
//! rate axis of the error figures may be symmetric-log, so that the verification
//! run's small rates (±1…±20 deg/s beside ±280) do not pile up at zero.

use egui::Ui;
use egui_plot::{Line, MarkerShape, PlotPoints, PlotUi, Points};

use super::figure::{Figure, KeyEntry, Mark, PlotRegistry, Scale};
use crate::app::results::points::{PointResult, ResultPoints};
use crate::app::theme::{Palette, temperature_colour};
use crate::points::SetRole;

/// A per-temperature curve: what to plot for a point, or skip it.
type Coord = fn(&PointResult) -> Option<[f64; 2]>;

/// The key of the per-temperature curves: one entry per temperature group of `set`
/// that has a point to plot.
fn temperature_key(
    r: &ResultPoints,
    set: Option<SetRole>,
    coord: Coord,
    mark: Mark,
) -> Vec<KeyEntry> {
    let (lo, hi) = r.temp_range_c();
    r.temps_c
        .iter()
        .enumerate()
        .filter(|&(g, _)| r.curve(set, g).iter().any(|p| coord(p).is_some()))
        .map(|(_, &t)| KeyEntry::new(format!("{t:.1} °C"), temperature_colour(t, lo, hi), mark))
        .collect()
}

/// Draw one curve per temperature group of `set` (both sets when `None`), the x value
/// through `x_scale`.
fn per_temperature(
    plot_ui: &mut PlotUi<'_>,
    r: &ResultPoints,
    set: Option<SetRole>,
    coord: Coord,
    lines: bool,
    x_scale: Scale,
) {
    let (lo, hi) = r.temp_range_c();
    for (g, &t) in r.temps_c.iter().enumerate() {
        let pts: Vec<[f64; 2]> = r
            .curve(set, g)
            .iter()
            .filter_map(coord)
            .map(|[x, y]| [x_scale.to_plot(x), y])
            .collect();
        if pts.is_empty() {
            continue;
        }
        let colour = temperature_colour(t, lo, hi);
        let name = format!("{t:.1} °C");
        if lines {
            plot_ui.line(
                Line::new(name.clone(), PlotPoints::from(pts.clone()))
                    .color(colour)
                    .width(1.0),
            );
        }
        plot_ui.points(
            Points::new(name, PlotPoints::from(pts))
                .color(colour)
                .radius(3.0)
                .shape(MarkerShape::Circle)
                .filled(true),
        );
    }
}

/// Figs. 6 and 7: gyro output u against ω and against Δω at one temperature group.
pub fn output_at_temperature(
    ui: &mut Ui,
    reg: &mut PlotRegistry,
    r: &ResultPoints,
    group: usize,
    height: f32,
) {
    let palette = Palette::of(ui.ctx());
    let title6 = format!(
        "Fig. 6 — output u against rate ω at {:.1} °C",
        r.temps_c.get(group).copied().unwrap_or(f64::NAN)
    );
    let title7 = format!(
        "Fig. 7 — output u against rate error Δω at {:.1} °C",
        r.temps_c.get(group).copied().unwrap_or(f64::NAN)
    );
    let curve = r.curve(None, group);
    let series = |f: fn(&PointResult) -> [f64; 2], set: SetRole| -> Vec<[f64; 2]> {
        curve.iter().filter(|p| p.set == set).map(f).collect()
    };
    let sets_key = |line: bool| {
        let mut key: Vec<KeyEntry> = [SetRole::Modelling, SetRole::Verification]
            .into_iter()
            .map(|s| KeyEntry::new(s.as_str(), palette.set(s), Mark::Dot))
            .collect();
        if line {
            key.push(KeyEntry::new("u(ω)", palette.weak, Mark::Line));
        }
        key
    };
    Figure {
        id: "fig6",
        title: &title6,
        x: "ω [deg/s]",
        y: "u [V]",
        height,
        key: sets_key(true),
        ..Figure::default()
    }
    .show(ui, reg, |p| {
        for set in [SetRole::Modelling, SetRole::Verification] {
            p.points(
                Points::new(
                    set.as_str(),
                    PlotPoints::from(series(|q| [q.rate_dps, q.voltage_v], set)),
                )
                .color(palette.set(set))
                .radius(3.0),
            );
        }
        let line: Vec<[f64; 2]> = curve.iter().map(|q| [q.rate_dps, q.voltage_v]).collect();
        p.line(
            Line::new("u(ω)", PlotPoints::from(line))
                .color(palette.weak)
                .width(1.0),
        );
    });
    Figure {
        id: "fig7",
        title: &title7,
        x: "Δω [deg/s]",
        y: "u [V]",
        height,
        key: sets_key(false),
        ..Figure::default()
    }
    .show(ui, reg, |p| {
        for set in [SetRole::Modelling, SetRole::Verification] {
            p.points(
                Points::new(
                    set.as_str(),
                    PlotPoints::from(series(|q| [q.delta_dps(), q.voltage_v], set)),
                )
                .color(palette.set(set))
                .radius(3.0),
            );
        }
    });
}

/// Figs. 8 and 9: Δω against ω per temperature, for one set.
pub fn error_per_temperature(
    ui: &mut Ui,
    reg: &mut PlotRegistry,
    r: &ResultPoints,
    set: SetRole,
    (height, rate_scale): (f32, Scale),
) {
    let (id, title) = match set {
        SetRole::Modelling => (
            "fig8",
            "Fig. 8 — rate error Δω of the modelling set, per temperature",
        ),
        SetRole::Verification => (
            "fig9",
            "Fig. 9 — rate error Δω of the verification set, per temperature",
        ),
    };
    let coord: Coord = |q| Some([q.rate_dps, q.delta_dps()]);
    Figure {
        id,
        title,
        x: "ω [deg/s]",
        y: "Δω [deg/s]",
        height,
        key: temperature_key(r, Some(set), coord, Mark::Line),
        x_scale: rate_scale,
        ..Figure::default()
    }
    .show(ui, reg, |p| {
        per_temperature(p, r, Some(set), coord, true, rate_scale)
    });
}

/// The rate residual ω − ω̂ per temperature on one set: the fitting error on the
/// modelling set (Fig. 10) or the residual after compensation on the verification set
/// (Fig. 12).
fn residual_figure(
    ui: &mut Ui,
    reg: &mut PlotRegistry,
    r: &ResultPoints,
    (height, rate_scale): (f32, Scale),
    (id, title): (&'static str, &'static str),
    set: SetRole,
) {
    let coord: Coord = |q| Some([q.rate_dps, q.residual_dps()?]);
    Figure {
        id,
        title,
        x: "ω [deg/s]",
        y: "ω − ω_est [deg/s]",
        height,
        key: temperature_key(r, Some(set), coord, Mark::Line),
        x_scale: rate_scale,
        ..Figure::default()
    }
    .show(ui, reg, |p| {
        per_temperature(p, r, Some(set), coord, true, rate_scale)
    });
}

/// Fig. 10: fitting error of the model on the modelling set, Δω − Δω̂ = ω − ω̂.
pub fn fitting_error(ui: &mut Ui, reg: &mut PlotRegistry, r: &ResultPoints, size: (f32, Scale)) {
    let fig = (
        "fig10",
        "Fig. 10 — fitting error on the modelling set (ω − ω_est)",
    );
    residual_figure(ui, reg, r, size, fig, SetRole::Modelling);
}

/// Fig. 11: estimated against actual Δω at the verification points, with the ideal line.
pub fn estimated_vs_actual(ui: &mut Ui, reg: &mut PlotRegistry, r: &ResultPoints, height: f32) {
    let palette = Palette::of(ui.ctx());
    let coord: Coord = |q| Some([q.delta_dps(), q.delta_est_dps()?]);
    let mut key = vec![KeyEntry::new("ideal Δω_est = Δω", palette.weak, Mark::Line)];
    key.extend(temperature_key(
        r,
        Some(SetRole::Verification),
        coord,
        Mark::Dot,
    ));
    Figure {
        id: "fig11",
        title: "Fig. 11 — estimated against actual Δω, verification set",
        x: "actual Δω [deg/s]",
        y: "estimated Δω_est [deg/s]",
        height,
        key,
        ..Figure::default()
    }
    .show(ui, reg, |p| {
        let (lo, hi) = r
            .points
            .iter()
            .map(PointResult::delta_dps)
            .fold((f64::MAX, f64::MIN), |(a, b), d| (a.min(d), b.max(d)));
        if lo <= hi {
            p.line(
                Line::new(
                    "ideal Δω_est = Δω",
                    PlotPoints::from(vec![[lo, lo], [hi, hi]]),
                )
                .color(palette.weak)
                .width(1.0),
            );
        }
        per_temperature(
            p,
            r,
            Some(SetRole::Verification),
            coord,
            false,
            Scale::Linear,
        );
    });
}

/// Fig. 12: residual after compensation, ω − ω̂, per temperature, verification set.
pub fn residual_after(ui: &mut Ui, reg: &mut PlotRegistry, r: &ResultPoints, size: (f32, Scale)) {
    let fig = (
        "fig12",
        "Fig. 12 — residual after compensation (ω − ω_est), verification set",
    );
    residual_figure(ui, reg, r, size, fig, SetRole::Verification);
}
