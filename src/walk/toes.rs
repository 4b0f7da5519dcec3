//! The ends of the feet against the floor, after the feet are locked. The ankle is held at its standing height, but
//! a foot pitched heel-up at toe-off takes everything beyond the ankle down with it: the toe joint (turned back up by
//! turning the foot about the ankle, `keep_toe_up`) and the toe segment's skin, which on CesiumMan reaches 15 cm
//! ahead of its toe joint and went 6 cm through the floor on `spiral` while every joint stood above it. So the toe
//! then bends up at its joint, as a foot's toes do at toe-off (`bend_toe`). Both run frame by frame as the feet are
//! locked ([`ToeGuard::guard`]).

use glam::{Mat4, Quat, Vec3};

use crate::walk::Walk;
use crate::walk::character::{Character, Transform};

/// Most a toe bends up at its joint, rad: about what a walking foot's toes do at toe-off.
const MOST_TOE_BEND_RAD: f32 = 1.05;

/// What the toe guards of one foot need, found once for a walk: the rest pose's world matrices, the joints from the
/// toe down, the toe segment's skin points and their centroid, and which nodes hang below the foot and the toe (whose
/// world matrices change when those turn).
pub(crate) struct ToeGuard {
    foot: usize,
    toe: usize,
    /// The upper legs, left and right (the body's right is from one to the other).
    hips_joints: [usize; 2],
    world_from_model: Mat4,
    rest: Vec<Mat4>,
    tips: Vec<usize>,
    points: Vec<(Vec3, f32)>,
    centroid: Vec3,
    below_foot: Vec<bool>,
    below_toe: Vec<bool>,
}

impl ToeGuard {
    /// The guard of the foot `foot` and its toe `toe` of `walk`'s character.
    pub(crate) fn new(walk: &Walk, character: &Character, foot: usize, toe: usize) -> Self {
        let rest = character.world_from_nodes(&character.rest_pose(), walk.world_from_model);
        let below_toe = character.node_and_below(toe);
        let tips: Vec<usize> = (0..character.nodes.len()).filter(|&j| below_toe[j]).collect();
        let points = toe_points(walk, character, foot, toe);
        let centroid = points.iter().map(|p| p.0).sum::<Vec3>() / points.len().max(1) as f32;
        Self {
            foot,
            toe,
            hips_joints: [walk.legs[0][0], walk.legs[1][0]],
            world_from_model: walk.world_from_model,
            rest,
            tips,
            points,
            centroid,
            below_foot: character.node_and_below(foot),
            below_toe,
        }
    }

    /// [`keep_toe_up`] then [`bend_toe`] on one frame: `pose` and its world matrices `world` (as
    /// [`Character::world_from_nodes`] gives them), both kept up to date.
    pub(crate) fn guard(&self, character: &Character, pose: &mut [Transform], world: &mut [Mat4]) {
        if keep_toe_up(self, character, pose, world) {
            character.update_world_below(world, pose, self.world_from_model, &self.below_foot);
        }
        if bend_toe(self, character, pose, world) {
            character.update_world_below(world, pose, self.world_from_model, &self.below_toe);
        }
    }
}

