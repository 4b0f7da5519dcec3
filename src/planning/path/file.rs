//! Paths as JSON files, and the built-in paths (embedded copies of `assets/paths/*.json`).
//!
//! ```json
//! {"name": "line", "control_points": [{"x": 0.0, "z": 0.0, "time_s": 0.0}, {"x": 1.0, "z": 0.0}]}
//! ```
//! `time_s` may be left out: a point without it comes one second after the previous one (the first at 0 s).
//! A point may ask the body to face a world yaw (`facing_deg`), the last point may carry the `stance` the walk ends
//! in and the first the one it starts from, and the path may list `keep_out` regions no foot may touch and `stones`
//! the feet must land on in order.
//! `docs/path.schema.json` is the format's JSON Schema. Unknown fields are refused, so a misspelt constraint is an
//! error rather than silently ignored; fields left out are not written back, so a path without constraints writes
//! exactly as it did before they existed.

use std::path::Path as FsPath;

use glam::Vec2;
use serde::{Deserialize, Serialize};

use super::{Constraints, ControlPoint, Path, PathError, Region, Stance, Stone};
use crate::files::{FileError, json_problem, write_atomically};
use crate::motion::feet::Side;
use crate::planning::Error;

/// The walking paths: the report's three, the evaluation's two and a turn-about. The studies plan these (their tables
/// stay comparable as courses are added).
pub const WALKING_NAMES: [&str; 6] = ["line", "spiral", "long", "zigzag", "stopgo", "uturn"];

/// The test courses for where the feet go: facing, a goal stance, keep-out ground and stepping stones.
pub const COURSE_NAMES: [&str; 6] = ["door", "curb", "puddles", "stones", "sidestep", "backup"];

/// The paths at a run's pace (issue 31): a jog, a run round a corner, a walk that breaks into a run and back, a
/// sprint. The planner takes running steps on them where the library has some (assets/running). [`PathFile::builtin`]
/// accepts them beside [`BUILTIN_NAMES`]; the viewer offers them after those, its library taking in the running
/// captures for them.
pub const PACE_NAMES: [&str; 4] = ["jog", "run", "walk-run-walk", "sprint"];

/// The walking paths, then the courses: the built-in paths the viewer offers. [`PathFile::builtin`] accepts these
/// and the [`PACE_NAMES`].
pub const BUILTIN_NAMES: [&str; 12] =
    ["line", "spiral", "long", "zigzag", "stopgo", "uturn", "door", "curb", "puddles", "stones", "sidestep", "backup"];

/// Every name [`PathFile::builtin`] accepts: [`BUILTIN_NAMES`], then [`PACE_NAMES`].
pub fn all_builtin_names() -> impl Iterator<Item = &'static str> {
    BUILTIN_NAMES.into_iter().chain(PACE_NAMES)
}

/// A ground point as written in a file, m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileXZ {
    /// Ground x, m.
    pub x: f32,
    /// Ground z, m.
    pub z: f32,
}

impl FileXZ {
    fn of(p: Vec2) -> Self {
        Self { x: p.x, z: p.y }
    }

    fn ground(self) -> Vec2 {
        Vec2::new(self.x, self.z)
    }
}

/// Where the feet stand when the walk starts or ends, as written in a file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileStance {
    /// Left ankle.
    pub left: FileXZ,
    /// Right ankle.
    pub right: FileXZ,
    /// World yaw of the body and feet, degrees (0 faces +X, 90 faces −Z).
    pub facing_deg: f32,
    /// The start stance only: the walk is already under way there, mid-stride ([`Constraints::under_way`]).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub under_way: bool,
    /// Under way only: the foot in the air, or the next to lift ([`Constraints::swinging`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swinging: Option<FileSide>,
}

/// A control point as written in a file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilePoint {
    /// Ground x, m.
    pub x: f32,
    /// Ground z, m.
    pub z: f32,
    /// Time, s; one second after the previous point when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_s: Option<f32>,
    /// World yaw the body should face here, degrees; along the direction of travel when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub facing_deg: Option<f32>,
    /// Where the feet stand: at the end on the last point, at the start on the first; no other point has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stance: Option<FileStance>,
}

