//! The solver: each mapped target bone turned so that a frame of two of its world vectors in the bind pose lands on
//! the same frame built from the source's animated joint positions (see [`crate::walk::retarget`]).

use glam::{Mat3, Mat4, Quat, Vec3};

use crate::motion::feet::Side;
use crate::motion::skeleton::Skeleton;
use crate::walk::character::{Character, Transform};
use crate::walk::retarget::bonemap::{BoneMap, Role};
use crate::walk::retarget::checks::{check_target, leg_length, require_legs};
use crate::walk::retarget::error::RetargetError;

/// The orthonormal frame of `up` and `across` (across made square to up).
fn basis(up: Vec3, across: Vec3) -> Mat3 {
    let u = up.normalize_or(Vec3::Y);
    let f = across.cross(u).normalize_or(u.any_orthonormal_vector());
    let a = u.cross(f);
    Mat3::from_cols(a, u, f)
}

/// The rotation taking the frame (`a_up`, `a_across`) onto (`b_up`, `b_across`), the first given as
/// `basis(a_up, a_across).transpose()`: a retargeter makes that once per bone, from the bind pose.
fn aligned_from(from_frame: Mat3, b_up: Vec3, b_across: Vec3) -> Quat {
    Quat::from_mat3(&(basis(b_up, b_across) * from_frame)).normalize()
}

/// A second axis for a bone's frame.
#[derive(Clone, Copy, Debug)]
enum Second {
    /// The body's left: left minus right joint.
    Across(usize, usize),
    /// A hinge: the normal of (a→b, b→c), leaning on the body's left where the limb is straight.
    Hinge(usize, usize, usize, usize, usize),
    /// An arm's hinge: the normal of (shoulder→elbow, elbow→wrist), leaning on the normal the elbow would have bent
    /// forward (shoulder→elbow × the chest's forward, that from left and right arm, chest and neck), so a straight
    /// arm, hanging or held out, has a frame too. Arms once took the chest's forward alone as the second axis, and a
    /// forearm or upper arm pointing forward (a bent elbow, a crouch) spun half a turn about itself between frames:
    /// CMU subject 131's forearms turned up to 174° in a frame on CesiumMan.
    Elbow { shoulder: usize, elbow: usize, wrist: Option<usize>, left: usize, right: usize, chest: usize, neck: usize },
}

impl Second {
    fn vector(self, p: &[Vec3]) -> Vec3 {
        match self {
            Second::Across(l, r) => p[l] - p[r],
            Second::Hinge(a, b, c, l, r) => {
                let n = (p[b] - p[a]).normalize_or_zero().cross((p[c] - p[b]).normalize_or_zero());
                n + 0.15 * (p[l] - p[r]).normalize_or_zero()
            }
            Second::Elbow { shoulder, elbow, wrist, left, right, chest, neck } => {
                let forward = (p[left] - p[right]).cross(p[neck] - p[chest]).normalize_or_zero();
                let upper = (p[elbow] - p[shoulder]).normalize_or_zero();
                let bend = wrist.map_or(Vec3::ZERO, |w| upper.cross((p[w] - p[elbow]).normalize_or_zero()));
                bend + 0.15 * upper.cross(forward).normalize_or_zero()
            }
        }
    }
}

/// How one target bone follows the source.
#[derive(Clone, Copy, Debug)]
struct Follow {
    /// Source joints the bone runs between, and its second axis, in source indices.
    source: (usize, usize, Second),
    /// The same in target node indices (for the bind pose).
    target: (usize, usize, Second),
    /// Turn of the source direction about its own level cross axis where it stands flat, rad: a foot's pitch at rest
    /// differs between skeletons (an ankle high above a short foot points its foot→toe bone steeply down), so the
    /// source foot's flat pitch is mapped to the target's flat pitch, not copied; elsewhere 0.
    pitch: f32,
    /// The source foot's flat pitch, rad below the horizontal: from it down to straight down the turn eases to
    /// nothing ([`pitch_turn`]).
    flat: f32,
}

