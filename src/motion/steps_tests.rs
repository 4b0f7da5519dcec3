//! Step cutting and normalisation on small synthetic takes whose contacts are given rather than detected, so every
//! step's frames, rest flags and normalised values follow in closed form (worked out in each test's comments).
//!
//! Frames are 1/8 s and the stance cap 3 frames, so times and speeds are exact in binary: a pelvis moving 1/16 m in
//! a frame has a central-difference speed of exactly 0.25 m/s beside a still frame and 0.5 m/s between two moving
//! ones, and the rest speed is set to 0.25 m/s, the boundary itself.

use super::*;
use crate::motion::clip::Clip;
use crate::motion::feet::{Feet, Foot};
use crate::motion::ground::{lift, rotate};
use crate::motion::kinematics::Poses;
use crate::motion::units::{Units, UpAxis};

const DT: f32 = 0.125;

fn params() -> StepParams {
    StepParams {
        max_double_support_s: 3.0 * DT,
        min_support_fraction: 0.5,
        rest_speed_mps: 0.25,
        rest_window_s: DT,
        ..StepParams::default()
    }
}

/// Every joint is a root but the spine, a child of the hips at this offset.
const NAMES: [&str; 8] = ["Hips", "LeftUpLeg", "LeftFoot", "LeftToe", "RightUpLeg", "RightFoot", "RightToe", "Spine"];
const SPINE_OFFSET: Vec3 = Vec3::new(0.1, 0.2, 0.0);

/// A body at one frame: the pelvis, the way the hips face, and each foot's ankle and toe (left, right).
#[derive(Clone, Copy)]
struct Body {
    pelvis: Vec3,
    heading: f32,
    feet: [(Vec3, Vec3); 2],
}

/// A body standing still facing +X, feet 0.2 m apart, for `n` frames.
fn standing(n: usize) -> Vec<Body> {
    let foot = |z: f32| (Vec3::new(0.0, 0.08, z), Vec3::new(0.15, 0.02, z));
    vec![Body { pelvis: Vec3::new(0.0, 0.9, 0.0), heading: 0.0, feet: [foot(-0.1), foot(0.1)] }; n]
}

/// `bodies` with the pelvis moving 1/16 m along +X into each frame for which `moving` holds.
fn pelvis_moving(mut bodies: Vec<Body>, moving: impl Fn(usize) -> bool) -> Vec<Body> {
    let mut x = 0.0;
    for (f, b) in bodies.iter_mut().enumerate() {
        if moving(f) {
            x += 1.0 / 16.0;
        }
        b.pelvis.x = x;
    }
    bodies
}

/// A take of `bodies` with the given contacts (left, right) and pieces of motion. The spine turns 0.1 rad about X
/// each frame, so no two frames' rotations are the same.
fn take_of(bodies: &[Body], contacts: [Vec<Span>; 2], segments: Vec<Span>) -> Take {
    let (n, j) = (bodies.len(), NAMES.len());
    let (mut positions, mut rotations) = (Vec::with_capacity(n * j), Vec::with_capacity(n * j));
    let (mut local_translations, mut local_rotations) = (Vec::with_capacity(n * j), Vec::with_capacity(n * j));
    for (f, b) in bodies.iter().enumerate() {
        let hips = yaw_rotation(b.heading);
        // Facing +X the body's left is −Z.
        let hip = |across: f32| b.pelvis + lift(rotate(Vec2::new(0.0, across), b.heading), 0.0);
        let spine = Quat::from_rotation_x(0.1 * f as f32);
        let [(la, lt), (ra, rt)] = b.feet;
        let world = [b.pelvis, hip(-0.1), la, lt, hip(0.1), ra, rt, b.pelvis + hips * SPINE_OFFSET];
        positions.extend(world);
        rotations.extend([hips, Quat::IDENTITY, Quat::IDENTITY, Quat::IDENTITY, Quat::IDENTITY, Quat::IDENTITY]);
        rotations.extend([Quat::IDENTITY, hips * spine]);
        local_translations.extend(&world[..7]);
        local_translations.push(SPINE_OFFSET);
        local_rotations.extend(rotations[rotations.len() - j..rotations.len() - 1].iter().copied());
        local_rotations.push(spine);
    }
    let mut parents = vec![None; j];
    parents[7] = Some(0);
    let skeleton = Skeleton {
        names: NAMES.iter().map(|s| s.to_string()).collect(),
        parents,
        rest_translations: local_translations[..j].to_vec(),
        end_sites: vec![None; j],
    };
    let dropped_frames = (0..n).filter(|&f| !segments.iter().any(|s| s.contains(f))).collect();
    let clip = Clip { skeleton, frame_time_s: DT, local_translations, local_rotations };
    let take = synthetic_take(clip, Poses { joint_count: j, positions, rotations }, contacts, segments);
    Take { dropped_frames, ..take }
}

