//! One figure: a title, "Reset view" and "PNG/SVG" buttons, a key (legend) beside
//! the plot rather than over its data, and an egui_plot with labelled axes (units in
//! every label) and a hover readout that names both axes. An axis may be linear,
//! log10 or symmetric-log (asinh, which spreads the small rates of a ±300 deg/s
//! sweep). Every plot of the workbench goes through [`Figure::show`], which also
//! records the plot's rectangles and visible range (for the tests); its PNG/SVG
//! button asks for the plot's image files.

use egui::{Color32, Rect, RichText, Ui};
use egui_plot::{AxisHints, GridInput, GridMark, HoverPosition, Plot, PlotUi};

/// How an axis maps the quantity to plot coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Scale {
    /// The quantity itself.
    #[default]
    Linear,
    /// log10 of the quantity (which must be positive).
    Log10,
    /// asinh(q / [`SYMLOG_LINEAR`]): linear within about ±10 units, logarithmic
    /// beyond, sign kept.
    SymLog,
}

/// The quantity up to which a symmetric-log axis is about linear: 10 deg/s on a rate
/// axis keeps both the paper's modelling rates (±150…±300 deg/s) and the
/// verification run's small ones (±1…±20 deg/s) apart.
pub const SYMLOG_LINEAR: f64 = 10.0;

impl Scale {
    /// The plot coordinate of a quantity.
    pub fn to_plot(self, q: f64) -> f64 {
        match self {
            Self::Linear => q,
            Self::Log10 => q.log10(),
            Self::SymLog => (q / SYMLOG_LINEAR).asinh(),
        }
    }

    /// The quantity at a plot coordinate.
    pub fn from_plot(self, v: f64) -> f64 {
        match self {
            Self::Linear => v,
            Self::Log10 => 10f64.powf(v),
            Self::SymLog => v.sinh() * SYMLOG_LINEAR,
        }
    }

    /// What the axis label adds to say how the axis is scaled.
    fn note(self) -> &'static str {
        match self {
            Self::Linear => "",
            Self::Log10 => " (log scale)",
            Self::SymLog => " (symmetric log scale)",
        }
    }
}

/// How an entry of a figure's key is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// A round marker.
    Dot,
}

/// One entry of a figure's key: what it is called, its colour and how it is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyEntry {
    /// The series' name.
    pub label: String,
    /// Its colour.
    pub colour: Color32,
    /// Line or marker.
    pub mark: Mark,
}

impl KeyEntry {
    /// An entry.
    pub fn new(label: impl Into<String>, colour: Color32, mark: Mark) -> Self {
        Self {
            label: label.into(),
            colour,
            mark,
        }
    }
}

/// A plot as drawn in the last frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ShownPlot {
    /// The figure's id.
    pub id: String,
    /// Its title.
    pub title: String,
    /// The whole figure (title, key, axes and plot), screen points.
    pub rect: Rect,
    /// The plot's data area, screen points.
    pub plot_rect: Rect,
    /// The visible x range, plot coordinates.
    pub x_range: (f64, f64),
    /// How the x axis is scaled.
    pub x_scale: Scale,
}

/// The plots drawn in the last frame and the one the user last hovered ("current").
#[derive(Clone, Debug, Default)]
pub struct PlotRegistry {
    /// Every plot shown in the last frame.
    shown: Vec<ShownPlot>,
    /// The id of the plot the pointer was last over.
    current: Option<String>,
    /// Plots whose view should be reset on the next frame.
    pub reset: Vec<String>,
    /// Plots the user asked to save as PNG this frame.
    png: Vec<String>,
}

impl PlotRegistry {
    /// Forget last frame's rectangles (call at the start of a frame).
    pub fn begin_frame(&mut self) {
        self.shown.clear();
    }

    /// The title and rectangle of the current plot, if it is on screen.
    pub fn current(&self) -> Option<(&str, Rect)> {
        let id = self.current.as_deref();
        self.shown
            .iter()
            .find(|p| Some(p.id.as_str()) == id)
            .or_else(|| self.shown.first())
            .map(|p| (p.title.as_str(), p.rect))
    }