/// How far a source foot pitched `pitch` rad below the horizontal is turned, for a foot whose flat pitch `flat` is
/// turned by `turn`: all of it from flat up (a heel strike), less and less down to none at straight down, so a
/// vertical source foot stays vertical. Added at toe-off, the whole turn took CesiumMan's foot past vertical (its toe
/// behind its ankle), and the foot flipped 50° from one frame to the next where it came back.
fn pitch_turn(pitch: f32, flat: f32, turn: f32) -> f32 {
    let down = std::f32::consts::FRAC_PI_2;
    if pitch <= flat || flat >= down { turn } else { turn * ((down - pitch) / (down - flat)).max(0.0) }
}

/// Precomputed matching of one source skeleton onto one character.
pub struct Retargeter {
    /// Per target node, how it follows the source (None: keeps its bind pose under its parent).
    follow: Vec<Option<Follow>>,
    /// Target bind pose (local) and world rotations under `world_from_model`.
    rest: Vec<Transform>,
    /// `rest` as matrices, made once: every frame starts from them.
    rest_matrices: Vec<Mat4>,
    rest_world_rotation: Vec<Quat>,
    rest_positions: Vec<Vec3>,
    /// Per target node that follows, its bind-pose frame (transposed, as [`aligned_from`] takes it); else identity.
    rest_frames: Vec<Mat3>,
    /// Where the character's model space sits: lifted so its bind pose stands on the floor.
    pub world_from_model: Mat4,
    /// Target hips node and source hips joint.
    hips: (usize, usize),
    /// The target node that carries the body's translation: the hips, or where the spine does not hang from them
    /// (CC_Base's spine hangs from `CC_Base_Hip`, the pelvis's parent) the lowest node above both. Moving only the
    /// pelvis left CC_Base's upper body standing at the start while its legs walked away.
    carrier: usize,
    /// Target legs' nodes: upper, lower, foot per side.
    pub legs: [[usize; 3]; 2],
    /// Target toes per side, where mapped.
    pub toes: [Option<usize>; 2],
    /// Height of each target ankle above the floor in the bind pose, m.
    pub ankle_height_m: [f32; 2],
    /// Target leg length (hip to knee to ankle) in the bind pose, m.
    pub target_leg_m: f32,
}

/// The axis a foot pointing along `direction` is pitched about: its own level cross axis (on the body's left side of
/// it, `across`), coming round to `across` as the foot points straight down or across the body.
fn pitch_axis(direction: Vec3, across: Vec3) -> Vec3 {
    let across = across.normalize_or(Vec3::X);
    let level = Vec3::Y.cross(direction);
    let (Some(unit), Some(d)) = (level.try_normalize(), direction.try_normalize()) else { return across };
    let side = unit.dot(across);
    let own = if side < 0.0 { -unit } else { unit };
    // Trusted fully while the foot is within about 70° of level and 60° of the body's forward.
    let h = Vec3::new(d.x, 0.0, d.z).length();
    let trust =
        crate::motion::ease::smoothstep((h - 0.15) / 0.2) * crate::motion::ease::smoothstep((side.abs() - 0.2) / 0.3);
    (own * trust + across * (1.0 - trust)).normalize_or(across)
}

/// The scale and translation of `m`, as [`Mat4::to_scale_rotation_translation`] gives them (the same operations),
/// without the rotation a frame of the solver has no use for.
fn scale_translation(m: &Mat4) -> (Vec3, Vec3) {
    let r = glam::Mat3A::from_mat4(*m);
    let det = r.determinant();
    (Vec3::new(r.x_axis.length() * det.signum(), r.y_axis.length(), r.z_axis.length()), m.w_axis.truncate())
}

/// How far `v` points below the horizontal, rad.
pub fn pitch_of(v: Vec3) -> f32 {
    (-v.y / v.length().max(1e-9)).clamp(-1.0, 1.0).asin()
}

/// The child of `ancestor` on the way down to `joint` (`joint` itself if it is a direct child).
fn child_toward(parents: &[Option<usize>], ancestor: usize, mut joint: usize) -> usize {
    while let Some(p) = parents[joint] {
        if p == ancestor {
            return joint;
        }
        joint = p;
    }
    joint
}

