//! Command-line interface: one file per subcommand, each a clap `Args` struct and a
//! `run` function that calls the library.

use clap::{Parser, Subcommand};

mod apply;
mod export;
mod fit;
mod import_args;
mod job;
mod job_args;
mod nominal;
mod points;
mod record;
mod simulate;
mod split;
mod tune;

/// fogcal: calibration workbench for open-loop fiber-optic gyros.
///
/// With no subcommand, opens the desktop workbench on the bundled sample session.
#[derive(Debug, Parser)]
#[command(name = "fogcal", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Simulate a calibration session (turntable + thermostat logs) like the paper's.
    Simulate(simulate::SimulateArgs),
    /// Segment a turntable log into rate plateaus and write the calibration points.
    Points(Box<points::PointsArgs>),
    /// Nominal calibration K0/u0, Δω statistics and scale-factor figures of a points file.
    Nominal(nominal::NominalArgs),
    /// Assign points to the modelling and verification sets and write them.
    Split(split::SplitArgs),
    /// Train the RBF compensation model; print the paper's before/after table.
    Fit(Box<fit::FitArgs>),
    /// Search spread and goal by cross-validation on the modelling set.
    Tune(Box<tune::TuneArgs>),
    /// Compensate a points file or turntable log with a model file.
    Apply(Box<apply::ApplyArgs>),
    /// Write a model file as C99 source for firmware.
    Export(export::ExportArgs),
    /// Check a calibration record (from `export --format record`, or read back from a
    /// unit).
    Record(record::RecordCommand),
    /// Write a job file (how one gyro is calibrated) without running it.
    Job(job::JobCommand),
    /// Run job files into their output folders, in parallel, with a summary.
    Run(job::RunArgs),
    /// Open the desktop workbench (the default with no subcommand).
    Gui(GuiArgs),
}

/// Arguments of `fogcal gui`.
#[derive(Debug, Default, clap::Args)]
pub struct GuiArgs {
    /// A job file to open (from `fogcal job new`, or saved by the workbench).
    #[arg(value_name = "job.toml")]
    pub job: Option<std::path::PathBuf>,
}

/// Run the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Some(Command::Simulate(args)) => simulate::run(args),
        Some(Command::Points(args)) => points::run(*args),
        Some(Command::Nominal(args)) => nominal::run(args),
        Some(Command::Split(args)) => split::run(args),
        Some(Command::Fit(args)) => fit::run(*args),
        Some(Command::Tune(args)) => tune::run(*args),
        Some(Command::Apply(args)) => apply::run(*args),
        Some(Command::Export(args)) => export::run(args),
        Some(Command::Record(cmd)) => record::run(cmd),
        Some(Command::Job(cmd)) => job::run_job_command(cmd),
        Some(Command::Run(args)) => job::run(args),
        Some(Command::Gui(args)) => gui(args),
        None => gui(GuiArgs::default()),
    }
}

#[cfg(feature = "gui")]
fn gui(args: GuiArgs) -> anyhow::Result<()> {
    fogcal::app::run(args.job)
}

#[cfg(not(feature = "gui"))]
fn gui(_args: GuiArgs) -> anyhow::Result<()> {
    anyhow::bail!(
        "this fogcal was built without the workbench (--no-default-features); \
         use a subcommand (see `fogcal --help`) or rebuild with the default features"
    )
}
