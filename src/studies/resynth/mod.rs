//! Leave-one-out resynthesis: every capture's own pelvis track, with its timing, is the path; it is planned with the
//! library minus that capture and its mirror image, stitched, and compared with the person who walked it.
//!
//! Real walks are the ground truth the built-in paths cannot be: they start from standing, slow into turns and sway
//! with every step. Each capture is scored on where the root is at the same time, where and when the feet land,
//! which way the body faces (from the hips, as in the captures, not the path tangent), and how the stitched motion
//! moves against the same capture stitched through the same pipeline (its own steps in their own places), so the
//! motion ratios compare like with like: same character, same retargeting, same seam blending and foot locking.

mod metrics;
mod plot;
mod report;

pub use metrics::{
    Cadence, Phase, PhaseErrors, SLOW_FRACTION, Scores, TURNING_DEG_PER_S, align_footprints, errors_by_phase,
    footfalls, phases,
};
pub use plot::plot_case;
pub use report::{Group, document, figure_cases, summarise, table};

use std::path::PathBuf;
use std::str::FromStr;

use glam::Vec2;
use rayon::prelude::*;
use serde::Serialize;

use crate::Error;
use crate::motion::feet::Side;
use crate::motion::ground::wrap_angle;
use crate::motion::kinematics::heading_from_hips;
use crate::motion::library::Library;
use crate::motion::take::{LoadOptions, Take};
use crate::planning::path::{Constraints, ControlPoint, Path, PathError, Stance};
use crate::planning::plan::{CostTerms, Plan, PlannedStep, WorldFootprint};
use crate::planning::{BeamFit, BeamOptions, FORWARD_TOLERANCE_RAD, Method, fit, prepare_library, track_off_heading};
use crate::walk::PlanMismatch;
use crate::walk::Walk;
use crate::walk::character::Character;
use crate::walk::retarget::BoneMap;
use crate::walk::stitch::{StitchOptions, stitch};

/// Where the path's control points are put on the capture's pelvis track.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControlSpacing {
    /// One every so many seconds, s.
    Every(f32),
    /// One at every footfall of the capture (and at its start and end).
    Footfalls,
}

impl Default for ControlSpacing {
    /// Every 0.5 s: see docs/evaluation/resynth.md for the spacings measured against each other.
    fn default() -> Self {
        ControlSpacing::Every(0.5)
    }
}

impl FromStr for ControlSpacing {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s == "footfalls" {
            return Ok(ControlSpacing::Footfalls);
        }
        match s.parse::<f32>() {
            Ok(v) if v.is_finite() && (0.05..=10.0).contains(&v) => Ok(ControlSpacing::Every(v)),
            _ => Err(format!("'{s}' is not a control spacing; expected seconds between 0.05 and 10, or 'footfalls'")),
        }
    }
}

impl ControlSpacing {
    /// How it is written in reports.
    pub fn describe(self) -> String {
        match self {
            ControlSpacing::Every(s) => format!("every {s} s"),
            ControlSpacing::Footfalls => "at every footfall".into(),
        }
    }
}

/// How the resynthesis runs.
#[derive(Clone, Debug, Default)]
pub struct ResynthOptions {
    /// The planner.
    pub method: Method,
    /// Where the control points go.
    pub spacing: ControlSpacing,
    /// How plans are stitched (both the synthesized walk and the capture's own).
    pub stitch: StitchOptions,
    /// How the captures are re-read for their pelvis tracks: the options the library was built with.
    pub load: LoadOptions,
    /// Walk only from the capture's first step to the end of its last, leaving out the standing start and end (to
    /// measure what starting from rest costs).
    pub trim_to_steps: bool,
    /// Plan from wherever the path's first point fits, instead of from the feet where the capture stands at its
    /// start (to measure what the start stance is worth).
    pub no_start_stance: bool,
    /// Start standing in that stance even where the capture begins mid-walk, instead of joining it under way.
    pub standing_start: bool,
    /// Stop at the path's end even where the capture ends mid-walk, instead of walking on past it.
    pub stop_at_end: bool,
    /// Under way, let the first step swing either foot instead of the one the capture has in the air.
    pub either_foot: bool,
    /// Average the pelvis track over this window before placing control points, s (0: none): a path through the
    /// walk's low-frequency part, without the sway of every step. Scores still compare with the track as captured.
    pub smooth_s: f32,
    /// The beam planner's settings for `best`, where not its defaults (to measure what the adaptation limits cost).
    pub beam: Option<BeamOptions>,
    /// Ask each capture's own cadence ([`GroundTruth::cadence_hz`]), as a user who knows the style would: what the
    /// path alone does not say.
    pub ask_cadence: bool,
}

