//! Beam search over step sequences, with a richer cost than the report's greedy fit and adapted steps.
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
//! is checked against the keep-out regions by its whole outline ([`super::footprint::FootOutline`]); one that touches costs so much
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
//! Pace chooses the gait ([`super::gait`]): each seam draws its candidates from the walking or the running steps,
//! by the path's pace ahead of it and the gait of the step before (a walk turns into a run past 2.1 m/s, a run
//! back into a walk under 1.9 m/s). A library with steps of one gait draws from them everywhere, as before gaits.
//!
//! Where a side's pool of steps is more than four times the places a choice may make (`candidates` ×
//! `shortlist`, 128), the candidates are found through a tree over the steps ([`index`]): a capture database of
//! thousands of steps is planned in about the time of the bundled library's few hundred, approximately. Smaller
//! pools, the bundled library's among them, are placed whole, exactly as before the tree.
//!
//! Cost: O((width + wider) × steps × (min(library, 1024) + candidates × frames per step)), and O(library × log
//! library) to build the tree; memory O(library + steps × wider).
//!
//! The search itself is in [`search`], placing and scoring one candidate in [`place`], and what the ground asks
//! (stones, the goal stance, keep-out regions) in [`targets`]; the working types they share are here.

mod index;
mod place;
mod quick;
mod resume;
mod search;
mod targets;

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use glam::Vec2;
use rayon::prelude::*;

use super::adapt::{AdaptLimits, Adaptation};
use super::cost::CostWeights;
use super::features::StepFeatures;
use super::{Early, PATH_TABLE_HZ, PlanError, Planner, PlannerSpec};
use crate::motion::feet::Side;
use crate::motion::ground::GroundFrame;
use crate::motion::library::Library;
use crate::motion::steps::Gait;
use crate::planning::path::{Path, Region, SampledPath};
use crate::planning::plan::{CostTerms, Plan, PlannedStep, record_lifted};
use crate::planning::settle::Settle;
use crate::planning::turn_about::{TURN_ABOUT_LIMIT_RAD, turn_about};

pub use targets::{STONE_REACH_M, STONE_SLACK_S};

/// Candidates per partial plan scored frame by frame ([`BeamOptions::candidates`]).
const CANDIDATES: usize = 8;

/// Steps placed per candidate a partial plan keeps ([`BeamOptions::shortlist`]).
pub const SHORTLIST: usize = 16;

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
    /// Steps placed per candidate kept, found best first through a tree over the steps where a side's pool holds
    /// more than four times that many (else the pool is placed whole); 0: place every step, always.
    pub shortlist: usize,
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
            candidates: CANDIDATES,
            limits: AdaptLimits::default(),
            max_pivot_rad: 15f32.to_radians(),
            turn_about_rad: TURN_ABOUT_LIMIT_RAD,
            weights: CostWeights::default(),
            shortlist: SHORTLIST,
        }
    }
}

impl BeamOptions {
    /// The same two searches with steps used as captured.
    pub fn unadapted() -> Self {
        Self { limits: AdaptLimits::NONE, turn_about_rad: 0.0, ..Self::default() }
    }
}

/// Beam search with the richer cost, steps used as captured.
pub const BEAM: PlannerSpec = PlannerSpec {
    name: "beam",
    about: "beam search with the richer cost, steps used as captured",
    mirrors: false,
    cost_per_step_second_s: 1.7e-6,
    placed_at_most: search::PLACED_AT_MOST,
    build: |library| Box::new(BeamFit::new(library, BeamOptions::unadapted()).named(BEAM.name)),
    beam_options: Some(BeamOptions::unadapted),
};

