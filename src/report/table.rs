//! The paper's before/after table (section 4.6) and the comparison, as text.

use std::fmt::Write as _;

use super::Report;
use crate::calib::{ErrorStats, falling_output_note};

fn stats_row(o: &mut String, label: &str, s: &ErrorStats) {
    let _ = writeln!(
        o,
        "  {label:<22} {:>10.4} {:>10.4} {:>10.4}",
        s.max_dps, s.min_dps, s.rms_dps
    );
}

/// The report as the paper tabulates it: max, min and RMS of the angular-rate error
/// before and after compensation, for the modelling and the verification set, the
/// verification reductions, and the comparison of methods on the same split.
pub fn render_table(r: &Report) -> String {
    // `write!` into a String cannot fail.
    let mut o = String::new();
    let m = &r.model;
    let _ = writeln!(
        o,
        "Nominal calibration ({}): K0 = {:.6e} V/(deg/s), u0 = {:.6e} V",
        r.nominal.source, r.nominal.k0_v_per_dps, r.nominal.u0_v
    );
    if let Some(note) = falling_output_note(r.nominal.k0_v_per_dps) {
        let _ = writeln!(o, "  {note}");
    }
    let _ = writeln!(
        o,
        "RBF model: target {}, inputs {}, spread {} ({}), goal {:e} ({}), {} neurons, training MSE {:.3e} (deg/s)^2",
        m.target.as_str(),
        m.inputs.as_str(),
        m.spread,
        m.spread_source,
        m.goal,
        m.goal_source,
        m.neurons,
        m.train_mse
    );
    let _ = writeln!(
        o,
        "Regularisation λ = {:e} ({}); {}; stop: {}",
        m.regularization,
        m.regularization_source,
        match m.trend_degree {
            Some(d) if m.trend_family.as_deref() == Some("physical") => format!(
                "physical trend (inverse of Eq. 1, u0, kd, kg of degree {d} in T) ({})",
                m.trend_source
            ),
            Some(d) => format!("polynomial trend of degree {d} ({})", m.trend_source),
            // `auto` gives no trend only to exact newrb.
            None if m.trend_source == "auto" => {
                "no polynomial trend (exact newrb, --regularization 0)".into()
            }
            None => format!("no polynomial trend ({})", m.trend_source),
        },
        m.stop.describe()
    );
    if let Some(h) = &m.health {
        let _ = writeln!(
            o,
            "Numerical health: sum |w| {:.3e}, max |w| {:.3e} deg/s, condition {:.3e}, \
             float32 deviation {:.3e} deg/s over the modelling range ({})",
            h.weight_abs_sum,
            h.weight_abs_max,
            h.condition,
            h.f32_max_deviation_dps,
            if h.is_f32_safe() {
                "float32-safe"
            } else {
                "NOT float32-safe"
            }
        );
        if let Some(w) = h.warning() {
            let _ = writeln!(o, "warning: {w}");
        }
    }
    for t in &r.tuning {
        let _ = writeln!(
            o,
            "Search ({} target): {}",
            t.target.as_str(),
            t.result.summary()
        );
        for w in t.result.warnings() {
            let _ = writeln!(o, "warning: {w}");
        }
    }
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "  Angular-rate error (deg/s)      max        min        RMS"
    );
    let _ = writeln!(o, "  Modelling set, {} points", r.modelling.points);
    stats_row(&mut o, "before compensation", &r.modelling.before);
    stats_row(&mut o, "after compensation", &r.modelling.after);
    let _ = writeln!(o, "  Verification set, {} points", r.verification.points);
    stats_row(&mut o, "before compensation", &r.verification.before);
    stats_row(&mut o, "after compensation", &r.verification.after);
    let p = &r.reduction_pct;
    let _ = writeln!(
        o,
        "  {:<22} {:>9.1}% {:>9.1}% {:>9.1}%",
        "reduction", p.max_pct, p.min_pct, p.rms_pct
    );
    if !r.comparison.is_empty() {
        let _ = writeln!(o);
        let _ = writeln!(
            o,
            "  Comparison on the verification set (deg/s; reduction %)"
        );
        let _ = writeln!(
            o,
            "  {:<18} {:<22} {:>9} {:>9} {:>9} {:>7} {:>7} {:>7}",
            "method", "settings", "max", "min", "RMS", "max%", "min%", "RMS%"
        );
        for c in &r.comparison {
            let settings = match (c.spread, c.goal, c.neurons, c.degree) {
                (Some(s), Some(g), Some(n), _) => format!("{s:.3}/{g:.1e}/{n} neurons"),
                (_, _, _, Some(d)) => format!("degree {d}"),
                _ => String::new(),
            };
            let v = &c.verification_after;
            let p = &c.reduction_pct;
            let _ = writeln!(
                o,
                "  {:<18} {:<22} {:>9.4} {:>9.4} {:>9.4} {:>7.2} {:>7.2} {:>7.2}",
                c.method.label(),
                settings,
                v.max_dps,
                v.min_dps,
                v.rms_dps,
                p.max_pct,
                p.min_pct,
                p.rms_pct
            );
        }
    }
    if let Some(e) = &r.extrapolation {
        let _ = writeln!(o, "Warning: {}", e.warning());
    }
    if let Some(u) = &r.uncertainty {
        let dof = u
            .effective_dof
            .map_or("infinite".to_owned(), |v| format!("{v:.1}"));
        let _ = writeln!(
            o,
            "Expanded uncertainty U = {:.4} deg/s (k = {:.3}, p = {:.0} %, ν_eff = {dof}), \
             the largest over the calibrated range, for {}",
            u.expanded_dps,
            u.coverage_factor,
            100.0 * u.coverage_probability,
            match u.averaging.mode {
                crate::uncertainty::Averaging::Plateau => {
                    format!("a plateau mean of {} samples", u.averaging.samples)
                }
                crate::uncertainty::Averaging::Single => "a single reading".to_owned(),
            }
        );
        if !u.not_stated.is_empty() {
            let _ = writeln!(o, "  not stated: {}", u.not_stated.join(", "));
        }
    }
    if let Some(c) = &r.conformity {
        let _ = writeln!(
            o,
            "Statement of conformity: {} ({} pass, {} conditional, {} fail): {}",
            c.verdict.word(),
            c.pass,
            c.conditional,
            c.fail,
            c.statement
        );
    }
    o
}
