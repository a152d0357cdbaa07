//! Lay a [`Chart`] out at a size: the plot area, the axes and their ticks, grid, heat
//! map, series, a legend to the right of the plot (never over the data) and a colour
//! scale for a heat map. The result is a [`Scene`] of plain shapes in pixels that the
//! SVG writer and the rasteriser draw alike.
//!
//! Text widths are estimated from the character count (0.58 em per character, about
//! the mean advance of DejaVu Sans and wider than most sans fonts), so a label laid out
//! here fits with either backend.

use super::axis::Axis;
use super::colour::{GRID, INK, REFERENCE, diverging};
use super::{Chart, Marker, Rgb};

/// Horizontal alignment of a text at its anchor point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The text starts at the point.
    Start,
    /// The text is centred on the point.
    Middle,
    /// The text ends at the point.
    End,
}

/// A primitive of a laid-out figure, in pixels, y down.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A polyline.
    Line {
        /// Vertices.
        points: Vec<[f64; 2]>,
        /// Stroke colour.
        colour: Rgb,
        /// Stroke width, px.
        width: f64,
        /// Dashed.
        dashed: bool,
    },
    /// A filled marker centred at `at`.
    Marker {
        /// Centre.
        at: [f64; 2],
        /// Shape.
        marker: Marker,
        /// Half its size, px.
        radius: f64,
        /// Fill colour.
        colour: Rgb,
    },
    /// An axis-aligned rectangle.
    Rect {
        /// Left, top, width, height, px.
        xywh: [f64; 4],
        /// Fill colour.
        fill: Option<Rgb>,
        /// Stroke colour and width, px.
        stroke: Option<(Rgb, f64)>,
    },
    /// A line of text; `at` is on its baseline.
    Text {
        /// Anchor point.
        at: [f64; 2],
        /// The text.
        text: String,
        /// Font size (em), px.
        size: f64,
        /// Alignment at the anchor.
        anchor: Anchor,
        /// Colour.
        colour: Rgb,
        /// Bold.
        bold: bool,
        /// Rotated 90° counter-clockwise (reads bottom to top) about `at`.
        vertical: bool,
    },
}

/// A laid-out figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Width, px.
    pub width: f64,
    /// Height, px.
    pub height: f64,
    /// The chart's title (for the SVG's accessible name).
    pub title: String,
    /// Shapes in drawing order.
    pub shapes: Vec<Shape>,
}

/// Estimated width of `text` at font size `size`, px.
pub fn text_width(text: &str, size: f64) -> f64 {
    0.58 * size * text.chars().count() as f64
}

/// One legend line: a name, and how its series are drawn.
struct Entry {
    name: String,
    colour: Rgb,
    line: Option<bool>,
    marker: Option<Marker>,
}

fn legend_entries(chart: &Chart) -> Vec<Entry> {
    let mut out: Vec<Entry> = Vec::new();
    for s in &chart.series {
        if s.name.is_empty() {
            continue;
        }
        if let Some(e) = out.iter_mut().find(|e| e.name == s.name) {
            e.line = e.line.or(s.line.then_some(s.dashed));
            e.marker = e.marker.or(s.marker);
            continue;
        }
        out.push(Entry {
            name: s.name.clone(),
            colour: s.colour,
            line: s.line.then_some(s.dashed),
            marker: s.marker,
        });
    }
    out
}

/// The value range of the drawn data in axis units (log10 where the axis is log).
fn data_range(chart: &Chart) -> Option<([f64; 2], [f64; 2])> {
    let tx = |v: f64| axis_value(v, chart.log_x);
    let ty = |v: f64| axis_value(v, chart.log_y);
    let mut xs = [f64::INFINITY, f64::NEG_INFINITY];
    let mut ys = xs;
    let mut add = |x: Option<f64>, y: Option<f64>| {
        if let (Some(x), Some(y)) = (x, y) {
            xs = [xs[0].min(x), xs[1].max(x)];
            ys = [ys[0].min(y), ys[1].max(y)];
        }
    };
    for s in &chart.series {
        for p in &s.points {
            add(tx(p[0]), ty(p[1]));
        }
    }
    if let Some(h) = &chart.heatmap {
        add(tx(h.x0), ty(h.y0));
        add(
            tx(h.x0 + h.dx * h.cols as f64),
            ty(h.y0 + h.dy * h.rows as f64),
        );
    }
    (xs[0] <= xs[1]).then_some((xs, ys))
}

/// A data value in axis units, `None` when it cannot be drawn.
fn axis_value(v: f64, log: bool) -> Option<f64> {
    let a = if log { v.log10() } else { v };
    (a.is_finite()).then_some(a)
}

