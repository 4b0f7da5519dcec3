//! Each warning, on a straight path at 1 m/s (`line`: at (t, 0) at time t) and walks built by hand: earned where its
//! cause is there, not where it is not, and with the cause that is there.

use std::f32::consts::FRAC_PI_2;

use glam::Vec2;

use super::*;
use crate::motion::steps::Step;
use crate::planning::metrics::fixtures::{forward, library, line, line_asking, on_the_line, walk};
use crate::planning::path::{Constraints, Stone};
use crate::planning::plan::WorldFootprint;

/// A library whose one step walks at 2 m/s going straight: faster than any path here, turning slower than any turn.
fn brisk() -> Library {
    library(vec![forward(1.0, 0.5)])
}

/// Six steps on [`line`], `d` m to its side from 1 to 1.9 s.
fn off_from_1_to_1_9_s(d: f32) -> Plan {
    walk(6, move |t| (Vec2::new(t, if t > 0.95 && t < 1.95 { d } else { 0.0 }), 0.0))
}

fn lags(warnings: &[Warning]) -> Vec<&Warning> {
    warnings.iter().filter(|w| matches!(w, Warning::Lag { .. })).collect()
}

#[test]
fn a_walk_further_than_the_limit_from_its_path_lags_and_one_nearer_does_not() {
    let far = lag_warnings(&off_from_1_to_1_9_s(LAG_WARNING_M + 0.05), &line(3), &brisk());
    assert!(
        matches!(lags(&far)[..], [Warning::Lag { from_s, to_s, cause: LagCause::Drifted { .. }, .. }]
            if (from_s - 1.0).abs() < 1e-3 && (to_s - 1.9).abs() < 1e-3),
        "{far:?}"
    );
    assert_eq!(lag_warnings(&off_from_1_to_1_9_s(LAG_WARNING_M - 0.05), &line(3), &brisk()), Vec::new());
}

#[test]
fn a_lag_on_a_path_faster_than_the_library_blames_its_speed() {
    // Steps of 0.25 m in half a second walk at 0.5 m/s; the path goes at 1 m/s.
    let slow = library(vec![forward(0.25, 0.5)]);
    let w = lag_warnings(&off_from_1_to_1_9_s(0.6), &line(3), &slow);
    assert!(
        matches!(lags(&w)[..], [Warning::Lag { cause: LagCause::TooFast { path_mps, library_mps, running: false }, .. }]
            if (path_mps - 1.0).abs() < 1e-3 && (library_mps - 0.5).abs() < 1e-3),
        "{w:?}"
    );
}

#[test]
fn a_lag_round_a_corner_sharper_than_the_library_turns_blames_the_turn() {
    // Along +X, then round to +Z: a walk standing at the start falls 0.5 m behind half a second in and stays behind
    // through the corner, which the brisk library, never turning, cannot take.
    let corner = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (1.0, 2.0)].map(|(x, z)| Vec2::new(x, z));
    let path = Path::one_second_apart("corner", &corner).expect("a valid path");
    let w = lag_warnings(&walk(6, |_| (Vec2::ZERO, 0.0)), &path, &brisk());
    assert!(matches!(lags(&w)[..], [Warning::Lag { cause: LagCause::TooSharp { .. }, .. }]), "{w:?}");
}

/// [`line`] with a disc of keep-out ground of 5 cm about (1, `z`): on the path and under the footprint at (1, 0),
/// landed at 0.9 s, for `z` = 0.
fn keep_out_at(z: f32) -> Path {
    let disc = Region::Circle { centre: Vec2::new(1.0, z), radius_m: 0.05 };
    line_asking(3, Constraints { keep_out: vec![disc], ..Constraints::default() })
}

#[test]
fn a_lag_where_the_path_crosses_keep_out_ground_blames_the_region() {
    let w = lag_warnings(&off_from_1_to_1_9_s(0.6), &keep_out_at(0.0), &brisk());
    assert!(matches!(lags(&w)[..], [Warning::Lag { cause: LagCause::KeepOut { index: 0, .. }, .. }]), "{w:?}");
    // Off the path, the same region holds nothing up.
    let w = lag_warnings(&off_from_1_to_1_9_s(0.6), &keep_out_at(0.5), &brisk());
    assert!(matches!(lags(&w)[..], [Warning::Lag { cause: LagCause::Drifted { .. }, .. }]), "{w:?}");
}

