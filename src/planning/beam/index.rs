//! The candidates worth placing in a large library: a bounding-volume tree over what a step's O(1) estimate
//! depends on, searched best first with a budget, so a partial plan places a few hundred steps of a capture database
//! instead of all of its thousands.
//!
//! Every step is summarised, in its support foot's frame, by four ground vectors in polar form (its first root,
//! its first root velocity, where its swing foot starts, its last root) and two times (its duration, its last
//! root's time). A tree node holds the range of each: radii, and an arc of directions. For a seam, each estimate
//! term that compares one of those vectors with something the seam fixes (the previous step's last root, its
//! velocity, the trailing foot; the path where the step ends) has an exact lower bound over a node: the least
//! distance between a point and the set of vectors the node's ranges allow, turned by every pivot, bend and time
//! warp the adaptation limits allow. The other terms are never negative, but for the duration reward, bounded by
//! the node's longest step at the slowest time scale. A node whose bound is no better than the `k`-th best
//! estimate found so far holds no step that could replace it, and is skipped.
//!
//! That bound alone prunes little: over a leaf of four steps it was below the 8th best estimate for 82 % of the
//! bundled library's leaves, since each term's least is taken apart from the others'. So the tree is searched best
//! first by the mean of that bound and the estimate of the node's representative (the step nearest the middle of
//! its steps), and the search stops after a budget of places: approximate, as motion matching's searches are (orangeduck/Motion-Matching's
//! two levels of boxes over frames, Unreal's Pose Search's k-d and VP trees), with the survivors still scored
//! frame by frame. With a budget of the whole pool it keeps exactly what placing every step keeps; the planner
//! places a small pool whole (see `search`). No crate fits: a k-d tree (`kiddo`) answers nearest neighbours under
//! one fixed metric, while the estimate turns each step by the pivot and scales it by the time warp.

use glam::Vec2;

use super::Placed;
use crate::motion::ground::{dir_of, wrap_angle, yaw_of};
use crate::motion::steps::Step;
use crate::planning::adapt::AdaptLimits;
use crate::planning::cost::CostWeights;
use crate::planning::features::StepFeatures;
use crate::planning::path::SampledPath;

/// Most steps in a leaf: placing a few steps costs less than bounding them one by one.
const LEAF_STEPS: usize = 4;

/// An arc of directions (as [`yaw_of`]): `centre ± half_rad`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Arc {
    centre: f32,
    half_rad: f32,
}

impl Arc {
    /// The least arc about the directions' mean that holds them all.
    fn of(yaws: impl Iterator<Item = f32> + Clone) -> Self {
        let sum: Vec2 = yaws.clone().map(dir_of).sum();
        let mean = yaw_of(sum);
        let off = yaws.fold((0.0f32, 0.0f32), |(lo, hi), y| {
            let o = wrap_angle(y - mean);
            (lo.min(o), hi.max(o))
        });
        Self { centre: mean + 0.5 * (off.0 + off.1), half_rad: 0.5 * (off.1 - off.0) }
    }

    /// The least angle between `yaw` and any direction of the arc widened by `by_rad`, rad.
    fn off(&self, yaw: f32, by_rad: f32) -> f32 {
        let half = self.half_rad + by_rad;
        if half >= std::f32::consts::PI { 0.0 } else { (wrap_angle(yaw - self.centre).abs() - half).max(0.0) }
    }
}

/// A set of ground vectors: radii in `rho`, directions in `arc`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Sector {
    rho: (f32, f32),
    arc: Arc,
}

impl Sector {
    fn of(vectors: impl Iterator<Item = Vec2> + Clone) -> Self {
        let rho = vectors.clone().fold((f32::INFINITY, 0.0f32), |(lo, hi), v| (lo.min(v.length()), hi.max(v.length())));
        // A zero vector has no direction, and its distance to anything is its radius's.
        Self { rho, arc: Arc::of(vectors.filter(|v| *v != Vec2::ZERO).map(yaw_of)) }
    }

    /// The least distance from `q` (radius and direction) to any of the vectors scaled by a factor within `scale`
    /// and turned by any angle within `turn`, m.
    fn distance_to(&self, q: (f32, f32), scale: Span, turn: Span) -> f32 {
        let cos = self.arc.off(q.1 - 0.5 * (turn.0 + turn.1), 0.5 * (turn.1 - turn.0)).cos();
        let (lo, hi) = (self.rho.0 * scale.0, self.rho.1 * scale.1);
        // Along the direction nearest q's, the radius nearest the foot of q's perpendicular.
        let r = (q.0 * cos).clamp(lo, hi);
        (r * r + q.0 * q.0 - 2.0 * r * q.0 * cos).max(0.0).sqrt()
    }
}