/// Where the toe would go below its bind-pose height (a foot pitched down at toe-off on a rig whose foot is longer
/// than the capture's, or whose ankle sits lower), turns the foot about the ankle so the toe stays at that height.
/// The joints below the toe count too (CC_Base's toe tips hang beyond its toe base, and went 3.5 cm under the floor).
/// True where it turned the foot (`world` is then stale below it).
fn keep_toe_up(g: &ToeGuard, character: &Character, pose: &mut [Transform], world: &[Mat4]) -> bool {
    let (foot, rest) = (g.foot, &g.rest);
    let deepest = g.tips.iter().map(|&j| (world[j].w_axis.y - rest[j].w_axis.y, j)).min_by(|a, b| a.0.total_cmp(&b.0));
    let Some((dip, toe)) = deepest else { return false };
    if dip >= -1e-5 {
        return false;
    }
    let floor = rest[toe].w_axis.y;
    let (ankle, tip) = (world[foot].w_axis.truncate(), world[toe].w_axis.truncate());
    let v = tip - ankle;
    let r = v.length();
    let h = (floor - ankle.y).clamp(-r, r);
    // The toe is put back ahead of the ankle along the foot's own direction on the ground; a foot pointing
    // nearly straight down or back (toe-off) has none to trust, and its toe is put ahead along the body's
    // forward instead, coming round smoothly: taken from the foot alone, that direction swung the foot 50° in a
    // frame.
    let right = world[g.hips_joints[1]].w_axis.truncate() - world[g.hips_joints[0]].w_axis.truncate();
    let body = Vec3::Y.cross(right).normalize_or(Vec3::Z);
    let level = Vec3::new(v.x, 0.0, v.z);
    // Trusted while the foot points well off vertical and forwards (a toed-out foot included), never backwards.
    let forwards = level.normalize_or(body).dot(body);
    let own = crate::motion::ease::smoothstep((level.length() / r.max(1e-6) - 0.15) / 0.25)
        * crate::motion::ease::smoothstep(forwards / 0.5);
    let along = (level.normalize_or(body) * own + body * (1.0 - own)).normalize_or(body);
    // Pitched about the level axis across `along`, and only pitched: the shortest arc onto the wanted direction
    // also rolls the foot, by an amount that jumps as the foot passes straight down.
    let across = Vec3::Y.cross(along).normalize_or(Vec3::X);
    let in_plane = v - across * v.dot(across);
    let rho = in_plane.length().max(1e-6);
    let now = in_plane.dot(Vec3::Y).atan2(in_plane.dot(along));
    let wanted = (h / rho).clamp(-1.0, 1.0).asin();
    let turn = Quat::from_axis_angle(across, now - wanted);
    let about = Mat4::from_translation(ankle) * Mat4::from_quat(turn) * Mat4::from_translation(-ankle);
    let parent = character.nodes[foot].parent.map_or(g.world_from_model, |p| world[p]);
    pose[foot] = Transform::from_matrix(parent.inverse() * about * world[foot]);
    true
}

/// The rest pose's skin vertices (in the walk's world, standing on the floor) carried at least `least` (of a weight
/// of 1) by the nodes marked in `carriers`.
fn skin_carried_by(walk: &Walk, character: &Character, carriers: &[bool], least: f32) -> Vec<Vec3> {
    let mut points = Vec::new();
    for instance in character.instances(&character.rest_pose(), walk.world_from_model) {
        let mesh = &instance.mesh;
        for (p, (joints, weights)) in instance.skinned_positions().zip(mesh.joints.iter().zip(&mesh.weights)) {
            if character.weight_on(joints, weights, carriers) >= least {
                points.push(p);
            }
        }
    }
    points
}

/// Points of the toe segment's skin ahead of its joint, in the toe joint's frame, each with its standing height (the
/// floor it must not go under, m): the vertices carried mostly by the toe and the joints below it, and of those only
/// the ones at least a third as far from the joint as the farthest (the tip and the sole under it, which a bend
/// raises). Points behind the joint or beside it, or near it, would ask for a bend down or a huge one for a millimetre:
/// on CC_Base's toe joints, which sit beside the toe base a few millimetres from it, the bend jumped to its limit and
/// back in a frame. A skeleton without a mesh has no points, and its toes do not bend.
fn toe_points(walk: &Walk, character: &Character, foot: usize, toe: usize) -> Vec<(Vec3, f32)> {
    let rest = character.world_from_nodes(&character.rest_pose(), walk.world_from_model);
    let toe_from_world = rest[toe].inverse();
    toe_skin(walk, character, foot, toe).0.into_iter().map(|p| (toe_from_world.transform_point3(p), p.y)).collect()
}

/// The toe segment's skin in the walk's rest pose: its points far enough from the joint for a bend to raise (see
/// [`toe_points`]), and the rest, which move with the foot.
fn toe_skin(walk: &Walk, character: &Character, foot: usize, toe: usize) -> (Vec<Vec3>, Vec<Vec3>) {
    let rest = character.world_from_nodes(&character.rest_pose(), walk.world_from_model);
    let joint = rest[toe].w_axis.truncate();
    let ahead = ((joint - rest[foot].w_axis.truncate()) * Vec3::new(1.0, 0.0, 1.0)).normalize_or_zero();
    let skin = skin_carried_by(walk, character, &character.node_and_below(toe), 0.5);
    let is_ahead = |p: &Vec3| (*p - joint).dot(ahead) > 0.005;
    let reach = skin.iter().filter(|p| is_ahead(p)).map(|p| p.distance(joint)).fold(0.0, f32::max);
    skin.into_iter().partition(|p| is_ahead(p) && p.distance(joint) >= reach / 3.0)
}

