//! The report's sections after the identification: inputs, data, nominal calibration,
//! scale-factor figures, results, comparison, model and figures. [`Derived`] holds
//! what they compute from the inputs, once.

use std::fmt::Write as _;

use super::ReportInputs;
use super::tables::{before_after, esc, fixed, key_values, reduction_cell, sig, sig_n};
use crate::calib::{
    DEFAULT_GROUP_TOL_C, DEFAULT_RATE_TOL_DPS, Reduction, ScaleFactorReport, StatsError,
    group_by_temperature, scale_factor_report,
};
use crate::figure::{Chart, Evaluated, Series, colour, layout, paper, svg};
use crate::points::{CalibrationPoint, SetRole};
use crate::report::Method;

/// Size the report's figures are laid out at, px (CSS scales them to the page).
pub const FIGURE_PX: [f64; 2] = [720.0, 340.0];
/// Grid of the Δω map in the report, cells in u and T.
pub const MAP_CELLS: [usize; 2] = [60, 36];

/// What the sections compute from the inputs.
pub struct Derived {
    /// The points with ω_c and the model's ω̂.
    pub evaluated: Evaluated,
    /// Scale-factor figures of the modelling set, or why there are none.
    pub scale_factor: Result<ScaleFactorReport, String>,
    /// Reductions on the modelling set (the report states the verification set's).
    pub modelling_reduction: Reduction,
}

impl Derived {
    /// Compute from the inputs.
    pub fn of(i: &ReportInputs<'_>) -> Result<Self, StatsError> {
        let model = i.model;
        let evaluated = Evaluated::new(i.modelling, i.verification, i.nominal, |p| {
            Some(model.rate_est_dps(p.voltage_v, p.temperature_c))
        });
        let scale_factor =
            scale_factor_report(i.modelling, DEFAULT_GROUP_TOL_C, DEFAULT_RATE_TOL_DPS)
                .map_err(|e| e.to_string());
        let m = &i.report.modelling;
        Ok(Self {
            evaluated,
            scale_factor,
            modelling_reduction: Reduction::between(&m.before, &m.after)?,
        })
    }
}

/// A figure: the chart as inline SVG in a `<figure>` with a caption.
pub fn figure(o: &mut String, chart: &Chart, height: f64, caption: &str) {
    let scene = layout(chart, FIGURE_PX[0], height);
    let _ = write!(
        o,
        "<figure id=\"{}\">{}<figcaption>{}</figcaption></figure>",
        esc(&chart.id),
        svg::element(&scene),
        caption
    );
}

/// Input files with SHA-256, and the split.
pub fn inputs(o: &mut String, i: &ReportInputs<'_>) {
    o.push_str("<section><h2>Input files</h2><table class=\"data files\"><thead><tr><th>role</th><th>file</th><th>SHA-256</th></tr></thead><tbody>");
    for f in &i.report.provenance.input_files {
        let _ = write!(
            o,
            "<tr><td>{}</td><td class=\"path\">{}</td><td class=\"hash\">{}</td></tr>",
            esc(&f.role),
            esc(&f.name),
            esc(&f.sha256)
        );
    }
    if i.report.provenance.input_files.is_empty() {
        o.push_str("<tr><td colspan=\"3\">No input files were recorded.</td></tr>");
    }
    o.push_str("</tbody></table>");
    let split = i
        .report
        .provenance
        .split
        .as_ref()
        .map_or("not recorded".to_owned(), |s| s.to_string());
    let _ = write!(
        o,
        "<p>Modelling/verification split: {}.</p></section>",
        esc(&split)
    );
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    })
}