/// A take of `clip` and `poses` with the joints of [`NAMES`] (a foot's hip, ankle and toe in that order, left then
/// right, after the pelvis), every joint translating, the given contacts and segments, read in metres with Y up.
pub(super) fn synthetic_take(clip: Clip, poses: Poses, contacts: [Vec<Span>; 2], segments: Vec<Span>) -> Take {
    Take {
        path: "synthetic.bvh".into(),
        translating_joints: (0..clip.skeleton.joint_count()).collect(),
        clip,
        poses,
        feet: Feet {
            feet: [Foot { ankle: 2, toe: Some(3), hip: 1 }, Foot { ankle: 5, toe: Some(6), hip: 4 }],
            pelvis: 0,
        },
        units: Units::M,
        units_inferred: false,
        up: UpAxis::Y,
        segments,
        dropped_frames: Vec::new(),
        contacts,
        warnings: Vec::new(),
    }
}

fn span(start: usize, end: usize) -> Span {
    Span { start, end }
}

/// The steps of a still body with these contacts in one piece of `n` frames, as (first, touchdown, end) frames,
/// and the swings cut off and unsupported.
fn cut(
    n: usize,
    left: &[(usize, usize)],
    right: &[(usize, usize)],
    params: &StepParams,
) -> (Vec<[usize; 3]>, usize, usize) {
    let spans = |c: &[(usize, usize)]| c.iter().map(|&(s, e)| span(s, e)).collect();
    let take = take_of(&standing(n), [spans(left), spans(right)], vec![span(0, n)]);
    let x = extract_steps(&take, 0, params);
    (x.steps.iter().map(|s| [s.first_frame, s.touchdown_frame, s.end_frame]).collect(), x.cut_off, x.no_support)
}

#[test]
fn a_step_runs_between_the_middles_of_its_double_supports() {
    // Left lifts at 10 and lands at 20; the right is down over 8..24. First frame: the middle of 8 and 10, 9; last:
    // the middle of 20 and 24, 22. The right foot's one contact is no swing.
    assert_eq!(cut(40, &[(0, 10), (20, 30)], &[(8, 24)], &params()), (vec![[9, 20, 22]], 0, 0));
}

#[test]
fn a_long_stance_is_capped_on_both_sides() {
    // The right is down over 0..35: the middles (5 and 28) are more than 3 frames from lift-off and touchdown.
    assert_eq!(cut(40, &[(0, 10), (20, 30)], &[(0, 35)], &params()), (vec![[7, 20, 23]], 0, 0));
}

#[test]
fn a_step_ends_no_earlier_than_its_touchdown() {
    // Detection lifts the right at 16, before the left lands at 20: the middle (18) would end the step in the air.
    assert_eq!(cut(40, &[(0, 10), (20, 30)], &[(8, 16)], &params()), (vec![[9, 20, 20]], 0, 0));
}

#[test]
fn a_step_at_the_end_of_the_file_keeps_the_capped_stance_or_is_cut_off() {
    // The right stays down to the file's end: the step ends the cap (3 frames) after touchdown, if the file lasts.
    let left = [(0, 10), (20, 23)];
    assert_eq!(cut(40, &[(0, 10), (20, 40)], &[(5, 40)], &params()), (vec![[8, 20, 23]], 0, 0));
    assert_eq!(cut(23, &left, &[(5, 23)], &params()), (vec![[8, 20, 23]], 0, 0), "exactly to the end");
    assert_eq!(cut(22, &[(0, 10), (20, 22)], &[(5, 22)], &params()), (vec![], 1, 0), "a frame short");
}

