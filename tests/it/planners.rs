//! The beam planner against the report's greedy fit on the bundled captures: the targets of the planning issue, and
//! the invariants every plan keeps.

use footfall::motion::ground::wrap_angle;
use footfall::motion::library::Library;
use footfall::planning::metrics::measure;
use footfall::planning::path::PathFile;
use footfall::planning::path::{Constraints, ControlPoint, Path};
use footfall::planning::{AdaptLimits, BeamFit, BeamOptions, Method, fit, prepare_library};
use glam::Vec2;

fn library(dataset: &str) -> Library {
    crate::common::captured(dataset).clone()
}

fn mean_error(dataset: &str, path: &str, method: Method) -> f32 {
    let (lib, notes) = prepare_library(library(dataset), method);
    assert!(notes.is_empty(), "{notes:?}");
    let path = PathFile::builtin(path).expect("built-in");
    measure(&fit(&lib, &path, method).expect("fits"), &path, 0.0).mean_path_error_m
}

#[test]
fn best_halves_greedys_error_on_the_spiral_with_bandai_turns() {
    // Measured: greedy 1.730 m, best 0.196 m.
    let greedy = mean_error("bandai", "spiral", Method::GREEDY);
    let best = mean_error("bandai", "spiral", Method::BEST);
    assert!(best <= 0.5 * greedy, "best {best} m against greedy {greedy} m");
}

#[test]
fn best_keeps_subject_07_on_the_line_within_5_cm() {
    // Measured: 0.040 m (greedy drifts off by metres: 5.5 m).
    let best = mean_error("cmu-07", "line", Method::BEST);
    assert!(best <= 0.05, "best {best} m");
}

fn all() -> &'static Library {
    crate::common::prepared("")
}

#[test]
fn adapted_plans_chain_feet_time_and_stay_within_their_limits() {
    let limits = AdaptLimits::default();
    for name in ["spiral", "long", "zigzag", "stopgo"] {
        let path = PathFile::builtin(name).expect("built-in");
        let plan = fit(all(), &path, Method::BEST).expect("fits");
        let m = measure(&plan, &path, 0.0);
        assert!(m.mean_path_error_m < 0.1, "{name}: mean error {}", m.mean_path_error_m);
        assert!(m.coverage > 0.95, "{name}: coverage {}", m.coverage);
        for pair in plan.steps.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            assert_eq!(b.swing, a.swing.other(), "{name}: feet alternate");
            assert!(b.support.position.distance(a.landing.position) < 1e-4, "{name}: support on the landing");
            assert!((b.start_s - a.end_s()).abs() < 1e-4, "{name}: time runs on without gaps");
            // The support foot may pivot at a seam, but no further than the planner allows (15°).
            let pivot = wrap_angle(b.support.yaw - a.landing.yaw).abs();
            assert!(pivot <= 15f32.to_radians() + 1e-4, "{name}: pivot {} deg", pivot.to_degrees());
        }
        for s in &plan.steps {
            assert_eq!(limits.clamp(s.adapt), s.adapt, "{name}: adaptation within limits");
        }
        assert!(plan.steps.iter().any(|s| !s.adapt.is_identity()), "{name}: steps are adapted");
        assert!(plan.steps.iter().any(|s| all().steps[s.library_step].mirrored), "{name}: mirrored steps are used");
    }
}

/// The built-in `uturn` (out 3.3 m at 1.2 m/s, round a loop 0.4 m across and back: a user doubling back on a path),
/// or its mirror image (`side` -1), whose loop curls the other way.
fn there_and_back(side: f32) -> Path {
    let uturn = PathFile::builtin("uturn").expect("built-in");
    let points =
        uturn.points().iter().map(|p| ControlPoint { position: p.position * Vec2::new(1.0, side), ..*p }).collect();
    Path::new("there and back", points).expect("valid")
}

