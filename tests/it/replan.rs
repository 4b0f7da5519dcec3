//! Replanning after an edit, as the viewer does on every drag: the steps before the change are kept as they were,
//! the rest planned on from them, and the walk is as good as planning the whole path again.

use std::path::PathBuf;

use footfall::motion::library::Library;
use footfall::planning::metrics::measure;
use footfall::planning::path::{ControlPoint, Path, PathFile};
use footfall::planning::replan::{LOOK_AHEAD_S, first_change_s, replan};
use footfall::planning::{Method, fit};
use glam::Vec2;

fn library() -> &'static Library {
    crate::common::prepared("cmu-07")
}

fn moved(path: &Path, i: usize, by: Vec2) -> Path {
    let mut points: Vec<ControlPoint> = path.points().to_vec();
    points[i].position += by;
    Path::new(path.name(), points).expect("a path").with_constraints(path.constraints().clone()).expect("valid")
}

#[test]
fn a_drag_near_the_end_keeps_the_steps_before_it_and_walks_as_well_as_a_whole_plan() {
    let library = library();
    let before = PathFile::builtin("zigzag").expect("built in");
    let mut previous = fit(library, &before, Method::BEST).expect("plans");
    // Marked, so that a plan made afresh (which would rebuild the same steps) cannot pass for one that kept them.
    for step in &mut previous.steps {
        step.source_file = PathBuf::from("kept");
    }
    let last = before.points().len() - 2;
    let after = moved(&before, last, Vec2::new(0.0, 0.3));
    let change_s = first_change_s(&before, &after).expect("the path changed");
    let replanned = replan(library, &after, Method::BEST, &previous, &before).expect("replans");
    let plan = &replanned.plan;
    let kept = plan.steps.iter().take_while(|s| s.source_file.as_os_str() == "kept").count();
    assert_eq!(kept, replanned.kept, "the steps said to be kept are the earlier plan's");
    assert!(
        kept > previous.steps.len() / 2,
        "kept {kept} of {} steps before a change at {change_s} s",
        previous.steps.len()
    );
    assert!(plan.steps[kept - 1].end_s() <= change_s - LOOK_AHEAD_S + 1e-4, "a kept step runs into the change");
    assert!(plan.steps[kept..].iter().all(|s| s.source_file.as_os_str() != "kept"), "the rest is planned afresh");
    // Where the kept steps end, the walk goes on without a gap: support on the last landing, time running on.
    let (a, b) = (&plan.steps[kept - 1], &plan.steps[kept]);
    assert!(b.support.position.distance(a.landing.position) < 1e-4 && (b.start_s - a.end_s()).abs() < 1e-4);
    assert_eq!(b.swing, a.swing.other(), "feet alternate across the seam");
    let resumed = measure(plan, &after, 0.0);
    let whole = measure(&fit(library, &after, Method::BEST).expect("plans"), &after, 0.0);
    assert!(resumed.coverage > 0.95, "the replanned walk reaches the end: {}", resumed.coverage);
    assert!(
        resumed.mean_path_error_m <= whole.mean_path_error_m + 0.005,
        "replanned {} m against {} m planned whole",
        resumed.mean_path_error_m,
        whole.mean_path_error_m
    );
}

#[test]
fn an_unchanged_path_keeps_the_plan_and_one_changed_at_its_start_is_planned_whole() {
    let library = library();
    let before = PathFile::builtin("line").expect("built in");
    let previous = fit(library, &before, Method::BEST).expect("plans");
    let same = replan(library, &before, Method::BEST, &previous, &before).expect("replans");
    assert_eq!(same.kept, previous.steps.len());
    let after = moved(&before, 1, Vec2::new(0.0, 0.3));
    let again = replan(library, &after, Method::BEST, &previous, &before).expect("replans");
    assert_eq!(again.kept, 0, "nothing before a change at {:?} s", first_change_s(&before, &after));
    let whole = fit(library, &after, Method::BEST).expect("plans");
    assert_eq!(again.plan.steps.len(), whole.steps.len());
    assert!(again.plan.steps.iter().zip(&whole.steps).all(|(a, b)| a.library_step == b.library_step));
}

/// What a planner handed to `early` and what it returned, with `cancel_in_first` setting the cancel flag from the
/// first plan's callback (as the viewer does when a newer edit comes while the planner refines).
fn planned_early(
    planner: &dyn footfall::planning::Planner,
    path: &Path,
    kept: &[footfall::planning::plan::PlannedStep],
    cancel_in_first: bool,
) -> (Vec<footfall::planning::plan::Plan>, footfall::planning::plan::Plan) {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicBool, Ordering};
    let (firsts, cancelled) = (Mutex::new(Vec::new()), AtomicBool::new(false));
    let first = |plan: &footfall::planning::plan::Plan| {
        firsts.lock().expect("not poisoned").push(plan.clone());
        if cancel_in_first {
            cancelled.store(true, Ordering::Relaxed);
        }
    };
    let early = footfall::planning::Early { first: &first, cancelled: &cancelled };
    let plan = planner.plan_after_early(path, kept, &early).expect("plans");
    (firsts.into_inner().expect("not poisoned"), plan)
}