/// A capture as ground truth: its longest continuous piece, on the clock of the path made from it.
#[derive(Clone, Debug)]
pub struct GroundTruth {
    /// Its index among the library's sources.
    pub source: usize,
    /// Seconds between frames.
    pub frame_time_s: f32,
    /// Pelvis on the ground per frame, from the piece's first frame (time 0).
    pub root: Vec<Vec2>,
    /// Body heading from the hips per frame, rad.
    pub heading: Vec<f32>,
    /// Its own steps placed where and when they were captured: whole steps only, as the cutter keeps.
    pub plan: Plan,
    /// Every footprint the capture has, in the order the feet were planted: one per contact of either foot in the
    /// piece, so the steps the cutter leaves out at the file's ends are there too. A foot already down on the first
    /// frame has time 0 (its touchdown is not in the file; of two such, the one that lifts first comes first), and
    /// its frames there may show only its toes rolling off, so only its place is compared.
    pub footprints: Vec<WorldFootprint>,
    /// Where its feet stand on its first frame, facing the hips' way: the stance the walk starts in.
    pub start: Stance,
    /// The foot in the air on its first frame, or where both are down the one that lifts first; `None` where that
    /// does not say one foot (neither lifts in the piece, both are in the air, or both lift on the same frame).
    pub swinging: Option<Side>,
}

impl GroundTruth {
    /// How often its feet land, steps per second: its own (whole) steps over their time; `None` without any.
    pub fn cadence_hz(&self) -> Option<f32> {
        let time_s: f32 = self.plan.steps.iter().map(|s| s.end_s() - s.start_s).sum();
        (time_s > 0.0).then(|| self.plan.steps.len() as f32 / time_s)
    }

    /// Duration of the piece, s (first to last frame).
    pub fn duration_s(&self) -> f32 {
        self.root.len().saturating_sub(1) as f32 * self.frame_time_s
    }

    /// True when the pelvis moves faster than a standing one over the first [`MOVING_WINDOW_S`]: the capture begins
    /// mid-walk. Measured on the bundled captures: 0.8–2.2 m/s but for 131_01, 131_02 and Bandai's walk_normal_001
    /// (0.02–0.19 m/s).
    pub fn starts_moving(&self) -> bool {
        moves_at_start(&self.root, self.frame_time_s)
    }

    /// The same at the end: the pelvis still moves over the last [`MOVING_WINDOW_S`], so the take was cut from a
    /// walk that went on. Measured on the bundled captures: 50 of the 52 end so, all but subject 131's two, which stop.
    pub fn ends_moving(&self) -> bool {
        let tail: Vec<Vec2> = self.root.iter().rev().take(moving_frames(self.frame_time_s) + 1).copied().collect();
        moves_at_start(&tail, self.frame_time_s)
    }

    /// The latest a footprint counts as the capture's, s: its last frame, to the nearest frame.
    pub fn last_s(&self) -> f32 {
        self.duration_s() + 0.5 * self.frame_time_s
    }
}

/// See [`GroundTruth::starts_moving`].
fn moves_at_start(root: &[Vec2], frame_time_s: f32) -> bool {
    let k = moving_frames(frame_time_s).min(root.len().saturating_sub(1));
    k > 0 && root[k].distance(root[0]) / (k as f32 * frame_time_s) > crate::planning::REST_SPEED_MPS
}

/// Over how long the hips' heading is averaged for the start stance's facing, s: about a stride.
const STANCE_FACING_S: f32 = 1.0;

/// Over how long a capture's first motion is measured, s: about half a step.
pub const MOVING_WINDOW_S: f32 = 0.3;

/// [`MOVING_WINDOW_S`] in frames.
fn moving_frames(frame_time_s: f32) -> usize {
    (MOVING_WINDOW_S / frame_time_s.max(1e-4)).round() as usize
}

