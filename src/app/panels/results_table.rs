//! The before/after table (max, min, RMS of the rate error, % reduction) for the
//! modelling and verification sets, models side by side; and the scale-factor figures
//! of the modelling run (per temperature, and their temperature coefficients).

use egui::{RichText, Ui};

use crate::app::results::table::{METHODS, SetFigures, method_hint, method_label};
use crate::app::results::train::Trained;
use crate::app::theme::Palette;
use egui_plot::{Line, PlotPoints, Points};

use crate::app::plots::figure::{Figure, PlotRegistry};
use crate::calib::{ErrorStats, ScaleFactorReport};

/// The table of both sets.
pub fn results_table_ui(ui: &mut Ui, t: &Trained, palette: Palette) {
    ui.label(RichText::new("Rate error before/after compensation [deg/s]").strong())
        .on_hover_text("Max, min and RMS of the rate error (the paper's section 4.6); under each model, its reduction from before compensation, %");
    for (name, set, colour) in [
        ("Modelling set", &t.table.modelling, palette.modelling),
        (
            "Verification set",
            &t.table.verification,
            palette.verification,
        ),
    ] {
        ui.add_space(4.0);
        ui.label(
            RichText::new(format!("{name} ({} points)", set.before.count))
                .color(colour)
                .strong(),
        );
        set_grid(ui, name, set, palette);
    }
}

/// The text and colour of a reduction: `98.2 %` when the error shrank, and a marked
/// `49.9 % worse` in the error colour when compensation made it larger (a reduction
/// of −49.9 %).
pub fn reduction_text(pct: f64, palette: Palette) -> (String, egui::Color32) {
    if pct < 0.0 {
        (format!("{:.1} % worse", -pct), palette.error)
    } else {
        (format!("{pct:.1} %"), palette.ok)
    }
}

/// Tooltip of a reduction cell.
const REDUCTION_HINT: &str = "Reduction from before compensation, 100·(|before| − |after|)/|before|; \
     negative (marked 'worse'): the error is larger after compensation than before";

/// One set: the row before, then per model a row of figures and a row of reductions;
/// columns max / min / RMS.
fn set_grid(ui: &mut Ui, id: &str, set: &SetFigures, palette: Palette) {
    ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Extend);
    egui::Grid::new(("results", id))
        .striped(true)
        .num_columns(4)
        .spacing([12.0, 3.0])
        .show(ui, |ui| {
            for h in ["", "max", "min", "RMS"] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            ui.label("before")
                .on_hover_text("Δω = ω − ω_c of the nominal calibration (paper Eq. 3)");
            stats_cells(ui, &set.before);
            ui.end_row();
            for kind in METHODS {
                if let Some(a) = set.of(kind) {
                    ui.label(method_label(kind))
                        .on_hover_text(method_hint(kind));
                    stats_cells(ui, &a.stats);
                    ui.end_row();
                    ui.label(RichText::new("  reduction").color(palette.weak))
                        .on_hover_text(REDUCTION_HINT);
                    let r = a.reduction;
                    for pct in [r.max_pct, r.min_pct, r.rms_pct] {
                        let (text, colour) = reduction_text(pct, palette);
                        let mut text = RichText::new(text).color(colour);
                        if pct < 0.0 {
                            text = text.strong();
                        }
                        ui.label(text).on_hover_text(REDUCTION_HINT);
                    }
                    ui.end_row();
                }
            }
        });
}

/// Three cells: max, min, RMS, deg/s.
fn stats_cells(ui: &mut Ui, s: &ErrorStats) {
    for v in [s.max_dps, s.min_dps, s.rms_dps] {
        ui.label(RichText::new(format!("{v:.4}")).monospace());
    }
}

