//! Stitching: a plan of steps becomes one continuous motion of a glTF character at a fixed rate.
//!
//! Each output frame samples its step's source frames ([`crate::walk::sample`]: resampled, rotations slerped and
//! translations lerped), places them in the world by the step's footprint transform, and retargets them onto the
//! character. Seams are hidden by offset blending ([`crate::walk::blend`], a light inertialization): at a seam the
//! difference between the last pose and the new step's first pose, per joint rotation and for the hips, is added to
//! the new step and decays to nothing over `blend_s` with a smoothstep, so nothing jumps while the new step's own
//! motion plays from its first frame. Then the feet are locked: wherever a foot is planted (contact spans found on
//! the blended motion, the same rule as for the captures) it is held at its mean planted position by two-bone leg IK,
//! the knee kept in its plane and the foot keeping its orientation, with the lock faded in and out over `release_s`
//! at touchdown and lift-off. No ankle goes below its bind-pose height, and a toe that would (a foot longer or an
//! ankle lower than the capture's, pitched down at toe-off) turns the foot about the ankle instead, and the toe bends
//! up where its skin would go through the floor (`walk::toes`). A walk whose feet are never planted is refused: its
//! metrics would read 0 for a rig that is not being driven.

use std::collections::HashMap;

use glam::{Mat4, Quat, Vec3};

use crate::motion::contact::{ContactParams, Span, foot_contacts};
use crate::motion::feet::Side;
use crate::motion::ground::{wrap_angle, yaw_of, yaw_rotation};
use crate::motion::library::Library;
use crate::planning::plan::Plan;
use crate::planning::settle::{Settle, last_feet};
use crate::walk::blend::{blend_seams, fade_weight};
use crate::walk::character::{Character, Transform};
use crate::walk::retarget::{BoneMap, Joints, Retargeter, Role, leg_length};
use crate::walk::sample::{PlanSample, PlanSampler};
use crate::walk::toes::{ankle_height_for, bend_toe, foot_skin_points, keep_toe_up};
use crate::walk::{Error, PlanMismatch};

/// How a plan is stitched.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StitchOptions {
    /// Output frames per second.
    pub fps: f32,
    /// Seam blend length, s.
    pub blend_s: f32,
    /// Hold planted feet with IK.
    pub lock_feet: bool,
    /// Lock fade-in and fade-out at touchdown and lift-off, s.
    pub release_s: f32,
}

impl Default for StitchOptions {
    /// 60 fps; 0.25 s blends (about half a step: long enough to hide a 0.3 m root jump at walking speed, short enough
    /// not to smear the next step); 0.1 s lock fades.
    fn default() -> Self {
        Self { fps: 60.0, blend_s: 0.25, lock_feet: true, release_s: 0.1 }
    }
}

/// A stitched walk on a character.
#[derive(Clone, Debug)]
pub struct Walk {
    /// Frames per second.
    pub fps: f32,
    /// Local transform of every character node, per frame.
    pub poses: Vec<Vec<Transform>>,
    /// Where the character's model space sits in the world.
    pub world_from_model: Mat4,
    /// First frame of each step after the first.
    pub seams: Vec<usize>,
    /// Per side, the frames its foot is planted (found before locking).
    pub planted: [Vec<Span>; 2],
    /// Target leg nodes per side (upper, lower, foot) and toes.
    pub legs: [[usize; 3]; 2],
    /// Toe nodes per side.
    pub toes: [Option<usize>; 2],
    /// Rest height of each ankle above the floor, m.
    pub ankle_height_m: [f32; 2],
    /// Plan time of frame 0, s.
    pub start_s: f32,
}

impl Walk {
    /// From the first frame to the last, s: the exported animation's length, its last key's time. It was the frame
    /// count over the rate, one frame longer than the GLB's animation.
    pub fn duration_s(&self) -> f32 {
        self.poses.len().saturating_sub(1) as f32 / self.fps
    }

    /// The frame shown at plan time `t_s`.
    pub fn frame_at(&self, t_s: f32) -> usize {
        (((t_s - self.start_s) * self.fps).round().max(0.0) as usize).min(self.poses.len().saturating_sub(1))
    }
}

/// The bone map of a source skeleton in the library.
fn source_map(library: &Library, source: usize) -> BoneMap {
    let s = &library.sources[source].skeleton;
    BoneMap::find(&Joints { names: &s.names, parents: &s.parents })
}

/// Stitches `plan` (made from `library`) onto `character`, whose roles are `target_map` (node indices). Feet that are
/// IK controls outside their legs' chains are hung on them for the stitch ([`crate::walk::retarget::Rechained`]);
/// a walk whose feet do not go along with its hips is refused ([`crate::walk::travel`]).
pub fn stitch(
    library: &Library,
    plan: &Plan,
    character: &Character,
    target_map: &BoneMap,
    options: &StitchOptions,
) -> Result<Walk, Error> {
    crate::walk::retarget::check_target(character, target_map)?;
    let feet = crate::walk::retarget::ik_feet(character, target_map)?;
    let walk = if feet.iter().any(Option::is_some) {
        let chained = crate::walk::retarget::Rechained::new(character, target_map, &feet);
        let walk = stitch_chained(library, plan, &chained.character, &chained.map, options)?;
        chained.walk_back(walk, character)
    } else {
        stitch_chained(library, plan, character, target_map, options)?
    };
    crate::walk::travel::check_feet_travel(&walk, character)?;
    Ok(walk)
}

