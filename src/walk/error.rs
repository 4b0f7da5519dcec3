//! Why a walk cannot be made or exported: a character that cannot be used or driven, a bone map that does not fit
//! it, or the plan and captures behind the walk.

use std::path::PathBuf;

use crate::files::FileError;
use crate::walk::character::CharacterError;
use crate::walk::retarget::{BoneMapError, RetargetError};

/// Anything that can go wrong loading a character, stitching a walk onto it or exporting it.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A glTF file that cannot be used as a character.
    #[error(transparent)]
    Character(#[from] CharacterError),
    /// A character that cannot be driven through its bone map (the error names the character).
    #[error(transparent)]
    Retarget(#[from] RetargetError),
    /// A capture in the plan whose skeleton cannot be retargeted.
    #[error("{}: {source}", path.display())]
    CaptureRetarget {
        /// The capture.
        path: PathBuf,
        /// Why.
        source: RetargetError,
    },
    /// A bone map file that does not fit its character (the message names the file).
    #[error(transparent)]
    BoneMap(#[from] BoneMapError),
    /// The plan behind the walk.
    #[error(transparent)]
    Planning(#[from] crate::planning::Error),
    /// The captures behind the walk.
    #[error(transparent)]
    Motion(#[from] crate::motion::Error),
    /// A plan that does not fit the library it is stitched or exported with.
    #[error(transparent)]
    Plan(#[from] PlanMismatch),
    /// A bone map or export file that cannot be read, written or used.
    #[error(transparent)]
    File(#[from] FileError),
}

/// A plan that cannot be walked with this library: one without steps, or one saved with another library (a step or
/// capture index past its end).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PlanMismatch {
    /// No steps: nothing to walk.
    #[error("plan: the plan has no steps to {0}")]
    NoSteps(&'static str),
    /// A planned step naming a library step the library does not have.
    #[error("plan: step {planned} refers to library step {library_step}, past the library's {steps} steps")]
    StepPastLibrary {
        /// The step's index in the plan.
        planned: usize,
        /// The library step it names.
        library_step: usize,
        /// Steps in the library.
        steps: usize,
    },
    /// A library step naming a capture the library does not have.
    #[error("plan: capture {index} is past the library's {sources} captures")]
    SourcePastLibrary {
        /// The capture's index.
        index: usize,
        /// Captures in the library.
        sources: usize,
    },
}

impl From<crate::planning::PlanError> for Error {
    fn from(e: crate::planning::PlanError) -> Self {
        Error::Planning(e.into())
    }
}

impl Error {
    /// True when the user's input is at fault (CLI exit code 2), false for an output that failed (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Character(_)
            | Error::Retarget(_)
            | Error::CaptureRetarget { .. }
            | Error::BoneMap(_)
            | Error::Plan(_) => true,
            Error::Planning(e) => e.is_bad_input(),
            Error::Motion(e) => e.is_bad_input(),
            Error::File(e) => e.is_bad_input(),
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
