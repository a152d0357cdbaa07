//! Messages for the user: errors and warnings are shown in the step they concern
//! (where the user is looking) and the latest one also in the status bar.

use super::state::Step;

/// How serious a notice is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Something finished ("model exported to …").
    Info,
    /// Worth a look, nothing lost (unsettled temperature, extrapolation).
    Warning,
    /// Something failed; the previous state is kept.
    Error,
}

/// One message.
#[derive(Clone, Debug, PartialEq)]
pub struct Notice {
    /// Severity.
    pub level: Level,
    /// The step whose panel shows it.
    pub step: Step,
    /// The message, with file/line/column where the library gave them.
    pub text: String,
}

/// The notices currently shown; each step keeps its own, newest last.
#[derive(Clone, Debug, Default)]
pub struct Notices {
    items: Vec<Notice>,
}

impl Notices {
    /// Add a notice, replacing an identical one so repeats do not pile up.
    pub fn push(&mut self, level: Level, step: Step, text: impl Into<String>) {
        let n = Notice {
            level,
            step,
            text: text.into(),
        };
        self.items.retain(|o| o != &n);
        self.items.push(n);
        if self.items.len() > 50 {
            self.items.remove(0);
        }
    }

    /// Shorthand for an error.
    pub fn error(&mut self, step: Step, text: impl Into<String>) {
        self.push(Level::Error, step, text);
    }

    /// Shorthand for a piece of information.
    pub fn info(&mut self, step: Step, text: impl Into<String>) {
        self.push(Level::Info, step, text);
    }

    /// The notices of one step.
    pub fn for_step(&self, step: Step) -> impl Iterator<Item = (usize, &Notice)> {
        self.items
            .iter()
            .enumerate()
            .filter(move |(_, n)| n.step == step)
    }

    /// The most recent notice of any step.
    pub fn latest(&self) -> Option<&Notice> {
        self.items.last()
    }

    /// Remove one notice (its index from [`for_step`](Self::for_step)).
    pub fn dismiss(&mut self, index: usize) {
        if index < self.items.len() {
            self.items.remove(index);
        }
    }

    /// Remove the notices of a step that a new result has made obsolete.
    pub fn clear_step(&mut self, step: Step) {
        self.items.retain(|n| n.step != step);
    }

    /// Whether any error is showing for the step.
    pub fn has_error(&self, step: Step) -> bool {
        self.items
            .iter()
            .any(|n| n.step == step && n.level == Level::Error)
    }
}