/// Points, temperatures, rates and flagged points of each set.
pub fn data_summary(o: &mut String, i: &ReportInputs<'_>) {
    let _ = write!(
        o,
        "<section><h2>Data</h2><table class=\"data\"><thead><tr><th>set</th><th class=\"num\">points</th><th>{} temperatures [°C]</th><th class=\"num\">rates [deg/s]</th><th class=\"num\">flagged</th></tr></thead><tbody>",
        temperature_name(i)
    );
    let mut flagged: Vec<(&str, &CalibrationPoint)> = Vec::new();
    for (name, pts) in [("modelling", i.modelling), ("verification", i.verification)] {
        let groups = group_by_temperature(pts, DEFAULT_GROUP_TOL_C);
        let temps: Vec<String> = groups.iter().map(|g| fixed(g.temp_c, 1)).collect();
        let (lo, hi) = range(pts.iter().map(|p| p.rate_dps));
        let unsettled: Vec<&CalibrationPoint> = pts.iter().filter(|p| !p.temp_stable).collect();
        let _ = write!(
            o,
            "<tr><td>{name}</td><td class=\"num\">{}</td><td>{} groups: {}</td><td class=\"num\">{} … {}</td><td class=\"num\">{}</td></tr>",
            pts.len(),
            groups.len(),
            temps.join(", "),
            fixed(lo, 1),
            fixed(hi, 1),
            unsettled.len()
        );
        flagged.extend(unsettled.into_iter().map(|p| (name, p)));
    }
    o.push_str("</tbody></table>");
    if flagged.is_empty() {
        o.push_str("<p>No point is flagged: the temperature was steady over every plateau.</p>");
    } else {
        o.push_str("<p>Flagged points (temperature not settled over the plateau; kept in the fit):</p><table class=\"data\"><thead><tr><th>set</th><th class=\"num\">T [°C]</th><th class=\"num\">ω [deg/s]</th><th class=\"num\">T span [°C]</th><th class=\"num\">time [s]</th></tr></thead><tbody>");
        for (set, p) in flagged {
            let _ = write!(
                o,
                "<tr><td>{set}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{} … {}</td></tr>",
                fixed(p.temperature_c, 2),
                fixed(p.rate_dps, 3),
                fixed(p.temp_span_c, 3),
                fixed(p.t_start_s, 1),
                fixed(p.t_end_s, 1)
            );
        }
        o.push_str("</tbody></table>");
    }
    o.push_str("</section>");
}

/// K0 and u0.
pub fn nominal(o: &mut String, i: &ReportInputs<'_>) {
    o.push_str("<section><h2>Nominal calibration</h2>");
    key_values(
        o,
        "nominal",
        &[
            (
                "scale factor K0",
                format!("{} V/(deg/s)", sig_n(i.nominal.k0_v_per_dps, 6)),
            ),
            (
                "zero-rate output u0",
                format!("{} V", sig_n(i.nominal.u0_v, 6)),
            ),
            ("source", esc(&i.report.nominal.source)),
        ],
    );
    o.push_str("<p class=\"note\">The factory's linear calibration ω_c = (u − u0)/K0 (paper Eq. 2) leaves the rate error Δω = ω − ω_c (Eq. 3), which the model learns as Δω = f(u, T) and removes: ω_est = ω_c + Δω_est.</p></section>");
}

/// Scale factor, bias, nonlinearity, asymmetry and temperature coefficients.
pub fn scale_factor(o: &mut String, d: &Derived, temp: &str) {
    o.push_str("<section><h2>Scale-factor figures (modelling set, IEEE Std 952)</h2>");
    let r = match &d.scale_factor {
        Ok(r) => r,
        Err(e) => {
            let _ = write!(o, "<p>No scale-factor figures: {}.</p></section>", esc(e));
            return;
        }
    };
    o.push_str("<table class=\"data\"><thead><tr><th class=\"num\">T [°C]</th><th class=\"num\">points</th><th class=\"num\">K [mV/(deg/s)]</th><th class=\"num\">bias [V]</th><th class=\"num\">bias [deg/s]</th><th class=\"num\">nonlinearity [ppm]</th><th class=\"num\">asymmetry [ppm]</th></tr></thead><tbody>");
    for s in &r.per_temperature {
        let _ = write!(
            o,
            "<tr><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
            fixed(s.temp_c, 1),
            s.count,
            fixed(s.scale_factor_v_per_dps * 1e3, 4),
            fixed(s.bias_v, 5),
            fixed(s.bias_dps, 3),
            fixed(s.nonlinearity_ppm, 0),
            s.asymmetry_ppm.map_or("—".into(), |a| fixed(a, 0)),
        );
    }
    o.push_str("</tbody></table>");
    if let Some(c) = &r.coefficients {
        key_values(
            o,
            "coeff",
            &[
                (
                    "bias temperature coefficient",
                    format!(
                        "{} V/°C = {} (deg/s)/°C",
                        sig(c.bias_v_per_c),
                        sig(c.bias_dps_per_c)
                    ),
                ),
                (
                    "scale-factor temperature coefficient",
                    format!("{} ppm/°C", fixed(c.scale_factor_ppm_per_c, 1)),
                ),
            ],
        );
    }
    if !r.skipped_temps_c.is_empty() {
        let t: Vec<String> = r.skipped_temps_c.iter().map(|t| fixed(*t, 1)).collect();
        let _ = write!(
            o,
            "<p>Not fitted (fewer than two distinct rates): {} °C.</p>",
            t.join(", ")
        );
    }
    o.push_str("<p class=\"note\">Least-squares line u = b + K·ω per temperature. Nonlinearity: largest residual over the output span |K|·(ω_max − ω_min). Asymmetry: (K₊ − K₋)/K from the lines fitted on positive and on negative rates. Temperature coefficients: slopes over the temperatures, the scale factor's relative to its mean.</p>");
    if r.per_temperature.len() >= 2 {
        figure(
            o,
            &paper::scale_factor_vs_temperature(r, false),
            260.0,
            &format!("Scale factor K against {temp} temperature."),
        );
        figure(
            o,
            &paper::scale_factor_vs_temperature(r, true),
            260.0,
            &format!("Bias b/K against {temp} temperature."),
        );
    }
    o.push_str("</section>");
}

