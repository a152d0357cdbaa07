//! The calibration figures, as [`Chart`]s built from library data: the paper's
//! Figs. 6–12 (Zhang et al., Sensors 2015), the learned Δω over (u, T), the
//! cross-validation curve of a settings search, the training curve and the
//! scale-factor figures against temperature. Per-temperature curves are coloured on the
//! cold → hot ramp and named by their chamber temperature.

use super::colour::{self, ON_MAP, REFERENCE, set_colour, set_marker};
use super::data::{Evaluated, EvaluatedPoint};
use super::{Chart, Heatmap, Marker, Series};
use crate::calib::ScaleFactorReport;
use crate::points::SetRole;
use crate::rbf::TrainingRecord;
use crate::rbf::tune::TuneResult;

/// Per-temperature curves of `set` (both when `None`): what to plot for a point.
fn per_temperature(
    e: &Evaluated,
    set: Option<SetRole>,
    coord: impl Fn(&EvaluatedPoint) -> Option<[f64; 2]>,
    lines: bool,
) -> Vec<Series> {
    let (lo, hi) = e.temp_range_c();
    let mut out = Vec::new();
    for (g, &t) in e.temps_c.iter().enumerate() {
        let pts: Vec<[f64; 2]> = e.curve(set, g).iter().filter_map(&coord).collect();
        if pts.is_empty() {
            continue;
        }
        let name = format!("{} °C", super::axis::format_tick(t, 1));
        let mut s = Series::lines_and_points(name, colour::temperature(t, lo, hi), pts);
        s.line = lines;
        out.push(s);
    }
    out
}

fn chart(id: &str, title: String, x: &str, y: &str) -> Chart {
    Chart {
        id: id.into(),
        title,
        x_label: x.into(),
        y_label: y.into(),
        ..Chart::default()
    }
}

/// Figs. 8 and 9: the rate error Δω = ω − ω_c against ω per temperature, for one set.
pub fn error_per_temperature(e: &Evaluated, set: SetRole) -> Chart {
    let (id, name) = match set {
        SetRole::Modelling => ("fig8", "Fig. 8 — rate error Δω of the modelling set"),
        SetRole::Verification => ("fig9", "Fig. 9 — rate error Δω of the verification set"),
    };
    Chart {
        series: per_temperature(e, Some(set), |p| Some([p.rate_dps, p.delta_dps()]), true),
        legend_title: Some("chamber T".into()),
        zero_line: true,
        ..chart(id, name.into(), "ω [deg/s]", "Δω [deg/s]")
    }
}

/// The residual ω − ω̂ against ω per temperature on one set.
fn residual(e: &Evaluated, set: SetRole, id: &str, title: &str) -> Chart {
    Chart {
        // Markers only: a line joining residuals at neighbouring rates means nothing,
        // and near 0 deg/s, where the rates are dense, it hides the points.
        series: per_temperature(
            e,
            Some(set),
            |p| Some([p.rate_dps, p.residual_dps()?]),
            false,
        ),
        legend_title: Some("chamber T".into()),
        zero_line: true,
        ..chart(id, title.into(), "ω [deg/s]", "ω − ω_est [deg/s]")
    }
}

/// Fig. 10: the fitting error on the modelling set, Δω − Δω̂ = ω − ω̂.
pub fn fitting_error(e: &Evaluated) -> Chart {
    residual(
        e,
        SetRole::Modelling,
        "fig10",
        "Fig. 10 — fitting error on the modelling set (ω − ω_est)",
    )
}

/// Fig. 12: the residual after compensation on the verification set, ω − ω̂.
pub fn residual_after(e: &Evaluated) -> Chart {
    residual(
        e,
        SetRole::Verification,
        "fig12",
        "Fig. 12 — residual after compensation, verification set",
    )
}