/// The default: the beam search over the library and its mirror image, with adapted steps.
pub const BEST: PlannerSpec = PlannerSpec {
    name: "best",
    about: "the default: beam search over the library and its mirror image, with adapted steps",
    mirrors: true,
    cost_per_step_second_s: 1.4e-6,
    placed_at_most: search::PLACED_AT_MOST,
    build: |library| Box::new(BeamFit::new(library, BeamOptions::default()).named(BEST.name)),
    beam_options: Some(BeamOptions::default),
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

/// The beam planner over one library.
pub struct BeamFit<'a> {
    library: &'a Library,
    options: BeamOptions,
    name: &'static str,
    t: Arc<BeamTables>,
}

/// What the beam planner works out once for a library, before any path: kept between plans of one library (the
/// viewer's refits, [`super::PlannerCache`]), since for a capture database of thousands of steps it takes longer than
/// replanning after a drag.
pub(crate) struct BeamTables {
    /// How many steps the library had, and the options the tables were made for: what they must match.
    steps: usize,
    shortlist: usize,
    candidates: usize,
    features: Vec<StepFeatures>,
    /// Step indices by gait, then support side: every step, for where the path asks a facing.
    by_support: [[Vec<usize>; 2]; 2],
    /// The same, forward steps only, for where it asks none; every step where a side has no forward one.
    forward_by_support: [[Vec<usize>; 2]; 2],
    /// Trees over `by_support` and `forward_by_support`, for finding candidates ([`index`]).
    trees: [[index::StepTree; 2]; 2],
    forward_trees: [[index::StepTree; 2]; 2],
    /// `by_support` and `forward_by_support` as the cheap first pass over a whole pool reads them ([`quick`]).
    quick_pools: [[quick::QuickPool; 2]; 2],
    quick_forward: [[quick::QuickPool; 2]; 2],
}

impl BeamTables {
    /// The tables of `library` for a planner with `options`.
    pub(crate) fn new(library: &Library, options: &BeamOptions) -> Self {
        // For a capture database the tables take as long as a plan (30,000 steps mirrored: 0.4 s), so they are
        // made on every core; each part is made as on one.
        let features: Vec<StepFeatures> = library.steps.par_iter().map(StepFeatures::of).collect();
        let mut by_support: [[Vec<usize>; 2]; 2] = Default::default();
        let mut forward_by_support: [[Vec<usize>; 2]; 2] = Default::default();
        for (i, s) in library.steps.iter().enumerate() {
            by_support[s.gait.index()][s.support().index()].push(i);
            if walks_forwards(s, &features[i]) {
                forward_by_support[s.gait.index()][s.support().index()].push(i);
            }
        }
        for (all, forward) in by_support.iter().flatten().zip(forward_by_support.iter_mut().flatten()) {
            if forward.is_empty() {
                forward.clone_from(all);
            }
        }
        // A tree is built only where it may be searched: not without a shortlist, nor over a pool that is placed
        // whole even at the smallest budget (the bundled library's; building its four trees was 8 % of planning
        // `line`).
        let searched = |pool: &Vec<usize>| {
            options.shortlist > 0 && options.candidates * options.shortlist * search::WHOLE_POOL_SHARE < pool.len()
        };
        let tree = |pool: &Vec<usize>| {
            let pool = if searched(pool) { pool.as_slice() } else { &[] };
            index::StepTree::new(&library.steps, &features, pool)
        };
        let pools: Vec<&Vec<usize>> = by_support.iter().chain(&forward_by_support).flatten().collect();
        let mut built: Vec<index::StepTree> = pools.par_iter().map(|pool| tree(pool)).collect();
        // In the order the pools were listed: gait, then side, every step's pools before the forward ones.
        let mut next = || built.remove(0);
        let trees = [[next(), next()], [next(), next()]];
        let forward_trees = [[next(), next()], [next(), next()]];
        let quick = |pool: &Vec<usize>| quick::QuickPool::new(&library.steps, &features, pool);
        let quick_pools = by_support.each_ref().map(|g| g.each_ref().map(quick));
        let quick_forward = forward_by_support.each_ref().map(|g| g.each_ref().map(quick));
        Self {
            steps: library.steps.len(),
            shortlist: options.shortlist,
            candidates: options.candidates,
            features,
            by_support,
            forward_by_support,
            trees,
            forward_trees,
            quick_pools,
            quick_forward,
        }
    }