#[test]
fn a_swing_across_a_dropped_stretch_is_cut_off() {
    // Frame 15 is dropped: both feet's swings start before it and land after.
    let contacts = [vec![span(0, 10), span(20, 30)], vec![span(8, 14), span(16, 35)]];
    let take = take_of(&standing(40), contacts, vec![span(0, 15), span(16, 40)]);
    let x = extract_steps(&take, 0, &params());
    assert_eq!((x.steps.len(), x.cut_off, x.no_support), (0, 2, 0));
}

#[test]
fn the_support_foot_must_be_down_for_its_fraction_of_the_swing() {
    // A 10-frame swing needs the right down for 5 of them. Over 15..30 it is, from after lift-off (a flight at the
    // start): the step starts at the middle of 15 and 10, 13; over 16..30 it is down for 4.
    assert_eq!(cut(40, &[(0, 10), (20, 30)], &[(15, 30)], &params()), (vec![[13, 20, 23]], 0, 0));
    assert_eq!(cut(40, &[(0, 10), (20, 30)], &[(16, 30)], &params()), (vec![], 0, 1));
    // Of two contacts the one down longest in the swing holds the step (14..30: 6 frames, against 2); the right's
    // own swing 12→14 has the left down for none of it.
    assert_eq!(cut(40, &[(0, 10), (20, 30)], &[(0, 12), (14, 30)], &params()), (vec![[12, 20, 23]], 0, 1));
}

#[test]
fn a_walk_s_steps_tile_time() {
    // Left 10→20, right 24→34, left 36→40: each step ends where the next starts, at the middle of their double
    // support (22, 35); the first starts 3 frames before lift-off (the cap), the last ends 3 after touchdown.
    let (steps, cut_off, no_support) = cut(60, &WALK_LEFT, &WALK_RIGHT, &params());
    assert_eq!(steps, [[7, 20, 22], [22, 34, 35], [35, 40, 43]]);
    assert_eq!((cut_off, no_support), (0, 0));
}

const WALK_LEFT: [(usize, usize); 3] = [(0, 10), (20, 36), (40, 60)];
const WALK_RIGHT: [(usize, usize); 2] = [(0, 24), (34, 50)];

#[test]
fn a_foot_that_taps_twice_splits_the_stance_between_its_two_steps() {
    // Left swings 10→20 and 24→28 while the right stays down: the first step would end at 23 and the second start
    // at 21. They split at the middle of the first touchdown and the second lift-off, 22.
    let (steps, cut_off, no_support) = cut(60, &[(0, 10), (20, 24), (28, 50)], &[(5, 55)], &params());
    assert_eq!(steps, [[8, 20, 22], [22, 28, 31]]);
    assert_eq!((cut_off, no_support), (0, 0));
}

#[test]
fn a_step_inside_another_s_swing_is_dropped() {
    // With no support asked for, a right swing 12→16 lies wholly inside the left's 10→20 (a hop): their split
    // would fall at the left's touchdown (20), past the right step's end (19), so the right step goes.
    // The left step is held by the right's second contact (4 frames of the swing against 2): from the middle of 16
    // and 10, 13, to the cap after touchdown, 23 (the right stays down to the end).
    let no_support_needed = StepParams { min_support_fraction: 0.0, ..params() };
    let (steps, cut_off, no_support) = cut(40, &[(0, 10), (20, 40)], &[(0, 12), (16, 40)], &no_support_needed);
    assert_eq!((steps, cut_off, no_support), (vec![[13, 20, 23]], 0, 1));
}

