//! Stitching: a plan of steps becomes one continuous motion of a glTF character at a fixed rate.
//!
//! Each output frame samples its step's source frames ([`crate::walk::sample`]: resampled, rotations slerped and
//! translations lerped), places them in the world by the step's footprint transform, and retargets them onto the
//! character. Seams are hidden by offset blending ([`crate::walk::blend`], a light inertialization): at a seam the
//! difference between the last pose and the new step's first pose, per joint rotation and for the hips, is added to
//! the new step and decays to nothing over `blend_s` with a smoothstep, so nothing jumps while the new step's own
//! motion plays from its first frame. Then the feet are locked: wherever a foot is planted (contact spans found on
//! the blended motion, the same rule as for the captures; in running steps, the support's contact in its own capture,
//! [`crate::walk::planted::planted_with_runs`]) it is held at its mean planted position by two-bone leg IK,
//! the knee kept in its plane and the foot keeping its orientation, with the lock faded in and out over `release_s`
//! at touchdown and lift-off. No ankle goes below its bind-pose height, and a toe that would (a foot longer or an
//! ankle lower than the capture's, pitched down at toe-off) turns the foot about the ankle instead, and the toe bends
//! up where its skin would go through the floor (`walk::toes`). A walk whose feet are never planted is refused: its
//! metrics would read 0 for a rig that is not being driven.

use std::collections::HashMap;

use glam::{Mat4, Vec3};
use rayon::prelude::*;

use crate::motion::feet::Side;
use crate::motion::library::Library;
use crate::motion::steps::Gait;
use crate::planning::plan::{Plan, PlannedStep};
use crate::planning::settle::last_feet;
use crate::walk::blend::blend_seams;
use crate::walk::character::{Character, Transform};
use crate::walk::lock::{footprint_times, lock_feet};
use crate::walk::planted::planted_with_runs;
use crate::walk::retarget::{BoneMap, Joints, RetargetError, Retargeter, Role, leg_length};
use crate::walk::sample::{PlanSampler, Scratch, world_positions_with};
use crate::walk::turn::turn_in_place;
use crate::walk::{Error, PlanMismatch, Walk};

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
    let inputs = Inputs { library, plan, options, earlier: None, keep: false };
    stitch_with(inputs, character, target_map).map(|(walk, _)| walk)
}

/// The poses a stitch made of each frame before blending, with what they were made from, so that the next stitch
/// of a plan that begins with the same steps (the viewer's refit after an edit, which keeps the steps before the
/// change) poses only the frames after them ([`stitch_reusing`]). The caller keeps it with the library and the
/// character it was made for: only the bone map and options are checked here.
#[derive(Clone, Debug, Default)]
pub struct Posed {
    steps: Vec<PlannedStep>,
    start_s: f32,
    target_map: BoneMap,
    options: Option<StitchOptions>,
    step_of_frame: Vec<usize>,
    raw: Vec<Vec<Transform>>,
    reused: usize,
}

impl Posed {
    /// How many of its frames were taken from the earlier stitch rather than posed.
    pub fn reused(&self) -> usize {
        self.reused
    }

    /// How many frames it holds.
    pub fn frames(&self) -> usize {
        self.raw.len()
    }

    /// The pose of frame `k` if a stitch of `plan` with these options poses it as this one did: the same step at
    /// the same place in the plan, the walk starting at the same time, so at the same time in the step.
    fn frame(
        &self,
        k: usize,
        step_index: usize,
        plan: &Plan,
        target_map: &BoneMap,
        options: &StitchOptions,
    ) -> Option<&[Transform]> {
        let same = self.options.as_ref() == Some(options)
            && plan.steps.first().is_some_and(|s| s.start_s.to_bits() == self.start_s.to_bits())
            && self.step_of_frame.get(k) == Some(&step_index)
            && self.steps.get(step_index) == plan.steps.get(step_index)
            && &self.target_map == target_map;
        same.then(|| self.raw[k].as_slice())
    }
}