/// A range of values.
type Span = (f32, f32);

fn span(values: impl Iterator<Item = f32>) -> Span {
    values.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
}

/// What bounds a group of steps: each vector's [`Sector`], the direction each travels, and the ranges of its times
/// and speed.
#[derive(Clone, Copy, Debug)]
struct Bounds {
    root_start: Sector,
    velocity_start: Sector,
    swing_start: Sector,
    root_end: Sector,
    travel: Arc,
    duration_s: Span,
    last_root_s: Span,
    speed_mps: Span,
}

struct TreeNode {
    bounds: Bounds,
    /// The steps under it: `order[first..last]`.
    first: u32,
    last: u32,
    /// Its two children (indices into the nodes), or none for a leaf.
    children: Option<(u32, u32)>,
    /// The position in `order` of its representative: the step nearest the middle of its steps' keys.
    rep: u32,
}

/// A bounding-volume tree over some of a library's steps.
pub(super) struct StepTree {
    nodes: Vec<TreeNode>,
    order: Vec<u32>,
}

/// The summary of one step that the tree bounds.
#[derive(Clone, Copy)]
struct Summary {
    root_start: Vec2,
    velocity_start: Vec2,
    swing_start: Vec2,
    root_end: Vec2,
    travel_yaw: f32,
    duration_s: f32,
    last_root_s: f32,
    speed_mps: f32,
}

impl Summary {
    fn of(step: &Step, f: &StepFeatures) -> Self {
        Self {
            root_start: f.root_start,
            velocity_start: f.velocity_start,
            swing_start: step.swing_start.position,
            root_end: f.root_end,
            travel_yaw: f.travel_yaw,
            duration_s: f.duration_s,
            last_root_s: f.last_root_s,
            speed_mps: f.speed_mps,
        }
    }

    /// Where the step lies for splitting, each coordinate weighted as the estimate weighs it (per metre, per m/s,
    /// per second), so a split separates steps the bound tells apart.
    fn key(&self) -> [f32; 9] {
        let (a, v, s, e) = (self.root_start, 0.3 * self.velocity_start, 0.5 * self.swing_start, self.root_end);
        [a.x, a.y, v.x, v.y, s.x, s.y, e.x, e.y, 0.1 * self.duration_s]
    }
}

fn bounds_of(summaries: &[Summary], steps: &[u32]) -> Bounds {
    let of = |pick: fn(&Summary) -> Vec2| Sector::of(steps.iter().map(move |&i| pick(&summaries[i as usize])));
    let times = steps.iter().map(|&i| &summaries[i as usize]);
    Bounds {
        root_start: of(|s| s.root_start),
        velocity_start: of(|s| s.velocity_start),
        swing_start: of(|s| s.swing_start),
        root_end: of(|s| s.root_end),
        travel: Arc::of(times.clone().map(|s| s.travel_yaw)),
        duration_s: span(times.clone().map(|s| s.duration_s)),
        last_root_s: span(times.clone().map(|s| s.last_root_s)),
        speed_mps: span(times.map(|s| s.speed_mps)),
    }
}

impl StepTree {
    /// A tree over the library steps `pool` (indices into `steps` and `features`).
    pub(super) fn new(steps: &[Step], features: &[StepFeatures], pool: &[usize]) -> Self {
        let summaries: Vec<Summary> = pool.iter().map(|&i| Summary::of(&steps[i], &features[i])).collect();
        let mut local: Vec<u32> = (0..pool.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * pool.len() / LEAF_STEPS + 1);
        build(&summaries, &mut local, 0, &mut nodes);
        Self { nodes, order: local.iter().map(|&l| pool[l as usize] as u32).collect() }
    }

