//! BVH reader: hierarchy and motion, in the file's own units, with errors that name the line.
//!
//! The hierarchy is parsed with an explicit stack (no recursion, so a deep or hostile file cannot overflow the call
//! stack) and the motion section line by line into one flat `Vec<f32>` (no per-token allocation, so a large file
//! costs about 4 bytes per number it holds).

use std::fmt;
use std::path::{Path, PathBuf};

use glam::Vec3;

/// One animation channel of a joint, as written after `CHANNELS`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Channel {
    /// Translation along X.
    Xposition,
    /// Translation along Y.
    Yposition,
    /// Translation along Z.
    Zposition,
    /// Rotation about X, degrees in the file.
    Xrotation,
    /// Rotation about Y, degrees in the file.
    Yrotation,
    /// Rotation about Z, degrees in the file.
    Zrotation,
}

impl Channel {
    fn parse(token: &str) -> Option<Self> {
        // Exporters disagree on case ("Xrotation", "XROTATION", "xRotation"); the meaning does not.
        let lower = token.to_ascii_lowercase();
        Some(match lower.as_str() {
            "xposition" => Self::Xposition,
            "yposition" => Self::Yposition,
            "zposition" => Self::Zposition,
            "xrotation" => Self::Xrotation,
            "yrotation" => Self::Yrotation,
            "zrotation" => Self::Zrotation,
            _ => return None,
        })
    }

    /// True for the three translation channels.
    pub fn is_position(self) -> bool {
        matches!(self, Self::Xposition | Self::Yposition | Self::Zposition)
    }
}

/// A joint of the hierarchy, in file order (a parent always comes before its children).
#[derive(Clone, Debug, PartialEq)]
pub struct BvhJoint {
    /// Name as written after `ROOT`/`JOINT` (the rest of that line, so names with spaces survive).
    pub name: String,
    /// Index of the parent joint; `None` for a root.
    pub parent: Option<usize>,
    /// `OFFSET` from the parent, in file units.
    pub offset: Vec3,
    /// Channels in the file's order for this joint.
    pub channels: Vec<Channel>,
    /// Index of this joint's first channel within a frame's values.
    pub first_channel: usize,
    /// Offset of an `End Site` below this joint, if any.
    pub end_site: Option<Vec3>,
    /// Line where the joint is declared.
    pub line: usize,
}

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
        let remaining = lexer.text.len() - lexer.pos;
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
    let rest_is_blank = text[lexer.pos..].trim().is_empty();
    Ok(Header { joints, channel_count, frames, frames_line, frame_time_s, time_line, rest_is_blank, lexer })
}

/// Walks `text` token by token, counting lines, without allocating.
struct Lexer<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
    /// Line of the last token or non-empty line read, where "file ends too early" points.
    last_content_line: usize,
}

impl<'a> Lexer<'a> {
    fn new(text: &'a str) -> Self {
        Self { text, pos: 0, line: 1, last_content_line: 1 }
    }

    fn skip_whitespace(&mut self) {
        let bytes = self.text.as_bytes();
        while let Some(&b) = bytes.get(self.pos) {
            if b == b'\n' {
                self.line += 1;
            } else if !b.is_ascii_whitespace() {
                break;
            }
            self.pos += 1;
        }
    }

    /// Next whitespace-separated token and its line.
    fn next(&mut self) -> Option<(&'a str, usize)> {
        self.skip_whitespace();
        let bytes = self.text.as_bytes();
        let start = self.pos;
        while self.pos < bytes.len() && !bytes[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        if self.pos == start {
            return None;
        }
        self.last_content_line = self.line;
        Some((&self.text[start..self.pos], self.line))
    }

    /// The rest of the current line, trimmed (for joint names, which may contain spaces).
    fn rest_of_line(&mut self) -> &'a str {
        let rest = &self.text[self.pos..];
        let end = rest.find('\n').unwrap_or(rest.len());
        self.pos += end;
        rest[..end].trim()
    }

    /// The next full line (without its newline) and its number; `None` at the end of the text.
    fn next_line(&mut self) -> Option<(&'a str, usize)> {
        if self.pos >= self.text.len() {
            return None;
        }
        let rest = &self.text[self.pos..];
        let line = self.line;
        match rest.find('\n') {
            Some(end) => {
                self.pos += end + 1;
                self.line += 1;
                Some((&rest[..end], line))
            }
            None => {
                self.pos = self.text.len();
                Some((rest, line))
            }
        }
    }

    fn last_line(&self) -> usize {
        self.last_content_line
    }