/// The foot's own skin (vertices a quarter or more carried by the foot joint: heel, sole, instep, and the ball, which
/// CesiumMan's foot and toe carry half each) and the toe's skin too near its joint for a bend to raise, in the foot
/// joint's frame, each with its standing height; empty for a skeleton without a mesh.
pub(crate) fn foot_skin_points(
    walk: &Walk,
    character: &Character,
    foot: usize,
    toe: Option<usize>,
) -> Vec<(Vec3, f32)> {
    let rest = character.world_from_nodes(&character.rest_pose(), walk.world_from_model);
    let carried = character.node_and_its_parts(foot);
    let near_toe = toe.map_or(Vec::new(), |toe| toe_skin(walk, character, foot, toe).1);
    let foot_from_world = rest[foot].inverse();
    skin_carried_by(walk, character, &carried, 0.25)
        .into_iter()
        .chain(near_toe)
        .map(|p| (foot_from_world.transform_point3(p), p.y))
        .collect()
}

/// How high the ankle must stand, m, for a foot turned as `world_from_foot` is to keep every one of `points` (from
/// [`foot_skin_points`]) at or above its floor: at heel strike a foot pitched toe-up on an ankle held at its
/// standing height put CesiumMan's heel 2 cm through the floor. `-inf` without points.
pub(crate) fn ankle_height_for(world_from_foot: Mat4, points: &[(Vec3, f32)]) -> f32 {
    let ankle = world_from_foot.w_axis.y;
    points.iter().map(|(p, floor)| floor - (height_of(&world_from_foot, *p) - ankle)).fold(f32::NEG_INFINITY, f32::max)
}

/// The height of `m.transform_point3(p)`, bit for bit: the same products summed in the same order (glam sums the
/// columns' products from the first on, then adds the translation), for a third of the work. The skin checks run
/// it for every point of a foot in every frame.
fn height_of(m: &Mat4, p: Vec3) -> f32 {
    m.w_axis.y + (m.z_axis.y * p.z + (m.y_axis.y * p.y + m.x_axis.y * p.x))
}

/// Bends the frame's toe up at its joint, by the least angle that keeps every point of its segment ahead of the
/// joint at or above its standing height, and never more than [`MOST_TOE_BEND_RAD`]. The least angle is a maximum of
/// terms continuous in the pose (a point that cannot reach its floor left out), so the bend comes and goes with the pose,
/// and a frame whose toe stays clear is untouched. True where it bent the toe (`world` is then stale below it).
fn bend_toe(g: &ToeGuard, character: &Character, pose: &mut [Transform], world: &[Mat4]) -> bool {
    let (foot, toe, points, centroid) = (g.foot, g.toe, &g.points, g.centroid);
    if points.is_empty() {
        return false;
    }
    let m = world[toe];
    let joint = m.w_axis.truncate();
    let lowest = points.iter().map(|(p, floor)| height_of(&m, *p) - floor).fold(f32::INFINITY, f32::min);
    if lowest >= -1e-4 {
        return false;
    }
    // Bent in the vertical plane the segment points along (the foot's, where the segment points straight down).
    let level = |v: Vec3| Vec3::new(v.x, 0.0, v.z);
    let along = level(m.transform_point3(centroid) - joint)
        .try_normalize()
        .or_else(|| level(joint - world[foot].w_axis.truncate()).try_normalize());
    let Some(along) = along else { return false };
    let across = Vec3::Y.cross(along);
    let asks: Vec<Ask> = points.iter().filter_map(|&(p, floor)| Ask::of(&m, p, floor, across, along)).collect();
    let bend = least_bend(&asks);
    let bend = bend.min(MOST_TOE_BEND_RAD);
    if bend <= 0.0 {
        return false;
    }
    // Rotating about `across` by a negative angle raises what lies along `along`.
    let about = Mat4::from_translation(joint)
        * Mat4::from_quat(Quat::from_axis_angle(across, -bend))
        * Mat4::from_translation(-joint);
    let parent = character.nodes[toe].parent.map_or(g.world_from_model, |p| world[p]);
    pose[toe] = Transform::from_matrix(parent.inverse() * about * m);
    true
}

/// What one point of a bending toe asks of the bend: where it is in the bend's plane about the joint, and the sine of
/// the angle at which it would stand on its floor.
#[derive(Clone, Copy, Debug)]
struct Ask {
    /// Ahead along the segment and up, from the joint, m.
    ahead: f32,
    up: f32,
    /// Its floor's height above the joint over its distance from the joint, at most 1.
    sine: f32,
}

impl Ask {
    /// The ask of `point` (in the toe's frame `m`), standing height `floor`; `None` for a point at the joint or one
    /// that cannot rise to its floor on its circle (left to the ankle and the foot's turn).
    fn of(m: &Mat4, point: Vec3, floor: f32, across: Vec3, along: Vec3) -> Option<Self> {
        let joint = m.w_axis.truncate();
        let v = m.transform_point3(point) - joint;
        let in_plane = v - across * v.dot(across);
        let rho = in_plane.length();
        if rho < 1e-4 {
            return None;
        }
        let sine = (floor - joint.y) / rho;
        (sine <= 1.0).then_some(Self { ahead: in_plane.dot(along), up: in_plane.y, sine })
    }