/// [`stitch`] onto a character whose feet are below their lower legs.
fn stitch_chained(
    library: &Library,
    plan: &Plan,
    character: &Character,
    target_map: &BoneMap,
    options: &StitchOptions,
) -> Result<Walk, Error> {
    let fps = options.fps.max(1.0);
    let (Some(first), Some(last)) = (plan.steps.first(), plan.steps.last()) else {
        return Err(PlanMismatch::NoSteps("stitch").into());
    };
    // The character's own faults are named on its file, before any capture is read.
    crate::walk::retarget::check_target(character, target_map)?;
    let floor = character.rest_floor_m();
    let mut retargeters: HashMap<usize, Retargeter> = HashMap::new();
    let mut source_maps: HashMap<usize, BoneMap> = HashMap::new();
    let mut frames = ((last.end_s() - first.start_s) * fps).round().max(1.0) as usize;
    if let Some(settle) = plan.settle {
        // Up to the first frame at or past the settle's end: the walk ends turned all the way.
        frames = frames.max(((settle.end_s() - first.start_s) * fps).ceil() as usize + 1);
    }
    let mut raw: Vec<Vec<Transform>> = Vec::with_capacity(frames);
    let mut step_of_frame = Vec::with_capacity(frames);
    let mut world_from_model = Mat4::IDENTITY;
    let mut sampler = PlanSampler::new(library, plan);
    for k in 0..frames {
        let t = first.start_s + k as f32 / fps;
        let PlanSample { step_index, step, source, world_positions: world_pos } = sampler.at(t)?;
        if let std::collections::hash_map::Entry::Vacant(slot) = retargeters.entry(step.source) {
            let map = source_map(library, step.source);
            let mut r = Retargeter::new(&source.skeleton, &map, character, target_map, floor)
                .map_err(|e| Error::CaptureRetarget { path: source.path.clone(), source: e })?;
            r.match_foot_pitch(flat_foot_pitch(library, step.source, &map));
            slot.insert(r);
            source_maps.insert(step.source, map);
        }
        let retargeter = &retargeters[&step.source];
        world_from_model = retargeter.world_from_model;
        // Bone lengths are the source's own (its offsets may not be), so the leg ratio comes from this pose.
        let scale = retargeter.target_leg_m / leg_length(&world_pos, &source_maps[&step.source]).max(1e-3);
        // Root translation scaled by the legs' ratio about the planted (support) ankle: the hips keep the source's
        // place relative to that foot in proportion to the character, so the planted foot stays on its footprint
        // whatever the proportions, and the ankle sits at the character's own ankle height.
        let support_ankle = world_pos[source_maps[&step.source].get(Role::leg(step.support())[2]).unwrap_or(0)];
        let offset = (world_pos[retargeter.source_hips()] - support_ankle) * scale;
        let ankle_rest = retargeter.ankle_height_m[step.support().index()];
        let hips = Vec3::new(support_ankle.x + offset.x, ankle_rest + offset.y, support_ankle.z + offset.z);
        raw.push(retargeter.pose(character, &world_pos, hips));
        step_of_frame.push(step_index);
    }
    let seams: Vec<usize> = (1..frames).filter(|&k| step_of_frame[k] != step_of_frame[k - 1]).collect();
    let poses = blend_seams(raw, &seams, (options.blend_s * fps).round() as usize);
    let any = retargeters.values().next().ok_or(PlanMismatch::NoSteps("stitch"))?;
    let (legs, toes, ankle_height_m) = (any.legs, any.toes, any.ankle_height_m);
    let mut walk = Walk {
        fps,
        poses,
        world_from_model,
        seams,
        planted: [Vec::new(), Vec::new()],
        legs,
        toes,
        ankle_height_m,
        start_s: first.start_s,
    };
    walk.planted = find_planted(&walk, character);
    // A foot never planted in a walk of several steps is not following the captures (its leg is not the one the
    // mesh hangs from, or it moves in other units); measuring it would report 0 skate for a broken walk.
    if plan.steps.len() > 1
        && let Some(side) = [Side::Left, Side::Right].into_iter().find(|s| walk.planted[s.index()].is_empty())
    {
        let ankle = &character.nodes[walk.legs[side.index()][2]].name;
        return Err(Error::input(
            &character.path,
            format!(
                "cannot be driven: its {} foot ('{ankle}') is never planted in the {} steps stitched onto it; \
                 check which joints drive it with walk --print-bone-map, or give a bone map with --bone-map",
                side.name(),
                plan.steps.len()
            ),
        ));
    }
    if options.lock_feet {
        lock_feet(&mut walk, character, (options.release_s * fps).round() as usize, &footprint_times(plan));
    }
    if let (Some(settle), Some(hips)) = (plan.settle, target_map.get(Role::Hips)) {
        let end_yaw = last_feet(&plan.steps).map(|f| f.map(|f| settle.turned(f).yaw));
        turn_in_place(&mut walk, character, hips, &settle, end_yaw);
    }
    Ok(walk)
}