/// The walk above with the pelvis moving into the frames `moving` picks; each step's (starts, ends) at rest.
fn rest_flags(moving: impl Fn(usize) -> bool) -> Vec<(bool, bool)> {
    let spans = |c: &[(usize, usize)]| c.iter().map(|&(s, e)| span(s, e)).collect();
    let take =
        take_of(&pelvis_moving(standing(60), moving), [spans(&WALK_LEFT), spans(&WALK_RIGHT)], vec![span(0, 60)]);
    extract_steps(&take, 0, &params()).steps.iter().map(|s| (s.starts_from_rest, s.ends_at_rest)).collect()
}

#[test]
fn rest_is_looked_for_up_to_the_cap_outside_the_step_and_no_further() {
    // Moving into frames 6..=44: at rest (under 0.25 m/s) over 0..=4 and 46.. (frames 5 and 45 make exactly 0.25).
    // The first step (7..22) looks back to frame 4 (the cap), the last (35..43) on to frame 45.
    assert_eq!(rest_flags(|f| (6..=44).contains(&f)), [(true, false), (false, false), (false, true)]);
    // Moving from frame 5: frame 4 makes 0.25 m/s, not at rest. Moving to 45: 46 is out of the last step's reach.
    assert_eq!(rest_flags(|f| (5..=44).contains(&f))[0], (false, false));
    assert_eq!(rest_flags(|f| (6..=45).contains(&f))[2], (false, false));
}

#[test]
fn rest_is_not_looked_for_inside_a_neighbouring_step() {
    // A pause over frames 18..=21, the end of the first step: it ends at rest, but the second (from 22) does not
    // start from rest, though frames 19..21 lie within the cap before it.
    let flags = rest_flags(|f| (6..=17).contains(&f) || (23..=44).contains(&f));
    assert_eq!(flags, [(true, true), (false, false), (false, true)]);
}

#[test]
fn rest_speed_is_averaged_over_the_rest_window() {
    // Moving into frame 5 and from frame 7: frame by frame 0, 0.25, 0.25, 0.25, 0.5 m/s over frames 3..8, so the
    // first step's window (4..8) holds no frame at rest. Averaged over three frames, frame 4 is (0 + 0.25 + 0.25) / 3.
    let bodies = pelvis_moving(standing(60), |f| f == 5 || (7..=44).contains(&f));
    let spans = |c: &[(usize, usize)]| c.iter().map(|&(s, e)| span(s, e)).collect();
    let take = take_of(&bodies, [spans(&WALK_LEFT), spans(&WALK_RIGHT)], vec![span(0, 60)]);
    let wide = StepParams { rest_window_s: 3.0 * DT, ..params() };
    let speed = root_ground_speed(&take, wide.rest_window_s);
    for (got, want) in speed[3..7].iter().zip([0.25 / 3.0, 0.5 / 3.0, 0.75 / 3.0, 1.0 / 3.0]) {
        assert!(close(*got, want), "{:?}", &speed[3..7]);
    }
    assert!(!extract_steps(&take, 0, &params()).steps[0].starts_from_rest);
    assert!(extract_steps(&take, 0, &wide).steps[0].starts_from_rest);
}

#[test]
fn speed_is_infinite_on_dropped_frames_and_each_piece_is_measured_alone() {
    // The pelvis jumps 1 m across dropped frame 5; each piece is still.
    let mut bodies = standing(10);
    for b in &mut bodies[5..] {
        b.pelvis.x += 1.0;
    }
    let take = take_of(&bodies, [Vec::new(), Vec::new()], vec![span(0, 5), span(6, 10)]);
    let speed = root_ground_speed(&take, DT);
    assert_eq!(speed[..5], [0.0; 5]);
    assert!(speed[5].is_infinite());
    assert_eq!(speed[6..], [0.0; 4]);
}

/// The support (right) foot of [`normalised`]: ankle 0.10 m up, toe 0.06 m lower, pointing 0.5 rad.
const SUPPORT_ANKLE: Vec3 = Vec3::new(2.0, 0.10, 1.0);
const SUPPORT_YAW: f32 = 0.5;

