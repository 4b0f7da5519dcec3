//! Two-bone leg IK in world space, and writing a leg solved in the world back into a pose's local transforms. The
//! foot locks ([`crate::walk::lock`]) and the turn in place ([`crate::walk::turn`]) solve every leg through here.

use glam::{Mat4, Quat, Vec3};

use crate::walk::character::{Character, Transform};

/// Two-bone IK in world space: new matrices for upper leg, lower leg and foot so the ankle reaches `target`, the knee
/// staying in the plane of hip, knee and ankle, bent forwards (`right` is the body's right, e.g. left hip to right
/// hip), and the foot keeping its world orientation.
pub fn two_bone_ik(upper: Mat4, lower: Mat4, foot: Mat4, target: Vec3, right: Vec3) -> (Mat4, Mat4, Mat4) {
    let (h, k, a) = (upper.w_axis.truncate(), lower.w_axis.truncate(), foot.w_axis.truncate());
    let (l1, l2) = (h.distance(k), k.distance(a));
    let to_target = target - h;
    let d = to_target.length().clamp((l1 - l2).abs() + 1e-4, l1 + l2 - 1e-4);
    let dir = to_target.normalize_or(a - h);
    let cos_hip = ((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d)).clamp(-1.0, 1.0);
    // The bend direction: the leg's plane turned onto the new hip-target line (the knee keeps its hinge axis).
    // Projecting the old knee onto the new line instead flips the knee to the other side whenever the target
    // swings past it (a lock holding the foot back at lift-off), a jump of a shin's length in one frame.
    // Knees bend forwards: the hinge points to the body's right. Near a straight leg the captured hinge is noise (its
    // sign flips as the knee straightens past the hip-ankle line) and the knee would jump to the other side, 0.31 m in
    // one frame on CMU 131's skeleton walking a Bandai step; there the body's right is the hinge.
    let hinge = (a - h).cross(k - h);
    let hinge = if hinge.length() > 1e-2 * l1 * (l1 + l2) { hinge * hinge.dot(right).signum() } else { right };
    let bend = hinge.normalize_or(Vec3::Z).cross(dir);
    let bend = bend.normalize_or((k - h).cross(Vec3::Y).cross(dir).normalize_or(Vec3::Z));
    let knee = h + l1 * (cos_hip * dir + (1.0 - cos_hip * cos_hip).max(0.0).sqrt() * bend);
    let about =
        |pivot: Vec3, q: Quat| Mat4::from_translation(pivot) * Mat4::from_quat(q) * Mat4::from_translation(-pivot);
    let r1 = about(h, Quat::from_rotation_arc((k - h).normalize_or(Vec3::NEG_Y), (knee - h).normalize_or(Vec3::NEG_Y)));
    let (upper2, lower1, foot1) = (r1 * upper, r1 * lower, r1 * foot);
    let reach = h + dir * d;
    let a1 = foot1.w_axis.truncate();
    let r2 = about(
        knee,
        Quat::from_rotation_arc((a1 - knee).normalize_or(Vec3::NEG_Y), (reach - knee).normalize_or(Vec3::NEG_Y)),
    );
    let lower2 = r2 * lower1;
    let (scale, rotation, _) = foot.to_scale_rotation_translation();
    let foot2 = Mat4::from_scale_rotation_translation(scale, rotation, (r2 * foot1).w_axis.truncate());
    (upper2, lower2, foot2)
}

/// World matrix of `node`'s parent when `top` (an ancestor of `node`) is at `top_world` and the joints between keep
/// their local transforms in `pose`.
fn segment_world(character: &Character, pose: &[Transform], top: usize, top_world: Mat4, node: usize) -> Mat4 {
    let mut chain = Vec::new();
    let mut j = character.nodes[node].parent;
    while let Some(p) = j
        && p != top
    {
        chain.push(p);
        j = character.nodes[p].parent;
    }
    chain.iter().rev().fold(top_world, |world, &p| world * pose[p].matrix())
}

