//! Small reusable widgets of the workbench.

pub mod table;
