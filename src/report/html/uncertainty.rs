//! The measurement uncertainty on the report: the statement of U with k on the first
//! page and the budget table at the reading of the largest U.

use std::fmt::Write as _;

use super::ReportInputs;
use super::tables::{esc, fixed, sig};
use crate::uncertainty::EvaluationType;

/// U with k, p and the averaging, for the first page; says so when no budget exists.
pub fn statement(o: &mut String, i: &ReportInputs<'_>) {
    let Some(u) = &i.report.uncertainty else {
        o.push_str("<p class=\"note\"><b>Measurement uncertainty:</b> not evaluated.</p>");
        return;
    };
    let averaging = match u.averaging.mode {
        crate::uncertainty::Averaging::Plateau => {
            format!("a plateau mean of N = {} samples", u.averaging.samples)
        }
        crate::uncertainty::Averaging::Single => "a single reading".to_owned(),
    };
    let _ = write!(
        o,
        "<p class=\"uncertainty\"><b>Expanded uncertainty of the compensated rate:</b> U = {} deg/s (k = {}, coverage probability about {} %), the largest over the calibrated range, for {averaging}; it is largest at u = {} V, T = {} °C (ω̂ = {} deg/s). The standard uncertainty multiplied by k follows JCGM 100:2008 (GUM); k is Student's t for ν_eff = {}.",
        sig(u.expanded_dps),
        fixed(u.coverage_factor, 2),
        fixed(100.0 * u.coverage_probability, 0),
        fixed(u.at.voltage_v, 4),
        fixed(u.at.temperature_c, 1),
        fixed(u.at.rate_est_dps, 1),
        u.effective_dof.map_or("∞".to_owned(), |v| fixed(v, 1)),
    );
    if !u.not_stated.is_empty() {
        let _ = write!(
            o,
            " <b>Not stated</b> by the laboratory, and so not included: {}.",
            esc(&u.not_stated.join(", "))
        );
    }
    o.push_str("</p>");
}

/// The budget table.
pub fn budget(o: &mut String, i: &ReportInputs<'_>) {
    let Some(u) = &i.report.uncertainty else {
        return;
    };
    o.push_str("<section><h2>Uncertainty budget</h2><p>At the reading of the largest U. Type-B inputs are specifications (± limits, rectangular distributions); sensitivities are |∂ω̂/∂x| of the model. The verification scatter already contains the plateau repeatability and the model's own error at points it was not trained on; the type-B rows are errors the scatter cannot show, because both runs share the instruments.</p><table class=\"data\"><thead><tr><th>component</th><th>type</th><th class=\"num\">u(x)</th><th class=\"num\">sensitivity</th><th class=\"num\">contribution [deg/s]</th><th class=\"num\">ν</th><th>source</th></tr></thead><tbody>");
    for r in &u.budget {
        let kind = match r.kind {
            EvaluationType::A => "A",
            EvaluationType::B => "B",
        };
        let value = |x: Option<f64>, unit: &str| {
            x.map_or("not stated".to_owned(), |x| format!("{} {unit}", sig(x)))
        };
        let _ = write!(
            o,
            "<tr><td>{}</td><td>{kind}</td><td class=\"num\">{}</td><td class=\"num\">{} deg/s per {}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"note\">{}</td></tr>",
            esc(&r.component),
            esc(&value(r.standard_uncertainty_dps, &r.unit)),
            sig(r.sensitivity),
            esc(&r.unit),
            esc(&value(r.contribution_dps, "")),
            r.dof.map_or("∞".to_owned(), |v| fixed(v, 0)),
            esc(&r.source)
        );
    }
    let _ = write!(
        o,
        "</tbody><tfoot><tr><td colspan=\"4\">combined standard uncertainty u_c</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td></td></tr><tr><td colspan=\"4\">expanded uncertainty U = k·u_c, k = {}</td><td class=\"num\">{}</td><td></td><td></td></tr></tfoot></table></section>",
        sig(u.combined_dps),
        u.effective_dof.map_or("∞".to_owned(), |v| fixed(v, 1)),
        fixed(u.coverage_factor, 2),
        sig(u.expanded_dps)
    );
}