/// A disc of ground, as written in a file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileCircle {
    /// Centre x, m.
    pub x: f32,
    /// Centre z, m.
    pub z: f32,
    /// Radius, m.
    pub radius_m: f32,
}

/// A keep-out region as written in a file: `{"circle": {..}}` or `{"polygon": [[x, z], ..]}` (convex).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum FileRegion {
    /// A disc.
    Circle(FileCircle),
    /// A convex polygon's corners `[x, z]` in order, m.
    Polygon(Vec<[f32; 2]>),
}

/// Which foot, as written in a file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FileSide {
    /// The left foot.
    Left,
    /// The right foot.
    Right,
}

impl From<FileSide> for Side {
    fn from(s: FileSide) -> Self {
        match s {
            FileSide::Left => Side::Left,
            FileSide::Right => Side::Right,
        }
    }
}

impl From<Side> for FileSide {
    fn from(s: Side) -> Self {
        match s {
            Side::Left => FileSide::Left,
            Side::Right => FileSide::Right,
        }
    }
}

/// A stepping stone as written in a file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileStone {
    /// Ground x of the ankle, m.
    pub x: f32,
    /// Ground z of the ankle, m.
    pub z: f32,
    /// The foot that must land here; either when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side: Option<FileSide>,
    /// Heel-to-toe world yaw, degrees; any when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub facing_deg: Option<f32>,
}

/// The JSON form of a path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathFile {
    /// Shown in reports and figures.
    #[serde(default)]
    pub name: String,
    /// Optional note on what the path is for.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The points, in order.
    pub control_points: Vec<FilePoint>,
    /// Ground no foot may touch.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub keep_out: Vec<FileRegion>,
    /// Places the feet must land, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stones: Vec<FileStone>,
    /// The walk goes on past the last point instead of stopping there ([`Constraints::ends_under_way`]).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub ends_under_way: bool,
    /// How often the feet land, steps of either foot a minute ([`Constraints::cadence_hz`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cadence_spm: Option<f32>,
}

impl PathFile {
    /// Parses JSON text; `origin` names the file in errors.
    pub fn parse(text: &str, origin: &FsPath) -> Result<Self, Error> {
        // Windows editors start UTF-8 files with a byte-order mark, which JSON does not allow.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        // serde reads a list as the fields in order and complains about the first ("expected a string").
        if text.trim_start().starts_with('[') {
            return Err(Error::input(
                origin,
                "line 1: a list, where a path is an object: {\"control_points\": [{\"x\": .., \"z\": .., \"time_s\": ..}, ..]}",
            ));
        }
        serde_json::from_str(text).map_err(|e| {
            Error::input(
                origin,
                format!(
                    "{}; expected a path {{\"control_points\": [{{\"x\": .., \"z\": .., \"time_s\": ..}}, ..]}}",
                    json_problem(&e)
                ),
            )
        })
    }

