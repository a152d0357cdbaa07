//! What the workbench does between frames: apply commands, start and collect the
//! background jobs, and recompute what depends on what changed. One file per step.

pub mod artefacts;
pub mod data;
pub mod dialog;
pub mod export;
pub mod model;
pub mod plot_image;
pub mod points;
pub mod session_io;
