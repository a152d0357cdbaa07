//! File paths on one line: the whole path when it fits, else its start and its end
//! (the file name whole) around an ellipsis, with the full path on hover. A path is
//! never broken across lines mid-name nor cut off at the end, where the file name is.

use std::path::Path;

use egui::{FontId, Response, RichText, TextStyle, Ui};

/// The ellipsis put in place of the middle of a path.
pub const ELLIPSIS: char = '…';

/// `text` shortened in the middle until `fits` accepts it: the longest
/// `start…end` that fits, with the end (from the last `/` or `\`, the file name)
/// favoured over the start. Returns `text` itself when it fits.
pub fn elide_middle(text: &str, fits: impl Fn(&str) -> bool) -> String {
    if fits(text) {
        return text.to_owned();
    }
    let chars: Vec<char> = text.chars().collect();
    let n = chars.len();
    let name_len = chars
        .iter()
        .rposition(|&c| c == '/' || c == '\\')
        .map_or(n, |i| n - i);
    let build = |keep: usize| {
        // The end gets the file name first, then half of what is left.
        let tail = if keep <= name_len {
            keep
        } else {
            name_len + (keep - name_len) / 2
        };
        let head = keep - tail;
        let mut s: String = chars[..head].iter().collect();
        s.push(ELLIPSIS);
        s.extend(&chars[n - tail..]);
        s
    };
    // The widest that fits, by bisection on the number of characters kept.
    let (mut lo, mut hi) = (0, n.saturating_sub(1));
    while lo < hi {
        let mid = (lo + hi).div_ceil(2);
        if fits(&build(mid)) {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    build(lo)
}

/// A path as it fits in `max_width` points in the monospace font.
pub fn elided(ui: &Ui, path: &Path, max_width: f32) -> String {
    let font = TextStyle::Monospace.resolve(ui.style());
    elided_in(ui, &path.display().to_string(), &font, max_width)
}

fn elided_in(ui: &Ui, text: &str, font: &FontId, max_width: f32) -> String {
    let painter = ui.painter();
    elide_middle(text, |t| {
        painter
            .layout_no_wrap(t.to_owned(), font.clone(), egui::Color32::WHITE)
            .size()
            .x
            <= max_width
    })
}

/// A path label on one line in the available width (monospace), shortened in the
/// middle when it does not fit; the full path on hover.
pub fn path_label(ui: &mut Ui, path: &Path) -> Response {
    let full = path.display().to_string();
    let shown = elided(ui, path, ui.available_width());
    let label =
        egui::Label::new(RichText::new(&shown).monospace()).wrap_mode(egui::TextWrapMode::Extend);
    let r = ui.add(label);
    if shown == full {
        r
    } else {
        r.on_hover_text(full)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_that_fits_is_left_whole() {
        assert_eq!(elide_middle("/tmp/a.csv", |t| t.len() <= 20), "/tmp/a.csv");
    }

    #[test]
    fn a_long_path_keeps_its_file_name_and_loses_its_middle() {
        let p = "/home/technician/calibration/2026/gyro_1234/modelling_turntable.csv";
        let s = elide_middle(p, |t| t.chars().count() <= 40);
        assert_eq!(s.chars().count(), 40);
        assert!(s.ends_with("/modelling_turntable.csv"), "{s}");
        assert!(s.starts_with("/home/"), "{s}");
        assert_eq!(s.matches(ELLIPSIS).count(), 1);
    }

    #[test]
    fn a_very_narrow_space_keeps_the_end_of_the_name() {
        let s = elide_middle("/a/b/very_long_file_name.csv", |t| t.chars().count() <= 8);
        assert_eq!(s, "…ame.csv");
    }
}
