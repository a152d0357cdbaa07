//! A plain table with a header row (each header with a tooltip giving its unit) and
//! virtualised rows: only the visible rows are laid out, so a table of thousands of
//! points costs what a screenful costs.

use egui::{Color32, RichText, Ui};

/// One column: header text, tooltip (meaning and unit), width in points.
pub struct Column<'a> {
    /// Header, with the unit in brackets.
    pub header: &'a str,
    /// What the column means.
    pub hint: &'a str,
    /// Width, points.
    pub width: f32,
}

/// A cell: text, optional colour, optional tooltip.
#[derive(Default)]
pub struct Cell {
    /// The text shown.
    pub text: String,
    /// Text colour (the theme's default when `None`).
    pub colour: Option<Color32>,
    /// Tooltip.
    pub hint: Option<String>,
}

impl From<String> for Cell {
    fn from(text: String) -> Self {
        Self {
            text,
            ..Self::default()
        }
    }
}

/// Draw the table; `row(i)` returns the cells of row `i`.
pub fn table(
    ui: &mut Ui,
    id: impl std::hash::Hash + std::fmt::Debug,
    columns: &[Column<'_>],
    rows: usize,
    max_height: f32,
    mut row: impl FnMut(usize) -> Vec<Cell>,
) {
    let row_height = ui.text_style_height(&egui::TextStyle::Body) + 4.0;
    ui.horizontal(|ui| {
        for c in columns {
            ui.add_sized(
                [c.width, row_height],
                egui::Label::new(RichText::new(c.header).strong()),
            )
            .on_hover_text(c.hint);
        }
    });
    ui.separator();
    egui::ScrollArea::vertical()
        .id_salt(id)
        .max_height(max_height)
        .auto_shrink([false, true])
        .show_rows(ui, row_height, rows, |ui, range| {
            for i in range {
                let cells = row(i);
                ui.horizontal(|ui| {
                    for (c, cell) in columns.iter().zip(cells) {
                        let mut text = RichText::new(cell.text).monospace();
                        if let Some(colour) = cell.colour {
                            text = text.color(colour);
                        }
                        let r = ui.add_sized([c.width, row_height], egui::Label::new(text));
                        if let Some(h) = cell.hint {
                            r.on_hover_text(h);
                        }
                    }
                });
            }
        });
}
