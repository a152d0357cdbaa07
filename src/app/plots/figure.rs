//! One figure: a title, a "Reset view" button and an egui_plot with labelled axes
//! (units in every label), a legend, and a hover readout that names both axes.
//! Every plot of the workbench goes through [`Figure::show`], which also records
//! the plot's rectangle; its PNG/SVG button asks for the plot's image files.

use egui::{Rect, RichText, Ui};
use egui_plot::{AxisHints, Corner, HoverPosition, Legend, Plot, PlotUi};

/// The plots drawn in the last frame and the one the user last hovered ("current").
#[derive(Clone, Debug, Default)]
pub struct PlotRegistry {
    /// (id, title, screen rectangle) of every plot shown in the last frame.
    shown: Vec<(String, String, Rect)>,
    /// The id of the plot the pointer was last over.
    current: Option<String>,
    /// Plots whose view should be reset on the next frame.
    pub reset: Vec<String>,
    /// Plots the user asked to save as PNG and SVG this frame.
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
            .find(|(i, _, _)| Some(i.as_str()) == id)
            .or_else(|| self.shown.first())
            .map(|(_, t, r)| (t.as_str(), *r))
    }

    /// The screen rectangle of a plot shown in this frame.
    pub fn rect_of(&self, id: &str) -> Option<Rect> {
        self.shown
            .iter()
            .find(|(i, _, _)| i == id)
            .map(|(_, _, r)| *r)
    }

    /// Take the plots whose "PNG/SVG" button was clicked.
    pub fn take_png_requests(&mut self) -> Vec<String> {
        std::mem::take(&mut self.png)
    }

    /// Titles of the plots on screen, in layout order.
    pub fn titles(&self) -> impl Iterator<Item = &str> {
        self.shown.iter().map(|(_, t, _)| t.as_str())
    }
}

/// A figure's fixed description: id, title, axis labels with units.
pub struct Figure<'s> {
    /// Unique id (also the egui_plot id).
    pub id: &'s str,
    /// Title above the plot (the paper's figure number where there is one).
    pub title: &'s str,
    /// x-axis label with unit, e.g. `ω [deg/s]`.
    pub x: &'s str,
    /// y-axis label with unit, e.g. `Δω [deg/s]`.
    pub y: &'s str,
    /// Plot height, points.
    pub height: f32,
    /// Plots sharing this id pan and zoom together in x.
    pub link_x: Option<&'s str>,
    /// The x range shown at first and on reset (a decimated log's items only cover
    /// what was visible, so the plot cannot fit itself to them).
    pub x_bounds: Option<(f64, f64)>,
    /// Show the legend.
    pub legend: bool,
    /// The x values are log10 of the quantity; ticks show the quantity itself.
    pub log_x: bool,
    /// The y values are log10 of the quantity; ticks show the quantity itself.
    pub log_y: bool,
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
            legend: true,
            log_x: false,
            log_y: false,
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
            let response = self.plot(registry).show(ui, build);
            if response.response.hovered() {
                registry.current = Some(self.id.to_owned());
            }
            response.inner
        });
        registry.shown.push((
            self.id.to_owned(),
            self.title.to_owned(),
            inner.response.rect,
        ));
        inner.inner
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
    fn plot(&self, registry: &mut PlotRegistry) -> Plot<'static> {
        let (x, y) = (self.x.to_owned(), self.y.to_owned());
        let log = [self.log_x, self.log_y];
        let mut plot = Plot::new(self.id)
            .height(self.height)
            // Denser tick labels than egui_plot's default, so that a 10 °C grid on a
            // narrow plot is labelled.
            .custom_x_axes(vec![x_axis(self.x, self.log_x)])
            .custom_y_axes(vec![y_axis(self.y, self.log_y)])
            .label_formatter(move |pos| Some(hover_text(pos, &x, &y, log)));
        if self.legend {
            plot = plot.legend(
                Legend::default()
                    .position(Corner::LeftTop)
                    .follow_insertion_order(true),
            );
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

/// The y axis: label, dense tick labels, log10 ticks as for [`x_axis`].
fn y_axis(label: &str, log: bool) -> AxisHints<'static> {
    let axis = AxisHints::new_y()
        .label(label.to_owned())
        .label_spacing(16.0..=26.0);
    if log {
        axis.formatter(|mark, _| log_tick(mark.value))
    } else {
        axis
    }
}

/// The x axis: label, dense tick labels, and for a log10 axis ticks that read as the
/// quantity (10^x).
fn x_axis(label: &str, log: bool) -> AxisHints<'static> {
    let axis = AxisHints::new_x()
        .label(label.to_owned())
        .label_spacing(34.0..=56.0);
    if log {
        axis.formatter(|mark, _| log_tick(mark.value))
    } else {
        axis
    }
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
fn hover_text(pos: &HoverPosition<'_>, x: &str, y: &str, log: [bool; 2]) -> String {
    let show = |v: f64, log: bool| short(if log { 10f64.powf(v) } else { v });
    match pos {
        HoverPosition::NearDataPoint {
            plot_name,
            position,
            ..
        } => format!(
            "{plot_name}\n{x} = {}\n{y} = {}",
            show(position.x, log[0]),
            show(position.y, log[1])
        ),
        HoverPosition::Elsewhere { position } => format!(
            "{x} = {}\n{y} = {}",
            show(position.x, log[0]),
            show(position.y, log[1])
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
    fn numbers_read_naturally_at_every_magnitude() {
        assert_eq!(short(19.5123), "19.512");
        assert_eq!(short(300.0), "300.0");
        assert_eq!(short(0.00345), "0.00345");
        assert_eq!(short(5e-6), "5.000e-6");
        assert_eq!(short(0.0), "0.00000");
    }
}