#[test]
fn a_path_that_doubles_back_is_walked_round_its_loop_the_way_it_curls() {
    // Subject 07's steps walk straight: none turns more than a few degrees. Measured: the root at most 0.13 m off
    // the path (0.24 m before part of a turn-about's pivot was eased in), heading 8.3°, turning about as the captured
    // turn-about does (up to 75° of bend and of pivot a step);
    // with the 15° allowed along a curve the walk overshoots the loop and comes back late, 2.62 m off at worst and 26°
    // of heading. With the whole library: 0.081 m against 0.47 m.
    let (lib, _) = prepare_library(library("cmu-07"), Method::BEST);
    let widest = footfall::planning::turn_about::TURN_ABOUT_LIMIT_RAD + 1e-4;
    for side in [1.0, -1.0] {
        let path = there_and_back(side);
        let plan = BeamFit::new(&lib, BeamOptions::default()).fit(&path, "best");
        let turning = measure(&plan, &path, 0.0);
        let along_a_curve = BeamOptions { turn_about_rad: 0.0, ..BeamOptions::default() };
        let curving = measure(&BeamFit::new(&lib, along_a_curve).fit(&path, "best"), &path, 0.0);
        println!(
            "side {side}: turning about {:.3} m at worst, heading {:.1}°; along a curve {:.2} m, {:.1}°",
            turning.max_path_error_m,
            turning.mean_heading_error_deg,
            curving.max_path_error_m,
            curving.mean_heading_error_deg
        );
        assert!(turning.max_path_error_m < 0.35, "side {side}: max {} m", turning.max_path_error_m);
        assert!(turning.mean_heading_error_deg < 12.0, "side {side}: heading {} deg", turning.mean_heading_error_deg);
        assert!(
            curving.max_path_error_m > 3.0 * turning.max_path_error_m,
            "side {side}: {} m without the wider turn, {} m with it",
            curving.max_path_error_m,
            turning.max_path_error_m
        );
        // The body turns round through the side the loop is on: a loop towards +Z (side 1) turns clockwise seen
        // from above, against the yaw.
        let track: Vec<_> = plan.root_track().collect();
        let turned: f32 = track.windows(2).map(|w| wrap_angle(w[1].heading - w[0].heading)).sum();
        assert!(-side * turned.to_degrees() > 135.0, "side {side}: the body turned {:.0}°", turned.to_degrees());
        for pair in plan.steps.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            assert_eq!(b.swing, a.swing.other(), "side {side}: feet alternate");
            assert!(b.support.position.distance(a.landing.position) < 1e-4, "side {side}: support on the landing");
            let pivot = wrap_angle(b.support.yaw - a.landing.yaw).abs();
            assert!(pivot <= widest, "side {side}: pivot {:.1}°", pivot.to_degrees());
            assert!(b.adapt.bend_rad.abs() <= widest, "side {side}: bend {:.1}°", b.adapt.bend_rad.to_degrees());
        }
    }
}

#[test]
fn a_path_backed_up_facing_one_way_is_not_turned_round() {
    // Out along +X and back along the same line, facing +X all the way: the facing says walk backwards, so the plan
    // is the one the planner makes without the turn-about's wider turns (before that rule it turned round: 0.097 m
    // off the path against 0.075 m).
    let (points, times) =
        ([0.0, 1.0, 2.0, 3.0, 3.3, 3.0, 2.4, 1.8, 1.2], [0.0, 1.0, 2.0, 3.0, 3.7, 4.4, 5.4, 6.4, 7.4]);
    let points: Vec<ControlPoint> = points
        .iter()
        .zip(times)
        .enumerate()
        .map(|(i, (&x, time_s))| ControlPoint { position: Vec2::new(x, if i >= 4 { 0.1 } else { 0.0 }), time_s })
        .collect();
    let facing = vec![Some(0.0); points.len()];
    let path = Path::new("backing up", points)
        .expect("valid")
        .with_constraints(Constraints { facing_rad: facing, ..Constraints::default() })
        .expect("valid");
    let lib = all();
    let plan = BeamFit::new(lib, BeamOptions::default()).fit(&path, "best");
    let without = BeamFit::new(lib, BeamOptions { turn_about_rad: 0.0, ..BeamOptions::default() }).fit(&path, "best");
    let steps =
        |p: &footfall::planning::plan::Plan| p.steps.iter().map(|s| (s.library_step, s.start_s)).collect::<Vec<_>>();
    assert_eq!(steps(&plan), steps(&without));
    assert!(measure(&plan, &path, 0.0).mean_facing_error_deg.is_some_and(|e| e < 20.0));
}

#[test]
fn a_wider_beam_still_steps_on_every_stone() {
    // Partial plans ranked without the miss they already owed (a run of stones broken, paid when the walk passes the
    // stone): 32 of them returned a plan missing a stone, its nearest footprint 0.31 m off (cost 13.3 against 3.3 with
    // 8). Measured now: every stone stepped on at 8, 16, 32 and 40.
    let path = PathFile::builtin("stones").expect("built-in");
    for width in [8, 32] {
        let options = BeamOptions { width, wider: 0, ..BeamOptions::default() };
        let plan = BeamFit::new(all(), options).fit(&path, "best");
        let off = measure(&plan, &path, 0.0).max_stone_error_m.expect("stones measured");
        assert!(off < 0.01, "width {width}: a stone {off} m from the nearest footprint");
    }
}

