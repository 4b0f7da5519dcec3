//! BVH reader: hierarchy and motion, in the file's own units, with errors that name the line.
//!
//! The hierarchy is parsed with an explicit stack (no recursion, so a deep or hostile file cannot overflow the call
//! stack) and the motion section line by line into one flat `Vec<f32>` (no per-token allocation, so a large file
//! costs about 4 bytes per number it holds).

use std::path::Path;

/// A parsed BVH file: hierarchy plus every frame's channel values.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    /// Joints in file order.
    pub joints: Vec<BvhJoint>,
    /// Seconds between frames.
    pub frame_time_s: f64,
    /// Number of channels in one frame.
    pub channel_count: usize,
    /// Channel values, frame after frame (`frame * channel_count + channel`), in file units and degrees.
    pub values: Vec<f32>,
}

impl Bvh {
    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.values.len().checked_div(self.channel_count).unwrap_or(0)
    }

    /// The values of one frame.
    pub fn frame(&self, frame: usize) -> &[f32] {
        &self.values[frame * self.channel_count..(frame + 1) * self.channel_count]
    }

    /// Reads and parses a file, streaming its frames: the header (up to the line with `Frame Time:`) is read whole,
    /// then each frame line is parsed into the numbers as it is read, so memory is the numbers (4 bytes each) plus
    /// one line, not the file's text. A header that does not end where expected is parsed from the whole file, which
    /// gives the same result or error as [`Self::parse_bytes`].
    pub fn from_path(path: &Path) -> Result<Self, BvhError> {
        use std::io::BufRead;
        let io =
            |e: std::io::Error| BvhError { path: path.to_path_buf(), line: 0, kind: BvhErrorKind::Io(e.to_string()) };
        let size = std::fs::metadata(path).map_err(io)?.len() as usize;
        let mut reader = std::io::BufReader::with_capacity(1 << 16, std::fs::File::open(path).map_err(io)?);
        let (mut header, mut line) = (Vec::new(), Vec::new());
        let mut motion = false;
        let mut header_lines = 0;
        loop {
            line.clear();
            if reader.read_until(b'\n', &mut line).map_err(io)? == 0 {
                // No frame time line: the whole file is the header; parse it as such for the right error.
                return Self::parse_bytes(&header, path);
            }
            header.extend_from_slice(&line);
            header_lines += 1;
            let upper = line.to_ascii_uppercase();
            motion |= upper.windows(6).any(|w| w == b"MOTION");
            if motion && upper.windows(5).any(|w| w == b"TIME:") {
                break;
            }
        }
        let whole = |mut header: Vec<u8>, mut reader: std::io::BufReader<std::fs::File>| {
            reader.read_to_end(&mut header).map_err(io)?;
            Self::parse_bytes(&header, path)
        };
        use std::io::Read;
        let Ok(text) = std::str::from_utf8(&header) else { return whole(header, reader) };
        let Ok(head) = parse_header(text, path) else { return whole(header, reader) };
        if !head.rest_is_blank {
            return whole(header, reader);
        }
        let mut frames = FrameReader::new(head.channel_count, head.frames, head.frames_line, head.time_line, size);
        let mut number = header_lines;
        loop {
            line.clear();
            if reader.read_until(b'\n', &mut line).map_err(io)? == 0 {
                break;
            }
            number += 1;
            let text = std::str::from_utf8(&line).map_err(|_| BvhError::new(path, number, BvhErrorKind::NotUtf8))?;
            frames.line(text, number, path)?;
        }
        let values = frames.finish(path)?;
        Ok(Self { joints: head.joints, frame_time_s: head.frame_time_s, channel_count: head.channel_count, values })
    }

    /// Parses file contents; `path` only labels errors.
    pub fn parse_bytes(bytes: &[u8], path: &Path) -> Result<Self, BvhError> {
        let text = match std::str::from_utf8(bytes) {
            Ok(text) => text,
            Err(e) => {
                let line = 1 + bytes[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count();
                return Err(BvhError::new(path, line, BvhErrorKind::NotUtf8));
            }
        };
        // Classic Mac OS ends lines with a carriage return alone: read as line feeds, its lines count as lines.
        if text.contains('\r') && !text.contains('\n') {
            return Self::parse_str(&text.replace('\r', "\n"), path);
        }
        Self::parse_str(text, path)
    }

    /// Parses file text; `path` only labels errors.
    pub fn parse_str(text: &str, path: &Path) -> Result<Self, BvhError> {
        let head = parse_header(text, path)?;
        let mut lexer = head.lexer;
        let rest = lexer.rest_of_line();
        if !rest.is_empty() {
            return Err(BvhError::new(
                path,
                lexer.last_line(),
                BvhErrorKind::Expected { what: "end of line after Frame Time", found: rest.into() },
            ));
        }
        lexer.next_line();
        let remaining = lexer.rest().len();
        let mut frames = FrameReader::new(head.channel_count, head.frames, head.frames_line, head.time_line, remaining);
        while let Some((line_text, line)) = lexer.next_line() {
            frames.line(line_text, line, path)?;
        }
        let values = frames.finish(path)?;
        Ok(Self { joints: head.joints, frame_time_s: head.frame_time_s, channel_count: head.channel_count, values })
    }
}

