//! The document: head and print style, identification, verdict, summary, the
//! sections in order, signatures.

use std::fmt::Write as _;

use sha2::{Digest, Sha256};

use super::meta::{Bound, DECISION_RULE, Verdict};
use super::sections::{self, Derived};
use super::tables::{esc, fixed, key_values, sig};
use super::{ReportInputs, model, uncertainty};
use crate::uncertainty::conformity::{Conformity, Outcome};

/// The print style; `__FOOTER__` becomes the page footer's left text.
const STYLE: &str = include_str!("style.css");

/// A CSS string's content: quotes, backslashes and line breaks escaped.
fn css_string(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '"' | '\\' => format!("\\{c}"),
            '\n' | '\r' => " ".into(),
            '<' => "\\3c ".into(),
            c => c.to_string(),
        })
        .collect()
}

/// A short identifier of the report: the first 12 hexadecimal digits of the SHA-256 of
/// the serial, the date, the input files' hashes and the model's weights, so that the
/// same calibration gives the same identifier and any change a different one.
pub fn report_id(i: &ReportInputs<'_>) -> String {
    let mut h = Sha256::new();
    h.update(i.gyro.serial.as_bytes());
    h.update([0]);
    h.update(i.date.as_bytes());
    for f in &i.report.provenance.input_files {
        h.update([0]);
        h.update(f.sha256.as_bytes());
    }
    for w in i.network.weights() {
        h.update(w.to_le_bytes());
    }
    let digest = h.finalize();
    digest.iter().take(6).map(|b| format!("{b:02x}")).collect()
}

fn or_dash(s: &str) -> String {
    if s.trim().is_empty() {
        "—".into()
    } else {
        esc(s)
    }
}

/// The whole document.
pub fn document(i: &ReportInputs<'_>, d: &Derived, verdict: Option<&Verdict>) -> String {
    let id = report_id(i);
    let serial = if i.gyro.serial.trim().is_empty() {
        "(no serial)"
    } else {
        i.gyro.serial.trim()
    };
    let footer = format!(
        "fogcal calibration report {id} · gyro {serial} · {}",
        i.date
    );
    let mut o = String::with_capacity(1 << 20);
    let _ = write!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Calibration report — gyro {}</title><style>{}</style></head><body>",
        esc(serial),
        STYLE.replace("__FOOTER__", &css_string(&footer))
    );
    identification(&mut o, i, &id);
    verdict_section(&mut o, verdict, i.report.conformity.as_ref());
    summary(&mut o, i);
    uncertainty::statement(&mut o, i);
    sections::inputs(&mut o, i);
    sections::data_summary(&mut o, i);
    sections::nominal(&mut o, i);
    sections::scale_factor(&mut o, d, sections::temperature_name(i));
    sections::results(&mut o, i, d);
    uncertainty::budget(&mut o, i);
    sections::comparison(&mut o, i);
    model::model(&mut o, i);
    sections::figures(&mut o, i, d);
    signatures(&mut o, i);
    o.push_str("</body></html>\n");
    o
}

fn identification(o: &mut String, i: &ReportInputs<'_>, id: &str) {
    o.push_str("<header><h1>Calibration report</h1><p class=\"subtitle\">Open-loop fiber-optic gyro: nominal calibration and compensation of the angular-rate error Δω = f(u, T) by a radial-basis-function network</p></header><div class=\"ident\">");
    key_values(
        o,
        "gyro",
        &[
            ("gyro serial number", or_dash(&i.gyro.serial)),
            ("gyro type", or_dash(&i.gyro.kind)),
            ("operator", or_dash(&i.lab.operator)),
            ("laboratory", or_dash(&i.lab.lab)),
        ],
    );
    key_values(
        o,
        "issue",
        &[
            ("date", or_dash(i.date)),
            ("report", esc(id)),
            ("software", format!("fogcal {}", esc(&i.report.provenance.fogcal_version))),
            ("method", "angular-rate error modelling after Zhang et al., Sensors 2015; rate table and thermal chamber".into()),
        ],
    );
    o.push_str("</div>");
    if !i.gyro.notes.trim().is_empty() {
        let _ = write!(o, "<p>{}</p>", esc(&i.gyro.notes));
    }
}

/// The verdict: the statement of conformity under the job's decision rule when the
/// report has one, else the simple-acceptance verdict of the limits.
fn verdict_section(o: &mut String, verdict: Option<&Verdict>, conformity: Option<&Conformity>) {
    let Some(v) = verdict else {
        o.push_str("<div class=\"verdict\"><span class=\"word\">No verdict</span> — no acceptance limits were set, so this report states results only.</div>");
        return;
    };
    let outcome = match conformity {
        Some(c) => c.verdict,
        None if v.pass => Outcome::Pass,
        None => Outcome::Fail,
    };
    let (class, text) = match outcome {
        Outcome::Pass => ("pass", "meets"),
        Outcome::Conditional => ("conditional", "meets only without the guard band"),
        Outcome::Fail => ("fail", "does not meet"),
    };
    let _ = write!(
        o,
        "<div class=\"verdict {class}\"><span class=\"word\">{}</span> — the compensated gyro {text} the acceptance limits on the verification set.<table class=\"data\"><thead><tr><th>quantity</th><th class=\"num\">measured</th><th class=\"num\">limit</th><th>result</th></tr></thead><tbody>",
        outcome.word()
    );
    for c in &v.checks {
        let rel = match c.bound {
            Bound::AtMost => "≤",
            Bound::AtLeast => "≥",
        };
        let _ = write!(
            o,
            "<tr><td>{}</td><td class=\"num\">{} {}</td><td class=\"num\">{rel} {} {}</td><td class=\"{}\">{}</td></tr>",
            esc(c.quantity),
            sig(c.measured),
            c.unit,
            sig(c.limit),
            c.unit,
            if c.pass { "pass" } else { "fail" },
            if c.pass { "pass" } else { "fail" }
        );
    }
    let rule = conformity.map_or(DECISION_RULE, |c| c.statement.as_str());
    if let Some(c) = conformity
        && c.limit_dps.is_some()
    {
        let _ = write!(
            o,
            "</tbody></table><p>Point by point: {} pass, {} conditional, {} fail.</p>",
            c.pass, c.conditional, c.fail
        );
    } else {
        o.push_str("</tbody></table>");
    }
    let _ = write!(
        o,
        "<p class=\"note\"><b>Decision rule.</b> {}</p></div>",
        esc(rule)
    );
}

fn summary(o: &mut String, i: &ReportInputs<'_>) {
    let r = i.report;
    let v = &r.verification;
    let _ = write!(
        o,
        "<p>On the {} verification points the RMS rate error falls from {} deg/s (nominal calibration) to {} deg/s after compensation, a reduction of {} %; the largest |error| falls from {} to {} deg/s. The model has {} neurons.</p>",
        v.points,
        sig(v.before.rms_dps),
        sig(v.after.rms_dps),
        fixed(r.reduction_pct.rms_pct, 1),
        sig(v.before.max_dps.abs().max(v.before.min_dps.abs())),
        sig(v.after.max_dps.abs().max(v.after.min_dps.abs())),
        r.model.neurons
    );
}

fn signatures(o: &mut String, i: &ReportInputs<'_>) {
    let _ = write!(
        o,
        "<div class=\"signatures\"><div>Calibrated by: {}<br>signature and date</div><div>Reviewed and approved by<br>name, signature and date</div></div><p class=\"note\">This report refers only to the gyro identified above, calibrated with the data listed. It shall not be reproduced except in full.</p>",
        or_dash(&i.lab.operator)
    );
}
