//! Fit, evaluate and compare: the one pipeline the CLI and the workbench share.

use super::spec::{FitStage, ModelSettings, NominalSource, POLY_MAX_DEGREE, ReportError, Sources};
use super::target_value_dps;
use super::trend_plan;
use super::{
    Method, MethodReport, ModelSummary, NominalSummary, Report, ReportProvenance, SetReport,
    Setting, TuningReport,
};
use crate::calib::{ErrorStats, Nominal, Reduction};
use crate::model_file::{CalibrationModel, Provenance, Target};
use crate::points::CalibrationPoint;
use crate::poly::{DegreeChoice, PolyModel, PolyParams, choose_degree};
use crate::progress::CancelToken;
use crate::rbf::tune::TrendCell;
use crate::rbf::tune::{Samples, TuneParams, TuneResult, tune};
use crate::rbf::{Input, RbfModel, RbfParams};
use crate::trend::TrendSpec;

/// The pipeline's results: the model to save, and, when the comparison was asked for,
/// the other target's model and the polynomial baseline; and the report.
#[derive(Clone, Debug, PartialEq)]
pub struct FitOutcome {
    /// The model of `ModelSettings::target`, with provenance, ready to save.
    pub model: CalibrationModel,
    /// The trained network of that model, with its training record.
    pub network: RbfModel,
    /// The model of the other target, trained the same way (with
    /// [`ModelSettings::compare`]).
    pub other: Option<CalibrationModel>,
    /// The polynomial baseline on Δω (with [`ModelSettings::compare`]).
    pub baseline: Option<PolyModel>,
    /// Residuals ω − ω̂ of the saved model at the verification points, deg/s.
    pub verification_residuals_dps: Vec<f64>,
    /// The report.
    pub report: Report,
}

fn inputs_of(points: &[CalibrationPoint]) -> Vec<Input> {
    points
        .iter()
        .map(|p| Input::new(p.voltage_v, p.temperature_c))
        .collect()
}

/// The network inputs (u, T) and targets (deg/s) of `target` at `points`: what the
/// networks train and are scored on.
pub fn training_samples(
    points: &[CalibrationPoint],
    target: Target,
    nominal: &Nominal,
) -> (Vec<Input>, Vec<f64>) {
    let t = points
        .iter()
        .map(|p| target_value_dps(target, nominal, p))
        .collect();
    (inputs_of(points), t)
}

/// Residuals ω − ω̂ of `model` at `points`, deg/s.
fn residuals(model: &CalibrationModel, points: &[CalibrationPoint]) -> Vec<f64> {
    points
        .iter()
        .map(|p| p.rate_dps - model.rate_est_dps(p.voltage_v, p.temperature_c))
        .collect()
}

/// The search `spec` asks for, trend aside: a given setting is a one-value grid, an
/// `auto` one the default grid.
pub fn tune_params(spec: &ModelSettings) -> TuneParams {
    let only = |s: Setting| match s {
        Setting::Given(v) => Some(vec![v]),
        Setting::Auto => None,
    };
    TuneParams {
        spreads: only(spec.spread),
        goals: only(spec.goal),
        regularizations: only(spec.regularization),
        folds: Some(spec.folds),
        max_neurons: spec.max_neurons,
        inputs: spec.inputs,
        ..TuneParams::default()
    }
}

/// One target's network, trained (after a search if a setting is `auto`).
struct Trained {
    fit: RbfModel,
    model: CalibrationModel,
    tuning: Option<TuneResult>,
    /// The candidate trends alone, when `auto` scored them without a network search.
    trend_cells: Vec<TrendCell>,
}

/// The points and where they came from.
struct Data<'a> {
    modelling: &'a [CalibrationPoint],
    verification: &'a [CalibrationPoint],
    sources: &'a Sources,
}

