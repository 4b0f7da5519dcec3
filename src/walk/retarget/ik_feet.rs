//! Feet that are not in their leg's chain: IK controls. Rigs made for animating by hand often keep the foot bone
//! beside the body as a child of the root (`FootL` beside `Body`, carrying the foot's mesh), the leg chain ending in a
//! joint of its own at the ankle (`LowerLegL_end`), with a pole target beside for the knee; the animator's IK
//! constraint, which glTF does not carry, held them together. Driven as if it were in the chain, such a foot stood
//! where it was modelled while the body walked away (half a metre under the floor, with perfect scores).
//!
//! Such a foot is treated as the IK target it is: for the stitch it is hung on the joint that ends its leg's chain
//! (the lower leg's descendant nearest it), where it stays at its rest offset, so the foot locks and leg IK place it
//! where the planned ankle stands and solve the leg chain to its end; the poses are then written back in the file's
//! own hierarchy, the foot placed under its real parent where the walk put it. A foot with no joint below its knee
//! to hang on, or one far from where its leg ends, is refused with the joints named.

use glam::Mat4;

use crate::motion::feet::Side;
use crate::walk::Walk;
use crate::walk::character::{Character, Transform};
use crate::walk::retarget::bonemap::{BoneMap, Role};
use crate::walk::retarget::error::RetargetError;

/// Farther from the end of its leg's chain than this part of the shin (knee to chain end), a foot is not where that
/// leg ends.
const MOST_OFFSET_OF_SHIN: f32 = 0.5;

/// A foot outside its leg's chain, and the joint it is hung on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IkFoot {
    /// The side.
    pub side: Side,
    /// The foot node (its role's joint).
    pub foot: usize,
    /// The lower leg node.
    pub lower: usize,
    /// The node that ends the leg's chain below the knee, where the foot is hung.
    pub end: usize,
}

/// Per side, the foot that is not below its lower leg, with the joint that ends that leg's chain; an error naming the
/// joints where no joint below the knee is near enough to the foot to hang it on.
pub fn ik_feet(character: &Character, map: &BoneMap) -> Result<[Option<IkFoot>; 2], RetargetError> {
    let rest = character.world_from_nodes(&character.rest_pose(), Mat4::IDENTITY);
    let at = |n: usize| rest[n].w_axis.truncate();
    let bones = character.bone_nodes();
    let parts = &character.joints[character.skin_joint_count.min(character.joints.len())..];
    let mut out = [None, None];
    for side in [Side::Left, Side::Right] {
        let [_, lower_role, foot_role, _] = Role::leg(side);
        let (Some(lower), Some(foot)) = (map.get(lower_role), map.get(foot_role)) else { continue };
        let below = character.node_and_below(lower);
        if below[foot] {
            continue;
        }
        let name = |n: usize| character.node_label(n);
        // The chain's end: a node below the knee that is not a rigid mesh's own node (a part, not a joint).
        let end = (0..character.nodes.len())
            .filter(|&n| below[n] && n != lower && (bones[n] || !parts.contains(&n)))
            .min_by(|&a, &b| at(a).distance(at(foot)).total_cmp(&at(b).distance(at(foot))));
        let refuse = |why: String| RetargetError::FootOffChain {
            what: character.path.display().to_string(),
            side: side.name(),
            reason: format!(
                "'{}' is not below its lower leg '{}' (an IK control?), and {why}",
                name(foot),
                name(lower)
            ),
        };
        let Some(end) = end else {
            return Err(refuse(format!("nothing below '{}' marks where that leg ends", name(lower))));
        };
        let (offset_m, shin_m) = (at(end).distance(at(foot)), at(end).distance(at(lower)));
        if offset_m > MOST_OFFSET_OF_SHIN * shin_m {
            return Err(refuse(format!(
                "it stands {offset_m:.2} m from '{}', where that leg ends ({shin_m:.2} m below the knee)",
                name(end)
            )));
        }
        out[side.index()] = Some(IkFoot { side, foot, lower, end });
    }
    Ok(out)
}

/// What `--print-bone-map` adds about the feet: each foot taken as an IK control, or why it cannot be; empty where
/// both feet are in their legs' chains.
pub fn describe_feet(character: &Character, map: &BoneMap) -> String {
    match ik_feet(character, map) {
        Err(e) => format!("  refused: {e}\n"),
        Ok(feet) => feet
            .iter()
            .flatten()
            .map(|f| {
                let upper = map.get(Role::leg(f.side)[0]).map_or_else(String::new, |u| character.node_label(u));
                format!(
                    "  {} is an IK control: '{}' is not below '{}'; it is placed where the planned ankle stands and \
                     the leg '{upper}' → '{}' is solved to '{}'\n",
                    Role::leg(f.side)[2].name(),
                    character.node_label(f.foot),
                    character.node_label(f.lower),
                    character.node_label(f.lower),
                    character.node_label(f.end),
                )
            })
            .collect(),
    }
}