/// A take whose left foot swings from (1.8, 0.7) pointing 0.7 rad to (2.6, 1.1) pointing 0.2 rad over frames 10..20
/// while the right stands at [`SUPPORT_ANKLE`] pointing [`SUPPORT_YAW`]; the pelvis, 0.94 m up, drifts and faces
/// 0.6 rad. Its one step, frames 9..22, normalised.
fn normalised() -> (Take, Step) {
    let toe = |ankle: Vec3, yaw: f32| ankle + lift(0.15 * dir_of(yaw), -0.06);
    let bodies: Vec<Body> = (0..40)
        .map(|f| {
            let u = ((f as f32 - 10.0) / 10.0).clamp(0.0, 1.0);
            let ankle = Vec3::new(1.8, 0.10, 0.7).lerp(Vec3::new(2.6, 0.10, 1.1), u);
            let yaw = if u < 0.5 { 0.7 } else { 0.2 };
            Body {
                pelvis: Vec3::new(2.0 + 0.02 * f as f32, 0.94, 1.0 - 0.01 * f as f32),
                heading: 0.6,
                feet: [(ankle, toe(ankle, yaw)), (SUPPORT_ANKLE, toe(SUPPORT_ANKLE, SUPPORT_YAW))],
            }
        })
        .collect();
    let take = take_of(&bodies, [vec![span(0, 10), span(20, 30)], vec![span(8, 24)]], vec![span(0, 40)]);
    let mut x = extract_steps(&take, 7, &params());
    assert_eq!(x.steps.len(), 1);
    (take, x.steps.remove(0))
}

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() < 1e-5
}

#[test]
fn a_step_is_normalised_into_its_support_foot_s_frame() {
    let (_, s) = normalised();
    let frame = GroundFrame { origin: Vec2::new(2.0, 1.0), yaw: SUPPORT_YAW };
    assert_eq!(
        (s.source, s.swing, s.support(), s.first_frame, s.touchdown_frame, s.end_frame),
        (7, Side::Left, Side::Right, 9, 20, 22)
    );
    assert!(!s.mirrored && s.frame_time_s == DT);
    let c = s.capture_from_step;
    assert!(c.origin.distance(frame.origin) < 1e-5 && close(c.yaw, frame.yaw), "{c:?}");
    assert!(close(s.floor_height_m, 0.04), "the toe is the support foot's lowest joint: {}", s.floor_height_m);
    // Footprints in the support foot's frame: turned by −0.5 rad.
    let start = frame.to_local(Vec2::new(1.8, 0.7));
    let end = frame.to_local(Vec2::new(2.6, 1.1));
    assert!(s.swing_start.position.distance(start) < 1e-5 && close(s.swing_start.yaw, 0.2), "{:?}", s.swing_start);
    assert!(s.swing_end.position.distance(end) < 1e-5 && close(s.swing_end.yaw, -0.3), "{:?}", s.swing_end);
    // By hand: (0.6, 0.1) from the support ankle turned by −0.5 rad is (0.6 cos 0.5 − 0.1 sin 0.5, 0.6 sin 0.5 +
    // 0.1 cos 0.5) = (0.4786, 0.3754).
    assert!(s.swing_end.position.distance(Vec2::new(0.4786, 0.3754)) < 1e-4);
    assert!(close(s.length_m(), 0.6f32.hypot(0.1)), "as far as (2.6, 1.1) is from (2, 1)");
    assert!(close(s.turn(), -0.5));
    // Per frame: the pelvis over the ground in the frame, 0.90 m above the support foot's floor, facing 0.1 rad.
    assert_eq!((s.root.len(), s.root_height_m.len(), s.root_heading.len()), (13, 13, 13));
    for (k, f) in (9..22).enumerate() {
        let pelvis = Vec2::new(2.0 + 0.02 * f as f32, 1.0 - 0.01 * f as f32);
        assert!(s.root[k].distance(frame.to_local(pelvis)) < 1e-5, "frame {f}: {}", s.root[k]);
        assert!(close(s.root_height_m[k], 0.90) && close(s.root_heading[k], 0.1), "frame {f}");
    }
}

