//! Figures as files: one description of a chart ([`Chart`]: series, axes with units,
//! legend, an optional heat map) laid out once ([`layout`] → [`Scene`]) and written
//! as SVG ([`svg`], for the printable report and the workbench's export) or, with the
//! `gui` feature, rasterised off-screen to PNG at any size ([`raster`]). The
//! calibration figures of the paper are built in [`paper`] from library data only, so
//! the report and the workbench draw the same figures from the same code.
//!
//! Coordinates: data units on the axes; the scene is in pixels (SVG user units) with
//! y pointing down.

pub mod axis;
pub mod colour;
pub mod data;
pub mod layout;
pub mod paper;
#[cfg(feature = "gui")]
pub mod raster;
pub mod svg;

pub use data::{Evaluated, EvaluatedPoint};
pub use layout::{Scene, Shape, layout};

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// `#rrggbb`, as SVG and CSS write it.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// The shape of a series' markers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// Filled circle.
    Circle,
    /// Filled square.
    Square,
    /// Filled triangle, point up.
    Triangle,
    /// Filled diamond.
    Diamond,
}

/// One named set of (x, y) values in data units.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend text.
    pub name: String,
    /// Line and marker colour.
    pub colour: Rgb,
    /// The values, in drawing order.
    pub points: Vec<[f64; 2]>,
    /// Join the values with a line.
    pub line: bool,
    /// Draw the line dashed (a reference line rather than data).
    pub dashed: bool,
    /// Mark every value.
    pub marker: Option<Marker>,
    /// Draw the markers larger (a chosen setting among the others).
    pub emphasis: bool,
}

impl Series {
    /// Values joined by a solid line and marked with circles.
    pub fn lines_and_points(name: impl Into<String>, colour: Rgb, points: Vec<[f64; 2]>) -> Self {
        Self {
            name: name.into(),
            colour,
            points,
            line: true,
            dashed: false,
            marker: Some(Marker::Circle),
            emphasis: false,
        }
    }

    /// Values marked only.
    pub fn points(
        name: impl Into<String>,
        colour: Rgb,
        marker: Marker,
        points: Vec<[f64; 2]>,
    ) -> Self {
        Self {
            name: name.into(),
            colour,
            points,
            line: false,
            dashed: false,
            marker: Some(marker),
            emphasis: false,
        }
    }

    /// A dashed reference line, unmarked.
    pub fn reference(name: impl Into<String>, colour: Rgb, points: Vec<[f64; 2]>) -> Self {
        Self {
            name: name.into(),
            colour,
            points,
            line: true,
            dashed: true,
            marker: None,
            emphasis: false,
        }
    }
}

/// Values on a regular grid, drawn as coloured cells under the series, with a colour
/// scale beside the plot (a diverging scale over ±`scale`).
#[derive(Clone, Debug, PartialEq)]
pub struct Heatmap {
    /// x of the grid's left edge, data units.
    pub x0: f64,
    /// Cell width, data units.
    pub dx: f64,
    /// y of the grid's bottom edge, data units.
    pub y0: f64,
    /// Cell height, data units.
    pub dy: f64,
    /// Cells along x.
    pub cols: usize,
    /// Cells along y.
    pub rows: usize,
    /// `values[r·cols + c]`, row 0 at the bottom.
    pub values: Vec<f64>,
    /// The colour scale runs over ±this (the largest |value| by default).
    pub scale: f64,
    /// What the colours mean, with unit, e.g. `Δω_est [deg/s]`.
    pub label: String,
}

/// A chart: title, axis labels with units, series and an optional heat map.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Chart {
    /// A stable identifier (file names, element ids), e.g. `fig8`.
    pub id: String,
    /// The title above the plot.
    pub title: String,
    /// The x-axis label with unit, e.g. `ω [deg/s]`.
    pub x_label: String,
    /// The y-axis label with unit.
    pub y_label: String,
    /// The series, drawn in order (the last on top).
    pub series: Vec<Series>,
    /// Cells under the series.
    pub heatmap: Option<Heatmap>,
    /// x values are shown on a log10 axis (they must be positive).
    pub log_x: bool,
    /// y values are shown on a log10 axis (they must be positive).
    pub log_y: bool,
    /// A heading for the legend, e.g. `chamber T`.
    pub legend_title: Option<String>,
    /// Draw the line y = 0 (errors and residuals).
    pub zero_line: bool,
}

impl Chart {
    /// Whether the chart has anything to draw.
    pub fn is_empty(&self) -> bool {
        self.heatmap.is_none() && self.series.iter().all(|s| s.points.is_empty())
    }
}
