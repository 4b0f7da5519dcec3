//! Beam search over step sequences, with the richer cost and adapted steps.
//!
//! What it optimises: the sum over the plan's steps of [`CostWeights`]' terms — path and heading error integrated
//! over time, end-of-step error, seam mismatch (root jump, root velocity change, trailing foot, support foot yaw),
//! the size of each adaptation, and the report's reward for long steps.
//!
//! How: the search keeps the `width` best partial plans. Each is extended by every library step whose support foot
//! is the one that just landed. A candidate is placed on that footprint facing as it landed, then adapted in closed
//! form so its last root meets the path where the path is at its (warped) end time: time scale from the ratio of its
//! speed to the path's, stride and turn from the remaining vector, clamped to [`AdaptLimits`], any turn beyond the
//! bend taken as a pivot of the support foot. That gives an O(1) estimate (end error, seams, adaptation); the best
//! `candidates` of each partial plan are then scored frame by frame against the path. Partial plans reach different
//! times, so they are ranked by cost per second of path covered. A choice is final only once every surviving plan
//! descends from it, so a step is judged by the steps it leaves room for: this is the look-ahead that lets the
//! planner take a shorter step now to land a turn later.
//!
//! The search runs twice, `width` and `wider` partial plans wide, and the plan that scores better is kept. Neither
//! width is best everywhere: a wide beam finds cheaper plans on most paths, but can prune the one plan that stands a
//! goal stance, whose cost only shows when it is reached.
//!
//! What a path asks beyond its curve enters the same search. Heading terms compare the body with the facing the
//! path asks ([`SampledPath::facing`]; the tangent where it asks none), so a step that walks sideways or backwards
//! wins where the path asks to be walked that way. Every footprint (the landing, and the support foot as it pivots)
//! is checked against the keep-out regions by its whole outline ([`FootOutline`]); one that touches costs so much
//! that it is never taken while another fits, but is never refused, so the beam always returns a best attempt.
//! Stones, and the goal stance's two feet after them, are targets taken in order: each partial plan carries the
//! index of its next one; a candidate whose landing comes within [`STONE_REACH_M`] of it is re-adapted in closed
//! form (stride, bend and pivot, within their limits) to land on it and pays for what is left, and a target the
//! walk passes ([`STONE_SLACK_S`] after its time) with no foot on it costs a miss and is skipped. Stones are a run
//! of footprints, like stepping stones across a stream: once a foot is on one, the next footprint must be on the
//! next (or that one is missed), while any steps may come before the first and after the last. The stance's two
//! feet are such a run of two. A plan that has stood both stance feet is finished.
//!
//! Where the path asks no facing, people walk forwards: steps that walk sideways or backwards ([`walks_forwards`])
//! are candidates only where it asks one. Without that rule a library holding side walks crabs round every turn:
//! with bandai-1 in the default library `best`'s spiral error went from 34 to 59 mm and its heading error doubled.
//!
//! Where the path doubles back ([`super::turn_about`]), the bend and pivot limits widen to a turn-about's and a step
//! turning the other way round from the path's pays for it; a path that never doubles back is planned as if the
//! wider turn did not exist.
//!
//! Cost: O((width + wider) × steps × (library + candidates × frames per step)); memory O(steps × wider).

use glam::Vec2;
use rayon::prelude::*;

use super::adapt::{AdaptLimits, Adaptation};
use super::cost::{CostWeights, KEEP_OUT_CLEARANCE_M};
use super::features::{REST_SPEED_MPS, StepFeatures};
use super::footprint::{FOOT_HALF_WIDTH_M, FOOT_HEEL_M, FOOT_TOE_M, FootOutline};
use super::greedy::place_first_step;
use super::{PATH_TABLE_HZ, PlanError, Planner, PlannerSpec};
use crate::motion::feet::Side;
use crate::motion::ground::{GroundFrame, rotate, wrap_angle, yaw_of};
use crate::motion::library::Library;
use crate::planning::path::{Path, Region, SampledPath};
use crate::planning::plan::{CostTerms, Plan, PlannedStep, record_lifted};
use crate::planning::settle::Settle;
use crate::planning::turn_about::{
    TURN_ABOUT_LIMIT_RAD, WRONG_WAY_S, WRONG_WAY_TOLERANCE_RAD, the_way_round, turn_about,
};

/// Settings of the beam planner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamOptions {
    /// Partial plans kept by the first search.
    pub width: usize,
    /// Candidates per partial plan scored frame by frame.
    pub candidates: usize,
    /// How far steps may be adapted.
    pub limits: AdaptLimits,
    /// Largest turn of the support foot in place at a seam, rad.
    pub max_pivot_rad: f32,
    /// Partial plans kept by a second search run beside the first, whose plan is taken where it scores better
    /// (0, or equal to `width`: no second search).
    pub wider: usize,
    /// Largest bend and pivot where the path turns about ([`super::turn_about`]), rad; 0: as elsewhere.
    pub turn_about_rad: f32,
    /// The cost's weights.
    pub weights: CostWeights,
}

impl Default for BeamOptions {
    /// Two searches, 8 and 40 partial plans wide, with 8 candidates each; the plan that scores better by the
    /// planner's own measure is kept. Wider finds cheaper plans on most paths (Bandai's left-out walks: root
    /// 0.030 → 0.027 m, footprints 0.105 → 0.084 m, heading 6.1° → 5.1°) but not on all: at 40 alone the door
    /// course's stance is stood 0.16 m off, where 8 stands it within 0.033 m, since the plan that stands it is
    /// pruned on the way (docs/evaluation/resynth-causes.md). Kept side by side, neither search's plan is lost,
    /// at 3.4–4.6 times the planning time of 8 alone (`long`: 33 → 155 ms). Pivots up to 15°, about what a
    /// walker turns on a planted foot.
    fn default() -> Self {
        Self {
            width: 8,
            wider: 40,
            candidates: 8,
            limits: AdaptLimits::default(),
            max_pivot_rad: 15f32.to_radians(),
            turn_about_rad: TURN_ABOUT_LIMIT_RAD,
            weights: CostWeights::default(),
        }
    }
}