    /// True if these are tables of a library of `library`'s size for `options`' search. Only the size can be
    /// checked here: the caller keeps the tables with the very library they were made of ([`super::PlannerCache`]
    /// holds its `Arc`), since another library of as many steps would be planned with the wrong features.
    pub(crate) fn fit(&self, library: &Library, options: &BeamOptions) -> bool {
        self.steps == library.steps.len()
            && self.shortlist == options.shortlist
            && self.candidates == options.candidates
    }
}

impl<'a> BeamFit<'a> {
    /// Prepares the planner; `library` must have steps of both sides (see [`super::check_library`]).
    pub fn new(library: &'a Library, options: BeamOptions) -> Self {
        let t = Arc::new(BeamTables::new(library, &options));
        Self { library, options, t, name: BEAM.name }
    }

    /// The planner with tables already made of `library` for `options` ([`BeamTables::fit`]), else made anew.
    pub(crate) fn with_tables(library: &'a Library, options: BeamOptions, tables: Arc<BeamTables>) -> Self {
        if tables.fit(library, &options) {
            Self { library, options, t: tables, name: BEAM.name }
        } else {
            Self::new(library, options)
        }
    }

    /// Its tables, to keep for the next plan of the same library.
    pub(crate) fn tables(&self) -> Arc<BeamTables> {
        Arc::clone(&self.t)
    }

    /// What its tables (step features, pools and trees) hold, bytes: the memory it needs beyond the library's and its
    /// searches' partial plans.
    pub fn table_bytes(&self) -> usize {
        let features: usize =
            self.t.features.iter().map(|f| std::mem::size_of_val(f) + f.samples.len() * 8).sum::<usize>();
        let pools: usize =
            self.t.by_support.iter().chain(&self.t.forward_by_support).flatten().map(|p| p.len() * 8).sum();
        let trees: usize = self.t.trees.iter().chain(&self.t.forward_trees).flatten().map(index::StepTree::bytes).sum();
        let quick: usize =
            self.t.quick_pools.iter().chain(&self.t.quick_forward).flatten().map(quick::QuickPool::bytes).sum();
        features + pools + trees + quick
    }

