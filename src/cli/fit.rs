//! `fogcal fit --modelling M.csv --verification V.csv --spread S --goal G
//! [--max-neurons N] [--inputs raw|scaled] [--target error|rate] [--k0 K --u0 U]
//! --out model.json [--report report.json] [--force]`: train the compensation model,
//! print the paper's before/after table with the comparison of methods, and save.
//!
//! M and V are points files, or raw turntable logs: those are turned into points
//! first, exactly as `fogcal points` would (same column and plateau flags, and
//! `--modelling-thermostat`/`--verification-thermostat` for the chamber logs).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use fogcal::calib::{Nominal, SplitStrategy};
use fogcal::fsio::{self, Overwrite};
use fogcal::model_file::{InputFile, Target};
use fogcal::points::table::{is_points_file, read_points_file};
use fogcal::points::{CalibrationPoint, SetRole};
use fogcal::progress::CancelToken;
use fogcal::rbf::InputMode;
use fogcal::report::{FitSpec, FitStage, Setting, Sources, fit_and_report, render_table};

use super::import_args::{MappingArgs, PlateauArgs, extract_from_logs};

/// Input scaling, as named on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InputsArg {
    /// No scaling, as MATLAB's newrb (spread in mixed V/°C units).
    Raw,
    /// u and T each mapped to [−1, 1] by the modelling set's range.
    Scaled,
}

impl From<InputsArg> for InputMode {
    fn from(a: InputsArg) -> Self {
        match a {
            InputsArg::Raw => InputMode::Raw,
            InputsArg::Scaled => InputMode::Scaled,
        }
    }
}

/// Network target, as named on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TargetArg {
    /// The angular-rate error Δω (the paper's method).
    Error,
    /// The angular rate ω directly (the paper's ref. [3]).
    Rate,
}

impl From<TargetArg> for Target {
    fn from(a: TargetArg) -> Self {
        match a {
            TargetArg::Error => Target::Error,
            TargetArg::Rate => Target::Rate,
        }
    }
}

/// The data and settings shared by `fogcal fit` and `fogcal tune`.
#[derive(Debug, clap::Args)]
pub struct TrainingArgs {
    /// Modelling points (from `fogcal points` or `fogcal split`), or the modelling
    /// run's raw turntable log. A points file with a `set` column contributes its
    /// modelling points.
    #[arg(long, value_name = "M.csv")]
    pub modelling: PathBuf,
    /// Verification points, or the verification run's raw turntable log. A points
    /// file with a `set` column contributes its verification points (so one split
    /// file may be given to both flags).
    #[arg(long, value_name = "V.csv")]
    pub verification: PathBuf,
    /// Thermostat log of the modelling run, when --modelling is a raw turntable log
    /// (its chamber temperature is used if the log has no gyro temperature column).
    #[arg(long, value_name = "F")]
    pub modelling_thermostat: Option<PathBuf>,
    /// Thermostat log of the verification run, when --verification is a raw log.
    #[arg(long, value_name = "F")]
    pub verification_thermostat: Option<PathBuf>,
    #[command(flatten)]
    pub mapping: MappingArgs,
    #[command(flatten)]
    pub plateau: PlateauArgs,
    /// Most neurons to add [default: one per modelling point].
    #[arg(long, value_name = "N")]
    pub max_neurons: Option<usize>,
    /// Input scaling.
    #[arg(long, value_enum, default_value = "scaled")]
    pub inputs: InputsArg,
    /// What the network learns.
    #[arg(long, value_enum, default_value = "error")]
    pub target: TargetArg,
    /// Nominal scale factor K0, V per deg/s (with --u0) [default: fitted on the
    /// modelling points with |rate| ≤ 10 deg/s at the temperature nearest 20 °C].
    #[arg(long, value_name = "K", requires = "u0", allow_negative_numbers = true)]
    pub k0: Option<f64>,
    /// Zero-rate output u0, V (with --k0).
    #[arg(long, value_name = "U", requires = "k0", allow_negative_numbers = true)]
    pub u0: Option<f64>,
    /// Folds of the cross-validations (settings search, polynomial degree).
    #[arg(long, value_name = "K", default_value_t = fogcal::rbf::tune::DEFAULT_FOLDS)]
    pub folds: usize,
}

/// Arguments of `fogcal fit`.
#[derive(Debug, clap::Args)]
pub struct FitArgs {
    #[command(flatten)]
    pub data: TrainingArgs,
    /// Spread (distance at which a neuron's output is 0.5, network input units), or
    /// `auto` to choose it by cross-validation on the modelling set. The paper: 0.96.
    #[arg(long, value_name = "S|auto", allow_negative_numbers = true)]
    pub spread: Setting,
    /// Mean squared error goal, (deg/s)², or `auto`. The paper: 5e-6.
    #[arg(long, value_name = "G|auto", allow_negative_numbers = true)]
    pub goal: Setting,
    /// Where to write the model file.
    #[arg(long, value_name = "model.json")]
    pub out: PathBuf,
    /// Where to write the JSON report.
    #[arg(long, value_name = "report.json")]
    pub report: Option<PathBuf>,
    /// Replace existing --out and --report files.
    #[arg(long)]
    pub force: bool,
}

