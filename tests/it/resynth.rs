//! Regression guard for leave-one-out resynthesis: four bundled captures (a Bandai walk, a Bandai turn, Bandai's
//! turn-about and a CMU subject 07 walk), each planned with the rest of the library and compared with itself. The
//! bounds come from docs/evaluation/resynth.md (`footfall resynth`, method best, control points every 0.5 s,
//! CesiumMan): each is the capture's measured figure there with a margin, noted beside it, so a change that makes
//! real walks worse fails here even where the built-in paths do not notice.

use std::sync::OnceLock;

use footfall::studies::resynth::{CaptureResult, ResynthOptions, run, summarise};
use footfall::walk::character::Character;
use footfall::walk::retarget::character_map;

use crate::common::root;

/// Upper bounds on one capture's scores.
struct Bounds {
    name: &'static str,
    root_mean_m: f32,
    root_max_m: f32,
    footprint_m: f32,
    footprint_yaw_deg: f32,
    heading_deg: f32,
    slide_ratio: f32,
    accel_ratio: f32,
    max_step_difference: f32,
}

const GUARDED: [Bounds; 4] = [
    // Measured: root 0.028 / 0.090 m, footprints 0.046 m / 3.8°, heading 3.6°, slide 1.01, accel 0.95, Δ footfalls 0
    // (with the 8-wide search alone: 0.024 / 0.068 m, footprints 0.055 m / 6.9°, heading 5.4°). Stopping at its end,
    // where the capture walks on, its worst moment is 0.193 m (`--stop-at-end`).
    Bounds {
        name: "dataset-2_walk_normal_002.bvh",
        root_mean_m: 0.034,
        root_max_m: 0.11,
        footprint_m: 0.065,
        footprint_yaw_deg: 6.0,
        heading_deg: 5.0,
        slide_ratio: 1.25,
        accel_ratio: 1.15,
        max_step_difference: 1.0,
    },
    // Measured: root 0.027 / 0.080 m, footprints 0.072 m / 6.9°, heading 4.3°, slide 1.01, accel 0.99, Δ footfalls 0.
    Bounds {
        name: "dataset-2_walk-turn-left_normal_010.bvh",
        root_mean_m: 0.034,
        root_max_m: 0.11,
        footprint_m: 0.10,
        footprint_yaw_deg: 9.0,
        heading_deg: 5.5,
        slide_ratio: 1.3,
        accel_ratio: 1.15,
        max_step_difference: 1.0,
    },
    // Measured: root 0.027 / 0.086 m, footprints 0.158 m / 17.0°, heading 12.8°, slide 1.05, accel 0.94, Δ footfalls
    // -1 (it turns about in one step at 5.85 s, where the capture takes three). With the whole pivot of that step
    // taken at its seam, as before part of it was eased in: 0.030 / 0.111 m, footprints 0.158 m / 18.6°, heading
    // 11.4°. The 8-wide search alone turned in the same step and differed around it: 0.038 / 0.109 m, footprints
    // 0.091 m / 12.5°, Δ footfalls -2.
    // Turning about only as along a curve (`--no-turn-about`, as before the turn-about was planned for) it is
    // 0.077 / 0.632 m, heading 25.7°: the plan cannot turn round before the capture ends.
    Bounds {
        name: "dataset-2_walk-turn-right_normal_004.bvh",
        root_mean_m: 0.04,
        root_max_m: 0.15,
        footprint_m: 0.18,
        footprint_yaw_deg: 21.0,
        heading_deg: 13.0,
        slide_ratio: 1.25,
        accel_ratio: 1.15,
        max_step_difference: 2.0,
    },
    // Measured: root 0.028 / 0.067 m, footprints 0.082 m / 10.0°, heading 4.2°, slide 1.00, accel 1.03, Δ footfalls 0.
    // It begins mid-stride, as most captures do: joined under way (its first step part-way through), it is within
    // 3 cm; from its first frame's feet as a standing start (`--standing-start`) it is 0.141 m.
    Bounds {
        name: "007_06.bvh",
        root_mean_m: 0.036,
        root_max_m: 0.11,
        footprint_m: 0.09,
        footprint_yaw_deg: 11.0,
        heading_deg: 5.0,
        slide_ratio: 1.3,
        accel_ratio: 1.2,
        max_step_difference: 1.0,
    },
];

/// Computed once for both tests.
fn results() -> &'static [CaptureResult] {
    static RESULTS: OnceLock<Vec<CaptureResult>> = OnceLock::new();
    RESULTS.get_or_init(compute)
}

fn compute() -> Vec<CaptureResult> {
    let library = crate::common::captured("");
    let named = |name: &str| library.sources.iter().position(|s| s.path.file_name().is_some_and(|n| n == name));
    // The guarded captures first, in order, then the rest of Bandai for the data set's means.
    let mut only: Vec<usize> =
        GUARDED.iter().map(|b| named(b.name).unwrap_or_else(|| panic!("{} is bundled", b.name))).collect();
    let rest: Vec<usize> =
        (0..library.sources.len()).filter(|&i| library.sources[i].dataset == "bandai" && !only.contains(&i)).collect();
    only.extend(rest);
    let character = Character::load(&root().join("assets/characters/CesiumMan.glb")).expect("loads");
    let map = character_map(&character, None).expect("map");
    run(library, Some(&only), &ResynthOptions::default(), &character, &map).expect("resynthesizes")
}

