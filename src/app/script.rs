//! The viewer's `--script`: `;`-separated actions for tests and scripted pictures, read before the window opens so
//! that a typo is an error at once rather than an action silently skipped.

use std::path::PathBuf;

use glam::Vec2;

/// One scripted action.
#[derive(Clone, Debug, PartialEq)]
pub enum ScriptCommand {
    /// Add a control point at ground position (x, z), m.
    Add(Vec2),
    /// Start playback.
    Play,
    /// Stop playback.
    Pause,
    /// Frame everything.
    Frame,
    /// Jump to this time, s.
    Time(f32),
    /// Show this footprint's details.
    Hover(usize),
    /// Show step numbers.
    Numbers,
    /// Open only this panel section.
    Only(String),
    /// Let this many frames pass.
    Wait(usize),
    /// Open a file as if it were dropped onto the window.
    Drop(PathBuf),
    /// Write a screenshot (interface included) to this file.
    Screenshot(PathBuf),
    /// Close the window.
    Quit,
}

/// A script action that could not be read.
#[derive(Debug, thiserror::Error)]
#[error("--script action {index} `{text}`: expected {expected}")]
pub struct ScriptError {
    /// Its place in the script, from 1.
    pub index: usize,
    /// The action as written.
    pub text: String,
    /// What was expected instead.
    pub expected: &'static str,
}

const ACTIONS: &str = "one of add X,Z | play | pause | frame | time SECONDS | hover FOOTPRINT | numbers | only SECTION | wait FRAMES | \
     drop FILE | screenshot FILE | quit";

/// Reads a whole script; empty actions (`;;`, a trailing `;`) are skipped.
pub fn parse(text: &str) -> Result<Vec<ScriptCommand>, ScriptError> {
    text.split(';').map(str::trim).filter(|a| !a.is_empty()).enumerate().map(|(i, a)| parse_one(i + 1, a)).collect()
}

fn parse_one(index: usize, text: &str) -> Result<ScriptCommand, ScriptError> {
    let fail = |expected| ScriptError { index, text: text.to_string(), expected };
    let words: Vec<&str> = text.split_whitespace().collect();
    Ok(match words.as_slice() {
        ["add", xz] => {
            let (x, z) = xz.split_once(',').ok_or_else(|| fail("add X,Z with two numbers, metres"))?;
            match (x.parse::<f32>(), z.parse::<f32>()) {
                (Ok(x), Ok(z)) if x.is_finite() && z.is_finite() => ScriptCommand::Add(Vec2::new(x, z)),
                _ => return Err(fail("add X,Z with two numbers, metres")),
            }
        }
        ["play"] => ScriptCommand::Play,
        ["pause"] => ScriptCommand::Pause,
        ["frame"] => ScriptCommand::Frame,
        ["time", t] => match t.parse::<f32>() {
            Ok(t) if t.is_finite() && t >= 0.0 => ScriptCommand::Time(t),
            _ => return Err(fail("time SECONDS, zero or more")),
        },
        ["hover", k] => ScriptCommand::Hover(k.parse().map_err(|_| fail("hover FOOTPRINT, a footprint number"))?),
        ["numbers"] => ScriptCommand::Numbers,
        ["only", name @ ..] if !name.is_empty() => ScriptCommand::Only(name.join(" ")),
        ["wait", n] => ScriptCommand::Wait(n.parse().map_err(|_| fail("wait FRAMES, a whole number"))?),
        // A dropped file's name may have spaces in it; it is the rest of the action.
        ["drop", file @ ..] if !file.is_empty() => ScriptCommand::Drop(PathBuf::from(file.join(" "))),
        ["screenshot", file] => ScriptCommand::Screenshot(PathBuf::from(file)),
        ["quit"] => ScriptCommand::Quit,
        _ => return Err(fail(ACTIONS)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_script_reads_into_its_actions() {
        let script = parse("add 0,0; add 1.5,-0.3;; frame; play; wait 20; time 2.5; hover 3; numbers; only mouse and keys; drop my captures/a.bvh; screenshot out/a.png; quit;")
            .expect("reads");
        assert_eq!(
            script,
            vec![
                ScriptCommand::Add(Vec2::ZERO),
                ScriptCommand::Add(Vec2::new(1.5, -0.3)),
                ScriptCommand::Frame,
                ScriptCommand::Play,
                ScriptCommand::Wait(20),
                ScriptCommand::Time(2.5),
                ScriptCommand::Hover(3),
                ScriptCommand::Numbers,
                ScriptCommand::Only("mouse and keys".into()),
                ScriptCommand::Drop(PathBuf::from("my captures/a.bvh")),
                ScriptCommand::Screenshot(PathBuf::from("out/a.png")),
                ScriptCommand::Quit,
            ]
        );
        assert!(parse("").expect("empty").is_empty());
    }

    #[test]
    fn a_typo_names_the_action_and_what_was_expected() {
        let e = parse("add 0,0; paly; quit").expect_err("typo");
        assert_eq!((e.index, e.text.as_str()), (2, "paly"));
        assert!(e.to_string().contains("expected one of add X,Z"), "{e}");
        for bad in
            ["add 1", "add a,b", "add 1,NaN", "time -1", "time soon", "hover x", "wait 1.5", "only", "drop", "play now"]
        {
            let e = parse(bad).expect_err(bad);
            assert_eq!((e.index, e.text.as_str()), (1, bad), "{e}");
        }
    }
}
