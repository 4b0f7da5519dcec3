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
//! Cost: O(steps × width × (library + candidates × frames per step)); memory O(steps × width).

use glam::Vec2;
use rayon::prelude::*;

use super::adapt::{AdaptLimits, Adaptation};
use super::cost::CostWeights;
use super::features::StepFeatures;
use super::greedy::place_first_step;
use super::{PATH_TABLE_HZ, PlanError, Planner, PlannerSpec};
use crate::motion::feet::Side;
use crate::motion::ground::{GroundFrame, rotate, wrap_angle, yaw_of};
use crate::motion::library::Library;
use crate::planning::path::{Path, SampledPath};
use crate::planning::plan::{CostTerms, Plan, PlannedStep};

/// Settings of the beam planner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamOptions {
    /// Partial plans kept.
    pub width: usize,
    /// Candidates per partial plan scored frame by frame.
    pub candidates: usize,
    /// How far steps may be adapted.
    pub limits: AdaptLimits,
    /// Largest turn of the support foot in place at a seam, rad.
    pub max_pivot_rad: f32,
    /// The cost's weights.
    pub weights: CostWeights,
}

impl Default for BeamOptions {
    /// Width 8 and 8 candidates: on the bundled paths wider beams change the mean error by under a millimetre while
    /// the runtime grows linearly. Pivots up to 15°, about what a walker turns on a planted foot.
    fn default() -> Self {
        Self {
            width: 8,
            candidates: 8,
            limits: AdaptLimits::default(),
            max_pivot_rad: 15f32.to_radians(),
            weights: CostWeights::default(),
        }
    }
}

impl BeamOptions {
    /// The same search with steps used as captured.
    pub fn unadapted() -> Self {
        Self { limits: AdaptLimits::NONE, ..Self::default() }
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
}

/// A candidate placed and adapted, before its frame-by-frame score.
#[derive(Clone, Copy, Debug)]
struct Placed {
    step: usize,
    frame: GroundFrame,
    adapt: Adaptation,
    /// Seam and adaptation cost, the part that does not depend on the frames in between.
    fixed: f32,
    /// `fixed` plus the estimated end error.
    estimate: f32,
}

/// Beam search with the richer cost, steps used as captured.
pub const BEAM: PlannerSpec = PlannerSpec {
    name: "beam",
    about: "beam search with the richer cost, steps used as captured",
    mirrors: false,
    cost_per_step_second_s: 1.0e-6,
    build: |library| Box::new(BeamFit::new(library, BeamOptions::unadapted()).named(BEAM.name)),
};

/// The default: the beam search over the library and its mirror image, with adapted steps.
pub const BEST: PlannerSpec = PlannerSpec {
    name: "best",
    about: "the default: beam search over the library and its mirror image, with adapted steps",
    mirrors: true,
    cost_per_step_second_s: 1.0e-6,
    build: |library| Box::new(BeamFit::new(library, BeamOptions::default()).named(BEST.name)),
};

/// The beam planner over one library.
pub struct BeamFit<'a> {
    library: &'a Library,
    options: BeamOptions,
    name: &'static str,
    features: Vec<StepFeatures>,
    by_support: [Vec<usize>; 2],
}

/// Where a step starts: the footprint it stands on, the previous step's end, and where the trailing foot stood.
#[derive(Clone, Copy)]
struct Seam {
    origin: Vec2,
    yaw: f32,
    previous: Option<(Vec2, Vec2, Vec2)>,
}

impl<'a> BeamFit<'a> {
    /// Prepares the planner; `library` must have steps of both sides (see [`super::check_library`]).
    pub fn new(library: &'a Library, options: BeamOptions) -> Self {
        let features = library.steps.iter().map(StepFeatures::of).collect();
        let mut by_support = [Vec::new(), Vec::new()];
        for (i, s) in library.steps.iter().enumerate() {
            by_support[s.support().index()].push(i);
        }
        Self { library, options, features, by_support, name: BEAM.name }
    }

    /// The same planner reporting itself as `name` (a preset of the beam search).
    pub fn named(self, name: &'static str) -> Self {
        Self { name, ..self }
    }

