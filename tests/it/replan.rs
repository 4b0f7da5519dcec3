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
