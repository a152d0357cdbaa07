//! `fogcal export --model M.json --format c|lut|record|evaluator --out DIR
//! [--precision f32|f64] [--max-error-dps E] [--max-nodes N] [--lut-trend table|code]
//! [--out-of-range clamp|extrapolate|nan] [--hex-address ADDR] [--force]`: the model
//! as C99 source for firmware (evaluating the network or interpolating a lookup
//! table), as a calibration record, or the one C evaluator of records.

use std::path::PathBuf;

use anyhow::Context as _;
use fogcal::firmware::files::{RecordOptions, temperature_text, write_evaluator, write_record};
use fogcal::firmware::prefix::{
    DEFAULT_PREFIX, c_named, check_prefix, file_names, lut_named, write_named,
};
use fogcal::firmware::{Operations, OutOfRange, RecordTrend, model_id_hex};
use fogcal::fsio::Overwrite;
use fogcal::model_file::CalibrationModel;
use fogcal::model_file::export_c::Precision;
use fogcal::model_file::export_lut::{DEFAULT_MAX_NODES, LutParams, LutTrend, lut};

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
    /// The calibration record: `calibration.bin`, the same bytes as a C array in
    /// `calibration_record.c`, Intel HEX in `calibration.hex` and `vectors.csv`.
    Record,
    /// The C99 evaluator of calibration records: `fogcal_status.h`,
    /// `fogcal_eval.h`, `fogcal_eval.c` (no --model needed).
    Evaluator,
}

/// What a firmware evaluation outside the range returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum OutOfRangeArg {
    /// The rate at the input clamped onto the range, status FOGCAL_CLAMPED.
    Clamp,
    /// The extrapolated rate, status FOGCAL_OUT_OF_RANGE.
    Extrapolate,
    /// NaN, status FOGCAL_OUT_OF_RANGE.
    Nan,
}

impl From<OutOfRangeArg> for OutOfRange {
    fn from(p: OutOfRangeArg) -> Self {
        match p {
            OutOfRangeArg::Clamp => OutOfRange::Clamp,
            OutOfRangeArg::Extrapolate => OutOfRange::Extrapolate,
            OutOfRangeArg::Nan => OutOfRange::Nan,
        }
    }
}

