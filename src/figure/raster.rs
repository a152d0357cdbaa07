//! A [`Scene`] rasterised off-screen (tiny-skia, anti-aliased) and encoded as PNG, at
//! any size: nothing is taken from the screen. Text is drawn from glyph outlines
//! (ab_glyph) of the fonts given, the first that has a glyph for a character winning.

use ab_glyph::{Font, FontRef, GlyphId, OutlineCurve};
use tiny_skia::{
    FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, Rect, Stroke, StrokeDash, Transform,
};

use super::layout::{Anchor, Scene, Shape};
use super::svg::marker_polygon;
use super::{Chart, Marker, Rgb, layout};

/// Why a figure could not be rasterised.
#[derive(Debug, thiserror::Error)]
pub enum RasterError {
    /// The size is zero or too large for one image.
    #[error("image size {width} × {height} px: expected 16 to 10000 px on each side")]
    Size {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
    },
    /// No usable font was given.
    #[error("no font could be read for the figure's text")]
    NoFont,
    /// PNG encoding failed.
    #[error("encoding the PNG: {0}")]
    Encode(#[from] png::EncodingError),
}

/// Lay `chart` out at `width` × `height` px and encode it as an 8-bit RGBA PNG;
/// `fonts` are TrueType/OpenType files, tried in order for each character.
pub fn png(
    chart: &Chart,
    width: u32,
    height: u32,
    fonts: &[&[u8]],
) -> Result<Vec<u8>, RasterError> {
    let pixmap = render(
        &layout(chart, f64::from(width), f64::from(height)),
        width,
        height,
        fonts,
    )?;
    encode(&pixmap)
}

/// Rasterise `scene` into a `width` × `height` pixmap (the scene is scaled to fit).
pub fn render(
    scene: &Scene,
    width: u32,
    height: u32,
    fonts: &[&[u8]],
) -> Result<Pixmap, RasterError> {
    if !(16..=10_000).contains(&width) || !(16..=10_000).contains(&height) {
        return Err(RasterError::Size { width, height });
    }
    let fonts: Vec<FontRef<'_>> = fonts
        .iter()
        .filter_map(|f| FontRef::try_from_slice(f).ok())
        .collect();
    if fonts.is_empty() {
        return Err(RasterError::NoFont);
    }
    let mut pixmap = Pixmap::new(width, height).ok_or(RasterError::Size { width, height })?;
    pixmap.fill(tiny_skia::Color::WHITE);
    let base = Transform::from_scale(
        width as f32 / scene.width as f32,
        height as f32 / scene.height as f32,
    );
    for s in &scene.shapes {
        draw(&mut pixmap, s, base, &fonts);
    }
    Ok(pixmap)
}

/// PNG bytes of a pixmap drawn on an opaque background (so premultiplied alpha is the
/// straight alpha).
pub fn encode(pixmap: &Pixmap) -> Result<Vec<u8>, RasterError> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, pixmap.width(), pixmap.height());
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header()?;
    writer.write_image_data(pixmap.data())?;
    writer.finish()?;
    Ok(out)
}

fn paint(c: Rgb) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(c.0, c.1, c.2, 255);
    p.anti_alias = true;
    p
}

