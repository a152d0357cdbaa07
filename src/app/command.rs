//! What buttons ask for. Panels push commands while they lay out; the workbench applies
//! them after the frame's layout, so drawing never changes the data it is drawing.

use super::state::Step;
use super::theme::ThemeChoice;

/// A request from the UI, applied after layout by [`WorkbenchApp::apply`](super::WorkbenchApp).
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Show another workflow step.
    Show(Step),
    /// Switch the colour theme.
    SetTheme(ThemeChoice),
    /// Stop the running background job(s).
    CancelWork,
    /// Remove a notice (index as listed by the notices).
    Dismiss(usize),
}
