//! The `fogcal` command: the workbench with no subcommand (or `fogcal gui`), and every
//! calibration step in batch as a subcommand.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("fogcal: error: {err:#}");
            ExitCode::FAILURE
        }
    }
}