    /// What the tree holds, bytes.
    pub(super) fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<TreeNode>() + self.order.len() * 4
    }

    /// About the `keep` steps with the least estimate, each placed by `place`: nodes are visited best first by the
    /// estimate of their representative step, and skipped where `bound` shows they hold no step better than the
    /// `keep`-th found (see [`SeamBound`]); the search stops once `budget` steps are placed. With a budget of the
    /// whole pool it keeps exactly the `keep` that placing every step would (ties aside). The order of visits
    /// depends only on the estimates, so the result does not depend on the thread count.
    pub(super) fn best(
        &self,
        keep: usize,
        budget: usize,
        bound: &SeamBound,
        mut place: impl FnMut(usize) -> Placed,
    ) -> Vec<Placed> {
        let mut top = Top { kept: Vec::with_capacity(keep + 1), keep: keep.max(1), worst: f32::INFINITY };
        // Positions in `order` placed so far, with their estimates: a representative is placed once, for its node,
        // its ancestors and its leaf.
        let mut placed = Visited::new(self.order.len());
        let mut place_at = |at: u32, top: &mut Top, placed: &mut Visited| -> f32 {
            if let Some(e) = placed.estimate(at) {
                return e;
            }
            let p = place(self.order[at as usize] as usize);
            let e = p.estimate;
            placed.insert(at, e);
            top.offer(p);
            e
        };
        let Some(root) = self.nodes.first() else { return Vec::new() };
        let mut queue = std::collections::BinaryHeap::new();
        queue.push(Visit(place_at(root.rep, &mut top, &mut placed), 0, bound.lower(&root.bounds)));
        while let Some(Visit(_, n, lower)) = queue.pop() {
            if top.full() && placed.len() >= budget {
                break;
            }
            let node = &self.nodes[n as usize];
            if top.full() && lower >= top.worst {
                continue;
            }
            match node.children {
                Some((a, b)) => {
                    // Ordered by the mean of the bound and the representative's estimate. Of the exact best 8 on
                    // the bundled library at 8 places a candidate, this kept 0.76 on `long` and 0.82 on `spiral`;
                    // the representative alone 0.67 and 0.61, and on the bundled library copied five times (near
                    // duplicates, as a large database holds) its plan of the spiral was 0.123 m off the path where
                    // placing every step's is 0.055 m; the bound alone, loose over a node of many steps, 0.63 and
                    // 0.90, with worse plans on bandai-2-large (uturn 0.031 m against 0.024 m).
                    for c in [a, b] {
                        let node = &self.nodes[c as usize];
                        let e = place_at(node.rep, &mut top, &mut placed);
                        let lower = bound.lower(&node.bounds);
                        queue.push(Visit(0.5 * (e + lower), c, lower));
                    }
                }
                None => {
                    for at in node.first..node.last {
                        place_at(at, &mut top, &mut placed);
                    }
                }
            }
        }
        top.kept
    }
}

/// The positions placed in one search, with their estimates.
struct Visited {
    /// One bit per position in the tree's order.
    done: Vec<u64>,
    estimates: Vec<(u32, f32)>,
}

impl Visited {
    fn new(positions: usize) -> Self {
        Self { done: vec![0; positions.div_ceil(64)], estimates: Vec::new() }
    }

    fn len(&self) -> usize {
        self.estimates.len()
    }

    fn estimate(&self, at: u32) -> Option<f32> {
        let bit = self.done[at as usize / 64] & (1 << (at % 64)) != 0;
        // Only representatives are asked for again, and there are few of them.
        bit.then(|| self.estimates.iter().find(|p| p.0 == at).map_or(f32::INFINITY, |p| p.1))
    }

    fn insert(&mut self, at: u32, estimate: f32) {
        self.done[at as usize / 64] |= 1 << (at % 64);
        self.estimates.push((at, estimate));
    }
}

/// The best `keep` placed so far, and the estimate to beat once there are that many.
struct Top {
    kept: Vec<Placed>,
    keep: usize,
    worst: f32,
}

impl Top {
    fn full(&self) -> bool {
        self.kept.len() >= self.keep
    }

    fn offer(&mut self, p: Placed) {
        if !self.full() {
            self.kept.push(p);
        } else if p.estimate < self.worst {
            let at = worst_of(&self.kept);
            self.kept[at] = p;
        } else {
            return;
        }
        if self.full() {
            self.worst = self.kept[worst_of(&self.kept)].estimate;
        }
    }
}

/// A node to visit, ordered so that a max-heap pops the least estimate first (ties: the earlier node), with its
/// bound, worked out once (a bound costs about an exact placement, and it was taken twice: a fifth of the search).
struct Visit(f32, u32, f32);

impl PartialEq for Visit {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == std::cmp::Ordering::Equal
    }
}

impl Eq for Visit {}