    /// The path it describes, checked.
    pub fn to_path(&self, origin: &FsPath) -> Result<Path, Error> {
        let mut points = Vec::with_capacity(self.control_points.len());
        let mut previous: Option<f32> = None;
        for p in &self.control_points {
            let time_s = p.time_s.unwrap_or_else(|| previous.map_or(0.0, |t| t + 1.0));
            previous = Some(time_s);
            points.push(ControlPoint { position: Vec2::new(p.x, p.z), time_s });
        }
        let name = if self.name.is_empty() {
            origin.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "path".into())
        } else {
            self.name.clone()
        };
        let bad = |e: PathError| Error::input(origin, e.to_string());
        let constraints = self.constraints().map_err(bad)?;
        Path::new(name, points).and_then(|p| p.with_constraints(constraints)).map_err(bad)
    }

    /// The constraints the file asks, in radians; a stance anywhere but the first or the last point is refused.
    fn constraints(&self) -> Result<Constraints, PathError> {
        let last = self.control_points.len().saturating_sub(1);
        if let Some(index) = self.control_points.iter().position(|p| p.stance.is_some())
            && index != 0
            && index != last
        {
            return Err(PathError::StanceNotAtAnEnd { index, last });
        }
        let facing_rad: Vec<Option<f32>> = if self.control_points.iter().any(|p| p.facing_deg.is_some()) {
            self.control_points.iter().map(|p| p.facing_deg.map(f32::to_radians)).collect()
        } else {
            Vec::new()
        };
        let stance_of = |p: &FilePoint| {
            p.stance.map(|s| Stance {
                left: s.left.ground(),
                right: s.right.ground(),
                facing_rad: s.facing_deg.to_radians(),
            })
        };
        let stance = self.control_points.last().and_then(stance_of);
        let start = self.control_points.first().and_then(stance_of);
        let under_way = self.control_points.first().and_then(|p| p.stance).is_some_and(|s| s.under_way);
        let swinging = self.control_points.first().and_then(|p| p.stance).and_then(|s| s.swinging).map(Side::from);
        if last > 0 && self.control_points[last].stance.is_some_and(|s| s.swinging.is_some()) {
            return Err(PathError::BadStance {
                point: "last",
                reason: "it names a foot swinging, but a walk ends with both feet down".into(),
            });
        }
        if last > 0 && self.control_points[last].stance.is_some_and(|s| s.under_way) {
            return Err(PathError::BadStance {
                point: "last",
                reason: "it is under way, but only the start stance can be: a stance is where a walk stands (one \
                         that walks on past its end says so with the path's ends_under_way, and no stance)"
                    .into(),
            });
        }
        let keep_out = self
            .keep_out
            .iter()
            .map(|r| match r {
                FileRegion::Circle(c) => Region::Circle { centre: Vec2::new(c.x, c.z), radius_m: c.radius_m },
                FileRegion::Polygon(points) => Region::Polygon(points.iter().map(|&[x, z]| Vec2::new(x, z)).collect()),
            })
            .collect();
        let stones = self
            .stones
            .iter()
            .map(|s| Stone {
                position: Vec2::new(s.x, s.z),
                side: s.side.map(Side::from),
                facing_rad: s.facing_deg.map(f32::to_radians),
            })
            .collect();
        Ok(Constraints {
            facing_rad,
            stance,
            start,
            under_way,
            swinging,
            ends_under_way: self.ends_under_way,
            keep_out,
            stones,
            cadence_hz: self.cadence_spm.map(|spm| spm / 60.0),
        })
    }

    /// The file form of a path, every time written out.
    pub fn from_path(path: &Path) -> Self {
        let c = path.constraints();
        let last = path.points().len().saturating_sub(1);
        let control_points = path
            .points()
            .iter()
            .enumerate()
            .map(|(i, p)| FilePoint {
                x: p.position.x,
                z: p.position.y,
                time_s: Some(p.time_s),
                facing_deg: c.facing_at_point(i).map(f32::to_degrees),
                stance: match i {
                    0 => c.start,
                    _ if i == last => c.stance,
                    _ => None,
                }
                .map(|s| FileStance {
                    left: FileXZ::of(s.left),
                    right: FileXZ::of(s.right),
                    facing_deg: s.facing_rad.to_degrees(),
                    under_way: i == 0 && c.under_way,
                    swinging: if i == 0 { c.swinging.map(FileSide::from) } else { None },
                }),
            })
            .collect();
        let keep_out = c
            .keep_out
            .iter()
            .map(|r| match r {
                Region::Circle { centre, radius_m } => {
                    FileRegion::Circle(FileCircle { x: centre.x, z: centre.y, radius_m: *radius_m })
                }
                Region::Polygon(points) => FileRegion::Polygon(points.iter().map(|p| [p.x, p.y]).collect()),
            })
            .collect();
        let stones = c
            .stones
            .iter()
            .map(|s| FileStone {
                x: s.position.x,
                z: s.position.y,
                side: s.side.map(FileSide::from),
                facing_deg: s.facing_rad.map(f32::to_degrees),
            })
            .collect();
        Self {
            name: path.name().to_string(),
            description: String::new(),
            control_points,
            keep_out,
            stones,
            ends_under_way: c.ends_under_way,
            cadence_spm: c.cadence_hz.map(|hz| hz * 60.0),
        }
    }

    /// Reads and checks a path file.
    pub fn load(file: &FsPath) -> Result<Path, Error> {
        let text = std::fs::read_to_string(file).map_err(|e| Error::read(file, &e))?;
        Self::parse(&text, file)?.to_path(file)
    }

    /// Writes a path as JSON (atomically).
    pub fn save(path: &Path, file: &FsPath) -> Result<(), Error> {
        let text = serde_json::to_string_pretty(&Self::from_path(path))
            .map_err(|e| FileError::output(file, format!("cannot encode: {e}")))?;
        Ok(write_atomically(file, text.as_bytes())?)
    }

    /// A built-in path by name (see [`all_builtin_names`]).
    pub fn builtin(name: &str) -> Option<Path> {
        let text = match name {
            "line" => include_str!("../../../assets/paths/line.json"),
            "spiral" => include_str!("../../../assets/paths/spiral.json"),
            "long" => include_str!("../../../assets/paths/long.json"),
            "zigzag" => include_str!("../../../assets/paths/zigzag.json"),
            "stopgo" => include_str!("../../../assets/paths/stopgo.json"),
            "uturn" => include_str!("../../../assets/paths/uturn.json"),
            "door" => include_str!("../../../assets/paths/door.json"),
            "curb" => include_str!("../../../assets/paths/curb.json"),
            "puddles" => include_str!("../../../assets/paths/puddles.json"),
            "stones" => include_str!("../../../assets/paths/stones.json"),
            "sidestep" => include_str!("../../../assets/paths/sidestep.json"),
            "backup" => include_str!("../../../assets/paths/backup.json"),
            "jog" => include_str!("../../../assets/paths/jog.json"),
            "run" => include_str!("../../../assets/paths/run.json"),
            "walk-run-walk" => include_str!("../../../assets/paths/walk-run-walk.json"),
            "sprint" => include_str!("../../../assets/paths/sprint.json"),
            _ => return None,
        };
        let origin = FsPath::new("assets/paths").join(format!("{name}.json"));
        // The embedded files are checked by a test, so this only fails if they were edited badly.
        Self::parse(text, &origin).and_then(|f| f.to_path(&origin)).ok()
    }

    /// A built-in name, or else a JSON file.
    pub fn resolve(name_or_file: &str) -> Result<Path, Error> {
        if let Some(p) = Self::builtin(name_or_file) {
            return Ok(p);
        }
        let file = FsPath::new(name_or_file);
        if !file.exists() && !name_or_file.ends_with(".json") {
            let names: Vec<&str> = all_builtin_names().collect();
            let guess = crate::files::closest_name(name_or_file, &names)
                .map_or_else(String::new, |n| format!("did you mean {n}? "));
            return Err(Error::input(
                file,
                format!("no such path file, and not a built-in path ({guess}built-ins: {})", names.join(", ")),
            ));
        }
        Self::load(file)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_load_with_the_reports_speeds() {
        let line = PathFile::builtin("line").expect("line");
        assert!((line.duration_s() - 10.0).abs() < 1e-4);
        assert!((line.length_m() / line.duration_s() - 1.0).abs() < 0.01);
        let spiral = PathFile::builtin("spiral").expect("spiral");
        assert!((spiral.duration_s() - 20.0).abs() < 1e-4);
        let v = spiral.length_m() / spiral.duration_s();
        assert!((0.4..0.6).contains(&v), "spiral speed {v}");
        let long = PathFile::builtin("long").expect("long");
        assert!((long.duration_s() - 60.0).abs() < 1e-4);
    }

    #[test]
    fn times_default_to_one_second_apart_and_round_trip() {
        let text = r#"{"control_points": [{"x": 0, "z": 0}, {"x": 1, "z": 0}, {"x": 2, "z": 1, "time_s": 3.5}, {"x": 3, "z": 1}]}"#;
        let path = PathFile::parse(text, FsPath::new("t.json")).and_then(|f| f.to_path(FsPath::new("t.json")));
        let path = path.expect("valid");
        let times: Vec<f32> = path.points().iter().map(|p| p.time_s).collect();
        assert_eq!(times, vec![0.0, 1.0, 3.5, 4.5]);
        assert_eq!(path.name(), "t");
        let again = PathFile::from_path(&path).to_path(FsPath::new("t.json")).expect("valid");
        assert_eq!(again.points(), path.points());
    }

    #[test]
    fn every_builtin_loads() {
        for name in all_builtin_names() {
            let path = PathFile::builtin(name).unwrap_or_else(|| panic!("{name} does not load"));
            assert_eq!(path.name(), name);
        }
        assert_eq!(BUILTIN_NAMES.len(), WALKING_NAMES.len() + COURSE_NAMES.len());
        assert!(WALKING_NAMES.iter().chain(&COURSE_NAMES).all(|n| BUILTIN_NAMES.contains(n)));
        for name in WALKING_NAMES {
            assert!(PathFile::builtin(name).expect("loads").constraints().is_empty(), "{name} asks nothing");
        }
    }

    fn parse(text: &str) -> Result<Path, String> {
        let origin = FsPath::new("c.json");
        PathFile::parse(text, origin).and_then(|f| f.to_path(origin)).map_err(|e| e.to_string())
    }

    #[test]
    fn a_byte_order_mark_is_not_the_json() {
        let text = r#"{"control_points": [{"x": 0, "z": 0}, {"x": 1, "z": 0}]}"#;
        assert_eq!(parse(&format!("\u{feff}{text}")).map(|p| p.length_m()), parse(text).map(|p| p.length_m()));
        let e = parse(r#"[{"x": 0, "z": 0}, {"x": 1, "z": 0}]"#).unwrap_err();
        assert!(e.contains("a list, where a path is an object"), "{e}");
    }

    #[test]
    fn constraints_read_in_degrees_and_write_back_the_same() {
        let text = r#"{"name": "c", "control_points": [
            {"x": 0, "z": 0, "facing_deg": 90, "stance": {"left": {"x": 0, "z": -0.12}, "right": {"x": 0.1, "z": 0.1}, "facing_deg": 10, "under_way": true, "swinging": "left"}},
            {"x": 1, "z": 0, "facing_deg": 180},
            {"x": 2, "z": 0, "stance": {"left": {"x": 2, "z": -0.1}, "right": {"x": 2, "z": 0.1}, "facing_deg": 0}}],
            "keep_out": [{"circle": {"x": 1, "z": 1, "radius_m": 0.2}}, {"polygon": [[0, 2], [1, 2], [1, 3]]}],
            "stones": [{"x": 0.5, "z": 0.1, "side": "right", "facing_deg": 45}, {"x": 1.2, "z": -0.1}]}"#;
        let path = parse(text).expect("valid");
        let c = path.constraints();
        assert!((c.facing_at_point(0).expect("asked") - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
        assert_eq!(c.facing_at_point(2), None);
        assert_eq!(c.stance.expect("stance").left, Vec2::new(2.0, -0.1));
        let start = c.start.expect("start");
        assert_eq!((start.right, start.facing_rad), (Vec2::new(0.1, 0.1), 10f32.to_radians()));
        assert!(c.under_way);
        assert_eq!(c.swinging, Some(Side::Left));
        assert!(!c.ends_under_way);
        assert_eq!(c.keep_out.len(), 2);
        assert_eq!(c.stones[0].side, Some(Side::Right));
        assert_eq!(c.stones[1].side, None);
        assert_eq!(path.stone_times_s().len(), 2);
        let again = PathFile::from_path(&path).to_path(FsPath::new("c.json")).expect("valid");
        assert_eq!(again.constraints(), path.constraints());
        // A path without constraints writes no constraint keys at all.
        let plain =
            serde_json::to_string(&PathFile::from_path(&PathFile::builtin("line").expect("line"))).expect("json");
        for key in ["facing_deg", "stance", "keep_out", "stones", "under_way", "swinging"] {
            assert!(!plain.contains(key), "{plain}");
        }
        // A path that walks on past its end says so once, and keeps saying it.
        let on = parse(r#"{"control_points": [{"x": 0, "z": 0}, {"x": 1, "z": 0}], "ends_under_way": true}"#);
        let on = on.expect("valid");
        assert!(on.constraints().ends_under_way);
        let text = serde_json::to_string(&PathFile::from_path(&on)).expect("json");
        assert!(text.contains(r#""ends_under_way":true"#), "{text}");
        assert!(parse(&text).expect("valid").constraints().ends_under_way);
    }

    #[test]
    fn bad_constraints_name_what_and_where() {
        let point = |extra: &str| {
            format!(r#"{{"control_points": [{{"x": 0, "z": 0}}, {{"x": 1, "z": 0{extra}}}, {{"x": 2, "z": 0}}]}}"#)
        };
        let e = parse(&point(r#", "facing": 90"#)).expect_err("unknown field");
        assert!(e.contains("unknown field `facing`") && e.contains("facing_deg"), "{e}");
        let stance = r#", "stance": {"left": {"x": 0, "z": -0.1}, "right": {"x": 0, "z": 0.1}, "facing_deg": 0}"#;
        let e = parse(&point(stance)).expect_err("stance on a middle point");
        assert!(
            e.contains("control point 1 has a stance, but only the first control point") && e.contains("(2,"),
            "{e}"
        );
        let moving = r#", "stance": {"left": {"x": 2, "z": -0.1}, "right": {"x": 2, "z": 0.1}, "facing_deg": 0, "under_way": true}"#;
        let e = parse(&format!(r#"{{"control_points": [{{"x": 0, "z": 0}}, {{"x": 2, "z": 0{moving}}}]}}"#))
            .expect_err("a goal under way");
        assert!(e.contains("last control point") && e.contains("only the start stance can be"), "{e}");
        let narrow = r#", "stance": {"left": {"x": 0, "z": -0.02}, "right": {"x": 0, "z": 0.02}, "facing_deg": 0}"#;
        let e = parse(&format!(r#"{{"control_points": [{{"x": 0, "z": 0{narrow}}}, {{"x": 1, "z": 0}}]}}"#))
            .expect_err("feet on each other");
        assert!(e.contains("stance on the first control point") && e.contains("0.040 m apart"), "{e}");
        // Under way one foot may be swinging past the other.
        let passing = narrow.replace(r#""facing_deg": 0}"#, r#""facing_deg": 0, "under_way": true}"#);
        parse(&format!(r#"{{"control_points": [{{"x": 0, "z": 0{passing}}}, {{"x": 1, "z": 0}}]}}"#))
            .expect("a walk under way with its feet passing");
        let region = |r: &str| {
            format!(
                r#"{{"control_points": [{{"x": 0, "z": 0}}, {{"x": 1, "z": 0}}], "keep_out": [{{"circle": {{"x": 0, "z": 1, "radius_m": 1}}}}, {r}]}}"#
            )
        };
        let e = parse(&region(r#"{"polygon": [[0, 0], [2, 0], [1, 0.2], [1, 2]]}"#)).expect_err("dart");
        assert!(e.contains("keep_out region 1") && e.contains("not convex") && e.contains("point 2"), "{e}");
        let e = parse(&region(r#"{"polygon": [[0, 0], [1, 1], [2, 2]]}"#)).expect_err("flat");
        assert!(e.contains("keep_out region 1") && e.contains("no area"), "{e}");
        let e = parse(&region(r#"{"square": [[0, 0]]}"#)).expect_err("unknown kind");
        assert!(e.contains("unknown variant `square`"), "{e}");
        let e = parse(r#"{"control_points": [{"x": 0, "z": 0}, {"x": 1, "z": 0}], "stones": [{"x": 1, "z": 0, "side": "middle"}]}"#)
            .expect_err("side");
        assert!(e.contains("unknown variant `middle`, expected `left` or `right`"), "{e}");
    }

    #[test]
    fn bad_json_names_line_and_column() {
        let e = PathFile::parse("{\"control_points\": [\n {\"x\": NaN, \"z\": 0}]}", FsPath::new("bad.json"));
        let message = e.expect_err("NaN is not JSON").to_string();
        assert!(message.starts_with("bad.json: line 2, column"), "{message}");
    }
}