fn train_target(
    spec: &ModelSettings,
    target: Target,
    nominal: Nominal,
    data: &Data<'_>,
    progress: &mut dyn FnMut(FitStage),
    cancel: &CancelToken,
) -> Result<Trained, ReportError> {
    let Data {
        modelling,
        verification,
        sources,
    } = *data;
    let (x, t) = training_samples(modelling, target, &nominal);
    let plan = trend_plan::plan(spec, target, &nominal);
    let (spread, goal, regularization, tuning, trend, trend_cells) =
        match (spec.spread, spec.goal, spec.regularization) {
            (Setting::Given(spread), Setting::Given(goal), lambda) => {
                let lambda = match lambda {
                    Setting::Given(l) => l,
                    Setting::Auto => crate::rbf::tune::RIDGE_FLOOR,
                };
                let (trend, cells) = trend_plan::choose(&plan, &tune_params(spec), &x, &t)?;
                (spread, goal, lambda, None, trend, cells)
            }
            _ => {
                let (xv, tv) = training_samples(verification, target, &nominal);
                let params = TuneParams {
                    trend: plan.given,
                    trend_candidates: plan.candidates.clone(),
                    ..tune_params(spec)
                };
                let result = tune(
                    &params,
                    Samples {
                        inputs: &x,
                        targets: &t,
                    },
                    Some(Samples {
                        inputs: &xv,
                        targets: &tv,
                    }),
                    &mut |p| progress(FitStage::Tuning(target, p)),
                    cancel,
                )
                .map_err(|source| ReportError::Tune {
                    target: target.as_str(),
                    source,
                })?;
                let best = *result.best_cell();
                match result.trend_alone.map(|i| result.trends[i].trend) {
                    // The trend alone beat every network on the searched trend: that
                    // trend with the network's smallest goal, what leaves it alone.
                    Some(alone) => {
                        let goal = trend_alone_goal(alone, &x, &t)?;
                        (
                            best.spread,
                            goal,
                            best.regularization,
                            Some(result),
                            Some(alone),
                            Vec::new(),
                        )
                    }
                    None => {
                        let trend = result.trend;
                        (
                            best.spread,
                            best.goal,
                            best.regularization,
                            Some(result),
                            trend,
                            Vec::new(),
                        )
                    }
                }
            }
        };
    let mut params = RbfParams::new()
        .spread(spread)
        .goal(goal)
        .regularization(regularization)
        .inputs(spec.inputs)
        .trend(trend);
    if let Some(n) = spec.max_neurons {
        params = params.max_neurons(n);
    }
    let fit = params
        .check()?
        .fit(&x, &t, |p| progress(FitStage::Training(target, p)), cancel)
        .map_err(|source| ReportError::Fit {
            target: target.as_str(),
            source,
        })?;
    let mut provenance = Provenance::of_fit(sources.input_files.clone(), fit.training());
    provenance.split = sources.split.clone();
    provenance.temperature = sources.temperature.clone();
    let model = CalibrationModel::from_fit(target, &fit, nominal, provenance)?;
    Ok(Trained {
        fit,
        model,
        tuning,
        trend_cells,
    })
}

/// The goal at which a network on `trend` adds next to nothing: the variance of what
/// the trend leaves, the top of the search's goal grid.
fn trend_alone_goal(trend: TrendSpec, x: &[Input], t: &[f64]) -> Result<f64, ReportError> {
    let xy: Vec<[f64; 2]> = x.iter().map(|p| [p.voltage_v, p.temperature_c]).collect();
    let fitted = trend.fit(&xy, t)?;
    let left: Vec<f64> = xy
        .iter()
        .zip(t)
        .map(|(p, y)| y - fitted.predict(p[0], p[1]))
        .collect();
    Ok(crate::rbf::tune::default_goals(&left)
        .into_iter()
        .fold(0.0, f64::max))
}