/// The character with its IK-control feet hung on their legs' chains, for stitching, and the way back.
pub struct Rechained {
    /// The character as stitched: the same nodes, each foot a child of its chain's end, parents first.
    pub character: Character,
    /// The bone map on its nodes.
    pub map: BoneMap,
    /// Per node of `character`, the file's node (the real character's index).
    to_real: Vec<usize>,
    /// Per real node, its index in `character`.
    to_chained: Vec<usize>,
    /// The real feet that were moved.
    moved: Vec<usize>,
}

impl Rechained {
    /// `character` with each of `feet` hung on its chain's end at the place it rests; `map` carried over.
    pub fn new(character: &Character, map: &BoneMap, feet: &[Option<IkFoot>; 2]) -> Self {
        let count = character.nodes.len();
        let mut parent: Vec<Option<usize>> = character.nodes.iter().map(|n| n.parent).collect();
        let rest_world = character.world_from_nodes(&character.rest_pose(), Mat4::IDENTITY);
        let mut rest = character.rest_pose();
        for f in feet.iter().flatten() {
            parent[f.foot] = Some(f.end);
            rest[f.foot] = Transform::from_matrix(rest_world[f.end].inverse() * rest_world[f.foot]);
        }
        // Parents first again: a foot listed before its new parent goes after it, with what hangs below it.
        let mut children = vec![Vec::new(); count];
        for (n, p) in parent.iter().enumerate() {
            if let Some(p) = p {
                children[*p].push(n);
            }
        }
        let mut to_real = Vec::with_capacity(count);
        let mut stack: Vec<usize> = (0..count).rev().filter(|&n| parent[n].is_none()).collect();
        while let Some(n) = stack.pop() {
            to_real.push(n);
            stack.extend(children[n].iter().rev());
        }
        let mut to_chained = vec![0; count];
        for (k, &r) in to_real.iter().enumerate() {
            to_chained[r] = k;
        }
        let mut chained = character.clone();
        chained.nodes = to_real
            .iter()
            .map(|&r| {
                let mut node = character.nodes[r].clone();
                node.parent = parent[r].map(|p| to_chained[p]);
                node.rest = rest[r];
                node
            })
            .collect();
        chained.joints = character.joints.iter().map(|&j| to_chained[j]).collect();
        chained.gltf_order = to_real.iter().map(|&r| character.gltf_order[r]).collect();
        // Its own animations are not stitched; they would need their nodes renumbered.
        chained.animations = Vec::new();
        let map = BoneMap { joints: map.joints.iter().map(|(&role, &j)| (role, to_chained[j])).collect() };
        let moved = feet.iter().flatten().map(|f| f.foot).collect();
        Self { character: chained, map, to_real, to_chained, moved }
    }

