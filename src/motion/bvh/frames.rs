//! The motion section: frame lines into one flat list of numbers, each line checked against the header.

use std::path::Path;

use super::error::{BvhError, BvhErrorKind};

/// Frame lines into numbers, one line at a time, checking each against the header.
pub(super) struct FrameReader {
    values: Vec<f32>,
    channel_count: usize,
    frames: usize,
    frames_line: usize,
    seen: usize,
    /// Line of the last non-empty line, where "file ends too early" points.
    last_content_line: usize,
}

impl FrameReader {
    /// `remaining` is the bytes left after the header: a header can announce any count, so no more is reserved
    /// than that text could hold.
    pub(super) fn new(
        channel_count: usize,
        frames: usize,
        frames_line: usize,
        time_line: usize,
        remaining: usize,
    ) -> Self {
        let values = Vec::with_capacity(frames.saturating_mul(channel_count).min(remaining / 2 + 1));
        Self { values, channel_count, frames, frames_line, seen: 0, last_content_line: time_line }
    }

    pub(super) fn line(&mut self, text: &str, line: usize, path: &Path) -> Result<(), BvhError> {
        let text = text.trim();
        if text.is_empty() {
            return Ok(());
        }
        self.last_content_line = line;
        if self.seen == self.frames {
            let kind = BvhErrorKind::ExtraFrames { announced: self.frames, frames_line: self.frames_line };
            return Err(BvhError::new(path, line, kind));
        }
        let before = self.values.len();
        for tok in text.split_ascii_whitespace() {
            let v = match tok.parse::<f32>() {
                Ok(v) if v.is_finite() => v,
                Ok(_) if tok.parse::<f64>().is_ok_and(f64::is_finite) => {
                    return Err(BvhError::new(path, line, BvhErrorKind::OutOfRange(tok.into())));
                }
                Ok(_) => return Err(BvhError::new(path, line, BvhErrorKind::NotFinite(tok.into()))),
                Err(_) => return Err(BvhError::new(path, line, BvhErrorKind::NotANumber(tok.into()))),
            };
            self.values.push(v);
        }
        let found = self.values.len() - before;
        if found != self.channel_count {
            let kind = BvhErrorKind::FrameWidth { frame: self.seen, found, expected: self.channel_count };
            return Err(BvhError::new(path, line, kind));
        }
        self.seen += 1;
        Ok(())
    }

    pub(super) fn finish(self, path: &Path) -> Result<Vec<f32>, BvhError> {
        if self.seen < self.frames {
            let kind =
                BvhErrorKind::MissingFrames { found: self.seen, announced: self.frames, frames_line: self.frames_line };
            return Err(BvhError::new(path, self.last_content_line, kind));
        }
        Ok(self.values)
    }
}
