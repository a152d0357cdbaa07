//! The desktop calibration workbench (egui).