/// As [`stitch`], posing only the frames whose step differs from `earlier`'s (made by a stitch of this library onto
/// this character), and keeping this stitch's poses for the next. The walk is bit for bit [`stitch`]'s: a frame's
/// pose before blending depends on its step and its time alone, and blending, locking and the rest are done again
/// over the whole walk.
pub fn stitch_reusing(
    library: &Library,
    plan: &Plan,
    character: &Character,
    target_map: &BoneMap,
    options: &StitchOptions,
    earlier: Option<&Posed>,
) -> Result<(Walk, Posed), Error> {
    let inputs = Inputs { library, plan, options, earlier, keep: true };
    let (walk, posed) = stitch_with(inputs, character, target_map)?;
    Ok((walk, posed.unwrap_or_default()))
}

/// What a stitch is made from besides the character: the plan, its library and options, and the poses of an
/// earlier stitch to take where they apply, keeping its own where `keep`.
#[derive(Clone, Copy)]
struct Inputs<'a> {
    library: &'a Library,
    plan: &'a Plan,
    options: &'a StitchOptions,
    earlier: Option<&'a Posed>,
    keep: bool,
}

/// [`stitch`] from `inputs`.
fn stitch_with(inputs: Inputs, character: &Character, target_map: &BoneMap) -> Result<(Walk, Option<Posed>), Error> {
    crate::walk::retarget::check_target(character, target_map)?;
    let feet = crate::walk::retarget::ik_feet(character, target_map)?;
    let (walk, posed) = if feet.iter().any(Option::is_some) {
        let chained = crate::walk::retarget::Rechained::new(character, target_map, &feet);
        let (walk, posed) = stitch_chained(inputs, &chained.character, &chained.map)?;
        (chained.walk_back(walk, character), posed)
    } else {
        stitch_chained(inputs, character, target_map)?
    };
    crate::walk::travel::check_feet_travel(&walk, character)?;
    Ok((walk, posed))
}

