//! Why captures or a library cannot be read: every variant names the file, and the line where there is one.

use std::path::PathBuf;

use crate::files::FileError;
use crate::motion::bvh::BvhError;
use crate::motion::feet::FeetError;

/// Anything that can go wrong reading captures or libraries.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A malformed BVH file.
    #[error(transparent)]
    Bvh(#[from] BvhError),
    /// The feet of a skeleton could not be found.
    #[error("{}: {problem}", path.display())]
    Feet {
        /// The capture.
        path: PathBuf,
        /// What was missing.
        problem: FeetError,
    },
    /// A file that cannot be read, written or used.
    #[error(transparent)]
    File(#[from] FileError),
}

impl Error {
    /// True when the user's input is at fault (CLI exit code 2), false for an output that failed (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::File(e) => e.is_bad_input(),
            _ => true,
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

    /// An output that could not be written.
    pub fn write(path: impl Into<PathBuf>, e: &std::io::Error) -> Self {
        FileError::write(path, e).into()
    }
}
