//! Foot locking: wherever a foot is planted it is held on the plan's footprint at its standing height by two-bone leg
//! IK, the hold faded in and out over a few frames at touchdown and lift-off, and no ankle goes below that height; then
//! the toes are kept above the floor (`walk::toes`).

use glam::{Mat4, Vec3};
use rayon::prelude::*;

use crate::motion::contact::Span;
use crate::motion::feet::Side;
use crate::planning::plan::Plan;
use crate::walk::blend::fade_weight;
use crate::walk::character::{Character, Transform};
use crate::walk::ik::{set_leg, two_bone_ik};
use crate::walk::toes::{ToeGuard, ankle_height_for, foot_skin_points};
use crate::walk::{Walk, node_tracks};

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
    let [left, right] = node_tracks(walk, character, [walk.legs[0][2], walk.legs[1][2]]);
    let holds = [(Side::Left, left), (Side::Right, right)]
        .map(|(side, ankle)| Hold::new(walk, character, side, ankle, fade, &footprints[side.index()]));
    // What the legs' IK and the toe guards read: the legs and what hangs from them, and the hips above.
    let mut needed = character.nodes_and_above(&[walk.legs[0][0], walk.legs[1][0]]);
    for hold in &holds {
        needed.iter_mut().zip(&hold.leg_and_below).for_each(|(n, below)| *n |= below);
    }
    let world_from_model = walk.world_from_model;
    // Frame by frame, in parallel (each frame's locks and toes depend on that frame alone), on one set of world
    // matrices per frame kept up to date below what turned: the left leg solved and its toe kept above the floor,
    // then the right (which nothing on the left moves), as when each side had a pass of its own.
    let buffer = || vec![Mat4::IDENTITY; character.nodes.len()];
    walk.poses.par_iter_mut().enumerate().for_each_init(buffer, |world, (k, pose)| {
        character.world_from_some_nodes_into(pose, world_from_model, &needed, world);
        for hold in &holds {
            hold.hold(character, k, pose, world, world_from_model);
        }
    });
}

/// One foot's lock over a walk: where its ankle is to be in every frame, and what its frames need to get it there.
struct Hold {
    /// Upper leg, lower leg, foot.
    leg: [usize; 3],
    /// Both upper legs, left and right: the body's right is from one to the other.
    hips: [usize; 2],
    floor: f32,
    /// The ankle as stitched, and where it is held, per frame.
    ankle: Vec<Vec3>,
    targets: Vec<Vec3>,
    heel: Vec<(Vec3, f32)>,
    guard: Option<ToeGuard>,
    leg_and_below: Vec<bool>,
}

impl Hold {
    /// The lock of `side`'s foot, whose ankle goes through `ankle` as stitched, on the plan's `footprints` for it.
    fn new(
        walk: &Walk,
        character: &Character,
        side: Side,
        ankle: Vec<Vec3>,
        fade: usize,
        footprints: &[(f32, f32, glam::Vec2)],
    ) -> Self {
        let s = side.index();
        let [u, _, f] = walk.legs[s];
        let floor = walk.ankle_height_m[s];
        // Each stand's lock: on the plan's footprint, where stones, stances and keep-out ground were planned for.
        // The character's own ankle stands a few centimetres from the capture's (4.4 cm on CesiumMan, its legs and
        // feet proportioned otherwise); a stand the plan has no footprint for keeps the ankle's own mean.
        let locks: Vec<(Span, Vec3, Vec3)> = walk.planted[s]
            .iter()
            .map(|span| {
                let mean = (span.start..span.end).map(|k| ankle[k]).sum::<Vec3>() / span.len().max(1) as f32;
                let middle_s = walk.start_s + 0.5 * (span.start + span.end) as f32 / walk.fps;
                let planned = footprints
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
        Self {
            leg: walk.legs[s],
            hips: [walk.legs[0][0], walk.legs[1][0]],
            floor,
            ankle,
            targets,
            heel: foot_skin_points(walk, character, f, walk.toes[s]),
            guard: walk.toes[s].map(|toe| ToeGuard::new(walk, character, f, toe)),
            leg_and_below: character.node_and_below(u),
        }
    }

    /// Frame `k`: the leg solved onto its target, then its toe kept above the floor; `world` (of `pose`) kept up to
    /// date.
    fn hold(
        &self,
        character: &Character,
        k: usize,
        pose: &mut [Transform],
        world: &mut [Mat4],
        world_from_model: Mat4,
    ) {
        let [u, l, f] = self.leg;
        let (Some(&ankle), Some(&target)) = (self.ankle.get(k), self.targets.get(k)) else { return };
        // The leg IK keeps the foot's orientation, so the height its heel needs is known before solving.
        let target = Vec3 { y: target.y.max(self.floor).max(ankle_height_for(world[f], &self.heel)), ..target };
        if target.distance(ankle) >= 1e-5 {
            let right = world[self.hips[1]].w_axis.truncate() - world[self.hips[0]].w_axis.truncate();
            let solved = two_bone_ik(world[u], world[l], world[f], target, right);
            let parent = character.nodes[u].parent.map_or(world_from_model, |p| world[p]);
            set_leg(character, pose, parent, [u, l, f], solved);
            character.update_world_below(world, pose, world_from_model, &self.leg_and_below);
        }
        if let Some(guard) = &self.guard {
            guard.guard(character, pose, world);
        }
    }
}

/// Farther than this from where the character's ankle stands, m, a footprint is not the one it stands on: the
/// plan's footprints and the character's ankles differ by the proportions of the two skeletons' feet, centimetres.
const FOOTPRINT_REACH_M: f32 = 0.15;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walk::node_track;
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