#[test]
fn of_the_narrow_and_the_wide_search_the_plan_that_scores_better_is_kept() {
    let steps = |plan: &footfall::planning::plan::Plan| plan.steps.iter().map(|s| s.library_step).collect::<Vec<_>>();
    let plans = |name: &str| {
        let path = PathFile::builtin(name).expect("built-in");
        let [both, narrow, wide] = [
            BeamOptions::default(),
            BeamOptions { wider: 0, ..BeamOptions::default() },
            BeamOptions { width: BeamOptions::default().wider, wider: 0, ..BeamOptions::default() },
        ]
        .map(|o| BeamFit::new(all(), o).fit(&path, "best"));
        (path, both, narrow, wide)
    };
    // Measured: the door's stance stood within 0.033 m by the narrow search, 0.162 m off by the wide one, whose plan
    // that stands it was pruned on the way; kept side by side, the narrow one's plan is taken.
    let (door, both, narrow, wide) = plans("door");
    let off = |plan| footfall::planning::metrics::stance_errors(plan, &door).expect("a stance").worst_m();
    assert!(off(&wide) > 0.1, "the wide search alone stands the door's stance {} m off", off(&wide));
    assert_eq!(steps(&both), steps(&narrow));
    assert!(off(&both) < 0.05, "the door's stance {} m off", off(&both));
    // Measured: among the puddles the wide search's plan is 0.029 m off the path, the narrow one's 0.044 m.
    let (puddles, both, narrow, wide) = plans("puddles");
    let error = |plan| measure(plan, &puddles, 0.0).mean_path_error_m;
    assert_eq!(steps(&both), steps(&wide));
    assert!(
        error(&both) + 0.01 < error(&narrow),
        "{} m against the narrow search's {} m",
        error(&both),
        error(&narrow)
    );
}

#[test]
fn every_method_leaves_the_captured_indices_alone() {
    let (mirrored, _) = prepare_library(library("cmu-07"), Method::BEST);
    let captured = library("cmu-07");
    assert_eq!(mirrored.steps.len(), 2 * captured.steps.len());
    assert_eq!(&mirrored.steps[..captured.steps.len()], &captured.steps[..], "mirrored steps come after");
    let path = PathFile::builtin("line").expect("built-in");
    // Greedy plans on the prepared library are still valid for stitching: they index captured steps alike.
    let a = fit(&captured, &path, Method::GREEDY).expect("fits");
    assert!(a.steps.iter().all(|s| s.library_step < captured.steps.len()));
}

/// The bundled captures' steps repeated `copies` times, every copy after the first scaled in space by up to 3 %, as
/// a larger database's near-duplicate steps are.
fn replicated(copies: usize) -> Library {
    let mut out = library("");
    let originals = out.steps.clone();
    for copy in 1..copies {
        let scale = 0.97 + 0.06 * (copy as f32 * 0.618).fract();
        out.steps.extend(originals.iter().map(|s| {
            let mut s = s.clone();
            s.root.iter_mut().for_each(|r| *r *= scale);
            s.swing_start.position *= scale;
            s.swing_end.position *= scale;
            s
        }));
    }
    out
}

#[test]
fn a_library_too_large_to_place_whole_is_planned_through_the_tree_as_well() {
    // 2,015 steps, about a thousand a side: over the four times the tree's budget (8 candidates × 16 places)
    // below which a pool is placed whole. One narrow search keeps the test quick.
    let library = replicated(5);
    let path = PathFile::builtin("spiral").expect("built-in");
    let options = BeamOptions { wider: 0, ..BeamOptions::default() };
    let through_tree = BeamFit::new(&library, options).fit(&path, "beam");
    let every_step = BeamFit::new(&library, BeamOptions { shortlist: 0, ..options }).fit(&path, "beam");
    let [tree, every] = [&through_tree, &every_step].map(|p| measure(p, &path, 0.0));
    // Measured: both 0.055 m mean, 0.126 m at most. Ordering the tree's search by its representatives alone, the
    // near duplicates drew it into one corner of the library: 0.123 m mean, 0.349 m at most.
    assert!(
        tree.mean_path_error_m <= every.mean_path_error_m + 0.005
            && tree.max_path_error_m <= every.max_path_error_m + 0.05,
        "through the tree {} / {} m, every step {} / {} m",
        tree.mean_path_error_m,
        tree.max_path_error_m,
        every.mean_path_error_m,
        every.max_path_error_m
    );
    assert!(tree.coverage > 0.95);
}