impl BeamOptions {
    /// The same two searches with steps used as captured.
    pub fn unadapted() -> Self {
        Self { limits: AdaptLimits::NONE, turn_about_rad: 0.0, ..Self::default() }
    }
}

/// Where a partial plan stands after its last step.
#[derive(Clone, Copy, Debug)]
struct Node {
    parent: Option<u32>,
    step: u32,
    frame: GroundFrame,
    adapt: Adaptation,
    cost: CostTerms,
    start_s: f32,
    end_s: f32,
    /// The foot that just landed: the next support.
    landing: Vec2,
    landing_yaw: f32,
    swing: Side,
    /// This step's support foot: where the next step's trailing foot stands.
    support: Vec2,
    root_end: Vec2,
    velocity_end: Vec2,
    /// Sum of step costs so far.
    total: f32,
    /// Index of the next target (stone or stance foot) to land on.
    next_target: u16,
    /// True once both feet of the goal stance stand where it puts them: the walk ends here.
    stood: bool,
    /// True if the foot that just landed is on a target: the next one must land on the next target.
    on_target: bool,
    /// When a target already missed is paid for, s (infinite: none owed).
    owed_s: f32,
}

/// How near a candidate's landing must come to the next target for it to be adapted onto it, m: about what the
/// stride and bend limits can move a landing (±20% of a 0.7 m step, ±15° of bend and pivot).
pub const STONE_REACH_M: f32 = 0.3;

/// Farther than this from the foot a step stands on, nothing it lands or turns on can touch a target or a
/// keep-out region, m: the longest captured step (1.1 m) stretched by 20%, plus a foot's length.
const TARGET_NEAR_M: f32 = 1.6;

/// How long after its time a target may still be landed on before it counts as missed, s: about two steps, so a
/// plan a little behind the path's clock still takes it.
pub const STONE_SLACK_S: f32 = 1.0;

/// Over how long the path's speed at its start is measured, s: a few frames, under a tenth of a step.
const DEPARTURE_S: f32 = 0.05;

/// Times a first step may wait for, s apart: a tenth of a step.
const WAIT_STEP_S: f32 = 0.05;

/// How far the path must have moved from its first point before the walk has to be under way, m.
const DEPARTED_M: f32 = 0.05;

/// When the path has moved [`DEPARTED_M`] from where it is at `t0` (`end_s` if it never does), s.
fn departure_s(table: &SampledPath, t0: f32, end_s: f32) -> f32 {
    let from = table.position(t0);
    let mut t = t0;
    while t < end_s && table.position(t).distance(from) < DEPARTED_M {
        t += WAIT_STEP_S;
    }
    t.min(end_s)
}

/// How many times more candidates are scored, and partial plans kept, within [`NEAR_TARGET_S`] of the goal stance.
const NEAR_TARGET_FACTOR: usize = 4;

/// How far ahead of the goal stance the search widens, s: the two or three steps that lead onto it.
const NEAR_TARGET_S: f32 = 1.5;

/// A place a foot must land: a stone, or one of the goal stance's feet.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Target {
    position: Vec2,
    side: Option<Side>,
    facing_rad: Option<f32>,
    /// When the walk should be there, s.
    time_s: f32,
    /// True for a foot of the goal stance.
    stance: bool,
}

/// The path's stones in order, then the stance's feet, the one nearer the previous control point first (it is
/// the one the walk comes to first).
fn targets(path: &Path) -> Vec<Target> {
    let c = path.constraints();
    let mut out: Vec<Target> = c
        .stones
        .iter()
        .zip(path.stone_times_s())
        .map(|(s, &time_s)| Target {
            position: s.position,
            side: s.side,
            facing_rad: s.facing_rad,
            time_s,
            stance: false,
        })
        .collect();
    if let Some(stance) = c.stance {
        let points = path.points();
        let before = points[points.len().saturating_sub(2)].position;
        let mut feet = [Side::Left, Side::Right];
        if stance.right.distance(before) < stance.left.distance(before) {
            feet.reverse();
        }
        out.extend(feet.iter().map(|&side| Target {
            position: stance.foot(side),
            side: Some(side),
            facing_rad: Some(stance.facing_rad),
            time_s: path.end_s(),
            stance: true,
        }));
    }
    out
}

/// A keep-out region with a disc around it, so the many footprints far from it cost one distance each.
struct Fence<'p> {
    region: &'p Region,
    centre: Vec2,
    radius_m: f32,
}

impl<'p> Fence<'p> {
    fn new(region: &'p Region) -> Self {
        let (centre, radius_m) = match region {
            Region::Circle { centre, radius_m } => (*centre, *radius_m),
            Region::Polygon(points) => {
                let centre = points.iter().copied().sum::<Vec2>() / points.len().max(1) as f32;
                (centre, points.iter().map(|p| p.distance(centre)).fold(0.0, f32::max))
            }
        };
        Self { region, centre, radius_m }
    }
}

/// What touching the keep-out regions costs a footprint at `ankle` with yaw `yaw_rad`.
fn keep_out_cost(fences: &[Fence], ankle: Vec2, yaw_rad: f32, w: &CostWeights) -> f32 {
    // The outline lies within this disc about its middle.
    let middle = ankle + rotate(Vec2::new(0.5 * (FOOT_TOE_M - FOOT_HEEL_M), 0.0), yaw_rad);
    let reach = (0.5 * (FOOT_TOE_M + FOOT_HEEL_M)).hypot(FOOT_HALF_WIDTH_M) + KEEP_OUT_CLEARANCE_M;
    let mut outline = None;
    fences
        .iter()
        .map(|f| {
            if middle.distance(f.centre) > f.radius_m + reach || f.region.signed_distance(middle) > reach {
                return 0.0;
            }
            let gap = outline.get_or_insert_with(|| FootOutline::of(ankle, yaw_rad)).gap_m(f.region);
            if gap <= 0.0 {
                w.keep_out * (1.0 - gap)
            } else if gap < KEEP_OUT_CLEARANCE_M {
                w.clearance * (KEEP_OUT_CLEARANCE_M - gap)
            } else {
                0.0
            }
        })
        .sum()
}

