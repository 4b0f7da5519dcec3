//! Cutting a take into steps and normalising each into its support foot's frame.
//!
//! A step is one swing of a foot over the other, planted, foot. It runs from the middle of the double support before
//! lift-off to the middle of the double support after touchdown (the support foot's own lift-off), so consecutive
//! steps of a walk tile time exactly and the support foot, at the origin facing +X, is down for the whole step.
//! Midpoints also absorb the few frames that contact detection trims off each contact, where a strict "support
//! covers the swing" rule would throw brisk walks away. At a start or a stop the stance margin is capped.
//!
//! A running step has no double support: the support foot lands after the swing foot lifts (a flight) and lifts
//! before it lands (another). Such a step runs from the support foot's touchdown to the swing foot's, flight phase
//! kept, so consecutive running steps tile time exactly too and each holds one contact and one flight; its
//! [`Step::gait`] says so. A walk's steps are cut as before, so the walking library is unchanged.
//!
//! Steps that leave or come to a standstill are marked ([`Step::starts_from_rest`], [`Step::ends_at_rest`]) from the
//! pelvis's ground speed, so a planner can begin and end a walk standing. Nothing here assumes the body faces the way
//! it travels: the frame is the support foot's, so a backward step lands its swing foot at −X and a sideways one
//! off to the side.

use glam::{Quat, Vec2, Vec3};
use serde::{Deserialize, Serialize};

use crate::motion::contact::{Span, moving_average, speeds};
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

/// How a step moves: walking (a foot always down) or running (both feet off the ground for a while).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Gait {
    /// One foot or both always on the ground.
    #[default]
    Walk,
    /// A flight phase: neither foot down.
    Run,
}

impl Gait {
    /// Both gaits, walk first.
    pub const ALL: [Gait; 2] = [Gait::Walk, Gait::Run];

    /// Lower-case name, as printed.
    pub fn name(self) -> &'static str {
        match self {
            Gait::Walk => "walk",
            Gait::Run => "run",
        }
    }

    /// 0 for a walk, 1 for a run.
    pub fn index(self) -> usize {
        self as usize
    }

    /// True for a walk (what a plan file leaves unsaid).
    pub fn is_walk(&self) -> bool {
        *self == Gait::Walk
    }
}

/// Parameters for cutting steps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepParams {
    /// Most stance time kept before lift-off and after touchdown, where the other foot stays down long (a start or
    /// a stop), s.
    pub max_double_support_s: f32,
    /// Least fraction of the swing during which the support foot must be detected on the ground.
    pub min_support_fraction: f32,
    /// The pelvis moving slower than this over the ground (after averaging) is at rest, m/s.
    pub rest_speed_mps: f32,
    /// Width of the centred moving average of the pelvis's ground speed, s.
    pub rest_window_s: f32,
    /// Least fraction of the swing the support foot must be down for in a running step (a swing that the walking
    /// rule, [`Self::min_support_fraction`], refuses, whose support foot lands after the swing foot lifts).
    pub min_run_support_fraction: f32,
    /// Longest contact of a running step's support foot, s: a running foot is down for 0.1–0.25 s, a walking one
    /// for over half a second, so a brisk walk's brief flights (CMU 07's 007_12 at 2.4 m/s, Bandai's skipping
    /// "happy" backward walk) stay walking swings.
    pub max_run_contact_s: f32,
    /// Shortest flight on each side of a running step's support contact, s: a frame of both feet up is detection
    /// trimming a skip's contacts (Bandai's "happy" backward walk), a run's flights last 0.07–0.3 s.
    pub min_run_flight_s: f32,
}