/// Fig. 11: the estimated Δω̂ against the actual Δω at the verification points, with
/// the ideal line Δω̂ = Δω.
pub fn estimated_vs_actual(e: &Evaluated) -> Chart {
    let (lo, hi) = e
        .points
        .iter()
        .map(EvaluatedPoint::delta_dps)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), d| {
            (a.min(d), b.max(d))
        });
    let mut series = Vec::new();
    if lo <= hi {
        series.push(Series::reference(
            "ideal Δω_est = Δω",
            REFERENCE,
            vec![[lo, lo], [hi, hi]],
        ));
    }
    series.extend(per_temperature(
        e,
        Some(SetRole::Verification),
        |p| Some([p.delta_dps(), p.delta_est_dps()?]),
        false,
    ));
    Chart {
        series,
        legend_title: Some("chamber T".into()),
        ..chart(
            "fig11",
            "Fig. 11 — estimated against actual Δω, verification set".into(),
            "actual Δω [deg/s]",
            "estimated Δω_est [deg/s]",
        )
    }
}

/// Figs. 6 and 7 at one temperature group: the output u against ω (`against_error`
/// false) or against Δω, both sets.
pub fn output_at_temperature(e: &Evaluated, group: usize, against_error: bool) -> Chart {
    let t = e.temps_c.get(group).copied().unwrap_or(f64::NAN);
    let curve = e.curve(None, group);
    let x = |p: &EvaluatedPoint| {
        if against_error {
            p.delta_dps()
        } else {
            p.rate_dps
        }
    };
    let mut series: Vec<Series> = [SetRole::Modelling, SetRole::Verification]
        .into_iter()
        .map(|set| {
            Series::points(
                set.as_str(),
                set_colour(set),
                set_marker(set),
                curve
                    .iter()
                    .filter(|p| p.set == set)
                    .map(|p| [x(p), p.voltage_v])
                    .collect(),
            )
        })
        .collect();
    if !against_error {
        series.insert(
            0,
            Series::reference(
                "u(ω)",
                REFERENCE,
                curve.iter().map(|p| [p.rate_dps, p.voltage_v]).collect(),
            ),
        );
    }
    let (id, title, xl) = if against_error {
        (
            "fig7",
            format!("Fig. 7 — output u against rate error Δω at {t:.1} °C"),
            "Δω [deg/s]",
        )
    } else {
        (
            "fig6",
            format!("Fig. 6 — output u against rate ω at {t:.1} °C"),
            "ω [deg/s]",
        )
    };
    Chart {
        series,
        ..chart(id, title, xl, "u [V]")
    }
}

/// The learned Δω̂ over (u, T), sampled at the centres of a `cols × rows` grid over the
/// points' range, with the points of both sets on top.
pub fn delta_map(
    e: &Evaluated,
    cols: usize,
    rows: usize,
    delta_est_dps: impl Fn(f64, f64) -> f64,
) -> Chart {
    let mut c = chart(
        "delta_map",
        "Learned rate error Δω_est over (u, T), with the points".into(),
        "u [V]",
        "T [°C]",
    );
    let Some((u, t)) = e.input_box() else {
        return c;
    };
    let (cols, rows) = (cols.max(1), rows.max(1));
    let du = (u[1] - u[0]) / cols as f64;
    let dt = (t[1] - t[0]) / rows as f64;
    let mut values = Vec::with_capacity(cols * rows);
    for r in 0..rows {
        let tc = t[0] + (r as f64 + 0.5) * dt;
        for k in 0..cols {
            values.push(delta_est_dps(u[0] + (k as f64 + 0.5) * du, tc));
        }
    }
    let scale = values.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1e-9);
    c.heatmap = Some(Heatmap {
        x0: u[0],
        dx: du,
        y0: t[0],
        dy: dt,
        cols,
        rows,
        values,
        scale,
        label: "Δω_est [deg/s]".into(),
    });
    c.series = [SetRole::Modelling, SetRole::Verification]
        .into_iter()
        .zip(ON_MAP)
        .map(|(set, colour)| {
            Series::points(
                set.as_str(),
                colour,
                set_marker(set),
                e.points
                    .iter()
                    .filter(|p| p.set == set)
                    .map(|p| [p.voltage_v, p.temp_c])
                    .collect(),
            )
        })
        .collect();
    c
}

