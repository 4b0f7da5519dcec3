//! Why a path cannot be read or planned: a bad path or plan file, a library that cannot be planned with, or the
//! captures behind the library.

use std::path::PathBuf;

use crate::files::FileError;
use crate::planning::PlanError;

/// Anything that can go wrong reading paths and plans or planning.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A library that cannot be planned with.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The captures or library behind a plan.
    #[error(transparent)]
    Motion(#[from] crate::motion::Error),
    /// A path or plan file that cannot be read, written or used.
    #[error(transparent)]
    File(#[from] FileError),
}

impl Error {
    /// True when the user's input is at fault (CLI exit code 2), false for an output that failed (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Motion(e) => e.is_bad_input(),
            Error::File(e) => e.is_bad_input(),
            Error::Plan(_) => true,
        }
    }

    /// A bad-input error with a message.
    pub fn input(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        FileError::input(path, message).into()
    }

    /// An input that could not be read.
    pub fn read(path: impl Into<PathBuf>, e: &std::io::Error) -> Self {
        FileError::read(path, e).into()
    }
}