/// A candidate placed and adapted, before its frame-by-frame score.
#[derive(Clone, Copy, Debug)]
struct Placed {
    step: usize,
    frame: GroundFrame,
    adapt: Adaptation,
    /// When the step's first frame is, s (before the path's start for a first step joined part-way).
    start_s: f32,
    /// The first frame on the path's clock: 0, or how far in a walk under way joins its first step.
    from_frame: usize,
    /// Seam and adaptation cost, the part that does not depend on the frames in between.
    fixed: f32,
    /// `fixed` plus the estimated end error.
    estimate: f32,
    /// The next target after this step.
    next_target: u16,
    /// True if this step lands the goal stance's second foot.
    stood: bool,
    /// True if this step lands on a target.
    on_target: bool,
    /// When a target already missed is paid for, s (infinite: none owed).
    owed_s: f32,
}

/// Beam search with the richer cost, steps used as captured.
pub const BEAM: PlannerSpec = PlannerSpec {
    name: "beam",
    about: "beam search with the richer cost, steps used as captured",
    mirrors: false,
    cost_per_step_second_s: 4.1e-6,
    build: |library| Box::new(BeamFit::new(library, BeamOptions::unadapted()).named(BEAM.name)),
};

/// The default: the beam search over the library and its mirror image, with adapted steps.
pub const BEST: PlannerSpec = PlannerSpec {
    name: "best",
    about: "the default: beam search over the library and its mirror image, with adapted steps",
    mirrors: true,
    cost_per_step_second_s: 3.4e-6,
    build: |library| Box::new(BeamFit::new(library, BeamOptions::default()).named(BEST.name)),
};

/// How far off the body's heading a step may travel and still count as walking forwards, rad. Every straight-walk
/// step of the bundled forward captures lies inside it (CMU 07 at most 7.1°, Bandai's straight walks 8.7°), most of
/// bandai-1's side-walk steps outside (median 21°; backwards 171–180°). Measured frame by frame
/// ([`super::travel_off_heading`]).
pub const FORWARD_TOLERANCE_RAD: f32 = 10.0 * std::f32::consts::PI / 180.0;

/// Steps shorter than this, m, count as forward whatever their direction: the shuffles that start and stop a walk
/// (CMU 131's are 0.13–0.34 m), whose direction is the pelvis's sway more than a way of walking. Bandai-1's side
/// walks are all longer (0.39–0.87 m).
pub const SHUFFLE_M: f32 = 0.35;

/// Steps that turn more than this, rad, count as forward: while the body turns its root swings wide of its
/// heading (Bandai's 90° turns travel up to 60° off it), which is turning, not walking sideways.
pub const TURNING_RAD: f32 = 15.0 * std::f32::consts::PI / 180.0;

/// True unless `step` walks sideways or backwards: steadily (turning less than [`TURNING_RAD`]), over more than
/// [`SHUFFLE_M`], more than [`FORWARD_TOLERANCE_RAD`] off its heading.
pub fn walks_forwards(step: &crate::motion::steps::Step, f: &StepFeatures) -> bool {
    f.travel_off_heading.abs() <= FORWARD_TOLERANCE_RAD
        || step.length_m() < SHUFFLE_M
        || step.turn().abs() > TURNING_RAD
}

/// Most a step onto the goal stance may lengthen or shorten, m, whatever its length.
pub const SETTLING_STRIDE_M: f32 = 0.10;

/// The limits for a step that lands a foot of the goal stance. People place a settling foot where it must go: a
/// shuffle of 0.2 m may become 0.3 m, which the walking limit (a fifth of its stride) would not let it (the door's
/// closing step sat at that limit, its foot 5.6 cm off the stance). Its turn keeps the walking limit: a bend turns
/// the foot and the body with it, away from the stance's facing (tried at 30°: the foot on its mark, 21° turned).
fn settling_limits(walking: &AdaptLimits, stride_m: f32) -> AdaptLimits {
    let by = SETTLING_STRIDE_M / stride_m.max(0.05);
    AdaptLimits {
        time_scale: walking.time_scale,
        stride_scale: (walking.stride_scale.0.min(1.0 - by).max(0.5), walking.stride_scale.1.max(1.0 + by)),
        bend_rad: walking.bend_rad,
    }
}

/// The beam planner over one library.
pub struct BeamFit<'a> {
    library: &'a Library,
    options: BeamOptions,
    name: &'static str,
    features: Vec<StepFeatures>,
    /// Step indices by support side: every step, for where the path asks a facing.
    by_support: [Vec<usize>; 2],
    /// The same, forward steps only, for where it asks none; every step where a side has no forward one.
    forward_by_support: [Vec<usize>; 2],
}

/// A candidate taken onto the targets: its adaptation and pivot (changed where it lands on one), what that costs,
/// and where it leaves the run of targets.
struct Aim {
    adapt: Adaptation,
    pivot_rad: f32,
    asked: f32,
    next_target: usize,
    /// It lands the goal stance's second foot.
    stood: bool,
    /// It lands on a target.
    hit: bool,
    owed_s: f32,
}

/// What one search asks beyond the path: its targets in order and its keep-out regions.
struct Asks<'p> {
    targets: Vec<Target>,
    keep_out: Vec<Fence<'p>>,
    /// When the path ends, s.
    end_s: f32,
}

/// Where a step starts: the footprint it stands on, the previous step's end, and where the trailing foot stood.
#[derive(Clone, Copy)]
struct Seam {
    origin: Vec2,
    yaw: f32,
    previous: Option<(Vec2, Vec2, Vec2)>,
    /// The next target to land on.
    next_target: usize,
    /// True if the foot it stands on is on a target.
    on_target: bool,
    /// When a target already missed is paid for, s (infinite: none owed).
    owed_s: f32,
    /// Frames of the step already behind when it begins: 0, except for the first step of a walk under way.
    phase: usize,
    /// The first step from a standing start stance: the foot it lifts stands where the stance puts it.
    standing: bool,
    /// Which way round the path turns about here (+1 as yaw, -1), if it does and the planner adapts steps for it.
    turn_about: Option<f32>,
}