impl PartialOrd for Visit {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Visit {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

fn worst_of(kept: &[Placed]) -> usize {
    (0..kept.len()).max_by(|&a, &b| kept[a].estimate.total_cmp(&kept[b].estimate)).unwrap_or(0)
}

/// Splits `steps` (local indices, reordered in place) under a new node at the end of `nodes`; returns its index.
fn build(summaries: &[Summary], steps: &mut [u32], first: u32, nodes: &mut Vec<TreeNode>) -> u32 {
    let at = nodes.len() as u32;
    let last = first + steps.len() as u32;
    nodes.push(TreeNode { bounds: bounds_of(summaries, steps), first, last, children: None, rep: first });
    if steps.len() > LEAF_STEPS {
        // Split at the median of the coordinate that spreads most.
        let keys: Vec<[f32; 9]> = steps.iter().map(|&i| summaries[i as usize].key()).collect();
        let spread = |d: usize| {
            let (lo, hi) =
                keys.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), k| (lo.min(k[d]), hi.max(k[d])));
            hi - lo
        };
        let axis = (0..9).max_by(|&a, &b| spread(a).total_cmp(&spread(b))).unwrap_or(0);
        let middle = steps.len() / 2;
        steps.select_nth_unstable_by(middle, |&a, &b| {
            summaries[a as usize].key()[axis].total_cmp(&summaries[b as usize].key()[axis])
        });
        let (low, high) = steps.split_at_mut(middle);
        let a = build(summaries, low, first, nodes);
        let b = build(summaries, high, first + middle as u32, nodes);
        nodes[at as usize].children = Some((a, b));
    }
    // The representative, once the children have put the steps in their final order.
    let keys: Vec<[f32; 9]> = steps.iter().map(|&i| summaries[i as usize].key()).collect();
    let mut mean = [0.0f32; 9];
    for k in &keys {
        for (m, x) in mean.iter_mut().zip(k) {
            *m += x / keys.len() as f32;
        }
    }
    let far = |k: &[f32; 9]| k.iter().zip(&mean).map(|(x, m)| (x - m) * (x - m)).sum::<f32>();
    let nearest = (0..keys.len()).min_by(|&a, &b| far(&keys[a]).total_cmp(&far(&keys[b]))).unwrap_or(0);
    nodes[at as usize].rep = first + nearest as u32;
    at
}

/// What a seam fixes, in the frame of the footprint it stands on (before any pivot), for bounding the estimates of
/// the steps that may follow it: the previous step's last root, its velocity and the trailing foot (radius and
/// direction each), the footprint, the path and the planner's weights and limits there.
pub(super) struct SeamBound<'p> {
    pub root: (f32, f32),
    pub velocity: (f32, f32),
    pub trailing: (f32, f32),
    /// The trailing foot's weight, as this seam weighs it.
    pub seam_foot: f32,
    pub weights: &'p CostWeights,
    pub limits: AdaptLimits,
    pub max_pivot_rad: f32,
    /// True where a target may re-adapt a step (its stride, bend and pivot then follow the target, not the path).
    pub aimed: bool,
    /// True where the path turns about (the turn is then taken the path's way round).
    pub turning_about: bool,
    /// When the step starts, s, and the footprint it stands on.
    pub start_s: f32,
    pub origin: Vec2,
    pub yaw: f32,
    pub path: &'p SampledPath,
}

/// A ground vector as radius and direction.
pub(super) fn polar(v: Vec2) -> (f32, f32) {
    (v.length(), yaw_of(v))
}

/// The least of `|x|` over `x` in `span`.
fn least_abs(span: Span) -> f32 {
    if span.0 > 0.0 {
        span.0
    } else if span.1 < 0.0 {
        -span.1
    } else {
        0.0
    }
}

/// How far a direction may turn for a point anywhere within `radius` of one `distance` away, rad.
fn spread(radius: f32, distance: f32) -> f32 {
    if radius >= distance { std::f32::consts::PI } else { (radius / distance).asin() }
}

/// The angles (wrapped as [`wrap_angle`] wraps) within `half` of `centre`: all of them where that arc passes ±π.
fn angles(centre: f32, half: f32) -> Span {
    let c = wrap_angle(centre);
    if c - half <= -std::f32::consts::PI || c + half > std::f32::consts::PI {
        (-std::f32::consts::PI, std::f32::consts::PI)
    } else {
        (c - half, c + half)
    }
}

/// The least of `|ln x|` over `x` in `span`.
fn least_log(span: Span) -> f32 {
    if span.0 > 1.0 {
        span.0.ln()
    } else if span.1 < 1.0 {
        -span.1.ln()
    } else {
        0.0
    }
}

