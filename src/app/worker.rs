//! Background work behind a typed handle: a thread, a result channel, live progress and
//! cancellation. A panic inside the work becomes an error message; the app's previous
//! state is untouched because results only replace it when they arrive whole.

use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use crate::progress::{CancelToken, Progress};

/// What a worker reports while it runs: how far it is, and a short status line
/// ("row 120 000", "neuron 14, MSE 3.2e-5").
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Status {
    /// Units done out of the total, when the work reports them.
    pub progress: Option<Progress>,
    /// A human-readable line for the status bar.
    pub message: String,
    /// A curve the work grows as it goes (training MSE against neurons, tuning error
    /// against spread), for a live plot.
    pub series: Vec<[f64; 2]>,
}

/// The worker's side of the progress channel: cheap to clone, safe to call from the
/// hot loop (it only takes a lock and, at most every 30 ms, asks for a repaint).
#[derive(Clone)]
pub struct Reporter {
    status: Arc<Mutex<Status>>,
    repaint: Arc<dyn Fn() + Send + Sync>,
    last_repaint: Arc<Mutex<Option<Instant>>>,
}

impl Reporter {
    /// Record progress (and optionally a new message) and wake the UI now and then.
    pub fn report(&self, progress: Option<Progress>, message: Option<String>) {
        if let Ok(mut s) = self.status.lock() {
            if progress.is_some() {
                s.progress = progress;
            }
            if let Some(m) = message {
                s.message = m;
            }
        }
        let due = match self.last_repaint.lock() {
            Ok(mut last) => {
                let now = Instant::now();
                let due = last.is_none_or(|t| now - t > Duration::from_millis(30));
                if due {
                    *last = Some(now);
                }
                due
            }
            Err(_) => true,
        };
        if due {
            (self.repaint)();
        }
    }

    /// Report units done out of a total.
    pub fn progress(&self, progress: Progress) {
        self.report(Some(progress), None);
    }

    /// Replace the status line.
    pub fn message(&self, message: impl Into<String>) {
        self.report(None, Some(message.into()));
    }

    /// Add a point to the live curve (cleared with [`clear_series`](Self::clear_series)).
    pub fn point(&self, xy: [f64; 2]) {
        if let Ok(mut s) = self.status.lock() {
            s.series.push(xy);
        }
    }

    /// Start a new live curve.
    pub fn clear_series(&self) {
        if let Ok(mut s) = self.status.lock() {
            s.series.clear();
        }
    }
}

/// A job running on its own thread that yields one `T` or an error message.
pub struct Worker<T> {
    label: String,
    rx: Receiver<Result<T, String>>,
    cancel: CancelToken,
    status: Arc<Mutex<Status>>,
    started: Instant,
}

/// What [`Worker::poll`] found.
pub enum Poll<T> {
    /// Still running.
    Running,
    /// Finished with a value.
    Done(T),
    /// Failed, was cancelled or panicked: the message says which.
    Failed(String),
}

