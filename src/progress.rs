//! Progress reporting and cancellation for long-running work (large imports, training,
//! tuning), shared by the CLI and the GUI's background workers.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A cheap, clonable cancellation flag. Work checks it at natural boundaries (every
/// few thousand rows, every added neuron) and returns a `Cancelled` error when set.
#[derive(Clone, Debug, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    /// A token that has not been cancelled.
    pub fn new() -> Self {
        Self::default()
    }

    /// Ask the work holding a clone of this token to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether [`cancel`](Self::cancel) has been called on any clone.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// How far a piece of work has come: `done` of `total` units (bytes, rows, neurons).
/// `total` is `None` when it is not known in advance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Units of work finished so far.
    pub done: u64,
    /// Units of work in all, when known.
    pub total: Option<u64>,
}

impl Progress {
    /// The finished fraction in `[0, 1]`, when the total is known.
    pub fn fraction(&self) -> Option<f64> {
        self.total
            .filter(|&t| t > 0)
            .map(|t| (self.done as f64 / t as f64).clamp(0.0, 1.0))
    }
}