impl SeamBound<'_> {
    /// Where the path is at some time within `span` (a disc, centre and radius), s.
    fn path_within(&self, span: Span) -> (Vec2, f32) {
        let middle = self.path.position(0.5 * (span.0 + span.1));
        (middle, self.path.max_speed_mps(span.0, span.1) * 0.5 * (span.1 - span.0))
    }

    /// A lower bound of the estimate of every step within `b`.
    fn lower(&self, b: &Bounds) -> f32 {
        let (w, l, t) = (self.weights, &self.limits, self.start_s);
        let (p, bend_limit) = (self.max_pivot_rad, l.bend_rad);
        // The time scale: the step's speed against the path's over the step's duration, clamped.
        let here = self.path.position(t);
        let (there, slack) = self.path_within((t + b.duration_s.0, t + b.duration_s.1));
        let travelled = here.distance(there);
        let chord = ((travelled - slack).max(0.0) / b.duration_s.1, (travelled + slack) / b.duration_s.0.max(1e-3));
        let time_scale = if chord.1 <= 1e-3 {
            (l.time_scale.1, l.time_scale.1)
        } else {
            let fastest = if chord.0 > 1e-3 { b.speed_mps.1 / chord.0 } else { f32::INFINITY };
            (
                (b.speed_mps.0 / chord.1).clamp(l.time_scale.0, l.time_scale.1),
                fastest.clamp(l.time_scale.0, l.time_scale.1),
            )
        };
        let mut lower = w.time_warp * least_log(time_scale) - w.duration * b.duration_s.1 * time_scale.1;
        // The pivot, and pivot and bend together, where the path decides them; else as far as the limits go.
        let (mut pivot, mut turn) = ((-p, p), (-p - bend_limit, p + bend_limit));
        if !self.aimed {
            // Where the step ends: on the path somewhere within this disc.
            let (target, radius) =
                self.path_within((t + b.last_root_s.0 * time_scale.0, t + b.last_root_s.1 * time_scale.1));
            let (reach_m, reach_yaw) = polar(target - self.origin);
            let local_yaw = reach_yaw - self.yaw;
            // Stride and turn, for steps that go somewhere (the others turn on the spot) and a path that does not
            // turn about (where it does, the turn is taken its way round, which these bounds do not follow).
            if b.root_end.rho.0 > 0.05 && !self.turning_about {
                let reach = ((reach_m - radius).max(0.0), reach_m + radius);
                let stride = (
                    (reach.0 / b.root_end.rho.1).clamp(l.stride_scale.0, l.stride_scale.1),
                    (reach.1 / b.root_end.rho.0).clamp(l.stride_scale.0, l.stride_scale.1),
                );
                lower += w.stride * (stride.0 - 1.0).max(1.0 - stride.1).max(0.0);
                // As `place` turns it: the pivot follows the path's direction against the step's own (`along`),
                // the bend puts the step's end onto the target's direction (`onto`) from there, within their limits.
                let (chord_m, chord_yaw) = polar(target - here);
                let along = angles(chord_yaw - self.yaw - b.travel.centre, spread(radius, chord_m) + b.travel.half_rad);
                let onto = angles(local_yaw - b.root_end.arc.centre, spread(radius, reach_m) + b.root_end.arc.half_rad);
                let pivot_of = |a: f32, o: f32| a.clamp(-p, p).clamp(o - bend_limit, o + bend_limit).clamp(-p, p);
                pivot = (pivot_of(along.0, onto.0), pivot_of(along.1, onto.1));
                let bend = (
                    (onto.0 - along.1.clamp(-p, p)).clamp(-bend_limit, bend_limit),
                    (onto.1 - along.0.clamp(-p, p)).clamp(-bend_limit, bend_limit),
                );
                turn = (pivot.0 + bend.0, pivot.1 + bend.1);
                lower += w.foot_yaw * least_abs(pivot) + w.bend * least_abs(bend);
            }
            lower += w.final_m * (b.root_end.distance_to((reach_m, local_yaw), l.stride_scale, turn) - radius).max(0.0);
        }
        lower += w.seam_root_m * b.root_start.distance_to(self.root, (1.0, 1.0), pivot)
            + w.seam_velocity
                * b.velocity_start.distance_to(self.velocity, (1.0 / time_scale.1, 1.0 / time_scale.0), pivot)
            + self.seam_foot * b.swing_start.distance_to(self.trailing, (1.0, 1.0), pivot);
        lower
    }
}

#[cfg(test)]
#[path = "index_tests.rs"]
pub(super) mod tests;
