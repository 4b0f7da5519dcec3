//! Pace chooses the gait (issue 31): running steps where the path runs, walking ones where it walks, and a warning
//! where only walks can follow a run.

use std::path::PathBuf;
use std::sync::OnceLock;

use footfall::motion::library::Library;
use footfall::motion::steps::Gait;
use footfall::planning::Warning;
use footfall::planning::gait::WALK_LIMIT_MPS;
use footfall::planning::gait::gait_changes;
use footfall::planning::metrics::lag_warnings;
use footfall::planning::path::{ControlPoint, Path};
use footfall::planning::{Method, fit, prepare_library};
use glam::Vec2;

/// Two straight Bandai walks and three straight Bandai runs, small enough to plan with in a debug build.
fn library(with_runs: bool) -> Library {
    let assets = crate::common::root().join("assets");
    let mut files: Vec<PathBuf> = ["dataset-2_walk_normal_001.bvh", "dataset-2_walk_normal_002.bvh"]
        .map(|f| assets.join("mocap/bandai").join(f))
        .into();
    if with_runs {
        files.extend(
            ["dataset-2_run_normal_001.bvh", "dataset-2_run_normal_002.bvh", "dataset-2_run_normal_003.bvh"]
                .map(|f| assets.join("running/bandai-run").join(f)),
        );
    }
    let built = crate::common::build(&files);
    prepare_library(built, Method::BEST).0
}

fn libraries() -> &'static (Library, Library) {
    static LIBS: OnceLock<(Library, Library)> = OnceLock::new();
    LIBS.get_or_init(|| (library(false), library(true)))
}

/// A straight line along +x at these speeds, one control point a second.
fn line(speeds: &[f32]) -> Path {
    let mut x = 0.0;
    let mut points = vec![ControlPoint { position: Vec2::ZERO, time_s: 0.0 }];
    for (i, v) in speeds.iter().enumerate() {
        x += v;
        points.push(ControlPoint { position: Vec2::new(x, 0.0), time_s: (i + 1) as f32 });
    }
    Path::new("paces", points).expect("valid")
}

fn gaits(library: &Library, plan: &footfall::planning::plan::Plan) -> Vec<Gait> {
    plan.steps.iter().map(|s| library.steps[s.library_step].gait).collect()
}

#[test]
fn a_run_s_pace_is_run_and_a_walk_s_walked() {
    let (_, both) = libraries();
    let run = fit(both, &line(&[3.5; 4]), Method::BEST).expect("plans");
    assert!(gaits(both, &run).iter().all(|&g| g == Gait::Run), "{:?}", gaits(both, &run));
    let walk = fit(both, &line(&[1.2; 4]), Method::BEST).expect("plans");
    assert!(gaits(both, &walk).iter().all(|&g| g == Gait::Walk), "{:?}", gaits(both, &walk));
    // Speeding up and slowing down: walking at both ends, running between, one change each way.
    let path = line(&[1.3, 1.3, 1.3, 3.5, 3.5, 3.5, 1.3, 1.3, 1.3]);
    let plan = fit(both, &path, Method::BEST).expect("plans");
    let g = gaits(both, &plan);
    assert_eq!((g.first(), g.last(), gait_changes(&plan, both)), (Some(&Gait::Walk), Some(&Gait::Walk), 2), "{g:?}");
}

#[test]
fn a_run_walked_for_want_of_running_steps_is_warned_about() {
    let (walks, both) = libraries();
    let path = line(&[3.5; 4]);
    let walked = fit(walks, &path, Method::BEST).expect("plans");
    let warnings = lag_warnings(&walked, &path, walks);
    let walked_a_run = |w: &Warning| matches!(w, Warning::WalksWhereItRuns { limit_mps: WALK_LIMIT_MPS, .. });
    assert!(
        warnings.iter().any(|w| matches!(w, Warning::WalksWhereItRuns { library_runs: false, .. })),
        "{warnings:?}"
    );
    let run = fit(both, &path, Method::BEST).expect("plans");
    assert!(!lag_warnings(&run, &path, both).iter().any(walked_a_run));
}

#[test]
fn a_run_that_cannot_be_stitched_yet_says_so_and_a_walk_still_stitches() {
    let (_, both) = libraries();
    let assets = crate::common::root().join("assets");
    let rig = footfall::session::Rig::from_file(&assets.join("characters/CesiumMan.glb"), None, &mut |_| {})
        .expect("CesiumMan loads");
    let options = footfall::walk::stitch::StitchOptions::default();
    let run = fit(both, &line(&[3.5; 4]), Method::BEST).expect("plans");
    let e = footfall::walk::stitch::stitch(both, &run, &rig.character, &rig.map, &options)
        .map(|_| ())
        .expect_err("running steps are not stitched yet");
    // Not blamed on the rig: the bone-map advice is for walks whose feet never plant.
    let said = e.to_string();
    assert!(said.contains("running steps") && !said.contains("--bone-map"), "{said}");
    let walk = fit(both, &line(&[1.2; 4]), Method::BEST).expect("plans");
    assert!(footfall::walk::stitch::stitch(both, &walk, &rig.character, &rig.map, &options).is_ok());
}