/// The bones to follow and their axes, for a skeleton mapped by `m`; `None` for roles it cannot place.
fn plan_bones(m: &BoneMap, parents: &[Option<usize>], at_parent: &[bool]) -> Vec<(Role, usize, usize, Second)> {
    use Role::*;
    let g = |r: Role| m.get(r);
    let mut out = Vec::new();
    let (Some(lu), Some(ru)) = (g(LeftUpperLeg), g(RightUpperLeg)) else { return out };
    let across_legs = Second::Across(lu, ru);
    let arms = (g(LeftUpperArm), g(RightUpperArm));
    let across_arms = match arms {
        (Some(l), Some(r)) => Second::Across(l, r),
        _ => across_legs,
    };
    // The hips' and chest's own across axes come from their direct children towards the limbs, which move with
    // them alone (a CMU pelvis has LHipJoint between it and the thigh, and that joint moves too); a child sitting
    // exactly at its parent (CMU's LHipJoint has a zero offset) gives no direction, so the next joint down does.
    let apart = |from: usize, toward: usize| {
        let mut c = child_toward(parents, from, toward);
        while at_parent[c] && c != toward {
            c = child_toward(parents, c, toward);
        }
        c
    };
    let own_across = |root: Option<usize>, l: usize, r: usize| match root {
        Some(h) => Second::Across(apart(h, l), apart(h, r)),
        None => Second::Across(l, r),
    };
    let hips_across = own_across(g(Hips), lu, ru);
    let chest_across = match arms {
        (Some(l), Some(r)) => own_across(g(Chest), g(LeftShoulder).unwrap_or(l), g(RightShoulder).unwrap_or(r)),
        _ => across_arms,
    };
    let mut push = |role: Role, to: Option<usize>, second: Second| {
        if let (Some(from), Some(to)) = (g(role), to) {
            out.push((role, from, to, second));
        }
    };
    push(Hips, g(Spine).or(g(Chest)).or(g(Neck)), hips_across);
    push(Spine, g(Chest).or(g(Neck)), across_legs);
    push(Chest, g(Neck).or(g(Head)), chest_across);
    push(Neck, g(Head), across_arms);
    for side in [Side::Left, Side::Right] {
        let [u, l, f, t] = Role::leg(side);
        if let (Some(uj), Some(lj), Some(fj)) = (g(u), g(l), g(f)) {
            push(u, Some(lj), Second::Hinge(uj, lj, fj, lu, ru));
            push(l, Some(fj), Second::Hinge(uj, lj, fj, lu, ru));
        }
        push(f, g(t), across_legs);
        let [_, ua, la, hand] = Role::arm(side);
        if let (Some(chest), Some(neck), (Some(left), Some(right)), Some(shoulder), Some(elbow)) =
            (g(Chest), g(Neck).or(g(Head)), arms, g(ua), g(la))
        {
            let hinge = Second::Elbow { shoulder, elbow, wrist: g(hand), left, right, chest, neck };
            push(ua, Some(elbow), hinge);
            push(la, g(hand), hinge);
        }
    }
    out
}

/// The node that carries the body's translation for a skeleton mapped by `map` (see `Retargeter::carrier`): the
/// hips, unless the spine (or chest, or neck) is not below them; then the lowest node above the hips that the spine
/// hangs from too.
fn body_carrier(map: &BoneMap, parents: &[Option<usize>]) -> usize {
    let Some(hips) = map.get(Role::Hips) else { return 0 };
    let Some(spine) = map.get(Role::Spine).or(map.get(Role::Chest)).or(map.get(Role::Neck)) else { return hips };
    let above = |mut n: usize, ancestor: usize| loop {
        if n == ancestor {
            return true;
        }
        match parents.get(n).copied().flatten() {
            Some(p) => n = p,
            None => return false,
        }
    };
    let mut carrier = hips;
    while !above(spine, carrier) {
        match parents.get(carrier).copied().flatten() {
            Some(p) => carrier = p,
            None => return hips,
        }
    }
    carrier
}