    /// A plot shown in this frame.
    pub fn shown(&self, id: &str) -> Option<&ShownPlot> {
        self.shown.iter().find(|p| p.id == id)
    }

    /// The screen rectangle of a plot shown in this frame.
    pub fn rect_of(&self, id: &str) -> Option<Rect> {
        self.shown(id).map(|p| p.rect)
    }

    /// Take the plots whose "PNG/SVG" button was clicked.
    pub fn take_png_requests(&mut self) -> Vec<String> {
        std::mem::take(&mut self.png)
    }

    /// Titles of the plots on screen, in layout order.
    pub fn titles(&self) -> impl Iterator<Item = &str> {
        self.shown.iter().map(|p| p.title.as_str())
    }
}

/// A figure's fixed description: id, title, axis labels with units.
pub struct Figure<'s> {
    /// Unique id (also the egui_plot id).
    pub id: &'s str,
    /// Title above the plot (the paper's figure number where there is one).
    pub title: &'s str,
    /// x-axis label with unit, e.g. `ω [deg/s]` (the scale's note is added).
    pub x: &'s str,
    /// y-axis label with unit, e.g. `Δω [deg/s]`.
    pub y: &'s str,
    /// Height of the whole figure below its title (key and plot), points.
    pub height: f32,
    /// Plots sharing this id pan and zoom together in x.
    pub link_x: Option<&'s str>,
    /// The x range shown at first and on reset (a decimated log's items only cover
    /// what was visible, so the plot cannot fit itself to them).
    pub x_bounds: Option<(f64, f64)>,
    /// The key, drawn between the title and the plot (empty: none).
    pub key: Vec<KeyEntry>,
    /// How the x values are scaled (items give [`Scale::to_plot`] of the quantity);
    /// ticks and readout show the quantity itself.
    pub x_scale: Scale,
    /// How the y values are scaled.
    pub y_scale: Scale,
}

impl Default for Figure<'_> {
    fn default() -> Self {
        Self {
            id: "",
            title: "",
            x: "",
            y: "",
            height: super::super::theme::PLOT_HEIGHT,
            link_x: None,
            x_bounds: None,
            key: Vec::new(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
        }
    }
}

