//! Each score on a straight path at 1 m/s (`line`: at (t, 0) at time t) and walks built by hand, whose right
//! answers are worked out in the comments.

use std::f32::consts::FRAC_PI_2;

use glam::Vec2;

use super::*;
use crate::planning::metrics::fixtures::{forward, library, line, line_asking, on_the_line, walk};
use crate::planning::path::{Constraints, Region, Stance, Stone};

/// Within a millimetre (or a thousandth of a degree): the path's curve is tabulated, not exact.
fn near(a: f32, b: f32) -> bool {
    (a - b).abs() < 1e-3
}

#[test]
fn a_walk_beside_the_path_is_off_it_by_that_much_on_average_and_at_worst() {
    // Six steps of five frames, 0 to 2.9 s, each 0.3 m to the side of (t, 0); the last, (2.9, 0.3), is
    // √(0.1² + 0.3²) from the path's end (3, 0).
    let m = measure(&walk(6, |t| (Vec2::new(t, 0.3), 0.0)), &line(3), 7.0);
    assert!(near(m.mean_path_error_m, 0.3) && near(m.max_path_error_m, 0.3), "{m:?}");
    assert!(near(m.final_error_m, 0.1f32.hypot(0.3)), "{}", m.final_error_m);
    assert!(near(m.mean_heading_error_deg, 0.0), "{}", m.mean_heading_error_deg);
    assert_eq!((m.method.as_str(), m.steps, m.runtime_ms), ("by hand", 6, 7.0));
}

#[test]
fn the_mean_is_over_every_frame_and_the_max_is_the_worst() {
    // Fifteen frames on the path (0 to 1.4 s), fifteen 0.4 m off it (1.5 to 2.9 s): 0.2 m on average.
    let m = measure(&walk(6, |t| (Vec2::new(t, if t < 1.45 { 0.0 } else { 0.4 }), 0.0)), &line(3), 0.0);
    assert!(near(m.mean_path_error_m, 0.2), "{}", m.mean_path_error_m);
    assert!(near(m.max_path_error_m, 0.4), "{}", m.max_path_error_m);
}

#[test]
fn the_final_error_is_the_last_root_s_distance_to_the_path_s_end() {
    // Four steps on the path end at (1.9, 0) at 1.9 s: on the path then, 1.1 m short of its end at (3, 0), having
    // walked 1.9 of its 3 m in 2 of its 3 s.
    let m = measure(&on_the_line(4), &line(3), 0.0);
    assert!(near(m.max_path_error_m, 0.0), "{}", m.max_path_error_m);
    assert!(near(m.final_error_m, 1.1), "{}", m.final_error_m);
    assert!((m.reached_fraction - 1.9 / 3.0).abs() < 0.01, "{}", m.reached_fraction);
    assert!(near(m.coverage, 2.0 / 3.0), "{}", m.coverage);
}

#[test]
fn the_heading_error_is_the_mean_of_how_far_each_frame_turns_either_way() {
    // The body turned 20° to one side on even frames and to the other on odd ones: 20° off the tangent (yaw 0) on
    // every frame, though the turns cancel on average.
    let turned = |t: f32| if (t * 10.0).round() as i32 % 2 == 0 { 20f32 } else { -20.0 }.to_radians();
    let m = measure(&walk(6, |t| (Vec2::new(t, 0.0), turned(t))), &line(3), 0.0);
    assert!(near(m.mean_heading_error_deg, 20.0), "{}", m.mean_heading_error_deg);
    assert_eq!((m.mean_facing_error_deg, m.final_facing_error_deg), (None, None), "the path asks no facing");
}

#[test]
fn a_facing_asked_replaces_the_tangent_and_is_scored_itself() {
    // Every point asks the body to face −Z (yaw π/2) while the path runs along +X.
    let sideways = Constraints { facing_rad: vec![Some(FRAC_PI_2); 4], ..Constraints::default() };
    let path = line_asking(3, sideways);
    let m = measure(&on_the_line(6), &path, 0.0);
    assert!(near(m.mean_heading_error_deg, 90.0), "{}", m.mean_heading_error_deg);
    assert!(m.mean_facing_error_deg.is_some_and(|e| near(e, 90.0)), "{:?}", m.mean_facing_error_deg);
    assert!(m.final_facing_error_deg.is_some_and(|e| near(e, 90.0)), "{:?}", m.final_facing_error_deg);
    // Facing as asked, the errors are measured and zero.
    let m = measure(&walk(6, |t| (Vec2::new(t, 0.0), FRAC_PI_2)), &path, 0.0);
    assert!(near(m.mean_heading_error_deg, 0.0), "{}", m.mean_heading_error_deg);
    assert_eq!(m.mean_facing_error_deg.map(|e| near(e, 0.0)), Some(true), "{:?}", m.mean_facing_error_deg);
    assert_eq!(m.final_facing_error_deg.map(|e| near(e, 0.0)), Some(true), "{:?}", m.final_facing_error_deg);
}

