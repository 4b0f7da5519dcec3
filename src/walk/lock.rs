//! Foot locking: wherever a foot is planted it is held on the plan's footprint at its standing height by two-bone leg
//! IK, the hold faded in and out over a few frames at touchdown and lift-off, and no ankle goes below that height; then
//! the toes are kept above the floor (`walk::toes`).

use glam::Vec3;
use rayon::prelude::*;

use crate::motion::contact::Span;
use crate::motion::feet::Side;
use crate::planning::plan::Plan;
use crate::walk::blend::fade_weight;
use crate::walk::character::Character;
use crate::walk::ik::{set_leg, two_bone_ik};
use crate::walk::toes::{ToeGuard, ankle_height_for, foot_skin_points};
use crate::walk::{Walk, node_track};

/// Per side, where the plan puts each of its footprints and from when to when, s: a step's support foot over the
/// step, and the last step's landing foot from its end on.
pub fn footprint_times(plan: &Plan) -> [Vec<(f32, f32, glam::Vec2)>; 2] {
    let mut out = [Vec::new(), Vec::new()];
    for step in &plan.steps {
        out[step.support.side.index()].push((step.start_s, step.end_s(), step.support.position));
    }
    if let Some(last) = plan.steps.last() {
        out[last.landing.side.index()].push((last.end_s(), f32::INFINITY, last.landing.position));
    }
    out
}

/// Holds planted feet on the floor (ankle at its bind-pose height) on the plan's `footprints`, fading the hold in and
/// out over `fade` frames, and lifts any ankle that would go below that height.
pub fn lock_feet(walk: &mut Walk, character: &Character, fade: usize, footprints: &[Vec<(f32, f32, glam::Vec2)>; 2]) {
    for side in [Side::Left, Side::Right] {
        let s = side.index();
        let [u, l, f] = walk.legs[s];
        let ankle = node_track(walk, character, f);
        let floor = walk.ankle_height_m[s];
        // Each stand's lock: on the plan's footprint, where stones, stances and keep-out ground were planned for.
        // The character's own ankle stands a few centimetres from the capture's (4.4 cm on CesiumMan, its legs and
        // feet proportioned otherwise); a stand the plan has no footprint for keeps the ankle's own mean.
        let locks: Vec<(Span, Vec3, Vec3)> = walk.planted[s]
            .iter()
            .map(|span| {
                let mean = (span.start..span.end).map(|k| ankle[k]).sum::<Vec3>() / span.len().max(1) as f32;
                let middle_s = walk.start_s + 0.5 * (span.start + span.end) as f32 / walk.fps;
                let planned = footprints[s]
                    .iter()
                    .find(|(from, to, _)| (*from..=*to).contains(&middle_s))
                    .map(|&(_, _, p)| p)
                    .filter(|p| p.distance(glam::Vec2::new(mean.x, mean.z)) < FOOTPRINT_REACH_M);
                let lock = planned.map_or(Vec3::new(mean.x, floor, mean.z), |p| Vec3::new(p.x, floor, p.y));
                (*span, lock, Vec3::new(lock.x - mean.x, 0.0, lock.z - mean.z))
            })
            .collect();
        // The foot carries the offset from its own stand to the plan's through the swing, from one stand's to the
        // next's: held only while planted, it was pulled there within the lock's fade, and the seams' joint jumps
        // doubled.
        let carried = |k: usize| match locks.iter().position(|(span, _, _)| span.start > k) {
            Some(0) => locks[0].2,
            Some(i) => {
                let ((before, _, a), (after, _, b)) = (&locks[i - 1], &locks[i]);
                if k < before.end {
                    *a
                } else {
                    let t = (k + 1 - before.end) as f32 / (after.start + 1 - before.end).max(1) as f32;
                    a.lerp(*b, crate::motion::ease::smoothstep(t))
                }
            }
            None => locks.last().map_or(Vec3::ZERO, |l| l.2),
        };
        let mut targets: Vec<Vec3> = (0..ankle.len()).map(|k| ankle[k] + carried(k)).collect();
        for &(span, lock, _) in &locks {
            let (from, to) = (span.start.saturating_sub(fade), (span.end + fade).min(walk.poses.len()));
            for (k, target) in targets.iter_mut().enumerate().take(to).skip(from) {
                let w = if k < span.start {
                    fade_weight(span.start - k, fade)
                } else if k >= span.end {
                    fade_weight(k + 1 - span.end, fade)
                } else {
                    1.0
                };
                *target = target.lerp(lock, w);
            }
        }
        let heel = foot_skin_points(walk, character, f, walk.toes[s]);
        let guard = walk.toes[s].map(|toe| ToeGuard::new(walk, character, f, toe));
        let leg_and_below = character.node_and_below(u);
        // What the leg's IK and the toe guard read: the leg and what hangs from it, and both hips (the body's right).
        let mut needed = character.nodes_and_above(&[walk.legs[0][0], walk.legs[1][0]]);
        needed.iter_mut().zip(&leg_and_below).for_each(|(n, below)| *n |= below);
        let (world_from_model, legs) = (walk.world_from_model, walk.legs);
        // Frame by frame, in parallel (each frame's lock and toes depend on that frame alone): the leg solved, then
        // its toe kept above the floor, on one set of world matrices kept up to date below what turned.
        let buffer = || vec![glam::Mat4::IDENTITY; character.nodes.len()];
        walk.poses.par_iter_mut().zip(&mut targets).zip(&ankle).for_each_init(
            buffer,
            |world, ((pose, target), ankle)| {
                character.world_from_some_nodes_into(pose, world_from_model, &needed, world);
                // The leg IK keeps the foot's orientation, so the height its heel needs is known before solving.
                target.y = target.y.max(floor).max(ankle_height_for(world[f], &heel));
                if target.distance(*ankle) >= 1e-5 {
                    let right = world[legs[1][0]].w_axis.truncate() - world[legs[0][0]].w_axis.truncate();
                    let solved = two_bone_ik(world[u], world[l], world[f], *target, right);
                    let parent = character.nodes[u].parent.map_or(world_from_model, |p| world[p]);
                    set_leg(character, pose, parent, [u, l, f], solved);
                    character.update_world_below(world, pose, world_from_model, &leg_and_below);
                }
                if let Some(guard) = &guard {
                    guard.guard(character, pose, world);
                }
            },
        );
    }
}

