//! The column-mapping view: the first rows of each chosen log, with the role of every
//! column (guessed, or chosen by the user) selectable above it.

use egui::{RichText, Ui};

use crate::app::command::Command;
use crate::app::flow::data::Slot;
use crate::app::session::spec::roles;
use crate::app::session::{LogKind, RunKind};
use crate::app::theme::Palette;
use crate::app::workbench::WorkbenchApp;
use crate::import::{FilePreview, Role};

impl WorkbenchApp {
    /// Central view of the Data step: one mapping table per chosen log.
    pub(crate) fn mapping_ui(&mut self, ui: &mut Ui) {
        ui.heading("Column mapping");
        ui.label(
            "The first rows of each log with the role fogcal gives each column. Change a \
             role with its menu (or mark a column unused); the run is imported again. A \
             mapping you choose is remembered for files with the same headers.",
        );
        let palette = Palette::of(ui.ctx());
        egui::ScrollArea::both()
            .auto_shrink([false, false])
            .show(ui, |ui| {
                for run in RunKind::ALL {
                    for log in [LogKind::Turntable, LogKind::Thermostat] {
                        let slot = (run, log);
                        let failed = self.data.failed[run.index()].is_some();
                        let in_use = self.data.in_use_previews.get(&slot).cloned();
                        let Some(preview) = self.data.previews.get(&slot).cloned() else {
                            continue;
                        };
                        ui.add_space(8.0);
                        ui.label(
                            RichText::new(format!("{} — {}", run.label(), log.label())).strong(),
                        );
                        if failed && let Some(p) = &in_use {
                            let same = preview.as_ref().is_ok_and(|q| q.file == p.file);
                            if !same {
                                ui.label(
                                    RichText::new("In use (the last import that worked):")
                                        .color(palette.ok),
                                );
                                self.preview_rows_ui(ui, slot, p, false);
                                ui.label(
                                    RichText::new(
                                        "Not imported — change a role to try this file again:",
                                    )
                                    .color(palette.error),
                                );
                            }
                        }
                        match preview {
                            Ok(p) => self.preview_table_ui(ui, slot, &p),
                            Err(e) => {
                                ui.label(RichText::new(e).color(palette.error));
                            }
                        }
                    }
                }
            });
    }

    /// One preview table with a role menu per column.
    fn preview_table_ui(&mut self, ui: &mut Ui, slot: Slot, p: &FilePreview) {
        self.preview_rows_ui(ui, slot, p, true);
    }

    /// A preview table; with `editable` a role menu per column, else the roles as text.
    fn preview_rows_ui(&mut self, ui: &mut Ui, slot: Slot, p: &FilePreview, editable: bool) {
        let palette = Palette::of(ui.ctx());
        ui.label(
            RichText::new(format!(
                "{} — {}, header on line {}",
                p.file.display(),
                p.dialect,
                p.header_line
            ))
            .color(palette.weak),
        );
        let roles = roles(slot.1);
        let guessed: &[Option<Role>] = match slot.1 {
            LogKind::Turntable => &p.turntable_roles,
            LogKind::Thermostat => &p.thermostat_roles,
        };
        let spec = match self.data.runs[slot.0.index()].as_ref() {
            Some(r) if !editable => r.spec.clone(),
            _ => self.data.specs[slot.0.index()].clone(),
        };
        let chosen = |role: Role| spec.chosen(slot.1, role);
        let unused = spec.unused(slot.1).to_vec();
        // The role shown for a column: the user's choice, else the guess (unless the
        // user gave the guessed role to another column).
        let shown: Vec<Option<Role>> = p
            .headers
            .iter()
            .enumerate()
            .map(|(i, h)| {
                roles
                    .iter()
                    .copied()
                    .find(|&r| chosen(r).as_deref() == Some(h.raw.as_str()))
                    .or_else(|| {
                        guessed
                            .get(i)
                            .copied()
                            .flatten()
                            .filter(|&r| chosen(r).is_none())
                    })
            })
            .collect();
        let id = ui.scope_id().with(("mapping", slot, editable));
        egui::Grid::new(id)
            .striped(true)
            .min_col_width(90.0)
            .show(ui, |ui| {
                for (i, h) in p.headers.iter().enumerate() {
                    let current = shown[i];
                    let is_unused = unused.contains(&h.raw);
                    let constant = p.constant.get(i).copied().unwrap_or(false);
                    let text = match (current, is_unused) {
                        (_, true) => "unused (by you)",
                        (Some(r), false) => r.label(),
                        (None, false) => "— not used",
                    };
                    if !editable {
                        ui.label(text);
                        continue;
                    }
                    egui::ComboBox::from_id_salt((id, i))
                        .selected_text(text)
                        .show_ui(ui, |ui| {
                            for &role in roles {
                                if ui
                                    .selectable_label(current == Some(role), role.label())
                                    .clicked()
                                {
                                    self.commands.push(Command::SetRole(
                                        slot,
                                        role,
                                        Some(h.raw.clone()),
                                    ));
                                }
                            }
                            if ui
                                .selectable_label(is_unused, "unused")
                                .on_hover_text("Never use this column, not even as a guess")
                                .clicked()
                            {
                                let mut run = self.data.specs[slot.0.index()].clone();
                                run.set_unused(slot.1, &h.raw, !is_unused);
                                self.commands
                                    .push(Command::SetImport(slot.0, Box::new(run.settings)));
                            }
                            if let Some(role) = current
                                && ui.selectable_label(false, "— guess again").clicked()
                            {
                                self.commands.push(Command::SetRole(slot, role, None));
                            }
                        })
                        .response
                        .on_hover_text(if constant {
                            "This column never changes in the rows sampled, so it is never \
                             guessed as time, rate or voltage"
                        } else {
                            role_hint(current)
                        });
                }
                ui.end_row();
                for h in &p.headers {
                    ui.label(RichText::new(&h.raw).strong());
                }
                ui.end_row();
                for (line, cells) in &p.rows {
                    for (i, c) in cells.iter().enumerate() {
                        let r = ui.label(RichText::new(c).monospace());
                        if i == 0 {
                            r.on_hover_text(format!("line {line}"));
                        }
                    }
                    ui.end_row();
                }
            });
    }
}

/// What a role means, with its unit.
fn role_hint(role: Option<Role>) -> &'static str {
    match role {
        Some(Role::Time | Role::ThermoTime) => {
            "Time stamp: seconds or date-times (both logs on one clock; see the clock offset)"
        }
        Some(Role::Command) => "Commanded table rate (unit: header or the rate unit setting)",
        Some(Role::Rate) => {
            "Measured table rate ω, the true input rate (unit: header or the rate unit setting)"
        }
        Some(Role::Voltage) => {
            "Gyro output voltage u (unit: header, e.g. [mV], or the voltage unit setting)"
        }
        Some(Role::Temp) => "Gyro temperature sensor, °C (used as the temperature source allows)",
        Some(Role::ThermoTemp) => "Measured chamber temperature, °C (not the set point)",
        None => "This column is not used",
    }
}
