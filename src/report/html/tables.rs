//! HTML pieces: escaping, numbers as printed (a true minus sign, fixed decimals), and
//! the before/after table of the paper's section 4.6 with its reductions, a worsening
//! marked as such.

use std::fmt::Write as _;

use crate::calib::{ErrorStats, Reduction};
use crate::figure::svg::escape;

/// Escape for HTML text and attributes.
pub fn esc(s: &str) -> String {
    escape(s)
}

/// `v` with `decimals` decimals and U+2212 for minus; `—` when not finite.
pub fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    crate::figure::axis::format_tick(v, decimals)
}

/// `v` with four significant digits, in scientific notation when very small or large.
pub fn sig(v: f64) -> String {
    sig_n(v, 4)
}

/// `v` with `n` significant digits (at least 1), in scientific notation when below
/// 1e-3 or from 1e5 in magnitude; U+2212 for minus; `—` when not finite.
pub fn sig_n(v: f64, n: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let n = n.max(1);
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.*e}", n - 1);
        match s.strip_prefix('-') {
            Some(rest) => format!("\u{2212}{rest}"),
            None => s,
        }
    } else {
        let magnitude = if a == 0.0 {
            0
        } else {
            a.log10().floor() as i64
        };
        let decimals = (n as i64 - 1 - magnitude).max(0) as usize;
        fixed(v, decimals)
    }
}

/// A reduction, %, with a worsening (a negative reduction) marked in words and colour.
pub fn reduction_cell(pct: f64) -> String {
    if !pct.is_finite() {
        return "<td class=\"num\">—</td>".into();
    }
    if pct < 0.0 {
        format!(
            "<td class=\"num worse\" title=\"the compensation made this figure worse\">{} % ▲ worse</td>",
            fixed(pct, 1)
        )
    } else {
        format!("<td class=\"num\">{} %</td>", fixed(pct, 1))
    }
}

/// The before/after rows of one set: max, min, RMS of Δω (before) and of ω − ω̂
/// (after), deg/s, and the reductions.
pub fn before_after(
    o: &mut String,
    caption: &str,
    before: &ErrorStats,
    after: &ErrorStats,
    red: &Reduction,
) {
    let _ = write!(
        o,
        "<table class=\"data ba\"><caption>{}</caption><thead><tr><th></th>\
         <th class=\"num\">before: Δω [deg/s]</th><th class=\"num\">after: ω − ω_est [deg/s]</th>\
         <th class=\"num\">reduction</th></tr></thead><tbody>",
        esc(caption)
    );
    for (name, b, a, r) in [
        ("maximum", before.max_dps, after.max_dps, red.max_pct),
        ("minimum", before.min_dps, after.min_dps, red.min_pct),
        ("RMS", before.rms_dps, after.rms_dps, red.rms_pct),
    ] {
        let _ = write!(
            o,
            "<tr><th>{name}</th><td class=\"num\">{}</td><td class=\"num\">{}</td>{}</tr>",
            fixed(b, 4),
            fixed(a, 4),
            reduction_cell(r)
        );
    }
    let _ = write!(
        o,
        "</tbody><tfoot><tr><td colspan=\"4\">{} points; mean {} → {} deg/s, std {} → {} deg/s. \
         Reduction = (|before| − |after|)/|before|.</td></tr></tfoot></table>",
        before.count,
        fixed(before.mean_dps, 4),
        fixed(after.mean_dps, 4),
        fixed(before.std_dps, 4),
        fixed(after.std_dps, 4)
    );
}

/// A two-column table of names and values.
pub fn key_values(o: &mut String, class: &str, rows: &[(&str, String)]) {
    let _ = write!(o, "<table class=\"kv {class}\"><tbody>");
    for (k, v) in rows {
        let _ = write!(o, "<tr><th>{}</th><td>{v}</td></tr>", esc(k));
    }
    o.push_str("</tbody></table>");
}
