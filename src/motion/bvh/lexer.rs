//! The BVH tokenizer: tokens and lines of the text with their line numbers, and the labelled numbers and vectors the
//! hierarchy is made of.

use std::path::Path;

use glam::Vec3;

use super::error::{BvhError, BvhErrorKind};

/// Walks `text` token by token, counting lines, without allocating.
pub(super) struct Lexer<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
    /// Line of the last token or non-empty line read, where "file ends too early" points.
    last_content_line: usize,
}

impl<'a> Lexer<'a> {
    /// What is left of the text, from where reading has got to.
    pub(super) fn rest(&self) -> &'a str {
        &self.text[self.pos..]
    }

    pub(super) fn new(text: &'a str) -> Self {
        Self { text, pos: 0, line: 1, last_content_line: 1 }
    }

    pub(super) fn skip_whitespace(&mut self) {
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
    pub(super) fn next(&mut self) -> Option<(&'a str, usize)> {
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
    pub(super) fn rest_of_line(&mut self) -> &'a str {
        let rest = &self.text[self.pos..];
        let end = rest.find('\n').unwrap_or(rest.len());
        self.pos += end;
        rest[..end].trim()
    }

    /// The next full line (without its newline) and its number; `None` at the end of the text.
    pub(super) fn next_line(&mut self) -> Option<(&'a str, usize)> {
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

    pub(super) fn last_line(&self) -> usize {
        self.last_content_line
    }

    pub(super) fn expect_token(&mut self, path: &Path, what: &'static str) -> Result<(&'a str, usize), BvhError> {
        self.next().ok_or_else(|| BvhError::new(path, self.last_line(), BvhErrorKind::Truncated { expected: what }))
    }

    pub(super) fn expect_vec3(&mut self, path: &Path) -> Result<Vec3, BvhError> {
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
    pub(super) fn expect_labelled_number(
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