    fn expect_token(&mut self, path: &Path, what: &'static str) -> Result<(&'a str, usize), BvhError> {
        self.next().ok_or_else(|| BvhError::new(path, self.last_line(), BvhErrorKind::Truncated { expected: what }))
    }

    fn expect_vec3(&mut self, path: &Path) -> Result<Vec3, BvhError> {
        let mut v = [0.0f32; 3];
        for c in &mut v {
            let (tok, line) = self.expect_token(path, "three OFFSET numbers")?;
            // Offsets are kept as f32: a number past its range (1e308) would become infinite, not an offset.
            *c = parse_number(tok)
                .and_then(|x| Some(x as f32).filter(|x| x.is_finite()).ok_or(BvhErrorKind::OutOfRange(tok.into())))
                .map_err(|kind| BvhError::new(path, line, kind))?;
        }
        Ok(Vec3::from(v))
    }

    /// Reads `label...` then a number; also accepts a label glued to its number (`Frames:102`).
    fn expect_labelled_number(
        &mut self,
        path: &Path,
        labels: &[&'static str],
        what: &'static str,
    ) -> Result<(f64, usize), BvhError> {
        let mut glued = None;
        for (i, label) in labels.iter().enumerate() {
            let (tok, line) = self.expect_token(path, what)?;
            let is_last = i + 1 == labels.len();
            if tok.eq_ignore_ascii_case(label) {
                continue;
            }
            // `get`, not slicing: the label's length may fall inside a multi-byte character (found by fuzzing).
            if is_last
                && tok.len() > label.len()
                && let (Some(head), Some(rest)) = (tok.get(..label.len()), tok.get(label.len()..))
                && head.eq_ignore_ascii_case(label)
            {
                glued = Some((rest, line));
                continue;
            }
            return Err(BvhError::new(path, line, BvhErrorKind::Expected { what, found: tok.into() }));
        }
        let (tok, line) = match glued {
            Some(g) => g,
            None => self.expect_token(path, what)?,
        };
        let value = parse_number(tok).map_err(|kind| BvhError::new(path, line, kind))?;
        Ok((value, line))
    }
}

fn parse_number(tok: &str) -> Result<f64, BvhErrorKind> {
    match tok.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(BvhErrorKind::NotFinite(tok.into())),
        Err(_) => Err(BvhErrorKind::NotANumber(tok.into())),
    }
}

/// A `{` still waiting for its `}`: a joint, or an End Site of a joint.
struct OpenBlock {
    joint: usize,
    end_site: bool,
}