    /// Places and adapts step `i` on `seam` at `t`, with its O(1) cost estimate.
    fn place(&self, i: usize, seam: Seam, t: f32, path: &SampledPath) -> Placed {
        let (o, w) = (&self.options, &self.options.weights);
        let f = &self.features[i];
        let d = f.duration_s.max(1e-3);
        let chord = path.position(t + d).distance(path.position(t)) / d;
        let time_scale = if chord > 1e-3 { f.speed_mps / chord } else { o.limits.time_scale.1 };
        let time_scale = time_scale.clamp(o.limits.time_scale.0, o.limits.time_scale.1);
        let end_s = t + f.last_root_s * time_scale;
        let target = path.position(end_s);
        let local = rotate(target - seam.origin, -seam.yaw);
        let max_pivot = o.max_pivot_rad;
        let (stride, pivot, bend) = if seam.previous.is_none() {
            // The first step has no footprint to stand on: it stays where the report puts it, only its time warped.
            (1.0, 0.0, 0.0)
        } else if f.root_end_m > 0.05 {
            // The support foot pivots so the step travels the way the path does, and the bend puts its end on the
            // path. Turning by the bend alone is unstable: the bend turns the landing foot too, the next step
            // inherits that yaw and must bend back further, and the feet zigzag; the pivot resets the yaw each step.
            let along = wrap_angle(yaw_of(target - path.position(t)) - seam.yaw - f.travel_yaw);
            let onto = wrap_angle(yaw_of(local) - f.root_end_yaw);
            let pivot = along.clamp(-max_pivot, max_pivot);
            let bend = (onto - pivot).clamp(-o.limits.bend_rad, o.limits.bend_rad);
            (local.length() / f.root_end_m, (onto - bend).clamp(-max_pivot, max_pivot), bend)
        } else {
            // A turn on the spot: only the heading can be matched.
            (1.0, 0.0, wrap_angle(yaw_of(path.tangent(end_s)) - seam.yaw - f.heading_end))
        };
        let adapt = o.limits.clamp(Adaptation { time_scale, stride_scale: stride, bend_rad: bend });
        let pivot_rad = pivot;
        let frame = GroundFrame { origin: seam.origin, yaw: seam.yaw + pivot_rad };
        let end = frame.to_parent(adapt.ground(f.root_end, 1.0));
        let heading_end = frame.yaw + adapt.bend_rad + f.heading_end;
        let mut fixed = w.time_warp * adapt.time_scale.ln().abs()
            + w.stride * (adapt.stride_scale - 1.0).abs()
            + w.bend * adapt.bend_rad.abs()
            + w.foot_yaw * pivot_rad.abs()
            - w.duration * d * adapt.time_scale;
        if let Some((root, velocity, trailing)) = seam.previous {
            let step = &self.library.steps[i];
            fixed += w.seam_root_m * frame.to_parent(f.root_start).distance(root)
                + w.seam_velocity * (rotate(f.velocity_start, frame.yaw) / adapt.time_scale).distance(velocity)
                + w.seam_foot_m * frame.to_parent(step.swing_start.position).distance(trailing);
        }
        let heading_error = wrap_angle(heading_end - yaw_of(path.tangent(end_s))).abs();
        let estimate = fixed + w.final_m * end.distance(target) + w.heading * heading_error * d * time_scale;
        Placed { step: i, frame, adapt, fixed, estimate }
    }

