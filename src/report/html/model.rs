//! The model section: settings, where spread and goal came from, the tuning (CV) and
//! training curves, and the numerical health when it was computed.

use std::fmt::Write as _;

use super::ReportInputs;
use super::sections::{FIGURE_PX, figure};
use super::tables::{esc, key_values, sig};
use crate::figure::paper;
use crate::model_file::Target;

/// Settings, curves and health of the saved model.
pub fn model(o: &mut String, i: &ReportInputs<'_>) {
    let m = &i.report.model;
    o.push_str("<section><h2>Model</h2>");
    let target = match m.target {
        Target::Error => "rate error Δω (paper's method; ω_est = ω_c + Δω_est)",
        Target::Rate => "rate ω directly",
    };
    let stop = m.stop.describe();
    key_values(
        o,
        "model",
        &[
            (
                "network",
                if m.regularization == 0.0 {
                    "Gaussian radial basis functions, trained exactly as MATLAB newrb".into()
                } else {
                    "Gaussian radial basis functions, chosen one by one as MATLAB newrb does, \
                     by regularised orthogonal least squares (Chen, Chng & Alkadhimi 1996)"
                        .into()
                },
            ),
            ("learns", target.into()),
            (
                "inputs",
                format!("u [V], T [°C], {}", esc(m.inputs.as_str())),
            ),
            (
                "spread",
                format!("{} ({})", sig(m.spread), esc(&m.spread_source)),
            ),
            (
                "MSE goal",
                format!("{} (deg/s)² ({})", sig(m.goal), esc(&m.goal_source)),
            ),
            (
                "regularisation λ",
                format!(
                    "{} ({}{})",
                    sig(m.regularization),
                    esc(&m.regularization_source),
                    if m.regularization == 0.0 {
                        "; exact newrb"
                    } else {
                        ""
                    }
                ),
            ),
            (
                "trend",
                match m.trend_degree {
                    Some(d) if m.trend_family.as_deref() == Some("physical") => format!(
                        "physical: asin((u − u0)/kd)/kg, u0, kd, kg of degree {d} in T, under \
                         the network ({})",
                        esc(&m.trend_source)
                    ),
                    Some(d) => format!(
                        "total degree {d} in (u, T), under the network ({})",
                        esc(&m.trend_source)
                    ),
                    None => format!("none: the network alone ({})", esc(&m.trend_source)),
                },
            ),
            (
                "neurons",
                format!("{} (limit {})", m.neurons, m.max_neurons),
            ),
            ("training MSE", format!("{} (deg/s)²", sig(m.train_mse))),
            ("training stopped", stop.into()),
            (
                "weights",
                if m.min_norm {
                    "minimum-norm least squares (the design was rank-deficient)".into()
                } else {
                    "least squares".into()
                },
            ),
        ],
    );
    for t in &i.report.tuning {
        let unit = "deg/s";
        let caption = format!(
            "Settings search for the {} target: {}-fold cross-validated RMS of the held-out residuals against spread, one curve per goal; the diamond marks the setting chosen.",
            esc(t.target.as_str()),
            t.result.folds
        );
        figure(o, &paper::cv_curve(&t.result, unit), FIGURE_PX[1], &caption);
        let _ = write!(o, "<p>Search: {}.</p>", esc(&t.result.summary()));
        for w in t.result.warnings() {
            let _ = write!(o, "<p class=\"warning\">Warning: {}.</p>", esc(&w));
        }
    }
    if let Some(e) = &i.report.extrapolation {
        let _ = write!(
            o,
            "<p class=\"warning\">Warning: {}.</p>",
            esc(&e.warning())
        );
    }
    if i.report.tuning.is_empty() {
        o.push_str("<p>Spread and goal were given, so no settings search ran.</p>");
    }
    figure(
        o,
        &paper::training_curve(i.network.training()),
        280.0,
        "Training MSE against the number of neurons added, with the goal.",
    );
    health(o, i);
    o.push_str("</section>");
}

fn health(o: &mut String, i: &ReportInputs<'_>) {
    let Some(h) = i.health else {
        return;
    };
    o.push_str("<h3>Numerical health</h3><table class=\"data health\"><thead><tr><th>figure</th><th class=\"num\">value</th><th>status</th><th>note</th></tr></thead><tbody>");
    for item in &h.items {
        let (class, status) = match item.status {
            Some(s) => (s.label(), s.label()),
            None => ("", ""),
        };
        let _ = write!(
            o,
            "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"status {class}\">{status}</td><td>{}</td></tr>",
            esc(&item.name),
            esc(&item.value),
            esc(&item.note)
        );
    }
    if h.items.is_empty() {
        o.push_str("<tr><td colspan=\"4\">No figures were computed.</td></tr>");
    }
    o.push_str("</tbody></table>");
}