#[test]
fn a_footprint_on_keep_out_ground_warns_and_one_beside_it_does_not() {
    let w = constraint_warnings(&on_the_line(6), &keep_out_at(0.0), &brisk());
    assert!(
        matches!(&w[..], [Warning::KeepOut { index: 0, times_s, crossing: Some(_), .. }]
            if times_s.len() == 1 && (times_s[0] - 0.9).abs() < 1e-4),
        "{w:?}"
    );
    assert_eq!(constraint_warnings(&on_the_line(6), &keep_out_at(0.3), &brisk()), Vec::new());
}

/// [`line`] with stones at `(x, z)`, for either foot.
fn stones(at: &[(f32, f32)]) -> Path {
    let stones = at.iter().map(|&(x, z)| Stone { position: Vec2::new(x, z), side: None, facing_rad: None }).collect();
    line_asking(3, Constraints { stones, ..Constraints::default() })
}

fn stone_causes(plan: &Plan, path: &Path, library: &Library) -> Vec<(usize, StoneCause)> {
    let w = constraint_warnings(plan, path, library);
    w.iter()
        .filter_map(|w| if let Warning::Stone { index, cause, .. } = w { Some((*index, *cause)) } else { None })
        .collect()
}

#[test]
fn a_stone_missed_by_more_than_the_limit_warns_with_its_cause() {
    // Footprints at x = 0, 0.5, 1, …, 3 on z = 0: a stone 4 cm beside one is met, one 10 cm beside one is not.
    let plan = on_the_line(6);
    assert_eq!(stone_causes(&plan, &stones(&[(1.0, 0.04)]), &brisk()), Vec::new());
    assert!(matches!(stone_causes(&plan, &stones(&[(1.0, 0.1)]), &brisk())[..], [(0, StoneCause::NotAdapted)]));
    // The brisk library's one step is 1 m: stretched, at most 1.2 m; shrunk, at least 0.8 m. The second stone is
    // √(0.5² + 0.1²) m from the first, the third 1.5 m from the second.
    let causes = stone_causes(&plan, &stones(&[(0.5, 0.0), (1.0, 0.1), (2.5, 0.1)]), &brisk());
    assert!(
        matches!(causes[..], [(1, StoneCause::TooNear { gap_m, .. }), (2, StoneCause::TooFar { .. })]
            if (gap_m - 0.26f32.sqrt()).abs() < 1e-4),
        "{causes:?}"
    );
    let causes = stone_causes(&Plan::default(), &stones(&[(1.0, 0.0)]), &brisk());
    assert!(matches!(causes[..], [(0, StoneCause::NoFootprint(None))]), "{causes:?}");
}

#[test]
fn a_foot_off_its_goal_stance_warns_and_feet_on_it_do_not() {
    // Six steps end with the right foot at (2.5, 0) and the left at (3, 0), facing the stance's way.
    let goal = |right_z: f32| {
        let stance = Stance { left: Vec2::new(3.0, 0.0), right: Vec2::new(2.5, right_z), facing_rad: 0.0 };
        line_asking(3, Constraints { stance: Some(stance), ..Constraints::default() })
    };
    assert_eq!(constraint_warnings(&on_the_line(6), &goal(0.0), &brisk()), Vec::new());
    let w = constraint_warnings(&on_the_line(6), &goal(0.08), &brisk());
    assert!(
        matches!(
            &w[..],
            [Warning::GoalStance { side: Side::Right, cause: GoalCause::Width { fitting: 0, resting: 0, .. }, .. }]
        ),
        "{w:?}"
    );
    // Two steps end at 1 s of the path's 3: early, and with the feet far from the stance, unsquared.
    let w = constraint_warnings(&on_the_line(2), &goal(0.0), &brisk());
    let early = |side| {
        w.iter().any(|w| matches!(w, Warning::GoalStance { side: s, cause: GoalCause::EndsEarly, .. } if *s == side))
    };
    assert!(early(Side::Left) && early(Side::Right), "{w:?}");
    assert!(w.iter().any(|w| matches!(w, Warning::NoSquareUp { .. })), "{w:?}");
}

