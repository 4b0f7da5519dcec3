//! The turn in place at the walk's end: from the last step's touchdown the hips turn about the middle of the feet
//! (the plan's settle, [`crate::planning::settle`]) and each leg is solved again so its ankle stays where it stood
//! while the foot turns about it.

use glam::{Mat4, Vec3};

use crate::motion::feet::Side;
use crate::motion::ground::{wrap_angle, yaw_of, yaw_rotation};
use crate::planning::settle::Settle;
use crate::walk::Walk;
use crate::walk::character::{Character, Transform};
use crate::walk::ik::{set_leg, two_bone_ik};

/// The settle from the last step's touchdown on (see [`crate::planning::settle`]): the hips turn about the middle of
/// the feet, and each leg is solved again so its ankle stays where it stood while the foot turns about it.
pub fn turn_in_place(walk: &mut Walk, character: &Character, hips: usize, settle: &Settle, end_yaw: [Option<f32>; 2]) {
    // The settle turns each foot by its footprint's error. A foot that turns as it stands (CMU 131's closing shuffle,
    // 7-10° in the door course) ends that much off its footprint, which is the foot's mean over its steps: it turns by
    // that too, so on the last frame it points where its footprint, turned, does.
    let drift = [Side::Left, Side::Right]
        .map(|side| foot_correction(walk, character, side, settle.foot_turn_rad[side.index()], end_yaw[side.index()]));
    let pivot = Vec3::new(settle.pivot.x, 0.0, settle.pivot.y);
    let about = |turn: f32| {
        Mat4::from_translation(pivot) * Mat4::from_quat(yaw_rotation(turn)) * Mat4::from_translation(-pivot)
    };
    for k in 0..walk.poses.len() {
        let w = settle.weight(walk.start_s + k as f32 / walk.fps);
        if w <= 0.0 {
            continue;
        }
        let before = character.world_from_nodes(&walk.poses[k], walk.world_from_model);
        let parent = character.nodes[hips].parent.map_or(walk.world_from_model, |p| before[p]);
        walk.poses[k][hips] = Transform::from_matrix(parent.inverse() * about(settle.body_turn_rad * w) * before[hips]);
        let world = character.world_from_nodes(&walk.poses[k], walk.world_from_model);
        let right = world[walk.legs[1][0]].w_axis.truncate() - world[walk.legs[0][0]].w_axis.truncate();
        for side in [Side::Left, Side::Right] {
            let [u, l, f] = walk.legs[side.index()];
            let (scale, rotation, _) = before[f].to_scale_rotation_translation();
            let turned = yaw_rotation((settle.foot_turn_rad[side.index()] + drift[side.index()]) * w) * rotation;
            let foot = Mat4::from_scale_rotation_translation(scale, turned, world[f].w_axis.truncate());
            let solved = two_bone_ik(world[u], world[l], foot, before[f].w_axis.truncate(), right);
            let parent = character.nodes[u].parent.map_or(walk.world_from_model, |p| world[p]);
            set_leg(character, &mut walk.poses[k], parent, [u, l, f], solved);
        }
    }
}

/// How far `side`'s foot must turn, beyond the settle's own turn of `turn_rad`, for its ankle→toe direction on the
/// ground to end at `end_yaw` on the walk's last frame, rad; 0 without a toe or a yaw to end at, and where it would be
/// more than [`MOST_FOOT_CORRECTION_RAD`] (a rig whose toe bone points elsewhere than its foot).
fn foot_correction(walk: &Walk, character: &Character, side: Side, turn_rad: f32, end_yaw: Option<f32>) -> f32 {
    let (Some(toe), Some(end_yaw), Some(last)) = (walk.toes[side.index()], end_yaw, walk.poses.last()) else {
        return 0.0;
    };
    let world = character.world_from_nodes(last, walk.world_from_model);
    let v = world[toe].w_axis.truncate() - world[walk.legs[side.index()][2]].w_axis.truncate();
    let correction = wrap_angle(end_yaw - yaw_of(glam::Vec2::new(v.x, v.z)) - turn_rad);
    if correction.abs() <= MOST_FOOT_CORRECTION_RAD { correction } else { 0.0 }
}