impl<T: Send + 'static> Worker<T> {
    /// Start `work` on a new thread. `repaint` is called when progress or the result
    /// is ready (pass `ctx.request_repaint`), so the UI needs no polling timer.
    pub fn spawn(
        label: impl Into<String>,
        repaint: impl Fn() + Send + Sync + 'static,
        work: impl FnOnce(&Reporter, &CancelToken) -> anyhow::Result<T> + Send + 'static,
    ) -> Self {
        let label = label.into();
        let (tx, rx) = channel();
        let cancel = CancelToken::new();
        let status = Arc::new(Mutex::new(Status::default()));
        let repaint: Arc<dyn Fn() + Send + Sync> = Arc::new(repaint);
        let reporter = Reporter {
            status: Arc::clone(&status),
            repaint: Arc::clone(&repaint),
            last_repaint: Arc::new(Mutex::new(None)),
        };
        let token = cancel.clone();
        let name = label.clone();
        let spawned = std::thread::Builder::new()
            .name(format!("fogcal {name}"))
            .spawn(move || {
                let outcome = catch_unwind(AssertUnwindSafe(|| work(&reporter, &token)));
                let result = match outcome {
                    Ok(Ok(v)) => Ok(v),
                    Ok(Err(e)) => Err(format!("{e:#}")),
                    Err(panic) => Err(format!(
                        "{name} stopped on an internal error ({}); the previous results are kept",
                        panic_message(panic.as_ref())
                    )),
                };
                // The receiver is gone when the app dropped this worker (a stale run):
                // nobody wants the result any more, so a failed send is fine.
                let _ = tx.send(result);
                repaint();
            });
        if let Err(e) = spawned {
            let (tx, rx2) = channel();
            let _ = tx.send(Err(format!("cannot start {label}: {e}")));
            return Self {
                label,
                rx: rx2,
                cancel,
                status,
                started: Instant::now(),
            };
        }
        Self {
            label,
            rx,
            cancel,
            status,
            started: Instant::now(),
        }
    }

    /// Take the result if the work has finished.
    pub fn poll(&mut self) -> Poll<T> {
        match self.rx.try_recv() {
            Ok(Ok(v)) => Poll::Done(v),
            Ok(Err(e)) => Poll::Failed(e),
            Err(TryRecvError::Empty) => Poll::Running,
            Err(TryRecvError::Disconnected) => {
                Poll::Failed(format!("{} ended without a result", self.label))
            }
        }
    }
}

impl<T> Worker<T> {
    /// Ask the work to stop at its next check; its result will be a cancellation error.
    pub fn cancel(&self) {
        self.cancel.cancel();
    }

    /// What the job is ("importing", "training", "tuning").
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The latest progress and status line.
    pub fn status(&self) -> Status {
        self.status.lock().map(|s| s.clone()).unwrap_or_default()
    }

    /// Time since the job started.
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }
}

impl<T> Drop for Worker<T> {
    /// A dropped worker is a stale one: tell it to stop so it frees the CPU.
    fn drop(&mut self) {
        self.cancel.cancel();
    }
}

fn panic_message(panic: &(dyn Any + Send)) -> String {
    if let Some(s) = panic.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = panic.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wait<T: Send + 'static>(w: &mut Worker<T>) -> Result<T, String> {
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            match w.poll() {
                Poll::Done(v) => return Ok(v),
                Poll::Failed(e) => return Err(e),
                Poll::Running if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(2))
                }
                Poll::Running => panic!("worker did not finish"),
            }
        }
    }

    #[test]
    fn returns_the_value_of_the_work() {
        let mut w = Worker::spawn("adding", || {}, |_, _| Ok(2 + 2));
        assert_eq!(wait(&mut w), Ok(4));
    }

    #[test]
    fn a_panic_in_the_work_becomes_an_error_message() {
        let mut w: Worker<()> =
            Worker::spawn("training", || {}, |_, _| panic!("index out of range"));
        let err = wait(&mut w).unwrap_err();
        assert!(
            err.contains("training") && err.contains("index out of range"),
            "{err}"
        );
    }

    #[test]
    fn cancel_reaches_the_work() {
        let mut w = Worker::spawn(
            "spinning",
            || {},
            |_, cancel| {
                while !cancel.is_cancelled() {
                    std::thread::sleep(Duration::from_millis(1));
                }
                anyhow::bail!("cancelled")
            },
        );
        w.cancel();
        assert_eq!(wait(&mut w), Err::<(), _>("cancelled".to_owned()));
    }

    #[test]
    fn progress_reported_by_the_work_is_visible_to_the_ui() {
        let (go_tx, go_rx) = channel::<()>();
        let mut w = Worker::spawn(
            "importing",
            || {},
            move |r, _| {
                r.report(
                    Some(Progress {
                        done: 5,
                        total: Some(10),
                    }),
                    Some("row 5".into()),
                );
                go_rx.recv()?;
                Ok(())
            },
        );
        let deadline = Instant::now() + Duration::from_secs(10);
        while w.status().progress.is_none() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(1));
        }
        assert_eq!(w.status().message, "row 5");
        assert_eq!(w.status().progress.and_then(|p| p.fraction()), Some(0.5));
        go_tx.send(()).unwrap();
        assert_eq!(wait(&mut w), Ok(()));
    }
}
