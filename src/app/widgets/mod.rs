//! Small reusable widgets of the workbench.

pub mod hint;
pub mod path;
pub mod table;