impl Retargeter {
    /// Matches `source` (mapped by `source_map`) with `target` (mapped by `target_map`, roles indexing nodes).
    pub fn new(
        source: &Skeleton,
        source_map: &BoneMap,
        target: &Character,
        target_map: &BoneMap,
        floor_m: f32,
    ) -> Result<Self, RetargetError> {
        require_legs(source_map, "source skeleton", &source.names)?;
        check_target(target, target_map)?;
        let rest = target.rest_pose();
        let world_from_model = Mat4::from_translation(Vec3::new(0.0, -floor_m, 0.0));
        let world_rest = target.world_from_nodes(&rest, world_from_model);
        let rest_positions: Vec<Vec3> = world_rest.iter().map(|m| m.w_axis.truncate()).collect();
        let rest_world_rotation: Vec<Quat> = world_rest.iter().map(|m| m.to_scale_rotation_translation().1).collect();
        let target_parents: Vec<Option<usize>> = target.nodes.iter().map(|n| n.parent).collect();
        // Offsets that are exactly zero in any unit (a joint placed on its parent).
        let source_at_parent: Vec<bool> = source.rest_translations.iter().map(|t| t.length() < 1e-6).collect();
        let target_at_parent: Vec<bool> = target.nodes.iter().map(|n| n.rest.translation.length() < 1e-6).collect();
        let source_bones = plan_bones(source_map, &source.parents, &source_at_parent);
        let target_bones = plan_bones(target_map, &target_parents, &target_at_parent);
        let mut follow = vec![None; target.nodes.len()];
        for &(role, tf, tt, ts) in &target_bones {
            if let Some(&(_, sf, st, ss)) = source_bones.iter().find(|b| b.0 == role) {
                follow[tf] = Some(Follow { source: (sf, st, ss), target: (tf, tt, ts), pitch: 0.0, flat: 0.0 });
            }
        }
        // Joints between mapped ones that both skeletons name alike (CMU's LHipJoint, LeftCollar, lowerneck) follow
        // their one child, so a chain bends where its source bends.
        if let (Some(&(_, _, _, ss)), Some(&(_, _, _, ts))) = (source_bones.first(), target_bones.first()) {
            // Only below the hips: a joint above them (Bandai's `joint_Root`, a reference joint at the capture
            // origin) would turn to aim at the hips, and the hips would swing on that lever at every seam blend.
            let target_hips = target_map.get(Role::Hips);
            let below_hips = |mut j: usize| {
                while let Some(p) = target_parents[j] {
                    if Some(p) == target_hips {
                        return true;
                    }
                    j = p;
                }
                false
            };
            for (i, slot) in follow.iter_mut().enumerate() {
                if slot.is_some() || target.nodes[i].name.is_empty() || !below_hips(i) {
                    continue;
                }
                let children: Vec<usize> = (0..target.nodes.len()).filter(|&c| target_parents[c] == Some(i)).collect();
                let (Some(sj), [child]) = (source.find(&target.nodes[i].name), children.as_slice()) else { continue };
                let Some(sc) = source.find(&target.nodes[*child].name) else { continue };
                if source.parents[sc] == Some(sj) {
                    *slot = Some(Follow { source: (sj, sc, ss), target: (i, *child, ts), pitch: 0.0, flat: 0.0 });
                }
            }
            // A role bone aimed past such a joint aims at it instead, so the joint lands where its source is.
            let retargeted: Vec<(usize, Follow)> = follow
                .iter()
                .enumerate()
                .filter_map(|(i, f)| {
                    let mut f = (*f)?;
                    let direct = child_toward(&target_parents, f.target.0, f.target.1);
                    if direct == f.target.1 || follow[direct].is_none() {
                        return None;
                    }
                    let sd =
                        source.find(&target.nodes[direct].name).filter(|&d| source.parents[d] == Some(f.source.0))?;
                    f.target.1 = direct;
                    f.source.1 = sd;
                    Some((i, f))
                })
                .collect();
            for (i, f) in retargeted {
                follow[i] = Some(f);
            }
        }
        let g = |m: &BoneMap, r: Role| m.get(r).unwrap_or(0);
        let legs = [Side::Left, Side::Right].map(|side| {
            let [u, l, f, _] = Role::leg(side);
            [g(target_map, u), g(target_map, l), g(target_map, f)]
        });
        let toes = [Side::Left, Side::Right].map(|side| target_map.get(Role::leg(side)[3]));
        let rest_frames = follow
            .iter()
            .map(|f| {
                f.map_or(Mat3::IDENTITY, |f| {
                    let (tf, tt, ts) = f.target;
                    basis(rest_positions[tt] - rest_positions[tf], ts.vector(&rest_positions)).transpose()
                })
            })
            .collect();
        let ankle_height_m = [rest_positions[legs[0][2]].y, rest_positions[legs[1][2]].y];
        Ok(Self {
            follow,
            rest_matrices: rest.iter().map(Transform::matrix).collect(),
            rest,
            rest_world_rotation,
            rest_frames,
            target_leg_m: leg_length(&rest_positions, target_map),
            rest_positions,
            world_from_model,
            hips: (g(target_map, Role::Hips), g(source_map, Role::Hips)),
            carrier: body_carrier(target_map, &target_parents),
            legs,
            toes,
            ankle_height_m,
        })
    }

