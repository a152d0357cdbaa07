//! The map of the learned Δω over (u, T): the model sampled on a grid, drawn as one
//! texture (built once per model), with the calibration points on top and a colour
//! scale beside it.

use egui::{Color32, ColorImage, RichText, TextureHandle, TextureOptions, Ui};
use egui_plot::{PlotImage, PlotPoint, PlotPoints, Points};

use super::figure::{Figure, KeyEntry, Mark, PlotRegistry};
use crate::app::results::points::{DeltaMap, ResultPoints};
use crate::app::theme::marker;
use crate::points::SetRole;

/// The largest |Δω̂| on the map, deg/s (the colour scale runs over ±this).
pub fn scale_dps(map: &DeltaMap) -> f64 {
    map.values_dps
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        .max(1e-9)
}

/// Diverging colour for `v` in `[-scale, scale]`: blue (negative), white, red (positive).
pub fn diverging(v: f64, scale: f64) -> Color32 {
    let t = (v / scale).clamp(-1.0, 1.0) as f32;
    let (r, g, b) = if t < 0.0 {
        let a = -t;
        (1.0 - 0.85 * a, 1.0 - 0.6 * a, 1.0)
    } else {
        (1.0, 1.0 - 0.75 * t, 1.0 - 0.85 * t)
    };
    Color32::from_rgb((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8)
}

/// The map as a texture: one pixel per grid cell, the highest temperature on top.
pub fn texture(ctx: &egui::Context, map: &DeltaMap) -> TextureHandle {
    let scale = scale_dps(map);
    let mut pixels = Vec::with_capacity(map.cols * map.rows);
    for r in (0..map.rows).rev() {
        for c in 0..map.cols {
            pixels.push(diverging(map.values_dps[r * map.cols + c], scale));
        }
    }
    let image = ColorImage::new([map.cols, map.rows], pixels);
    ctx.load_texture("delta_map", image, TextureOptions::LINEAR)
}

/// Draw the map with the points and the colour scale.
pub fn delta_map_ui(
    ui: &mut Ui,
    reg: &mut PlotRegistry,
    map: &DeltaMap,
    tex: &TextureHandle,
    r: &ResultPoints,
    height: f32,
) {
    let scale = scale_dps(map);
    ui.horizontal(|ui| {
        ui.label("Δω_est [deg/s]:");
        for k in -4..=4 {
            let v = scale * k as f64 / 4.0;
            let text = RichText::new(format!(" {v:+.1} "))
                .background_color(diverging(v, scale))
                .color(Color32::BLACK);
            ui.label(text.monospace());
        }
    });
    let (w, h) = (map.du_v * map.cols as f64, map.dt_c * map.rows as f64);
    let centre = PlotPoint::new(map.u0_v + w / 2.0, map.t0_c + h / 2.0);
    // Dark marks read on every colour of the light map.
    let mark_colour = |set| match set {
        SetRole::Modelling => Color32::from_gray(25),
        SetRole::Verification => Color32::from_rgb(110, 40, 130),
    };
    let key = [SetRole::Modelling, SetRole::Verification]
        .into_iter()
        .map(|s| KeyEntry::new(s.as_str(), mark_colour(s), Mark::Dot))
        .collect();
    Figure {
        id: "delta_map",
        title: "Learned rate error Δω_est over (u, T), with the points",
        x: "u [V]",
        y: "T [°C]",
        height,
        key,
        ..Figure::default()
    }
    .show(ui, reg, |p| {
        p.add(PlotImage::new(
            "learned Δω_est",
            tex.id(),
            centre,
            [w as f32, h as f32],
        ));
        for set in [SetRole::Modelling, SetRole::Verification] {
            let pts: Vec<[f64; 2]> = r
                .points
                .iter()
                .filter(|q| q.set == set)
                .map(|q| [q.voltage_v, q.temp_c])
                .collect();
            p.points(
                Points::new(set.as_str(), PlotPoints::from(pts))
                    .color(mark_colour(set))
                    .shape(marker(set))
                    .radius(3.0)
                    .filled(true),
            );
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_colour_scale_is_white_at_zero_and_saturates_at_the_ends() {
        assert_eq!(diverging(0.0, 10.0), Color32::WHITE);
        assert_eq!(diverging(20.0, 10.0), diverging(10.0, 10.0));
        assert!(diverging(-10.0, 10.0).b() > diverging(-10.0, 10.0).r());
    }
}