/// The paper's before/after table for both sets.
pub fn results(o: &mut String, i: &ReportInputs<'_>, d: &Derived) {
    o.push_str("<section><h2>Results before and after compensation</h2><div class=\"pair\">");
    let r = i.report;
    before_after(
        o,
        "Modelling set (fitting quality)",
        &r.modelling.before,
        &r.modelling.after,
        &d.modelling_reduction,
    );
    before_after(
        o,
        "Verification set (points not used in training)",
        &r.verification.before,
        &r.verification.after,
        &r.reduction_pct,
    );
    o.push_str("</div></section>");
}

/// The models compared on the same split, and their verification residuals.
pub fn comparison(o: &mut String, i: &ReportInputs<'_>) {
    let rows = &i.report.comparison;
    if rows.len() < 2 && i.other.is_none() && i.baseline.is_none() {
        return;
    }
    o.push_str("<section><h2>Comparison models</h2><p>Each model was trained on the same modelling set and tested on the same verification set.</p><table class=\"data\"><thead><tr><th>model</th><th>settings</th><th class=\"num\">CV RMS</th><th class=\"num\">modelling RMS</th><th class=\"num\">verification max</th><th class=\"num\">verification min</th><th class=\"num\">verification RMS</th><th class=\"num\">RMS reduction</th></tr></thead><tbody>");
    for row in rows {
        let mut settings = Vec::new();
        if let Some(s) = row.spread {
            settings.push(format!("spread {}", sig(s)));
        }
        if let Some(g) = row.goal {
            settings.push(format!("goal {}", sig(g)));
        }
        if let Some(n) = row.neurons {
            settings.push(format!("{n} neurons"));
        }
        if let Some(k) = row.degree {
            settings.push(format!("degree {k}"));
        }
        let primary = matches!(
            (row.method, i.model.target()),
            (Method::RbfError, crate::model_file::Target::Error)
                | (Method::RbfRate, crate::model_file::Target::Rate)
        );
        let _ = write!(
            o,
            "<tr{}><td>{}{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>{}</tr>",
            if primary { " class=\"primary\"" } else { "" },
            esc(row.method.label()),
            if primary { " (saved)" } else { "" },
            settings.join(", "),
            row.cv_rms_dps.map_or("—".into(), sig),
            sig(row.modelling_after.rms_dps),
            sig(row.verification_after.max_dps),
            sig(row.verification_after.min_dps),
            sig(row.verification_after.rms_dps),
            reduction_cell(row.reduction_pct.rms_pct)
        );
    }
    o.push_str("</tbody><tfoot><tr><td colspan=\"8\">Errors in deg/s. The rate-target network's CV RMS is of ω, the others' of Δω; both are deg/s.</td></tr></tfoot></table>");
    // Verification residuals of each model present, one series per model.
    let mut series = Vec::new();
    let res = |f: &dyn Fn(&CalibrationPoint) -> f64| -> Vec<[f64; 2]> {
        let mut v: Vec<[f64; 2]> = i
            .verification
            .iter()
            .map(|p| [p.rate_dps, p.rate_dps - f(p)])
            .collect();
        v.sort_by(|a, b| a[0].total_cmp(&b[0]));
        v
    };
    let label = |m: &crate::model_file::CalibrationModel| match m.target() {
        crate::model_file::Target::Error => Method::RbfError.label(),
        crate::model_file::Target::Rate => Method::RbfRate.label(),
    };
    let mut add = |name: &str, colour, marker, pts| {
        series.push(Series::points(name, colour, marker, pts));
    };
    let model = i.model;
    add(
        label(model),
        colour::MODELLING,
        crate::figure::Marker::Circle,
        res(&|p| model.rate_est_dps(p.voltage_v, p.temperature_c)),
    );
    if let Some(other) = i.other {
        add(
            label(other),
            colour::VERIFICATION,
            crate::figure::Marker::Triangle,
            res(&|p| other.rate_est_dps(p.voltage_v, p.temperature_c)),
        );
    }
    if let Some(poly) = i.baseline {
        let n = i.nominal;
        add(
            Method::Polynomial.label(),
            crate::figure::Rgb(40, 150, 60),
            crate::figure::Marker::Square,
            res(&|p| n.omega_c_dps(p.voltage_v) + poly.predict(p.voltage_v, p.temperature_c)),
        );
    }
    let chart = Chart {
        id: "comparison".into(),
        title: "Residual after compensation of each model, verification set".into(),
        x_label: "ω [deg/s]".into(),
        y_label: "ω − ω_est [deg/s]".into(),
        series,
        zero_line: true,
        ..Chart::default()
    };
    figure(
        o,
        &chart,
        FIGURE_PX[1],
        "Residuals ω − ω_est of the compared models at the verification points.",
    );
    o.push_str("</section>");
}