/// What comes before the frames.
struct Header<'a> {
    joints: Vec<BvhJoint>,
    channel_count: usize,
    frames: usize,
    frames_line: usize,
    frame_time_s: f64,
    /// Line of the frame time, where a file without frames ends.
    time_line: usize,
    /// True if nothing but whitespace follows the frame time.
    rest_is_blank: bool,
    /// Positioned just after the frame time.
    lexer: Lexer<'a>,
}

/// Parses the hierarchy, `Frames:` and `Frame Time:`.
fn parse_header<'a>(text: &'a str, path: &Path) -> Result<Header<'a>, BvhError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lexer = Lexer::new(text);
    let err = |line: usize, kind: BvhErrorKind| BvhError::new(path, line, kind);

    match lexer.next() {
        Some((tok, _)) if tok.eq_ignore_ascii_case("HIERARCHY") => {}
        Some((tok, line)) => {
            return Err(err(line, BvhErrorKind::Expected { what: "HIERARCHY", found: tok.into() }));
        }
        None => return Err(err(1, BvhErrorKind::Empty)),
    }

    let joints = parse_hierarchy(&mut lexer, path)?;
    let channel_count = joints.iter().map(|j| j.channels.len()).sum();

    let (frames, frames_line) = lexer.expect_labelled_number(path, &["Frames:"], "Frames: <count>")?;
    if !(frames.is_finite() && frames.fract() == 0.0 && frames >= 0.0) {
        return Err(err(frames_line, BvhErrorKind::BadFrameCount(frames.to_string())));
    }
    if frames == 0.0 {
        return Err(err(frames_line, BvhErrorKind::NoFrames));
    }
    let frames = frames as usize;
    let (frame_time_s, time_line) = lexer.expect_labelled_number(path, &["Frame", "Time:"], "Frame Time: <seconds>")?;
    if !(frame_time_s.is_finite() && frame_time_s > 0.0) {
        return Err(err(time_line, BvhErrorKind::BadFrameTime(frame_time_s.to_string())));
    }

    let time_line = lexer.last_line();
    let rest_is_blank = lexer.rest().trim().is_empty();
    Ok(Header { joints, channel_count, frames, frames_line, frame_time_s, time_line, rest_is_blank, lexer })
}

mod error;
mod frames;
mod hierarchy;
mod joint;
mod lexer;

