//! Turning about: where a path doubles back, a walker turns on the spot in a few short steps, each turning far more
//! than a step along a curve does.
//!
//! Bandai's one capture that turns about (`walk-turn-right_normal_004`) turns 60°, 117°, 109° and 51° in four steps;
//! of the library's other captured steps only one turns more than 80°. With the 15° of bend and 15° of pivot a step
//! is allowed along a curve, a plan of that capture's track could not turn round in time and ended 0.74 m off. A
//! test on the path alone says where the wider turns are allowed, so a path that never doubles back is planned as
//! before, whatever the steps.
//!
//! Doubling back leaves the turn's direction open: both ways round reach the new heading. The path's own tangent
//! settles it, as a drawn or captured track curls one way as it reverses (the pelvis swings out to one side), and a
//! step that turns the other way is priced as facing that far off for [`WRONG_WAY_S`].

use std::f32::consts::PI;

use glam::Vec2;

use super::path::SampledPath;
use crate::motion::ground::{wrap_angle, yaw_of};

/// How far apart two directions of travel within the window must be for the path to turn about there, rad. The
/// built-in paths' sharpest corners (zigzag's, taken within a second) are 90°.
pub const TURN_ABOUT_RAD: f32 = 135.0 * PI / 180.0;

/// The window looked at, before and after a step's start, s: a turn-about's first steps start up to about two
/// steps before the path reverses, and its last finish about one after.
pub const LOOK_BEHIND_S: f32 = 1.0;
/// See [`LOOK_BEHIND_S`].
pub const LOOK_AHEAD_S: f32 = 1.5;

/// Slower than this, a stretch of the path has no direction of travel worth comparing, m/s: a standing pelvis sways
/// every way (CMU 131 shuffles at 0.1–0.3 m/s), a walk moves at 1 m/s or more.
pub const MOVING_MPS: f32 = 0.4;

/// The most a step may bend and pivot in a turn-about, rad each, so up to 150° a step: the captured turn-about's
/// middle steps turn 109° and 117°. Measured on that capture planned with the rest of the library (worst moment):
/// 45°, 60°, 75°, 90° and 120° gave 0.37, 0.28, 0.12, 0.15 and 0.56 m; wider, the search turns round in one step and
/// swings the root out.
pub const TURN_ABOUT_LIMIT_RAD: f32 = 75.0 * PI / 180.0;

/// How much of a step's pivot in a turn-about is eased in early in its swing (`adapt::PIVOT_EASED_BY`)
/// instead of taken at the seam, where it swings the root round the planted foot at once (a pivot of 75° moves a
/// root standing r from the ankle by 1.2 r between two frames; 0.09 m in one plan of Bandai's turn-about). Measured
/// on Bandai's turn-about planned with the rest of the library (`walk-turn-right_normal_004`): its worst moment
/// 0.111 m with none eased, 0.086 m with 0.4 (docs/evaluation/resynth-causes.md). On `uturn` (`best`) the path
/// errors move by up to 5.1 mm the worse way (CMU 131's mean, 0.0480 → 0.0531 m) and up to 0.11 m the better (CMU
/// 07's worst, 0.244 → 0.132 m). Shares of 0.4 to 0.5, the pivot taken by a quarter, a third or a half of the bend,
/// all did about as well (CMU 131's mean 5.0–5.5 mm worse); 0.3 and 0.35 moved some `uturn` row 63 and 43 mm the
/// worse way, and the whole pivot eased in over the whole swing 76 mm.
pub const EASED_PIVOT_SHARE: f32 = 0.40;

/// A step in a turn-about that turns against the path's way round by more than [`WRONG_WAY_TOLERANCE_RAD`] pays as
/// if it faced that far off for this long, s: about the time a turn-about takes, so no cheaper fit elsewhere makes
/// up for it.
pub const WRONG_WAY_S: f32 = 2.0;

/// How far a step may turn against the path's way round before it pays for it, rad: a walker's hips sway about 10°
/// each way with every step.
pub const WRONG_WAY_TOLERANCE_RAD: f32 = 20.0 * PI / 180.0;

