//! A [`Scene`] as a standalone SVG document or as an `<svg>` element to inline in
//! HTML: plain shapes, system fonts, no external references.

use std::fmt::Write as _;

use super::layout::{Anchor, Scene, Shape};
use super::{Chart, Marker, layout};

/// Escape text for XML character data and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Two decimals are a hundredth of a pixel: enough, and half the size of full floats.
fn n(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// The `<svg>` element of `scene`: sized by its `viewBox` so that CSS can scale it,
/// with the title as its accessible name.
pub fn element(scene: &Scene) -> String {
    let mut o = String::with_capacity(64 * scene.shapes.len() + 256);
    let _ = write!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {h}" width="{w}" height="{h}" role="img" aria-label="{t}" font-family="DejaVu Sans, Verdana, Arial, sans-serif">"#,
        w = n(scene.width),
        h = n(scene.height),
        t = escape(&scene.title)
    );
    let _ = write!(o, "<title>{}</title>", escape(&scene.title));
    for s in &scene.shapes {
        shape(&mut o, s);
    }
    o.push_str("</svg>");
    o
}

/// A standalone SVG file of `chart` at `width` × `height` px.
pub fn document(chart: &Chart, width: f64, height: f64) -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str(&element(&layout(chart, width, height)));
    out.push('\n');
    out
}

fn shape(o: &mut String, s: &Shape) {
    match s {
        Shape::Line {
            points,
            colour,
            width,
            dashed,
        } => {
            let pts: Vec<String> = points
                .iter()
                .map(|p| format!("{},{}", n(p[0]), n(p[1])))
                .collect();
            let dash = if *dashed {
                format!(
                    r#" stroke-dasharray="{} {}""#,
                    n(4.0 * width),
                    n(3.0 * width)
                )
            } else {
                String::new()
            };
            let _ = write!(
                o,
                r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{}" stroke-linejoin="round"{dash}/>"#,
                pts.join(" "),
                colour.hex(),
                n(*width)
            );
        }
        Shape::Marker {
            at,
            marker,
            radius,
            colour,
        } => {
            let (x, y, r) = (at[0], at[1], *radius);
            let c = colour.hex();
            let _ = match marker {
                Marker::Circle => write!(
                    o,
                    r#"<circle cx="{}" cy="{}" r="{}" fill="{c}"/>"#,
                    n(x),
                    n(y),
                    n(r)
                ),
                Marker::Square => write!(
                    o,
                    r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{c}"/>"#,
                    n(x - 0.85 * r),
                    n(y - 0.85 * r),
                    n(1.7 * r),
                    n(1.7 * r)
                ),
                Marker::Triangle | Marker::Diamond => {
                    let pts: Vec<String> = marker_polygon(*marker, [x, y], r)
                        .iter()
                        .map(|p| format!("{},{}", n(p[0]), n(p[1])))
                        .collect();
                    write!(o, r#"<polygon points="{}" fill="{c}"/>"#, pts.join(" "))
                }
            };
        }
        Shape::Rect { xywh, fill, stroke } => {
            let fill = fill.map_or("none".to_owned(), |c| c.hex());
            let stroke = stroke.map_or(String::new(), |(c, w)| {
                format!(r#" stroke="{}" stroke-width="{}""#, c.hex(), n(w))
            });
            let _ = write!(
                o,
                r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{fill}"{stroke}/>"#,
                n(xywh[0]),
                n(xywh[1]),
                n(xywh[2]),
                n(xywh[3])
            );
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
            let anchor = match anchor {
                Anchor::Start => "start",
                Anchor::Middle => "middle",
                Anchor::End => "end",
            };
            let weight = if *bold { r#" font-weight="bold""# } else { "" };
            let rotate = if *vertical {
                format!(r#" transform="rotate(-90 {} {})""#, n(at[0]), n(at[1]))
            } else {
                String::new()
            };
            let _ = write!(
                o,
                r#"<text x="{}" y="{}" font-size="{}" text-anchor="{anchor}" fill="{}"{weight}{rotate}>{}</text>"#,
                n(at[0]),
                n(at[1]),
                n(*size),
                colour.hex(),
                escape(text)
            );
        }
    }
}

/// The vertices of a triangle (point up) or diamond marker of half-size `r` at `c`.
pub fn marker_polygon(marker: Marker, c: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    let [x, y] = c;
    match marker {
        Marker::Triangle => vec![
            [x, y - 1.15 * r],
            [x + r, y + 0.65 * r],
            [x - r, y + 0.65 * r],
        ],
        Marker::Diamond => vec![[x, y - 1.2 * r], [x + r, y], [x, y + 1.2 * r], [x - r, y]],
        Marker::Circle | Marker::Square => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::{Rgb, Series};

    #[test]
    fn an_svg_names_no_external_resource_and_escapes_its_text() {
        let chart = Chart {
            id: "x".into(),
            title: "a < b & c".into(),
            x_label: "ω [deg/s]".into(),
            y_label: "Δω [deg/s]".into(),
            series: vec![Series::points(
                "pts",
                Rgb(1, 2, 3),
                Marker::Triangle,
                vec![[1.0, 2.0], [3.0, -4.0]],
            )],
            zero_line: true,
            ..Chart::default()
        };
        let svg = document(&chart, 600.0, 300.0);
        assert!(svg.contains("a &lt; b &amp; c"));
        assert!(!svg.contains("href"), "no links or external images");
        assert_eq!(
            svg.matches("<polygon").count(),
            2 + 1,
            "two points and the legend's"
        );
        assert!(svg.contains("Δω [deg/s]"));
    }
}
