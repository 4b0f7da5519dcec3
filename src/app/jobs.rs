//! Work the viewer hands to a worker thread (planning, re-extraction, loading a character, a file dialog), so a
//! frame is never held up by it.

use std::sync::mpsc::{Receiver, TryRecvError, channel};

use crate::planning::path::PathError;

/// Why the viewer's background work gave no result; shown in the panel, the library, character and walk kept.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// Reading, planning, stitching or writing failed.
    #[error(transparent)]
    Failed(#[from] crate::Error),
    /// The drawn control points are not a path.
    #[error(transparent)]
    Path(#[from] PathError),
    /// Neither a data set nor other captures are chosen, and no saved library stands in.
    #[error("no captures chosen: tick a data set or open BVH files")]
    NoCaptures,
    /// The captures gave no steps.
    #[error("no steps found in {files} file(s) with these settings: try a higher contact speed")]
    NoSteps {
        /// Captures read.
        files: usize,
    },
    /// Nothing was written yet to export.
    #[error("nothing to export yet: draw a path first")]
    NothingToExport,
    /// The worker thread panicked.
    #[error("a worker thread stopped without an answer (a bug: please report it)")]
    Lost,
}

/// One piece of work running on its own thread.
pub struct Job<T> {
    rx: Receiver<T>,
}

/// What polling a job found.
pub enum Poll<T> {
    /// Still running.
    Running,
    /// Finished with this.
    Done(T),
    /// The thread ended without an answer (it panicked).
    Lost,
}

impl<T: Send + 'static> Job<T> {
    /// Runs `work` on a new thread.
    pub fn spawn(work: impl FnOnce() -> T + Send + 'static) -> Self {
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            // The viewer may have moved on and dropped the receiver; then the answer is not wanted.
            let _ = tx.send(work());
        });
        Self { rx }
    }

    /// Takes the answer if it is there.
    pub fn poll(&self) -> Poll<T> {
        match self.rx.try_recv() {
            Ok(v) => Poll::Done(v),
            Err(TryRecvError::Empty) => Poll::Running,
            Err(TryRecvError::Disconnected) => Poll::Lost,
        }
    }

    /// `Some(Ok)` with its answer once it has one, `Some(Err)` once it was lost, `None` while it runs. A job answers
    /// once: the holder drops it after an answer.
    pub fn ended(&self) -> Option<Result<T, JobError>> {
        match self.poll() {
            Poll::Running => None,
            Poll::Done(v) => Some(Ok(v)),
            Poll::Lost => Some(Err(JobError::Lost)),
        }
    }
}

/// Polls the job in `slot`, emptying it when it has ended: `Some(Ok)` with its answer, `Some(Err)` when it was lost.
pub fn take_done<T: Send + 'static>(slot: &mut Option<Job<T>>) -> Option<Result<T, JobError>> {
    let result = slot.as_ref()?.ended()?;
    *slot = None;
    Some(result)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_job_answers_once_and_a_panicking_one_is_reported() {
        let mut slot = Some(Job::spawn(|| 6 * 7));
        let answer = loop {
            if let Some(a) = take_done(&mut slot) {
                break a;
            }
            std::thread::yield_now();
        };
        assert!(matches!(answer, Ok(42)));
        assert!(slot.is_none() && take_done(&mut slot).is_none());
        let mut lost: Option<Job<i32>> = Some(Job::spawn(|| panic!("this job panics on purpose")));
        let answer = loop {
            if let Some(a) = take_done(&mut lost) {
                break a;
            }
            std::thread::yield_now();
        };
        assert!(matches!(answer, Err(JobError::Lost)), "{:?}", answer.err());
    }
}