#[test]
fn a_step_s_poses_are_in_its_frame_on_its_floor() {
    let (_, s) = normalised();
    let frame = GroundFrame { origin: Vec2::new(2.0, 1.0), yaw: SUPPORT_YAW };
    let j = NAMES.len();
    assert_eq!((s.pose_translations.len(), s.pose_rotations.len()), (13 * j, 13 * j));
    let near = |a: Vec3, b: Vec3| a.distance(b) < 1e-5;
    let same = |a: Quat, b: Quat| a.dot(b).abs() > 1.0 - 1e-6;
    for (k, f) in (9..22).enumerate() {
        let t = &s.pose_translations[k * j..(k + 1) * j];
        let pelvis = frame.to_local(Vec2::new(2.0 + 0.02 * f as f32, 1.0 - 0.01 * f as f32));
        // Roots in the step's frame, the floor at 0: the support ankle 0.06 m up at the origin, its toe on the floor
        // 0.15 m ahead; the spine (a child) keeps its local offset.
        assert!(near(t[0], lift(pelvis, 0.90)), "frame {f}: {}", t[0]);
        assert!(near(t[5], Vec3::new(0.0, 0.06, 0.0)) && near(t[6], Vec3::new(0.15, 0.0, 0.0)), "{} {}", t[5], t[6]);
        assert_eq!(t[7], SPINE_OFFSET);
        let r = &s.pose_rotations[k * j..(k + 1) * j];
        // Roots un-yawed by the support foot's 0.5 rad: the hips face 0.1 rad, the unturned feet −0.5 rad.
        assert!(same(r[0], yaw_rotation(0.1)) && same(r[5], yaw_rotation(-0.5)), "{:?} {:?}", r[0], r[5]);
        assert_eq!(r[7], Quat::from_rotation_x(0.1 * f as f32), "the spine's local rotation as captured");
    }
}

#[test]
fn a_step_s_frames_are_read_back_by_index() {
    let (take, s) = normalised();
    let (skeleton, translating, j) = (&take.clip.skeleton, &take.translating_joints, NAMES.len());
    assert_eq!(s.local_translations(skeleton, translating, 2), &s.pose_translations[2 * j..3 * j]);
    assert_eq!(s.local_rotations(j, 2), &s.pose_rotations[2 * j..3 * j]);
    // Only the translating joints are read from the step: the rest keep the skeleton's rest offsets.
    let mut two = s.clone();
    two.pose_translations = (0..2 * 13).map(|i| Vec3::splat(i as f32)).collect();
    let t = two.local_translations(skeleton, &[0, 7], 3);
    assert_eq!((t[0], t[7]), (Vec3::splat(6.0), Vec3::splat(7.0)), "frame 3 of two translating joints: 6 and 7");
    assert_eq!(t[1..7], skeleton.rest_translations[1..7], "the others at rest");
    // Forward kinematics of frame 2 (capture frame 11): the spine above the hips, turned with them by 0.1 rad.
    let world = s.joint_positions(skeleton, translating, 2);
    let hips = s.pose_translations[2 * j];
    assert!(world[7].distance(hips + yaw_rotation(0.1) * SPINE_OFFSET) < 1e-5, "{}", world[7]);
    assert!(world[5].distance(Vec3::new(0.0, 0.06, 0.0)) < 1e-5);
}

#[test]
fn duration_length_and_turn_follow_the_frames_and_footprints() {
    let (_, mut s) = normalised();
    assert_eq!((s.frame_count(), s.duration_s()), (13, 13.0 * DT));
    s.swing_end.position = Vec2::new(0.3, -0.4);
    (s.swing_start.yaw, s.swing_end.yaw) = (3.0, -3.0);
    assert_eq!(s.length_m(), 0.5);
    assert!(close(s.turn(), std::f32::consts::TAU - 6.0), "across ±π the short way: {}", s.turn());
    s.end_frame = 5;
    assert_eq!((s.frame_count(), s.duration_s()), (0, 0.0), "a step ending before it starts has no frames");
}