/// [`stitch_with`] onto a character whose feet are below their lower legs.
fn stitch_chained(inputs: Inputs, character: &Character, target_map: &BoneMap) -> Result<(Walk, Option<Posed>), Error> {
    let Inputs { library, plan, options, earlier, keep } = inputs;
    let fps = options.fps.max(1.0);
    let (Some(first), Some(last)) = (plan.steps.first(), plan.steps.last()) else {
        return Err(PlanMismatch::NoSteps("stitch").into());
    };
    // The character's own faults are named on its file, before any capture is read.
    crate::walk::retarget::check_target(character, target_map)?;
    let floor = character.rest_floor_m();
    let mut frames = ((last.end_s() - first.start_s) * fps).round().max(1.0) as usize;
    if let Some(settle) = plan.settle {
        // Up to the first frame at or past the settle's end: the walk ends turned all the way.
        frames = frames.max(((settle.end_s() - first.start_s) * fps).ceil() as usize + 1);
    }
    // Each frame's step, in order; then each capture's retargeter, the captures in parallel; then the frames are
    // posed in parallel, each from its own step alone. Faults are named as when frames were posed one after another:
    // at the first frame that plays a step or capture missing from the library, or a capture that cannot be
    // retargeted.
    let mut located = Vec::with_capacity(frames);
    let mut first_sources: Vec<(usize, &crate::motion::library::Source)> = Vec::new();
    let mut sampler = PlanSampler::new(library, plan);
    let mut missing = None;
    for k in 0..frames {
        let t = first.start_s + k as f32 / fps;
        let (step_index, step, source) = match sampler.locate(t) {
            Ok(found) => found,
            Err(e) => {
                missing = Some(e);
                break;
            }
        };
        if !first_sources.iter().any(|(s, _)| *s == step.source) {
            first_sources.push((step.source, source));
        }
        located.push((t, step_index, step, source));
    }
    let set_up: Vec<Result<(Retargeter, BoneMap), Error>> = first_sources
        .par_iter()
        .map(|&(index, source)| {
            let map = source_map(library, index);
            let mut r = Retargeter::new(&source.skeleton, &map, character, target_map, floor)
                .map_err(|e| Error::CaptureRetarget { path: source.path.clone(), source: e })?;
            r.match_foot_pitch(flat_foot_pitch(library, index, &map));
            Ok((r, map))
        })
        .collect();
    let mut retargeters: HashMap<usize, Retargeter> = HashMap::new();
    let mut source_maps: HashMap<usize, BoneMap> = HashMap::new();
    for (&(index, _), made) in first_sources.iter().zip(set_up) {
        let (r, map) = made?;
        retargeters.insert(index, r);
        source_maps.insert(index, map);
    }
    if let Some(e) = missing {
        return Err(e);
    }
    let world_from_model = located.last().map_or(Mat4::IDENTITY, |l| retargeters[&l.2.source].world_from_model);
    let contacts_until_s = crate::walk::planted::run_contacts_until_s(library, plan);
    let liftoffs = running_liftoffs(library, plan, &contacts_until_s, &retargeters, &source_maps);
    let reused = std::sync::atomic::AtomicUsize::new(0);
    let raw: Vec<Vec<Transform>> = located
        .par_iter()
        .enumerate()
        .map_init(Scratch::default, |scratch, (k, &(t, step_index, step, source))| {
            if let Some(pose) = earlier.and_then(|e| e.frame(k, step_index, plan, target_map, options)) {
                reused.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                return pose.to_vec();
            }
            let world_pos = world_positions_with(scratch, source, step, &plan.steps[step_index], t);
            let retargeter = &retargeters[&step.source];
            // Bone lengths are the source's own (its offsets may not be), so the leg ratio comes from this pose.
            let scale = retargeter.target_leg_m / leg_length(&world_pos, &source_maps[&step.source]).max(1e-3);
            // Root translation scaled by the legs' ratio about the planted (support) ankle: the hips keep the
            // source's place relative to that foot in proportion to the character, so the planted foot stays on its
            // footprint whatever the proportions, and the ankle sits at the character's own ankle height.
            let support_ankle = world_pos[source_maps[&step.source].get(Role::leg(step.support())[2]).unwrap_or(0)];
            let offset = (world_pos[retargeter.source_hips()] - support_ankle) * scale;
            let ankle_rest = retargeter.ankle_height_m[step.support().index()];
            let hips_y = match liftoffs[step_index] {
                // A running step's support foot is down only for its first fifth of a second, then rises behind
                // the body and swings through the flight. While it is down the hips stand on it as a walk's do
                // (measured from that ankle, at the character's ankle height, scaled by the legs). Once it lifts,
                // measured from the rising ankle the hips sank by as much as it rose (a sprint onto CesiumMan ran
                // crouched, its hips at a median 0.33 m against a walk's 0.61 m); so from then on they keep their
                // height above that ankle as it lifted, scaled by the legs' ratio, and the capture's own rise and
                // fall about it unscaled by the legs (a body in the air falls at g whatever its size) but by the
                // square of the step's time warp, so that a flight warped to last longer rises higher and its fall
                // keeps gravity's (a sprint's steps sped up to 0.8 of their time fell at 1.33 g on the capture's
                // clock; every path's flights now fall at 0.90-1.08 of the captures' own).
                Some(Liftoff { lift_s, ankle_y, hips_y, gravity }) if t >= lift_s => {
                    ankle_rest + (hips_y - ankle_y) * scale + (world_pos[retargeter.source_hips()].y - hips_y) * gravity
                }
                _ => ankle_rest + offset.y,
            };
            let hips = Vec3::new(support_ankle.x + offset.x, hips_y, support_ankle.z + offset.z);
            retargeter.pose(character, &world_pos, hips)
        })
        .collect();
    let step_of_frame: Vec<usize> = located.iter().map(|l| l.1).collect();
    let seams: Vec<usize> = (1..frames).filter(|&k| step_of_frame[k] != step_of_frame[k - 1]).collect();
    let posed = keep.then(|| Posed {
        steps: plan.steps.clone(),
        start_s: first.start_s,
        target_map: target_map.clone(),
        options: Some(*options),
        step_of_frame: step_of_frame.clone(),
        raw: raw.clone(),
        reused: reused.into_inner(),
    });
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
    walk.planted = planted_with_runs(&walk, character, plan, &contacts_until_s, &step_of_frame);
    // A foot never planted in a walk of several steps is not following the captures (its leg is not the one the
    // mesh hangs from, or it moves in other units); measuring it would report 0 skate for a broken walk.
    if plan.steps.len() > 1
        && let Some(side) = [Side::Left, Side::Right].into_iter().find(|s| walk.planted[s.index()].is_empty())
    {
        let ankle = &character.nodes[walk.legs[side.index()][2]].name;
        return Err(RetargetError::NeverPlanted {
            what: character.path.display().to_string(),
            side: side.name(),
            ankle: ankle.clone(),
            steps: plan.steps.len(),
            walked_mps: fastest_walk_mps(library, plan).filter(|&v| v > crate::planning::gait::WALK_LIMIT_MPS),
        }
        .into());
    }
    if options.lock_feet {
        lock_feet(&mut walk, character, (options.release_s * fps).round() as usize, &footprint_times(plan));
    }
    if let (Some(settle), Some(hips)) = (plan.settle, target_map.get(Role::Hips)) {
        let end_yaw = last_feet(&plan.steps).map(|f| f.map(|f| settle.turned(f).yaw));
        turn_in_place(&mut walk, character, hips, &settle, end_yaw);
    }
    Ok((walk, posed))
}