/// The most [`foot_correction`] turns a foot, rad: a closing shuffle's feet turn 7-10° as they stand.
const MOST_FOOT_CORRECTION_RAD: f32 = 25.0 * std::f32::consts::PI / 180.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walk::node_track;
    use crate::walk::test_rig::{legged, walk_of};

    fn settle(body_turn_rad: f32, foot_turn_rad: [f32; 2]) -> Settle {
        Settle { start_s: 0.5, duration_s: 1.0, pivot: glam::Vec2::ZERO, body_turn_rad, foot_turn_rad }
    }

    fn yaw_of_node(walk: &Walk, c: &Character, k: usize, node: usize) -> f32 {
        let m = c.world_from_nodes(&walk.poses[k], walk.world_from_model)[node];
        let z = m.transform_vector3(Vec3::Z);
        yaw_of(glam::Vec2::new(z.x, z.z))
    }

    #[test]
    fn the_hips_turn_about_the_pivot_while_the_ankles_stand_and_the_feet_turn_about_them() {
        let c = legged();
        let mut walk = walk_of(&c, 121, |_, _| {}, [Vec::new(), Vec::new()]);
        let ankles = [3, 6].map(|f| node_track(&walk, &c, f));
        let (hips_before, feet_before) = (yaw_of_node(&walk, &c, 0, 0), [3, 6].map(|f| yaw_of_node(&walk, &c, 0, f)));
        let s = settle(0.6, [0.6, 0.4]);
        turn_in_place(&mut walk, &c, 0, &s, [None, None]);
        // Before the settle nothing moves; by its end the hips have turned all the way, the feet each by their own.
        assert_eq!(walk.poses[..30], walk_of(&c, 30, |_, _| {}, [Vec::new(), Vec::new()]).poses[..]);
        let last = walk.poses.len() - 1;
        assert!((wrap_angle(yaw_of_node(&walk, &c, last, 0) - hips_before) - 0.6).abs() < 1e-4);
        for (i, foot) in [3, 6].into_iter().enumerate() {
            let turned = wrap_angle(yaw_of_node(&walk, &c, last, foot) - feet_before[i]);
            assert!((turned - s.foot_turn_rad[i]).abs() < 1e-3, "foot {foot}: {turned}");
            let after = node_track(&walk, &c, foot);
            let moved = after.iter().zip(&ankles[i]).map(|(a, b)| a.distance(*b)).fold(0.0, f32::max);
            // Within a millimetre: each frame solves the leg anew from the turned hips, and the shortest-arc
            // rotations of the IK in f32 leave 0.2 mm here.
            assert!(moved < 1e-3, "ankle {foot} moved {moved} m");
        }
        // Halfway through the settle (its smoothstep at 0.5), the hips are halfway round.
        let half = wrap_angle(yaw_of_node(&walk, &c, 60, 0) - hips_before);
        assert!((half - 0.3).abs() < 1e-4, "{half}");
    }

    #[test]
    fn a_foot_is_corrected_onto_its_end_yaw_only_with_a_toe_and_within_reach() {
        let c = legged();
        let walk = walk_of(&c, 10, |_, _| {}, [Vec::new(), Vec::new()]);
        assert_eq!(foot_correction(&walk, &c, Side::Left, 0.2, Some(1.0)), 0.0, "no toe");
        // The left "toe" a node straight ahead (+z) of the ankle: yaw of +z is the yaw the foot points at.
        let mut toed = walk.clone();
        toed.toes = [Some(6), None];
        toed.legs[0][2] = 0;
        let v = c.world_from_nodes(&toed.poses[0], Mat4::IDENTITY);
        let d = v[6].w_axis.truncate() - v[0].w_axis.truncate();
        let now = yaw_of(glam::Vec2::new(d.x, d.z));
        let small = foot_correction(&toed, &c, Side::Left, 0.1, Some(now + 0.3));
        assert!((small - 0.2).abs() < 1e-5, "{small}");
        let big = foot_correction(&toed, &c, Side::Left, 0.0, Some(now + MOST_FOOT_CORRECTION_RAD + 0.05));
        assert_eq!(big, 0.0, "beyond MOST_FOOT_CORRECTION_RAD the toe bone is not the foot's direction");
    }
}