/// One capture resynthesized and scored.
#[derive(Clone, Debug, Serialize)]
pub struct CaptureResult {
    /// The capture file.
    pub file: PathBuf,
    /// Its data set.
    pub dataset: String,
    /// Length of the piece walked, s.
    pub duration_s: f32,
    /// Feet landing while it runs ([`metrics::footfalls`]), whether the cutter kept their steps whole or not.
    pub captured_footfalls: usize,
    /// Feet the plan lands in that time.
    pub planned_footfalls: usize,
    /// Steps the planner chose from (the library without this capture, mirrored where the method mirrors).
    pub library_steps: usize,
    /// The scores.
    #[serde(flatten)]
    pub scores: Scores,
    /// The root and heading errors split by what the capture was doing (in [`Phase::ALL`] order).
    #[serde(skip)]
    pub by_phase: [PhaseErrors; 4],
    /// Why a score could not be measured.
    pub notes: Vec<String>,
    /// What the figures need.
    #[serde(skip)]
    pub detail: Detail,
}

/// The path, the plan and the truth, for figures.
#[derive(Clone, Debug)]
pub struct Detail {
    /// The path made from the capture.
    pub path: Path,
    /// The synthesized plan.
    pub plan: Plan,
    /// The capture's pelvis track per frame and its own steps.
    pub truth: GroundTruth,
}

/// Re-reads `library`'s source `source` and takes its longest continuous piece as ground truth (with `trim`, only
/// from its first step's start to its last step's end).
pub fn ground_truth(library: &Library, source: usize, load: &LoadOptions, trim: bool) -> Result<GroundTruth, Error> {
    let src = library.sources.get(source).ok_or_else(|| {
        crate::walk::Error::from(PlanMismatch::SourcePastLibrary { index: source, sources: library.sources.len() })
    })?;
    let take = Take::load(&src.path, load)?;
    let piece = take
        .segments
        .iter()
        .copied()
        .max_by_key(|s| s.len())
        .ok_or_else(|| Error::input(&src.path, "no continuous motion left after dropping jumps"))?;
    let dt = take.clip.frame_time_s;
    let own = || library.steps.iter().filter(|s| s.source == source && !s.mirrored && piece.contains(s.first_frame));
    let piece = match (own().map(|s| s.first_frame).min(), own().map(|s| s.end_frame).max()) {
        (Some(first), Some(end)) if trim => crate::motion::contact::Span { start: first, end: end.min(piece.end) },
        _ => piece,
    };
    let (left, right) = (take.feet.foot(Side::Left), take.feet.foot(Side::Right));
    let (l, r) = (left.hip, right.hip);
    let root: Vec<Vec2> = (piece.start..piece.end)
        .map(|f| crate::motion::ground::ground(take.poses.position(f, take.feet.pelvis)))
        .collect();
    let heading: Vec<f32> = (piece.start..piece.end)
        .map(|f| heading_from_hips(take.poses.position(f, l), take.poses.position(f, r)))
        .collect();
    let on_ground = |joint: usize| crate::motion::ground::ground(take.poses.position(piece.start, joint));
    // Walking, the hips sway 10-20 deg either way with each step, so the body's facing is their heading over about
    // a stride; standing, it is their heading.
    let stride = if moves_at_start(&root, dt) { ((STANCE_FACING_S / dt.max(1e-4)).round() as usize).max(1) } else { 1 };
    let facing = heading.iter().take(stride).map(|&h| Vec2::from_angle(h)).sum::<Vec2>();
    let start = Stance { left: on_ground(left.ankle), right: on_ground(right.ankle), facing_rad: facing.to_angle() };
    let steps = library
        .steps
        .iter()
        .enumerate()
        .filter(|(_, s)| s.source == source && !s.mirrored && piece.contains(s.first_frame))
        .map(|(i, s)| {
            let start_s = (s.first_frame - piece.start) as f32 * dt;
            PlannedStep::place(library, i, s.capture_from_step, start_s, CostTerms::default())
        })
        .collect();
    let mut contacts: Vec<(Side, crate::motion::contact::Span)> = [Side::Left, Side::Right]
        .into_iter()
        .flat_map(|side| {
            take.contacts[side.index()].iter().filter_map(move |c| {
                let on = crate::motion::contact::Span { start: c.start.max(piece.start), end: c.end.min(piece.end) };
                (!on.is_empty()).then_some((side, on))
            })
        })
        .collect();
    contacts.sort_by_key(|(_, c)| (c.start, c.end));
    // When each foot first lifts: at once for a foot in the air on the first frame.
    let lifts = |side: Side| {
        let first = contacts.iter().find(|(s, _)| *s == side).map(|(_, c)| *c);
        match first {
            Some(c) if c.start == piece.start => (c.end < piece.end).then_some(c.end),
            _ => Some(piece.start),
        }
    };
    // Both feet in the air on the first frame of a run (its flight): the one that lands first is the one swinging.
    // Walking, both are up there only where detection leaves a gap in a double support, which says neither.
    let runs = own().min_by_key(|s| s.first_frame).is_some_and(|s| s.gait == crate::motion::steps::Gait::Run);
    let lands_first = contacts.first().map(|(side, _)| *side).filter(|_| runs);
    let swinging = match (lifts(Side::Left), lifts(Side::Right)) {
        (Some(l), Some(r)) if l == piece.start && r == piece.start => lands_first,
        (Some(l), Some(r)) if l != r => Some(if l < r { Side::Left } else { Side::Right }),
        (Some(_), None) => Some(Side::Left),
        (None, Some(_)) => Some(Side::Right),
        _ => None,
    };
    let footprints: Vec<WorldFootprint> = contacts
        .into_iter()
        .map(|(side, on)| {
            let print = crate::motion::steps::footprint(&take, side, on);
            let time_s = (on.start - piece.start) as f32 * dt;
            WorldFootprint { side, position: print.position, yaw: print.yaw, time_s }
        })
        .collect();
    Ok(GroundTruth {
        source,
        frame_time_s: dt,
        root,
        heading,
        footprints,
        swinging,
        plan: Plan { method: "capture".into(), path: file_stem(&src.path), steps, settle: None },
        start,
    })
}

