//! Cutting a take into steps and normalising each into its support foot's frame.
//!
//! A step is one swing of a foot over the other, planted, foot. It runs from the middle of the double support before
//! lift-off to the middle of the double support after touchdown (the support foot's own lift-off), so consecutive
//! steps of a walk tile time exactly and the support foot, at the origin facing +X, is down for the whole step.
//! Midpoints also absorb the few frames that contact detection trims off each contact, where a strict "support
//! covers the swing" rule would throw brisk walks away. At a start or a stop the stance margin is capped.

use glam::{Quat, Vec2, Vec3};
use serde::{Deserialize, Serialize};

use crate::motion::contact::Span;
use crate::motion::feet::Side;
use crate::motion::ground::{GroundFrame, dir_of, ground, wrap_angle, yaw_of, yaw_rotation};
use crate::motion::kinematics::{heading_from_hips, pose_frame};
use crate::motion::skeleton::Skeleton;
use crate::motion::take::Take;

/// A foot on the ground: where and which way it points.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Footprint {
    /// Ankle position on the ground, `(x, z)`, m.
    pub position: Vec2,
    /// Heel-to-toe direction as yaw, rad.
    pub yaw: f32,
}

/// Parameters for cutting steps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepParams {
    /// Most stance time kept before lift-off and after touchdown, where the other foot stays down long (a start or
    /// a stop), s.
    pub max_double_support_s: f32,
    /// Least fraction of the swing during which the support foot must be detected on the ground.
    pub min_support_fraction: f32,
}

impl Default for StepParams {
    /// Double support in walking lasts about 0.1–0.3 s, so 0.3 s on each side keeps slow walks whole and ends a
    /// stop gracefully; contact detection trims a few frames off each contact, so the support foot need only be
    /// seen down for 60% of the swing (a run or a hop has it down for none).
    fn default() -> Self {
        Self { max_double_support_s: 0.3, min_support_fraction: 0.6 }
    }
}

/// One step: a swing of one foot over the other, normalised so the support foot is at the origin facing +X.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Step {
    /// Index of the source file in its library.
    pub source: usize,
    /// Foot in the air.
    pub swing: Side,
    /// First frame in the source file (swing foot lift-off).
    pub first_frame: usize,
    /// Frame where the swing foot touches down.
    pub touchdown_frame: usize,
    /// One past the last frame.
    pub end_frame: usize,
    /// Seconds between frames.
    pub frame_time_s: f32,
    /// Where the support foot stood in the capture: maps this step's frame into the capture's ground.
    pub capture_from_step: GroundFrame,
    /// Height of the support foot's lowest joint in the capture, m (subtracted from every height here).
    pub floor_height_m: f32,
    /// Where the swing foot stood before lifting off.
    pub swing_start: Footprint,
    /// Where the swing foot lands.
    pub swing_end: Footprint,
    /// Pelvis on the ground, one per frame.
    pub root: Vec<Vec2>,
    /// Pelvis height above the support foot's floor, per frame, m.
    pub root_height_m: Vec<f32>,
    /// Body heading from the hips, per frame, rad.
    pub root_heading: Vec<f32>,
    /// Local joint rotations, `frame * joints + joint`; the skeleton root's is its orientation in this step's frame.
    pub pose_rotations: Vec<Quat>,
    /// Local translations of the source's translating joints (roots first, in this step's frame), per frame:
    /// `frame * translating + i`, joints as listed in [`crate::motion::take::Take::translating_joints`].
    pub pose_translations: Vec<Vec3>,
    /// True for a left-right mirror image of a captured step (see [`crate::motion::mirror`]).
    pub mirrored: bool,
}

impl Step {
    /// The foot that stays planted.
    pub fn support(&self) -> Side {
        self.swing.other()
    }

    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.end_frame.saturating_sub(self.first_frame)
    }

    /// Duration, s.
    pub fn duration_s(&self) -> f32 {
        self.frame_count() as f32 * self.frame_time_s
    }

    /// Distance from the support foot to where the swing foot lands, m (the gait literature's step length).
    pub fn length_m(&self) -> f32 {
        self.swing_end.position.length()
    }

    /// Turn of the swing foot from lift-off to landing, rad.
    pub fn turn(&self) -> f32 {
        wrap_angle(self.swing_end.yaw - self.swing_start.yaw)
    }
}