/// Lay `chart` out at `width` × `height` px.
pub fn layout(chart: &Chart, width: f64, height: f64) -> Scene {
    let font = (width / 60.0).clamp(9.0, 40.0);
    let mut shapes = vec![Shape::Rect {
        xywh: [0.0, 0.0, width, height],
        fill: Some(Rgb(255, 255, 255)),
        stroke: None,
    }];
    let title_size =
        (1.1 * font).min((width - font) / (0.58 * chart.title.chars().count().max(1) as f64));
    let top = if chart.title.is_empty() {
        0.8 * font
    } else {
        2.0 * title_size + 0.2 * font
    };
    let tick = 0.85 * font;
    let bottom = tick * 1.5 + font * 1.9;
    let ((xr, yr), has_data) = match data_range(chart) {
        Some(r) => (r, true),
        None => (([0.0, 1.0], [0.0, 1.0]), false),
    };
    let plot_h = (height - top - bottom).max(4.0 * font);
    let y_axis = if chart.log_y {
        Axis::log(10f64.powf(yr[0]), 10f64.powf(yr[1]))
    } else {
        Axis::linear(
            yr[0],
            yr[1],
            ((plot_h / (2.6 * font)) as usize).clamp(2, 10),
        )
    };
    let y_label_w = y_axis
        .ticks
        .iter()
        .map(|t| text_width(&t.label, tick))
        .fold(0.0, f64::max);
    let left = 0.4 * font + 1.3 * font + 0.5 * font + y_label_w + 0.4 * font;

    let entries = legend_entries(chart);
    let line_h = 1.35 * font;
    let title_rows = usize::from(chart.legend_title.is_some());
    let per_col = ((plot_h / line_h) as usize)
        .saturating_sub(title_rows)
        .max(1);
    let cols = entries.len().div_ceil(per_col).max(1);
    let sample_w = 2.2 * font;
    let name_w = entries
        .iter()
        .map(|e| text_width(&e.name, font))
        .fold(0.0, f64::max);
    let col_w = sample_w + 0.4 * font + name_w + 0.8 * font;
    let mut right = 0.8 * font;
    let legend_w = if entries.is_empty() {
        0.0
    } else {
        let title_w = chart
            .legend_title
            .as_ref()
            .map_or(0.0, |t| text_width(t, font));
        (col_w * cols as f64).max(title_w + 0.8 * font)
    };
    let bar_w = if chart.heatmap.is_some() {
        6.5 * font
    } else {
        0.0
    };
    right += legend_w.max(bar_w);
    let (x0, x1) = (left, (width - right).max(left + 4.0 * font));
    let (y0, y1) = (top, top + plot_h);
    let plot_w = x1 - x0;
    let x_axis = if chart.log_x {
        Axis::log(10f64.powf(xr[0]), 10f64.powf(xr[1]))
    } else {
        Axis::linear(
            xr[0],
            xr[1],
            ((plot_w / (6.5 * font)) as usize).clamp(2, 10),
        )
    };
    let px = |x: f64| x0 + x_axis.fraction(x) * plot_w;
    let py = |y: f64| y1 - y_axis.fraction(y) * plot_h;

    // Grid.
    for t in &x_axis.ticks {
        shapes.push(line(
            vec![[px(t.at), y0], [px(t.at), y1]],
            GRID,
            0.08 * font,
        ));
    }
    for t in &y_axis.ticks {
        shapes.push(line(
            vec![[x0, py(t.at)], [x1, py(t.at)]],
            GRID,
            0.08 * font,
        ));
    }
    // Heat map cells.
    if let Some(h) = &chart.heatmap {
        for r in 0..h.rows {
            for c in 0..h.cols {
                let Some(v) = h.values.get(r * h.cols + c) else {
                    continue;
                };
                let xa = axis_value(h.x0 + h.dx * c as f64, chart.log_x);
                let xb = axis_value(h.x0 + h.dx * (c + 1) as f64, chart.log_x);
                let ya = axis_value(h.y0 + h.dy * r as f64, chart.log_y);
                let yb = axis_value(h.y0 + h.dy * (r + 1) as f64, chart.log_y);
                if let (Some(xa), Some(xb), Some(ya), Some(yb)) = (xa, xb, ya, yb) {
                    let (l, rr) = (px(xa).min(px(xb)), px(xa).max(px(xb)));
                    let (t, b) = (py(ya).min(py(yb)), py(ya).max(py(yb)));
                    // A hair of overlap, so no seam shows between cells.
                    shapes.push(Shape::Rect {
                        xywh: [l, t, rr - l + 0.35, b - t + 0.35],
                        fill: Some(diverging(*v, h.scale)),
                        stroke: None,
                    });
                }
            }
        }
    }
    if chart.zero_line && !chart.log_y && y_axis.lo < 0.0 && y_axis.hi > 0.0 {
        shapes.push(line(
            vec![[x0, py(0.0)], [x1, py(0.0)]],
            REFERENCE,
            0.09 * font,
        ));
    }
    // Series: lines first, then markers, in order.
    let lw = 0.11 * font;
    let radius = 0.27 * font;
    for s in &chart.series {
        if !s.line {
            continue;
        }
        let mut run: Vec<[f64; 2]> = Vec::new();
        for p in &s.points {
            match (axis_value(p[0], chart.log_x), axis_value(p[1], chart.log_y)) {
                (Some(x), Some(y)) => run.push([px(x), py(y)]),
                _ => flush(&mut run, &mut shapes, s.colour, lw, s.dashed),
            }
        }
        flush(&mut run, &mut shapes, s.colour, lw, s.dashed);
    }
    for s in &chart.series {
        let Some(marker) = s.marker else { continue };
        let radius = if s.emphasis { 1.8 * radius } else { radius };
        for p in &s.points {
            if let (Some(x), Some(y)) =
                (axis_value(p[0], chart.log_x), axis_value(p[1], chart.log_y))
            {
                shapes.push(Shape::Marker {
                    at: [px(x), py(y)],
                    marker,
                    radius,
                    colour: s.colour,
                });
            }
        }
    }
    if !has_data {
        shapes.push(text(
            [(x0 + x1) / 2.0, (y0 + y1) / 2.0],
            "no data",
            font,
            Anchor::Middle,
        ));
    }
    // Frame, ticks, tick labels.
    shapes.push(Shape::Rect {
        xywh: [x0, y0, plot_w, plot_h],
        fill: None,
        stroke: Some((INK, 0.09 * font)),
    });
    let tl = 0.35 * font;
    for t in &x_axis.ticks {
        let x = px(t.at);
        shapes.push(line(vec![[x, y1], [x, y1 + tl]], INK, 0.08 * font));
        shapes.push(text(
            [x, y1 + tl + tick * 1.05],
            &t.label,
            tick,
            Anchor::Middle,
        ));
    }
    for t in &y_axis.ticks {
        let y = py(t.at);
        shapes.push(line(vec![[x0 - tl, y], [x0, y]], INK, 0.08 * font));
        shapes.push(text(
            [x0 - tl - 0.2 * font, y + 0.35 * tick],
            &t.label,
            tick,
            Anchor::End,
        ));
    }
    // Axis labels and title.
    shapes.push(text(
        [(x0 + x1) / 2.0, height - 0.55 * font],
        &chart.x_label,
        font,
        Anchor::Middle,
    ));
    shapes.push(Shape::Text {
        at: [0.4 * font + 0.95 * font, (y0 + y1) / 2.0],
        text: chart.y_label.clone(),
        size: font,
        anchor: Anchor::Middle,
        colour: INK,
        bold: false,
        vertical: true,
    });
    if !chart.title.is_empty() {
        shapes.push(Shape::Text {
            at: [0.5 * font, 1.3 * title_size],
            text: chart.title.clone(),
            size: title_size,
            anchor: Anchor::Start,
            colour: INK,
            bold: true,
            vertical: false,
        });
    }
    // Legend, right of the plot.
    let lx = x1 + 0.8 * font;
    let mut ly = y0 + 0.9 * font;
    if !entries.is_empty() {
        if let Some(t) = &chart.legend_title {
            shapes.push(Shape::Text {
                at: [lx, ly],
                text: t.clone(),
                size: font,
                anchor: Anchor::Start,
                colour: INK,
                bold: true,
                vertical: false,
            });
            ly += line_h;
        }
        for (i, e) in entries.iter().enumerate() {
            let (col, row) = (i / per_col, i % per_col);
            let ex = lx + col as f64 * col_w;
            let ey = ly + row as f64 * line_h;
            let mid = ey - 0.33 * font;
            if let Some(dashed) = e.line {
                shapes.push(Shape::Line {
                    points: vec![[ex, mid], [ex + sample_w, mid]],
                    colour: e.colour,
                    width: lw,
                    dashed,
                });
            }
            if let Some(marker) = e.marker {
                shapes.push(Shape::Marker {
                    at: [ex + sample_w / 2.0, mid],
                    marker,
                    radius,
                    colour: e.colour,
                });
            }
            shapes.push(text(
                [ex + sample_w + 0.4 * font, ey],
                &e.name,
                font,
                Anchor::Start,
            ));
        }
        let rows = entries.len().min(per_col);
        ly += rows as f64 * line_h + 0.6 * font;
    }
    if let Some(h) = &chart.heatmap {
        colour_bar(&mut shapes, h, [lx, ly], [x1, y1], font);
    }
    Scene {
        width,
        height,
        title: chart.title.clone(),
        shapes,
    }
}

