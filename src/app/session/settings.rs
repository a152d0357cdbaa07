//! The workbench's names for the library's stage settings, and how the Model step
//! labels the targets.

pub use crate::report::{PAPER_GOAL, PAPER_SPREAD};
pub use crate::session::{ModelSettings, NominalSettings, SplitSettings};

use crate::model_file::Target;

/// Both targets, the paper's first.
pub const TARGETS: [Target; 2] = [Target::Error, Target::Rate];

/// Label of a target in the UI.
pub fn target_label(t: Target) -> &'static str {
    match t {
        Target::Error => "error Δω (paper)",
        Target::Rate => "rate ω (direct)",
    }
}
