//! `fogcal tune --modelling M.csv --verification V.csv [--spreads S,S,…] [--goals
//! G,G,…] [--folds K] [--inputs raw|scaled] [--target error|rate] [--json out.json
//! [--force]]`: search spread and goal by k-fold cross-validation on the modelling
//! set and print the grid.

use std::fmt::Write as _;
use std::path::PathBuf;

use std::sync::Arc;

use anyhow::anyhow;
use fogcal::fsio::{self, Overwrite};
use fogcal::model_file::Target;
use fogcal::progress::CancelToken;
use fogcal::rbf::tune::{Samples, TuneParams, TuneResult, tune};
use fogcal::report::{training_samples, trend_plan, tune_params};
use fogcal::session::{RunKind, Session, import_run};

use super::import_args::PlateauArgs;
use super::job_args::{ModelArgs, RunArgs};

/// Arguments of `fogcal tune`.
#[derive(Debug, clap::Args)]
pub struct TuneArgs {
    #[command(flatten)]
    pub runs: RunArgs,
    #[command(flatten)]
    pub plateau: PlateauArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Spreads to try, comma-separated [default: 10 on a log grid from 2 % to 200 %
    /// of the modelling inputs' diagonal].
    #[arg(long, value_name = "S,S,…", value_delimiter = ',')]
    pub spreads: Option<Vec<f64>>,
    /// Goals to try, (deg/s)², comma-separated [default: var(target)·{1, ½, ¼, 10⁻¹, …, 10⁻⁸}].
    #[arg(long, value_name = "G,G,…", value_delimiter = ',')]
    pub goals: Option<Vec<f64>>,
    /// Also write the grid and the choice as JSON to this file.
    #[arg(long, value_name = "out.json")]
    pub json: Option<PathBuf>,
    /// Replace an existing --json file.
    #[arg(long, requires = "json")]
    pub force: bool,
}

pub fn run(args: TuneArgs) -> anyhow::Result<()> {
    let overwrite = Overwrite::from_force(args.force);
    if let Some(json) = &args.json {
        fsio::ensure_writable(json, overwrite)?;
    }
    let settings = fogcal::session::Settings {
        plateau: args.plateau.plateau_settings(),
        nominal: args.model.nominal_settings(),
        model: args.model.model_settings(),
        ..Default::default()
    };
    let mut session = Session::new(settings.clone());
    let cancel = CancelToken::new();
    for (run, inputs) in RunKind::ALL.into_iter().zip(args.runs.inputs()) {
        let imported = import_run(run, &inputs, &mut |_| {}, &cancel)?;
        session.set_run(run, Some(Arc::new(imported)));
    }
    session.refresh();
    let job = session.model_job().map_err(|e| anyhow!(e))?;
    let target: Target = settings.model.target;
    let (xm, tm) = training_samples(&job.modelling, target, &job.nominal);
    let (xv, tv) = training_samples(&job.verification, target, &job.nominal);
    let plan = trend_plan::plan(&settings.model, target, &job.nominal);
    // The grids of spreads and goals are this command's own flags.
    let params = TuneParams {
        spreads: args.spreads.clone(),
        goals: args.goals.clone(),
        trend: plan.given,
        trend_candidates: plan.candidates,
        ..tune_params(&settings.model)
    };
    let result = tune(
        &params,
        Samples {
            inputs: &xm,
            targets: &tm,
        },
        Some(Samples {
            inputs: &xv,
            targets: &tv,
        }),
        &mut |_| {},
        &cancel,
    )?;
    print!("{}", render(&result, target));
    if let Some(json) = &args.json {
        let mut bytes = serde_json::to_vec_pretty(&result)?;
        bytes.push(b'\n');
        fsio::write_atomic(json, &bytes, overwrite)?;
        println!("wrote {}", json.display());
    }
    Ok(())
}

/// The grid: one line per spread, λ and goal, the chosen one marked. `write!` into a String
/// cannot fail.
fn render(r: &TuneResult, target: Target) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{}-fold cross-validation on the modelling set, {} target (deg/s; verification for display only)",
        r.folds,
        target.as_str()
    );
    let _ = writeln!(
        o,
        "  {:>10} {:>8} {:>10} {:>10} {:>9} {:>8} {:>12} {:>12} {:>10}",
        "spread", "λ", "goal", "CV RMS", "CV SE", "neurons", "train MSE", "verif. RMS", "float32"
    );
    let _ = writeln!(
        o,
        "  (float32: the network's largest single-precision deviation, measured only where the choice depends on it)"
    );
    for (i, c) in r.cells.iter().enumerate() {
        let v = c
            .verification_rms
            .map_or_else(|| "-".into(), |v| format!("{v:.5}"));
        let mark = if i == r.best { "  <- best" } else { "" };
        let _ = writeln!(
            o,
            "  {:>10.4} {:>8.0e} {:>10.2e} {:>10.5} {:>9.5} {:>8} {:>12.3e} {:>12} {:>10}{mark}",
            c.spread,
            c.regularization,
            c.goal,
            c.cv_rms,
            c.cv_se,
            c.neurons,
            c.train_mse,
            v,
            c.f32_deviation
                .map_or_else(|| "-".into(), |d| format!("{d:.1e}"))
        );
    }
    let b = r.best_cell();
    let _ = writeln!(
        o,
        "best: spread {} goal {:e} (CV RMS {:.5} deg/s, {} neurons), λ {:e}",
        b.spread, b.goal, b.cv_rms, b.neurons, b.regularization
    );
    let _ = writeln!(o, "search: {}", r.summary());
    for w in r.warnings() {
        let _ = writeln!(o, "warning: {w}");
    }
    o
}
