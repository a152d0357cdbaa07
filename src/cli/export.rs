//! `fogcal export --model M.json --format c|lut --out DIR [--precision f32|f64]
//! [--max-error-dps E] [--max-nodes N] [--lut-trend table|code] [--force]`: the model as C99 source for
//! firmware, evaluating the network or interpolating a lookup table.

use std::path::PathBuf;

use anyhow::Context as _;
use fogcal::fsio::Overwrite;
use fogcal::model_file::CalibrationModel;
use fogcal::model_file::export_c::{Precision, write_c_with};
use fogcal::model_file::export_lut::{DEFAULT_MAX_NODES, LutParams, LutTrend, lut, write_lut};

/// Target languages of `fogcal export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// C99: `fogcal_model.h` and `fogcal_model.c` evaluating the network (no
    /// allocation, only libm); `--precision` chooses double or float.
    C,
    /// C99 float: a bilinear lookup table over (u, T) within `--max-error-dps` of the
    /// model, in `fogcal_model.h`/`fogcal_model.c` (same functions), and as
    /// `fogcal_lut.csv`.
    Lut,
}

/// Floating-point type of `--format c`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PrecisionArg {
    /// `float` only (`expf`, no double): for FPUs without double precision.
    F32,
    /// `double`: bit for bit fogcal's results.
    F64,
}

/// Where `--format lut` puts the model's polynomial trend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LutTrendArg {
    /// Into the table: the table is Δω̂ and the code only interpolates.
    Table,
    /// Into the code: the trend is evaluated in float (no libm) and the table holds
    /// the rest, far smaller where the trend is steep.
    Code,
}

impl From<LutTrendArg> for LutTrend {
    fn from(t: LutTrendArg) -> Self {
        match t {
            LutTrendArg::Table => LutTrend::Table,
            LutTrendArg::Code => LutTrend::Code,
        }
    }
}

impl From<PrecisionArg> for Precision {
    fn from(p: PrecisionArg) -> Self {
        match p {
            PrecisionArg::F32 => Precision::F32,
            PrecisionArg::F64 => Precision::F64,
        }
    }
}

/// Arguments of `fogcal export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// Model file (from `fogcal fit`).
    #[arg(long, value_name = "M.json")]
    pub model: PathBuf,
    /// What to write.
    #[arg(long, value_enum, default_value_t = ExportFormat::C)]
    pub format: ExportFormat,
    /// Floating-point type of `--format c` (default f64).
    #[arg(long, value_enum)]
    pub precision: Option<PrecisionArg>,
    /// `--format lut`: largest interpolation error allowed over the modelling range,
    /// deg/s.
    #[arg(long, value_name = "E")]
    pub max_error_dps: Option<f64>,
    /// `--format lut`: most table nodes (rows × columns).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_NODES)]
    pub max_nodes: usize,
    /// `--format lut`: where a model's polynomial trend goes [default: table].
    #[arg(long, value_enum)]
    pub lut_trend: Option<LutTrendArg>,
    /// Directory for the generated files (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace generated files that exist already.
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: ExportArgs) -> anyhow::Result<()> {
    let model = CalibrationModel::load(&args.model)?;
    let overwrite = Overwrite::from_force(args.force);
    let n = model.network().neurons;
    match args.format {
        ExportFormat::C => {
            if args.max_error_dps.is_some() {
                anyhow::bail!("--max-error-dps belongs to --format lut, not --format c");
            }
            if args.lut_trend.is_some() {
                anyhow::bail!("--lut-trend belongs to --format lut, not --format c");
            }
            let precision: Precision = args.precision.map(Into::into).unwrap_or_default();
            let written = write_c_with(&model, &args.out, precision, overwrite)?;
            println!(
                "{}: {} target, {n} neurons → C99 {} ({} and {})",
                args.model.display(),
                model.target().as_str(),
                match precision {
                    Precision::F32 => "float",
                    Precision::F64 => "double",
                },
                written[0].display(),
                written[1].display()
            );
            if precision == Precision::F32 {
                let health = model.health_or_measure();
                println!(
                    "largest deviation of float from double over the modelling range: {:.3e} deg/s",
                    health.f32_max_deviation_dps
                );
                if let Some(w) = health.warning() {
                    eprintln!("warning: {w}");
                }
            }
        }
        ExportFormat::Lut => {
            if args.precision.is_some() {
                anyhow::bail!("--precision belongs to --format c; the lookup table is float");
            }
            let max_error_dps = args.max_error_dps.context(
                "--format lut needs --max-error-dps E: the largest interpolation error \
                 allowed, deg/s (e.g. 0.005)",
            )?;
            let params = LutParams {
                max_error_dps,
                max_nodes: args.max_nodes,
                trend: args.lut_trend.map(Into::into).unwrap_or_default(),
            };
            let table = lut(&model, params)?;
            let written = write_lut(&model, &table, &args.out, overwrite)?;
            println!(
                "{}: {} target, {n} neurons → bilinear table of {} × {} = {} nodes \
                 (u × T){}, largest interpolation error {:.3e} deg/s (bound {:e}) \
                 ({}, {} and {})",
                args.model.display(),
                model.target().as_str(),
                table.cols,
                table.rows,
                table.cols * table.rows,
                match &table.trend {
                    Some(p) => format!(
                        " of Δω̂ less the polynomial trend (degree {}, evaluated in the code)",
                        p.degree()
                    ),
                    None => String::new(),
                },
                table.achieved_error_dps,
                max_error_dps,
                written[0].display(),
                written[1].display(),
                written[2].display()
            );
        }
    }
    Ok(())
}