/// Steps found in a take, and why others were not kept.
#[derive(Clone, Debug, Default)]
pub struct Extraction {
    /// Steps in time order.
    pub steps: Vec<Step>,
    /// Swings cut off by the start or end of a piece of motion.
    pub cut_off: usize,
    /// Swings with the other foot off the ground for much of them (a hop or a run).
    pub no_support: usize,
}

fn footprint(take: &Take, side: Side, span: Span) -> Footprint {
    let foot = take.feet.foot(side);
    let mut position = Vec2::ZERO;
    let mut direction = Vec2::ZERO;
    for f in span.start..span.end {
        let ankle = take.poses.position(f, foot.ankle);
        position += ground(ankle);
        direction += match foot.toe {
            Some(t) => (ground(take.poses.position(f, t)) - ground(ankle)).normalize_or_zero(),
            None => dir_of(heading(take, f)),
        };
    }
    Footprint { position: position / span.len() as f32, yaw: yaw_of(direction) }
}

fn heading(take: &Take, frame: usize) -> f32 {
    let (l, r) = (take.feet.foot(Side::Left).hip, take.feet.foot(Side::Right).hip);
    heading_from_hips(take.poses.position(frame, l), take.poses.position(frame, r))
}

/// Cuts a take into normalised steps; `source` is recorded in each.
pub fn extract_steps(take: &Take, source: usize, params: &StepParams) -> Extraction {
    let mut out = Extraction::default();
    let mut candidates = Vec::new();
    let dt = take.clip.frame_time_s;
    let cap = (params.max_double_support_s / dt).round() as usize;
    for swing in [Side::Left, Side::Right] {
        let support = swing.other();
        for pair in take.contacts[swing.index()].windows(2) {
            let (before, after) = (pair[0], pair[1]);
            let Some(segment) = take.segments.iter().find(|s| s.contains(before.start)) else { continue };
            if !segment.contains(after.start) {
                out.cut_off += 1;
                continue;
            }
            let (liftoff, touchdown) = (before.end, after.start);
            let overlap = |c: &Span| c.end.min(touchdown).saturating_sub(c.start.max(liftoff));
            let held =
                take.contacts[support.index()].iter().filter(|c| segment.contains(c.start)).max_by_key(|c| overlap(c));
            let Some(&held) =
                held.filter(|c| overlap(c) as f32 >= params.min_support_fraction * (touchdown - liftoff) as f32)
            else {
                out.no_support += 1;
                continue;
            };
            // The support foot landed at held.start and lifts at held.end; the step spans the middles of the
            // double supports around the swing, capped where the support foot stands long.
            let first = (held.start + liftoff).div_ceil(2).max(liftoff.saturating_sub(cap)).max(segment.start);
            // A step ends once its swing foot is down, even where detection lifts the support foot a few frames
            // before that.
            let end = if held.end < segment.end {
                (touchdown + held.end).div_ceil(2).min(touchdown + cap).max(touchdown)
            } else if touchdown + cap <= segment.end {
                touchdown + cap
            } else {
                out.cut_off += 1;
                continue;
            };
            candidates.push(Candidate { swing, first, touchdown, end, held, before, after });
        }
    }
    // Steps whose stance margins overlap (a foot that taps twice while the other stays down, or a short double
    // support) are split between the first one's touchdown and the second one's lift-off.
    candidates.sort_by_key(|c| c.first);
    let mut kept: Vec<Candidate> = Vec::with_capacity(candidates.len());
    for mut c in candidates {
        if let Some(prev) = kept.last_mut().filter(|p| c.first < p.end) {
            // Never before the first one's touchdown: where contact detection leaves both feet up for a few frames,
            // the second step starts just after its lift-off instead.
            let boundary = (prev.touchdown + c.before.end).div_ceil(2).max(prev.touchdown);
            if boundary <= prev.first || boundary >= c.end {
                out.no_support += 1;
                continue;
            }
            prev.end = boundary;
            c.first = boundary;
        }
        kept.push(c);
    }
    out.steps = kept.into_iter().map(|c| normalise(take, source, &c)).collect();
    out
}

