//! What can be wrong in a BVH file, with the file and line it was found on.

use std::fmt;
use std::path::{Path, PathBuf};

/// A BVH file could not be read; names the file and line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}:{line}: {kind}", path.display())]
pub struct BvhError {
    /// File being read.
    pub path: PathBuf,
    /// 1-based line of the problem (0 when the file could not be opened).
    pub line: usize,
    /// What was wrong.
    pub kind: BvhErrorKind,
}

impl BvhError {
    pub(super) fn new(path: &Path, line: usize, kind: BvhErrorKind) -> Self {
        Self { path: path.to_path_buf(), line, kind }
    }
}

/// What was wrong in a BVH file.
#[derive(Debug, Clone, PartialEq)]
pub enum BvhErrorKind {
    /// The file could not be read.
    Io(String),
    /// Bytes that are not UTF-8 text.
    NotUtf8,
    /// Nothing in the file.
    Empty,
    /// A token other than the one the grammar needs.
    Expected {
        /// What the grammar needs here.
        what: &'static str,
        /// What the file has instead.
        found: String,
    },
    /// The file ends where more is needed.
    Truncated {
        /// What the grammar needs here.
        expected: &'static str,
    },
    /// `MOTION` while a joint's braces are still open.
    UnclosedJoint {
        /// The open joint.
        name: String,
        /// Where it was declared.
        line: usize,
    },
    /// A channel name that is not X/Y/Z position/rotation.
    UnknownChannel(String),
    /// A channel count that is not 0 to 6.
    BadChannelCount(String),
    /// Two CHANNELS lines in one joint.
    DuplicateChannels(String),
    /// Not a number where one is needed.
    NotANumber(String),
    /// `nan` or `inf`.
    NotFinite(String),
    /// A number too large for the 32-bit floats motion is kept in.
    OutOfRange(String),
    /// `Frames:` is not a whole number.
    BadFrameCount(String),
    /// `Frames: 0`.
    NoFrames,
    /// `Frame Time:` is zero or negative.
    BadFrameTime(String),
    /// A frame line with the wrong number of values.
    FrameWidth {
        /// 0-based frame index.
        frame: usize,
        /// Values on the line.
        found: usize,
        /// Channels in the hierarchy.
        expected: usize,
    },
    /// Fewer frame lines than `Frames:` says.
    MissingFrames {
        /// Frame lines read.
        found: usize,
        /// Frames announced.
        announced: usize,
        /// Line of `Frames:`.
        frames_line: usize,
    },
    /// More frame lines than `Frames:` says.
    ExtraFrames {
        /// Frames announced.
        announced: usize,
        /// Line of `Frames:`.
        frames_line: usize,
    },
}

impl fmt::Display for BvhErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io(e) => write!(f, "cannot read file: {e}"),
            Self::NotUtf8 => write!(f, "not a text file (invalid UTF-8 on this line)"),
            Self::Empty => write!(f, "empty file, expected HIERARCHY"),
            Self::Expected { what, found } => write!(f, "expected {what}, found '{found}'"),
            Self::Truncated { expected } => write!(f, "file ends too early, expected {expected}"),
            Self::UnclosedJoint { name, line } => {
                write!(f, "missing '}}': joint '{name}' opened on line {line} is not closed before MOTION")
            }
            Self::UnknownChannel(c) => {
                write!(
                    f,
                    "unknown channel '{c}', expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation"
                )
            }
            Self::BadChannelCount(c) => write!(f, "expected a channel count from 0 to 6, found '{c}'"),
            Self::DuplicateChannels(j) => write!(f, "joint '{j}' has a second CHANNELS line"),
            Self::NotANumber(t) => write!(f, "expected a number, found '{t}'"),
            Self::NotFinite(t) => write!(f, "expected a finite number, found '{t}'"),
            Self::OutOfRange(t) => write!(f, "expected a number within ±3.4e38 (a 32-bit float), found '{t}'"),
            Self::BadFrameCount(t) => write!(f, "expected a whole number of frames, found '{t}'"),
            Self::NoFrames => write!(f, "no frames: Frames: is 0, expected at least one frame"),
            Self::BadFrameTime(t) => write!(f, "expected a positive Frame Time in seconds, found '{t}'"),
            Self::FrameWidth { frame, found, expected } => {
                let how = if found < expected { "too few" } else { "too many" };
                write!(f, "frame {frame} has {found} values ({how}), expected {expected} (one per channel)")
            }
            Self::MissingFrames { found, announced, frames_line } => {
                write!(f, "file ends after {found} frames, but Frames: on line {frames_line} announces {announced}")
            }
            Self::ExtraFrames { announced, frames_line } => {
                write!(f, "more frame lines than the {announced} announced by Frames: on line {frames_line}")
            }
        }
    }
}