impl Figure<'_> {
    /// Draw the figure; `build` adds the items. Returns the closure's value.
    pub fn show<R>(
        &self,
        ui: &mut Ui,
        registry: &mut PlotRegistry,
        build: impl FnOnce(&mut PlotUi<'_>) -> R,
    ) -> R {
        let inner = ui.vertical(|ui| {
            self.header_ui(ui, registry);
            let key_height = self.key_ui(ui);
            let height = (self.height - key_height).max(80.0);
            let response = self.plot(registry, height).show(ui, build);
            if response.response.hovered() {
                registry.current = Some(self.id.to_owned());
            }
            let b = response.transform.bounds();
            (
                response.inner,
                *response.transform.frame(),
                (b.min()[0], b.max()[0]),
            )
        });
        let (value, plot_rect, x_range) = inner.inner;
        // The whole figure, title and axes included, is what a PNG of it shows.
        registry.shown.push(ShownPlot {
            id: self.id.to_owned(),
            title: self.title.to_owned(),
            rect: inner.response.rect,
            plot_rect,
            x_range,
            x_scale: self.x_scale,
        });
        value
    }

    /// The key in rows above the plot; returns the height it took.
    fn key_ui(&self, ui: &mut Ui) -> f32 {
        if self.key.is_empty() {
            return 0.0;
        }
        let top = ui.cursor().top();
        ui.horizontal_wrapped(|ui| {
            ui.spacing_mut().item_spacing.x = 4.0;
            for e in &self.key {
                let (rect, _) =
                    ui.allocate_exact_size(egui::vec2(18.0, 12.0), egui::Sense::hover());
                let p = ui.painter();
                let (l, r, c) = (rect.left_center(), rect.right_center(), rect.center());
                match e.mark {
                    Mark::Line => {
                        p.line_segment([l, r], (2.0, e.colour));
                    }
                    Mark::Dashed => {
                        p.add(egui::Shape::dashed_line(&[l, r], (2.0, e.colour), 4.0, 3.0));
                    }
                    Mark::Dot => {
                        p.circle_filled(c, 4.0, e.colour);
                    }
                }
                ui.label(&e.label);
                ui.add_space(8.0);
            }
        });
        ui.cursor().top() - top
    }

    /// Title, "PNG/SVG" and "Reset view".
    fn header_ui(&self, ui: &mut Ui, registry: &mut PlotRegistry) {
        ui.horizontal(|ui| {
            ui.label(RichText::new(self.title).strong());
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                if ui
                    .small_button("PNG/SVG")
                    .on_hover_text("Save this plot as PNG and SVG, drawn at the Export step's image size, in its folder")
                    .clicked()
                {
                    registry.png.push(self.id.to_owned());
                }
                if ui
                    .small_button("Reset view")
                    .on_hover_text("Fit the view to the data (also: double-click the plot)")
                    .clicked()
                {
                    registry.reset.push(self.id.to_owned());
                    ui.ctx().request_repaint();
                }
            });
        });
    }

    /// The configured plot (and consume a pending reset of it).
    fn plot(&self, registry: &mut PlotRegistry, height: f32) -> Plot<'static> {
        let (x, y) = (self.x.to_owned(), self.y.to_owned());
        let scales = [self.x_scale, self.y_scale];
        let mut plot = Plot::new(self.id)
            .height(height)
            // Denser tick labels than egui_plot's default, so that a 10 °C grid on a
            // narrow plot is labelled.
            .custom_x_axes(vec![x_axis(self.x, self.x_scale)])
            .custom_y_axes(vec![y_axis(self.y, self.y_scale)])
            .label_formatter(move |pos| Some(hover_text(pos, &x, &y, scales)));
        if self.x_scale == Scale::SymLog {
            plot = plot.x_grid_spacer(symlog_marks);
        }
        if self.y_scale == Scale::SymLog {
            plot = plot.y_grid_spacer(symlog_marks);
        }
        if let Some(group) = self.link_x {
            plot = plot.link_axis(egui::Id::unique(group), [true, false]);
            plot = plot.link_cursor(egui::Id::unique(group), [true, false]);
        }
        if let Some((lo, hi)) = self.x_bounds.filter(|(lo, hi)| lo < hi) {
            plot = plot.default_x_bounds(lo, hi);
        }
        if registry.reset.iter().any(|r| r == self.id) {
            plot = plot.reset();
            registry.reset.retain(|r| r != self.id);
        }
        plot
    }
}

/// The y axis: label, dense tick labels, ticks as for [`x_axis`].
fn y_axis(label: &str, scale: Scale) -> AxisHints<'static> {
    let axis = AxisHints::new_y()
        .label(format!("{label}{}", scale.note()))
        .label_spacing(16.0..=26.0);
    with_ticks(axis, scale)
}

/// The x axis: label, dense tick labels, and for a scaled axis ticks that read as the
/// quantity.
fn x_axis(label: &str, scale: Scale) -> AxisHints<'static> {
    let axis = AxisHints::new_x()
        .label(format!("{label}{}", scale.note()))
        .label_spacing(34.0..=56.0);
    with_ticks(axis, scale)
}

