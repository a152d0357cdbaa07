//! Messages for the user. They are shown as toasts over the bottom right of the window
//! (in the step they concern), so that a new message never moves the controls under
//! the pointer; the latest one is also in the status bar. Errors and warnings stay
//! until dismissed or made obsolete; confirmations fade after [`INFO_LIFETIME_S`].

use super::state::Step;

/// How long a confirmation ("wrote …") stays on screen, s.
pub const INFO_LIFETIME_S: f64 = 8.0;

/// How serious a notice is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Something finished ("model exported to …").
    Info,
    /// Worth a look, nothing lost (unsettled temperature, extrapolation, no file
    /// dialog on this desktop).
    Warning,
    /// Something failed; the previous state is kept.
    Error,
}

impl Level {
    /// The heading of the notice's toast.
    pub fn heading(self) -> &'static str {
        match self {
            Self::Info => "Done",
            Self::Warning => "Warning",
            Self::Error => "Error",
        }
    }

    /// How long a notice of this level stays, s (`None`: until dismissed).
    pub fn lifetime_s(self) -> Option<f64> {
        match self {
            Self::Info => Some(INFO_LIFETIME_S),
            Self::Warning | Self::Error => None,
        }
    }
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
    /// When it was first on screen (input time, s), once it was.
    pub shown_at: Option<f64>,
}

/// The notices currently shown; each step keeps its own, newest last.
#[derive(Clone, Debug, Default)]
pub struct Notices {
    items: Vec<Notice>,
}

impl Notices {
    /// Add a notice, replacing an identical one so repeats do not pile up.
    pub fn push(&mut self, level: Level, step: Step, text: impl Into<String>) {
        let text = text.into();
        self.items
            .retain(|o| !(o.level == level && o.step == step && o.text == text));
        self.items.push(Notice {
            level,
            step,
            text,
            shown_at: None,
        });
        if self.items.len() > 50 {
            self.items.remove(0);
        }
    }

    /// Shorthand for an error.
    pub fn error(&mut self, step: Step, text: impl Into<String>) {
        self.push(Level::Error, step, text);
    }

    /// Shorthand for a warning.
    pub fn warning(&mut self, step: Step, text: impl Into<String>) {
        self.push(Level::Warning, step, text);
    }

    /// Shorthand for a piece of information.
    pub fn info(&mut self, step: Step, text: impl Into<String>) {
        self.push(Level::Info, step, text);
    }

    /// Every notice, oldest first.
    pub fn iter(&self) -> impl Iterator<Item = &Notice> {
        self.items.iter()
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

    /// Note that the notices of `step` are on screen at time `now_s`, and drop those
    /// whose lifetime has run out. Returns the time until the next one expires, s.
    pub fn age(&mut self, step: Step, now_s: f64) -> Option<f64> {
        for n in self.items.iter_mut().filter(|n| n.step == step) {
            n.shown_at.get_or_insert(now_s);
        }
        self.items
            .retain(|n| match (n.shown_at, n.level.lifetime_s()) {
                (Some(t), Some(life)) => now_s - t < life,
                _ => true,
            });
        self.items
            .iter()
            .filter_map(|n| Some(n.shown_at? + n.level.lifetime_s()? - now_s))
            .reduce(f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_confirmation_fades_once_it_was_shown_long_enough_and_an_error_stays() {
        let mut n = Notices::default();
        n.info(Step::Export, "wrote a.json");
        n.error(Step::Export, "cannot write b.json");
        n.info(Step::Data, "opened s.json");
        assert_eq!(n.age(Step::Export, 100.0), Some(INFO_LIFETIME_S));
        assert_eq!(n.iter().count(), 3);
        n.age(Step::Export, 100.0 + INFO_LIFETIME_S);
        let left: Vec<&str> = n.iter().map(|x| x.text.as_str()).collect();
        // The Data step's confirmation was never on screen: it waits to be seen.
        assert_eq!(left, ["cannot write b.json", "opened s.json"]);
    }

    #[test]
    fn a_repeated_notice_is_listed_once() {
        let mut n = Notices::default();
        n.error(Step::Data, "bad.csv:5: expected a number");
        n.error(Step::Data, "bad.csv:5: expected a number");
        assert_eq!(n.iter().count(), 1);
    }
}
