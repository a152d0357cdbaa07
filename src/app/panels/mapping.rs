//! The column-mapping view: the first rows of each chosen log, with the role of every
//! column (guessed, or chosen by the user) selectable above it.

use egui::{RichText, Ui};

use crate::app::command::Command;
use crate::app::flow::data::Slot;
use crate::app::session::{LogKind, RunKind};
use crate::app::theme::Palette;
use crate::app::workbench::WorkbenchApp;
use crate::import::{FilePreview, Role};

/// Roles a turntable-log column can take.
const TURNTABLE_ROLES: [Role; 5] = [
    Role::Time,
    Role::Command,
    Role::Rate,
    Role::Voltage,
    Role::Temp,
];
/// Roles a thermostat-log column can take.
const THERMOSTAT_ROLES: [Role; 2] = [Role::ThermoTime, Role::ThermoTemp];

impl WorkbenchApp {
    /// Central view of the Data step: one mapping table per chosen log.
    pub(crate) fn mapping_ui(&mut self, ui: &mut Ui) {
        ui.heading("Column mapping");
        ui.label(
            "The first rows of each log with the role fogcal gives each column. Change a \
             role with its menu; the run is imported again.",
        );
        let palette = Palette::of(ui.ctx());
        egui::ScrollArea::both()
            .auto_shrink([false, false])
            .show(ui, |ui| {
                for run in RunKind::ALL {
                    for log in [LogKind::Turntable, LogKind::Thermostat] {
                        let slot = (run, log);
                        let Some(preview) = self.data.previews.get(&slot).cloned() else {
                            continue;
                        };
                        ui.add_space(8.0);
                        ui.label(
                            RichText::new(format!("{} — {}", run.label(), log.label())).strong(),
                        );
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
        let (roles, guessed): (&[Role], &[Option<Role>]) = match slot.1 {
            LogKind::Turntable => (&TURNTABLE_ROLES, &p.turntable_roles),
            LogKind::Thermostat => (&THERMOSTAT_ROLES, &p.thermostat_roles),
        };
        let spec = &self.data.specs[slot.0.index()];
        let chosen = |role: Role| -> Option<String> {
            match role {
                Role::Time => spec.turntable_columns.time.clone(),
                Role::Command => spec.turntable_columns.command.clone(),
                Role::Rate => spec.turntable_columns.rate.clone(),
                Role::Voltage => spec.turntable_columns.voltage.clone(),
                Role::Temp => spec.turntable_columns.temp.clone(),
                Role::ThermoTime => spec.thermostat_columns.time.clone(),
                Role::ThermoTemp => spec.thermostat_columns.temp.clone(),
            }
        };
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
        let id = ui.scope_id().with(("mapping", slot));
        egui::Grid::new(id)
            .striped(true)
            .min_col_width(90.0)
            .show(ui, |ui| {
                for (i, h) in p.headers.iter().enumerate() {
                    let current = shown[i];
                    let text = current.map_or("— unused", Role::label);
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
                            if let Some(role) = current
                                && ui.selectable_label(false, "— guess again").clicked()
                            {
                                self.commands.push(Command::SetRole(slot, role, None));
                            }
                        })
                        .response
                        .on_hover_text(role_hint(current));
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
        Some(Role::Time | Role::ThermoTime) => "Time stamp, s (both logs on one clock)",
        Some(Role::Command) => "Commanded table rate, deg/s",
        Some(Role::Rate) => "Measured table rate ω (the true input rate), deg/s",
        Some(Role::Voltage) => "Gyro output voltage u, V (mV accepted with a unit in the header)",
        Some(Role::Temp) => "Gyro temperature sensor, °C (else the thermostat log is used)",
        Some(Role::ThermoTemp) => "Measured chamber temperature, °C (not the set point)",
        None => "This column is not used",
    }
}