fn file_stem(path: &std::path::Path) -> String {
    path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
}

/// Closer than this to the previous control point, a point is left out: a path may not repeat a point, and a
/// standing pelvis moves by less.
const MIN_POINT_GAP_M: f32 = 0.005;

/// The path a user would draw for this capture: its pelvis track at the control times, with those times, starting
/// in the stance the capture starts in (unless `no_start`), as a user placing a character where it stands would,
/// and under way there where the capture begins walking (unless `standing_start`): a take cut from a longer walk; it
/// likewise walks on past its end where the capture ends walking (unless `stop_at_end`). A
/// capture that walks sideways or backwards (more than [`FORWARD_TOLERANCE_RAD`] off its heading) also asks, at
/// every point, the facing it had there, as a user wanting that walk would; one walking forwards asks none.
pub fn capture_path(
    truth: &GroundTruth,
    spacing: ControlSpacing,
    smooth_s: f32,
    (no_start, standing_start, stop_at_end, either_foot): (bool, bool, bool, bool),
    name: &str,
) -> Result<Path, Error> {
    let end_s = truth.duration_s();
    let mut times: Vec<f32> = match spacing {
        ControlSpacing::Every(every_s) => {
            let n = (end_s / every_s).floor() as usize;
            // The end gets its own point; a regular one within half a spacing of it would only add a kink.
            (0..=n).map(|i| i as f32 * every_s).filter(|&t| t < end_s - 0.5 * every_s).collect()
        }
        ControlSpacing::Footfalls => {
            let mut t: Vec<f32> = truth.footprints.iter().map(|f| f.time_s).filter(|&t| t > 0.0 && t < end_s).collect();
            t.insert(0, 0.0);
            t
        }
    };
    times.sort_by(f32::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() < 1e-3);
    times.push(end_s);
    let track = smoothed(&truth.root, (smooth_s / truth.frame_time_s).round() as usize / 2);
    let at = |t: f32| track[((t / truth.frame_time_s).round() as usize).min(track.len() - 1)];
    let mut points: Vec<ControlPoint> = Vec::with_capacity(times.len());
    for &t in &times {
        let position = at(t);
        // A pelvis standing still gives no new point: the walker arrives when the capture did and the plan stands
        // there after.
        if points.last().is_none_or(|last| last.position.distance(position) >= MIN_POINT_GAP_M) {
            points.push(ControlPoint { position, time_s: t });
        }
    }
    let path =
        Path::new(name, points).map_err(|e| Error::input(name, format!("its pelvis track is not a path: {e}")))?;
    // Most captures begin mid-walk (a take cut from a longer one): such a start is under way, and its feet may be
    // passing each other. Taken as standing, feet that close are no stance to start from.
    let moving = !standing_start && truth.starts_moving();
    let stands = moving || truth.start.left.distance(truth.start.right) >= crate::planning::path::MIN_STANCE_WIDTH_M;
    let start = (!no_start && stands).then_some(truth.start);
    let under_way = start.is_some() && moving;
    // Over the whole piece, as the planner measures each step.
    let facing_rad = if track_off_heading(&truth.root, &truth.heading).abs() <= FORWARD_TOLERANCE_RAD {
        Vec::new()
    } else {
        let last = truth.heading.len().saturating_sub(1);
        let heading_at = |t: f32| truth.heading[((t / truth.frame_time_s).round() as usize).min(last)];
        path.points().iter().map(|p| Some(wrap_angle(heading_at(p.time_s)))).collect()
    };
    // A take cut from a longer walk ends mid-stride as well: the walk goes on past the path's end.
    let ends_under_way = !stop_at_end && truth.ends_moving();
    // Two feet on the ground do not say which is about to move; the capture's contacts do.
    let swinging = truth.swinging.filter(|_| under_way && !either_foot);
    let asked = Constraints { facing_rad, start, under_way, swinging, ends_under_way, ..Constraints::default() };
    // A first frame mid-stride taken as a standing stance (`standing_start`) may have its feet crossed, which no one
    // stands in: that capture then starts without one (and its result says so).
    let without_start = Constraints { start: None, under_way: false, swinging: None, ..asked.clone() };
    match path.clone().with_constraints(asked) {
        Err(PathError::BadStance { point: "first", .. }) => path.with_constraints(without_start),
        other => other,
    }
    .map_err(|e| Error::input(name, format!("its headings are not a facing: {e}")))
}