/// Tick labels of a scaled axis.
fn with_ticks(axis: AxisHints<'static>, scale: Scale) -> AxisHints<'static> {
    match scale {
        Scale::Linear => axis,
        Scale::Log10 => axis.formatter(|mark, _| log_tick(mark.value)),
        Scale::SymLog => axis.formatter(|mark, _| symlog_tick(mark.value)),
    }
}

/// The grid of a symmetric-log axis: 0 and ±1, 2, 5 times each power of ten, at
/// their plot coordinates. Powers of ten are the strong lines; within the linear part
/// the lines are weak and unlabelled where they crowd.
fn symlog_marks(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    let mut marks = vec![GridMark {
        value: 0.0,
        step_size: 1.0,
    }];
    for decade in 0..=6 {
        let p = 10f64.powi(decade);
        for (m, step_size) in [(1.0, 1.0), (2.0, 0.5), (5.0, 0.5)] {
            for q in [m * p, -m * p] {
                marks.push(GridMark {
                    value: Scale::SymLog.to_plot(q),
                    step_size: if p < SYMLOG_LINEAR {
                        step_size * 0.25
                    } else {
                        step_size
                    },
                });
            }
        }
    }
    marks.retain(|m| (lo..=hi).contains(&m.value));
    marks
}

/// The label of a tick on a symmetric-log axis: the quantity, rounded to the 1-2-5
/// value the tick was placed at.
pub fn symlog_tick(v: f64) -> String {
    let q = Scale::SymLog.from_plot(v);
    if q.abs() < 1e-9 {
        return "0".into();
    }
    let digits = (-q.abs().log10().floor()).max(0.0) as usize;
    format!("{q:.digits$}")
}

/// The label of a tick on a log10 axis: 1, 2 and 5 times a power of ten, nothing
/// between them.
pub fn log_tick(v: f64) -> String {
    let decade = v.floor();
    let frac = v - decade;
    let mantissa = [
        (0.0, 1.0),
        (2f64.log10(), 2.0),
        (5f64.log10(), 5.0),
        (1.0, 10.0),
    ]
    .into_iter()
    .find(|(f, _)| (frac - f).abs() < 0.02)
    .map(|(_, m)| m);
    match mantissa {
        Some(m) => format!("{}", m * 10f64.powi(decade as i32)),
        None => String::new(),
    }
}

/// The hover readout: series name, then both coordinates with their axis labels.
fn hover_text(pos: &HoverPosition<'_>, x: &str, y: &str, scales: [Scale; 2]) -> String {
    let show = |v: f64, scale: Scale| short(scale.from_plot(v));
    match pos {
        HoverPosition::NearDataPoint {
            plot_name,
            position,
            ..
        } => format!(
            "{plot_name}\n{x} = {}\n{y} = {}",
            show(position.x, scales[0]),
            show(position.y, scales[1])
        ),
        HoverPosition::Elsewhere { position } => format!(
            "{x} = {}\n{y} = {}",
            show(position.x, scales[0]),
            show(position.y, scales[1])
        ),
    }
}

/// A number with four significant digits, in scientific notation when very small or large.
pub fn short(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let digits = if a >= 100.0 {
            1
        } else if a >= 1.0 {
            3
        } else {
            5
        };
        format!("{v:.digits$}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_log_axis_labels_one_two_and_five_per_decade() {
        assert_eq!(log_tick(0.0), "1");
        assert_eq!(log_tick(-1.0 + 2f64.log10()), "0.2");
        assert_eq!(log_tick(5f64.log10() + 1.0), "50");
        assert_eq!(log_tick(0.5), "");
    }

    #[test]
    fn a_symmetric_log_axis_labels_its_ticks_with_the_quantity() {
        for q in [0.0, 1.0, -2.0, 5.0, 20.0, -280.0, 0.5] {
            let v = Scale::SymLog.to_plot(q);
            assert!((Scale::SymLog.from_plot(v) - q).abs() < 1e-12);
        }
        let at = |q: f64| Scale::SymLog.to_plot(q);
        assert_eq!(symlog_tick(0.0), "0");
        assert_eq!(symlog_tick(at(200.0)), "200");
        assert_eq!(symlog_tick(at(-5.0)), "-5");
        assert_eq!(symlog_tick(at(0.5)), "0.5");
        let marks = symlog_marks(GridInput {
            bounds: (at(-300.0), at(300.0)),
            base_step_size: 0.01,
        });
        let values: Vec<f64> = marks
            .iter()
            .map(|m| Scale::SymLog.from_plot(m.value).round())
            .collect();
        for q in [0.0, 1.0, -1.0, 20.0, -200.0] {
            assert!(values.contains(&q), "{q} in {values:?}");
        }
        assert!(!values.contains(&500.0));
    }

    #[test]
    fn numbers_read_naturally_at_every_magnitude() {
        assert_eq!(short(19.5123), "19.512");
        assert_eq!(short(300.0), "300.0");
        assert_eq!(short(0.00345), "0.00345");
        assert_eq!(short(5e-6), "5.000e-6");
        assert_eq!(short(0.0), "0.00000");
    }
}