/// A step's frames before normalisation.
#[derive(Clone, Copy)]
struct Candidate {
    swing: Side,
    first: usize,
    touchdown: usize,
    end: usize,
    held: Span,
    before: Span,
    after: Span,
}

fn normalise(take: &Take, source: usize, c: &Candidate) -> Step {
    let Candidate { swing, first, touchdown, end, held, before, after } = *c;
    let support_print = footprint(take, swing.other(), held);
    let frame = GroundFrame { origin: support_print.position, yaw: support_print.yaw };
    let local = |p: Footprint| Footprint { position: frame.to_local(p.position), yaw: wrap_angle(p.yaw - frame.yaw) };
    let foot = take.feet.foot(swing.other());
    let floor_height_m = (held.start..held.end)
        .flat_map(|f| foot.floor_joints().map(move |j| (f, j)))
        .map(|(f, j)| take.poses.position(f, j).y)
        .fold(f32::INFINITY, f32::min);
    let joints = take.clip.skeleton.joint_count();
    let parents = &take.clip.skeleton.parents;
    let unyaw = yaw_rotation(-frame.yaw);
    let mut step = Step {
        source,
        swing,
        first_frame: first,
        touchdown_frame: touchdown,
        end_frame: end,
        frame_time_s: take.clip.frame_time_s,
        capture_from_step: frame,
        floor_height_m,
        swing_start: local(footprint(take, swing, before)),
        swing_end: local(footprint(take, swing, after)),
        root: Vec::with_capacity(end - first),
        root_height_m: Vec::with_capacity(end - first),
        root_heading: Vec::with_capacity(end - first),
        pose_rotations: Vec::with_capacity((end - first) * joints),
        pose_translations: Vec::with_capacity((end - first) * take.translating_joints.len()),
        mirrored: false,
    };
    for f in first..end {
        let pelvis = take.poses.position(f, take.feet.pelvis);
        step.root.push(frame.to_local(ground(pelvis)));
        step.root_height_m.push(pelvis.y - floor_height_m);
        step.root_heading.push(wrap_angle(heading(take, f) - frame.yaw));
        let translations = take.clip.translations(f);
        for &j in &take.translating_joints {
            step.pose_translations.push(if parents[j].is_none() {
                frame.to_local_3d(translations[j]) - Vec3::Y * floor_height_m
            } else {
                translations[j]
            });
        }
        let rotations = take.clip.rotations(f);
        for (j, r) in rotations.iter().enumerate() {
            step.pose_rotations.push(if parents[j].is_none() { unyaw * take.poses.rotation(f, j) } else { *r });
        }
    }
    step
}

impl Step {
    /// Local translations of every joint at `frame` (0-based within the step): the source's rest offsets, and the
    /// step's own for its translating joints. `skeleton` and `translating` are the source's.
    pub fn local_translations(&self, skeleton: &Skeleton, translating: &[usize], frame: usize) -> Vec<Vec3> {
        let mut translations = skeleton.rest_translations.clone();
        let k = translating.len();
        for (i, &j) in translating.iter().enumerate() {
            translations[j] = self.pose_translations[frame * k + i];
        }
        translations
    }

    /// Local rotations of every joint at `frame` (0-based within the step); `joints` is the source's joint count.
    pub fn local_rotations(&self, joints: usize, frame: usize) -> &[Quat] {
        &self.pose_rotations[frame * joints..(frame + 1) * joints]
    }

    /// World positions of every joint at `frame` (0-based within the step), in the step's frame: support foot at the
    /// origin facing +X, its floor at height 0. `skeleton` and `translating` are the source's.
    pub fn joint_positions(&self, skeleton: &Skeleton, translating: &[usize], frame: usize) -> Vec<Vec3> {
        let n = skeleton.joint_count();
        let translations = self.local_translations(skeleton, translating, frame);
        let mut positions = vec![Vec3::ZERO; n];
        let mut rotations = vec![Quat::IDENTITY; n];
        pose_frame(skeleton, &translations, self.local_rotations(n, frame), &mut positions, &mut rotations);
        positions
    }
}
