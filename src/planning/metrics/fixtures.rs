//! Paths and plans built by hand for the metrics' tests, simple enough that every right answer can be worked out on
//! paper: a straight path at 1 m/s and walks of [`PlannedStep::along_x`] steps whose root goes where a test says.

use glam::Vec2;

use crate::motion::feet::Side;
use crate::motion::library::Library;
use crate::motion::steps::Step;
use crate::planning::path::{Constraints, Path};
use crate::planning::plan::{Plan, PlannedStep};

/// Along +X at 1 m/s for `seconds` s: at (t, 0) at time t, its tangent yaw 0 throughout.
pub(super) fn line(seconds: usize) -> Path {
    let points: Vec<Vec2> = (0..=seconds).map(|i| Vec2::new(i as f32, 0.0)).collect();
    Path::one_second_apart("line", &points).expect("a valid path")
}

/// [`line`] asking `constraints` of the walk.
pub(super) fn line_asking(seconds: usize, constraints: Constraints) -> Path {
    line(seconds).with_constraints(constraints).expect("valid constraints")
}

/// `steps` half-second steps of [`PlannedStep::along_x`] from 0 s, the right foot swinging first: footprints at
/// x = 0, 0.5, 1, … on z = 0 (left, right, left, …), the one at x landing at x − 0.1 s. The root at each frame's time
/// t is `root(t)`: (position, heading).
pub(super) fn walk(steps: usize, root: impl Fn(f32) -> (Vec2, f32)) -> Plan {
    let steps = (0..steps)
        .map(|k| {
            let s = PlannedStep::along_x(k, if k % 2 == 0 { Side::Right } else { Side::Left });
            let frames: Vec<(Vec2, f32)> =
                (0..s.root.len()).map(|j| root(s.start_s + j as f32 * s.frame_time_s)).collect();
            PlannedStep {
                root: frames.iter().map(|f| f.0).collect(),
                root_heading: frames.iter().map(|f| f.1).collect(),
                ..s
            }
        })
        .collect();
    Plan { method: "by hand".into(), path: "line".into(), steps, settle: None }
}

/// A walk that keeps to [`line`] exactly, facing along it.
pub(super) fn on_the_line(steps: usize) -> Plan {
    walk(steps, |t| (Vec2::new(t, 0.0), 0.0))
}

/// A library of `steps`, for the warnings that say what its steps reach.
pub(super) fn library(steps: Vec<Step>) -> Library {
    Library { sources: Vec::new(), steps }
}

/// A forward step of the left foot landing `length_m` ahead in `duration_s` (two frames), its pelvis moving as far.
pub(super) fn forward(length_m: f32, duration_s: f32) -> Step {
    Step::synthetic(Side::Left, vec![Vec2::ZERO, Vec2::new(length_m, 0.0)], duration_s / 2.0, Vec2::new(length_m, 0.0))
}
