//! Running a study off the UI thread: progress, cancellation and the result, polled
//! by the window each frame so that it never blocks.

use crate::experiment::{self, Experiment, Progress, StudyError, StudyOutput};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::time::{Duration, Instant};

/// Progress shared between the study's threads and the window.
#[derive(Default)]
pub struct SharedProgress {
    total: AtomicU64,
    done: AtomicU64,
    cancel: AtomicBool,
}

impl Progress for SharedProgress {
    fn set_total(&self, total: u64) {
        self.total.store(total, Ordering::Relaxed);
    }
    fn advance(&self, n: u64) {
        self.done.fetch_add(n, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// How a run ended.
#[derive(Debug)]
pub enum RunEnd {
    /// Finished: the output and the wall time, s.
    Done(Box<StudyOutput>, f64),
    /// Stopped by the user.
    Cancelled,
    /// Failed with this message.
    Failed(String),
}

/// A study running in the background.
pub struct RunHandle {
    progress: Arc<SharedProgress>,
    receiver: Receiver<RunEnd>,
    started: Instant,
    /// The experiment being run (as edited).
    pub experiment: Experiment,
}

impl RunHandle {
    /// Starts `experiment` on a new thread.
    pub fn start(experiment: Experiment) -> RunHandle {
        let progress = Arc::new(SharedProgress::default());
        let (sender, receiver) = channel();
        let p = Arc::clone(&progress);
        let e = experiment.clone();
        std::thread::spawn(move || {
            let t = Instant::now();
            let end = match experiment::run(&e, p.as_ref()) {
                Ok(out) => RunEnd::Done(Box::new(out), t.elapsed().as_secs_f64()),
                Err(StudyError::Cancelled(_)) => RunEnd::Cancelled,
                Err(err) => RunEnd::Failed(err.to_string()),
            };
            // The window may have been closed; nobody to tell then.
            let _ = sender.send(end);
        });
        RunHandle {
            progress,
            receiver,
            started: Instant::now(),
            experiment,
        }
    }

    /// Asks the study to stop at its next check.
    pub fn cancel(&self) {
        self.progress.cancel.store(true, Ordering::Relaxed);
    }

    /// True once cancellation was asked for.
    pub fn cancelling(&self) -> bool {
        self.progress.cancelled()
    }

    /// Fraction done (0 until the study announces its total).
    pub fn fraction(&self) -> f32 {
        let total = self.progress.total.load(Ordering::Relaxed);
        let done = self.progress.done.load(Ordering::Relaxed);
        if total == 0 {
            0.0
        } else {
            (done as f32 / total as f32).min(1.0)
        }
    }

    /// Time since the start.
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }

    /// The end of the run, once it has ended.
    pub fn poll(&self) -> Option<RunEnd> {
        match self.receiver.try_recv() {
            Ok(end) => Some(end),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(RunEnd::Failed(
                "the study's thread stopped without a result (it panicked)".into(),
            )),
        }
    }
}
