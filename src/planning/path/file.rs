//! Paths as JSON files, and the built-in paths (embedded copies of `assets/paths/*.json`).
//!
//! ```json
//! {"name": "line", "control_points": [{"x": 0.0, "z": 0.0, "time_s": 0.0}, {"x": 1.0, "z": 0.0}]}
//! ```
//! `time_s` may be left out: a point without it comes one second after the previous one (the first at 0 s).

use std::path::Path as FsPath;

use glam::Vec2;
use serde::{Deserialize, Serialize};

use super::{ControlPoint, Path};
use crate::files::{FileError, json_problem, write_atomically};
use crate::planning::Error;

/// Names accepted by [`PathFile::builtin`].
pub const BUILTIN_NAMES: [&str; 5] = ["line", "spiral", "long", "zigzag", "stopgo"];

/// A control point as written in a file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FilePoint {
    /// Ground x, m.
    pub x: f32,
    /// Ground z, m.
    pub z: f32,
    /// Time, s; one second after the previous point when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_s: Option<f32>,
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
}

impl PathFile {
    /// Parses JSON text; `origin` names the file in errors.
    pub fn parse(text: &str, origin: &FsPath) -> Result<Self, Error> {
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
        Path::new(name, points).map_err(|e| Error::input(origin, e.to_string()))
    }

    /// The file form of a path, every time written out.
    pub fn from_path(path: &Path) -> Self {
        let control_points = path
            .points()
            .iter()
            .map(|p| FilePoint { x: p.position.x, z: p.position.y, time_s: Some(p.time_s) })
            .collect();
        Self { name: path.name().to_string(), description: String::new(), control_points }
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

    /// A built-in path by name (see [`BUILTIN_NAMES`]).
    pub fn builtin(name: &str) -> Option<Path> {
        let text = match name {
            "line" => include_str!("../../../assets/paths/line.json"),
            "spiral" => include_str!("../../../assets/paths/spiral.json"),
            "long" => include_str!("../../../assets/paths/long.json"),
            "zigzag" => include_str!("../../../assets/paths/zigzag.json"),
            "stopgo" => include_str!("../../../assets/paths/stopgo.json"),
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
            return Err(Error::input(
                file,
                format!("no such path file, and not a built-in path (built-ins: {})", BUILTIN_NAMES.join(", ")),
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
    fn bad_json_names_line_and_column() {
        let e = PathFile::parse("{\"control_points\": [\n {\"x\": NaN, \"z\": 0}]}", FsPath::new("bad.json"));
        let message = e.expect_err("NaN is not JSON").to_string();
        assert!(message.starts_with("bad.json: line 2, column"), "{message}");
    }
}
