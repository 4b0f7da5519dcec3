//! Replanning after an edit: a drag moves a control point, which changes the path only over a few seconds about it;
//! the steps that end well before the change are kept and the planner resumes from the last of them.
//!
//! How far before the change a kept step must end ([`LOOK_AHEAD_S`]) is the look-ahead the beam search uses: its
//! choice of a step is final only once the steps after it are chosen, about a second later, so a step that ends
//! more than that before the change was chosen without seeing the changed part (nearly always: the search's
//! surviving plans may share their ancestor later than that, see `tests/it/replan.rs` for the measured
//! difference from planning the whole path again).

use crate::motion::library::Library;
use crate::planning::path::Path;
use crate::planning::plan::Plan;
use crate::planning::planner::{Early, Method, PlanError, Planner, check_library};

/// How long before the first change of the path the kept steps must end, s: a step and a half.
pub const LOOK_AHEAD_S: f32 = 1.0;

/// Rate at which two paths are compared to find where they part, Hz: a control point moves a second of path at
/// least, so a change is never missed between samples.
const COMPARE_HZ: f32 = 20.0;

/// Two paths are the same where they are within this of each other, m: far below what a drag moves.
const SAME_M: f32 = 1e-4;

/// The first time at which `after` differs from `before` (its shape or its timing), s, or `None` if they are the
/// same. Paths that ask different things (stones, stances, keep-out regions, facings) or start at different times
/// differ from their start.
pub fn first_change_s(before: &Path, after: &Path) -> Option<f32> {
    let start_s = after.start_s();
    if before.start_s() != start_s || before.constraints() != after.constraints() {
        return Some(start_s);
    }
    let end_s = before.end_s().min(after.end_s());
    let samples = ((end_s - start_s) * COMPARE_HZ).ceil() as usize;
    let parted = (0..=samples)
        .map(|k| (start_s + k as f32 / COMPARE_HZ).min(end_s))
        .find(|&t| before.at(t).position.distance(after.at(t).position) > SAME_M);
    match parted {
        // Between samples the paths may already part up to a sample earlier.
        Some(t) => Some((t - 1.0 / COMPARE_HZ).max(start_s)),
        None if before.end_s() != after.end_s() => Some(end_s),
        None => None,
    }
}

/// A plan made by resuming an earlier one.
#[derive(Clone, Debug)]
pub struct Replanned {
    /// The whole plan.
    pub plan: Plan,
    /// How many of its first steps are the earlier plan's, kept as they were.
    pub kept: usize,
}

/// How many of `previous`'s first steps may be kept on a path that first differs at `change_s`: those that end
/// [`LOOK_AHEAD_S`] before it.
pub fn keepable(previous: &Plan, change_s: f32) -> usize {
    previous.steps.iter().take_while(|s| s.end_s() <= change_s - LOOK_AHEAD_S).count()
}

/// Plans `path` with `method`, keeping what it can of `previous`, planned with the same library and method on
/// `before`: the steps that end [`LOOK_AHEAD_S`] before the first change, the rest planned on from the last of them.
/// Planners that cannot resume, and paths with stones or a goal stance (whose targets the kept steps have taken
/// their part of), are planned whole.
pub fn replan(
    library: &Library,
    path: &Path,
    method: Method,
    previous: &Plan,
    before: &Path,
) -> Result<Replanned, PlanError> {
    check_library(library)?;
    replan_with(&*(method.spec().build)(library), path, method, previous, before)
}

/// As [`replan`], with a planner already made over the library (one [`crate::planning::PlannerCache`] kept).
pub fn replan_with(
    planner: &dyn Planner,
    path: &Path,
    method: Method,
    previous: &Plan,
    before: &Path,
) -> Result<Replanned, PlanError> {
    replan_early(planner, path, method, previous, before, None)
}

/// As [`replan_with`], handing `early` a first plan before the final one where the planner finds one sooner
/// ([`Planner::plan_after_early`]); a path unchanged since `before` gives the earlier plan at once, without it.
pub fn replan_early(
    planner: &dyn Planner,
    path: &Path,
    method: Method,
    previous: &Plan,
    before: &Path,
    early: Option<&Early>,
) -> Result<Replanned, PlanError> {
    let asks_targets = !path.constraints().stones.is_empty() || path.constraints().stance.is_some();
    let kept = match first_change_s(before, path) {
        _ if asks_targets || previous.method != method.name() => 0,
        None => return Ok(Replanned { plan: previous.clone(), kept: previous.steps.len() }),
        Some(change_s) => keepable(previous, change_s),
    };
    let plan = match early {
        Some(early) => planner.plan_after_early(path, &previous.steps[..kept], early)?,
        None => planner.plan_after(path, &previous.steps[..kept])?,
    };
    // What was kept, counted rather than assumed: a planner that cannot resume plans the whole path, which may or
    // may not begin with the same steps.
    let kept = plan.steps.iter().zip(&previous.steps[..kept]).take_while(|(a, b)| a == b).count();
    Ok(Replanned { plan, kept })
}

#[cfg(test)]
mod tests {
    use glam::Vec2;

    use super::*;
    use crate::planning::path::{Constraints, ControlPoint, Region};

    fn path(moved: Option<(usize, Vec2)>) -> Path {
        let mut points: Vec<ControlPoint> = (0..=10)
            .map(|i| ControlPoint { position: Vec2::new(i as f32, 0.3 * (i as f32).sin()), time_s: i as f32 })
            .collect();
        if let Some((i, by)) = moved {
            points[i].position += by;
        }
        Path::new("p", points).expect("a path")
    }

    #[test]
    fn a_moved_point_changes_the_path_only_a_few_seconds_before_it() {
        assert_eq!(first_change_s(&path(None), &path(None)), None);
        for i in [2, 5, 9] {
            let change = first_change_s(&path(None), &path(Some((i, Vec2::new(0.0, 0.2))))).expect("changed");
            // Catmull-Rom segments reach two points either side, the timing along them one more.
            assert!(change < i as f32 && change >= (i as f32 - 3.0).max(0.0), "point {i}: from {change} s");
        }
        // Moving the last point changes the path only in its last seconds.
        let last = first_change_s(&path(None), &path(Some((10, Vec2::new(0.0, 0.2))))).expect("changed");
        assert!(last >= 7.0, "from {last} s");
    }

    #[test]
    fn a_path_that_asks_something_else_or_ends_elsewhere_changes_from_where_that_shows() {
        let keep_out = Constraints {
            keep_out: vec![Region::Circle { centre: Vec2::new(5.0, 2.0), radius_m: 0.3 }],
            ..Constraints::default()
        };
        let fenced = path(None).with_constraints(keep_out).expect("valid");
        assert_eq!(first_change_s(&path(None), &fenced), Some(0.0));
        // A path cut short is the same until a few seconds before its new end, where its last segment loses the
        // neighbour that shaped it.
        let points = path(None).points()[..9].to_vec();
        let short = Path::new("p", points).expect("a path");
        let change = first_change_s(&path(None), &short).expect("shorter");
        assert!((5.0..8.0).contains(&change), "from {change} s");
    }
}
