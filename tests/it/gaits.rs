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
fn a_run_that_stops_dead_is_warned_to_end_mid_stride() {
    // None of the running captures comes to rest: a path that stops at a run ends frozen mid-stride.
    let (_, both) = libraries();
    let ends_running = |path: &Path| {
        let plan = fit(both, path, Method::BEST).expect("plans");
        lag_warnings(&plan, path, both).into_iter().find(|w| matches!(w, Warning::EndsRunning { .. }))
    };
    let warned = ends_running(&line(&[3.5; 4])).expect("a warning");
    assert!(matches!(warned, Warning::EndsRunning { pace_mps } if (pace_mps - 3.5).abs() < 0.3), "{warned:?}");
    assert!(warned.to_string().contains("let the path slow to a walk before its end"), "{warned}");
    // Slowing to a walk first, it ends on a walking step: nothing to warn about.
    assert_eq!(ends_running(&line(&[3.5, 3.5, 3.5, 1.2, 1.2, 1.2])), None);
}

#[test]
fn a_path_faster_than_any_run_is_compared_with_the_running_steps() {
    // Nine in ten of all the steps of a mostly running library make less than its runs do: an 8 m/s path was said
    // to be faster than "up to 3.16 m/s" where the running steps reach 4.
    use footfall::planning::warning::LagCause;
    let (_, both) = libraries();
    let path = line(&[8.0; 4]);
    let plan = fit(both, &path, Method::BEST).expect("plans");
    let warnings = lag_warnings(&plan, &path, both);
    let runs_reach = footfall::planning::metrics::LibraryReach::of_gait(both, Gait::Run).speed_mps;
    assert!(
        warnings
            .iter()
            .any(|w| matches!(w, Warning::Lag { cause: LagCause::TooFast { library_mps, running: true, .. }, .. }
            if *library_mps == runs_reach)),
        "{warnings:?}"
    );
    assert!(runs_reach > footfall::planning::metrics::LibraryReach::of_gait(both, Gait::Walk).speed_mps);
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
fn a_run_stitches_with_each_support_foot_planted_as_its_step_begins_and_neither_in_flight() {
    let (_, both) = libraries();
    let rig = footfall::session::Rig::from_file(&crate::common::character_file("CesiumMan.glb"), None, &mut |_| {})
        .expect("CesiumMan loads");
    let options = footfall::walk::stitch::StitchOptions::default();
    let run = fit(both, &line(&[3.5; 4]), Method::BEST).expect("plans");
    assert!(gaits(both, &run).iter().all(|&g| g == Gait::Run), "{:?}", gaits(both, &run));
    let walk = footfall::walk::stitch::stitch(both, &run, &rig.character, &rig.map, &options).expect("a run stitches");
    let planted = |side: usize, k: usize| walk.planted[side].iter().any(|s| (s.start..s.end).contains(&k));
    let frame = |t: f32| ((t - walk.start_s) * walk.fps).round() as usize;
    for (i, step) in run.steps.iter().enumerate().skip(1) {
        let (first, end) = (frame(step.start_s), frame(step.end_s()));
        let support = step.support.side.index();
        // Down as the step begins, the other foot up: a run has no double support.
        assert!(planted(support, first + 1) && !planted(1 - support, first + 1), "step {i} at frame {first}");
        // A run's contact is about a fifth of a second, under half its step; then both feet are in the air.
        let down = (first..end).filter(|&k| planted(support, k)).count();
        assert!(down > 0 && 2 * down < end - first, "step {i}: {down} of {} frames down", end - first);
        assert!(!planted(0, end - 3) && !planted(1, end - 3), "step {i}: a foot planted in flight at {}", end - 3);
    }
    // Locked where planted: each contact's ankle stays on its footprint.
    let m = footfall::walk::metrics::measure_walk(&walk, &rig.character, &line(&[3.5; 4]));
    assert!(m.foot_skate_mm_per_frame < 0.1, "{m:?}");
    // Walking steps are planted as before, by what the blended motion does.
    let plan = fit(both, &line(&[1.2; 4]), Method::BEST).expect("plans");
    let walked = footfall::walk::stitch::stitch(both, &plan, &rig.character, &rig.map, &options).expect("stitches");
    // Upright at a run as at a walk: the hips' height measured from the support ankle in the air sank the runner
    // into a crouch (a median 0.59 of the walk's onto CesiumMan).
    let hips_m = |w: &footfall::walk::Walk| {
        let mut y: Vec<f32> = (0..w.poses.len())
            .map(|k| rig.character.world_from_nodes(&w.poses[k], w.world_from_model)[w.legs[0][0]].w_axis.y)
            .collect();
        y.sort_by(f32::total_cmp);
        y[y.len() / 2]
    };
    let (run_m, walk_m) = (hips_m(&walk), hips_m(&walked));
    assert!((run_m / walk_m - 1.0).abs() < 0.1, "hips at a median {run_m:.3} m running, {walk_m:.3} m walking");
    // On the floor at a run as at a walk: the feet's flat pitch came from the middle of each running step, in its
    // flight, the foot pointing down behind the body; taken as flat, it turned planted feet toes-up and stood their
    // ankles 2.6 cm higher than a walk's (the toes 6 cm).
    let planted_ankle_m = |w: &footfall::walk::Walk| {
        let mut y: Vec<f32> = (0..2)
            .flat_map(|side| {
                w.planted[side].iter().flat_map(move |span| (span.start..span.end).map(move |k| (side, k)))
            })
            .map(|(side, k)| rig.character.world_from_nodes(&w.poses[k], w.world_from_model)[w.legs[side][2]].w_axis.y)
            .collect();
        y.sort_by(f32::total_cmp);
        y[y.len() / 2]
    };
    let (run_m, walk_m) = (planted_ankle_m(&walk), planted_ankle_m(&walked));
    assert!((run_m - walk_m).abs() < 0.01, "planted ankles at a median {run_m:.3} m running, {walk_m:.3} m walking");
}

#[test]
fn a_run_slowed_in_time_rises_and_falls_further_as_a_longer_flight_does() {
    // A flight warped to last s times as long falls at g / s² unless its heights are scaled by s²: a sprint's steps
    // sped up to 0.8 of their time fell at 1.33 times the captures' own g on their own clock, before.
    let (_, both) = libraries();
    let rig = footfall::session::Rig::from_file(&crate::common::character_file("CesiumMan.glb"), None, &mut |_| {})
        .expect("CesiumMan loads");
    let run = fit(both, &line(&[3.5; 4]), Method::BEST).expect("plans");
    let retimed = |warp: f32| {
        let mut plan = run.clone();
        let mut start_s = run.steps[0].start_s;
        for s in &mut plan.steps {
            let mut adapt = s.adapt;
            adapt.time_scale = warp;
            *s = footfall::planning::plan::PlannedStep::place_adapted(
                both,
                s.library_step,
                s.world_from_step,
                start_s,
                s.cost,
                adapt,
            );
            start_s = s.end_s();
        }
        plan
    };
    // The hips' rise and fall within each step's middle (away from the seams' blends), median over the steps.
    let swing = |warp: f32| {
        let plan = retimed(warp);
        let options = footfall::walk::stitch::StitchOptions::default();
        let walk = footfall::walk::stitch::stitch(both, &plan, &rig.character, &rig.map, &options).expect("stitches");
        let hips =
            |k: usize| rig.character.world_from_nodes(&walk.poses[k], walk.world_from_model)[walk.legs[0][0]].w_axis.y;
        let frame = |t: f32| (((t - walk.start_s) * walk.fps).round() as usize).min(walk.poses.len() - 1);
        let mut ranges: Vec<f32> = plan.steps[1..plan.steps.len() - 1]
            .iter()
            .map(|s| {
                let (a, b) = (frame(s.start_s), frame(s.end_s()));
                let (a, b) = (a + (b - a) / 6, b - (b - a) / 6);
                let y: Vec<f32> = (a..b).map(hips).collect();
                y.iter().copied().fold(f32::MIN, f32::max) - y.iter().copied().fold(f32::MAX, f32::min)
            })
            .collect();
        ranges.sort_by(f32::total_cmp);
        ranges[ranges.len() / 2]
    };
    let (captured, slowed) = (swing(1.0), swing(1.2));
    assert!(captured > 0.01, "the hips rise and fall {captured:.3} m in a run");
    assert!((slowed / captured - 1.44).abs() < 0.15, "slowed 1.2 times: {slowed:.4} m against {captured:.4} m");
}

#[test]
fn a_run_exported_as_bvh_stands_on_a_walking_pose_of_its_skeleton() {
    // A runner never stands flat-footed, so a running capture's lowest stance is on the balls of the feet; taken
    // as the BVH export's standing pose, it floated the whole export (walk-run-walk's walking part 0.12 m up).
    use footfall::walk::export::standing_source;
    let (_, both) = libraries();
    let ankles_m = |source: usize| {
        let c = standing_source(both, source).expect("stands");
        let world = c.world_from_nodes(&c.rest_pose(), glam::Mat4::IDENTITY);
        let feet = &both.sources[source].feet;
        [footfall::motion::feet::Side::Left, footfall::motion::feet::Side::Right]
            .map(|side| world[feet.foot(side).ankle].w_axis.y)
    };
    let runs_only = |source: usize| both.steps_of(source).all(|s| s.gait == Gait::Run);
    let walking = (0..both.sources.len()).find(|&s| !runs_only(s)).expect("a walk");
    let running: Vec<usize> = (0..both.sources.len()).filter(|&s| runs_only(s)).collect();
    assert!(!running.is_empty());
    let walk_m = ankles_m(walking);
    for s in running {
        let run_m = ankles_m(s);
        for side in 0..2 {
            assert!(
                (run_m[side] - walk_m[side]).abs() < 0.015,
                "{}: ankle {side} stands {:.3} m up, a walk's {:.3} m",
                both.sources[s].path.display(),
                run_m[side],
                walk_m[side]
            );
        }
    }
}

#[test]
fn a_run_resynthesized_from_its_flight_first_swings_the_foot_that_lands_first() {
    let (_, both) = libraries();
    let source =
        both.sources.iter().position(|s| s.path.ends_with("dataset-2_run_normal_002.bvh")).expect("in the library");
    let load = footfall::motion::take::LoadOptions::default();
    let truth = footfall::studies::resynth::ground_truth(both, source, &load, false).expect("reads");
    // Its first frame is in a flight, both feet up: the right lands at frame 7, the left at 18. Left to choose, the
    // planner started it half a stride out of step (footprints 0.94 m off; in step, 0.16 m).
    assert_eq!(truth.swinging, Some(footfall::motion::feet::Side::Right));
}

#[test]
fn a_cadence_the_path_asks_sets_how_long_the_steps_last() {
    use footfall::planning::path::{Constraints, PathFile};
    let (_, both) = libraries();
    let run = line(&[3.0; 6]);
    let mean_step_s = |plan: &footfall::planning::plan::Plan| {
        // Whole steps within the path: the first and last may be cut by its ends.
        let inner = &plan.steps[1..plan.steps.len() - 1];
        inner.iter().map(|s| s.end_s() - s.start_s).sum::<f32>() / inner.len() as f32
    };
    let free = fit(both, &run, Method::BEST).expect("plans");
    for spm in [150.0f32, 200.0] {
        let asked = Constraints { cadence_hz: Some(spm / 60.0), ..Constraints::default() };
        let plan = fit(both, &run.clone().with_constraints(asked).expect("valid"), Method::BEST).expect("plans");
        let (step_s, asked_s) = (mean_step_s(&plan), 60.0 / spm);
        assert!(
            (step_s / asked_s - 1.0).abs() < 0.03,
            "{spm} steps a minute: steps of {step_s:.3} s, not {asked_s:.3}"
        );
        // Asked none, the steps are a tenth or more off either (0.44 s: the captures' stride over the path's speed).
        assert!((mean_step_s(&free) / asked_s - 1.0).abs() > 0.09, "{}", mean_step_s(&free));
        assert!(gaits(both, &plan).iter().all(|&g| g == Gait::Run), "{:?}", gaits(both, &plan));
        let missed = |w: &Warning| matches!(w, Warning::CadenceMissed { .. });
        assert!(!lag_warnings(&plan, &run, both).iter().any(missed), "{spm} is kept");
    }
    // A cadence past what the warp can reach is planned as near as it goes, and said so.
    let asked = Constraints { cadence_hz: Some(5.0), ..Constraints::default() };
    let fast = run.clone().with_constraints(asked).expect("valid");
    let plan = fit(both, &fast, Method::BEST).expect("plans");
    let warnings = lag_warnings(&plan, &fast, both);
    assert!(
        warnings.iter().any(|w| matches!(w, Warning::CadenceMissed { asked_spm, planned_spm }
            if *asked_spm == 300.0 && *planned_spm < 270.0)),
        "{warnings:?}"
    );
    // A path file asks it in steps a minute, and keeps it when saved; one no one walks or runs at is refused.
    let text = r#"{"control_points": [{"x": 0, "z": 0}, {"x": 3, "z": 0}], "cadence_spm": 180}"#;
    let origin = std::path::Path::new("cadence.json");
    let path = PathFile::parse(text, origin).and_then(|f| f.to_path(origin)).expect("a path asking a cadence");
    assert_eq!(path.constraints().cadence_hz, Some(3.0));
    assert_eq!(PathFile::from_path(&path).cadence_spm, Some(180.0));
    let fast = r#"{"control_points": [{"x": 0, "z": 0}, {"x": 3, "z": 0}], "cadence_spm": 900}"#;
    let e = PathFile::parse(fast, origin).and_then(|f| f.to_path(origin)).expect_err("900 steps a minute");
    assert!(e.to_string().contains("cadence_spm 900"), "{e}");
}

#[test]
fn a_run_walked_that_no_foot_stays_down_in_says_the_plan_is_why_not_the_rig() {
    // It said "give a bone map with --bone-map", though CesiumMan walks every walking path.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_footfall"))
        .args(["walk", "--path", "run", "--json", "--library"])
        .arg(crate::common::root().join("assets/mocap"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    let error = stderr.lines().find(|l| l.starts_with("error:")).expect("an error");
    assert!(error.contains("is never planted") && error.contains("a run walked for want of running steps"), "{error}");
    assert!(!error.contains("--bone-map"), "{error}");
}