    /// The target's local pose for a source pose given as world joint positions; the target's hips go to
    /// `hips_world`.
    pub fn pose(&self, target: &Character, source_positions: &[Vec3], hips_world: Vec3) -> Vec<Transform> {
        let mut local = self.rest.clone();
        let mut world: Vec<Mat4> = Vec::with_capacity(target.nodes.len());
        let tp = &self.rest_positions;
        for (i, node) in target.nodes.iter().enumerate() {
            let parent = node.parent.map_or(self.world_from_model, |p| world[p]);
            let rest_world = parent * self.rest_matrices[i];
            let Some(f) = self.follow[i] else {
                if i == self.carrier && i != self.hips.0 {
                    // Placed so the hips below it land at `hips_world`; the nodes between stay at rest.
                    let lift = hips_world - (tp[self.hips.0] - tp[i]) - rest_world.w_axis.truncate();
                    let placed = Mat4::from_translation(lift) * rest_world;
                    let (ls, lr, lt) = (parent.inverse() * placed).to_scale_rotation_translation();
                    local[i] = Transform { translation: lt, rotation: lr.normalize(), scale: ls };
                    world.push(placed);
                } else {
                    world.push(rest_world);
                }
                continue;
            };
            let (sf, st, ss) = f.source;
            let across = ss.vector(source_positions);
            let mut direction = source_positions[st] - source_positions[sf];
            if f.pitch != 0.0 {
                // Pitched about its own level cross axis, the foot keeps its direction on the ground; about the
                // body's left, a toed-out foot turned further out as it pitched (CesiumMan's standing feet pointed
                // 5–22° from their footprints). A foot pointing nearly straight down (at toe-off) or across the body
                // has no level direction to trust: there the axis comes round to the body's left, smoothly, since a
                // switch between the two turned the foot up to 60° from one frame to the next.
                let turn = pitch_turn(pitch_of(direction), f.flat, f.pitch);
                direction = Quat::from_axis_angle(pitch_axis(direction, across), turn) * direction;
            }
            let align = aligned_from(self.rest_frames[i], direction, across);
            let rotation = (align * self.rest_world_rotation[i]).normalize();
            let (scale, rest_pos) = scale_translation(&rest_world);
            let position = if i == self.hips.0 { hips_world } else { rest_pos };
            let desired = Mat4::from_scale_rotation_translation(scale, rotation, position);
            let (ls, lr, lt) = (parent.inverse() * desired).to_scale_rotation_translation();
            local[i] = Transform { translation: lt, rotation: lr.normalize(), scale: ls };
            world.push(desired);
        }
        local
    }

    /// Maps the source's flat-foot pitch (foot→toe below the horizontal, rad, per side, as the source stands on it)
    /// onto the target's bind-pose pitch, so a planted source foot gives a target foot flat as in its bind pose.
    pub fn match_foot_pitch(&mut self, source_flat: [Option<f32>; 2]) {
        for (s, flat) in source_flat.into_iter().enumerate() {
            let (Some(flat), Some(toe)) = (flat, self.toes[s]) else { continue };
            let foot = self.legs[s][2];
            let bind = pitch_of(self.rest_positions[toe] - self.rest_positions[foot]);
            if let Some(f) = self.follow[foot].as_mut().filter(|f| f.target.1 == toe) {
                (f.pitch, f.flat) = (bind - flat, flat);
            }
        }
    }