pub use error::{BvhError, BvhErrorKind};
use frames::FrameReader;
use hierarchy::parse_hierarchy;
pub use joint::{BvhJoint, Channel};
use lexer::Lexer;

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;

    const TINY: &str = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n JOINT Left Leg\n {\n  OFFSET 1 -2 0\n  CHANNELS 3 Xrotation Zrotation Yrotation\n  End Site\n  {\n   OFFSET 0 -3 0\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.5\n1 2 3 4 5 6 7 8 9\n-1 -2 -3 -4 -5 -6 -7 -8 -9\n";

    fn parse(text: &str) -> Result<Bvh, BvhError> {
        Bvh::parse_str(text, Path::new("t.bvh"))
    }

    #[test]
    fn parses_hierarchy_channels_and_frames() {
        let bvh = parse(TINY).unwrap();
        assert_eq!(bvh.joints.len(), 2);
        assert_eq!(bvh.joints[1].name, "Left Leg");
        assert_eq!(bvh.joints[1].parent, Some(0));
        assert_eq!(bvh.joints[1].offset, Vec3::new(1.0, -2.0, 0.0));
        assert_eq!(bvh.joints[1].channels, vec![Channel::Xrotation, Channel::Zrotation, Channel::Yrotation]);
        assert_eq!(bvh.joints[1].first_channel, 6);
        assert_eq!(bvh.joints[1].end_site, Some(Vec3::new(0.0, -3.0, 0.0)));
        assert_eq!(bvh.frame_count(), 2);
        assert_eq!(bvh.frame(1)[8], -9.0);
        assert_eq!(bvh.frame_time_s, 0.5);
    }

    #[test]
    fn accepts_crlf_bom_tabs_and_glued_labels() {
        let dirty =
            format!("\u{feff}{}", TINY.replace('\n', "\r\n").replace(' ', "\t").replace("Frames:\t2", "Frames:2"));
        let clean = parse(TINY).unwrap();
        assert_eq!(parse(&dirty).unwrap(), Bvh { joints: parse(&dirty).unwrap().joints, ..clean.clone() });
        assert_eq!(parse(&dirty).unwrap().joints[1].name, "Left\tLeg");
        // Classic Mac OS line ends, and an error in such a file still names its line.
        let mac = TINY.replace('\n', "\r");
        assert_eq!(Bvh::parse_bytes(mac.as_bytes(), Path::new("mac.bvh")).unwrap(), clean);
        let broken = TINY.replace("Frames: 2", "Frames: 3").replace('\n', "\r");
        let e = Bvh::parse_bytes(broken.as_bytes(), Path::new("mac.bvh")).unwrap_err();
        assert_eq!(e.line, 20, "{e}");
    }

    #[test]
    fn errors_name_their_line() {
        let cases: &[(&str, &str, usize, &str)] = &[
            ("Frames: 2", "Frames: 3", 20, "announces 3"),
            ("Frames: 2", "Frames: 1", 20, "more frame lines"),
            ("Frames: 2", "Frames: 0", 17, "no frames"),
            ("Frame Time: 0.5", "Frame Time: -1", 18, "positive Frame Time"),
            ("7 8 9\n-1", "7 8\n-1", 19, "too few"),
            ("7 8 9\n-1", "7 8 9 10\n-1", 19, "too many"),
            ("-5 -6", "-5 x", 20, "found 'x'"),
            ("-5 -6", "-5 NaN", 20, "finite"),
            ("Zrotation Yrotation\n  End", "Zrotation Wrotation\n  End", 9, "unknown channel 'Wrotation'"),
            ("  }\n }\n}\nMOTION", "  }\n }\nMOTION", 15, "missing '}'"),
        ];
        for (from, to, line, message) in cases {
            let text = TINY.replacen(from, to, 1);
            assert_ne!(text, TINY, "case {to} did not apply");
            let e = parse(&text).unwrap_err();
            assert_eq!(e.line, *line, "{to}: {e}");
            assert!(e.to_string().contains(message), "{to}: {e}");
        }
    }

    #[test]
    fn truncated_file_is_an_error() {
        // Cut after each whole line: every prefix is incomplete.
        let ends: Vec<usize> = TINY.match_indices('\n').map(|(i, _)| i + 1).collect();
        for &cut in &ends[..ends.len() - 1] {
            let e = parse(&TINY[..cut]).unwrap_err();
            assert!(
                matches!(
                    e.kind,
                    BvhErrorKind::Truncated { .. }
                        | BvhErrorKind::MissingFrames { .. }
                        | BvhErrorKind::FrameWidth { .. }
                ),
                "{cut}: {e}"
            );
        }
    }

    #[test]
    fn deep_hierarchy_does_not_overflow() {
        let depth = 200_000;
        let mut text = String::from("HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n");
        for _ in 0..depth {
            text.push_str("JOINT j\n{\nOFFSET 0 1 0\n");
        }
        text.push_str(&"}\n".repeat(depth + 1));
        text.push_str("MOTION\nFrames: 1\nFrame Time: 0.1\n\n");
        // No channels: the one frame is an empty line, which the reader treats as missing.
        assert!(parse(&text).is_err());
        let text =
            text.replace("CHANNELS 0", "CHANNELS 1 Xrotation").replace("Frame Time: 0.1\n\n", "Frame Time: 0.1\n0\n");
        assert_eq!(parse(&text).unwrap().joints.len(), depth + 1);
    }
}