fn draw(pixmap: &mut Pixmap, s: &Shape, t: Transform, fonts: &[FontRef<'_>]) {
    match s {
        Shape::Line {
            points,
            colour,
            width,
            dashed,
        } => {
            let mut pb = PathBuilder::new();
            for (i, p) in points.iter().enumerate() {
                if i == 0 {
                    pb.move_to(p[0] as f32, p[1] as f32);
                } else {
                    pb.line_to(p[0] as f32, p[1] as f32);
                }
            }
            let Some(path) = pb.finish() else { return };
            let w = *width as f32;
            let stroke = Stroke {
                width: w,
                line_join: LineJoin::Round,
                line_cap: LineCap::Butt,
                dash: if *dashed {
                    StrokeDash::new(vec![4.0 * w, 3.0 * w], 0.0)
                } else {
                    None
                },
                ..Stroke::default()
            };
            pixmap.stroke_path(&path, &paint(*colour), &stroke, t, None);
        }
        Shape::Marker {
            at,
            marker,
            radius,
            colour,
        } => {
            let (x, y, r) = (at[0] as f32, at[1] as f32, *radius as f32);
            let path = match marker {
                Marker::Circle => PathBuilder::from_circle(x, y, r),
                Marker::Square => Rect::from_xywh(x - 0.85 * r, y - 0.85 * r, 1.7 * r, 1.7 * r)
                    .map(PathBuilder::from_rect),
                Marker::Triangle | Marker::Diamond => {
                    polygon(&marker_polygon(*marker, *at, *radius))
                }
            };
            if let Some(path) = path {
                pixmap.fill_path(&path, &paint(*colour), FillRule::Winding, t, None);
            }
        }
        Shape::Rect { xywh, fill, stroke } => {
            let Some(rect) = Rect::from_xywh(
                xywh[0] as f32,
                xywh[1] as f32,
                xywh[2] as f32,
                xywh[3] as f32,
            ) else {
                return;
            };
            let path = PathBuilder::from_rect(rect);
            if let Some(c) = fill {
                pixmap.fill_path(&path, &paint(*c), FillRule::Winding, t, None);
            }
            if let Some((c, w)) = stroke {
                let stroke = Stroke {
                    width: *w as f32,
                    ..Stroke::default()
                };
                pixmap.stroke_path(&path, &paint(*c), &stroke, t, None);
            }
        }
        Shape::Text {
            at,
            text,
            size,
            anchor,
            colour,
            bold,
            vertical,
        } => {
            let Some(path) = text_path(text, *size as f32, fonts) else {
                return;
            };
            let w = path.1;
            let dx = match anchor {
                Anchor::Start => 0.0,
                Anchor::Middle => -w / 2.0,
                Anchor::End => -w,
            };
            let mut local = Transform::from_translate(at[0] as f32, at[1] as f32);
            if *vertical {
                local = local.pre_rotate(-90.0);
            }
            let local = local.pre_translate(dx, 0.0);
            pixmap.fill_path(
                &path.0,
                &paint(*colour),
                FillRule::Winding,
                t.pre_concat(local),
                None,
            );
            if *bold {
                // A faux bold: the outline stroked thinly as well as filled.
                let stroke = Stroke {
                    width: *size as f32 * 0.045,
                    ..Stroke::default()
                };
                pixmap.stroke_path(&path.0, &paint(*colour), &stroke, t.pre_concat(local), None);
            }
        }
    }
}

fn polygon(points: &[[f64; 2]]) -> Option<tiny_skia::Path> {
    let mut pb = PathBuilder::new();
    for (i, p) in points.iter().enumerate() {
        if i == 0 {
            pb.move_to(p[0] as f32, p[1] as f32);
        } else {
            pb.line_to(p[0] as f32, p[1] as f32);
        }
    }
    pb.close();
    pb.finish()
}

/// The outline of `text` at font size `size` px with its baseline at y = 0, starting
/// at x = 0, and its advance width.
fn text_path(text: &str, size: f32, fonts: &[FontRef<'_>]) -> Option<(tiny_skia::Path, f32)> {
    let mut pb = PathBuilder::new();
    let mut x = 0.0f32;
    let mut prev: Option<(usize, GlyphId)> = None;
    for c in text.chars() {
        let (fi, font, id) = fonts
            .iter()
            .enumerate()
            .map(|(i, f)| (i, f, f.glyph_id(c)))
            .find(|(_, _, id)| id.0 != 0)
            .unwrap_or((0, &fonts[0], fonts[0].glyph_id(c)));
        let em = font.units_per_em().unwrap_or(1000.0);
        let k = size / em;
        if let Some((pf, pid)) = prev
            && pf == fi
        {
            x += font.kern_unscaled(pid, id) * k;
        }
        if let Some(outline) = font.outline(id) {
            let map = |p: ab_glyph::Point| (x + p.x * k, -p.y * k);
            let mut last: Option<ab_glyph::Point> = None;
            for curve in &outline.curves {
                let (start, end) = match curve {
                    OutlineCurve::Line(a, b) => (*a, *b),
                    OutlineCurve::Quad(a, _, b) => (*a, *b),
                    OutlineCurve::Cubic(a, _, _, b) => (*a, *b),
                };
                if last != Some(start) {
                    if last.is_some() {
                        pb.close();
                    }
                    let (sx, sy) = map(start);
                    pb.move_to(sx, sy);
                }
                match curve {
                    OutlineCurve::Line(_, b) => {
                        let (bx, by) = map(*b);
                        pb.line_to(bx, by);
                    }
                    OutlineCurve::Quad(_, c, b) => {
                        let ((cx, cy), (bx, by)) = (map(*c), map(*b));
                        pb.quad_to(cx, cy, bx, by);
                    }
                    OutlineCurve::Cubic(_, c1, c2, b) => {
                        let ((ax, ay), (cx, cy), (bx, by)) = (map(*c1), map(*c2), map(*b));
                        pb.cubic_to(ax, ay, cx, cy, bx, by);
                    }
                }
                last = Some(end);
            }
            if last.is_some() {
                pb.close();
            }
        }
        x += font.h_advance_unscaled(id) * k;
        prev = Some((fi, id));
    }
    pb.finish().map(|p| (p, x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::Series;

    fn fonts() -> Vec<Vec<u8>> {
        egui::FontDefinitions::default()
            .font_data
            .values()
            .map(|d| (*d.font).as_ref().to_vec())
            .collect()
    }

    #[test]
    fn renders_the_laid_out_scene_at_the_size_asked_for() {
        let chart = Chart {
            id: "t".into(),
            title: "Δω against ω".into(),
            x_label: "ω [deg/s]".into(),
            y_label: "Δω [deg/s]".into(),
            series: vec![Series::points(
                "p",
                Rgb(255, 0, 0),
                Marker::Square,
                vec![[0.0, 0.0], [1.0, 1.0]],
            )],
            ..Chart::default()
        };
        let fonts = fonts();
        let refs: Vec<&[u8]> = fonts.iter().map(Vec::as_slice).collect();
        let scene = layout(&chart, 500.0, 300.0);
        let pixmap = render(&scene, 500, 300, &refs).unwrap();
        assert_eq!((pixmap.width(), pixmap.height()), (500, 300));
        // The first marker's centre is red.
        let at = scene
            .shapes
            .iter()
            .find_map(|s| match s {
                Shape::Marker { at, .. } => Some(*at),
                _ => None,
            })
            .unwrap();
        let px = pixmap.pixel(at[0] as u32, at[1] as u32).unwrap();
        assert_eq!((px.red(), px.green(), px.blue()), (255, 0, 0));
        // The title is drawn: dark pixels in its band.
        let dark = (0..500)
            .flat_map(|x| (0..20).map(move |y| (x, y)))
            .filter(|&(x, y)| pixmap.pixel(x, y).is_some_and(|p| p.red() < 100))
            .count();
        assert!(dark > 50, "{dark}");
        let bytes = png(&chart, 400, 200, &refs).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        assert!(matches!(
            png(&chart, 4, 200, &refs),
            Err(RasterError::Size { .. })
        ));
    }
}