/// The heat map's colour scale: a vertical bar from −scale (bottom) to +scale, five
/// labels, and the map's label above it; placed at `at`, not below the plot's bottom.
fn colour_bar(
    shapes: &mut Vec<Shape>,
    h: &super::Heatmap,
    at: [f64; 2],
    plot_end: [f64; 2],
    font: f64,
) {
    let [x, mut y] = at;
    let tick = 0.85 * font;
    for (i, part) in wrap(&h.label, 12).iter().enumerate() {
        shapes.push(Shape::Text {
            at: [x, y + i as f64 * 1.2 * font],
            text: part.clone(),
            size: tick,
            anchor: Anchor::Start,
            colour: INK,
            bold: false,
            vertical: false,
        });
    }
    y += wrap(&h.label, 12).len() as f64 * 1.2 * font - 0.4 * font;
    let bar_h = (plot_end[1] - y).max(4.0 * font);
    let steps = 32;
    let w = 1.1 * font;
    for k in 0..steps {
        let f = (k as f64 + 0.5) / steps as f64;
        let v = h.scale * (1.0 - 2.0 * f);
        shapes.push(Shape::Rect {
            xywh: [
                x,
                y + bar_h * k as f64 / steps as f64,
                w,
                bar_h / steps as f64 + 0.35,
            ],
            fill: Some(diverging(v, h.scale)),
            stroke: None,
        });
    }
    shapes.push(Shape::Rect {
        xywh: [x, y, w, bar_h],
        fill: None,
        stroke: Some((INK, 0.08 * font)),
    });
    let digits = if h.scale >= 10.0 {
        0
    } else if h.scale >= 1.0 {
        1
    } else {
        3
    };
    for k in 0..=4 {
        let f = k as f64 / 4.0;
        let v = h.scale * (1.0 - 2.0 * f);
        shapes.push(text(
            [x + w + 0.3 * font, y + bar_h * f + 0.35 * tick],
            &super::axis::format_tick(v, digits),
            tick,
            Anchor::Start,
        ));
    }
}