    /// The source joint whose position drives the target's hips.
    pub fn source_hips(&self) -> usize {
        self.hips.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rotation taking the frame (`a_up`, `a_across`) onto (`b_up`, `b_across`).
    fn frame_alignment(a_up: Vec3, a_across: Vec3, b_up: Vec3, b_across: Vec3) -> Quat {
        aligned_from(basis(a_up, a_across).transpose(), b_up, b_across)
    }

    #[test]
    fn scale_translation_is_bit_for_bit_what_the_full_decomposition_gives() {
        let q = Quat::from_euler(glam::EulerRot::YXZ, 0.7, -0.3, 0.2);
        for scale in [Vec3::ONE, Vec3::new(0.01, 0.01, 0.01), Vec3::new(-1.0, 2.0, 0.5)] {
            let m = Mat4::from_scale_rotation_translation(scale, q, Vec3::new(0.3, -1.2, 4.0));
            let (s, _, t) = m.to_scale_rotation_translation();
            assert_eq!(scale_translation(&m), (s, t));
        }
    }

    #[test]
    fn a_frame_alignment_takes_one_frame_onto_the_other() {
        let q = Quat::from_euler(glam::EulerRot::YXZ, 0.7, -0.3, 0.2);
        let (up, across) = (Vec3::new(0.1, 1.0, 0.2), Vec3::new(1.0, 0.0, -0.3));
        let r = frame_alignment(up, across, q * up, q * across);
        assert!(r.angle_between(q) < 1e-4, "{r:?} vs {q:?}");
    }

    #[test]
    fn a_foot_pitch_turn_is_whole_from_flat_up_and_eases_to_nothing_at_straight_down() {
        let (flat, turn, down) = (0.3, 0.1, std::f32::consts::FRAC_PI_2);
        assert_eq!(pitch_turn(-0.5, flat, turn), turn, "a heel strike");
        assert_eq!(pitch_turn(flat, flat, turn), turn);
        assert!((pitch_turn(0.5 * (flat + down), flat, turn) - 0.5 * turn).abs() < 1e-6);
        assert_eq!(pitch_turn(down, flat, turn), 0.0, "a vertical foot stays vertical");
        assert!((pitch_of(Vec3::new(1.0, -1.0, 0.0)) - std::f32::consts::FRAC_PI_4).abs() < 1e-6);
    }

    #[test]
    fn a_skeleton_retargeted_onto_itself_keeps_its_pose() {
        let c = crate::walk::test_rig::legged();
        let names: Vec<String> = c.nodes.iter().map(|n| n.name.clone()).collect();
        let parents: Vec<Option<usize>> = c.nodes.iter().map(|n| n.parent).collect();
        let skeleton = crate::motion::skeleton::Skeleton {
            names: names.clone(),
            parents: parents.clone(),
            rest_translations: c.nodes.iter().map(|n| n.rest.translation).collect(),
            end_sites: vec![None; names.len()],
        };
        let map = BoneMap::find(&crate::walk::retarget::Joints { names: &names, parents: &parents });
        let r = Retargeter::new(&skeleton, &map, &c, &map, 0.0).expect("retargets");
        // The source's joints where a bent-knee pose puts them, the hips moved; the target follows joint for joint.
        let mut pose = c.rest_pose();
        pose[1].rotation = Quat::from_rotation_x(-0.4);
        pose[2].rotation = Quat::from_rotation_x(0.6);
        let world: Vec<Vec3> = c.world_from_nodes(&pose, Mat4::IDENTITY).iter().map(|m| m.w_axis.truncate()).collect();
        let out = r.pose(&c, &world, world[0]);
        let got = c.world_from_nodes(&out, r.world_from_model);
        for (j, m) in got.iter().enumerate() {
            let p = m.w_axis.truncate();
            assert!(p.distance(world[j]) < 1e-3, "joint {} at {p}, source {}", names[j], world[j]);
        }
    }
}
