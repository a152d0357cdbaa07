//! `fogcal tune --modelling M.csv --verification V.csv [--spreads S,S,…] [--goals
//! G,G,…] [--folds K] [--inputs raw|scaled] [--target error|rate] [--json out.json
//! [--force]]`: search spread and goal by k-fold cross-validation on the modelling
//! set and print the grid.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use fogcal::calib::NominalFitParams;
use fogcal::fsio::{self, Overwrite};
use fogcal::model_file::Target;
use fogcal::points::CalibrationPoint;
use fogcal::progress::CancelToken;
use fogcal::rbf::Input;
use fogcal::rbf::tune::{Samples, TuneParams, TuneResult, tune};
use fogcal::report::target_value_dps;

use super::fit::{TrainingArgs, nominal, read_sets};

/// Arguments of `fogcal tune`.
#[derive(Debug, clap::Args)]
pub struct TuneArgs {
    #[command(flatten)]
    pub data: TrainingArgs,
    /// Spreads to try, comma-separated [default: 16 on a log grid from 2 % to 200 %
    /// of the modelling inputs' diagonal].
    #[arg(long, value_name = "S,S,…", value_delimiter = ',')]
    pub spreads: Option<Vec<f64>>,
    /// Goals to try, (deg/s)², comma-separated [default: var(target)·10⁻ᵏ, k = 2…8].
    #[arg(long, value_name = "G,G,…", value_delimiter = ',')]
    pub goals: Option<Vec<f64>>,
    /// Also write the grid and the choice as JSON to this file.
    #[arg(long, value_name = "out.json")]
    pub json: Option<PathBuf>,
    /// Replace an existing --json file.
    #[arg(long, requires = "json")]
    pub force: bool,
}

fn samples(
    points: &[CalibrationPoint],
    target: Target,
    nominal: &fogcal::calib::Nominal,
) -> (Vec<Input>, Vec<f64>) {
    (
        points
            .iter()
            .map(|p| Input::new(p.voltage_v, p.temperature_c))
            .collect(),
        points
            .iter()
            .map(|p| target_value_dps(target, nominal, p))
            .collect(),
    )
}

pub fn run(args: TuneArgs) -> anyhow::Result<()> {
    let overwrite = Overwrite::from_force(args.force);
    if let Some(json) = &args.json {
        fsio::ensure_writable(json, overwrite)?;
    }
    let (modelling, verification, _) = read_sets(&args.data)?;
    let nominal = match nominal(&args.data)? {
        Some(n) => n,
        None => {
            NominalFitParams::new()
                .fit(&modelling)
                .context("nominal calibration on the modelling points")?
                .nominal
        }
    };
    let target: Target = args.data.target.into();
    let (xm, tm) = samples(&modelling, target, &nominal);
    let (xv, tv) = samples(&verification, target, &nominal);
    let params = TuneParams {
        spreads: args.spreads.clone(),
        goals: args.goals.clone(),
        folds: Some(args.data.folds),
        max_neurons: args.data.max_neurons,
        inputs: args.data.inputs.into(),
        ..TuneParams::default()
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
        &CancelToken::new(),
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

/// The grid: one line per spread and goal, the best marked. `write!` into a String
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
        "  {:>10} {:>10} {:>10} {:>8} {:>12} {:>12}",
        "spread", "goal", "CV RMS", "neurons", "train MSE", "verif. RMS"
    );
    for (i, c) in r.cells.iter().enumerate() {
        let v = c
            .verification_rms
            .map_or_else(|| "-".into(), |v| format!("{v:.5}"));
        let mark = if i == r.best { "  <- best" } else { "" };
        let _ = writeln!(
            o,
            "  {:>10.4} {:>10.2e} {:>10.5} {:>8} {:>12.3e} {:>12}{mark}",
            c.spread, c.goal, c.cv_rms, c.neurons, c.train_mse, v
        );
    }
    let b = r.best_cell();
    let _ = writeln!(
        o,
        "best: spread {} goal {:e} (CV RMS {:.5} deg/s, {} neurons)",
        b.spread, b.goal, b.cv_rms, b.neurons
    );
    o
}