#[test]
fn a_seam_jump_is_from_one_step_s_last_root_to_the_next_one_s_first() {
    // Three steps on the path (x = 0–0.4, 0.5–0.9, 1–1.4), the third moved 0.4 m on (1.4–1.8): the root jumps
    // 0.1 m (a frame's walk) into the second step and 0.5 m into the third.
    let mut plan = on_the_line(3);
    plan.steps[2].root.iter_mut().for_each(|r| r.x += 0.4);
    let m = measure(&plan, &line(3), 0.0);
    assert!(near(m.mean_seam_jump_m, 0.3) && near(m.max_seam_jump_m, 0.5), "{m:?}");
}

#[test]
fn what_the_path_does_not_ask_is_not_scored_and_what_cannot_be_measured_is_not_zero() {
    let m = measure(&on_the_line(6), &line(3), 0.0);
    assert_eq!(m.keep_out_violations, None);
    assert_eq!(m.max_stone_error_m, None);
    assert_eq!((m.start_stance_error_m, m.final_stance_error_m), (None, None));
    assert_eq!((m.final_facing_error_deg, m.mean_facing_error_deg), (None, None));
    // No steps: no root to measure, so no error at all rather than a perfect one.
    let m = measure(&Plan::default(), &line(3), 0.0);
    assert!(m.mean_path_error_m.is_nan() && m.max_path_error_m.is_nan() && m.final_error_m.is_nan(), "{m:?}");
    assert!(m.mean_heading_error_deg.is_nan() && m.mean_seam_jump_m.is_nan() && m.max_seam_jump_m.is_nan(), "{m:?}");
    assert_eq!((m.steps, m.reached_fraction, m.coverage), (0, 0.0, 0.0));
    // One step: its heading is measured, but there is no seam to jump.
    let m = measure(&on_the_line(1), &line(3), 0.0);
    assert!(near(m.mean_heading_error_deg, 0.0), "{m:?}");
    assert!(m.mean_seam_jump_m.is_nan() && m.max_seam_jump_m.is_nan(), "{m:?}");
}

/// Keep-out ground off the path's side, and on it round the footprint at (1, 0): a disc of 5 cm about its ankle, in
/// an outline 6.5 cm either side of it, 11.5 cm deep; the footprints either side (0.5 and 1.5) stay clear of it.
fn keep_out(on_the_path: bool) -> Path {
    let centre = Vec2::new(1.0, if on_the_path { 0.0 } else { 0.3 });
    line_asking(3, Constraints { keep_out: vec![Region::Circle { centre, radius_m: 0.05 }], ..Constraints::default() })
}

#[test]
fn a_footprint_on_keep_out_ground_is_a_violation_and_one_beside_it_is_not() {
    let plan = on_the_line(6);
    let touches = keep_out_touches(&plan, &keep_out(true));
    assert_eq!(touches.len(), 1, "{touches:?}");
    assert_eq!((touches[0].footprint, touches[0].region), (2, 0), "the third footprint, at (1, 0)");
    assert!(near(touches[0].depth_m, 0.115), "{touches:?}");
    assert_eq!(measure(&plan, &keep_out(true), 0.0).keep_out_violations, Some(1));
    // 0.3 m to the side the disc is 0.135 m from the outline: measured, and none.
    assert!(keep_out_touches(&plan, &keep_out(false)).is_empty());
    assert_eq!(measure(&plan, &keep_out(false), 0.0).keep_out_violations, Some(0));
}

/// [`line`] with stones at `(x, z, side)`.
fn stones(at: &[(f32, f32, Option<Side>)]) -> Path {
    let stones = at.iter().map(|&(x, z, side)| Stone { position: Vec2::new(x, z), side, facing_rad: None }).collect();
    line_asking(3, Constraints { stones, ..Constraints::default() })
}

#[test]
fn a_stone_is_as_far_as_the_nearest_footprint_of_the_foot_it_names() {
    // Footprints at x = 0, 0.5, 1, …: left at 0, 1, 2, 3 and right at 0.5, 1.5, 2.5.
    let plan = on_the_line(6);
    assert_eq!(stone_errors(&plan, &stones(&[(1.0, 0.0, None)])), vec![0.0], "exactly on a footprint");
    let errors = stone_errors(&plan, &stones(&[(0.5, 0.0, None), (1.0, 0.1, None)]));
    assert!(errors[0] == 0.0 && near(errors[1], 0.1), "{errors:?}");
    let m = measure(&plan, &stones(&[(0.5, 0.0, None), (1.0, 0.1, None)]), 0.0);
    assert!(m.max_stone_error_m.is_some_and(|e| near(e, 0.1)), "the worse stone: {:?}", m.max_stone_error_m);
    // A stone for the right foot where the left stands is half a step from the nearest right footprint.
    let errors = stone_errors(&plan, &stones(&[(1.0, 0.0, Some(Side::Right)), (2.5, 0.0, Some(Side::Right))]));
    assert!(near(errors[0], 0.5) && errors[1] == 0.0, "{errors:?}");
    assert_eq!(stone_errors(&Plan::default(), &stones(&[(1.0, 0.0, None)])), vec![f32::INFINITY], "no footprint");
}