/// The points of `role` in a points file (all of them when it has no `set` column),
/// or every point extracted from a raw turntable log (with `thermostat`), and the
/// files' SHA-256.
pub fn read_set(
    path: &Path,
    thermostat: Option<&Path>,
    role: SetRole,
    data: &TrainingArgs,
) -> anyhow::Result<(Vec<CalibrationPoint>, Vec<InputFile>)> {
    let digest = |role: &str, path: &Path| {
        InputFile::hash(role, path).with_context(|| format!("{}: cannot read", path.display()))
    };
    let is_points =
        is_points_file(path).with_context(|| format!("{}: cannot read", path.display()))?;
    if !is_points {
        let params = data.plateau.params()?;
        let extraction = extract_from_logs(path, thermostat, &data.mapping, params, &mut |_| {})?;
        let points = extraction.points;
        eprintln!(
            "{}: {} calibration points extracted from the raw log",
            path.display(),
            points.len()
        );
        let mut files = vec![digest(role.as_str(), path)?];
        if let Some(t) = thermostat {
            files.push(digest(&format!("{}_thermostat", role.as_str()), t)?);
        }
        return Ok((points, files));
    }
    if let Some(t) = thermostat {
        bail!(
            "--{}-thermostat {}: {} is a points file, whose temperatures are already set; \
             a thermostat log goes with a raw turntable log",
            role.as_str(),
            t.display(),
            path.display()
        );
    }
    let points = read_points_file(path)?;
    let total = points.len();
    let chosen: Vec<CalibrationPoint> = points
        .into_iter()
        .filter(|p| p.set.is_none_or(|s| s == role))
        .collect();
    if chosen.is_empty() {
        bail!(
            "{}: none of its {total} points is a {} point (its `set` column marks them all otherwise)",
            path.display(),
            role.as_str()
        );
    }
    Ok((chosen, vec![digest(role.as_str(), path)?]))
}

/// The modelling and verification points, and where they came from.
pub fn read_sets(
    data: &TrainingArgs,
) -> anyhow::Result<(Vec<CalibrationPoint>, Vec<CalibrationPoint>, Sources)> {
    let (modelling, mut files) = read_set(
        &data.modelling,
        data.modelling_thermostat.as_deref(),
        SetRole::Modelling,
        data,
    )?;
    let (verification, vfiles) = read_set(
        &data.verification,
        data.verification_thermostat.as_deref(),
        SetRole::Verification,
        data,
    )?;
    // Two files are two runs (the paper's scheme); one file was split by `fogcal
    // split`, whose strategy its header comment records.
    let split = (files[0].sha256 != vfiles[0].sha256).then_some(SplitStrategy::SeparateRuns);
    files.extend(vfiles);
    Ok((
        modelling,
        verification,
        Sources {
            input_files: files,
            split,
        },
    ))
}

/// K0/u0 from the flags, if given.
pub fn nominal(data: &TrainingArgs) -> anyhow::Result<Option<Nominal>> {
    match (data.k0, data.u0) {
        (Some(k0), Some(u0)) => Ok(Some(Nominal::new(k0, u0).context("--k0/--u0")?)),
        _ => Ok(None),
    }
}

pub fn run(args: FitArgs) -> anyhow::Result<()> {
    let overwrite = Overwrite::from_force(args.force);
    fsio::ensure_writable(&args.out, overwrite)?;
    if let Some(r) = &args.report {
        fsio::ensure_writable(r, overwrite)?;
        if r == &args.out {
            bail!("--report and --out name the same file");
        }
    }
    let (modelling, verification, sources) = read_sets(&args.data)?;
    let spec = FitSpec {
        spread: args.spread,
        goal: args.goal,
        max_neurons: args.data.max_neurons,
        inputs: args.data.inputs.into(),
        target: args.data.target.into(),
        nominal: nominal(&args.data)?,
        folds: args.data.folds,
    };
    let mut last_stage = None;
    let outcome = fit_and_report(
        &spec,
        &modelling,
        &verification,
        &sources,
        &mut |stage| {
            let name = match stage {
                FitStage::Nominal => "nominal calibration".to_owned(),
                FitStage::Tuning(t, _) => {
                    format!("searching spread and goal ({} target)", t.as_str())
                }
                FitStage::Training(t, _) => format!("training ({} target)", t.as_str()),
                FitStage::Baseline => "polynomial baseline".to_owned(),
            };
            if last_stage.as_ref() != Some(&name) {
                eprintln!("fogcal fit: {name}…");
                last_stage = Some(name);
            }
        },
        &CancelToken::new(),
    )?;
    print!("{}", render_table(&outcome.report));
    outcome.model.save(&args.out, overwrite)?;
    println!("wrote {}", args.out.display());
    if let Some(path) = &args.report {
        let mut bytes = serde_json::to_vec_pretty(&outcome.report)?;
        bytes.push(b'\n');
        fsio::write_atomic(path, &bytes, overwrite)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