fn parse_hierarchy(lexer: &mut Lexer<'_>, path: &Path) -> Result<Vec<BvhJoint>, BvhError> {
    let err = |line: usize, kind: BvhErrorKind| BvhError::new(path, line, kind);
    let mut joints: Vec<BvhJoint> = Vec::new();
    let mut stack: Vec<OpenBlock> = Vec::new();
    let mut channel_count = 0usize;

    loop {
        let Some((tok, line)) = lexer.next() else {
            let expected = if stack.is_empty() { "ROOT or MOTION" } else { "'}' closing the open joint" };
            return Err(err(lexer.last_line(), BvhErrorKind::Truncated { expected }));
        };
        let keyword = tok.to_ascii_uppercase();
        match keyword.as_str() {
            "ROOT" | "JOINT" => {
                let is_root = keyword == "ROOT";
                if is_root != stack.is_empty() {
                    let what = if is_root {
                        "JOINT inside a joint (ROOT only at top level)"
                    } else {
                        "ROOT (JOINT needs an enclosing joint)"
                    };
                    return Err(err(line, BvhErrorKind::Expected { what, found: tok.into() }));
                }
                if stack.last().is_some_and(|b| b.end_site) {
                    return Err(err(line, BvhErrorKind::Expected { what: "'}' closing End Site", found: tok.into() }));
                }
                let name = lexer.rest_of_line();
                if name.is_empty() || name == "{" {
                    return Err(err(line, BvhErrorKind::Expected { what: "a joint name", found: name.into() }));
                }
                let (brace, brace_line) = lexer.expect_token(path, "'{'")?;
                if brace != "{" {
                    return Err(err(brace_line, BvhErrorKind::Expected { what: "'{'", found: brace.into() }));
                }
                joints.push(BvhJoint {
                    name: name.to_string(),
                    parent: stack.last().map(|b| b.joint),
                    offset: Vec3::ZERO,
                    channels: Vec::new(),
                    first_channel: channel_count,
                    end_site: None,
                    line,
                });
                stack.push(OpenBlock { joint: joints.len() - 1, end_site: false });
            }
            "END" => {
                let Some(top) = stack.last() else {
                    return Err(err(line, BvhErrorKind::Expected { what: "ROOT or MOTION", found: tok.into() }));
                };
                let joint = top.joint;
                let (site, site_line) = lexer.expect_token(path, "'Site'")?;
                if !site.eq_ignore_ascii_case("Site") {
                    return Err(err(
                        site_line,
                        BvhErrorKind::Expected { what: "'Site' after 'End'", found: site.into() },
                    ));
                }
                let (brace, brace_line) = lexer.expect_token(path, "'{'")?;
                if brace != "{" {
                    return Err(err(brace_line, BvhErrorKind::Expected { what: "'{'", found: brace.into() }));
                }
                stack.push(OpenBlock { joint, end_site: true });
            }
            "OFFSET" => {
                let Some(top) = stack.last() else {
                    return Err(err(line, BvhErrorKind::Expected { what: "ROOT or MOTION", found: tok.into() }));
                };
                let (joint, end_site) = (top.joint, top.end_site);
                let offset = lexer.expect_vec3(path)?;
                if end_site {
                    joints[joint].end_site = Some(offset);
                } else {
                    joints[joint].offset = offset;
                }
            }
            "CHANNELS" => {
                let Some(top) = stack.last().filter(|b| !b.end_site) else {
                    return Err(err(
                        line,
                        BvhErrorKind::Expected { what: "CHANNELS only inside a joint", found: tok.into() },
                    ));
                };
                let joint = top.joint;
                if !joints[joint].channels.is_empty() {
                    return Err(err(line, BvhErrorKind::DuplicateChannels(joints[joint].name.clone())));
                }
                let (count_tok, count_line) = lexer.expect_token(path, "a channel count")?;
                let count: usize = match count_tok.parse() {
                    Ok(n) if n <= 6 => n,
                    _ => return Err(err(count_line, BvhErrorKind::BadChannelCount(count_tok.into()))),
                };
                let mut channels = Vec::with_capacity(count);
                for _ in 0..count {
                    let (name, name_line) = lexer.expect_token(path, "a channel name")?;
                    let channel = Channel::parse(name)
                        .ok_or_else(|| err(name_line, BvhErrorKind::UnknownChannel(name.into())))?;
                    if channels.contains(&channel) {
                        return Err(err(name_line, BvhErrorKind::UnknownChannel(format!("{name} (given twice)"))));
                    }
                    channels.push(channel);
                }
                joints[joint].first_channel = channel_count;
                channel_count += count;
                joints[joint].channels = channels;
            }
            "}" => {
                if stack.pop().is_none() {
                    return Err(err(line, BvhErrorKind::Expected { what: "ROOT or MOTION", found: tok.into() }));
                }
            }
            "MOTION" => {
                if let Some(open) = stack.last() {
                    let joint = &joints[open.joint];
                    return Err(err(line, BvhErrorKind::UnclosedJoint { name: joint.name.clone(), line: joint.line }));
                }
                if joints.is_empty() {
                    return Err(err(line, BvhErrorKind::Expected { what: "ROOT before MOTION", found: tok.into() }));
                }
                // Frame values follow the order in which CHANNELS lines were declared, as assigned above.
                return Ok(joints);
            }
            _ => {
                let what = if stack.is_empty() { "ROOT or MOTION" } else { "OFFSET, CHANNELS, JOINT, End Site or '}'" };
                return Err(err(line, BvhErrorKind::Expected { what, found: tok.into() }));
            }
        }
    }
}

/// Frame lines into numbers, one line at a time, checking each against the header.
struct FrameReader {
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
    fn new(channel_count: usize, frames: usize, frames_line: usize, time_line: usize, remaining: usize) -> Self {
        let values = Vec::with_capacity(frames.saturating_mul(channel_count).min(remaining / 2 + 1));
        Self { values, channel_count, frames, frames_line, seen: 0, last_content_line: time_line }
    }

    fn line(&mut self, text: &str, line: usize, path: &Path) -> Result<(), BvhError> {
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

    fn finish(self, path: &Path) -> Result<Vec<f32>, BvhError> {
        if self.seen < self.frames {
            let kind =
                BvhErrorKind::MissingFrames { found: self.seen, announced: self.frames, frames_line: self.frames_line };
            return Err(BvhError::new(path, self.last_content_line, kind));
        }
        Ok(self.values)
    }
}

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
    fn new(path: &Path, line: usize, kind: BvhErrorKind) -> Self {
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

#[cfg(test)]
mod tests {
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
