//! The turn in place that ends a walk on its goal stance.
//!
//! Few captured steps end at rest (14 of the bundled 403), so the step that puts the feet on the stance seldom ends
//! square to it: on `door` the closing step (a CMU 131 shuffle, bent and pivoted to land on the marks) left the body
//! 22° and the foot it pivoted on 14° off the stance's facing. People standing at a mark square up without another
//! step: each foot turns on its heel and the hips turn over them. A settle is that, from the last step's touchdown
//! (both feet down) on: the feet turn about their ankles onto the stance's facing and the body turns about the middle
//! of the feet onto it, added to the step's own motion and eased in over a time that grows with the largest turn; the
//! walk lasts until it ends. It never moves an ankle, so the footprints stay where the steps put
//! them; a foot turns only as far as its outline stays clear of keep-out ground all the way round.

use crate::motion::feet::Side;
use crate::motion::ground::wrap_angle;
use crate::planning::footprint::FootOutline;
use crate::planning::path::{Path, Stance};
use crate::planning::plan::{PlannedStep, WorldFootprint};
pub use crate::planning::plan::{Settle, last_feet};
use crate::planning::warning::Warning;

/// Largest turn of the body or a foot in place, rad. 30°: what hips and feet turn standing (a quarter turn takes
/// steps, which the planner chooses); a stance further off than this is left to the planner's own cost.
pub const MAX_SETTLE_TURN_RAD: f32 = std::f32::consts::FRAC_PI_6;

/// The feet must have reached the stance within this, m, for the walk to settle on it: turning in place anywhere
/// else would not reach it.
pub const SETTLE_REACH_M: f32 = 0.1;

/// Shortest settle, s: weight shifts over about this long when people square up.
const SETTLE_MIN_S: f32 = 0.3;

/// How fast the settle turns beyond [`SETTLE_MIN_S`], rad/s (90°/s: an unhurried turn on the spot).
const SETTLE_TURN_RAD_PER_S: f32 = std::f32::consts::FRAC_PI_2;

/// Turns smaller than this are not worth a settle, rad (1°).
const SETTLE_LEAST_RAD: f32 = std::f32::consts::PI / 180.0;

/// Angles a foot's turn is checked at against keep-out ground, from the first eighth to the whole: the toes sweep
/// an arc, and a turn that would cross a region stops short of it.
const SWEEP_CHECKS: usize = 8;

impl Settle {
    /// The settle that squares `steps` (a plan's, in order) up to `path`'s goal stance: `None` where the path asks
    /// no stance, the feet have not reached it, or they and the body already face its way.
    pub fn onto_stance(steps: &[PlannedStep], path: &Path) -> Option<Self> {
        let c = path.constraints();
        let stance = c.stance?;
        let last = steps.last()?;
        let feet = last_feet(steps);
        let [Some(left), Some(right)] = feet else { return None };
        if off_stance_m(&feet, &stance) > SETTLE_REACH_M {
            return None;
        }
        let heading = *last.root_heading.last()?;
        let turn = |from: f32| asked_turn_rad(&stance, from);
        let foot_turn_rad = [left, right].map(|f| {
            let t = turn(f.yaw);
            let clear = |k: usize| {
                let outline = FootOutline::of(f.position, f.yaw + t * k as f32 / SWEEP_CHECKS as f32);
                !c.keep_out.iter().any(|r| outline.touches(r))
            };
            let reach = (1..=SWEEP_CHECKS).take_while(|&k| clear(k)).last().unwrap_or(0);
            t * reach as f32 / SWEEP_CHECKS as f32
        });
        let body_turn_rad = turn(heading);
        let most = foot_turn_rad.iter().fold(body_turn_rad.abs(), |m, t| m.max(t.abs()));
        if most < SETTLE_LEAST_RAD {
            return None;
        }
        Some(Self {
            start_s: last.landing.time_s,
            duration_s: SETTLE_MIN_S + most / SETTLE_TURN_RAD_PER_S,
            pivot: (left.position + right.position) * 0.5,
            body_turn_rad,
            foot_turn_rad,
        })
    }
}