/// Which temperature the model learned on, for text: `gyro sensor` or `chamber`
/// (the model file's `provenance.temperature`), or `measured` when not recorded.
pub fn temperature_name(i: &ReportInputs<'_>) -> &'static str {
    match i.report.provenance.temperature.as_ref().map(|t| t.source) {
        Some(crate::model_file::TemperatureKind::Gyro) => "gyro sensor",
        Some(crate::model_file::TemperatureKind::Chamber) => "chamber",
        None => "measured",
    }
}

/// The figures of the paper and the Δω map.
pub fn figures(o: &mut String, i: &ReportInputs<'_>, d: &Derived) {
    let e = &d.evaluated;
    o.push_str("<section><h2>Figures</h2>");
    figure(
        o,
        &paper::error_per_temperature(e, SetRole::Modelling),
        FIGURE_PX[1],
        &format!(
            "Rate error of the nominal calibration, Δω = ω − ω_c, on the modelling set, per {} temperature (paper Fig. 8).",
            temperature_name(i)
        ),
    );
    figure(
        o,
        &paper::error_per_temperature(e, SetRole::Verification),
        FIGURE_PX[1],
        "The same on the verification set (paper Fig. 9).",
    );
    figure(
        o,
        &paper::fitting_error(e),
        FIGURE_PX[1],
        "Fitting error on the modelling set, ω − ω_est (paper Fig. 10).",
    );
    figure(
        o,
        &paper::estimated_vs_actual(e),
        FIGURE_PX[1],
        "Estimated against actual Δω at the verification points; the dashed line is Δω_est = Δω (paper Fig. 11).",
    );
    figure(
        o,
        &paper::residual_after(e),
        FIGURE_PX[1],
        "Residual after compensation on the verification set, ω − ω_est (paper Fig. 12).",
    );
    let model = i.model;
    figure(
        o,
        &paper::delta_map(e, MAP_CELLS[0], MAP_CELLS[1], |u, t| {
            model.delta_omega_est_dps(u, t)
        }),
        380.0,
        "The learned rate error Δω_est over output u and temperature T, over the range of the points; circles: modelling points, triangles: verification points.",
    );
    o.push_str("</section>");
}
