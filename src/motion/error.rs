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
    /// No length unit makes the skeleton's legs a person's, and none was given.
    #[error("{}: cannot infer the length unit: the legs have length {leg}", path.display())]
    UnknownUnits {
        /// The capture.
        path: PathBuf,
        /// Pelvis to ankle, in the file's own unit.
        leg: f32,
    },
    /// A saved step library that cannot be used.
    #[error("{}: {problem}", path.display())]
    Library {
        /// The library file.
        path: PathBuf,
        /// What is wrong with it.
        problem: LibraryFileError,
    },
    /// A file that cannot be read, written or used.
    #[error(transparent)]
    File(#[from] FileError),
}

/// Why a saved library file cannot be used: another file, another format version, or damaged contents.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LibraryFileError {
    /// The file does not start with a library's magic bytes.
    #[error("not a footfall library")]
    NotALibrary,
    /// Given with other library inputs: a saved library is read alone, and the others would be read as captures.
    #[error(
        "a saved library is given alone, here with {others} other input(s); to plan from it and other captures, \
         extract their captures into one library (`footfall extract DIR... --out mixed.fflib`)"
    )]
    NotAlone {
        /// How many other inputs came with it.
        others: usize,
    },
    /// Written by a footfall with another format.
    #[error("library format version {found}, expected {expected}")]
    Version {
        /// The file's version.
        found: u32,
        /// The version this footfall reads and writes.
        expected: u32,
    },
    /// The contents do not decode.
    #[error("corrupt library ({0})")]
    Corrupt(String),
    /// The steps and their gaits differ in number (a damaged or hand-made file, as are the cases below).
    #[error("inconsistent library: {gaits} gaits for {steps} steps")]
    GaitCount {
        /// Gaits saved.
        gaits: usize,
        /// Steps saved.
        steps: usize,
    },
    /// A capture's skeleton or feet name joints it does not have.
    #[error("source {source_index} has an inconsistent skeleton")]
    Skeleton {
        /// The capture's index.
        source_index: usize,
    },
    /// A step names a capture past the library's.
    #[error("step {step} names source {source_index} of {sources}")]
    StepSource {
        /// The step's index.
        step: usize,
        /// The capture it names.
        source_index: usize,
        /// Captures in the library.
        sources: usize,
    },
    /// A step's frames do not fit its own lengths or its capture's skeleton.
    #[error("step {step} has inconsistent frame data")]
    StepFrames {
        /// The step's index.
        step: usize,
    },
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