/// The turn in place from yaw `from` onto `stance`'s facing, rad, as far as one goes.
pub fn asked_turn_rad(stance: &Stance, from: f32) -> f32 {
    wrap_angle(stance.facing_rad - from).clamp(-MAX_SETTLE_TURN_RAD, MAX_SETTLE_TURN_RAD)
}

/// How far the worse of `feet` (by `Side::index`, as [`last_feet`] gives them) is from its mark in `stance`, m;
/// infinite where a foot never stood.
pub fn off_stance_m(feet: &[Option<WorldFootprint>; 2], stance: &Stance) -> f32 {
    feet.iter()
        .zip([Side::Left, Side::Right])
        .map(|(f, side)| f.map_or(f32::INFINITY, |f| f.position.distance(stance.foot(side))))
        .fold(0.0, f32::max)
}

/// Why a walk that asks a goal stance does not square up to it in place, or not all the way: its feet ended too far
/// from their marks for a turn in place to end the walk there, or keep-out ground stopped a foot's turn.
pub fn settle_warnings(stance: &Stance, steps: &[PlannedStep], settle: Option<&Settle>, path: &Path) -> Vec<Warning> {
    let feet = last_feet(steps);
    let Some(settle) = settle else {
        let off_m = off_stance_m(&feet, stance);
        if steps.is_empty() || off_m <= SETTLE_REACH_M {
            return Vec::new();
        }
        return vec![Warning::NoSquareUp { off_m, reach_m: SETTLE_REACH_M }];
    };
    let mut out = Vec::new();
    for (foot, side) in feet.iter().zip([Side::Left, Side::Right]) {
        let Some(foot) = foot else { continue };
        let (wanted_rad, turned_rad) = (asked_turn_rad(stance, foot.yaw), settle.foot_turn_rad[side.index()]);
        // Only keep-out ground stops a foot short of the asked turn.
        if (wanted_rad - turned_rad).abs() > 1f32.to_radians() && !path.constraints().keep_out.is_empty() {
            out.push(Warning::FootTurnBlocked { side, turned_rad, wanted_rad });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::ground::GroundFrame;
    use crate::planning::path::{Constraints, ControlPoint, Region};
    use crate::planning::plan::CostTerms;
    use glam::Vec2;

    /// One step that lands the right foot beside the left, turned 0.5 rad, the body 0.3 rad off +X.
    fn closing_step() -> PlannedStep {
        let print =
            |side, y: f32, yaw: f32, t: f32| WorldFootprint { side, position: Vec2::new(0.0, y), yaw, time_s: t };
        PlannedStep {
            library_step: 0,
            source_file: Default::default(),
            first_frame: 0,
            end_frame: 5,
            swing: Side::Right,
            gait: crate::motion::steps::Gait::Walk,
            start_s: 0.5,
            frame_time_s: 0.1,
            world_from_step: GroundFrame { origin: Vec2::new(0.0, -0.1), yaw: 0.0 },
            support: print(Side::Left, -0.1, 0.0, 0.5),
            landing: print(Side::Right, 0.1, 0.5, 0.8),
            cost: CostTerms::default(),
            adapt: Default::default(),
            root: vec![Vec2::ZERO; 5],
            root_heading: vec![0.3; 5],
            lifted: None,
        }
    }

    fn stance_path(keep_out: Vec<Region>) -> Path {
        let points = vec![
            ControlPoint { position: Vec2::new(-1.0, 0.0), time_s: 0.0 },
            ControlPoint { position: Vec2::ZERO, time_s: 1.0 },
        ];
        let stance = Stance { left: Vec2::new(0.0, -0.1), right: Vec2::new(0.0, 0.1), facing_rad: 0.0 };
        let c = Constraints { stance: Some(stance), keep_out, ..Constraints::default() };
        Path::new("stance", points).and_then(|p| p.with_constraints(c)).expect("a valid path")
    }

    #[test]
    fn an_asked_turn_goes_the_short_way_and_no_further_than_a_turn_in_place() {
        let stance = Stance { left: Vec2::new(0.0, -0.1), right: Vec2::new(0.0, 0.1), facing_rad: 0.0 };
        assert!((asked_turn_rad(&stance, 0.2) + 0.2).abs() < 1e-6);
        assert_eq!(asked_turn_rad(&stance, -1.0), MAX_SETTLE_TURN_RAD);
        // From just past a half turn, the short way round is the other way, and clamped.
        assert_eq!(asked_turn_rad(&stance, 3.0), -MAX_SETTLE_TURN_RAD);
        let print = |side, y: f32| WorldFootprint { side, position: Vec2::new(0.03, y), yaw: 0.0, time_s: 0.0 };
        let feet = [Some(print(Side::Left, -0.1)), Some(print(Side::Right, 0.14))];
        assert!((off_stance_m(&feet, &stance) - 0.05).abs() < 1e-6, "the worse foot's distance");
        assert_eq!(off_stance_m(&[feet[0], None], &stance), f32::INFINITY, "a foot that never stood");
    }

    #[test]
    fn turns_feet_and_body_onto_the_stance_from_touchdown() {
        let s = Settle::onto_stance(&[closing_step()], &stance_path(Vec::new())).expect("a settle");
        assert_eq!(s.start_s, 0.8, "from the landing's touchdown");
        assert!((s.body_turn_rad + 0.3).abs() < 1e-6 && (s.foot_turn_rad[1] + 0.5).abs() < 1e-6, "{s:?}");
        assert_eq!(s.foot_turn_rad[0], 0.0, "the left foot is square already");
        assert_eq!(s.pivot, Vec2::ZERO);
        assert!((s.duration_s - (SETTLE_MIN_S + 0.5 / SETTLE_TURN_RAD_PER_S)).abs() < 1e-6);
        assert_eq!((s.weight(0.8), s.weight(s.end_s())), (0.0, 1.0));
    }

    #[test]
    fn a_foot_turns_only_as_far_as_keep_out_ground_lets_it() {
        // A disc the right toe reaches once square (its outline ends 0.20 m ahead of the ankle) but clears at the
        // foot's landing yaw.
        let disc = Region::Circle { centre: Vec2::new(0.21, 0.15), radius_m: 0.03 };
        let s = Settle::onto_stance(&[closing_step()], &stance_path(vec![disc.clone()])).expect("a settle");
        let turn = s.foot_turn_rad[1];
        assert!(turn < 0.0 && turn > -0.5, "part of the way: {turn}");
        for k in 0..=16 {
            let outline = FootOutline::of(Vec2::new(0.0, 0.1), 0.5 + turn * k as f32 / 16.0);
            assert!(!outline.touches(&disc), "clear all the way round, at {k}/16");
        }
        assert!((s.body_turn_rad + 0.3).abs() < 1e-6, "the body turns all the same");
    }

    #[test]
    fn no_settle_off_the_stance_and_the_warnings_say_why() {
        let mut step = closing_step();
        step.landing.position.y = 0.3;
        let path = stance_path(Vec::new());
        assert!(Settle::onto_stance(std::slice::from_ref(&step), &path).is_none(), "the right foot is 0.2 m off");
        let stance = path.constraints().stance.expect("a stance");
        let why = settle_warnings(&stance, &[step], None, &path);
        assert!(
            matches!(why[..], [Warning::NoSquareUp { off_m, reach_m: SETTLE_REACH_M }] if (off_m - 0.2).abs() < 1e-5),
            "{why:?}"
        );
        // Stopped short by keep-out, the warning names the turn; turned all the way, there is none.
        let disc = Region::Circle { centre: Vec2::new(0.21, 0.15), radius_m: 0.03 };
        let blocked = stance_path(vec![disc]);
        let s = Settle::onto_stance(&[closing_step()], &blocked).expect("a settle");
        let why = settle_warnings(&stance, &[closing_step()], Some(&s), &blocked);
        assert!(
            matches!(why[..], [Warning::FootTurnBlocked { side: Side::Right, turned_rad, wanted_rad }]
                if turned_rad.abs() < wanted_rad.abs() && (wanted_rad.abs().to_degrees() - 28.65).abs() < 0.1),
            "{why:?}"
        );
        let open = stance_path(Vec::new());
        let s = Settle::onto_stance(&[closing_step()], &open).expect("a settle");
        assert!(settle_warnings(&stance, &[closing_step()], Some(&s), &open).is_empty());
    }
}