/// How much more the lifted foot's mismatch costs on the first step from a standing start: that foot is where the
/// stance puts it, and a step that has it elsewhere makes it jump there when the walk begins. On a 5 m walk from
/// feet side by side, ×1 took a walking step whose trailing foot was 0.44 m behind the stance; ×4 the same; ×10 a
/// start step 0.10 m off (the library's nearest), at the cost of lagging a path that leaves at walking speed (path
/// error 0.039 → 0.089 m).
const STANDING_FOOT_FACTOR: f32 = 10.0;

/// Where the swing foot is on the ground at frame `k` of `step`, in the step's frame: its lift-off and landing
/// blended by how far through the swing `k` is (eased, as a foot speeds up and slows down), for seams that join a
/// step part-way.
fn swing_foot_at(step: &crate::motion::steps::Step, k: usize) -> Vec2 {
    let swing = step.touchdown_frame.saturating_sub(step.first_frame).max(1) as f32;
    let eased = crate::motion::ease::smoothstep(k as f32 / swing);
    step.swing_start.position.lerp(step.swing_end.position, eased)
}

impl<'a> BeamFit<'a> {
    /// Prepares the planner; `library` must have steps of both sides (see [`super::check_library`]).
    pub fn new(library: &'a Library, options: BeamOptions) -> Self {
        let features: Vec<StepFeatures> = library.steps.iter().map(StepFeatures::of).collect();
        let mut by_support = [Vec::new(), Vec::new()];
        let mut forward_by_support = [Vec::new(), Vec::new()];
        for (i, s) in library.steps.iter().enumerate() {
            by_support[s.support().index()].push(i);
            if walks_forwards(s, &features[i]) {
                forward_by_support[s.support().index()].push(i);
            }
        }
        for (all, forward) in by_support.iter().zip(forward_by_support.iter_mut()) {
            if forward.is_empty() {
                forward.clone_from(all);
            }
        }
        Self { library, options, features, by_support, forward_by_support, name: BEAM.name }
    }

    /// The same planner reporting itself as `name` (a preset of the beam search).
    pub fn named(self, name: &'static str) -> Self {
        Self { name, ..self }
    }

    /// Which way round the path turns about at `t`, where this planner adapts steps to it.
    fn turns_about(&self, path: &SampledPath, t: f32) -> Option<f32> {
        (self.options.turn_about_rad > 0.0).then(|| turn_about(path, t)).flatten()
    }

    /// The adaptation limits and the largest pivot for a step on `seam`: a turn-about's where the path turns about
    /// there, else those along a curve.
    fn limits_on(&self, seam: &Seam) -> (AdaptLimits, f32) {
        let o = &self.options;
        match seam.turn_about {
            Some(_) => (
                AdaptLimits { bend_rad: o.limits.bend_rad.max(o.turn_about_rad), ..o.limits },
                o.max_pivot_rad.max(o.turn_about_rad),
            ),
            None => (o.limits, o.max_pivot_rad),
        }
    }

