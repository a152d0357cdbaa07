//! fogcal's integration tests, one module per capability, linked into one test binary
//! (the GUI stack is linked once, not once per file).

// A test stops at the first broken setup step; that is what `unwrap` and `expect` do.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
mod model_support;

mod apply_cli;
mod bad_input;
mod certificate_print;
mod derived_logs;
mod export_c;
mod export_cli;
mod export_firmware;
mod export_prefix;
mod firmware_record;
mod fit_cli;
mod fuzz_inputs;
mod gui;
mod gui_data;
mod import_dialects;
mod job_cli;
mod model_accuracy;
mod nominal_cli;
mod paper_result;
mod plot_export;
mod points_recovery;
mod points_table;
mod poly_baseline;
mod real_logs;
mod record_cli;
mod report_html;
mod simulate;
mod simulate_cli;
mod split_cli;
mod tuning_study;
mod uncertainty;