/// The default beam settings with every adaptation limit and the pivot scaled by `k` about no change (0: steps as
/// captured, 2: twice as far).
pub fn scaled_limits(k: f32) -> BeamOptions {
    let d = BeamOptions::default();
    let l = d.limits;
    let scale = |(lo, hi): (f32, f32)| ((1.0 - k * (1.0 - lo)).max(0.1), 1.0 + k * (hi - 1.0));
    BeamOptions {
        limits: crate::planning::AdaptLimits {
            time_scale: scale(l.time_scale),
            stride_scale: scale(l.stride_scale),
            bend_rad: k * l.bend_rad,
        },
        max_pivot_rad: k * d.max_pivot_rad,
        turn_about_rad: k * d.turn_about_rad,
        ..d
    }
}

/// `track` averaged over `2 * half + 1` frames, the window shrunk at the ends so the first and last points stay put.
fn smoothed(track: &[Vec2], half: usize) -> Vec<Vec2> {
    (0..track.len())
        .map(|i| {
            let h = half.min(i).min(track.len() - 1 - i);
            track[i - h..=i + h].iter().copied().sum::<Vec2>() / (2 * h + 1) as f32
        })
        .collect()
}

/// The library without `source`'s steps and their mirror images, nor those of any copy of it (a source whose captured
/// steps are the same motion: the file again under another name or in another folder, which would leave the
/// capture's own steps in for the planner to rebuild it from); sources keep their indices.
pub fn leave_out(library: &Library, source: usize) -> Library {
    let motions = step_motions(library);
    let same = |s: usize| s == source || (motions[s] != 0 && motions[s] == motions[source]);
    Library {
        sources: library.sources.clone(),
        steps: library.steps.iter().filter(|s| !same(s.source)).cloned().collect(),
    }
}

/// Per source, a fingerprint of its captured steps' motion (where each is cut, its root track and first pose, bit
/// for bit), 0 for a source without steps. Equal fingerprints are the same capture.
fn step_motions(library: &Library) -> Vec<u64> {
    use std::hash::{Hash, Hasher};
    let mut hashers: Vec<Option<std::collections::hash_map::DefaultHasher>> = vec![None; library.sources.len()];
    for step in library.steps.iter().filter(|s| !s.mirrored) {
        let Some(h) = hashers.get_mut(step.source) else { continue };
        let h = h.get_or_insert_with(Default::default);
        (step.first_frame, step.end_frame).hash(h);
        for p in &step.root {
            (p.x.to_bits(), p.y.to_bits()).hash(h);
        }
        for q in step.pose_rotations.iter().take(64) {
            q.to_array().map(f32::to_bits).hash(h);
        }
    }
    hashers.into_iter().map(|h| h.map_or(0, |h| h.finish().max(1))).collect()
}