    /// Places and adapts step `i` on `seam` at `t`, with its O(1) cost estimate. `t` is when the step begins, or
    /// for a seam that joins it part-way ([`Seam::phase`]) when that frame is.
    fn place(&self, i: usize, seam: Seam, t: f32, path: &SampledPath, asks: &Asks) -> Placed {
        let w = &self.options.weights;
        let f = &self.features[i];
        let step = &self.library.steps[i];
        let from_frame = seam.phase.min(step.root.len().saturating_sub(1));
        let skipped_s = from_frame as f32 * step.frame_time_s;
        // What is left of the step from where it is joined: all of it but for a walk under way.
        let d = (f.duration_s - skipped_s).max(1e-3);
        let (root_from, speed) = if from_frame == 0 {
            (f.root_start, f.speed_mps)
        } else {
            (step.root[from_frame], step.root[from_frame].distance(f.root_end) / d)
        };
        let chord = path.position(t + d).distance(path.position(t)) / d;
        let (limits, max_pivot) = self.limits_on(&seam);
        let time_scale = if chord > 1e-3 { speed / chord } else { limits.time_scale.1 };
        let time_scale = time_scale.clamp(limits.time_scale.0, limits.time_scale.1);
        let end_s = t + (f.last_root_s - skipped_s) * time_scale;
        let target = path.position(end_s);
        let local = rotate(target - seam.origin, -seam.yaw);
        let (stride, pivot, bend) = if seam.previous.is_none() {
            // The first step has no footprint to stand on: it stays where the report puts it, only its time warped.
            (1.0, 0.0, 0.0)
        } else if f.root_end_m > 0.05 {
            // The support foot pivots so the step travels the way the path does, and the bend puts its end on the
            // path. Turning by the bend alone is unstable: the bend turns the landing foot too, the next step
            // inherits that yaw and must bend back further, and the feet zigzag; the pivot resets the yaw each step.
            let mut along = wrap_angle(yaw_of(target - path.position(t)) - seam.yaw - f.travel_yaw);
            let mut onto = wrap_angle(yaw_of(local) - f.root_end_yaw);
            if let Some(sense) = seam.turn_about {
                (along, onto) = (the_way_round(along, sense), the_way_round(onto, sense));
            }
            let pivot = along.clamp(-max_pivot, max_pivot);
            let bend = (onto - pivot).clamp(-limits.bend_rad, limits.bend_rad);
            (local.length() / f.root_end_m, (onto - bend).clamp(-max_pivot, max_pivot), bend)
        } else {
            // A turn on the spot: only the heading can be matched.
            let turn = wrap_angle(path.facing(end_s) - seam.yaw - f.heading_end);
            (1.0, 0.0, seam.turn_about.map_or(turn, |sense| the_way_round(turn, sense)))
        };
        let adapt = limits.clamp(Adaptation { time_scale, stride_scale: stride, bend_rad: bend });
        let aim = if asks.targets.is_empty() {
            Aim {
                adapt,
                pivot_rad: pivot,
                asked: 0.0,
                next_target: seam.next_target,
                stood: false,
                hit: false,
                owed_s: seam.owed_s,
            }
        } else {
            self.aim(i, seam, t - skipped_s * adapt.time_scale, path, asks, adapt, pivot)
        };
        let (adapt, pivot_rad, mut asked) = (aim.adapt, aim.pivot_rad, aim.asked);
        let start_s = t - skipped_s * adapt.time_scale;
        let frame = GroundFrame { origin: seam.origin, yaw: seam.yaw + pivot_rad };
        if asks.keep_out.iter().any(|f| f.centre.distance(seam.origin) < f.radius_m + TARGET_NEAR_M) {
            let landing = frame.to_parent(adapt.ground(step.swing_end.position, 1.0));
            let landing_yaw = frame.yaw + step.swing_end.yaw + adapt.bend_rad;
            asked += keep_out_cost(&asks.keep_out, landing, landing_yaw, w);
            // The support foot as it turns in place, and the first one, which no earlier step has checked.
            if pivot_rad != 0.0 || seam.previous.is_none() {
                asked += keep_out_cost(&asks.keep_out, frame.origin, frame.yaw, w);
            }
        }
        let end = frame.to_parent(adapt.ground(f.root_end, 1.0));
        let heading_end = frame.yaw + adapt.bend_rad + f.heading_end;
        // In a turn-about, turning the other way round from the path's is facing ever further off until the walker
        // has turned all the way: priced as the turn held for a turn-about's time.
        let wrong_way = match seam.turn_about {
            Some(sense) => {
                // Where the body ends, turned from the foot it stood on as that foot landed (the way the walker was
                // headed), unwrapped through the pivot and the bend. Counting only the body's own turn over the step
                // instead (from the frame it is joined at) chose steps that turned the right way but carried the walk
                // on past the turn: Bandai's turn-about 0.152 -> 0.560 m at worst (with 90° limits).
                let turn = pivot_rad + adapt.bend_rad + f.heading_end;
                let weight = if path.asks_facing(start_s) { w.facing } else { w.heading };
                if turn * sense < -WRONG_WAY_TOLERANCE_RAD { weight * turn.abs() * WRONG_WAY_S } else { 0.0 }
            }
            None => 0.0,
        };
        let mut fixed = wrong_way
            + w.time_warp * adapt.time_scale.ln().abs()
            + w.stride * (adapt.stride_scale - 1.0).abs()
            + w.bend * adapt.bend_rad.abs()
            + w.foot_yaw * pivot_rad.abs()
            - w.duration * d * adapt.time_scale
            + asked;
        if let Some((root, velocity, trailing)) = seam.previous {
            let (velocity_from, trailing_from) = if from_frame == 0 {
                (f.velocity_start, step.swing_start.position)
            } else {
                let next = step.root[(from_frame + 1).min(step.root.len() - 1)];
                ((next - root_from) / step.frame_time_s.max(1e-4), swing_foot_at(step, from_frame))
            };
            let foot_weight = if seam.standing { w.seam_foot_m * STANDING_FOOT_FACTOR } else { w.seam_foot_m };
            fixed += w.seam_root_m * frame.to_parent(root_from).distance(root)
                + w.seam_velocity * (rotate(velocity_from, frame.yaw) / adapt.time_scale).distance(velocity)
                + foot_weight * frame.to_parent(trailing_from).distance(trailing);
        }
        let end_s = start_s + f.last_root_s * adapt.time_scale;
        let target = path.position(end_s);
        let heading_error = wrap_angle(heading_end - path.facing(end_s)).abs();
        let heading_weight = if path.asks_facing(end_s) { w.facing } else { w.heading };
        // A run of stones this step breaks is owed from now on, as partial plans are ranked.
        let owes = if aim.owed_s.is_finite() && !seam.owed_s.is_finite() { w.stone_miss } else { 0.0 };
        let estimate =
            fixed + owes + w.final_m * end.distance(target) + heading_weight * heading_error * d * adapt.time_scale;
        Placed {
            step: i,
            frame,
            adapt,
            start_s,
            from_frame,
            fixed,
            estimate,
            next_target: aim.next_target as u16,
            stood: aim.stood,
            on_target: aim.hit,
            owed_s: aim.owed_s,
        }
    }