/// Scale-factor figures of the modelling run (IEEE 952 terms): K and bias against
/// temperature, and the table per temperature.
pub fn scale_factor_ui(
    ui: &mut Ui,
    plots: &mut PlotRegistry,
    report: Option<&Result<ScaleFactorReport, String>>,
    height: f32,
) {
    let palette = Palette::of(ui.ctx());
    let report = match report {
        Some(Ok(r)) => r,
        Some(Err(e)) => {
            ui.label(RichText::new(e).color(palette.error));
            return;
        }
        None => return,
    };
    let per_t = &report.per_temperature;
    let k: Vec<[f64; 2]> = per_t
        .iter()
        .map(|s| [s.temp_c, s.scale_factor_v_per_dps * 1e3])
        .collect();
    let bias: Vec<[f64; 2]> = per_t.iter().map(|s| [s.temp_c, s.bias_dps]).collect();
    let plot_height = (height * 0.8).max(140.0);
    ui.columns(2, |cols| {
        Figure {
            id: "sf_k",
            title: "Scale factor K against temperature",
            x: "T [°C]",
            y: "K [mV/(deg/s)]",
            height: plot_height,
            ..Figure::default()
        }
        .show(&mut cols[0], plots, |p| {
            p.line(Line::new("K", PlotPoints::from(k.clone())).color(palette.modelling));
            p.points(
                Points::new("K", PlotPoints::from(k))
                    .color(palette.modelling)
                    .radius(3.0),
            );
        });
        Figure {
            id: "sf_bias",
            title: "Bias against temperature",
            x: "T [°C]",
            y: "bias b/K [deg/s]",
            height: plot_height,
            ..Figure::default()
        }
        .show(&mut cols[1], plots, |p| {
            p.line(Line::new("bias", PlotPoints::from(bias.clone())).color(palette.verification));
            p.points(
                Points::new("bias", PlotPoints::from(bias))
                    .color(palette.verification)
                    .radius(3.0),
            );
        });
    });
    ui.add_space(6.0);
    ui.label(RichText::new("Per temperature (least-squares line u = b + K·ω)").strong());
    egui::Grid::new("scale_factor")
        .striped(true)
        .num_columns(6)
        .spacing([18.0, 3.0])
        .show(ui, |ui| {
            for (h, hint) in [
                ("T [°C]", "Mean temperature of the group, °C"),
                ("K [mV/(deg/s)]", "Least-squares scale factor, mV per deg/s"),
                ("bias [mV]", "Zero-rate output b of the fitted line, mV"),
                ("bias [deg/s]", "The bias as an input rate b/K, deg/s"),
                (
                    "nonlinearity [ppm]",
                    "Max |residual| of the straight line over the full-scale output span, ppm",
                ),
                (
                    "asymmetry [ppm]",
                    "(K+ − K−)/K: scale factors fitted on positive and on negative rates, ppm",
                ),
            ] {
                ui.label(RichText::new(h).strong()).on_hover_text(hint);
            }
            ui.end_row();
            for s in per_t {
                ui.label(format!("{:.1}", s.temp_c));
                for text in [
                    format!("{:.4}", s.scale_factor_v_per_dps * 1e3),
                    format!("{:+.3}", s.bias_v * 1e3),
                    format!("{:+.3}", s.bias_dps),
                    format!("{:.0}", s.nonlinearity_ppm),
                    s.asymmetry_ppm.map_or("—".into(), |a| format!("{a:+.0}")),
                ] {
                    ui.label(RichText::new(text).monospace());
                }
                ui.end_row();
            }
        });
    if let Some(c) = &report.coefficients {
        ui.add_space(4.0);
        ui.label(format!(
            "Temperature coefficients: bias {:+.4} (deg/s)/°C ({:+.4} mV/°C), scale factor {:+.1} ppm/°C",
            c.bias_dps_per_c,
            c.bias_v_per_c * 1e3,
            c.scale_factor_ppm_per_c
        ))
        .on_hover_text("Slopes of straight lines fitted to the per-temperature bias and scale factor against temperature");
    }
    if !report.skipped_temps_c.is_empty() {
        ui.label(
            RichText::new(format!(
                "Not fitted (fewer than two rates): {:?} °C",
                report.skipped_temps_c
            ))
            .color(palette.warning),
        );
    }
}