impl Default for StepParams {
    /// Double support in walking lasts about 0.1–0.3 s, so 0.3 s on each side keeps slow walks whole and ends a
    /// stop gracefully; contact detection trims a few frames off each contact, so the support foot need only be
    /// seen down for 60% of the swing (a run or a hop has it down for none).
    ///
    /// Rest, measured on the bundled captures: a standing pelvis sways at 0.01–0.09 m/s (CMU 131 before, between and
    /// after its walks; Bandai's walk_normal_001 before it sets off), and the walks of CMU 07 and 03 and both Bandai
    /// sets, however slow (Bandai's "proud" backward walk, CMU 03 over boxes), never pass a step boundary under
    /// 0.56 m/s. 0.2 m/s sits well between; 0.1 s of averaging (3 frames at 30 fps) takes out mocap jitter, as for contacts.
    ///
    /// A running foot is down for about 0.2 s of a 0.5–0.7 s swing of the other, a third of it, and a dashing one
    /// for 0.1 s of 0.8 s (Bandai's dash_active: 3 frames of 25); a tenth refuses a contact of a frame or two in a
    /// long swing, which is a scuff, not a footfall.
    fn default() -> Self {
        Self {
            max_double_support_s: 0.3,
            min_support_fraction: 0.6,
            rest_speed_mps: 0.2,
            rest_window_s: 0.1,
            min_run_support_fraction: 0.1,
            max_run_contact_s: 0.3,
            min_run_flight_s: 0.05,
        }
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
    /// True for a step off a standstill: the pelvis is at rest ([`StepParams::rest_speed_mps`]) at the first frame, or
    /// in the stance just before it that the cut leaves out (up to [`StepParams::max_double_support_s`], with no step
    /// in between), since a body starting to walk moves its pelvis a few tenths of a second before the foot lifts.
    pub starts_from_rest: bool,
    /// True for a step into a standstill: the pelvis is at rest at the last frame, or in the stance just after it
    /// (as for [`Self::starts_from_rest`]), so the last frame may still be settling (CMU 131_01's last step ends at
    /// 0.4 m/s, at rest 0.2 s later).
    pub ends_at_rest: bool,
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
    /// Walk or run: whether both feet are off the ground during the step. Saved libraries keep it beside the steps
    /// ([`crate::motion::library::Library::to_bytes`]), so a step encodes as it did before gaits.
    #[serde(skip)]
    pub gait: Gait,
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

    /// The pelvis's mean speed over the ground, first frame to last, m/s.
    pub fn speed_mps(&self) -> f32 {
        match (self.root.first(), self.root.last()) {
            (Some(a), Some(b)) if self.root.len() > 1 => {
                a.distance(*b) / ((self.root.len() - 1) as f32 * self.frame_time_s).max(1e-6)
            }
            _ => 0.0,
        }
    }
}

/// Steps found in a take, and why others were not kept.
#[derive(Clone, Debug, Default)]
pub struct Extraction {
    /// Steps in time order.
    pub steps: Vec<Step>,
    /// Swings cut off by the start or end of a piece of motion.
    pub cut_off: usize,
    /// Swings with the other foot off the ground for much of them (a hop, or a run's scuff).
    pub no_support: usize,
}

/// How far above its lowest in a contact a foot's ankle and toe may be for the foot to count as flat, m: a heel or
/// toe comes off the ground by more within a few frames of starting to lift.
const FLAT_FOOT_M: f32 = 0.02;
/// How far a foot with its heel or toe up may point from the flat foot and still count towards the footprint, rad.
const PITCHED_FOOT_LIMIT_RAD: f32 = std::f32::consts::PI / 6.0;

/// Where and which way `side`'s foot stands over the contact `span`, in the take's world: the ankle's mean place, and
/// the heel-to-toe direction of its flat frames (and of those rolled onto heel or toe that point near them).
pub fn footprint(take: &Take, side: Side, span: Span) -> Footprint {
    let foot = take.feet.foot(side);
    let frames = span.start..span.end;
    let height = |f: usize, j: usize| take.poses.position(f, j).y;
    let lowest: Vec<(usize, f32)> =
        foot.floor_joints().map(|j| (j, frames.clone().map(|f| height(f, j)).fold(f32::INFINITY, f32::min))).collect();
    // Per frame: the foot's direction on the ground, and whether it is flat.
    let directions: Vec<(Vec2, bool)> = frames
        .clone()
        .map(|f| {
            let direction = match foot.toe {
                Some(t) => {
                    (ground(take.poses.position(f, t)) - ground(take.poses.position(f, foot.ankle))).normalize_or_zero()
                }
                None => dir_of(heading(take, f)),
            };
            (direction, lowest.iter().all(|&(j, low)| height(f, j) <= low + FLAT_FOOT_M))
        })
        .collect();
    let flat = directions.iter().filter(|d| d.1).map(|d| d.0).sum::<Vec2>().normalize_or_zero();
    // A foot rolled up onto its toes can point anywhere on the ground (Bandai's "happy" sideways walks swing the
    // ankle round past the planted toe, which turned their steps' frames 23° off the planted foot), so such frames
    // count only while they point near the flat foot. Every flat frame counts, so a foot that turns flat on the
    // ground (CMU 131 turning on the spot) keeps the mean of its turn.
    let kept =
        |&(d, is_flat): &(Vec2, bool)| is_flat || flat == Vec2::ZERO || d.dot(flat) >= PITCHED_FOOT_LIMIT_RAD.cos();
    let direction: Vec2 = directions.iter().filter(|d| kept(d)).map(|d| d.0).sum();
    let position: Vec2 = frames.map(|f| ground(take.poses.position(f, foot.ankle))).sum();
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
    let flight = (params.min_run_flight_s / dt).round() as usize;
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
            let swing_frames = (touchdown - liftoff) as f32;
            let (held, gait) = match held {
                Some(&c) if overlap(&c) as f32 >= params.min_support_fraction * swing_frames => (c, Gait::Walk),
                // Running: the support foot lands after the swing foot lifts and lifts before it lands, a flight
                // on either side of its contact.
                Some(&c)
                    if c.start >= liftoff + flight
                        && c.end + flight <= touchdown
                        && overlap(&c) as f32 >= params.min_run_support_fraction * swing_frames
                        && c.len() as f32 * dt <= params.max_run_contact_s =>
                {
                    (c, Gait::Run)
                }
                _ => {
                    out.no_support += 1;
                    continue;
                }
            };
            // The support foot landed at held.start and lifts at held.end; the step spans the middles of the
            // double supports around the swing, capped where the support foot stands long. A running step starts
            // at the support foot's touchdown instead: the flight before it belongs to the step before.
            let first = match gait {
                Gait::Walk => (held.start + liftoff).div_ceil(2).max(liftoff.saturating_sub(cap)).max(segment.start),
                Gait::Run => held.start,
            };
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
            candidates.push(Candidate { swing, first, touchdown, end, held, before, after, segment: *segment, gait });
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
    let speed = root_ground_speed(take, params.rest_window_s);
    let at_rest = |frames: std::ops::Range<usize>| {
        speed.get(frames).is_some_and(|v| v.iter().any(|&v| v < params.rest_speed_mps))
    };
    let same_segment = |i: usize, c: &Candidate| kept.get(i).filter(|o| o.segment == c.segment);
    out.steps = kept
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let mut step = normalise(take, source, c);
            // The stance outside the step where the pelvis may come to rest: as far as the cut would have kept, but
            // never into a neighbouring step, nor across a dropped jump.
            let since = i.checked_sub(1).and_then(|p| same_segment(p, c)).map_or(c.segment.start, |p| p.end);
            let until = same_segment(i + 1, c).map_or(c.segment.end, |n| n.first);
            step.starts_from_rest = at_rest(since.max(c.first.saturating_sub(cap)).min(c.first)..c.first + 1);
            step.ends_at_rest = at_rest(c.end - 1..until.min(c.end + cap).max(c.end));
            step
        })
        .collect();
    out
}