    /// The bend it asks for, rad (below zero where it already stands above its floor).
    fn bend(&self) -> f32 {
        self.sine.max(-1.0).asin() - self.up.atan2(self.ahead)
    }
}

/// The least bend that stands every point on or above its floor: the most any asks, and at least 0. A bending toe has
/// tens of points (65 on CesiumMan, in about a quarter of a walk's frames), and their arcsines and arctangents were
/// most of the foot locks' time. So every ask is first estimated four at a time ([`crate::motion::approx::atan2_4`],
/// the arcsine as the arctangent of the sine over its cosine, each within 10⁻⁶ rad), and only the asks within 10⁻⁴
/// rad of the largest estimate are computed exactly: the one asking most is among them, so the bend is bit for bit
/// the maximum of every exact ask.
fn least_bend(asks: &[Ask]) -> f32 {
    use crate::motion::approx::atan2_4;
    use glam::Vec4;
    const MARGIN_RAD: f32 = 1e-4;
    let mut estimates = Vec::with_capacity(asks.len() + 3);
    for chunk in asks.chunks(4) {
        let (mut sine, mut up, mut ahead) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        for (k, a) in chunk.iter().enumerate() {
            (sine[k], up[k], ahead[k]) = (a.sine.max(-1.0), a.up, a.ahead);
        }
        let sine = Vec4::from_array(sine);
        let cosine = ((1.0 - sine) * (1.0 + sine)).max(Vec4::ZERO).sqrt();
        let estimate = atan2_4(sine, cosine) - atan2_4(Vec4::from_array(up), Vec4::from_array(ahead));
        estimates.extend_from_slice(&estimate.to_array()[..chunk.len()]);
    }
    // An estimate that is not a number (from inputs the exact functions take and the estimate does not) is computed
    // exactly too.
    let most = estimates.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let close = |e: f32| e.is_nan() || e >= most - MARGIN_RAD;
    asks.iter().zip(&estimates).filter(|&(_, &e)| close(e)).map(|(a, _)| a.bend()).fold(0.0, f32::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walk::test_rig::walk_of;
    use glam::Vec4;

    /// The test rig with a left toe 15 cm ahead of and 5 cm below its ankle.
    fn toed() -> Character {
        let mut c = crate::walk::test_rig::legged();
        let rest = Transform { translation: Vec3::new(0.0, -0.05, 0.15), ..Transform::IDENTITY };
        c.nodes.push(crate::walk::character::Node { name: "ToeL".into(), parent: Some(3), rest });
        c
    }

    #[test]
    fn a_height_is_bit_for_bit_the_transformed_points() {
        for k in 0..500 {
            let k = k as f32;
            let m = Mat4::from_scale_rotation_translation(
                Vec3::new(1.0 + 0.01 * k, 0.02, 1.7),
                Quat::from_euler(glam::EulerRot::YXZ, 0.37 * k, -0.11 * k, 0.05 * k).normalize(),
                Vec3::new(0.3 * k, -1.1 + 0.013 * k, 2.0),
            );
            let p = Vec3::new(0.07 * k - 9.0, 0.5 - 0.003 * k, 1.0 / (k + 1.0));
            assert_eq!(height_of(&m, p).to_bits(), m.transform_point3(p).y.to_bits(), "{m} {p}");
        }
    }

    #[test]
    fn a_points_ask_is_its_place_in_the_bend_plane_and_the_sine_of_its_floor() {
        // The toe joint 5 cm up, the segment along +x: the plane of the bend is x-y, and z is left out.
        let m = Mat4::from_translation(Vec3::new(1.0, 0.05, 2.0));
        let ask = |p: Vec3, floor: f32| Ask::of(&m, p, floor, Vec3::Y.cross(Vec3::X), Vec3::X);
        let a = ask(Vec3::new(0.08, 0.01, 0.3), 0.02).expect("an ask");
        assert!((a.ahead - 0.08).abs() < 1e-6 && (a.up - 0.01).abs() < 1e-6, "{a:?}");
        let rho = Vec3::new(0.08, 0.01, 0.0).length();
        assert!((a.sine - (0.02 - 0.05) / rho).abs() < 1e-6, "{a:?}");
        // A point with its floor exactly as far above the joint as it is from it still has an ask (a bend to
        // straight up); one with its floor farther, or at the joint itself, has none.
        let up = ask(Vec3::new(0.0, 0.05, 0.0), 0.1).expect("its floor is just within reach");
        assert_eq!(up.sine, 1.0);
        assert!(ask(Vec3::new(0.05, 0.0, 0.0), 0.2).is_none());
        assert!(ask(Vec3::new(5e-5, 0.0, 0.0), 0.0).is_none());
        // Exactly 0.1 mm from a joint at the origin's x and z (so the distance is exact): it counts.
        let at_origin = Mat4::from_translation(Vec3::new(0.0, 0.05, 0.0));
        let near = Ask::of(&at_origin, Vec3::new(1e-4, 0.0, 0.0), 0.0, Vec3::Y.cross(Vec3::X), Vec3::X);
        assert!(near.is_some(), "a point 0.1 mm from the joint counts");
    }

    #[test]
    fn the_least_bend_is_bit_for_bit_the_most_any_point_asks_exactly() {
        // Points all round the joint at 1–20 cm, floors from far below to just within reach: asks of either sign,
        // many within a hair of each other where the estimates alone could pick the wrong one.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut unit = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        let (mut bent, mut worst) = (0, 0.0f32);
        for trial in 0..2_000 {
            let n = 1 + trial % 70;
            let asks: Vec<Ask> = (0..n)
                .map(|_| {
                    let (mut angle, rho) =
                        (std::f32::consts::TAU * unit() - std::f32::consts::PI, 0.01 + 0.19 * unit());
                    let mut sine = if trial % 3 == 0 { 0.999_99 + 1e-5 * unit() } else { 2.0 * unit() - 1.2 };
                    if trial % 4 == 1 {
                        // A toe clear of the floor: every point ahead, above where it would stand.
                        (angle, sine) = (1.2 * unit() - 0.2, angle.sin().min(-0.3) - 0.1 * unit());
                    }
                    Ask { ahead: rho * angle.cos(), up: rho * angle.sin(), sine }
                })
                .collect();
            let exact = asks.iter().map(Ask::bend).fold(0.0, f32::max);
            let got = least_bend(&asks);
            assert_eq!(got.to_bits(), exact.to_bits(), "trial {trial}: {got} against {exact}");
            bent += usize::from(got > 0.0);
            for a in &asks {
                let sine = Vec4::splat(a.sine.max(-1.0));
                let cosine = ((1.0 - sine) * (1.0 + sine)).max(Vec4::ZERO).sqrt();
                let estimate = crate::motion::approx::atan2_4(sine, cosine)
                    - crate::motion::approx::atan2_4(Vec4::splat(a.up), Vec4::splat(a.ahead));
                worst = worst.max((estimate.x - a.bend()).abs());
            }
        }
        assert!(bent > 500 && bent < 1_900, "{bent} of 2000 bent: both cases are tried");
        assert!(worst < 1e-6, "an estimate {worst} rad off");
    }

    #[test]
    fn a_toe_pitched_under_its_rest_height_is_turned_back_up_about_the_ankle() {
        let c = toed();
        // The foot pitched 0.4 rad toe-down: the toe dips under its standing height of 5 cm.
        let walk = walk_of(&c, 1, |_, p| p[3].rotation = Quat::from_rotation_x(0.4), [Vec::new(), Vec::new()]);
        let guard = ToeGuard::new(&walk, &c, 3, 7);
        let mut pose = walk.poses[0].clone();
        let mut world = c.world_from_nodes(&pose, walk.world_from_model);
        let (ankle, toe_before) = (world[3].w_axis.truncate(), world[7].w_axis.y);
        assert!(toe_before < 0.05 - 0.01, "{toe_before}");
        guard.guard(&c, &mut pose, &mut world);
        assert!((world[7].w_axis.y - 0.05).abs() < 1e-4, "toe at {}", world[7].w_axis.y);
        assert!(world[3].w_axis.truncate().distance(ankle) < 1e-5, "the ankle stays");
        // The world matrices kept up to date are the ones the pose gives.
        let fresh = c.world_from_nodes(&pose, walk.world_from_model);
        assert!(fresh.iter().zip(&world).all(|(a, b)| a == b));
        // A toe above its height is left as it is.
        let level = walk_of(&c, 1, |_, _| {}, [Vec::new(), Vec::new()]);
        let (mut pose, mut world) = (level.poses[0].clone(), c.world_from_nodes(&level.poses[0], Mat4::IDENTITY));
        guard.guard(&c, &mut pose, &mut world);
        assert_eq!(pose, level.poses[0]);
    }
}