/// Train the `settings.target` network on `modelling` (after a settings search where a
/// setting is `auto`), and with [`ModelSettings::compare`] the other target's network
/// and the polynomial baseline too; evaluate them on both sets against the nominal
/// calibration `nominal` (from `nominal_source`).
#[allow(clippy::too_many_arguments)]
pub fn fit_and_report(
    spec: &ModelSettings,
    nominal: Nominal,
    nominal_source: NominalSource,
    modelling: &[CalibrationPoint],
    verification: &[CalibrationPoint],
    sources: &Sources,
    progress: &mut dyn FnMut(FitStage),
    cancel: &CancelToken,
) -> Result<FitOutcome, ReportError> {
    if modelling.is_empty() {
        return Err(ReportError::EmptySet("modelling"));
    }
    if verification.is_empty() {
        return Err(ReportError::EmptySet("verification"));
    }
    let before_m = ErrorStats::of_delta_omega(&nominal, modelling)?;
    let before_v = ErrorStats::of_delta_omega(&nominal, verification)?;
    let data = Data {
        modelling,
        verification,
        sources,
    };
    let main = train_target(spec, spec.target, nominal, &data, progress, cancel)?;
    let compared = if spec.compare {
        let other_target = match spec.target {
            Target::Error => Target::Rate,
            Target::Rate => Target::Error,
        };
        let other = train_target(spec, other_target, nominal, &data, progress, cancel)?;
        progress(FitStage::Baseline);
        let xm: Vec<[f64; 2]> = modelling
            .iter()
            .map(|p| [p.voltage_v, p.temperature_c])
            .collect();
        let dm = nominal.delta_omegas_dps(modelling);
        // The error target's trend search already scored every polynomial degree on
        // these Δω samples: the baseline takes the best of them rather than
        // cross-validating the degrees a second time.
        let error_side = match spec.target {
            Target::Error => &main,
            Target::Rate => &other,
        };
        let choice = match polynomial_choice(error_side) {
            Some(c) => c,
            None => choose_degree(&xm, &dm, POLY_MAX_DEGREE, spec.folds.min(modelling.len()))?,
        };
        let baseline = PolyParams::new(choice.degree).fit(&xm, &dm)?;
        Some((other, baseline, choice))
    } else {
        None
    };

    let row = |method: Method, res_m: &[f64], res_v: &[f64]| -> Result<MethodReport, ReportError> {
        let verification_after = ErrorStats::from_errors_dps(res_v)?;
        Ok(MethodReport {
            method,
            spread: None,
            goal: None,
            neurons: None,
            degree: None,
            cv_rms_dps: None,
            modelling_after: ErrorStats::from_errors_dps(res_m)?,
            verification_after,
            reduction_pct: Reduction::between(&before_v, &verification_after)?,
        })
    };
    let rbf_row = |t: &Trained| -> Result<MethodReport, ReportError> {
        let method = match t.model.target() {
            Target::Error => Method::RbfError,
            Target::Rate => Method::RbfRate,
        };
        let tr = t.fit.training();
        Ok(MethodReport {
            spread: Some(tr.spread),
            goal: Some(tr.goal),
            neurons: Some(t.fit.neurons()),
            cv_rms_dps: t.tuning.as_ref().map(|r| r.best_cell().cv_rms),
            ..row(
                method,
                &residuals(&t.model, modelling),
                &residuals(&t.model, verification),
            )?
        })
    };
    let mut comparison = Vec::new();
    if let Some((other, baseline, choice)) = &compared {
        let (error_side, rate_side) = match spec.target {
            Target::Error => (&main, other),
            Target::Rate => (other, &main),
        };
        comparison.push(rbf_row(error_side)?);
        comparison.push(rbf_row(rate_side)?);
        let poly_residuals = |points: &[CalibrationPoint]| -> Vec<f64> {
            points
                .iter()
                .map(|p| {
                    nominal.delta_omega_dps(p) - baseline.predict(p.voltage_v, p.temperature_c)
                })
                .collect()
        };
        comparison.push(MethodReport {
            degree: Some(choice.degree),
            cv_rms_dps: choice.cv_rms.get(choice.degree).copied().flatten(),
            ..row(
                Method::Polynomial,
                &poly_residuals(modelling),
                &poly_residuals(verification),
            )?
        });
    }

    let res_m = residuals(&main.model, modelling);
    let res_v = residuals(&main.model, verification);
    let after_m = ErrorStats::from_errors_dps(&res_m)?;
    let after_v = ErrorStats::from_errors_dps(&res_v)?;
    let reduction = Reduction::between(&before_v, &after_v)?;
    let tr = main.fit.training();
    let report = Report {
        model: ModelSummary {
            target: spec.target,
            inputs: spec.inputs,
            spread: tr.spread,
            goal: tr.goal,
            neurons: main.fit.neurons(),
            train_mse: tr.train_mse,
            max_neurons: tr.max_neurons,
            stop: tr.stop,
            min_norm: tr.min_norm,
            spread_source: spec.spread.source().into(),
            goal_source: spec.goal.source().into(),
            regularization: tr.regularization,
            regularization_source: spec.regularization.source().into(),
            trend_degree: main.fit.trend().map(|p| p.degree()),
            trend_family: main.fit.trend().map(|p| p.family().to_owned()),
            trend_source: spec.trend.source().into(),
            health: main.model.health().copied(),
        },
        nominal: NominalSummary {
            k0_v_per_dps: nominal.k0_v_per_dps,
            u0_v: nominal.u0_v,
            source: nominal_source.as_str().into(),
        },
        modelling: SetReport {
            points: modelling.len(),
            before: before_m,
            after: after_m,
        },
        verification: SetReport {
            points: verification.len(),
            before: before_v,
            after: after_v,
        },
        reduction_pct: reduction,
        comparison,
        tuning: std::iter::once(&main)
            .chain(compared.as_ref().map(|(other, _, _)| other))
            .filter_map(|t| {
                t.tuning.clone().map(|result| TuningReport {
                    target: t.model.target(),
                    result,
                })
            })
            .collect(),
        extrapolation: super::Extrapolation::of(modelling, verification),
        provenance: ReportProvenance {
            input_files: sources.input_files.clone(),
            split: sources.split.clone(),
            temperature: sources.temperature.clone(),
            fogcal_version: env!("CARGO_PKG_VERSION").into(),
        },
        uncertainty: None,
        conformity: None,
    };
    let m = &main.model;
    let mut provenance = m.provenance().clone();
    provenance.statistics = statistics_record(&report);
    let model = CalibrationModel::from_parts(
        m.target(),
        m.inputs().clone(),
        m.network().clone(),
        m.trend().cloned(),
        *m.nominal(),
        provenance,
    )?;
    Ok(FitOutcome {
        model,
        network: main.fit,
        other: compared.as_ref().map(|(other, _, _)| other.model.clone()),
        baseline: compared.map(|(_, baseline, _)| baseline),
        verification_residuals_dps: res_v,
        report,
    })
}