#[test]
fn a_first_step_away_from_the_start_stance_warns_and_says_whose_fault() {
    let start = |left: Vec2| {
        let stance = Stance { left, right: Vec2::new(0.0, 0.2), facing_rad: 0.0 };
        line_asking(3, Constraints { start: Some(stance), ..Constraints::default() })
    };
    // The first step stands on the left foot at (0, 0).
    let mut plan = on_the_line(6);
    assert_eq!(constraint_warnings(&plan, &start(Vec2::new(0.0, -0.04)), &brisk()), Vec::new());
    let w = constraint_warnings(&plan, &start(Vec2::new(0.0, -0.1)), &brisk());
    assert!(
        matches!(&w[..], [Warning::StartStance { side: Side::Left, cause: StartCause::Planner(name), .. }] if name == "by hand"),
        "{w:?}"
    );
    // On its stance foot, but lifting the other from 0.2 m away from its own: no start step fits.
    plan.steps[0].lifted =
        Some(WorldFootprint { side: Side::Right, position: Vec2::new(0.0, 0.4), yaw: 0.0, time_s: 0.0 });
    let w = constraint_warnings(&plan, &start(Vec2::new(0.0, 0.0)), &brisk());
    assert!(
        matches!(&w[..], [Warning::StartStance { side: Side::Right, cause: StartCause::NoStartStep, .. }]),
        "{w:?}"
    );
}

/// [`line`] asking the body to face `facing_deg` at its last point only (or everywhere).
fn facing(facing_deg: f32, everywhere: bool) -> Path {
    let f = Some(facing_deg.to_radians());
    let facing_rad = if everywhere { vec![f; 4] } else { vec![None, None, None, f] };
    line_asking(3, Constraints { facing_rad, ..Constraints::default() })
}

fn facings(w: &[Warning]) -> Vec<&Warning> {
    w.iter().filter(|w| matches!(w, Warning::EndFacing { .. } | Warning::MeanFacing { .. })).collect()
}

#[test]
fn ending_further_than_the_limit_from_the_facing_asked_warns() {
    let w = constraint_warnings(&on_the_line(6), &facing(FACING_WARNING_DEG + 5.0, false), &brisk());
    assert!(matches!(facings(&w)[..], [Warning::EndFacing { off_deg }] if (off_deg - 15.0).abs() < 0.01), "{w:?}");
    let w = constraint_warnings(&on_the_line(6), &facing(FACING_WARNING_DEG - 5.0, false), &brisk());
    assert_eq!(facings(&w), Vec::<&Warning>::new());
}

/// A library whose one step walks towards the body's right (the step frame's +Z, yaw −π/2), facing +X.
fn sidestepping() -> Library {
    library(vec![Step::synthetic(Side::Right, vec![Vec2::ZERO, Vec2::new(0.0, 0.5)], 0.25, Vec2::new(0.0, 0.5))])
}

#[test]
fn facing_away_from_the_way_asked_on_average_warns_and_says_whether_any_step_walks_so() {
    // Asked to face −Z (yaw π/2) along +X, the body walks to its right; facing +X it is 90° off throughout.
    let path = facing(90.0, true);
    let mean = |library: &Library| {
        let w = constraint_warnings(&on_the_line(6), &path, library);
        w.into_iter().find(|w| matches!(w, Warning::MeanFacing { .. }))
    };
    assert!(
        matches!(mean(&brisk()), Some(Warning::MeanFacing { mean_deg, cause: FacingCause::NoStepWalksSo { asked_rad, .. } })
            if (mean_deg - 90.0).abs() < 0.01 && (asked_rad + FRAC_PI_2).abs() < 1e-3),
        "{:?}",
        mean(&brisk())
    );
    assert!(matches!(mean(&sidestepping()), Some(Warning::MeanFacing { cause: FacingCause::NotKept { .. }, .. })));
    // Facing as asked, nothing to say.
    let w = constraint_warnings(&walk(6, |t| (Vec2::new(t, 0.0), FRAC_PI_2)), &path, &brisk());
    assert_eq!(facings(&w), Vec::<&Warning>::new());
}

#[test]
fn a_path_that_asks_nothing_gets_no_constraint_warnings_even_from_a_poor_walk() {
    let poor = walk(6, |_| (Vec2::ZERO, 1.0));
    assert_eq!(constraint_warnings(&poor, &line(3), &brisk()), Vec::new());
}
