//! The Split step: strategy (separate runs, every k-th, held-out temperatures, seeded
//! random) with its parameters, the counts per set, and the points coloured by set.

use egui::{RichText, Ui};
use egui_plot::{PlotPoints, Points};

use crate::app::command::Command;
use crate::app::plots::figure::{Figure, KeyEntry, Mark};
use crate::app::theme::{Palette, marker};
use crate::app::workbench::WorkbenchApp;
use crate::calib::SplitStrategy;
use crate::points::SetRole;

impl WorkbenchApp {
    /// Side panel of the Split step.
    pub(crate) fn split_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        let mut s = self.session.settings().split.clone();
        ui.label(RichText::new("Which points train, which verify").strong());
        let kind = |st: &SplitStrategy| std::mem::discriminant(st);
        let choices = [
            (
                SplitStrategy::SeparateRuns,
                "Separate verification run",
                "The paper's scheme: the modelling run trains, the separately acquired verification run (other rates) tests",
            ),
            (
                SplitStrategy::EveryKth { k: 5, offset: 2 },
                "Every k-th point",
                "Point i verifies when i mod k = offset",
            ),
            (
                SplitStrategy::HoldOutTemperatures {
                    temps_c: vec![0.0],
                    tol_c: 2.0,
                },
                "Hold out temperatures",
                "Points at the listed temperatures verify: tests interpolation between temperatures",
            ),
            (
                SplitStrategy::Random {
                    fraction: 0.2,
                    seed: 2015,
                },
                "Seeded random fraction",
                "A reproducible random fraction verifies (ChaCha8 with the seed)",
            ),
        ];
        for (example, label, hint) in choices {
            let selected = kind(&s.strategy) == kind(&example);
            if ui.radio(selected, label).on_hover_text(hint).clicked() && !selected {
                s.strategy = example;
            }
        }
        ui.add_space(4.0);
        match &mut s.strategy {
            SplitStrategy::SeparateRuns => {}
            SplitStrategy::EveryKth { k, offset } => {
                ui.add(egui::Slider::new(k, 2..=20).text("k"))
                    .on_hover_text("One point in k verifies");
                let max = k.saturating_sub(1);
                *offset = (*offset).min(max);
                ui.add(egui::Slider::new(offset, 0..=max).text("offset"))
                    .on_hover_text("Which point of each period verifies, from 0");
            }
            SplitStrategy::HoldOutTemperatures { temps_c, tol_c } => {
                let key = ui.make_persistent_id("holdout_text");
                let mut text = ui
                    .data_mut(|d| d.get_temp::<String>(key))
                    .unwrap_or_else(|| {
                        temps_c
                            .iter()
                            .map(|t| t.to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    });
                ui.horizontal(|ui| {
                    let label = ui.label("temperatures [°C]");
                    if ui
                        .text_edit_singleline(&mut text)
                        .labelled_by(label.id)
                        .on_hover_text("Comma-separated chamber temperatures to hold out, °C")
                        .changed()
                    {
                        let parsed: Result<Vec<f64>, _> = text
                            .split(',')
                            .map(|t| t.trim())
                            .filter(|t| !t.is_empty())
                            .map(str::parse)
                            .collect();
                        if let Ok(v) = parsed {
                            *temps_c = v;
                        }
                    }
                });
                ui.data_mut(|d| d.insert_temp(key, text));
                ui.add(
                    egui::Slider::new(tol_c, 0.1..=10.0)
                        .text("tolerance")
                        .suffix(" °C"),
                )
                .on_hover_text("A point within this of a listed temperature is held out, °C");
            }
            SplitStrategy::Random { fraction, seed } => {
                ui.add(egui::Slider::new(fraction, 0.05..=0.95).text("fraction verifying"))
                    .on_hover_text("Share of the points that verify");
                ui.horizontal(|ui| {
                    ui.label("seed");
                    ui.add(egui::DragValue::new(seed)).on_hover_text(
                        "Seed of the random generator: the same seed gives the same split",
                    );
                });
            }
        }
        if !matches!(s.strategy, SplitStrategy::SeparateRuns) {
            ui.checkbox(&mut s.pool_both_runs, "Split the verification run's points too")
                .on_hover_text("Off: only the modelling run's points are split. On: both runs' points are pooled first");
        }
        if s != self.session.settings().split {
            self.push(Command::SetSplit(s));
        }
        ui.separator();
        match self.session.split_result() {
            Some(Ok(sets)) => {
                ui.label(
                    RichText::new(format!("{} modelling points", sets.split.modelling.len()))
                        .color(palette.modelling),
                );
                ui.label(
                    RichText::new(format!(
                        "{} verification points",
                        sets.split.verification.len()
                    ))
                    .color(palette.verification),
                );
            }
            Some(Err(e)) => {
                ui.label(RichText::new(e).color(palette.error));
            }
            None => {
                ui.label(RichText::new("No points yet (see Data and Points)").color(palette.weak));
            }
        }
    }

    /// Central view of the Split step: rate against temperature and Δω against rate,
    /// coloured by set.
    pub(crate) fn split_view_ui(&mut self, ui: &mut Ui) {
        let palette = Palette::of(ui.ctx());
        let sets = match self.session.split_result() {
            Some(Ok(sets)) => sets,
            Some(Err(e)) => {
                ui.label(RichText::new(e).color(palette.error).size(16.0));
                return;
            }
            None => return,
        };
        let nominal = self.session.nominal();
        let height = (ui.available_height() / 2.0 - 40.0).max(150.0);
        let key: Vec<KeyEntry> = [SetRole::Modelling, SetRole::Verification]
            .into_iter()
            .map(|role| KeyEntry::new(role.as_str(), palette.set(role), Mark::Dot))
            .collect();
        let series =
            |role: SetRole, f: &dyn Fn(&crate::points::CalibrationPoint) -> Option<[f64; 2]>| {
                sets.points
                    .iter()
                    .filter(|p| p.set == Some(role))
                    .filter_map(f)
                    .collect::<Vec<_>>()
            };
        Figure {
            id: "split_rate_temp",
            title: "Points by set",
            x: "ω [deg/s]",
            y: "T [°C]",
            height,
            key: key.clone(),
            ..Figure::default()
        }
        .show(ui, &mut self.plots, |plot_ui| {
            for role in [SetRole::Modelling, SetRole::Verification] {
                let pts = series(role, &|p| Some([p.rate_dps, p.temperature_c]));
                plot_ui.points(
                    Points::new(role.as_str(), PlotPoints::from(pts))
                        .color(palette.set(role))
                        .radius(3.5)
                        .shape(marker(role)),
                );
            }
        });
        let Some(nominal) = nominal else {
            return;
        };
        Figure {
            id: "split_delta",
            title: "Δω of the nominal calibration, by set",
            x: "ω [deg/s]",
            y: "Δω [deg/s]",
            height,
            key,
            ..Figure::default()
        }
        .show(ui, &mut self.plots, |plot_ui| {
            for role in [SetRole::Modelling, SetRole::Verification] {
                let pts = series(role, &|p| Some([p.rate_dps, nominal.delta_omega_dps(p)]));
                plot_ui.points(
                    Points::new(role.as_str(), PlotPoints::from(pts))
                        .color(palette.set(role))
                        .radius(3.5)
                        .shape(marker(role)),
                );
            }
        });
    }
}