/// Resynthesizes every source of `library` (captured steps only; mirrored ones are made here where the method uses
/// them), or only those `only` names, and scores each against its capture.
pub fn run(
    library: &Library,
    only: Option<&[usize]>,
    options: &ResynthOptions,
    character: &Character,
    map: &BoneMap,
) -> Result<Vec<CaptureResult>, Error> {
    let captured = Library {
        sources: library.sources.clone(),
        steps: library.steps.iter().filter(|s| !s.mirrored).cloned().collect(),
    };
    let (planning, _) = prepare_library(captured.clone(), options.method);
    let sources: Vec<usize> = match only {
        Some(list) => list.to_vec(),
        None => (0..library.sources.len()).collect(),
    };
    sources.par_iter().map(|&s| resynth_one(&captured, &planning, s, options, character, map)).collect()
}

/// One capture: truth, path, plan, walks, scores.
fn resynth_one(
    captured: &Library,
    planning: &Library,
    source: usize,
    options: &ResynthOptions,
    character: &Character,
    map: &BoneMap,
) -> Result<CaptureResult, Error> {
    let src = &captured.sources[source];
    let truth = ground_truth(captured, source, &options.load, options.trim_to_steps)?;
    let path = capture_path(
        &truth,
        options.spacing,
        options.smooth_s,
        (options.no_start_stance, options.standing_start, options.stop_at_end, options.either_foot),
        &file_stem(&src.path),
    )?;
    let path = match truth.cadence_hz().filter(|_| options.ask_cadence) {
        Some(hz) => {
            let asked = Constraints { cadence_hz: Some(hz), ..path.constraints().clone() };
            path.with_constraints(asked).map_err(|e| Error::input(&src.path, format!("its cadence: {e}")))?
        }
        None => path,
    };
    let library = leave_out(planning, source);
    if library.steps.is_empty() {
        return Err(Error::input(
            &src.path,
            "left out, no steps remain to plan it with: each capture is planned with the others' steps, so \
             resynthesis needs at least two captures that give steps",
        ));
    }
    let plan = match options.beam {
        Some(beam) if options.method == Method::BEST => {
            crate::planning::check_library(&library)?;
            BeamFit::new(&library, beam).fit(&path, options.method.name())
        }
        _ => fit(&library, &path, options.method)?,
    };
    let mut notes = Vec::new();
    if !options.no_start_stance && path.constraints().start.is_none() {
        notes.push("planned without a start stance: the capture's feet on its first frame are not one".into());
    }
    let mut walk_of = |lib: &Library, plan: &Plan, what: &str| -> Option<Walk> {
        match stitch(lib, plan, character, map, &options.stitch) {
            Ok(w) => Some(w),
            Err(e) => {
                notes.push(format!("{what} not stitched: {e}"));
                None
            }
        }
    };
    let synth = walk_of(&library, &plan, "synthesized walk");
    let own = if truth.plan.steps.is_empty() {
        notes.push("no steps cut from the capture: its own motion level is not measured".into());
        None
    } else {
        walk_of(captured, &truth.plan, "capture's own walk")
    };
    let scores = metrics::score(&truth, &plan, synth.as_ref().zip(own.as_ref()), character, &path);
    let footfalls = metrics::footfalls(&plan, &truth);
    Ok(CaptureResult {
        file: src.path.clone(),
        dataset: src.dataset.clone(),
        duration_s: truth.duration_s(),
        captured_footfalls: footfalls.1,
        planned_footfalls: footfalls.0,
        library_steps: library.steps.len(),
        scores,
        by_phase: metrics::errors_by_phase(&truth, &plan),
        notes,
        detail: Detail { path, plan, truth },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothing_keeps_the_ends_and_removes_a_sway() {
        let track: Vec<Vec2> =
            (0..61).map(|i| Vec2::new(i as f32 * 0.02, if i % 2 == 0 { 0.05 } else { -0.05 })).collect();
        let s = smoothed(&track, 10);
        assert_eq!((s[0], s[60]), (track[0], track[60]));
        assert!(s[30].y.abs() < 0.01, "{}", s[30].y);
        assert!((s[30].x - track[30].x).abs() < 1e-5);
    }

    #[test]
    fn control_spacings_parse_and_say_what_is_wrong() {
        assert_eq!("0.5".parse(), Ok(ControlSpacing::Every(0.5)));
        assert_eq!("footfalls".parse(), Ok(ControlSpacing::Footfalls));
        let e = "0".parse::<ControlSpacing>().expect_err("too small");
        assert!(e.contains("footfalls"), "{e}");
    }

    #[test]
    fn limits_scaled_by_one_are_the_planner_s_own() {
        assert_eq!(scaled_limits(1.0), BeamOptions::default());
        assert_eq!(scaled_limits(0.0).limits, crate::planning::AdaptLimits::NONE);
    }
}