    /// The gait whose pools a seam supported by `side` draws from where the pace asks `wanted`: that one, else
    /// (the library has no such step on that side) the other.
    fn pool_gait(&self, wanted: Gait, side: usize) -> usize {
        let g = wanted.index();
        if self.t.by_support[g][side].is_empty() { 1 - g } else { g }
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

    /// Plans a walk along `path` from its start to its end, naming `method` in the plan.
    pub fn fit(&self, path: &Path, method: &str) -> Plan {
        self.fit_early(path, method, None)
    }

    /// As [`Self::fit`], handing `early` the narrow search's plan as soon as it is found (see [`Early`]).
    pub(super) fn fit_early(&self, path: &Path, method: &str, early: Option<&Early>) -> Plan {
        let table = path.sampled(PATH_TABLE_HZ);
        let asks = Asks::of(path);
        // The first steps do not depend on the width: placed once, for both searches.
        let first = self.first_steps(path, &table, &asks);
        let plan_of = |chain: &[Node]| {
            let mut steps: Vec<PlannedStep> = chain.iter().map(|n| self.planned(n)).collect();
            record_lifted(&mut steps, self.library, path);
            // Standing on the goal stance, the walk squares up to it in place (see `settle`).
            let settle = Settle::onto_stance(&steps, path);
            Plan { method: method.into(), path: path.name().into(), steps, settle }
        };
        plan_of(&self.best_chain(path, &table, &asks, &first, early.map(|e| (e, &plan_of as _))))
    }

    /// The cheaper of the two searches' plans from the `first` steps (see [`BeamOptions::wider`]). With `early`, the
    /// narrow search's plan is handed on as soon as it is found (made a plan by its second part), and the wide
    /// search stops where the first part is cancelled, its plan then left out.
    fn best_chain(
        &self,
        path: &Path,
        table: &SampledPath,
        asks: &Asks,
        first: &[Node],
        early: Option<(&Early, &PlanOf)>,
    ) -> Vec<Node> {
        let (width, wider) = (self.options.width, self.options.wider);
        // A first plan delays the final one by what the caller does with it (stitching the whole walk); it pays only
        // where enough path is left for the wide search to take longer than that.
        let from_s = first.iter().map(|n| n.end_s).fold(f32::INFINITY, f32::min);
        let early = early.filter(|_| path.end_s() - from_s >= EARLY_FROM_S);
        let search = |w: usize, cancelled: Option<&AtomicBool>| self.search(path, table, asks, first, w, cancelled);
        if wider != 0 && wider != width {
            let ((score, chain), (wide_score, wide_chain)) = match early {
                // Side by side: the narrow search alone leaves a core idle between its few partial plans.
                None => rayon::join(|| search(width, None), || search(wider, None)),
                // The narrow search first, on every core, and what the caller does with its plan, so that it is
                // there to show as soon as it can be (`long`: the narrow search takes about 8 ms; stitched beside the
                // wide search, its walk took 49 ms to show, after it 28); then the wide search.
                Some((early, plan_of)) => {
                    let narrow = search(width, None);
                    (early.first)(&plan_of(&narrow.1));
                    (narrow, search(wider, Some(early.cancelled)))
                }
            };
            if wide_score < score { wide_chain } else { chain }
        } else {
            let found = search(width, None).1;
            if let Some((early, plan_of)) = early {
                (early.first)(&plan_of(&found));
            }
            found
        }
    }

    /// A search's node as a step of the plan.
    fn planned(&self, n: &Node) -> PlannedStep {
        PlannedStep::place_adapted(self.library, n.step as usize, n.frame, n.start_s, n.cost, n.adapt)
    }
}

impl Planner for BeamFit<'_> {
    fn name(&self) -> &'static str {
        self.name
    }

    fn plan(&self, path: &Path) -> Result<Plan, PlanError> {
        Ok(self.fit(path, self.name))
    }

    fn plan_after(&self, path: &Path, kept: &[PlannedStep]) -> Result<Plan, PlanError> {
        Ok(self.fit_after(path, kept, self.name))
    }

    fn plan_after_early(&self, path: &Path, kept: &[PlannedStep], early: &Early) -> Result<Plan, PlanError> {
        Ok(self.fit_after_early(path, kept, self.name, Some(early)))
    }
}

// The working types of the search, shared by its parts.

/// How much path must be left to plan for a first plan to be handed on early ([`Early`]), s. On `long` with the
/// bundled library, a drag near the end leaves about 4 s: its walk took 33 ms to show planned and stitched once,
/// and a first walk would have come at 21 ms but the final one at 49. A drag in the middle leaves 31 s: its first
/// walk came at 29 ms, where planning and stitching once had taken 58.
const EARLY_FROM_S: f32 = 8.0;

/// Makes a search's chain of nodes a plan, for [`Early::first`].
type PlanOf<'f> = dyn Fn(&[Node]) -> Plan + Sync + 'f;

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

/// A keep-out region with a disc around it, so the many footprints far from it cost one distance each.
struct Fence<'p> {
    region: &'p Region,
    centre: Vec2,
    radius_m: f32,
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
    /// The cadence it asks, steps per second.
    cadence_hz: Option<f32>,
}

impl<'p> Asks<'p> {
    fn of(path: &'p Path) -> Self {
        Self {
            targets: targets::of_path(path),
            keep_out: path.constraints().keep_out.iter().map(Fence::new).collect(),
            end_s: path.end_s(),
            cadence_hz: path.constraints().cadence_hz,
        }
    }
}
