//! `fogcal export --model M.json --format c --out DIR [--force]`: the model as C99
//! source for firmware.

use std::path::PathBuf;

use fogcal::fsio::Overwrite;
use fogcal::model_file::CalibrationModel;
use fogcal::model_file::export_c::write_c;

/// Target languages of `fogcal export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// C99: `fogcal_model.h` and `fogcal_model.c` (double precision, no allocation,
    /// only libm).
    C,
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
    /// Directory for the generated files (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace generated files that exist already.
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: ExportArgs) -> anyhow::Result<()> {
    let model = CalibrationModel::load(&args.model)?;
    match args.format {
        ExportFormat::C => {
            let written = write_c(&model, &args.out, Overwrite::from_force(args.force))?;
            let n = model.network().neurons;
            println!(
                "{}: {} target, {n} neurons → C99 ({} and {})",
                args.model.display(),
                model.target().as_str(),
                written[0].display(),
                written[1].display()
            );
        }
    }
    Ok(())
}
