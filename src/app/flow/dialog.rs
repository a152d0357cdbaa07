//! The desktop's file dialog (rfd), run on a worker so the UI never waits for it. On a
//! desktop without a dialog service (no xdg portal, no zenity) it returns at once with
//! nothing; the user is then pointed to drag-and-drop and the path fields.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use super::data::Slot;
use crate::app::command::Command;
use crate::app::session::SourceSpec;
use crate::app::state::Step;
use crate::app::workbench::WorkbenchApp;
use crate::app::worker::{Poll, Worker};

/// A dialog that returns faster than this was not shown.
const NO_DIALOG_WITHIN: Duration = Duration::from_millis(400);

/// What the chosen path is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// A log for a slot.
    Log(Slot),
    /// A session file to reopen.
    OpenSession,
    /// The Export step's output folder.
    ExportFolder,
}

/// A running dialog.
pub struct DialogJob {
    /// What the path is for.
    pub purpose: Purpose,
    /// When it was asked for.
    pub opened: Instant,
    /// The dialog's thread.
    pub worker: Worker<Option<PathBuf>>,
}

impl WorkbenchApp {
    /// Open the dialog for `purpose` (one at a time).
    pub(crate) fn browse(&mut self, purpose: Purpose) {
        if self.dialog.is_some() {
            return;
        }
        let start = self
            .state
            .newest_recent()
            .and_then(|p| p.parent())
            .map(PathBuf::from);
        let title = match purpose {
            Purpose::Log((run, log)) => format!("{} — {}", run.label(), log.label()),
            Purpose::OpenSession => "Open a fogcal session".to_owned(),
            Purpose::ExportFolder => "Folder for exported files".to_owned(),
        };
        let ctx = self.ctx.clone();
        let worker = Worker::spawn(
            "file dialog",
            move || ctx.request_repaint(),
            move |_, _| {
                let mut d = rfd::FileDialog::new().set_title(title);
                if let Some(dir) = start {
                    d = d.set_directory(dir);
                }
                Ok(match purpose {
                    Purpose::Log(_) => d
                        .add_filter("CSV logs", &["csv", "txt", "tsv", "dat", "log"])
                        .add_filter("All files", &["*"])
                        .pick_file(),
                    Purpose::OpenSession => d.add_filter("fogcal session", &["json"]).pick_file(),
                    Purpose::ExportFolder => d.pick_folder(),
                })
            },
        );
        self.dialog = Some(DialogJob {
            purpose,
            opened: Instant::now(),
            worker,
        });
    }

    /// Collect the dialog's answer.
    pub(crate) fn poll_dialog(&mut self) {
        let Some(job) = self.dialog.as_mut() else {
            return;
        };
        let choice = match job.worker.poll() {
            Poll::Running => return,
            Poll::Done(choice) => choice,
            Poll::Failed(e) => {
                self.dialog = None;
                self.notices.error(Step::Data, format!("file dialog: {e}"));
                return;
            }
        };
        let (purpose, quick) = (job.purpose, job.opened.elapsed() < NO_DIALOG_WITHIN);
        self.dialog = None;
        let step = match purpose {
            Purpose::ExportFolder => Step::Export,
            _ => Step::Data,
        };
        match (choice, purpose) {
            (Some(p), Purpose::Log(slot)) => {
                self.push(Command::SetSource(slot, Some(SourceSpec::File(p))))
            }
            (Some(p), Purpose::OpenSession) => self.push(Command::OpenSession(p)),
            (Some(p), Purpose::ExportFolder) => {
                self.state.settings.export_dir = p.display().to_string()
            }
            (None, _) if quick => self.notices.warning(
                step,
                "No file dialog is available on this desktop. Drop files on the window, or type \
                 a path in the field and press Enter.",
            ),
            (None, _) => {}
        }
    }
}
