//! The viewer's `--script`: `;`-separated actions for tests and scripted pictures, read before the window opens so
//! that a typo is an error at once rather than an action silently skipped.

use std::path::PathBuf;

use glam::Vec2;

use super::state::{End, Tool};
use crate::motion::feet::Side;

/// What a scripted `select` picks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pick {
    /// Control point I.
    Point(usize),
    /// Keep-out region I.
    Region(usize),
    /// Stone I.
    Stone(usize),
    /// The goal stance (`select stance`) or the start stance (`select start`).
    Stance(End),
}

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
    /// Set the camera: yaw and pitch in degrees, distance in metres, and the ground point looked at (x, z), m, or
    /// where it is.
    Camera(f32, f32, f32, Option<Vec2>),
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
    /// Load a built-in path by name, or a path JSON file, with what it asks.
    Path(String),
    /// Choose the drawing tool.
    Tool(Tool),
    /// A left click on the ground at (x, z), m, with the current tool (as the mouse would, without a drag).
    Click(Vec2),
    /// A left drag on the ground from the first (x, z) to the second, m, with the current tool.
    Drag(Vec2, Vec2),
    /// Add a keep-out disc: centre (x, z) and radius, m.
    KeepOut(Vec2, f32),
    /// Add a keep-out rectangle from corner (x, z) to corner (x, z), m.
    Rect(Vec2, Vec2),
    /// Add the next stone at (x, z), m, for either foot or the one named.
    Stone(Vec2, Option<Side>),
    /// Put the goal stance (`stance`) or the start stance (`start`) at (x, z), m, facing a world yaw in degrees, its
    /// feet this far apart (m; default 0.2).
    Stance(End, Vec2, f32, Option<f32>),
    /// Ask control point I to face a world yaw in degrees, or (`None`) along travel.
    Facing(usize, Option<f32>),
    /// Select a point, region, stone or stance.
    Select(Pick),
    /// Delete what is selected.
    Delete,
    /// Undo the last edit.
    Undo,
    /// Redo the last undone edit.
    Redo,
    /// Save the path (and what it asks) to this JSON file.
    Save(PathBuf),
    /// Write a screenshot (interface included) to this file.
    Screenshot(PathBuf),
    /// Close the window.
    Quit,
}

/// A script action that could not be read.
#[derive(Debug, thiserror::Error)]
#[error("action {index} `{text}`: expected {expected}")]
pub struct ScriptError {
    /// Its place in the script, from 1.
    index: usize,
    /// The action as written.
    text: String,
    /// What was expected instead.
    expected: &'static str,
}

const ACTIONS: &str = "one of add X,Z | play | pause | frame | camera YAW,PITCH,DIST[,X,Z] | time SECONDS | \
     hover FOOTPRINT | numbers | only SECTION | wait FRAMES | drop FILE | path NAME | \
     tool points|stance|start|circle|rectangle|stone | click X,Z | drag X,Z X,Z | keepout X,Z,R | rect X,Z,X,Z | \
     stone X,Z[,left|right] | stance|start X,Z,DEG[,WIDTH] | facing I,DEG|none | \
     select point I|region I|stone I|stance|start | delete | undo | redo | save FILE | screenshot FILE | quit";

/// Comma-separated finite numbers, exactly `n` of them.
fn numbers(text: &str, n: usize) -> Option<Vec<f32>> {
    let v: Vec<f32> =
        text.split(',').map(|x| x.trim().parse::<f32>().ok().filter(|x| x.is_finite())).collect::<Option<_>>()?;
    (v.len() == n).then_some(v)
}

