//! The crate's one error: whichever layer failed, with its file and line, and whether the user's input was at fault.

use std::path::PathBuf;

use crate::files::FileError;

/// Anything that can go wrong from reading captures to exporting a walk.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Captures or a step library.
    #[error(transparent)]
    Motion(#[from] crate::motion::Error),
    /// A path, a plan or planning.
    #[error(transparent)]
    Planning(#[from] crate::planning::Error),
    /// A character, its bone map, stitching or export.
    #[error(transparent)]
    Walk(#[from] crate::walk::Error),
    /// Any other file that cannot be read, written or used.
    #[error(transparent)]
    File(#[from] FileError),
    /// The viewer's window: no display to open it on, or its event loop failed.
    #[cfg(feature = "render")]
    #[error(transparent)]
    Display(#[from] DisplayError),
}

/// Why the viewer's window cannot be shown: there is no file involved, only the display.
#[cfg(feature = "render")]
#[derive(Debug, thiserror::Error)]
pub enum DisplayError {
    /// No display to open a window on (no X11 or Wayland server, as on a headless machine).
    #[error("cannot open the display: {0} (no X11 or Wayland? try xvfb-run, or `footfall render`)")]
    Open(winit::error::EventLoopError),
    /// The window opened, but its event loop stopped with an error.
    #[error("the window's event loop failed: {0}")]
    EventLoop(winit::error::EventLoopError),
}

impl From<crate::planning::PlanError> for Error {
    fn from(e: crate::planning::PlanError) -> Self {
        Error::Planning(e.into())
    }
}

impl From<crate::walk::character::CharacterError> for Error {
    fn from(e: crate::walk::character::CharacterError) -> Self {
        Error::Walk(e.into())
    }
}

impl From<crate::motion::bvh::BvhError> for Error {
    fn from(e: crate::motion::bvh::BvhError) -> Self {
        Error::Motion(e.into())
    }
}

impl Error {
    /// True when the user's input is at fault (CLI exit code 2), false for anything else (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Motion(e) => e.is_bad_input(),
            Error::Planning(e) => e.is_bad_input(),
            Error::Walk(e) => e.is_bad_input(),
            Error::File(e) => e.is_bad_input(),
            // The machine's display, not the user's input.
            #[cfg(feature = "render")]
            Error::Display(_) => false,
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

    /// An output that could not be made, for a reason that is not the system's.
    pub fn output(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        FileError::output(path, message).into()
    }
}