#[test]
fn the_first_plan_is_the_narrow_searchs_and_the_final_one_the_planners_own_unless_cancelled() {
    use footfall::planning::{BeamFit, BeamOptions, Planner};
    let library = library();
    let path = PathFile::builtin("zigzag").expect("built in");
    let planner = BeamFit::new(library, BeamOptions::default()).named("best");
    let narrow = BeamFit::new(library, BeamOptions { wider: 0, ..BeamOptions::default() }).named("best");
    let (narrow_plan, whole) = (narrow.plan(&path).expect("plans"), planner.plan(&path).expect("plans"));
    assert_ne!(narrow_plan, whole, "on this path the wide search finds another plan, so the two can be told apart");
    let (firsts, plan) = planned_early(&planner, &path, &[], false);
    assert_eq!(firsts, std::slice::from_ref(&narrow_plan), "one first plan: the narrow search's");
    assert_eq!(plan, whole, "the final plan is the one planning without a first plan gives");
    // Cancelled once the first plan is out, the wide search gives up and the first plan is the answer.
    let (firsts, plan) = planned_early(&planner, &path, &[], true);
    assert_eq!((firsts.len(), &plan), (1, &narrow_plan));
    // Planning on from kept steps, the first plan starts with them too.
    let kept = &whole.steps[..whole.steps.len() / 2];
    let (firsts, plan) = planned_early(&planner, &path, kept, false);
    assert_eq!(plan, planner.plan_after(&path, kept).expect("plans"));
    assert!(firsts.len() == 1 && firsts[0].steps.starts_with(kept), "the first plan keeps the kept steps");
    // With a few seconds left to plan, a first plan would only delay the final one: none is handed on.
    let kept = &whole.steps[..whole.steps.len() - 4];
    let (firsts, plan) = planned_early(&planner, &path, kept, false);
    assert!(firsts.is_empty(), "a first plan with {} s left", path.end_s() - kept[kept.len() - 1].end_s());
    assert_eq!(plan, planner.plan_after(&path, kept).expect("plans"));
    // A planner with nothing faster to offer never calls it.
    let greedy = (Method::GREEDY.spec().build)(library);
    let (firsts, plan) = planned_early(&*greedy, &path, &[], true);
    assert!(firsts.is_empty());
    assert_eq!(plan, fit(library, &path, Method::GREEDY).expect("plans"));
}

#[test]
fn a_walk_restitched_after_an_edit_poses_only_what_changed_and_is_bit_for_bit_the_whole_stitch() {
    use footfall::planning::plan::Plan;
    use footfall::walk::Walk;
    use footfall::walk::character::Character;
    use footfall::walk::retarget::character_map;
    use footfall::walk::stitch::{StitchOptions, stitch, stitch_reusing};
    let library = library();
    let before = PathFile::builtin("zigzag").expect("built in");
    let previous = fit(library, &before, Method::BEST).expect("plans");
    let after = moved(&before, before.points().len() - 2, Vec2::new(0.0, 0.3));
    let plan = replan(library, &after, Method::BEST, &previous, &before).expect("replans").plan;
    // The first half of the earlier plan: every frame is one of the earlier walk's, its last step's too (a frame's
    // pose is its step's at its time, whatever follows).
    let cut = Plan { steps: previous.steps[..previous.steps.len() / 2].to_vec(), ..previous.clone() };
    let bits = |w: &Walk| -> Vec<u32> {
        let values =
            w.poses.iter().flatten().flat_map(|t| {
                t.translation.to_array().into_iter().chain(t.rotation.to_array()).chain(t.scale.to_array())
            });
        values.map(f32::to_bits).collect()
    };
    for rig in ["CesiumMan.glb", "RiggedFigure/RiggedFigure.gltf"] {
        let character = Character::load(&crate::common::root().join("assets/characters").join(rig)).expect("loads");
        let map = character_map(&character, None).expect("maps");
        let options = StitchOptions::default();
        let (_, posed) = stitch_reusing(library, &previous, &character, &map, &options, None).expect("stitches");
        assert_eq!(posed.reused(), 0);
        for (what, plan) in [("replanned", &plan), ("cut short", &cut)] {
            let (walk, reused) =
                stitch_reusing(library, plan, &character, &map, &options, Some(&posed)).expect("stitches");
            let whole = stitch(library, plan, &character, &map, &options).expect("stitches");
            assert!(bits(&walk) == bits(&whole), "{rig}, {what}: the walk differs from the whole stitch");
            assert_eq!((&walk.seams, &walk.planted), (&whole.seams, &whole.planted), "{rig}, {what}");
            // The frames of the kept steps were taken, the rest posed.
            let (frames, taken) = (whole.poses.len(), reused.reused());
            let expected = if what == "cut short" { taken == frames } else { taken > frames / 3 && taken < frames };
            assert!(expected, "{rig}, {what}: {taken} of {frames} taken");
        }
        // At another frame rate every frame falls at another time: none is taken.
        let other = StitchOptions { fps: 30.0, ..options };
        let (_, again) = stitch_reusing(library, &plan, &character, &map, &other, Some(&posed)).expect("stitches");
        assert_eq!(again.reused(), 0, "{rig}");
    }
}