    /// Takes the targets (stones, stance feet) into step `i` placed on `seam` at `t` with `adapt` and `pivot_rad`:
    /// misses what it passes, re-adapts it onto the next target where it lands within reach, and says what that
    /// costs.
    #[allow(clippy::too_many_arguments)]
    fn aim(
        &self,
        i: usize,
        seam: Seam,
        t: f32,
        path: &SampledPath,
        asks: &Asks,
        mut adapt: Adaptation,
        mut pivot_rad: f32,
    ) -> Aim {
        let w = &self.options.weights;
        let (f, step) = (&self.features[i], &self.library.steps[i]);
        let (walking, max_pivot) = self.limits_on(&seam);
        let mut asked = 0.0;
        let mut next_target = seam.next_target;
        let (mut stood, mut hit) = (false, false);
        let mut owed_s = seam.owed_s;
        let touchdown_s =
            t + step.touchdown_frame.saturating_sub(step.first_frame) as f32 * step.frame_time_s * adapt.time_scale;
        if touchdown_s > owed_s {
            asked += w.stone_miss;
            owed_s = f32::INFINITY;
        }
        // Targets the walk has gone past with no foot on them.
        while let Some(tg) = asks.targets.get(next_target)
            && touchdown_s > tg.time_s + STONE_SLACK_S
        {
            asked += w.stone_miss;
            next_target += 1;
        }
        // Targets further than any step's reach from the foot stood on are neither landed on nor passed by
        // this step: most candidates skip the geometry below.
        let within = |tg: &Target| tg.position.distance_squared(seam.origin) < TARGET_NEAR_M * TARGET_NEAR_M;
        if let Some(tg) = asks.targets.get(next_target)
            && seam.previous.is_some()
            && tg.side.is_none_or(|s| s == step.swing)
            && within(tg)
        {
            let frame = GroundFrame { origin: seam.origin, yaw: seam.yaw + pivot_rad };
            let landing = frame.to_parent(adapt.ground(step.swing_end.position, 1.0));
            if landing.distance(tg.position) < STONE_REACH_M {
                // Stride and turn that put the landing on the target: the bend first (it keeps the support
                // foot still), the pivot for what the bend cannot turn.
                let reach = step.swing_end.position;
                let limits = if tg.stance { settling_limits(&walking, reach.length()) } else { walking };
                let wanted = rotate(tg.position - seam.origin, -seam.yaw);
                let turn = wrap_angle(yaw_of(wanted) - yaw_of(reach));
                let turn = seam.turn_about.map_or(turn, |sense| the_way_round(turn, sense));
                let bend = (turn - pivot_rad).clamp(-limits.bend_rad, limits.bend_rad);
                pivot_rad = (turn - bend).clamp(-max_pivot, max_pivot);
                adapt = limits.clamp(Adaptation {
                    stride_scale: wanted.length() / reach.length().max(1e-3),
                    bend_rad: bend,
                    ..adapt
                });
                let frame = GroundFrame { origin: seam.origin, yaw: seam.yaw + pivot_rad };
                let landed = frame.to_parent(adapt.ground(reach, 1.0));
                asked += w.stone_m * landed.distance(tg.position);
                if let Some(facing) = tg.facing_rad {
                    let yaw = frame.yaw + step.swing_end.yaw + adapt.bend_rad;
                    asked += w.stone_yaw * wrap_angle(yaw - facing).abs();
                }
                next_target += 1;
                hit = true;
                if next_target == asks.targets.len() && tg.stance {
                    stood = true;
                    // The body too ends facing the stance's way, and so does the first stance foot, which this
                    // step may have pivoted.
                    if let Some(facing) = tg.facing_rad {
                        let heading_end = frame.yaw + adapt.bend_rad + f.heading_end;
                        asked += w.stone_yaw * wrap_angle(heading_end - facing).abs();
                        asked += w.stone_yaw * wrap_angle(frame.yaw - facing).abs();
                    }
                    if !f.ends_at_rest {
                        // The walk ends on this step: best one that comes to rest.
                        let speed = f.end_speed_mps * adapt.stride_scale / adapt.time_scale;
                        asked += w.rest * speed.max(REST_SPEED_MPS);
                    }
                }
            }
        }
        // A target the landing has left behind along the path is out of reach of every step after it: missed
        // now, or a step that leaves it behind would look cheaper than one that reaches it until its time ran out.
        if !hit
            && let Some(tg) = asks.targets.get(next_target)
            && touchdown_s > tg.time_s - STONE_SLACK_S
            && within(tg)
        {
            let frame = GroundFrame { origin: seam.origin, yaw: seam.yaw + pivot_rad };
            let landing = frame.to_parent(adapt.ground(step.swing_end.position, 1.0));
            if (tg.position - landing).dot(path.tangent(touchdown_s)) < -STONE_REACH_M {
                asked += w.stone_miss;
                next_target += 1;
            }
        }
        // Stones are stepped on one after the other, like the stance's two feet: once a foot is on one, the
        // next footprint must be on the next, or the run is broken and that one is missed.
        let chained = seam.on_target
            && !hit
            && next_target == seam.next_target
            && next_target > 0
            && asks.targets.get(next_target).is_some_and(|t| t.stance == asks.targets[next_target - 1].stance);
        let ends = t + f.duration_s * adapt.time_scale >= asks.end_s - 1e-4;
        if chained && asks.targets[next_target].stance {
            // The walk ends in the stance, so everything that does not stand it pays at about this time.
            asked += w.stone_miss;
            next_target += 1;
        } else if chained {
            // A stone missed now, but paid when the walk passes it, as a plan that never came near the run
            // pays: charged at once it would make reaching the stone before it look worse than not trying.
            if owed_s.is_finite() {
                asked += w.stone_miss;
            }
            owed_s = asks.targets[next_target].time_s + STONE_SLACK_S;
            next_target += 1;
        }
        if ends {
            // The walk ends with this step: what it has not reached it misses.
            let owed = usize::from(owed_s.is_finite()) + (asks.targets.len() - next_target);
            asked += w.stone_miss * owed as f32;
            next_target = asks.targets.len();
            owed_s = f32::INFINITY;
        }
        Aim { adapt, pivot_rad, asked, next_target, stood, hit, owed_s }
    }

    /// Scores a placed candidate frame by frame; returns its cost terms and the node it leads to.
    fn score(&self, p: &Placed, parent: Option<(u32, &Node)>, path: &SampledPath) -> Node {
        let w = &self.options.weights;
        let step = &self.library.steps[p.step];
        let f = &self.features[p.step];
        let dt = step.frame_time_s * p.adapt.time_scale;
        let t = p.start_s;
        let (mut path_sum, mut heading_sum, mut facing_sum) = (0.0, 0.0, 0.0);
        let mut last = Vec2::ZERO;
        // Frames before the path's start (a first step joined part-way) are not on it.
        let samples = || f.samples.iter().filter(|s| s.0 >= p.from_frame);
        for &(k, wk) in samples() {
            let (scale, turn) = p.adapt.at(wk);
            let root = p.frame.to_parent(rotate(step.root[k] * scale, turn));
            let at = t + k as f32 * dt;
            last = root;
            path_sum += root.distance(path.position(at));
            let error = wrap_angle(p.frame.yaw + turn + step.root_heading[k] - path.facing(at)).abs();
            if path.asks_facing(at) {
                facing_sum += error;
            } else {
                heading_sum += error;
            }
        }
        let n = samples().count().max(1) as f32;
        let (path_m, heading_rad, facing_rad) = (path_sum / n, heading_sum / n, facing_sum / n);
        let end_s = t + step.root.len() as f32 * dt;
        // The part of the step on the path's clock.
        let duration_s = (step.root.len() - p.from_frame) as f32 * dt;
        let final_m = last.distance(path.position(t + (step.root.len().saturating_sub(1)) as f32 * dt));
        // Where the path asks no facing the facing term is 0 and the sum is exactly the one without it.
        let total = duration_s * (w.path * path_m + w.heading * heading_rad + w.facing * facing_rad)
            + w.final_m * final_m
            + p.fixed;
        let landing = p.frame.to_parent(p.adapt.ground(step.swing_end.position, 1.0));
        Node {
            parent: parent.map(|(i, _)| i),
            step: p.step as u32,
            frame: p.frame,
            adapt: p.adapt,
            cost: CostTerms { path_m, final_m, time_s: -duration_s, total },
            start_s: t,
            end_s,
            landing,
            landing_yaw: wrap_angle(p.frame.yaw + step.swing_end.yaw + p.adapt.bend_rad),
            swing: step.swing,
            support: p.frame.origin,
            root_end: last,
            velocity_end: rotate(rotate(f.velocity_end, p.adapt.bend_rad) * p.adapt.stride_scale, p.frame.yaw)
                / p.adapt.time_scale,
            total: parent.map_or(0.0, |(_, n)| n.total) + total,
            next_target: p.next_target,
            stood: p.stood,
            on_target: p.on_target,
            owed_s: p.owed_s,
        }
    }