/// The cross-validation curve of a settings search: CV RMS against spread, one curve
/// per goal (log axes), the chosen setting marked.
pub fn cv_curve(r: &TuneResult, target_unit: &str) -> Chart {
    let n = r.goals.len().max(1);
    let mut series: Vec<Series> = r
        .goals
        .iter()
        .enumerate()
        .map(|(g, goal)| {
            let colour = colour::temperature(g as f64, 0.0, (n - 1).max(1) as f64);
            Series::lines_and_points(
                format!("goal {goal:.1e}"),
                colour,
                r.curve(g).map(|c| [c.spread, c.cv_rms]).collect(),
            )
        })
        .collect();
    let best = r.best_cell();
    series.push(Series {
        emphasis: true,
        ..Series::points(
            format!("chosen: spread {:.3}", best.spread),
            colour::CHOSEN,
            Marker::Diamond,
            vec![[best.spread, best.cv_rms]],
        )
    });
    Chart {
        series,
        log_x: true,
        log_y: true,
        ..chart(
            "cv_curve",
            format!(
                "Cross-validation ({} folds): RMS of held-out residuals against spread",
                r.folds
            ),
            "spread (network input units)",
            &format!("CV RMS [{target_unit}]"),
        )
    }
}

/// The training curve: training MSE against neurons (log y), with the goal.
pub fn training_curve(t: &TrainingRecord) -> Chart {
    let pts: Vec<[f64; 2]> = t
        .mse_history
        .iter()
        .enumerate()
        .map(|(k, &m)| [k as f64, m])
        .collect();
    let last = pts.len().saturating_sub(1) as f64;
    let mut mse = Series::lines_and_points("training MSE", colour::MODELLING, pts);
    mse.marker = None;
    Chart {
        series: vec![
            mse,
            Series::reference(
                format!("goal {:.1e}", t.goal),
                REFERENCE,
                vec![[0.0, t.goal], [last.max(1.0), t.goal]],
            ),
        ],
        log_y: true,
        ..chart(
            "mse_neurons",
            "Training: MSE against neurons added".into(),
            "neurons",
            "MSE [(deg/s)²]",
        )
    }
}

/// Scale factor K (`bias` false) or bias b/K (`bias` true) against temperature.
pub fn scale_factor_vs_temperature(r: &ScaleFactorReport, bias: bool) -> Chart {
    let pts: Vec<[f64; 2]> = r
        .per_temperature
        .iter()
        .map(|s| {
            [
                s.temp_c,
                if bias {
                    s.bias_dps
                } else {
                    s.scale_factor_v_per_dps * 1e3
                },
            ]
        })
        .collect();
    let (id, title, y, name) = if bias {
        (
            "sf_bias",
            "Bias against temperature",
            "bias b/K [deg/s]",
            "bias",
        )
    } else {
        (
            "sf_k",
            "Scale factor against temperature",
            "K [mV/(deg/s)]",
            "scale factor",
        )
    };
    Chart {
        series: vec![Series::lines_and_points(name, colour::MODELLING, pts)],
        ..chart(id, title.into(), "T [°C]", y)
    }
}

/// The split: the points of each set by rate and temperature (`delta` `None`), or
/// their Δω of the nominal calibration against rate.
pub fn sets(
    points: &[crate::points::CalibrationPoint],
    delta: Option<crate::calib::Nominal>,
) -> Chart {
    let series = [SetRole::Modelling, SetRole::Verification]
        .into_iter()
        .map(|set| {
            let pts = points
                .iter()
                .filter(|p| p.set == Some(set))
                .map(|p| match delta {
                    Some(n) => [p.rate_dps, n.delta_omega_dps(p)],
                    None => [p.rate_dps, p.temperature_c],
                })
                .collect();
            Series::points(set.as_str(), set_colour(set), set_marker(set), pts)
        })
        .collect();
    match delta {
        Some(_) => Chart {
            series,
            zero_line: true,
            ..chart(
                "split_delta",
                "Δω of the nominal calibration, by set".into(),
                "ω [deg/s]",
                "Δω [deg/s]",
            )
        },
        None => Chart {
            series,
            ..chart(
                "split_rate_temp",
                "Points by set".into(),
                "ω [deg/s]",
                "T [°C]",
            )
        },
    }
}
