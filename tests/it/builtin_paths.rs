//! The built-in paths made from their definitions: each file in assets/paths that is a plain shape (the report's
//! line and spiral, the turtle walks, the paces) is what this code writes, to 0.1 mm; `UPDATE_SNAPSHOTS=1`
//! rewrites them (then look at a picture of each). The courses (door, curb, puddles, stones, sidestep, backup) are
//! hand-written and stay as they are.

use std::path::PathBuf;

use serde_json::Value;

fn file(name: &str) -> PathBuf {
    crate::common::root().join("assets/paths").join(format!("{name}.json"))
}

fn line() -> Vec<(f64, f64)> {
    (0..11).map(|i| (f64::from(i), 0.0)).collect()
}

/// An Archimedean spiral r = r0 - b θ walked at 0.5 m/s, a point a second: from the origin heading +x, turning
/// towards +z, its radius shrinking from 2.2 m to about 0.8 m over 20 s.
fn spiral() -> Vec<(f64, f64)> {
    let (r0, b, speed) = (2.2, 0.22, 0.5);
    let at = |th: f64| {
        let r = r0 - b * th;
        (r * th.sin(), r0 - r * th.cos())
    };
    let (mut theta, mut travelled) = (0.0f64, 0.0f64);
    let mut last = at(0.0);
    let mut points = vec![last];
    while points.len() < 21 {
        theta += 1e-4;
        let p = at(theta);
        travelled += (p.0 - last.0).hypot(p.1 - last.1);
        last = p;
        if travelled >= speed * points.len() as f64 {
            points.push(p);
        }
    }
    points
}

/// Points one second apart from legs of (seconds, speed m/s, turn °/s), turning half before and half after each
/// second's move so a bend's points sit on an arc; positive turns take +x towards -z.
fn turtle(program: &[(u32, f64, f64)]) -> Vec<(f64, f64)> {
    let (mut x, mut z, mut heading) = (0.0f64, 0.0f64, 0.0f64);
    let mut points = vec![(x, z)];
    for &(seconds, speed, turn) in program {
        for _ in 0..seconds {
            heading += turn.to_radians() / 2.0;
            x += speed * heading.cos();
            z -= speed * heading.sin();
            heading += turn.to_radians() / 2.0;
            points.push((x, z));
        }
    }
    points
}

/// A generated built-in path: name, description, control points one second apart.
type Generated = (&'static str, &'static str, Vec<(f64, f64)>);

/// Every generated built-in path.
fn paths() -> Vec<Generated> {
    let zigzag = [
        (3, 0.9, 0.0),
        (1, 0.9, 90.0),
        (3, 0.9, 0.0),
        (1, 0.9, -90.0),
        (3, 0.9, 0.0),
        (1, 0.9, 90.0),
        (3, 0.9, 0.0),
        (1, 0.9, -90.0),
        (3, 0.9, 0.0),
        (1, 0.9, 60.0),
        (4, 0.9, 0.0),
    ];
    let stopgo = [(4, 1.2, 0.0), (4, 0.5, 10.0), (4, 1.3, 0.0), (4, 0.35, -15.0), (4, 1.1, 5.0), (4, 0.6, 0.0)];
    // Gentle bends, sharp corners, an S-bend and speed changes, 60 s in all.
    let long = [
        (8, 1.0, 0.0),
        (10, 1.0, 9.0),
        (5, 1.0, 0.0),
        (3, 0.8, -30.0),
        (7, 0.8, 0.0),
        (6, 1.0, -12.0),
        (6, 1.0, 12.0),
        (2, 0.7, 45.0),
        (6, 1.2, 0.0),
        (4, 0.9, -20.0),
        (3, 0.6, 0.0),
    ];
    vec![
        ("line", "The report's straight line: 10 s at 1 m/s.", line()),
        ("spiral", "The report's slow spiral: 20 s at 0.5 m/s, radius tightening from 2.2 m to 0.8 m.", spiral()),
        (
            "long",
            "A winding 60 s walk at 0.6-1.2 m/s with gentle bends, two sharp corners and an S-bend.",
            turtle(&long),
        ),
        (
            "zigzag",
            "Sharp turns: 24 s at 0.9 m/s with 90-degree corners taken within a second, left and right.",
            turtle(&zigzag),
        ),
        (
            "stopgo",
            "Speed changes: 24 s alternating 1.1-1.3 m/s and 0.35-0.6 m/s on a gently bending course.",
            turtle(&stopgo),
        ),
        ("jog", "A straight jog: 10 s at 2.5 m/s.", turtle(&[(10, 2.5, 0.0)])),
        (
            "run",
            "A run round a corner: 10 s at 3.5 m/s, turning 90 degrees left over the middle 4 s.",
            turtle(&[(3, 3.5, 0.0), (4, 3.5, 22.5), (3, 3.5, 0.0)]),
        ),
        (
            "walk-run-walk",
            "Changes of pace on a straight line: 4 s at 1.3 m/s, 6 s at 3.5 m/s, 4 s at 1.3 m/s.",
            turtle(&[(4, 1.3, 0.0), (6, 3.5, 0.0), (4, 1.3, 0.0)]),
        ),
        ("sprint", "A straight sprint: 8 s at 4.5 m/s.", turtle(&[(8, 4.5, 0.0)])),
    ]
}

/// A path file as the built-ins are written: one control point per line, so a hand edit's diff is readable.
fn written(name: &str, description: &str, points: &[(f64, f64)]) -> String {
    let round = |v: f64| {
        let r = (v * 1e4).round() / 1e4;
        // No "-0.0": the files never had one.
        if r == 0.0 { 0.0 } else { r }
    };
    let rows: Vec<String> = points
        .iter()
        .enumerate()
        .map(|(i, &(x, z))| format!("{{\"x\": {:?}, \"z\": {:?}, \"time_s\": {:?}}}", round(x), round(z), i as f64))
        .collect();
    format!(
        "{{\"name\": {}, \"description\": {},\n \"control_points\": [\n  {}\n ]\n}}\n",
        Value::from(name),
        Value::from(description),
        rows.join(",\n  ")
    )
}

#[test]
fn the_generated_built_in_paths_are_what_their_definitions_make() {
    let update = std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1");
    for (name, description, points) in paths() {
        let path = file(name);
        if update {
            std::fs::write(&path, written(name, description, &points)).expect("written");
        }
        let text = std::fs::read_to_string(&path).expect("a built-in path file");
        let doc: Value = serde_json::from_str(&text).expect("JSON");
        assert_eq!(doc["name"], name);
        assert_eq!(doc["description"], description, "{name}");
        let saved = doc["control_points"].as_array().expect("control points");
        assert_eq!(saved.len(), points.len(), "{name}");
        for (k, (p, &(x, z))) in saved.iter().zip(&points).enumerate() {
            let (sx, sz, st) = (p["x"].as_f64(), p["z"].as_f64(), p["time_s"].as_f64());
            let off = (sx.unwrap_or(f64::NAN) - x).hypot(sz.unwrap_or(f64::NAN) - z);
            assert!(off <= 1e-4, "{name} point {k}: {p} against ({x:.5}, {z:.5}); UPDATE_SNAPSHOTS=1 rewrites");
            assert_eq!(st, Some(k as f64), "{name} point {k}: one second apart");
        }
    }
}