    /// The best `candidates` of `pool` placed on `seam`, scored frame by frame.
    fn expand(
        &self,
        pool: impl Iterator<Item = usize>,
        place: impl Fn(usize) -> Placed,
        parent: Option<(u32, &Node)>,
        path: &SampledPath,
        keep: usize,
    ) -> Vec<Node> {
        let mut placed: Vec<Placed> = pool.map(place).collect();
        let keep = keep.max(1).min(placed.len());
        if keep < placed.len() {
            placed.select_nth_unstable_by(keep - 1, |a, b| a.estimate.total_cmp(&b.estimate));
            placed.truncate(keep);
        }
        placed.iter().map(|p| self.score(p, parent, path)).collect()
    }

    /// Plans a walk along `path` from its start to its end, naming `method` in the plan.
    pub fn fit(&self, path: &Path, method: &str) -> Plan {
        let table = path.sampled(PATH_TABLE_HZ);
        let asks = Asks {
            targets: targets(path),
            keep_out: path.constraints().keep_out.iter().map(Fence::new).collect(),
            end_s: path.end_s(),
        };
        // The first steps do not depend on the width: placed once, for both searches.
        let first = self.first_steps(path, &table, &asks);
        let (width, wider) = (self.options.width, self.options.wider);
        let search = |w: usize| self.search(path, &table, &asks, &first, w);
        let chain = if wider != 0 && wider != width {
            // Side by side: the narrow search alone leaves a core idle between its few partial plans.
            let ((score, chain), (wide_score, wide_chain)) = rayon::join(|| search(width), || search(wider));
            if wide_score < score { wide_chain } else { chain }
        } else {
            search(width).1
        };
        let mut steps: Vec<PlannedStep> = chain
            .iter()
            .map(|n| PlannedStep::place_adapted(self.library, n.step as usize, n.frame, n.start_s, n.cost, n.adapt))
            .collect();
        record_lifted(&mut steps, self.library, path);
        // Standing on the goal stance, the walk squares up to it in place (see `settle`).
        let settle = Settle::onto_stance(&steps, path);
        Plan { method: method.into(), path: path.name().into(), steps, settle }
    }

    /// Every first step the path's start allows, each with the best `candidates` of its openings scored.
    fn first_steps(&self, path: &Path, table: &SampledPath, asks: &Asks) -> Vec<Node> {
        let t0 = path.start_s();
        let first_pool: Vec<usize> = if table.asks_facing(t0) {
            (0..self.library.steps.len()).collect()
        } else {
            let mut both = [self.forward_by_support[0].as_slice(), self.forward_by_support[1].as_slice()].concat();
            both.sort_unstable();
            both
        };
        let start = path.constraints().start;
        let under_way = start.is_some() && path.constraints().under_way;
        // Standing in a start stance, the walker waits for the path to leave: the first step may start at any of
        // these times up to when the path has moved away from its first point. A walk under way does not wait.
        let delays: Vec<f32> = match start {
            Some(_) if !under_way => {
                let leaves_s = departure_s(table, t0, path.end_s());
                (0..).map(|k| t0 + k as f32 * WAIT_STEP_S).take_while(|&t| t <= leaves_s).collect()
            }
            _ => vec![t0],
        };
        // Each first step with the frame the path's start joins it at: its first, or for a walk under way any
        // frame WAIT_STEP_S apart, since the walker may be anywhere in a step when the path takes over.
        // Under way with the foot in the air named, the first step swings that foot and is joined before it lands.
        let swinging = path.constraints().swinging.filter(|_| under_way);
        let openings: Vec<(usize, usize)> = first_pool
            .iter()
            .filter(|&&i| swinging.is_none_or(|side| self.library.steps[i].swing == side))
            .flat_map(|&i| {
                let step = &self.library.steps[i];
                let every = ((WAIT_STEP_S / step.frame_time_s.max(1e-4)).round() as usize).max(1);
                let phases = match (under_way, swinging) {
                    (false, _) => 1,
                    (true, None) => step.root.len().saturating_sub(1),
                    (true, Some(_)) => step.touchdown_frame.saturating_sub(step.first_frame),
                };
                (0..phases.max(1)).step_by(every).map(move |k| (i, k))
            })
            .collect();
        let mut first = Vec::new();
        for &t in &delays {
            // How fast the path leaves: about 0 where it starts from standing.
            let departure = (table.position(t + DEPARTURE_S) - table.position(t)) / DEPARTURE_S;
            let turn_about = self.turns_about(table, t);
            first.extend(self.expand(
                0..openings.len(),
                |o| {
                    let (i, phase) = openings[o];
                    let step = &self.library.steps[i];
                    let (origin, yaw, previous) = match start {
                        // From the start stance: the first step stands on one of its feet, trails the other, and
                        // leaves as fast as the path does, so its seam is scored like any other (where the path
                        // starts slowly, that favours steps that start from standing) and it is adapted like any
                        // other.
                        Some(stance) => (
                            stance.foot(step.support()),
                            stance.facing_rad,
                            Some((table.position(t), departure, stance.foot(step.swing))),
                        ),
                        None => {
                            let frame = place_first_step(step, table, t);
                            (frame.origin, frame.yaw, None)
                        }
                    };
                    let seam = Seam {
                        origin,
                        yaw,
                        previous,
                        next_target: 0,
                        on_target: false,
                        owed_s: f32::INFINITY,
                        phase,
                        standing: start.is_some() && !under_way,
                        turn_about,
                    };
                    self.place(i, seam, t, table, asks)
                },
                None,
                table,
                self.options.candidates,
            ));
        }
        first
    }