/// Chords of the path this long are compared, s: under half a step, so a reversal within a step shows, and long enough
/// at walking speed (0.3 m) that the pelvis's sway across the path (a few centimetres) cannot turn one round.
const CHORD_S: f32 = 0.25;
/// The tangent is followed at this spacing to tell which way round the path turns, s: fine enough that no two
/// samples are more than a half turn apart on a path reversing within a step (or the turn's sign would be a guess).
const SENSE_STEP_S: f32 = 0.1;

/// Which way the path turns about near `t_s` (+1 counter-clockwise from above, as yaw, or -1), or `None` where it
/// does not double back within [`LOOK_BEHIND_S`] before and [`LOOK_AHEAD_S`] after. Where the path asks a facing
/// there, that facing says how the body turns: the walker turns about where it turns more than [`TURN_ABOUT_RAD`],
/// and a path that doubles back facing one way is walked backwards, not turned round. A path that reverses along a
/// straight line, curling neither way, leaves the way round to rounding: either way is as good there.
pub fn turn_about(path: &SampledPath, t_s: f32) -> Option<f32> {
    let from = t_s - LOOK_BEHIND_S;
    let steps = ((LOOK_BEHIND_S + LOOK_AHEAD_S) / SENSE_STEP_S).round() as usize;
    let at = |k: usize| from + k as f32 * SENSE_STEP_S;
    if (0..=steps).any(|k| path.asks_facing(at(k))) {
        let mut turned = 0.0f32;
        let (mut least, mut most) = (0.0f32, 0.0f32);
        for k in 0..steps {
            turned += wrap_angle(path.facing(at(k + 1)) - path.facing(at(k)));
            (least, most) = (least.min(turned), most.max(turned));
        }
        return (most - least > TURN_ABOUT_RAD).then_some(if turned >= 0.0 { 1.0 } else { -1.0 });
    }
    let chords = ((LOOK_BEHIND_S + LOOK_AHEAD_S) / CHORD_S).round() as usize;
    let directions: Vec<Vec2> = (0..chords)
        .filter_map(|k| {
            let a = from + k as f32 * CHORD_S;
            let chord = path.position(a + CHORD_S) - path.position(a);
            (chord.length() > MOVING_MPS * CHORD_S).then(|| chord.normalize())
        })
        .collect();
    let cos = TURN_ABOUT_RAD.cos();
    let reverses = directions.iter().enumerate().any(|(i, a)| directions[i + 1..].iter().any(|b| a.dot(*b) < cos));
    if !reverses {
        return None;
    }
    // The tangent, unlike the chords, still has a direction where the path slows to reverse: its turn through that
    // moment is the way round.
    let yaw = |k: usize| yaw_of(path.tangent(at(k)));
    let turned: f32 = (0..steps).map(|k| wrap_angle(yaw(k + 1) - yaw(k))).sum();
    Some(if turned >= 0.0 { 1.0 } else { -1.0 })
}

/// `angle` (wrapped to ±π) taken the way round `sense` says where it is more than a quarter turn: a half turn either
/// way is the same heading, and only the path says which way the walker turns.
pub fn the_way_round(angle: f32, sense: f32) -> f32 {
    if angle.abs() > 0.5 * PI && angle.signum() != sense { angle + 2.0 * PI * sense } else { angle }
}

#[cfg(test)]
mod tests {
    use glam::Vec2;

    use super::*;
    use crate::planning::path::{BUILTIN_NAMES, Constraints, ControlPoint, Path, PathFile};

    fn sampled(points: &[(f32, f32)], every_s: f32) -> SampledPath {
        let points = points
            .iter()
            .enumerate()
            .map(|(i, &(x, z))| ControlPoint { position: Vec2::new(x, z), time_s: i as f32 * every_s })
            .collect();
        Path::new("test", points).expect("valid").sampled(30.0)
    }

    /// Out along +X at 1.2 m/s, a tight loop to one side, and back: the turn-about a captured pelvis makes.
    fn there_and_back(side: f32) -> SampledPath {
        sampled(
            &[
                (0.0, 0.0),
                (0.6, 0.0),
                (1.2, 0.0),
                (1.6, 0.05 * side),
                (1.3, 0.15 * side),
                (0.7, 0.2 * side),
                (0.1, 0.2 * side),
            ],
            0.5,
        )
    }