/// The polynomial degrees of an `auto` trend search, as a [`DegreeChoice`] (the best
/// by CV), when the search scored several.
fn polynomial_choice(t: &Trained) -> Option<DegreeChoice> {
    let cells = t
        .tuning
        .as_ref()
        .map_or(t.trend_cells.as_slice(), |r| r.trends.as_slice());
    // A given trend is one cell: the baseline then chooses its own degree.
    let polynomials = cells
        .iter()
        .filter(|c| matches!(c.trend, TrendSpec::Polynomial(_)))
        .count();
    if polynomials < 2 {
        return None;
    }
    let mut cv_rms = vec![None; POLY_MAX_DEGREE + 1];
    for c in cells {
        if let TrendSpec::Polynomial(d) = c.trend
            && d <= POLY_MAX_DEGREE
        {
            cv_rms[d] = c.cv_rms;
        }
    }
    let degree = cv_rms
        .iter()
        .enumerate()
        .filter_map(|(d, r)| r.map(|r| (d, r)))
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))?
        .0;
    Some(DegreeChoice {
        degree,
        cv_rms,
        folds: t.tuning.as_ref().map_or(0, |r| r.folds),
    })
}

/// What the model file's `provenance.statistics` records: the report's figures for
/// the saved model, where spread and goal came from, and the search that chose them.
fn statistics_record(r: &Report) -> serde_json::Value {
    serde_json::json!({
        "modelling": r.modelling,
        "verification": r.verification,
        "reduction_pct": r.reduction_pct,
        "spread_source": r.model.spread_source,
        "goal_source": r.model.goal_source,
        "tuning": r.tuning.iter().find(|t| t.target == r.model.target).map(|t| {
            let best = t.result.best_cell();
            serde_json::json!({
                "folds": t.result.folds,
                "spreads": t.result.spreads,
                "goals": t.result.goals,
                "spread": best.spread,
                "goal": best.goal,
                "cv_rms_dps": best.cv_rms,
            })
        }),
    })
}
