//! The workbench's data session: where each log comes from and how its columns are
//! mapped ([`spec`]), importing a run on a worker ([`import`]), and the embedded
//! sample session ([`sample`]).

pub mod file;
pub mod import;
pub mod sample;
pub mod settings;
pub mod spec;

pub use import::{ImportedRun, import_run};
pub use spec::{LogKind, RunKind, RunSpec, SourceSpec};
