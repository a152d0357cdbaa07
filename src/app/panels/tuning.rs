//! The Model step's auto-tune chart: the last spread/goal search, verification and
//! cross-validated RMS against spread, one curve per goal, the chosen point marked, and
//! its caption. A search on other sets (another import, other plateaus or split) is
//! not shown as if it described the current ones.

use egui::{RichText, Ui};
use egui_plot::{Line, PlotPoints};

use crate::app::plots::figure::{Figure, KeyEntry, Mark, Scale};
use crate::app::theme::{Palette, temperature_colour};
use crate::app::workbench::WorkbenchApp;

impl WorkbenchApp {
    /// The last auto-tune: verification and cross-validated RMS against spread, one
    /// curve per goal, the chosen point marked.
    pub(crate) fn tuning_view_ui(&mut self, ui: &mut Ui, height: f32) {
        let palette = Palette::of(ui.ctx());
        let Some(r) = self
            .model
            .tuning
            .as_ref()
            .filter(|_| self.tuning_is_current())
        else {
            let text = if self.model.tuning.is_some() {
                "Auto-tune has not run on these sets yet: the last search was on other data \
                 (another import, other plateaus or another split). Auto-tune searches again."
            } else {
                "Auto-tune has not run on these sets yet."
            };
            ui.label(RichText::new(text).color(palette.weak));
            return;
        };
        let best = *r.best_cell();
        let (lo, hi) = (
            r.goals.last().copied().unwrap_or(1.0),
            r.goals.first().copied().unwrap_or(1.0),
        );
        let colour = |goal: f64| temperature_colour(goal.log10(), lo.log10(), hi.log10());
        let mut key: Vec<KeyEntry> = r
            .goals
            .iter()
            .map(|&g| KeyEntry::new(format!("verification, goal {g:.1e}"), colour(g), Mark::Line))
            .collect();
        key.push(KeyEntry::new(
            format!("cross-validation, goal {:.1e}", best.goal),
            palette.weak,
            Mark::Dashed,
        ));
        key.push(KeyEntry::new(
            format!("chosen: spread {:.3}, goal {:.1e}", best.spread, best.goal),
            palette.warning,
            Mark::Dot,
        ));
        Figure {
            id: "tuning",
            title: "Auto-tune: RMS error against spread, per goal",
            x: "spread",
            y: "RMS [deg/s]",
            height,
            key,
            x_scale: Scale::Log10,
            y_scale: Scale::Log10,
            ..Figure::default()
        }
        .show(ui, &mut self.plots, |p| {
            for (g, &goal) in r.goals.iter().enumerate() {
                let pts: Vec<[f64; 2]> = r
                    .curve(g)
                    .filter_map(|c| Some([c.spread.log10(), c.verification_rms?.log10()]))
                    .collect();
                p.line(
                    Line::new(
                        format!("verification, goal {goal:.1e}"),
                        PlotPoints::from(pts),
                    )
                    .color(colour(goal)),
                );
            }
            let cv: Vec<[f64; 2]> = r
                .cells
                .iter()
                .filter(|c| c.goal == best.goal && c.regularization == best.regularization)
                .map(|c| [c.spread.log10(), c.cv_rms.log10()])
                .collect();
            p.line(
                Line::new(
                    format!("cross-validation, goal {:.1e}", best.goal),
                    PlotPoints::from(cv),
                )
                .color(palette.weak)
                .style(egui_plot::LineStyle::dashed_dense()),
            );
            p.points(
                egui_plot::Points::new(
                    format!("chosen: spread {:.3}, goal {:.1e}", best.spread, best.goal),
                    PlotPoints::from(vec![[best.spread.log10(), best.cv_rms.log10()]]),
                )
                .color(palette.warning)
                .radius(6.0)
                .shape(egui_plot::MarkerShape::Asterisk),
            );
        });
        ui.label(format!(
            "Chosen by cross-validation on the modelling set: spread {:.4}, goal {:.2e} (deg/s)², {} neurons, CV RMS {:.4} deg/s{}",
            best.spread,
            best.goal,
            best.neurons,
            best.cv_rms,
            best.verification_rms.map(|v| format!(", verification RMS {v:.4} deg/s")).unwrap_or_default()
        ));
        ui.add(
            egui::Label::new(RichText::new(format!("Search: {}", r.summary())).color(palette.weak))
                .wrap(),
        );
        for w in r.warnings() {
            ui.add(
                egui::Label::new(RichText::new(format!("Warning: {w}")).color(palette.warning))
                    .wrap(),
            );
        }
    }
}