/// Bandai's row of the table: all 24 of its walks and turns, each left out in turn.
#[test]
fn bandai_as_a_whole_stays_within_its_measured_row() {
    let bandai: Vec<CaptureResult> = results().iter().filter(|r| r.dataset == "bandai").cloned().collect();
    assert_eq!(bandai.len(), 24);
    let (groups, _) = summarise(&bandai);
    let s = &groups[0].scores;
    // Measured: root 0.027 / 0.098 m (the worst `walk_normal_001`; the turn-about 0.111 m before part of its pivot
    // was eased in), footprints 0.084 m / 8.1°, heading 5.2° (stride 3.4°), Δ footfalls 0.2, slide 1.00, accel 0.97;
    // the root max, footprint and heading bounds are issue 14's aims. With the 8-wide search alone: root 0.030 / 0.118 m, footprints 0.105 m / 8.6°, heading 6.1°. Turning about only as along
    // a curve: root 0.029 / 0.632 m; stopping at the end: root 0.030 / 0.275 m; without the start stance: root
    // 0.039 m, footprints 0.310 m / 11.2°.
    let checks = [
        ("root mean (m)", s.root_mean_error_m, 0.03),
        ("root max (m)", s.root_max_error_m, 0.10),
        ("footprint (m)", s.footprint_error_m, 0.10),
        ("footprint yaw (deg)", s.footprint_yaw_error_deg, 9.5),
        ("heading (deg)", s.heading_error_deg, 6.0),
        ("stride heading (deg)", s.stride_heading_error_deg, 4.0),
        ("|footfalls Δ|", s.step_count_difference, 0.5),
        ("foot slide ratio", s.foot_slide_ratio, 1.15),
        ("accel p99 ratio", s.accel_p99_ratio, 1.1),
    ];
    let failures: Vec<String> = checks
        .iter()
        .filter(|(_, value, bound)| value.is_nan() || value > bound)
        .map(|(what, value, bound)| format!("bandai: {what} {value:.3} above {bound}"))
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn real_walks_left_out_of_the_library_are_resynthesized_within_the_measured_bounds() {
    let results = results();
    let mut failures = Vec::new();
    for (r, b) in results.iter().zip(&GUARDED) {
        let s = &r.scores;
        let checks = [
            ("root mean (m)", s.root_mean_error_m, b.root_mean_m),
            ("root max (m)", s.root_max_error_m, b.root_max_m),
            ("footprint (m)", s.footprint_error_m, b.footprint_m),
            ("footprint yaw (deg)", s.footprint_yaw_error_deg, b.footprint_yaw_deg),
            ("heading (deg)", s.heading_error_deg, b.heading_deg),
            ("foot slide ratio", s.foot_slide_ratio, b.slide_ratio),
            ("accel p99 ratio", s.accel_p99_ratio, b.accel_ratio),
            ("|footfalls Δ|", s.step_count_difference.abs(), b.max_step_difference),
        ];
        for (what, value, bound) in checks {
            // NaN fails too: every guarded score must be measured.
            if value.is_nan() || value > bound {
                failures.push(format!("{}: {what} {value:.3} above {bound}", b.name));
            }
        }
        assert!(r.notes.is_empty(), "{}: {:?}", b.name, r.notes);
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn the_json_has_the_documented_fields_and_the_left_out_capture_is_not_planned_from() {
    let results = results();
    let (datasets, overall) = summarise(results);
    let value = serde_json::json!({"overall": overall, "datasets": datasets, "captures": results});
    for key in [
        "root_mean_error_m",
        "root_max_error_m",
        "footprint_error_m",
        "footprint_yaw_error_deg",
        "step_count_difference",
        "heading_error_deg",
        "foot_slide_ratio",
        "accel_p99_ratio",
    ] {
        assert!(value["overall"][key].is_number(), "overall {key}: {}", value["overall"]);
        assert!(value["datasets"][0][key].is_number(), "datasets {key}");
        assert!(value["captures"][0][key].is_number(), "captures {key}");
    }
    for r in results {
        assert!(
            r.detail.plan.steps.iter().all(|s| s.source_file != r.file),
            "{} planned from itself",
            r.file.display()
        );
    }
}

/// A copy of a capture left in the library would hand the planner the capture's own steps: leaving a capture out
/// leaves out every source with the same motion, whatever its file is called, and only those.
#[test]
fn leaving_a_capture_out_leaves_its_copies_out_too() {
    let dir = tempfile::tempdir().expect("temp dir");
    let walks = root().join("assets/mocap/cmu-07");
    std::fs::copy(walks.join("007_01.bvh"), dir.path().join("007_01.bvh")).expect("copies");
    std::fs::copy(walks.join("007_02.bvh"), dir.path().join("007_02.bvh")).expect("copies");
    std::fs::create_dir(dir.path().join("again")).expect("folder");
    std::fs::copy(walks.join("007_01.bvh"), dir.path().join("again/first_walk.bvh")).expect("copies");
    let library = crate::common::build(&[dir.path().to_path_buf()]);
    let named = |name: &str| library.sources.iter().position(|s| s.path.ends_with(name)).expect("read");
    let (original, copy, other) = (named("007_01.bvh"), named("first_walk.bvh"), named("007_02.bvh"));
    let left = footfall::studies::resynth::leave_out(&library, original);
    let from = |s: usize| left.steps.iter().filter(|step| step.source == s).count();
    assert_eq!((from(original), from(copy)), (0, 0), "the capture and its copy left out");
    let others = library.steps.iter().filter(|step| step.source == other).count();
    assert!(others > 0 && from(other) == others, "the other capture's {others} steps kept, {} left", from(other));
}