    #[test]
    fn a_path_that_doubles_back_turns_about_the_way_it_curls() {
        // +Z is -yaw here (yaw is counter-clockwise seen from above, with -Z ahead of +X's left).
        let (right, left) = (there_and_back(1.0), there_and_back(-1.0));
        assert_eq!(turn_about(&right, 1.5), Some(-1.0));
        assert_eq!(turn_about(&left, 1.5), Some(1.0));
        // Far from the reversal the walk is an ordinary one.
        assert_eq!(turn_about(&sampled(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (4.0, 0.0)], 1.0), 2.0), None);
    }

    /// The times (0.1 s apart) at which a built-in path turns about.
    fn turns_about_at(name: &str) -> Vec<f32> {
        let path = PathFile::builtin(name).expect("built in");
        let table = path.sampled(30.0);
        let steps = ((path.end_s() - path.start_s()) / 0.1).floor() as usize;
        (0..=steps).map(|k| path.start_s() + k as f32 * 0.1).filter(|&t| turn_about(&table, t).is_some()).collect()
    }

    #[test]
    fn only_the_turn_about_path_turns_about() {
        // So every other built-in path is planned exactly as without the wider turns.
        for name in BUILTIN_NAMES.iter().filter(|&&n| n != "uturn") {
            assert_eq!(turns_about_at(name), Vec::<f32>::new(), "{name}");
        }
        // uturn doubles back at about 3.5 s; measured: the test holds from 2.3 to 4.3 s, the last steps out to the
        // first step back.
        let times = turns_about_at("uturn");
        let (Some(&first), Some(&last)) = (times.first(), times.last()) else { panic!("uturn never turns about") };
        assert!((2.0..2.6).contains(&first) && (4.0..4.6).contains(&last), "{first}..{last} s");
    }

    #[test]
    fn with_a_facing_asked_the_facing_says_whether_the_walker_turns_about() {
        let out_and_back = |facing_back: f32| {
            let path = Path::new(
                "t",
                [(0.0, 0.0), (1.2, 0.0), (2.4, 0.0), (3.3, 0.0), (3.6, 0.1), (3.0, 0.2), (1.8, 0.2), (0.6, 0.2)]
                    .iter()
                    .enumerate()
                    .map(|(i, &(x, z))| ControlPoint { position: Vec2::new(x, z), time_s: i as f32 * 0.7 })
                    .collect(),
            )
            .expect("valid");
            let facing = (0..8).map(|i| Some(if i < 4 { 0.0 } else { facing_back })).collect();
            path.with_constraints(Constraints { facing_rad: facing, ..Constraints::default() }).expect("valid")
        };
        // Backing up along the way it came, facing as it went: no turn, though the path reverses.
        assert_eq!(turn_about(&out_and_back(0.0).sampled(30.0), 2.5), None);
        // Facing the way back: a turn about, the way the facing turns.
        assert_eq!(turn_about(&out_and_back(PI - 0.2).sampled(30.0), 2.5), Some(1.0));
        assert_eq!(turn_about(&out_and_back(-PI + 0.2).sampled(30.0), 2.5), Some(-1.0));
    }

    #[test]
    fn a_standing_sway_is_no_turn_about() {
        // A pelvis swaying 3 cm back and forth while standing reverses every half second, slower than walking.
        let sway: Vec<(f32, f32)> = (0..12).map(|i| (if i % 2 == 0 { 0.0 } else { 0.03 }, 0.0)).collect();
        let table = sampled(&sway, 0.5);
        assert!((0..50).all(|k| turn_about(&table, k as f32 * 0.1).is_none()));
    }

    #[test]
    fn half_turns_are_taken_the_way_round_the_path_says() {
        let a = 170f32.to_radians();
        assert!((the_way_round(a, -1.0) - (a - 2.0 * PI)).abs() < 1e-6);
        assert_eq!(the_way_round(a, 1.0), a);
        // Under a quarter turn either way is taken as it is.
        assert_eq!(the_way_round(-0.3, 1.0), -0.3);
    }
}