/// An address for `--hex-address`: decimal or `0x` hexadecimal.
fn parse_address(s: &str) -> Result<u64, String> {
    let parsed = match s.strip_prefix("0x").or_else(|| s.strip_prefix("0X")) {
        Some(h) => u64::from_str_radix(h, 16),
        None => s.parse(),
    };
    parsed
        .map_err(|_| format!("'{s}': expected an address, decimal or 0x-hexadecimal (0x08060000)"))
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
    /// Model file (from `fogcal fit`); not needed for `--format evaluator`.
    #[arg(long, value_name = "M.json")]
    pub model: Option<PathBuf>,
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
    /// What firmware evaluations outside the range return (`record`, and `PREFIX_eval`
    /// of `c` and `lut`) [default: the
    /// model file's `out_of_range`, else clamp].
    #[arg(long, value_enum)]
    pub out_of_range: Option<OutOfRangeArg>,
    /// `--format record`: start address of `calibration.hex` (decimal or 0x…).
    #[arg(long, value_name = "ADDR", value_parser = parse_address)]
    pub hex_address: Option<u64>,
    /// `--format c` and `lut`: prefix of every external symbol, macro and the include
    /// guard, and of the file names (`PREFIX_model.h`, `PREFIX_model.c`) [default:
    /// fogcal].
    #[arg(long, value_name = "PREFIX")]
    pub name: Option<String>,
    /// Directory for the generated files (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace generated files that exist already.
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: ExportArgs) -> anyhow::Result<()> {
    let overwrite = Overwrite::from_force(args.force);
    if args.format != ExportFormat::Record && args.hex_address.is_some() {
        anyhow::bail!("--hex-address belongs to --format record");
    }
    if matches!(args.format, ExportFormat::Record | ExportFormat::Evaluator) && args.name.is_some()
    {
        anyhow::bail!(
            "--name belongs to --format c and lut; a record is data and the evaluator's \
             names are fixed"
        );
    }
    if args.format == ExportFormat::Evaluator && args.out_of_range.is_some() {
        anyhow::bail!(
            "--out-of-range belongs to the model's export; the evaluator reads it from the record"
        );
    }
    let prefix = args
        .name
        .clone()
        .unwrap_or_else(|| DEFAULT_PREFIX.to_owned());
    check_prefix(&prefix)?;
    if args.format == ExportFormat::Evaluator {
        if args.model.is_some() {
            anyhow::bail!(
                "--format evaluator writes the one evaluator of every record and takes no \
                 --model; write the model's record with --format record"
            );
        }
        let written = write_evaluator(&args.out, overwrite)?;
        let names: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
        println!(
            "C99 evaluator of calibration records → {}",
            names.join(", ")
        );
        return Ok(());
    }
    let model_path = args
        .model
        .as_deref()
        .context("--model M.json is needed for this --format")?;
    let model = CalibrationModel::load(model_path)?;
    let n = model.network().neurons;
    match args.format {
        ExportFormat::Evaluator => {}
        ExportFormat::Record => {
            if args.precision.is_some() || args.max_error_dps.is_some() || args.lut_trend.is_some()
            {
                anyhow::bail!(
                    "--precision, --max-error-dps and --lut-trend belong to --format c and lut; \
                     a record is float32"
                );
            }
            let options = RecordOptions {
                out_of_range: args.out_of_range.map(Into::into),
                hex_address: args.hex_address.unwrap_or(0),
            };
            let (built, written) = write_record(&model, &args.out, options, overwrite)?;
            let r = &built.record;
            let bytes = r.len();
            println!(
                "{}: {} target → calibration record of {bytes} bytes, model id {}, serial \"{}\", \
                 out-of-range {}, {} of {} neurons kept ({} pruned: largest contribution below \
                 {:e} of the float32 bound), trend {}",
                model_path.display(),
                model.target().as_str(),
                model_id_hex(&r.model_id()),
                r.identity.serial,
                r.eval.policy.as_str(),
                r.eval.neurons.len(),
                built.neurons_in,
                built.pruned,
                fogcal::firmware::PRUNE_FRACTION,
                r.eval
                    .trend
                    .as_ref()
                    .map_or("none".to_owned(), RecordTrend::describe),
            );
            println!(
                "float32 bound {:.3e} deg/s over the in-range box (measured {:.3e} without FMA, \
                 {:.3e} with, on a {g} × {g} grid that a finer one did not raise by {:.0} %; \
                 margin ×{})",
                built.bound.bound_dps,
                built.bound.max_plain_dps,
                built.bound.max_fma_dps,
                fogcal::firmware::GRID_SETTLED * 100.0,
                fogcal::firmware::BOUND_MARGIN,
                g = built.bound.grid,
            );
            println!(
                "temperature input: {}",
                temperature_text(r.identity.temperature)
            );
            let ops = Operations::of(&r.eval);
            println!(
                "cost per sample in range: {} multiplications, {} additions, {} divisions, {} expf, \
                 {} asinf (float32); flash: {bytes} bytes of record data plus the evaluator's code \
                 (fogcal export --format evaluator)",
                ops.mul, ops.add, ops.div, ops.exp, ops.asin
            );
            let names: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
            println!("wrote {}", names.join(", "));
        }
        ExportFormat::C => {
            if args.max_error_dps.is_some() {
                anyhow::bail!("--max-error-dps belongs to --format lut, not --format c");
            }
            if args.lut_trend.is_some() {
                anyhow::bail!("--lut-trend belongs to --format lut, not --format c");
            }
            let precision: Precision = args.precision.map(Into::into).unwrap_or_default();
            let policy = args
                .out_of_range
                .map_or_else(|| model.out_of_range(), Into::into);
            let (header, source) = c_named(&model, precision, &prefix, policy);
            let [h, c] = file_names(&prefix);
            let written = write_named(&args.out, &[(h, header), (c, source)], overwrite)?;
            println!(
                "{}: {} target, {n} neurons → C99 {} ({} and {})",
                model_path.display(),
                model.target().as_str(),
                match precision {
                    Precision::F32 => "float",
                    Precision::F64 => "double",
                },
                written[0].display(),
                written[1].display()
            );
            if precision == Precision::F64 {
                eprintln!(
                    "note: --precision f64 evaluates in double, which single-precision FPUs \
                     (Cortex-M4F) emulate in software, tens to hundreds of times slower; \
                     use --precision f32 or --format record there"
                );
            }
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
            let policy = args
                .out_of_range
                .map_or_else(|| model.out_of_range(), Into::into);
            let (header, source, csv) = lut_named(&model, &table, &prefix, policy);
            let [h, c] = file_names(&prefix);
            let files = [(h, header), (c, source), (format!("{prefix}_lut.csv"), csv)];
            let written = write_named(&args.out, &files, overwrite)?;
            println!(
                "{}: {} target, {n} neurons → bilinear table of {} × {} = {} nodes \
                 (u × T){}, largest interpolation error {:.3e} deg/s (bound {:e}) \
                 ({}, {} and {})",
                model_path.display(),
                model.target().as_str(),
                table.cols,
                table.rows,
                table.cols * table.rows,
                match &table.trend {
                    Some(p) => format!(
                        " of Δω̂ less the {} trend (degree {}, evaluated in the code)",
                        p.family(),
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