/// The settle from the last step's touchdown on (see [`crate::planning::settle`]): the hips turn about the middle of
/// the feet, and each leg is solved again so its ankle stays where it stood while the foot turns about it.
fn turn_in_place(walk: &mut Walk, character: &Character, hips: usize, settle: &Settle, end_yaw: [Option<f32>; 2]) {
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
        walk.poses[k][hips] = to_transform(parent.inverse() * about(settle.body_turn_rad * w) * before[hips]);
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

/// Per side, the pitch of a source's foot→toe bone while that foot carries the body (the middle frame of each step
/// it supports, median over the source's steps), rad below the horizontal; `None` without toes or steps.
fn flat_foot_pitch(library: &Library, source: usize, map: &BoneMap) -> [Option<f32>; 2] {
    let src = &library.sources[source];
    [Side::Left, Side::Right].map(|side| {
        let [_, _, foot, toe] = Role::leg(side).map(|r| map.get(r));
        let (foot, toe) = (foot?, toe?);
        let mut pitches: Vec<f32> = library
            .steps
            .iter()
            .filter(|s| s.source == source && s.support() == side && !s.mirrored && s.frame_count() > 0)
            .take(15)
            .map(|s| {
                let p = s.joint_positions(&src.skeleton, &src.translating_joints, s.frame_count() / 2);
                crate::walk::retarget::pitch_of(p[toe] - p[foot])
            })
            .filter(|p| p.is_finite())
            .collect();
        pitches.sort_by(f32::total_cmp);
        pitches.get(pitches.len() / 2).copied()
    })
}

/// World positions of `node` in every frame.
pub fn node_track(walk: &Walk, character: &Character, node: usize) -> Vec<Vec3> {
    walk.poses.iter().map(|p| character.world_from_nodes(p, walk.world_from_model)[node].w_axis.truncate()).collect()
}

fn find_planted(walk: &Walk, character: &Character) -> [Vec<Span>; 2] {
    let dt = 1.0 / walk.fps;
    [0, 1].map(|s| {
        let ankle = node_track(walk, character, walk.legs[s][2]);
        let toe = walk.toes[s].map(|t| node_track(walk, character, t));
        foot_contacts(&ankle, toe.as_deref(), dt, &ContactParams::default())
    })
}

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
fn set_leg(character: &Character, pose: &mut [Transform], parent: Mat4, leg: [usize; 3], solved: (Mat4, Mat4, Mat4)) {
    let ([u, l, f], (nu, nl, nf)) = (leg, solved);
    pose[u] = to_transform(parent.inverse() * nu);
    let above_lower = segment_world(character, pose, u, nu, l);
    pose[l] = to_transform(above_lower.inverse() * nl);
    let above_foot = segment_world(character, pose, l, nl, f);
    pose[f] = to_transform(above_foot.inverse() * nf);
}

pub(crate) fn to_transform(m: Mat4) -> Transform {
    let (scale, rotation, translation) = m.to_scale_rotation_translation();
    Transform { translation, rotation: rotation.normalize(), scale }
}

/// Per side, where the plan puts each of its footprints and from when to when, s: a step's support foot over the
/// step, and the last step's landing foot from its end on.
fn footprint_times(plan: &Plan) -> [Vec<(f32, f32, glam::Vec2)>; 2] {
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
fn lock_feet(walk: &mut Walk, character: &Character, fade: usize, footprints: &[Vec<(f32, f32, glam::Vec2)>; 2]) {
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
        for (k, target) in targets.iter_mut().enumerate() {
            let world = character.world_from_nodes(&walk.poses[k], walk.world_from_model);
            // The leg IK keeps the foot's orientation, so the height its heel needs is known before solving.
            target.y = target.y.max(floor).max(ankle_height_for(world[f], &heel));
            if target.distance(ankle[k]) < 1e-5 {
                continue;
            }
            let right = world[walk.legs[1][0]].w_axis.truncate() - world[walk.legs[0][0]].w_axis.truncate();
            let solved = two_bone_ik(world[u], world[l], world[f], *target, right);
            let parent = character.nodes[u].parent.map_or(walk.world_from_model, |p| world[p]);
            set_leg(character, &mut walk.poses[k], parent, [u, l, f], solved);
        }
        if let Some(toe) = walk.toes[s] {
            keep_toe_up(walk, character, f, toe);
            bend_toe(walk, character, f, toe);
        }
    }
}

/// Farther than this from where the character's ankle stands, m, a footprint is not the one it stands on: the
/// plan's footprints and the character's ankles differ by the proportions of the two skeletons' feet, centimetres.
const FOOTPRINT_REACH_M: f32 = 0.15;
