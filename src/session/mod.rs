//! The session core: one calibration job — its inputs, every stage's settings, and the
//! stages computed from them (import → points → nominal → split → model → results) —
//! with no GUI. `fogcal fit`, `fogcal run` and the workbench all drive a [`Session`],
//! so the same job gives the same results from each.
//!
//! - [`settings`]: one serde settings type per stage, defaults in one place;
//! - [`inputs`]: a run's files, how they are read, and the import stage;
//! - [`Session`]: the stages with explicit invalidation ([`Stage`]);
//! - [`job`]: the TOML job file;
//! - [`artefacts`]: the files a calibration writes, one format each;
//! - [`batch`]: running jobs into their output folders, in parallel, with a summary.

pub mod artefacts;
pub mod batch;
pub mod inputs;
pub mod job;
mod results;
pub mod settings;
mod stages;

pub use inputs::{FileKind, ImportedRun, RunContent, RunInputs, RunKind, import_run, input_role};
pub use job::{Job, JobFile};
pub use results::{ModelJob, NominalInUse, RunPoints, SplitSets, StageResult, detect};
pub use settings::{FirmwareSettings, ModelSettings, NominalSettings, Settings, SplitSettings};
pub use stages::{Session, Stage};

#[cfg(test)]
mod tests;