/// The right foot's footprint over a take where, per frame, the ankle is at `ankle_y` and the foot points `yaw_deg`
/// (the toe fixed at (1, 2), 0.02 m up, and the ankle 0.15 m behind it).
fn print_of(frames: &[(f32, f32)]) -> Footprint {
    let toe = Vec3::new(1.0, 0.02, 2.0);
    let mut bodies = standing(frames.len());
    for (b, &(ankle_y, yaw_deg)) in bodies.iter_mut().zip(frames) {
        let ankle = Vec2::new(1.0, 2.0) - 0.15 * dir_of(yaw_deg.to_radians());
        b.feet[1] = (lift(ankle, ankle_y), toe);
    }
    let take = take_of(&bodies, [Vec::new(), Vec::new()], vec![span(0, frames.len())]);
    footprint(&take, Side::Right, span(0, frames.len()))
}

#[test]
fn a_footprint_points_the_way_its_flat_frames_do_and_sits_at_the_ankle_s_mean() {
    // Two flat frames along +X, a heel-up frame 20° off (within 30°: kept), one 60° off (dropped).
    let p = print_of(&[(0.08, 0.0), (0.08, 0.0), (0.11, 20.0), (0.11, 60.0)]);
    let kept = 2.0 * Vec2::X + dir_of(20f32.to_radians());
    assert!(close(p.yaw, yaw_of(kept)), "{} against {}", p.yaw, yaw_of(kept));
    let ankles: Vec2 =
        [0.0f32, 0.0, 20.0, 60.0].iter().map(|d| Vec2::new(1.0, 2.0) - 0.15 * dir_of(d.to_radians())).sum();
    assert!(p.position.distance(ankles / 4.0) < 1e-5, "{}", p.position);
}

#[test]
fn a_heel_exactly_the_flat_tolerance_up_is_flat() {
    // The third frame's heel is up by exactly FLAT_FOOT_M, so it is flat and counts at 60° off.
    let p = print_of(&[(0.08, 0.0), (0.08, 0.0), (0.08 + FLAT_FOOT_M, 60.0)]);
    let all = 2.0 * Vec2::X + dir_of(60f32.to_radians());
    assert!(close(p.yaw, yaw_of(all)), "{} against {}", p.yaw, yaw_of(all));
}

#[test]
fn a_foot_never_flat_counts_every_frame() {
    // Heel up in one frame, toe up in the other: neither is flat, so both count, 10° and 50°: 30° on average.
    let toe = Vec3::new(1.0, 0.02, 2.0);
    let mut bodies = standing(2);
    for (b, (yaw_deg, toe_up)) in bodies.iter_mut().zip([(10.0f32, 0.05), (50.0, 0.0)]) {
        let heel_up = 0.05 - toe_up;
        let t = toe + Vec3::Y * toe_up;
        b.feet[1] = (t + lift(-0.15 * dir_of(yaw_deg.to_radians()), 0.06 + heel_up - toe_up), t);
    }
    let take = take_of(&bodies, [Vec::new(), Vec::new()], vec![span(0, 2)]);
    let p = footprint(&take, Side::Right, span(0, 2));
    assert!(close(p.yaw, 30f32.to_radians()), "{}", p.yaw.to_degrees());
}

#[test]
fn a_foot_without_a_toe_points_the_way_the_hips_face() {
    let mut bodies = standing(3);
    for b in &mut bodies {
        b.heading = 0.4;
    }
    let mut take = take_of(&bodies, [Vec::new(), Vec::new()], vec![span(0, 3)]);
    take.feet.feet[1].toe = None;
    let p = footprint(&take, Side::Right, span(0, 3));
    assert!(close(p.yaw, 0.4) && p.position.distance(Vec2::new(0.0, 0.1)) < 1e-6, "{p:?}");
    assert!(close(heading(&take, 1), 0.4));
}

#[test]
fn gaits_are_named_and_indexed_walk_first() {
    // Libraries and plans index per-gait tables by `index` and print `name`.
    assert_eq!(Gait::ALL.map(Gait::name), ["walk", "run"]);
    assert_eq!(Gait::ALL.map(Gait::index), [0, 1]);
    assert_eq!(Gait::default(), Gait::Walk);
}