/// The plan's fastest walking step, root start to end over its time, m/s; none without walking steps.
fn fastest_walk_mps(library: &Library, plan: &Plan) -> Option<f32> {
    plan.steps
        .iter()
        .filter(|s| library.steps.get(s.library_step).is_some_and(|c| c.gait == Gait::Walk))
        .filter_map(|s| Some(s.root.first()?.distance(*s.root.last()?) / (s.end_s() - s.start_s).max(1e-3)))
        .reduce(f32::max)
}

/// A running step's support ankle and source hips as that foot lifts off: their heights above the capture's floor,
/// m, and when, from which on the hips follow the capture's rise and fall.
#[derive(Clone, Copy)]
struct Liftoff {
    /// When its support foot lifts, on the plan's clock, s.
    lift_s: f32,
    ankle_y: f32,
    hips_y: f32,
    /// What the capture's rise and fall is scaled by so that it keeps gravity's pull on the plan's clock: the square
    /// of the step's time warp (a flight warped to last 1.2 times as long rises 1.44 times as high, as a body
    /// thrown for that long does).
    gravity: f32,
}

/// For each step of `plan`, where it runs, its [`Liftoff`]; `None` for a walking step, whose support foot is down
/// all through it.
fn running_liftoffs(
    library: &Library,
    plan: &Plan,
    contacts_until_s: &[Option<f32>],
    retargeters: &HashMap<usize, Retargeter>,
    maps: &HashMap<usize, BoneMap>,
) -> Vec<Option<Liftoff>> {
    let mut scratch = Scratch::default();
    plan.steps
        .iter()
        .zip(contacts_until_s)
        .map(|(planned, until_s)| {
            let step =
                library.steps.get(planned.library_step).filter(|s| s.gait == Gait::Run && s.frame_count() > 0)?;
            let (source, retargeter, map) =
                (library.sources.get(step.source)?, retargeters.get(&step.source)?, maps.get(&step.source)?);
            // Where the foot is never seen lifting, its last frame.
            let last_s = planned.start_s + (step.frame_count() - 1) as f32 * planned.frame_time_s;
            let lift_s = (*until_s)?.min(last_s);
            let at = world_positions_with(&mut scratch, source, step, planned, lift_s);
            let ankle = at.get(map.get(Role::leg(step.support())[2])?)?;
            let (hips_y, warp) = (at.get(retargeter.source_hips())?.y, planned.adapt.time_scale);
            Some(Liftoff { lift_s, ankle_y: ankle.y, hips_y, gravity: warp * warp })
        })
        .collect()
}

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
            .enumerate()
            .filter(|(_, s)| s.source == source && s.support() == side && !s.mirrored && s.frame_count() > 0)
            .take(15)
            .map(|(i, s)| {
                // The middle of the foot's time on the ground: a walking step's middle frame, a running step's
                // contact's (its middle frame is in the flight, the foot behind the body and pointing down; taken as
                // flat, it turned a runner's planted feet toes-up and lifted them off the floor, the ankle 2.6 cm
                // above its height in a walk and the toes 6 cm).
                let down = match s.gait {
                    Gait::Run => crate::walk::planted::run_contact_frames(library, i).min(s.frame_count()) / 2,
                    Gait::Walk => s.frame_count() / 2,
                };
                let p = s.joint_positions(&src.skeleton, &src.translating_joints, down);
                crate::walk::retarget::pitch_of(p[toe] - p[foot])
            })
            .filter(|p| p.is_finite())
            .collect();
        pitches.sort_by(f32::total_cmp);
        pitches.get(pitches.len() / 2).copied()
    })
}