/// Farther than this from where the character's ankle stands, m, a footprint is not the one it stands on: the
/// plan's footprints and the character's ankles differ by the proportions of the two skeletons' feet, centimetres.
const FOOTPRINT_REACH_M: f32 = 0.15;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walk::test_rig::{legged, walk_of};

    /// The rig's hips sliding 5 mm a frame along x for 60 frames, the left foot marked planted over 20..40 and the
    /// right never: a skating stance for the lock to hold.
    fn sliding(planted: Span) -> (Character, Walk) {
        let c = legged();
        let walk = walk_of(&c, 60, |k, p| p[0].translation.x = 0.005 * k as f32, [vec![planted], Vec::new()]);
        (c, walk)
    }

    const NO_FOOTPRINTS: [Vec<(f32, f32, glam::Vec2)>; 2] = [Vec::new(), Vec::new()];

    #[test]
    fn a_planted_foot_is_held_at_its_mean_and_the_hold_fades_in_and_out() {
        let span = Span { start: 20, end: 40 };
        let (c, mut walk) = sliding(span);
        let before = node_track(&walk, &c, 3);
        let fade = 6;
        lock_feet(&mut walk, &c, fade, &NO_FOOTPRINTS);
        let after = node_track(&walk, &c, 3);
        let mean = before[20..40].iter().sum::<Vec3>() / 20.0;
        let lock = Vec3::new(mean.x, 0.1, mean.z);
        for (k, a) in after.iter().enumerate().take(40).skip(20) {
            assert!(a.distance(lock) < 1e-4, "frame {k}: {a} held at {lock}");
        }
        // Outside the span the hold eases off by `fade_weight`, and further out the foot moves as captured.
        for k in (span.start - fade..span.start).chain(span.end..span.end + fade) {
            let w =
                if k < span.start { fade_weight(span.start - k, fade) } else { fade_weight(k + 1 - span.end, fade) };
            let wanted = before[k].lerp(lock, w);
            assert!(after[k].distance(wanted) < 1e-4, "frame {k}: {} not {wanted} (w {w})", after[k]);
            assert!(w > 0.0 && w < 1.0, "frame {k}: {w}");
        }
        for k in (0..span.start - fade).chain(span.end + fade..60) {
            assert!(after[k].distance(before[k]) < 1e-5, "frame {k} moved: {} from {}", after[k], before[k]);
        }
        // The right foot, never planted, is untouched.
        assert_eq!(node_track(&walk, &c, 6), node_track(&sliding(span).1, &c, 6));
    }

    #[test]
    fn a_footprint_within_reach_is_where_the_foot_stands_and_the_swing_carries_the_offset() {
        let span = Span { start: 20, end: 40 };
        let (c, mut walk) = sliding(span);
        let before = node_track(&walk, &c, 3);
        let mean = before[20..40].iter().sum::<Vec3>() / 20.0;
        // The plan's footprint 5 cm to the side of where the character's ankle stands, over the whole walk.
        let print = glam::Vec2::new(mean.x, mean.z + 0.05);
        lock_feet(&mut walk, &c, 6, &[vec![(0.0, 1.0, print)], Vec::new()]);
        let after = node_track(&walk, &c, 3);
        assert!(after[30].distance(Vec3::new(print.x, 0.1, print.y)) < 1e-4, "{}", after[30]);
        // Before the only stand the foot already carries its offset onto the footprint.
        assert!((after[0].z - before[0].z - 0.05).abs() < 1e-4, "{} {}", after[0], before[0]);
        // A footprint farther than FOOTPRINT_REACH_M is another stand's: the foot keeps its own mean.
        let (c, mut walk) = sliding(span);
        let far = glam::Vec2::new(mean.x, mean.z + FOOTPRINT_REACH_M + 0.01);
        lock_feet(&mut walk, &c, 6, &[vec![(0.0, 1.0, far)], Vec::new()]);
        assert!(node_track(&walk, &c, 3)[30].distance(Vec3::new(mean.x, 0.1, mean.z)) < 1e-4);
    }

    #[test]
    fn an_ankle_below_its_standing_height_is_lifted_to_it() {
        let c = legged();
        // The hips 5 cm low: the ankles would stand 5 cm under their height of 0.1 m.
        let mut walk = walk_of(&c, 10, |_, p| p[0].translation.y -= 0.05, [Vec::new(), Vec::new()]);
        lock_feet(&mut walk, &c, 6, &NO_FOOTPRINTS);
        for node in [3, 6] {
            assert!(node_track(&walk, &c, node).iter().all(|a| (a.y - 0.1).abs() < 1e-4), "node {node}");
        }
    }

    #[test]
    fn footprints_are_the_supports_over_their_steps_and_the_last_landing_from_its_end_on() {
        let step = crate::planning::plan::PlannedStep::along_x;
        let plan = Plan { steps: vec![step(0, Side::Right), step(1, Side::Left)], ..Plan::default() };
        let [left, right] = footprint_times(&plan);
        let end = plan.steps[1].end_s();
        assert_eq!(left, [(0.0, 0.5, glam::Vec2::ZERO), (end, f32::INFINITY, glam::Vec2::new(1.0, 0.0))]);
        assert_eq!(right, [(0.5, end, glam::Vec2::new(0.5, 0.0))]);
    }
}
