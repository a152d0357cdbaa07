//! The before/after table (max, min, RMS of the rate error, % reduction) for the
//! modelling and verification sets, models side by side; and the scale-factor figures
//! of the modelling run (per temperature, and their temperature coefficients).

use egui::{RichText, Ui};

use crate::app::results::table::{ModelKind, SetFigures};
use crate::app::results::train::Trained;
use crate::app::theme::Palette;
use crate::calib::{ErrorStats, ScaleFactorReport};

/// The table of both sets.
pub fn results_table_ui(ui: &mut Ui, t: &Trained, palette: Palette) {
    ui.label(RichText::new("Rate error before and after compensation [deg/s]").strong())
        .on_hover_text("Max, min and RMS of the rate error (the paper's section 4.6); in brackets the reduction from before compensation, %");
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

/// One set: rows before + one per model, columns max / min / RMS.
fn set_grid(ui: &mut Ui, id: &str, set: &SetFigures, palette: Palette) {
    egui::Grid::new(("results", id))
        .striped(true)
        .num_columns(4)
        .spacing([14.0, 4.0])
        .show(ui, |ui| {
            for h in ["", "max", "min", "RMS"] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            ui.label("before")
                .on_hover_text("Δω = ω − ω_c of the nominal calibration (paper Eq. 3)");
            stats_cells(ui, &set.before, None, palette);
            ui.end_row();
            for kind in ModelKind::ALL {
                if let Some(a) = set.of(kind) {
                    ui.label(kind.label()).on_hover_text(kind.hint());
                    let r = a.reduction;
                    stats_cells(
                        ui,
                        &a.stats,
                        Some([r.max_pct, r.min_pct, r.rms_pct]),
                        palette,
                    );
                    ui.end_row();
                }
            }
        });
}

/// Three cells: max, min, RMS, each with its reduction.
fn stats_cells(ui: &mut Ui, s: &ErrorStats, reduction: Option<[f64; 3]>, palette: Palette) {
    for (k, v) in [s.max_dps, s.min_dps, s.rms_dps].into_iter().enumerate() {
        let text = match reduction {
            Some(r) => format!("{v:.4} ({:.1}%)", r[k]),
            None => format!("{v:.3}"),
        };
        let colour = match reduction {
            Some(r) if r[k] < 0.0 => palette.error,
            _ => ui.visuals().text_color(),
        };
        ui.label(RichText::new(text).monospace().color(colour));
    }
}

/// Scale-factor figures of the modelling run (IEEE 952 terms).
pub fn scale_factor_ui(ui: &mut Ui, report: &Option<Result<ScaleFactorReport, String>>) {
    let palette = Palette::of(ui.ctx());
    ui.label(RichText::new("Scale factor of the modelling run").strong())
        .on_hover_text(
            "Least-squares straight line u = b + K·ω per temperature (IEEE Std 952 terms)",
        );
    let report = match report {
        Some(Ok(r)) => r,
        Some(Err(e)) => {
            ui.label(RichText::new(e).color(palette.error));
            return;
        }
        None => return,
    };
    egui::Grid::new("scale_factor")
        .striped(true)
        .num_columns(5)
        .spacing([12.0, 3.0])
        .show(ui, |ui| {
            for (h, hint) in [
                ("T [°C]", "Mean temperature of the group, °C"),
                ("K [mV/(deg/s)]", "Least-squares scale factor, mV per deg/s"),
                (
                    "bias [deg/s]",
                    "Zero-rate output of the fitted line as an input rate b/K, deg/s",
                ),
                (
                    "nonlin. [ppm]",
                    "Max |residual| of the straight line over the full-scale output span, ppm",
                ),
                (
                    "asym. [ppm]",
                    "(K₊ − K₋)/K: scale factors of positive and negative rates, ppm",
                ),
            ] {
                ui.label(RichText::new(h).strong()).on_hover_text(hint);
            }
            ui.end_row();
            for s in &report.per_temperature {
                ui.label(format!("{:.1}", s.temp_c));
                ui.label(
                    RichText::new(format!("{:.4}", s.scale_factor_v_per_dps * 1e3)).monospace(),
                );
                ui.label(RichText::new(format!("{:+.3}", s.bias_dps)).monospace());
                ui.label(RichText::new(format!("{:.0}", s.nonlinearity_ppm)).monospace());
                ui.label(
                    RichText::new(s.asymmetry_ppm.map_or("—".into(), |a| format!("{a:+.0}")))
                        .monospace(),
                );
                ui.end_row();
            }
        });
    if let Some(c) = &report.coefficients {
        ui.label(format!(
                "Temperature coefficients: bias {:+.4} (deg/s)/°C, scale factor {:+.1} ppm/°C",
                c.bias_dps_per_c, c.scale_factor_ppm_per_c
            ))
            .on_hover_text("Slopes of straight lines fitted to the per-temperature bias and scale factor against temperature");
    }
}