#[test]
fn the_stance_errors_are_each_foot_s_distance_from_its_mark_and_the_worse_is_scored() {
    // Six steps end with the right foot at (2.5, 0), landed by the fifth, and the left at (3, 0), by the sixth.
    let plan = on_the_line(6);
    let goal = |right: Vec2| {
        let stance = Stance { left: Vec2::new(3.0, 0.0), right, facing_rad: 0.0 };
        line_asking(3, Constraints { stance: Some(stance), ..Constraints::default() })
    };
    let on = stance_errors(&plan, &goal(Vec2::new(2.5, 0.0))).expect("a stance");
    assert!(on.left_m == 0.0 && on.right_m == 0.0 && near(on.foot_yaw_deg, 0.0), "{on:?}");
    assert_eq!(measure(&plan, &goal(Vec2::new(2.5, 0.0)), 0.0).final_stance_error_m, Some(0.0));
    let off = stance_errors(&plan, &goal(Vec2::new(2.5, 0.1))).expect("a stance");
    assert!(off.left_m == 0.0 && near(off.right_m, 0.1), "{off:?}");
    let worst = measure(&plan, &goal(Vec2::new(2.5, 0.1)), 0.0).final_stance_error_m;
    assert!(worst.is_some_and(|e| near(e, 0.1)), "{worst:?}");
    assert!(stance_errors(&plan, &line(3)).is_none());
}

#[test]
fn the_start_stance_error_is_the_worse_of_the_first_step_s_feet() {
    // The first step stands on the left foot at (0, 0); a standing start also lifts the right from (0, 0.4).
    let stance = Stance { left: Vec2::new(0.0, -0.1), right: Vec2::new(0.0, 0.1), facing_rad: 0.0 };
    let path = line_asking(3, Constraints { start: Some(stance), ..Constraints::default() });
    let mut plan = on_the_line(6);
    assert!(measure(&plan, &path, 0.0).start_stance_error_m.is_some_and(|e| near(e, 0.1)));
    plan.steps[0].lifted =
        Some(WorldFootprint { side: Side::Right, position: Vec2::new(0.0, 0.4), yaw: 0.0, time_s: 0.0 });
    assert_eq!(start_errors(&plan, &stance).map(|(side, e)| (side, near(e, 0.3))), Some((Side::Right, true)));
    assert!(measure(&plan, &path, 0.0).start_stance_error_m.is_some_and(|e| near(e, 0.3)));
    assert_eq!(measure(&Plan::default(), &path, 0.0).start_stance_error_m, Some(f32::INFINITY), "no first step");
}

#[test]
fn the_walk_lags_where_it_is_more_than_the_limit_from_the_path() {
    let off_by = |from_s: f32, to_s: f32, d: f32| {
        walk(6, move |t| (Vec2::new(t, if t > from_s - 0.05 && t < to_s + 0.05 { d } else { 0.0 }), 0.0))
    };
    let lags = lag_stretches(&off_by(1.0, 1.9, LAG_WARNING_M + 0.1), &line(3));
    assert_eq!(lags.len(), 1, "{lags:?}");
    let s = lags[0];
    assert!(near(s.from_s, 1.0) && near(s.to_s, 1.9) && near(s.worst_m, LAG_WARNING_M + 0.1), "{s:?}");
    // The second before it and the stretch, on a path at 1 m/s going straight.
    assert!(near(s.path_speed_mps, 1.0) && near(s.path_turn_rate, 0.0), "{s:?}");
    assert!(lag_stretches(&off_by(1.0, 1.9, LAG_WARNING_M - 0.1), &line(3)).is_empty());
    // Two stretches 0.6 s apart are one; 1.6 s apart, two.
    let twice = |gap_s: f32| {
        let d = |t: f32| if t < 0.45 || (t > 0.35 + gap_s && t < 0.85 + gap_s) { 0.6 } else { 0.0 };
        lag_stretches(&walk(6, move |t| (Vec2::new(t, d(t)), 0.0)), &line(3))
    };
    let merged = twice(0.6);
    assert!(merged.len() == 1 && near(merged[0].from_s, 0.0) && near(merged[0].to_s, 1.4), "{merged:?}");
    assert_eq!(twice(1.6).len(), 2, "{:?}", twice(1.6));
}

#[test]
fn a_library_s_reach_leaves_out_an_odd_fast_step() {
    // Nineteen steps at 1 m/s and one at 10 m/s (a hop): the library walks at 1 m/s.
    let mut steps = vec![forward(0.5, 0.5); 19];
    steps.push(forward(5.0, 0.5));
    let reach = LibraryReach::of(&library(steps));
    assert!(near(reach.speed_mps, 1.0) && reach.turn_rate == 0.0, "{reach:?}");
    assert_eq!(LibraryReach::of(&library(Vec::new())), LibraryReach { speed_mps: 0.0, turn_rate: 0.0 });
}