/// Writes a leg solved in world space (upper, lower, foot, as [`two_bone_ik`] gives them) into `pose` as local
/// transforms; `parent` is the upper leg's parent in the world. Twist or deform segments between thigh, shin and foot
/// (Rigify's DEF-thigh.L.001) keep their local transforms and carry the bone below them.
pub(crate) fn set_leg(
    character: &Character,
    pose: &mut [Transform],
    parent: Mat4,
    leg: [usize; 3],
    solved: (Mat4, Mat4, Mat4),
) {
    let ([u, l, f], (nu, nl, nf)) = (leg, solved);
    pose[u] = Transform::from_matrix(parent.inverse() * nu);
    let above_lower = segment_world(character, pose, u, nu, l);
    pose[l] = Transform::from_matrix(above_lower.inverse() * nl);
    let above_foot = segment_world(character, pose, l, nl, f);
    pose[f] = Transform::from_matrix(above_foot.inverse() * nf);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A left leg facing +z: hip 0.9 m up, the knee 0.15 m forwards, the ankle below the hip, the foot turned 30°
    /// about y so its orientation can be checked; the body's right is -x.
    fn leg() -> (Mat4, Mat4, Mat4, Vec3) {
        let (hip, knee, ankle) = (Vec3::new(0.1, 0.9, 0.0), Vec3::new(0.1, 0.5, 0.15), Vec3::new(0.1, 0.1, 0.0));
        let foot = Mat4::from_rotation_translation(Quat::from_rotation_y(0.5), ankle);
        (Mat4::from_translation(hip), Mat4::from_translation(knee), foot, Vec3::NEG_X)
    }

    fn at(m: Mat4) -> Vec3 {
        m.w_axis.truncate()
    }

    #[test]
    fn a_reachable_target_is_reached_with_the_bones_kept_and_the_foot_turned_as_before() {
        let (u, l, f, right) = leg();
        let target = Vec3::new(0.2, 0.15, 0.2);
        let (u2, l2, f2) = two_bone_ik(u, l, f, target, right);
        assert!(at(f2).distance(target) < 1e-4, "{} vs {target}", at(f2));
        assert_eq!(at(u2), at(u), "the hip does not move");
        assert!((at(u2).distance(at(l2)) - at(u).distance(at(l))).abs() < 1e-5, "thigh length");
        assert!((at(l2).distance(at(f2)) - at(l).distance(at(f))).abs() < 1e-5, "shin length");
        let (_, before, _) = f.to_scale_rotation_translation();
        let (_, after, _) = f2.to_scale_rotation_translation();
        assert!(before.angle_between(after) < 1e-5, "the foot keeps its world orientation");
    }

    #[test]
    fn an_over_reach_straightens_the_leg_towards_the_target_and_stays_finite() {
        let (u, l, f, right) = leg();
        let (hip, reach) = (at(u), at(u).distance(at(l)) + at(l).distance(at(f)));
        let target = hip + Vec3::new(0.3, -2.0, 0.4);
        let (u2, l2, f2) = two_bone_ik(u, l, f, target, right);
        assert!([u2, l2, f2].iter().all(|m| m.is_finite()));
        // As far as the leg goes (short of straight by the solver's margin), on the line to the target.
        assert!((at(f2).distance(hip) - reach).abs() < 1e-3, "{} of {reach}", at(f2).distance(hip));
        let along = (at(f2) - hip).normalize().dot((target - hip).normalize());
        assert!(along > 1.0 - 1e-5, "{along}");
        // A target inside the hip (nearer than the bones' difference) is also finite, the knee folded.
        let (u3, l3, f3) = two_bone_ik(u, l, f, hip + Vec3::new(0.0, -1e-3, 0.0), right);
        assert!([u3, l3, f3].iter().all(|m| m.is_finite()));
    }

    #[test]
    fn the_knee_stays_in_the_legs_plane_and_bends_forwards() {
        let (u, l, f, right) = leg();
        // A target in the leg's own plane (x = 0.1): the knee stays in it, ahead of the hip-ankle line.
        let target = Vec3::new(0.1, 0.3, 0.1);
        let (_, l2, f2) = two_bone_ik(u, l, f, target, right);
        assert!((at(l2).x - 0.1).abs() < 1e-5, "{}", at(l2));
        let line = (at(f2) - at(u)).normalize();
        let off = at(l2) - at(u) - line * (at(l2) - at(u)).dot(line);
        assert!(off.z > 0.05, "bent forwards: {off}");
        // A straight leg has no hinge of its own: the body's right is its hinge, and the knee still goes forwards.
        let straight = Mat4::from_translation(Vec3::new(0.1, 0.5, 0.0));
        let foot = Mat4::from_translation(Vec3::new(0.1, 0.1, 0.0));
        let (_, l3, _) = two_bone_ik(u, straight, foot, Vec3::new(0.1, 0.3, 0.0), right);
        assert!(at(l3).z > 0.1 && (at(l3).x - 0.1).abs() < 1e-5, "{}", at(l3));
    }

    #[test]
    fn a_solved_leg_written_back_gives_the_same_world_matrices() {
        let c = crate::walk::test_rig::legged();
        let mut pose = c.rest_pose();
        let world = c.world_from_nodes(&pose, Mat4::IDENTITY);
        let right = at(world[4]) - at(world[1]);
        let solved = two_bone_ik(world[1], world[2], world[3], Vec3::new(0.2, 0.12, 0.1), right);
        set_leg(&c, &mut pose, world[0], [1, 2, 3], solved);
        let after = c.world_from_nodes(&pose, Mat4::IDENTITY);
        for (node, m) in [(1, solved.0), (2, solved.1), (3, solved.2)] {
            assert!(after[node].abs_diff_eq(m, 1e-5), "node {node}: {:?} vs {m:?}", after[node]);
        }
    }
}