/// The pelvis's speed over the ground per frame, m/s, averaged over `window_s`, each segment on its own so a dropped
/// jump does not count as motion; infinite on dropped frames.
fn root_ground_speed(take: &Take, window_s: f32) -> Vec<f32> {
    let dt = take.clip.frame_time_s;
    let width = ((window_s / dt).round() as usize).max(1);
    let mut out = vec![f32::INFINITY; take.poses.frame_count()];
    for s in &take.segments {
        let track: Vec<Vec3> = (s.start..s.end)
            .map(|f| {
                let p = take.poses.position(f, take.feet.pelvis);
                Vec3::new(p.x, 0.0, p.z)
            })
            .collect();
        out[s.start..s.end].copy_from_slice(&moving_average(&speeds(&track, dt), width));
    }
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
    /// The piece of motion it lies in.
    segment: Span,
    gait: Gait,
}

fn normalise(take: &Take, source: usize, c: &Candidate) -> Step {
    let Candidate { swing, first, touchdown, end, held, before, after, gait, .. } = *c;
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
        starts_from_rest: false,
        ends_at_rest: false,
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
        gait,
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

#[cfg(test)]
impl Step {
    /// A test step of `swing` whose pelvis follows `root` (in its support foot's frame) at `frame_time_s`, facing +X,
    /// the swing foot lifting as far behind the support foot as it lands ahead at `landing`; the unit tests of the
    /// planners and metrics build their libraries from these.
    pub(crate) fn synthetic(swing: Side, root: Vec<Vec2>, frame_time_s: f32, landing: Vec2) -> Self {
        let n = root.len();
        Step {
            source: 0,
            swing,
            first_frame: 10,
            touchdown_frame: 10 + n / 2,
            end_frame: 10 + n,
            frame_time_s,
            starts_from_rest: false,
            ends_at_rest: false,
            capture_from_step: GroundFrame { origin: Vec2::ZERO, yaw: 0.0 },
            floor_height_m: 0.0,
            swing_start: Footprint { position: Vec2::new(-landing.x, landing.y), yaw: 0.0 },
            swing_end: Footprint { position: landing, yaw: 0.0 },
            root_height_m: vec![0.9; n],
            root_heading: vec![0.0; n],
            root,
            pose_rotations: Vec::new(),
            pose_translations: Vec::new(),
            mirrored: false,
            gait: Gait::Walk,
        }
    }
}

#[cfg(test)]
#[path = "steps_cut_tests.rs"]
mod tests;

#[cfg(test)]
#[path = "steps_tests.rs"]
mod closed_form;
