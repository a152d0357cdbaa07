//! The workbench's panels: one file per panel, each an `impl WorkbenchApp` block with
//! `fn xxx_ui(&mut self, ui: &mut egui::Ui)` methods that read state and push commands.

mod chrome;
mod data;
mod export;
mod mapping;
mod model;
mod points;
mod points_view;
mod replace;
mod results;
mod results_table;
mod split;
mod tuning;
