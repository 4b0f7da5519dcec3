//! The hierarchy section, parsed with an explicit stack of open blocks.

use std::path::Path;

use glam::Vec3;

use super::error::{BvhError, BvhErrorKind};
use super::joint::{BvhJoint, Channel};
use super::lexer::Lexer;

/// A `{` still waiting for its `}`: a joint, or an End Site of a joint.
pub(super) struct OpenBlock {
    joint: usize,
    end_site: bool,
}

pub(super) fn parse_hierarchy(lexer: &mut Lexer<'_>, path: &Path) -> Result<Vec<BvhJoint>, BvhError> {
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
