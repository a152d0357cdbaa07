//! Plots of the workbench: the figure frame shared by all of them, decimation of long
//! logs, and one file per family of figures. Plot functions only read.

pub mod decimate;
pub mod figure;
pub mod map;
pub mod paper;
pub mod raw_log;