    /// The cheapest plan a search keeping `width` partial plans finds from the `first` steps, its steps in order,
    /// with its score (infinite where no plan reaches the end).
    fn search(&self, path: &Path, table: &SampledPath, asks: &Asks, first: &[Node], width: usize) -> (f32, Vec<Node>) {
        let t0 = path.start_s();
        let ends_under_way = path.constraints().ends_under_way;
        // Partial plans are ranked with the miss they already owe (a run of stones broken, paid only when the walk
        // passes the stone so that reaching the run early is not punished): ranked without it, a wide beam filled
        // with plans that had broken the run and looked cheap until they paid, and on the stones course 32 partial
        // plans returned one missing a stone (cost 13.3 against 3.3 with 8).
        let owes = |n: &Node| self.options.weights.stone_miss * f32::from(u8::from(n.owed_s.is_finite()));
        let rate = |n: &Node| (n.total + owes(n)) / (n.end_s - t0).max(1e-3);
        let mut arena: Vec<Node> = Vec::new();
        let mut beam: Vec<u32> = Vec::new();
        let mut done: Vec<u32> = Vec::new();
        // A plan that has stood both feet of the goal stance stops there, whatever the clock says.
        let finished = |n: &Node| n.end_s >= path.end_s() - 1e-4 || n.stood;
        let near_target = |n: &Node| {
            asks.targets.get(n.next_target as usize).is_some_and(|t| t.stance && t.time_s - n.end_s < NEAR_TARGET_S)
        };
        let push = |arena: &mut Vec<Node>, nodes: Vec<Node>, beam: &mut Vec<u32>| {
            for n in nodes {
                arena.push(n);
                beam.push((arena.len() - 1) as u32);
            }
        };
        push(&mut arena, first.to_vec(), &mut beam);
        let most_steps = (path.duration_s() / 0.05).ceil() as usize + 1;
        for _ in 0..most_steps {
            let (ended, open): (Vec<u32>, Vec<u32>) = beam.iter().partition(|&&i| finished(&arena[i as usize]));
            done.extend(ended);
            // A plan may also stop short of the end by less than half its last step: with no step short enough
            // left, walking on past the end would be further off than stopping. A path that goes on past its end
            // is never closer where the walk stops short of it.
            done.extend(open.iter().copied().filter(|&i| {
                let n = &arena[i as usize];
                !ends_under_way && path.end_s() - n.end_s < 0.5 * (n.end_s - n.start_s)
            }));
            if open.is_empty() {
                break;
            }
            // Partial plans expand independently; collecting in order keeps the result the same on any thread count.
            let expanded: Vec<Vec<Node>> = open
                .par_iter()
                .map(|&i| {
                    let node = arena[i as usize];
                    let seam = Seam {
                        origin: node.landing,
                        yaw: node.landing_yaw,
                        previous: Some((node.root_end, node.velocity_end, node.support)),
                        next_target: node.next_target as usize,
                        on_target: node.on_target,
                        owed_s: node.owed_s,
                        phase: 0,
                        standing: false,
                        turn_about: self.turns_about(table, node.end_s),
                    };
                    let pools = if table.asks_facing(node.end_s) { &self.by_support } else { &self.forward_by_support };
                    let pool = pools[node.swing.index()].iter().copied();
                    let place = |c| self.place(c, seam, node.end_s, table, asks);
                    // The last few steps, onto the goal stance, decide how the walk ends: score more of them frame
                    // by frame (stones need no more: each is one step on from the one before).
                    let keep = self.options.candidates * if near_target(&node) { NEAR_TARGET_FACTOR } else { 1 };
                    self.expand(pool, place, Some((i, &node)), table, keep)
                })
                .collect();
            let mut children: Vec<Node> = expanded.into_iter().flatten().collect();
            children.sort_by(|a, b| rate(a).total_cmp(&rate(b)));
            // Near the stance keep more partial plans too: how the steps before it are spaced decides whether the
            // feet can land on it, which the cost per second cannot see until they do.
            let near = open.iter().any(|&i| near_target(&arena[i as usize]));
            children.truncate(width.max(1) * if near { 2 } else { 1 });
            beam.clear();
            push(&mut arena, children, &mut beam);
        }
        done.extend(beam.iter().copied().filter(|&i| finished(&arena[i as usize])));
        let end = table.position(path.end_s());
        let score = |i: u32| {
            let n = &arena[i as usize];
            // Where the walk goes on past the end, its steps' own ends were scored against the path carried on;
            // only a walk that stops there is measured from where it stops.
            let stop_m = if ends_under_way { 0.0 } else { n.root_end.distance(end) };
            let mut s = rate(n) + self.options.weights.final_m * stop_m / path.duration_s().max(1.0);
            if !asks.targets.is_empty() {
                // Targets the plan ended before reaching are missed too (one it owes is in its rate).
                let left = asks.targets.len().saturating_sub(n.next_target as usize) as f32;
                s += self.options.weights.stone_miss * left / path.duration_s().max(1.0);
            }
            s
        };
        let best = done
            .iter()
            .map(|&i| (score(i), i))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .or_else(|| beam.first().map(|&i| (f32::INFINITY, i)));
        let mut chain = Vec::new();
        let mut at = best.map(|(_, i)| i);
        while let Some(i) = at {
            let n = &arena[i as usize];
            chain.push(*n);
            at = n.parent;
        }
        chain.reverse();
        (best.map_or(f32::INFINITY, |(s, _)| s), chain)
    }
}

impl Planner for BeamFit<'_> {
    fn name(&self) -> &'static str {
        self.name
    }

    fn plan(&self, path: &Path) -> Result<Plan, PlanError> {
        Ok(self.fit(path, self.name))
    }
}