#[test]
fn speed_is_the_pelvis_s_first_to_last_distance_over_the_time_between() {
    // (0, 0) to (0.6, 0.8) is 1 m in two frames of 1/8 s: 4 m/s, whatever the frame between. A step of one frame has
    // gone nowhere, and one of none has no speed.
    let (_, mut s) = normalised();
    s.root = vec![Vec2::ZERO, Vec2::new(5.0, 5.0), Vec2::new(0.6, 0.8)];
    assert!(close(s.speed_mps(), 4.0), "{}", s.speed_mps());
    s.root.truncate(1);
    assert_eq!(s.speed_mps(), 0.0);
    s.root.clear();
    assert_eq!(s.speed_mps(), 0.0);
}

/// Running thresholds on whole frames: flights of at least 2 frames on each side of a support contact of at most
/// 2 frames, down for at least 15 % of the swing (1.5 frames of 10).
fn run_params() -> StepParams {
    StepParams { min_run_flight_s: 2.0 * DT, max_run_contact_s: 2.0 * DT, min_run_support_fraction: 0.15, ..params() }
}

/// The step cut from a left swing over frames 10..20 with the right down only over `right` (too briefly for a
/// walking step, which needs 5 of the 10 frames), as (first, touchdown, end) frames and gait, and the swings refused
/// for want of support.
fn run_cut(right: (usize, usize)) -> (Vec<([usize; 3], Gait)>, usize) {
    let contacts = [vec![span(0, 10), span(20, 30)], vec![span(right.0, right.1)]];
    let x = extract_steps(&take_of(&standing(40), contacts, vec![span(0, 40)]), 0, &run_params());
    assert_eq!(x.cut_off, 0);
    (x.steps.iter().map(|s| ([s.first_frame, s.touchdown_frame, s.end_frame], s.gait)).collect(), x.no_support)
}

#[test]
fn a_running_step_needs_its_flights_and_a_brief_contact_exactly_as_long_as_asked() {
    // Flights of exactly 2 frames before (10..12) or after (18..20) the contact: running steps, from the support
    // foot's touchdown to the swing foot's (the middle of 20 and 14 or 18 falls before the swing foot lands).
    assert_eq!(run_cut((12, 14)), (vec![([12, 20, 20], Gait::Run)], 0));
    assert_eq!(run_cut((16, 18)), (vec![([16, 20, 20], Gait::Run)], 0));
    // A frame short of either flight: a scuff in a long swing, not a footfall.
    assert_eq!(run_cut((11, 13)), (vec![], 1), "a 1-frame flight before");
    assert_eq!(run_cut((17, 19)), (vec![], 1), "a 1-frame flight after");
    // Flights long enough, but down for 1 frame of the 10 (under 1.5), or for 3 frames (0.375 s, over 0.25 s).
    assert_eq!(run_cut((14, 15)), (vec![], 1), "too brief a support");
    assert_eq!(run_cut((13, 16)), (vec![], 1), "too long a contact for a run");
}

#[test]
fn steps_that_just_meet_are_not_split() {
    // With no support asked for, the left taps at 20..24 while the right is down over 5..22 only. The first step
    // (10→20) ends at the middle of 20 and 22, 21; the second (24→28) starts at the cap before its lift-off, 21,
    // just where the first ends, so the two stand as cut: no split at the middle of the first touchdown and the
    // second lift-off (22). The second ends at its touchdown (the middle of 28 and 22 is before it).
    let no_support_needed = StepParams { min_support_fraction: 0.0, ..params() };
    let (steps, cut_off, no_support) = cut(40, &[(0, 10), (20, 24), (28, 40)], &[(5, 22)], &no_support_needed);
    assert_eq!((steps, cut_off, no_support), (vec![[8, 20, 21], [21, 28, 28]], 0, 0));
}

#[test]
fn a_step_starts_from_rest_where_only_its_first_frame_is_at_rest() {
    // Moving into frames 2..=6 and from 9: frames 4..=6 make 0.5, 0.5 and 0.25 m/s, frame 7 (the first step's
    // first) 0 and frame 8 0.25 again. The look back (frames 4..=7) ends on the step's own first frame.
    let flags = rest_flags(|f| (2..=6).contains(&f) || (9..=44).contains(&f));
    assert_eq!(flags[0], (true, false));
}
