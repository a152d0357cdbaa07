//! Tooltips beside a control instead of below it. A side-panel control's tooltip
//! shown below would cover the next control (the goal slider's covered "limit
//! neurons"); to its right it lies over the plots, which the pointer is not using.

use egui::RectAlign;
use egui::{Response, WidgetText};

/// Where a tooltip beside a control goes: to its right, else to its left.
const BESIDE: [RectAlign; 1] = [RectAlign::LEFT_START];

/// Show `text` as the tooltip of `response`, to the right of the widget.
pub fn hint_beside(response: Response, text: impl Into<WidgetText>) -> Response {
    let text = text.into();
    let plain = text.text().to_owned();
    if response.ctx.has_accesskit_node(response.id) {
        response.ctx.accesskit_node_builder(response.id, |node| {
            if node.description().is_none() {
                node.set_description(plain);
            }
        });
    }
    let mut tooltip = egui::Tooltip::for_enabled(&response);
    tooltip.popup = tooltip
        .popup
        .align(RectAlign::RIGHT_START)
        .align_alternatives(&BESIDE);
    tooltip.show(|ui| {
        ui.set_max_width(ui.spacing().tooltip_width);
        ui.add(egui::Label::new(text));
    });
    response
}

/// [`hint_beside`] as a method, to chain after `ui.add(…)` like `on_hover_text`.
pub trait HintBeside {
    /// Show `text` as the tooltip, to the right of the widget.
    fn hint_beside(self, text: impl Into<WidgetText>) -> Response;
}

impl HintBeside for Response {
    fn hint_beside(self, text: impl Into<WidgetText>) -> Response {
        hint_beside(self, text)
    }
}
