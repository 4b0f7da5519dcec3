//! The motion core's error type: every variant names the file, and the line where there is one.

use std::path::PathBuf;

use super::bvh::BvhError;
use super::character::CharacterError;
use super::feet::FeetError;
use super::fit::FitError;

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
    /// A glTF file that cannot be used as a character.
    #[error(transparent)]
    Character(#[from] CharacterError),
    /// A library that cannot be planned with.
    #[error(transparent)]
    Fit(#[from] FitError),
    /// Input that parsed but cannot be used (no steps, unknown units, a bad library file, …).
    #[error("{}: {message}", path.display())]
    Input {
        /// The file at fault.
        path: PathBuf,
        /// What is wrong and what was expected.
        message: String,
    },
    /// A file or folder could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The system's reason.
        message: String,
        /// True when the path was the user's input (missing or unreadable), false for an output that failed.
        is_input: bool,
    },
}

impl Error {
    /// True when the user's input is at fault (CLI exit code 2), false for anything else (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Io { is_input, .. } => *is_input,
            _ => true,
        }
    }

    /// A bad-input error with a message.
    pub fn input(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Input { path: path.into(), message: message.into() }
    }

    /// An input that could not be read.
    pub fn read(path: impl Into<PathBuf>, e: &std::io::Error) -> Self {
        Error::Io { path: path.into(), message: format!("cannot read: {e}"), is_input: true }
    }

    /// An output that could not be written.
    pub fn write(path: impl Into<PathBuf>, e: &std::io::Error) -> Self {
        Error::Io { path: path.into(), message: format!("cannot write: {e}"), is_input: false }
    }
}