fn ground(text: &str) -> Option<Vec2> {
    numbers(text, 2).map(|v| Vec2::new(v[0], v[1]))
}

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
        ["camera", v] => {
            let expected = "camera YAW,PITCH,DISTANCE or YAW,PITCH,DISTANCE,X,Z (degrees and metres, distance above 0)";
            match numbers(v, 3).or_else(|| numbers(v, 5)) {
                Some(v) if v[2] > 0.0 => ScriptCommand::Camera(v[0], v[1], v[2], v.get(3).map(|&x| Vec2::new(x, v[4]))),
                _ => return Err(fail(expected)),
            }
        }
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
        ["path", name @ ..] if !name.is_empty() => {
            // A mistyped built-in is an error here, before the window opens, not a message in its panel.
            let name = name.join(" ");
            let known = crate::planning::path::PathFile::builtin(&name).is_some()
                || name.ends_with(".json")
                || std::path::Path::new(&name).is_file();
            if !known {
                return Err(fail("path NAME, a built-in path (line, spiral, jog, …), or a path file FILE.json"));
            }
            ScriptCommand::Path(name)
        }
        ["tool", name] => ScriptCommand::Tool(
            Tool::from_name(name).ok_or_else(|| fail("tool points|stance|start|circle|rectangle|stone"))?,
        ),
        ["click", xz] => ScriptCommand::Click(ground(xz).ok_or_else(|| fail("click X,Z with two numbers, metres"))?),
        ["drag", from, to] => match (ground(from), ground(to)) {
            (Some(a), Some(b)) => ScriptCommand::Drag(a, b),
            _ => return Err(fail("drag X,Z X,Z: from one ground point to another, metres")),
        },
        ["keepout", v] => match numbers(v, 3) {
            Some(v) if v[2] > 0.0 => ScriptCommand::KeepOut(Vec2::new(v[0], v[1]), v[2]),
            _ => return Err(fail("keepout X,Z,RADIUS in metres, the radius more than 0")),
        },
        ["rect", v] => match numbers(v, 4) {
            Some(v) => ScriptCommand::Rect(Vec2::new(v[0], v[1]), Vec2::new(v[2], v[3])),
            None => return Err(fail("rect X,Z,X,Z: two opposite corners, metres")),
        },
        ["stone", v] => {
            let expected = "stone X,Z or X,Z,left or X,Z,right (metres)";
            let (xz, side) = match v.rsplit_once(',') {
                Some((xz, "left")) => (xz, Some(Side::Left)),
                Some((xz, "right")) => (xz, Some(Side::Right)),
                _ => (*v, None),
            };
            ScriptCommand::Stone(ground(xz).ok_or_else(|| fail(expected))?, side)
        }
        [which @ ("stance" | "start"), v] => {
            let end = if *which == "start" { End::Start } else { End::Goal };
            let expected = "stance|start X,Z,DEGREES or X,Z,DEGREES,WIDTH (metres, the width at least 0.1)";
            let v = numbers(v, 3).or_else(|| numbers(v, 4)).ok_or_else(|| fail(expected))?;
            let width = v.get(3).copied();
            if width.is_some_and(|w| w < crate::planning::path::MIN_STANCE_WIDTH_M) {
                return Err(fail(expected));
            }
            ScriptCommand::Stance(end, Vec2::new(v[0], v[1]), v[2], width)
        }
        ["facing", v] => {
            let expected = "facing POINT,DEGREES or POINT,none";
            let (i, deg) = v.split_once(',').ok_or_else(|| fail(expected))?;
            let i = i.parse::<usize>().map_err(|_| fail(expected))?;
            let deg = match deg {
                "none" => None,
                d => Some(d.parse::<f32>().ok().filter(|d| d.is_finite()).ok_or_else(|| fail(expected))?),
            };
            ScriptCommand::Facing(i, deg)
        }
        ["select", "stance"] => ScriptCommand::Select(Pick::Stance(End::Goal)),
        ["select", "start"] => ScriptCommand::Select(Pick::Stance(End::Start)),
        ["select", kind, i] => {
            let expected = "select point I, select region I, select stone I, select stance or select start";
            let i = i.parse::<usize>().map_err(|_| fail(expected))?;
            ScriptCommand::Select(match *kind {
                "point" => Pick::Point(i),
                "region" => Pick::Region(i),
                "stone" => Pick::Stone(i),
                _ => return Err(fail(expected)),
            })
        }
        ["delete"] => ScriptCommand::Delete,
        ["undo"] => ScriptCommand::Undo,
        ["redo"] => ScriptCommand::Redo,
        ["save", file @ ..] if !file.is_empty() => ScriptCommand::Save(PathBuf::from(file.join(" "))),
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
    fn the_editing_actions_read_into_theirs() {
        let script = parse(
            "path door; camera -60,45,6; camera 10,80,3,1,2; tool stance; click 1,2; drag 0,0 1,-1; \
             keepout 2.5,0.2,0.3; rect 0,0,1,0.5; stone 1,2; stone 1,2,left; stance 6.5,-0.7,0; stance 1,1,90,0.3; facing 2,45; facing 3,none; select point 1; \
             select stance; select region 0; select stone 2; delete; undo; redo; save out/p.json; tool start; \
             start -1,0.5,90; start 0,0,0,0.25; select start",
        )
        .expect("reads");
        let v = Vec2::new;
        assert_eq!(
            script,
            vec![
                ScriptCommand::Path("door".into()),
                ScriptCommand::Camera(-60.0, 45.0, 6.0, None),
                ScriptCommand::Camera(10.0, 80.0, 3.0, Some(v(1.0, 2.0))),
                ScriptCommand::Tool(Tool::Stance),
                ScriptCommand::Click(v(1.0, 2.0)),
                ScriptCommand::Drag(v(0.0, 0.0), v(1.0, -1.0)),
                ScriptCommand::KeepOut(v(2.5, 0.2), 0.3),
                ScriptCommand::Rect(v(0.0, 0.0), v(1.0, 0.5)),
                ScriptCommand::Stone(v(1.0, 2.0), None),
                ScriptCommand::Stone(v(1.0, 2.0), Some(Side::Left)),
                ScriptCommand::Stance(End::Goal, v(6.5, -0.7), 0.0, None),
                ScriptCommand::Stance(End::Goal, v(1.0, 1.0), 90.0, Some(0.3)),
                ScriptCommand::Facing(2, Some(45.0)),
                ScriptCommand::Facing(3, None),
                ScriptCommand::Select(Pick::Point(1)),
                ScriptCommand::Select(Pick::Stance(End::Goal)),
                ScriptCommand::Select(Pick::Region(0)),
                ScriptCommand::Select(Pick::Stone(2)),
                ScriptCommand::Delete,
                ScriptCommand::Undo,
                ScriptCommand::Redo,
                ScriptCommand::Save(PathBuf::from("out/p.json")),
                ScriptCommand::Tool(Tool::Start),
                ScriptCommand::Stance(End::Start, v(-1.0, 0.5), 90.0, None),
                ScriptCommand::Stance(End::Start, v(0.0, 0.0), 0.0, Some(0.25)),
                ScriptCommand::Select(Pick::Stance(End::Start)),
            ]
        );
        for bad in [
            "tool brush",
            "camera 1,2",
            "camera 1,2,0",
            "camera 1,2,3,4",
            "keepout 1,2",
            "keepout 1,2,0",
            "rect 1,2,3",
            "stone 1,2,up",
            "stance 1,2",
            "stance 1,2,0,0.05",
            "start 1,2",
            "facing 1",
            "facing x,10",
            "facing 1,left",
            "select stone",
            "select tree 1",
            "drag 1,2",
            "click 1,NaN",
            "path",
            "path jgo",
        ] {
            let e = parse(bad).expect_err(bad);
            assert_eq!((e.index, e.text.as_str()), (1, bad), "{e}");
        }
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