    /// Scores a placed candidate frame by frame; returns its cost terms and the node it leads to.
    fn score(&self, p: &Placed, parent: Option<(u32, &Node)>, t: f32, path: &SampledPath) -> Node {
        let w = &self.options.weights;
        let step = &self.library.steps[p.step];
        let f = &self.features[p.step];
        let dt = step.frame_time_s * p.adapt.time_scale;
        let (mut path_sum, mut heading_sum) = (0.0, 0.0);
        let mut last = Vec2::ZERO;
        for &(k, wk) in &f.samples {
            let (scale, turn) = p.adapt.at(wk);
            let root = p.frame.to_parent(rotate(step.root[k] * scale, turn));
            let at = t + k as f32 * dt;
            last = root;
            path_sum += root.distance(path.position(at));
            heading_sum += wrap_angle(p.frame.yaw + turn + step.root_heading[k] - yaw_of(path.tangent(at))).abs();
        }
        let n = f.samples.len().max(1) as f32;
        let (path_m, heading_rad) = (path_sum / n, heading_sum / n);
        let duration_s = step.root.len() as f32 * dt;
        let end_s = t + duration_s;
        let final_m = last.distance(path.position(t + (step.root.len().saturating_sub(1)) as f32 * dt));
        let total = duration_s * (w.path * path_m + w.heading * heading_rad) + w.final_m * final_m + p.fixed;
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
        }
    }

    /// The best `candidates` of `pool` placed on `seam`, scored frame by frame.
    fn expand(
        &self,
        pool: impl Iterator<Item = usize>,
        place: impl Fn(usize) -> Placed,
        parent: Option<(u32, &Node)>,
        t: f32,
        path: &SampledPath,
    ) -> Vec<Node> {
        let mut placed: Vec<Placed> = pool.map(place).collect();
        let keep = self.options.candidates.max(1).min(placed.len());
        if keep < placed.len() {
            placed.select_nth_unstable_by(keep - 1, |a, b| a.estimate.total_cmp(&b.estimate));
            placed.truncate(keep);
        }
        placed.iter().map(|p| self.score(p, parent, t, path)).collect()
    }

    /// Plans a walk along `path` from its start to its end, naming `method` in the plan.
    pub fn fit(&self, path: &Path, method: &str) -> Plan {
        let table = path.sampled(PATH_TABLE_HZ);
        let t0 = path.start_s();
        let rate = |n: &Node| n.total / (n.end_s - t0).max(1e-3);
        let mut arena: Vec<Node> = Vec::new();
        let first = self.expand(
            0..self.library.steps.len(),
            |i| {
                let frame = place_first_step(&self.library.steps[i], &table, t0);
                self.place(i, Seam { origin: frame.origin, yaw: frame.yaw, previous: None }, t0, &table)
            },
            None,
            t0,
            &table,
        );
        let mut beam: Vec<u32> = Vec::new();
        let mut done: Vec<u32> = Vec::new();
        let finished = |n: &Node| n.end_s >= path.end_s() - 1e-4;
        let push = |arena: &mut Vec<Node>, nodes: Vec<Node>, beam: &mut Vec<u32>| {
            for n in nodes {
                arena.push(n);
                beam.push((arena.len() - 1) as u32);
            }
        };
        push(&mut arena, first, &mut beam);
        let most_steps = (path.duration_s() / 0.05).ceil() as usize + 1;
        for _ in 0..most_steps {
            let (ended, open): (Vec<u32>, Vec<u32>) = beam.iter().partition(|&&i| finished(&arena[i as usize]));
            done.extend(ended);
            // A plan may also stop short of the end by less than half its last step: with no step short enough
            // left, walking on past the end would be further off than stopping.
            done.extend(open.iter().copied().filter(|&i| {
                let n = &arena[i as usize];
                path.end_s() - n.end_s < 0.5 * (n.end_s - n.start_s)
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
                    };
                    let pool = self.by_support[node.swing.index()].iter().copied();
                    let place = |c| self.place(c, seam, node.end_s, &table);
                    self.expand(pool, place, Some((i, &node)), node.end_s, &table)
                })
                .collect();
            let mut children: Vec<Node> = expanded.into_iter().flatten().collect();
            children.sort_by(|a, b| rate(a).total_cmp(&rate(b)));
            children.truncate(self.options.width.max(1));
            beam.clear();
            push(&mut arena, children, &mut beam);
        }
        done.extend(beam.iter().copied().filter(|&i| finished(&arena[i as usize])));
        let end = table.position(path.end_s());
        let best = done
            .iter()
            .copied()
            .min_by(|&a, &b| {
                let score = |i: u32| {
                    let n = &arena[i as usize];
                    rate(n) + self.options.weights.final_m * n.root_end.distance(end) / path.duration_s().max(1.0)
                };
                score(a).total_cmp(&score(b))
            })
            .or_else(|| beam.first().copied());
        let mut chain = Vec::new();
        let mut at = best;
        while let Some(i) = at {
            let n = &arena[i as usize];
            chain.push(*n);
            at = n.parent;
        }
        chain.reverse();
        let steps = chain
            .iter()
            .map(|n| PlannedStep::place_adapted(self.library, n.step as usize, n.frame, n.start_s, n.cost, n.adapt))
            .collect();
        Plan { method: method.into(), path: path.name().into(), steps }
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