/// Split a label into lines of at most about `n` characters, at spaces.
fn wrap(s: &str, n: usize) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for word in s.split(' ') {
        match out.last_mut() {
            Some(last) if last.chars().count() + 1 + word.chars().count() <= n => {
                last.push(' ');
                last.push_str(word);
            }
            _ => out.push(word.to_owned()),
        }
    }
    out
}

fn line(points: Vec<[f64; 2]>, colour: Rgb, width: f64) -> Shape {
    Shape::Line {
        points,
        colour,
        width,
        dashed: false,
    }
}

fn text(at: [f64; 2], s: &str, size: f64, anchor: Anchor) -> Shape {
    Shape::Text {
        at,
        text: s.to_owned(),
        size,
        anchor,
        colour: INK,
        bold: false,
        vertical: false,
    }
}

fn flush(run: &mut Vec<[f64; 2]>, shapes: &mut Vec<Shape>, colour: Rgb, width: f64, dashed: bool) {
    if run.len() >= 2 {
        shapes.push(Shape::Line {
            points: std::mem::take(run),
            colour,
            width,
            dashed,
        });
    } else {
        run.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::Series;

    fn chart() -> Chart {
        Chart {
            id: "t".into(),
            title: "a title".into(),
            x_label: "x [s]".into(),
            y_label: "y [V]".into(),
            series: vec![Series::lines_and_points(
                "one",
                Rgb(200, 0, 0),
                vec![[0.0, 0.0], [10.0, 5.0]],
            )],
            ..Chart::default()
        }
    }

    #[test]
    fn data_and_legend_are_drawn_inside_the_figure_and_the_legend_right_of_the_plot() {
        let scene = layout(&chart(), 720.0, 400.0);
        let frame = scene
            .shapes
            .iter()
            .find_map(|s| match s {
                Shape::Rect {
                    xywh, fill: None, ..
                } => Some(*xywh),
                _ => None,
            })
            .unwrap();
        let plot_right = frame[0] + frame[2];
        for s in &scene.shapes {
            if let Shape::Marker { at, .. } = s {
                assert!(at[0] >= 0.0 && at[0] <= 720.0 && at[1] >= 0.0 && at[1] <= 400.0);
            }
            if let Shape::Text { text, at, .. } = s
                && text == "one"
            {
                assert!(
                    at[0] > plot_right,
                    "legend at {at:?}, plot ends at {plot_right}"
                );
            }
        }
        // The first value (0, 0) is drawn 3 % of the span in from the lower left corner.
        let first = scene
            .shapes
            .iter()
            .find_map(|s| match s {
                Shape::Marker { at, .. } => Some(*at),
                _ => None,
            })
            .unwrap();
        let f = 0.03 / 1.06;
        assert!((first[0] - (frame[0] + f * frame[2])).abs() < 1e-9);
        assert!((first[1] - (frame[1] + (1.0 - f) * frame[3])).abs() < 1e-9);
    }
}