    /// A walk stitched on [`Rechained::character`] as a walk of `real`: every node's local transform in the file's
    /// own hierarchy, a moved foot placed under its real parent where the walk put it.
    pub fn walk_back(&self, walk: Walk, real: &Character) -> Walk {
        let poses = walk
            .poses
            .iter()
            .map(|pose| {
                let world = self.character.world_from_nodes(pose, walk.world_from_model);
                (0..real.nodes.len())
                    .map(|r| {
                        let k = self.to_chained[r];
                        if !self.moved.contains(&r) {
                            return pose[k];
                        }
                        let parent = real.nodes[r].parent.map_or(walk.world_from_model, |p| world[self.to_chained[p]]);
                        Transform::from_matrix(parent.inverse() * world[k])
                    })
                    .collect::<Vec<Transform>>()
            })
            .collect();
        let real_of = |k: usize| self.to_real[k];
        Walk { poses, legs: walk.legs.map(|leg| leg.map(real_of)), toes: walk.toes.map(|t| t.map(real_of)), ..walk }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// The feet and a pole target children of a root, listed before the hips; per side thigh, shin and the shin's
    /// end joint, the left foot `end_offset` m beside its shin's end.
    fn ik_rig(end_offset: f32) -> (Character, BoneMap) {
        let names = [
            "Root",
            "FootL",
            "FootR",
            "PoleTargetL",
            "Hips",
            "UpperLegL",
            "LowerLegL",
            "LowerLegL_end",
            "UpperLegR",
            "LowerLegR",
            "LowerLegR_end",
        ];
        let parents = [None, Some(0), Some(0), Some(0), Some(0), Some(4), Some(5), Some(6), Some(4), Some(8), Some(9)];
        let t = [
            Vec3::ZERO,
            Vec3::new(0.1 + end_offset, 0.05, 0.0),
            Vec3::new(-0.1, 0.05, 0.0),
            Vec3::new(0.1, 0.5, 0.4),
            Vec3::new(0.0, 0.9, 0.0),
            Vec3::new(0.1, 0.0, 0.0),
            Vec3::new(0.0, -0.45, 0.0),
            Vec3::new(0.0, -0.4, 0.0),
            Vec3::new(-0.1, 0.0, 0.0),
            Vec3::new(0.0, -0.45, 0.0),
            Vec3::new(0.0, -0.4, 0.0),
        ];
        let c = Character::from_joints(&names, &parents, &t, "ik.glb");
        let map = crate::walk::retarget::character_map(&c, None).expect("maps");
        (c, map)
    }

    #[test]
    fn a_foot_beside_the_body_hangs_on_its_chain_end_and_comes_back_in_place() {
        let (c, map) = ik_rig(0.0);
        let feet = ik_feet(&c, &map).expect("IK feet");
        let label = |n: Option<usize>| n.map(|n| c.nodes[n].name.clone());
        assert_eq!(feet.map(|f| label(f.map(|f| f.end))), [Some("LowerLegL_end".into()), Some("LowerLegR_end".into())]);
        let re = Rechained::new(&c, &map, &feet);
        // Parents first, the feet now below their shins.
        for (k, n) in re.character.nodes.iter().enumerate() {
            assert!(n.parent.is_none_or(|p| p < k), "{} before its parent", n.name);
        }
        let foot = re.map.get(Role::LeftFoot).expect("mapped");
        assert_eq!(re.character.nodes[re.character.nodes[foot].parent.expect("hung")].name, "LowerLegL_end");
        // The same rest pose in the world as the file's.
        let real = c.world_from_nodes(&c.rest_pose(), Mat4::IDENTITY);
        let chained = re.character.world_from_nodes(&re.character.rest_pose(), Mat4::IDENTITY);
        for (k, &r) in re.to_real.iter().enumerate() {
            assert!(chained[k].abs_diff_eq(real[r], 1e-5), "{}", c.nodes[r].name);
        }
        // A bent knee carries the foot, and the walk written back puts the file's foot node there.
        let mut pose = re.character.rest_pose();
        pose[re.map.get(Role::LeftLowerLeg).expect("knee")].rotation = glam::Quat::from_rotation_x(-1.0);
        let legs = [Side::Left, Side::Right].map(|s| {
            let [u, l, f, _] = Role::leg(s).map(|r| re.map.get(r).unwrap_or(0));
            [u, l, f]
        });
        let walk = Walk {
            fps: 60.0,
            poses: vec![pose.clone()],
            world_from_model: Mat4::IDENTITY,
            seams: Vec::new(),
            planted: [Vec::new(), Vec::new()],
            legs,
            toes: [None, None],
            ankle_height_m: [0.05; 2],
            start_s: 0.0,
        };
        let moved = re.character.world_from_nodes(&pose, Mat4::IDENTITY)[foot].w_axis;
        assert!(moved.z.abs() > 0.2, "the bent knee swung the foot: {moved}");
        let back = re.walk_back(walk, &c);
        let real_foot = map.get(Role::LeftFoot).expect("foot");
        assert!(c.world_from_nodes(&back.poses[0], Mat4::IDENTITY)[real_foot].w_axis.abs_diff_eq(moved, 1e-5));
        assert_eq!(back.legs[0][2], real_foot, "legs name the file's nodes");
    }

    #[test]
    fn a_foot_far_from_where_its_leg_ends_is_refused_naming_the_joints() {
        let (c, map) = ik_rig(0.5);
        let err = ik_feet(&c, &map).expect_err("the foot is half a metre from the ankle").to_string();
        assert!(err.contains("'FootL'") && err.contains("'LowerLegL'") && err.contains("'LowerLegL_end'"), "{err}");
        assert!(describe_feet(&c, &map).contains("refused"), "{}", describe_feet(&c, &map));
        let (c, map) = ik_rig(0.0);
        let text = describe_feet(&c, &map);
        assert!(text.contains("left_foot is an IK control: 'FootL' is not below 'LowerLegL'"), "{text}");
        assert!(text.contains("solved to 'LowerLegR_end'"), "{text}");
    }
}
