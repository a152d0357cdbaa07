//! Colours and spacing of the workbench, in one place: light and dark themes, a colour
//! per set (modelling, verification) and a colour ramp over the chamber temperatures.

use egui::{Color32, Theme};
use serde::{Deserialize, Serialize};

use crate::points::SetRole;

/// The user's theme choice, persisted with the settings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ThemeChoice {
    /// Follow the desktop's preference.
    #[default]
    System,
    /// Dark text on a light background.
    Light,
    /// Light text on a dark background.
    Dark,
}

impl ThemeChoice {
    /// Label shown in the theme menu.
    pub fn label(self) -> &'static str {
        match self {
            Self::System => "System",
            Self::Light => "Light",
            Self::Dark => "Dark",
        }
    }

    /// Every choice, in menu order.
    pub const ALL: [Self; 3] = [Self::System, Self::Light, Self::Dark];

    /// Apply the choice to the context (egui keeps both styles; this picks one).
    pub fn apply(self, ctx: &egui::Context) {
        ctx.set_theme(match self {
            Self::System => egui::ThemePreference::System,
            Self::Light => egui::ThemePreference::Light,
            Self::Dark => egui::ThemePreference::Dark,
        });
    }
}

/// One-time style set-up: spacing and text sizes readable on a lab PC's monitor.
pub fn install(ctx: &egui::Context) {
    ctx.all_styles_mut(|style| {
        style.spacing.item_spacing = egui::vec2(8.0, 6.0);
        style.spacing.button_padding = egui::vec2(8.0, 3.0);
        style.spacing.slider_width = 180.0;
        style.spacing.interact_size.y = 22.0;
    });
}

/// Padding around a panel's content, points.
pub const PANEL_MARGIN: f32 = 8.0;
/// Width of the workflow side panel, points.
pub const SIDE_PANEL_WIDTH: f32 = 360.0;
/// Height of one plot in a grid of figures, points.
pub const PLOT_HEIGHT: f32 = 300.0;

/// The palette for the current theme.
#[derive(Clone, Copy, Debug)]
pub struct Palette {
    /// Modelling set (training data).
    pub modelling: Color32,
    /// Verification set (held-back data).
    pub verification: Color32,
    /// Model prediction / fitted curve.
    pub model: Color32,
    /// The polynomial baseline.
    pub polynomial: Color32,
    /// The direct-ω (rate-target) model.
    pub rate_model: Color32,
    /// Shading of a detected plateau on the raw log.
    pub plateau: Color32,
    /// Measured rate trace.
    pub rate_trace: Color32,
    /// Gyro output voltage trace.
    pub voltage_trace: Color32,
    /// Error text and marks.
    pub error: Color32,
    /// Warnings (unsettled temperature, extrapolation).
    pub warning: Color32,
    /// Success / "up to date".
    pub ok: Color32,
    /// Muted secondary text.
    pub weak: Color32,
}

impl Palette {
    /// The palette that reads well on the given theme's background.
    pub fn for_theme(theme: Theme) -> Self {
        match theme {
            Theme::Dark => Self {
                modelling: Color32::from_rgb(100, 170, 255),
                verification: Color32::from_rgb(255, 160, 60),
                model: Color32::from_rgb(120, 220, 140),
                polynomial: Color32::from_rgb(210, 130, 230),
                rate_model: Color32::from_rgb(240, 200, 80),
                plateau: Color32::from_rgba_unmultiplied(120, 220, 140, 80),
                rate_trace: Color32::from_rgb(100, 170, 255),
                voltage_trace: Color32::from_rgb(255, 160, 60),
                error: Color32::from_rgb(255, 110, 100),
                warning: Color32::from_rgb(240, 200, 80),
                ok: Color32::from_rgb(120, 220, 140),
                weak: Color32::from_gray(150),
            },
            Theme::Light => Self {
                modelling: Color32::from_rgb(20, 90, 200),
                verification: Color32::from_rgb(210, 100, 0),
                model: Color32::from_rgb(20, 140, 60),
                polynomial: Color32::from_rgb(150, 50, 170),
                rate_model: Color32::from_rgb(160, 120, 0),
                plateau: Color32::from_rgba_unmultiplied(20, 140, 60, 70),
                rate_trace: Color32::from_rgb(20, 90, 200),
                voltage_trace: Color32::from_rgb(210, 100, 0),
                error: Color32::from_rgb(190, 30, 30),
                warning: Color32::from_rgb(160, 110, 0),
                ok: Color32::from_rgb(20, 130, 50),
                weak: Color32::from_gray(100),
            },
        }
    }

    /// The palette of the context's current theme.
    pub fn of(ctx: &egui::Context) -> Self {
        Self::for_theme(ctx.theme())
    }

    /// The colour of a set.
    pub fn set(&self, role: SetRole) -> Color32 {
        match role {
            SetRole::Modelling => self.modelling,
            SetRole::Verification => self.verification,
        }
    }
}

/// Marker per set, so the sets differ in shape as well as colour.
pub fn marker(role: SetRole) -> egui_plot::MarkerShape {
    match role {
        SetRole::Modelling => egui_plot::MarkerShape::Circle,
        SetRole::Verification => egui_plot::MarkerShape::Diamond,
    }
}

/// A colour for a temperature, on a cold-blue → hot-red ramp over `[lo_c, hi_c]` °C
/// (the chamber's range in the session). Each colour keeps enough contrast on both
/// the light and the dark background.
pub fn temperature_colour(temp_c: f64, lo_c: f64, hi_c: f64) -> Color32 {
    let crate::figure::Rgb(r, g, b) = crate::figure::colour::temperature(temp_c, lo_c, hi_c);
    Color32::from_rgb(r, g, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// WCAG relative luminance of an sRGB colour.
    fn luminance(c: Color32) -> f64 {
        let lin = |v: u8| {
            let v = v as f64 / 255.0;
            if v <= 0.04045 {
                v / 12.92
            } else {
                ((v + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * lin(c.r()) + 0.7152 * lin(c.g()) + 0.0722 * lin(c.b())
    }

    /// `fill` (premultiplied) painted over the opaque `bg`.
    fn over(fill: Color32, bg: Color32) -> Color32 {
        let a = fill.a() as f64 / 255.0;
        let mix = |f: u8, b: u8| (f as f64 + b as f64 * (1.0 - a)).round() as u8;
        Color32::from_rgb(
            mix(fill.r(), bg.r()),
            mix(fill.g(), bg.g()),
            mix(fill.b(), bg.b()),
        )
    }

    #[test]
    fn the_plateau_shading_stands_out_from_the_plot_background_in_both_themes() {
        for (theme, visuals) in [
            (Theme::Dark, egui::Visuals::dark()),
            (Theme::Light, egui::Visuals::light()),
        ] {
            let bg = visuals.extreme_bg_color;
            let shaded = over(Palette::for_theme(theme).plateau, bg);
            let (a, b) = (luminance(shaded), luminance(bg));
            let contrast = (a.max(b) + 0.05) / (a.min(b) + 0.05);
            assert!(contrast >= 1.35, "{theme:?}: contrast {contrast:.2}");
        }
    }

    #[test]
    fn the_temperature_ramp_runs_from_blue_to_red() {
        let cold = temperature_colour(-30.0, -30.0, 50.0);
        let hot = temperature_colour(50.0, -30.0, 50.0);
        assert!(cold.b() > cold.r());
        assert!(hot.r() > hot.b());
        assert_eq!(temperature_colour(-99.0, -30.0, 50.0), cold);
    }
}
